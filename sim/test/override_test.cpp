// --set KEY=VALUE (TomlDocument::set, load_scenario with overrides): the value lands where the same
// key in the file would, is validated by the same reader, and errors name "--set" and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::sim {
namespace {

const char* kScenario =
    "duration_s = 10\n"
    "[[vehicle]]\nid = 1\n[vehicle.estimator]\nattitude = \"mekf\"\n"
    "[[vehicle]]\nid = 4\n";

std::string write_scenario() {
  const std::string path = (std::filesystem::path(testing::TempDir()) / "override_test.toml").string();
  std::ofstream(path) << kScenario;
  return path;
}

std::string error_of(const std::vector<ScenarioOverride>& o) {
  try {
    load_scenario(write_scenario(), o);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Override, SetsTopLevelAndVehicleKeysById) {
  const Scenario plain = load_scenario(write_scenario());
  const Scenario sc = load_scenario(write_scenario(), {{"duration_s", "20"},
                                                      {"seed", "7"},
                                                      {"vehicle.4.estimator.attitude", "qmethod"},
                                                      {"vehicle.1.estimator.process_noise", "variable"}});
  EXPECT_EQ(sc.duration_s, 20.0);
  EXPECT_EQ(sc.seed, 7u);
  EXPECT_EQ(sc.vehicle(1).estimator.attitude, AttitudeEstimator::kMekf);
  EXPECT_EQ(sc.vehicle(4).estimator.attitude, AttitudeEstimator::kQMethod);  // table created on the way
  EXPECT_EQ(plain.vehicle(4).estimator.attitude, AttitudeEstimator::kMekf);
  EXPECT_NE(sc.vehicle(1).estimator.mekf.attitude_noise, plain.vehicle(1).estimator.mekf.attitude_noise);
}

TEST(Override, SameAsWritingTheKeyInTheFile) {
  const Scenario in_file = parse_scenario(
      "duration_s = 10\n[[vehicle]]\nid = 1\n[vehicle.estimator]\nattitude = \"mekf\"\nprocess_noise = \"variable\"\n"
      "[[vehicle]]\nid = 4\n",
      "f.toml");
  const Scenario set = load_scenario(write_scenario(), {{"vehicle.1.estimator.process_noise", "\"variable\""}});
  EXPECT_EQ(set.vehicle(1).estimator.mekf.attitude_noise, in_file.vehicle(1).estimator.mekf.attitude_noise);
}

TEST(Override, ErrorsNameSetAndTheKey) {
  EXPECT_EQ(error_of({{"duration_s", "-1"}}), "--set: duration_s: must be > 0, got -1.000000");
  EXPECT_EQ(error_of({{"vehicle.1.estimator.process_noise", "sometimes"}}).rfind("--set: vehicle[0].estimator.process_noise: ", 0), 0u);
  EXPECT_EQ(error_of({{"duraton_s", "5"}}),
            "--set: duraton_s: unknown key (did you mean duration_s? See scenarios/README.md for the format)");
  EXPECT_EQ(error_of({{"vehicle.9.id", "3"}}), "--set: vehicle.9.id: no [[vehicle]] with id = 9");
  EXPECT_EQ(error_of({{"vehicle.estimator.drift", "false"}}).rfind("--set: vehicle.estimator.drift: 'vehicle' is an array", 0), 0u);
  EXPECT_EQ(error_of({{"duration_s.x", "1"}}), "--set: duration_s.x: 'duration_s' is a value, not a table");
  EXPECT_EQ(error_of({{"a..b", "1"}}).rfind("--set: a..b: empty part", 0), 0u);
  EXPECT_EQ(error_of({{"vehicle.1.estimator", "1"}}), "--set: vehicle.1.estimator: is a table; set one of its keys");
}

}  // namespace
}  // namespace formsim::sim
