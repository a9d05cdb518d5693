#pragma once
// Orbits: Santos, §III eq. 10, r̈ = −μ r / r³ (plus optional J2). Classical elements ↔ Cartesian
// state, two-body propagation by Kepler's equation (f and g functions, elliptic orbits, robust to
// e = 0.99), a fixed-step RK4 step for the vehicles, and an adaptive Dormand–Prince 5(4) propagator.
// ECI components, SI units.

#include <Eigen/Core>

#include "environment/constants.hpp"

namespace formsim::environment {

struct OrbitState {
  Eigen::Vector3d r_eci_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_eci_m_s = Eigen::Vector3d::Zero();
};

// Santos, §VIII initial condition: r = [0, 9400 km, 0], v = [6.4 km/s, 0, 0] (a retrograde
// equatorial orbit, apoapsis 9400 km, e ≈ 0.034, period ≈ 2.4 h).
OrbitState seed001_initial_state();

struct ClassicalElements {
  double a_m = 0.0;               // semi-major axis
  double e = 0.0;                 // eccentricity, [0, 1)
  double i_rad = 0.0;             // inclination, [0, π]
  double raan_rad = 0.0;          // right ascension of the ascending node Ω, [0, 2π)
  double arg_periapsis_rad = 0.0; // ω, [0, 2π)
  double true_anomaly_rad = 0.0;  // ν, [0, 2π)
};
// Vallado's conventions for the singular cases (tolerance 1e-11): circular → ω = 0 and ν is the
// argument of latitude; equatorial → Ω = 0 and ω is the longitude of periapsis; circular
// equatorial → Ω = ω = 0 and ν is the true longitude. Elliptic orbits only (throws otherwise).
ClassicalElements elements_from_state(const OrbitState& state, double mu_m3_s2 = kEarthGmM3_S2);
OrbitState state_from_elements(const ClassicalElements& elements, double mu_m3_s2 = kEarthGmM3_S2);

double orbital_period_s(double a_m, double mu_m3_s2 = kEarthGmM3_S2);
double specific_energy_m2_s2(const OrbitState& state, double mu_m3_s2 = kEarthGmM3_S2);
Eigen::Vector3d specific_angular_momentum_m2_s(const OrbitState& state);

// Kepler's equation E − e sin E = M for 0 ≤ e < 1 (Newton–Raphson from Danby's start, kept inside
// the bracket |E − M| ≤ e, to machine precision).
double solve_kepler_elliptic(double mean_anomaly_rad, double e);

// Two-body state after dt (either sign) by the f and g functions of the eccentric-anomaly change.
OrbitState propagate_kepler(const OrbitState& state, double dt_s, double mu_m3_s2 = kEarthGmM3_S2);

// Gravity: point mass plus, when `j2` is set, the J2 zonal term of an Earth whose figure axis is
// the ECI z axis (the usual approximation; precession of the pole over a scenario is ignored).
struct GravityModel {
  double mu_m3_s2 = kEarthGmM3_S2;
  bool j2 = false;
  double j2_coefficient = kEarthJ2;
  double radius_m = kEarthEquatorialRadiusM;
};
Eigen::Vector3d gravity_acceleration_m_s2(const Eigen::Vector3d& r_eci_m, const GravityModel& gravity);
// The potential whose gradient the acceleration is (−μ/r − J2 term), for energy checks.
double gravity_potential_m2_s2(const Eigen::Vector3d& r_eci_m, const GravityModel& gravity);

// One classical 4th-order Runge–Kutta step of r̈ = a(r).
OrbitState rk4_step(const OrbitState& state, double dt_s, const GravityModel& gravity);

struct AdaptiveOptions {
  double relative_tolerance = 1e-12;
  double absolute_tolerance_m = 1e-6;
  double absolute_tolerance_m_s = 1e-9;
  double initial_step_s = 10.0;
  double max_step_s = 600.0;
  long max_steps = 10'000'000;
};
struct AdaptiveResult {
  OrbitState state;
  long accepted_steps = 0;
  long rejected_steps = 0;
};
// Dormand–Prince 5(4) with local extrapolation and standard step control; ends exactly at
// duration_s (either sign). Throws std::runtime_error if max_steps is exceeded.
AdaptiveResult propagate_adaptive(const OrbitState& state, double duration_s, const GravityModel& gravity,
                                  const AdaptiveOptions& options = {});

}  // namespace formsim::environment
