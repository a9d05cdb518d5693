#pragma once
// The Sun: four models of its position, its place in a site's sky, the equation of time, and
// sunrise/sunset.
//
//   sun_almanac()            Nguyen, §4.2, Astronomical Almanac low-precision (Vallado Alg. 29):
//                            mean equator and equinox of date (MOD), apparent (aberration folded
//                            into the mean longitude), no nutation; 0.01° over 1950–2050.
//   sun_astronomy_answers()  Pillet, §3.3 (Astronomy Answers "Position of the Sun"): RA, Dec,
//                            sidereal time, hour angle, altitude, azimuth for a site.
//   sun_circular_eci_m()     Santos, eq. 12: circular orbit of 1 AU inclined 23.4°.
//   sun_precise_gcrs()       ERFA eraEpv00 (VSOP87-based, ≈ 0.05″ … few mas), light time and annual
//                            aberration (eraAb) applied for the apparent direction.
//
// Angles in rad, distances in AU or m as named. Azimuths are measured from north, positive toward
// east (N = 0, E = π/2), everywhere in formsim; the Astronomy Answers azimuth (from south, toward
// west) is converted.

#include <Eigen/Core>
#include <optional>

#include "environment/earth.hpp"
#include "environment/time.hpp"

namespace formsim::environment {

// ---- Nguyen, §4.2: Astronomical Almanac ----
struct SunAlmanac {
  Eigen::Vector3d unit_mod;             // Earth → Sun, MOD frame
  double distance_au = 0.0;             // r☉ = 1.000 140 612 − 0.016 708 617 cos M − 0.000 139 589 cos 2M
  double mean_longitude_rad = 0.0;      // λ_M☉ = 280.460 618 4° + 36 000.770 053 62° T
  double mean_anomaly_rad = 0.0;        // M☉ = 357.527 723 3° + 35 999.050 34° T
  double ecliptic_longitude_rad = 0.0;  // λ = λ_M + 1.914 666 471° sin M + 0.019 994 643° sin 2M
  double obliquity_rad = 0.0;           // ε = 23.439 291° − 0.013 004 2° T
  Eigen::Vector3d position_mod_au() const { return unit_mod * distance_au; }
};
// jd: the seed (and Vallado) use T in UT1; TDB is the dynamically right argument. The two differ by
// ΔT ≈ 69 s (2020), which moves the Sun by 0.0008°, far inside the model's 0.01°.
SunAlmanac sun_almanac(const JulianDate& jd);
// The hot path for onboard code: just the MOD unit vector.
Eigen::Vector3d sun_unit_almanac_mod(const JulianDate& jd);

// Equation of time from the Almanac Sun (Nguyen, §3.3.2, corrected):
//   E = −1.914 666 471° sin M − 0.019 994 643° sin 2M + 2.466° sin 2λ − 0.053° sin 4λ,
// apparent − mean solar time, as an angle (rad) and in seconds of time (1° = 240 s). The seed prints
// sin λ for sin 2λ, 1.914 664 71 for 1.914 666 471 and 0.0053° for 0.053° (= ½ tan⁴(ε/2)).
double equation_of_time_rad(const JulianDate& jd_ut1);
double equation_of_time_s(const JulianDate& jd_ut1);

// ---- Pillet, §3.3: Astronomy Answers ----
struct SunAstronomyAnswers {
  double mean_anomaly_rad = 0.0;        // M = 357.5291° + 0.985 600 28° (JD − J2000)
  double equation_of_center_rad = 0.0;  // C = 1.9148° sin M + 0.0200° sin 2M + 0.0003° sin 3M
  double ecliptic_longitude_rad = 0.0;  // λ☉ = M + Π + C + 180°, Π = 102.9373°
  double right_ascension_rad = 0.0;     // α = λ − 2.4657° sin 2λ + 0.0529° sin 4λ − 0.0014° sin 6λ
  double declination_rad = 0.0;         // δ = 22.7908° sin λ + 0.5991° sin³λ + 0.0492° sin⁵λ
  double sidereal_time_rad = 0.0;       // θ = 280.1470° + 360.985 623 5° (JD − J2000) + λ_east
  double hour_angle_rad = 0.0;          // H = θ − α, in (−π, π]
  double altitude_rad = 0.0;
  double azimuth_rad = 0.0;             // from north, east positive
  double transit_jd = 0.0;              // J_transit of the solar day nearest jd (UT), M and λ☉ of jd
};
// jd_ut: UT (UT1 or UTC; the method's accuracy ≈ 0.01–0.02°). Latitude north and longitude east
// positive (the method itself is written with west longitude; this converts).
SunAstronomyAnswers sun_astronomy_answers(const JulianDate& jd_ut, double latitude_rad,
                                          double east_longitude_rad);

// ---- Santos, eq. 12: circular Sun ----
// r = r_c [cos ν, cos i sin ν, sin i sin ν], ν = 2π t / T, t from the March equinox (ν = 0 puts the
// Sun on +x, as the seed assumes on 21 March), r_c = 1 AU, i = 23.4°, T one sidereal year.
Eigen::Vector3d sun_circular_eci_m(double seconds_since_march_equinox, double period_s = kSiderealYearS,
                                   double inclination_rad = 23.4 * kDegToRad);

// ---- precise: ERFA ----
enum class SunCorrection {
  kGeometric,  // Earth → Sun at the same instant
  kApparent    // light time (≈ 499 s) and annual aberration (≈ 20.5″): where the Sun is seen
};
struct SunPrecise {
  Eigen::Vector3d position_gcrs_m;  // Earth → Sun (for kApparent: |r| is the geometric distance)
  Eigen::Vector3d unit_gcrs;
  double distance_au = 0.0;         // geometric distance
};
// jd_tdb: TDB (TT is good to 2 ms, i.e. 60 m of Earth motion).
SunPrecise sun_precise_gcrs(const JulianDate& jd_tdb, SunCorrection correction = SunCorrection::kApparent);

// ---- where the Sun is in a site's sky ----
enum class SunModel { kAlmanac, kAstronomyAnswers, kPrecise };

struct SkyPosition {
  double altitude_rad = 0.0;         // geometric (no refraction), topocentric for kPrecise
  double azimuth_rad = 0.0;          // from north, east positive, [0, 2π)
  double right_ascension_rad = 0.0;  // geocentric; of date (see `equinox`)
  double declination_rad = 0.0;
  double hour_angle_rad = 0.0;       // local, (−π, π]
  const char* equinox = "";          // "true of date" (precise), "mean of date" (almanac), "of date"
};

// Precise: ERFA Sun (apparent, GCRS) → ITRS by the IAU 2006/2000A rotation (eraC2t06a) → minus the
// WGS-84 site → local NED. RA/Dec are geocentric apparent (true equator and equinox of date).
// Almanac: the Nguyen Sun (T in UT1) with the IAU-82 GMST, geocentric (no parallax, 8.8″).
// Astronomy Answers: Pillet, §3.3.
SkyPosition sun_sky_position(const TimeScales& time, const Geodetic& site, SunModel model,
                             double xp_rad = 0.0, double yp_rad = 0.0);

// Local horizontal coordinates of a direction given in ECEF.
void horizontal_from_ecef(const Eigen::Vector3d& direction_ecef, const Geodetic& site,
                          double& altitude_rad, double& azimuth_rad);

// ---- sunrise and sunset ----
struct SunriseSunset {
  std::optional<double> sunrise_jd_utc;  // empty: no rise that day (polar day/night)
  std::optional<double> sunset_jd_utc;
  double transit_jd_utc = 0.0;           // highest altitude during the day
  double transit_altitude_rad = 0.0;
};
// Times (as UTC Julian dates) within the site's local mean solar day of `date` — from local mean
// midnight, UTC midnight − λ/15° h with λ in [−180°, 180°] (λ + 360° is the same day), for 24 h — when the precise Sun's geometric centre is at
// `altitude_rad` (default −0.833°: 34′ of refraction plus 16′ semidiameter, the almanac
// convention). Found by bracketing on a 10-minute grid and bisecting to < 0.1 s.
SunriseSunset sunrise_sunset(const CalendarDateTime& date, const Geodetic& site,
                             double altitude_rad = -0.833 * kDegToRad, double dut1_s = 0.0);

}  // namespace formsim::environment
