#include "sim/runner.hpp"

#include <utility>

#include <chrono>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "sim/node.hpp"

namespace formsim::sim {

std::string telemetry_dir(const std::string& out_dir) { return (std::filesystem::path(out_dir) / "telemetry").string(); }
std::string vehicle_telemetry_path(const std::string& out_dir, VehicleId id) {
  return (std::filesystem::path(telemetry_dir(out_dir)) / ("vehicle-" + std::to_string(id) + ".csv")).string();
}
std::string coordinator_telemetry_path(const std::string& out_dir) {
  return (std::filesystem::path(telemetry_dir(out_dir)) / "coordinator.csv").string();
}
std::string formation_telemetry_path(const std::string& out_dir) {
  return (std::filesystem::path(telemetry_dir(out_dir)) / "formation.csv").string();
}

void remove_run_outputs(const std::string& out_dir) {
  namespace fs = std::filesystem;
  const fs::path out(out_dir);
  std::vector<fs::path> stale;
  std::error_code ec;
  for (const auto& [sub, extension] : {std::pair<const char*, const char*>{"telemetry", ".csv"}, {"stats", ".json"}, {"journal", ".bin"}}) {
    if (!fs::is_directory(out / sub, ec)) continue;
    for (const auto& e : fs::directory_iterator(out / sub, ec))
      if (e.is_regular_file(ec) && e.path().extension() == extension) stale.push_back(e.path());
  }
  if (fs::is_regular_file(out / "summary.json", ec)) stale.push_back(out / "summary.json");
  for (const fs::path& f : stale) {
    fs::remove(f, ec);
    if (ec) throw std::runtime_error(f.string() + ": cannot remove the file of an earlier run (" + ec.message() + ")");
  }
}

RunResult run_inprocess(const Scenario& scenario, const std::string& out_dir, const RunOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(telemetry_dir(out_dir), ec);
  if (ec) throw std::runtime_error(telemetry_dir(out_dir) + ": cannot create the directory (" + ec.message() + ")");
  remove_run_outputs(out_dir);

  std::vector<VehicleNode> vehicles;
  vehicles.reserve(scenario.vehicles.size());
  for (const VehicleSpec& v : scenario.vehicles) vehicles.emplace_back(scenario, v.id, vehicle_telemetry_path(out_dir, v.id));
  std::optional<CoordinatorNode> coordinator;
  if (scenario.coordinator) coordinator.emplace(scenario, coordinator_telemetry_path(out_dir));

  const std::size_t n = vehicles.size();
  std::vector<BeaconEmission> beacons(n);
  for (std::size_t i = 0; i < n; ++i) beacons[i] = vehicles[i].initial_beacon();
  std::vector<VehicleTickInput> inputs(n);
  std::vector<VehicleTickOutput> outputs(n);
  CoordinatorTickOutput commands;  // of the previous tick
  bool have_commands = false;
  CoordinatorTickInput coordinator_input;

  const std::int64_t ticks = scenario.ticks();
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < ticks; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      VehicleTickInput& in = inputs[i];
      in.tick = k;
      in.beacons.clear();
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) in.beacons.push_back(beacons[j]);
      in.has_command = false;
      if (have_commands) {
        for (const VehicleCommandValue& c : commands.commands) {
          if (c.vehicle_id == vehicles[i].id()) {
            in.command = c;
            in.has_command = true;
          }
        }
      }
      outputs[i] = vehicles[i].tick(k, in);
    }
    if (coordinator) {
      coordinator_input.tick = k;
      coordinator_input.reports.clear();
      for (std::size_t i = 0; i < n; ++i) coordinator_input.reports.push_back(outputs[i].report);
      commands = coordinator->tick(k, coordinator_input);
      have_commands = true;
    }
    for (std::size_t i = 0; i < n; ++i) beacons[i] = outputs[i].beacon;
    if (options.progress && options.progress_every > 0 && ((k + 1) % options.progress_every == 0 || k + 1 == ticks))
      options.progress(RunProgress{k + 1, ticks});
  }
  for (VehicleNode& v : vehicles) v.finish();
  if (coordinator) coordinator->finish();
  const auto end = std::chrono::steady_clock::now();
  return RunResult{ticks, std::chrono::duration<double>(end - start).count()};
}

}  // namespace formsim::sim
