// The Sun: Nguyen, §4 (Almanac), Pillet, §3.3 (Astronomy Answers), Santos, eq. 12 (circular),
// the precise ERFA path, equation of time and sunrise/sunset — against seeds (with errata) and ERFA.
#include "environment/sun.hpp"

#include <erfa.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "environment/test/test_support.hpp"

namespace formsim::environment {
namespace {

using test::angle_deg;

// ERFA's reference apparent Sun for an observer: the Sun's BCRS position at t − τ as an ICRS
// "star" with its parallax, through eraAtco13 (parallax, light deflection, annual + diurnal
// aberration, IAU 2006/2000A precession–nutation, Earth rotation; no refraction: phpa = 0).
struct ErfaObserved {
  double altitude_rad;
  double azimuth_rad;
  double ra_cirs_rad;
  double dec_rad;
  double eo_rad;
};
ErfaObserved erfa_sun_observed(const CalendarDateTime& utc, const TimeScales& t, const Geodetic& site) {
  double pvh[2][3], pvb[2][3], eh[2][3], eb[2][3];
  eraEpv00(t.jd_tdb.jd1, t.jd_tdb.jd2, eh, eb);
  double tau_days = 499.0 / kSecondsPerDay;
  double sun[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    eraEpv00(t.jd_tdb.jd1, t.jd_tdb.jd2 - tau_days, pvh, pvb);
    double d2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      sun[i] = pvb[0][i] - pvh[0][i];
      d2 += (sun[i] - eb[0][i]) * (sun[i] - eb[0][i]);
    }
    tau_days = std::sqrt(d2) * kAstronomicalUnitM / kSpeedOfLightM_S / kSecondsPerDay;
  }
  double rc = 0.0, dc = 0.0;
  eraC2s(sun, &rc, &dc);
  const double dist_au = std::sqrt(sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]);
  const double px_arcsec = 1.0 / dist_au / kArcsecToRad;
  double u1 = 0.0, u2 = 0.0;
  eraDtf2d("UTC", utc.year, utc.month, utc.day, utc.hour, utc.minute, utc.second, &u1, &u2);
  ErfaObserved out{};
  double zob, hob, dob, rob, eo;
  eraAtco13(rc, dc, 0, 0, px_arcsec, 0, u1, u2, t.dut1_s, site.longitude_rad, site.latitude_rad, site.height_m, 0, 0, 0, 0,
            0, 0.55, &out.azimuth_rad, &zob, &hob, &dob, &rob, &eo);
  out.altitude_rad = kHalfPi - zob;
  eraAtci13(rc, dc, 0, 0, px_arcsec, 0, t.jd_tdb.jd1, t.jd_tdb.jd2, &out.ra_cirs_rad, &out.dec_rad, &out.eo_rad);
  return out;
}

// ---------------------------------------------------------------- Nguyen, §4.3

TEST(SeedSun, AlmanacSunOn2006April2) {
  // Nguyen, Code 4.1/4.2: 2006-04-02 00:00 UTC, printed unit vector [0.9776782, 0.1911521,
  // 0.0828717]. Erratum (docs/REFERENCES.md): that is 0.084° from what the algorithm gives.
  const JulianDate jd = julian_date(parse_iso8601("2006-04-02T00:00:00"));
  const SunAlmanac sun = sun_almanac(jd);
  const Eigen::Vector3d printed(0.9776782, 0.1911521, 0.0828717);
  EXPECT_NEAR(angle_deg(sun.unit_mod, printed), 0.084, 0.002);
  // Vallado's own Example 5-1 prints r = [0.977 194 5, 0.192 442 4, 0.083 430 8] AU. He uses the 2013
  // constants (λ_M = 280.460° + 36 000.771° T, M = 357.529 109 2° + …); the seed (and this code) the
  // 2001 ones (280.460 618 4°, 357.527 723 3°). The 0.000 62° between the mean longitudes is
  // 1.1e-5 rad, 1.0e-5 AU in y: 1.5e-5 AU covers it.
  const Eigen::Vector3d r_au = sun.position_mod_au();
  EXPECT_NEAR(r_au.x(), 0.9771945, 1.5e-5);
  EXPECT_NEAR(r_au.y(), 0.1924424, 1.5e-5);
  EXPECT_NEAR(r_au.z(), 0.0834308, 1.5e-5);
  // And against ERFA at that epoch (MOD, apparent): within the Almanac's 0.01°.
  const TimeScales t = time_scales_from_utc(parse_iso8601("2006-04-02T00:00:00"));
  const Eigen::Vector3d ref = mod_from_gcrs(t.jd_tt) * sun_precise_gcrs(t.jd_tdb).unit_gcrs;
  EXPECT_LT(angle_deg(sun.unit_mod, ref), 0.01);
  EXPECT_GT(angle_deg(printed, ref), 0.08);  // the printed vector is not the Sun
}

// ---------------------------------------------------------------- Almanac accuracy vs ERFA

TEST(SunAccuracy, AlmanacDirectionAgainstErfaOverACentury) {
  // GIVEN 20 000 epochs 1950–2050 WHEN the Almanac Sun (MOD) is compared with ERFA's apparent Sun
  // (eraEpv00 geocentric, light time, annual aberration eraAb) rotated GCRS → MOD by eraPmat06
  // THEN the Almanac's "0.01°" holds at ≥ 99.5 % of the epochs and never exceeds 0.011°.
  // The residual over 0.01° is what the formula leaves out: the Earth–Moon barycentre wobble
  // (≤ 0.0018°), Venus/Jupiter perturbations (≤ 0.003°), and a +0.002° mean bias of its fitted
  // mean longitude; 0.011° is that budget. T is taken in TDB here; with T_UT1 (as the seed
  // writes) the worst case is 0.0101°.
  std::vector<double> err_tdb;
  std::vector<double> err_ut1;
  for (const JulianDate& tt : test::tt_epochs_1950_2050(1.8263)) {
    const JulianDate tdb = add_seconds(tt, eraDtdb(tt.jd1, tt.jd2, 0.0, 0.0, 0.0, 0.0));
    const Eigen::Vector3d ref = mod_from_gcrs(tt) * sun_precise_gcrs(tdb).unit_gcrs;
    err_tdb.push_back(angle_deg(sun_unit_almanac_mod(tdb), ref));
    err_ut1.push_back(angle_deg(sun_unit_almanac_mod(add_seconds(tt, -69.0)), ref));  // ΔT ≈ 69 s
  }
  EXPECT_GE(err_tdb.size(), 19999u);
  EXPECT_LE(test::max_of(err_tdb), 0.011);
  EXPECT_GE(test::fraction_within(err_tdb, 0.01), 0.995);
  EXPECT_LE(test::max_of(err_ut1), 0.011);
  EXPECT_GE(test::fraction_within(err_ut1, 0.01), 0.999);
  RecordProperty("epochs", static_cast<int>(err_tdb.size()));
  RecordProperty("max_error_deg_T_tdb", std::to_string(test::max_of(err_tdb)));
  RecordProperty("max_error_deg_T_ut1", std::to_string(test::max_of(err_ut1)));
  RecordProperty("share_within_0.01deg_T_tdb", std::to_string(test::fraction_within(err_tdb, 0.01)));
}

TEST(SunAccuracy, AlmanacDistanceAgainstErfa) {
  // r☉ = 1.000 140 612 − 0.016 708 617 cos M − 0.000 139 589 cos 2M is a fixed ellipse: it leaves
  // out the Earth's monthly swing about the Earth–Moon barycentre (≤ 3.3e-5 AU) and the planetary
  // perturbations. Measured worst case 1950–2050: 8.7e-5 AU (5.8e-5 AU against the barycentre).
  // 1e-4 AU (0.01 %, 15 000 km) is that measurement rounded up: a regression guard, not a derived
  // bound; the acceptance criteria set none for the distance.
  double worst = 0.0;
  for (const JulianDate& tt : test::tt_epochs_1950_2050(3.7)) {
    worst = std::fmax(worst, std::fabs(sun_almanac(tt).distance_au - sun_precise_gcrs(tt).distance_au));
  }
  EXPECT_LT(worst, 1e-4);
  RecordProperty("max_distance_error_au", std::to_string(worst));
}

TEST(Sun, PreciseApparentDiffersFromGeometricByAberration) {
  // Annual aberration κ = 20.4955″ scaled by the Earth's speed (±1.7 %): 20.15″ … 20.85″; the Sun's
  // own light-time motion adds < 0.01″.
  for (const JulianDate& tt : test::tt_epochs_1950_2050(365.25 / 7.3)) {
    const SunPrecise a = sun_precise_gcrs(tt, SunCorrection::kApparent);
    const SunPrecise g = sun_precise_gcrs(tt, SunCorrection::kGeometric);
    const double arcsec = angle_deg(a.unit_gcrs, g.unit_gcrs) * 3600.0;
    EXPECT_GT(arcsec, 20.1);
    EXPECT_LT(arcsec, 20.9);
    EXPECT_NEAR(a.position_gcrs_m.norm(), g.distance_au * kAstronomicalUnitM, 1e-3);
    EXPECT_GT(g.distance_au, 0.983);
    EXPECT_LT(g.distance_au, 1.017);
  }
}

// ---------------------------------------------------------------- Pillet, §3.3

TEST(SeedSun, AstronomyAnswersTallinnExample) {
  // Pillet, §3.3, 2017-05-11 18:00 UTC, Tallinn University of Technology. The thesis swaps the
  // coordinates; Tallinn is lat 59.395884° N, lon 24.671431° E. With the correct JD 2457885.25:
  const JulianDate jd{2457885.0, 0.25};
  const double lat = 59.395884 * kDegToRad;
  const double lon = 24.671431 * kDegToRad;
  const SunAstronomyAnswers s = sun_astronomy_answers(jd, lat, lon);
  // Printed correctly by the thesis (to the digits printed): M = 126.48°, ν = M + C = 128°,
  // λ☉ = 50.939°.
  EXPECT_NEAR(s.mean_anomaly_rad * kRadToDeg, 126.48, 0.005);
  EXPECT_NEAR((s.mean_anomaly_rad + s.equation_of_center_rad) * kRadToDeg, 128.0, 0.5);
  EXPECT_NEAR(s.ecliptic_longitude_rad * kRadToDeg, 50.939, 0.0005);
  // The thesis prints C ≈ 1.5208°; the formula gives 1.5206° (2e-4° apart, unexplained).
  EXPECT_NEAR(s.equation_of_center_rad * kRadToDeg, 1.5206, 0.00005);
  // True values (the docs/REFERENCES.md erratum: alt ≈ 3.3°, az ≈ 300.8° from north). The method itself,
  // evaluated here another way: α, δ by the exact ecliptic → equatorial rotation with the
  // obliquity the A/D series stand for (23.4393°; the series reproduce it to ≤ 3e-4°), θ by the
  // seed's Table 2 with the EAST longitude, and alt/az from the local east-north-up components of
  // the direction. 1e-3° covers the series' 3e-4° carried through the spherical triangle.
  {
    const double d = jd.value() - 2451545.0;
    const double m = (357.5291 + 0.98560028 * d) * kDegToRad;
    const double c = (1.9148 * std::sin(m) + 0.0200 * std::sin(2 * m) + 0.0003 * std::sin(3 * m)) * kDegToRad;
    const double lam = m + c + (102.9373 + 180.0) * kDegToRad;
    const double eps = 23.4393 * kDegToRad;
    const double ra = std::atan2(std::sin(lam) * std::cos(eps), std::cos(lam));
    const double dec = std::asin(std::sin(lam) * std::sin(eps));
    const double theta = (280.1470 + 360.9856235 * d) * kDegToRad + lon;
    const double h = theta - ra;
    const double east = -std::cos(dec) * std::sin(h);
    const double north = std::sin(dec) * std::cos(lat) - std::cos(dec) * std::cos(h) * std::sin(lat);
    const double up = std::sin(dec) * std::sin(lat) + std::cos(dec) * std::cos(h) * std::cos(lat);
    const auto wrap_deg = [](double x) { return std::remainder(x, 360.0); };
    EXPECT_NEAR(wrap_deg((s.right_ascension_rad - ra) * kRadToDeg), 0.0, 1e-3);
    EXPECT_NEAR((s.declination_rad - dec) * kRadToDeg, 0.0, 1e-3);
    EXPECT_NEAR(s.altitude_rad * kRadToDeg, std::asin(up) * kRadToDeg, 1e-3);
    EXPECT_NEAR(wrap_deg(s.azimuth_rad * kRadToDeg - std::atan2(east, north) * kRadToDeg), 0.0, 1e-3);
    EXPECT_NEAR(s.altitude_rad * kRadToDeg, 3.3, 0.1);    // and it is the erratum's Sun, low in the north-west
    EXPECT_NEAR(s.azimuth_rad * kRadToDeg, 300.8, 0.35);  // (the method's 2000–2030 bound, test below)
    // Transit by the seed's formula with the east longitude (l_w = −λ), M and λ☉ of this J.
    const double nx = (d - 0.0009) + lon * kRadToDeg / 360.0;
    const double transit = jd.value() + (std::round(nx) - nx) + 0.0053 * std::sin(m) - 0.0068 * std::sin(2 * lam);
    EXPECT_NEAR(s.transit_jd, transit, 1e-9);
    // Local mean noon is 12 h − λ/15° = 10:21.3 UTC; the equation of time moves transit by ≤ 17 min.
    EXPECT_NEAR(s.transit_jd, 2457884.5 + (12.0 - lon * kRadToDeg / 15.0) / 24.0, 17.0 / 1440.0);
  }

  // Where the printed α = 49.487°, δ = 18.243°, L = 230.4°, λ = 231.9°, θ = 115.56°,
  // H = 4h24m18s, J_transit = "2357886.06703" and az = 258.78° come from: the day after (the
  // printed J = 2457886 is one day too many) with the longitude taken as WEST (θ = … − lon), and
  // the azimuth converted from south to north. Reproducing those mistakes reproduces them:
  const SunAstronomyAnswers w = sun_astronomy_answers(JulianDate{2457886.0, 0.25}, lat, -lon);
  EXPECT_NEAR(w.right_ascension_rad * kRadToDeg, 49.487, 0.0005);
  EXPECT_NEAR(w.declination_rad * kRadToDeg, 18.243, 0.0005);
  EXPECT_NEAR((w.mean_anomaly_rad * kRadToDeg) + 102.9373, 230.4, 0.05);
  EXPECT_NEAR(w.ecliptic_longitude_rad * kRadToDeg + 180.0, 231.9, 0.05);
  EXPECT_NEAR(w.sidereal_time_rad * kRadToDeg, 115.56, 0.005);
  EXPECT_NEAR(w.hour_angle_rad * kRadToDeg / 15.0, 4.0 + 24.0 / 60 + 18.0 / 3600, 1.0 / 3600);
  EXPECT_NEAR(w.transit_jd, 2457886.06703, 0.00001);
  EXPECT_NEAR(w.azimuth_rad * kRadToDeg, 258.78, 0.01);
  // Its printed altitude 27.44° matches no combination we found: the same inputs give 27.745°.
  EXPECT_NEAR(w.altitude_rad * kRadToDeg, 27.745, 0.001);
  // The precise model agrees with the erratum's true values (given to 0.1°), and with ERFA's own
  // observed place (erfa_sun_observed, above) to its 0.01°.
  const SkyPosition p = sun_sky_position(time_scales_from_utc(CalendarDateTime{2017, 5, 11, 18, 0, 0.0}),
                                         Geodetic{lat, lon, 0.0}, SunModel::kPrecise);
  EXPECT_NEAR(p.altitude_rad * kRadToDeg, 3.3, 0.05);
  EXPECT_NEAR(p.azimuth_rad * kRadToDeg, 300.8, 0.05);
  const CalendarDateTime at{2017, 5, 11, 18, 0, 0.0};
  const ErfaObserved ref = erfa_sun_observed(at, time_scales_from_utc(at), Geodetic{lat, lon, 0.0});
  EXPECT_NEAR(p.altitude_rad * kRadToDeg, ref.altitude_rad * kRadToDeg, 0.01);
  EXPECT_NEAR(p.azimuth_rad * kRadToDeg, ref.azimuth_rad * kRadToDeg, 0.01);
}

TEST(SunAccuracy, AstronomyAnswersAgainstPrecise2000To2030) {
  // The Astronomy Answers constants are a J2000 snapshot: its solar longitude advances at the
  // anomalistic rate 0.985 600 28°/d instead of the tropical 0.985 647 36°/d (0.0172°/yr behind the
  // equinox of date), and its θ0 = 280.1470° is 0.314° short of GMST at J2000 with a rate
  // 0.0087°/yr slow. Hour angle error −0.314° + 0.0085°/yr·t, declination error ≤ 0.4 × 0.0172°/yr·t:
  // over 2000–2030 altitude and azimuth errors stay within ≈ 0.33°; 0.35° is that bound.
  double worst_alt = 0.0;
  double worst_az = 0.0;
  int k = 0;
  for (int year = 2000; year < 2030; ++year) {
    for (int month = 1; month <= 12; month += 2) {
      for (int hour = 1; hour < 24; hour += 4) {
        ++k;
        const TimeScales t = time_scales_from_utc(CalendarDateTime{year, month, 1 + k % 28, hour, k % 60, 0.0});
        const Geodetic site{(-60.0 + (k * 37) % 120) * kDegToRad, (-180.0 + (k * 53) % 360) * kDegToRad, 0.0};
        const SkyPosition p = sun_sky_position(t, site, SunModel::kPrecise);
        const SkyPosition a = sun_sky_position(t, site, SunModel::kAstronomyAnswers);
        worst_alt = std::fmax(worst_alt, std::fabs(p.altitude_rad - a.altitude_rad) * kRadToDeg);
        if (p.altitude_rad < 80.0 * kDegToRad) {  // azimuth is ill-conditioned at the zenith
          worst_az = std::fmax(worst_az, std::fabs(wrap_pi(p.azimuth_rad - a.azimuth_rad)) * std::cos(p.altitude_rad) * kRadToDeg);
        }
      }
    }
  }
  EXPECT_LT(worst_alt, 0.35);
  EXPECT_LT(worst_az, 0.35);
  RecordProperty("max_alt_error_deg", std::to_string(worst_alt));
}

// ---------------------------------------------------------------- precise alt/az vs ERFA

TEST(SunAccuracy, PreciseAltAzAgainstErfaAtco13) {
  // GIVEN 1 080 (epoch, site) pairs 1960–2050 WHEN the precise path (eraEpv00 + eraAb → eraC2t06a →
  // topocentric WGS-84 → NED) is compared with eraAtco13 (no refraction) THEN alt and az agree to
  // ≤ 0.01° (they differ by diurnal aberration ≤ 0.32″, which the precise path leaves out).
  double worst_alt = 0.0;
  double worst_az = 0.0;
  double worst_radec = 0.0;
  int k = 0;
  for (int year = 1960; year < 2050; ++year) {
    for (int month = 1; month <= 12; ++month) {
      ++k;
      const CalendarDateTime utc{year, month, 1 + (year * month) % 28, (year + 3 * month) % 24, (7 * month) % 60, 13.0};
      const TimeScales t = time_scales_from_utc(utc, 0.37 * std::sin(k));
      const Geodetic site{(-75.0 + (k * 37) % 150) * kDegToRad, (-180.0 + (k * 53) % 360) * kDegToRad, 10.0 * (k % 400)};
      const SkyPosition p = sun_sky_position(t, site, SunModel::kPrecise);
      const ErfaObserved ref = erfa_sun_observed(utc, t, site);
      worst_alt = std::fmax(worst_alt, std::fabs(p.altitude_rad - ref.altitude_rad) * kRadToDeg);
      worst_az = std::fmax(worst_az, std::fabs(wrap_pi(p.azimuth_rad - ref.azimuth_rad)) * std::cos(p.altitude_rad) * kRadToDeg);
      // Geocentric apparent RA/Dec of date: the equinox-based RA is the CIO-based one minus the
      // equation of the origins.
      worst_radec = std::fmax(worst_radec, std::fabs(wrap_pi(p.right_ascension_rad - (ref.ra_cirs_rad - ref.eo_rad))) * kRadToDeg);
      worst_radec = std::fmax(worst_radec, std::fabs(p.declination_rad - ref.dec_rad) * kRadToDeg);
    }
  }
  EXPECT_LT(worst_alt, 0.01);
  EXPECT_LT(worst_az, 0.01);
  EXPECT_LT(worst_radec, 0.01);
  RecordProperty("epochs", k);
  RecordProperty("max_alt_error_deg", std::to_string(worst_alt));
  RecordProperty("max_az_error_deg", std::to_string(worst_az));
}

TEST(Sun, AlmanacSkyPositionNearPrecise) {
  // The Almanac Sun (0.011°) with IAU-82 GMST, geocentric: parallax 8.8″ = 0.0024° and nutation in
  // RA ≤ 0.005° add to it; 0.02° bounds the sum.
  int k = 0;
  for (int year = 1965; year < 2050; year += 3) {
    ++k;
    const TimeScales t = time_scales_from_utc(CalendarDateTime{year, 1 + k % 12, 3, k % 24, 17, 0.0});
    const Geodetic site{(k * 17 % 150 - 75.0) * kDegToRad, (k * 71 % 360 - 180.0) * kDegToRad, 0.0};
    const SkyPosition p = sun_sky_position(t, site, SunModel::kPrecise);
    const SkyPosition a = sun_sky_position(t, site, SunModel::kAlmanac);
    EXPECT_LT(std::fabs(p.altitude_rad - a.altitude_rad) * kRadToDeg, 0.02);
    EXPECT_STREQ(a.equinox, "mean of date");
    EXPECT_STREQ(p.equinox, "true of date");
  }
}

// ---------------------------------------------------------------- Santos, eq. 12

TEST(SeedSun, CircularModel) {
  const Eigen::Vector3d r0 = sun_circular_eci_m(0.0);
  EXPECT_LT((r0 - Eigen::Vector3d(kAstronomicalUnitM, 0, 0)).norm(), 1e-3);  // Santos, §VIII, 21 March
  const double i = 23.4 * kDegToRad;
  const Eigen::Vector3d r1 = sun_circular_eci_m(kSiderealYearS / 4.0);
  EXPECT_LT((r1 / kAstronomicalUnitM - Eigen::Vector3d(0.0, std::cos(i), std::sin(i))).norm(), 1e-12);
  EXPECT_NEAR(sun_circular_eci_m(123456.0).norm(), kAstronomicalUnitM, 1e-3);
  // Against the Almanac through the year from the March equinox of 2022 (2022-03-20 15:33 UTC):
  // the true Sun runs ahead of/behind the uniform one by the equation of centre, ±1.915°, and the
  // start already carries +1.86° of it, so the difference peaks near 1.915 + 1.86 = 3.78°; 3.85°
  // allows for ε = 23.4° vs 23.44° and the sidereal vs tropical year.
  const JulianDate equinox = julian_date(parse_iso8601("2022-03-20T15:33:00"));
  double worst = 0.0;
  for (double day = 0.0; day < 365.25; day += 0.5) {
    worst = std::fmax(worst, angle_deg(sun_circular_eci_m(day * kSecondsPerDay),
                                       sun_unit_almanac_mod(add_seconds(equinox, day * kSecondsPerDay))));
  }
  EXPECT_LT(worst, 3.85);
  EXPECT_GT(worst, 3.5);
  EXPECT_THROW(sun_circular_eci_m(0.0, 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------- equation of time

TEST(SeedSun, EquationOfTimeAgainstErfa) {
  // E = apparent − mean solar time = GHA☉ + 12 h − UT1 = GAST − α☉ + 12 h − UT1, with ERFA's GAST
  // (eraGst06a) and apparent Sun (true equator/equinox). The Almanac E inherits the Sun's 0.011°
  // (≤ 2.9 s of RA) and omits the equation of the equinoxes (≤ 1.15 s): 4 s bounds it.
  // With the seed's printed 0.0053° for the sin 4λ coefficient (= ½ tan⁴(ε/2) = 0.053°) the error
  // reaches 11 s; with its printed sin λ for sin 2λ it is minutes.
  double worst = 0.0;
  double worst_printed = 0.0;
  for (const JulianDate& tt : test::tt_epochs_1950_2050(7.3)) {
    const JulianDate ut1 = add_seconds(tt, -69.0);
    const Eigen::Vector3d tod = tod_from_gcrs(tt) * sun_precise_gcrs(tt).unit_gcrs;
    const double ra = std::atan2(tod.y(), tod.x());
    const double gast = eraGst06a(ut1.jd1, ut1.jd2, tt.jd1, tt.jd2);
    const double ut_angle = (ut1.jd1 + 0.5 - std::floor(ut1.jd1 + 0.5) + ut1.jd2) * kTwoPi;
    const double ref_s = wrap_pi(gast - ra + kPi - ut_angle) * kSecondsPerDay / kTwoPi;
    worst = std::fmax(worst, std::fabs(equation_of_time_s(ut1) - ref_s));
    const SunAlmanac s = sun_almanac(ut1);
    const double m = s.mean_anomaly_rad;
    const double l = s.ecliptic_longitude_rad;
    const double printed_deg = -1.914666471 * std::sin(m) - 0.019994643 * std::sin(2 * m) +
                               2.466 * std::sin(2 * l) - 0.0053 * std::sin(4 * l);
    worst_printed = std::fmax(worst_printed, std::fabs(printed_deg * 240.0 - ref_s));
  }
  EXPECT_LT(worst, 4.0);
  EXPECT_GT(worst_printed, 10.0);
  RecordProperty("max_eot_error_s", std::to_string(worst));
  // The seed's range, −14 … +16 minutes: the published extremes are −14 min 12 s (about Feb 11)
  // and +16 min 25 s (about Nov 3); 0.1 min holds the 4 s bound above plus the few seconds the
  // extremes move from year to year.
  const double feb = equation_of_time_s(julian_date(CalendarDateTime{2021, 2, 11, 12, 0, 0.0}));
  const double nov = equation_of_time_s(julian_date(CalendarDateTime{2021, 11, 3, 12, 0, 0.0}));
  EXPECT_NEAR(feb / 60.0, -14.2, 0.1);
  EXPECT_NEAR(nov / 60.0, 16.4, 0.1);
}

// ---------------------------------------------------------------- sunrise / sunset

TEST(Sun, SunriseSunsetTallinn) {
  const Geodetic tallinn{59.395884 * kDegToRad, 24.671431 * kDegToRad, 0.0};
  const SunriseSunset s = sunrise_sunset(CalendarDateTime{2017, 5, 11, 0, 0, 0.0}, tallinn);
  ASSERT_TRUE(s.sunrise_jd_utc.has_value());
  ASSERT_TRUE(s.sunset_jd_utc.has_value());
  // At the instants found the Sun's centre is at −0.833° (bisection to < 0.1 s; the Sun climbs
  // ≤ 0.004°/s here, so 1e-3° covers it).
  for (double jd : {*s.sunrise_jd_utc, *s.sunset_jd_utc}) {
    const CalendarDateTime c = calendar_date(JulianDate{jd, 0.0});
    const SkyPosition p = sun_sky_position(time_scales_from_utc(c), tallinn, SunModel::kPrecise);
    EXPECT_NEAR(p.altitude_rad * kRadToDeg, -0.833, 1e-3);
  }
  // Independent check: the hour-angle formula cos H₀ = (sin h₀ − sin φ sin δ)/(cos φ cos δ) with the
  // declination at transit gives the half-day length; δ changes 0.3°/day in May, which shifts
  // rise and set by ≤ 2 min in opposite senses, so the midpoint matches transit to 1 min and the
  // length to 4 min.
  const CalendarDateTime noon = calendar_date(JulianDate{s.transit_jd_utc, 0.0});
  const SkyPosition at_noon = sun_sky_position(time_scales_from_utc(noon), tallinn, SunModel::kPrecise);
  const double h0 = -0.833 * kDegToRad;
  const double cos_h = (std::sin(h0) - std::sin(tallinn.latitude_rad) * std::sin(at_noon.declination_rad)) /
                       (std::cos(tallinn.latitude_rad) * std::cos(at_noon.declination_rad));
  const double half_day_h = std::acos(cos_h) * kRadToDeg / 15.0 / 1.0027379;  // sidereal → solar
  EXPECT_NEAR((*s.sunset_jd_utc - *s.sunrise_jd_utc) * 24.0, 2.0 * half_day_h, 4.0 / 60.0);
  EXPECT_NEAR(0.5 * (*s.sunset_jd_utc + *s.sunrise_jd_utc), s.transit_jd_utc, 1.0 / 1440.0);
  // And the Pillet transit formula agrees with ours to its 0.0009 d (≈ 1.3 min) constants.
  const SunAstronomyAnswers aa = sun_astronomy_answers(JulianDate{s.transit_jd_utc, 0.0}, tallinn.latitude_rad,
                                                       tallinn.longitude_rad);
  EXPECT_NEAR(aa.transit_jd, s.transit_jd_utc, 2.0 / 1440.0);
}

TEST(Sun, SunriseSunsetOfTheLocalDayAtAnyLongitude) {
  // Far from Greenwich the UTC day would hold one local day's sunset and the next one's sunrise:
  // rise < transit < set within the local mean solar day, and the day's length is that of the
  // hour-angle formula (as for Tallinn above: 4 min) whatever the longitude.
  for (double lon_deg : {-180.0, -100.0, 0.0, 100.0, 150.0, 180.0}) {
    const Geodetic site{60.0 * kDegToRad, lon_deg * kDegToRad, 0.0};
    const SunriseSunset s = sunrise_sunset(CalendarDateTime{2022, 6, 21, 0, 0, 0.0}, site);
    ASSERT_TRUE(s.sunrise_jd_utc && s.sunset_jd_utc) << lon_deg;
    EXPECT_LT(*s.sunrise_jd_utc, s.transit_jd_utc) << lon_deg;
    EXPECT_LT(s.transit_jd_utc, *s.sunset_jd_utc) << lon_deg;
    const CalendarDateTime noon = calendar_date(JulianDate{s.transit_jd_utc, 0.0});
    const double dec = sun_sky_position(time_scales_from_utc(noon), site, SunModel::kPrecise).declination_rad;
    const double h0 = -0.833 * kDegToRad;
    const double cos_h = (std::sin(h0) - std::sin(site.latitude_rad) * std::sin(dec)) / (std::cos(site.latitude_rad) * std::cos(dec));
    const double day_h = 2.0 * std::acos(cos_h) * kRadToDeg / 15.0 / 1.0027379;
    EXPECT_NEAR((*s.sunset_jd_utc - *s.sunrise_jd_utc) * 24.0, day_h, 4.0 / 60.0) << lon_deg;
    // Local mean noon is 12 h − λ/15° h UTC; transit is within the equation of time (≤ 17 min) of it.
    const double mean_noon_jd = 2459751.5 + 0.5 - lon_deg / 360.0;
    EXPECT_NEAR(s.transit_jd_utc, mean_noon_jd, 17.0 / 1440.0) << lon_deg;
  }
}

// GIVEN east longitudes past 180° (the CLI takes up to 360°) WHEN the day is found THEN it is the day
// of the same meridian taken in [−180°, 180°]: 360° is Greenwich's day, not the one before (the
// midnight offset λ/15° h must not reach a whole day).
TEST(Sun, SunriseSunsetOfALongitudePast180IsThatOfTheSameMeridian) {
  for (double lon_deg : {0.0, 10.0, 100.0, 179.0}) {
    const CalendarDateTime day{2022, 6, 21, 0, 0, 0.0};
    const SunriseSunset a = sunrise_sunset(day, Geodetic{60.0 * kDegToRad, lon_deg * kDegToRad, 0.0});
    const SunriseSunset b = sunrise_sunset(day, Geodetic{60.0 * kDegToRad, (lon_deg + 360.0) * kDegToRad, 0.0});
    ASSERT_TRUE(a.sunrise_jd_utc && b.sunrise_jd_utc) << lon_deg;
    // The site's position from 360° + λ differs from λ's by the rounding of cos/sin (1e-16 rad):
    // a millisecond is far below the 0.1 s bisection; a day's slip is 86 400 s.
    EXPECT_NEAR(*b.sunrise_jd_utc, *a.sunrise_jd_utc, 1e-3 / 86400.0) << lon_deg;
    EXPECT_NEAR(b.transit_jd_utc, a.transit_jd_utc, 1e-3 / 86400.0) << lon_deg;
  }
}

TEST(Sun, MidnightSunHasNoSunset) {
  const Geodetic tromso{69.65 * kDegToRad, 18.96 * kDegToRad, 0.0};
  const SunriseSunset s = sunrise_sunset(CalendarDateTime{2021, 6, 21, 0, 0, 0.0}, tromso);
  EXPECT_FALSE(s.sunrise_jd_utc.has_value());
  EXPECT_FALSE(s.sunset_jd_utc.has_value());
  EXPECT_GT(s.transit_altitude_rad, 40.0 * kDegToRad);
}

TEST(Sun, RejectsBadLatitude) {
  EXPECT_THROW(sun_astronomy_answers(JulianDate{2451545.0, 0.0}, 2.0, 0.0), std::invalid_argument);
  EXPECT_THROW(sun_sky_position(time_scales_from_utc(CalendarDateTime{}), Geodetic{1.6, 0.0, 0.0}, SunModel::kPrecise),
               std::invalid_argument);
}

}  // namespace
}  // namespace formsim::environment
