// What formsim-vehicle and formsim-coordinator share around their lockstep loops: the options every
// formation process takes, exit codes, option parsing and scenario loading with the error messages
// of a command line, and the statistics of a reader. The loops themselves stay in each main.cpp.
#pragma once

#include <chrono>
#include <exception>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "messaging/participant.hpp"
#include "sim/output_budget.hpp"
#include "sim/scenario.hpp"

namespace formsim::process {

// Exit codes common to the processes (each main.cpp lists its own further ones).
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

// Ends a run with an exit code and a message for stderr.
struct Failure {
  int code;
  std::string message;
};

// Runs the process's start/loop/finish `body` (returns its exit code); a Failure it throws, or any
// other exception (a bug or a library error: reported as "internal error", kExitFailed), goes to
// `fail`, which tells the other processes and returns the exit code.
template <class Body, class Fail>
int run_guarded(Body&& body, Fail&& fail) {
  try {
    return body();
  } catch (const Failure& f) {
    return fail(f);
  } catch (const std::exception& e) {
    return fail(Failure{kExitFailed, std::string("internal error: ") + e.what()});
  }
}

// Options of every process of a formation run (the same --scenario, --domain, --seed everywhere).
struct ProcessOptions {
  std::string scenario;
  std::string dds = "cyclonedds";
  int domain = 0;
  std::string dds_config;
  std::string out;
  long long seed = -1;
  double heartbeat_period_s = 0.1;
  double max_telemetry_gb = sim::kDefaultMaxTelemetryGb;
  std::string security;                                 // --security DIR (a PKI folder); empty: plain DDS
  std::optional<messaging::SecurityFiles> security_files;  // loaded by load_security
};

// Adds --version, --config, --scenario, --dds, --domain, --dds-config, --security, --out (outputs_help
// says what the process writes there), --seed, --heartbeat-period and --max-telemetry-gb to `app`.
void add_process_options(CLI::App& app, ProcessOptions& o, const std::string& program, const std::string& outputs_help);

// With --security: loads and checks the files of `identity` (messaging/security.hpp) into
// o.security_files. False after printing "<program>: <file>: <reason>" (the caller exits kExitBadInput).
bool load_security(ProcessOptions& o, const std::string& identity, const std::string& program);

// Parses the command line. Returns the exit code when parsing ends the command: 0 after --help or
// --version, kExitBadInput (message on stderr naming the option) on bad input; nullopt to go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& program);

// Loads o.scenario, applies --seed, defaults --out to out/<scenario name> and checks the vehicle
// count against what a distributed run carries and the run's telemetry against --max-telemetry-gb.
// On error prints "<program>: <what>" on stderr and
// returns nullopt (the caller exits kExitBadInput).
std::optional<sim::Scenario> load_run_scenario(ProcessOptions& o, const std::string& program);

// Creates OUT/telemetry; false (message on stderr) when it cannot.
bool create_output_dirs(const ProcessOptions& o, const std::string& program);

// "1, 2, 3": the scenario's vehicle ids, for messages.
std::string vehicle_list(const sim::Scenario& sc);

std::chrono::nanoseconds to_ns(double seconds);

// Throws Failure{128 + N} once SIGINT/SIGTERM (N) has arrived (messaging::install_stop_signals).
void throw_if_stopped();

// Writes OUT/stats/<name>.json; a file that cannot be written is a warning on stderr, not a failure
// of the run.
void write_stats_file(const std::string& out_dir, const std::string& name, const nlohmann::json& stats,
                      const std::string& program);

// Accepted and rejected samples of a reader, rejections by reason (OUT/stats/*.json).
nlohmann::json reader_stats_json(const messaging::ReaderStats& s);

// CPU time and context switches of this process (every thread: getrusage(RUSAGE_SELF), the sums of
// /proc/<pid>/task/*/stat utime+stime and of /proc/<pid>/task/*/status voluntary/nonvoluntary
// switches) between start() and stop(): the lockstep loop's own cost, start-up and shut-down
// excluded (docs/LOCKSTEP.md, bench/formation/bench-formation.sh).
class LoopCounters {
 public:
  void start();
  void stop();
  // {"user_s", "system_s", "voluntary_ctxt_switches", "nonvoluntary_ctxt_switches"}; zeros before stop().
  nlohmann::json json() const;

 private:
  struct Sample {
    double user_s = 0, system_s = 0;
    long voluntary = 0, nonvoluntary = 0;
  };
  static Sample now();
  Sample start_{}, total_{};
};

}  // namespace formsim::process
