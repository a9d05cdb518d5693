// The node boundary (docs/LOCKSTEP.md): same inputs ⇒ same bits, no shared state (the order in which
// vehicles are ticked within a tick does not matter), plain values that convert exactly, and inputs
// of the wrong tick/order are refused.
#include "sim/node.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>

#include "sim/runner.hpp"
#include "sim/summary.hpp"

namespace formsim::sim {
namespace {

namespace fs = std::filesystem;

// Three vehicles ~100 m apart, chief with the full package, deputies without inertial sensors.
const char* kFormation = R"(
duration_s = 20
[coordinator]
strategy = "converse"
[[vehicle]]
id = 1
[vehicle.thrusters]
mode = "ideal"
[vehicle.estimator]
observations = ["sun", "earth"]
drift = false
initial_error_deg = 0.2
[vehicle.controller]
kind = "mlqr"
actuator = "thrusters"
[[vehicle]]
id = 2
q_body_eci = [0.6923, 0.2217, -0.6740, 0.1320]
formation_offset_m = [100, 0, 0]
[vehicle.sensors]
sun = { enabled = false }
horizon = { enabled = false }
star_tracker = { enabled = false }
gps = { enabled = false }
[vehicle.estimator]
attitude = "relative"
[vehicle.controller]
kind = "mlqr"
actuator = "thrusters"
[[vehicle]]
id = 3
q_body_eci = [-0.3145, 0.0666, 0.6496, 0.6890]
formation_offset_m = [40, 90, -30]
[vehicle.controller]
kind = "mlqr"
actuator = "wheels"
)";

// Per process (ctest runs tests in parallel processes; other builds on the machine may too).
fs::path process_dir() { return fs::path(testing::TempDir()) / ("formsim-node-test-" + std::to_string(::getpid())); }

std::string fresh_dir(const std::string& name) {
  const fs::path p = process_dir() / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

class CleanUp : public testing::Environment {
 public:
  void TearDown() override { fs::remove_all(process_dir()); }
};
const testing::Environment* const kCleanUp = testing::AddGlobalTestEnvironment(new CleanUp);

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Node, SameScenarioAndSeedGiveIdenticalTelemetry) {
  const Scenario sc = parse_scenario(kFormation, "formation.toml");
  const std::string a = fresh_dir("same-a");
  const std::string b = fresh_dir("same-b");
  run_inprocess(sc, a);
  run_inprocess(sc, b);
  EXPECT_EQ(telemetry_sha256(a, sc), telemetry_sha256(b, sc));
  Scenario other = sc;
  other.seed = sc.seed + 1;
  const std::string c = fresh_dir("same-c");
  run_inprocess(other, c);
  EXPECT_NE(telemetry_sha256(a, sc), telemetry_sha256(c, other));
}

TEST(Node, ChiefPairsOnlyChangeTheCoordinatorsPairColumns) {
  // relative_pairs = "chief" determines only the pairs the strategy uses (each vehicle with the
  // chief). Four vehicles: the vehicles' telemetry is the same bytes as with every pair determined,
  // and coordinator.csv keeps exactly the chief's pair columns, with the same values.
  std::string four = std::string(kFormation) + R"(
[[vehicle]]
id = 4
q_body_eci = [-0.6480, -0.5437, -0.4473, 0.2905]
formation_offset_m = [-60, 40, 70]
[vehicle.sensors]
sun = { enabled = false }
horizon = { enabled = false }
star_tracker = { enabled = false }
gps = { enabled = false }
[vehicle.estimator]
attitude = "relative"
[vehicle.controller]
kind = "mlqr"
actuator = "thrusters"
)";
  const Scenario all = parse_scenario(four, "four.toml");
  std::string chief_text = four;
  const std::string strategy = "strategy = \"converse\"";
  chief_text.replace(chief_text.find(strategy), strategy.size(), strategy + "\nrelative_pairs = \"chief\"");
  const Scenario chief = parse_scenario(chief_text, "four.toml");
  ASSERT_EQ(chief.coordinator->config.relative.pairs, coordinator::PairSelection::kWithChief);
  const std::string a = fresh_dir("pairs-all");
  const std::string c = fresh_dir("pairs-chief");
  run_inprocess(all, a);
  run_inprocess(chief, c);
  for (VehicleId id : {1u, 2u, 3u, 4u})
    EXPECT_EQ(file_bytes(vehicle_telemetry_path(a, id)), file_bytes(vehicle_telemetry_path(c, id))) << "vehicle " << id;
  const CsvTable ta = read_csv(coordinator_telemetry_path(a));
  const CsvTable tc = read_csv(coordinator_telemetry_path(c));
  EXPECT_EQ(ta.columns.size() - tc.columns.size(), 3u * 5u);  // pairs 3-2, 4-2, 4-3: 5 columns each
  ASSERT_EQ(ta.rows.size(), tc.rows.size());
  int pair_columns = 0;
  for (const std::string& name : tc.columns) {
    if (name.rfind("rel_", 0) == 0) {
      ++pair_columns;
      EXPECT_NE(name.find("1"), std::string::npos) << name;  // a pair of chief 1
    }
    const std::size_t ia = ta.index(name), ic = tc.index(name);
    for (std::size_t r = 0; r < ta.rows.size(); ++r) {
      const double x = ta.rows[r][ia], y = tc.rows[r][ic];
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << name << " row " << r;
    }
  }
  EXPECT_EQ(pair_columns, 3 * 5);
}

TEST(Node, TickOrderWithinATickDoesNotMatter) {
  // Drive the nodes by hand with the vehicles of each tick in DESCENDING id: Jacobi ordering means
  // no vehicle sees another's output of the same tick, so the files equal the runner's bit for bit.
  const Scenario sc = parse_scenario(kFormation, "formation.toml");
  const std::string ref = fresh_dir("order-ref");
  run_inprocess(sc, ref);
  const std::string dir = fresh_dir("order-rev");
  fs::create_directories(telemetry_dir(dir));
  std::vector<VehicleNode> v;
  for (VehicleId id : {3u, 2u, 1u}) v.emplace_back(sc, id, vehicle_telemetry_path(dir, id));
  CoordinatorNode c(sc, coordinator_telemetry_path(dir));
  std::map<VehicleId, BeaconEmission> beacon;
  for (auto& n : v) beacon[n.id()] = n.initial_beacon();
  CoordinatorTickOutput commands;
  for (std::int64_t k = 0; k < sc.ticks(); ++k) {
    std::map<VehicleId, VehicleTickOutput> out;
    for (auto& n : v) {
      VehicleTickInput in;
      in.tick = k;
      for (const auto& [id, b] : beacon)
        if (id != n.id()) in.beacons.push_back(b);
      for (const auto& cmd : commands.commands)
        if (k > 0 && cmd.vehicle_id == n.id()) {
          in.has_command = true;
          in.command = cmd;
        }
      out[n.id()] = n.tick(k, in);
    }
    CoordinatorTickInput ci;
    ci.tick = k;
    for (const auto& [id, o] : out) ci.reports.push_back(o.report);
    commands = c.tick(k, ci);
    for (const auto& [id, o] : out) beacon[id] = o.beacon;
  }
  for (auto& n : v) n.finish();
  c.finish();
  for (VehicleId id : sc.vehicle_ids())
    EXPECT_EQ(file_bytes(vehicle_telemetry_path(dir, id)), file_bytes(vehicle_telemetry_path(ref, id))) << "vehicle " << id;
  EXPECT_EQ(file_bytes(coordinator_telemetry_path(dir)), file_bytes(coordinator_telemetry_path(ref)));
}

TEST(Node, InputsOfTheWrongTickOrOrderAreRefused) {
  const Scenario sc = parse_scenario(kFormation, "formation.toml");
  VehicleNode n(sc, 2);
  VehicleTickInput in;
  in.tick = 1;
  EXPECT_THROW(n.tick(1, in), std::invalid_argument);  // tick 0 comes first
  in.tick = 0;
  in.beacons = {BeaconEmission{0, 3, {1, 2, 3}}, BeaconEmission{0, 1, {1, 2, 3}}};
  EXPECT_THROW(n.tick(0, in), std::invalid_argument);  // not ascending
  in.beacons = {BeaconEmission{0, 2, {1, 2, 3}}};
  EXPECT_THROW(n.tick(0, in), std::invalid_argument);  // its own beacon
  in.beacons = {BeaconEmission{1, 1, {1, 2, 3}}};
  EXPECT_THROW(n.tick(0, in), std::invalid_argument);  // stamped with another tick
  in.beacons.clear();
  in.has_command = true;
  in.command.tick = 0;
  in.command.vehicle_id = 2;
  EXPECT_THROW(n.tick(0, in), std::invalid_argument);  // a command of tick 0 is consumed at tick 1
  in.has_command = false;
  EXPECT_NO_THROW(n.tick(0, in));
  EXPECT_EQ(n.next_tick(), 1);
  CoordinatorNode c(sc);
  CoordinatorTickInput ci;
  ci.tick = 0;
  VehicleReportValue r;
  r.tick = 1;
  r.vehicle_id = 1;
  ci.reports.push_back(r);
  EXPECT_THROW(c.tick(0, ci), std::invalid_argument);  // report stamped 1 at tick 0
}

TEST(Node, ReportCarriesTheMeasuredLinesOfSight) {
  // The LOS of vehicle 1 to 2 and 3 in its body axes agree with the truth geometry to the focal-plane
  // noise: σ_m = 1e-5 rad per axis near the boresight, up to ~2× off axis; 1e-4 rad is > 5σ.
  const Scenario sc = parse_scenario(kFormation, "formation.toml");
  VehicleNode n1(sc, 1);
  VehicleNode n2(sc, 2);
  VehicleNode n3(sc, 3);
  VehicleTickInput in;
  in.beacons = {n2.initial_beacon(), n3.initial_beacon()};
  const vehicle::DynamicsState x = n1.plant().truth();
  const VehicleTickOutput out = n1.tick(0, in);
  ASSERT_EQ(out.report.los.size(), 2u);
  const vehicle::Mat3 a = vehicle::attitude_matrix(x.q_body_eci);
  for (std::size_t i = 0; i < 2; ++i) {
    const LosValue& l = out.report.los[i];
    EXPECT_EQ(l.observer_id, 1u);
    EXPECT_EQ(l.target_id, i == 0 ? 2u : 3u);
    const BeaconEmission& b = in.beacons[i];
    const vehicle::Vec3 truth = a * (vehicle::Vec3(b.r_eci_m[0], b.r_eci_m[1], b.r_eci_m[2]) - x.r_eci_m).normalized();
    const vehicle::Vec3 u(l.los_observer_body[0], l.los_observer_body[1], l.los_observer_body[2]);
    EXPECT_LT((u - truth).norm(), 1e-4);
  }
  EXPECT_EQ(out.beacon.tick, 1);
  EXPECT_EQ(out.beacon.vehicle_id, 1u);
  EXPECT_TRUE(out.report.has_inertial_attitude);
  const VehicleTickOutput out2 = n2.tick(0, VehicleTickInput{0, {n1.initial_beacon(), n3.initial_beacon()}, false, {}});
  EXPECT_FALSE(out2.report.has_inertial_attitude);  // no inertial sensors, no supplied attitude yet
}

TEST(Node, CommandsSwitchTheEstimatorAndStartAWheelReset) {
  // The coordinator's monitoring commands (§VII "commanding generalized operations such as nulling
  // of reaction wheels speed or forcing change of the estimation algorithm") reach the vehicle.
  const Scenario sc = parse_scenario(kFormation, "formation.toml");
  const std::string dir = fresh_dir("commands");
  VehicleNode n(sc, 3, (fs::path(dir) / "v3.csv").string());
  VehicleTickInput in;
  in.beacons = {BeaconEmission{0, 1, {0, 9.4e6, 0}}, BeaconEmission{0, 2, {100, 9.4e6, 0}}};
  EXPECT_EQ(n.tick(0, in).report.active_estimator, 0);  // MEKF
  in.tick = 1;
  for (auto& b : in.beacons) b.tick = 1;
  in.has_command = true;
  in.command.tick = 0;
  in.command.vehicle_id = 3;
  in.command.q_body_ref = {-0.3145, 0.0666, 0.6496, 0.6890};
  in.command.estimator_change = true;
  in.command.estimator = 1;  // q-method
  in.command.wheel_reset = true;
  EXPECT_EQ(n.tick(1, in).report.active_estimator, 1);
  n.finish();
  const CsvTable t = read_csv((fs::path(dir) / "v3.csv").string());
  EXPECT_EQ(t.rows[0][t.index("controller_mode")], 1.0);  // MLQR with wheels
  EXPECT_EQ(t.rows[1][t.index("controller_mode")], 3.0);  // wheel reset (thrusters hold the attitude)
  EXPECT_EQ(t.rows[1][t.index("estimator")], 1.0);
  EXPECT_EQ(t.rows[1][t.index("target_kind")], 0.0);
}

TEST(Node, AStateThatOverflowsStopsTheRunNamingVehicleAndTick) {
  // 1e300 deg/s is finite and passes the scenario checks; its square is not: the first RK4 step
  // overflows. The node must refuse to go on rather than write NaN telemetry.
  const Scenario sc = parse_scenario(R"(
duration_s = 1
[[vehicle]]
id = 4
w_body_deg_s = [1e300, 0, 0]
)", "overflow.toml");
  try {
    run_inprocess(sc, fresh_dir("overflow"));
    FAIL() << "the run went on with a non-finite state";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle 4: the simulated true state is not finite at tick 1"), std::string::npos)
        << e.what();
  }
}

TEST(Node, ARunRemovesTheOutputsOfAnEarlierRunInItsFolder) {
  // A three-vehicle run, then a one-vehicle run into the same folder: summarize() of the second
  // must not find the first's vehicle-2/3 and coordinator files, and nothing else is touched.
  const std::string dir = fresh_dir("reuse");
  const Scenario three = parse_scenario(kFormation, "formation.toml");
  run_inprocess(three, dir);
  summarize(dir, three, RunInfo{});
  ASSERT_TRUE(fs::exists(coordinator_telemetry_path(dir)));
  ASSERT_TRUE(fs::exists(formation_telemetry_path(dir)));
  { std::ofstream(fs::path(dir) / "notes.txt") << "mine\n"; }
  const Scenario one = parse_scenario("duration_s = 1\n[[vehicle]]\nid = 1\n", "one.toml");
  run_inprocess(one, dir);
  EXPECT_TRUE(fs::exists(vehicle_telemetry_path(dir, 1)));
  EXPECT_FALSE(fs::exists(vehicle_telemetry_path(dir, 2)));
  EXPECT_FALSE(fs::exists(vehicle_telemetry_path(dir, 3)));
  EXPECT_FALSE(fs::exists(coordinator_telemetry_path(dir)));
  EXPECT_FALSE(fs::exists(formation_telemetry_path(dir)));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "notes.txt"));
  EXPECT_EQ(summarize(dir, one, RunInfo{})["steps"], 10);
}

TEST(Node, PlainValuesConvertExactly) {
  coordinator::VehicleCommand c;
  c.vehicle = 3;
  c.kind = coordinator::TargetKind::kAlignWithChief;
  c.frame = coordinator::TargetFrame::kRelative;
  c.q_body_ref = vehicle::Quaternion(0.1, -0.2, 0.3, 0.9273618495495703);
  c.target_valid = true;
  c.reference_vehicle = 1;
  c.relative_source = coordinator::RelativeSource::kLos;
  c.q_body_chief_measured = vehicle::Quaternion(0.5, 0.5, -0.5, 0.5);
  c.attitude_source = coordinator::AttitudeSource::kFromChief;
  c.supplied_attitude_valid = true;
  c.q_supplied_body_eci = vehicle::Quaternion(1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.0);
  c.wheel_reset = true;
  c.estimator_change = true;
  c.estimator = coordinator::EstimatorKind::kTriad;
  const VehicleCommandValue v = to_value(c, 41, "leader following");
  EXPECT_EQ(v.tick, 41);
  const coordinator::VehicleCommand back = to_model(v);
  EXPECT_EQ(back.q_body_ref.coeffs(), c.q_body_ref.coeffs());
  EXPECT_EQ(back.q_supplied_body_eci.coeffs(), c.q_supplied_body_eci.coeffs());
  EXPECT_EQ(back.kind, c.kind);
  EXPECT_EQ(back.frame, c.frame);
  EXPECT_EQ(back.relative_source, c.relative_source);
  EXPECT_EQ(back.attitude_source, c.attitude_source);
  EXPECT_EQ(back.estimator, c.estimator);
  EXPECT_TRUE(back.wheel_reset && back.estimator_change && back.supplied_attitude_valid);
  VehicleCommandValue bad = v;
  bad.kind = 9;
  EXPECT_THROW(to_model(bad), std::invalid_argument);

  VehicleReportValue r;
  r.vehicle_id = 2;
  r.health_flags = kHealthEstimatorDiverged | kHealthLosLost;
  r.los.push_back(LosValue{2, 1, 0.1, -0.2, {0.0, 0.6, 0.8}, {1, 2, 3, 2, 5, 6, 3, 6, 9}});
  const coordinator::VehicleReport m = to_model(r);
  EXPECT_TRUE(m.health.estimator_diverged && m.health.los_lost);
  EXPECT_FALSE(m.health.wheel_saturated || m.health.sensor_fault);
  ASSERT_EQ(m.los.size(), 1u);
  EXPECT_EQ(m.los[0].covariance_observer(1, 2), 6.0);
  EXPECT_EQ(m.los[0].covariance_observer(2, 1), 6.0);
  EXPECT_EQ(m.los[0].u_observer.z(), 0.8);
}

TEST(Node, PairNamesFollowThePaper) {
  const std::vector<PairName> three = formation_pairs({3, 1, 2});
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[0].name, "2-1");
  EXPECT_EQ(three[1].name, "1-3");
  EXPECT_EQ(three[2].name, "3-2");
  EXPECT_EQ(three[1].first, 1u);
  EXPECT_EQ(three[1].second, 3u);
  const std::vector<PairName> four = formation_pairs({1, 2, 3, 4});
  EXPECT_EQ(four.size(), 6u);
  EXPECT_EQ(four.front().name, "2-1");
  EXPECT_EQ(four.back().name, "4-3");
}

TEST(Node, TelemetryRowPerTickAndSummaryFromTheFiles) {
  const Scenario sc = parse_scenario(kFormation, "formation.toml");
  const std::string dir = fresh_dir("summary");
  const RunResult r = run_inprocess(sc, dir);
  EXPECT_EQ(r.steps, 200);
  const CsvTable t = read_csv(vehicle_telemetry_path(dir, 1));
  ASSERT_EQ(t.rows.size(), 200u);
  EXPECT_EQ(t.rows[7][t.index("tick")], 7.0);
  EXPECT_EQ(t.rows[7][t.index("t_s")], 7 * 0.1);
  const nlohmann::json s = summarize(dir, sc, RunInfo{});
  EXPECT_EQ(s["steps"], 200);
  EXPECT_EQ(s["processes"], 1);
  EXPECT_EQ(s["dds"], "none");
  EXPECT_EQ(s["telemetry_sha256"].get<std::string>().size(), 64u);
  ASSERT_TRUE(s.contains("formation"));
  EXPECT_TRUE(s["formation"]["relative_attitude_rms_deg"].contains("3-2"));
  EXPECT_TRUE(fs::exists(formation_telemetry_path(dir)));
  // Deputies 2 (relative estimator) get their attitude from the coordinator from tick 1 on.
  const CsvTable d = read_csv(vehicle_telemetry_path(dir, 2));
  EXPECT_EQ(d.rows[0][d.index("estimate_valid")], 0.0);
  EXPECT_EQ(d.rows[1][d.index("estimate_valid")], 1.0);
}

TEST(Node, FormationSummaryIsThatOfTheWrittenFormationFile) {
  // summarize() derives formation.csv and summarises it without reading it back: its figures must
  // be those of the file as written (numbers read back to the same doubles), to the bit.
  Scenario sc = parse_scenario(kFormation, "formation.toml");
  sc.steady_state_start_s = 5.0;
  const std::string dir = fresh_dir("formation-summary");
  run_inprocess(sc, dir);
  const nlohmann::json s = summarize(dir, sc, RunInfo{});
  const CsvTable f = read_csv(formation_telemetry_path(dir));
  ASSERT_EQ(f.rows.size(), 200u);
  const std::vector<double> t = f.column("t_s");
  for (const PairName& p : formation_pairs(sc.vehicle_ids())) {
    const std::vector<double> e = f.column("relerr_" + p.name + "_deg");
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (t[i] >= 5.0 - 1e-9 && std::isfinite(e[i])) {
        sum += e[i] * e[i];
        ++n;
      }
    }
    ASSERT_GT(n, 0u) << p.name;
    EXPECT_EQ(s["formation"]["relative_attitude_rms_deg"][p.name].get<double>(), std::sqrt(sum / static_cast<double>(n)))
        << p.name;
  }
  EXPECT_EQ(s["formation"]["max_pairwise_angle_initial_deg"].get<double>(), f.column("max_pairwise_angle_deg").front());
  EXPECT_EQ(s["formation"]["max_pairwise_angle_final_deg"].get<double>(), f.column("max_pairwise_angle_deg").back());
  for (VehicleId id : sc.vehicle_ids()) {
    const double last = f.column("target_error_" + std::to_string(id) + "_deg").back();
    const nlohmann::json& v = s["formation"]["target_error_final_deg"][std::to_string(id)];
    if (std::isfinite(last)) {
      EXPECT_EQ(v.get<double>(), last) << id;
    } else {
      EXPECT_TRUE(v.is_null()) << id;
    }
  }
  const CsvTable c = read_csv(coordinator_telemetry_path(dir));
  EXPECT_EQ(s["formation"]["final_phase"].get<int>(), static_cast<int>(c.rows.back()[c.index("phase")]));
  // And write_formation_telemetry on its own writes the same bytes.
  const std::string written = file_bytes(formation_telemetry_path(dir));
  fs::remove(formation_telemetry_path(dir));
  write_formation_telemetry(dir, sc);
  EXPECT_EQ(file_bytes(formation_telemetry_path(dir)), written);
}

}  // namespace
}  // namespace formsim::sim
