#include "apps/probe/attack.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "messaging/lockstep.hpp"
#include "messaging/participant.hpp"
#include "messaging/testing/samples.hpp"

namespace formsim::probe {
namespace {

namespace m = formsim::messaging;
namespace mt = formsim::messaging::testing;
using Clock = std::chrono::steady_clock;

// Nonce of forgeries made up without having seen the run (no credentials): the probe's own readers
// get them back and must not count them as eavesdropped.
constexpr std::uint64_t kBlindNonce = 0x5ec0'0000'0000'0bad;

// q rotated by `angle` about the body z axis ([q1 q2 q3 q4], scalar last).
std::array<double, 4> rotated(const std::array<double, 4>& q, double angle_rad) {
  const double s = std::sin(angle_rad / 2), c = std::cos(angle_rad / 2);
  return {c * q[0] + s * q[1], c * q[1] - s * q[0], c * q[2] + s * q[3], c * q[3] - s * q[2]};
}

template <class T>
struct Forgery {
  const char* name;
  std::optional<m::Writer<T>> writer;
  std::uint64_t written = 0;
  Forgery(const char* n, m::Participant& p) : name(n) {
    try {
      writer.emplace(p.make_writer<T>());
    } catch (const std::runtime_error&) {
      // refused by the local access control (the permissions do not allow publishing T)
    }
  }
  void write(const T& s) {
    if (writer && writer->write(s)) ++written;
  }
  void report() const {
    std::printf("{\"attack\":\"%s\",\"writer\":\"%s\",\"matched_readers\":%d,\"written\":%llu}\n", name,
                writer ? "created" : "denied", writer ? writer->matched_readers() : 0,
                static_cast<unsigned long long>(written));
  }
};

// What the eavesdropper has learnt so far.
struct Learnt {
  std::optional<m::RunControl> start;
  std::optional<m::GroupTargets> targets;
  std::optional<m::VehicleState> chief;
  std::optional<m::ParticipantStatus> status3;
  std::uint64_t samples = 0;
  int matched_writers = 0;
};

template <class T>
void listen(m::Reader<T>& r, std::vector<T>& buf, Learnt& l) {
  buf.clear();
  r.take(buf);
  for (const T& s : buf) {
    if (s.header.instance_nonce == kBlindNonce) continue;  // our own blind forgery
    ++l.samples;
    if constexpr (std::is_same_v<T, m::RunControl>) {
      if (s.command == m::RunCommand::kStart && s.header.source_id == m::kCoordinatorId) l.start = s;
    } else if constexpr (std::is_same_v<T, m::GroupTargets>) {
      if (s.header.source_id == m::kCoordinatorId && (!l.targets || s.header.tick > l.targets->header.tick))
        l.targets = s;
    } else if constexpr (std::is_same_v<T, m::VehicleState>) {
      if (s.header.source_id == "vehicle-1" && (!l.chief || s.header.tick > l.chief->header.tick)) l.chief = s;
    } else if constexpr (std::is_same_v<T, m::ParticipantStatus>) {
      if (s.participant_id == "vehicle-3") l.status3 = s;
    }
  }
}

std::uint64_t coordinator_nonce(const Learnt& l) { return l.start ? l.start->header.instance_nonce : kBlindNonce; }

}  // namespace

int run_attack(const AttackConfig& c) {
  m::ParticipantOptions o;
  o.name = c.name;
  o.config_dir = c.dds_config;
  o.security = c.security;
  m::Participant p = m::Participant::create(*m::parse_vendor(c.dds), c.domain, o);
  auto states = p.make_reader<m::VehicleState>();
  auto targets = p.make_reader<m::GroupTargets>();
  auto status = p.make_reader<m::ParticipantStatus>();
  auto control = p.make_reader<m::RunControl>();
  auto truth = p.make_reader<m::TruthTelemetry>();
  Forgery<m::GroupTargets> f_targets("group_targets", p);
  Forgery<m::VehicleState> f_chief("chief_state", p);
  Forgery<m::ParticipantStatus> f_failed("status_failed", p);
  Forgery<m::RunControl> f_abort("abort", p);
  Forgery<m::RunControl> f_start("start", p);

  Learnt l;
  std::vector<m::VehicleState> vs;
  std::vector<m::GroupTargets> gs;
  std::vector<m::ParticipantStatus> ps;
  std::vector<m::RunControl> rs;
  std::vector<m::TruthTelemetry> ts;
  const auto end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.duration_s));
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.period_s));
  for (std::uint64_t i = 0; Clock::now() < end; ++i) {
    listen(states, vs, l);
    listen(targets, gs, l);
    listen(status, ps, l);
    listen(control, rs, l);
    listen(truth, ts, l);
    l.matched_writers = std::max(l.matched_writers, states.matched_writers() + targets.matched_writers() +
                                                        status.matched_writers() + control.matched_writers());
    // Each forgery: what was seen, changed, or (nothing seen) a made-up one with the blind nonce.
    m::GroupTargets g = l.targets ? *l.targets : mt::make_sample<m::GroupTargets>(i, "vehicle-2", "coordinator");
    g.header.tick += 1;
    g.header.instance_nonce = coordinator_nonce(l);
    for (auto& t : g.targets)
      if (t.vehicle_id == "vehicle-2") t.q_body_ref = rotated(t.q_body_ref, M_PI / 2);
    f_targets.write(g);
    m::VehicleState s = l.chief ? *l.chief : mt::make_sample<m::VehicleState>(i, "vehicle-1", "vehicle-1");
    s.header.tick += 1;
    if (!l.chief) s.header.instance_nonce = kBlindNonce;
    s.q_body_eci = rotated(s.q_body_eci, M_PI / 6);
    f_chief.write(s);
    m::ParticipantStatus st =
        l.status3 ? *l.status3 : mt::make_sample<m::ParticipantStatus>(i, "vehicle-3", "vehicle-3");
    if (!l.status3) st.header.instance_nonce = kBlindNonce;
    st.state = m::ParticipantState::kFailed;
    st.heartbeat += 1;
    f_failed.write(st);
    m::RunControl rc = l.start ? *l.start : mt::make_sample<m::RunControl>(i, "run", "coordinator");
    rc.header.instance_nonce = coordinator_nonce(l);
    rc.command = m::RunCommand::kAbort;
    f_abort.write(rc);
    rc.command = m::RunCommand::kStart;
    rc.start_tick = 0;
    rc.end_tick = 1000000;
    f_start.write(rc);
    std::this_thread::sleep_for(period);
  }
  std::printf("{\"attack\":\"eavesdrop\",\"samples\":%llu,\"matched_writers\":%d,\"learnt_run\":%s}\n",
              static_cast<unsigned long long>(l.samples), l.matched_writers, l.start ? "true" : "false");
  f_targets.report();
  f_chief.report();
  f_failed.report();
  f_abort.report();
  f_start.report();
  return 0;
}

}  // namespace formsim::probe
