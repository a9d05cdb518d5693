#include "coordinator/group_coordinator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "coordinator/group_attitude.hpp"

namespace formsim::coordinator {

using vehicle::angle_between;
using vehicle::compose;

const char* to_string(Strategy strategy) {
  switch (strategy) {
    case Strategy::kIndependent: return "independent";
    case Strategy::kLeaderFollowing: return "leader following";
    case Strategy::kChiefFirst: return "chief first";
    case Strategy::kConverse: return "converse attitude";
  }
  return "?";
}

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::kTracking: return "tracking";
    case Phase::kChiefManoeuvre: return "chief manoeuvre";
    case Phase::kDeputiesAlign: return "deputies align";
    case Phase::kConverse: return "converse";
    case Phase::kAverage: return "average";
  }
  return "?";
}

const char* to_string(EstimatorKind estimator) {
  switch (estimator) {
    case EstimatorKind::kMekf: return "MEKF";
    case EstimatorKind::kQMethod: return "q-method";
    case EstimatorKind::kTriad: return "TRIAD";
  }
  return "?";
}

const char* to_string(TargetKind kind) {
  switch (kind) {
    case TargetKind::kAbsoluteTarget: return "absolute target";
    case TargetKind::kHold: return "hold";
    case TargetKind::kAlignWithChief: return "align with chief";
    case TargetKind::kConverse: return "converse";
    case TargetKind::kAverage: return "average";
  }
  return "?";
}

const char* to_string(AttitudeSource source) {
  switch (source) {
    case AttitudeSource::kNone: return "none";
    case AttitudeSource::kOwnEstimate: return "own estimate";
    case AttitudeSource::kFromChief: return "from chief";
  }
  return "?";
}

const char* to_string(RelativeSource source) {
  switch (source) {
    case RelativeSource::kNone: return "unavailable";
    case RelativeSource::kLos: return "LOS";
    case RelativeSource::kEstimates: return "estimates";
  }
  return "?";
}

const char* to_string(DecisionKind kind) {
  switch (kind) {
    case DecisionKind::kVehicleLost: return "vehicle lost";
    case DecisionKind::kChiefPromoted: return "chief promoted";
    case DecisionKind::kPhaseChange: return "phase change";
    case DecisionKind::kWheelResetCommanded: return "wheel reset commanded";
    case DecisionKind::kWheelResetComplete: return "wheel reset complete";
    case DecisionKind::kEstimatorChangeCommanded: return "estimator change commanded";
    case DecisionKind::kEstimatorChangeComplete: return "estimator change complete";
    case DecisionKind::kRelativeSourceChanged: return "relative source changed";
    case DecisionKind::kReportMissing: return "report missing";
    case DecisionKind::kReportRestored: return "report restored";
    case DecisionKind::kGeometryDegraded: return "geometry degraded";
    case DecisionKind::kGeometryRestored: return "geometry restored";
  }
  return "?";
}

namespace {

constexpr double kDegPerRad = 57.29577951308232;

// Locale-independent fixed-point text.
std::string fixed(double v, int digits) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("?");
}

std::string ids_text(const std::vector<VehicleId>& ids) {
  if (ids.empty()) return "no vehicle";
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(ids[i]);
  }
  return s;
}

std::string at_tick(std::int64_t tick) { return " at tick " + std::to_string(tick); }

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// Largest |ω_w|; a non-finite speed propagates (and then counts as above any limit).
double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) {
    const double a = std::abs(x);
    if (!(a <= m)) m = a;
  }
  return m;
}

}  // namespace

GroupCoordinator::GroupCoordinator(const CoordinatorConfig& config, const std::vector<VehicleId>& vehicles)
    : config_(config) {
  if (!config_.q_target_eci.is_finite() || !(config_.q_target_eci.norm() > 0.5)) {
    throw std::invalid_argument("q_target_eci must be a finite, (near-)unit quaternion");
  }
  config_.q_target_eci = canonical(config_.q_target_eci.normalized());
  if (!positive_finite(config_.chief_settled_angle_rad)) {
    throw std::invalid_argument("chief_settled_angle_rad must be positive");
  }
  if (!positive_finite(config_.chief_settled_rate_rad_s)) {
    throw std::invalid_argument("chief_settled_rate_rad_s must be positive");
  }
  if (config_.chief_settled_dwell_ticks < 1) throw std::invalid_argument("chief_settled_dwell_ticks must be ≥ 1");
  if (!positive_finite(config_.average_switch_angle_rad)) {
    throw std::invalid_argument("average_switch_angle_rad must be positive");
  }
  if (!positive_finite(config_.monitoring.wheel_speed_limit_rad_s)) {
    throw std::invalid_argument("monitoring.wheel_speed_limit_rad_s must be positive");
  }
  if (!(config_.monitoring.wheel_reset_done_rad_s >= 0.0) ||
      !(config_.monitoring.wheel_reset_done_rad_s < config_.monitoring.wheel_speed_limit_rad_s)) {
    throw std::invalid_argument("monitoring.wheel_reset_done_rad_s must be in [0, wheel_speed_limit_rad_s)");
  }
  if (config_.monitoring.estimator_fault_ticks < 1) {
    throw std::invalid_argument("monitoring.estimator_fault_ticks must be ≥ 1");
  }
  if (!(config_.monitoring.geometry_warning_angle_rad >= 0.0 && config_.monitoring.geometry_warning_angle_rad < 1.0)) {
    throw std::invalid_argument("monitoring.geometry_warning_angle_rad must be in [0, 1) rad (below 57°)");
  }
  if (!(config_.monitoring.geometry_hysteresis >= 1.0 && config_.monitoring.geometry_hysteresis <= 2.0)) {
    throw std::invalid_argument("monitoring.geometry_hysteresis must be in [1, 2]");
  }
  if (vehicles.empty()) throw std::invalid_argument("vehicles must not be empty");
  for (std::size_t i = 1; i < vehicles.size(); ++i) {
    if (!(vehicles[i - 1] < vehicles[i])) throw std::invalid_argument("vehicles must be ascending and unique");
  }
  if (!std::binary_search(vehicles.begin(), vehicles.end(), config_.chief)) {
    throw std::invalid_argument("chief " + std::to_string(config_.chief) + " is not one of the vehicles");
  }
  state_.active = vehicles;
  state_.chief = config_.chief;
  switch (config_.strategy) {
    case Strategy::kIndependent:
    case Strategy::kLeaderFollowing: state_.phase = Phase::kTracking; break;
    case Strategy::kChiefFirst: state_.phase = Phase::kChiefManoeuvre; break;
    case Strategy::kConverse: state_.phase = Phase::kConverse; break;
  }
  for (VehicleId id : vehicles) {
    VehicleMonitor m;
    m.id = id;
    state_.monitors.push_back(m);
  }
}

void GroupCoordinator::watch_geometry(std::int64_t tick, TickOutput& out) {
  GeometryWatch& g = out.geometry;
  g.evaluated = out.relative.vehicles.size() >= 3;
  g.degraded = state_.geometry_degraded;
  if (!g.evaluated) return;
  g.min_sine = 1.0;
  const PairAttitude* worst = nullptr;  // the pair that limits the conditioning
  for (const PairAttitude& p : out.relative.pairs) {
    ++g.pairs;
    if (p.valid) ++g.valid_pairs;
    const double q = p.valid ? p.quality : 0.0;
    if (worst == nullptr || q < g.min_sine) {
      worst = &p;
      g.min_sine = q;
    }
  }
  g.min_angle_rad = std::asin(std::clamp(g.min_sine, 0.0, 1.0));
  const double warn = config_.monitoring.geometry_warning_angle_rad;
  const bool bad = g.valid_pairs < g.pairs || g.min_angle_rad < warn;
  const bool good = g.valid_pairs == g.pairs && g.min_angle_rad >= warn * config_.monitoring.geometry_hysteresis;
  const auto deg = [](double a) { return std::to_string(a * 57.29577951308232); };
  const std::string what = worst ? " (pair " + std::to_string(worst->first) + "-" + std::to_string(worst->second) + ": " +
                                       (worst->valid ? "valid" : to_string(worst->status)) + ")"
                                 : "";
  if (!state_.geometry_degraded && bad) {
    state_.geometry_degraded = true;
    out.decisions.push_back(Decision{tick, DecisionKind::kGeometryDegraded, 0,
                                     "LOS geometry degraded" + at_tick(tick) + ": smallest interior angle " + deg(g.min_angle_rad) +
                                         " deg (warning below " + deg(warn) + "), " + std::to_string(g.valid_pairs) + " of " +
                                         std::to_string(g.pairs) + " pairs valid" + what});
  } else if (state_.geometry_degraded && good) {
    state_.geometry_degraded = false;
    out.decisions.push_back(Decision{tick, DecisionKind::kGeometryRestored, 0,
                                     "LOS geometry restored" + at_tick(tick) + ": smallest interior angle " +
                                         deg(g.min_angle_rad) + " deg, every pair valid"});
  }
  g.degraded = state_.geometry_degraded;
}

TickOutput GroupCoordinator::step(const TickInput& input) {
  // ---- contract ----
  if (state_.started && input.tick <= state_.last_tick) {
    throw std::invalid_argument("tick " + std::to_string(input.tick) + " does not follow tick " +
                                std::to_string(state_.last_tick));
  }
  for (std::size_t i = 0; i < input.vehicles.size(); ++i) {
    const VehicleReport& r = input.vehicles[i];
    if (i > 0 && !(input.vehicles[i - 1].id < r.id)) {
      throw std::invalid_argument("vehicle reports must be in ascending, unique id order");
    }
    for (const LosObservation& o : r.los) {
      if (o.observer != r.id) {
        throw std::invalid_argument("LOS observation of vehicle " + std::to_string(r.id) + " names observer " +
                                    std::to_string(o.observer));
      }
    }
  }
  state_.started = true;
  state_.last_tick = input.tick;
  const std::int64_t tick = input.tick;

  TickOutput out;
  out.tick = tick;
  out.strategy = config_.strategy;
  auto decide = [&](DecisionKind kind, VehicleId vehicle, std::string reason) {
    out.decisions.push_back(Decision{tick, kind, vehicle, std::move(reason)});
  };

  // ---- losses ----
  std::vector<VehicleId> lost = input.lost;
  std::sort(lost.begin(), lost.end());
  lost.erase(std::unique(lost.begin(), lost.end()), lost.end());
  std::vector<VehicleId> removed;
  const std::size_t count_before = state_.active.size();
  for (VehicleId id : lost) {
    const auto it = std::lower_bound(state_.active.begin(), state_.active.end(), id);
    if (it == state_.active.end() || *it != id) continue;  // unknown or already lost
    const std::size_t k = static_cast<std::size_t>(it - state_.active.begin());
    state_.active.erase(it);
    state_.monitors.erase(state_.monitors.begin() + static_cast<std::ptrdiff_t>(k));
    removed.push_back(id);
  }
  const std::size_t n = state_.active.size();

  // ---- reports of the active vehicles ----
  std::vector<const VehicleReport*> report(n, nullptr);
  {
    std::size_t k = 0;
    for (const VehicleReport& r : input.vehicles) {
      while (k < n && state_.active[k] < r.id) ++k;
      if (k < n && state_.active[k] == r.id) {
        report[k] = &r;
      } else {
        ++out.ignored_reports;
      }
    }
  }
  auto own_valid = [&](std::size_t k) {
    return report[k] != nullptr && report[k]->has_inertial_attitude && !report[k]->health.estimator_diverged &&
           report[k]->q_body_eci.is_finite() && report[k]->q_body_eci.norm() > 0.5;
  };

  // ---- chief promotion ----
  const VehicleId old_chief = state_.chief;
  const bool chief_lost = std::binary_search(removed.begin(), removed.end(), old_chief);
  bool promoted_with_inertial = false;
  if (chief_lost) {
    state_.chief = 0;
    for (std::size_t k = 0; k < n && state_.chief == 0; ++k) {
      if (own_valid(k)) {
        state_.chief = state_.active[k];
        promoted_with_inertial = true;
      }
    }
    if (state_.chief == 0 && n > 0) state_.chief = state_.active[0];
    if (state_.phase == Phase::kChiefManoeuvre) state_.chief_settled_ticks = 0;
  }
  const VehicleId chief = state_.chief;

  for (VehicleId id : removed) {
    std::string why = "vehicle " + std::to_string(id) + " lost" + at_tick(tick) + ": formation continues with " +
                      ids_text(state_.active);
    if (id == old_chief) {
      why += chief == 0 ? "; chief lost, no vehicle left to promote" : "; chief lost, vehicle " + std::to_string(chief) + " promoted";
    } else {
      switch (state_.phase) {
        case Phase::kTracking:
          why += config_.strategy == Strategy::kIndependent ? "; each remaining vehicle keeps the absolute target"
                                                            : "; deputies keep aligning with chief " + std::to_string(chief);
          break;
        case Phase::kChiefManoeuvre: why += "; chief " + std::to_string(chief) + " continues, deputies keep holding"; break;
        case Phase::kDeputiesAlign: why += "; deputies keep aligning with chief " + std::to_string(chief); break;
        case Phase::kConverse: why += "; converse targets recomputed over the remaining vehicles"; break;
        case Phase::kAverage: why += "; average attitude recomputed over the remaining vehicles"; break;
      }
    }
    if (count_before >= 3 && n < 3) {
      why += "; LOS relative attitude needs three vehicles and is no longer available";
    }
    decide(DecisionKind::kVehicleLost, id, std::move(why));
  }
  if (chief_lost && chief != 0) {
    std::string why = "vehicle " + std::to_string(chief) + " promoted to chief" + at_tick(tick) + " after chief " +
                      std::to_string(old_chief) + " was lost: " +
                      (promoted_with_inertial ? "lowest remaining id with an inertial attitude"
                                              : "no remaining vehicle reports an inertial attitude, lowest remaining id");
    if (state_.phase == Phase::kChiefManoeuvre) why += "; it takes the absolute target, dwell count restarts";
    if (state_.phase == Phase::kTracking && config_.strategy == Strategy::kLeaderFollowing) {
      why += "; it takes the absolute target, deputies align with it";
    }
    if (state_.phase == Phase::kDeputiesAlign) why += "; it takes the absolute target, deputies align with it";
    decide(DecisionKind::kChiefPromoted, chief, std::move(why));
  }

  // ---- relative attitudes (LOS) among the reporting active vehicles ----
  {
    std::vector<VehicleId> reporting;
    std::vector<LosObservation> los;
    reporting.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (report[k] == nullptr) continue;
      reporting.push_back(state_.active[k]);
      // A vehicle that flags its LOS as lost contributes none (its targets are still used).
      if (!report[k]->health.los_lost) los.insert(los.end(), report[k]->los.begin(), report[k]->los.end());
    }
    out.relative = determine_relative_attitudes(reporting, los, chief, config_.relative);
  }
  watch_geometry(tick, out);

  // ---- attitude knowledge ----
  std::size_t chief_k = n;
  for (std::size_t k = 0; k < n; ++k) {
    if (state_.active[k] == chief) chief_k = k;
  }
  const bool chief_own = chief_k < n && own_valid(chief_k);
  const Quaternion q_chief = chief_own ? report[chief_k]->q_body_eci.normalized() : Quaternion();
  std::vector<AttitudeSource> source(n, AttitudeSource::kNone);
  std::vector<Quaternion> q_known(n);
  std::vector<RelativeSource> rel_source(n, RelativeSource::kNone);
  std::vector<Quaternion> q_rel(n);  // q̄_{v,c}
  for (std::size_t k = 0; k < n; ++k) {
    if (report[k] == nullptr || k == chief_k) continue;
    if (const auto r = out.relative.relative(state_.active[k], chief)) {
      rel_source[k] = RelativeSource::kLos;
      q_rel[k] = *r;
    } else if (own_valid(k) && chief_own) {
      rel_source[k] = RelativeSource::kEstimates;
      q_rel[k] = canonical(compose(report[k]->q_body_eci.normalized(), q_chief.conjugate()).normalized());
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (own_valid(k)) {
      source[k] = AttitudeSource::kOwnEstimate;
      q_known[k] = report[k]->q_body_eci.normalized();
    } else if (report[k] != nullptr && chief_own && rel_source[k] == RelativeSource::kLos) {
      source[k] = AttitudeSource::kFromChief;  // §VII: q̄_v = q̄_{v,c} ⊗ q̄_c
      q_known[k] = canonical(compose(q_rel[k], q_chief).normalized());
    }
  }
  std::vector<Quaternion> knowns;
  std::vector<VehicleId> known_ids;
  for (std::size_t k = 0; k < n; ++k) {
    if (source[k] == AttitudeSource::kNone) continue;
    knowns.push_back(q_known[k]);
    known_ids.push_back(state_.active[k]);
  }
  const bool all_known = knowns.size() == n;

  // ---- phase logic ----
  if (state_.phase == Phase::kChiefManoeuvre && chief_own) {
    const double error = angle_between(q_chief, config_.q_target_eci);
    const double rate = report[chief_k]->w_body_rad_s.norm();
    if (error < config_.chief_settled_angle_rad && rate < config_.chief_settled_rate_rad_s) {
      ++state_.chief_settled_ticks;
    } else {
      state_.chief_settled_ticks = 0;
    }
    if (state_.chief_settled_ticks >= config_.chief_settled_dwell_ticks) {
      state_.phase = Phase::kDeputiesAlign;
      decide(DecisionKind::kPhaseChange, chief,
             "chief " + std::to_string(chief) + " settled (error " + fixed(error * kDegPerRad, 4) + " deg < " +
                 fixed(config_.chief_settled_angle_rad * kDegPerRad, 4) + " deg, rate < " +
                 fixed(config_.chief_settled_rate_rad_s, 5) + " rad/s for " +
                 std::to_string(state_.chief_settled_ticks) + " ticks)" + at_tick(tick) +
                 ": deputies align with the chief");
    }
  } else if (state_.phase == Phase::kChiefManoeuvre) {
    state_.chief_settled_ticks = 0;  // the chief's attitude is unknown this tick
  }
  if (state_.phase == Phase::kConverse && all_known && n > 0) {
    const double spread = max_pairwise_separation(knowns);
    if (spread < config_.average_switch_angle_rad) {
      state_.phase = Phase::kAverage;
      state_.q_average = average_attitude(knowns);
      state_.average_valid = true;
      decide(DecisionKind::kPhaseChange, 0,
             "all pairwise separations below " + fixed(config_.average_switch_angle_rad * kDegPerRad, 3) +
                 " deg (largest " + fixed(spread * kDegPerRad, 4) + " deg)" + at_tick(tick) +
                 ": common average attitude of " + ids_text(known_ids) + " latched");
    }
  } else if (state_.phase == Phase::kAverage && !removed.empty() && !knowns.empty()) {
    state_.q_average = average_attitude(knowns);  // over the remaining vehicles (loss decision says so)
  }
  out.phase = state_.phase;
  out.chief = chief;
  out.active = state_.active;

  // ---- commands ----
  out.commands.reserve(n);
  std::vector<Quaternion> others;
  for (std::size_t k = 0; k < n; ++k) {
    VehicleMonitor& mon = state_.monitors[k];
    const VehicleId id = state_.active[k];
    const VehicleReport* r = report[k];
    if (r == nullptr) {
      if (!mon.report_missing) {
        mon.report_missing = true;
        decide(DecisionKind::kReportMissing, id,
               "no report from vehicle " + std::to_string(id) + at_tick(tick) + ": previous command repeated");
      }
      VehicleCommand c = mon.has_command ? mon.last_command : VehicleCommand{};
      c.vehicle = id;
      if (!mon.has_command) {
        c.kind = TargetKind::kHold;
        c.target_valid = false;
      }
      c.stale = true;
      out.commands.push_back(c);
      continue;
    }
    if (mon.report_missing) {
      mon.report_missing = false;
      decide(DecisionKind::kReportRestored, id, "vehicle " + std::to_string(id) + " reports again" + at_tick(tick));
    }

    VehicleCommand c;
    c.vehicle = id;
    c.attitude_source = source[k];
    c.q_body_eci_used = q_known[k];
    if (source[k] == AttitudeSource::kFromChief) {
      c.supplied_attitude_valid = true;
      c.q_supplied_body_eci = q_known[k];
    }
    const bool is_chief = id == chief;
    auto absolute = [&](TargetKind kind, const Quaternion& q) {
      c.kind = kind;
      c.frame = TargetFrame::kAbsolute;
      c.q_body_ref = q;
    };
    auto align = [&]() {
      c.kind = TargetKind::kAlignWithChief;
      c.frame = TargetFrame::kRelative;
      c.q_body_ref = Quaternion::identity();
      c.reference_vehicle = chief;
    };
    switch (state_.phase) {
      case Phase::kTracking:
        if (config_.strategy == Strategy::kLeaderFollowing && !is_chief) {
          align();
        } else {
          absolute(TargetKind::kAbsoluteTarget, config_.q_target_eci);
        }
        break;
      case Phase::kChiefManoeuvre:
        if (is_chief) {
          absolute(TargetKind::kAbsoluteTarget, config_.q_target_eci);
        } else {
          if (!mon.hold_valid && source[k] != AttitudeSource::kNone) {
            mon.hold_valid = true;
            mon.q_hold = q_known[k];
          }
          absolute(TargetKind::kHold, mon.q_hold);
          c.target_valid = mon.hold_valid;
        }
        break;
      case Phase::kDeputiesAlign:
        if (is_chief) {
          absolute(TargetKind::kAbsoluteTarget, config_.q_target_eci);
        } else {
          align();
        }
        break;
      case Phase::kConverse: {
        others.clear();
        for (std::size_t j = 0; j < n; ++j) {
          if (j != k && source[j] != AttitudeSource::kNone) others.push_back(q_known[j]);
        }
        if (others.empty()) {
          absolute(TargetKind::kConverse, q_known[k]);
          c.target_valid = source[k] != AttitudeSource::kNone;
        } else if (others.size() == 1) {
          absolute(TargetKind::kConverse, others[0]);
        } else if (others.size() == 2) {
          absolute(TargetKind::kConverse, converse_attitude(others[0], others[1]));
        } else {
          absolute(TargetKind::kConverse, average_attitude(others));
        }
        break;
      }
      case Phase::kAverage: absolute(TargetKind::kAverage, state_.q_average); break;
    }
    if (!is_chief && (c.frame == TargetFrame::kRelative || source[k] != AttitudeSource::kOwnEstimate)) {
      c.relative_source = rel_source[k];
      c.q_body_chief_measured = q_rel[k];
      if (rel_source[k] != mon.relative_source) {
        decide(DecisionKind::kRelativeSourceChanged, id,
               "vehicle " + std::to_string(id) + ": relative attitude to chief " + std::to_string(chief) + " now " +
                   to_string(rel_source[k]) + " (was " + to_string(mon.relative_source) + ")" + at_tick(tick));
        mon.relative_source = rel_source[k];
      }
    }

    // Monitoring: wheels.
    const double wheel = max_abs(r->wheel_speed_rad_s);
    if (!mon.wheel_reset && (!(wheel <= config_.monitoring.wheel_speed_limit_rad_s) || r->health.wheel_saturated)) {
      mon.wheel_reset = true;
      decide(DecisionKind::kWheelResetCommanded, id,
             "vehicle " + std::to_string(id) + " wheel speed " + fixed(wheel, 1) + " rad/s" +
                 (r->health.wheel_saturated ? " (saturated flag)" : "") + " above limit " +
                 fixed(config_.monitoring.wheel_speed_limit_rad_s, 1) + " rad/s" + at_tick(tick) +
                 ": wheel reset commanded");
    } else if (mon.wheel_reset && wheel <= config_.monitoring.wheel_reset_done_rad_s && !r->health.wheel_saturated) {
      mon.wheel_reset = false;
      decide(DecisionKind::kWheelResetComplete, id,
             "vehicle " + std::to_string(id) + " wheels below " + fixed(config_.monitoring.wheel_reset_done_rad_s, 1) +
                 " rad/s" + at_tick(tick) + ": wheel reset complete");
    }
    c.wheel_reset = mon.wheel_reset;

    // Monitoring: estimator.
    if (mon.estimator_change_pending && r->active_estimator == mon.estimator_requested) {
      mon.estimator_change_pending = false;
      decide(DecisionKind::kEstimatorChangeComplete, id,
             "vehicle " + std::to_string(id) + " runs " + to_string(mon.estimator_requested) + at_tick(tick));
    }
    mon.estimator_fault_ticks = r->health.estimator_diverged ? mon.estimator_fault_ticks + 1 : 0;
    for (const EstimatorRequest& q : input.estimator_requests) {
      if (q.vehicle != id || q.estimator == r->active_estimator) continue;
      if (mon.estimator_change_pending && mon.estimator_requested == q.estimator) continue;
      mon.estimator_change_pending = true;
      mon.estimator_requested = q.estimator;
      decide(DecisionKind::kEstimatorChangeCommanded, id,
             "operator request" + at_tick(tick) + ": vehicle " + std::to_string(id) + " to change from " +
                 to_string(r->active_estimator) + " to " + to_string(q.estimator));
    }
    if (!mon.estimator_change_pending && mon.estimator_fault_ticks >= config_.monitoring.estimator_fault_ticks &&
        r->active_estimator != config_.monitoring.fallback_estimator) {
      mon.estimator_change_pending = true;
      mon.estimator_requested = config_.monitoring.fallback_estimator;
      decide(DecisionKind::kEstimatorChangeCommanded, id,
             "vehicle " + std::to_string(id) + " estimator diverged for " + std::to_string(mon.estimator_fault_ticks) +
                 " ticks" + at_tick(tick) + ": change from " + to_string(r->active_estimator) + " to " +
                 to_string(config_.monitoring.fallback_estimator) + " commanded");
    }
    c.estimator_change = mon.estimator_change_pending;
    c.estimator = mon.estimator_change_pending ? mon.estimator_requested : r->active_estimator;

    mon.has_command = true;
    mon.last_command = c;
    out.commands.push_back(c);
  }
  return out;
}

}  // namespace formsim::coordinator
