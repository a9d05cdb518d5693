// The vehicle plant aggregate (vehicle/plant.hpp): determinism, occultation geometry, the torque
// path through the wheel driver, the sensor suite switches, input checks and no heap allocation in
// the hot loop.
#include "vehicle/plant.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

// Counting global allocator for the allocation check below (it forwards to malloc/free, so every
// other test in this executable is unaffected). Only this file may replace operator new.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC 12 with -fsanitize=address inlines the replacement delete into gtest's `new TestClass` and
// then reports malloc/free as mismatched with ::operator new: a false positive (both replacements
// below use malloc/free), so that one diagnostic is off for these definitions.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace formsim::vehicle {
namespace {

constexpr double kAu = 149597870700.0;

PlantParams params_with(std::uint64_t seed) {
  PlantParams p;
  p.scenario_seed = seed;
  p.vehicle_index = 1;
  p.initial_state.q_body_eci = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  p.initial_state.w_body_rad_s = Vec3(0.01, -0.02, 0.005);
  return p;
}

PlantEnvironment environment_with_beacons() {
  PlantEnvironment env;
  env.beacons = {{2, Vec3(100.0, 9.4e6 + 50.0, 20.0)}, {3, Vec3(-80.0, 9.4e6 - 30.0, 60.0)}};
  return env;
}

ActuatorCommand command_at(int k) {
  ActuatorCommand c;
  c.wheel.resize(3);
  c.wheel << 0.02 * std::sin(0.05 * k), -0.01, 0.015 * std::cos(0.03 * k);
  c.thruster_torque_body_nm = Vec3(0.001, 0.0, -0.002);
  return c;
}

// Every double of a reading set, in a fixed order, for bitwise comparison.
std::vector<double> flatten(const SensorReadings& r) {
  std::vector<double> v = {double(r.sun.valid), r.sun.angles.azimuth_rad, r.sun.angles.elevation_rad,
                           double(r.earth.valid), r.earth.angles.azimuth_rad, r.earth.angles.elevation_rad};
  for (int i = 0; i < 4; ++i) v.push_back(r.star_tracker.q_body_eci[i]);
  for (int i = 0; i < 3; ++i) v.push_back(r.gyro.w_body_rad_s[i]);
  for (int i = 0; i < 3; ++i) v.push_back(r.gps.r_eci_m[i]);
  for (const BeaconReading& b : r.beacons) {
    v.push_back(b.target_vehicle);
    v.push_back(b.alpha);
    v.push_back(b.beta);
    for (int i = 0; i < 9; ++i) v.push_back(b.covariance.data()[i]);
  }
  for (Eigen::Index i = 0; i < r.wheels.speed_rad_s.size(); ++i) {
    v.push_back(r.wheels.speed_rad_s[i]);
    v.push_back(r.wheels.torque_mean_nm[i]);
  }
  return v;
}

std::vector<double> run(std::uint64_t seed, int ticks) {
  VehiclePlant plant(params_with(seed));
  const PlantEnvironment env = environment_with_beacons();
  std::vector<double> all;
  SensorReadings r;
  for (int k = 0; k < ticks; ++k) {
    plant.sense(env, r);
    const std::vector<double> v = flatten(r);
    all.insert(all.end(), v.begin(), v.end());
    plant.step(command_at(k));
  }
  const DynamicsState& x = plant.truth();
  for (int i = 0; i < 4; ++i) all.push_back(x.q_body_eci[i]);
  for (int i = 0; i < 3; ++i) all.push_back(x.w_body_rad_s[i]);
  return all;
}

TEST(Plant, SameSeedGivesIdenticalBits) {
  const std::vector<double> a = run(5, 300);
  const std::vector<double> b = run(5, 300);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "value " << i;  // bitwise (no NaN)
  const std::vector<double> c = run(6, 300);
  ASSERT_EQ(a.size(), c.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != c[i];
  EXPECT_GT(differ, static_cast<int>(a.size() / 2));  // another seed: different noise almost everywhere
}

bool sun_valid_at(const Vec3& r_eci_m, ShadowModel model) {
  PlantParams p = params_with(1);
  p.initial_state.r_eci_m = r_eci_m;
  p.sun_sensor.shadow = model;
  VehiclePlant plant(p);
  PlantEnvironment env;
  env.r_sun_eci_m = Vec3(kAu, 0.0, 0.0);
  return plant.sense(env).sun.valid;
}

TEST(Plant, SunSensorHasNoDataInTheEarthsShadow) {
  // GIVEN the Sun along +x at 1 AU (§VIII, 21 March).
  for (ShadowModel model : {ShadowModel::kCylindrical, ShadowModel::kConical}) {
    // Behind the Earth on the Sun line, 7000 km from the centre: deep shadow, no data.
    EXPECT_FALSE(sun_valid_at(Vec3(-7.0e6, 0.0, 0.0), model));
    EXPECT_FALSE(sun_valid_at(Vec3(-9.0e6, 3.0e6, 0.0), model));  // 3000 km off the axis < R⊕
    // On the day side, and behind the Earth but 7000 km off the shadow axis (> R⊕ = 6378 km).
    EXPECT_TRUE(sun_valid_at(Vec3(7.0e6, 0.0, 0.0), model));
    EXPECT_TRUE(sun_valid_at(Vec3(-7.0e6, 0.0, 7.0e6), model));
  }
}

TEST(Plant, TorqueCommandsReachTheWheelsThroughTheDriver) {
  PlantParams p = params_with(2);
  p.initial_state.wheel_speed_rad_s = WheelVector(3);
  p.initial_state.wheel_speed_rad_s << 50.0, -30.0, 0.0;
  VehiclePlant plant(p);
  ActuatorCommand c;
  c.wheel.resize(3);
  c.wheel << 0.05, 0.05, -0.05;
  plant.step(c);
  const WheelVector& m = plant.last_applied().wheel_torque_mean_nm;
  // The driver inverts eq. 5–6 at the speed at the start of the period; over Ts the speed moves by
  // ≈ 0.13 rad/s, changing the viscous term by 1.6e-4 N·m (0.3 % of 0.05): bound 1 %.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m[i], c.wheel[i], 0.01 * 0.05) << "wheel " << i;
  // The wheel tachometer reports the same mean torque and the true speeds.
  const SensorReadings r = plant.sense(PlantEnvironment());
  ASSERT_TRUE(r.wheels.valid);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.wheels.torque_mean_nm[i], m[i]);
    EXPECT_EQ(r.wheels.speed_rad_s[i], plant.truth().wheel_speed_rad_s[i]);
  }
}

TEST(Plant, ThrusterTorqueIsQuantisedInPulsedMode) {
  PlantParams p = params_with(3);
  p.thrusters.mode = ThrusterMode::kPulsed;
  VehiclePlant plant(p);
  ActuatorCommand c;
  c.thruster_torque_body_nm = Vec3(0.0123, -0.7, 0.0);
  plant.step(c);
  EXPECT_EQ(plant.last_applied().thruster_torque_body_nm, Vec3(0.01, -0.5, 0.0));
}

TEST(Plant, MissingSensorsGiveNoData) {
  PlantParams p = params_with(4);
  p.sensors = SensorSuite{false, false, false, false, false, false, false};
  VehiclePlant plant(p);
  const SensorReadings r = plant.sense(environment_with_beacons());
  EXPECT_FALSE(r.sun.valid);
  EXPECT_FALSE(r.earth.valid);
  EXPECT_FALSE(r.star_tracker.valid);
  EXPECT_FALSE(r.gyro.valid);
  EXPECT_FALSE(r.gps.valid);
  EXPECT_TRUE(r.beacons.empty());
  EXPECT_FALSE(r.wheels.valid);
  // With the full suite every sensor has data and both beacons are seen.
  VehiclePlant full(params_with(4));
  const SensorReadings f = full.sense(environment_with_beacons());
  EXPECT_TRUE(f.sun.valid && f.earth.valid && f.star_tracker.valid && f.gyro.valid && f.gps.valid && f.wheels.valid);
  EXPECT_EQ(f.beacons.size(), 2u);
}

TEST(Plant, EnvironmentTorquesEnterTheDynamicsOnlyWhenSwitchedOn) {
  // A spherical body (I = 15 kg·m² · 1, so ω × Iω = 0) at rest, no wheels, no gravity gradient, a
  // residual dipole m in a field B: the torque m × B, held by the plant over the step, gives
  // Δω = I⁻¹ (m × B) Ts exactly (RK4 integrates a constant exactly); 1e-12 relative is round-off.
  PlantParams p = params_with(6);
  p.dynamics.inertia_kg_m2 = 15.0 * Mat3::Identity();
  p.initial_state.w_body_rad_s = Vec3::Zero();
  p.initial_state.q_body_eci = Quaternion::identity();
  p.dynamics.wheel_axes_body = WheelAxes(3, 0);
  p.dynamics.disturbances.gravity_gradient = false;
  p.environment_torques.residual_dipole = true;
  p.environment_torques.dipole_body_a_m2 = Vec3(0.1, 0.2, -0.3);
  VehiclePlant plant(p);
  PlantEnvironment env;
  env.b_eci_t = Vec3(2e-5, -1e-5, 3e-5);
  plant.sense(env);
  const Vec3 tau = p.environment_torques.dipole_body_a_m2.cross(env.b_eci_t);
  EXPECT_EQ(plant.environment_torques().dipole, tau);
  EXPECT_EQ(plant.environment_torques().srp, Vec3::Zero());
  plant.step(ActuatorCommand{});
  const Vec3 dw = p.dynamics.inertia_kg_m2.inverse() * tau * p.dynamics.period_s;
  EXPECT_LT((plant.truth().w_body_rad_s - dw).norm(), 1e-12 * dw.norm());
  EXPECT_EQ(plant.last_applied().thruster_torque_body_nm, Vec3::Zero());  // telemetry: thrusters only
  // The field is required with the dipole on.
  EXPECT_THROW(plant.sense(PlantEnvironment{}), std::invalid_argument);
  // Off (the default): the body stays at rest, bit for bit.
  p.environment_torques = EnvironmentTorqueParams{};
  VehiclePlant off(p);
  off.sense(env);
  off.step(ActuatorCommand{});
  EXPECT_EQ(off.truth().w_body_rad_s, Vec3::Zero());
  // SRP without panels is refused with the parameter named.
  p.environment_torques.srp = true;
  EXPECT_THROW(VehiclePlant{p}, std::invalid_argument);
}

TEST(Plant, RejectsBadCommandsAndParameters) {
  VehiclePlant plant(params_with(5));
  ActuatorCommand wrong_size;
  wrong_size.wheel = WheelVector::Zero(2);
  EXPECT_THROW(plant.step(wrong_size), std::invalid_argument);
  ActuatorCommand nan_torque;
  nan_torque.thruster_torque_body_nm = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(plant.step(nan_torque), std::invalid_argument);

  PlantParams ideal = params_with(5);
  ideal.dynamics.wheel.model = WheelModel::kIdeal;
  VehiclePlant ideal_plant(ideal);
  ActuatorCommand duty;
  duty.wheel_kind = WheelCommandKind::kDutyCycle;
  EXPECT_THROW(ideal_plant.step(duty), std::invalid_argument);

  PlantParams bad = params_with(5);
  bad.gyro.sample_period_s = 0.2;
  EXPECT_THROW(VehiclePlant{bad}, std::invalid_argument);
}

TEST(Plant, StepAndSenseDoNotAllocateAfterWarmUp) {
  VehiclePlant plant(params_with(7));
  const PlantEnvironment env = environment_with_beacons();
  SensorReadings r;
  plant.sense(env, r);  // first call sizes the beacon vector
  const ActuatorCommand c = command_at(0);
  plant.step(c);
  // The counter is live: an allocation that escapes (volatile) is counted.
  const long probe = g_allocations.load();
  void* volatile block = ::operator new(16);
  ::operator delete(block);
  ASSERT_EQ(g_allocations.load() - probe, 1);
  const long before = g_allocations.load();
  for (int k = 0; k < 100; ++k) {
    plant.sense(env, r);
    plant.step(c);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace formsim::vehicle
