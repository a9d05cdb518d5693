// `formsim run` end to end: the built executable writes telemetry, summary.json and plots; the same
// scenario and seed give the same telemetry_sha256 twice; --monte-carlo reports statistics; bad input
// (missing file, malformed scenarios) gives exit status 2 and ONE line on stderr naming file:line,
// key and problem.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#ifndef FORMSIM_EXECUTABLE
#error "FORMSIM_EXECUTABLE must name the built formsim executable (set by CMake)"
#endif
#ifndef FORMSIM_SCENARIO_DIR
#error "FORMSIM_SCENARIO_DIR must name the scenarios/ folder (set by CMake)"
#endif
#ifndef FORMSIM_BAD_SCENARIO_DIR
#error "FORMSIM_BAD_SCENARIO_DIR must name tests/scenarios/bad (set by CMake)"
#endif

extern char** environ;

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One directory per test process (ctest runs tests in parallel processes; other builds may too).
fs::path work_dir() {
  const fs::path d = fs::path(testing::TempDir()) / ("formsim-run-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

class CleanUp : public testing::Environment {
 public:
  void TearDown() override { fs::remove_all(work_dir()); }
};
const testing::Environment* const kCleanUp = testing::AddGlobalTestEnvironment(new CleanUp);

// stdout and stderr go to files (no pipe deadlock possible).
Result run(const std::vector<std::string>& args, const std::string& exe = FORMSIM_EXECUTABLE) {
  static int counter = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const fs::path out_path = work_dir() / ("run_" + tag + ".out");
  const fs::path err_path = work_dir() / ("run_" + tag + ".err");
  std::vector<std::string> argv_s{exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  Result r;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    waitpid(pid, &status, 0);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  posix_spawn_file_actions_destroy(&fa);
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  return r;
}

std::string scenario(const std::string& name) { return (fs::path(FORMSIM_SCENARIO_DIR) / (name + ".toml")).string(); }
std::string bad(const std::string& name) { return (fs::path(FORMSIM_BAD_SCENARIO_DIR) / (name + ".toml")).string(); }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(RunCli, MonteCarloPlotsOverlayTheSeedsWithTheirEnvelope) {
  // GIVEN a 3-seed formation Monte Carlo WHEN it runs with plots THEN the overlays of the seeds are
  // drawn for every vehicle and for the formation
  const fs::path out = work_dir() / "mc-plots";
  fs::remove_all(out);
  const Result r = run({"run", scenario("formation-converse"), "--inprocess", "-q", "--monte-carlo", "3", "--set", "duration_s=40", "--set", "steady_state_start_s=20",
                        "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"plots/monte-carlo-vehicle-1-att_est_error.png", "plots/monte-carlo-vehicle-3-att_est_error.png",
                        "plots/monte-carlo-formation-max_pairwise_angle.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST(RunCli, PlotRedrawsAMonteCarloSetTheSameInParallelAsInOneProcess) {
  // GIVEN a finished 3-seed Monte Carlo WHEN `formsim plot` re-draws it with --jobs 1 and --jobs 2
  // THEN the overlays are the same files, byte for byte (the figures are independent; the parallel
  // processes fork from one that has read every seed), and a folder without telemetry is bad input.
  const fs::path out = work_dir() / "mc-replot";
  fs::remove_all(out);
  ASSERT_EQ(run({"run", scenario("mekf-vectors"), "--inprocess", "-q", "--no-plots", "--monte-carlo", "3", "--set",
                 "duration_s=60", "--out", out.string()})
                .status,
            0);
  std::map<std::string, std::string> drawn[2];
  for (int jobs = 1; jobs <= 2; ++jobs) {
    fs::remove_all(out / "plots");
    const Result r = run({"plot", out.string(), "--jobs", std::to_string(jobs)});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const auto& f : fs::directory_iterator(out / "plots"))
      drawn[jobs - 1][f.path().filename().string()] = slurp(f.path());
  }
  EXPECT_EQ(drawn[0].size(), 2u);  // attitude- and rate-estimation error overlays of vehicle 1
  EXPECT_TRUE(drawn[0] == drawn[1]);
  const Result none = run({"plot", (work_dir() / "no-such-run").string()});
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no telemetry/ folder"), std::string::npos) << none.err;
}

TEST(RunCli, AFailedSetStopsThePlotScriptStartedBesideIt) {
  // GIVEN --jobs 2, where the plot script starts while the seeds run, WHEN the set fails (a sweep
  // value the scenario reader refuses) THEN formsim exits 2 naming it, and the script draws nothing.
  const fs::path out = work_dir() / "mc-failed";
  fs::remove_all(out);
  const Result r = run({"run", scenario("mekf-fast-variable-q"), "--inprocess", "-q", "--jobs", "2", "--monte-carlo",
                        "2", "--sweep", "vehicle.1.estimator.process_noise=variable,bogus", "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "plots"));
}

TEST(RunCli, WritesTelemetrySummaryAndPlots) {
  const fs::path out = work_dir() / "converse";
  fs::remove_all(out);
  const Result r = run({"run", scenario("formation-converse"), "--inprocess", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"telemetry/vehicle-1.csv", "telemetry/vehicle-2.csv", "telemetry/vehicle-3.csv",
                        "telemetry/coordinator.csv", "telemetry/formation.csv", "summary.json",
                        "plots/estimation_error.png", "plots/pointing_error.png", "plots/pairwise_angles.png",
                        "plots/relative_attitude_error.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["processes"], 1);
  EXPECT_EQ(s["dds"], "none");
  EXPECT_EQ(s["steps"], 4000);
  for (const char* k : {"attitude_est_error_rms_deg", "attitude_est_error_final_deg", "pointing_error_rms_deg",
                        "pointing_error_final_deg", "settle_time_s", "rate_est_error_rms_deg_s", "bias_est_error_final_rad_s"})
    EXPECT_TRUE(s["vehicles"]["1"].contains(k)) << k;
  for (const char* k : {"relative_attitude_rms_deg", "max_pairwise_angle_final_deg", "alignment_time_s", "target_error_final_deg"})
    EXPECT_TRUE(s["formation"].contains(k)) << k;
  for (const char* k : {"wall_s", "realtime_factor", "ticks_per_s", "telemetry_sha256"}) EXPECT_TRUE(s.contains(k)) << k;
  // stderr is not a terminal here: no progress line, and no plot warning from formsim (matplotlib
  // itself may print a first-run notice, which is not ours to check).
  EXPECT_EQ(r.err.find("formsim run:"), std::string::npos) << r.err;
}

TEST(RunCli, SameSeedTwiceSameHashAndTheSeedOptionChangesIt) {
  std::vector<std::string> hashes;
  for (const char* seed : {"5", "5", "6"}) {
    const fs::path out = work_dir() / ("hash-" + std::to_string(hashes.size()));
    fs::remove_all(out);
    const Result r = run({"run", scenario("mekf-drift"), "--inprocess", "--out", out.string(), "--seed", seed, "--no-plots"});
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(s["seed"], std::stoi(seed));
    hashes.push_back(s["telemetry_sha256"].get<std::string>());
    EXPECT_FALSE(fs::exists(out / "plots"));
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_NE(hashes[0], hashes[2]);
}

TEST(RunCli, MonteCarloReportsMeanAndSpread) {
  const fs::path out = work_dir() / "mc";
  fs::remove_all(out);
  const Result r =
      run({"run", scenario("observer-qmethod"), "--inprocess", "--out", out.string(), "--monte-carlo", "3", "--seed", "10", "--no-plots"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["seeds"], json::array({10, 11, 12}));
  ASSERT_EQ(s["runs"].size(), 3u);
  const json& st = s["monte_carlo"]["vehicles"]["1"]["attitude_est_error_rms_deg"];
  EXPECT_EQ(st["n"], 3);
  double mean = 0.0;
  for (const auto& run : s["runs"]) mean += run["vehicles"]["1"]["attitude_est_error_rms_deg"].get<double>() / 3.0;
  EXPECT_NEAR(st["mean"].get<double>(), mean, 1e-15 * mean);  // the same sum in another order: a few ulp
  EXPECT_GT(st["std"].get<double>(), 0.0);
  for (int seed : {10, 11, 12}) EXPECT_TRUE(fs::exists(out / ("seed-" + std::to_string(seed)) / "summary.json"));
  EXPECT_NE(r.out.find("vehicles.1.attitude_est_error_rms_deg"), std::string::npos) << r.out;
}

// One line on stderr, exit 2, and the message names file:line, key and problem.
void expect_rejected(const std::string& file, const std::string& expected_tail) {
  const Result r = run({"run", file, "--inprocess", "--out", (work_dir() / "rejected").string(), "--no-plots"});
  EXPECT_FALSE(fs::exists(work_dir() / "rejected" / "telemetry")) << "nothing is written for a rejected scenario";
  EXPECT_EQ(r.status, 2) << file << ": " << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("formsim: error: " + file, 0), 0u) << r.err;
  EXPECT_NE(r.err.find(expected_tail), std::string::npos) << "expected '" << expected_tail << "' in: " << r.err;
}

TEST(RunCli, MalformedScenariosAreRejectedNamingFileKeyAndProblem) {
  expect_rejected(bad("unknown-key"), "unknown-key.toml:6: vehicle[0].inertia: unknown key");
  expect_rejected(bad("wrong-type"), "wrong-type.toml:2: duration_s: must be a number, got a string");
  expect_rejected(bad("negative-inertia"), "negative-inertia.toml:4: vehicle[0].inertia_kg_m2: must be positive definite");
  expect_rejected(bad("non-symmetric-inertia"), "non-symmetric-inertia.toml:3: vehicle[0].inertia_kg_m2: must be symmetric");
  expect_rejected(bad("non-unit-quaternion"), "non-unit-quaternion.toml:4: vehicle[0].q_body_eci: not a unit quaternion");
  expect_rejected(bad("missing-sensor"), "missing-sensor.toml:10: vehicle[0].estimator.observations: the MEKF has no observation");
  expect_rejected(bad("bad-enum"), "bad-enum.toml:5: vehicle[0].estimator.attitude: \"ukf\" is not one of");
  expect_rejected(bad("wheel-control-without-wheels"),
                  "wheel-control-without-wheels.toml:9: vehicle[0].controller.actuator: wheel control needs at least 3 wheels");
  expect_rejected(bad("magnetorquers-without-magnetometer"),
                  "magnetorquers-without-magnetometer.toml:7: vehicle[0].magnetorquers.law: the magnetorquers' law needs the magnetometer");
  expect_rejected(bad("bdot-beside-a-controller"),
                  "bdot-beside-a-controller.toml:10: vehicle[0].magnetorquers.law: B-dot detumbling is the vehicle's only control");
  expect_rejected(bad("magnetometer-without-noise-in-the-mekf"),
                  "magnetometer-without-noise-in-the-mekf.toml:8: vehicle[0].estimator.observations: the MEKF weighs the magnetometer by its noise");
  expect_rejected((work_dir() / "no-such-file.toml").string(), "no-such-file.toml: no such scenario file");
}

TEST(RunCli, SummarizeRejectsTelemetryThatIsNotTelemetry) {
  // The telemetry is summarize's input: a missing, directory, binary or ragged file is bad input
  // (exit 2) naming the file, and no raw bytes reach the terminal.
  const fs::path out = work_dir() / "summarize-bad";
  fs::remove_all(out);
  fs::create_directories(out / "telemetry");
  const std::string csv = (out / "telemetry" / "vehicle-1.csv").string();
  const auto expect_bad = [&](const std::string& what) {
    const Result r = run({"summarize", scenario("observer-qmethod"), "--out", out.string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    for (char c : r.err) EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << "raw byte in: " << r.err;
  };
  expect_bad("vehicle-1.csv: cannot open the telemetry file");  // (missing)
  fs::create_directory(csv);
  expect_bad("vehicle-1.csv: is a directory");
  fs::remove(csv);
  // The telemetry is checked against the scenario first (sim/telemetry_check.hpp): a file with
  // other columns is refused there, raw bytes shown as '?'.
  { std::ofstream(csv) << "t_s,tick\n0.1,\x01\x02\xff\n"; }
  expect_bad("vehicle-1.csv: not this scenario's columns: 2 columns");
  { std::ofstream(csv) << "t_s,\x01\x02\xff\n0.1,1,2\n"; }
  expect_bad("vehicle-1.csv: not this scenario's columns: column 2 is '\x3f\x3f\x3f'");  // three '?' (escaped: no trigraph)
}

TEST(RunCli, MissingOptionsAreBadInput) {
  Result r = run({"run", scenario("observer-qmethod"), "--out", (work_dir() / "x").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--inprocess"), std::string::npos) << r.err;
  r = run({"run", scenario("observer-qmethod"), "--inprocess"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

// GIVEN --kill specs that name no process of the scenario, no tick of the run, or are not
// PROCESS@TICK WHEN formsim run THEN exit 2 with one line naming --kill, before any process starts;
// and fault options with --inprocess are refused (nothing to kill in one process).
TEST(RunCli, KillSpecsAreCheckedBeforeAnythingStarts) {
  const fs::path out = work_dir() / "kill";
  for (const char* bad : {"foo@1", "vehicle-9@10", "coordinator@4000", "coordinator@", "@5", "vehicle-2@-1", "vehicle-2@1x",
                          "standby@5", "vehicle-2"}) {
    const Result r = run({"run", scenario("formation-converse"), "--no-plots", "--out", out.string(), "--kill", bad});
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--kill " + std::string(bad)), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(out / "logs" / "coordinator.log")) << bad << ": a process was started";
  }
  const Result r = run({"run", scenario("formation-converse"), "--inprocess", "--no-plots", "--out", out.string(), "--kill", "vehicle-1@5"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--inprocess"), std::string::npos) << r.err;
}

// GIVEN a seed CLI11 alone would read with strtoll base 0 (0x10 -> 16, 010 -> 8) or clamp
// (99999999999999999999 -> INT64_MAX) WHEN given to formsim run THEN decimal only: 010 is 10, the
// others are bad input naming --seed.
TEST(RunCli, SeedsAreDecimalAndInRange) {
  const fs::path out = work_dir() / "seed";
  for (const char* bad : {"0x10", "99999999999999999999", "-1", "1e3", ""}) {
    const Result r = run({"run", scenario("observer-qmethod"), "--inprocess", "--no-plots", "--out", out.string(), "--seed", bad});
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  const Result r = run({"run", scenario("observer-qmethod"), "--inprocess", "--no-plots", "--out", out.string(), "--seed", "010"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(slurp(out / "summary.json"))["seed"], 10);
}

// GIVEN NaN, infinities, zero or a negative value WHEN given to any timeout, period or speed option of
// formsim run, formsim-coordinator or formsim-vehicle THEN bad input (exit 2), one line naming the
// option. (CLI11's PositiveNumber and Range let NaN through: `--loss-timeout nan` disabled loss
// detection, `--heartbeat-period nan` busy-looped.)
TEST(RunCli, TimeoutPeriodAndSpeedOptionsRejectNanInfAndNonPositive) {
  const fs::path dir = fs::path(FORMSIM_EXECUTABLE).parent_path();
  const std::string conv = scenario("formation-converse");
  const std::vector<std::pair<std::string, std::vector<std::string>>> programs{
      {FORMSIM_EXECUTABLE, {"--startup-timeout", "--loss-timeout", "--speed", "--max-telemetry-gb"}},
      {(dir / "formsim-coordinator").string(),
       {"--startup-timeout", "--loss-timeout", "--tick-timeout", "--speed", "--heartbeat-period", "--max-telemetry-gb"}},
      {(dir / "formsim-vehicle").string(),
       {"--startup-timeout", "--coordinator-timeout", "--tick-timeout", "--heartbeat-period", "--max-telemetry-gb"}}};
  for (const auto& [exe, options] : programs) {
    for (const std::string& option : options) {
      for (const char* value : {"nan", "NaN", "inf", "-inf", "0", "-1", "1e999"}) {
        std::vector<std::string> args;
        if (exe == FORMSIM_EXECUTABLE) args = {"run", conv, "--out", (work_dir() / "never").string()};
        else args = {"--scenario", conv, "--id", "1", "--out", (work_dir() / "never").string()};
        if (exe.find("coordinator") != std::string::npos) args.erase(args.begin() + 2, args.begin() + 4);  // no --id
        args.insert(args.end(), {option, value});
        const Result r = run(args, exe);
        EXPECT_EQ(r.status, 2) << exe << " " << option << " " << value << ": " << r.err;
        EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
        EXPECT_EQ(lines(r.err), 1) << r.err;
      }
    }
  }
  // --start-stagger is a delay, 0 allowed, but not NaN or infinity.
  for (const char* value : {"nan", "inf", "-1"}) {
    const Result r = run({"run", conv, "--out", (work_dir() / "never").string(), "--start-stagger", value});
    EXPECT_EQ(r.status, 2) << value << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(work_dir() / "never" / "telemetry"));
}

// GIVEN a scenario whose telemetry could reach 150 GB (1e8 ticks) WHEN run THEN refused before the
// first tick, naming the flag; raising the limit is the user's explicit choice.
TEST(RunCli, RunsThatWouldFillTheDiskAreRefused) {
  const fs::path big = work_dir() / "big.toml";
  { std::ofstream(big) << "duration_s = 100\nstep_s = 1e-6\n[[vehicle]]\nid = 1\n"; }
  const fs::path out = work_dir() / "big";
  Result r = run({"run", big.string(), "--inprocess", "--no-plots", "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--max-telemetry-gb"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(out / "telemetry")) << "nothing is written for a refused run";
  // Monte Carlo multiplies the estimate: 3000 ticks of observer-qmethod fit once but not 100 000 times.
  r = run({"run", scenario("observer-qmethod"), "--inprocess", "--no-plots", "--out", out.string(), "--monte-carlo",
           "100000"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("x 100000 runs"), std::string::npos) << r.err;
}

}  // namespace
