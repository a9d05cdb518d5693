// `formsim env …` end to end: runs the built executable, checks exit status, that stdout is one
// valid JSON object with the specified keys and values (against the library, to the last bit, and
// against the seeds' worked examples), and that bad input gives exit 2 with one line on stderr
// naming the argument.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "environment/earth.hpp"
#include "environment/igrf.hpp"
#include "environment/moon.hpp"
#include "environment/orbit.hpp"
#include "environment/sun.hpp"
#include "environment/time.hpp"

#ifndef FORMSIM_EXECUTABLE
#error "FORMSIM_EXECUTABLE must name the built formsim executable (set by CMake)"
#endif

extern char** environ;

namespace formsim::environment {
namespace {

using json = nlohmann::json;

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Run formsim with the arguments; stdout and stderr go to files (no pipe deadlock possible).
Result run(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::filesystem::path out_path = dir / ("formsim_cli_" + tag + ".out");
  const std::filesystem::path err_path = dir / ("formsim_cli_" + tag + ".err");
  std::vector<std::string> argv_s{FORMSIM_EXECUTABLE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  Result r;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    waitpid(pid, &status, 0);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  posix_spawn_file_actions_destroy(&actions);
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

json run_json(const std::vector<std::string>& args) {
  const Result r = run(args);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one JSON object, one line";
  json j = json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  EXPECT_TRUE(j.is_object()) << r.out;
  return j;
}

// Bad input: exit 2, nothing on stdout, exactly one line on stderr that names `argument`.
void expect_rejected(const std::vector<std::string>& args, const std::string& argument, const std::string& also = "") {
  const Result r = run(args);
  std::string joined;
  for (const std::string& a : args) {
    joined += a + " ";
  }
  EXPECT_EQ(r.status, 2) << joined << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << joined << "\n" << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << joined << "\n" << r.err;
  EXPECT_NE(r.err.find(argument), std::string::npos) << joined << "\n" << r.err;
  if (!also.empty()) {
    EXPECT_NE(r.err.find(also), std::string::npos) << joined << "\n" << r.err;
  }
}

Eigen::Vector3d vec(const json& a) { return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); }

// ---------------------------------------------------------------- good input

TEST(EnvCli, TimeOfTheSeedEpoch) {
  const json j = run_json({"env", "time", "--utc", "2022-03-24T12:02:00"});
  for (const char* key : {"jd_utc", "mjd_utc", "jd_tai", "jd_tt", "jd_tdb", "tai_minus_utc_s", "gmst_rad", "t_tt_centuries"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // Nguyen, Code 3.4 to its printed digits; TT per the erratum.
  EXPECT_NEAR(j["jd_tai"].get<double>(), 2459663.0018171296, 5e-10);  // one ulp of a JD near 2.46e6
  EXPECT_NEAR(j["jd_tt"].get<double>(), 2459663.0021896297, 5e-10);
  EXPECT_EQ(j["tai_minus_utc_s"].get<double>(), 37.0);
  // 17 significant digits round-trip: the printed doubles are the library's, bit for bit.
  const TimeScales t = time_scales_from_utc(parse_iso8601("2022-03-24T12:02:00"));
  EXPECT_EQ(j["jd_tt"].get<double>(), t.jd_tt.value());
  EXPECT_EQ(j["gmst_rad"].get<double>(), gmst_iau2006_rad(t.jd_ut1, t.jd_tt));
  EXPECT_EQ(j["t_tt_centuries"].get<double>(), julian_centuries_since_j2000(t.jd_tt));
  EXPECT_EQ(j["two_part"]["jd_tt"][1].get<double>(), t.jd_tt.jd2);
}

TEST(EnvCli, SiteOfTheSeedExample) {
  const json j = run_json({"env", "site", "--lat", "43.6532", "--lon", "-79.2832", "--height-km", "0.076", "--ellipsoid", "seed"});
  const Eigen::Vector3d r = vec(j["r_ecef_km"]);
  EXPECT_NEAR(r.x(), 859.52248524, 5e-9);  // Nguyen, Code 2.2, half a unit of the printed digit
  EXPECT_NEAR(r.y(), -4541.5945528, 5e-8);
  EXPECT_NEAR(r.z(), 4380.34474178, 5e-9);
  EXPECT_TRUE(j.contains("geocentric_lat_deg"));
  EXPECT_LT(j["geocentric_lat_deg"].get<double>(), 43.6532);
}

TEST(EnvCli, SunModelsAndFrames) {
  const json a = run_json({"env", "sun", "--utc", "2006-04-02T00:00:00", "--model", "almanac", "--frame", "mod"});
  const Eigen::Vector3d u = vec(a["unit"]);
  EXPECT_EQ(u, sun_almanac(julian_date(parse_iso8601("2006-04-02T00:00:00"))).unit_mod);
  EXPECT_TRUE(a.contains("distance_au"));
  const json p = run_json({"env", "sun", "--utc", "2006-04-02T00:00:00"});  // precise, GCRS by default
  const TimeScales t = time_scales_from_utc(parse_iso8601("2006-04-02T00:00:00"));
  EXPECT_EQ(vec(p["unit"]), sun_precise_gcrs(t.jd_tdb).unit_gcrs);
  EXPECT_EQ(p["distance_au"].get<double>(), sun_precise_gcrs(t.jd_tdb).distance_au);
}

TEST(EnvCli, SunAltAzTallinn) {
  const json j = run_json({"env", "sun-altaz", "--utc", "2017-05-11T18:00:00", "--lat", "59.395884", "--lon", "24.671431"});
  for (const char* key : {"alt_deg", "az_deg", "ra_deg", "dec_deg"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // docs/REFERENCES.md erratum for Pillet: the true values are near alt 3.3°, az 300.8° (from north); the
  // models themselves are checked against ERFA in environment/test/sun_test.cpp. Here: the command
  // prints the library's figures.
  EXPECT_NEAR(j["alt_deg"].get<double>(), 3.3, 0.05);
  EXPECT_NEAR(j["az_deg"].get<double>(), 300.8, 0.05);
  const Geodetic tallinn{59.395884 * kDegToRad, 24.671431 * kDegToRad, 0.0};
  const SkyPosition p = sun_sky_position(time_scales_from_utc(parse_iso8601("2017-05-11T18:00:00")), tallinn, SunModel::kPrecise);
  EXPECT_EQ(j["alt_deg"].get<double>(), p.altitude_rad * kRadToDeg);
  EXPECT_EQ(j["az_deg"].get<double>(), p.azimuth_rad * kRadToDeg);
  EXPECT_EQ(j["azimuth_convention"].get<std::string>(), "from north, east positive");
  const json aa = run_json({"env", "sun-altaz", "--utc", "2017-05-11T18:00:00", "--lat", "59.395884", "--lon", "24.671431",
                            "--model", "answers"});
  const SunAstronomyAnswers a = sun_astronomy_answers(julian_date(parse_iso8601("2017-05-11T18:00:00")),
                                                      tallinn.latitude_rad, tallinn.longitude_rad);
  EXPECT_EQ(aa["az_deg"].get<double>(), a.azimuth_rad * kRadToDeg);
}

TEST(EnvCli, MoonAndPhase) {
  const json j = run_json({"env", "moon", "--utc", "2020-04-03T00:00:00", "--model", "almanac"});
  for (const char* key : {"position_km", "distance_km", "phase_angle_deg", "illuminated_percent", "phase_name"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["phase_name"].get<std::string>(), "first quarter");
  // The command evaluates the Almanac at TDB (as the seed says); the seed's 66.7277 % was at UT.
  const TimeScales t = time_scales_from_utc(parse_iso8601("2020-04-03T00:00:00"));
  EXPECT_EQ(j["illuminated_percent_seed"].get<double>(), moon_phase_almanac(t.jd_tdb).illuminated_percent_seed);
  EXPECT_NEAR(j["illuminated_percent_seed"].get<double>(), 66.7277, 0.02);  // 69 s of lunar motion: 0.009 %
  const json p = run_json({"env", "moon", "--utc", "2020-04-03T00:00:00", "--frame", "mod"});
  EXPECT_EQ(vec(p["position_km"]), Eigen::Vector3d(mod_from_gcrs(t.jd_tt) * moon_precise_gcrs_m(t.jd_tt) * 1e-3));
}

TEST(EnvCli, IgrfGeodeticAndGeocentric) {
  const json g = run_json({"env", "igrf", "--year", "2025.0", "--geocentric", "--lat", "0", "--lon", "45", "--radius-km", "6900"});
  for (const char* key : {"north_nT", "east_nT", "down_nT", "total_nT", "horizontal_nT", "declination_deg", "inclination_deg"}) {
    EXPECT_TRUE(g.contains(key)) << key;
  }
  // BGS pyIGRF test value (see environment/test/igrf_test.cpp): X 25587.26, Y −826.43, Z −7422.32;
  // 0.1 nT as there (this point is 0.08 nT from BGS while the IAGA values around it agree to 0.01).
  EXPECT_NEAR(g["north_nT"].get<double>(), 25587.26, 0.1);
  EXPECT_NEAR(g["east_nT"].get<double>(), -826.43, 0.1);
  EXPECT_NEAR(g["down_nT"].get<double>(), -7422.32, 0.1);
  const json d = run_json({"env", "igrf", "--utc", "2021-04-01T00:00:00", "--lat", "43.6532", "--lon", "-79.2832", "--height-km", "0.076"});
  const MagneticField m = IgrfModel::igrf14()
                              .at(decimal_year(parse_iso8601("2021-04-01T00:00:00")))
                              .geodetic(43.6532 * kDegToRad, -79.2832 * kDegToRad, 76.0);
  EXPECT_EQ(d["north_nT"].get<double>(), m.north_nT);
  EXPECT_EQ(d["inclination_deg"].get<double>(), m.inclination_rad() * kRadToDeg);
  EXPECT_TRUE(d.contains("field_eci_nT"));
}

TEST(EnvCli, IgrfOnTheReferenceSphereBelowTheEllipsoid) {
  // 6371.2 km is the IGRF's own reference radius, 6.9 km below the ellipsoid at the equator: the
  // command answers and flags it. The geodetic path at the same point (height −6.937 km, and at
  // the equator the two NED frames coincide) must agree: same synthesis, 1e-6 nT for round-off.
  const json g = run_json({"env", "igrf", "--geocentric", "--radius-km", "6371.2", "--lat", "0", "--lon", "0", "--year", "2000"});
  EXPECT_TRUE(g["below_ellipsoid"].get<bool>());
  EXPECT_NEAR(g["height_above_ellipsoid_km"].get<double>(), 6371.2 - 6378.137, 1e-9);
  const std::string h = std::to_string(6371.2 - 6378.137);
  const json d = run_json({"env", "igrf", "--height-km", h, "--lat", "0", "--lon", "0", "--year", "2000"});
  EXPECT_TRUE(d["below_ellipsoid"].get<bool>());
  for (const char* key : {"north_nT", "east_nT", "down_nT"}) {
    EXPECT_NEAR(g[key].get<double>(), d[key].get<double>(), 1e-6) << key;
  }
  // BGS pyIGRF reference value below the surface (1915, colatitude 155°, lon −120°, r 6350 km):
  // X 14692.62, Y 12387.97, Z −59640.81 nT printed to 0.01 nT (see environment/test/igrf_test.cpp).
  const json b = run_json({"env", "igrf", "--geocentric", "--radius-km", "6350", "--lat", "-65", "--lon", "-120", "--year", "1915"});
  EXPECT_TRUE(b["below_ellipsoid"].get<bool>());
  EXPECT_NEAR(b["north_nT"].get<double>(), 14692.62, 0.01);
  EXPECT_NEAR(b["east_nT"].get<double>(), 12387.97, 0.01);
  EXPECT_NEAR(b["down_nT"].get<double>(), -59640.81, 0.01);
  const json above = run_json({"env", "igrf", "--geocentric", "--radius-km", "6900", "--lat", "0", "--lon", "45", "--year", "2025"});
  EXPECT_FALSE(above["below_ellipsoid"].get<bool>());
}

TEST(EnvCli, EclipseBehindTheEarth) {
  // 2022-03-20 near the equinox: the Sun is close to +x, so −x at 7000 km is in the umbra.
  const json j = run_json({"env", "eclipse", "--utc", "2022-03-20T12:00:00", "--r-eci-km=-7000,0,0"});
  EXPECT_EQ(j["illuminated_fraction"].get<double>(), 0.0);
  EXPECT_TRUE(j["in_shadow"].get<bool>());
  const json lit = run_json({"env", "eclipse", "--utc", "2022-03-20T12:00:00", "--r-eci-km", "7000,0,0"});
  EXPECT_EQ(lit["illuminated_fraction"].get<double>(), 1.0);
  EXPECT_FALSE(lit["in_shadow"].get<bool>());
}

TEST(EnvCli, SunriseOfTheLocalDayFarFromGreenwich) {
  // 60° N 150° E on the June solstice: the hour-angle formula cos H₀ = (sin h₀ − sin φ sin δ) /
  // (cos φ cos δ) with δ = 23.44°, h₀ = −0.833° gives 18.82 h of solar day; δ moves < 0.01° that day.
  // 0.1 h covers the sidereal/solar and refraction-model differences (sun_test.cpp: 4 min).
  const json j = run_json({"env", "sunrise", "--date", "2022-06-21", "--lat", "60", "--lon", "150"});
  EXPECT_NEAR(j["day_length_h"].get<double>(), 18.82, 0.1);
  EXPECT_LT(j["sunrise_utc"].get<std::string>(), j["transit_utc"].get<std::string>());
  EXPECT_LT(j["transit_utc"].get<std::string>(), j["sunset_utc"].get<std::string>());
}

TEST(EnvCli, OrbitSeedInitialCondition) {
  const json j = run_json({"env", "orbit", "--dt-s", "1000"});
  EXPECT_EQ(vec(j["initial"]["r_km"]), Eigen::Vector3d(0.0, 9400.0, 0.0));
  const OrbitState s = propagate_kepler(seed001_initial_state(), 1000.0);
  EXPECT_EQ(vec(j["final"]["r_km"]), Eigen::Vector3d(s.r_eci_m * 1e-3));
  EXPECT_NEAR(j["initial"]["elements"]["i_deg"].get<double>(), 180.0, 1e-9);
  const json rk = run_json({"env", "orbit", "--dt-s", "1000", "--method", "rk4", "--step-s", "5"});
  EXPECT_LT((vec(rk["final"]["r_km"]) - s.r_eci_m * 1e-3).norm(), 1e-6);  // RK4 at 5 s: < 1 mm
}

TEST(EnvCli, TextHelpVersionAndConfig) {
  const Result text = run({"env", "time", "--utc", "2022-03-24T12:02:00", "--text"});
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("jd_tai: 2459663.00181713"), std::string::npos) << text.out;
  const Result version = run({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find("0."), std::string::npos);
  const Result help = run({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("formsim env time --utc"), std::string::npos);
  const Result env_help = run({"env", "igrf", "--help"});
  EXPECT_EQ(env_help.status, 0);
  EXPECT_NE(env_help.out.find("--height-km"), std::string::npos);
  // --config: options from a TOML file, one section per subcommand.
  const std::filesystem::path cfg = std::filesystem::temp_directory_path() / ("formsim_cli_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(cfg);
    out << "[env.site]\nlat = 43.6532\nlon = -79.2832\nheight-km = 0.076\nellipsoid = \"seed\"\n";
  }
  const json j = run_json({"--config", cfg.string(), "env", "site"});
  EXPECT_NEAR(j["r_ecef_km"][0].get<double>(), 859.52248524, 5e-9);
  {  // a misspelt key is bad input, not ignored
    std::ofstream out(cfg);
    out << "[env.site]\nlat = 43.6532\nlon = -79.2832\nheigth-km = 0.076\n";
  }
  const Result misspelt = run({"--config", cfg.string(), "env", "site"});
  std::filesystem::remove(cfg);
  EXPECT_EQ(misspelt.status, 2);
  EXPECT_NE(misspelt.err.find("--config"), std::string::npos) << misspelt.err;
  EXPECT_NE(misspelt.err.find("heigth-km"), std::string::npos) << misspelt.err;
}

// ---------------------------------------------------------------- bad input

TEST(EnvCli, RejectsBadInputWithExitTwoNamingTheArgument) {
  expect_rejected({"env", "time", "--utc", "2022-13-01T00:00:00"}, "--utc", "month 13");
  expect_rejected({"env", "time", "--utc", "2022-03-24 12:02"}, "--utc", "malformed");
  expect_rejected({"env", "time", "--utc", "2022-03-24T12:02:00+02:00"}, "--utc", "time-zone");
  expect_rejected({"env", "time", "--utc", "1950-01-01T00:00:00"}, "--utc", "1960");
  expect_rejected({"env", "time"}, "--utc", "required");
  expect_rejected({"env", "time", "--utc", "2022-03-24T12:02:00", "--dut1", "2"}, "--dut1");
  expect_rejected({"env", "site", "--lat", "95", "--lon", "0"}, "--lat", "95");
  expect_rejected({"env", "site", "--lat", "north", "--lon", "0"}, "--lat", "not a number");
  expect_rejected({"env", "site", "--lon", "0"}, "--lat", "required");
  expect_rejected({"env", "sunrise", "--date", "2022-03-24T12:00:00Z", "--lat", "0", "--lon", "0"}, "--date", "YYYY-MM-DD");
  expect_rejected({"env", "sun", "--utc", "2020-01-01T00:00:00", "--model", "vsop"}, "--model");
  expect_rejected({"env", "sun-altaz", "--utc", "2020-01-01T00:00:00", "--lat", "-91", "--lon", "0"}, "--lat");
  expect_rejected({"env", "igrf", "--year", "1850", "--lat", "0", "--lon", "0", "--height-km", "0"}, "--year", "1850");
  expect_rejected({"env", "igrf", "--year", "2031", "--lat", "0", "--lon", "0", "--height-km", "0"}, "--year");
  expect_rejected({"env", "igrf", "--year", "2020", "--lat", "0", "--lon", "0", "--height-km", "-3000"}, "--height-km", "core");
  expect_rejected({"env", "igrf", "--year", "2020", "--geocentric", "--lat", "0", "--lon", "0", "--radius-km", "3000"},
                  "--radius-km", "core");
  expect_rejected({"env", "igrf", "--lat", "0", "--lon", "0", "--height-km", "0"}, "--utc/--year");
  expect_rejected({"env", "igrf", "--year", "2020", "--lat", "0", "--lon", "0", "--height-km", "inf"}, "--height-km", "not a number");
  expect_rejected({"env", "igrf", "--year", "", "--lat", "0", "--lon", "0", "--height-km", "0"}, "--year", "not a number");
  expect_rejected({"env", "eclipse", "--utc", "2022-03-20T12:00:00", "--r-eci-km=-1e200,0,0"}, "--r-eci-km", "outside");
  expect_rejected({"env", "eclipse", "--utc", "2022-03-20T12:00:00", "--r-eci-km=7000,0,0,"}, "--r-eci-km", "three");
  expect_rejected({"env", "igrf", "--utc", "2020-01-01T00:00:00", "--year", "2020", "--lat", "0", "--lon", "0", "--height-km", "0"},
                  "--utc/--year");
  expect_rejected({"env", "igrf", "--year", "2020", "--lat", "0", "--lon", "0"}, "--height-km");
  expect_rejected({"env", "eclipse", "--utc", "2020-01-01T00:00:00", "--r-eci-km", "1,2"}, "--r-eci-km", "three");
  expect_rejected({"env", "eclipse", "--utc", "2020-01-01T00:00:00", "--r-eci-km", "100,0,0"}, "--r-eci-km", "inside the Earth");
  expect_rejected({"env", "orbit", "--r-eci-km", "7000,0,0"}, "--v-eci-km-s");
  expect_rejected({"env", "orbit", "--j2", "--dt-s", "10"}, "--j2");
  expect_rejected({"env", "orbit", "--r-eci-km", "7000,0,0", "--v-eci-km-s", "0,12,0"}, "--r-eci-km", "elliptic");
  expect_rejected({"env", "moon", "--utc", "2020-01-01T00:00:00", "--frame", "icrs"}, "--frame");
  expect_rejected({"env", "sun", "--utc", "2020-01-01T00:00:00", "--bogus"}, "--bogus");
  expect_rejected({"env", "nonsense"}, "nonsense");
  expect_rejected({"env"}, "subcommand");
}

}  // namespace
}  // namespace formsim::environment
