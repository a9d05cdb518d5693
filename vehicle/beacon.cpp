#include "vehicle/beacon.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "environment/constants.hpp"

namespace formsim::vehicle {

Mat2 focal_plane_covariance(double alpha, double beta, double sigma_m_rad, double d) {
  const double a2 = alpha * alpha;
  const double b2 = beta * beta;
  const double scale = sigma_m_rad * sigma_m_rad / (1.0 + d * (a2 + b2));
  const double dab = d * alpha * beta;
  const double xx = 1.0 + d * a2;
  const double yy = 1.0 + d * b2;
  Mat2 r;
  r << xx * xx, dab * dab,  //
      dab * dab, yy * yy;
  return scale * r;
}

Vec3 los_from_focal_plane(double alpha, double beta) {
  return Vec3(alpha, beta, 1.0) / std::sqrt(1.0 + alpha * alpha + beta * beta);
}

Eigen::Matrix<double, 3, 2> focal_plane_jacobian(double alpha, double beta) {
  const double rho2 = 1.0 + alpha * alpha + beta * beta;
  const double rho = std::sqrt(rho2);
  const Vec3 b = Vec3(alpha, beta, 1.0) / rho;
  Eigen::Matrix<double, 3, 2> h = Eigen::Matrix<double, 3, 2>::Zero();
  h(0, 0) = 1.0 / rho;
  h(1, 1) = 1.0 / rho;
  h -= (b * Eigen::RowVector2d(alpha, beta)) / rho2;
  return h;
}

Mat3 los_covariance(double alpha, double beta, double sigma_m_rad, double d) {
  const Eigen::Matrix<double, 3, 2> h = focal_plane_jacobian(alpha, beta);
  return h * focal_plane_covariance(alpha, beta, sigma_m_rad, d) * h.transpose();
}

std::vector<BeaconHead> six_face_beacon_heads(double half_fov_rad) {
  const Vec3 boresights[6] = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),
                              -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
  std::vector<BeaconHead> heads(6);
  for (int i = 0; i < 6; ++i) {
    heads[i].mounting.q_sensor_body = rotation_between(boresights[i], Vec3::UnitZ());  // A u = +z
    heads[i].half_fov_rad = half_fov_rad;
  }
  return heads;
}

BeaconSensor::BeaconSensor(const BeaconSensorParams& params, Rng rng) : p_(params), rng_(rng) {
  if (!(std::isfinite(p_.sigma_m_rad) && p_.sigma_m_rad >= 0.0))
    throw std::invalid_argument("BeaconSensorParams.sigma_m_rad must be >= 0");
  if (!(std::isfinite(p_.d) && p_.d >= 0.0)) throw std::invalid_argument("BeaconSensorParams.d must be >= 0");
  if (p_.heads.empty()) throw std::invalid_argument("BeaconSensorParams.heads must not be empty");
  for (std::size_t i = 0; i < p_.heads.size(); ++i) {
    const BeaconHead& h = p_.heads[i];
    const std::string name = "BeaconSensorParams.heads[" + std::to_string(i) + "]";
    if (!h.mounting.q_sensor_body.is_unit(1e-9))
      throw std::invalid_argument(name + ".mounting.q_sensor_body must be a unit quaternion");
    if (!(std::isfinite(h.half_fov_rad) && h.half_fov_rad > 0.0 && h.half_fov_rad < environment::kHalfPi))
      throw std::invalid_argument(name + ".half_fov_rad must be in (0, pi/2): the focal plane needs e_z > 0");
    head_from_body_.push_back(attitude_matrix(h.mounting.q_sensor_body));
    cos_half_fov_.push_back(std::cos(h.half_fov_rad));
  }
}

BeaconReading BeaconSensor::measure(const Vec3& los_body, std::uint32_t target_vehicle) {
  const double n1 = rng_.gaussian();
  const double n2 = rng_.gaussian();

  BeaconReading r;
  r.target_vehicle = target_vehicle;
  int best = -1;
  Vec3 e_best = Vec3::Zero();
  for (std::size_t i = 0; i < head_from_body_.size(); ++i) {
    const Vec3 e = head_from_body_[i] * los_body;
    if (e.z() > cos_half_fov_[i] && (best < 0 || e.z() > e_best.z())) {
      best = static_cast<int>(i);
      e_best = e;
    }
  }
  if (best < 0) return r;  // no head sees it

  const double alpha = e_best.x() / e_best.z();
  const double beta = e_best.y() / e_best.z();
  const Mat2 cov = focal_plane_covariance(alpha, beta, p_.sigma_m_rad, p_.d);
  // Cholesky factor of the 2×2 R_FOCAL (positive definite: (1+dα²)(1+dβ²) > (dαβ)²).
  const double l11 = std::sqrt(cov(0, 0));
  const double l21 = l11 > 0.0 ? cov(1, 0) / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, cov(1, 1) - l21 * l21));

  r.valid = true;
  r.alpha = alpha + l11 * n1;
  r.beta = beta + l21 * n1 + l22 * n2;
  r.los_sensor = los_from_focal_plane(r.alpha, r.beta);
  r.covariance = los_covariance(r.alpha, r.beta, p_.stated_sigma_m_rad.value_or(p_.sigma_m_rad), p_.d);
  r.mounting = p_.heads[best].mounting;
  return r;
}

void BeaconSensor::measure_all(const Quaternion& q_body_eci, const Vec3& r_eci_m,
                               const std::vector<BeaconTarget>& targets, std::vector<BeaconReading>& out) {
  out.clear();
  for (std::size_t i = 1; i < targets.size(); ++i) {
    if (targets[i].vehicle <= targets[i - 1].vehicle)
      throw std::invalid_argument("BeaconSensor::measure_all: targets must be in ascending vehicle id");
  }
  const Mat3 a = attitude_matrix(q_body_eci);
  for (const BeaconTarget& t : targets) {
    const Vec3 los_body = a * (t.r_eci_m - r_eci_m).normalized();
    BeaconReading reading = measure(los_body, t.vehicle);
    if (reading.valid) out.push_back(reading);
  }
}

}  // namespace formsim::vehicle
