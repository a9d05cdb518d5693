// The magnetometer and the magnetorquers in the plant (vehicle/plant.hpp), the magnetometer as a
// vector observation of the MEKF and the q-method, and the magnetic laws closed through the plant:
// closed forms (a body frame equal to ECI reads the IGRF vector; a known rotation permutes it;
// Δω = I⁻¹ (m × B) Ts), the noise statistics, B-dot's dissipation and the cross-product law's
// momentum change.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "environment/igrf.hpp"
#include "vehicle/magnetic_control.hpp"
#include "vehicle/mekf.hpp"
#include "vehicle/plant.hpp"
#include "vehicle/qmethod.hpp"

namespace formsim::vehicle {
namespace {

constexpr double kDeg = 0.017453292519943295;

// A sphere (ω × Iω = 0) at rest, no wheels, no gravity gradient: only the torques under test act.
PlantParams sphere_at_rest() {
  PlantParams p;
  p.scenario_seed = 3;
  p.vehicle_index = 1;
  p.dynamics.inertia_kg_m2 = 15.0 * Mat3::Identity();
  p.dynamics.wheel_axes_body = WheelAxes(3, 0);
  p.dynamics.disturbances.gravity_gradient = false;
  p.initial_state.q_body_eci = Quaternion::identity();
  p.initial_state.w_body_rad_s = Vec3::Zero();
  return p;
}

TEST(MagnetometerInThePlant, BodyEqualToEciReadsTheIgrfVector) {
  // IGRF-14 at 2020.0, geocentric latitude 0, longitude 0, r = 6371.2 km (the model's reference
  // sphere): there north, east and down are ECEF +z, +y and −x, so B_ecef = (−Z, Y, X) from the
  // NED synthesis. With ECEF = ECI (identity rotation) and the body equal to ECI, a noise-free,
  // unbiased magnetometer must read that vector. 1e-9 relative: two syntheses of the same series
  // (Cartesian and NED) agree to round-off.
  const environment::IgrfField f = environment::IgrfModel::igrf14().at(2020.0);
  const Vec3 r(6371.2e3, 0.0, 0.0);
  const environment::MagneticField ned = f.geocentric(0.0, 0.0, r.norm());
  const Vec3 b_expected_t = Vec3(-ned.down_nT, ned.east_nT, ned.north_nT) * 1e-9;
  PlantParams p = sphere_at_rest();
  p.sensors.magnetometer = true;
  VehiclePlant plant(p);
  PlantEnvironment env;
  env.b_eci_t = f.field_eci_nT(r, Eigen::Matrix3d::Identity()) * 1e-9;
  const SensorReadings s = plant.sense(env);
  ASSERT_TRUE(s.magnetometer.valid);
  EXPECT_LT((s.magnetometer.b_body_t - b_expected_t).norm(), 1e-9 * b_expected_t.norm());
}

TEST(MagnetometerInThePlant, ARotatedBodyReadsTheRotatedField) {
  // Body turned +90° about ECI z: body x = ECI y, body y = −ECI x, so b_body = (B_y, −B_x, B_z).
  PlantParams p = sphere_at_rest();
  p.sensors.magnetometer = true;
  p.initial_state.q_body_eci = from_axis_angle(Vec3::UnitZ(), 90.0 * kDeg);
  VehiclePlant plant(p);
  PlantEnvironment env;
  env.b_eci_t = Vec3(2e-5, -1e-5, 3e-5);
  const Vec3 b = plant.sense(env).magnetometer.b_body_t;
  EXPECT_LT((b - Vec3(-1e-5, -2e-5, 3e-5)).norm(), 1e-15);  // 1e-11 relative: the rotation's round-off
}

TEST(MagnetometerInThePlant, NoiseHasItsStatedMeanAndSpread) {
  // σ = 100 nT, bias (50, −20, 10) nT: over n = 20 000 readings the mean error is the bias within
  // 5 standard errors (σ/√n = 0.71 nT) and the sample variance σ² within 5 % (its relative standard
  // error is √(2/n) = 1 %).
  PlantParams p = sphere_at_rest();
  p.sensors.magnetometer = true;
  p.magnetometer.sigma_t = 100e-9;
  p.magnetometer.bias_t = Vec3(50e-9, -20e-9, 10e-9);
  VehiclePlant plant(p);
  PlantEnvironment env;
  env.b_eci_t = Vec3(2e-5, -1e-5, 3e-5);
  const int n = 20000;
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  SensorReadings s;
  for (int i = 0; i < n; ++i) {
    plant.sense(env, s);
    const Vec3 e = s.magnetometer.b_body_t - env.b_eci_t;
    sum += e;
    sum2 += e.cwiseProduct(e);
  }
  const Vec3 mean = sum / n;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean[i], p.magnetometer.bias_t[i], 5.0 * 100e-9 / std::sqrt(double(n))) << "axis " << i;
    const double var = sum2[i] / n - mean[i] * mean[i];
    EXPECT_NEAR(var, 1e-14, 0.05 * 1e-14) << "axis " << i;
  }
  EXPECT_EQ(s.magnetometer.sigma_t, 100e-9);  // handed to the estimators
  // The field is required with the magnetometer on; off, there is no reading.
  EXPECT_THROW(plant.sense(PlantEnvironment{}), std::invalid_argument);
  VehiclePlant off(sphere_at_rest());
  EXPECT_FALSE(off.sense(env).magnetometer.valid);
}

TEST(MagnetorquersInThePlant, TorqueIsDipoleCrossFieldSaturatedAndNormalToTheField) {
  // m = (3, −20, 1) A·m² against a 10 A·m² limit per axis → (3, −10, 1); τ = m × B held over Ts:
  // Δω = I⁻¹ τ Ts exactly for a sphere at rest (RK4 integrates a constant exactly; 1e-12 relative).
  PlantParams p = sphere_at_rest();
  p.magnetorquers = true;
  p.magnetorquer.max_dipole_a_m2 = Vec3::Constant(10.0);
  VehiclePlant plant(p);
  PlantEnvironment env;
  env.b_eci_t = Vec3(2e-5, -1e-5, 3e-5);
  plant.sense(env);
  ActuatorCommand c;
  c.dipole_body_a_m2 = Vec3(3.0, -20.0, 1.0);
  plant.step(c);
  const Vec3 m(3.0, -10.0, 1.0);
  const Vec3 tau = m.cross(env.b_eci_t);
  EXPECT_EQ(plant.last_applied().dipole_body_a_m2, m);
  EXPECT_EQ(plant.last_applied().magnetorquer_torque_body_nm, tau);
  EXPECT_LT(std::abs(tau.dot(env.b_eci_t)), 1e-15 * tau.norm() * env.b_eci_t.norm());  // τ ⟂ B
  const Vec3 dw = tau / 15.0 * p.dynamics.period_s;
  EXPECT_LT((plant.truth().w_body_rad_s - dw).norm(), 1e-12 * dw.norm());
  // A dipole command to a vehicle without magnetorquers is refused; so are bad limits.
  VehiclePlant none(sphere_at_rest());
  none.sense(env);
  EXPECT_THROW(none.step(c), std::invalid_argument);
  p.magnetorquer.max_dipole_a_m2 = Vec3(1.0, 0.0, 1.0);
  EXPECT_THROW(VehiclePlant{p}, std::invalid_argument);
}

// ½ ωᵀ I ω of the plant's truth.
double kinetic_energy(const VehiclePlant& plant) {
  const Vec3& w = plant.truth().w_body_rad_s;
  return 0.5 * w.dot(plant.params().dynamics.inertia_kg_m2 * w);
}

TEST(MagnetorquersInThePlant, BDotThroughThePlantNeverAddsKineticEnergy) {
  // The §III inertia tumbling at 5°/s nearly normal to an inertially fixed 40 µT field (ω·B̂ = −0.04
  // ‖ω‖), both B-dot forms closed through the plant's magnetometer (noise-free) and magnetorquers
  // (100 A·m² per axis: about the unsaturated command at the start). ω·τ = −k ‖ω × B‖² ≤ 0 at the
  // start of every step and the torque is held over Ts = 0.1 s while the attitude turns by 9 mrad:
  // the energy may not grow beyond round-off (1e-12 relative per step) on any of 20 000 steps. The
  // torque is normal to B, so H·B̂ is conserved and only the rate carrying it can stay; here its
  // share of the energy is < 1 %, and with the time constant I/(k‖B‖²) ≈ 400 s (k = 3e7) 2000 s is
  // five of them: the energy must have fallen below a tenth.
  for (bool gyro_aided : {true, false}) {
    PlantParams p = sphere_at_rest();
    p.dynamics.inertia_kg_m2 = Vec3(18.5, 18.5, 12.0).asDiagonal();
    p.initial_state.w_body_rad_s = 5.0 * kDeg * Vec3(0.8, 0.6, 0.0);
    p.sensors.magnetometer = true;
    p.magnetorquers = true;
    p.magnetorquer.max_dipole_a_m2 = Vec3::Constant(100.0);
    VehiclePlant plant(p);
    PlantEnvironment env;
    env.b_eci_t = Vec3(1.6e-5, -2.4e-5, 2.7e-5);
    const double e0 = kinetic_energy(plant);
    double e = e0;
    Vec3 b_before = Vec3::Zero();
    SensorReadings s;
    for (int k = 0; k < 20000; ++k) {
      plant.sense(env, s);
      ActuatorCommand c;
      if (gyro_aided) {
        c.dipole_body_a_m2 = saturate_dipole(bdot_dipole_from_rate(s.magnetometer.b_body_t, s.gyro.w_body_rad_s, 3e7), p.magnetorquer);
      } else if (k > 0) {
        c.dipole_body_a_m2 = saturate_dipole(bdot_dipole(s.magnetometer.b_body_t, b_before, p.dynamics.period_s, 3e7), p.magnetorquer);
      }
      b_before = s.magnetometer.b_body_t;
      plant.step(c);
      const double e_next = kinetic_energy(plant);
      ASSERT_LE(e_next, e * (1.0 + 1e-12)) << (gyro_aided ? "gyro-aided" : "classic") << ", step " << k;
      e = e_next;
    }
    EXPECT_LT(e, 0.1 * e0) << (gyro_aided ? "gyro-aided" : "classic");
  }
}

TEST(MagnetorquersInThePlant, CrossProductLawRemovesWheelMomentumNormalToTheField) {
  // Three ideal wheels spinning with momentum h in body axes, the body at rest, zero wheel torque:
  // the law's dipole gives an external torque τ = −k (h − (h·B̂) B̂) (magnetic_control.hpp), so over
  // one step the total angular momentum H = I ω + h changes by τ Ts: normal to B, opposite to the
  // wheels' momentum normal to B. 1e-9 relative: the RK4 substeps and the body's small rotation.
  PlantParams p = sphere_at_rest();
  p.dynamics.wheel_axes_body = WheelAxes::Identity(3, 3);
  p.dynamics.wheel.model = WheelModel::kIdeal;
  p.dynamics.wheel.coulomb_friction_nm = 0.0;
  p.dynamics.wheel.viscous_friction_nm_s_rad = 0.0;
  p.initial_state.wheel_speed_rad_s = WheelVector(3);
  p.initial_state.wheel_speed_rad_s << 20.0, -35.0, 10.0;
  p.sensors.magnetometer = true;
  p.magnetorquers = true;
  p.magnetorquer.max_dipole_a_m2 = Vec3::Constant(100.0);
  VehiclePlant plant(p);
  PlantEnvironment env;
  env.b_eci_t = Vec3(1.6e-5, -2.4e-5, 2.7e-5);
  const SensorReadings s = plant.sense(env);
  const double iw = p.dynamics.wheel.inertia_kg_m2;
  const Vec3 h = iw * Vec3(20.0, -35.0, 10.0);
  const double k = 2e-3;
  ActuatorCommand c;
  c.wheel = WheelVector::Zero(3);
  c.dipole_body_a_m2 = cross_product_dipole(s.magnetometer.b_body_t, h, Vec3::Zero(), k);
  ASSERT_LT(c.dipole_body_a_m2.cwiseAbs().maxCoeff(), 100.0);  // unsaturated: the closed form holds
  plant.step(c);
  const DynamicsState& x = plant.truth();
  const Vec3 h_total = attitude_matrix(x.q_body_eci).transpose() *
                       (p.dynamics.inertia_kg_m2 * x.w_body_rad_s + iw * x.wheel_speed_rad_s);  // ECI
  const Vec3 dh = h_total - h;  // the body starts equal to ECI
  const Vec3 b = env.b_eci_t.normalized();
  const Vec3 h_normal = h - h.dot(b) * b;
  const Vec3 expected = -k * h_normal * p.dynamics.period_s;
  EXPECT_LT((dh - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT(std::abs(dh.dot(b)), 1e-9 * expected.norm());
  EXPECT_LT(dh.dot(h_normal), 0.0);
}

TEST(MagnetometerAsAVectorObservation, MekfConvergesOnSunAndFieldAndRefusesZeroNoise) {
  // A 5° initial error with a matching initial covariance ((5°)² per axis), no propagation, the Sun
  // and the field read without noise but weighted with σ = 100 nT: after 50 updates the error is
  // below 1e-3° (each update shrinks it by the Kalman gain; the two directions fix all axes).
  const Quaternion q_true = Quaternion(0.1, -0.3, 0.2, 0.9).normalized();
  const Vec3 sun_eci = Vec3(1.0, 0.2, -0.1).normalized();
  const Vec3 b_eci = Vec3(1.6e-5, -2.4e-5, 2.7e-5);
  MekfParameters mp;
  mp.mode = MekfMode::kAttitudeOnly;
  mp.initial_attitude_variance = (5.0 * kDeg) * (5.0 * kDeg);
  Mekf f(mp, compose(from_axis_angle(Vec3(0.3, 0.9, -0.2).normalized(), 5.0 * kDeg), q_true));
  MagnetometerReading mag;
  mag.valid = true;
  mag.b_body_t = attitude_matrix(q_true) * b_eci;
  mag.sigma_t = 100e-9;
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(f.update_vector(attitude_matrix(q_true) * sun_eci, sun_eci, 3.5e-6 * Mat3::Identity()), StepResult::kApplied);
    ASSERT_EQ(f.update_magnetometer(mag, b_eci), StepResult::kApplied);
  }
  EXPECT_LT(angle_between(f.attitude(), q_true) / kDeg, 1e-3);
  mag.sigma_t = 0.0;
  EXPECT_EQ(f.update_magnetometer(mag, b_eci), StepResult::kRejectedSingular);
  mag.valid = false;
  EXPECT_EQ(f.update_magnetometer(mag, b_eci), StepResult::kNoData);
}

TEST(MagnetometerAsAVectorObservation, QMethodWithTheFieldAndOneOtherVectorIsExact) {
  // Noise-free readings: the q-method's optimum is the true attitude (loss zero), with the Sun and
  // the field only (the Earth sensor has no data), and with all three. 1e-9 rad: the eigen solver.
  const Quaternion q_true = Quaternion(0.1, -0.3, 0.2, 0.9).normalized();
  const Vec3 sun_eci = Vec3(1.0, 0.2, -0.1).normalized();
  const Vec3 nadir_eci = Vec3(-0.2, -1.0, 0.3).normalized();
  const Vec3 b_eci = Vec3(1.6e-5, -2.4e-5, 2.7e-5);
  const Mat3 a = attitude_matrix(q_true);
  const auto reading = [](const Vec3& body) {
    VectorReading r;
    r.valid = true;
    r.angles = angles_from_direction(body);
    r.sigma_azimuth_rad = r.sigma_elevation_rad = 0.1 * kDeg;
    return r;
  };
  MagnetometerReading mag;
  mag.valid = true;
  mag.b_body_t = a * b_eci;
  mag.sigma_t = 100e-9;
  VectorReading earth = reading(a * nadir_eci);
  for (bool with_earth : {false, true}) {
    earth.valid = with_earth;
    QMethodObserver q;
    const QMethodResult r = q.update(reading(a * sun_eci), sun_eci, earth, nadir_eci, mag, b_eci);
    ASSERT_TRUE(r.valid);
    EXPECT_LT(angle_between(q.estimate(), q_true), 1e-9) << (with_earth ? "three vectors" : "Sun and field");
  }
  // One vector alone does not fix the attitude.
  QMethodObserver q;
  earth.valid = false;
  VectorReading dark = reading(a * sun_eci);
  dark.valid = false;
  EXPECT_FALSE(q.update(dark, sun_eci, earth, nadir_eci, mag, b_eci).valid);
}

}  // namespace
}  // namespace formsim::vehicle
