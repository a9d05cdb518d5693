// sim::summarize after a distributed run that lost a vehicle: its telemetry file ends early (the
// coordinator declared it lost, the others went on). GIVEN the files of a short formation run with
// vehicle 3's file cut after 50 rows WHEN summarising THEN the summary is made (no throw), steps
// count the full run, formation.csv has a row per coordinator tick, and every angle with vehicle 3
// is NaN from row 50 on while the others' stay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/summary.hpp"
#include "sim/telemetry.hpp"

namespace formsim::sim {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FormationSummary, AVehicleFileThatEndsEarlyIsSummarisedWithoutIt) {
  std::string text = read_file(fs::path(FORMSIM_SOURCE_DIR) / "scenarios" / "formation-converse.toml");
  // 20 s instead of 400 s: the structure of the files is what matters here.
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("duration_s = 400", "duration_s = 20");
  replace("steady_state_start_s = 300", "steady_state_start_s = 10");
  const Scenario sc = parse_scenario(text, "formation-converse-short");
  const fs::path dir = fs::temp_directory_path() / ("formsim-summary-loss-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  run_inprocess(sc, dir.string());

  // Cut vehicle 3 after 50 rows (header + 50), as a vehicle killed at tick 50 leaves it.
  const fs::path v3 = vehicle_telemetry_path(dir.string(), 3);
  std::istringstream lines(read_file(v3));
  std::ofstream cut(v3, std::ios::trunc);
  std::string line;
  for (int i = 0; i <= 50 && std::getline(lines, line); ++i) cut << line << '\n';
  cut.close();

  nlohmann::json s;
  ASSERT_NO_THROW(s = summarize(dir.string(), sc, RunInfo{}));
  EXPECT_EQ(s["steps"].get<std::int64_t>(), sc.ticks());
  const CsvTable f = read_csv(formation_telemetry_path(dir.string()));
  ASSERT_EQ(static_cast<std::int64_t>(f.rows.size()), sc.ticks());
  const std::size_t a21 = f.index("angle_2-1_deg");
  const std::size_t a13 = f.index("angle_1-3_deg");
  const std::size_t a32 = f.index("angle_3-2_deg");
  EXPECT_TRUE(std::isfinite(f.rows[49][a13]));
  for (std::size_t r = 50; r < f.rows.size(); ++r) {
    EXPECT_TRUE(std::isnan(f.rows[r][a13])) << r;
    EXPECT_TRUE(std::isnan(f.rows[r][a32])) << r;
    EXPECT_TRUE(std::isfinite(f.rows[r][a21])) << r;
    // The largest pairwise angle is over the vehicles still there: the angle 2-1, computed with the
    // quaternions in the other order (equal to a few ulps of a few tens of degrees, ~1e-14°: 1e-12°).
    EXPECT_NEAR(f.rows[r][f.index("max_pairwise_angle_deg")], f.rows[r][a21], 1e-12) << r;
  }
  EXPECT_EQ(s["vehicles"]["3"]["pointing_error_final_deg"], read_csv(v3).rows.back()[read_csv(v3).index("pointing_error_deg")]);
  fs::remove_all(dir);
}

TEST(FormationSummary, AVehicleFileLongerThanTheCoordinatorsIsStillAnError) {
  std::string text = read_file(fs::path(FORMSIM_SOURCE_DIR) / "scenarios" / "formation-converse.toml");
  text.replace(text.find("duration_s = 400"), 16, "duration_s = 5");
  text.replace(text.find("steady_state_start_s = 300"), 26, "steady_state_start_s = 1");
  const Scenario sc = parse_scenario(text, "formation-converse-tiny");
  const fs::path dir = fs::temp_directory_path() / ("formsim-summary-long-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  run_inprocess(sc, dir.string());
  const fs::path co = coordinator_telemetry_path(dir.string());
  std::istringstream lines(read_file(co));
  std::ofstream cut(co, std::ios::trunc);
  std::string line;
  for (int i = 0; i <= 10 && std::getline(lines, line); ++i) cut << line << '\n';
  cut.close();
  EXPECT_THROW(summarize(dir.string(), sc, RunInfo{}), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace formsim::sim
