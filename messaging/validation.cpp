#include "messaging/validation.hpp"

#include <cmath>
#include <initializer_list>

namespace formsim::messaging {
namespace {

template <class Range>
bool all_finite(const Range& v) noexcept {
  for (double x : v) {
    if (!std::isfinite(x)) {
      return false;
    }
  }
  return true;
}

template <std::size_t N>
bool unit_norm(const std::array<double, N>& v) noexcept {
  double sum = 0.0;
  for (double x : v) {
    sum += x * x;
  }
  return std::fabs(std::sqrt(sum) - 1.0) <= kUnitNormTolerance;
}

template <class E>
bool enum_in_range(E value, std::uint32_t count) noexcept {
  return static_cast<std::uint32_t>(value) < count;
}

RejectReason check_header(const SampleHeader& h, const ReaderFilter& f) noexcept {
  if (h.schema_id != kSchemaId || h.schema_version != kSchemaVersion) {
    return RejectReason::kSchemaMismatch;
  }
  if (h.source_id.empty()) {
    return RejectReason::kInvalidField;
  }
  return f.check_writer_and_tick(h);
}

// A participant id the sample names: non-empty and, if the filter has a list, in it.
RejectReason check_id(const Id& id, const ReaderFilter& f) noexcept {
  if (id.empty()) {
    return RejectReason::kInvalidField;
  }
  return f.knows(id) ? RejectReason::kNone : RejectReason::kUnknownId;
}

RejectReason check_subject(const Id& subject, const SampleHeader& h, const ReaderFilter& f) noexcept {
  return f.source_is_subject && subject != h.source_id ? RejectReason::kInvalidField : RejectReason::kNone;
}

// Attitude fields shared by VehicleState, GroupTarget and TruthTelemetry.
RejectReason check_attitude(const std::array<double, 4>& q, const std::array<double, 3>& w) noexcept {
  if (!all_finite(q) || !all_finite(w)) {
    return RejectReason::kNonFinite;
  }
  return unit_norm(q) ? RejectReason::kNone : RejectReason::kNonUnitVector;
}

// A quaternion that must be finite, and unit when `used`.
RejectReason check_quaternion(const std::array<double, 4>& q, bool used) noexcept {
  if (!all_finite(q)) {
    return RejectReason::kNonFinite;
  }
  return !used || unit_norm(q) ? RejectReason::kNone : RejectReason::kNonUnitVector;
}

RejectReason first_of(std::initializer_list<RejectReason> reasons) noexcept {
  for (RejectReason r : reasons) {
    if (r != RejectReason::kNone) {
      return r;
    }
  }
  return RejectReason::kNone;
}

RejectReason check_los(const LosMeasurement& l, const Id& observer, const ReaderFilter& f) noexcept {
  if (!std::isfinite(l.alpha_focal) || !std::isfinite(l.beta_focal) || !all_finite(l.los_observer_body) ||
      !all_finite(l.los_covariance)) {
    return RejectReason::kNonFinite;
  }
  if (!unit_norm(l.los_observer_body)) {
    return RejectReason::kNonUnitVector;
  }
  // A covariance has a non-negative diagonal (row-major 3x3: elements 0, 4, 8).
  if (l.los_covariance[0] < 0.0 || l.los_covariance[4] < 0.0 || l.los_covariance[8] < 0.0 ||
      l.target_id == observer) {
    return RejectReason::kInvalidField;
  }
  return check_id(l.target_id, f);
}

RejectReason check_beacon(const BeaconEmission& b, const ReaderFilter& f) noexcept {
  if (!all_finite(b.r_eci_m)) {
    return RejectReason::kNonFinite;
  }
  return check_id(b.vehicle_id, f);
}

RejectReason check_target(const GroupTarget& t, const ReaderFilter& f) noexcept {
  if (auto r = first_of({check_quaternion(t.q_body_ref, true), check_quaternion(t.q_body_chief_measured, false),
                         check_quaternion(t.q_body_eci_used, false), check_quaternion(t.q_supplied_body_eci, false)});
      r != RejectReason::kNone) {
    return r;
  }
  if (!all_finite(t.w_body_ref_rad_s)) {
    return RejectReason::kNonFinite;
  }
  if (auto r = first_of({check_quaternion(t.q_body_chief_measured, t.relative_source != RelativeSource::kNone),
                         check_quaternion(t.q_body_eci_used, t.attitude_source != AttitudeSource::kNone),
                         check_quaternion(t.q_supplied_body_eci, t.supplied_attitude_valid)});
      r != RejectReason::kNone) {
    return r;
  }
  if (!enum_in_range(t.kind, kTargetKindCount) || !enum_in_range(t.frame, kTargetFrameCount) ||
      !enum_in_range(t.relative_source, kRelativeSourceCount) ||
      !enum_in_range(t.attitude_source, kAttitudeSourceCount) || !enum_in_range(t.estimator, kEstimatorKindCount)) {
    return RejectReason::kInvalidField;
  }
  const bool relative = t.frame == TargetFrame::kRelative;
  if (relative == t.reference_vehicle_id.empty()) {
    return RejectReason::kInvalidField;  // a reference vehicle iff the target is relative
  }
  if (auto r = check_id(t.vehicle_id, f); r != RejectReason::kNone) {
    return r;
  }
  return relative ? check_id(t.reference_vehicle_id, f) : RejectReason::kNone;
}

}  // namespace

std::string_view to_string(RejectReason r) noexcept {
  switch (r) {
    case RejectReason::kNone: return "none";
    case RejectReason::kSchemaMismatch: return "schema_mismatch";
    case RejectReason::kNonFinite: return "non_finite";
    case RejectReason::kNonUnitVector: return "non_unit_vector";
    case RejectReason::kUnknownId: return "unknown_id";
    case RejectReason::kInvalidField: return "invalid_field";
    case RejectReason::kDuplicateId: return "duplicate_id";
    case RejectReason::kTickInPast: return "tick_in_past";
    case RejectReason::kTickTooFarAhead: return "tick_too_far_ahead";
    case RejectReason::kForgedSource: return "forged_source";
  }
  return "invalid";
}

bool ReaderFilter::knows(const Id& id) const noexcept {
  if (known_ids.empty()) {
    return true;
  }
  for (const Id& k : known_ids) {
    if (k == id) {
      return true;
    }
  }
  return false;
}

RejectReason ReaderFilter::check_writer_and_tick(const SampleHeader& h) const noexcept {
  bool listed = false;
  for (const AdmittedInstance& a : instances) {
    if (a.id == h.source_id) {
      if (a.instance_nonce != h.instance_nonce) {
        return RejectReason::kDuplicateId;
      }
      listed = true;
      break;
    }
  }
  if (admitted_only && !listed) {
    return RejectReason::kUnknownId;
  }
  if (h.tick < min_tick) {
    return RejectReason::kTickInPast;
  }
  if (h.tick > max_tick) {
    return RejectReason::kTickTooFarAhead;
  }
  return RejectReason::kNone;
}

std::uint64_t ReaderStats::rejected_total() const noexcept {
  std::uint64_t sum = 0;
  for (std::uint64_t n : rejected) {
    sum += n;
  }
  return sum;
}

RejectReason validate(const VehicleState& s, const ReaderFilter& f) noexcept {
  if (auto r = check_header(s.header, f); r != RejectReason::kNone) {
    return r;
  }
  if (auto r = check_attitude(s.q_body_eci, s.w_body_rad_s); r != RejectReason::kNone) {
    return r;
  }
  if (!all_finite(s.wheel_speed_rad_s)) {
    return RejectReason::kNonFinite;
  }
  if (!enum_in_range(s.mode, kVehicleModeCount) || !enum_in_range(s.active_estimator, kEstimatorKindCount) ||
      s.beacon.vehicle_id != s.vehicle_id) {
    return RejectReason::kInvalidField;
  }
  for (const LosMeasurement& l : s.los) {
    if (auto r = check_los(l, s.vehicle_id, f); r != RejectReason::kNone) {
      return r;
    }
  }
  if (auto r = check_beacon(s.beacon, f); r != RejectReason::kNone) {
    return r;
  }
  if (auto r = check_subject(s.vehicle_id, s.header, f); r != RejectReason::kNone) {
    return r;
  }
  return check_id(s.vehicle_id, f);
}

RejectReason validate(const GroupTargets& s, const ReaderFilter& f) noexcept {
  if (auto r = check_header(s.header, f); r != RejectReason::kNone) {
    return r;
  }
  for (const GroupTarget& t : s.targets) {
    if (auto r = check_target(t, f); r != RejectReason::kNone) {
      return r;
    }
  }
  for (const BeaconEmission& b : s.beacons) {
    if (auto r = check_beacon(b, f); r != RejectReason::kNone) {
      return r;
    }
  }
  if (s.run_id.empty()) {
    return RejectReason::kInvalidField;
  }
  // One target and one beacon per vehicle at most (the order is the writer's: ascending vehicle
  // number in a formation, which is not the order of the id strings).
  for (std::size_t i = 0; i < s.targets.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (s.targets[i].vehicle_id == s.targets[j].vehicle_id) {
        return RejectReason::kInvalidField;
      }
    }
  }
  for (std::size_t i = 0; i < s.beacons.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (s.beacons[i].vehicle_id == s.beacons[j].vehicle_id) {
        return RejectReason::kInvalidField;
      }
    }
  }
  return RejectReason::kNone;
}

RejectReason validate(const ParticipantStatus& s, const ReaderFilter& f) noexcept {
  if (auto r = check_header(s.header, f); r != RejectReason::kNone) {
    return r;
  }
  if (!enum_in_range(s.role, kParticipantRoleCount) || !enum_in_range(s.state, kParticipantStateCount)) {
    return RejectReason::kInvalidField;
  }
  if (auto r = check_subject(s.participant_id, s.header, f); r != RejectReason::kNone) {
    return r;
  }
  return check_id(s.participant_id, f);
}

RejectReason validate(const RunControl& s, const ReaderFilter& f) noexcept {
  if (auto r = check_header(s.header, f); r != RejectReason::kNone) {
    return r;
  }
  if (s.run_id.empty() || !enum_in_range(s.command, kRunCommandCount) || s.end_tick < s.start_tick ||
      s.tick_period_ns <= 0) {
    return RejectReason::kInvalidField;
  }
  for (const RosterEntry& e : s.roster) {
    if (auto r = check_id(e.participant_id, f); r != RejectReason::kNone) {
      return r;
    }
  }
  return RejectReason::kNone;
}

RejectReason validate(const TruthTelemetry& s, const ReaderFilter& f) noexcept {
  if (auto r = check_header(s.header, f); r != RejectReason::kNone) {
    return r;
  }
  if (auto r = check_attitude(s.q_body_eci, s.w_body_rad_s); r != RejectReason::kNone) {
    return r;
  }
  if (!all_finite(s.r_eci_m)) {
    return RejectReason::kNonFinite;
  }
  if (auto r = check_subject(s.vehicle_id, s.header, f); r != RejectReason::kNone) {
    return r;
  }
  return check_id(s.vehicle_id, f);
}

}  // namespace formsim::messaging
