#pragma once
// formsim-probe attack: the attacks of issue 11 on a running formation, all at once, for the DDS
// Security tests (tests/formation/secure_*.sh, docs/SECURITY.md). It listens to every topic (what an
// eavesdropper learns) and, for --duration seconds, replays what it saw forged:
//
//   eavesdrop        count every sample of every topic it receives
//   group_targets    the coordinator's latest targets, next tick, vehicle-2's target rotated 90 deg
//   chief_state      vehicle-1's latest state, next tick, attitude rotated 30 deg
//   status_failed    vehicle-3 reported FAILED (its own nonce)
//   abort            RunControl ABORT from the coordinator
//   start            RunControl START ticks 0..1000000 (the hijack of a formation started vehicles-first)
//
// Each forgery carries the real nonces learnt from the run (so only the writer's identity can give it
// away). A writer that the participant's permissions refuse is reported "denied" and not used.
// Prints one JSON line per attack, then exits 0 (the test judges the formation's outcome).
#include <optional>
#include <string>

#include "messaging/security.hpp"

namespace formsim::probe {

struct AttackConfig {
  std::string dds = "cyclonedds";
  int domain = 0;
  std::string dds_config;
  std::string name;
  std::optional<messaging::SecurityFiles> security;
  double duration_s = 5.0;
  double period_s = 0.01;
};

int run_attack(const AttackConfig& c);

}  // namespace formsim::probe
