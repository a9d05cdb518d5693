// [dispersions]: each run draws the truth's inertia, initial state, sensor noise and thrust from its
// own seeded streams; the same seed draws the same values, other seeds others, with the stated
// spread (checked statistically); the onboard models keep the nominal values; bad keys are errors.
#include "sim/dispersions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "environment/constants.hpp"
#include "vehicle/attitude.hpp"

namespace formsim::sim {
namespace {

const std::string kBase = "duration_s = 10\n[[vehicle]]\nid = 1\n[[vehicle]]\nid = 2\n";

Scenario with(const std::string& dispersions) { return parse_scenario(kBase + "[dispersions]\n" + dispersions, "d.toml"); }

std::string error_of(const std::string& dispersions) {
  try {
    with(dispersions);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

Scenario seeded(Scenario sc, std::uint64_t seed) {
  sc.seed = seed;
  return sc;
}

TEST(Dispersions, NoneLeaveTheScenarioAsItIs) {
  const Scenario sc = parse_scenario(kBase, "d.toml");
  nlohmann::json record = "x";
  const Scenario d = disperse(sc, record);
  EXPECT_TRUE(record.is_null());
  EXPECT_EQ(d.vehicle(1).plant.dynamics.inertia_kg_m2, sc.vehicle(1).plant.dynamics.inertia_kg_m2);
  EXPECT_FALSE(d.vehicle(1).onboard_inertia_kg_m2.has_value());
}

TEST(Dispersions, SameSeedSameDrawsOtherSeedsOthersAndTheRecordIsWhatWasUsed) {
  const Scenario sc = with("inertia_percent = 5\ninertia_product_kg_m2 = 0.05\ninitial_attitude_deg = 2\n");
  std::set<double> j11;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    nlohmann::json a, b;
    const Scenario da = disperse(seeded(sc, seed), a);
    const Scenario db = disperse(seeded(sc, seed), b);
    EXPECT_EQ(a, b);
    const vehicle::Mat3& j = da.vehicle(1).plant.dynamics.inertia_kg_m2;
    EXPECT_EQ(j, db.vehicle(1).plant.dynamics.inertia_kg_m2);
    EXPECT_EQ(a["1"]["inertia_kg_m2"][0][1].get<double>(), j(0, 1));
    EXPECT_EQ(j(0, 1), j(1, 0));
    EXPECT_NE(j, da.vehicle(2).plant.dynamics.inertia_kg_m2) << "each vehicle draws its own";
    EXPECT_EQ(da.vehicle(1).onboard_inertia_kg_m2.value(), sc.vehicle(1).plant.dynamics.inertia_kg_m2);
    j11.insert(j(0, 0));
  }
  EXPECT_EQ(j11.size(), 16u);
}

TEST(Dispersions, EachQuantityHasItsOwnStream) {
  nlohmann::json a, b;
  const Scenario da = disperse(seeded(with("inertia_percent = 5\n"), 7), a);
  const Scenario db = disperse(seeded(with("inertia_percent = 5\ninitial_rate_deg_s = 1\nsensor_noise_percent = 10\n"), 7), b);
  EXPECT_EQ(da.vehicle(1).plant.dynamics.inertia_kg_m2, db.vehicle(1).plant.dynamics.inertia_kg_m2);
  EXPECT_EQ(a["1"]["inertia_kg_m2"], b["1"]["inertia_kg_m2"]);
}

// Over n seeds the sample mean of a N(0, σ²) draw is within 4σ/√n and its sample σ within
// 4σ/√(2n) of σ (normal approximations; 4 standard errors: a false failure ~1e-4).
void expect_spread(const std::vector<double>& x, double sigma) {
  const double n = static_cast<double>(x.size());
  double mean = 0.0, ss = 0.0;
  for (double v : x) mean += v / n;
  for (double v : x) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / (n - 1.0));
  EXPECT_LT(std::fabs(mean), 4.0 * sigma / std::sqrt(n));
  EXPECT_LT(std::fabs(sd - sigma), 4.0 * sigma / std::sqrt(2.0 * n));
}

TEST(Dispersions, DrawsHaveTheStatedSpread) {
  const Scenario sc = with(
      "inertia_percent = 5\ninitial_attitude_deg = 2\ninitial_rate_deg_s = 0.5\nsensor_noise_percent = 10\n"
      "thruster_magnitude_percent = 3\n");
  const VehicleSpec& nominal = sc.vehicle(1);
  std::vector<double> moment, angle_x, rate_z, gyro, thrust;
  for (std::uint64_t seed = 0; seed < 4000; ++seed) {
    nlohmann::json r;
    const Scenario d = disperse(seeded(sc, seed), r);
    const VehicleSpec& v = d.vehicle(1);
    moment.push_back(100.0 * (v.plant.dynamics.inertia_kg_m2(1, 1) / nominal.plant.dynamics.inertia_kg_m2(1, 1) - 1.0));
    // The rotation from the nominal to the drawn initial attitude is the drawn rotation vector.
    const vehicle::Vec3 a = vehicle::rotation_vector(
        vehicle::compose(v.plant.initial_state.q_body_eci, vehicle::inverse(nominal.plant.initial_state.q_body_eci)));
    angle_x.push_back(a.x() / environment::kDegToRad);
    rate_z.push_back((v.plant.initial_state.w_body_rad_s.z() - nominal.plant.initial_state.w_body_rad_s.z()) / environment::kDegToRad);
    gyro.push_back(100.0 * (v.plant.gyro.sigma_v_rad_s / nominal.plant.gyro.sigma_v_rad_s - 1.0));
    thrust.push_back(100.0 * (v.plant.thrusters.max_thrust_n / nominal.plant.thrusters.max_thrust_n - 1.0));
    EXPECT_EQ(v.estimator.mekf.sun_variance, nominal.estimator.mekf.sun_variance);  // the filter keeps its model
  }
  expect_spread(moment, 5.0);
  expect_spread(angle_x, 2.0);
  expect_spread(rate_z, 0.5);
  expect_spread(gyro, 10.0);
  expect_spread(thrust, 3.0);
}

TEST(Dispersions, MisalignmentFrictionBeaconNoiseAndFormationOffsetDisperseTheTruthOnly) {
  // GIVEN misalignments of 0.1°, wheel friction ±10 %, beacon noise ±10 %, offsets of 2 m, 4000 seeds
  const Scenario sc = with("sensor_misalignment_deg = 0.1\nwheel_friction_percent = 10\nbeacon_noise_percent = 10\n"
                           "formation_offset_m = 2\n");
  const VehicleSpec& nominal = sc.vehicle(1);
  std::vector<double> sun_y, horizon_z, coulomb, viscous, beacon, offset_x;
  for (std::uint64_t seed = 0; seed < 4000; ++seed) {
    nlohmann::json r;
    const Scenario d = disperse(seeded(sc, seed), r);
    const vehicle::PlantParams& p = d.vehicle(1).plant;
    // THEN the truth carries the drawn rotation / factor, recorded as used ...
    const vehicle::Vec3 a = vehicle::rotation_vector(*p.sun_sensor.misalignment) / environment::kDegToRad;
    sun_y.push_back(a.y());
    // (a round trip through the quaternion: rounding of ~1e-16 relative, far below 1e-12°)
    EXPECT_NEAR(r["1"]["sensor_misalignment_deg"]["sun"][1].get<double>(), a.y(), 1e-12) << "the record is the draw";
    horizon_z.push_back(vehicle::rotation_vector(*p.horizon_sensor.misalignment).z() / environment::kDegToRad);
    coulomb.push_back(100.0 * (p.dynamics.wheel.coulomb_friction_nm / nominal.plant.dynamics.wheel.coulomb_friction_nm - 1.0));
    viscous.push_back(100.0 * (p.dynamics.wheel.viscous_friction_nm_s_rad / nominal.plant.dynamics.wheel.viscous_friction_nm_s_rad - 1.0));
    beacon.push_back(100.0 * (p.beacon_sensor.sigma_m_rad / nominal.plant.beacon_sensor.sigma_m_rad - 1.0));
    EXPECT_EQ(r["1"]["beacon_noise_scale"].get<double>() * nominal.plant.beacon_sensor.sigma_m_rad, p.beacon_sensor.sigma_m_rad);
    offset_x.push_back(p.initial_state.r_eci_m.x() - nominal.plant.initial_state.r_eci_m.x());
    EXPECT_EQ(p.initial_state.v_eci_m_s, nominal.plant.initial_state.v_eci_m_s);
    // ... and what the vehicle believes stays nominal
    for (int i = 0; i < 4; ++i) EXPECT_EQ(p.sun_sensor.mounting.q_sensor_body[i], nominal.plant.sun_sensor.mounting.q_sensor_body[i]);
    EXPECT_EQ(p.driver_wheel->coulomb_friction_nm, nominal.plant.dynamics.wheel.coulomb_friction_nm);
    EXPECT_EQ(p.driver_wheel->viscous_friction_nm_s_rad, nominal.plant.dynamics.wheel.viscous_friction_nm_s_rad);
    EXPECT_EQ(*p.beacon_sensor.stated_sigma_m_rad, nominal.plant.beacon_sensor.sigma_m_rad);
  }
  expect_spread(sun_y, 0.1);
  expect_spread(horizon_z, 0.1);
  expect_spread(coulomb, 10.0);
  expect_spread(viscous, 10.0);
  expect_spread(beacon, 10.0);
  expect_spread(offset_x, 2.0);
  // Each quantity its own stream: adding the others leaves the misalignment draw where it was
  nlohmann::json alone, all;
  disperse(seeded(with("sensor_misalignment_deg = 0.1\n"), 3), alone);
  disperse(seeded(sc, 3), all);
  EXPECT_EQ(alone["1"]["sensor_misalignment_deg"], all["1"]["sensor_misalignment_deg"]);
}

TEST(Dispersions, StarTrackerAndGyroMisalignmentsAreDrawnPerSeedAndRecorded) {
  // GIVEN star-tracker misalignments of 0.02° and gyro misalignments of 0.05° (1σ per axis), 4000 seeds
  const Scenario sc = with("star_tracker_misalignment_deg = 0.02\ngyro_misalignment_deg = 0.05\n");
  std::vector<double> tracker_x, gyro_z;
  for (std::uint64_t seed = 0; seed < 4000; ++seed) {
    nlohmann::json r;
    const Scenario d = disperse(seeded(sc, seed), r);
    const vehicle::PlantParams& p = d.vehicle(1).plant;
    // THEN each is a rotation of the truth's axes, the record is the draw (round trip ~1e-16 relative)
    const vehicle::Vec3 t = vehicle::rotation_vector(*p.star_tracker.misalignment) / environment::kDegToRad;
    const vehicle::Vec3 g = vehicle::rotation_vector(*p.gyro.misalignment) / environment::kDegToRad;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r["1"]["star_tracker_misalignment_deg"][k].get<double>(), t[k], 1e-12);
      EXPECT_NEAR(r["1"]["gyro_misalignment_deg"][k].get<double>(), g[k], 1e-12);
    }
    tracker_x.push_back(t.x());
    gyro_z.push_back(g.z());
  }
  expect_spread(tracker_x, 0.02);
  expect_spread(gyro_z, 0.05);
  // AND the same seed draws the same, and other keys do not move these draws (own streams)
  nlohmann::json a, b, alone;
  disperse(seeded(sc, 7), a);
  disperse(seeded(sc, 7), b);
  EXPECT_EQ(a, b);
  disperse(seeded(with("gyro_misalignment_deg = 0.05\nsensor_misalignment_deg = 0.1\n"), 7), alone);
  EXPECT_EQ(alone["1"]["gyro_misalignment_deg"], a["1"]["gyro_misalignment_deg"]);
  EXPECT_EQ(error_of("gyro_misalignment_deg = 11\n")
                .rfind("d.toml:7: dispersions.gyro_misalignment_deg: must be a 1-sigma value", 0),
            0u);
}

TEST(Dispersions, UnknownIllTypedAndOutOfRangeKeysAreErrors) {
  EXPECT_EQ(error_of("inertia_percnt = 5\n"),
            "d.toml:7: dispersions.inertia_percnt: unknown key (did you mean inertia_percent? See scenarios/README.md for the format)");
  EXPECT_EQ(error_of("inertia_percent = \"5\"\n"), "d.toml:7: dispersions.inertia_percent: must be a number, got a string");
  EXPECT_EQ(error_of("inertia_percent = -1\n"), "d.toml:7: dispersions.inertia_percent: must be in [0, 30] (1 sigma, %)");
  EXPECT_EQ(error_of("sensor_noise_percent = 31\n").rfind("d.toml:7: dispersions.sensor_noise_percent: must be in [0, 30]", 0), 0u);
  EXPECT_EQ(error_of("wheel_friction_percent = true\n"), "d.toml:7: dispersions.wheel_friction_percent: must be a number, got a boolean");
  EXPECT_EQ(error_of("beacon_noise_percent = 40\n").rfind("d.toml:7: dispersions.beacon_noise_percent: must be in [0, 30]", 0), 0u);
  EXPECT_EQ(error_of("sensor_misalignment_deg = 11\n").rfind("d.toml:7: dispersions.sensor_misalignment_deg: must be a 1-sigma value", 0), 0u);
}

}  // namespace
}  // namespace formsim::sim
