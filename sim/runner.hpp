#pragma once
// The in-process runner: every node of a scenario in one process, looped per docs/LOCKSTEP.md.
//
//   beacons₀ = every vehicle's initial_beacon()
//   for k = 0 … ticks−1:
//     for each vehicle i, ascending id:   out_i = vehicle_i.tick(k, {beacons_k of the others,
//                                                                   command_i of tick k−1})
//     coordinator (formations only):      commands_k = coordinator.tick(k, {out_i.report, ascending})
//     beacons_{k+1} = {out_i.beacon}
// The vehicles of one tick do not see each other's outputs of that tick (Jacobi ordering), so
// the order of the vehicle loop does not matter; it is ascending id anyway.
//
// Files: OUT/telemetry/vehicle-<id>.csv and, for formations, OUT/telemetry/coordinator.csv. The
// caller summarises them with sim::summarize (sim/summary.hpp), exactly as after a DDS run.
#include <cstdint>
#include <functional>
#include <string>

#include "sim/scenario.hpp"

namespace formsim::sim {

struct RunProgress {
  std::int64_t tick = 0;   // ticks done
  std::int64_t ticks = 0;  // of
};

struct RunOptions {
  // Called every `progress_every` ticks and at the end (e.g. a terminal progress line); may be empty.
  std::function<void(const RunProgress&)> progress;
  std::int64_t progress_every = 100;
};

struct RunResult {
  std::int64_t steps = 0;  // ticks run
  double wall_s = 0.0;     // wall time of the tick loop (runner bookkeeping only; no model reads a clock)
};

// Creates OUT/telemetry/ (and OUT) if needed and removes what an earlier run left there (see
// remove_run_outputs). Throws std::runtime_error on I/O errors.
RunResult run_inprocess(const Scenario& scenario, const std::string& out_dir, const RunOptions& options = {});

// Removes the files a run writes into OUT — telemetry/*.csv, stats/*.json, journal/*.bin, summary.json — so that
// those of an earlier run (e.g. of a vehicle this scenario does not have) cannot be mistaken for
// this run's. Nothing else in OUT is touched. Throws std::runtime_error when a file cannot be removed.
void remove_run_outputs(const std::string& out_dir);

std::string telemetry_dir(const std::string& out_dir);
std::string vehicle_telemetry_path(const std::string& out_dir, VehicleId id);
std::string coordinator_telemetry_path(const std::string& out_dir);
std::string formation_telemetry_path(const std::string& out_dir);

}  // namespace formsim::sim
