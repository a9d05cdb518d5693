#include "environment/relative_orbit.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace formsim::environment {

Eigen::Matrix3d eci_from_lvlh(const OrbitState& chief) {
  const Eigen::Vector3d h = chief.r_eci_m.cross(chief.v_eci_m_s);
  if (!(h.norm() > 0.0) || !(chief.r_eci_m.norm() > 0.0)) {
    throw std::invalid_argument("chief orbit: r and v are parallel (or zero); the LVLH frame is undefined");
  }
  Eigen::Matrix3d m;
  m.col(0) = chief.r_eci_m.normalized();
  m.col(2) = h.normalized();
  m.col(1) = m.col(2).cross(m.col(0));
  return m;
}

namespace {
// Angular velocity of the LVLH frame, LVLH components: ‖h‖/r² about ẑ.
Eigen::Vector3d lvlh_rate(const OrbitState& chief) {
  const double r = chief.r_eci_m.norm();
  return Eigen::Vector3d(0.0, 0.0, chief.r_eci_m.cross(chief.v_eci_m_s).norm() / (r * r));
}
}  // namespace

OrbitState deputy_from_relative(const OrbitState& chief, const RelativeState& rel) {
  const Eigen::Matrix3d r = eci_from_lvlh(chief);
  const Eigen::Vector3d w = lvlh_rate(chief);
  return OrbitState{chief.r_eci_m + r * rel.rho_lvlh_m,
                    chief.v_eci_m_s + r * (rel.rho_dot_lvlh_m_s + w.cross(rel.rho_lvlh_m))};
}

RelativeState relative_from_deputy(const OrbitState& chief, const OrbitState& deputy) {
  const Eigen::Matrix3d r = eci_from_lvlh(chief);
  const Eigen::Vector3d w = lvlh_rate(chief);
  RelativeState rel;
  rel.rho_lvlh_m = r.transpose() * (deputy.r_eci_m - chief.r_eci_m);
  rel.rho_dot_lvlh_m_s = r.transpose() * (deputy.v_eci_m_s - chief.v_eci_m_s) - w.cross(rel.rho_lvlh_m);
  return rel;
}

OrbitState without_drift(const OrbitState& chief, const OrbitState& deputy, double mu_m3_s2) {
  // |v + s ŷ|² = 2 (E_c + μ/r_d)  ⇔  s² + 2 b s + c = 0, b = v·ŷ, c = |v|² − 2 (E_c + μ/r_d).
  const Eigen::Vector3d y = eci_from_lvlh(chief).col(1);
  const double e_c = specific_energy_m2_s2(chief, mu_m3_s2);
  const double b = deputy.v_eci_m_s.dot(y);
  const double c = deputy.v_eci_m_s.squaredNorm() - 2.0 * (e_c + mu_m3_s2 / deputy.r_eci_m.norm());
  const double disc = b * b - c;
  if (!(disc >= 0.0)) {
    throw std::invalid_argument("no along-track velocity change gives the deputy the chief's orbital energy");
  }
  // The root of smaller magnitude, in the form without cancellation.
  const double q = b + std::copysign(std::sqrt(disc), b);
  const double s = q != 0.0 ? -c / q : 0.0;
  return OrbitState{deputy.r_eci_m, deputy.v_eci_m_s + s * y};
}

double mean_anomaly_from_true(double nu, double e) {
  // tan(E/2) = √((1 − e)/(1 + e)) tan(ν/2), M = E − e sin E (the half-angle form keeps the branch).
  const double ecc = 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(0.5 * nu), std::sqrt(1.0 + e) * std::cos(0.5 * nu));
  return ecc - e * std::sin(ecc);
}

double true_anomaly_from_mean(double m, double e) {
  const double ecc = solve_kepler_elliptic(m, e);
  return 2.0 * std::atan2(std::sqrt(1.0 + e) * std::sin(0.5 * ecc), std::sqrt(1.0 - e) * std::cos(0.5 * ecc));
}

OrbitState deputy_from_relative_elements(const OrbitState& chief, const RelativeElements& d, double mu_m3_s2) {
  const ClassicalElements c = elements_from_state(chief, mu_m3_s2);
  ClassicalElements k;
  k.a_m = c.a_m + d.da_m;
  k.e = c.e + d.de;
  k.i_rad = c.i_rad + d.di_rad;
  if (!(k.a_m > 0.0) || !(k.e >= 0.0 && k.e < 1.0) || !(k.i_rad >= 0.0 && k.i_rad <= kPi))
    throw std::invalid_argument("relative elements: the deputy's a, e or i is not an elliptic orbit's (a > 0, 0 <= e < 1, 0 <= i <= 180 deg)");
  k.raan_rad = c.raan_rad + d.draan_rad;
  k.arg_periapsis_rad = c.arg_periapsis_rad + d.darg_periapsis_rad;
  const double m = mean_anomaly_from_true(c.true_anomaly_rad, c.e) + d.dmean_anomaly_rad;
  k.true_anomaly_rad = true_anomaly_from_mean(std::remainder(m, 2.0 * kPi), k.e);
  return state_from_elements(k, mu_m3_s2);
}

}  // namespace formsim::environment
