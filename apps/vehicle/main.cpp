// formsim-vehicle: one spacecraft of a formation as its own process, in lockstep with the
// coordinator over DDS (docs/LOCKSTEP.md). A thin adapter: every tick it converts the
// coordinator's GroupTargets into sim::VehicleTickInput, calls sim::VehicleNode::tick (dynamics,
// sensors incl. the focal-plane detector, estimator, controller, telemetry row) and publishes the
// result. No model logic here.
//
// Reads:  formsim/group_targets      coordinator, one per tick k-1: this vehicle's target and the
//                                    other vehicles' beacons of tick k (the only input of tick k)
//         formsim/run_control        coordinator: START with the roster, STOP, ABORT
//         formsim/participant_status every process: the coordinator's heartbeat
// Writes: formsim/vehicle_state      one per tick k: estimate, wheels, health, LOS of tick k, own
//                                    beacon at k+1 (tick -1: only the beacon of tick 0)
//         formsim/participant_status own state (starting, ready, running, done, failed) + heartbeat
//         formsim/truth_telemetry    truth at each tick, only while some reader is matched
// Files:  OUT/telemetry/vehicle-<id>.csv, OUT/stats/vehicle-<id>.json
//
// Exit status: 0 run complete; 1 run failed (DDS, coordinator lost or aborted, timeout); 2 bad
// input (options, scenario); 3 another process already is this vehicle in the run; 4 the
// coordinator dropped this vehicle from the formation; 128+N stopped by signal N.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/cli/cli.hpp"
#include "apps/process/process_cli.hpp"
#include "apps/vehicle/convert.hpp"
#include "messaging/lockstep.hpp"
#include "messaging/participant.hpp"
#include "messaging/presence.hpp"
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
  long long id = -1;
  double startup_timeout_s = 30.0;
  double coordinator_timeout_s = 2.0;
  double tick_timeout_s = 60.0;
  bool quiet = false;
  bool resume = false;  // --resume: go on from OUT/journal/vehicle-<id>.bin (a restart after a crash)
};

// Exit codes beyond formsim::process's 1 (failed) and 2 (bad input); see the header.
constexpr int kExitDuplicate = 3;
constexpr int kExitDropped = 4;

class VehicleProcess {
 public:
  VehicleProcess(const Config& c, const sim::Scenario& sc)
      : c_(c),
        sc_(sc),
        me_(static_cast<sim::VehicleId>(c.id)),
        digest_(digest(c, sc)),
        my_id_(m::vehicle_participant_id(me_)),
        resume_(load_resume(c, me_, digest_)),
        node_(sc, me_),  // its telemetry file is opened once the run has admitted this process (loop())
        participant_(m::Participant::create(*m::parse_vendor(c.dds), c.domain, options())),
        presence_(participant_, my_id_, m::ParticipantRole::kVehicle,
                  resume_ ? sim::decode_identity(resume_->header).instance_nonce : 0),
        states_(participant_.make_writer<m::VehicleState>()),
        truth_(participant_.make_writer<m::TruthTelemetry>()),
        targets_(participant_.make_reader<m::GroupTargets>(reader_options())),
        control_(participant_.make_reader<m::RunControl>()) {
    presence_.set_scenario_digest(digest_);
    waitset_.attach(targets_);
    waitset_.attach(control_);
    waitset_.attach(presence_.reader());
    heartbeat_.emplace(presence_, to_ns(c.heartbeat_period_s));
  }

  int run() {
    return formsim::process::run_guarded(
        [this] {
          start();
          loop();
          finish();
          return 0;
        },
        [this](const Failure& f) { return fail(f); });
  }

 private:
  // Announces FAILED, closes the telemetry, writes the stats, returns the exit code.
  int fail(const Failure& f) {
    heartbeat_->set_state(m::ParticipantState::kFailed);
    std::cerr << "formsim-vehicle " << me_ << ": error: " << f.message << "\n";
    node_.finish();
    // A refused duplicate shares the run's output folder: it must not overwrite the stats of the
    // process it duplicates (its reason is on stderr).
    if (f.code != kExitDuplicate) write_stats(f.message);
    heartbeat_->stop();
    if (f.code == kExitDuplicate) tell_the_run_before_leaving();
    return f.code;
  }
  // A duplicate learns it is one from the run's START (transient-local), possibly before the run's
  // processes have matched its status writer: without waiting it could leave unseen, and the run
  // would never count its claim (duplicate_id). So: until every process of the roster reads our
  // status (≤ 2 s), then until they acknowledged it (≤ 1 s).
  void tell_the_run_before_leaving() {
    const auto until = Clock::now() + std::chrono::seconds(2);
    while (static_cast<std::size_t>(presence_.writer().matched_readers()) < refusing_roster_size_ && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    presence_.writer().wait_for_acknowledgments(std::chrono::seconds(1));
  }
  m::ParticipantOptions options() const {
    m::ParticipantOptions o;
    o.name = m::vehicle_participant_id(static_cast<sim::VehicleId>(c_.id)).str();
    o.config_dir = c_.dds_config;
    o.replaces_crashed = c_.resume;
    o.security = c_.security_files;
    return o;
  }
  m::ReaderOptions reader_options() const {
    m::ReaderOptions o;
    for (sim::VehicleId v : sc_.vehicle_ids()) o.filter.known_ids.push_back(m::vehicle_participant_id(v));
    return o;
  }
  // The journal of the crashed instance this process replaces, if --resume and it has one.
  static std::optional<sim::JournalContents> load_resume(const Config& c, sim::VehicleId id, std::uint64_t digest) {
    const std::string path = sim::vehicle_journal_path(c.out, id);
    if (!c.resume || !fs::exists(path)) return std::nullopt;
    sim::JournalContents j = sim::read_journal(path);
    const sim::JournalIdentity who = sim::decode_identity(j.header);
    if (j.kind != sim::JournalKind::kVehicle || who.participant != m::vehicle_participant_id(id).str() || who.scenario_digest != digest)
      throw Failure{kExitBadInput, path + " is the journal of " + who.participant + " of another scenario or seed: cannot resume"};
    return j;
  }
  static std::uint64_t digest(const Config& c, const sim::Scenario& sc) {
    return m::scenario_digest(sim::sha256_hex_of_file(c.scenario), sc.seed);
  }

  void note(const std::string& what) const {
    if (!c_.quiet) std::cerr << "formsim-vehicle " << me_ << ": " << what << "\n";
  }

  // The coordinator's liveness: its status heartbeats and its GroupTargets samples.
  void poll_presence() {
    presence_.poll();
    if (const m::ParticipantStatus* s = presence_.find(m::Id(m::kCoordinatorId))) {
      if (admitted_ && s->header.instance_nonce != coordinator_nonce_) return;
      if (s->heartbeat != coordinator_heartbeat_) {
        coordinator_heartbeat_ = s->heartbeat;
        liveness_.heard(m::Id(m::kCoordinatorId), Clock::now());
      }
    }
  }

  // ---- start-up: match, READY, wait for RunControl{start} naming this process ----
  void start() {
    const auto deadline = Clock::now() + to_ns(c_.startup_timeout_s);
    note("on DDS domain " + std::to_string(c_.domain) + " (" + c_.dds + "), waiting for the coordinator");
    bool ready = false;
    std::vector<m::RunControl> got;
    for (;;) {
      formsim::process::throw_if_stopped();
      if (!ready && states_.matched_readers() >= 1 && targets_.matched_writers() >= 1 && control_.matched_writers() >= 1) {
        ready = true;
        heartbeat_->set_state(m::ParticipantState::kReady);
      }
      poll_presence();
      got.clear();
      control_.take(got);
      for (const m::RunControl& rc : got) {
        if (rc.command != m::RunCommand::kStart) {
          if (rc.command == m::RunCommand::kAbort && rc.scenario_digest == digest_)
            throw Failure{kExitFailed, "the coordinator aborted the run before it started (see its error)"};
          continue;
        }
        if (accept_start(rc) && ready) return;
      }
      if (run_control_ && ready) return;
      if (Clock::now() >= deadline) {
        const m::ParticipantStatus* co = presence_.find(m::Id(m::kCoordinatorId));
        std::string why = co == nullptr ? "no coordinator appeared"
                                        : "the coordinator is " + std::string(m::to_string(co->state)) + " but did not start the run";
        throw Failure{kExitFailed, "start-up timed out after " + std::to_string(c_.startup_timeout_s) + " s on DDS domain " +
                                       std::to_string(c_.domain) + ": " + why + " (matched: vehicle_state " +
                                       std::to_string(states_.matched_readers()) + " readers, group_targets " +
                                       std::to_string(targets_.matched_writers()) + " writers; start formsim-coordinator "
                                       "with the same --scenario and --domain, see --startup-timeout)"};
      }
      wait_any(std::chrono::milliseconds(20));
    }
  }

  // Returns at the next notification of any reader (data, matches) or after `timeout`.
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

  // True when `rc` admits this process; throws when it admits another process as this vehicle.
  bool accept_start(const m::RunControl& rc) {
    if (run_control_) return true;  // the first start wins; later ones come from nobody we know
    if (rc.scenario_digest != digest_)
      throw Failure{kExitBadInput, "the coordinator runs another scenario or seed (digest " + std::to_string(rc.scenario_digest) +
                                       ", this process " + std::to_string(digest_) +
                                       "): start every process with the same --scenario and --seed"};
    const m::RosterEntry* mine = nullptr;
    for (const m::RosterEntry& e : rc.roster)
      if (e.participant_id == my_id_) mine = &e;
    if (mine == nullptr) throw Failure{kExitFailed, "run '" + rc.run_id.str() + "' started without " + my_id_.str()};
    if (mine->instance_nonce != presence_.instance_nonce()) {
      refusing_roster_size_ = rc.roster.size() + 1;  // + this process's own status reader
      throw Failure{kExitDuplicate, my_id_.str() + " is already in run '" + rc.run_id.str() + "' as process " +
                                        std::to_string(mine->process_id) + " (" + mine->vendor.str() +
                                        "): this process is a duplicate; stop it or give it another --id"};
    }
    run_control_ = rc;
    coordinator_nonce_ = rc.header.instance_nonce;
    admitted_ = true;
    m::ReaderFilter f = targets_.filter();
    for (const m::RosterEntry& e : rc.roster) f.instances.push_back(m::AdmittedInstance{e.participant_id, e.instance_nonce});
    f.admitted_only = true;
    targets_.set_filter(f);
    m::ReaderFilter cf;
    cf.instances = {m::AdmittedInstance{m::Id(m::kCoordinatorId), coordinator_nonce_}};
    cf.admitted_only = true;
    control_.set_filter(cf);
    m::ReaderFilter sf;  // status: anyone may announce, but not as an admitted id with another nonce
    sf.instances = f.instances;
    presence_.reader().set_filter(sf);
    liveness_.heard(m::Id(m::kCoordinatorId), Clock::now());
    return true;
  }

  // ---- the tick loop ----
  void loop() {
    const m::RunControl& rc = *run_control_;
    if (const long holder = formsim::cli::claim_output(c_.out, my_id_.str()); holder != 0)
      throw Failure{kExitFailed, "another process (" + std::to_string(holder) + ") writes the outputs of " + my_id_.str() +
                                     " in " + c_.out + "; give this one another --out"};
    node_.open_telemetry(sim::vehicle_telemetry_path(c_.out, me_));
    heartbeat_->set_state(m::ParticipantState::kRunning);
    note("run '" + rc.run_id.str() + "' started: ticks " + std::to_string(rc.start_tick) + ".." + std::to_string(rc.end_tick));
    m::VehicleState s;
    const std::int64_t first = resume_journal(s);
    const auto loop_start = Clock::now();
    counters_.start();
    sim::VehicleTickInput in;
    for (std::int64_t k = first; k <= rc.end_tick; ++k) {
      const m::GroupTargets& g = wait_targets(k - 1);
      bool in_formation = false;
      try {
        in_formation = formsim::vehicle_process::from_wire(g, me_, k, in);
      } catch (const formsim::vehicle_process::ProtocolError& e) {
        throw Failure{kExitFailed, std::string("protocol error at tick ") + std::to_string(k) + ": " + e.what()};
      }
      if (!in_formation) {
        mode_ = m::VehicleMode::kSafe;
        throw Failure{kExitDropped, "the coordinator dropped " + my_id_.str() + " from the formation at tick " +
                                        std::to_string(k - 1) + " (declared lost); stopping"};
      }
      journal_->append(journal_bytes(in));  // before the state of tick k leaves (sim/journal.hpp)
      sim::VehicleTickOutput out;
      try {
        out = node_.tick(k, in);
      } catch (const std::invalid_argument& e) {
        throw Failure{kExitFailed, std::string("tick ") + std::to_string(k) + ": " + e.what()};
      }
      formsim::vehicle_process::to_wire(out, s);
      publish(s, k);
      if (truth_.matched_readers() > 0) {
        m::TruthTelemetry t;
        formsim::vehicle_process::truth(node_.plant().truth(), me_, t);
        t.header.tick = k + 1;
        t.header.source_id = my_id_;
        t.header.instance_nonce = presence_.instance_nonce();
        truth_.write(t);
      }
      heartbeat_->set_tick(k);
      pending_.erase(pending_.begin(), pending_.upper_bound(k - 1));
      ticks_ = k - rc.start_tick + 1;
    }
    loop_wall_s_ = Seconds(Clock::now() - loop_start).count();
    counters_.stop();
  }

  // Publishes the state the coordinator waits for first and returns the first live tick: after a
  // crash, the node replays its journal (rewriting its telemetry rows) and sends the state of the
  // last journalled tick again; otherwise tick -1, only the beacon of tick 0.
  std::int64_t resume_journal(m::VehicleState& s) {
    const std::string path = sim::vehicle_journal_path(c_.out, me_);
    const std::string run_id = run_control_->run_id.str();
    const std::vector<std::uint8_t> run_bytes(run_id.begin(), run_id.end());
    if (resume_ && sim::decode_identity(resume_->header).extra != run_bytes) {
      note("the journal " + path + " is of an earlier run: starting afresh");
      resume_.reset();
    }
    if (resume_) {
      const auto t0 = Clock::now();
      const sim::VehicleReplay r = sim::replay(node_, *resume_);
      journal_.emplace(sim::JournalWriter::append_to(path, resume_->valid_size));
      if (r.last_tick >= 0) {
        formsim::vehicle_process::to_wire(r.last_output, s);
        publish(s, r.last_tick);
      } else {
        formsim::vehicle_process::initial_state(node_.initial_beacon(), s);
        publish(s, -1);
      }
      std::cerr << "formsim-vehicle " << me_ << ": resumed at tick " << r.last_tick + 1 << " (replayed "
                << resume_->records.size() << " ticks of the journal in " << Seconds(Clock::now() - t0).count() << " s)\n";
      resume_.reset();
      return r.last_tick + 1;
    }
    sim::JournalIdentity who;
    who.instance_nonce = presence_.instance_nonce();
    who.scenario_digest = digest_;
    who.participant = my_id_.str();
    who.extra = run_bytes;  // the run it belongs to
    fs::create_directories(fs::path(path).parent_path());
    journal_.emplace(sim::JournalWriter::create(path, sim::JournalKind::kVehicle, sim::encode(who)));
    formsim::vehicle_process::initial_state(node_.initial_beacon(), s);
    publish(s, -1);
    return run_control_->start_tick;
  }
  const std::vector<std::uint8_t>& journal_bytes(const sim::VehicleTickInput& in) {
    journal_scratch_.clear();
    sim::encode(journal_scratch_, in);
    return journal_scratch_.bytes();
  }

  void publish(m::VehicleState& s, std::int64_t tick) {
    s.header = m::SampleHeader{};
    s.header.tick = tick;
    s.header.source_id = my_id_;
    s.header.instance_nonce = presence_.instance_nonce();
    s.mode = mode_;
    // A sample the coordinator would reject would stall the run: refuse to send it (a bug).
    if (const m::RejectReason r = m::validate(s, self_check_); r != m::RejectReason::kNone)
      throw Failure{kExitFailed, "internal error: the state of tick " + std::to_string(tick) + " would be rejected (" +
                                     std::string(m::to_string(r)) + ")"};
    if (!states_.write(s)) throw Failure{kExitFailed, "DDS refused to write the state of tick " + std::to_string(tick)};
  }

  // Waits for the coordinator's GroupTargets of `tick` (samples of later ticks are kept).
  const m::GroupTargets& wait_targets(std::int64_t tick) {
    targets_.set_tick_window(tick, tick + 2);
    const auto start = Clock::now();
    auto have = [&] { return pending_.count(tick) != 0; };
    auto poll = [&] {
      scratch_.clear();
      targets_.take(scratch_);
      const auto now = Clock::now();
      for (const m::GroupTargets& g : scratch_) {
        liveness_.heard(m::Id(m::kCoordinatorId), now);
        if (!pending_.emplace(g.header.tick, g).second) ++duplicate_ticks_;
      }
      return have();
    };
    while (!poll()) {
      formsim::process::throw_if_stopped();
      const auto now = Clock::now();
      if (now - last_housekeeping_ >= std::chrono::milliseconds(10)) {  // not on every wake-up: cheap hot path
        last_housekeeping_ = now;
        control_messages();
        poll_presence();
      }
      const double silent = liveness_.silent_s(m::Id(m::kCoordinatorId), now);
      if (silent > c_.coordinator_timeout_s)
        throw Failure{kExitFailed, "lost the coordinator: silent for " + std::to_string(silent) +
                                       " s while this vehicle waited for its targets of tick " + std::to_string(tick) +
                                       " (see --coordinator-timeout)"};
      if (Seconds(now - start).count() > c_.tick_timeout_s)
        throw Failure{kExitFailed, "no targets of tick " + std::to_string(tick) + " within " +
                                       std::to_string(c_.tick_timeout_s) + " s although the coordinator is alive (see --tick-timeout)"};
      waitset_.wait_until(poll, std::chrono::milliseconds(20));
      if (have()) break;
    }
    const double waited = Seconds(Clock::now() - start).count();
    wait_total_s_ += waited;
    wait_max_s_ = std::max(wait_max_s_, waited);
    return pending_.at(tick);
  }

  void control_messages() {
    control_scratch_.clear();
    control_.take(control_scratch_);
    for (const m::RunControl& rc : control_scratch_) {
      if (rc.command == m::RunCommand::kAbort || rc.command == m::RunCommand::kStop)
        throw Failure{kExitFailed, "the coordinator " + std::string(rc.command == m::RunCommand::kAbort ? "aborted" : "stopped") +
                                       " the run"};
    }
  }

  void finish() {
    node_.finish();
    heartbeat_->set_state(m::ParticipantState::kDone);
    states_.wait_for_acknowledgments(std::chrono::seconds(2));
    // Leave after the coordinator is done (or gone), so that no writer waits on a departed reader.
    presence_.wait_until(
        [&] {
          const m::ParticipantStatus* s = presence_.find(m::Id(m::kCoordinatorId));
          return s == nullptr || s->state == m::ParticipantState::kDone || s->state == m::ParticipantState::kFailed;
        },
        std::chrono::seconds(3));
    note("done: " + std::to_string(ticks_) + " ticks in " + std::to_string(loop_wall_s_) + " s");
    write_stats("");
    heartbeat_->stop();
  }

  void write_stats(const std::string& error) const {
    nlohmann::json j;
    j["participant"] = my_id_.str();
    j["vendor"] = c_.dds;
    j["process_id"] = ::getpid();
    j["instance_nonce"] = presence_.instance_nonce();
    j["domain"] = c_.domain;
    j["ticks"] = ticks_;
    j["loop_wall_s"] = loop_wall_s_;
    j["loop_counters"] = counters_.json();  // CPU and context switches of the loop
    j["wait_for_targets_mean_s"] = ticks_ > 0 ? wait_total_s_ / static_cast<double>(ticks_) : 0.0;
    j["wait_for_targets_max_s"] = wait_max_s_;
    j["heartbeat_max_gap_s"] = heartbeat_->max_gap_s();
    j["readers"] = {{"group_targets", formsim::process::reader_stats_json(targets_.stats())},
                    {"run_control", formsim::process::reader_stats_json(control_.stats())},
                    {"participant_status", formsim::process::reader_stats_json(presence_.reader().stats())}};
    j["dropped"] = {{"duplicate_tick", duplicate_ticks_}};
    j["error"] = error;
    formsim::process::write_stats_file(c_.out, my_id_.str(), j, "formsim-vehicle " + std::to_string(me_));
  }

  const Config& c_;
  const sim::Scenario& sc_;
  sim::VehicleId me_;
  std::uint64_t digest_;
  m::Id my_id_;
  std::optional<sim::JournalContents> resume_;  // until replayed
  sim::VehicleNode node_;
  m::Participant participant_;
  m::Presence presence_;
  m::Writer<m::VehicleState> states_;
  m::Writer<m::TruthTelemetry> truth_;
  m::Reader<m::GroupTargets> targets_;
  m::Reader<m::RunControl> control_;
  m::WaitSet waitset_;
  std::optional<m::Heartbeat> heartbeat_;
  m::Liveness liveness_;
  m::ReaderFilter self_check_;
  std::optional<m::RunControl> run_control_;
  std::optional<sim::JournalWriter> journal_;
  sim::ByteWriter journal_scratch_;
  bool admitted_ = false;
  std::uint64_t coordinator_nonce_ = 0;
  std::uint64_t coordinator_heartbeat_ = 0;
  m::VehicleMode mode_ = m::VehicleMode::kPointing;
  std::map<std::int64_t, m::GroupTargets> pending_;
  std::vector<m::GroupTargets> scratch_;
  std::vector<m::RunControl> control_scratch_;
  std::uint64_t duplicate_ticks_ = 0;
  std::size_t refusing_roster_size_ = 0;  // status readers to wait for when refused as a duplicate
  Clock::time_point last_housekeeping_{};
  std::int64_t ticks_ = 0;
  double loop_wall_s_ = 0.0;
  formsim::process::LoopCounters counters_;
  double wait_total_s_ = 0.0;
  double wait_max_s_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  Config c;
  const std::string program = "formsim-vehicle";
  CLI::App app{"formsim-vehicle: one spacecraft of a formation (dynamics, sensors, estimator, controller of its "
               "[[vehicle]] table) as its own process, in lockstep with formsim-coordinator over DDS. Usually started "
               "by `formsim run SCENARIO`; start one per vehicle by hand to spread a formation over machines or vendors."};
  formsim::process::add_process_options(app, c, program, "telemetry/vehicle-<id>.csv, stats/vehicle-<id>.json");
  app.add_option("--id", c.id, "Vehicle id: the `id` of one [[vehicle]] table of the scenario")->required()
      ->transform(formsim::cli::decimal_range(1, 4294967295LL));
  app.add_option("--startup-timeout", c.startup_timeout_s, "Seconds to wait for the coordinator to start the run")
      ->check(formsim::cli::positive_finite())->capture_default_str();
  app.add_option("--coordinator-timeout", c.coordinator_timeout_s,
                 "Give up when the coordinator has been silent this long during the run [s]")
      ->check(formsim::cli::positive_finite())->capture_default_str();
  app.add_option("--tick-timeout", c.tick_timeout_s, "Give up when one tick's targets take longer than this [s]")
      ->check(formsim::cli::positive_finite())->capture_default_str();
  app.add_flag("-q,--quiet", c.quiet, "Print errors only");
  app.add_flag("--resume", c.resume,
               "Restart after a crash: replay OUT/journal/vehicle-<id>.bin, rejoin the run as the same admitted process "
               "and go on from the last journalled tick (docs/LOCKSTEP.md \"Faults\"); without a journal, start normally");
  app.footer("Example (one terminal per process, any start order; the same --domain everywhere):\n"
             "  formsim-coordinator --scenario scenarios/formation-converse.toml --domain 7 --out out/conv\n"
             "  formsim-vehicle --id 1 --scenario scenarios/formation-converse.toml --domain 7 --out out/conv\n"
             "  formsim-vehicle --id 2 --scenario scenarios/formation-converse.toml --domain 7 --out out/conv --dds fastdds\n"
             "  formsim-vehicle --id 3 --scenario scenarios/formation-converse.toml --domain 7 --out out/conv\n"
             "Exit status: 0 done, 1 run failed, 2 bad input, 3 duplicate vehicle id, 4 dropped from the formation.");
  if (const std::optional<int> code = formsim::process::parse_command_line(app, argc, argv, program)) return *code;
  m::install_stop_signals();
  const std::optional<sim::Scenario> sc = formsim::process::load_run_scenario(c, program);
  if (!sc) return kExitBadInput;
  const auto ids = sc->vehicle_ids();
  if (std::find(ids.begin(), ids.end(), static_cast<sim::VehicleId>(c.id)) == ids.end()) {
    std::cerr << program << ": " << c.scenario << " has no vehicle " << c.id << " (its vehicles: "
              << formsim::process::vehicle_list(*sc) << ")\n";
    return kExitBadInput;
  }
  if (!formsim::process::load_security(c, m::vehicle_participant_id(static_cast<sim::VehicleId>(c.id)).str(), program) ||
      !formsim::process::create_output_dirs(c, program))
    return kExitBadInput;
  try {
    VehicleProcess p(c, *sc);
    return p.run();
  } catch (const Failure& f) {  // a journal that cannot be resumed
    std::cerr << program << " " << c.id << ": error: " << f.message << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << program << " " << c.id << ": error: " << e.what() << "\n";
    return kExitFailed;
  }
}
