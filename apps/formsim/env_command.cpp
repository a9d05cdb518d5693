// `formsim env …` — see env_command.hpp. Thin adapter: parse options, call formsim::environment,
// print JSON. Conventions: latitude north and longitude east positive, degrees; azimuth from north,
// east positive; km and km/s on the command line, SI inside.
#include "apps/formsim/env_command.hpp"

#include <CLI/CLI.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "environment/constants.hpp"
#include "environment/earth.hpp"
#include "environment/eclipse.hpp"
#include "environment/igrf.hpp"
#include "environment/moon.hpp"
#include "environment/orbit.hpp"
#include "environment/sun.hpp"
#include "environment/time.hpp"

namespace formsim::app {
namespace {

namespace env = formsim::environment;
using json = nlohmann::ordered_json;
using env::kDegToRad;
using env::kRadToDeg;

// ---------------------------------------------------------------- helpers

// Re-throw a model's error with the command-line option that caused it in front.
template <class F>
auto for_option(const std::string& option, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::out_of_range& e) {
    throw std::out_of_range(option + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": " + e.what());
  }
}

[[noreturn]] void bad(const std::string& option, const std::string& why) {
  throw std::invalid_argument(option + ": " + why);
}

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// A validator with a readable message: "--lat: latitude 95 outside [-90, 90] degrees".
CLI::Validator in_range(double lo, double hi, const std::string& what, const std::string& unit) {
  return CLI::Validator(
      [=](std::string& input) -> std::string {
        std::size_t used = 0;
        double v = 0.0;
        try {
          v = std::stod(input, &used);
        } catch (const std::exception&) {
          return "'" + input + "' is not a number";
        }
        if (used != input.size() || !std::isfinite(v)) {
          return "'" + input + "' is not a number";
        }
        if (!(v >= lo && v <= hi)) {
          return what + " " + input + " outside [" + number_text(lo) + ", " + number_text(hi) + "] " + unit;
        }
        return std::string();
      },
      "[" + number_text(lo) + ", " + number_text(hi) + "]", "RANGE");
}

Eigen::Vector3d parse_vector3(const std::string& option, const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    try {
      values.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      bad(option, "'" + item + "' is not a number (expected X,Y,Z)");
    }
    if (used != item.size() || !std::isfinite(values.back())) {
      bad(option, "'" + item + "' is not a number (expected X,Y,Z)");
    }
  }
  if (values.size() != 3 || (!text.empty() && text.back() == ',')) {
    bad(option, "expected three comma-separated numbers X,Y,Z, got '" + text.substr(0, 80) + "'");
  }
  // Components beyond 1e9 (km: 7 au; km/s: 3000 c) are no position or velocity these models take.
  for (double v : values)
    if (std::fabs(v) > 1e9) bad(option, "component " + number_text(v) + " outside [-1e9, 1e9]");
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

json vec(const Eigen::Vector3d& v, double scale = 1.0) { return json::array({v.x() * scale, v.y() * scale, v.z() * scale}); }
json parts(const env::JulianDate& jd) { return json::array({jd.jd1, jd.jd2}); }

void print_text(const json& j, int indent, std::ostream& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    out << std::string(indent, ' ') << it.key() << ":";
    const json& v = it.value();
    if (v.is_object()) {
      out << "\n";
      print_text(v, indent + 2, out);
      continue;
    }
    if (v.is_array()) {
      out << " [";
      for (std::size_t k = 0; k < v.size(); ++k) {
        char buffer[40];
        if (v[k].is_number()) {
          std::snprintf(buffer, sizeof buffer, "%.12g", v[k].get<double>());
          out << (k ? ", " : "") << buffer;
        } else {
          out << (k ? ", " : "") << v[k].dump();
        }
      }
      out << "]\n";
    } else if (v.is_number_float()) {
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.15g", v.get<double>());
      out << " " << buffer << "\n";
    } else if (v.is_string()) {
      out << " " << v.get<std::string>() << "\n";
    } else {
      out << " " << v.dump() << "\n";
    }
  }
}

// JSON with every double at 17 significant digits (%.17g: always round-trips).
void write_json(const json& j, std::ostream& out) {
  if (j.is_object()) {
    out << '{';
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out << (first ? "" : ",") << json(it.key()).dump() << ':';
      write_json(it.value(), out);
      first = false;
    }
    out << '}';
  } else if (j.is_array()) {
    out << '[';
    for (std::size_t k = 0; k < j.size(); ++k) {
      out << (k ? "," : "");
      write_json(j[k], out);
    }
    out << ']';
  } else if (j.is_number_float()) {
    const double v = j.get<double>();
    if (!std::isfinite(v)) {
      out << "null";
    } else {
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.17g", v);
      out << buffer;
    }
  } else {
    out << j.dump();
  }
}

// One JSON object on stdout, or the readable form.
// Where the commands print: stdout, or run_env_command's buffer while it runs.
std::ostream* g_out = &std::cout;

void emit(const json& j, bool text) {
  if (text) {
    print_text(j, 0, *g_out);
  } else {
    write_json(j, *g_out);
    *g_out << "\n";
  }
}

env::CalendarDateTime parse_utc(const std::string& text) {
  return for_option("--utc", [&] { return env::parse_iso8601(text); });
}

env::TimeScales scales_from_utc(const std::string& text, double dut1_s) {
  const env::CalendarDateTime utc = parse_utc(text);
  return for_option("--utc", [&] { return env::time_scales_from_utc(utc, dut1_s); });
}

// Options every leaf command shares.
struct Common {
  bool text = false;
};
void add_common(CLI::App* cmd, Common& c) {
  cmd->add_flag("--text", c.text, "Human-readable output instead of one JSON object");
}

CLI::Option* add_utc(CLI::App* cmd, std::string& utc) {
  return cmd->add_option("--utc", utc, "UTC instant, ISO-8601: 2022-03-24T12:02:00[.fff][Z]");
}
CLI::Option* add_dut1(CLI::App* cmd, double& dut1) {
  return cmd->add_option("--dut1", dut1, "UT1 - UTC in seconds (IERS Bulletin A); default 0")
      ->check(in_range(-0.999999, 0.999999, "UT1-UTC", "s"));
}
CLI::Option* add_lat(CLI::App* cmd, double& lat, const char* help) {
  return cmd->add_option("--lat", lat, help)->check(in_range(-90.0, 90.0, "latitude", "degrees"));
}
CLI::Option* add_lon(CLI::App* cmd, double& lon) {
  return cmd->add_option("--lon", lon, "Longitude, degrees, east positive")
      ->check(in_range(-180.0, 360.0, "longitude", "degrees"));
}

std::string format_utc(double jd_utc) {
  return env::format_iso8601(env::calendar_date(env::JulianDate{jd_utc, 0.0}, 3), 3) + "Z";
}

// ---------------------------------------------------------------- time

struct TimeOptions : Common {
  std::string utc;
  double dut1 = 0.0;
  std::string tdb = "erfa";
};

void run_time(const TimeOptions& o) {
  const env::CalendarDateTime utc = parse_utc(o.utc);
  const env::TdbModel tdb_model = o.tdb == "seed" ? env::TdbModel::kSeedTwoTerm : env::TdbModel::kErfa;
  const env::TimeScales t = for_option("--utc", [&] { return env::time_scales_from_utc(utc, o.dut1, tdb_model); });
  json j;
  j["utc"] = env::format_iso8601(utc, 3) + "Z";
  j["jd_utc"] = t.jd_utc.value();
  j["mjd_utc"] = env::modified_julian_date(t.jd_utc);
  j["jd_tai"] = t.jd_tai.value();
  j["jd_tt"] = t.jd_tt.value();
  j["jd_tdb"] = t.jd_tdb.value();
  j["jd_ut1"] = t.jd_ut1.value();
  j["tai_minus_utc_s"] = t.tai_minus_utc_s;
  j["tt_minus_tai_s"] = env::kTtMinusTaiS;
  j["tdb_minus_tt_s"] = env::seconds_between(t.jd_tdb, t.jd_tt);
  j["tdb_model"] = o.tdb == "seed" ? "Nguyen two-term" : "ERFA eraDtdb";
  j["dut1_s"] = t.dut1_s;
  j["gmst_rad"] = env::gmst_iau2006_rad(t.jd_ut1, t.jd_tt);
  j["gmst_deg"] = env::gmst_iau2006_rad(t.jd_ut1, t.jd_tt) * kRadToDeg;
  j["gmst_iau1982_rad"] = env::gmst_iau1982_rad(t.jd_ut1);
  j["earth_rotation_angle_rad"] = env::earth_rotation_angle_rad(t.jd_ut1);
  j["t_tt_centuries"] = env::julian_centuries_since_j2000(t.jd_tt);
  j["equation_of_time_s"] = env::equation_of_time_s(t.jd_ut1);
  j["leap_second_table_extrapolated"] = t.leap_table_extrapolated;
  j["two_part"] = {{"jd_utc", parts(t.jd_utc)}, {"jd_tai", parts(t.jd_tai)}, {"jd_tt", parts(t.jd_tt)},
                   {"jd_tdb", parts(t.jd_tdb)}, {"jd_ut1", parts(t.jd_ut1)}};
  emit(j, o.text);
}

void add_time(CLI::App* env_cmd) {
  auto o = std::make_shared<TimeOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("time", "Julian dates and time scales of a UTC instant, GMST");
  add_utc(cmd, o->utc)->required();
  add_dut1(cmd, o->dut1);
  cmd->add_option("--tdb", o->tdb, "TDB model: erfa (default) or seed (two-term, ~30 us)")
      ->check(CLI::IsMember({"erfa", "seed"}));
  add_common(cmd, *o);
  cmd->footer("Example: formsim env time --utc 2022-03-24T12:02:00  (TAI JD 2459663.0018171296)");
  cmd->callback([o] { run_time(*o); });
}

// ---------------------------------------------------------------- site

struct SiteOptions : Common {
  double lat = 0.0;
  double lon = 0.0;
  double height_km = 0.0;
  std::string ellipsoid = "wgs84";
};

void run_site(const SiteOptions& o) {
  const env::Ellipsoid e = o.ellipsoid == "seed" ? env::kSeedEllipsoid : env::kWgs84;
  const env::Geodetic site{o.lat * kDegToRad, o.lon * kDegToRad, o.height_km * 1e3};
  const Eigen::Vector3d r = for_option("--lat", [&] { return env::site_position_ecef_m(site, e); });
  json j;
  j["r_ecef_km"] = vec(r, 1e-3);
  j["geocentric_lat_deg"] = std::atan2(r.z(), std::hypot(r.x(), r.y())) * kRadToDeg;
  j["radius_km"] = r.norm() * 1e-3;
  j["ellipsoid"] = o.ellipsoid == "seed" ? "Nguyen (a = 6378.1363 km, e = 0.081819221456)" : "WGS-84";
  emit(j, o.text);
}

void add_site(CLI::App* env_cmd) {
  auto o = std::make_shared<SiteOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("site", "ECEF site vector of a geodetic position (Nguyen, §2.4)");
  add_lat(cmd, o->lat, "Geodetic latitude, degrees, north positive")->required();
  add_lon(cmd, o->lon)->required();
  cmd->add_option("--height-km", o->height_km, "Height above the ellipsoid, km (default 0)")
      ->check(in_range(-6000.0, 1e6, "height", "km"));
  cmd->add_option("--ellipsoid", o->ellipsoid, "wgs84 (default) or seed (R = 6378.1363 km, Nguyen)")
      ->check(CLI::IsMember({"wgs84", "seed"}));
  add_common(cmd, *o);
  cmd->footer("Example (Nguyen, §2.4, Toronto): formsim env site --lat 43.6532 --lon -79.2832 --height-km 0.076 --ellipsoid seed");
  cmd->callback([o] { run_site(*o); });
}

// ---------------------------------------------------------------- sun

struct SunOptions : Common {
  std::string utc;
  double dut1 = 0.0;
  std::string model = "precise";
  std::string frame = "gcrs";
};

void run_sun(const SunOptions& o) {
  const env::TimeScales t = scales_from_utc(o.utc, o.dut1);
  Eigen::Vector3d unit;
  double distance_au = 0.0;
  if (o.model == "almanac") {
    const env::SunAlmanac s = env::sun_almanac(t.jd_ut1);  // Nguyen, §4.2: T in UT1
    unit = o.frame == "mod" ? s.unit_mod : Eigen::Vector3d(env::mod_from_gcrs(t.jd_tt).transpose() * s.unit_mod);
    distance_au = s.distance_au;
  } else {
    const env::SunPrecise s = env::sun_precise_gcrs(t.jd_tdb, env::SunCorrection::kApparent);
    unit = o.frame == "mod" ? Eigen::Vector3d(env::mod_from_gcrs(t.jd_tt) * s.unit_gcrs) : s.unit_gcrs;
    distance_au = s.distance_au;
  }
  json j;
  j["unit"] = vec(unit);
  j["distance_au"] = distance_au;
  j["position_km"] = vec(unit, distance_au * env::kAstronomicalUnitM * 1e-3);
  j["ra_deg"] = env::wrap_two_pi(std::atan2(unit.y(), unit.x())) * kRadToDeg;
  j["dec_deg"] = std::asin(unit.z()) * kRadToDeg;
  j["model"] = o.model == "almanac" ? "almanac (Nguyen, §4.2)" : "precise (ERFA eraEpv00, apparent)";
  j["frame"] = o.frame == "mod" ? "MOD (mean equator and equinox of date)" : "GCRS";
  emit(j, o.text);
}

void add_sun(CLI::App* env_cmd) {
  auto o = std::make_shared<SunOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("sun", "Earth-to-Sun direction and distance");
  add_utc(cmd, o->utc)->required();
  add_dut1(cmd, o->dut1);
  cmd->add_option("--model", o->model, "precise (ERFA, default) or almanac (Nguyen, 0.01 deg)")
      ->check(CLI::IsMember({"precise", "almanac"}));
  cmd->add_option("--frame", o->frame, "gcrs (default) or mod (mean of date, the Almanac's own)")
      ->check(CLI::IsMember({"gcrs", "mod"}));
  add_common(cmd, *o);
  cmd->footer("Example (Nguyen, §4.3): formsim env sun --utc 2006-04-02T00:00:00 --model almanac --frame mod");
  cmd->callback([o] { run_sun(*o); });
}

// ---------------------------------------------------------------- sun-altaz

struct AltAzOptions : Common {
  std::string utc;
  double dut1 = 0.0;
  double lat = 0.0;
  double lon = 0.0;
  double height_km = 0.0;
  std::string model = "precise";
};

void run_altaz(const AltAzOptions& o) {
  const env::TimeScales t = scales_from_utc(o.utc, o.dut1);
  const env::SunModel model = o.model == "almanac"  ? env::SunModel::kAlmanac
                              : o.model == "answers" ? env::SunModel::kAstronomyAnswers
                                                     : env::SunModel::kPrecise;
  const env::Geodetic site{o.lat * kDegToRad, o.lon * kDegToRad, o.height_km * 1e3};
  const env::SkyPosition p = env::sun_sky_position(t, site, model);
  json j;
  j["alt_deg"] = p.altitude_rad * kRadToDeg;
  j["az_deg"] = p.azimuth_rad * kRadToDeg;
  j["ra_deg"] = p.right_ascension_rad * kRadToDeg;
  j["dec_deg"] = p.declination_rad * kRadToDeg;
  j["hour_angle_deg"] = p.hour_angle_rad * kRadToDeg;
  j["azimuth_convention"] = "from north, east positive";
  j["altitude_convention"] = model == env::SunModel::kPrecise ? "topocentric, geometric (no refraction)"
                                                              : "geocentric, geometric (no refraction)";
  j["ra_dec_equinox"] = p.equinox;
  j["model"] = o.model;
  emit(j, o.text);
}

void add_altaz(CLI::App* env_cmd) {
  auto o = std::make_shared<AltAzOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("sun-altaz", "The Sun's altitude, azimuth, RA and Dec at a site");
  add_utc(cmd, o->utc)->required();
  add_dut1(cmd, o->dut1);
  add_lat(cmd, o->lat, "Geodetic latitude, degrees, north positive")->required();
  add_lon(cmd, o->lon)->required();
  cmd->add_option("--height-km", o->height_km, "Height above the WGS-84 ellipsoid, km (default 0)")
      ->check(in_range(-1.0, 1e5, "height", "km"));
  cmd->add_option("--model", o->model,
                  "precise (ERFA, default), almanac (Nguyen + IAU-82 GMST) or answers (Pillet, §3.3)")
      ->check(CLI::IsMember({"precise", "almanac", "answers"}));
  add_common(cmd, *o);
  cmd->footer("Example (Pillet, Tallinn): formsim env sun-altaz --utc 2017-05-11T18:00:00 --lat 59.395884 --lon 24.671431");
  cmd->callback([o] { run_altaz(*o); });
}

// ---------------------------------------------------------------- sunrise

struct SunriseOptions : Common {
  std::string date;
  double lat = 0.0;
  double lon = 0.0;
  double height_km = 0.0;
};

void run_sunrise(const SunriseOptions& o) {
  if (o.date.size() != 10 || o.date[4] != '-' || o.date[7] != '-')
    bad("--date", "'" + o.date.substr(0, 40) + "' is not a date YYYY-MM-DD");
  const env::CalendarDateTime day = for_option("--date", [&] { return env::parse_iso8601(o.date + "T00:00:00"); });
  const env::Geodetic site{o.lat * kDegToRad, o.lon * kDegToRad, o.height_km * 1e3};
  const env::SunriseSunset s = for_option("--date", [&] { return env::sunrise_sunset(day, site); });
  json j;
  j["sunrise_utc"] = s.sunrise_jd_utc ? json(format_utc(*s.sunrise_jd_utc)) : json(nullptr);
  j["sunset_utc"] = s.sunset_jd_utc ? json(format_utc(*s.sunset_jd_utc)) : json(nullptr);
  j["transit_utc"] = format_utc(s.transit_jd_utc);
  j["transit_alt_deg"] = s.transit_altitude_rad * kRadToDeg;
  if (s.sunrise_jd_utc && s.sunset_jd_utc && *s.sunset_jd_utc > *s.sunrise_jd_utc) {
    j["day_length_h"] = (*s.sunset_jd_utc - *s.sunrise_jd_utc) * 24.0;
  }
  j["convention"] =
      "centre of the Sun at -0.833 deg (refraction + semidiameter), precise model, the site's local mean solar day "
      "(from UTC midnight - lon/15 h, 24 h)";
  emit(j, o.text);
}

void add_sunrise(CLI::App* env_cmd) {
  auto o = std::make_shared<SunriseOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("sunrise", "Sunrise, transit and sunset on a UTC day at a site");
  cmd->add_option("--date", o->date, "Local date at the site, YYYY-MM-DD (its mean solar day: from UTC midnight - lon/15 h)")->required();
  add_lat(cmd, o->lat, "Geodetic latitude, degrees, north positive")->required();
  add_lon(cmd, o->lon)->required();
  cmd->add_option("--height-km", o->height_km, "Height above the WGS-84 ellipsoid, km (default 0)")
      ->check(in_range(-1.0, 100.0, "height", "km"));
  add_common(cmd, *o);
  cmd->callback([o] { run_sunrise(*o); });
}

// ---------------------------------------------------------------- moon

struct MoonOptions : Common {
  std::string utc;
  double dut1 = 0.0;
  std::string model = "precise";
  std::string frame = "gcrs";
};

void run_moon(const MoonOptions& o) {
  const env::TimeScales t = scales_from_utc(o.utc, o.dut1);
  const Eigen::Matrix3d mod_from_gcrs = env::mod_from_gcrs(t.jd_tt);
  Eigen::Vector3d r_m;
  env::MoonPhase phase;
  double distance_er = 0.0;
  if (o.model == "almanac") {
    const env::MoonAlmanac m = env::moon_almanac(t.jd_tdb);
    r_m = o.frame == "mod" ? m.position_mod_m : Eigen::Vector3d(mod_from_gcrs.transpose() * m.position_mod_m);
    phase = env::moon_phase_almanac(t.jd_tdb);
    distance_er = m.distance_earth_radii;
  } else {
    const Eigen::Vector3d gcrs = env::moon_precise_gcrs_m(t.jd_tt);
    r_m = o.frame == "mod" ? Eigen::Vector3d(mod_from_gcrs * gcrs) : gcrs;
    phase = env::moon_phase_precise(t.jd_tt, t.jd_tdb);
    distance_er = gcrs.norm() / env::kEarthEquatorialRadiusM;
  }
  json j;
  j["position_km"] = vec(r_m, 1e-3);
  j["distance_km"] = r_m.norm() * 1e-3;
  j["distance_earth_radii"] = distance_er;
  j["unit"] = vec(r_m.normalized());
  j["phase_angle_deg"] = phase.phase_angle_rad * kRadToDeg;
  j["illuminated_percent"] = 100.0 * phase.illuminated_fraction;
  j["illuminated_percent_seed"] = phase.illuminated_percent_seed;
  j["sun_moon_earth_angle_deg"] = phase.sun_moon_earth_angle_rad * kRadToDeg;
  j["phase_name"] = env::to_string(phase.name);
  j["model"] = o.model == "almanac" ? "almanac (Nguyen, §5.2, corrected)" : "precise (ERFA eraMoon98)";
  j["frame"] = o.frame == "mod" ? "MOD (mean equator and equinox of date)" : "GCRS";
  j["conventions"] = "phase_angle = ecliptic longitude Moon - Sun (0 new, 90 first quarter); "
                     "illuminated_percent = 100 (1 + cos i)/2, i = Sun-Moon-Earth angle; "
                     "illuminated_percent_seed = 50 (1 - cos phase_angle)";
  emit(j, o.text);
}

void add_moon(CLI::App* env_cmd) {
  auto o = std::make_shared<MoonOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("moon", "Earth-to-Moon vector, distance and phase");
  add_utc(cmd, o->utc)->required();
  add_dut1(cmd, o->dut1);
  cmd->add_option("--model", o->model, "precise (ERFA, default) or almanac (Nguyen, 0.3 deg)")
      ->check(CLI::IsMember({"precise", "almanac"}));
  cmd->add_option("--frame", o->frame, "gcrs (default) or mod (mean of date, the Almanac's own)")
      ->check(CLI::IsMember({"gcrs", "mod"}));
  add_common(cmd, *o);
  cmd->footer("Example (Nguyen, §5.3): formsim env moon --utc 2020-04-03T00:00:00 --model almanac");
  cmd->callback([o] { run_moon(*o); });
}

// ---------------------------------------------------------------- igrf

struct IgrfOptions : Common {
  std::string utc;
  double year = 0.0;
  double lat = 0.0;
  double lon = 0.0;
  double height_km = 0.0;
  double radius_km = 0.0;
  bool geocentric = false;
  std::string file;
  CLI::Option* utc_opt = nullptr;
  CLI::Option* year_opt = nullptr;
  CLI::Option* height_opt = nullptr;
  CLI::Option* radius_opt = nullptr;
};

void run_igrf(const IgrfOptions& o) {
  const bool have_utc = o.utc_opt->count() > 0;
  const bool have_year = o.year_opt->count() > 0;
  if (have_utc == have_year) {
    bad("--utc/--year", "give the date as exactly one of --utc ISO or --year DECIMAL");
  }
  if (o.geocentric && o.radius_opt->count() == 0) {
    bad("--radius-km", "--geocentric needs the geocentric radius --radius-km");
  }
  if (o.geocentric && o.height_opt->count() > 0) {
    bad("--height-km", "with --geocentric give --radius-km, not --height-km");
  }
  if (!o.geocentric && o.height_opt->count() == 0) {
    bad("--height-km", "the height above the WGS-84 ellipsoid is required (or use --geocentric --radius-km)");
  }
  if (!o.geocentric && o.radius_opt->count() > 0) {
    bad("--radius-km", "--radius-km needs --geocentric (geodetic positions take --height-km)");
  }
  env::CalendarDateTime utc;
  double year = o.year;
  if (have_utc) {
    utc = parse_utc(o.utc);
    year = env::decimal_year(utc);
  }
  const env::IgrfModel model = o.file.empty() ? env::IgrfModel::igrf14() : env::IgrfModel::from_file(o.file);
  const env::IgrfField field = for_option(have_utc ? "--utc" : "--year", [&] { return model.at(year); });
  const double lat = o.lat * kDegToRad;
  const double lon = o.lon * kDegToRad;
  const env::MagneticField b = o.geocentric
                                   ? for_option("--radius-km", [&] { return field.geocentric(lat, lon, o.radius_km * 1e3); })
                                   : for_option("--height-km", [&] { return field.geodetic(lat, lon, o.height_km * 1e3); });
  json j;
  j["north_nT"] = b.north_nT;
  j["east_nT"] = b.east_nT;
  j["down_nT"] = b.down_nT;
  j["total_nT"] = b.total_nT();
  j["horizontal_nT"] = b.horizontal_nT();
  j["declination_deg"] = b.declination_rad() * kRadToDeg;
  j["inclination_deg"] = b.inclination_rad() * kRadToDeg;
  j["decimal_year"] = year;
  j["frame"] = o.geocentric ? "NED in the local spherical (geocentric) frame" : "NED in the local geodetic (WGS-84) frame";
  const Eigen::Vector3d r_ecef =
      o.geocentric ? Eigen::Vector3d(o.radius_km * 1e3 * std::cos(lat) * std::cos(lon),
                                     o.radius_km * 1e3 * std::cos(lat) * std::sin(lon), o.radius_km * 1e3 * std::sin(lat))
                   : env::site_position_ecef_m(env::Geodetic{lat, lon, o.height_km * 1e3}, env::kWgs84);
  const Eigen::Vector3d b_ecef = field.field_ecef_nT(r_ecef);
  j["field_ecef_nT"] = vec(b_ecef);
  // Below the ellipsoid is evaluated (the potential holds down to the core) and flagged here.
  const double lat_c = std::atan2(r_ecef.z(), std::hypot(r_ecef.x(), r_ecef.y()));
  j["below_ellipsoid"] = env::below_ellipsoid(lat_c, r_ecef.norm());
  j["height_above_ellipsoid_km"] = env::geodetic_from_ecef(r_ecef, env::kWgs84).height_m * 1e-3;
  j["radius_km"] = r_ecef.norm() * 1e-3;
  if (have_utc && utc.year >= 1960) {
    const env::TimeScales t = for_option("--utc", [&] { return env::time_scales_from_utc(utc); });
    const Eigen::Matrix3d itrs_from_gcrs = env::itrs_from_gcrs(t.jd_tt, t.jd_ut1);
    j["field_eci_nT"] = vec(itrs_from_gcrs.transpose() * b_ecef);
    j["eci_frame"] = "GCRS (IAU 2006/2000A, UT1 = UTC)";
  }
  j["model"] = o.file.empty() ? "IGRF-14 (embedded IAGA table)" : "IAGA table " + o.file;
  emit(j, o.text);
}

void add_igrf(CLI::App* env_cmd) {
  auto o = std::make_shared<IgrfOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("igrf", "IGRF-14 geomagnetic field (1900-2030) at a position");
  o->utc_opt = add_utc(cmd, o->utc);
  o->year_opt = cmd->add_option("--year", o->year, "Decimal year, e.g. 2025.5 (instead of --utc)")
                    ->check(in_range(-1e6, 1e6, "year", ""));  // a number; the model's own range check names its span
  add_lat(cmd, o->lat, "Latitude, degrees, north positive (geodetic; geocentric with --geocentric)")->required();
  add_lon(cmd, o->lon)->required();
  // Finite and bounded (1e6 km, 157 Earth radii: far beyond where an internal-field model means
  // anything); inside the core is the model's own error. Below the ellipsoid is answered, flagged.
  o->height_opt = cmd->add_option("--height-km", o->height_km, "Height above the WGS-84 ellipsoid, km (below it: flagged)")
                   ->check(in_range(-1e6, 1e6, "height", "km"));
  o->radius_opt = cmd->add_option("--radius-km", o->radius_km, "Geocentric radius, km (with --geocentric; >= 3485, the core)")
                      ->check(in_range(0.0, 1e6, "radius", "km"));
  cmd->add_flag("--geocentric", o->geocentric, "Latitude is geocentric and the position a radius; NED spherical");
  cmd->add_option("--file", o->file, "Read the IAGA coefficient table from this file instead of the embedded one")
      ->check(CLI::ExistingFile);
  add_common(cmd, *o);
  cmd->footer("Examples: formsim env igrf --year 2025.0 --lat 45 --lon -75 --height-km 0\n"
              "          formsim env igrf --geocentric --radius-km 6371.2 --lat 0 --lon 0 --year 2000");
  cmd->callback([o] { run_igrf(*o); });
}

// ---------------------------------------------------------------- eclipse

struct EclipseOptions : Common {
  std::string utc;
  double dut1 = 0.0;
  std::string r_eci_km;
};

void run_eclipse(const EclipseOptions& o) {
  const Eigen::Vector3d r_m = parse_vector3("--r-eci-km", o.r_eci_km) * 1e3;
  const env::TimeScales t = scales_from_utc(o.utc, o.dut1);
  const env::SunPrecise sun = env::sun_precise_gcrs(t.jd_tdb, env::SunCorrection::kApparent);
  const env::Illumination ill = for_option("--r-eci-km", [&] { return env::illumination_conical(r_m, sun.position_gcrs_m); });
  json j;
  j["illuminated_fraction"] = ill.fraction;
  j["in_shadow"] = ill.region != env::ShadowRegion::kSunlit;
  j["region"] = env::to_string(ill.region);
  j["occulted_seed001"] = env::occulted_seed001(r_m, sun.position_gcrs_m);
  j["sun_angular_radius_deg"] = ill.sun_angular_radius_rad * kRadToDeg;
  j["earth_angular_radius_deg"] = ill.earth_angular_radius_rad * kRadToDeg;
  j["sun_earth_separation_deg"] = ill.separation_rad * kRadToDeg;
  j["sun_unit_gcrs"] = vec(sun.unit_gcrs);
  emit(j, o.text);
}

void add_eclipse(CLI::App* env_cmd) {
  auto o = std::make_shared<EclipseOptions>();
  CLI::App* cmd = env_cmd->add_subcommand("eclipse", "Visible fraction of the Sun (conical umbra/penumbra) at an ECI position");
  add_utc(cmd, o->utc)->required();
  add_dut1(cmd, o->dut1);
  cmd->add_option("--r-eci-km", o->r_eci_km, "Spacecraft position in GCRS, km: X,Y,Z (write --r-eci-km=-7000,0,0 when X < 0)")
      ->required();
  add_common(cmd, *o);
  cmd->footer(
      "in_shadow: some of the solar disk is hidden (penumbra, umbra or antumbra); occulted_seed001: the\n"
      "Santos, eq. 11 point-Sun test. Example: formsim env eclipse --utc 2022-03-20T12:00:00 --r-eci-km=-7000,0,0");
  cmd->callback([o] { run_eclipse(*o); });
}

// ---------------------------------------------------------------- orbit

struct OrbitOptions : Common {
  std::string r_km;
  std::string v_km_s;
  std::string elements;
  double dt_s = 0.0;
  std::string method = "kepler";
  bool j2 = false;
  double step_s = 10.0;
};

json describe(const env::OrbitState& s, const env::GravityModel& gravity) {
  json j;
  j["r_km"] = vec(s.r_eci_m, 1e-3);
  j["v_km_s"] = vec(s.v_eci_m_s, 1e-3);
  const double energy = 0.5 * s.v_eci_m_s.squaredNorm() + env::gravity_potential_m2_s2(s.r_eci_m, gravity);
  j["specific_energy_km2_s2"] = energy * 1e-6;
  j["angular_momentum_km2_s"] = vec(env::specific_angular_momentum_m2_s(s), 1e-6);
  const env::ClassicalElements el = env::elements_from_state(s, gravity.mu_m3_s2);
  j["elements"] = {{"a_km", el.a_m * 1e-3},
                   {"e", el.e},
                   {"i_deg", el.i_rad * kRadToDeg},
                   {"raan_deg", el.raan_rad * kRadToDeg},
                   {"arg_periapsis_deg", el.arg_periapsis_rad * kRadToDeg},
                   {"true_anomaly_deg", el.true_anomaly_rad * kRadToDeg}};
  j["period_s"] = env::orbital_period_s(el.a_m, gravity.mu_m3_s2);
  return j;
}

void run_orbit(const OrbitOptions& o) {
  env::OrbitState s0 = env::seed001_initial_state();
  const bool have_state = !o.r_km.empty() || !o.v_km_s.empty();
  if (have_state && !o.elements.empty()) {
    bad("--elements", "give either --elements or --r-eci-km/--v-eci-km-s, not both");
  }
  if (have_state) {
    if (o.r_km.empty() || o.v_km_s.empty()) {
      bad(o.r_km.empty() ? "--r-eci-km" : "--v-eci-km-s", "a state needs both --r-eci-km and --v-eci-km-s");
    }
    s0 = env::OrbitState{parse_vector3("--r-eci-km", o.r_km) * 1e3, parse_vector3("--v-eci-km-s", o.v_km_s) * 1e3};
  }
  if (!o.elements.empty()) {
    std::vector<double> v;
    std::stringstream in(o.elements);
    std::string item;
    while (std::getline(in, item, ',')) {
      try {
        v.push_back(std::stod(item));
      } catch (const std::exception&) {
        bad("--elements", "'" + item + "' is not a number");
      }
    }
    if (v.size() != 6) {
      bad("--elements", "expected a_km,e,i_deg,raan_deg,argp_deg,nu_deg (six numbers)");
    }
    const env::ClassicalElements el{v[0] * 1e3, v[1], v[2] * kDegToRad, v[3] * kDegToRad, v[4] * kDegToRad, v[5] * kDegToRad};
    s0 = for_option("--elements", [&] { return env::state_from_elements(el); });
  }
  if (o.j2 && o.method == "kepler") {
    bad("--j2", "J2 needs a numerical method: --method rk4 or --method adaptive");
  }
  env::GravityModel gravity;
  gravity.j2 = o.j2;
  json j;
  j["initial"] = for_option(have_state ? "--r-eci-km" : "--elements", [&] { return describe(s0, gravity); });
  if (o.dt_s != 0.0) {
    env::OrbitState s1;
    long steps = 0;
    if (o.method == "kepler") {
      s1 = env::propagate_kepler(s0, o.dt_s);
      steps = 1;
    } else if (o.method == "rk4") {
      const long n = static_cast<long>(std::ceil(std::fabs(o.dt_s) / o.step_s));
      if (n > 100'000'000L) {
        bad("--step-s", "more than 1e8 RK4 steps; use a larger --step-s or --method adaptive");
      }
      const double h = o.dt_s / static_cast<double>(n);
      s1 = s0;
      for (long k = 0; k < n; ++k) {
        s1 = env::rk4_step(s1, h, gravity);
      }
      steps = n;
    } else {
      const env::AdaptiveResult r = env::propagate_adaptive(s0, o.dt_s, gravity);
      s1 = r.state;
      steps = r.accepted_steps;
    }
    j["dt_s"] = o.dt_s;
    j["method"] = o.method;
    j["steps"] = steps;
    j["final"] = describe(s1, gravity);
  }
  j["gravity"] = o.j2 ? "point mass + J2 (z = figure axis)" : "point mass (Santos, eq. 10)";
  j["frame"] = "ECI (GCRS), km and km/s";
  emit(j, o.text);
}

void add_orbit(CLI::App* env_cmd) {
  auto o = std::make_shared<OrbitOptions>();
  CLI::App* cmd = env_cmd->add_subcommand(
      "orbit", "Elements <-> state and propagation (default state: Santos, r = [0, 9400, 0] km, v = [6.4, 0, 0] km/s)");
  cmd->add_option("--r-eci-km", o->r_km, "ECI position, km: X,Y,Z (write --r-eci-km=-7000,0,0 when X < 0)");
  cmd->add_option("--v-eci-km-s", o->v_km_s, "ECI velocity, km/s: X,Y,Z");
  cmd->add_option("--elements", o->elements, "a_km,e,i_deg,raan_deg,argp_deg,nu_deg instead of a state");
  cmd->add_option("--dt-s", o->dt_s, "Propagate by this many seconds (either sign)")
      ->check(in_range(-1e10, 1e10, "duration", "s"));
  cmd->add_option("--method", o->method, "kepler (two-body, default), rk4 or adaptive (Dormand-Prince)")
      ->check(CLI::IsMember({"kepler", "rk4", "adaptive"}));
  cmd->add_flag("--j2", o->j2, "Add the J2 zonal term (rk4 and adaptive)");
  cmd->add_option("--step-s", o->step_s, "RK4 step, s (default 10)")->check(in_range(1e-3, 1e5, "step", "s"));
  add_common(cmd, *o);
  cmd->footer("Example: formsim env orbit --dt-s 8625.494 (one period of the Santos orbit)");
  cmd->callback([o] { run_orbit(*o); });
}

}  // namespace

void add_env_command(CLI::App& app) {
  CLI::App* env_cmd = app.add_subcommand(
      "env", "Space-environment toolbox: time scales, site vectors, Sun, Moon, IGRF-14, eclipse, orbits");
  env_cmd->require_subcommand(1);
  env_cmd->footer(
      "Each command prints one JSON object (or --text). Angles in degrees, latitude north and longitude\n"
      "east positive, azimuth from north toward east. Try: formsim env time --utc 2022-03-24T12:02:00");
  add_time(env_cmd);
  add_site(env_cmd);
  add_sun(env_cmd);
  add_altaz(env_cmd);
  add_sunrise(env_cmd);
  add_moon(env_cmd);
  add_igrf(env_cmd);
  add_eclipse(env_cmd);
  add_orbit(env_cmd);
}

std::string run_env_command(const std::vector<std::string>& args) {
  CLI::App app("formsim");
  add_env_command(app);
  std::ostringstream out;
  struct Restore {
    ~Restore() { g_out = &std::cout; }
  } restore;
  g_out = &out;
  std::vector<std::string> reversed = {"env"};  // CLI11 takes the arguments last first
  reversed.insert(reversed.end(), args.begin(), args.end());
  std::reverse(reversed.begin(), reversed.end());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(std::string(e.what()).empty() ? e.get_name() : e.what());
  }
  return out.str();
}

}  // namespace formsim::app
