#include "apps/process/process_cli.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "apps/cli/cli.hpp"
#include "formsim/version.hpp"
#include "messaging/lockstep.hpp"
#include "messaging/types.hpp"
#include "sim/output_budget.hpp"
#include "sim/runner.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::process {

namespace fs = std::filesystem;

void add_process_options(CLI::App& app, ProcessOptions& o, const std::string& program, const std::string& outputs_help) {
  app.set_version_flag("--version", program + " " + formsim::kVersion);
  cli::add_config_option(app, "Read options from a TOML file (keys are the long option names)");
  app.add_option("--scenario", o.scenario, "Scenario file (TOML, scenarios/README.md); every process of a run loads the same")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--dds", o.dds, "DDS vendor of this process")->check(CLI::IsMember({"fastdds", "cyclonedds"}))->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id; every process of one run uses the same")->transform(cli::decimal_range(0, 232))
      ->capture_default_str();
  app.add_option("--dds-config", o.dds_config, "Folder with fastdds.xml and cyclonedds.xml (default: config/ found next to "
                                               "the executable, or $FORMSIM_DDS_CONFIG; config/README.md)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--security", o.security, "DDS Security: PKI folder made by `formsim pki init` (docs/SECURITY.md); "
                                           "the process authenticates with its own identity there")
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", o.out, "Output folder: " + outputs_help + " (default out/<scenario name>)");
  app.add_option("--seed", o.seed, "Override the scenario's seed (all processes of a run must agree)")
      ->transform(cli::decimal_range(0, INT64_MAX));
  app.add_option("--heartbeat-period", o.heartbeat_period_s, "Seconds between heartbeats on the status topic")
      ->check(cli::finite_range(0.001, 10.0))->capture_default_str();
  app.add_option("--max-telemetry-gb", o.max_telemetry_gb,
                 "Refuse a run whose telemetry (all processes) could exceed this many GB (an upper bound)")
      ->check(cli::positive_finite())->capture_default_str();
}

bool load_security(ProcessOptions& o, const std::string& identity, const std::string& program) {
  if (o.security.empty()) return true;
  if (o.domain > messaging::kMaxSecureDomainId) {
    std::cerr << program << ": --domain " << o.domain << " with --security: secure domains are 0.."
              << messaging::kMaxSecureDomainId << " (docs/SECURITY.md)\n";
    return false;
  }
  try {
    o.security_files = messaging::load_security_files(o.security, identity);
  } catch (const messaging::SecurityError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return false;
  }
  return true;
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << program << ": " << cli::one_line(e.what()) << " (see " << program << " --help)\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

std::optional<sim::Scenario> load_run_scenario(ProcessOptions& o, const std::string& program) {
  sim::Scenario sc;
  try {
    sc = sim::load_scenario(o.scenario);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return std::nullopt;
  }
  if (o.seed >= 0) sc.seed = static_cast<std::uint64_t>(o.seed);
  try {
    sim::check_telemetry_budget(sc, 1, o.max_telemetry_gb);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return std::nullopt;
  }
  if (o.out.empty()) o.out = (fs::path("out") / sc.name).string();
  if (sc.vehicles.size() > messaging::kMaxFormationVehicles) {
    std::cerr << program << ": " << o.scenario << " has " << sc.vehicles.size()
              << " vehicles; a distributed run takes at most " << messaging::kMaxFormationVehicles << "\n";
    return std::nullopt;
  }
  return sc;
}

bool create_output_dirs(const ProcessOptions& o, const std::string& program) {
  std::error_code ec;
  fs::create_directories(sim::telemetry_dir(o.out), ec);
  if (ec) {
    std::cerr << program << ": " << sim::telemetry_dir(o.out) << ": cannot create (" << ec.message() << ")\n";
    return false;
  }
  return true;
}

std::string vehicle_list(const sim::Scenario& sc) {
  std::string list;
  for (sim::VehicleId v : sc.vehicle_ids()) list += (list.empty() ? "" : ", ") + std::to_string(v);
  return list;
}

std::chrono::nanoseconds to_ns(double seconds) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds));
}

void throw_if_stopped() {
  if (const int sig = messaging::stop_signal()) throw Failure{128 + sig, "stopped by signal " + std::to_string(sig)};
}

void write_stats_file(const std::string& out_dir, const std::string& name, const nlohmann::json& stats,
                      const std::string& program) {
  const fs::path dir = fs::path(out_dir) / "stats";
  std::error_code ec;
  fs::create_directories(dir, ec);
  fs::path file = dir / (name + ".json");
  // Never over another live process's stats (a second coordinator on the same --out).
  if (const long holder = cli::claim_output(out_dir, name); holder != 0) {
    file = dir / (name + "." + std::to_string(::getpid()) + ".json");
    std::cerr << program << ": warning: stats/" << name << ".json belongs to "
              << (holder > 0 ? "process " + std::to_string(holder) : std::string("another process")) << "; writing "
              << file.filename().string() << " instead\n";
  }
  std::ofstream f(file);
  f << stats.dump(2) << "\n";
  if (!f) std::cerr << program << ": warning: cannot write " << file.string() << "\n";
}

nlohmann::json reader_stats_json(const messaging::ReaderStats& s) {
  nlohmann::json rejected = nlohmann::json::object();
  for (std::size_t r = 1; r < messaging::kRejectReasonCount; ++r) {
    rejected[std::string(messaging::to_string(static_cast<messaging::RejectReason>(r)))] = s.rejected[r];
  }
  return {{"accepted", s.accepted}, {"rejected", rejected}, {"rejected_total", s.rejected_total()}};
}

LoopCounters::Sample LoopCounters::now() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return Sample{sec(u.ru_utime), sec(u.ru_stime), u.ru_nvcsw, u.ru_nivcsw};
}

void LoopCounters::start() { start_ = now(); }

void LoopCounters::stop() {
  const Sample e = now();
  total_ = Sample{e.user_s - start_.user_s, e.system_s - start_.system_s, e.voluntary - start_.voluntary,
                  e.nonvoluntary - start_.nonvoluntary};
}

nlohmann::json LoopCounters::json() const {
  return {{"user_s", total_.user_s},
          {"system_s", total_.system_s},
          {"voluntary_ctxt_switches", total_.voluntary},
          {"nonvoluntary_ctxt_switches", total_.nonvoluntary}};
}

}  // namespace formsim::process
