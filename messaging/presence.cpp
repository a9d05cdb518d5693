#include "messaging/presence.hpp"

#include <unistd.h>

#include <algorithm>
#include <random>

namespace formsim::messaging {

namespace {
std::uint64_t random_nonce() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ static_cast<std::uint64_t>(rd());
}
}  // namespace

Presence::Presence(Participant& participant, const Id& participant_id, ParticipantRole role, std::uint64_t nonce)
    : writer_(participant.make_writer<ParticipantStatus>()), reader_(participant.make_reader<ParticipantStatus>()) {
  self_.header.source_id = participant_id;
  self_.participant_id = participant_id;
  self_.role = role;
  self_.process_id = static_cast<std::uint32_t>(::getpid());
  self_.header.instance_nonce = nonce != 0 ? nonce : random_nonce();
  self_.vendor = to_string(participant.vendor());
  nonces_[participant_id].push_back(self_.header.instance_nonce);
}

std::vector<std::uint64_t> Presence::nonces(const Id& id) const {
  auto it = nonces_.find(id);
  return it == nonces_.end() ? std::vector<std::uint64_t>{} : it->second;
}

bool Presence::announce(ParticipantState state, std::int64_t tick) {
  self_.state = state;
  self_.header.tick = tick;
  ++self_.heartbeat;
  return writer_.write(self_);
}

std::size_t Presence::poll() {
  scratch_.clear();
  const std::size_t n = reader_.take(scratch_);
  for (const ParticipantStatus& s : scratch_) {
    std::vector<std::uint64_t>& seen = nonces_[s.participant_id];
    if (std::find(seen.begin(), seen.end(), s.header.instance_nonce) == seen.end()) {
      seen.push_back(s.header.instance_nonce);
    }
    if (s.header.instance_nonce != self_.header.instance_nonce) {
      latest_[s.participant_id] = s;
    }
  }
  return n;
}

const ParticipantStatus* Presence::find(const Id& id) const {
  auto it = latest_.find(id);
  return it == latest_.end() ? nullptr : &it->second;
}

bool Presence::all_in_state(const std::vector<Id>& ids, ParticipantState state) const {
  return std::all_of(ids.begin(), ids.end(), [&](const Id& id) {
    if (id == self_.participant_id) {
      return true;
    }
    const ParticipantStatus* s = find(id);
    return s != nullptr && s->state == state;
  });
}

std::size_t Presence::count_in_state(ParticipantState state) const {
  return static_cast<std::size_t>(
      std::count_if(latest_.begin(), latest_.end(), [&](const auto& kv) { return kv.second.state == state; }));
}

std::size_t Presence::count_in_state(ParticipantState state, ParticipantRole role) const {
  return static_cast<std::size_t>(std::count_if(latest_.begin(), latest_.end(), [&](const auto& kv) {
    return kv.second.state == state && kv.second.role == role;
  }));
}

std::vector<Id> Presence::duplicates() const {
  std::vector<Id> out;
  for (const auto& [id, seen] : nonces_) {
    if (seen.size() > 1) {
      out.push_back(id);
    }
  }
  return out;
}

}  // namespace formsim::messaging
