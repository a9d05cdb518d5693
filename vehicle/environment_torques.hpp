#pragma once
// Environmental disturbance torques on a rigid body made of flat panels, body axes, SI units.
//
// Solar radiation pressure on a flat plate (Montenbruck & Gill, "Satellite Orbits", eq. 3.76;
// Wertz, "Spacecraft Attitude Determination and Control", §17.2): with ŝ the unit vector from the
// body to the Sun, n̂ the outward normal, cos θ = n̂·ŝ > 0 (lit face only), P the pressure,
//   F = −P A cos θ [ (1 − ρ_s) ŝ + 2 (ρ_s cos θ + ρ_d / 3) n̂ ],   τ = c × F,
// ρ_s the specular and ρ_d the diffuse reflectivity (absorbed 1 − ρ_s − ρ_d). P = Φ/c (1 AU/d)²
// times the visible fraction of the Sun's disk (eclipse gate), Φ = 1361 W/m² (IAU 2015 B3).
//
// Aerodynamic drag on a flat plate, free-molecular, no lift (Wertz §17.2): with v the velocity of the
// body relative to the air (co-rotating with the Earth: v_rel = v − ω⊕ × r), cos θ = n̂·v̂ > 0,
//   F = −½ ρ C_D A cos θ |v| v,   τ = c × F   (c the panel's centre of pressure from the CoM).
//
// Residual magnetic dipole m (A·m²) in the field B (T): τ = m × B (zero when m ∥ B).
#include <vector>

#include "vehicle/attitude.hpp"

namespace formsim::vehicle {

inline constexpr double kSolarIrradianceW_M2 = 1361.0;  // IAU 2015 Resolution B3, nominal at 1 AU

struct FlatPanel {
  Vec3 normal_body = Vec3::UnitX();       // outward unit normal (normalised on validation)
  double area_m2 = 0.0;
  Vec3 centre_body_m = Vec3::Zero();      // centre of pressure from the centre of mass
  double specular = 0.0;                  // ρ_s
  double diffuse = 0.0;                   // ρ_d; ρ_s + ρ_d ≤ 1
};

// Throws std::invalid_argument naming the panel and the parameter.
void validate(const std::vector<FlatPanel>& panels);

// P (N/m²) at distance d from the Sun with `visible_fraction` ∈ [0, 1] of the disk visible.
double solar_pressure_n_m2(double sun_distance_m, double visible_fraction);

Vec3 srp_force_body_n(const std::vector<FlatPanel>& panels, const Vec3& sun_direction_body, double pressure_n_m2);
Vec3 srp_torque_body_nm(const std::vector<FlatPanel>& panels, const Vec3& sun_direction_body, double pressure_n_m2);

Vec3 drag_force_body_n(const std::vector<FlatPanel>& panels, const Vec3& v_air_body_m_s, double density_kg_m3,
                       double drag_coefficient);
Vec3 drag_torque_body_nm(const std::vector<FlatPanel>& panels, const Vec3& v_air_body_m_s, double density_kg_m3,
                         double drag_coefficient);

// Velocity relative to an atmosphere co-rotating with the Earth about ECI z: v − ω⊕ ẑ × r.
Vec3 air_relative_velocity_eci_m_s(const Vec3& r_eci_m, const Vec3& v_eci_m_s);

inline Vec3 dipole_torque_body_nm(const Vec3& dipole_body_a_m2, const Vec3& b_body_t) {
  return dipole_body_a_m2.cross(b_body_t);
}

// The disturbances a vehicle's dynamics apply, each switched on by itself (all off by default:
// then nothing is evaluated and the dynamics are bit for bit those without this model).
struct EnvironmentTorqueParams {
  std::vector<FlatPanel> panels;          // the surfaces SRP and drag act on
  bool srp = false;
  bool drag = false;
  double drag_coefficient = 2.2;          // C_D of a flat plate in free-molecular flow (Wertz §17.2)
  bool residual_dipole = false;
  Vec3 dipole_body_a_m2 = Vec3::Zero();
  bool any() const { return srp || drag || residual_dipole; }
};

// Throws std::invalid_argument naming the parameter.
void validate(const EnvironmentTorqueParams& p);

struct EnvironmentTorques {
  Vec3 srp = Vec3::Zero();
  Vec3 drag = Vec3::Zero();
  Vec3 dipole = Vec3::Zero();
  Vec3 total() const { return srp + drag + dipole; }
};

// The torques (body axes) at one truth state: q_body_eci, r and v (ECI), the Sun (ECI, m; the
// visible fraction of its disk from environment::illuminated_fraction gates SRP) and the field B
// (ECI, T; only read when residual_dipole is on). Drag uses the exponential atmosphere at the
// height above the WGS-84 ellipsoid and the air co-rotating with the Earth. A disturbance switched
// off gives zero.
EnvironmentTorques environment_torques(const EnvironmentTorqueParams& p, const Quaternion& q_body_eci,
                                       const Vec3& r_eci_m, const Vec3& v_eci_m_s, const Vec3& r_sun_eci_m,
                                       const Vec3& b_eci_t);

}  // namespace formsim::vehicle
