#pragma once
// Earth shape and frames. Nguyen, §2 (site vector, geocentric/geodetic latitude), Pillet, §3.2
// (ECI, ECEF, orbit and body frames). Rotation matrices are named `<to>_from_<from>`: the matrix
// M = itrs_from_gcrs(...) maps GCRS components to ITRS components, v_itrs = M · v_gcrs.
//
// Frames: ECI = GCRS (the ICRS-aligned geocentric frame ERFA works in); ECEF = ITRS; MOD = mean
// equator and equinox of date; TOD = true equator and equinox of date. SI units (m, rad).

#include <Eigen/Core>

#include "environment/constants.hpp"
#include "environment/time.hpp"

namespace formsim::environment {

// Oblate reference ellipsoid: semi-major axis and flattening.
struct Ellipsoid {
  double a_m = kWgs84SemiMajorAxisM;
  double f = kWgs84Flattening;
  double b_m() const { return a_m * (1.0 - f); }
  double e2() const { return f * (2.0 - f); }  // first eccentricity squared
};

inline constexpr Ellipsoid kWgs84{kWgs84SemiMajorAxisM, kWgs84Flattening};
// Nguyen, §2.1 (Vallado): R⊕ = 6378.1363 km, e⊕ = 0.081 819 221 456 (f = 0.003 352 813 178).
inline constexpr Ellipsoid kSeedEllipsoid{kEarthEquatorialRadiusM, kEarthFlattening};

struct Geodetic {
  double latitude_rad = 0.0;   // geodetic, north positive
  double longitude_rad = 0.0;  // east positive
  double height_m = 0.0;       // above the ellipsoid
};

// Nguyen, §2.4 site vector (with the errata's S⊕ = R⊕(1 − e²)/√(1 − e² sin²φ)):
//   r = [(C + h) cosφ cosλ, (C + h) cosφ sinλ, (S + h) sinφ],  C = R⊕/√(1 − e² sin²φ).
Eigen::Vector3d site_position_ecef_m(const Geodetic& site, const Ellipsoid& ellipsoid = kWgs84);

// ECEF → geodetic (iterative, converges to < 1e-12 rad / 1e-6 m anywhere outside 1 km of the
// centre). Throws invalid_argument for the centre of the Earth.
Geodetic geodetic_from_ecef(const Eigen::Vector3d& r_ecef_m, const Ellipsoid& ellipsoid = kWgs84);

// On the ellipsoid surface: tan φ_gc = (1 − e²) tan φ_gd.
double geocentric_latitude_rad(double geodetic_latitude_rad, const Ellipsoid& ellipsoid = kWgs84);
double geodetic_latitude_rad(double geocentric_latitude_rad, const Ellipsoid& ellipsoid = kWgs84);
// Radius of the ellipsoid surface at a geocentric latitude.
double ellipsoid_radius_m(double geocentric_latitude_rad, const Ellipsoid& ellipsoid = kWgs84);

// ---- inertial ↔ Earth-fixed ----
// Rigorous IAU 2006/2000A, CIO based (eraC2t06a): GCRS → ITRS with polar motion xp, yp (rad).
Eigen::Matrix3d itrs_from_gcrs(const JulianDate& jd_tt, const JulianDate& jd_ut1, double xp_rad = 0.0,
                               double yp_rad = 0.0);
// Simple: a rotation by GMST about z (ECI taken as the mean-of-date frame), what onboard code uses.
Eigen::Matrix3d ecef_from_eci_simple(double gmst_rad);
// Mean of date (bias + IAU 2006 precession, eraPmat06) and true of date (+ IAU 2000A nutation,
// eraPnm06a) from GCRS.
Eigen::Matrix3d mod_from_gcrs(const JulianDate& jd_tt);
Eigen::Matrix3d tod_from_gcrs(const JulianDate& jd_tt);

// ---- local frames ----
// North-East-Down at a geodetic (or, given geocentric latitude, spherical) site.
Eigen::Matrix3d ned_from_ecef(double latitude_rad, double longitude_rad);

// Pillet, §3.2.3 orbit frame (LVLH): z toward the Earth's centre, y = −(r × v)/|r × v| (opposite
// the orbit normal), x = y × z (along the direction of motion; equal to v̂ on a circular orbit).
// Throws invalid_argument if r and v are parallel or zero.
Eigen::Matrix3d orbit_from_eci(const Eigen::Vector3d& r_eci_m, const Eigen::Vector3d& v_eci_m_s);

// Pillet, §3.2.4 body frame (x front, y right, z down) relative to the orbit frame by a
// yaw (z) – pitch (y) – roll (x) sequence: body_from_orbit = R1(roll) R2(pitch) R3(yaw). With zero
// angles the body axes coincide with the orbit frame (x along track, z nadir).
Eigen::Matrix3d body_from_orbit_321(double roll_rad, double pitch_rad, double yaw_rad);

// Unit vector from the spacecraft to the Earth's centre (what an Earth/horizon sensor points at).
Eigen::Vector3d earth_direction_eci(const Eigen::Vector3d& r_eci_m);

// Elementary frame rotations (passive: they rotate the frame by `angle`, so R3(θ) v gives v's
// components in axes turned by θ about z).
Eigen::Matrix3d frame_rotation_x(double angle_rad);
Eigen::Matrix3d frame_rotation_y(double angle_rad);
Eigen::Matrix3d frame_rotation_z(double angle_rad);

}  // namespace formsim::environment
