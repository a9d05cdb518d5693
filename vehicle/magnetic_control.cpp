#include "vehicle/magnetic_control.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace formsim::vehicle {

Magnetometer::Magnetometer(const MagnetometerParams& params, Rng rng) : p_(params), rng_(rng) {
  if (!(p_.sigma_t >= 0.0 && std::isfinite(p_.sigma_t))) throw std::invalid_argument("magnetometer sigma_t must be finite and >= 0");
  if (!p_.bias_t.allFinite()) throw std::invalid_argument("magnetometer bias_t must be finite");
  if (!(std::fabs(p_.q_misalignment.norm() - 1.0) < 1e-6)) throw std::invalid_argument("magnetometer q_misalignment must be a unit quaternion");
  misalignment_ = attitude_matrix(p_.q_misalignment);
}

MagnetometerReading Magnetometer::read(const Quaternion& q_body_eci, const Vec3& b_eci_t) {
  MagnetometerReading r;
  r.sigma_t = p_.sigma_t;
  // Draw the three numbers every call, valid or not, so the stream does not depend on the data.
  const Vec3 noise(rng_.gaussian(p_.sigma_t), rng_.gaussian(p_.sigma_t), rng_.gaussian(p_.sigma_t));
  if (!b_eci_t.allFinite()) return r;
  r.b_body_t = misalignment_ * (attitude_matrix(q_body_eci) * b_eci_t) + p_.bias_t + noise;
  r.valid = r.b_body_t.allFinite();
  return r;
}

Vec3 saturate_dipole(const Vec3& m_a_m2, const MagnetorquerParams& params) {
  Vec3 out;
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(m_a_m2[i], -params.max_dipole_a_m2[i], params.max_dipole_a_m2[i]);
  return out;
}

Vec3 cross_product_dipole(const Vec3& b_body_t, const Vec3& wheel_momentum_body_nms, const Vec3& reference_momentum_body_nms,
                          double gain_1_s) {
  const double b2 = b_body_t.squaredNorm();
  if (!(b2 > 0.0)) return Vec3::Zero();
  const Vec3 wanted = -gain_1_s * (wheel_momentum_body_nms - reference_momentum_body_nms);
  return b_body_t.cross(wanted) / b2;
}

Vec3 bdot_dipole(const Vec3& b_now_t, const Vec3& b_before_t, double dt_s, double gain) {
  return -gain * (b_now_t - b_before_t) / dt_s;
}

Vec3 bdot_dipole_from_rate(const Vec3& b_body_t, const Vec3& w_body_rad_s, double gain) {
  return gain * w_body_rad_s.cross(b_body_t);
}

}  // namespace formsim::vehicle
