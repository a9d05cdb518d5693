#pragma once
// A scenario: everything a run needs, read from one TOML file (format: scenarios/README.md).
//
// load_scenario() reads the file through sim/toml_reader.hpp, so every error names file:line, the
// key path and the problem; keys no reader asked for are rejected. Defaults are Santos's values
// (§II Tables 1–3, §III inertia and orbit, §VIII filter settings), so a scenario states only what
// differs from the paper. The result is a plain value: the nodes (sim/node.hpp) copy what they
// need from it and never share it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/group_coordinator.hpp"
#include "environment/constants.hpp"
#include "environment/time.hpp"
#include "vehicle/mekf.hpp"
#include "vehicle/mlqr.hpp"
#include "vehicle/plant.hpp"
#include "vehicle/qmethod.hpp"
#include "vehicle/rate_ekf.hpp"

namespace formsim::sim {

using VehicleId = std::uint32_t;

// Where the Sun is (truth and onboard knowledge use the same model).
enum class SunModel {
  kFixed,     // §VIII: 1 AU on ECI +x ("21 March"), constant
  kCircular,  // §III eq. 12: circular 1 AU orbit inclined 23.4°, ν = 0 at sun_equinox_utc
  kAlmanac,   // Nguyen, §4.2 low-precision Sun (mean equator of date, taken as ECI)
  kPrecise,   // ERFA eraEpv00, apparent, GCRS
};
// Shadow test of the Sun sensor (vehicle/sensors.hpp ShadowModel).
enum class EclipseModel {
  kNone,         // the Sun sensor always has data
  kCylindrical,  // §III eq. 11 (default)
  kConical,      // umbra/penumbra, data while ≥ eclipse_min_sun_fraction of the disk is visible
};

enum class AttitudeEstimator {
  kQMethod,   // eq. 19–23, Sun + Earth every tick (deterministic observer)
  kTriad,     // eq. 82–84 with Sun first (more accurate) and Earth
  kMekf,      // eq. 25–43
  kRelative,  // no inertial attitude sensor: the coordinator-supplied q̄ of tick k−1, propagated
              // one tick with the gyro (§VII q̄_v = q̄_vc ⊗ q̄_c)
};
enum class RateEstimator {
  kGyro,  // the gyro reading (plus the MEKF drift estimate when the MEKF runs)
  kEkf,   // the rate EKF of eq. 24
};

struct EstimatorSpec {
  AttitudeEstimator attitude = AttitudeEstimator::kMekf;
  RateEstimator rate = RateEstimator::kGyro;
  // Observations the MEKF uses (each needs its sensor enabled).
  bool use_sun = true;
  bool use_earth = true;
  bool use_star_tracker = false;
  bool use_magnetometer = false;  // model field (IGRF-14 at the GPS position) as the reference
  vehicle::MekfParameters mekf;          // dt_s set from the scenario step
  vehicle::QMethodObserverParameters qmethod;
  vehicle::RateEkfParameters rate_ekf;   // dt_s and inertia set from the scenario
  // Initial MEKF / relative estimate: q_initial if given, otherwise the true initial attitude
  // rotated by initial_error_rad about initial_error_axis (drawn from the vehicle's kInitialState
  // stream when not given, so Monte-Carlo seeds vary it).
  std::optional<vehicle::Quaternion> q_initial;
  double initial_error_rad = 0.0;
  std::optional<vehicle::Vec3> initial_error_axis;
  vehicle::Vec3 initial_gyro_drift_rad_s = vehicle::Vec3::Zero();  // d̂₀ (gyro reads ω + d); μ₀ = −d̂₀
};

enum class ControllerKind {
  kNone,        // no actuation
  kMlqr,        // supervisor + LQR (§V), wheels or thrusters
  kWheelReset,  // wheels to rest with K_w = I^w/τ, thrusters hold the attitude (§V)
};

// The magnetorquers' law (vehicle/magnetic_control.hpp), run by the vehicle beside its controller.
enum class MagneticLaw {
  kNone,          // no magnetorquers, or their law switched off
  kCrossProduct,  // momentum management: m = B × (−k h_w) / ‖B‖² (wheels, tachometer, magnetometer)
  kBdot,          // detumble: m = −k Ḃ from successive magnetometer readings (controller kind "none")
  kBdotGyro,      // detumble: m = k ω × B, ω the gyro reading (controller kind "none")
};

struct ControllerSpec {
  ControllerKind kind = ControllerKind::kNone;
  vehicle::ActuatorMode actuator = vehicle::ActuatorMode::kWheels;
  vehicle::LqrWeights thruster_weights = vehicle::kThrusterWeights;
  vehicle::LqrWeights wheel_weights = vehicle::kWheelWeights;
  vehicle::SupervisorParameters supervisor;
  double wheel_reset_time_constant_s = 40.0;  // τ (§V: pole at −1/40 s⁻¹)
  bool wheel_reset_compensate = true;
  MagneticLaw magnetic_law = MagneticLaw::kNone;  // [vehicle.magnetorquers] law
  double magnetic_gain = 0.0;  // k: s⁻¹ (cross-product), A·m²·s/T (B-dot forms)
};

// An absolute attitude target, active from start_s until the next one.
struct TargetSpec {
  double start_s = 0.0;
  vehicle::Quaternion q_target_eci;
};

struct VehicleSpec {
  VehicleId id = 1;
  vehicle::PlantParams plant;    // scenario_seed / vehicle_index are set by the node
  // The inertia the controller's model uses when it differs from the plant's (a dispersed plant,
  // sim/dispersions.hpp); empty: the plant's.
  std::optional<vehicle::Mat3> onboard_inertia_kg_m2;
  EstimatorSpec estimator;
  ControllerSpec controller;
  std::vector<TargetSpec> targets;  // ascending start_s; empty: hold the initial attitude
  bool relative_orbit = false;      // placed by [vehicle.relative_orbit] (LVLH of its reference orbit)
  // Telemetry of the orbit (opt-in: `orbit_telemetry = true` or any relative_orbit): r_eci_{x,y,z}_m
  // and separation_<id>_m to every other vehicle (from the beacons of that tick).
  bool orbit_telemetry = false;
  std::vector<VehicleId> separation_to;  // ascending
};

struct CoordinatorSpec {
  coordinator::CoordinatorConfig config;
  double alignment_threshold_rad = environment::kDegToRad;  // 1° (§VII), for alignment_time_s
};

// Bounds of a scenario: every vehicle writes a telemetry file, and a formation's vehicle reports
// the lines of sight to at most kMaxLosPerReport = 31 others (sim/node.hpp); the coordinator's
// GroupTargets carries at most 32 targets (idl/formsim.idl).
inline constexpr std::size_t kMaxScenarioVehicles = 256;
inline constexpr std::size_t kMaxFormationSize = 32;

// [dispersions]: 1σ of what each Monte-Carlo run draws per vehicle (sim/dispersions.hpp); 0 = none.
struct DispersionSpec {
  double inertia_percent = 0.0;         // each principal moment J_ii × (1 + σ/100 g)
  double inertia_product_kg_m2 = 0.0;   // each product term J_ij (i < j) + σ g, kept symmetric
  double initial_attitude_deg = 0.0;    // true initial attitude rotated by a vector of σ per axis
  double initial_rate_deg_s = 0.0;      // + σ g per axis on the true initial rate
  double sensor_noise_percent = 0.0;    // each sensor's noise σ × (1 + σ/100 g), one draw per sensor
  double thruster_magnitude_percent = 0.0;  // T_max × (1 + σ/100 g)
  double sensor_misalignment_deg = 0.0;     // Sun and horizon sensor axes rotated by σ per axis (truth)
  double wheel_friction_percent = 0.0;      // Coulomb and viscous friction × (1 + σ/100 g) each (truth)
  double beacon_noise_percent = 0.0;        // the LOS sensor's σ_m × (1 + σ/100 g) (truth)
  double formation_offset_m = 0.0;          // initial position + σ g per ECI axis (velocity kept)
  double star_tracker_misalignment_deg = 0.0;  // star tracker axes rotated by σ per axis (truth)
  double gyro_misalignment_deg = 0.0;          // gyro axes rotated by σ per axis (truth)
  bool any() const;
};

struct Scenario {
  std::string name;  // file stem unless `name` is given
  std::string description;
  std::string file;  // as given to load_scenario
  environment::CalendarDateTime epoch_utc;
  double duration_s = 60.0;
  double step_s = 0.1;  // Ts
  int substeps = 4;     // RK4 substeps per tick
  std::uint64_t seed = 1;
  double steady_state_start_s = 0.0;
  double settle_threshold_rad = 0.1 * environment::kDegToRad;
  SunModel sun_model = SunModel::kFixed;
  environment::CalendarDateTime sun_equinox_utc;  // kCircular: ν = 0 here (default: the epoch)
  EclipseModel eclipse_model = EclipseModel::kCylindrical;
  double eclipse_min_sun_fraction = 0.5;
  bool orbit_telemetry = false;  // opt-in orbit and geometry columns (VehicleSpec::orbit_telemetry)
  std::vector<VehicleSpec> vehicles;  // ascending unique id
  std::optional<CoordinatorSpec> coordinator;
  DispersionSpec dispersions;

  std::int64_t ticks() const;  // round(duration_s / step_s)
  const VehicleSpec& vehicle(VehicleId id) const;  // throws std::out_of_range
  std::vector<VehicleId> vehicle_ids() const;
};

// The Moon (ERFA-based precise model, GCRS taken as ECI, m) at t seconds after the epoch, for the
// star tracker's Moon exclusion cone.
vehicle::Vec3 moon_position_eci_m(const environment::TimeScales& epoch, double t_s);

// Throws ScenarioError (sim/toml_reader.hpp) naming file, line, key and problem.
Scenario load_scenario(const std::string& path);
// The file with `--set KEY=VALUE` overrides applied in order (TomlDocument::set), then read and
// validated exactly like the file.
struct ScenarioOverride {
  std::string key;
  std::string value;
};
Scenario load_scenario(const std::string& path, const std::vector<ScenarioOverride>& overrides);
Scenario parse_scenario(const std::string& text, const std::string& name);

// The Sun position (ECI, m) of the scenario's model at t seconds after the epoch. Deterministic:
// the same scenario and t give the same bits in every process.
class SunEphemeris {
 public:
  explicit SunEphemeris(const Scenario& scenario);
  vehicle::Vec3 position_eci_m(double t_s) const;

 private:
  SunModel model_;
  environment::TimeScales epoch_;
  double equinox_offset_s_ = 0.0;  // epoch − equinox (kCircular)
};

// Stable names used in files and telemetry codes.
const char* to_string(SunModel m);
const char* to_string(EclipseModel m);
const char* to_string(AttitudeEstimator e);
const char* to_string(ControllerKind c);
const char* to_string(MagneticLaw m);

}  // namespace formsim::sim
