#pragma once
// The Moon: the Astronomical Almanac low-precision position (Nguyen, §5.2, Vallado Alg. 31), a
// precise position (ERFA eraMoon98), and its phase (Nguyen, §5.3).
//
// Nguyen, §5.2 corrected (docs/REFERENCES.md errata and environment/test/moon_test.cpp):
//   λ = 218.32° + 481 267.8813° T + 6.29° sin M − 1.27° sin(M − 2D) + 0.66° sin 2D + 0.21° sin 2M
//       − 0.19° sin M☉ − 0.11° sin 2u            (the seed omits the 218.32° + … T term and prints
//                                                  sin u for sin 2u)
//   φ = 5.13° sin u + 0.28° sin(M + u) − 0.28° sin(u − M) − 0.17° sin(u − 2D)
//   ϑ = 0.9508° + 0.0518° cos M + 0.0095° cos(M − 2D) + 0.0078° cos 2D + 0.0028° cos 2M
//   M = 134.9° + 477 198.85° T, u = 93.3° + 483 202.03° T, D = 297.85° + 445 267.115° T
//   (the seed prints D = 117.85°; ERFA's eraFad03 gives 297.850 195 47°; D only enters as 2D, so the
//   180° slip does not move the Moon), ε = 23.439 291° − 0.013 004 2° T, r = R⊕ / sin ϑ,
//   u = [cos φ cos λ, cos ε cos φ sin λ − sin ε sin φ, sin ε cos φ sin λ + cos ε sin φ] (MOD).
// The arguments are evaluated in the Almanac's own combined form (e.g. 2M = 269.9° + 954 397.70° T,
// not 2·134.9°), which is what Vallado's worked example uses.

#include <Eigen/Core>

#include "environment/time.hpp"

namespace formsim::environment {

struct MoonAlmanac {
  Eigen::Vector3d position_mod_m;       // Earth → Moon, mean equator and equinox of date
  Eigen::Vector3d unit_mod;
  double distance_earth_radii = 0.0;    // 1 / sin ϑ
  double distance_m = 0.0;              // R⊕ (6378.1363 km, Nguyen, §2.1) / sin ϑ
  double ecliptic_longitude_rad = 0.0;  // λ, [0, 2π)
  double ecliptic_latitude_rad = 0.0;   // φ
  double horizontal_parallax_rad = 0.0; // ϑ
  double obliquity_rad = 0.0;           // ε
};
// jd: TDB per the seed (Vallado's Example 5-3 evaluates it at UT1; the Moon moves 0.01° in 69 s).
MoonAlmanac moon_almanac(const JulianDate& jd);

// ERFA eraMoon98 (Meeus's truncated ELP-2000/82, ≈ 10″ / a few km): geocentric, GCRS, geometric.
Eigen::Vector3d moon_precise_gcrs_m(const JulianDate& jd_tt);

enum class MoonPhaseName {
  kNewMoon,
  kWaxingCrescent,
  kFirstQuarter,
  kWaxingGibbous,
  kFullMoon,
  kWaningGibbous,
  kLastQuarter,
  kWaningCrescent
};
const char* to_string(MoonPhaseName name);  // "new moon", "waxing crescent", …

struct MoonPhase {
  // Nguyen, §5.3: phase = λ_moon − λ_sun (ecliptic longitudes), [0, 2π): 0 new, π/2 first quarter,
  // π full, 3π/2 last quarter.
  double phase_angle_rad = 0.0;
  double illuminated_percent_seed = 0.0;  // 50 % (1 − cos phase), the seed's approximation
  double sun_moon_earth_angle_rad = 0.0;  // i, the phase angle seen from the Moon
  double illuminated_fraction = 0.0;      // (1 + cos i)/2, exact for a sphere
  MoonPhaseName name = MoonPhaseName::kNewMoon;  // eight 45° sectors of `phase_angle_rad`,
                                                 // centred on 0°, 45°, … (new moon: ±22.5°)
};

// From Earth → Sun and Earth → Moon vectors in the MOD frame (any length unit, the same for both)
// and the obliquity of date (for the ecliptic longitudes).
MoonPhase moon_phase(const Eigen::Vector3d& r_sun_mod, const Eigen::Vector3d& r_moon_mod,
                     double obliquity_rad);
// Nguyen, §5.3 with the Almanac Sun and Moon (both at the same jd).
MoonPhase moon_phase_almanac(const JulianDate& jd);
// With ERFA's Sun (apparent) and Moon (eraMoon98), rotated to MOD (eraPmat06), obliquity eraObl06.
MoonPhase moon_phase_precise(const JulianDate& jd_tt, const JulianDate& jd_tdb);

}  // namespace formsim::environment
