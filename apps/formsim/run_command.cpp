// `formsim run …` — see run_command.hpp. Thin adapter: options → sim::load_scenario →
// sim::run_inprocess → sim::summarize → summary.json, a printed table, plots.
#include "apps/formsim/run_command.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli/cli.hpp"
#include "apps/formsim/launcher.hpp"
#include "apps/formsim/monte_carlo_run.hpp"
#include "apps/formsim/progress.hpp"
#include "sim/dispersions.hpp"
#include "sim/output_budget.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/summary.hpp"
#include "sim/toml_reader.hpp"

extern char** environ;

namespace formsim::app {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scenario;
  std::string out;
  bool inprocess = false;
  long long seed = -1;  // -1: the scenario's
  int monte_carlo = 0;
  int jobs = 0;                   // 0: the cores
  std::vector<std::string> sets;  // --set KEY=VALUE
  std::string sweep;              // --sweep KEY=v1,v2
  std::string shard;              // --shard I/N
  double progress_interval_s = 5.0;
  double max_telemetry_gb = sim::kDefaultMaxTelemetryGb;
  bool no_plots = false;
  std::string python;       // empty: from plot_run.python (data_file), else python3
  std::string plot_script;  // empty: plot_run.py (data_file)
  LauncherOptions launcher;  // without --inprocess (apps/formsim/launcher.hpp)
};

// The directory of this executable (/proc/self/exe).
fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// plot_run.py and plot_run.python (the Python interpreter CMake found): next to the executable in a
// build tree, in ../share/formsim/ in an installed one (cmake --install, the .deb). Found relative to
// the executable, so `P/bin/formsim run` works from any directory.
fs::path data_file(const std::string& name) {
  const fs::path beside = executable_dir() / name;
  const fs::path installed = executable_dir().parent_path() / "share" / "formsim" / name;
  std::error_code ec;
  return fs::is_regular_file(beside, ec) || !fs::is_regular_file(installed, ec) ? beside : installed;
}

std::string default_python() {
  const fs::path f = data_file("plot_run.python");
  std::ifstream in(f);
  std::string line;
  if (in && std::getline(in, line) && !line.empty()) return line;
  return "python3";
}

int jobs_or_cores(int jobs) {
  return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// python plot_run.py --jobs J OUT as a child process. Started with `wait` before a run, the
// interpreter's start-up (about 0.4 s, matplotlib's import) overlaps the run; it reads OUT only
// when finish(true) sends "go" on its standard input. finish(false), or the destructor after an
// exception, closes that input: the script exits without drawing.
class Plotter {
 public:
  Plotter(const RunOptions& o, const std::string& out_dir, int jobs, bool wait) {
    python_ = o.python.empty() ? default_python() : o.python;
    script_ = o.plot_script.empty() ? data_file("plot_run.py").string() : o.plot_script;
    if (!fs::is_regular_file(script_)) {
      std::cerr << "formsim run: warning: no plots: plot script " << script_ << " not found (--plot-script)\n";
      return;
    }
    std::vector<std::string> args = {python_, script_, "--jobs", std::to_string(std::max(1, jobs))};
    if (wait) args.emplace_back("--wait");
    args.push_back(out_dir);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int go[2] = {-1, -1};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (wait) {
      if (pipe2(go, O_CLOEXEC) != 0) throw std::runtime_error(std::string("plots: pipe: ") + std::strerror(errno));
      posix_spawn_file_actions_adddup2(&actions, go[0], STDIN_FILENO);  // the copy is not close-on-exec
    }
    const int rc = posix_spawnp(&pid_, python_.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (wait) close(go[0]);
    if (rc != 0) {
      if (wait) close(go[1]);
      pid_ = -1;
      std::cerr << "formsim run: warning: no plots: cannot start " << python_ << " (" << std::strerror(rc)
                << "; --python)\n";
      return;
    }
    go_ = go[1];
  }
  Plotter(const Plotter&) = delete;
  Plotter& operator=(const Plotter&) = delete;
  ~Plotter() { finish(false); }

  // Lets the script draw (or not) and waits for it; its exit status, or -1 if it did not start.
  int finish(bool draw) {
    if (go_ >= 0) {
      if (draw) {
        // A script that died early (e.g. no matplotlib) has closed the pipe: EPIPE, not SIGPIPE.
        struct sigaction ignore = {};
        struct sigaction before = {};
        ignore.sa_handler = SIG_IGN;
        sigaction(SIGPIPE, &ignore, &before);
        const ssize_t n = write(go_, "go\n", 3);
        sigaction(SIGPIPE, &before, nullptr);
        (void)n;  // a failed write shows as the script's exit status below
      }
      close(go_);
      go_ = -1;
    }
    if (pid_ < 0) return -1;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
    pid_ = -1;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    if (code != 0 && draw)
      std::cerr << "formsim run: warning: " << python_ << " " << script_ << " exited with status " << code << "\n";
    return code;
  }

 private:
  std::string python_, script_;
  pid_t pid_ = -1;
  int go_ = -1;  // write end of the script's standard input (with `wait`)
};

// OUT/telemetry/ of a run, or OUT/seed-*/telemetry/ (OUT/<value>/seed-*/ for a sweep) of a Monte-Carlo set.
bool has_telemetry(const fs::path& out) {
  const auto is_dir = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_directory(p, ec);
  };
  const auto any_entry = [](const fs::path& dir, auto&& pred) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (pred(it->path())) return true;
    return false;
  };
  const auto holds_seeds = [&](const fs::path& dir) {
    return any_entry(dir, [&](const fs::path& p) {
      return p.filename().string().rfind("seed-", 0) == 0 && is_dir(p / "telemetry");
    });
  };
  return is_dir(out / "telemetry") || holds_seeds(out) ||
         any_entry(out, [&](const fs::path& p) { return is_dir(p) && holds_seeds(p); });
}

// Draws the plots of a finished run (or Monte-Carlo set) in OUT; the script's exit status.
int run_plots(const RunOptions& o, const std::string& out_dir) {
  return Plotter(o, out_dir, jobs_or_cores(o.jobs), false).finish(true);
}

sim::Scenario load(const std::string& path, const std::vector<sim::ScenarioOverride>& overrides) {
  try {
    return sim::load_scenario(path, overrides);
  } catch (const sim::ScenarioError& e) {
    throw std::invalid_argument(e.what());
  }
}

void print_summary(const nlohmann::json& s) {
  std::printf("%s (seed %llu): %lld ticks in %.3f s (%.0f ticks/s, %.1f x real time), telemetry %s\n",
              s["scenario"].get<std::string>().c_str(), s["seed"].get<unsigned long long>(), s["steps"].get<long long>(),
              s["wall_s"].get<double>(), s["ticks_per_s"].is_number() ? s["ticks_per_s"].get<double>() : 0.0,
              s["realtime_factor"].is_number() ? s["realtime_factor"].get<double>() : 0.0,
              s["telemetry_sha256"].get<std::string>().substr(0, 16).c_str());
  const auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  std::printf("  %-8s %14s %14s %14s %14s %12s %14s\n", "vehicle", "est_rms_deg", "est_final_deg", "point_rms_deg",
              "point_fin_deg", "settle_s", "rate_rms_deg_s");
  for (auto it = s["vehicles"].begin(); it != s["vehicles"].end(); ++it) {
    const nlohmann::json& v = *it;
    std::printf("  %-8s %14.5g %14.5g %14.5g %14.5g %12.5g %14.5g\n", it.key().c_str(), num(v["attitude_est_error_rms_deg"]),
                num(v["attitude_est_error_final_deg"]), num(v["pointing_error_rms_deg"]), num(v["pointing_error_final_deg"]),
                num(v["settle_time_s"]), num(v["rate_est_error_rms_deg_s"]));
  }
  for (auto it = s["vehicles"].begin(); it != s["vehicles"].end(); ++it) {  // opt-in magnetorquers
    const nlohmann::json& v = *it;
    if (v.contains("detumble_time_s"))
      std::printf("  vehicle %s: detumbled below %.3g deg/s after %.5g s (final rate %.4g deg/s)\n", it.key().c_str(),
                  num(v["detumble_threshold_deg_s"]), num(v["detumble_time_s"]), num(v["rate_final_deg_s"]));
    if (v.contains("wheel_speed_max_rpm"))
      std::printf("  vehicle %s: largest wheel speed over the run %.5g rpm\n", it.key().c_str(), num(v["wheel_speed_max_rpm"]));
  }
  if (s.contains("formation")) {
    const nlohmann::json& f = s["formation"];
    std::printf("  formation: max pairwise angle %.4g -> %.4g deg, aligned after %.5g s; relative-attitude RMS",
                num(f["max_pairwise_angle_initial_deg"]), num(f["max_pairwise_angle_final_deg"]), num(f["alignment_time_s"]));
    for (auto it = f["relative_attitude_rms_deg"].begin(); it != f["relative_attitude_rms_deg"].end(); ++it)
      std::printf(" %s %.3g", it.key().c_str(), num(*it));
    std::printf(" deg\n");
  }
}

// One run into `dir`: telemetry, summary.json.
nlohmann::json run_one(const sim::Scenario& sc, const std::string& dir, bool quiet, double interval_s) {
  sim::RunOptions ro;
  auto progress = std::make_shared<Progress>(sc.name + " seed " + std::to_string(sc.seed), quiet, interval_s);
  ro.progress_every = std::max<std::int64_t>(1, sc.ticks() / 200);
  ro.progress = [&sc, progress](const sim::RunProgress& p) { progress->ticks(p.tick, p.ticks, sc.step_s); };
  nlohmann::json drawn;
  const sim::Scenario dispersed = sim::disperse(sc, drawn);
  const sim::RunResult r = sim::run_inprocess(dispersed, dir, ro);
  sim::RunInfo info;
  info.wall_s = r.wall_s;
  nlohmann::json s = sim::summarize(dir, dispersed, info);
  if (!drawn.is_null()) s["dispersions"] = drawn;
  sim::write_summary(dir, s);
  return s;
}

void run(RunOptions o) {
  std::vector<sim::ScenarioOverride> overrides;
  for (const std::string& t : o.sets) overrides.push_back(parse_override(t, "--set"));
  sim::MonteCarloPlan plan;
  plan.scenario_file = o.scenario;
  plan.overrides = overrides;
  if (!o.sweep.empty()) parse_sweep(o.sweep, plan);
  if (!o.shard.empty()) parse_shard(o.shard, plan);
  const bool many = o.monte_carlo > 0 || !o.sweep.empty() || !o.shard.empty();
  if (!o.inprocess && (many || !overrides.empty()))
    throw std::invalid_argument("--monte-carlo, --sweep, --shard and --set: need --inprocess");
  sim::Scenario sc = load(o.scenario, overrides);
  if (!o.inprocess && sc.dispersions.any())
    throw std::invalid_argument(o.scenario + ": [dispersions] are drawn by the in-process runner: run it with --inprocess");
  if (o.seed >= 0) sc.seed = static_cast<std::uint64_t>(o.seed);
  if (!o.inprocess && !sc.coordinator)
    throw std::invalid_argument(o.scenario + " has no [coordinator]: run it with --inprocess (one process), or add a "
                                "[coordinator] table to run it as a formation, one process per vehicle over DDS");
  if (o.out.empty() && o.inprocess) throw std::invalid_argument("--out: required with --inprocess");
  try {
    const std::uint64_t values = plan.sweep_key.empty() ? 1 : plan.sweep_values.size();
    sim::check_telemetry_budget(sc, values * (o.monte_carlo > 0 ? static_cast<std::uint64_t>(o.monte_carlo) : 1), o.max_telemetry_gb);
  } catch (const sim::ScenarioError& e) {
    throw std::invalid_argument(e.what());
  }
  if (o.out.empty()) o.out = (fs::path("out") / sc.name).string();
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw std::runtime_error(o.out + ": cannot create the output directory (" + ec.message() + ")");

  if (o.inprocess && (!o.launcher.kills.empty() || o.launcher.restart_on_crash || o.launcher.standby_coordinator))
    throw std::invalid_argument("--kill, --restart-on-crash and --standby-coordinator act on the processes of a distributed run: "
                                "drop --inprocess");
  if (!o.inprocess) {  // one process per vehicle plus the coordinator, over DDS
    if (o.monte_carlo > 0) throw std::invalid_argument("--monte-carlo: needs --inprocess");
    o.launcher.max_telemetry_gb = o.max_telemetry_gb;
    o.launcher.progress_interval_s = o.progress_interval_s;
    // The bar on a terminal; with stdout piped, lines on stdout instead (and no bar beside them).
    const bool bar = isatty(STDERR_FILENO) == 1 && isatty(STDOUT_FILENO) == 1;
    const nlohmann::json s = run_distributed(sc, o.scenario, o.seed, o.out, o.launcher, bar);
    print_summary(s);
    if (!o.no_plots) run_plots(o, o.out);
    std::printf("outputs: %s/ (summary.json, telemetry/, plots/, logs/, stats/)\n", o.out.c_str());
    return;
  }
  // With more than one job the plot script starts beside the run, so that its start-up overlaps
  // it; with --jobs 1 it starts after (one process at a time).
  const int jobs = jobs_or_cores(o.jobs);
  const auto started_plotter = [&o, jobs] { return std::make_unique<Plotter>(o, o.out, jobs, true); };
  if (!many) {
    std::unique_ptr<Plotter> plots = !o.no_plots && jobs > 1 ? started_plotter() : nullptr;
    const nlohmann::json s = run_one(sc, o.out, o.launcher.quiet, o.progress_interval_s);
    print_summary(s);
    if (plots)
      plots->finish(true);
    else if (!o.no_plots)
      run_plots(o, o.out);
    return;
  }
  plan.first_seed = sc.seed;
  plan.seeds = std::max(1, o.monte_carlo);
  const bool draws =
      !o.no_plots && !sim::shard_cases(plan).empty();  // the seeds overlaid, with their 5/50/95 % envelope
  std::unique_ptr<Plotter> plots = draws && jobs > 1 ? started_plotter() : nullptr;
  try {
    run_monte_carlo(plan, o.out, jobs, o.launcher.quiet, o.progress_interval_s);
  } catch (const sim::ScenarioError& e) {  // a sweep value the reader refuses
    throw std::invalid_argument(e.what());
  }
  if (plots)
    plots->finish(true);
  else if (draws)
    run_plots(o, o.out);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario file (scenarios/*.toml) and write telemetry, summary.json and plots");
  cmd->add_option("scenario", o->scenario, "Scenario file (TOML; format in scenarios/README.md)")->required();
  cmd->add_flag("--inprocess", o->inprocess, "Run every vehicle and the coordinator in this process (default: one process each, over DDS)");
  cmd->add_option("--out", o->out, "Output directory: telemetry/, summary.json, plots/ (required with --inprocess; else default out/<scenario name>)");
  cmd->add_option("--seed", o->seed, "Override the scenario's seed")->transform(cli::decimal_range(0, INT64_MAX));
  cmd->add_option("--monte-carlo", o->monte_carlo,
                  "Run N seeds (seed, seed+1, ...) into OUT/seed-<N>/ and report mean, sigma, percentiles, worst seed")
      ->transform(cli::decimal_range(1, 100000));
  cmd->add_option("--jobs,-j", o->jobs,
                  "Runs at once for --monte-carlo/--sweep, and processes drawing the plots (default: the cores); "
                  "hashes do not depend on it")
      ->transform(cli::decimal_range(1, 1024));
  cmd->add_option("--set", o->sets, "KEY=VALUE: override a scenario key (TOML dotted path, vehicle.<id>.…), checked like the file")
      ->take_all()->allow_extra_args(false);
  cmd->add_option("--sweep", o->sweep, "KEY=v1,v2,...: the Monte-Carlo set once per value, one table (OUT/sweep-<i>/seed-<N>/)");
  cmd->add_option("--progress-interval", o->progress_interval_s,
                  "Seconds between progress lines when stdout is not a terminal (-q: none)")
      ->check(cli::positive_finite(true))->capture_default_str();
  cmd->add_option("--shard", o->shard, "I/N: run only the I-th of N disjoint parts of the set or sweep ('formsim merge' joins them)");

  cmd->add_option("--max-telemetry-gb", o->max_telemetry_gb,
                  "Refuse a run whose telemetry could exceed this many GB (an upper bound computed before the first tick)")
      ->check(cli::positive_finite())->capture_default_str();
  cmd->add_flag("--no-plots", o->no_plots, "Do not run scripts/plot_run.py");
  cmd->add_option("--python", o->python, "Python interpreter with matplotlib for the plots (default: the one found at build time)");
  cmd->add_option("--plot-script", o->plot_script,
                  "Plot script (default: plot_run.py next to this executable, or in ../share/formsim/)");
  add_launcher_options(*cmd, o->launcher);
  cmd->footer(
      "Examples:\n"
      "  formsim run scenarios/formation-converse.toml          (coordinator + 3 vehicle processes over DDS)\n"
      "  formsim run scenarios/mekf-vectors.toml --inprocess --out out/mekf\n"
      "  formsim run scenarios/observer-qmethod.toml --inprocess --out out/qm --monte-carlo 10 --no-plots\n"
      "  formsim run scenarios/mekf-fast-variable-q.toml --inprocess --out out/q --monte-carlo 8 \\\n"
      "      --sweep vehicle.1.estimator.process_noise=variable,constant --no-plots\n"
      "Exit status: 0 ok, 2 bad input (missing file, bad scenario: one line naming file:line, key and problem).");
  cmd->callback([o] { run(*o); });

  // formsim plot OUT: the same plots, re-drawn from a finished run's telemetry.
  auto p = std::make_shared<RunOptions>();
  CLI::App* plot =
      app.add_subcommand("plot", "Re-draw the plots of a finished run or Monte-Carlo set (OUT/telemetry -> OUT/plots)");
  plot->add_option("out", p->out,
                   "The run's output folder (holds telemetry/, or seed-*/telemetry/ of a Monte-Carlo set or sweep)")
      ->required();
  plot->add_option("--jobs,-j", p->jobs, "Processes drawing the figures (default: the cores)")
      ->transform(cli::decimal_range(1, 1024));
  plot->add_option("--python", p->python, "Python interpreter with matplotlib (default: the one found at build time)");
  plot->add_option("--plot-script", p->plot_script, "Plot script (default: plot_run.py beside this executable)");
  plot->callback([p] {
    if (!has_telemetry(p->out))
      throw std::invalid_argument(p->out + ": no telemetry/ folder (nor seed-*/telemetry/ of a Monte-Carlo set)");
    if (run_plots(*p, p->out) != 0) throw std::runtime_error("the plot script failed (see above)");
    std::printf("plots: %s/plots/\n", p->out.c_str());
  });
}

}  // namespace formsim::app
