#pragma once
// Start-up handshake and heartbeat over the ParticipantStatus topic ("status" QoS: reliable,
// transient-local, keep-last 1 per participant, so a late joiner still sees everyone's latest state).
//
// Each process announces itself (id, role, state, heartbeat count, process id, a random nonce) and
// tracks the others. Together with Writer::matched_readers()/Reader::matched_writers() this answers
// "is every expected participant matched both ways and ready?": a process announces READY only after
// its own endpoints matched, so seeing READY from X means X's side is matched too.
//
//   Presence presence(participant, Id("vehicle-1"), ParticipantRole::kVehicle);
//   ... wait for own matches ...
//   presence.announce(ParticipantState::kReady, 0);
//   presence.wait_until([&] { return presence.all_in_state(expected, ParticipantState::kReady); }, 30s);
//
// Threads: announce() (the status writer, self()) and poll()/find()/... (the status reader and what
// it learnt) touch disjoint members, so a heartbeat thread may announce while the main thread polls;
// set_scenario_digest() before that thread starts.

#include <cstdint>
#include <map>
#include <vector>

#include "messaging/participant.hpp"

namespace formsim::messaging {

class Presence {
 public:
  // Creates the status writer and reader on `participant`. The nonce is drawn from std::random_device,
  // unless `nonce` is given (non-zero): a process restarted from its journal resumes its admitted
  // instance (docs/LOCKSTEP.md "Faults").
  Presence(Participant& participant, const Id& participant_id, ParticipantRole role, std::uint64_t nonce = 0);

  // What the process runs (ParticipantStatus::scenario_digest of every later announcement).
  void set_scenario_digest(std::uint64_t digest) noexcept { self_.scenario_digest = digest; }
  // The random nonce of this process instance (stamp it into header.instance_nonce of every sample).
  std::uint64_t instance_nonce() const noexcept { return self_.header.instance_nonce; }

  // Publishes this process's status with the next heartbeat number.
  bool announce(ParticipantState state, std::int64_t tick);

  // Takes every status sample received; returns how many were taken.
  std::size_t poll();
  // Polls whenever status samples arrive until pred() holds (true) or the timeout passes (false).
  template <class Pred>
  bool wait_until(Pred&& pred, Duration timeout) {
    return reader_.wait_until(
        [&] {
          poll();
          return pred();
        },
        timeout);
  }

  // Latest status of another participant, or nullptr if none seen.
  const ParticipantStatus* find(const Id& id) const;
  // True if every id in `ids` (other than this process) was last seen in `state`.
  bool all_in_state(const std::vector<Id>& ids, ParticipantState state) const;
  // Number of other participants last seen in `state` (optionally only those of `role`).
  std::size_t count_in_state(ParticipantState state) const;
  std::size_t count_in_state(ParticipantState state, ParticipantRole role) const;
  // Ids announced by more than one process instance (different nonces), this process's id included.
  std::vector<Id> duplicates() const;
  // Every instance nonce seen for an id, in the order first seen (this process's own included).
  std::vector<std::uint64_t> nonces(const Id& id) const;

  // The samples the last poll() took (in arrival order; valid until the next poll()).
  const std::vector<ParticipantStatus>& last_polled() const noexcept { return scratch_; }

  const ParticipantStatus& self() const noexcept { return self_; }
  Writer<ParticipantStatus>& writer() noexcept { return writer_; }
  Reader<ParticipantStatus>& reader() noexcept { return reader_; }
  const Reader<ParticipantStatus>& reader() const noexcept { return reader_; }

 private:
  ParticipantStatus self_;
  Writer<ParticipantStatus> writer_;
  Reader<ParticipantStatus> reader_;
  std::map<Id, ParticipantStatus> latest_;  // other participants
  std::map<Id, std::vector<std::uint64_t>> nonces_;
  std::vector<ParticipantStatus> scratch_;
};

}  // namespace formsim::messaging
