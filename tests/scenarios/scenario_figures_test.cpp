// Santos, §VIII reproduced by the scenarios/*.toml files, run in process (sim::run_inprocess) and
// summarised from their telemetry (sim::summarize) exactly as `formsim run` does.
//
// Criterion for a figure: the measured value is within a factor 2 of the paper's (the brief's
// acceptance band; scenarios/README.md explains every case where we are better). Where one run is
// noisy the statistic is the mean over seeds 1–8 (kSeeds): the per-seed spread of the RMS figures is
// 2–20 % (measured, scenarios/README.md), so the mean of 8 is known to a few percent, far inside
// the factor-2 band. Qualitative claims (A before B, A worse than B) are checked per seed or with a
// paired difference larger than 3 standard errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/summary.hpp"
#include "sim/telemetry.hpp"
#include "vehicle/attitude.hpp"

#ifndef FORMSIM_SCENARIO_DIR
#error "FORMSIM_SCENARIO_DIR must name the scenarios/ folder (set by CMake)"
#endif

namespace formsim::sim {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
constexpr double kDeg = 3.14159265358979323846 / 180.0;
const std::vector<std::uint64_t> kSeeds = {1, 2, 3, 4, 5, 6, 7, 8};

Scenario scenario(const std::string& name) {
  return load_scenario((fs::path(FORMSIM_SCENARIO_DIR) / (name + ".toml")).string());
}

// One directory per test process: ctest runs the tests of this file in parallel processes, and
// other builds on the same machine may run them at the same time.
fs::path process_dir() {
  return fs::path(testing::TempDir()) / ("formsim-scenarios-" + std::to_string(::getpid()));
}

std::string out_dir(const std::string& name, std::uint64_t seed) {
  return (process_dir() / (name + "-seed-" + std::to_string(seed))).string();
}

// Removes this process's runs at exit.
class CleanUp : public testing::Environment {
 public:
  void TearDown() override { fs::remove_all(process_dir()); }
};
const testing::Environment* const kCleanUp = testing::AddGlobalTestEnvironment(new CleanUp);

// Runs (once per process) and summarises one scenario at one seed.
const json& run(const std::string& name, std::uint64_t seed = 1) {
  static std::map<std::string, json> cache;
  const std::string key = name + "#" + std::to_string(seed);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Scenario sc = scenario(name);
  sc.seed = seed;
  const std::string dir = out_dir(name, seed);
  fs::remove_all(dir);
  const RunResult r = run_inprocess(sc, dir);
  RunInfo info;
  info.wall_s = r.wall_s;
  return cache[key] = summarize(dir, sc, info);
}

double metric(const json& s, const std::string& m, const std::string& vehicle = "1") {
  const json& v = s["vehicles"][vehicle][m];
  return v.is_number() ? v.get<double>() : std::nan("");
}

struct Stats {
  double mean = 0.0;
  double sd = 0.0;
  std::vector<double> values;
};

Stats over_seeds(const std::string& name, const std::string& m) {
  Stats s;
  for (std::uint64_t seed : kSeeds) s.values.push_back(metric(run(name, seed), m));
  for (double v : s.values) s.mean += v;
  s.mean /= static_cast<double>(s.values.size());
  for (double v : s.values) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(s.values.size() - 1));
  return s;
}

// The acceptance band of the brief: within a factor 2 of the paper's figure.
void expect_within_factor_two(double measured, double paper, const std::string& what) {
  EXPECT_GT(measured, paper / 2.0) << what << ": measured " << measured << ", paper " << paper;
  EXPECT_LT(measured, paper * 2.0) << what << ": measured " << measured << ", paper " << paper;
}

// ---- the files themselves ----

TEST(ScenarioFiles, EveryScenarioLoads) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(FORMSIM_SCENARIO_DIR)) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_scenario(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 20);
}

TEST(ScenarioFiles, TheAnnotatedExampleOfTheReadmeIsAValidScenario) {
  std::ifstream in(fs::path(FORMSIM_SCENARIO_DIR) / "README.md");
  std::string line;
  std::string toml;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "```toml") {
      inside = true;
    } else if (inside && line == "```") {
      break;
    } else if (inside) {
      toml += line + "\n";
    }
  }
  ASSERT_FALSE(toml.empty());
  const Scenario sc = parse_scenario(toml, "README.md example");
  EXPECT_EQ(sc.name, "pointing-demo");
  EXPECT_EQ(sc.vehicles.at(0).controller.kind, ControllerKind::kMlqr);
  EXPECT_FALSE(sc.vehicles.at(0).plant.sensors.star_tracker);
}

// ---- the paper's stated angles against its quaternions ----

TEST(PaperAngles, StatedAnglesAgainstTheQuaternions) {
  const vehicle::Quaternion q_true = vehicle::Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  // §VIII says the identity start is 72.4° from q̄_true: it is 105.5° (2 acos 0.6051). The
  // mekf-vectors scenario starts from the identity as the paper says (scenarios/README.md).
  EXPECT_NEAR(vehicle::angle_between(q_true, vehicle::Quaternion::identity()) / kDeg, 105.53, 0.01);
  // §VIII manoeuvre from a spin: the paper says 137.3°; the printed quaternions are 137.36° apart.
  // Their four decimals (±5e-5 per component) move cos(θ/2) = q̄_init·q̄_target by ≤ 2e-4, i.e. θ by
  // ≤ 2·2e-4/sin(68.7°) rad = 0.025°: 137.3° is truncated, not rounded (137.4°).
  const Scenario spin = scenario("manoeuvre-spinning");
  EXPECT_NEAR(vehicle::angle_between(spin.vehicles[0].plant.initial_state.q_body_eci,
                                     spin.vehicles[0].targets[0].q_target_eci) / kDeg, 137.36, 0.025);
  EXPECT_NEAR(spin.vehicles[0].plant.initial_state.w_body_rad_s.norm() / kDeg, 5.0, 0.005);  // "5°/s"
  // Rates: 2°/s (ekf-rate), 20°/s (mekf-drift-spinning), 10°/s (fast Q) to the printed digits.
  EXPECT_NEAR(scenario("ekf-rate").vehicles[0].plant.initial_state.w_body_rad_s.norm() / kDeg, 2.0, 0.005);
  EXPECT_NEAR(scenario("mekf-drift-spinning").vehicles[0].plant.initial_state.w_body_rad_s.norm() / kDeg, 20.0, 0.01);
  EXPECT_NEAR(scenario("mekf-fast-variable-q").vehicles[0].plant.initial_state.w_body_rad_s.norm() / kDeg, 10.0, 0.01);
  // Manoeuvre targets the paper leaves out are the stated angle from q̄_init (to rounding).
  const auto offset = [](const std::string& n) {
    const Scenario s = scenario(n);
    return vehicle::angle_between(s.vehicles[0].plant.initial_state.q_body_eci, s.vehicles[0].targets[0].q_target_eci) / kDeg;
  };
  EXPECT_NEAR(offset("manoeuvre-small-wheels"), 5.0, 1e-9);
  EXPECT_NEAR(offset("manoeuvre-large"), 120.0, 1e-9);
  EXPECT_NEAR(offset("pointing-wheels-vectors"), 10.0, 1e-9);
}

// ---- estimation ----

TEST(Figures, QMethodObserverRms) {
  const Stats s = over_seeds("observer-qmethod", "attitude_est_error_rms_deg");
  expect_within_factor_two(s.mean, 0.2025, "q-method RMS (deg)");
}

TEST(Figures, RateEkfBeatsTheGyro) {
  // Fig. 4: the EKF's rate error is well below the raw gyro's (measured ≈ 0.22×); half is a clear margin.
  for (std::uint64_t seed : {1, 2, 3}) {
    const json& s = run("ekf-rate", seed);
    EXPECT_LT(metric(s, "rate_est_error_rms_deg_s"), 0.5 * metric(s, "gyro_error_rms_deg_s")) << "seed " << seed;
  }
}

TEST(Figures, MekfVectorsConvergeWithinFiveSeconds) {
  // §VIII: from the identity start the error is under 0.1° in less than 5 s (every seed).
  for (std::uint64_t seed : kSeeds) EXPECT_LE(metric(run("mekf-vectors", seed), "attitude_est_settle_time_s"), 5.0) << seed;
  // Steady-state RMS: paper 0.0274°; ours is lower (README: in steady state the filter has
  // forgotten its start, so the cold start must give the good start's RMS, checked next).
  const Stats cold = over_seeds("mekf-vectors", "attitude_est_error_rms_deg");
  EXPECT_LT(cold.mean, 2.0 * 0.0274);
  const Stats good = over_seeds("mekf-vectors-good-init", "attitude_est_error_rms_deg");
  // Same seeds ⇒ same sensor noise; only the start differs, whose effect is gone after 50 s:
  // the means agree to 10 % (measured 0.2 %).
  EXPECT_NEAR(cold.mean / good.mean, 1.0, 0.1);
}

TEST(Figures, MekfVectorsFromAGoodStart) {
  expect_within_factor_two(over_seeds("mekf-vectors-good-init", "attitude_est_error_rms_deg").mean, 0.0094,
                           "MEKF Sun+Earth, 0.2° start (deg)");
}

TEST(Figures, MekfStarTracker) {
  expect_within_factor_two(over_seeds("mekf-startracker", "attitude_est_error_rms_deg").mean, 0.0024, "MEKF star tracker (deg)");
}

TEST(Figures, VariableProcessNoiseBeatsConstantAtTenDegreesPerSecond) {
  const Stats constant = over_seeds("mekf-fast-constant-q", "attitude_est_error_rms_deg");
  const Stats variable = over_seeds("mekf-fast-variable-q", "attitude_est_error_rms_deg");
  expect_within_factor_two(constant.mean, 0.0393, "10°/s, constant Q (deg)");
  expect_within_factor_two(variable.mean, 0.0289, "10°/s, variable Q (deg)");
  // Paired over the same seeds: the mean improvement exceeds 3 standard errors of the difference.
  std::vector<double> d;
  for (std::size_t i = 0; i < kSeeds.size(); ++i) d.push_back(constant.values[i] - variable.values[i]);
  double mean = 0.0;
  for (double x : d) mean += x;
  mean /= static_cast<double>(d.size());
  double sd = 0.0;
  for (double x : d) sd += (x - mean) * (x - mean);
  sd = std::sqrt(sd / static_cast<double>(d.size() - 1));
  EXPECT_GT(mean, 3.0 * sd / std::sqrt(static_cast<double>(d.size()))) << "constant − variable: mean " << mean << ", sd " << sd;
}

TEST(Figures, DriftEstimationConvergesAndNotEstimatingItIsClearlyWorse) {
  const double drift = std::sqrt(1e-10 + 4e-10 + 49e-10);  // ‖μ_const‖ = 7.35e-5 rad/s
  for (std::uint64_t seed : kSeeds) {
    // Converged: the final drift error is below 5 % of the drift (measured 0.2–0.8 %; the filter
    // starts with the drift unknown to σ = 1e-4 rad/s per axis, i.e. larger than the drift itself).
    EXPECT_LT(metric(run("mekf-drift", seed), "bias_est_error_final_rad_s"), 0.05 * drift) << "seed " << seed;
    // Turning at 20°/s it converges more slowly (§VIII): below 10 % after 600 s (measured 1–5 %).
    EXPECT_LT(metric(run("mekf-drift-spinning", seed), "bias_est_error_final_rad_s"), 0.10 * drift) << "seed " << seed;
  }
  // Fig. 9: "the error penalty for not estimating the drift is significant" — at least 5× the RMS
  // (measured ≈ 20×: an uncorrected 7e-5 rad/s drift against Sun/Earth updates of σ ≈ 0.1°).
  const Stats with = over_seeds("mekf-drift", "attitude_est_error_rms_deg");
  const Stats without = over_seeds("mekf-no-drift-estimate", "attitude_est_error_rms_deg");
  EXPECT_GT(without.mean, 5.0 * with.mean) << "with " << with.mean << "°, without " << without.mean << "°";
}

// ---- control ----

TEST(Figures, ThrustersFinishTheSmallManoeuvreBeforeTheWheels) {
  // Fig. 10: per seed, the thrusters settle (pointing < 0.1° for good) in less than half the wheels'
  // time (the LQR weights give a pole ratio ≈ 3.7, vehicle/controller.hpp; measured 17 s vs 58 s).
  for (std::uint64_t seed : {1, 2, 3}) {
    const double thr = metric(run("manoeuvre-small-thrusters", seed), "settle_time_s");
    const double whl = metric(run("manoeuvre-small-wheels", seed), "settle_time_s");
    ASSERT_TRUE(std::isfinite(thr) && std::isfinite(whl)) << "seed " << seed;
    EXPECT_LT(2.0 * thr, whl) << "seed " << seed << ": thrusters " << thr << " s, wheels " << whl << " s";
  }
}

TEST(Figures, LargeAndSpinningManoeuvresReachTheTarget) {
  // Figs. 11–12: the supervisor steps 10° at a time; the vehicle ends within the settle threshold
  // (0.1°) of the target and stays there (settle time finite, before the steady-state window).
  for (const char* name : {"manoeuvre-large", "manoeuvre-spinning"}) {
    const json& s = run(name);
    const Scenario sc = scenario(name);
    EXPECT_LT(metric(s, "pointing_error_final_deg"), 0.1) << name;
    EXPECT_LT(metric(s, "settle_time_s"), sc.steady_state_start_s) << name;
  }
}

TEST(Figures, Table4PointingWithNonIdealActuators) {
  expect_within_factor_two(over_seeds("pointing-wheels-vectors", "pointing_error_rms_deg").mean, 0.0079, "wheels, vectors");
  expect_within_factor_two(over_seeds("pointing-wheels-startracker", "pointing_error_rms_deg").mean, 0.0024, "wheels, star tracker");
  expect_within_factor_two(over_seeds("pointing-thrusters-vectors", "pointing_error_rms_deg").mean, 0.0696, "thrusters, vectors");
  expect_within_factor_two(over_seeds("pointing-thrusters-startracker", "pointing_error_rms_deg").mean, 0.0779,
                           "thrusters, star tracker");
  // "The impulsive response of the thrusters is evident whereas reaction wheels render a more
  // controlled mechanism": wheels point better than pulsed thrusters with either sensor.
  EXPECT_LT(metric(run("pointing-wheels-vectors"), "pointing_error_rms_deg"),
            metric(run("pointing-thrusters-vectors"), "pointing_error_rms_deg"));
}

TEST(Figures, WheelResetDampsFifteenHundredRpmWhileHoldingAttitude) {
  const Scenario sc = scenario("wheel-reset");
  run("wheel-reset");
  const CsvTable t = read_csv(vehicle_telemetry_path(out_dir("wheel-reset", 1), 1));
  const std::size_t at40 = 400;  // tick of t = 40 s = τ
  ASSERT_NEAR(t.rows[at40][t.index("t_s")], 40.0, 1e-9);
  for (int w = 1; w <= 3; ++w) {
    const std::size_t c = t.index("wheel_speed_rpm_" + std::to_string(w));
    // Starts at 1500 rpm (to the round trip rpm → rad/s → rpm, a few ulp).
    EXPECT_NEAR(t.rows.front()[c], 1500.0, 1e-9) << "wheel " << w;
    // Pole at −1/40 s⁻¹ (§V): after τ the speed is 1500/e. 2 % allows the induction motor's
    // friction and dead zone against the ideal first-order decay (measured 0.3 %).
    EXPECT_NEAR(t.rows[at40][c] / (1500.0 / std::exp(1.0)), 1.0, 0.02) << "wheel " << w;
  }
  const json& s = run("wheel-reset");
  // After 300 s = 7.5 τ an exponential leaves 1500 e^−7.5 = 0.83 rpm; 5 rpm bounds "damped".
  EXPECT_LT(s["vehicles"]["1"]["wheel_speed_max_final_rpm"].get<double>(), 5.0);
  // Meanwhile the thrusters drive the attitude to the target 2° away and hold it.
  EXPECT_LT(metric(s, "pointing_error_final_deg"), sc.settle_threshold_rad / kDeg);
  EXPECT_LT(metric(s, "settle_time_s"), sc.steady_state_start_s);
}

// ---- formation ----

TEST(Figures, ConverseStrategyAlignsTheGroup) {
  const json& s = run("formation-converse");
  const json& f = s["formation"];
  EXPECT_GT(f["max_pairwise_angle_initial_deg"].get<double>(), 100.0);  // the §VIII set starts far apart
  EXPECT_LT(f["max_pairwise_angle_final_deg"].get<double>(), 0.1);       // aligned to the settle threshold
  EXPECT_EQ(f["final_phase"].get<int>(), 4);                              // switched to the average attitude
  EXPECT_TRUE(f["alignment_time_s"].is_number());
  // Relative attitude determination (FAMD + TRIAD on the beacons): §VIII σ21 = σ13 = 0.0015°, σ32 = 0.0014°
  // (for its own formation geometry, which the paper does not print; ours is a ~100 m triangle).
  expect_within_factor_two(f["relative_attitude_rms_deg"]["2-1"].get<double>(), 0.0015, "σ21");
  expect_within_factor_two(f["relative_attitude_rms_deg"]["1-3"].get<double>(), 0.0015, "σ13");
  expect_within_factor_two(f["relative_attitude_rms_deg"]["3-2"].get<double>(), 0.0014, "σ32");
}

TEST(Figures, FormationOneOrbitHoldsTheTriangleForAWholeOrbit) {
  // Issue 12 acceptance: three vehicles on bounded relative orbits (formation-one-orbit.toml) for
  // 9 100 s, more than one period (8 625 s) of the §VIII orbit. Separations within ±10 % of their
  // initial values (the two-body relative orbit closes; e = 0.034 distorts it by ≈ 5 %), every
  // vehicle sees both beacons at every tick, the geometry watch never warns, the relative-attitude
  // RMS within 2× of §VIII's 0.0015°, final largest pairwise angle < 0.05°.
  const json& s = run("formation-one-orbit");
  for (const char* v : {"1", "2", "3"}) {
    const json& seps = s["vehicles"][v]["separations"];
    ASSERT_EQ(seps.size(), 2u) << v;
    for (const auto& [other, d] : seps.items()) {
      EXPECT_LT(d["max_deviation_percent"].get<double>(), 10.0) << v << "-" << other;
      EXPECT_EQ(d["ticks_without_beacon"].get<int>(), 0) << v << "-" << other;
    }
  }
  const json& f = s["formation"];
  EXPECT_LT(f["max_pairwise_angle_final_deg"].get<double>(), 0.05);
  expect_within_factor_two(f["relative_attitude_rms_deg"]["2-1"].get<double>(), 0.0015, "σ21");
  expect_within_factor_two(f["relative_attitude_rms_deg"]["1-3"].get<double>(), 0.0015, "σ13");
  expect_within_factor_two(f["relative_attitude_rms_deg"]["3-2"].get<double>(), 0.0014, "σ32");
  const CsvTable c = read_csv((fs::path(out_dir("formation-one-orbit", 1)) / "telemetry" / "coordinator.csv").string());
  for (double d : c.column("geometry_degraded")) ASSERT_EQ(d, 0.0);
  for (double n : c.column("geometry_valid_pairs")) ASSERT_EQ(n, 3.0);
  double smallest = 90.0;
  for (double a : c.column("geometry_min_angle_deg")) smallest = std::min(smallest, a);
  EXPECT_GT(smallest, 50.0);  // an equilateral triangle distorted by the eccentricity (57.5° seen)
}

TEST(Figures, FormationOneOrbitReportsTheDriftJ2AddsToItsSeparations) {
  // The J2 drift report (summary separations.*.drift_m_per_orbit: the change of a separation over
  // whole orbital periods, per period). In two-body the energy-matched relative orbits close, so
  // it is zero up to sampling d(nT) at the nearest tick: half a step times the separation's rate
  // (< 0.05 s × 0.08 m/s = 4 mm). With `j2 = true` on every vehicle (as `--set` does) the physics
  // adds a drift the report must show above that bound (seed 1: −6.2, +7.1 and −0.3 cm per orbit
  // for 1-2, 1-3, 2-3). The size is not checked against a differential-J2 closed form here.
  const json& two_body = run("formation-one-orbit");
  for (const char* v : {"1", "2", "3"})
    for (const auto& [other, d] : two_body["vehicles"][v]["separations"].items())
      EXPECT_LT(std::abs(d["drift_m_per_orbit"].get<double>()), 4e-3) << v << "-" << other;
  const Scenario j2 = load_scenario((fs::path(FORMSIM_SCENARIO_DIR) / "formation-one-orbit.toml").string(),
                                    {{"vehicle.1.j2", "true"}, {"vehicle.2.j2", "true"}, {"vehicle.3.j2", "true"}});
  const std::string dir = out_dir("formation-one-orbit-j2", 1);
  fs::remove_all(dir);
  run_inprocess(j2, dir);
  const json s = summarize(dir, j2, RunInfo{});
  double largest = 0.0;
  for (const char* v : {"1", "2", "3"})
    for (const auto& [other, d] : s["vehicles"][v]["separations"].items())
      largest = std::max(largest, std::abs(d["drift_m_per_orbit"].get<double>()));
  RecordProperty("j2_largest_drift_m_per_orbit", std::to_string(largest));
  EXPECT_GT(largest, 5.0 * 4e-3);
}

TEST(Figures, StarTrackerBlindedExactlyInsideItsConesAndTheMekfRidesThrough) {
  // mekf-startracker-blinded.toml: the boresight sweeps through the Sun at 0.5°/s. The reading is
  // invalid exactly on the ticks whose true angle is inside a cone (30° Sun, 20° Earth limb, 10°
  // Moon): 120 s = 1200 ticks around t = 180 s. The MEKF keeps the gyro, Sun and Earth: its error
  // RMS over the blind interval stays within 1.5× of the RMS before it (0.0034° both, seed 1).
  run("mekf-startracker-blinded");
  const CsvTable t = read_csv((fs::path(out_dir("mekf-startracker-blinded", 1)) / "telemetry" / "vehicle-1.csv").string());
  const std::vector<double> time = t.column("t_s"), valid = t.column("star_tracker_valid"), err = t.column("att_est_error_deg");
  const std::vector<double> sun = t.column("st_sun_angle_deg"), earth = t.column("st_earth_limb_angle_deg"),
                            moon = t.column("st_moon_angle_deg");
  int blind = 0;
  double before = 0.0, during = 0.0;
  int n_before = 0, n_during = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const bool inside = sun[i] < 30.0 || earth[i] < 20.0 || moon[i] < 10.0;
    ASSERT_EQ(valid[i], inside ? 0.0 : 1.0) << "t = " << time[i];
    blind += inside ? 1 : 0;
    if (inside) {
      during += err[i] * err[i];
      ++n_during;
    } else if (time[i] >= 50.0 && time[i] < 120.0) {
      before += err[i] * err[i];
      ++n_before;
    }
  }
  EXPECT_EQ(blind, 1200);
  ASSERT_GT(n_before, 0);
  EXPECT_LT(std::sqrt(during / n_during), 1.5 * std::sqrt(before / n_before));
}

TEST(Figures, DisturbanceTorquesAt500KmHaveTheOrderOfMagnitudeOfSmad) {
  // pointing-disturbances-leo.toml, one orbit at 500 km. Reference: Wertz & Larson, "Space Mission
  // Analysis and Design" (3rd ed.), §11.1 Table 11-9, the worst-case estimates of a single surface:
  //   SRP        T_s = Φ/c A_s (1 + q) cos i · L      (Φ = 1367 W/m², q = ρ_s + ρ_d, cos i = 1)
  //   drag       T_a = ½ ρ C_D A V² · L               (V the circular speed, ρ at 500 km)
  //   magnetic   T_m = D · 2M/R³                      (M = 7.8e15 T·m³, the field at the pole)
  // with the scenario's largest face A = 0.8 m², the lever L = |(0, 0.05, 0.05)| m (the offset of
  // the panels' centre) and |D| = 0.1·√3 A·m². ρ(500 km) = 6.967e-13 kg/m³ (Vallado Table 8-4,
  // the model's own: its tests are against that table). Order of magnitude: the largest torque of
  // the run must lie within a factor 3 of the estimate (half a decade): the six panels project up
  // to 1.55× the largest face, the incidence and the field vary along the orbit. Seed 1, one run:
  // SRP 3.2e-7 (estimate 3.4e-7), drag 3.1e-6 (2.5e-6), dipole 7.3e-6 (8.3e-6) N·m.
  run("pointing-disturbances-leo");
  const CsvTable t = read_csv((fs::path(out_dir("pointing-disturbances-leo", 1)) / "telemetry" / "vehicle-1.csv").string());
  const std::vector<double> srp = t.column("srp_torque_nm"), drag = t.column("drag_torque_nm"),
                            dipole = t.column("dipole_torque_nm"), sun = t.column("sun_valid");
  const double lever = std::sqrt(0.05 * 0.05 + 0.05 * 0.05), r = 6378137.0 + 500e3;
  const double v = std::sqrt(3.986004418e14 / r);
  const double srp_smad = 1367.0 / 299792458.0 * 0.8 * (1.0 + 0.3) * lever;
  const double drag_smad = 0.5 * 6.967e-13 * 2.2 * 0.8 * v * v * lever;
  const double dipole_smad = 0.1 * std::sqrt(3.0) * 2.0 * 7.8e15 / (r * r * r);
  const auto peak = [](const std::vector<double>& x) { return *std::max_element(x.begin(), x.end()); };
  for (const auto& [name, sim, smad] : {std::tuple<const char*, double, double>{"srp", peak(srp), srp_smad},
                                        {"drag", peak(drag), drag_smad},
                                        {"dipole", peak(dipole), dipole_smad}}) {
    EXPECT_GT(sim, smad / 3.0) << name << ": " << sim << " N·m, SMAD " << smad;
    EXPECT_LT(sim, smad * 3.0) << name << ": " << sim << " N·m, SMAD " << smad;
  }
  // Eclipse-gated: SRP is zero on some ticks (the umbra of this orbit), and only where the Sun
  // sensor is dark too (its threshold is half the disk: the penumbra counts as dark for it).
  int umbra = 0;
  for (std::size_t i = 0; i < srp.size(); ++i) {
    if (srp[i] == 0.0) {
      ++umbra;
      EXPECT_EQ(sun[i], 0.0) << "tick " << i;
    }
  }
  EXPECT_GT(umbra, 0);
  // The controller holds the attitude under the disturbances (wheel-only pointing, Table 4 scale).
  EXPECT_LT(metric(run("pointing-disturbances-leo"), "pointing_error_rms_deg"), 0.01);
}

// |ω| of each telemetry row, deg/s.
std::vector<double> true_rate_deg_s(const CsvTable& t) {
  const std::vector<double> x = t.column("w_true_x_rad_s"), y = t.column("w_true_y_rad_s"), z = t.column("w_true_z_rad_s");
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = std::sqrt(x[i] * x[i] + y[i] * y[i] + z[i] * z[i]) / kDeg;
  return r;
}

TEST(Figures, BDotDetumblesFromFiveDegreesPerSecondBelowATenthAndSaysWhen) {
  // detumble-bdot.toml (issue 12): 5°/s about a random axis, 10 A·m² magnetorquers, gyro-aided
  // B-dot, two orbits at 500 km. The summary's detumble time is the first time from which the true
  // rate stays below 0.1°/s to the end: checked here against the telemetry row by row, and the
  // rate must stay there for at least the last 10 minutes (not a pass through on the last tick).
  // Seed 1: 6013.7 s, final rate 0.0093°/s.
  const json& s = run("detumble-bdot");
  const Scenario sc = scenario("detumble-bdot");
  const CsvTable t = read_csv((fs::path(out_dir("detumble-bdot", 1)) / "telemetry" / "vehicle-1.csv").string());
  const std::vector<double> time = t.column("t_s"), rate = true_rate_deg_s(t);
  EXPECT_NEAR(rate.front(), 5.0, 1e-3);
  ASSERT_TRUE(s["vehicles"]["1"]["detumble_time_s"].is_number());
  const double detumbled = metric(s, "detumble_time_s");
  RecordProperty("detumble_time_s", std::to_string(detumbled));
  EXPECT_LT(detumbled, sc.duration_s - 600.0);
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] >= detumbled) {
      ASSERT_LT(rate[i], 0.1) << "t = " << time[i];
    } else if (i + 1 < time.size() && time[i + 1] >= detumbled) {
      EXPECT_GE(rate[i], 0.1) << "the tick before the detumble time";
    }
  }
  EXPECT_LT(metric(s, "rate_final_deg_s"), 0.1);
}

TEST(Figures, MagnetorquersKeepTheWheelsBelowHalfTheirLimitForThreeOrbitsAtTheWheelOnlyPointing) {
  // momentum-magnetorquers.toml (issue 12): a constant (3.5, −2, 1.5)e-4 N·m body torque at 500 km,
  // MLQR on the wheels. Wheel-only (the same file with vehicle.1.magnetorquers.enabled = false, as
  // `--set` does) the wheels absorb it all and the x wheel reaches its 1500 rpm limit within the
  // run. With the cross-product law the largest wheel speed over the whole run (3.2 orbits) must
  // stay below 50 % of the limit, and the pointing RMS (summary window, 300 s to the end) within 2×
  // the wheel-only figure, measured over the part of the wheel-only run where the wheels still hold
  // (300 s to 3 orbits, before the saturation; the whole wheel-only run is far worse, 0.97°).
  // Seed 1: largest wheel speed 126.9 rpm (8.5 %); pointing RMS 0.108° with magnetorquers, 0.134° wheel-only
  // (whose wheels pass 750 rpm at 8669 s and 95 % of the limit at 16 483 s).
  const Scenario sc = scenario("momentum-magnetorquers");
  const double orbit_s = 5677.0, limit_rpm = sc.vehicles.front().plant.dynamics.wheel.synchronous_speed_rad_s / (3.14159265358979323846 / 30.0);
  ASSERT_GE(sc.duration_s, 3.0 * orbit_s);
  const json& with = run("momentum-magnetorquers");
  const double max_rpm = metric(with, "wheel_speed_max_rpm");
  RecordProperty("wheel_speed_max_rpm", std::to_string(max_rpm));
  EXPECT_LT(max_rpm, 0.5 * limit_rpm);

  const Scenario wheel_only = load_scenario((fs::path(FORMSIM_SCENARIO_DIR) / "momentum-magnetorquers.toml").string(),
                                            {{"vehicle.1.magnetorquers.enabled", "false"}});
  ASSERT_FALSE(wheel_only.vehicles.front().plant.magnetorquers);
  const std::string dir = out_dir("momentum-wheel-only", 1);
  fs::remove_all(dir);
  run_inprocess(wheel_only, dir);
  const CsvTable t = read_csv((fs::path(dir) / "telemetry" / "vehicle-1.csv").string());
  const std::vector<double> time = t.column("t_s"), point = t.column("pointing_error_deg");
  double wheel_only_max = 0.0;
  for (int i = 1; i <= 3; ++i)
    for (double v : t.column("wheel_speed_rpm_" + std::to_string(i))) wheel_only_max = std::max(wheel_only_max, std::abs(v));
  EXPECT_GT(wheel_only_max, 0.95 * limit_rpm) << "the disturbance must saturate the wheels within the run";
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] < sc.steady_state_start_s || time[i] >= 3.0 * orbit_s) continue;
    sum += point[i] * point[i];
    ++n;
  }
  ASSERT_GT(n, 0);
  const double wheel_only_rms = std::sqrt(sum / n);
  RecordProperty("pointing_rms_wheel_only_deg", std::to_string(wheel_only_rms));
  RecordProperty("pointing_rms_magnetorquers_deg", std::to_string(metric(with, "pointing_error_rms_deg")));
  EXPECT_LE(metric(with, "pointing_error_rms_deg"), 2.0 * wheel_only_rms);
}

TEST(Figures, ConverseIsTheFastestStrategyThenIndependentThenLeaderAndChiefFirst) {
  // §VIII (Figs. 16-18): the converse strategy aligns the group first; the strategies that make the
  // deputies wait for or follow the chief are the slowest. Paired per seed: formation-converse.toml
  // with only the strategy changed (600 s, long enough for every strategy to align), seeds 1-3.
  for (std::uint64_t seed : {1, 2, 3}) {
    std::map<coordinator::Strategy, double> aligned_s;
    for (coordinator::Strategy st : {coordinator::Strategy::kIndependent, coordinator::Strategy::kLeaderFollowing,
                                     coordinator::Strategy::kChiefFirst, coordinator::Strategy::kConverse}) {
      Scenario sc = scenario("formation-converse");
      ASSERT_TRUE(sc.coordinator.has_value());
      sc.coordinator->config.strategy = st;
      sc.duration_s = 600.0;
      sc.seed = seed;
      std::string name = coordinator::to_string(st);  // "leader following" -> "leader_following"
      std::replace(name.begin(), name.end(), ' ', '_');
      const std::string dir = out_dir("strategy-" + name, seed);
      fs::remove_all(dir);
      run_inprocess(sc, dir);
      const json f = summarize(dir, sc, RunInfo{})["formation"];
      ASSERT_TRUE(f["alignment_time_s"].is_number()) << coordinator::to_string(st) << " never aligned, seed " << seed;
      aligned_s[st] = f["alignment_time_s"].get<double>();
      RecordProperty("aligned_s_" + name + "_seed_" + std::to_string(seed), std::to_string(aligned_s[st]));
    }
    const double converse = aligned_s[coordinator::Strategy::kConverse];
    const double independent = aligned_s[coordinator::Strategy::kIndependent];
    EXPECT_LT(converse, independent) << "seed " << seed;
    EXPECT_LT(independent, aligned_s[coordinator::Strategy::kLeaderFollowing]) << "seed " << seed;
    EXPECT_LT(independent, aligned_s[coordinator::Strategy::kChiefFirst]) << "seed " << seed;
  }
}

// ---- the MEKF's logged covariance (att_sigma_*, drift_sigma_*) ----

// a of the MEKF's error definition, q̄_true = δq̄(a) ⊗ q̄_est with δq̄(a) = [a/2, 1]/‖·‖ (body axes,
// rad): a = 2 δq̄_v / δq̄₄, δq̄ = q̄_true ⊗ q̄_est⁻¹.
vehicle::Vec3 attitude_error(const CsvTable& t, std::size_t row) {
  const auto q = [&](const std::string& p) {
    const auto& r = t.rows[row];
    return vehicle::Quaternion(r[t.index(p + "1")], r[t.index(p + "2")], r[t.index(p + "3")], r[t.index(p + "4")]);
  };
  const vehicle::Quaternion d = vehicle::compose(q("q_true_"), vehicle::inverse(q("q_est_")));
  return 2.0 * vehicle::Vec3(d[0], d[1], d[2]) / d[3];
}

TEST(Figures, MekfErrorsLieInsideTheirLoggedThreeSigma) {
  // GIVEN mekf-vectors (Sun + Earth MEKF) at 16 seeds, rows of the steady-state window (t ≥ 50 s)
  // WHEN each axis of the true estimation error a is divided by the logged σ of that axis
  // THEN (1) at least 99 % of |a_i| are ≤ 3σ_i: a consistent Gaussian error gives 99.73 %, a σ
  //      too small by 2× only 86.6 %; the rows of one run are strongly correlated (the per-seed mean
  //      of z² spreads 0.1–1.5), so the 16 runs hold some hundreds of independent samples and the
  //      share's standard error near p = 0.27 % is ≈ 0.25 %: 99 % is 3 standard errors below;
  //  (2) the mean of z² = (a_i/σ_i)² (NEES per degree of freedom, 1 for a consistent filter) lies
  //      in [0.25, 2], i.e. σ right within a factor 2 / √2. The filter runs with the paper's
  //      constant R and Q, not the sensors' true noise, so exact consistency is not expected
  //      (measured 0.55: slightly conservative); a wrong axis frame, degrees for radians (57×) or a
  //      variance for a σ (~1000× at σ ≈ 1e-3 rad) would be far outside.
  std::size_t inside = 0, n = 0;
  double z2 = 0.0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    run("mekf-vectors", seed);
    const CsvTable t = read_csv(vehicle_telemetry_path(out_dir("mekf-vectors", seed), 1));
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      if (t.rows[r][t.index("t_s")] < 50.0) continue;
      const vehicle::Vec3 a = attitude_error(t, r);
      int axis = 0;
      for (const char* x : {"x", "y", "z"}) {
        const double sigma = t.rows[r][t.index(std::string("att_sigma_") + x + "_deg")] * kDeg;
        ASSERT_TRUE(std::isfinite(sigma) && sigma > 0.0) << "seed " << seed << " row " << r;
        const double z = a[axis++] / sigma;
        inside += std::abs(z) <= 3.0 ? 1 : 0;
        z2 += z * z;
        ++n;
      }
    }
  }
  const double share = static_cast<double>(inside) / static_cast<double>(n);
  RecordProperty("share_inside_3sigma", std::to_string(share));
  RecordProperty("mean_z2", std::to_string(z2 / static_cast<double>(n)));
  EXPECT_GE(share, 0.99);
  EXPECT_GE(z2 / static_cast<double>(n), 0.25);
  EXPECT_LE(z2 / static_cast<double>(n), 2.0);
}

TEST(Figures, SigmaColumnsAreNanWithoutAnMekfAndDriftSigmaWithoutADriftEstimate) {
  // GIVEN a q-method observer (no covariance) and an MEKF that does not estimate the drift
  run("observer-qmethod");
  run("mekf-no-drift-estimate");
  const CsvTable q = read_csv(vehicle_telemetry_path(out_dir("observer-qmethod", 1), 1));
  const CsvTable m = read_csv(vehicle_telemetry_path(out_dir("mekf-no-drift-estimate", 1), 1));
  // THEN every σ is NaN for the observer; the MEKF's attitude σ is finite, its drift σ NaN
  for (const char* x : {"x", "y", "z"}) {
    for (const std::string& c : {std::string("att_sigma_") + x + "_deg", std::string("drift_sigma_") + x + "_rad_s"})
      for (const auto& r : q.rows) ASSERT_TRUE(std::isnan(r[q.index(c)])) << c;
    for (const auto& r : m.rows) {
      ASSERT_TRUE(std::isfinite(r[m.index(std::string("att_sigma_") + x + "_deg")]));
      ASSERT_TRUE(std::isnan(r[m.index(std::string("drift_sigma_") + x + "_rad_s")]));
    }
  }
}

// ---- determinism ----

TEST(Determinism, SameScenarioAndSeedTwiceGiveTheSameTelemetryHash) {
  for (const char* name : {"formation-converse", "pointing-thrusters-vectors"}) {
    Scenario sc = scenario(name);
    sc.seed = 11;
    std::vector<std::string> hashes;
    for (int i = 0; i < 2; ++i) {
      const std::string dir = out_dir(std::string(name) + "-repeat-" + std::to_string(i), 11);
      fs::remove_all(dir);
      run_inprocess(sc, dir);
      hashes.push_back(summarize(dir, sc, RunInfo{})["telemetry_sha256"].get<std::string>());
    }
    EXPECT_EQ(hashes[0], hashes[1]) << name;
    EXPECT_NE(hashes[0], run(name, 1)["telemetry_sha256"].get<std::string>()) << name << ": another seed, another run";
  }
}

}  // namespace
}  // namespace formsim::sim
