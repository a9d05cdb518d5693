#include "sim/telemetry_check.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/node.hpp"
#include "sim/runner.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::sim {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  std::istringstream s(line);
  while (std::getline(s, f, ',')) out.push_back(f);
  return out;
}

// What an error may echo of a file's text: printable ASCII, cut (sim/toml_reader.hpp).
std::string printable(const std::string& text) {
  std::string out = cut_for_message(text, 40);
  for (char& c : out)
    if (c < 0x20 || c > 0x7e) c = '?';
  return out;
}

std::string header_problem(const std::vector<std::string>& got, const std::vector<std::string>& want) {
  for (std::size_t i = 0; i < std::min(got.size(), want.size()); ++i)
    if (got[i] != want[i]) return "column " + std::to_string(i + 1) + " is '" + printable(got[i]) + "', the scenario writes '" + want[i] + "'";
  if (got.size() != want.size())
    return std::to_string(got.size()) + " columns, the scenario writes " + std::to_string(want.size());
  return "";
}

// `exact`: the file must have every tick; otherwise it may stop early (not be longer).
void check_file(const std::string& path, const std::vector<std::string>& columns, std::int64_t ticks, bool exact,
                std::vector<std::string>& problems) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    problems.push_back(path + ": is a directory, not a telemetry file");
    return;
  }
  std::ifstream in(path);
  if (!in) {
    problems.push_back(path + ": cannot open the telemetry file (missing? the scenario writes it)");
    return;
  }
  std::string line;
  if (!std::getline(in, line)) {
    problems.push_back(path + ": empty (no header)");
    return;
  }
  const std::string h = header_problem(split(line), columns);
  if (!h.empty()) {
    problems.push_back(path + ": not this scenario's columns: " + h);
    return;
  }
  std::size_t tick_col = 0;
  while (tick_col < columns.size() && columns[tick_col] != "tick") ++tick_col;
  std::int64_t rows = 0;
  while (std::getline(in, line)) {
    const auto fields = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (fields != columns.size()) {
      problems.push_back(path + ": row " + std::to_string(rows + 1) + " has " + std::to_string(fields) + " fields, the header " +
                         std::to_string(columns.size()) + " (a cut or damaged file)");
      return;
    }
    if (tick_col < columns.size()) {
      std::size_t start = 0;
      for (std::size_t c = 0; c < tick_col && start != std::string::npos; ++c) start = line.find(',', start) + 1;
      char* end = nullptr;
      const double tick = std::strtod(line.c_str() + (start == std::string::npos ? line.size() : start), &end);
      if (tick != static_cast<double>(rows)) {
        problems.push_back(path + ": row " + std::to_string(rows + 1) + " has tick " + std::to_string(static_cast<long long>(tick)) +
                           ", expected " + std::to_string(rows) + " (rows missing, repeated or cut)");
        return;
      }
    }
    ++rows;
  }
  if (rows > ticks || (exact && rows != ticks) || rows == 0)
    problems.push_back(path + ": " + std::to_string(rows) + " rows, the scenario has " + std::to_string(ticks) + " ticks" +
                       (rows < ticks ? " (cut short?)" : ""));
}

}  // namespace

std::vector<std::string> telemetry_problems(const std::string& out_dir, const Scenario& sc) {
  std::vector<std::string> problems;
  const bool formation = sc.coordinator.has_value();
  for (const VehicleSpec& v : sc.vehicles)
    check_file(vehicle_telemetry_path(out_dir, v.id), VehicleNode::telemetry_columns(v), sc.ticks(), !formation, problems);
  if (formation)
    check_file(coordinator_telemetry_path(out_dir), CoordinatorNode::telemetry_columns(sc), sc.ticks(), true, problems);
  return problems;
}

}  // namespace formsim::sim
