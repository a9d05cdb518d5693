#include "environment/sun.hpp"

#include <erfa.h>

#include <cmath>
#include <stdexcept>

#include "environment/constants.hpp"
#include "environment/format.hpp"

namespace formsim::environment {
namespace {

// Light time for 1 au, in days (≈ 499 s). The same number converts a velocity in au/day to units
// of c: v/c = v[au/d] · (au/c)/day.
constexpr double kLightTimePerAuDays = kAstronomicalUnitM / kSpeedOfLightM_S / kSecondsPerDay;

double deg(double d) { return d * kDegToRad; }

// Nguyen, §4.2 angles, shared by the Sun vector and the equation of time.
struct AlmanacAngles {
  double mean_longitude_deg;
  double mean_anomaly_rad;
  double ecliptic_longitude_rad;
};

AlmanacAngles almanac_angles(double t) {
  AlmanacAngles a{};
  a.mean_longitude_deg = 280.4606184 + 36000.77005362 * t;
  a.mean_anomaly_rad = wrap_two_pi(deg(357.5277233 + 35999.05034 * t));
  const double m = a.mean_anomaly_rad;
  a.ecliptic_longitude_rad = wrap_two_pi(
      deg(a.mean_longitude_deg + 1.914666471 * std::sin(m) + 0.019994643 * std::sin(2.0 * m)));
  return a;
}

}  // namespace

// ---------------------------------------------------------------- Almanac (Nguyen, §4.2)

SunAlmanac sun_almanac(const JulianDate& jd) {
  const double t = julian_centuries_since_j2000(jd);
  const AlmanacAngles a = almanac_angles(t);
  const double m = a.mean_anomaly_rad;
  const double lambda = a.ecliptic_longitude_rad;
  const double eps = deg(23.439291 - 0.0130042 * t);
  SunAlmanac out;
  out.mean_longitude_rad = wrap_two_pi(deg(a.mean_longitude_deg));
  out.mean_anomaly_rad = m;
  out.ecliptic_longitude_rad = lambda;
  out.obliquity_rad = eps;
  out.distance_au = 1.000140612 - 0.016708617 * std::cos(m) - 0.000139589 * std::cos(2.0 * m);
  out.unit_mod = Eigen::Vector3d(std::cos(lambda), std::cos(eps) * std::sin(lambda),
                                 std::sin(eps) * std::sin(lambda));
  return out;
}

Eigen::Vector3d sun_unit_almanac_mod(const JulianDate& jd) {
  const double t = julian_centuries_since_j2000(jd);
  const double m = deg(357.5277233 + 35999.05034 * t);
  const double lambda =
      deg(280.4606184 + 36000.77005362 * t + 1.914666471 * std::sin(m) + 0.019994643 * std::sin(2.0 * m));
  const double eps = deg(23.439291 - 0.0130042 * t);
  const double sl = std::sin(lambda);
  return Eigen::Vector3d(std::cos(lambda), std::cos(eps) * sl, std::sin(eps) * sl);
}

double equation_of_time_rad(const JulianDate& jd_ut1) {
  const AlmanacAngles a = almanac_angles(julian_centuries_since_j2000(jd_ut1));
  const double m = a.mean_anomaly_rad;
  const double l = a.ecliptic_longitude_rad;
  // 2.466° ≈ y and 0.053° ≈ y²/2 with y = tan²(ε/2) (reduction to the equator). The seed (and
  // Vallado) print 0.0053°, which leaves an 11 s error; see environment/test/sun_test.cpp.
  return deg(-1.914666471 * std::sin(m) - 0.019994643 * std::sin(2.0 * m) + 2.466 * std::sin(2.0 * l) -
             0.053 * std::sin(4.0 * l));
}

double equation_of_time_s(const JulianDate& jd_ut1) {
  return equation_of_time_rad(jd_ut1) * (kSecondsPerDay / kTwoPi);
}

// ---------------------------------------------------------------- Astronomy Answers (Pillet, §3.3)

SunAstronomyAnswers sun_astronomy_answers(const JulianDate& jd_ut, double latitude_rad,
                                          double east_longitude_rad) {
  if (!(std::fabs(latitude_rad) <= kHalfPi)) {
    throw std::invalid_argument("latitude_rad " + detail::format_number(latitude_rad) + " outside [−π/2, π/2]");
  }
  // Table 1 and Table 2 of Pillet (Astronomy Answers, Earth).
  constexpr double kM0 = 357.5291, kM1 = 0.98560028;
  constexpr double kC1 = 1.9148, kC2 = 0.0200, kC3 = 0.0003;
  constexpr double kPerihelion = 102.9373;
  constexpr double kA2 = -2.4657, kA4 = 0.0529, kA6 = -0.0014;
  constexpr double kD1 = 22.7908, kD3 = 0.5991, kD5 = 0.0492;
  constexpr double kTheta0 = 280.1470, kTheta1 = 360.9856235;
  constexpr double kJ0 = 0.0009, kJ1 = 0.0053, kJ2 = -0.0068, kJ3 = 1.0;

  const double days = (jd_ut.jd1 - kJ2000Jd) + jd_ut.jd2;
  const auto anomaly = [&](double d) { return wrap_two_pi(deg(kM0 + kM1 * d)); };
  const auto center = [&](double m) {
    return deg(kC1 * std::sin(m) + kC2 * std::sin(2.0 * m) + kC3 * std::sin(3.0 * m));
  };
  const auto sun_longitude = [&](double m) { return wrap_two_pi(m + deg(kPerihelion + 180.0) + center(m)); };

  SunAstronomyAnswers out;
  const double m = anomaly(days);
  const double lambda = sun_longitude(m);
  out.mean_anomaly_rad = m;
  out.equation_of_center_rad = center(m);
  out.ecliptic_longitude_rad = lambda;
  out.right_ascension_rad = wrap_two_pi(lambda + deg(kA2 * std::sin(2.0 * lambda) + kA4 * std::sin(4.0 * lambda) +
                                                     kA6 * std::sin(6.0 * lambda)));
  const double sl = std::sin(lambda);
  out.declination_rad = deg(kD1 * sl + kD3 * sl * sl * sl + kD5 * sl * sl * sl * sl * sl);
  // The method writes θ = θ0 + θ1 (J − J2000) − l_w with l_w the WEST longitude.
  const double west_longitude_deg = -east_longitude_rad * kRadToDeg;
  out.sidereal_time_rad = wrap_two_pi(deg(kTheta0 + kTheta1 * days - west_longitude_deg));
  out.hour_angle_rad = wrap_pi(out.sidereal_time_rad - out.right_ascension_rad);

  const double h = out.hour_angle_rad;
  const double dec = out.declination_rad;
  const double sp = std::sin(latitude_rad);
  const double cp = std::cos(latitude_rad);
  out.altitude_rad = std::asin(std::sin(dec) * sp + std::cos(dec) * cp * std::cos(h));
  // Astronomy Answers' A is from the south toward the west; from north toward east is A + 180°.
  const double a_south = std::atan2(std::sin(h), std::cos(h) * sp - std::tan(dec) * cp);
  out.azimuth_rad = wrap_two_pi(a_south + kPi);

  // Solar transit as Pillet writes it: n = round(n_x), n_x = (J − J2000 − J0)/J3 − l_w/360,
  // J_x = J + J3 (n − n_x), J_transit = J_x + J1 sin M + J2 sin 2λ☉ with M and λ☉ of this J.
  const double nx = (days - kJ0) / kJ3 - west_longitude_deg / 360.0;
  const double n = std::round(nx);
  const double transit = jd_ut.value() + kJ3 * (n - nx) + kJ1 * std::sin(m) + kJ2 * std::sin(2.0 * lambda);
  out.transit_jd = transit;
  return out;
}

// ---------------------------------------------------------------- circular (Santos, eq. 12)

Eigen::Vector3d sun_circular_eci_m(double seconds_since_march_equinox, double period_s,
                                   double inclination_rad) {
  if (!(period_s > 0.0)) {
    throw std::invalid_argument("period_s must be positive");
  }
  const double nu = kTwoPi * seconds_since_march_equinox / period_s;
  return kAstronomicalUnitM * Eigen::Vector3d(std::cos(nu), std::cos(inclination_rad) * std::sin(nu),
                                              std::sin(inclination_rad) * std::sin(nu));
}

// ---------------------------------------------------------------- precise (ERFA)

SunPrecise sun_precise_gcrs(const JulianDate& jd_tdb, SunCorrection correction) {
  double pvh[2][3];
  double pvb[2][3];
  eraEpv00(jd_tdb.jd1, jd_tdb.jd2, pvh, pvb);  // Earth: heliocentric and barycentric, BCRS, au, au/d
  const Eigen::Vector3d earth_helio(pvh[0][0], pvh[0][1], pvh[0][2]);
  const Eigen::Vector3d geometric = -earth_helio;  // au
  SunPrecise out;
  out.distance_au = geometric.norm();
  Eigen::Vector3d direction = geometric / out.distance_au;
  if (correction == SunCorrection::kApparent) {
    const Eigen::Vector3d earth_bary(pvb[0][0], pvb[0][1], pvb[0][2]);
    const Eigen::Vector3d earth_bary_v(pvb[1][0], pvb[1][1], pvb[1][2]);
    const Eigen::Vector3d earth_helio_v(pvh[1][0], pvh[1][1], pvh[1][2]);
    const Eigen::Vector3d sun_bary = earth_bary - earth_helio;
    const Eigen::Vector3d sun_bary_v = earth_bary_v - earth_helio_v;  // ≈ 0.01 km/s
    // Light time: the Sun as it was τ = |p|/c earlier (its barycentric motion over τ is linear to
    // far below a micro-arcsecond).
    Eigen::Vector3d p = geometric;
    for (int k = 0; k < 2; ++k) {
      const double tau_days = p.norm() * kLightTimePerAuDays;
      p = (sun_bary - tau_days * sun_bary_v) - earth_bary;
    }
    double pnat[3] = {p.x() / p.norm(), p.y() / p.norm(), p.z() / p.norm()};
    double v[3] = {earth_bary_v.x() * kLightTimePerAuDays, earth_bary_v.y() * kLightTimePerAuDays,
                   earth_bary_v.z() * kLightTimePerAuDays};  // units of c
    const double bm1 = std::sqrt(1.0 - (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    double ppr[3];
    eraAb(pnat, v, p.norm(), bm1, ppr);
    direction = Eigen::Vector3d(ppr[0], ppr[1], ppr[2]).normalized();
  }
  out.unit_gcrs = direction;
  out.position_gcrs_m = direction * (out.distance_au * kAstronomicalUnitM);
  return out;
}

// ---------------------------------------------------------------- sky positions

void horizontal_from_ecef(const Eigen::Vector3d& direction_ecef, const Geodetic& site,
                          double& altitude_rad, double& azimuth_rad) {
  const Eigen::Vector3d ned = ned_from_ecef(site.latitude_rad, site.longitude_rad) * direction_ecef;
  altitude_rad = std::atan2(-ned.z(), std::hypot(ned.x(), ned.y()));
  azimuth_rad = wrap_two_pi(std::atan2(ned.y(), ned.x()));
}

SkyPosition sun_sky_position(const TimeScales& time, const Geodetic& site, SunModel model,
                             double xp_rad, double yp_rad) {
  if (!(std::fabs(site.latitude_rad) <= kHalfPi)) {
    throw std::invalid_argument("latitude_rad " + detail::format_number(site.latitude_rad) + " outside [−π/2, π/2]");
  }
  SkyPosition out;
  switch (model) {
    case SunModel::kPrecise: {
      const SunPrecise sun = sun_precise_gcrs(time.jd_tdb, SunCorrection::kApparent);
      const Eigen::Vector3d r_itrs = itrs_from_gcrs(time.jd_tt, time.jd_ut1, xp_rad, yp_rad) * sun.position_gcrs_m;
      horizontal_from_ecef(r_itrs - site_position_ecef_m(site, kWgs84), site, out.altitude_rad, out.azimuth_rad);
      const Eigen::Vector3d tod = tod_from_gcrs(time.jd_tt) * sun.unit_gcrs;
      out.right_ascension_rad = wrap_two_pi(std::atan2(tod.y(), tod.x()));
      out.declination_rad = std::asin(tod.z());
      const double gast = eraGst06a(time.jd_ut1.jd1, time.jd_ut1.jd2, time.jd_tt.jd1, time.jd_tt.jd2);
      out.hour_angle_rad = wrap_pi(gast + site.longitude_rad - out.right_ascension_rad);
      out.equinox = "true of date";
      break;
    }
    case SunModel::kAlmanac: {
      const Eigen::Vector3d mod = sun_unit_almanac_mod(time.jd_ut1);
      const double gmst = gmst_iau1982_rad(time.jd_ut1);
      horizontal_from_ecef(ecef_from_eci_simple(gmst) * mod, site, out.altitude_rad, out.azimuth_rad);
      out.right_ascension_rad = wrap_two_pi(std::atan2(mod.y(), mod.x()));
      out.declination_rad = std::asin(mod.z());
      out.hour_angle_rad = wrap_pi(gmst + site.longitude_rad - out.right_ascension_rad);
      out.equinox = "mean of date";
      break;
    }
    case SunModel::kAstronomyAnswers: {
      const SunAstronomyAnswers aa = sun_astronomy_answers(time.jd_ut1, site.latitude_rad, site.longitude_rad);
      out.altitude_rad = aa.altitude_rad;
      out.azimuth_rad = aa.azimuth_rad;
      out.right_ascension_rad = aa.right_ascension_rad;
      out.declination_rad = aa.declination_rad;
      out.hour_angle_rad = aa.hour_angle_rad;
      out.equinox = "of date";
      break;
    }
  }
  return out;
}

// ---------------------------------------------------------------- sunrise / sunset

SunriseSunset sunrise_sunset(const CalendarDateTime& date, const Geodetic& site, double altitude_rad,
                             double dut1_s) {
  CalendarDateTime midnight = date;
  midnight.hour = 0;
  midnight.minute = 0;
  midnight.second = 0.0;
  // The site's mean solar day: local mean midnight is UTC midnight − λ/15° h (at λ = 180° the UTC
  // day would hold the sunset of one local day and the sunrise of the next). λ is taken in
  // [−180°, 180°] (360° is 0°, not the previous day; ±180° stay the two sides of the date line).
  const double lon_rad = std::remainder(site.longitude_rad, 2.0 * kPi);
  const TimeScales t0 = advance(time_scales_from_utc(midnight, dut1_s), -lon_rad / (2.0 * kPi) * kSecondsPerDay);
  const auto altitude = [&](double seconds) {
    return sun_sky_position(advance(t0, seconds), site, SunModel::kPrecise).altitude_rad;
  };
  const auto crossing = [&](double lo, double hi, bool rising) {
    for (int k = 0; k < 24; ++k) {  // 600 s / 2^24 ≪ 0.1 s
      const double mid = 0.5 * (lo + hi);
      const bool above = altitude(mid) > altitude_rad;
      if (above == rising) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return 0.5 * (lo + hi);
  };

  SunriseSunset out;
  constexpr double kStep = 600.0;
  double best_t = 0.0;
  double best_alt = -kPi;
  double previous = altitude(0.0);
  for (double t = 0.0; t < kSecondsPerDay; t += kStep) {
    const double next = altitude(t + kStep);
    if (previous > best_alt) {
      best_alt = previous;
      best_t = t;
    }
    if (previous <= altitude_rad && next > altitude_rad && !out.sunrise_jd_utc) {
      out.sunrise_jd_utc = t0.jd_utc.value() + crossing(t, t + kStep, true) / kSecondsPerDay;
    }
    if (previous > altitude_rad && next <= altitude_rad && !out.sunset_jd_utc) {
      out.sunset_jd_utc = t0.jd_utc.value() + crossing(t, t + kStep, false) / kSecondsPerDay;
    }
    previous = next;
  }
  // Golden-section refinement of the highest point around the best grid sample.
  double a = best_t - kStep;
  double b = best_t + kStep;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 40; ++k) {
    const double c = b - g * (b - a);
    const double d = a + g * (b - a);
    if (altitude(c) > altitude(d)) {
      b = d;
    } else {
      a = c;
    }
  }
  const double transit = 0.5 * (a + b);
  out.transit_jd_utc = t0.jd_utc.value() + transit / kSecondsPerDay;
  out.transit_altitude_rad = altitude(transit);
  return out;
}

}  // namespace formsim::environment
