#include "sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "sim/dispersions.hpp"
#include "sim/runner.hpp"
#include "sim/summary.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::sim {

std::vector<MonteCarloCase> plan_cases(const MonteCarloPlan& plan) {
  const std::size_t values = plan.sweep_key.empty() ? 1 : plan.sweep_values.size();
  std::vector<MonteCarloCase> cases;
  for (std::size_t v = 0; v < values; ++v) {
    for (int i = 0; i < plan.seeds; ++i) {
      MonteCarloCase c;
      c.index = cases.size();
      c.value = v;
      c.seed = plan.first_seed + static_cast<std::uint64_t>(i);
      const std::string seed_dir = "seed-" + std::to_string(c.seed);
      c.dir = plan.sweep_key.empty() ? seed_dir : (std::filesystem::path("sweep-" + std::to_string(v)) / seed_dir).string();
      cases.push_back(c);
    }
  }
  return cases;
}

std::vector<MonteCarloCase> shard_cases(const MonteCarloPlan& plan) {
  std::vector<MonteCarloCase> mine;
  for (const MonteCarloCase& c : plan_cases(plan))
    if (c.index % static_cast<std::size_t>(plan.shard_count) == static_cast<std::size_t>(plan.shard_index)) mine.push_back(c);
  return mine;
}

Scenario plan_scenario(const MonteCarloPlan& plan, std::size_t value) {
  std::vector<ScenarioOverride> o = plan.overrides;
  if (!plan.sweep_key.empty()) o.push_back({plan.sweep_key, plan.sweep_values.at(value)});
  return load_scenario(plan.scenario_file, o);
}

namespace {

nlohmann::json run_case(const Scenario& base, const MonteCarloPlan& plan, const MonteCarloCase& c, const std::string& out_dir) {
  Scenario seeded = base;
  seeded.seed = c.seed;
  nlohmann::json drawn;
  const Scenario sc = disperse(seeded, drawn);
  const std::string dir = (std::filesystem::path(out_dir) / c.dir).string();
  const RunResult r = run_inprocess(sc, dir);
  RunInfo info;
  info.wall_s = r.wall_s;
  nlohmann::json s = summarize(dir, sc, info);
  if (!drawn.is_null()) s["dispersions"] = drawn;
  if (!plan.sweep_key.empty()) s["sweep"] = {{"key", plan.sweep_key}, {"value", plan.sweep_values[c.value]}};
  write_summary(dir, s);
  return s;
}

}  // namespace

std::vector<nlohmann::json> run_cases(const MonteCarloPlan& plan, const std::vector<MonteCarloCase>& cases,
                                      const std::string& out_dir, int jobs, const std::function<void(const CaseDone&)>& done) {
  // The scenarios are read (and validated) once per sweep value, before any thread starts.
  std::vector<Scenario> scenarios;
  const std::size_t values = plan.sweep_key.empty() ? 1 : plan.sweep_values.size();
  for (std::size_t v = 0; v < values; ++v) scenarios.push_back(plan_scenario(plan, v));

  std::vector<nlohmann::json> results(cases.size());
  std::vector<std::exception_ptr> errors(cases.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex report;
  std::size_t finished = 0;
  const auto worker = [&] {
    for (std::size_t i = next++; i < cases.size() && !failed; i = next++) {
      try {
        results[i] = run_case(scenarios[cases[i].value], plan, cases[i], out_dir);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
        continue;
      }
      const std::lock_guard<std::mutex> lock(report);
      ++finished;
      if (done) done(CaseDone{finished, cases.size(), &cases[i], &results[i]});
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(cases.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return results;
}

namespace {

nlohmann::json plan_json(const MonteCarloPlan& plan) {
  nlohmann::json p;
  p["scenario_file"] = plan.scenario_file;
  p["overrides"] = nlohmann::json::array();
  for (const ScenarioOverride& o : plan.overrides) p["overrides"].push_back({{"key", o.key}, {"value", o.value}});
  p["sweep"] = plan.sweep_key.empty() ? nlohmann::json(nullptr)
                                      : nlohmann::json{{"key", plan.sweep_key}, {"values", plan.sweep_values}};
  p["first_seed"] = plan.first_seed;
  p["seeds"] = plan.seeds;
  return p;
}

MonteCarloPlan plan_of(const nlohmann::json& p) {
  MonteCarloPlan plan;
  plan.scenario_file = p.at("scenario_file").get<std::string>();
  for (const auto& o : p.at("overrides")) plan.overrides.push_back({o.at("key").get<std::string>(), o.at("value").get<std::string>()});
  if (!p.at("sweep").is_null()) {
    plan.sweep_key = p["sweep"].at("key").get<std::string>();
    plan.sweep_values = p["sweep"].at("values").get<std::vector<std::string>>();
  }
  plan.first_seed = p.at("first_seed").get<std::uint64_t>();
  plan.seeds = p.at("seeds").get<int>();
  return plan;
}

// Statistics over the runs of each sweep value (one set without a sweep).
void add_statistics(const MonteCarloPlan& plan, const std::vector<MonteCarloCase>& cases, nlohmann::json& all) {
  const nlohmann::json& runs = all["runs"];
  if (plan.sweep_key.empty()) {
    all["monte_carlo"] = monte_carlo_statistics(runs.get<std::vector<nlohmann::json>>());
    return;
  }
  nlohmann::json sweep = {{"key", plan.sweep_key}, {"values", nlohmann::json::array()}};
  for (std::size_t v = 0; v < plan.sweep_values.size(); ++v) {
    std::vector<nlohmann::json> of_value;
    for (std::size_t i = 0; i < cases.size(); ++i)
      if (cases[i].value == v) of_value.push_back(runs[i]);
    sweep["values"].push_back({{"value", plan.sweep_values[v]}, {"monte_carlo", monte_carlo_statistics(of_value)}});
  }
  all["sweep"] = sweep;
}

}  // namespace

nlohmann::json plan_summary(const MonteCarloPlan& plan, const std::string& scenario_name, std::vector<nlohmann::json> runs) {
  const std::vector<MonteCarloCase> cases = shard_cases(plan);
  if (runs.size() != cases.size()) throw std::logic_error("plan_summary: one summary per case of the shard");
  nlohmann::json all;
  all["scenario"] = scenario_name;
  all["plan"] = plan_json(plan);
  nlohmann::json seeds = nlohmann::json::array();
  for (int i = 0; i < plan.seeds; ++i) seeds.push_back(plan.first_seed + static_cast<std::uint64_t>(i));
  all["seeds"] = seeds;
  all["runs"] = std::move(runs);
  if (plan.shard_count > 1) {
    nlohmann::json idx = nlohmann::json::array();
    for (const MonteCarloCase& c : cases) idx.push_back(c.index);
    all["shard"] = {{"index", plan.shard_index}, {"count", plan.shard_count}, {"cases", idx}};
    return all;
  }
  add_statistics(plan, cases, all);
  return all;
}

nlohmann::json merge_shards(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw std::invalid_argument("merge: no shard folders given");
  const auto bad = [&](std::size_t i, const std::string& what) { return std::invalid_argument(names.at(i) + ": " + what); };
  for (std::size_t i = 0; i < shards.size(); ++i)
    if (!shards[i].contains("shard") || !shards[i].contains("plan"))
      throw bad(i, "not the summary.json of a --shard run (no \"shard\" or \"plan\")");
  const nlohmann::json& plan0 = shards[0]["plan"];
  const int count = shards[0]["shard"].at("count").get<int>();
  const MonteCarloPlan plan = plan_of(plan0);
  const std::size_t total = plan_cases(plan).size();
  std::vector<nlohmann::json> runs(total);
  std::vector<int> seen(static_cast<std::size_t>(count), -1);
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const nlohmann::json& s = shards[i];
    if (s["plan"] != plan0 || s["shard"].at("count").get<int>() != count || s.at("scenario") != shards[0].at("scenario"))
      throw bad(i, "a shard of another plan than " + names[0] + " (scenario, --set, --sweep, seeds and shard count must match)");
    const int index = s["shard"].at("index").get<int>();
    if (index < 0 || index >= count) throw bad(i, "shard index " + std::to_string(index) + " out of range");
    if (seen[static_cast<std::size_t>(index)] >= 0)
      throw bad(i, "shard " + std::to_string(index) + "/" + std::to_string(count) + " given twice (also " +
                       names[static_cast<std::size_t>(seen[static_cast<std::size_t>(index)])] + ")");
    seen[static_cast<std::size_t>(index)] = static_cast<int>(i);
    const nlohmann::json& cases = s["shard"].at("cases");
    if (cases.size() != s.at("runs").size()) throw bad(i, "runs and cases differ in number");
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const std::size_t c = cases[k].get<std::size_t>();
      if (c >= total || c % static_cast<std::size_t>(count) != static_cast<std::size_t>(index)) throw bad(i, "a case outside its shard");
      runs[c] = s["runs"][k];
    }
  }
  for (int k = 0; k < count; ++k)
    if (seen[static_cast<std::size_t>(k)] < 0)
      throw std::invalid_argument("merge: shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");
  MonteCarloPlan whole = plan;
  return plan_summary(whole, shards[0]["scenario"].get<std::string>(), std::move(runs));
}

std::string plan_table(const nlohmann::json& summary) {
  if (summary.contains("monte_carlo")) return monte_carlo_table(summary["monte_carlo"]);
  if (!summary.contains("sweep")) return "";
  std::vector<const nlohmann::json*> stats;
  std::vector<std::string> labels;
  for (const nlohmann::json& v : summary["sweep"]["values"]) {
    stats.push_back(&v["monte_carlo"]);
    labels.push_back(v["value"].get<std::string>());
  }
  return monte_carlo_table(stats, labels, summary["sweep"]["key"].get<std::string>());
}

}  // namespace formsim::sim
