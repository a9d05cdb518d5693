#pragma once
// What a Reader checks before it passes a sample on. A rejected sample is counted per reason, logged
// once per reason (then rate-limited), and never returned to the caller.

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "messaging/types.hpp"

namespace formsim::messaging {

enum class RejectReason : std::uint8_t {
  kNone = 0,              // accepted
  kSchemaMismatch,        // header.schema_id / schema_version differ from kSchemaId / kSchemaVersion
  kNonFinite,             // a NaN or an infinity in any floating-point field
  kNonUnitVector,         // a quaternion or unit LOS vector whose norm is not 1 within kUnitNormTolerance
  kUnknownId,             // an id that is not in ReaderFilter::known_ids
  kInvalidField,          // empty id, enum out of range, sequence over its bound, inconsistent field
  kDuplicateId,           // header.source_id is admitted to the run with another instance nonce: a
                          // second process claims that id (ReaderFilter::instances)
  kTickInPast,            // header.tick below the reader's tick window (ReaderFilter::min_tick)
  kTickTooFarAhead,       // header.tick above the reader's tick window (ReaderFilter::max_tick)
  kForgedSource,          // secure run: the authenticated writer may not speak as header.source_id
                          // (messaging/security.hpp, writer_may_speak_as)
};
inline constexpr std::size_t kRejectReasonCount = 10;

std::string_view to_string(RejectReason r) noexcept;

// | |q| - 1 | (and | |los| - 1 |) must not exceed this. A producer that normalises in double precision
// leaves |q| within a few 1e-16 of 1, and the wire carries doubles bit-exactly, so honest samples sit
// ten orders of magnitude inside the bound, even from producers that normalise only every few steps.
// The bound still rejects an unnormalised or corrupted quaternion ([1 1 1 1], a scaled copy, a flipped
// exponent bit), and a norm error of 1e-6 means an attitude matrix orthogonal to ~2e-6 (0.4 arcsec),
// far below the 0.1 deg sensors of Santos, so nothing a model could notice is let through.
inline constexpr double kUnitNormTolerance = 1e-6;

// A writer process admitted to a run: samples whose header.source_id is `id` must carry `nonce`.
struct AdmittedInstance {
  Id id;
  std::uint64_t instance_nonce = 0;
};

// What a reader accepts besides the always-on checks. The lockstep processes change it as the run
// goes on (Reader::set_filter, Reader::set_tick_window): the roster once the run starts, the tick
// window every tick.
struct ReaderFilter {
  std::vector<Id> known_ids;                 // ids a sample may name; empty: any
  std::vector<AdmittedInstance> instances;   // roster; a source id not listed is not checked here...
  bool admitted_only = false;                // ...unless this is set: then it is kUnknownId
  std::int64_t min_tick = std::numeric_limits<std::int64_t>::min();  // header.tick window, inclusive
  std::int64_t max_tick = std::numeric_limits<std::int64_t>::max();
  bool source_is_subject = false;            // the sample's own id (VehicleState::vehicle_id,
                                             // ParticipantStatus::participant_id, ...) must equal
                                             // header.source_id (kInvalidField otherwise)
  bool knows(const Id& id) const noexcept;
  // kNone, kDuplicateId (listed id, other nonce), kUnknownId (not listed, admitted_only), kTickInPast
  // or kTickTooFarAhead.
  RejectReason check_writer_and_tick(const SampleHeader& h) const noexcept;
};

// The first reason a sample fails, or kNone, checked in this order: schema; writer instance and tick
// window (ReaderFilter::check_writer_and_tick); non-finite numbers; unit vectors; enums, bounds and
// consistency; ids. The ids checked against known_ids are the participants a sample names:
// VehicleState/TruthTelemetry vehicle_id and every LOS target; GroupTargets every target's vehicle
// and relative reference and every beacon's vehicle (each vehicle at most once); ParticipantStatus participant_id; RunControl
// every roster entry. header.source_id must be non-empty but is not checked against known_ids.
//
// Quaternions must be unit when they carry information: VehicleState q_body_eci; TruthTelemetry
// q_body_eci; GroupTarget q_body_ref always, q_body_chief_measured when relative_source is not none,
// q_body_eci_used when attitude_source is not none, q_supplied_body_eci when supplied_attitude_valid
// (unused ones must still be finite).
RejectReason validate(const VehicleState& s, const ReaderFilter& f) noexcept;
RejectReason validate(const GroupTargets& s, const ReaderFilter& f) noexcept;
RejectReason validate(const ParticipantStatus& s, const ReaderFilter& f) noexcept;
RejectReason validate(const RunControl& s, const ReaderFilter& f) noexcept;
RejectReason validate(const TruthTelemetry& s, const ReaderFilter& f) noexcept;

// Counts of a reader since it was created.
struct ReaderStats {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected{};  // indexed by RejectReason; [kNone] unused

  std::uint64_t rejected_total() const noexcept;
  std::uint64_t rejected_for(RejectReason r) const noexcept { return rejected[static_cast<std::size_t>(r)]; }
};

}  // namespace formsim::messaging
