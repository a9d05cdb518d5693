// The Moon: Nguyen, §5 worked examples (with errata), Vallado Example 5-3, the Almanac against
// ERFA (eraMoon98) over a century, the phase.
#include "environment/moon.hpp"

#include <Eigen/Dense>
#include <erfa.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "environment/earth.hpp"
#include "environment/sun.hpp"
#include "environment/test/test_support.hpp"

namespace formsim::environment {
namespace {

using test::angle_deg;

double wrap360(double deg) { return std::fmod(std::fmod(deg, 360.0) + 360.0, 360.0); }

TEST(SeedMoon, Moon1994April28) {
  // Nguyen, Code 5.1/5.2 and Vallado Example 5-3: 1994-04-28 00:00 UTC, T evaluated from that UT
  // (as Vallado does; the seed says TDB, 60 s later, which moves the Moon 60 km).
  const JulianDate jd = julian_date(parse_iso8601("1994-04-28T00:00:00"));
  const MoonAlmanac moon = moon_almanac(jd);
  const Eigen::Vector3d r_km = moon.position_mod_m / 1000.0;
  // Vallado prints r = [−134 240.626, −311 571.590, −126 693.785] km. This code gives
  // [−134 240.611, −311 571.556, −126 693.771]: 40 m apart, Vallado's rounding of his intermediate
  // λ, φ, ϑ (printed to 4–7 digits). 0.1 km bounds it.
  EXPECT_NEAR(r_km.x(), -134240.626, 0.1);
  EXPECT_NEAR(r_km.y(), -311571.590, 0.1);
  EXPECT_NEAR(r_km.z(), -126693.785, 0.1);
  // The seed prints [−134 241.192, −311 571.349, −126 693.681]: 0.6 km from Vallado's km vector and
  // from ours. It lies within 40 m of the Earth-radius vector [−21.047 085 1, −48.849 904 4,
  // −19.863 746 2] ER that circulates for this example (e.g. a third-party test citing Vallado
  // Ex. 5-3, presumably another edition) times 6378.137 km — a vector itself 0.6 km from the
  // algorithm and from Vallado's own km figures. We follow the algorithm.
  const Eigen::Vector3d seed(-134241.192, -311571.349, -126693.681);
  EXPECT_GT((r_km - seed).norm(), 0.5);
  EXPECT_LT((r_km - seed).norm(), 1.0);
  const Eigen::Vector3d er_quoted(-21.0470851, -48.8499044, -19.8637462);
  EXPECT_LT((seed - er_quoted * 6378.137).norm(), 0.04);  // the seed's likely provenance
  // This code's Earth-radius and unit outputs are its km vector over R⊕ = 6378.1363 km.
  const Eigen::Vector3d r_er = moon.unit_mod * moon.distance_earth_radii;
  EXPECT_LT((r_er - r_km / 6378.1363).norm(), 1e-9);
  EXPECT_NEAR(moon.unit_mod.norm(), 1.0, 1e-15);
  EXPECT_NEAR(moon.distance_m, moon.distance_earth_radii * kEarthEquatorialRadiusM, 1e-6);
}

TEST(SeedMoon, MeanElongationConstant) {
  // The seed prints D = 117.85° + 445 267.115° T. ERFA's IERS 2003 fundamental argument (eraFad03)
  // at J2000 is 297.850 195 47°: the seed's constant is 180° off. D enters the Almanac only as 2D,
  // so the slip does not move the Moon; the Almanac's combined arguments follow from 297.85°:
  const double d_erfa_deg = eraFad03(0.0) * kRadToDeg;
  EXPECT_NEAR(d_erfa_deg, 297.85, 0.005);
  EXPECT_NEAR(wrap360(d_erfa_deg - 117.85), 180.0, 0.005);
  EXPECT_NEAR(wrap360(134.9 - 2 * 297.85), 259.2, 1e-9);   // M − 2D
  EXPECT_NEAR(477198.85 - 2 * 445267.115, -413335.38, 1e-6);
  EXPECT_NEAR(wrap360(2 * 297.85), 235.7, 1e-9);           // 2D
  EXPECT_NEAR(2 * 445267.115, 890534.23, 1e-6);
  EXPECT_NEAR(wrap360(93.3 - 2 * 297.85), 217.6, 1e-9);    // u − 2D
  EXPECT_NEAR(wrap360(2 * 117.85), wrap360(2 * 297.85), 1e-9);  // why the slip is harmless
  // ERFA's other arguments at J2000 round to the seed's: M = 134.96°, u (= F) = 93.27°.
  EXPECT_NEAR(eraFal03(0.0) * kRadToDeg, 134.9, 0.07);
  EXPECT_NEAR(eraFaf03(0.0) * kRadToDeg, 93.3, 0.04);
}

TEST(SeedMoon, PercentIlluminatedOn2020April3) {
  // Nguyen, Code 5.3/5.4: 2020-04-03 00:00 UTC, 50 % (1 − cos(λ☾ − λ☉)) = 66.7277 %. This code
  // gives 66.7273 %: 0.0005° of phase angle (3 s of lunar motion), below the rounding of the
  // Almanac's own constants (e.g. its 2M phase 269.9° vs 2·134.9° moves this by 1.2e-4 %);
  // 1e-3 % bounds it.
  const JulianDate jd = julian_date(parse_iso8601("2020-04-03T00:00:00"));
  const MoonPhase phase = moon_phase_almanac(jd);
  EXPECT_NEAR(phase.illuminated_percent_seed, 66.7277, 1e-3);
  EXPECT_EQ(phase.name, MoonPhaseName::kFirstQuarter);  // 109.5° of elongation: sector 67.5°–112.5°
  // The seed prints the last longitude term as −0.11° sin u; with it the percentage would be
  // 66.760 %, not the printed 66.7277 %: the seed's own program used the Almanac's sin 2u.
  const double t = julian_centuries_since_j2000(jd);
  const double u = (93.3 + 483202.03 * t) * kDegToRad;
  const double two_u = (186.6 + 966404.05 * t) * kDegToRad;
  const double dlambda = (-0.11 * std::sin(u) + 0.11 * std::sin(two_u)) * kDegToRad;
  const double with_sin_u = 50.0 * (1.0 - std::cos(phase.phase_angle_rad + dlambda));
  EXPECT_GT(std::fabs(with_sin_u - 66.7277), 0.02);
  // The exact fraction (1 + cos i)/2, i the Sun–Moon–Earth angle, straight from ERFA's geometric
  // Earth (eraEpv00) and Moon (eraMoon98) here. The precise path uses the apparent Sun (aberration
  // ≈ 20.5″, light time): i moves by ≤ 25″ = 1.2e-4 rad, the fraction by ½ sin i · di ≤ 0.006
  // points, so 0.01. The Almanac path is within its century-wide bound (0.33 points, below).
  const TimeScales ts = time_scales_from_utc(parse_iso8601("2020-04-03T00:00:00"));
  double pvh[2][3];
  double pvb[2][3];
  eraEpv00(ts.jd_tdb.jd1, ts.jd_tdb.jd2, pvh, pvb);
  double pvm[2][3];
  eraMoon98(ts.jd_tt.jd1, ts.jd_tt.jd2, pvm);
  const Eigen::Vector3d sun(-pvh[0][0], -pvh[0][1], -pvh[0][2]);  // geocentric, au
  const Eigen::Vector3d moon(pvm[0][0], pvm[0][1], pvm[0][2]);
  const double cos_i = (sun - moon).normalized().dot((-moon).normalized());
  const double erfa_percent = 50.0 * (1.0 + cos_i);
  EXPECT_NEAR(100.0 * moon_phase_precise(ts.jd_tt, ts.jd_tdb).illuminated_fraction, erfa_percent, 0.01);
  EXPECT_NEAR(100.0 * phase.illuminated_fraction, erfa_percent, 0.33);
  // And it is not the seed's approximation, which ignores the Moon's latitude and the Sun's
  // parallax seen from the Moon (here 0.03 points apart).
  EXPECT_GT(std::fabs(erfa_percent - phase.illuminated_percent_seed), 0.01);
  RecordProperty("erfa_percent", std::to_string(erfa_percent));
}

// ---------------------------------------------------------------- Almanac vs ERFA over a century

TEST(MoonAccuracy, AlmanacAgainstErfaMoon98OverACentury) {
  // GIVEN 20 000 epochs 1950–2050 WHEN the Almanac Moon (MOD, T in TDB) is compared with ERFA's
  // eraMoon98 (geocentric GCRS, ≈ 10″) rotated GCRS → MOD by eraPmat06 THEN:
  //  - the Astronomical Almanac's stated accuracy holds — latitude within 0.2° always, longitude
  //    "rarely" beyond 0.3° (≤ 0.5 % of epochs);
  //  - the direction is within 0.3° at ≥ 99 % of the epochs. Its worst case, 0.37°, is the sum of
  //    the terms the 6-term longitude series drops (0.059° sin(2M − 2D), 0.057° sin(M + M☉ − 2D),
  //    0.053° sin(M + 2D), 0.046° sin(2D − M☉), 0.041° sin(M − M☉), 0.035° sin D, 0.030° …) combined
  //    with the latitude error; 0.4° bounds every epoch;
  //  - distance (R⊕ / sin ϑ) within 1500 km always.
  std::vector<double> direction;
  std::vector<double> longitude;
  std::vector<double> latitude;
  std::vector<double> distance_km;
  for (const JulianDate& tt : test::tt_epochs_1950_2050(1.8263)) {
    const JulianDate tdb = add_seconds(tt, eraDtdb(tt.jd1, tt.jd2, 0.0, 0.0, 0.0, 0.0));
    const MoonAlmanac a = moon_almanac(tdb);
    const Eigen::Vector3d ref = mod_from_gcrs(tt) * moon_precise_gcrs_m(tt);
    direction.push_back(angle_deg(a.position_mod_m, ref));
    const double ce = std::cos(a.obliquity_rad);
    const double se = std::sin(a.obliquity_rad);
    const Eigen::Vector3d u = ref.normalized();
    const double lon = std::atan2(ce * u.y() + se * u.z(), u.x());
    const double lat = std::asin(-se * u.y() + ce * u.z());
    longitude.push_back(std::fabs(wrap_pi(a.ecliptic_longitude_rad - lon)) * kRadToDeg);
    latitude.push_back(std::fabs(a.ecliptic_latitude_rad - lat) * kRadToDeg);
    distance_km.push_back(std::fabs(a.distance_m - ref.norm()) / 1000.0);
  }
  EXPECT_LE(test::max_of(latitude), 0.2);
  EXPECT_GE(test::fraction_within(longitude, 0.3), 0.995);
  EXPECT_GE(test::fraction_within(direction, 0.3), 0.99);
  EXPECT_LE(test::max_of(direction), 0.4);
  EXPECT_LE(test::max_of(distance_km), 1500.0);
  RecordProperty("epochs", static_cast<int>(direction.size()));
  RecordProperty("max_direction_error_deg", std::to_string(test::max_of(direction)));
  RecordProperty("share_direction_within_0.3deg", std::to_string(test::fraction_within(direction, 0.3)));
  RecordProperty("max_distance_error_km", std::to_string(test::max_of(distance_km)));
}

TEST(MoonAccuracy, IlluminatedFractionAgainstErfa) {
  // The exact fraction (1 + cos i)/2 from the Almanac Sun and Moon against the same formula on
  // ERFA's Sun and Moon. dF = ½ sin i · di, and i moves with the Moon's direction error
  // (≤ 0.37°, see above): ≤ 0.33 percentage points at every epoch; ≤ 0.2 points at ≥ 99.9 % of
  // them (the Moon is rarely at its worst when sin i ≈ 1).
  // The seed's % formula (ecliptic longitudes only) on ERFA's own positions is off by up to the
  // Moon's latitude effect ½(1 − cos 5.3°) = 0.21 points plus the Sun's parallax from the Moon
  // (≤ ½ · 0.15° in rad = 0.13 points): 0.35 points.
  std::vector<double> err;
  double worst_seed_formula = 0.0;
  for (const JulianDate& tt : test::tt_epochs_1950_2050(1.8263)) {
    const JulianDate tdb = add_seconds(tt, eraDtdb(tt.jd1, tt.jd2, 0.0, 0.0, 0.0, 0.0));
    const MoonPhase a = moon_phase_almanac(tdb);
    const MoonPhase p = moon_phase_precise(tt, tdb);
    err.push_back(100.0 * std::fabs(a.illuminated_fraction - p.illuminated_fraction));
    worst_seed_formula = std::fmax(worst_seed_formula, std::fabs(p.illuminated_percent_seed - 100.0 * p.illuminated_fraction));
  }
  EXPECT_LE(test::max_of(err), 0.33);
  EXPECT_GE(test::fraction_within(err, 0.2), 0.999);
  EXPECT_LE(worst_seed_formula, 0.35);
  RecordProperty("max_fraction_error_points", std::to_string(test::max_of(err)));
  RecordProperty("share_within_0.2_points", std::to_string(test::fraction_within(err, 0.2)));
  RecordProperty("max_seed_formula_error_points", std::to_string(worst_seed_formula));
}

TEST(Moon, PreciseIsErfaMoon98) {
  const JulianDate tt{2459000.5, 0.125};
  double pv[2][3];
  eraMoon98(tt.jd1, tt.jd2, pv);
  const Eigen::Vector3d r = moon_precise_gcrs_m(tt);
  EXPECT_EQ(r, Eigen::Vector3d(pv[0][0], pv[0][1], pv[0][2]) * kAstronomicalUnitM);
  EXPECT_GT(r.norm(), 356000e3);
  EXPECT_LT(r.norm(), 407000e3);
}

TEST(Moon, PhaseNamesAtThePrincipalPhasesOfApril2020) {
  // Published instants (USNO): first quarter 2020-04-01 10:21, full 04-08 02:35, last quarter
  // 04-14 22:56, new 04-23 02:26 UTC. At each the elongation in longitude is 90°/180°/270°/0° (the
  // precise model, to its ≈ 0.01°; 0.05° covers the minute rounding of the instants).
  struct Case {
    const char* utc;
    double phase_deg;
    MoonPhaseName name;
  };
  for (const Case& c : {Case{"2020-04-01T10:21:00", 90.0, MoonPhaseName::kFirstQuarter},
                        Case{"2020-04-08T02:35:00", 180.0, MoonPhaseName::kFullMoon},
                        Case{"2020-04-14T22:56:00", 270.0, MoonPhaseName::kLastQuarter},
                        Case{"2020-04-23T02:26:00", 0.0, MoonPhaseName::kNewMoon}}) {
    const TimeScales t = time_scales_from_utc(parse_iso8601(c.utc));
    const MoonPhase p = moon_phase_precise(t.jd_tt, t.jd_tdb);
    EXPECT_NEAR(wrap_pi((p.phase_angle_rad - c.phase_deg * kDegToRad)) * kRadToDeg, 0.0, 0.05) << c.utc;
    EXPECT_EQ(p.name, c.name) << c.utc;
  }
  // Between them: crescents and gibbous phases.
  const auto name_at = [](const char* utc) {
    const TimeScales t = time_scales_from_utc(parse_iso8601(utc));
    return moon_phase_precise(t.jd_tt, t.jd_tdb).name;
  };
  EXPECT_EQ(name_at("2020-03-28T00:00:00"), MoonPhaseName::kWaxingCrescent);
  EXPECT_EQ(name_at("2020-04-05T00:00:00"), MoonPhaseName::kWaxingGibbous);
  EXPECT_EQ(name_at("2020-04-11T12:00:00"), MoonPhaseName::kWaningGibbous);
  EXPECT_EQ(name_at("2020-04-19T00:00:00"), MoonPhaseName::kWaningCrescent);
  EXPECT_STREQ(to_string(MoonPhaseName::kWaxingGibbous), "waxing gibbous");
}

TEST(Moon, FractionIsHalfAtQuarterAndFullAtFull) {
  // Geometry check of (1 + cos i)/2 with hand-made vectors (MOD, obliquity 0).
  const Eigen::Vector3d sun(1.496e11, 0.0, 0.0);
  const MoonPhase full = moon_phase(sun, Eigen::Vector3d(-3.84e8, 0.0, 0.0), 0.0);
  EXPECT_NEAR(full.illuminated_fraction, 1.0, 1e-12);
  EXPECT_NEAR(full.phase_angle_rad, kPi, 1e-12);
  const MoonPhase quarter = moon_phase(sun, Eigen::Vector3d(0.0, 3.84e8, 0.0), 0.0);
  // i is 90° minus the Sun's parallax seen from the Moon: cos i = 3.84e8 / |Moon → Sun|.
  EXPECT_NEAR(quarter.illuminated_fraction, 0.5 + 0.5 * 3.84e8 / std::hypot(1.496e11, 3.84e8), 1e-15);
  EXPECT_NEAR(quarter.illuminated_percent_seed, 50.0, 1e-9);
}

}  // namespace
}  // namespace formsim::environment
