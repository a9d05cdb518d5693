// `formsim run --monte-carlo --jobs --set --sweep --shard` and `formsim merge` end to end: per-seed
// telemetry hashes do not depend on --jobs or on sharding; merged shards give the single run's
// table byte for byte; a sweep reproduces Santos §VIII (variable Q beats constant Q at 10°/s); --set
// is checked like the file; progress lines appear when stdout is not a terminal.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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

fs::path work_dir() {
  const fs::path d = fs::path(testing::TempDir()) / ("formsim-analysis-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

class CleanUp : public testing::Environment {
 public:
  void TearDown() override { fs::remove_all(work_dir()); }
};
const testing::Environment* const kCleanUp = testing::AddGlobalTestEnvironment(new CleanUp);

// stdout and stderr go to files: stdout is not a terminal, as in a pipe or a batch job.
Result run(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string tag = std::to_string(counter++);
  const fs::path out_path = work_dir() / ("run_" + tag + ".out");
  const fs::path err_path = work_dir() / ("run_" + tag + ".err");
  std::vector<std::string> argv_s{FORMSIM_EXECUTABLE};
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

std::vector<std::string> hashes(const json& summary) {
  std::vector<std::string> h;
  for (const json& r : summary["runs"]) h.push_back(r["seed"].dump() + " " + r["telemetry_sha256"].get<std::string>());
  return h;
}

// The table: stdout from its header line on.
std::string table_of(const std::string& out) { return out.substr(std::min(out.find("metric "), out.size())); }

json run_set(const std::string& name, const std::vector<std::string>& extra, std::string* out = nullptr) {
  const fs::path dir = work_dir() / name;
  fs::remove_all(dir);
  std::vector<std::string> args{"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "-q", "--out", dir.string(),
                                "--monte-carlo", "5", "--seed", "20"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = run(args);
  EXPECT_EQ(r.status, 0) << r.err;
  if (out) *out = r.out;
  return json::parse(slurp(dir / "summary.json"));
}

TEST(AnalysisCli, PerSeedHashesDoNotDependOnJobs) {
  const json one = run_set("jobs1", {"--jobs", "1"});
  const json three = run_set("jobs3", {"--jobs", "3"});
  ASSERT_EQ(one["runs"].size(), 5u);
  EXPECT_EQ(hashes(one), hashes(three));
  std::vector<std::string> h = hashes(one);
  std::sort(h.begin(), h.end());
  EXPECT_EQ(std::unique(h.begin(), h.end()), h.end()) << "every seed has its own telemetry";
  EXPECT_EQ(one["monte_carlo"], three["monte_carlo"]);
}

TEST(AnalysisCli, MergedShardsGiveTheSingleRunsHashesAndTable) {
  std::string single_out, merged_out;
  const json single = run_set("single", {"--jobs", "2"}, &single_out);
  run_set("shard1", {"--shard", "1/2"});  // any order
  run_set("shard0", {"--shard", "0/2"});
  const fs::path merged = work_dir() / "merged";
  const Result m = run({"merge", (work_dir() / "shard1").string(), (work_dir() / "shard0").string(), "--out", merged.string()});
  ASSERT_EQ(m.status, 0) << m.err;
  const json all = json::parse(slurp(merged / "summary.json"));
  EXPECT_EQ(hashes(all), hashes(single));
  EXPECT_EQ(all["monte_carlo"], single["monte_carlo"]);
  EXPECT_EQ(table_of(m.out), table_of(single_out));
  EXPECT_GT(table_of(m.out).size(), 200u);

  const Result missing = run({"merge", (work_dir() / "shard0").string(), "--out", merged.string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("shard 1/2 is missing"), std::string::npos) << missing.err;
  const Result twice = run({"merge", (work_dir() / "shard0").string(), (work_dir() / "shard0").string(), "--out", merged.string()});
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("given twice"), std::string::npos) << twice.err;
  const Result not_shard = run({"merge", (work_dir() / "single").string(), "--out", merged.string()});
  EXPECT_EQ(not_shard.status, 2);
  EXPECT_NE(not_shard.err.find("not the summary.json of a --shard run"), std::string::npos) << not_shard.err;
}

TEST(AnalysisCli, TableHasPercentilesAndTheWorstSeed) {
  const json s = run_set("percentiles", {});
  std::vector<double> x;
  double worst = -1.0;
  long long worst_seed = -1;
  for (const json& r : s["runs"]) {
    const double v = r["vehicles"]["1"]["attitude_est_error_rms_deg"].get<double>();
    x.push_back(v);
    if (v > worst) worst = v, worst_seed = r["seed"].get<long long>();
  }
  std::sort(x.begin(), x.end());
  const json& st = s["monte_carlo"]["vehicles"]["1"]["attitude_est_error_rms_deg"];
  EXPECT_EQ(st["p50"].get<double>(), x[2]);  // 5 values: the median is the third, exactly
  EXPECT_EQ(st["max"].get<double>(), x[4]);
  EXPECT_EQ(st["worst_seed"].get<long long>(), worst_seed);
  // p95 with linear interpolation: h = 0.95·4 = 3.8 → x3 + 0.8 (x4 − x3), to rounding of that sum.
  EXPECT_NEAR(st["p95"].get<double>(), x[3] + 0.8 * (x[4] - x[3]), 1e-15 * x[4]);
  EXPECT_FALSE(st.contains("wall_s"));
}

TEST(AnalysisCli, SweepReproducesVariableQBeatsConstantQ) {
  const fs::path dir = work_dir() / "sweep";
  const Result r = run({"run", scenario("mekf-fast-variable-q"), "--inprocess", "--no-plots", "-q", "--out", dir.string(),
                        "--monte-carlo", "4", "--sweep", "vehicle.1.estimator.process_noise=variable,constant"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(slurp(dir / "summary.json"));
  ASSERT_EQ(s["sweep"]["values"].size(), 2u);
  const auto mean = [&](int v) {
    return s["sweep"]["values"][v]["monte_carlo"]["vehicles"]["1"]["attitude_est_error_rms_deg"]["mean"].get<double>();
  };
  // Santos §VIII: 0.0289° (variable) vs 0.0393° (constant). The ordering is the claim; the values
  // themselves are checked by scenario_figures_test.
  EXPECT_LT(mean(0), mean(1));
  EXPECT_NE(r.out.find("vehicle.1.estimator.process_noise"), std::string::npos) << r.out;
  // The "constant" runs are the constant-Q scenario file's runs: same telemetry, seed for seed.
  const fs::path c = work_dir() / "constant-file";
  ASSERT_EQ(run({"run", scenario("mekf-fast-constant-q"), "--inprocess", "--no-plots", "-q", "--out", c.string(), "--seed", "2"}).status, 0);
  EXPECT_EQ(json::parse(slurp(c / "summary.json"))["telemetry_sha256"],
            json::parse(slurp(dir / "sweep-1" / "seed-2" / "summary.json"))["telemetry_sha256"]);
}

TEST(AnalysisCli, SetIsCheckedLikeTheFile) {
  const fs::path dir = work_dir() / "set";
  const Result typo = run({"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "--out", dir.string(), "--set", "duraton_s=5"});
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.err.find("--set: duraton_s: unknown key (did you mean duration_s?"), std::string::npos) << typo.err;
  const Result type = run({"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "--out", dir.string(), "--set", "duration_s=long"});
  EXPECT_EQ(type.status, 2);
  EXPECT_NE(type.err.find("--set: duration_s: must be a number, got a string"), std::string::npos) << type.err;
  const Result form = run({"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "--out", dir.string(), "--set", "duration_s"});
  EXPECT_EQ(form.status, 2);
  EXPECT_NE(form.err.find("expected KEY=VALUE"), std::string::npos) << form.err;
  const Result shard = run({"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "--out", dir.string(), "--shard", "2/2"});
  EXPECT_EQ(shard.status, 2);
  const Result ok = run({"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "-q", "--out", dir.string(), "--set", "duration_s=80"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(json::parse(slurp(dir / "summary.json"))["steps"], 800);
}

TEST(AnalysisCli, ProgressLinesWhenStdoutIsNotATerminal) {
  const fs::path dir = work_dir() / "progress";
  const Result r = run({"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "--out", dir.string(), "--progress-interval", "0"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("progress: mekf-vectors seed 1 tick 15/3000, t = 1.5 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tick 3000/3000, t = 300.0 s"), std::string::npos) << r.out;
  const Result q = run({"run", scenario("mekf-vectors"), "--inprocess", "--no-plots", "-q", "--out", dir.string(), "--progress-interval", "0"});
  EXPECT_EQ(q.out.find("progress:"), std::string::npos) << q.out;
}

}  // namespace

namespace {

TEST(AnalysisCli, DispersionsDifferPerSeedAreRecordedAndRepeat) {
  std::vector<std::string> inertias[2];
  json table;
  for (int pass = 0; pass < 2; ++pass) {
    const fs::path dir = work_dir() / ("dispersed-" + std::to_string(pass));
    // 60 s instead of 600: the draws, not the settling, are under test here.
    const Result r = run({"run", scenario("pointing-wheels-dispersed"), "--inprocess", "--no-plots", "-q", "--out", dir.string(),
                          "--monte-carlo", "16", "--set", "duration_s=60", "--set", "steady_state_start_s=30"});
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(slurp(dir / "summary.json"));
    for (const json& run : s["runs"]) {
      ASSERT_TRUE(run.contains("dispersions")) << run.dump();
      inertias[pass].push_back(run["dispersions"]["1"]["inertia_kg_m2"].dump() + run["dispersions"]["1"]["initial_attitude_rotation_deg"].dump());
    }
    table = s["monte_carlo"]["vehicles"]["1"]["pointing_error_rms_deg"];
    EXPECT_NE(r.out.find("p95"), std::string::npos) << r.out;
  }
  EXPECT_EQ(inertias[0], inertias[1]);
  std::vector<std::string> sorted = inertias[0];
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()) - sorted.begin(), 16);
  for (const char* k : {"p5", "p50", "p95", "p99", "worst_seed"}) EXPECT_TRUE(table.contains(k)) << k;
}

}  // namespace

namespace {

// formsim summarize checks the telemetry against the scenario: the CLI's own output passes; a cut
// file, a header-only file and another scenario's telemetry are refused (exit 2) naming the file.
TEST(AnalysisCli, SummarizeChecksTheTelemetryAgainstTheScenario) {
  const fs::path dir = work_dir() / "summarize";
  const std::string sc = scenario("formation-converse");
  ASSERT_EQ(run({"run", sc, "--inprocess", "--no-plots", "-q", "--out", dir.string()}).status, 0);
  const Result ok = run({"summarize", sc, "--out", dir.string()});
  EXPECT_EQ(ok.status, 0) << ok.err;
  const Result other = run({"summarize", scenario("mekf-vectors"), "--out", dir.string()});
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("vehicle-1.csv: 4000 rows, the scenario has 3000 ticks"), std::string::npos) << other.err;

  const fs::path v2 = dir / "telemetry" / "vehicle-2.csv";
  const std::string text = slurp(v2);
  std::ofstream(v2, std::ios::binary | std::ios::trunc) << text.substr(0, text.size() - 40);  // cut in the last row
  const Result cut = run({"summarize", sc, "--out", dir.string()});
  EXPECT_EQ(cut.status, 2);
  EXPECT_NE(cut.err.find("vehicle-2.csv: row 4000 has"), std::string::npos) << cut.err;

  std::ofstream(v2, std::ios::binary | std::ios::trunc) << text.substr(0, text.find('\n') + 1);  // header only
  const Result header = run({"summarize", sc, "--out", dir.string()});
  EXPECT_EQ(header.status, 2);
  EXPECT_NE(header.err.find("vehicle-2.csv: 0 rows, the scenario has 4000 ticks"), std::string::npos) << header.err;

  fs::remove(dir / "telemetry" / "coordinator.csv");
  const Result missing = run({"summarize", sc, "--out", dir.string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("coordinator.csv: cannot open the telemetry file (missing?"), std::string::npos) << missing.err;
}

}  // namespace
