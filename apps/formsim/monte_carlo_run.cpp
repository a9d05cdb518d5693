#include "apps/formsim/monte_carlo_run.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "apps/formsim/progress.hpp"
#include "sim/summary.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::app {
namespace {

namespace fs = std::filesystem;

long long whole_number(const std::string& text, const std::string& what) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument(what + ": '" + sim::cut_for_message(text) + "' is not a whole number");
  return std::stoll(text);
}

}  // namespace

sim::ScenarioOverride parse_override(const std::string& text, const std::string& option) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(option + " " + sim::cut_for_message(text) + ": expected KEY=VALUE (e.g. vehicle.1.estimator.drift=false)");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

void parse_sweep(const std::string& text, sim::MonteCarloPlan& plan) {
  const sim::ScenarioOverride o = parse_override(text, "--sweep");
  std::vector<std::string> values;
  std::string v;
  int depth = 0;  // commas inside [..] or {..} belong to one value
  for (char c : o.value) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      values.push_back(v);
      v.clear();
    } else {
      v += c;
    }
  }
  values.push_back(v);
  for (const std::string& x : values)
    if (x.empty()) throw std::invalid_argument("--sweep " + sim::cut_for_message(text) + ": an empty value (KEY=v1,v2,...)");
  plan.sweep_key = o.key;
  plan.sweep_values = values;
}

void parse_shard(const std::string& text, sim::MonteCarloPlan& plan) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw std::invalid_argument("--shard " + sim::cut_for_message(text) + ": expected I/N (e.g. 0/4)");
  const long long i = whole_number(text.substr(0, slash), "--shard index");
  const long long n = whole_number(text.substr(slash + 1), "--shard count");
  if (n < 1 || i >= n) throw std::invalid_argument("--shard " + text + ": needs 0 <= I < N");
  plan.shard_index = static_cast<int>(i);
  plan.shard_count = static_cast<int>(n);
}

nlohmann::json run_monte_carlo(const sim::MonteCarloPlan& plan, const std::string& out_dir, int jobs, bool quiet,
                               double interval_s) {
  const std::vector<sim::MonteCarloCase> cases = sim::shard_cases(plan);
  const sim::Scenario first = sim::plan_scenario(plan, 0);
  Progress progress(first.name + ":", quiet, interval_s);
  std::vector<nlohmann::json> runs = sim::run_cases(plan, cases, out_dir, jobs, [&](const sim::CaseDone& d) {
    progress.runs(d.done, d.total, d.which->dir + " " + (*d.summary)["telemetry_sha256"].get<std::string>().substr(0, 16));
  });
  const nlohmann::json all = sim::plan_summary(plan, first.name, std::move(runs));
  sim::write_summary(out_dir, all);
  std::printf("%s: %zu runs (%d seeds %llu ... %llu%s%s) with %d jobs; per-run folders in %s/\n", first.name.c_str(), cases.size(),
              plan.seeds, static_cast<unsigned long long>(plan.first_seed),
              static_cast<unsigned long long>(plan.first_seed + static_cast<std::uint64_t>(plan.seeds) - 1),
              plan.sweep_key.empty() ? "" : (" x " + std::to_string(plan.sweep_values.size()) + " values of " + plan.sweep_key).c_str(),
              plan.shard_count > 1 ? (", shard " + std::to_string(plan.shard_index) + "/" + std::to_string(plan.shard_count)).c_str() : "",
              jobs, out_dir.c_str());
  if (plan.shard_count > 1)
    std::printf("a shard: no statistics here; combine the %d shards' folders with 'formsim merge DIR... --out OUT'\n", plan.shard_count);
  else
    std::fputs(sim::plan_table(all).c_str(), stdout);
  return all;
}

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
};

nlohmann::json read_json(const std::string& dir) {
  const fs::path path = fs::path(dir) / "summary.json";
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot read (is " + dir + " the --out folder of a --shard run?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path.string() + ": not JSON (" + e.what() + ")");
  }
}

void merge(const MergeOptions& o) {
  std::vector<nlohmann::json> shards;
  for (const std::string& d : o.dirs) shards.push_back(read_json(d));
  nlohmann::json all;
  try {
    all = sim::merge_shards(shards, o.dirs);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("merge: a shard summary of the wrong shape (") + e.what() + ")");
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw std::runtime_error(o.out + ": cannot create the output directory (" + ec.message() + ")");
  sim::write_summary(o.out, all);
  std::printf("%s: %zu runs merged from %zu shards into %s/summary.json (per-run folders stay in the shards' folders)\n",
              all["scenario"].get<std::string>().c_str(), all["runs"].size(), shards.size(), o.out.c_str());
  std::fputs(sim::plan_table(all).c_str(), stdout);
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand("merge", "Combine the outputs of 'formsim run --shard I/N' into the table one run gives");
  cmd->add_option("dirs", o->dirs, "The --out folders of the N shards (any order)")->required();
  cmd->add_option("--out", o->out, "Folder for the merged summary.json")->required();
  cmd->footer("Example:\n  formsim run S.toml --inprocess --monte-carlo 64 --shard 0/2 --out a\n"
              "  formsim run S.toml --inprocess --monte-carlo 64 --shard 1/2 --out b\n"
              "  formsim merge a b --out all\n"
              "Exit status: 0 ok, 2 bad input (not a shard, shards of different plans, a shard missing or twice).");
  cmd->callback([o] { merge(*o); });
}

}  // namespace formsim::app
