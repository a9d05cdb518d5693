#include "vehicle/environment_torques.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "environment/atmosphere.hpp"
#include "environment/constants.hpp"
#include "environment/earth.hpp"
#include "environment/eclipse.hpp"

namespace formsim::vehicle {

void validate(const std::vector<FlatPanel>& panels) {
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const FlatPanel& p = panels[i];
    const std::string who = "panel " + std::to_string(i + 1) + ": ";
    if (!(p.normal_body.allFinite() && p.normal_body.norm() > 0.0)) throw std::invalid_argument(who + "normal must be a non-zero vector");
    if (!(p.area_m2 >= 0.0 && std::isfinite(p.area_m2))) throw std::invalid_argument(who + "area_m2 must be finite and >= 0");
    if (!p.centre_body_m.allFinite()) throw std::invalid_argument(who + "centre_body_m must be finite");
    if (!(p.specular >= 0.0 && p.diffuse >= 0.0 && p.specular + p.diffuse <= 1.0))
      throw std::invalid_argument(who + "reflectivities must be >= 0 with specular + diffuse <= 1");
  }
}

double solar_pressure_n_m2(double sun_distance_m, double visible_fraction) {
  const double au = environment::kAstronomicalUnitM / sun_distance_m;
  return kSolarIrradianceW_M2 / environment::kSpeedOfLightM_S * au * au * visible_fraction;
}

Vec3 srp_force_body_n(const std::vector<FlatPanel>& panels, const Vec3& sun_direction_body, double pressure_n_m2) {
  const Vec3 s = sun_direction_body.normalized();
  Vec3 f = Vec3::Zero();
  for (const FlatPanel& p : panels) {
    const Vec3 n = p.normal_body.normalized();
    const double c = n.dot(s);
    if (c <= 0.0) continue;  // the lit face only
    f += -pressure_n_m2 * p.area_m2 * c * ((1.0 - p.specular) * s + 2.0 * (p.specular * c + p.diffuse / 3.0) * n);
  }
  return f;
}

Vec3 srp_torque_body_nm(const std::vector<FlatPanel>& panels, const Vec3& sun_direction_body, double pressure_n_m2) {
  Vec3 t = Vec3::Zero();
  for (const FlatPanel& p : panels) t += p.centre_body_m.cross(srp_force_body_n({p}, sun_direction_body, pressure_n_m2));
  return t;
}

Vec3 drag_force_body_n(const std::vector<FlatPanel>& panels, const Vec3& v_air_body_m_s, double density_kg_m3,
                       double drag_coefficient) {
  const double speed = v_air_body_m_s.norm();
  if (!(speed > 0.0)) return Vec3::Zero();
  const Vec3 u = v_air_body_m_s / speed;
  Vec3 f = Vec3::Zero();
  for (const FlatPanel& p : panels) {
    const double c = p.normal_body.normalized().dot(u);
    if (c <= 0.0) continue;  // faces into the flow only
    f += -0.5 * density_kg_m3 * drag_coefficient * p.area_m2 * c * speed * v_air_body_m_s;
  }
  return f;
}

Vec3 drag_torque_body_nm(const std::vector<FlatPanel>& panels, const Vec3& v_air_body_m_s, double density_kg_m3,
                         double drag_coefficient) {
  Vec3 t = Vec3::Zero();
  for (const FlatPanel& p : panels)
    t += p.centre_body_m.cross(drag_force_body_n({p}, v_air_body_m_s, density_kg_m3, drag_coefficient));
  return t;
}

Vec3 air_relative_velocity_eci_m_s(const Vec3& r_eci_m, const Vec3& v_eci_m_s) {
  return v_eci_m_s - Vec3(0.0, 0.0, environment::kEarthRotationRateRad_S).cross(r_eci_m);
}

void validate(const EnvironmentTorqueParams& p) {
  validate(p.panels);
  if ((p.srp || p.drag) && p.panels.empty()) throw std::invalid_argument("srp and drag need at least one panel");
  if (!(p.drag_coefficient > 0.0 && std::isfinite(p.drag_coefficient)))
    throw std::invalid_argument("drag_coefficient must be finite and > 0");
  if (!p.dipole_body_a_m2.allFinite()) throw std::invalid_argument("dipole_body_a_m2 must be finite");
}

EnvironmentTorques environment_torques(const EnvironmentTorqueParams& p, const Quaternion& q_body_eci,
                                       const Vec3& r_eci_m, const Vec3& v_eci_m_s, const Vec3& r_sun_eci_m,
                                       const Vec3& b_eci_t) {
  EnvironmentTorques t;
  const Mat3 a = attitude_matrix(q_body_eci);
  if (p.srp) {
    const Vec3 to_sun = r_sun_eci_m - r_eci_m;
    const double pressure = solar_pressure_n_m2(to_sun.norm(), environment::illuminated_fraction(r_eci_m, r_sun_eci_m));
    if (pressure > 0.0) t.srp = srp_torque_body_nm(p.panels, a * to_sun.normalized(), pressure);
  }
  if (p.drag) {
    // The height is the same in ECI and ECEF (a rotation about z): no Earth orientation needed.
    const double rho = environment::exponential_density_kg_m3(environment::geodetic_from_ecef(r_eci_m).height_m);
    t.drag = drag_torque_body_nm(p.panels, a * air_relative_velocity_eci_m_s(r_eci_m, v_eci_m_s), rho, p.drag_coefficient);
  }
  if (p.residual_dipole) t.dipole = dipole_torque_body_nm(p.dipole_body_a_m2, a * b_eci_t);
  return t;
}

}  // namespace formsim::vehicle
