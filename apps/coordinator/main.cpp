// formsim-coordinator: the group coordinator of a formation and the time master of its lockstep
// (docs/LOCKSTEP.md), as its own process. A thin adapter: every tick it waits for the state of
// every active vehicle, calls sim::CoordinatorNode::tick (relative attitudes, strategy, targets,
// decisions, telemetry row) and publishes one GroupTargets sample that also relays the vehicles'
// beacons. A scenario without [coordinator] runs the same loop with no targets (time master only).
// No model logic here.
//
// Reads:  formsim/vehicle_state      each vehicle, one per tick (estimate, LOS, health, beacon)
//         formsim/participant_status every process: readiness, heartbeats (loss detection), duplicates
// Writes: formsim/group_targets      one per tick k: every active vehicle's target and beacon at k+1
//         formsim/run_control        START with the roster; ABORT when the run fails
//         formsim/participant_status own state + heartbeat
// Files:  OUT/telemetry/coordinator.csv (formations), OUT/stats/coordinator.json
// Stdout: with --progress, lines "progress <ticks done> <ticks>" (the launcher's progress bar).
//
// Exit status: 0 run complete (also after losing vehicles); 1 run failed (start-up timeout naming the
// missing vehicles, every vehicle lost, DDS); 2 bad input (options, scenario, a vehicle running
// another scenario); 128+N stopped by signal N.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/cli/cli.hpp"
#include "apps/coordinator/convert.hpp"
#include "apps/coordinator/standby.hpp"
#include "apps/process/process_cli.hpp"
#include "messaging/lockstep.hpp"
#include "messaging/participant.hpp"
#include "messaging/presence.hpp"
#include "coordinator/group_coordinator.hpp"
#include "sim/journal.hpp"
#include "sim/node.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/telemetry.hpp"

namespace {

namespace m = formsim::messaging;
namespace sim = formsim::sim;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

using formsim::process::Failure;
using formsim::process::kExitBadInput;
using formsim::process::kExitFailed;
using formsim::process::to_ns;

struct Config : formsim::process::ProcessOptions {
  double startup_timeout_s = 30.0;
  double loss_timeout_s = 2.0;  // a false loss changes the telemetry: 20 heartbeats (docs/LOCKSTEP.md)
  double tick_timeout_s = 30.0;
  double restart_grace_s = 0.0;  // extra silence allowed for a vehicle restarting from its journal
  bool realtime = false;
  double speed = 1.0;
  bool progress = false;
  std::int64_t progress_every = 0;  // 0: every 1 % of the run
  bool standby = false;
  bool quiet = false;
};

std::string hex(std::uint64_t x) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(x));
  return b;
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// One vehicle of the run as the coordinator tracks it.
struct Member {
  sim::VehicleId id = 0;
  m::Id pid;                     // "vehicle-<id>"
  std::uint64_t nonce = 0;       // admitted instance
  bool active = true;            // not (yet) declared lost
  bool announced_failed = false; // its status said FAILED; declared lost at the first tick it misses
  std::uint64_t heartbeat = 0;   // last status heartbeat number seen
  double max_silence_s = 0.0;    // longest silence seen while the coordinator waited for it
};

struct Loss {
  sim::VehicleId vehicle;
  std::int64_t tick;
  std::string reason;
  double silent_s;
  double last_heard_wall_s;
  double declared_wall_s;
};

class CoordinatorProcess {
 public:
  // `resume`: the run's journal, when this process takes the run over (a standby).
  CoordinatorProcess(const Config& c, const sim::Scenario& sc, std::optional<sim::JournalContents> resume = std::nullopt)
      : c_(c),
        sc_(sc),
        digest_(m::scenario_digest(sim::sha256_hex_of_file(c.scenario), sc.seed)),
        resume_(std::move(resume)),
        participant_(m::Participant::create(*m::parse_vendor(c.dds), c.domain, options())),
        presence_(participant_, m::Id(m::kCoordinatorId), m::ParticipantRole::kCoordinator,
                  resume_ ? sim::decode_identity(resume_->header).instance_nonce : 0),
        targets_(participant_.make_writer<m::GroupTargets>()),
        control_(participant_.make_writer<m::RunControl>()),
        states_(participant_.make_reader<m::VehicleState>(reader_options())) {
    if (sc.coordinator) node_.emplace(sc);  // its telemetry file is opened when the run starts (loop())
    for (sim::VehicleId v : sc.vehicle_ids()) members_.push_back(Member{v, m::vehicle_participant_id(v)});
    presence_.set_scenario_digest(digest_);
    waitset_.attach(states_);
    waitset_.attach(presence_.reader());
    heartbeat_.emplace(presence_, to_ns(c.heartbeat_period_s));
    std::size_t cut = std::min<std::size_t>(sc.name.size(), 23);  // the run id holds 32 bytes
    while (cut > 0 && cut < sc.name.size() && (static_cast<unsigned char>(sc.name[cut]) & 0xC0) == 0x80) --cut;  // UTF-8
    std::string name = sc.name.substr(0, cut);
    run_id_ = m::Id(name + "-" + hex(presence_.instance_nonce()).substr(0, 8));
  }

  int run() {
    return formsim::process::run_guarded(
        [this] {
          if (resume_) {
            take_over();
          } else {
            start();
          }
          loop();
          finish();
          return 0;
        },
        [this](const Failure& f) { return fail(f); });
  }

 private:
  // Tells the vehicles (ABORT, FAILED status), writes the stats, returns the exit code.
  int fail(const Failure& f) {
    std::cerr << "formsim-coordinator: error: " << f.message << "\n";
    abort_run();
    write_stats(f.message);
    heartbeat_->stop();
    return f.code;
  }
  m::ParticipantOptions options() const {
    m::ParticipantOptions o;
    o.name = std::string(m::kCoordinatorId);
    o.config_dir = c_.dds_config;
    o.replaces_crashed = resume_.has_value();  // a takeover: the dead coordinator's ports may be left
    o.security = c_.security_files;
    return o;
  }
  m::ReaderOptions reader_options() const {
    m::ReaderOptions o;
    for (sim::VehicleId v : sc_.vehicle_ids()) o.filter.known_ids.push_back(m::vehicle_participant_id(v));
    o.filter.source_is_subject = true;  // a vehicle reports its own state only
    return o;
  }
  void note(const std::string& what) const {
    if (!c_.quiet) std::cerr << "formsim-coordinator: " << what << "\n";
  }
  Member* member(const m::Id& pid) {
    for (Member& mb : members_)
      if (mb.pid == pid) return &mb;
    return nullptr;
  }
  void wait_any(std::chrono::nanoseconds timeout) {
    bool first = true;
    waitset_.wait_until(
        [&] {
          const bool woke = !first;
          first = false;
          return woke;
        },
        timeout);
  }

  // ---- start-up ----
  void start() {
    const auto deadline = Clock::now() + to_ns(c_.startup_timeout_s);
    const int n = static_cast<int>(members_.size());
    note("on DDS domain " + std::to_string(c_.domain) + " (" + c_.dds + "), waiting for " + std::to_string(n) +
         " vehicles of " + sc_.name);
    bool ready = false;
    for (;;) {
      formsim::process::throw_if_stopped();
      presence_.poll();
      check_digests();
      if (!ready && states_.matched_writers() >= n && targets_.matched_readers() >= n && control_.matched_readers() >= n) {
        ready = true;
        heartbeat_->set_state(m::ParticipantState::kReady);
      }
      if (ready && all_vehicles_ready()) break;
      if (Clock::now() >= deadline) throw Failure{kExitFailed, startup_report()};
      wait_any(std::chrono::milliseconds(20));
    }
    // Admit the READY instance of every vehicle (a second process claiming an id is refused).
    m::RunControl rc = start_control();
    rc.roster.push_back(m::RosterEntry{m::Id(m::kCoordinatorId), presence_.instance_nonce(), static_cast<std::uint32_t>(::getpid()),
                                       m::VendorName(c_.dds)});
    m::ReaderFilter admitted = states_.filter();
    for (Member& mb : members_) {
      const m::ParticipantStatus* s = presence_.find(mb.pid);
      mb.nonce = s->header.instance_nonce;
      mb.heartbeat = s->heartbeat;
      const std::vector<std::uint64_t> seen = presence_.nonces(mb.pid);
      if (seen.size() > 1)
        note("warning: " + std::to_string(seen.size()) + " processes claim " + mb.pid.str() + "; admitted process " +
             std::to_string(s->process_id) + ", the others are refused (duplicate_id)");
      rc.roster.push_back(m::RosterEntry{mb.pid, mb.nonce, s->process_id, s->vendor});
      admitted.instances.push_back(m::AdmittedInstance{mb.pid, mb.nonce});
      liveness_.heard(mb.pid, Clock::now());
      vendors_.push_back(s->vendor.str());
    }
    admitted.admitted_only = true;
    states_.set_filter(admitted);
    m::ReaderFilter status_filter;  // anyone may announce, but an admitted id only from its instance
    status_filter.instances = admitted.instances;
    presence_.reader().set_filter(status_filter);
    if (!control_.write(rc)) throw Failure{kExitFailed, "DDS refused to write the run control"};
    run_control_ = rc;
    create_journal(rc);
    heartbeat_->set_state(m::ParticipantState::kRunning);
    note("run '" + run_id_.str() + "' started: " + std::to_string(n) + " vehicles, ticks 0.." + std::to_string(rc.end_tick));
  }

  // ---- the journal (sim/journal.hpp): what a standby needs to take the run over ----
  void create_journal(const m::RunControl& rc) {
    sim::JournalIdentity who;
    who.instance_nonce = presence_.instance_nonce();
    who.scenario_digest = digest_;
    who.participant = std::string(m::kCoordinatorId);
    sim::ByteWriter w;  // the roster of the START
    w.u32(static_cast<std::uint32_t>(rc.roster.size()));
    for (const m::RosterEntry& e : rc.roster) {
      w.str(e.participant_id.str());
      w.u64(e.instance_nonce);
      w.u32(e.process_id);
      w.str(e.vendor.str());
    }
    who.extra = w.bytes();
    const std::string path = sim::coordinator_journal_path(c_.out);
    fs::create_directories(fs::path(path).parent_path());
    // Locked before the journal exists, released when this process ends: the standby's signal.
    journal_lock_ = sim::JournalLock::try_acquire(sim::lock_path(path));
    if (!journal_lock_) throw Failure{kExitFailed, sim::lock_path(path) + ": another coordinator holds it (one run per output folder)"};
    journal_.emplace(sim::JournalWriter::create(path, sim::JournalKind::kCoordinator, sim::encode(who)));
  }

  // Instead of start(): the run is under way; admit the roster of the journal and announce it again.
  void take_over() {
    const sim::JournalIdentity who = sim::decode_identity(resume_->header);
    if (resume_->kind != sim::JournalKind::kCoordinator || who.scenario_digest != digest_)
      throw Failure{kExitBadInput, sim::coordinator_journal_path(c_.out) + " is not this scenario's coordinator journal"};
    sim::ByteReader r(who.extra);
    m::RunControl rc = start_control();
    const std::uint32_t n = r.count(64);
    m::ReaderFilter admitted = states_.filter();
    for (std::uint32_t i = 0; i < n; ++i) {
      m::RosterEntry e;
      e.participant_id = m::Id(r.str());
      e.instance_nonce = r.u64();
      e.process_id = r.u32();
      e.vendor = m::VendorName(r.str());
      rc.roster.push_back(e);
      if (Member* mb = member(e.participant_id)) {
        mb->nonce = e.instance_nonce;
        admitted.instances.push_back(m::AdmittedInstance{mb->pid, mb->nonce});
        liveness_.heard(mb->pid, Clock::now());
        vendors_.push_back(e.vendor.str());
      }
    }
    admitted.admitted_only = true;
    states_.set_filter(admitted);
    m::ReaderFilter status_filter;
    status_filter.instances = admitted.instances;
    presence_.reader().set_filter(status_filter);
    if (!control_.write(rc)) throw Failure{kExitFailed, "DDS refused to write the run control"};
    run_control_ = rc;
    journal_.emplace(sim::JournalWriter::append_to(sim::coordinator_journal_path(c_.out), resume_->valid_size));
    heartbeat_->set_state(m::ParticipantState::kRunning);
  }

  void journal(std::int64_t k, const sim::CoordinatorTickInput& in, const std::vector<sim::BeaconEmission>& beacons) {
    loss_notes_.clear();
    for (const Loss& l : losses_)
      if (l.tick == k) loss_notes_.push_back(sim::LossNote{l.vehicle, l.reason, l.silent_s, l.last_heard_wall_s, l.declared_wall_s});
    record_bytes_.clear();
    sim::encode_record(record_bytes_, in, beacons, loss_notes_);
    journal_->append(record_bytes_.bytes());
  }

  // Replays the journal: the node, the members' states, the losses and decisions as the active
  // coordinator had them; publishes the targets of the last journalled tick again (the vehicles
  // may not have them) and returns the first tick to run live (-1: the journal has no tick).
  std::int64_t replay_journal() {
    const auto t0 = Clock::now();
    std::int64_t last = -2;
    std::optional<sim::CoordinatorTickOutput> out;
    sim::CoordinatorRecord rec;
    for (const std::vector<std::uint8_t>& bytes : resume_->records) {
      sim::ByteReader r(bytes);
      sim::decode(r, rec);
      const std::int64_t k = rec.input.tick;
      for (const sim::LossNote& l : rec.losses) {
        if (Member* mb = member(m::vehicle_participant_id(l.vehicle_id))) mb->active = false;
        losses_.push_back(Loss{l.vehicle_id, k, l.reason, l.silent_s, l.last_heard_wall_s, l.declared_wall_s});
      }
      out.reset();
      if (k >= 0 && node_) {
        out = node_->tick(k, rec.input);
        for (const sim::DecisionValue& d : out->decisions)
          decisions_.push_back({{"tick", d.tick}, {"kind", d.kind}, {"vehicle", d.vehicle_id}, {"reason", d.reason}});
      }
      last = k;
      ticks_done_ = k + 1;
    }
    if (last >= -1 && last + 1 < sc_.ticks()) publish(last, out ? &*out : nullptr, rec.beacons);
    std::fprintf(stderr, "formsim-coordinator: took over the run at tick %lld (replayed %zu journalled ticks in %.3f s)\n",
                 static_cast<long long>(last + 1), resume_->records.size(), Seconds(Clock::now() - t0).count());
    resume_.reset();
    took_over_at_ = last + 1;
    return last + 1;
  }

  bool all_vehicles_ready() const {
    for (const Member& mb : members_) {
      const m::ParticipantStatus* s = presence_.find(mb.pid);
      if (s == nullptr || s->state != m::ParticipantState::kReady || s->scenario_digest != digest_) return false;
    }
    return true;
  }

  void check_digests() const {
    for (const Member& mb : members_) {
      const m::ParticipantStatus* s = presence_.find(mb.pid);
      if (s != nullptr && s->scenario_digest != digest_ && s->state != m::ParticipantState::kFailed)
        throw Failure{kExitBadInput, mb.pid.str() + " (process " + std::to_string(s->process_id) +
                                         ") runs another scenario or seed (digest " + std::to_string(s->scenario_digest) +
                                         ", the coordinator's " + std::to_string(digest_) +
                                         "): start every process with the same --scenario and --seed"};
    }
  }

  std::string startup_report() const {
    std::vector<std::string> missing;
    std::vector<std::string> not_ready;
    for (const Member& mb : members_) {
      const m::ParticipantStatus* s = presence_.find(mb.pid);
      if (s == nullptr) {
        missing.push_back(mb.pid.str());
      } else if (s->state != m::ParticipantState::kReady) {
        not_ready.push_back(mb.pid.str() + " (" + std::string(m::to_string(s->state)) + ")");
      }
    }
    std::string msg = "start-up timed out after " + std::to_string(c_.startup_timeout_s) + " s on DDS domain " +
                      std::to_string(c_.domain) + ": ";
    if (!missing.empty()) msg += "missing " + join(missing) + " (never seen)";
    if (!not_ready.empty()) msg += std::string(missing.empty() ? "" : "; ") + "not ready " + join(not_ready);
    if (missing.empty() && not_ready.empty())
      msg += "every vehicle is ready but the coordinator's endpoints did not match them all (vehicle_state " +
             std::to_string(states_.matched_writers()) + " writers, group_targets " + std::to_string(targets_.matched_readers()) +
             " readers of " + std::to_string(members_.size()) + ")";
    if (!missing.empty())
      msg += "; start them with formsim-vehicle --id N --scenario " + c_.scenario + " --domain " + std::to_string(c_.domain);
    return msg;
  }

  // The START of this run, roster still empty (the first start and a takeover's re-publication).
  m::RunControl start_control() const {
    m::RunControl rc;
    rc.header.source_id = m::Id(m::kCoordinatorId);
    rc.header.instance_nonce = presence_.instance_nonce();
    rc.run_id = run_id_;
    rc.command = m::RunCommand::kStart;
    rc.start_tick = 0;
    rc.end_tick = sc_.ticks() - 1;
    rc.tick_period_ns = std::llround(sc_.step_s * 1e9);
    rc.scenario_digest = digest_;
    return rc;
  }

  // ---- the tick loop ----
  void loop() {
    if (node_) node_->open_telemetry(sim::coordinator_telemetry_path(c_.out));
    std::vector<sim::BeaconEmission> beacons;
    std::int64_t first = resume_ ? replay_journal() : -1;
    if (first == -1) {  // Tick -1: every vehicle's beacon of tick 0, relayed to all in GroupTargets(-1).
      collect(-1);
      if (std::none_of(members_.begin(), members_.end(), [](const Member& mb) { return mb.active; }))
        throw Failure{kExitFailed, "every vehicle was lost before tick 0: run aborted"};
      beacons_of(-1, beacons);
      sim::CoordinatorTickInput none;
      none.tick = -1;
      journal(-1, none, beacons);
      publish(-1, nullptr, beacons);
      first = 0;
    }
    const std::int64_t ticks = sc_.ticks();
    const std::int64_t every = c_.progress_every > 0 ? c_.progress_every : std::max<std::int64_t>(1, ticks / 100);
    loop_start_ = Clock::now();
    counters_.start();
    sim::CoordinatorTickInput in;
    for (std::int64_t k = first; k < ticks; ++k) {
      collect(k);
      if (std::none_of(members_.begin(), members_.end(), [](const Member& mb) { return mb.active; }))
        throw Failure{kExitFailed, "every vehicle was lost by tick " + std::to_string(k) + ": run aborted"};
      std::optional<sim::CoordinatorTickOutput> out;
      in.tick = k;
      in.reports.clear();
      in.lost.clear();
      for (const Member& mb : members_) {  // ascending id
        if (mb.active) in.reports.push_back(reports_.at(k).at(mb.id).report);
      }
      for (const Loss& l : losses_)
        if (l.tick == k) in.lost.push_back(l.vehicle);
      if (k + 1 < ticks) beacons_of(k, beacons);
      journal(k, in, beacons);  // before the targets of tick k leave (sim/journal.hpp)
      if (node_) {
        out = node_->tick(k, in);
        for (const sim::DecisionValue& d : out->decisions) {
          decisions_.push_back({{"tick", d.tick}, {"kind", d.kind}, {"vehicle", d.vehicle_id}, {"reason", d.reason}});
          print_decision(d);
        }
      }
      if (k + 1 < ticks) {
        pace(k);
        publish(k, out ? &*out : nullptr, beacons);
      }
      reports_.erase(k);
      heartbeat_->set_tick(k);
      ticks_done_ = k + 1;
      if (c_.progress && ((k + 1) % every == 0 || k + 1 == ticks)) {
        std::printf("progress %lld %lld\n", static_cast<long long>(k + 1), static_cast<long long>(ticks));
        std::fflush(stdout);
      }
    }
    loop_wall_s_ = Seconds(Clock::now() - loop_start_).count();
    counters_.stop();
  }

  struct Received {
    sim::VehicleReportValue report;
    sim::BeaconEmission beacon;
  };

  // The beacons of tick k+1 of the vehicles active after tick k, ascending id.
  void beacons_of(std::int64_t k, std::vector<sim::BeaconEmission>& out) const {
    out.clear();
    const auto& tick = reports_.at(k);
    for (const Member& mb : members_)
      if (mb.active) out.push_back(tick.at(mb.id).beacon);
  }

  void publish(std::int64_t k, const sim::CoordinatorTickOutput* out, const std::vector<sim::BeaconEmission>& beacons) {
    g_.header = m::SampleHeader{};
    g_.header.tick = k;
    g_.header.source_id = m::Id(m::kCoordinatorId);
    g_.header.instance_nonce = presence_.instance_nonce();
    g_.run_id = run_id_;
    formsim::coordinator_process::to_wire(out, beacons, g_);
    if (const m::RejectReason r = m::validate(g_, self_check_); r != m::RejectReason::kNone)
      throw Failure{kExitFailed, "internal error: the targets of tick " + std::to_string(k) + " would be rejected (" +
                                     std::string(m::to_string(r)) + ")"};
    if (!targets_.write(g_)) throw Failure{kExitFailed, "DDS refused to write the targets of tick " + std::to_string(k)};
  }

  // Real-time mode: the targets of tick k leave no earlier than start + (k+1)·Ts/speed.
  void pace(std::int64_t k) {
    if (!c_.realtime) return;
    const auto due = loop_start_ + to_ns(static_cast<double>(k + 1) * sc_.step_s / c_.speed);
    std::this_thread::sleep_until(due);
    lateness_s_.push_back(Seconds(Clock::now() - due).count());
  }

  // Waits until every active vehicle's state of tick k is here; declares silent vehicles lost.
  void collect(std::int64_t k) {
    states_.set_tick_window(k, k + 2);
    const auto start = Clock::now();
    auto complete = [&] {
      take_states();
      auto it = reports_.find(k);
      for (const Member& mb : members_) {
        if (!mb.active) continue;
        if (it == reports_.end() || it->second.count(mb.id) == 0) return false;
      }
      return true;
    };
    while (!complete()) {
      formsim::process::throw_if_stopped();
      const auto now = Clock::now();
      if (now - last_presence_poll_ >= std::chrono::milliseconds(10)) {
        last_presence_poll_ = now;
        poll_presence(k);
      }
      // Silence is judged only while this process was watching: after a stall of its own (the
      // previous check > 100 ms ago) the DDS threads get one more check period to deliver what
      // arrived meanwhile, so a descheduled coordinator does not declare live vehicles lost.
      const bool watching = now - last_loss_check_ < std::chrono::milliseconds(100);
      last_loss_check_ = now;
      auto it = reports_.find(k);
      for (Member& mb : members_) {
        if (!mb.active || (it != reports_.end() && it->second.count(mb.id) != 0)) continue;
        const double silent = liveness_.silent_s(mb.pid, now);
        mb.max_silence_s = std::max(mb.max_silence_s, silent);
        if (watching && silent > c_.loss_timeout_s + c_.restart_grace_s)
          declare_lost(mb, k, "silent for " + fixed(silent) + " s (loss timeout " + fixed(c_.loss_timeout_s) + " s" +
                                  (c_.restart_grace_s > 0 ? " + restart grace " + fixed(c_.restart_grace_s) + " s)" : ")"));
      }
      if (Seconds(now - start).count() > c_.tick_timeout_s) {
        std::vector<std::string> late;
        for (const Member& mb : members_)
          if (mb.active && (it == reports_.end() || it->second.count(mb.id) == 0)) late.push_back(mb.pid.str());
        throw Failure{kExitFailed, join(late) + " alive but sent no state of tick " + std::to_string(k) + " within " +
                                       fixed(c_.tick_timeout_s) + " s (see --tick-timeout)"};
      }
      if (complete()) break;
      waitset_.wait_until(complete, std::chrono::milliseconds(10));
      if (complete()) break;
    }
    const double waited = Seconds(Clock::now() - start).count();
    wait_total_s_ += waited;
    wait_max_s_ = std::max(wait_max_s_, waited);
  }

  static std::string fixed(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", x);
    return b;
  }

  void take_states() {
    scratch_.clear();
    if (states_.take(scratch_) == 0) return;
    const auto now = Clock::now();
    for (const m::VehicleState& s : scratch_) {
      Member* mb = member(s.vehicle_id);  // known, admitted and its own (reader filter)
      if (mb == nullptr) continue;
      liveness_.heard(mb->pid, now);
      if (!mb->active) {
        ++from_lost_;
        continue;
      }
      Received r;
      try {
        formsim::coordinator_process::from_wire(s, r.report, r.beacon);
      } catch (const formsim::coordinator_process::ProtocolError& e) {
        ++unusable_;
        note(std::string("warning: unusable state from ") + mb->pid.str() + ": " + e.what());
        continue;
      }
      if (r.beacon.tick != s.header.tick + 1 || r.beacon.vehicle_id != mb->id) {
        ++unusable_;
        continue;
      }
      if (!reports_[s.header.tick].emplace(mb->id, std::move(r)).second) ++duplicate_ticks_;
    }
  }

  void poll_presence(std::int64_t k) {
    presence_.poll();
    const auto now = Clock::now();
    for (const m::ParticipantStatus& s : presence_.last_polled()) {
      Member* mb = member(s.participant_id);
      if (mb == nullptr || s.header.instance_nonce != mb->nonce) continue;
      liveness_.heard(mb->pid, now);
      if (mb->active && s.state == m::ParticipantState::kFailed) mb->announced_failed = true;
    }
    // Declared at the first tick whose state it did not send, never at one it did (its state of
    // tick k may have arrived before or after its status: arrival order must not pick the tick).
    auto it = reports_.find(k);
    for (Member& mb : members_) {
      if (mb.active && mb.announced_failed && (it == reports_.end() || it->second.count(mb.id) == 0))
        declare_lost(mb, k, "announced that it failed");
    }
  }

  void declare_lost(Member& mb, std::int64_t k, const std::string& why) {
    mb.active = false;
    const auto now = Clock::now();
    const double wall = m::wall_clock_s();
    const auto last = liveness_.last_heard(mb.pid);
    const double silent = last ? Seconds(now - *last).count() : 0.0;
    // Losses seen while waiting for tick -1 are handed to the coordinator at tick 0.
    const std::int64_t at = std::max<std::int64_t>(k, 0);
    losses_.push_back(Loss{mb.id, at, why, silent, wall - silent, wall});
    std::fprintf(stderr,
                 "formsim-coordinator: decision at tick %lld: %s lost, %s; last heard at wall clock %.6f, declared at "
                 "%.6f (%.3f s later); the formation continues without it\n",
                 static_cast<long long>(at), mb.pid.c_str(), why.c_str(), wall - silent, wall, silent);
  }

  // A decision as it is taken (the launcher shows it, also with -q); a loss has its own line above.
  static void print_decision(const sim::DecisionValue& d) {
    const auto kind = static_cast<formsim::coordinator::DecisionKind>(d.kind);
    if (kind == formsim::coordinator::DecisionKind::kVehicleLost) return;
    const std::string who = d.vehicle_id != 0 ? ", vehicle " + std::to_string(d.vehicle_id) : "";  // 0: the formation
    std::fprintf(stderr, "formsim-coordinator: decision at tick %lld: %s%s%s%s\n", static_cast<long long>(d.tick),
                 formsim::coordinator::to_string(kind), who.c_str(), d.reason.empty() ? "" : ": ", d.reason.c_str());
  }

  // Ticks this process ran live (not replayed from the journal).
  std::int64_t live_ticks() const { return ticks_done_ - std::max<std::int64_t>(took_over_at_, 0); }

  void finish() {
    if (node_) node_->finish();
    heartbeat_->set_state(m::ParticipantState::kDone);
    targets_.wait_for_acknowledgments(std::chrono::seconds(1));
    // Wait (briefly) for the vehicles to say DONE, so none of them waits on a departed reader.
    presence_.wait_until(
        [&] {
          for (const Member& mb : members_) {
            if (!mb.active) continue;
            const m::ParticipantStatus* s = presence_.find(mb.pid);
            if (s != nullptr && s->state != m::ParticipantState::kDone && s->state != m::ParticipantState::kFailed) return false;
          }
          return true;
        },
        std::chrono::seconds(5));
    const double tps = loop_wall_s_ > 0 ? static_cast<double>(live_ticks()) / loop_wall_s_ : 0.0;
    note("done: " + std::to_string(ticks_done_) + " ticks in " + fixed(loop_wall_s_) + " s (" + fixed(tps) + " ticks/s)" +
         (losses_.empty() ? "" : ", " + std::to_string(losses_.size()) + " vehicle(s) lost"));
    write_stats("");
    heartbeat_->stop();
  }

  // Tells every vehicle (also those still waiting to start) that there is no run.
  void abort_run() {
    heartbeat_->set_state(m::ParticipantState::kFailed);
    if (node_) node_->finish();
    m::RunControl rc;
    if (run_control_) {
      rc = *run_control_;
    } else {
      rc.header.source_id = m::Id(m::kCoordinatorId);
      rc.header.instance_nonce = presence_.instance_nonce();
      rc.run_id = run_id_;
      rc.end_tick = sc_.ticks() - 1;
      rc.tick_period_ns = std::llround(sc_.step_s * 1e9);
      rc.scenario_digest = digest_;
    }
    rc.command = m::RunCommand::kAbort;
    control_.write(rc);
    control_.wait_for_acknowledgments(std::chrono::seconds(1));
  }

  void write_stats(const std::string& error) const {
    nlohmann::json j;
    j["participant"] = std::string(m::kCoordinatorId);
    j["vendor"] = c_.dds;
    j["vehicle_vendors"] = vendors_;
    j["process_id"] = ::getpid();
    j["instance_nonce"] = presence_.instance_nonce();
    j["domain"] = c_.domain;
    j["run_id"] = run_id_.str();
    j["ticks"] = ticks_done_;
    j["loop_wall_s"] = loop_wall_s_;  // from took_over_at_tick on, if this process took the run over
    j["loop_counters"] = counters_.json();  // CPU and context switches of the loop
    j["took_over_at_tick"] = took_over_at_;
    j["ticks_per_s"] = loop_wall_s_ > 0 ? static_cast<double>(live_ticks()) / loop_wall_s_ : 0.0;
    j["wait_for_states_mean_s"] = ticks_done_ > 0 ? wait_total_s_ / static_cast<double>(ticks_done_) : 0.0;
    j["wait_for_states_max_s"] = wait_max_s_;
    j["heartbeat_max_gap_s"] = heartbeat_->max_gap_s();
    j["loss_timeout_s"] = c_.loss_timeout_s;
    j["heartbeat_period_s"] = c_.heartbeat_period_s;
    nlohmann::json silence = nlohmann::json::object();
    for (const Member& mb : members_) silence[mb.pid.str()] = mb.max_silence_s;
    j["max_silence_while_waiting_s"] = silence;
    nlohmann::json losses = nlohmann::json::array();
    for (const Loss& l : losses_)
      losses.push_back({{"vehicle", l.vehicle},
                        {"tick", l.tick},
                        {"reason", l.reason},
                        {"silent_s", l.silent_s},
                        {"last_heard_wall_s", l.last_heard_wall_s},
                        {"declared_wall_s", l.declared_wall_s}});
    j["losses"] = losses;
    j["decisions"] = decisions_;
    j["readers"] = {{"vehicle_state", formsim::process::reader_stats_json(states_.stats())},
                    {"participant_status", formsim::process::reader_stats_json(presence_.reader().stats())}};
    j["dropped"] = {{"from_lost_vehicle", from_lost_}, {"duplicate_tick", duplicate_ticks_}, {"unusable", unusable_}};
    if (c_.realtime) {
      std::vector<double> l = lateness_s_;
      std::sort(l.begin(), l.end());
      double mean = 0.0;
      for (double x : l) mean += x;
      mean = l.empty() ? 0.0 : mean / static_cast<double>(l.size());
      j["realtime"] = {{"speed", c_.speed},
                       {"tick_lateness_mean_ms", 1e3 * mean},
                       {"tick_lateness_p99_ms", l.empty() ? 0.0 : 1e3 * l[static_cast<std::size_t>(0.99 * static_cast<double>(l.size() - 1))]},
                       {"tick_lateness_max_ms", l.empty() ? 0.0 : 1e3 * l.back()}};
      if (!l.empty() && !c_.quiet)
        std::fprintf(stderr, "formsim-coordinator: real time x%g: tick jitter (lateness of the targets) mean %.3f ms, p99 %.3f ms, max %.3f ms\n",
                     c_.speed, 1e3 * mean, 1e3 * l[static_cast<std::size_t>(0.99 * static_cast<double>(l.size() - 1))], 1e3 * l.back());
    }
    j["error"] = error;
    formsim::process::write_stats_file(c_.out, "coordinator", j, "formsim-coordinator");
  }

  const Config& c_;
  const sim::Scenario& sc_;
  std::uint64_t digest_;
  std::optional<sim::JournalContents> resume_;  // until replayed
  m::Participant participant_;
  m::Presence presence_;
  m::Writer<m::GroupTargets> targets_;
  m::Writer<m::RunControl> control_;
  m::Reader<m::VehicleState> states_;
  m::WaitSet waitset_;
  std::optional<m::Heartbeat> heartbeat_;
  std::optional<sim::CoordinatorNode> node_;
  std::vector<Member> members_;
  std::vector<std::string> vendors_;
  m::Liveness liveness_;
  m::Id run_id_;
  std::optional<m::RunControl> run_control_;
  std::optional<sim::JournalWriter> journal_;
  std::optional<sim::JournalLock> journal_lock_;
  std::vector<sim::LossNote> loss_notes_;
  sim::ByteWriter record_bytes_;
  m::ReaderFilter self_check_;
  m::GroupTargets g_;
  std::vector<m::VehicleState> scratch_;
  std::map<std::int64_t, std::map<sim::VehicleId, Received>> reports_;
  std::vector<Loss> losses_;
  nlohmann::json decisions_ = nlohmann::json::array();
  std::vector<double> lateness_s_;
  Clock::time_point loop_start_{};
  Clock::time_point last_presence_poll_{};
  Clock::time_point last_loss_check_{};
  std::int64_t ticks_done_ = 0;
  std::int64_t took_over_at_ = -1;  // the first tick this process ran after taking the run over
  double loop_wall_s_ = 0.0;
  formsim::process::LoopCounters counters_;
  double wait_total_s_ = 0.0;
  double wait_max_s_ = 0.0;
  std::uint64_t from_lost_ = 0;
  std::uint64_t duplicate_ticks_ = 0;
  std::uint64_t unusable_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  Config c;
  const std::string program = "formsim-coordinator";
  CLI::App app{"formsim-coordinator: the group coordinator of a formation (relative attitude from the LOS beacons, "
               "strategy, targets, decisions of the scenario's [coordinator]) and the time master of the lockstep, as its "
               "own process over DDS. Usually started by `formsim run SCENARIO`."};
  formsim::process::add_process_options(app, c, program, "telemetry/coordinator.csv, stats/coordinator.json");
  app.add_option("--startup-timeout", c.startup_timeout_s,
                 "Seconds to wait for every vehicle to be ready; then exit 1 naming the missing ones")
      ->check(formsim::cli::positive_finite())->capture_default_str();
  app.add_option("--loss-timeout", c.loss_timeout_s,
                 "Declare a vehicle lost when it has been silent this long while the coordinator waits for it [s] "
                 "(docs/LOCKSTEP.md)")
      ->check(formsim::cli::positive_finite())->capture_default_str();
  app.add_option("--tick-timeout", c.tick_timeout_s, "Give up when live vehicles send no state of a tick for this long [s]")
      ->check(formsim::cli::positive_finite())->capture_default_str();
  app.add_option("--restart-grace", c.restart_grace_s,
                 "Hold the lockstep this much longer than the loss timeout for a silent vehicle, so that one restarted "
                 "from its journal rejoins instead of being declared lost [s] (docs/LOCKSTEP.md \"Faults\")")
      ->check(formsim::cli::positive_finite(true))->capture_default_str();
  app.add_flag("--realtime", c.realtime, "Pace the ticks to the wall clock (the telemetry is the same) and report tick jitter");
  app.add_option("--speed", c.speed, "With --realtime: simulated seconds per wall-clock second")->check(formsim::cli::positive_finite())
      ->capture_default_str();
  app.add_flag("--progress", c.progress, "Print 'progress <done> <ticks>' lines on stdout");
  app.add_option("--progress-every", c.progress_every, "With --progress: a line every N ticks (default: every 1 % of the run)")
      ->transform(formsim::cli::decimal_range(1, 1000000000LL));
  app.add_flag("--standby", c.standby,
               "Hot standby: stay silent on the domain, watch the active coordinator and take the run over from "
               "OUT/journal/coordinator.bin when it has been silent for the loss timeout (docs/LOCKSTEP.md \"Faults\")");
  app.add_flag("-q,--quiet", c.quiet, "Print errors and decisions only");
  app.footer("Example: see formsim-vehicle --help; `formsim run SCENARIO` starts all of them for you.\n"
             "Exit status: 0 done (also after losing vehicles), 1 run failed, 2 bad input.");
  if (const std::optional<int> code = formsim::process::parse_command_line(app, argc, argv, program)) return *code;
  m::install_stop_signals();
  const std::optional<sim::Scenario> sc = formsim::process::load_run_scenario(c, program);
  const std::string identity(c.standby ? m::kStandbyCoordinatorIdentity : m::kCoordinatorId);
  if (!sc || !formsim::process::load_security(c, identity, program) ||
      !formsim::process::create_output_dirs(c, program))
    return kExitBadInput;
  // The first coordinator on --out owns its outputs; a second one leaves before it could race the first
  // for the run (and then write over its telemetry and stats). A standby claims them when it takes over.
  if (!c.standby) {
    if (const long holder = formsim::cli::claim_output(c.out, std::string(m::kCoordinatorId)); holder != 0) {
      std::cerr << program << ": another coordinator (process " << holder << ") writes the outputs in " << c.out
                << "; give this one another --out\n";
      return kExitBadInput;
    }
  }
  try {
    std::optional<sim::JournalContents> resume;
    std::optional<sim::JournalLock> lock;  // held while this process is the active coordinator of a run
    if (c.standby) {
      formsim::coordinator_process::StandbyOptions so;
      so.vendor = c.dds;
      so.domain = c.domain;
      so.dds_config = c.dds_config;
      so.journal = sim::coordinator_journal_path(c.out);
      so.scenario_digest = m::scenario_digest(sim::sha256_hex_of_file(c.scenario), sc->seed);
      so.startup_timeout_s = c.startup_timeout_s;
      so.quiet = c.quiet;
      so.security = c.security_files;
      if (const std::optional<int> code = formsim::coordinator_process::stand_by(so, lock)) return *code;
      // The journal's lock is free, but the process that held it may still be ending (a coordinator that
      // completed the run releases the lock before its process exits): wait until it frees its outputs.
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(c.startup_timeout_s);
      for (long holder; (holder = formsim::cli::claim_output(c.out, std::string(m::kCoordinatorId))) != 0;) {
        if (std::chrono::steady_clock::now() > give_up) {
          std::cerr << program << ": cannot take over: process " << holder << " still owns the coordinator's outputs in "
                    << c.out << " after " << c.startup_timeout_s << " s\n";
          return kExitFailed;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      resume = sim::read_journal(so.journal);  // read now: the active coordinator is gone
      // Tick -1 and every tick journalled: the run is complete (a kill between the last record and its
      // publication would leave the vehicles waiting; they stop after their coordinator timeout).
      if (resume->records.size() >= static_cast<std::size_t>(sc->ticks()) + 1) {
        if (!c.quiet) std::cerr << program << ": the active coordinator completed the run; the standby stops\n";
        return 0;
      }
    }
    CoordinatorProcess p(c, *sc, std::move(resume));
    return p.run();
  } catch (const Failure& f) {
    std::cerr << program << ": error: " << f.message << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitFailed;
  }
}
