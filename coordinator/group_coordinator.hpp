#pragma once
// The group coordinator (Santos, §VII) as a pure state machine, stepped once per tick.
//
//   GroupCoordinator gc(config, {1, 2, 3});
//   TickOutput out = gc.step(input);   // input.tick strictly increasing
//
// Every output and decision is a deterministic function of (config, tick, inputs, previous state):
// no clock, no I/O, no unordered containers; vehicles are processed in ascending id.
//
// Strategies (Strategy) and their phases (Phase):
//   kIndependent      kTracking: every vehicle → q_target (absolute, zero rate).
//   kLeaderFollowing  kTracking: chief → q_target; each deputy aligns with the chief using relative
//                     information only: target q̄_{d,c} = identity in the chief's frame, and the
//                     measured q̄_{d,c} (the seed's q̄_rot = q̄_21) for its controller to null.
//   kChiefFirst       kChiefManoeuvre: chief → q_target, deputies hold the attitude they had when
//                     the phase began (first tick their attitude is known), zero rate. When the chief
//                     has been within chief_settled_angle_rad of q_target and below
//                     chief_settled_rate_rad_s for chief_settled_dwell_ticks consecutive ticks:
//                     kDeputiesAlign (latched, one way): deputies align with the chief as above.
//   kConverse         kConverse: each vehicle tracks the converse attitude of the others (two
//                     others: converse_attitude of them, lower id first; more: their average_attitude;
//                     one: its attitude). When every active vehicle's attitude is known and every
//                     pairwise separation is < average_switch_angle_rad (1°, seed §VII): kAverage
//                     (latched, one way): all track q̄_w = average_attitude(all), computed at the
//                     switch tick and held; it is recomputed over the remaining vehicles only when a
//                     vehicle is lost. The switch takes effect in the commands of the switch tick.
//
// Attitude knowledge per vehicle: its own estimate when it reports an inertial attitude and its
// estimator has not diverged; otherwise (§VII) q̄_v = q̄_{v,c} ⊗ q̄_c from the LOS relative attitude
// and the chief's own estimate, which is also supplied in that vehicle's command.
//
// Loss (TickInput::lost, detected by the process layer): the vehicle leaves the formation at that
// tick with one kVehicleLost decision; the others continue the manoeuvre (converse/average over
// the remaining ones). If it was the chief, the lowest remaining id that reports an inertial
// attitude this tick is promoted (if none does, the lowest remaining id) with a kChiefPromoted
// decision; in kChiefManoeuvre the dwell count restarts. A lost vehicle never returns; its reports
// are ignored.
//
// Monitoring: a wheel speed above wheel_speed_limit_rad_s (or a wheel-saturated flag) commands a
// wheel reset until every wheel is below wheel_reset_done_rad_s; an estimator reported diverged
// for estimator_fault_ticks consecutive ticks, or an operator request, commands an estimator
// change until the vehicle reports the requested estimator active. An active vehicle that sends
// no report gets its previous command again (kReportMissing / kReportRestored decisions).
#include <cstdint>
#include <string>
#include <vector>

#include "coordinator/relative_attitude.hpp"

namespace formsim::coordinator {

enum class Strategy { kIndependent, kLeaderFollowing, kChiefFirst, kConverse };
enum class Phase { kTracking, kChiefManoeuvre, kDeputiesAlign, kConverse, kAverage };
// Attitude estimators a vehicle can be told to run (vehicle/ MEKF, q-method, TRIAD).
enum class EstimatorKind { kMekf, kQMethod, kTriad };

const char* to_string(Strategy strategy);
const char* to_string(Phase phase);
const char* to_string(EstimatorKind estimator);

struct MonitoringConfig {
  // Seed §VIII resets wheels from 1500 rpm (157 rad/s); command a reset just below that.
  double wheel_speed_limit_rad_s = 150.0;
  double wheel_reset_done_rad_s = 10.0;  // reset complete when every |ω_w| is below this
  std::int64_t estimator_fault_ticks = 10;
  EstimatorKind fallback_estimator = EstimatorKind::kQMethod;
  // Geometry watch: warn (kGeometryDegraded) when the smallest interior angle of the beacon
  // triangles in use falls below this, or a pair loses its LOS relative attitude; kGeometryRestored
  // when every pair is valid and the angle is back above it by the hysteresis factor. Santos §VI:
  // the rotation about each LOS comes from the triangle's normal, its error grows as σ / sin(angle),
  // so 10° is ≈ 5× the error of an equilateral triangle (sin 60° / sin 10°).
  double geometry_warning_angle_rad = 0.17453292519943295;  // 10°
  double geometry_hysteresis = 1.2;
};

struct CoordinatorConfig {
  Strategy strategy = Strategy::kIndependent;
  // Absolute target of kIndependent, kLeaderFollowing, kChiefFirst (seed §VIII:
  // [0.7298 0.4742 −0.4440 0.2128]); normalised by the constructor.
  Quaternion q_target_eci = Quaternion(0.7298, 0.4742, -0.4440, 0.2128);
  VehicleId chief = 1;  // initial chief; must be one of the initial vehicles
  // kChiefFirst: when the chief counts as settled.
  double chief_settled_angle_rad = 0.001745329251994330;  // 0.1°
  double chief_settled_rate_rad_s = 1e-3;
  std::int64_t chief_settled_dwell_ticks = 50;
  // kConverse → kAverage when every pairwise separation is below this (seed §VII: 1°).
  double average_switch_angle_rad = 0.017453292519943295;
  MonitoringConfig monitoring;
  RelativeAttitudeOptions relative;
};

// ---- per-tick input ----

struct VehicleHealth {  // mirrors the vehicle's health flag bits
  bool estimator_diverged = false;  // own attitude not used; counts toward an estimator change
  bool wheel_saturated = false;     // commands a wheel reset
  bool sensor_fault = false;        // informational: the vehicle's own supervisor acts on it
  bool los_lost = false;            // this vehicle's LOS observations are not used this tick
};

struct VehicleReport {
  VehicleId id = 0;
  // False for a deputy without inertial attitude sensors (or with none this tick): q_body_eci unused.
  bool has_inertial_attitude = true;
  Quaternion q_body_eci;                   // estimated attitude of the body w.r.t. ECI
  Vec3 w_body_rad_s = Vec3::Zero();        // estimated body rate w.r.t. ECI, body axes
  std::vector<double> wheel_speed_rad_s;
  VehicleHealth health;
  EstimatorKind active_estimator = EstimatorKind::kMekf;
  std::vector<LosObservation> los;         // this vehicle's LOS; observer must equal id
};

struct EstimatorRequest {  // operator command
  VehicleId vehicle = 0;
  EstimatorKind estimator = EstimatorKind::kMekf;
};

struct TickInput {
  std::int64_t tick = 0;
  std::vector<VehicleReport> vehicles;  // active vehicles, ascending unique id
  std::vector<VehicleId> lost;          // declared lost this tick (any order, duplicates ignored)
  std::vector<EstimatorRequest> estimator_requests;
};

// ---- per-tick output ----

enum class TargetFrame { kAbsolute, kRelative };  // as the GroupTarget topic
enum class TargetKind { kAbsoluteTarget, kHold, kAlignWithChief, kConverse, kAverage };
enum class AttitudeSource { kNone, kOwnEstimate, kFromChief };  // how the coordinator knows q̄_v
enum class RelativeSource { kNone, kLos, kEstimates };          // where q̄_{v,c} came from

const char* to_string(TargetKind kind);
const char* to_string(AttitudeSource source);
const char* to_string(RelativeSource source);

struct VehicleCommand {
  VehicleId vehicle = 0;
  TargetKind kind = TargetKind::kAbsoluteTarget;
  TargetFrame frame = TargetFrame::kAbsolute;
  // Target attitude of the body w.r.t. the reference frame: ECI (kAbsolute) or the reference
  // vehicle's body (kRelative, identity: align with it). target_valid is false only for a hold
  // whose attitude is not known yet (the vehicle should null its rate).
  Quaternion q_body_ref;
  bool target_valid = true;
  Vec3 w_body_ref_rad_s = Vec3::Zero();
  VehicleId reference_vehicle = 0;  // kRelative: the chief

  // Measured q̄_{vehicle,chief} (LOS; or own ⊗ chief⁻¹ estimates when LOS cannot give it) for
  // kRelative commands and for vehicles without inertial attitude; kNone otherwise.
  RelativeSource relative_source = RelativeSource::kNone;
  Quaternion q_body_chief_measured;

  // What the coordinator used as this vehicle's attitude; kFromChief means q̄_{v,c} ⊗ q̄_c (§VII),
  // the absolute estimate supplied to a vehicle without inertial attitude.
  AttitudeSource attitude_source = AttitudeSource::kNone;
  Quaternion q_body_eci_used;
  bool supplied_attitude_valid = false;
  Quaternion q_supplied_body_eci;

  bool wheel_reset = false;
  bool estimator_change = false;
  EstimatorKind estimator = EstimatorKind::kMekf;  // requested one when estimator_change

  bool stale = false;  // no report this tick: the previous command repeated
};

enum class DecisionKind {
  kVehicleLost,
  kChiefPromoted,
  kPhaseChange,
  kWheelResetCommanded,
  kWheelResetComplete,
  kEstimatorChangeCommanded,
  kEstimatorChangeComplete,
  kRelativeSourceChanged,
  kReportMissing,
  kReportRestored,
  kGeometryDegraded,  // LOS relative attitude ill-conditioned or unavailable (geometry watch)
  kGeometryRestored,
};
const char* to_string(DecisionKind kind);

struct Decision {
  std::int64_t tick = 0;
  DecisionKind kind = DecisionKind::kVehicleLost;
  VehicleId vehicle = 0;  // the vehicle concerned (0: the formation)
  std::string reason;
};

// Conditioning of the LOS geometry of one tick (three or more reporting vehicles).
struct GeometryWatch {
  bool evaluated = false;        // fewer than three vehicles reported: nothing to watch
  double min_sine = 0.0;         // smallest over the pairs of the quality of the triple used (0: a pair invalid)
  double min_angle_rad = 0.0;    // asin(min_sine): the smallest interior angle that limits accuracy
  int pairs = 0;
  int valid_pairs = 0;
  bool degraded = false;         // the watch's state after this tick
};

struct TickOutput {
  std::int64_t tick = 0;
  Strategy strategy = Strategy::kIndependent;
  Phase phase = Phase::kTracking;
  VehicleId chief = 0;                    // 0 when no vehicle is left
  std::vector<VehicleId> active;          // ascending
  std::vector<VehicleCommand> commands;   // one per active vehicle, ascending
  RelativeAttitudeResult relative;        // over the active vehicles that reported this tick
  std::vector<Decision> decisions;        // in the order taken
  int ignored_reports = 0;                // reports from vehicles not (or no longer) active
  GeometryWatch geometry;
};

// ---- state ----

struct VehicleMonitor {
  VehicleId id = 0;
  bool wheel_reset = false;
  std::int64_t estimator_fault_ticks = 0;
  bool estimator_change_pending = false;
  EstimatorKind estimator_requested = EstimatorKind::kMekf;
  RelativeSource relative_source = RelativeSource::kLos;  // of the last tick it was needed
  bool hold_valid = false;
  Quaternion q_hold;
  bool report_missing = false;
  bool has_command = false;
  VehicleCommand last_command;
};

struct CoordinatorState {
  bool started = false;
  std::int64_t last_tick = 0;
  std::vector<VehicleId> active;  // ascending
  VehicleId chief = 0;
  Phase phase = Phase::kTracking;
  std::int64_t chief_settled_ticks = 0;
  bool average_valid = false;
  Quaternion q_average;
  std::vector<VehicleMonitor> monitors;  // one per active vehicle, ascending
  bool geometry_degraded = false;
};

class GroupCoordinator {
 public:
  // Throws std::invalid_argument naming the bad parameter.
  GroupCoordinator(const CoordinatorConfig& config, const std::vector<VehicleId>& vehicles);

  // Throws std::invalid_argument if the tick does not increase, reports are not ascending and
  // unique, or a LOS observation's observer differs from its report's id.
  TickOutput step(const TickInput& input);

  const CoordinatorConfig& config() const { return config_; }
  const CoordinatorState& state() const { return state_; }

 private:
  void watch_geometry(std::int64_t tick, TickOutput& out);  // fills out.geometry, may decide
  CoordinatorConfig config_;
  CoordinatorState state_;
};

}  // namespace formsim::coordinator
