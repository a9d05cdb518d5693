#pragma once
// Time: calendar ↔ Julian date, time scales (UTC, TAI, TT, TDB, UT1), sidereal time, equation of
// time, ISO-8601. Nguyen, §3 and Pillet, §3.3. ERFA supplies what it does rigorously (the
// leap-second table eraDat, TDB−TT eraDtdb, IAU 2006 GMST eraGmst06, Earth rotation angle
// eraEra00); the calendar arithmetic and the seeds' approximations are implemented here.
//
// A Julian date is kept in two parts (ERFA's convention, jd = jd1 + jd2) so that sub-microsecond
// resolution survives: jd1 carries the day (a midnight, …5), jd2 the fraction.
//
// Every function is pure: no clock, no global, thread-safe. Invalid input throws
// std::invalid_argument (malformed) or std::out_of_range (outside a model's validity), with a
// message naming the parameter.

#include <string>
#include <string_view>

namespace formsim::environment {

// Two-part Julian date in some time scale; the variable name says which (jd_utc, jd_tt, …).
struct JulianDate {
  double jd1 = 0.0;  // days, normally a midnight (integer + 0.5)
  double jd2 = 0.0;  // days, normally the fraction of the day
  double value() const { return jd1 + jd2; }
};

// Calendar date and time of day (proleptic Gregorian). second is in [0, 61): 60.x only inside a
// leap second, which time_scales_from_utc() checks against the leap-second table.
struct CalendarDateTime {
  int year = 2000;
  int month = 1;
  int day = 1;
  int hour = 0;
  int minute = 0;
  double second = 0.0;
};

// ---- calendar arithmetic ----
bool is_leap_year(int year);
int days_in_month(int year, int month);                 // throws on a bad month
void validate_calendar(const CalendarDateTime& date);   // throws invalid_argument naming the field
double seconds_of_day(const CalendarDateTime& date);    // hour·3600 + minute·60 + second

// Julian day number of the noon that starts the civil date (Pillet, §3.3 integer formula,
// Fliegel & Van Flandern; valid for every proleptic Gregorian date from −4800-03-01 on).
long julian_day_number(int year, int month, int day);

// General Gregorian → two-part JD: jd1 = JDN − 0.5 (midnight), jd2 = seconds_of_day / 86400.
JulianDate julian_date(const CalendarDateTime& date);

// Nguyen, §3.5 (Vallado Alg. 14), valid 1900-03-01 … 2100-02-28 only (throws outside):
//   JD = 367·yr − INT(7(yr + INT((mo+9)/12))/4) + INT(275·mo/9) + d + 1 721 013.5
//        + ((s/60 + min)/60 + h)/24
// (the seed prints 172 013.5 and omits the /24 — see environment/test/time_test.cpp).
JulianDate julian_date_1900_2100(const CalendarDateTime& date);

// Inverse of julian_date(); the seconds are rounded to `second_decimals` decimals first.
CalendarDateTime calendar_date(const JulianDate& jd, int second_decimals = 9);

double modified_julian_date(const JulianDate& jd);          // MJD = JD − 2 400 000.5
double julian_centuries_since_j2000(const JulianDate& jd);  // T = (JD − 2 451 545.0)/36 525
JulianDate add_seconds(const JulianDate& jd, double seconds);
double seconds_between(const JulianDate& later, const JulianDate& earlier);  // later − earlier

// Decimal year as the IGRF uses it: year + (day_of_year − 1 + fraction_of_day)/days_in_year.
double decimal_year(const CalendarDateTime& date);

// ---- ISO-8601 ----
// Accepts YYYY-MM-DDThh:mm:ss, optional fraction (.s…), optional trailing Z (UTC). Throws
// invalid_argument with a message that quotes the text and says what was expected.
CalendarDateTime parse_iso8601(std::string_view text);
std::string format_iso8601(const CalendarDateTime& date, int second_decimals = 3);

// ---- time scales ----
enum class TdbModel {
  kErfa,        // eraDtdb: Fairhead & Bretagnon series, geocentric, ≈ ns accuracy
  kSeedTwoTerm  // Nguyen, §3.7.2: TDB ≈ TT + 0.001658 sin M + 0.000 013 85 sin 2M (≈ 30 µs)
};

// One instant expressed in every scale the simulator needs.
struct TimeScales {
  CalendarDateTime utc_calendar;
  JulianDate jd_utc;   // JD of the UTC label (midnight + seconds_of_day/86400)
  JulianDate jd_tai;
  JulianDate jd_tt;
  JulianDate jd_tdb;
  JulianDate jd_ut1;
  double tai_minus_utc_s = 0.0;
  double dut1_s = 0.0;              // UT1 − UTC, an input (IERS Bulletin A), |ΔUT1| < 0.9 s
  bool leap_table_extrapolated = false;  // eraDat "dubious year": later than its table's horizon
};

// UTC → TAI → TT → TDB and UT1 = UTC + ΔUT1. UTC is defined from 1960 on (throws out_of_range
// before). A second ≥ 60 is accepted only at 23:59 of a day that ends with a leap second.
TimeScales time_scales_from_utc(const CalendarDateTime& utc, double dut1_s = 0.0,
                                TdbModel tdb_model = TdbModel::kErfa);

// The same instant `seconds` (SI) later: TAI, TT, UT1 and the UTC JD advance uniformly (a leap
// second inside the interval is not inserted), TDB is recomputed.
TimeScales advance(const TimeScales& scales, double seconds, TdbModel tdb_model = TdbModel::kErfa);

double tai_minus_utc_s(const CalendarDateTime& utc);  // eraDat; throws before 1960
double tdb_minus_tt_s(const JulianDate& jd_tt, const JulianDate& jd_ut1, TdbModel model);
double tdb_minus_tt_seed_s(const JulianDate& jd_tt);  // Nguyen, §3.7.2 two-term form

// ---- Earth rotation ----
// GMST, IAU 2006 (eraGmst06): needs UT1 and TT.
double gmst_iau2006_rad(const JulianDate& jd_ut1, const JulianDate& jd_tt);
// GMST, IAU 1982 polynomial (Vallado eq. 3-47), the one the seeds' sources use:
//   θ = 67 310.548 41 s + (876 600 h + 8 640 184.812 866 s) T + 0.093 104 T² − 6.2e−6 T³, T in UT1.
double gmst_iau1982_rad(const JulianDate& jd_ut1);
double earth_rotation_angle_rad(const JulianDate& jd_ut1);  // eraEra00
// LST = GMST + λ (east longitude), Nguyen, §3.2; result in [0, 2π).
double local_sidereal_time_rad(double gmst_rad, double east_longitude_rad);

// The equation of time lives in environment/sun.hpp (it is built on the Almanac Sun).

// Normalise an angle to [0, 2π).
double wrap_two_pi(double angle_rad);
// Normalise an angle to (−π, π].
double wrap_pi(double angle_rad);

}  // namespace formsim::environment
