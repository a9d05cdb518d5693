#include "sim/dispersions.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>
#include <string>

#include "environment/constants.hpp"
#include "vehicle/attitude.hpp"
#include "vehicle/random.hpp"

namespace formsim::sim {
namespace {

using vehicle::Mat3;
using vehicle::Vec3;

// Stream ids above vehicle::NoiseStream's (1…9): one per dispersed quantity.
enum class Quantity : std::uint32_t {
  kInertia = 0x100,
  kInitialAttitude,
  kInitialRate,
  kSunSensor,
  kHorizonSensor,
  kStarTracker,
  kGyro,
  kThruster,
  kSunMisalignment,
  kHorizonMisalignment,
  kWheelFriction,
  kBeaconNoise,
  kFormationOffset,
  kStarTrackerMisalignment,
  kGyroMisalignment,
};

vehicle::Rng stream(const Scenario& sc, VehicleId id, Quantity q) {
  return vehicle::Rng::for_stream(sc.seed, id, static_cast<vehicle::NoiseStream>(q));
}

double percent(const TableReader& t, const std::string& key, double max) {
  const double v = t.number(key, 0.0);
  if (!(v >= 0.0 && v <= max)) t.fail(key, "must be in [0, " + std::to_string(static_cast<int>(max)) + "] (1 sigma, %)");
  return v;
}

double sigma(const TableReader& t, const std::string& key, double max) {
  const double v = t.number(key, 0.0);
  if (!(v >= 0.0 && v <= max)) t.fail(key, "must be a 1-sigma value in [0, " + std::to_string(max) + "]");
  return v;
}

// 1 + σ/100 g, redrawn while not positive (σ ≤ 30 %: below 3.3σ, p < 1e-3 per draw).
double scale(vehicle::Rng& rng, double sigma_percent) {
  for (;;) {
    const double f = 1.0 + sigma_percent / 100.0 * rng.gaussian();
    if (f > 0.0) return f;
  }
}

Vec3 gaussian3(vehicle::Rng& rng, double s) {
  const double x = rng.gaussian(s), y = rng.gaussian(s), z = rng.gaussian(s);
  return Vec3(x, y, z);
}

Mat3 draw_inertia(const Scenario& sc, const VehicleSpec& v) {
  const DispersionSpec& d = sc.dispersions;
  vehicle::Rng rng = stream(sc, v.id, Quantity::kInertia);
  for (int attempt = 0; attempt < 100; ++attempt) {
    Mat3 j = v.plant.dynamics.inertia_kg_m2;
    for (int i = 0; i < 3; ++i) j(i, i) *= 1.0 + d.inertia_percent / 100.0 * rng.gaussian();
    for (int i = 0; i < 3; ++i) {
      for (int k = i + 1; k < 3; ++k) {
        const double e = rng.gaussian(d.inertia_product_kg_m2);
        j(i, k) += e;
        j(k, i) += e;
      }
    }
    // A physical inertia: positive definite and the triangle inequality J_a + J_b ≥ J_c.
    const Vec3 m = Eigen::SelfAdjointEigenSolver<Mat3>(j).eigenvalues();
    if (m.minCoeff() > 0.0 && m(0) + m(1) >= m(2)) return j;
  }
  throw ScenarioError(sc.file, 0, "dispersions", "no physical inertia of vehicle " + std::to_string(v.id) +
                                                     " in 100 draws: the inertia dispersions are too wide");
}

// Sensor misalignments (Sun and horizon sensor, star tracker, gyro), wheel friction and the LOS
// sensor's noise: the truth changes, what the vehicle believes (the mounting its readings state,
// the friction its wheel driver compensates, the σ_m of its LOS covariance) stays nominal.
void disperse_sensors_and_wheels(const Scenario& sc, VehicleSpec& v, nlohmann::json& r) {
  const DispersionSpec& d = sc.dispersions;
  vehicle::PlantParams& p = v.plant;
  if (d.sensor_misalignment_deg > 0.0) {
    const auto draw = [&](Quantity q) {
      vehicle::Rng rng = stream(sc, v.id, q);
      return gaussian3(rng, d.sensor_misalignment_deg * environment::kDegToRad);
    };
    const Vec3 sun = draw(Quantity::kSunMisalignment), horizon = draw(Quantity::kHorizonMisalignment);
    p.sun_sensor.misalignment = vehicle::from_rotation_vector(sun);
    p.horizon_sensor.misalignment = vehicle::from_rotation_vector(horizon);
    const Vec3 s = sun / environment::kDegToRad, h = horizon / environment::kDegToRad;
    r["sensor_misalignment_deg"] = {{"sun", {s.x(), s.y(), s.z()}}, {"horizon", {h.x(), h.y(), h.z()}}};
  }
  const auto misalign = [&](double sigma_deg, Quantity q, std::optional<vehicle::Quaternion>& misalignment,
                            const char* key) {
    if (!(sigma_deg > 0.0)) return;
    vehicle::Rng rng = stream(sc, v.id, q);
    const Vec3 a = gaussian3(rng, sigma_deg * environment::kDegToRad);
    misalignment = vehicle::from_rotation_vector(a);
    const Vec3 deg = a / environment::kDegToRad;
    r[key] = {deg.x(), deg.y(), deg.z()};
  };
  misalign(d.star_tracker_misalignment_deg, Quantity::kStarTrackerMisalignment, p.star_tracker.misalignment,
           "star_tracker_misalignment_deg");
  misalign(d.gyro_misalignment_deg, Quantity::kGyroMisalignment, p.gyro.misalignment, "gyro_misalignment_deg");
  if (d.wheel_friction_percent > 0.0) {
    vehicle::Rng rng = stream(sc, v.id, Quantity::kWheelFriction);
    const double coulomb = scale(rng, d.wheel_friction_percent);
    const double viscous = scale(rng, d.wheel_friction_percent);
    p.driver_wheel = p.dynamics.wheel;
    p.dynamics.wheel.coulomb_friction_nm *= coulomb;
    p.dynamics.wheel.viscous_friction_nm_s_rad *= viscous;
    r["wheel_friction_scale"] = {{"coulomb", coulomb}, {"viscous", viscous}};
  }
  if (d.beacon_noise_percent > 0.0) {
    vehicle::Rng rng = stream(sc, v.id, Quantity::kBeaconNoise);
    const double f = scale(rng, d.beacon_noise_percent);
    p.beacon_sensor.stated_sigma_m_rad = p.beacon_sensor.sigma_m_rad;
    p.beacon_sensor.sigma_m_rad *= f;
    r["beacon_noise_scale"] = f;
  }
  if (d.formation_offset_m > 0.0) {  // where the vehicle starts in the formation (its beacon, LOS)
    vehicle::Rng rng = stream(sc, v.id, Quantity::kFormationOffset);
    const Vec3 dr = gaussian3(rng, d.formation_offset_m);
    p.initial_state.r_eci_m += dr;
    r["formation_offset_m"] = {dr.x(), dr.y(), dr.z()};
  }
}

nlohmann::json disperse_vehicle(const Scenario& sc, VehicleSpec& v) {
  const DispersionSpec& d = sc.dispersions;
  nlohmann::json r = nlohmann::json::object();
  vehicle::PlantParams& p = v.plant;
  if (d.inertia_percent > 0.0 || d.inertia_product_kg_m2 > 0.0) {
    v.onboard_inertia_kg_m2 = p.dynamics.inertia_kg_m2;
    p.dynamics.inertia_kg_m2 = draw_inertia(sc, v);
    const Mat3& j = p.dynamics.inertia_kg_m2;
    r["inertia_kg_m2"] = {{j(0, 0), j(0, 1), j(0, 2)}, {j(1, 0), j(1, 1), j(1, 2)}, {j(2, 0), j(2, 1), j(2, 2)}};
  }
  if (d.initial_attitude_deg > 0.0) {
    vehicle::Rng rng = stream(sc, v.id, Quantity::kInitialAttitude);
    const Vec3 a = gaussian3(rng, d.initial_attitude_deg * environment::kDegToRad);
    p.initial_state.q_body_eci = vehicle::compose(vehicle::from_rotation_vector(a), p.initial_state.q_body_eci);
    const Vec3 deg = a / environment::kDegToRad;
    r["initial_attitude_rotation_deg"] = {deg.x(), deg.y(), deg.z()};
  }
  if (d.initial_rate_deg_s > 0.0) {
    vehicle::Rng rng = stream(sc, v.id, Quantity::kInitialRate);
    const Vec3 dw = gaussian3(rng, d.initial_rate_deg_s * environment::kDegToRad);
    p.initial_state.w_body_rad_s += dw;
    const Vec3 deg = dw / environment::kDegToRad;
    r["initial_rate_offset_deg_s"] = {deg.x(), deg.y(), deg.z()};
  }
  if (d.sensor_noise_percent > 0.0) {
    const auto draw = [&](Quantity q) {
      vehicle::Rng rng = stream(sc, v.id, q);
      return scale(rng, d.sensor_noise_percent);
    };
    const double sun = draw(Quantity::kSunSensor), horizon = draw(Quantity::kHorizonSensor);
    const double star = draw(Quantity::kStarTracker), gyro = draw(Quantity::kGyro);
    p.sun_sensor.sigma_rad *= sun;
    p.horizon_sensor.sigma_rad *= horizon;
    p.star_tracker.sigma_total_rad *= star;
    p.gyro.sigma_v_rad_s *= gyro;
    p.gyro.sigma_u_rad_s2 *= gyro;
    r["sensor_noise_scale"] = {{"sun", sun}, {"horizon", horizon}, {"star_tracker", star}, {"gyro", gyro}};
  }
  disperse_sensors_and_wheels(sc, v, r);
  if (d.thruster_magnitude_percent > 0.0) {
    vehicle::Rng rng = stream(sc, v.id, Quantity::kThruster);
    const double f = scale(rng, d.thruster_magnitude_percent);
    p.thrusters.max_thrust_n *= f;
    r["thruster_magnitude_scale"] = f;
  }
  return r;
}

}  // namespace

bool DispersionSpec::any() const {
  return inertia_percent > 0.0 || inertia_product_kg_m2 > 0.0 || initial_attitude_deg > 0.0 ||
         initial_rate_deg_s > 0.0 || sensor_noise_percent > 0.0 || thruster_magnitude_percent > 0.0 ||
         sensor_misalignment_deg > 0.0 || wheel_friction_percent > 0.0 || beacon_noise_percent > 0.0 ||
         formation_offset_m > 0.0 || star_tracker_misalignment_deg > 0.0 || gyro_misalignment_deg > 0.0;
}

DispersionSpec read_dispersions(const TableReader& root) {
  DispersionSpec d;
  const std::optional<TableReader> t = root.table("dispersions");
  if (!t) return d;
  d.inertia_percent = percent(*t, "inertia_percent", 30.0);
  d.inertia_product_kg_m2 = sigma(*t, "inertia_product_kg_m2", 1e6);
  d.initial_attitude_deg = sigma(*t, "initial_attitude_deg", 180.0);
  d.initial_rate_deg_s = sigma(*t, "initial_rate_deg_s", 360.0);
  d.sensor_noise_percent = percent(*t, "sensor_noise_percent", 30.0);
  d.thruster_magnitude_percent = percent(*t, "thruster_magnitude_percent", 30.0);
  d.sensor_misalignment_deg = sigma(*t, "sensor_misalignment_deg", 10.0);
  d.star_tracker_misalignment_deg = sigma(*t, "star_tracker_misalignment_deg", 10.0);
  d.gyro_misalignment_deg = sigma(*t, "gyro_misalignment_deg", 10.0);
  d.wheel_friction_percent = percent(*t, "wheel_friction_percent", 30.0);
  d.beacon_noise_percent = percent(*t, "beacon_noise_percent", 30.0);
  d.formation_offset_m = sigma(*t, "formation_offset_m", 1e4);
  t->reject_unknown_keys();
  return d;
}

Scenario disperse(const Scenario& scenario, nlohmann::json& record) {
  record = nullptr;
  if (!scenario.dispersions.any()) return scenario;
  Scenario sc = scenario;
  record = nlohmann::json::object();
  for (VehicleSpec& v : sc.vehicles) record[std::to_string(v.id)] = disperse_vehicle(sc, v);
  return sc;
}

}  // namespace formsim::sim
