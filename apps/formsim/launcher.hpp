#pragma once
// The multi-process half of `formsim run`: starts formsim-coordinator and one formsim-vehicle per
// [[vehicle]] of the scenario on this machine, on one DDS domain of their own, shows progress,
// stops them all cleanly (also on Ctrl-C or when one fails), records each child's peak RSS and wall
// time, and summarises the telemetry with the same code as the in-process runner
// (sim::summarize), so both write the same files:
//
//   OUT/telemetry/vehicle-<id>.csv, coordinator.csv, formation.csv   (hashed: telemetry_sha256)
//   OUT/summary.json                 + "distributed": domain, per-process vendor/exit/wall/peak RSS,
//                                      losses, rejected samples, faults (--kill, crashes, recoveries)
//   OUT/stats/<participant>.json     what each process counted (docs/LOCKSTEP.md)
//   OUT/logs/<participant>.log       everything each process printed
//
// The processes only talk over DDS; this launcher never joins the domain (no DDS library here).
// Policy when a child ends early: before the run started (a bad scenario, a duplicate, a start-up
// timeout) every other child is stopped and the run fails; during the run a vehicle that dies is
// the coordinator's to handle (a stamped loss decision, the formation continues); the coordinator
// failing stops everything.
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sim/output_budget.hpp"
#include "sim/scenario.hpp"

namespace formsim::app {

struct LauncherOptions {
  std::string dds = "cyclonedds";  // fastdds | cyclonedds | mixed (coordinator fastdds, vehicles alternate)
  int domain = -1;                 // -1: the first free one of 10..59 (locked for the run)
  std::string dds_config;          // passed to every child (--dds-config)
  std::string security;            // PKI folder passed to every child (--security); empty: plain DDS
  std::string vehicle_exe;         // default: formsim-vehicle next to this executable
  std::string coordinator_exe;     // default: formsim-coordinator next to this executable
  std::string order = "coordinator-first";  // coordinator-first | vehicles-first | reverse | random
  std::uint64_t order_seed = 1;    // for --order random
  double start_stagger_s = 0.0;    // pause between two process starts
  double startup_timeout_s = 30.0;
  double loss_timeout_s = 2.0;  // as formsim-coordinator's default
  double heartbeat_period_s = 0.1;
  bool realtime = false;
  double speed = 1.0;
  bool quiet = false;
  // When stdout is not a terminal: a progress line every this many seconds (tick, simulated time,
  // ticks/s, ETA; formsim run --progress-interval; 0: at every report of the coordinator); -q: none.
  double progress_interval_s = 5.0;
  double max_telemetry_gb = sim::kDefaultMaxTelemetryGb;  // passed to every child (formsim run --max-telemetry-gb)
  // Faults (docs/LOCKSTEP.md "Faults"): SIGKILL PROCESS when the run reaches TICK ("vehicle-2@2000",
  // "coordinator@1000": the active coordinator, "standby@500"); restart crashed processes from their
  // journals; a second coordinator that takes over when the active one dies.
  std::vector<std::string> kills;
  bool restart_on_crash = false;
  double restart_grace_s = 5.0;  // the coordinator holds the lockstep this much longer for a restarting vehicle
  bool standby_coordinator = false;
};

// Registers --dds, --domain, --dds-config, --order, ... on the `run` subcommand.
void add_launcher_options(CLI::App& run, LauncherOptions& o);

// Runs `scenario` (loaded from `scenario_path`, seed already applied; seed_override >= 0 is passed
// to every child) into out_dir and returns the summary it wrote to out_dir/summary.json. Throws
// std::runtime_error with a one-line message naming the process that failed.
nlohmann::json run_distributed(const sim::Scenario& scenario, const std::string& scenario_path, long long seed_override,
                               const std::string& out_dir, const LauncherOptions& o, bool show_progress);

}  // namespace formsim::app
