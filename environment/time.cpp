#include "environment/time.hpp"

#include <erfa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "environment/constants.hpp"
#include "environment/format.hpp"

namespace formsim::environment {
namespace {

std::string range_message(const char* name, long value, long lo, long hi) {
  return std::string(name) + " " + std::to_string(value) + " out of range [" + std::to_string(lo) +
         ", " + std::to_string(hi) + "]";
}

// Split a two-part date into whole days and a fraction in [0, 1), exactly where possible.
void split_days(const JulianDate& jd, double& whole, double& fraction) {
  const double w1 = std::floor(jd.jd1);
  const double w2 = std::floor(jd.jd2);
  double f = (jd.jd1 - w1) + (jd.jd2 - w2);
  double w = w1 + w2;
  const double wf = std::floor(f);
  w += wf;
  f -= wf;
  whole = w;
  fraction = f;
}

JulianDate normalised(double jd1, double jd2) {
  const double whole = std::floor(jd2);
  return JulianDate{jd1 + whole, jd2 - whole};
}

// The fraction of the UT1 day (from midnight) that eraDtdb wants.
double day_fraction_from_midnight(const JulianDate& jd) {
  double whole = 0.0;
  double fraction = 0.0;
  split_days(JulianDate{jd.jd1 + 0.5, jd.jd2}, whole, fraction);
  return fraction;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

// ---------------------------------------------------------------- calendar arithmetic

bool is_leap_year(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

int days_in_month(int year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12) {
    throw std::invalid_argument(range_message("month", month, 1, 12));
  }
  return (month == 2 && is_leap_year(year)) ? 29 : kDays[month - 1];
}

void validate_calendar(const CalendarDateTime& date) {
  if (date.year < -4799 || date.year > 999999) {
    throw std::invalid_argument(range_message("year", date.year, -4799, 999999));
  }
  const int dim = days_in_month(date.year, date.month);  // validates the month
  if (date.day < 1 || date.day > dim) {
    throw std::invalid_argument(range_message("day", date.day, 1, dim) + " for " +
                                std::to_string(date.year) + "-" + std::to_string(date.month));
  }
  if (date.hour < 0 || date.hour > 23) {
    throw std::invalid_argument(range_message("hour", date.hour, 0, 23));
  }
  if (date.minute < 0 || date.minute > 59) {
    throw std::invalid_argument(range_message("minute", date.minute, 0, 59));
  }
  if (!(date.second >= 0.0 && date.second < 61.0)) {  // also rejects NaN
    throw std::invalid_argument("second " + detail::format_number(date.second) +
                                " out of range [0, 60) (60.x only inside a leap second)");
  }
  if (date.second >= 60.0 && !(date.hour == 23 && date.minute == 59)) {
    throw std::invalid_argument("second " + detail::format_number(date.second) +
                                " is only valid at 23:59 of a day that ends with a leap second");
  }
}

double seconds_of_day(const CalendarDateTime& date) {
  return date.hour * 3600.0 + date.minute * 60.0 + date.second;
}

long julian_day_number(int year, int month, int day) {
  // Pillet, §3.3: a = (14 − month)/12, y = year + 4800 − a, m = month + 12a − 3,
  // J = day + (153m + 2)/5 + 365y + y/4 − y/100 + y/400 − 32045, divisions rounding down.
  const long a = (14 - month) / 12;
  const long y = static_cast<long>(year) + 4800 - a;
  const long m = month + 12 * a - 3;
  return day + (153 * m + 2) / 5 + 365 * y + y / 4 - y / 100 + y / 400 - 32045;
}

JulianDate julian_date(const CalendarDateTime& date) {
  validate_calendar(date);
  const double jdn = static_cast<double>(julian_day_number(date.year, date.month, date.day));
  return JulianDate{jdn - 0.5, seconds_of_day(date) / kSecondsPerDay};
}

JulianDate julian_date_1900_2100(const CalendarDateTime& date) {
  validate_calendar(date);
  const long key = date.year * 10000L + date.month * 100L + date.day;
  if (key < 19000301L || key > 21000228L) {
    throw std::out_of_range("date " + std::to_string(date.year) + "-" + std::to_string(date.month) +
                            "-" + std::to_string(date.day) +
                            " outside the validity of the 1900-03-01..2100-02-28 formula");
  }
  const double yr = date.year;
  const double mo = date.month;
  const double days = 367.0 * yr - std::floor(7.0 * (yr + std::floor((mo + 9.0) / 12.0)) / 4.0) +
                      std::floor(275.0 * mo / 9.0) + date.day + 1721013.5;
  const double time = ((date.second / 60.0 + date.minute) / 60.0 + date.hour) / 24.0;
  return JulianDate{days, time};
}

CalendarDateTime calendar_date(const JulianDate& jd, int second_decimals) {
  if (second_decimals < 0 || second_decimals > 9) {
    throw std::invalid_argument(range_message("second_decimals", second_decimals, 0, 9));
  }
  double whole = 0.0;
  double fraction = 0.0;
  split_days(JulianDate{jd.jd1 + 0.5, jd.jd2}, whole, fraction);  // whole = JDN, from midnight
  if (!std::isfinite(whole) || whole < 0.0 || whole > 4.0e8) {
    throw std::out_of_range("jd " + detail::format_number(jd.value()) + " outside [0, 4e8] days");
  }
  const double scale = std::pow(10.0, second_decimals);
  double sod = std::round(fraction * kSecondsPerDay * scale) / scale;
  long jdn = static_cast<long>(whole);
  if (sod >= kSecondsPerDay) {
    sod -= kSecondsPerDay;
    ++jdn;
  }
  // Fliegel & Van Flandern inverse.
  long l = jdn + 68569;
  const long n = 4 * l / 146097;
  l = l - (146097 * n + 3) / 4;
  const long i = 4000 * (l + 1) / 1461001;
  l = l - 1461 * i / 4 + 31;
  const long j = 80 * l / 2447;
  CalendarDateTime out;
  out.day = static_cast<int>(l - 2447 * j / 80);
  l = j / 11;
  out.month = static_cast<int>(j + 2 - 12 * l);
  out.year = static_cast<int>(100 * (n - 49) + i + l);
  out.hour = static_cast<int>(sod / 3600.0);
  double rest = sod - out.hour * 3600.0;
  out.minute = static_cast<int>(rest / 60.0);
  rest -= out.minute * 60.0;
  out.second = std::round(rest * scale) / scale;
  if (out.second < 0.0) {
    out.second = 0.0;
  }
  return out;
}

double modified_julian_date(const JulianDate& jd) { return (jd.jd1 - kMjdZeroJd) + jd.jd2; }

double julian_centuries_since_j2000(const JulianDate& jd) {
  return ((jd.jd1 - kJ2000Jd) + jd.jd2) / kDaysPerJulianCentury;
}

JulianDate add_seconds(const JulianDate& jd, double seconds) {
  return normalised(jd.jd1, jd.jd2 + seconds / kSecondsPerDay);
}

double seconds_between(const JulianDate& later, const JulianDate& earlier) {
  return ((later.jd1 - earlier.jd1) + (later.jd2 - earlier.jd2)) * kSecondsPerDay;
}

double decimal_year(const CalendarDateTime& date) {
  validate_calendar(date);
  const long doy = julian_day_number(date.year, date.month, date.day) -
                   julian_day_number(date.year, 1, 1);  // 0-based day of year
  const double days_in_year = is_leap_year(date.year) ? 366.0 : 365.0;
  const double sod = std::min(seconds_of_day(date), kSecondsPerDay);
  return date.year + (static_cast<double>(doy) + sod / kSecondsPerDay) / days_in_year;
}

// ---------------------------------------------------------------- ISO-8601

CalendarDateTime parse_iso8601(std::string_view text) {
  const std::string quoted = "'" + std::string(text) + "'";
  const auto malformed = [&](const std::string& why) {
    return std::invalid_argument("malformed ISO-8601 time " + quoted + ": " + why +
                                 " (expected YYYY-MM-DDThh:mm:ss[.fff][Z], e.g. "
                                 "2022-03-24T12:02:00Z)");
  };
  // Fixed-width fields: YYYY-MM-DDThh:mm:ss = 19 characters.
  static constexpr const char* kPattern = "dddd-dd-ddTdd:dd:dd";
  if (text.size() < 10) {
    throw malformed("too short");
  }
  if (text.size() < 19) {
    throw malformed(text.size() == 10 ? "the time of day is missing" : "too short");
  }
  for (std::size_t k = 0; k < 19; ++k) {
    const char want = kPattern[k];
    const char got = text[k];
    const bool ok = (want == 'd') ? is_digit(got) : (got == want);
    if (!ok) {
      throw malformed("unexpected '" + std::string(1, got) + "' at position " +
                      std::to_string(k + 1));
    }
  }
  const auto number = [&](std::size_t pos, std::size_t len) {
    int v = 0;
    for (std::size_t k = pos; k < pos + len; ++k) {
      v = v * 10 + (text[k] - '0');
    }
    return v;
  };
  CalendarDateTime out;
  out.year = number(0, 4);
  out.month = number(5, 2);
  out.day = number(8, 2);
  out.hour = number(11, 2);
  out.minute = number(14, 2);
  double second = number(17, 2);
  std::size_t pos = 19;
  if (pos < text.size() && text[pos] == '.') {
    ++pos;
    double scale = 0.1;
    const std::size_t first = pos;
    while (pos < text.size() && is_digit(text[pos])) {
      second += (text[pos] - '0') * scale;
      scale *= 0.1;
      ++pos;
    }
    if (pos == first) {
      throw malformed("no digits after the decimal point");
    }
  }
  if (pos < text.size() && text[pos] == 'Z') {
    ++pos;
  }
  if (pos != text.size()) {
    const char c = text[pos];
    if (c == '+' || c == '-') {
      throw malformed("time-zone offsets are not supported; give UTC with an optional Z");
    }
    throw malformed("unexpected trailing text '" + std::string(text.substr(pos)) + "'");
  }
  out.second = second;
  try {
    validate_calendar(out);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " in " + quoted);
  }
  return out;
}

std::string format_iso8601(const CalendarDateTime& date, int second_decimals) {
  if (second_decimals < 0 || second_decimals > 9) {
    throw std::invalid_argument(range_message("second_decimals", second_decimals, 0, 9));
  }
  char buffer[64];
  const int width = second_decimals > 0 ? 3 + second_decimals : 2;
  // Rounded to the decimals, except where that would carry into the next minute (59.9996 s would
  // print as a second 60 that does not exist; 60.9996 s of a leap second as 61): there the seconds
  // are cut, one unit of the last digit early at most.
  const double scale = std::pow(10.0, second_decimals);
  double second = date.second;
  if (std::round(second * scale) / scale >= std::floor(second) + 1.0 && std::floor(second) + 1.0 >= 60.0) {
    second = (std::floor(second) + 1.0 - 1.0 / scale);
  }
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%0*.*f", date.year, date.month,
                date.day, date.hour, date.minute, width, second_decimals, second);
  return buffer;
}

// ---------------------------------------------------------------- time scales

double tai_minus_utc_s(const CalendarDateTime& utc) {
  validate_calendar(utc);
  if (utc.year < 1960) {
    throw std::out_of_range("utc year " + std::to_string(utc.year) +
                            ": UTC is defined from 1960 on (no TAI−UTC before)");
  }
  const double fd = std::min(seconds_of_day(utc), kSecondsPerDay) / kSecondsPerDay;
  double dat = 0.0;
  const int status = eraDat(utc.year, utc.month, utc.day, fd, &dat);
  if (status < 0) {
    throw std::invalid_argument("utc: eraDat rejected the date (status " + std::to_string(status) +
                                ")");
  }
  return dat;
}

double tdb_minus_tt_seed_s(const JulianDate& jd_tt) {
  // Nguyen, §3.7.2 (printed "35999.0.5034"): M⊕ ≈ 357.5277233° + 35 999.050 34° T_TT.
  const double t = julian_centuries_since_j2000(jd_tt);
  const double m = (357.5277233 + 35999.05034 * t) * kDegToRad;
  return 0.001658 * std::sin(m) + 0.00001385 * std::sin(2.0 * m);
}

double tdb_minus_tt_s(const JulianDate& jd_tt, const JulianDate& jd_ut1, TdbModel model) {
  if (model == TdbModel::kSeedTwoTerm) {
    return tdb_minus_tt_seed_s(jd_tt);
  }
  // Geocentric observer (u = v = 0): the topocentric terms vanish.
  return eraDtdb(jd_tt.jd1, jd_tt.jd2, day_fraction_from_midnight(jd_ut1), 0.0, 0.0, 0.0);
}

TimeScales time_scales_from_utc(const CalendarDateTime& utc, double dut1_s, TdbModel tdb_model) {
  validate_calendar(utc);
  if (!(std::fabs(dut1_s) < 1.0)) {
    throw std::invalid_argument("dut1_s " + detail::format_number(dut1_s) +
                                " out of range (−1, 1) s: |UT1 − UTC| is kept below 0.9 s");
  }
  const double dat = tai_minus_utc_s(utc);  // throws before 1960
  const double sod = seconds_of_day(utc);
  if (utc.second >= 60.0) {
    // TAI−UTC jump at the end of this day (ERFA eraUtctai's DLEAP) decides whether 23:59:60 exists.
    double dat0 = 0.0;
    double dat12 = 0.0;
    double dat24 = 0.0;
    const CalendarDateTime next =
        calendar_date(JulianDate{static_cast<double>(julian_day_number(utc.year, utc.month, utc.day)) + 0.5, 0.0});
    eraDat(utc.year, utc.month, utc.day, 0.0, &dat0);
    eraDat(utc.year, utc.month, utc.day, 0.5, &dat12);
    eraDat(next.year, next.month, next.day, 0.0, &dat24);
    const double dleap = dat24 - (dat0 + 2.0 * (dat12 - dat0));
    if (!(utc.second < 60.0 + dleap)) {
      throw std::invalid_argument("second " + detail::format_number(utc.second) + ": " +
                                  format_iso8601(utc, 0).substr(0, 10) +
                                  " does not end with a leap second");
    }
  }
  double check = 0.0;
  const int status = eraDat(utc.year, utc.month, utc.day,
                            std::min(sod, kSecondsPerDay) / kSecondsPerDay, &check);

  TimeScales out;
  out.utc_calendar = utc;
  out.dut1_s = dut1_s;
  out.tai_minus_utc_s = dat;
  out.leap_table_extrapolated = status == 1;
  const double midnight =
      static_cast<double>(julian_day_number(utc.year, utc.month, utc.day)) - 0.5;
  out.jd_utc = JulianDate{midnight, sod / kSecondsPerDay};
  out.jd_tai = normalised(midnight, (sod + dat) / kSecondsPerDay);
  out.jd_tt = normalised(midnight, (sod + dat + kTtMinusTaiS) / kSecondsPerDay);
  out.jd_ut1 = normalised(midnight, (sod + dut1_s) / kSecondsPerDay);
  out.jd_tdb = add_seconds(out.jd_tt, tdb_minus_tt_s(out.jd_tt, out.jd_ut1, tdb_model));
  return out;
}

TimeScales advance(const TimeScales& scales, double seconds, TdbModel tdb_model) {
  TimeScales out = scales;
  out.jd_utc = add_seconds(scales.jd_utc, seconds);
  out.jd_tai = add_seconds(scales.jd_tai, seconds);
  out.jd_tt = add_seconds(scales.jd_tt, seconds);
  out.jd_ut1 = add_seconds(scales.jd_ut1, seconds);
  out.jd_tdb = add_seconds(out.jd_tt, tdb_minus_tt_s(out.jd_tt, out.jd_ut1, tdb_model));
  out.utc_calendar = calendar_date(out.jd_utc);
  return out;
}

// ---------------------------------------------------------------- Earth rotation

double gmst_iau2006_rad(const JulianDate& jd_ut1, const JulianDate& jd_tt) {
  return eraGmst06(jd_ut1.jd1, jd_ut1.jd2, jd_tt.jd1, jd_tt.jd2);
}

double gmst_iau1982_rad(const JulianDate& jd_ut1) {
  // The (876 600 h)·T term is exactly 86 400 s per day since J2000, so only the fraction of the
  // day enters; keeping it separate preserves the precision of the two-part date.
  const double d1 = jd_ut1.jd1 - kJ2000Jd;
  const double d2 = jd_ut1.jd2;
  const double t = (d1 + d2) / kDaysPerJulianCentury;
  const double day_fraction = (d1 - std::floor(d1)) + (d2 - std::floor(d2));
  const double seconds = 67310.54841 + kSecondsPerDay * day_fraction +
                         t * (8640184.812866 + t * (0.093104 - 6.2e-6 * t));
  return wrap_two_pi(seconds * (kTwoPi / kSecondsPerDay));
}

double earth_rotation_angle_rad(const JulianDate& jd_ut1) { return eraEra00(jd_ut1.jd1, jd_ut1.jd2); }

double local_sidereal_time_rad(double gmst_rad, double east_longitude_rad) {
  return wrap_two_pi(gmst_rad + east_longitude_rad);
}

double wrap_two_pi(double angle_rad) {
  double a = std::fmod(angle_rad, kTwoPi);
  if (a < 0.0) {
    a += kTwoPi;
  }
  return a >= kTwoPi ? 0.0 : a;
}

double wrap_pi(double angle_rad) {
  double a = wrap_two_pi(angle_rad);
  if (a > kPi) {
    a -= kTwoPi;
  }
  return a;
}

}  // namespace formsim::environment
