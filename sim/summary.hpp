#pragma once
// Summary of a run, computed FROM THE TELEMETRY FILES, so a run in one process and a run over DDS
// are summarised by the same code (the DDS launcher calls summarize() too). The files are read as
// a stream, every file one row at a time in step (sim::CsvReader), and formation.csv is written as
// it is derived: the memory a summary needs does not grow with the run's length.
//
// Per vehicle (from telemetry/vehicle-<id>.csv; "window" = rows with t ≥ steady_state_start_s):
//   attitude_est_error_rms_deg     RMS of att_est_error_deg over the window
//   attitude_est_error_final_deg   its last value
//   attitude_est_settle_time_s     first time after which att_est_error_deg stays < settle threshold
//   pointing_error_rms_deg         RMS of pointing_error_deg (true attitude to target) over the window
//   pointing_error_final_deg
//   settle_time_s                  first time after which pointing_error_deg stays < settle threshold
//                                  (null if it never does; 0 if it always is)
//   rate_est_error_rms_deg_s       RMS of rate_est_error_deg_s over the window
//   gyro_error_rms_deg_s           RMS of the raw gyro error ‖ω_gyro − ω_true‖ over the window
//   bias_est_error_final_rad_s     ‖drift_est − drift_true‖ at the last row (gyro-drift sign: the
//                                  gyro reads ω + d; the MEKF's μ = −d)
//   wheel_speed_max_initial_rpm / wheel_speed_max_final_rpm   largest |wheel speed|, first/last row
//   separations {id}: initial_m, final_m, min_m, max_m, max_deviation_percent (from the initial
//                                  separation), ticks_without_beacon — with orbit telemetry only
// Formations (telemetry/formation.csv, derived by write_formation_telemetry from the vehicle files
// (true attitudes) and coordinator.csv (determined relative attitudes and commands)):
//   relative_attitude_rms_deg {pair}  RMS of the relative-attitude determination error over the window
//   max_pairwise_angle_initial_deg / _final_deg, alignment_time_s (max pairwise true angle stays <
//   alignment threshold), target_error_final_deg {id} (true attitude to the commanded target at the
//   last tick), final_phase (coordinator phase code of the last tick), strategy
// Run: steps, duration_s, wall_s, realtime_factor, ticks_per_s, processes, dds, seed, and
// telemetry_sha256 = SHA-256 of the byte concatenation of vehicle-<id>.csv in ascending id, then
// coordinator.csv (when present). formation.csv and summary.json are derived, so they are not hashed.
// A NaN metric (e.g. no estimate) is written as null.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"

namespace formsim::sim {

struct RunInfo {
  double wall_s = 0.0;
  int processes = 1;
  std::string dds = "none";  // "none" in process; "fastdds", "cyclonedds" or "mixed" over DDS
};

// Writes telemetry/formation.csv (scenarios with a coordinator). Throws std::runtime_error naming
// the file when a telemetry file is missing or malformed.
void write_formation_telemetry(const std::string& out_dir, const Scenario& scenario);

std::string telemetry_sha256(const std::string& out_dir, const Scenario& scenario);

// Derives formation.csv when the scenario has a coordinator, then returns the summary. Does not
// write summary.json (write_summary does).
nlohmann::json summarize(const std::string& out_dir, const Scenario& scenario, const RunInfo& info);
void write_summary(const std::string& out_dir, const nlohmann::json& summary);

// Mean, sample standard deviation, min, 5/50/95/99 % percentiles (linear interpolation, NumPy's
// default), max and the worst seed (largest value) of every numeric metric over several runs'
// summaries (same shape; non-numeric fields, settings and wall-clock figures are skipped; nulls are
// left out of the statistics and counted).
nlohmann::json monte_carlo_statistics(const std::vector<nlohmann::json>& summaries);
// The same as a readable table (one line per metric).
std::string monte_carlo_table(const nlohmann::json& statistics);
// Several statistics in one table (a sweep): under each metric one line per statistics, labelled.
std::string monte_carlo_table(const std::vector<const nlohmann::json*>& statistics, const std::vector<std::string>& labels,
                              const std::string& label_head);

}  // namespace formsim::sim
