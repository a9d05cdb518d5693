#pragma once
// Monte-Carlo sets and sweeps, in parallel and in shards.
//
// A plan is a list of cases: for each sweep value (one unnamed value without a sweep) the seeds
// first_seed … first_seed+seeds−1. Case i belongs to shard i mod N, so the shards of one plan are
// disjoint and cover it. Each case is an ordinary in-process run (sim/runner.hpp) into its own
// folder, independent of every other: its telemetry (and hash) does not depend on how many run at
// once, in which order, or in which shard. Statistics are computed from the per-case summaries in
// case order, so one run, J threads and N merged shards give the same table.
//
// Layout of OUT: seed-<N>/ per case (with a sweep: sweep-<v>/seed-<N>/, v the value's index), and
// OUT/summary.json: {scenario, plan, shard?, seeds, runs, monte_carlo | sweep}.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"

namespace formsim::sim {

struct MonteCarloPlan {
  std::string scenario_file;
  std::vector<ScenarioOverride> overrides;  // --set, applied before the sweep value
  std::string sweep_key;                    // empty: no sweep
  std::vector<std::string> sweep_values;
  std::uint64_t first_seed = 0;  // of the scenario (after overrides) unless --seed
  int seeds = 1;
  int shard_index = 0;
  int shard_count = 1;
};

struct MonteCarloCase {
  std::size_t index = 0;   // in the whole plan
  std::size_t value = 0;   // index into sweep_values (0 without a sweep)
  std::uint64_t seed = 0;
  std::string dir;         // relative to OUT
};

// Every case of the plan (all shards).
std::vector<MonteCarloCase> plan_cases(const MonteCarloPlan& plan);
// The cases of the plan's own shard.
std::vector<MonteCarloCase> shard_cases(const MonteCarloPlan& plan);
// The scenario of sweep value `value` (overrides, then the sweep key). Throws ScenarioError.
Scenario plan_scenario(const MonteCarloPlan& plan, std::size_t value);

struct CaseDone {
  std::size_t done = 0;   // cases finished so far
  std::size_t total = 0;
  const MonteCarloCase* which = nullptr;
  const nlohmann::json* summary = nullptr;
};

// Runs `cases` with `jobs` threads (each case: run_inprocess, summarize, write_summary into OUT/dir)
// and returns their summaries in the order of `cases`. `done` is called (serialised) after each
// case. The first failure (in case order) is rethrown after every started case has ended.
std::vector<nlohmann::json> run_cases(const MonteCarloPlan& plan, const std::vector<MonteCarloCase>& cases,
                                      const std::string& out_dir, int jobs,
                                      const std::function<void(const CaseDone&)>& done = {});

// OUT/summary.json of a plan: `runs` are the summaries of shard_cases(plan) in order. A shard
// (shard_count > 1) carries no statistics; a whole plan carries monte_carlo (or sweep[v].monte_carlo).
nlohmann::json plan_summary(const MonteCarloPlan& plan, const std::string& scenario_name, std::vector<nlohmann::json> runs);

// Combines the summaries of the N shards of one plan (any order) into the summary the whole plan
// gives. Throws std::invalid_argument naming the problem: not a shard, different plans, a shard
// missing or given twice.
nlohmann::json merge_shards(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names);

// The table of a plan summary (monte_carlo_table; one block per metric with a sweep).
std::string plan_table(const nlohmann::json& summary);

}  // namespace formsim::sim
