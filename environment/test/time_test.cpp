// Time: Nguyen, §3 and Pillet, §3.3 worked examples (with their errata), and the time scales,
// Julian dates and sidereal times against ERFA over many epochs.
#include "environment/time.hpp"

#include <erfa.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "environment/constants.hpp"
#include "environment/test/test_support.hpp"

namespace formsim::environment {
namespace {

// Half a unit in the last printed digit of a JD printed with 10 decimals.
constexpr double kPrinted10DecimalsDays = 5e-11;

double seconds_apart(const JulianDate& a, double jd1, double jd2) {
  return ((a.jd1 - jd1) + (a.jd2 - jd2)) * kSecondsPerDay;
}

// ---------------------------------------------------------------- Nguyen, §3.5

TEST(SeedTime, J2000JulianDate) {
  // GIVEN 2000-01-01 12:00:00 (Nguyen, Code 3.1) WHEN converted THEN JD = 2451545.0 exactly.
  const CalendarDateTime j2000{2000, 1, 1, 12, 0, 0.0};
  EXPECT_EQ(julian_date(j2000).value(), 2451545.0);
  EXPECT_EQ(julian_date_1900_2100(j2000).value(), 2451545.0);
  EXPECT_EQ(julian_date(j2000).value(), kJ2000Jd);
  // The seed prints "J1900 = 2414021.0 = January 1st, 1900 12:00": a 1000-day typo; the JD of
  // 1900-01-01 12:00 is 2415021.0.
  EXPECT_EQ(julian_date(CalendarDateTime{1900, 1, 1, 12, 0, 0.0}).value(), 2415021.0);
  EXPECT_EQ(kJ1900Jd, 2415021.0);
  EXPECT_DOUBLE_EQ(modified_julian_date(julian_date(j2000)), 51544.5);
}

TEST(SeedTime, PrintedValladoFormulaIsMisprinted) {
  // The seed prints JD = 367 yr − INT(7(yr + INT((mo+9)/12))/4) + INT(275 mo/9) + d + 172013.5
  // + (s/60 + min)/60 + h. Vallado's Alg. 14 has 1 721 013.5 and divides the time by 24. The
  // printed form gives nonsense for J2000; the corrected form (julian_date_1900_2100) gives
  // 2451545.0 (checked above).
  const double yr = 2000;
  const double mo = 1;
  const double d = 1;
  const double printed = 367 * yr - std::floor(7 * (yr + std::floor((mo + 9) / 12)) / 4) +
                         std::floor(275 * mo / 9) + d + 172013.5 + (0.0 / 60 + 0) / 60 + 12;
  EXPECT_NEAR(printed, 2451545.0 - 1549000.0 + 11.5, 1e-9);  // 1 549 000 d too small, 11.5 d too large
}

TEST(SeedTime, ValladoFormulaMatchesGeneralFormulaInItsRange) {
  for (int year = 1900; year <= 2100; year += 7) {
    for (int month = 1; month <= 12; ++month) {
      const CalendarDateTime date{year, month, 17, 13, 47, 31.25};
      if ((year == 1900 && month < 3) || (year == 2100 && month > 2)) {
        EXPECT_THROW(julian_date_1900_2100(date), std::out_of_range);
        continue;
      }
      // Same day number exactly; the time fractions agree to rounding (1e-9 s ≪ any use).
      const JulianDate a = julian_date(date);
      const JulianDate b = julian_date_1900_2100(date);
      EXPECT_EQ(a.jd1, b.jd1);
      EXPECT_NEAR(seconds_between(a, b), 0.0, 1e-9);
    }
  }
}

TEST(Time, JulianDateAgreesWithErfaCal2jd) {
  // Proleptic Gregorian over seven millennia, every month, days 1 and 28.
  for (int year = -4000; year <= 3000; year += 13) {
    for (int month = 1; month <= 12; ++month) {
      for (int day : {1, 28}) {
        double djm0 = 0.0;
        double djm = 0.0;
        ASSERT_EQ(eraCal2jd(year, month, day, &djm0, &djm), 0);
        const JulianDate jd = julian_date(CalendarDateTime{year, month, day, 0, 0, 0.0});
        EXPECT_EQ(jd.value(), djm0 + djm) << year << "-" << month << "-" << day;  // integers + 0.5: exact
      }
    }
  }
}

TEST(Time, CalendarDateRoundTripsAndAgreesWithErfaJd2cal) {
  for (double jd = 2299160.5; jd < 2816787.5; jd += 1234.5678) {
    const JulianDate in{std::floor(jd) + 0.5, jd - std::floor(jd) - 0.5};  // jd2 in [−0.5, 0.5)
    const CalendarDateTime c = calendar_date(in);
    int iy = 0;
    int im = 0;
    int id = 0;
    double fd = 0.0;
    ASSERT_EQ(eraJd2cal(in.jd1, in.jd2, &iy, &im, &id, &fd), 0);
    EXPECT_EQ(c.year, iy);
    EXPECT_EQ(c.month, im);
    EXPECT_EQ(c.day, id);
    // Seconds rounded to 1e-9 s by calendar_date; eraJd2cal's fd carries ~1e-11 d (≈ 1e-6 s) of
    // rounding: 2e-6 s.
    EXPECT_NEAR(seconds_of_day(c), fd * kSecondsPerDay, 2e-6);
    EXPECT_NEAR(seconds_between(julian_date(c), in), 0.0, 2e-6);
  }
}

// ---------------------------------------------------------------- Nguyen, §3.6–3.7

TEST(SeedTime, TaiOfTheSeedEpoch) {
  // Nguyen, Code 3.3/3.4: 2022-03-24 12:02:00 UTC → TAI JD 2459663.0018171296 (TAI − UTC = 37 s).
  // The seed writes the input as [2022, 3, 24, 12, 1, 60]; 12:01:60 is not a UTC label (only a
  // day ending in a leap second has a 60th second, at 23:59), so it is rejected; 12:02:00 is meant.
  const TimeScales t = time_scales_from_utc(parse_iso8601("2022-03-24T12:02:00"));
  EXPECT_EQ(t.tai_minus_utc_s, 37.0);
  EXPECT_NEAR((t.jd_tai.jd1 - 2459663.0) + t.jd_tai.jd2, 0.0018171296, kPrinted10DecimalsDays);
  EXPECT_THROW(time_scales_from_utc(CalendarDateTime{2022, 3, 24, 12, 1, 60.0}), std::invalid_argument);
}

TEST(SeedTime, TerrestrialTimeOfTheSeedEpoch) {
  // Seed erratum (docs/REFERENCES.md): the printed TT 2459695.1858171294 is TAI + 32.184 DAYS. TT = TAI +
  // 32.184 s = 2459663.0021896297 (ERFA eraTaitt gives the same).
  const TimeScales t = time_scales_from_utc(parse_iso8601("2022-03-24T12:02:00Z"));
  EXPECT_NEAR((t.jd_tt.jd1 - 2459663.0) + t.jd_tt.jd2, 0.0021896296, kPrinted10DecimalsDays);
  EXPECT_NEAR(seconds_between(t.jd_tt, t.jd_tai), 32.184, 1e-9);
  // Reproduce the seed's mistake to show where its number comes from (its last digit is the
  // rounding of a double near 2.46e6, 4.7e-10 d per unit in the last place).
  EXPECT_NEAR(t.jd_tai.value() + 32.184, 2459695.1858171294, 5e-10);
  double tt1 = 0.0;
  double tt2 = 0.0;
  ASSERT_EQ(eraTaitt(t.jd_tai.jd1, t.jd_tai.jd2, &tt1, &tt2), 0);
  // The same offset, split over two-part dates differently: 1e-6 s is the time-scale bound.
  EXPECT_NEAR(seconds_apart(t.jd_tt, tt1, tt2), 0.0, 1e-6);
}

TEST(SeedTime, TdbTwoTermApproximationWithinItsOmittedTerms) {
  // Nguyen, §3.7.2: TDB ≈ TT + 0.001658 sin M + 0.000 013 85 sin 2M. Against eraDtdb's full
  // Fairhead–Bretagnon series over 1950–2050. The approximation omits the series' other terms; the
  // largest ones (22.4, 4.8, 4.7, 2.3, 1.7, 1.6, 1.3, 1.2, 1.1 µs …, plus the 1.3 µs error of the
  // rounded 1658 µs amplitude and the 102 µs·T secular term, ≤ 5 µs here) add up to ≈ 45 µs, so
  // 50 µs is the bound it can be held to.
  double worst = 0.0;
  for (const JulianDate& tt : test::tt_epochs_1950_2050(3.3)) {
    const double erfa = eraDtdb(tt.jd1, tt.jd2, 0.0, 0.0, 0.0, 0.0);
    worst = std::fmax(worst, std::fabs(tdb_minus_tt_seed_s(tt) - erfa));
  }
  EXPECT_LT(worst, 50e-6);
  RecordProperty("max_seed_tdb_error_us", std::to_string(worst * 1e6));
}

// ---------------------------------------------------------------- time scales vs ERFA

TEST(TimeScales, AgreeWithErfaChainToAMicrosecond) {
  // GIVEN UTC instants from 1960 to 2050 (including leap-second days and 1960s rate offsets)
  // WHEN converted by time_scales_from_utc THEN TAI, TT, TDB and UT1 match ERFA's own chain
  // (eraDtf2d → eraUtctai → eraTaitt → eraDtdb; UT1 = TAI + ΔUT1 − (TAI − UTC) via eraTaiut1) to
  // ≤ 1 µs. Note: ERFA's eraUtcut1 takes TAI − UTC at 0h of the day; before 1972, when TAI − UTC
  // drifted by up to 2.6 ms/day, that differs from UT1 = UTC + ΔUT1 at the instant by up to 2.6 ms
  // (checked separately below), so UT1 is built from ERFA's pieces with the instantaneous value.
  double worst_s = 0.0;
  int n = 0;
  const auto check = [&](const CalendarDateTime& utc, double dut1) {
    const TimeScales t = time_scales_from_utc(utc, dut1);
    double u1 = 0.0, u2 = 0.0, a1 = 0.0, a2 = 0.0, t1 = 0.0, t2 = 0.0, ut1a = 0.0, ut1b = 0.0;
    ASSERT_GE(eraDtf2d("UTC", utc.year, utc.month, utc.day, utc.hour, utc.minute, utc.second, &u1, &u2), 0);
    ASSERT_GE(eraUtctai(u1, u2, &a1, &a2), 0);
    ASSERT_EQ(eraTaitt(a1, a2, &t1, &t2), 0);
    double dat = 0.0;
    ASSERT_GE(eraDat(utc.year, utc.month, utc.day, std::fmin(seconds_of_day(utc) / kSecondsPerDay, 1.0), &dat), 0);
    ASSERT_EQ(eraTaiut1(a1, a2, dut1 - dat, &ut1a, &ut1b), 0);
    double ut_frac = 0.0;
    {
      int iy, im, id;
      eraJd2cal(ut1a, ut1b, &iy, &im, &id, &ut_frac);
    }
    const double dtdb = eraDtdb(t1, t2, ut_frac, 0.0, 0.0, 0.0);
    worst_s = std::fmax(worst_s, std::fabs(seconds_apart(t.jd_tai, a1, a2)));
    worst_s = std::fmax(worst_s, std::fabs(seconds_apart(t.jd_tt, t1, t2)));
    worst_s = std::fmax(worst_s, std::fabs(seconds_apart(t.jd_tdb, t1, t2 + dtdb / kSecondsPerDay)));
    worst_s = std::fmax(worst_s, std::fabs(seconds_apart(t.jd_ut1, ut1a, ut1b)));
    ++n;
  };
  for (int year = 1960; year <= 2050; ++year) {
    for (int month = 1; month <= 12; month += 1) {
      const int day = 1 + (year * 7 + month * 3) % 28;
      const double second = std::fmod(year * 0.731 + month * 3.7, 60.0);
      check(CalendarDateTime{year, month, day, (year + month) % 24, (year * month) % 60, second},
            0.9 * std::sin(year + month));
    }
  }
  // Leap-second days: the last second and the leap second itself.
  for (const CalendarDateTime& c : {CalendarDateTime{1972, 6, 30, 23, 59, 60.5}, CalendarDateTime{1998, 12, 31, 23, 59, 60.25},
                                    CalendarDateTime{2016, 12, 31, 23, 59, 60.999}, CalendarDateTime{2016, 12, 31, 23, 59, 59.5},
                                    CalendarDateTime{2017, 1, 1, 0, 0, 0.0}}) {
    check(c, 0.3);
  }
  EXPECT_LT(worst_s, 1e-6);
  RecordProperty("epochs", n);
  RecordProperty("max_time_scale_error_ns", std::to_string(worst_s * 1e9));
}

TEST(TimeScales, Ut1IsUtcPlusDut1AlsoBefore1972) {
  // UT1 − UTC = ΔUT1 at the instant, by definition. ERFA's eraUtcut1 uses TAI − UTC at 0h and so,
  // in 1968 (drift 0.002 592 s/day), is 0.002 592 × 0.75 s = 1.9 ms off at 18:00.
  const CalendarDateTime utc{1968, 6, 1, 18, 0, 0.0};
  const TimeScales t = time_scales_from_utc(utc, 0.1);
  EXPECT_NEAR(seconds_between(t.jd_ut1, t.jd_utc), 0.1, 1e-9);
  double u1, u2, b1, b2;
  eraDtf2d("UTC", 1968, 6, 1, 18, 0, 0.0, &u1, &u2);
  eraUtcut1(u1, u2, 0.1, &b1, &b2);
  EXPECT_NEAR(seconds_apart(t.jd_ut1, b1, b2), -0.002592 * 0.75, 1e-6);
}

TEST(TimeScales, LeapSecondIsContinuousInTai) {
  // 2016-12-31 23:59:60 exists; TAI runs on uniformly through it.
  const TimeScales before = time_scales_from_utc(CalendarDateTime{2016, 12, 31, 23, 59, 59.0});
  const TimeScales leap = time_scales_from_utc(CalendarDateTime{2016, 12, 31, 23, 59, 60.0});
  const TimeScales after = time_scales_from_utc(CalendarDateTime{2017, 1, 1, 0, 0, 0.0});
  EXPECT_EQ(before.tai_minus_utc_s, 36.0);
  EXPECT_EQ(after.tai_minus_utc_s, 37.0);
  EXPECT_NEAR(seconds_between(leap.jd_tai, before.jd_tai), 1.0, 1e-9);
  EXPECT_NEAR(seconds_between(after.jd_tai, leap.jd_tai), 1.0, 1e-9);
  // A day without a leap second has no 23:59:60.
  EXPECT_THROW(time_scales_from_utc(CalendarDateTime{2022, 3, 24, 23, 59, 60.0}), std::invalid_argument);
}

TEST(TimeScales, RejectsWhatIsNotUtc) {
  EXPECT_THROW(time_scales_from_utc(CalendarDateTime{1959, 12, 31, 0, 0, 0.0}), std::out_of_range);
  EXPECT_THROW(time_scales_from_utc(CalendarDateTime{2020, 1, 1, 0, 0, 0.0}, 1.5), std::invalid_argument);
  // eraDat's table ends after its release; later dates are flagged, not refused.
  EXPECT_TRUE(time_scales_from_utc(CalendarDateTime{2045, 1, 1, 0, 0, 0.0}).leap_table_extrapolated);
  EXPECT_FALSE(time_scales_from_utc(CalendarDateTime{2020, 1, 1, 0, 0, 0.0}).leap_table_extrapolated);
}

TEST(TimeScales, AdvanceMatchesAFreshConversion) {
  const TimeScales t0 = time_scales_from_utc(CalendarDateTime{2021, 6, 1, 0, 0, 0.0}, 0.1);
  const TimeScales t1 = advance(t0, 86400.0 * 3 + 0.25);
  const TimeScales ref = time_scales_from_utc(CalendarDateTime{2021, 6, 4, 0, 0, 0.25}, 0.1);
  // No leap second in between: the same instant to rounding of the two-part dates (< 1 ns).
  EXPECT_NEAR(seconds_between(t1.jd_tt, ref.jd_tt), 0.0, 1e-9);
  EXPECT_NEAR(seconds_between(t1.jd_tdb, ref.jd_tdb), 0.0, 1e-9);
  EXPECT_NEAR(seconds_between(t1.jd_ut1, ref.jd_ut1), 0.0, 1e-9);
  EXPECT_EQ(t1.utc_calendar.day, 4);
}

// ---------------------------------------------------------------- Pillet, §3.3 Julian dates

TEST(SeedTime, AstronomyAnswersJulianDayOfTallinnExample) {
  // Pillet, §3.3, 2017-05-11 18:00:00: a = 0, y = 6817, m = 2 as printed. The printed day number
  // J = 2457886 is one too many: the formula gives 2457885 (eraCal2jd agrees); and JD = J + (18 −
  // 12)/24 = 2457885.25, printed "2357886.25" (docs/REFERENCES.md erratum: a typo for 2457885.25). The
  // intermediate a = (14 − 5) div 12 = 0, y = 2017 + 4800 − a = 6817, m = 5 + 12a − 3 = 2 are the
  // printed ones; only the last step is off.
  EXPECT_EQ(julian_day_number(2017, 5, 11), 2457885);
  const JulianDate jd = julian_date(CalendarDateTime{2017, 5, 11, 18, 0, 0.0});
  EXPECT_EQ(jd.value(), 2457885.25);
  double djm0 = 0.0;
  double djm = 0.0;
  ASSERT_EQ(eraCal2jd(2017, 5, 11, &djm0, &djm), 0);
  EXPECT_EQ(djm0 + djm + 0.75, 2457885.25);
}

// ---------------------------------------------------------------- sidereal time

TEST(Gmst, Iau2006IsErfaGmst06) {
  // The wrapper passes the two-part dates through unchanged: equality is exact.
  for (const JulianDate& tt : test::tt_epochs_1950_2050(97.3)) {
    const JulianDate ut1 = add_seconds(tt, -65.0);
    EXPECT_EQ(gmst_iau2006_rad(ut1, tt), eraGmst06(ut1.jd1, ut1.jd2, tt.jd1, tt.jd2));
  }
  // From UTC through this library's time scales, against ERFA's own chain: the 1 µs time-scale bound
  // is 7.3e-11 rad of Earth rotation.
  for (int year = 1962; year <= 2049; year += 3) {
    const CalendarDateTime utc{year, 7, 14, 5, 31, 12.5};
    const TimeScales t = time_scales_from_utc(utc, -0.2);
    double u1, u2, a1, a2, t1, t2, b1, b2, dat;
    eraDtf2d("UTC", utc.year, utc.month, utc.day, utc.hour, utc.minute, utc.second, &u1, &u2);
    eraUtctai(u1, u2, &a1, &a2);
    eraTaitt(a1, a2, &t1, &t2);
    eraDat(utc.year, utc.month, utc.day, seconds_of_day(utc) / kSecondsPerDay, &dat);
    eraTaiut1(a1, a2, -0.2 - dat, &b1, &b2);  // UT1 = UTC + ΔUT1 (see AgreeWithErfaChainToAMicrosecond)
    EXPECT_NEAR(gmst_iau2006_rad(t.jd_ut1, t.jd_tt), eraGmst06(b1, b2, t1, t2), 7.3e-11) << year;
  }
}

TEST(Gmst, Iau1982PolynomialAgreesWithErfaGmst82) {
  // Same polynomial, evaluated independently: only rounding differs (1e-12 rad = 0.2 µas).
  for (const JulianDate& ut1 : test::tt_epochs_1950_2050(41.7)) {
    EXPECT_NEAR(wrap_pi(gmst_iau1982_rad(ut1) - eraGmst82(ut1.jd1, ut1.jd2)), 0.0, 1e-12);
  }
}

TEST(Gmst, ValladoExample3_5) {
  // Vallado Example 3-5: 1992-08-20 12:14 UT1 → GMST = 152.578 787 810°. We get 152.578 787 852°,
  // and so does ERFA eraGmst82; Vallado's last two digits carry his rounding of the date (his JD
  // 2 448 855.009 722 is 2.2e-7 d short, which alone would move GMST by 8e-5°). 1e-7° bounds that.
  const JulianDate ut1 = julian_date(CalendarDateTime{1992, 8, 20, 12, 14, 0.0});
  EXPECT_NEAR(gmst_iau1982_rad(ut1) * kRadToDeg, 152.578787810, 1e-7);
  // LST at 104° W (Vallado's site): 48.578 787 81°.
  EXPECT_NEAR(local_sidereal_time_rad(gmst_iau1982_rad(ut1), -104.0 * kDegToRad) * kRadToDeg, 48.578787810, 1e-7);
}

TEST(Gmst, EarthRotationAngleIsErfa) {
  const JulianDate ut1{2459663.0, 0.25};
  EXPECT_EQ(earth_rotation_angle_rad(ut1), eraEra00(ut1.jd1, ut1.jd2));
}

// ---------------------------------------------------------------- ISO-8601 and validation

TEST(Iso8601, ParsesTheSpecifiedForms) {
  const CalendarDateTime a = parse_iso8601("2022-03-24T12:02:00");
  EXPECT_EQ(a.year, 2022);
  EXPECT_EQ(a.month, 3);
  EXPECT_EQ(a.day, 24);
  EXPECT_EQ(a.hour, 12);
  EXPECT_EQ(a.minute, 2);
  EXPECT_EQ(a.second, 0.0);
  EXPECT_DOUBLE_EQ(parse_iso8601("2022-03-24T12:02:07.125Z").second, 7.125);
  EXPECT_DOUBLE_EQ(parse_iso8601("2016-12-31T23:59:60.5Z").second, 60.5);
  EXPECT_EQ(format_iso8601(a), "2022-03-24T12:02:00.000");
  // Rounded to the decimals, but never into a second 60 (or 61 in a leap second) that the minute
  // does not have: there the seconds are cut.
  EXPECT_EQ(format_iso8601(parse_iso8601("2022-03-24T12:02:07.1236")), "2022-03-24T12:02:07.124");
  EXPECT_EQ(format_iso8601(parse_iso8601("2022-03-24T12:02:58.9996")), "2022-03-24T12:02:59.000");
  EXPECT_EQ(format_iso8601(parse_iso8601("2022-03-24T23:59:59.9999999")), "2022-03-24T23:59:59.999");
  EXPECT_EQ(format_iso8601(parse_iso8601("2016-12-31T23:59:60.9996")), "2016-12-31T23:59:60.999");
  EXPECT_EQ(format_iso8601(parse_iso8601("2022-03-24T12:02:59.9996"), 0), "2022-03-24T12:02:59");
}

TEST(Iso8601, ErrorsNameWhatIsWrong) {
  const auto message = [](const char* text) {
    try {
      parse_iso8601(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message("2022-13-01T00:00:00").find("month 13 out of range [1, 12]"), std::string::npos);
  EXPECT_NE(message("2022-02-29T00:00:00").find("day 29 out of range [1, 28]"), std::string::npos);
  EXPECT_NE(message("2022-04-31T00:00:00").find("day 31"), std::string::npos);
  EXPECT_NE(message("2022-03-24T24:00:00").find("hour 24"), std::string::npos);
  EXPECT_NE(message("2022-03-24T12:60:00").find("minute 60"), std::string::npos);
  EXPECT_NE(message("2022-03-24T12:02:61").find("second"), std::string::npos);
  EXPECT_NE(message("2022-3-24T12:02:00").find("malformed"), std::string::npos);
  EXPECT_NE(message("2022-03-24").find("time of day is missing"), std::string::npos);
  EXPECT_NE(message("2022-03-24T12:02:00+01:00").find("time-zone offsets"), std::string::npos);
  EXPECT_NE(message("2022-03-24T12:02:00.Z").find("no digits after the decimal point"), std::string::npos);
  EXPECT_NE(message("yesterday").find("malformed"), std::string::npos);
  EXPECT_NE(message("2022-03-24T12:02:00Zjunk").find("trailing"), std::string::npos);
  EXPECT_NE(message("2022-03-24T12:02:00").find("no exception"), std::string::npos);
}

TEST(Time, DecimalYearAsIgrfUsesIt) {
  EXPECT_DOUBLE_EQ(decimal_year(CalendarDateTime{2020, 1, 1, 0, 0, 0.0}), 2020.0);
  EXPECT_DOUBLE_EQ(decimal_year(CalendarDateTime{2020, 7, 2, 0, 0, 0.0}), 2020.0 + 183.0 / 366.0);
  EXPECT_DOUBLE_EQ(decimal_year(CalendarDateTime{2021, 12, 31, 12, 0, 0.0}), 2021.0 + 364.5 / 365.0);
}

TEST(Time, AnglesWrap) {
  EXPECT_DOUBLE_EQ(wrap_two_pi(-0.5), kTwoPi - 0.5);
  EXPECT_EQ(wrap_two_pi(kTwoPi), 0.0);
  EXPECT_DOUBLE_EQ(wrap_pi(1.5 * kPi), -0.5 * kPi);
  EXPECT_DOUBLE_EQ(local_sidereal_time_rad(6.0, 1.0), 7.0 - kTwoPi);
}

}  // namespace
}  // namespace formsim::environment
