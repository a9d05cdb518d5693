// Scenario files: defaults are the paper's values, every error names file:line, key and problem.
#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "environment/constants.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "s.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, MinimalFileGetsThePapersDefaults) {
  const Scenario s = parse_scenario("[[vehicle]]\nid = 1\n", "minimal.toml");
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.step_s, 0.1);
  EXPECT_EQ(s.substeps, 4);
  EXPECT_EQ(s.ticks(), 600);
  EXPECT_EQ(s.sun_model, SunModel::kFixed);
  ASSERT_EQ(s.vehicles.size(), 1u);
  const VehicleSpec& v = s.vehicles[0];
  // §III cylinder inertia, §VIII attitude and orbit, Table 1 wheels, Table 3 sensors.
  EXPECT_EQ(v.plant.dynamics.inertia_kg_m2(0, 0), 18.5);
  EXPECT_EQ(v.plant.dynamics.inertia_kg_m2(2, 2), 12.0);
  EXPECT_NEAR(v.plant.initial_state.q_body_eci[3], 0.6051, 1e-4);
  EXPECT_EQ(v.plant.initial_state.r_eci_m.y(), 9.4e6);
  EXPECT_EQ(v.plant.initial_state.v_eci_m_s.x(), 6400.0);
  EXPECT_EQ(v.plant.dynamics.wheel_axes_body.cols(), 3);
  EXPECT_EQ(v.plant.dynamics.wheel.inertia_kg_m2, 0.038);
  EXPECT_NEAR(v.plant.sun_sensor.sigma_rad, 0.1 * kDeg, 1e-15);
  EXPECT_EQ(v.estimator.attitude, AttitudeEstimator::kMekf);
  EXPECT_EQ(v.estimator.mekf.attitude_noise_variance, 1.85e-11);
  EXPECT_EQ(v.estimator.mekf.dt_s, 0.1);
  EXPECT_EQ(v.controller.kind, ControllerKind::kNone);
  EXPECT_FALSE(s.coordinator.has_value());
}

TEST(Scenario, RelativeOrbitPlacesTheVehicleInTheLvlhOfItsReferenceOrbit) {
  // The reference orbit is §VIII (radial +y, along-track +x, normal −z at apoapsis): 10 m radial,
  // 20 m along-track. Without no_drift the LVLH velocity adds ω × ρ to the reference velocity
  // (transport theorem, environment/relative_orbit.hpp); with no_drift (default) the
  // along-track velocity changes so that the orbital energies are equal.
  const Scenario s = parse_scenario(
      "[[vehicle]]\nid = 1\n[[vehicle]]\nid = 2\n[vehicle.relative_orbit]\nposition_lvlh_m = [10, 20, 0]\nno_drift = false\n"
      "[[vehicle]]\nid = 3\n[vehicle.relative_orbit]\nposition_lvlh_m = [10, 20, 0]\n",
      "rel.toml");
  const vehicle::DynamicsState& a = s.vehicle(1).plant.initial_state;
  const vehicle::DynamicsState& b = s.vehicle(2).plant.initial_state;
  const vehicle::DynamicsState& c = s.vehicle(3).plant.initial_state;
  EXPECT_NEAR((b.r_eci_m - a.r_eci_m - vehicle::Vec3(20, 10, 0)).norm(), 0.0, 1e-8);
  const double w = 9.4e6 * 6400.0 / (9.4e6 * 9.4e6);  // ‖h‖/r² about −z (ECI): ω × ρ
  EXPECT_NEAR((b.v_eci_m_s - a.v_eci_m_s - vehicle::Vec3(w * 10.0, -w * 20.0, 0)).norm(), 0.0, 1e-12);
  const auto energy = [](const vehicle::DynamicsState& x) {
    return 0.5 * x.v_eci_m_s.squaredNorm() - environment::kEarthGmM3_S2 / x.r_eci_m.norm();
  };
  EXPECT_NEAR(energy(c), energy(a), 1e-7);
  EXPECT_GT(std::fabs(energy(b) - energy(a)), 1.0);
  // Opt-in orbit telemetry: every vehicle, separations to the others.
  EXPECT_TRUE(s.orbit_telemetry);
  EXPECT_EQ(s.vehicle(1).separation_to, (std::vector<VehicleId>{2, 3}));
  EXPECT_FALSE(parse_scenario("[[vehicle]]\nid = 1\n", "m.toml").vehicles[0].orbit_telemetry);
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\nformation_offset_m = [1, 0, 0]\n[vehicle.relative_orbit]\nposition_lvlh_m = [1, 0, 0]\n"),
            "s.toml:3: vehicle[0].formation_offset_m: give either formation_offset_m or [vehicle.relative_orbit], not both");
  EXPECT_NE(error_of("[[vehicle]]\nid = 1\n[vehicle.relative_orbit]\nposition_m = [1, 0, 0]\n").find("unknown key"),
            std::string::npos);
}

TEST(Scenario, UnitsInKeyNamesAreConverted) {
  const Scenario s = parse_scenario(
      "[[vehicle]]\nid = 4\nw_body_deg_s = [1, 0, -2]\nwheel_speed_rpm = [1500, 0, -300]\n"
      "[vehicle.wheels]\nmodel = \"ideal\"\n[vehicle.controller]\nkind = \"mlqr\"\nstep_deg = 5\n"
      "[[vehicle.target]]\noffset_deg = 5\noffset_axis = [0, 0, 2]\n",
      "units.toml");
  const VehicleSpec& v = s.vehicle(4);
  EXPECT_NEAR(v.plant.initial_state.w_body_rad_s.x(), kDeg, 1e-16);
  EXPECT_NEAR(v.plant.initial_state.w_body_rad_s.z(), -2 * kDeg, 1e-16);
  EXPECT_NEAR(v.plant.initial_state.wheel_speed_rad_s[0], 1500.0 * 3.14159265358979323846 / 30.0, 1e-12);
  EXPECT_EQ(v.plant.dynamics.wheel.model, vehicle::WheelModel::kIdeal);
  EXPECT_NEAR(v.controller.supervisor.step_angle_rad, 5 * kDeg, 1e-16);
  ASSERT_EQ(v.targets.size(), 1u);
  // offset_deg rotates the initial attitude: 5° between them.
  EXPECT_NEAR(vehicle::angle_between(v.targets[0].q_target_eci, v.plant.initial_state.q_body_eci), 5 * kDeg, 1e-12);
}

TEST(Scenario, PaperQuaternionsWithFourDecimalsAreAccepted) {
  // §VIII prints four decimals; their norms differ from 1 by < 1e-3 and are normalised.
  const Scenario s = parse_scenario("[[vehicle]]\nid = 1\nq_body_eci = [-0.5766, 0.3462, -0.5867, 0.4512]\n", "q.toml");
  EXPECT_NEAR(s.vehicles[0].plant.initial_state.q_body_eci.norm(), 1.0, 1e-15);
}

TEST(Scenario, DisturbancesAreOffByDefaultAndReadWithTheirPanels) {
  const Scenario off = parse_scenario("[[vehicle]]\nid = 1\n", "off.toml");
  EXPECT_FALSE(off.vehicles[0].plant.environment_torques.any());
  const Scenario s = parse_scenario(
      "[[vehicle]]\nid = 1\n[vehicle.disturbances]\nsrp = true\nresidual_dipole = true\ndipole_body_a_m2 = [0.1, 0, 0]\n"
      "[[vehicle.disturbances.panel]]\nnormal_body = [0, 0, 2]\narea_m2 = 0.5\ncentre_body_m = [0, 0.1, 0]\n"
      "specular = 0.3\ndiffuse = 0.2\n",
      "on.toml");
  const vehicle::EnvironmentTorqueParams& e = s.vehicles[0].plant.environment_torques;
  EXPECT_TRUE(e.srp && e.residual_dipole && !e.drag);
  EXPECT_EQ(e.drag_coefficient, 2.2);
  EXPECT_EQ(e.dipole_body_a_m2, vehicle::Vec3(0.1, 0, 0));
  ASSERT_EQ(e.panels.size(), 1u);
  EXPECT_EQ(e.panels[0].normal_body, vehicle::Vec3(0, 0, 2));
  EXPECT_EQ(e.panels[0].area_m2, 0.5);
  EXPECT_EQ(e.panels[0].centre_body_m, vehicle::Vec3(0, 0.1, 0));
  EXPECT_EQ(e.panels[0].specular, 0.3);
  EXPECT_EQ(e.panels[0].diffuse, 0.2);
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.disturbances]\ndrag = true\n"),
            "s.toml:3: vehicle[0].disturbances.panel: srp and drag need at least one [[vehicle.disturbances.panel]]");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.disturbances]\n[[vehicle.disturbances.panel]]\nspecular = 0.8\n"
                     "diffuse = 0.5\n"),
            "s.toml:6: vehicle[0].disturbances.panel[0].diffuse: specular + diffuse must be <= 1");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.disturbances]\nsolar = true\n"),
            "s.toml:4: vehicle[0].disturbances.solar: unknown key (check the spelling; see scenarios/README.md for the format)");
}

TEST(Scenario, UnknownKeyIsRejectedWithFileLineAndKey) {
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\ninertia = 3\n"),
            "s.toml:3: vehicle[0].inertia: unknown key (check the spelling; see scenarios/README.md for the format)");
  EXPECT_EQ(error_of("duraton_s = 3\n[[vehicle]]\nid = 1\n"),
            "s.toml:1: duraton_s: unknown key (did you mean duration_s? See scenarios/README.md for the format)");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.sensors.gyro]\nsigma_v = 1\n"),
            "s.toml:4: vehicle[0].sensors.gyro.sigma_v: unknown key (check the spelling; see scenarios/README.md for the format)");
}

// GIVEN a misspelt key whose default makes another key wrong (duraton_s leaves duration_s at 60 s,
// before steady_state_start_s), or a typo in a vehicle beside a bad value at the top WHEN read THEN
// the unknown key is the error, not the semantic one it caused or that stands before it.
TEST(Scenario, UnknownKeysAreReportedBeforeSemanticChecks) {
  EXPECT_EQ(error_of("duraton_s = 300\nsteady_state_start_s = 100\n[[vehicle]]\nid = 1\n"),
            "s.toml:1: duraton_s: unknown key (did you mean duration_s? See scenarios/README.md for the format)");
  EXPECT_EQ(error_of("substeps = 0\n[[vehicle]]\nid = 1\n[vehicle.sensors.gyro]\nsigma_v_arcsec = 1\n"),
            "s.toml:5: vehicle[0].sensors.gyro.sigma_v_arcsec: unknown key (did you mean sigma_v_arcsec_s? See "
            "scenarios/README.md for the format)");
  // Without a typo the first problem is still the one reported.
  EXPECT_EQ(error_of("settle_threshold_deg = -1\nsubsteps = 0\n[[vehicle]]\nid = 1\n"), "s.toml:2: substeps: must be in [1, 1000]");
}

TEST(Scenario, WrongTypeIsRejected) {
  EXPECT_EQ(error_of("duration_s = \"long\"\n[[vehicle]]\nid = 1\n"), "s.toml:1: duration_s: must be a number, got a string");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1.5\n"), "s.toml:2: vehicle[0].id: must be an integer, got a number");
}

TEST(Scenario, InertiaMustBeAPhysicalBody) {
  const std::string neg = error_of("[[vehicle]]\nid = 1\ninertia_kg_m2 = [[-18.5, 0, 0], [0, 18.5, 0], [0, 0, 12]]\n");
  EXPECT_EQ(neg.rfind("s.toml:3: vehicle[0].inertia_kg_m2: must be positive definite", 0), 0u) << neg;
  EXPECT_NE(neg.find("negative inertia"), std::string::npos) << neg;
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\ninertia_kg_m2 = [[18.5, 1, 0], [0, 18.5, 0], [0, 0, 12]]\n"),
            "s.toml:3: vehicle[0].inertia_kg_m2: must be symmetric");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\ninertia_kg_m2 = [[1, 0, 0], [0, 1, 0], [0, 0, 3]]\n"),
            "s.toml:3: vehicle[0].inertia_kg_m2: principal moments violate J3 <= J1 + J2: no rigid body has this inertia");
}

TEST(Scenario, NonUnitQuaternionStatesTheTolerance) {
  const std::string e = error_of("[[vehicle]]\nid = 1\nq_body_eci = [0.5, 0.5, 0.5, 0.6]\n");
  EXPECT_EQ(e.rfind("s.toml:3: vehicle[0].q_body_eci: not a unit quaternion: norm 1.0535", 0), 0u) << e;
  EXPECT_NE(e.find("by more than 1e-3"), std::string::npos) << e;
}

TEST(Scenario, RelativeElementsPlaceTheVehicleByElementDifferences) {
  // A mean-anomaly difference δM alone on the §VIII orbit (apoapsis, e ≈ 0.034): the deputy is on
  // the same orbit, δM later, so its energy is the chief's (δa = 0: no drift; 1e-7 of 2.1e7 m²/s²
  // is the element round trip) and it is about r_a δν ahead, with δν = δM (1 − e)²/(1 − e²)^{3/2} at
  // apoapsis (dν/dM = (1 + e cos ν)²/(1 − e²)^{3/2}, cos ν = −1): 1e-5 deg of δM gives 1.53 m; 1 % covers the
  // chord-versus-arc and first-order terms (1e-7 relative) with room.
  const Scenario s = parse_scenario(
      "[[vehicle]]\nid = 1\n[[vehicle]]\nid = 2\n[vehicle.relative_orbit]\ndelta_mean_anomaly_deg = 1e-5\n", "roe.toml");
  const vehicle::DynamicsState& a = s.vehicle(1).plant.initial_state;
  const vehicle::DynamicsState& b = s.vehicle(2).plant.initial_state;
  const auto energy = [](const vehicle::DynamicsState& x) {
    return 0.5 * x.v_eci_m_s.squaredNorm() - environment::kEarthGmM3_S2 / x.r_eci_m.norm();
  };
  EXPECT_NEAR(energy(b), energy(a), 1e-7);
  const double e = 1.0 - 9.4e6 * 6400.0 * 6400.0 / environment::kEarthGmM3_S2;  // r_a v_a² / μ = 1 − e at apoapsis
  const double dnu = 1e-5 * environment::kDegToRad * (1.0 - e) * (1.0 - e) / std::pow(1.0 - e * e, 1.5);
  EXPECT_NEAR((b.r_eci_m - a.r_eci_m).norm(), 9.4e6 * dnu, 0.01 * 9.4e6 * dnu);
  EXPECT_TRUE(s.vehicle(2).relative_orbit);
  // Not with the LVLH state; δa with no_drift is refused (it is the drift).
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.relative_orbit]\nposition_lvlh_m = [1, 0, 0]\ndelta_e = 1e-5\n"),
            "s.toml:4: vehicle[0].relative_orbit.position_lvlh_m: give either the LVLH state or the relative elements "
            "(delta_*), not both");
  EXPECT_NE(error_of("[[vehicle]]\nid = 1\n[vehicle.relative_orbit]\ndelta_a_m = 10\nno_drift = true\n").find("delta_a_m = 0"),
            std::string::npos);
  EXPECT_NE(error_of("[[vehicle]]\nid = 1\n[vehicle.relative_orbit]\ndelta_e = -0.5\n").find("not an elliptic orbit"),
            std::string::npos);
}

TEST(Scenario, EstimatorsNeedTheirSensors) {
  const std::string mekf = error_of(
      "[[vehicle]]\nid = 1\n[vehicle.sensors]\nsun = { enabled = false }\nhorizon = { enabled = false }\n"
      "star_tracker = { enabled = false }\n[vehicle.estimator]\nattitude = \"mekf\"\n");
  EXPECT_EQ(mekf, "s.toml:7: vehicle[0].estimator.observations: the MEKF has no observation: enable a Sun sensor, horizon "
                  "sensor, star tracker or magnetometer and list it");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.sensors]\nhorizon = { enabled = false }\n[vehicle.estimator]\n"
                     "attitude = \"qmethod\"\n"),
            "s.toml:6: vehicle[0].estimator.attitude: qmethod needs two of the Sun sensor, the horizon sensor and a "
            "magnetometer (vehicle.sensors.sun / .horizon / .magnetometer)");
  // With a magnetometer instead of the horizon sensor the q-method has its two vectors.
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.sensors]\nhorizon = { enabled = false }\n"
                     "magnetometer = { sigma_nt = 50 }\n[vehicle.estimator]\nattitude = \"qmethod\"\n"),
            "");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.sensors]\nstar_tracker = { enabled = false }\n[vehicle.estimator]\n"
                     "observations = [\"star_tracker\"]\n"),
            "s.toml:6: vehicle[0].estimator.observations: lists \"star_tracker\" but vehicle.sensors.star_tracker is disabled");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.estimator]\nattitude = \"relative\"\n"),
            "s.toml:3: vehicle[0].estimator: the relative estimator needs a [coordinator] to supply the attitude (§VII)");
}

TEST(Scenario, BadEnumListsTheChoices) {
  EXPECT_EQ(error_of("sun_model = \"vsop\"\n[[vehicle]]\nid = 1\n"),
            "s.toml:1: sun_model: \"vsop\" is not one of \"fixed\", \"circular\", \"almanac\", \"precise\"");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.controller]\nkind = \"pid\"\n"),
            "s.toml:4: vehicle[0].controller.kind: \"pid\" is not one of \"none\", \"mlqr\", \"wheel-reset\"");
}

TEST(Scenario, StructuralErrors) {
  EXPECT_EQ(error_of("duration_s = 10\n"), "s.toml:1: vehicle: missing: at least one [[vehicle]] table is required");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 2\n[[vehicle]]\nid = 2\n"), "s.toml:4: vehicle[1].id: duplicate vehicle id 2");
  EXPECT_EQ(error_of("[coordinator]\nchief = 7\n[[vehicle]]\nid = 1\n"),
            "s.toml:2: coordinator.chief: must be the id of one of the [[vehicle]] tables");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\nwheel_speed_rpm = [1, 2]\n"),
            "s.toml:3: vehicle[0].wheel_speed_rpm: must have 3 elements, has 2");
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\nw_body_deg_s = [1, 0, 0]\nw_body_rad_s = [0, 0, 1]\n"),
            "s.toml:4: vehicle[0].w_body_rad_s: give either w_body_deg_s or w_body_rad_s, not both");
  EXPECT_EQ(error_of("epoch_utc = \"21 March\"\n[[vehicle]]\nid = 1\n").rfind("s.toml:1: epoch_utc: not a UTC time", 0), 0u);
  EXPECT_EQ(error_of("[[vehicle]]\nid = 1\n[vehicle.controller]\nkind = \"wheel-reset\"\n[vehicle.wheels]\ncount = 0\n"),
            "s.toml:4: vehicle[0].controller.kind: wheel-reset needs wheels (vehicle.wheels.count)");
}

TEST(Scenario, VehicleIdsAndCountsAreBounded) {
  EXPECT_EQ(error_of("[[vehicle]]\nid = 0\n"), "s.toml:2: vehicle[0].id: must be in [1, 4294967295]");
  std::string formation = "[coordinator]\nstrategy = \"converse\"\n";
  for (int i = 1; i <= 32; ++i) formation += "[[vehicle]]\nid = " + std::to_string(i) + "\n";
  EXPECT_EQ(error_of(formation), "");  // 32: the bound of GroupTargets.targets and VehicleState.los + 1
  EXPECT_EQ(error_of("[coordinator]\nrelative_pairs = \"some\"\n[[vehicle]]\nid = 1\n"),
            "s.toml:2: coordinator.relative_pairs: \"some\" is not one of \"all\", \"chief\"");
  formation += "[[vehicle]]\nid = 33\n";
  EXPECT_EQ(error_of(formation),
            "s.toml:1: coordinator: 33 vehicles; a formation holds at most 32 (each vehicle reports its lines of sight "
            "to at most 31 others)");
  std::string many;
  for (int i = 1; i <= 257; ++i) many += "[[vehicle]]\nid = " + std::to_string(i) + "\n";
  EXPECT_EQ(error_of(many), "s.toml:1: vehicle: 257 [[vehicle]] tables; a scenario holds at most 256 (one telemetry file each)");
}

TEST(Scenario, NameIsOneFolderName) {
  EXPECT_EQ(error_of("name = \"../../x\"\n[[vehicle]]\nid = 1\n"),
            "s.toml:1: name: must be one folder name: not empty, '.', '..', and without '/' or '\\'");
  EXPECT_NE(error_of("name = \"\"\n[[vehicle]]\nid = 1\n"), "");
  EXPECT_EQ(error_of("name = \"pointing demo 2\"\n[[vehicle]]\nid = 1\n"), "");
}

TEST(Scenario, DurationIsABoundedWholeNumberOfSteps) {
  EXPECT_EQ(error_of("duration_s = 0.15\n[[vehicle]]\nid = 1\n"),
            "s.toml:1: duration_s: must be a whole number of step_s (0.15 s / 0.1 s = 1.5 steps)");
  EXPECT_EQ(error_of("duration_s = 0.05\n[[vehicle]]\nid = 1\n"),
            "s.toml:1: duration_s: must be a whole number of step_s (0.05 s / 0.1 s = 0.5 steps)");
  EXPECT_EQ(error_of("duration_s = 1e300\n[[vehicle]]\nid = 1\n"),
            "s.toml:1: duration_s: is 1e+301 steps of step_s; at most 1e8 per run (split a longer study)");
  EXPECT_EQ(error_of("duration_s = 0.3\n[[vehicle]]\nid = 1\n"), "");  // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(error_of("duration_s = 1e7\n[[vehicle]]\nid = 1\n"), "");  // 1e8 ticks: the limit itself
}

TEST(Scenario, MissingFileIsAScenarioError) {
  try {
    load_scenario("no/such/scenario.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "no/such/scenario.toml: no such scenario file");
  }
}

TEST(Scenario, VehiclesAreSortedById) {
  const Scenario s = parse_scenario("[[vehicle]]\nid = 3\n[[vehicle]]\nid = 1\n[[vehicle]]\nid = 2\n", "ids.toml");
  EXPECT_EQ(s.vehicle_ids(), (std::vector<VehicleId>{1, 2, 3}));
}

TEST(Scenario, SunModels) {
  // Fixed (§VIII): 1 AU on +x. Circular (eq. 12) at its equinox: the same; a quarter of a sidereal
  // year later: on the ecliptic's +y/+z side, inclined 23.4°.
  const Scenario fixed = parse_scenario("[[vehicle]]\nid = 1\n", "a.toml");
  EXPECT_EQ(SunEphemeris(fixed).position_eci_m(1e5), vehicle::Vec3(149597870700.0, 0, 0));
  const Scenario circ = parse_scenario("sun_model = \"circular\"\n[[vehicle]]\nid = 1\n", "b.toml");
  const SunEphemeris e(circ);
  EXPECT_NEAR(e.position_eci_m(0).normalized().x(), 1.0, 1e-15);
  const vehicle::Vec3 q = e.position_eci_m(365.256363004 * 86400.0 / 4).normalized();
  EXPECT_NEAR(std::atan2(q.z(), q.y()), 23.4 * kDeg, 1e-9);
  // Almanac on 2026-03-21 (near the equinox): the Sun is within ~1° of +x.
  const Scenario alm = parse_scenario("sun_model = \"almanac\"\n[[vehicle]]\nid = 1\n", "c.toml");
  EXPECT_GT(SunEphemeris(alm).position_eci_m(0).normalized().x(), std::cos(1.5 * kDeg));
}

}  // namespace
}  // namespace formsim::sim
