#include "vehicle/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace formsim::vehicle {

namespace {

void require(bool ok, const std::string& name, const char* rule) {
  if (!ok) throw std::invalid_argument(name + " " + rule);
}

void require_fov(double half_fov_rad, const std::string& name) {
  require(std::isfinite(half_fov_rad) && half_fov_rad > 0.0 && half_fov_rad <= environment::kPi, name,
          "must be in (0, pi]");
}

void require_mounting(const Mounting& m, const std::string& name) {
  require(m.q_sensor_body.is_unit(1e-9), name, "must be a unit quaternion");
}

// Azimuth in (−π, π], elevation in [−π/2, π/2]: noise may push the elevation past a pole, which is
// the same direction seen with the azimuth turned by π.
DirectionAngles wrapped(DirectionAngles m) {
  if (m.elevation_rad > environment::kHalfPi) {
    m.elevation_rad = environment::kPi - m.elevation_rad;
    m.azimuth_rad += environment::kPi;
  } else if (m.elevation_rad < -environment::kHalfPi) {
    m.elevation_rad = -environment::kPi - m.elevation_rad;
    m.azimuth_rad += environment::kPi;
  }
  m.azimuth_rad = std::remainder(m.azimuth_rad, environment::kTwoPi);
  return m;
}

// q̄_sensor_body of the sensor's actual axes: the stated mounting, or δq̄ ⊗ it when misaligned.
Quaternion actual_axes(const Mounting& stated, const std::optional<Quaternion>& misalignment) {
  return misalignment ? compose(*misalignment, stated.q_sensor_body) : stated.q_sensor_body;
}

// Angles of a unit direction in sensor axes with additive noise (n_az, n_el), eq. 1.
VectorReading angle_reading(const Vec3& e_sensor, bool has_data, double cos_half_fov, double n_az, double n_el,
                            double sigma_rad, const Mounting& mounting) {
  VectorReading r;
  r.mounting = mounting;
  r.sigma_azimuth_rad = sigma_rad;
  r.sigma_elevation_rad = sigma_rad;
  r.valid = has_data && in_field_of_view(e_sensor, cos_half_fov);
  if (!r.valid) return r;
  DirectionAngles m = angles_from_direction(e_sensor);
  m.azimuth_rad += n_az;
  m.elevation_rad += n_el;
  r.angles = wrapped(m);
  return r;
}

}  // namespace

bool in_field_of_view(const Vec3& e_sensor_unit, double cos_half_fov) { return e_sensor_unit.z() >= cos_half_fov; }

// ---- Sun sensor ----
SunSensor::SunSensor(const SunSensorParams& params, Rng rng) : p_(params), rng_(rng) {
  require(std::isfinite(p_.sigma_rad) && p_.sigma_rad >= 0.0, "SunSensorParams.sigma_rad", "must be >= 0");
  require_fov(p_.half_fov_rad, "SunSensorParams.half_fov_rad");
  require_mounting(p_.mounting, "SunSensorParams.mounting.q_sensor_body");
  require(p_.albedo >= 0.0 && p_.albedo <= 1.0, "SunSensorParams.albedo", "must be in [0, 1]");
  require(p_.shadow == ShadowModel::kCylindrical || p_.shadow == ShadowModel::kConical, "SunSensorParams.shadow",
          "is unknown");
  require(std::isfinite(p_.min_sun_fraction) && p_.min_sun_fraction > 0.0 && p_.min_sun_fraction <= 1.0,
          "SunSensorParams.min_sun_fraction", "must be in (0, 1]");
  cos_half_fov_ = p_.half_fov_rad >= environment::kPi ? -1.0 : std::cos(p_.half_fov_rad);
}

VectorReading SunSensor::measure(const Quaternion& q_body_eci, const Vec3& sun_direction_eci, bool illuminated) {
  const double n_az = rng_.gaussian(p_.sigma_rad);
  const double n_el = rng_.gaussian(p_.sigma_rad);
  const Vec3 e = attitude_matrix(compose(actual_axes(p_.mounting, p_.misalignment), q_body_eci)) * sun_direction_eci.normalized();
  return angle_reading(e, illuminated, cos_half_fov_, n_az, n_el, p_.sigma_rad, p_.mounting);
}

// ---- Horizon sensor ----
HorizonSensor::HorizonSensor(const HorizonSensorParams& params, Rng rng) : p_(params), rng_(rng) {
  require(std::isfinite(p_.sigma_rad) && p_.sigma_rad >= 0.0, "HorizonSensorParams.sigma_rad", "must be >= 0");
  require(std::isfinite(p_.rate_coefficient_s) && p_.rate_coefficient_s >= 0.0,
          "HorizonSensorParams.rate_coefficient_s", "must be >= 0");
  require_fov(p_.half_fov_rad, "HorizonSensorParams.half_fov_rad");
  require_mounting(p_.mounting, "HorizonSensorParams.mounting.q_sensor_body");
  cos_half_fov_ = p_.half_fov_rad >= environment::kPi ? -1.0 : std::cos(p_.half_fov_rad);
}

VectorReading HorizonSensor::measure(const Quaternion& q_body_eci, const Vec3& r_eci_m, const Vec3& w_body_rad_s) {
  const double sigma = std::hypot(p_.sigma_rad, p_.rate_coefficient_s * w_body_rad_s.norm());
  const double n_az = rng_.gaussian(sigma);
  const double n_el = rng_.gaussian(sigma);
  const Vec3 nadir_eci = -r_eci_m.normalized();
  const Vec3 e = attitude_matrix(compose(actual_axes(p_.mounting, p_.misalignment), q_body_eci)) * nadir_eci;
  return angle_reading(e, true, cos_half_fov_, n_az, n_el, sigma, p_.mounting);
}

// ---- Star tracker ----
StarTracker::StarTracker(const StarTrackerParams& params, Rng rng) : p_(params), rng_(rng) {
  require(std::isfinite(p_.sigma_total_rad) && p_.sigma_total_rad >= 0.0, "StarTrackerParams.sigma_total_rad",
          "must be >= 0");
  require(p_.boresight_body.allFinite() && p_.boresight_body.norm() > 0.0, "StarTrackerParams.boresight_body",
          "must be a non-zero vector");
  for (const auto& [v, name] : {std::pair{p_.sun_exclusion_rad, "sun_exclusion_rad"}, std::pair{p_.earth_exclusion_rad, "earth_exclusion_rad"},
                                std::pair{p_.moon_exclusion_rad, "moon_exclusion_rad"}})
    require(v >= 0.0 && v < 3.14159, std::string("StarTrackerParams.") + name, "must be in [0, π)");
  sigma_axis_ = p_.sigma_total_rad / std::sqrt(3.0);
}

StarTrackerReading StarTracker::measure(const Quaternion& q_body_eci) {
  const double ax = rng_.gaussian(sigma_axis_);
  const double ay = rng_.gaussian(sigma_axis_);
  const double az = rng_.gaussian(sigma_axis_);
  StarTrackerReading r;
  r.valid = true;
  const Quaternion q_seen = p_.misalignment ? compose(*p_.misalignment, q_body_eci) : q_body_eci;
  r.q_body_eci = compose(small_angle_quaternion(Vec3(ax, ay, az)), q_seen).normalized();  // eq. 2
  r.sigma_per_axis_rad = sigma_axis_;
  return r;
}

double earth_albedo_ratio(const Vec3& r_eci_m, const Vec3& r_sun_eci_m, double albedo) {
  const double rr = environment::kEarthEquatorialRadiusM / r_eci_m.norm();
  const double cos_psi = r_sun_eci_m.normalized().dot(r_eci_m.normalized());
  return albedo * rr * rr * 0.5 * (1.0 + cos_psi);
}

Vec3 albedo_biased_sun_direction(const Vec3& r_eci_m, const Vec3& r_sun_eci_m, double albedo) {
  const Vec3 s = (r_sun_eci_m - r_eci_m).normalized();
  return (s + earth_albedo_ratio(r_eci_m, r_sun_eci_m, albedo) * (-r_eci_m.normalized())).normalized();
}

StarTrackerReading StarTracker::measure(const Quaternion& q_body_eci, bool blinded) {
  StarTrackerReading r = measure(q_body_eci);
  if (blinded) r = StarTrackerReading{};
  return r;
}

StarTrackerExclusion star_tracker_exclusion(const StarTrackerParams& p, const Quaternion& q_body_eci, const Vec3& r_eci_m,
                                            const Vec3& r_sun_eci_m, const Vec3& r_moon_eci_m) {
  const Vec3 b_eci = attitude_matrix(q_body_eci).transpose() * p.boresight_body.normalized();
  const auto angle_to = [&](const Vec3& target_eci) {
    return std::acos(std::clamp(b_eci.dot((target_eci - r_eci_m).normalized()), -1.0, 1.0));
  };
  StarTrackerExclusion e;
  e.sun_angle_rad = angle_to(r_sun_eci_m);
  // The Earth's disk has angular radius asin(R⊕/r): the limb is that much closer than the centre.
  e.earth_limb_angle_rad = angle_to(Vec3::Zero()) - std::asin(std::min(1.0, environment::kEarthEquatorialRadiusM / r_eci_m.norm()));
  e.moon_angle_rad = r_moon_eci_m.allFinite() ? angle_to(r_moon_eci_m) : std::nan("");
  e.blinded = (p.sun_exclusion_rad > 0.0 && e.sun_angle_rad < p.sun_exclusion_rad) ||
              (p.earth_exclusion_rad > 0.0 && e.earth_limb_angle_rad < p.earth_exclusion_rad) ||
              (p.moon_exclusion_rad > 0.0 && r_moon_eci_m.allFinite() && e.moon_angle_rad < p.moon_exclusion_rad);
  return e;
}

// ---- Gyro ----
Gyro::Gyro(const GyroParams& params, Rng rng) : p_(params), rng_(rng), beta_(params.initial_random_walk_rad_s) {
  require(std::isfinite(p_.sigma_v_rad_s) && p_.sigma_v_rad_s >= 0.0, "GyroParams.sigma_v_rad_s", "must be >= 0");
  require(std::isfinite(p_.sigma_u_rad_s2) && p_.sigma_u_rad_s2 >= 0.0, "GyroParams.sigma_u_rad_s2",
          "must be >= 0");
  require(std::isfinite(p_.sample_period_s) && p_.sample_period_s > 0.0, "GyroParams.sample_period_s",
          "must be > 0");
  require(p_.constant_bias_rad_s.allFinite(), "GyroParams.constant_bias_rad_s", "must be finite");
  require(p_.initial_random_walk_rad_s.allFinite(), "GyroParams.initial_random_walk_rad_s", "must be finite");
  walk_step_ = p_.sigma_u_rad_s2 * p_.sample_period_s;
}

GyroReading Gyro::measure(const Vec3& w_body_rad_s) {
  Vec3 n_v;
  for (int i = 0; i < 3; ++i) n_v[i] = rng_.gaussian(p_.sigma_v_rad_s);
  GyroReading r;
  r.valid = true;
  const Vec3 w_seen = p_.misalignment ? Vec3(attitude_matrix(*p_.misalignment) * w_body_rad_s) : w_body_rad_s;
  r.w_body_rad_s = w_seen + n_v + beta_ + p_.constant_bias_rad_s;  // eq. 4 + constant drift
  r.sigma_rate_rad_s = p_.sigma_v_rad_s;
  for (int i = 0; i < 3; ++i) beta_[i] += rng_.gaussian(walk_step_);     // ∫ n_u dτ over one Ts
  return r;
}

// ---- GPS ----
Gps::Gps(const GpsParams& params, Rng rng) : p_(params), rng_(rng) {
  require(std::isfinite(p_.sigma_m) && p_.sigma_m >= 0.0, "GpsParams.sigma_m", "must be >= 0");
}

GpsReading Gps::measure(const Vec3& r_eci_m) {
  Vec3 n;
  for (int i = 0; i < 3; ++i) n[i] = rng_.gaussian(p_.sigma_m);
  GpsReading r;
  r.valid = true;
  r.r_eci_m = r_eci_m + n;  // eq. 9
  r.sigma_m = p_.sigma_m;
  return r;
}

}  // namespace formsim::vehicle
