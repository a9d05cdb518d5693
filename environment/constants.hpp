#pragma once
// Physical and conventional constants of the environment layer. SI units; the unit is in the name
// where it is not obvious. Sources: Nguyen, §2.1 (Vallado, "Fundamentals of Astrodynamics and
// Applications"), WGS-84 (NIMA TR8350.2), IAU 2012/2015 resolutions, IERS Conventions 2010.

namespace formsim::environment {

inline constexpr double kPi = 3.141592653589793238462643;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kHalfPi = 0.5 * kPi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kArcsecToRad = kDegToRad / 3600.0;

// ---- time ----
inline constexpr double kSecondsPerDay = 86400.0;
inline constexpr double kJ2000Jd = 2451545.0;           // 2000-01-01 12:00 TT (Nguyen, §3.5)
inline constexpr double kJ1900Jd = 2415021.0;           // 1900-01-01 12:00 (Nguyen, §3.5 prints 2414021.0)
inline constexpr double kMjdZeroJd = 2400000.5;         // MJD = JD − 2 400 000.5
inline constexpr double kDaysPerJulianCentury = 36525.0;
inline constexpr double kTtMinusTaiS = 32.184;          // TT = TAI + 32.184 s (Nguyen, §3.7.1)

// ---- astronomy ----
inline constexpr double kAstronomicalUnitM = 149597870700.0;  // IAU 2012 B2 (Santos, §III)
inline constexpr double kSpeedOfLightM_S = 299792458.0;
inline constexpr double kSunRadiusM = 6.957e8;                // IAU 2015 B3 nominal solar radius
inline constexpr double kMoonRadiusM = 1737.4e3;              // IAU WGCCRE mean radius
inline constexpr double kSiderealYearS = 365.256363004 * kSecondsPerDay;  // J2000 sidereal year

// ---- Earth, Nguyen, §2.1 (Vallado) ----
inline constexpr double kEarthEquatorialRadiusM = 6378136.3;
inline constexpr double kEarthPolarRadiusM = 6356751.6005;
inline constexpr double kEarthFlattening = 0.003352813178;
inline constexpr double kEarthEccentricity = 0.081819221456;
inline constexpr double kEarthRotationRateRad_S = 7.292115e-5;  // ±1.5e-12 rad/s

// ---- Earth gravity (EGM-96 / WGS-84 values used by Vallado) ----
inline constexpr double kEarthGmM3_S2 = 3.986004418e14;
inline constexpr double kEarthJ2 = 1.08262668e-3;

// ---- WGS-84 ellipsoid ----
inline constexpr double kWgs84SemiMajorAxisM = 6378137.0;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;

// ---- geomagnetism ----
inline constexpr double kIgrfReferenceRadiusM = 6371200.0;  // IGRF reference sphere, 6371.2 km
// Core-mantle boundary, ≈ 3 485 km (PREM 3 480 km): an internal-field potential model has no
// meaning below it (its sources are there); the IGRF functions refuse radii below this.
inline constexpr double kCoreRadiusM = 3485000.0;

}  // namespace formsim::environment
