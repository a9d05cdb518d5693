// `formsim run` without --inprocess: see launcher.hpp.
#include "apps/formsim/launcher.hpp"

#include "messaging/security.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli/cli.hpp"
#include "apps/formsim/faults.hpp"
#include "apps/formsim/progress.hpp"
#include "sim/runner.hpp"
#include "sim/summary.hpp"

namespace formsim::app {
namespace {

// A double as a command-line argument that parses back to the same value (std::to_string keeps
// six decimals: 1e-7 s would reach a child as 0).
std::string exact(double x) {
  char b[32];
  for (int digits = 15; digits <= 17; ++digits) {  // the shortest that reads back as x
    std::snprintf(b, sizeof b, "%.*g", digits, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  return b;
}


namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// ---- where the processes are ----

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::string find_executable(const std::string& given, const char* name, const char* option) {
  if (!given.empty()) {
    if (::access(given.c_str(), X_OK) != 0) throw std::invalid_argument(std::string(option) + ": '" + given + "' is not an executable");
    return given;
  }
  const fs::path p = executable_dir() / name;
  if (::access(p.c_str(), X_OK) != 0)
    throw std::runtime_error(std::string(name) + " not found next to formsim (" + p.string() + "); build it (cmake --build BUILD --target " +
                             name + ") or pass " + option);
  return p.string();
}

// ---- a DDS domain of our own ----

// Both vendors put the unicast discovery port of participant index i of domain d at
// 7400 + 250 d + 10 + 2 i (config/README.md). Index 0 free means no participant of this host is on d.
bool udp_port_free(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool free = ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return free;
}

// Holds an exclusive lock on <tmp>/formsim-dds-domain-<d>.lock for the run, so two launchers (two
// `formsim run`, ctest -j) never share a domain; the port test keeps clear of other DDS users.
class DomainLock {
 public:
  static constexpr int kFirst = 10;
  static constexpr int kLast = 59;
  explicit DomainLock(int wanted) {
    if (wanted >= 0) {
      domain_ = wanted;  // the user's choice: no lock, no test (they may run processes by hand too)
      return;
    }
    for (int d = kFirst; d <= kLast; ++d) {
      const fs::path path = fs::temp_directory_path() / ("formsim-dds-domain-" + std::to_string(d) + ".lock");
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd);
        continue;
      }
      if (!udp_port_free(7400 + 250 * d + 10) || !udp_port_free(7400 + 250 * d + 12)) {
        ::close(fd);
        continue;
      }
      fd_ = fd;
      domain_ = d;
      return;
    }
    throw std::runtime_error("no free DDS domain in " + std::to_string(kFirst) + ".." + std::to_string(kLast) +
                             " (every one is locked or in use on this host); pass --domain N");
  }
  ~DomainLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  DomainLock(const DomainLock&) = delete;
  DomainLock& operator=(const DomainLock&) = delete;
  int domain() const { return domain_; }

 private:
  int domain_ = -1;
  int fd_ = -1;
};

// ---- children ----

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int sig) { g_interrupted = sig; }

struct Child {
  std::string name;  // "coordinator", "coordinator-standby", "vehicle-<id>"
  std::string vendor;
  bool vehicle = false;
  std::vector<std::string> argv;
  std::string restart_flag;     // appended to argv when restarted after a crash (--resume, --standby)
  int restarts = 0;
  bool killed_by_plan = false;  // the SIGKILL came from --kill
  pid_t pid = -1;
  int fds[2] = {-1, -1};        // its stdout, stderr
  std::string partial[2];
  std::ofstream log;
  bool running = false;
  int exit_code = -1;           // 0..255, or 128 + signal
  int term_signal = 0;
  long peak_rss_kib = 0;
  double cpu_user_s = 0.0;
  double cpu_system_s = 0.0;
  Clock::time_point started{};
  Clock::time_point ended{};
  std::string last_error;
  bool stop_sent = false;
};

void spawn(Child& c) {
  int out[2];
  int err[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create pipes: ") + std::strerror(errno));
  std::vector<char*> argv;
  for (std::string& a : c.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: die with the launcher (even if it is killed hard), output into the pipes.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(err[1], STDERR_FILENO);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(argv[0], argv.data());
    const std::string msg = std::string("cannot start ") + argv[0] + ": " + std::strerror(errno) + "\n";
    if (::write(STDERR_FILENO, msg.data(), msg.size()) < 0) {
    }
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  c.fds[0] = out[0];
  c.fds[1] = err[0];
  for (int fd : c.fds) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  c.pid = pid;
  c.running = true;
  c.started = Clock::now();
}

class Launch {
 public:
  Launch(std::vector<Child> children, bool progress, bool quiet, std::int64_t ticks, std::vector<KillPlan> kills, bool restart)
      : children_(std::move(children)), progress_(progress), quiet_(quiet), ticks_(ticks), kills_(std::move(kills)), restart_(restart) {}

  // Runs every child to its end. Throws std::runtime_error when the run failed.
  void run(const std::vector<std::size_t>& order, double stagger_s) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = &on_interrupt;
    sigemptyset(&sa.sa_mask);
    struct sigaction old_int;
    struct sigaction old_term;
    ::sigaction(SIGINT, &sa, &old_int);
    ::sigaction(SIGTERM, &sa, &old_term);
    ::signal(SIGPIPE, SIG_IGN);
    try {
      for (std::size_t i : order) {
        spawn(children_[i]);
        children_[i].log << "# pid " << children_[i].pid << std::endl;
        if (stagger_s > 0) pump(Clock::now() + std::chrono::duration_cast<Clock::duration>(Seconds(stagger_s)));
      }
      pump(std::nullopt);
    } catch (...) {
      stop_all();
      ::sigaction(SIGINT, &old_int, nullptr);
      ::sigaction(SIGTERM, &old_term, nullptr);
      throw;
    }
    ::sigaction(SIGINT, &old_int, nullptr);
    ::sigaction(SIGTERM, &old_term, nullptr);
    if (progress_) std::fprintf(stderr, "\n");
    if (!failure_.empty()) throw std::runtime_error(failure_);
  }

  // Progress lines on stdout (apps/formsim/progress.hpp) from the coordinator's progress reports.
  void progress_lines(Progress lines, double step_s) {
    lines_.emplace(std::move(lines));
    step_s_ = step_s;
  }

  const std::vector<Child>& children() const { return children_; }
  const FaultLog& faults() const { return faults_; }
  double run_wall_s() const { return run_started_ && run_ended_ ? Seconds(*run_ended_ - *run_started_).count() : 0.0; }

 private:
  // Services pipes and exits until `until` (or, with nullopt, until every child has ended).
  void pump(std::optional<Clock::time_point> until) {
    for (;;) {
      if (!until && std::none_of(children_.begin(), children_.end(), [](const Child& c) { return c.running || c.fds[0] >= 0 || c.fds[1] >= 0; }))
        return;
      if (until && Clock::now() >= *until) return;
      std::vector<pollfd> pfds;
      std::vector<std::pair<std::size_t, int>> who;
      for (std::size_t i = 0; i < children_.size(); ++i)
        for (int s = 0; s < 2; ++s)
          if (children_[i].fds[s] >= 0) {
            pfds.push_back(pollfd{children_[i].fds[s], POLLIN, 0});
            who.emplace_back(i, s);
          }
      ::poll(pfds.data(), pfds.size(), 50);
      for (std::size_t k = 0; k < pfds.size(); ++k)
        if (pfds[k].revents != 0) drain(children_[who[k].first], who[k].second);
      reap();
      if (g_interrupted != 0 && failure_.empty()) {
        failure_ = "interrupted (signal " + std::to_string(static_cast<int>(g_interrupted)) + "): every process was stopped";
        stop_all_async();
      }
      escalate();
    }
  }

  void drain(Child& c, int stream) {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(c.fds[stream], buf, sizeof buf);
      if (n > 0) {
        c.partial[stream].append(buf, static_cast<std::size_t>(n));
        std::size_t nl;
        while ((nl = c.partial[stream].find('\n')) != std::string::npos) {
          line(c, stream, c.partial[stream].substr(0, nl));
          c.partial[stream].erase(0, nl + 1);
        }
        continue;
      }
      if (n == 0 || (errno != EAGAIN && errno != EINTR)) {  // end of the stream
        if (!c.partial[stream].empty()) line(c, stream, c.partial[stream]);
        c.partial[stream].clear();
        ::close(c.fds[stream]);
        c.fds[stream] = -1;
      }
      return;
    }
  }

  void line(Child& c, int stream, const std::string& text) {
    if (!c.vehicle && stream == 0) {  // the coordinator's machine-readable stdout
      long long done = 0;
      long long total = 0;
      if (std::sscanf(text.c_str(), "progress %lld %lld", &done, &total) == 2) {
        if (!run_started_) run_started_ = Clock::now();
        ticks_done_ = done;
        inject(done);
        if (done == total) run_ended_ = Clock::now();
        show_progress(done, total);
        if (lines_) lines_->ticks(done, total, step_s_);
        return;
      }
    }
    if (c.log) c.log << text << std::endl;  // flushed: the log is for diagnosing a run that hangs
    recovered(c, text);
    if (text.find("started: ") != std::string::npos && !c.vehicle && !run_started_) run_started_ = Clock::now();
    const bool error = text.find("error") != std::string::npos || text.find("cannot start") != std::string::npos;
    if (error) c.last_error = text;
    if (error || text.find("warning") != std::string::npos || text.find("decision") != std::string::npos ||
        text.find("rejected") != std::string::npos ||
        text.find("jitter") != std::string::npos || (!quiet_ && text.find("done: ") != std::string::npos && !c.vehicle)) {
      if (progress_shown_) std::fprintf(stderr, "\n");
      progress_shown_ = false;
      std::fprintf(stderr, "[%s] %s\n", c.name.c_str(), text.c_str());
    }
  }

  void show_progress(long long done, long long total) {
    if (!progress_) return;
    const auto now = Clock::now();
    if (done != total && now - last_progress_ < std::chrono::milliseconds(100)) return;
    last_progress_ = now;
    std::fprintf(stderr, "\rformsim run: tick %lld/%lld (%3.0f%%)", done, total,
                 total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 0.0);
    std::fflush(stderr);
    progress_shown_ = true;
  }

  void reap() {
    for (Child& c : children_) {
      if (!c.running) continue;
      int status = 0;
      rusage ru{};
      const pid_t r = ::wait4(c.pid, &status, WNOHANG, &ru);
      if (r != c.pid) continue;
      c.running = false;
      c.ended = Clock::now();
      c.peak_rss_kib = ru.ru_maxrss;
      c.cpu_user_s = static_cast<double>(ru.ru_utime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_utime.tv_usec);
      c.cpu_system_s = static_cast<double>(ru.ru_stime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_stime.tv_usec);
      if (WIFEXITED(status)) {
        c.exit_code = WEXITSTATUS(status);
      } else if (WIFSIGNALED(status)) {
        c.term_signal = WTERMSIG(status);
        c.exit_code = 128 + c.term_signal;
      }
      ended(c);
    }
  }

  std::string how(const Child& c) const {
    if (c.term_signal != 0) return "was killed by signal " + std::to_string(c.term_signal);
    return "exited with status " + std::to_string(c.exit_code);
  }

  void ended(Child& c) {
    if (c.exit_code == 0 && !c.vehicle) {  // the run is complete: give the vehicles a moment to finish
      coordinator_done_ = Clock::now();
      return;
    }
    if (c.exit_code == 0 || !failure_.empty() || c.stop_sent) return;
    if (run_started_ && restart_ && c.term_signal != 0 && c.restarts < kMaxRestarts) {
      restart(c);
      return;
    }
    if (!c.vehicle && another_coordinator_running(c)) {
      note("[launcher] " + c.name + " " + how(c) + " during the run; " +
           (c.name == active_coordinator_ ? "the standby takes over" : "the active coordinator goes on without a standby"));
      return;
    }
    if (!c.vehicle) {
      failure_ = "formsim-coordinator " + how(c) + (c.last_error.empty() ? "" : ": " + strip(c.last_error));
      if (run_started_ && c.term_signal != 0) {  // no coordinator left: the vehicles see it and stop by themselves
        vehicles_deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(Seconds(coordinator_timeout_s_ + 3.0));
        return;
      }
      stop_all_async();
    } else if (!run_started_) {
      failure_ = c.name + " " + how(c) + " before the run started" + (c.last_error.empty() ? "" : ": " + strip(c.last_error));
      stop_all_async();
    } else {
      if (progress_shown_) std::fprintf(stderr, "\n");
      progress_shown_ = false;
      std::fprintf(stderr, "[launcher] %s %s during the run; the coordinator decides (docs/LOCKSTEP.md: losing a participant)\n",
                   c.name.c_str(), how(c).c_str());
    }
  }

  static constexpr int kMaxRestarts = 20;

  void note(const std::string& text) {
    if (progress_shown_) std::fprintf(stderr, "\n");
    progress_shown_ = false;
    std::fprintf(stderr, "%s\n", text.c_str());
  }

  bool another_coordinator_running(const Child& c) const {
    return std::any_of(children_.begin(), children_.end(), [&](const Child& o) { return &o != &c && !o.vehicle && o.running; });
  }

  // The child a --kill name means now: "coordinator" is whichever coordinator runs the lockstep.
  Child* target(const std::string& process) {
    for (Child& c : children_) {
      if (!c.running) continue;
      if (process == "coordinator" && !c.vehicle && c.name == active_coordinator_) return &c;
      if (process == "standby" && !c.vehicle && c.name != active_coordinator_) return &c;
      if (c.vehicle && c.name == process) return &c;
    }
    return nullptr;
  }

  // Sends SIGKILL for every --kill whose tick the run has reached. With --restart-on-crash, one
  // fault at a time: a kill waits until the previous fault has recovered (so two kills never leave
  // the run without both coordinators or hit a process that is still replaying).
  void inject(std::int64_t done) {
    for (KillPlan& k : kills_) {
      if (k.done || done < k.tick) continue;
      if (restart_ && faults_.pending()) return;
      Child* c = target(k.process);
      if (c == nullptr) continue;  // not running now (restarting): tried again at the next progress line
      k.done = true;
      ::kill(c->pid, SIGKILL);
      c->killed_by_plan = true;
      faults_.hit(k.process, c->name, done, "kill");
      note("[launcher] --kill " + k.process + "@" + std::to_string(k.tick) + ": SIGKILL to " + c->name + " (pid " +
           std::to_string(c->pid) + ") after tick " + std::to_string(done));
    }
  }

  // A crashed process starts again: a vehicle from its journal, a coordinator as the standby.
  void restart(Child& c) {
    const bool planned = c.killed_by_plan;
    c.killed_by_plan = false;
    if (!planned)
      faults_.hit(c.vehicle ? c.name : (c.name == active_coordinator_ ? "coordinator" : "standby"), c.name, ticks_done_, "crash");
    ++c.restarts;
    if (c.restarts == 1) c.argv.push_back(c.restart_flag);
    for (int& fd : c.fds)
      if (fd >= 0) {
        ::close(fd);
        fd = -1;
      }
    c.partial[0].clear();
    c.partial[1].clear();
    c.term_signal = 0;
    c.exit_code = -1;
    spawn(c);
    c.log << "# restarted (" << c.restart_flag << "), pid " << c.pid << std::endl;
    note("[launcher] " + c.name + " " + "died during the run; restarted it " + c.restart_flag + " (pid " + std::to_string(c.pid) +
         ", --restart-on-crash)");
  }

  // Lines that end a fault: a vehicle resumed from its journal, a coordinator took the run over.
  void recovered(const Child& c, const std::string& text) {
    const bool took_over = !c.vehicle && text.find("took over the run") != std::string::npos;
    if (took_over) active_coordinator_ = c.name;
    if (faults_.line(c.name, c.vehicle, text) || took_over) note("[" + c.name + "] " + text);
  }

  static std::string strip(const std::string& line) {
    const std::size_t p = line.find(": error: ");
    return p == std::string::npos ? line : line.substr(p + 9);
  }

  void stop_all_async() {
    for (Child& c : children_)
      if (c.running && !c.stop_sent) {
        ::kill(c.pid, SIGTERM);
        c.stop_sent = true;
      }
    stop_sent_at_ = Clock::now();
  }

  // SIGKILL what did not stop within 5 s of SIGTERM; SIGTERM vehicles still there 10 s after the
  // coordinator completed.
  void escalate() {
    const auto now = Clock::now();
    if (coordinator_done_ && !stop_sent_at_ && now - *coordinator_done_ > std::chrono::seconds(10)) stop_all_async();
    if (vehicles_deadline_ && !stop_sent_at_ && now > *vehicles_deadline_) stop_all_async();
    if (stop_sent_at_ && now - *stop_sent_at_ > std::chrono::seconds(5))
      for (Child& c : children_)
        if (c.running) ::kill(c.pid, SIGKILL);
  }

  void stop_all() {
    stop_all_async();
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    while (Clock::now() < deadline && std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.running; })) {
      reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (Child& c : children_)
      if (c.running) ::kill(c.pid, SIGKILL);
    for (Child& c : children_)
      if (c.running) {
        int status = 0;
        rusage ru{};
        ::wait4(c.pid, &status, 0, &ru);
        c.running = false;
        c.peak_rss_kib = ru.ru_maxrss;
      }
    for (Child& c : children_)
      for (int& fd : c.fds)
        if (fd >= 0) {
          ::close(fd);
          fd = -1;
        }
  }

  std::vector<Child> children_;
  bool progress_;
  bool quiet_;
  std::optional<Progress> lines_;
  double step_s_ = 0.0;
  std::int64_t ticks_;
  bool progress_shown_ = false;
  Clock::time_point last_progress_{};
  std::optional<Clock::time_point> run_started_;
  std::optional<Clock::time_point> run_ended_;
  std::optional<Clock::time_point> coordinator_done_;
  std::optional<Clock::time_point> stop_sent_at_;
  std::optional<Clock::time_point> vehicles_deadline_;
  std::string failure_;
  std::vector<KillPlan> kills_;
  bool restart_;
  FaultLog faults_;
  std::string active_coordinator_ = "coordinator";
  std::int64_t ticks_done_ = 0;

 public:
  double coordinator_timeout_s_ = 8.0;  // the vehicles' --coordinator-timeout
};

// Secure mixed placement (docs/SECURITY.md): a Cyclone 0.10.2 <-> Fast DDS 2.9.1 pair authenticates
// only when the Cyclone side starts the handshake, i.e. has the smaller GUID. The GUID begins with
// the hash of the identity's subject (messaging::identity_guid_head), so the identities are sorted by
// it and the lower half runs Cyclone, the upper half Fast DDS: every cross-vendor pair works.
std::string secure_mixed_vendor(const sim::Scenario& sc, bool with_standby, const std::string& identity) {
  std::vector<messaging::GuidHead> heads{messaging::identity_guid_head("coordinator")};
  if (with_standby) heads.push_back(messaging::identity_guid_head(std::string(messaging::kStandbyCoordinatorIdentity)));
  for (const auto& v : sc.vehicles) heads.push_back(messaging::identity_guid_head("vehicle-" + std::to_string(v.id)));
  std::sort(heads.begin(), heads.end());
  const messaging::GuidHead mine = messaging::identity_guid_head(identity);
  const auto rank = static_cast<std::size_t>(std::find(heads.begin(), heads.end(), mine) - heads.begin());
  return rank < heads.size() / 2 ? "cyclonedds" : "fastdds";
}

// `coordinator`: 0 a vehicle (vehicle_index), 1 the coordinator, 2 the standby coordinator.
std::string vendor_of(const LauncherOptions& o, const sim::Scenario& sc, int coordinator, std::size_t vehicle_index) {
  if (o.dds != "mixed") return o.dds;
  if (!o.security.empty()) {
    const std::string identity = coordinator == 2   ? std::string(messaging::kStandbyCoordinatorIdentity)
                                 : coordinator == 1 ? std::string("coordinator")
                                                    : "vehicle-" + std::to_string(sc.vehicles[vehicle_index].id);
    return secure_mixed_vendor(sc, o.standby_coordinator, identity);
  }
  if (coordinator) return "fastdds";
  return vehicle_index % 2 == 0 ? "cyclonedds" : "fastdds";
}

// Every process's identity must be usable before anything starts: "<file>: <reason>", exit 2.
void check_identities(const sim::Scenario& sc, const std::string& dir, bool with_standby) {
  try {
    messaging::load_security_files(dir, "coordinator");
    if (with_standby) messaging::load_security_files(dir, std::string(messaging::kStandbyCoordinatorIdentity));
    for (const auto& v : sc.vehicles) messaging::load_security_files(dir, "vehicle-" + std::to_string(v.id));
  } catch (const messaging::SecurityError& e) {
    throw std::invalid_argument(std::string("--security: ") + e.what());
  }
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

void add_launcher_options(CLI::App& run, LauncherOptions& o) {
  const char* group = "Distributed run (without --inprocess)";
  run.add_option("--dds", o.dds, "DDS vendors: every process on fastdds or cyclonedds, or mixed (the coordinator on Fast DDS, "
                                 "the vehicles alternating Cyclone, Fast, ...; with --security: placed so that every "
                                 "Cyclone-Fast pair can authenticate, docs/SECURITY.md)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "mixed"}))
      ->capture_default_str()
      ->group(group);
  run.add_option("--domain", o.domain, "DDS domain id (default: the first free one of 10..59, locked for the run)")
      ->transform(cli::decimal_range(0, 232))
      ->group(group);
  run.add_option("--dds-config", o.dds_config, "Folder with fastdds.xml and cyclonedds.xml for every process (config/README.md)")
      ->check(CLI::ExistingDirectory)
      ->group(group);
  run.add_option("--security", o.security, "DDS Security: PKI folder of `formsim pki init`; every process authenticates with "
                                           "its own identity there and the traffic is encrypted (docs/SECURITY.md)")
      ->check(CLI::ExistingDirectory)
      ->group(group);
  run.add_option("--order", o.order, "Start order of the processes (the telemetry does not depend on it)")
      ->check(CLI::IsMember({"coordinator-first", "vehicles-first", "reverse", "random"}))
      ->capture_default_str()
      ->group(group);
  run.add_option("--order-seed", o.order_seed, "Seed of --order random")->capture_default_str()->group(group);
  run.add_option("--start-stagger", o.start_stagger_s, "Seconds between two process starts")
      ->check(cli::positive_finite(true))
      ->group(group);
  run.add_option("--startup-timeout", o.startup_timeout_s, "Seconds every process waits for the others at start-up")
      ->check(cli::positive_finite())
      ->capture_default_str()
      ->group(group);
  run.add_option("--loss-timeout", o.loss_timeout_s, "Silence after which the coordinator declares a vehicle lost [s]")
      ->check(cli::positive_finite())
      ->capture_default_str()
      ->group(group);
  run.add_flag("--realtime", o.realtime, "Pace the lockstep to the wall clock (same telemetry) and report tick jitter")->group(group);
  run.add_option("--speed", o.speed, "With --realtime: simulated seconds per wall-clock second")
      ->check(cli::positive_finite())
      ->capture_default_str()
      ->group(group);
  run.add_flag("-q,--quiet", o.quiet, "Print only errors, warnings and decisions of the processes")->group(group);
  run.add_option("--kill", o.kills,
                 "Fault injection: SIGKILL PROCESS when the run has completed TICK ticks; PROCESS is coordinator (the "
                 "active one), standby or vehicle-N; repeatable (summary.json distributed.faults)")
      ->type_name("PROCESS@TICK")
      ->group(group);
  run.add_flag("--restart-on-crash", o.restart_on_crash,
               "Restart a process that dies during the run: a vehicle resumes from its journal, a coordinator comes back "
               "as the standby (docs/LOCKSTEP.md \"Faults\")")
      ->group(group);
  run.add_option("--restart-grace", o.restart_grace_s,
                 "With --restart-on-crash: how much longer than the loss timeout the coordinator waits for a restarting vehicle [s]")
      ->check(cli::positive_finite())
      ->capture_default_str()
      ->group(group);
  run.add_flag("--standby-coordinator", o.standby_coordinator,
               "Start a second coordinator that takes the lockstep over when the active one dies (same telemetry)")
      ->group(group);
  run.add_option("--vehicle-exe", o.vehicle_exe, "formsim-vehicle to start (default: next to formsim)")->group(group);
  run.add_option("--coordinator-exe", o.coordinator_exe, "formsim-coordinator to start (default: next to formsim)")->group(group);
}

nlohmann::json run_distributed(const sim::Scenario& sc, const std::string& scenario_path, long long seed_override,
                               const std::string& out_dir, const LauncherOptions& o, bool show_progress) {
  std::vector<std::string> vehicle_names;
  for (const sim::VehicleSpec& v : sc.vehicles) vehicle_names.push_back("vehicle-" + std::to_string(v.id));
  std::vector<KillPlan> kills;
  for (const std::string& k : o.kills) kills.push_back(parse_kill(k, vehicle_names, sc.ticks(), o.standby_coordinator));
  const std::string vehicle_exe = find_executable(o.vehicle_exe, "formsim-vehicle", "--vehicle-exe");
  const std::string coordinator_exe = find_executable(o.coordinator_exe, "formsim-coordinator", "--coordinator-exe");
  if (sc.vehicles.size() > 32)
    throw std::invalid_argument(scenario_path + ": " + std::to_string(sc.vehicles.size()) +
                                " vehicles; a distributed run takes at most 32 (use --inprocess)");
  if (!o.security.empty()) {
    if (o.domain > messaging::kMaxSecureDomainId)
      throw std::invalid_argument("--domain: " + std::to_string(o.domain) + " with --security: secure domains are 0.." +
                                  std::to_string(messaging::kMaxSecureDomainId) + " (docs/SECURITY.md)");
    check_identities(sc, o.security, o.standby_coordinator);
  }
  const DomainLock domain(o.domain);
  const fs::path out(out_dir);
  std::error_code ec;
  for (const char* sub : {"telemetry", "logs", "stats"}) {
    fs::create_directories(out / sub, ec);
    if (ec) throw std::runtime_error((out / sub).string() + ": cannot create (" + ec.message() + ")");
  }
  if (const long holder = cli::claim_output(out_dir, "launcher"); holder != 0)  // not over a live run's outputs
    throw std::invalid_argument("--out " + out_dir + " is in use by another formsim run (process " + std::to_string(holder) +
                                "); choose another --out");
  sim::remove_run_outputs(out_dir);  // files of an earlier run would be mistaken for this run's

  auto common = [&](std::vector<std::string>& a, const std::string& vendor) {
    a.insert(a.end(), {"--scenario", scenario_path, "--dds", vendor, "--domain", std::to_string(domain.domain()), "--out", out_dir,
                       "--startup-timeout", exact(o.startup_timeout_s), "--heartbeat-period",
                       exact(o.heartbeat_period_s), "--max-telemetry-gb", exact(o.max_telemetry_gb)});
    if (!o.dds_config.empty()) a.insert(a.end(), {"--dds-config", o.dds_config});
    if (!o.security.empty()) a.insert(a.end(), {"--security", o.security});
    if (seed_override >= 0) a.insert(a.end(), {"--seed", std::to_string(seed_override)});
  };
  const double coordinator_timeout_s = std::max(2.0, 4.0 * o.loss_timeout_s);
  std::vector<Child> children;
  for (int standby = 0; standby <= (o.standby_coordinator ? 1 : 0); ++standby) {
    Child c;
    c.name = standby ? "coordinator-standby" : "coordinator";
    c.vendor = vendor_of(o, sc, standby ? 2 : 1, 0);
    c.argv = {coordinator_exe};
    common(c.argv, c.vendor);
    c.argv.insert(c.argv.end(), {"--progress", "--loss-timeout", exact(o.loss_timeout_s)});
    if (!kills.empty()) c.argv.insert(c.argv.end(), {"--progress-every", "1"});  // --kill at the tick
    if (o.restart_on_crash) c.argv.insert(c.argv.end(), {"--restart-grace", exact(o.restart_grace_s)});
    if (o.realtime) c.argv.insert(c.argv.end(), {"--realtime", "--speed", exact(o.speed)});
    if (standby) c.argv.push_back("--standby");
    c.restart_flag = "--standby";
    children.push_back(std::move(c));
  }
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    Child c;
    c.name = "vehicle-" + std::to_string(sc.vehicles[i].id);
    c.vehicle = true;
    c.vendor = vendor_of(o, sc, 0, i);
    c.argv = {vehicle_exe, "--id", std::to_string(sc.vehicles[i].id)};
    common(c.argv, c.vendor);
    // The coordinator declares a loss after loss_timeout; a vehicle gives up on a silent coordinator later.
    c.argv.insert(c.argv.end(), {"--coordinator-timeout", exact(coordinator_timeout_s)});
    c.restart_flag = "--resume";
    children.push_back(std::move(c));
  }
  for (Child& c : children) {
    c.log.open(out / "logs" / (c.name + ".log"), std::ios::trunc);
    c.log << "#";
    for (const std::string& a : c.argv) c.log << ' ' << a;
    c.log << '\n';
  }
  std::vector<std::size_t> order(children.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (o.order == "vehicles-first") {
    std::rotate(order.begin(), order.begin() + (o.standby_coordinator ? 2 : 1), order.end());
  } else if (o.order == "reverse") {
    std::reverse(order.begin(), order.end());
  } else if (o.order == "random") {
    std::mt19937_64 rng(o.order_seed);
    std::shuffle(order.begin(), order.end(), rng);
  }
  std::string started;
  for (std::size_t i : order) started += (started.empty() ? "" : ", ") + children[i].name + " (" + children[i].vendor + ")";
  if (!o.quiet)
    std::fprintf(stderr, "formsim run: %s as %zu processes on DDS domain %d: %s\n", sc.name.c_str(), children.size(),
                 domain.domain(), started.c_str());

  Launch launch(std::move(children), show_progress, o.quiet, sc.ticks(), std::move(kills), o.restart_on_crash);
  launch.coordinator_timeout_s_ = coordinator_timeout_s;
  if (!o.quiet && isatty(STDOUT_FILENO) != 1)
    launch.progress_lines(Progress(sc.name + " seed " + std::to_string(sc.seed), false, o.progress_interval_s), sc.step_s);
  const auto t0 = Clock::now();
  launch.run(order, o.start_stagger_s);
  const double total_wall_s = Seconds(Clock::now() - t0).count();

  const nlohmann::json co = read_json(out / "stats" / "coordinator.json");
  sim::RunInfo info;
  info.processes = static_cast<int>(launch.children().size());
  info.dds = o.dds;
  // After a takeover the active coordinator's loop covers only its own part of the run: then the
  // launcher's clock (first to last progress line, recoveries included).
  const bool took_over = co.is_object() && co.value("took_over_at_tick", -1) >= 0;
  info.wall_s = co.is_object() && co.contains("loop_wall_s") && !took_over ? co["loop_wall_s"].get<double>() : launch.run_wall_s();
  nlohmann::json s = sim::summarize(out_dir, sc, info);
  nlohmann::json d;
  d["domain"] = domain.domain();
  d["order"] = o.order;
  d["total_wall_s"] = total_wall_s;
  d["realtime"] = o.realtime;
  if (o.realtime) d["speed"] = o.speed;
  nlohmann::json procs = nlohmann::json::array();
  nlohmann::json rejected = nlohmann::json::object();
  for (const Child& c : launch.children()) {
    nlohmann::json p;
    p["name"] = c.name;
    p["vendor"] = c.vendor;
    p["exit_status"] = c.exit_code;
    p["wall_s"] = Seconds(c.ended - c.started).count();
    p["peak_rss_mib"] = static_cast<double>(c.peak_rss_kib) / 1024.0;
    p["cpu_user_s"] = c.cpu_user_s;
    p["cpu_system_s"] = c.cpu_system_s;
    p["restarts"] = c.restarts;  // exit status, wall time and peak RSS are those of the last start
    const nlohmann::json st = read_json(out / "stats" / (c.name + ".json"));
    if (st.is_object() && st.contains("readers")) {
      std::uint64_t total = 0;
      for (auto it = st["readers"].begin(); it != st["readers"].end(); ++it) total += (*it)["rejected_total"].get<std::uint64_t>();
      rejected[c.name] = total;
    }
    procs.push_back(p);
  }
  d["processes"] = procs;
  d["faults"] = launch.faults().json();
  d["rejected_samples"] = rejected;
  if (co.is_object()) {
    d["losses"] = co.value("losses", nlohmann::json::array());
    if (co.contains("realtime")) d["realtime_jitter"] = co["realtime"];
  }
  s["distributed"] = d;
  s["security"] = !o.security.empty();
  sim::write_summary(out_dir, s);
  return s;
}

}  // namespace formsim::app
