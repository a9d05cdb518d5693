#pragma once
// The tick of one spacecraft and of the group coordinator (docs/LOCKSTEP.md): the only place where
// a tick's behaviour is written. The in-process runner (sim/runner.hpp) and the DDS processes call
// these same functions; a process only carries the structs below across DDS.
//
// Boundary rule: everything that crosses between nodes is one of the plain-value structs of this
// header. Each field is a scalar, a fixed array, a bounded sequence (std::vector, bound stated) or a
// string, so the IDL can carry it field by field; enums travel as int32 codes (tables below). There
// is no shared state between nodes (each copies what it needs from the Scenario), no clock, no
// arrival order: the same inputs give the same output bits.
//
// Jacobi ordering with a one-tick delay (LOCKSTEP.md):
//   tick k of vehicle i consumes  the beacon emissions of the other active vehicles stamped k
//                                 (ascending id) and the coordinator's command of tick k−1
//                                 (none at k = 0 or without coordinator);
//                      produces  its report of tick k (for the coordinator of tick k) and its
//                                 beacon emission stamped k+1 (its truth position after integrating).
//   tick k of the coordinator consumes the reports stamped k of the active vehicles (ascending id)
//                      and produces the commands of tick k (consumed by the vehicles at k+1).
// The beacon of tick 0 comes from VehicleNode::initial_beacon().
//
// Telemetry: each node appends one row per tick to its own CSV file (sim/telemetry.hpp) when given
// a path: vehicle-<id>.csv and coordinator.csv; the columns are documented in scenarios/README.md.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/group_coordinator.hpp"
#include "sim/scenario.hpp"
#include "sim/telemetry.hpp"
#include "vehicle/mekf.hpp"
#include "vehicle/mlqr.hpp"
#include "vehicle/plant.hpp"
#include "vehicle/qmethod.hpp"
#include "vehicle/rate_ekf.hpp"
#include "vehicle/wheel_reset.hpp"

namespace formsim::sim {

// ---------------------------------------------------------------------------------------------
// Codes of the int32 enum fields (the same numbers as the coordinator's enums, in declaration order).
//   strategy         0 independent, 1 leader-following, 2 chief-first, 3 converse
//   phase            0 tracking, 1 chief-manoeuvre, 2 deputies-align, 3 converse, 4 average
//   target kind      0 absolute-target, 1 hold, 2 align-with-chief, 3 converse, 4 average
//   target frame     0 absolute (ECI), 1 relative (reference vehicle's body)
//   relative source  0 none, 1 LOS, 2 estimates;   attitude source 0 none, 1 own estimate, 2 from chief
//   estimator        0 MEKF, 1 q-method, 2 TRIAD
//   decision kind    0 vehicle-lost, 1 chief-promoted, 2 phase-change, 3 wheel-reset-commanded,
//                    4 wheel-reset-complete, 5 estimator-change-commanded, 6 estimator-change-complete,
//                    7 relative-source-changed, 8 report-missing, 9 report-restored
//   pair status      0 ok, 1 no LOS, 2 no valid set
// Health flag bits (the same as messaging::HealthFlag).
inline constexpr std::uint32_t kHealthEstimatorDiverged = 1u << 0;
inline constexpr std::uint32_t kHealthWheelSaturated = 1u << 1;
inline constexpr std::uint32_t kHealthSensorFault = 1u << 2;
inline constexpr std::uint32_t kHealthLosLost = 1u << 3;

inline constexpr std::size_t kMaxWheelsOnWire = 8;    // bound of wheel_speed_rad_s (IDL sequence<double, 8>)
inline constexpr std::size_t kMaxLosPerReport = 31;   // bound of VehicleReportValue::los (IDL sequence<LosMeasurement, 31>)
static_assert(kMaxFormationSize == kMaxLosPerReport + 1, "a formation's vehicle reports the lines of sight to all others");

// A vehicle's beacon at one tick: its TRUE position, which the other vehicles' focal-plane model
// images (the beam model needs the geometry; no estimate is involved).
struct BeaconEmission {
  std::int64_t tick = 0;
  std::uint32_t vehicle_id = 0;
  std::array<double, 3> r_eci_m{};
};

// One focal-plane LOS of the observer (coordinator::los_from_beacon of a vehicle::BeaconReading).
struct LosValue {
  std::uint32_t observer_id = 0;
  std::uint32_t target_id = 0;
  double alpha_focal = 0.0;                            // image plane of the head that took it
  double beta_focal = 0.0;
  std::array<double, 3> los_observer_body{0, 0, 1};    // unit LOS observer → target, observer body axes
  std::array<double, 9> los_covariance_body{};         // Ω in body axes, 3×3 row-major
};

// What a vehicle tells the coordinator at tick k (coordinator::VehicleReport as plain values).
struct VehicleReportValue {
  std::int64_t tick = 0;
  std::uint32_t vehicle_id = 0;
  bool has_inertial_attitude = true;              // false: q_body_eci is not used (§VII deputy)
  std::array<double, 4> q_body_eci{0, 0, 0, 1};   // estimated attitude, [q1 q2 q3 q4]
  std::array<double, 3> w_body_rad_s{};           // estimated body rate, body axes
  std::vector<double> wheel_speed_rad_s;          // ≤ kMaxWheelsOnWire
  std::uint32_t health_flags = 0;                 // kHealth* bits
  std::int32_t active_estimator = 0;              // estimator code
  std::vector<LosValue> los;                      // ascending target id, ≤ kMaxLosPerReport
};

// The coordinator's command for one vehicle (coordinator::VehicleCommand as plain values).
struct VehicleCommandValue {
  std::int64_t tick = 0;  // the coordinator tick k that produced it; the vehicle applies it at k+1
  std::uint32_t vehicle_id = 0;
  std::int32_t kind = 0;   // target kind code
  std::int32_t frame = 0;  // target frame code
  std::array<double, 4> q_body_ref{0, 0, 0, 1};
  bool target_valid = true;
  std::array<double, 3> w_body_ref_rad_s{};
  std::uint32_t reference_vehicle_id = 0;
  std::int32_t relative_source = 0;
  std::array<double, 4> q_body_chief_measured{0, 0, 0, 1};
  std::int32_t attitude_source = 0;
  std::array<double, 4> q_body_eci_used{0, 0, 0, 1};
  bool supplied_attitude_valid = false;
  std::array<double, 4> q_supplied_body_eci{0, 0, 0, 1};
  bool wheel_reset = false;
  bool estimator_change = false;
  std::int32_t estimator = 0;  // requested estimator code when estimator_change
  bool stale = false;
  std::string strategy;        // strategy name (≤ 32 characters)
};

struct VehicleTickInput {
  std::int64_t tick = 0;
  std::vector<BeaconEmission> beacons;  // the other active vehicles', stamped `tick`, ascending id
  bool has_command = false;             // a command of tick − 1 for this vehicle
  VehicleCommandValue command;
};

struct VehicleTickOutput {
  VehicleReportValue report;  // stamped tick k
  BeaconEmission beacon;      // stamped k + 1
};

struct DecisionValue {
  std::int64_t tick = 0;
  std::int32_t kind = 0;  // decision kind code
  std::uint32_t vehicle_id = 0;
  std::string reason;
};

struct RelativeAttitudeValue {
  std::uint32_t first_id = 0;   // first < second
  std::uint32_t second_id = 0;
  std::int32_t status = 0;      // pair status code
  bool valid = false;
  std::array<double, 4> q_second_first{0, 0, 0, 1};  // q̄_{second,first}
  std::array<std::uint32_t, 3> vehicle_set{};         // {chief, d1, d2} of the triple used
};

struct EstimatorRequestValue {
  std::uint32_t vehicle_id = 0;
  std::int32_t estimator = 0;
};

struct CoordinatorTickInput {
  std::int64_t tick = 0;
  std::vector<VehicleReportValue> reports;   // stamped `tick`, ascending unique id
  std::vector<std::uint32_t> lost;           // declared lost at this tick by the process layer
  std::vector<EstimatorRequestValue> estimator_requests;
};

struct CoordinatorTickOutput {
  std::int64_t tick = 0;
  std::int32_t strategy = 0;
  std::int32_t phase = 0;
  std::uint32_t chief = 0;
  std::vector<std::uint32_t> active;              // ascending
  std::vector<VehicleCommandValue> commands;      // one per active vehicle, ascending
  std::vector<RelativeAttitudeValue> relative;    // every pair first < second, lexicographic
  std::vector<DecisionValue> decisions;           // in the order taken
  std::int32_t ignored_reports = 0;
};

// Conversions between the plain values and the coordinator's model types (exact: doubles copied).
coordinator::VehicleReport to_model(const VehicleReportValue& r);
VehicleCommandValue to_value(const coordinator::VehicleCommand& c, std::int64_t tick, const std::string& strategy);
coordinator::VehicleCommand to_model(const VehicleCommandValue& c);

// ---------------------------------------------------------------------------------------------
// Controller mode written to telemetry (column controller_mode).
enum class ControllerMode : std::int32_t {
  kNone = 0,            // no controller
  kMlqrWheels = 1,
  kMlqrThrusters = 2,
  kWheelReset = 3,
  kIdle = 4,            // a controller but no attitude estimate yet: actuators off
};

// One spacecraft: plant (truth, actuators, sensors), estimator, controller, telemetry.
class VehicleNode {
 public:
  // Throws std::out_of_range when the scenario has no such vehicle. telemetry_csv: the file to
  // write (created, truncated); empty = no telemetry (benchmarks).
  VehicleNode(const Scenario& scenario, VehicleId id, const std::string& telemetry_csv = "");
  ~VehicleNode();
  VehicleNode(VehicleNode&&) noexcept;
  VehicleNode& operator=(VehicleNode&&) noexcept;

  VehicleId id() const;
  // The beacon emission stamped 0 (the initial truth position).
  BeaconEmission initial_beacon() const;
  // Tick k (k = 0, 1, … in order). Throws std::invalid_argument when k is out of order, a beacon is
  // not stamped k, not ascending or is this vehicle's own, or the command is not stamped k − 1 or
  // is for another vehicle.
  VehicleTickOutput tick(std::int64_t k, const VehicleTickInput& input);
  // Starts the telemetry file now (created, truncated) for a node constructed without one: a
  // process opens it only once the run has admitted it, so that a refused duplicate cannot truncate
  // the file of the vehicle it duplicates. Throws std::logic_error after the first tick or when a
  // file is already open.
  void open_telemetry(const std::string& telemetry_csv);
  // Flushes and closes the telemetry file (also done by the destructor, which cannot report errors).
  void finish();

  std::int64_t next_tick() const;
  const vehicle::VehiclePlant& plant() const;
  static std::vector<std::string> telemetry_columns(const VehicleSpec& spec);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The group coordinator: coordinator::GroupCoordinator with the plain-value boundary.
class CoordinatorNode {
 public:
  // Throws std::invalid_argument when the scenario has no [coordinator].
  explicit CoordinatorNode(const Scenario& scenario, const std::string& telemetry_csv = "");
  ~CoordinatorNode();
  CoordinatorNode(CoordinatorNode&&) noexcept;
  CoordinatorNode& operator=(CoordinatorNode&&) noexcept;

  // Tick k (in order). Reports must be stamped k, ascending unique id (std::invalid_argument).
  CoordinatorTickOutput tick(std::int64_t k, const CoordinatorTickInput& input);
  // As VehicleNode::open_telemetry (a second coordinator refused by the run must not truncate the
  // file of the first).
  void open_telemetry(const std::string& telemetry_csv);
  void finish();

  static std::vector<std::string> telemetry_columns(const Scenario& scenario);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Names of the vehicle pairs in formation files: for three vehicles a < b < c the cyclic
// "b-a", "a-c", "c-b" of §VIII (σ21, σ13, σ32); otherwise every "j-i" with i < j.
// pair.first / second: the attitude q̄_{first,second} the name denotes ("2-1" → q̄₂₁).
struct PairName {
  std::string name;
  VehicleId first = 0;
  VehicleId second = 0;
};
std::vector<PairName> formation_pairs(const std::vector<VehicleId>& ids);
// The pairs whose relative attitude the coordinator determines and writes (rel_<name>_* columns of
// coordinator.csv): every formation pair, or with `relative_pairs = "chief"` those of the
// scenario's chief (a promoted chief's pairs are determined, but have no columns).
std::vector<PairName> coordinator_pairs(const Scenario& sc);

}  // namespace formsim::sim
