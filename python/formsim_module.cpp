// _formsim: the C++ half of the Python module (python/formsim/__init__.py is the other). It runs
// scenarios through the same sim:: functions as `formsim run --inprocess` (load_scenario with the
// --set overrides, disperse, run_inprocess, summarize; run_cases for Monte Carlo), so a seed gives
// the CLI's telemetry bit for bit; results cross as JSON text. Errors: ScenarioError → ValueError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "apps/formsim/env_command.hpp"
#include "sim/dispersions.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/runner.hpp"
#include "sim/summary.hpp"
#include "sim/toml_reader.hpp"

namespace py = pybind11;
using namespace formsim;

namespace {

std::vector<sim::ScenarioOverride> overrides_of(const std::map<std::string, std::string>& o) {
  std::vector<sim::ScenarioOverride> out;
  for (const auto& [k, v] : o) out.push_back({k, v});
  return out;
}

// One run (monte_carlo = 0) or a Monte-Carlo set into out_dir; the summary.json text.
std::string run(const std::string& scenario, std::optional<std::uint64_t> seed, const std::map<std::string, std::string>& overrides,
                int monte_carlo, std::optional<int> jobs, const std::string& out_dir) {
  py::gil_scoped_release unlocked;  // the runs take seconds; other Python threads may go on
  try {
    sim::Scenario sc = sim::load_scenario(scenario, overrides_of(overrides));
    if (seed) sc.seed = *seed;
    if (monte_carlo <= 0) {
      nlohmann::json drawn;
      const sim::Scenario d = sim::disperse(sc, drawn);
      const sim::RunResult r = sim::run_inprocess(d, out_dir);
      sim::RunInfo info;
      info.wall_s = r.wall_s;
      nlohmann::json s = sim::summarize(out_dir, d, info);
      if (!drawn.is_null()) s["dispersions"] = drawn;
      sim::write_summary(out_dir, s);
      return s.dump();
    }
    sim::MonteCarloPlan plan;
    plan.scenario_file = scenario;
    plan.overrides = overrides_of(overrides);
    plan.first_seed = sc.seed;
    plan.seeds = monte_carlo;
    const int j = jobs.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    nlohmann::json all = sim::plan_summary(plan, sc.name, sim::run_cases(plan, sim::shard_cases(plan), out_dir, j));
    sim::write_summary(out_dir, all);
    return all.dump();
  } catch (const sim::ScenarioError& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

PYBIND11_MODULE(_formsim, m) {
  m.doc() = "formsim C++ core (use the formsim package: formsim.run, formsim.load, formsim.env)";
  m.def("run", &run, py::arg("scenario"), py::arg("seed"), py::arg("overrides"), py::arg("monte_carlo"), py::arg("jobs"),
        py::arg("out_dir"));
  // `formsim env ARGS…` in process: the text the CLI prints (bad input: ValueError, its message).
  m.def(
      "env",
      [](const std::vector<std::string>& args) {
        try {
          return formsim::app::run_env_command(args);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        } catch (const std::out_of_range& e) {
          throw py::value_error(e.what());
        }
      },
      py::arg("args"));
}
