#include "apps/formsim/summarize_command.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "apps/cli/cli.hpp"
#include "sim/scenario.hpp"
#include "apps/formsim/monte_carlo_run.hpp"
#include "sim/summary.hpp"
#include "sim/telemetry.hpp"
#include "sim/telemetry_check.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::app {
namespace {

struct SummarizeOptions {
  std::string scenario;
  std::string out;
  std::string dds = "none";
  int processes = 1;
  double wall_s = 0.0;
  long long seed = -1;
  std::vector<std::string> sets;  // --set KEY=VALUE, as the run had them
};

void summarize(const SummarizeOptions& o) {
  sim::Scenario sc;
  try {
    std::vector<sim::ScenarioOverride> overrides;
    for (const std::string& t : o.sets) overrides.push_back(parse_override(t, "--set"));
    sc = sim::load_scenario(o.scenario, overrides);
  } catch (const sim::ScenarioError& e) {
    throw std::invalid_argument(e.what());
  }
  if (o.seed >= 0) sc.seed = static_cast<std::uint64_t>(o.seed);
  if (!std::filesystem::is_directory(std::filesystem::path(o.out) / "telemetry"))
    throw std::invalid_argument("--out: " + o.out + " has no telemetry/ folder");
  const std::vector<std::string> problems = sim::telemetry_problems(o.out, sc);
  if (!problems.empty()) {
    std::string all = "--out: the telemetry does not match " + o.scenario + ": " + problems.front();
    for (std::size_t i = 1; i < problems.size(); ++i) all += "; " + problems[i];
    throw std::invalid_argument(all);
  }
  sim::RunInfo info;
  info.dds = o.dds;
  info.processes = o.processes;
  info.wall_s = o.wall_s;
  nlohmann::json s;
  try {
    s = sim::summarize(o.out, sc, info);
  } catch (const sim::TelemetryError& e) {  // the telemetry is this command's input
    throw std::invalid_argument(std::string("--out: ") + e.what());
  } catch (const std::out_of_range& e) {  // a column the scenario needs is missing
    throw std::invalid_argument(std::string("--out: ") + e.what());
  }
  sim::write_summary(o.out, s);
  std::printf("%s: telemetry_sha256 %s\n", (std::filesystem::path(o.out) / "summary.json").string().c_str(),
              s["telemetry_sha256"].get<std::string>().c_str());
}

}  // namespace

void add_summarize_command(CLI::App& app) {
  auto o = std::make_shared<SummarizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "summarize", "Write summary.json for telemetry written by processes started by hand or in containers");
  cmd->add_option("scenario", o->scenario, "The scenario file the processes ran")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output directory of the run (holds telemetry/)")->required();
  cmd->add_option("--dds", o->dds, "What to record as the DDS setting: fastdds, cyclonedds, mixed or none");
  cmd->add_option("--processes", o->processes, "Number of processes the run used")->check(CLI::PositiveNumber);
  cmd->add_option("--wall-s", o->wall_s, "Wall-clock duration of the run [s], if known")->check(cli::positive_finite(true));
  cmd->add_option("--seed", o->seed, "The seed the processes used, if not the scenario's")
      ->transform(cli::decimal_range(0, INT64_MAX));
  cmd->add_option("--set", o->sets, "KEY=VALUE: the --set overrides the run had (repeatable)")->take_all()->allow_extra_args(false);
  cmd->footer("Example: formsim summarize scenarios/formation-converse.toml --out out/docker --dds mixed --processes 4");
  cmd->callback([o] { summarize(*o); });
}

}  // namespace formsim::app
