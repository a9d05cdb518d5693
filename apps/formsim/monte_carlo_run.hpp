#pragma once
// `formsim run --monte-carlo N --jobs J --set K=V --sweep K=v1,v2 --shard I/N` and `formsim merge`:
// the command-line side of sim/monte_carlo.hpp.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/monte_carlo.hpp"
#include "sim/scenario.hpp"

namespace formsim::app {

// KEY=VALUE (--set). Throws std::invalid_argument naming the option.
sim::ScenarioOverride parse_override(const std::string& text, const std::string& option);
// KEY=v1,v2,… (--sweep) into plan.sweep_key/sweep_values.
void parse_sweep(const std::string& text, sim::MonteCarloPlan& plan);
// I/N (--shard) into plan.shard_index/shard_count.
void parse_shard(const std::string& text, sim::MonteCarloPlan& plan);

// Runs the plan's shard into OUT with `jobs` threads, writes OUT/summary.json and prints the table
// (or, for a shard, what `formsim merge` needs). Returns the summary.
nlohmann::json run_monte_carlo(const sim::MonteCarloPlan& plan, const std::string& out_dir, int jobs, bool quiet,
                               double interval_s);

// `formsim merge DIR... --out OUT`
void add_merge_command(CLI::App& app);

}  // namespace formsim::app
