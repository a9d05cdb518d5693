#include "sim/output_budget.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/node.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::sim {

namespace {
std::uint64_t file_bound(const std::vector<std::string>& columns, std::uint64_t rows) {
  std::uint64_t header = 0;
  for (const std::string& c : columns) header += c.size() + 1;
  return header + rows * columns.size() * kMaxTelemetryValueBytes;
}
}  // namespace

std::uint64_t telemetry_bytes_upper_bound(const Scenario& scenario) {
  const auto rows = static_cast<std::uint64_t>(scenario.ticks()) + 1;
  std::uint64_t bytes = 0;
  for (const VehicleSpec& v : scenario.vehicles) bytes += file_bound(VehicleNode::telemetry_columns(v), rows);
  if (scenario.coordinator) {
    bytes += file_bound(CoordinatorNode::telemetry_columns(scenario), rows);
    // formation.csv (sim/summary.cpp): t_s, tick, angle and error per pair, the largest angle, and
    // the target error per vehicle.
    const std::size_t pairs = formation_pairs(scenario.vehicle_ids()).size();
    bytes += file_bound(std::vector<std::string>(3 + 2 * pairs + scenario.vehicles.size(), "formation_column_name"), rows);
  }
  return bytes;
}

void check_telemetry_budget(const Scenario& scenario, std::uint64_t runs, double max_gb) {
  const double gb = 1e-9 * static_cast<double>(telemetry_bytes_upper_bound(scenario)) * static_cast<double>(runs);
  if (!(gb <= max_gb)) {
    const std::string times_runs = runs > 1 ? " x " + std::to_string(runs) + " runs" : "";
    char text[320];
    std::snprintf(text, sizeof text,
                  "%lld ticks x %zu vehicles%s could write up to %.3g GB of telemetry; the limit is %.3g GB "
                  "(raise it with --max-telemetry-gb, or lengthen step_s or shorten the run)",
                  static_cast<long long>(scenario.ticks()), scenario.vehicles.size(), times_runs.c_str(), gb, max_gb);
    throw ScenarioError(scenario.file, 0, "duration_s", text);
  }
}

}  // namespace formsim::sim
