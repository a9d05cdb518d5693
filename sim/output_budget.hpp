#pragma once
// How much telemetry a run may write, decided before the first tick: a run of 1e8 ticks filled the
// disk silently (2 GB in 20 s) before it could fail. The estimate is an upper bound, so a run it lets
// through cannot exceed it.
#include <cstdint>

#include "sim/scenario.hpp"

namespace formsim::sim {

// The longest value a telemetry row holds: the shortest round-trip form of a double is at most 24
// characters ("-2.2250738585072014e-308"), plus its separator.
inline constexpr std::uint64_t kMaxTelemetryValueBytes = 25;
// Default limit of `formsim run` and the processes (--max-telemetry-gb raises it).
inline constexpr double kDefaultMaxTelemetryGb = 2.0;

// Upper bound of the bytes of every telemetry file of one run of `scenario`: header plus one row per
// tick (and the initial row) per vehicle, and the coordinator's file for formations.
std::uint64_t telemetry_bytes_upper_bound(const Scenario& scenario);

// Throws ScenarioError (file, "duration_s") naming the estimate and the flag when `runs` runs of
// `scenario` could write more than `max_gb` gigabytes (1e9 bytes).
void check_telemetry_budget(const Scenario& scenario, std::uint64_t runs, double max_gb);

}  // namespace formsim::sim
