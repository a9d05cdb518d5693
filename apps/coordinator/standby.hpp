#pragma once
// The standby half of formsim-coordinator (--standby; docs/LOCKSTEP.md "Faults"): a process that is
// on the DDS domain but silent (it announces nothing, writes nothing), watches the active
// coordinator's status and the run's coordinator journal, and takes over when it gets the
// journal's lock, i.e. when the active coordinator's process has ended (sim::JournalLock).
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "messaging/security.hpp"
#include "sim/journal.hpp"

namespace formsim::coordinator_process {

struct StandbyOptions {
  std::string vendor;
  int domain = 0;
  std::string dds_config;
  std::string journal;            // OUT/journal/coordinator.bin, written by the active coordinator
  std::uint64_t scenario_digest = 0;
  double startup_timeout_s = 30.0;
  bool quiet = false;
  std::optional<messaging::SecurityFiles> security;  // --security: the standby's identity
};

// Returns when this process must take over (nullopt; `lock` then holds the journal's lock, to be
// kept for the rest of the process), or with the exit code when it must not: 0 the run completed,
// 1 the active coordinator failed or no run started within the start-up timeout. Prints
// "standing by ..." once the run's journal is there.
std::optional<int> stand_by(const StandbyOptions& o, std::optional<sim::JournalLock>& lock);

}  // namespace formsim::coordinator_process
