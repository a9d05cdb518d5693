#include "apps/coordinator/standby.hpp"

#include <filesystem>
#include <iostream>
#include <thread>

#include "apps/process/process_cli.hpp"
#include "messaging/lockstep.hpp"
#include "messaging/participant.hpp"
#include "messaging/presence.hpp"
#include "sim/journal.hpp"

namespace formsim::coordinator_process {

namespace m = formsim::messaging;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

namespace {
// The nonce of the run's coordinator, once the active one has written the journal's header.
std::optional<std::uint64_t> run_nonce(const std::string& journal, std::uint64_t digest) {
  std::error_code ec;
  if (!std::filesystem::exists(journal, ec)) return std::nullopt;
  try {
    const sim::JournalIdentity who = sim::decode_identity(sim::read_journal(journal).header);
    if (who.scenario_digest != digest) return std::nullopt;  // an earlier run's: ignore
    return who.instance_nonce;
  } catch (const std::exception&) {
    return std::nullopt;  // being written
  }
}
}  // namespace

std::optional<int> stand_by(const StandbyOptions& o, std::optional<sim::JournalLock>& lock) {
  m::ParticipantOptions po;
  po.name = "coordinator-standby";
  po.config_dir = o.dds_config;
  po.security = o.security;  // a plain participant would not hear the secure run's statuses
  m::Participant participant = m::Participant::create(*m::parse_vendor(o.vendor), o.domain, po);
  m::Presence presence(participant, m::Id("coordinator-standby"), m::ParticipantRole::kCoordinator);  // never announces
  const m::Id active_id{std::string(m::kCoordinatorId)};
  const auto started = Clock::now();
  auto last_heard = started;
  std::uint64_t heartbeat = 0;
  std::optional<std::uint64_t> nonce;
  for (;;) {
    formsim::process::throw_if_stopped();
    if (!nonce) {
      nonce = run_nonce(o.journal, o.scenario_digest);
      if (nonce && !o.quiet) std::cerr << "formsim-coordinator: standing by (journal " << o.journal << ")\n";
    }
    presence.poll();
    const auto now = Clock::now();
    for (const m::ParticipantStatus& s : presence.last_polled()) {
      if (s.participant_id != active_id || (nonce && s.header.instance_nonce != *nonce)) continue;
      if (s.scenario_digest != o.scenario_digest) continue;
      if (s.state == m::ParticipantState::kDone) return 0;
      if (s.state == m::ParticipantState::kFailed) {
        std::cerr << "formsim-coordinator: the active coordinator failed (see its error); the standby stops too\n";
        return 1;
      }
      if (s.heartbeat != heartbeat) {
        heartbeat = s.heartbeat;
        last_heard = now;
      }
    }
    if (nonce && (lock = sim::JournalLock::try_acquire(sim::lock_path(o.journal)))) {
      std::cerr << "formsim-coordinator: the active coordinator is gone (it released the journal's lock; silent for "
                << Seconds(now - last_heard).count() << " s): taking over\n";
      return std::nullopt;
    }
    if (!nonce && Seconds(now - started).count() > o.startup_timeout_s) {
      std::cerr << "formsim-coordinator: error: no run started within " << o.startup_timeout_s << " s (no " << o.journal
                << "); the standby stops\n";
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace formsim::coordinator_process
