#pragma once
// One vehicle's plant: the truth state and dynamics, its actuators and its sensor suite, filled from
// one plain parameter struct (the scenario loader fills it from TOML). Pure model: no clock, no
// global, no I/O; the caller supplies the Sun position and the other vehicles' beacons each tick.
//
// Tick k (period Ts = dynamics.period_s):
//   readings_k = plant.sense(env_k)        sensors sample the truth x_k
//   command_k  = estimator/controller(readings_k)
//   plant.step(command_k)                  x_k → x_{k+1} (actuator inputs held over Ts)
// Readings contain only what the sensors measured (plus their stated noise levels and mountings);
// the truth is read through truth().
//
// Random streams: Rng::for_stream(scenario_seed, vehicle_index, source) per sensor (kSunSensor,
// kHorizonSensor, kStarTracker, kGyro, kGps, kBeaconSensor). Each enabled sensor draws a fixed count
// of numbers per sense() call whether or not it has data (sensors.hpp, beacon.hpp: two per beacon
// target given); a disabled sensor draws none. Equal seeds and inputs give equal bits.
// The gravity gradient and a constant torque need only the truth (inside the RK4 stages). The
// environment torques (SRP, drag, residual dipole: environment_torques.hpp, each opt-in) need the
// Sun and the field: sense(env) evaluates them at tick k's truth and step() holds them over Ts, like
// the thruster torque (they change on the orbit's time scale, the attitude by < 0.01 rad per Ts).
// Magnetometer and magnetorquers (magnetic_control.hpp, both opt-in): the magnetometer reads
// env.b_eci_t at tick k's attitude (stream kMagnetometer, three draws per call); the magnetorquers'
// torque m × B uses the same true field in body axes at tick k and is held over Ts.
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "environment/constants.hpp"
#include "vehicle/beacon.hpp"
#include "vehicle/dynamics.hpp"
#include "vehicle/environment_torques.hpp"
#include "vehicle/magnetic_control.hpp"
#include "vehicle/measurements.hpp"
#include "vehicle/random.hpp"
#include "vehicle/sensors.hpp"
#include "vehicle/thruster.hpp"
#include "vehicle/wheel.hpp"

namespace formsim::vehicle {

// Which instruments the vehicle carries (§VII: deputies may lack the inertial package).
struct SensorSuite {
  bool sun_sensor = true;
  bool horizon_sensor = true;
  bool star_tracker = true;
  bool gyro = true;
  bool gps = true;
  bool beacon_sensor = true;
  bool wheel_tachometer = true;  // error-free wheel speeds and torques (§VIII "free-error sensors")
  bool magnetometer = false;     // three-axis, IGRF-14 field (opt-in: not in the seed's suite)
};

struct PlantParams {
  std::uint64_t scenario_seed = 0;
  std::uint32_t vehicle_index = 0;
  DynamicsParams dynamics;            // inertia, wheel axes + Table 1, disturbances, gravity, Ts, substeps
  // The wheel the onboard WheelDriver compensates (friction, eq. 5–7); empty: dynamics.wheel. A
  // Monte-Carlo dispersion of the true friction keeps the nominal wheel here.
  std::optional<ReactionWheelParams> driver_wheel;
  ThrusterParams thrusters;           // Table 2
  SensorSuite sensors;
  SunSensorParams sun_sensor;         // Table 3 defaults
  HorizonSensorParams horizon_sensor;
  StarTrackerParams star_tracker;
  GyroParams gyro;                    // sample_period_s must equal dynamics.period_s
  GpsParams gps;
  BeaconSensorParams beacon_sensor;
  EnvironmentTorqueParams environment_torques;  // SRP, drag, residual dipole; all off by default
  MagnetometerParams magnetometer;    // used when sensors.magnetometer
  bool magnetorquers = false;         // three orthogonal torque rods along body x, y, z (opt-in)
  MagnetorquerParams magnetorquer;    // their per-axis dipole limits
  DynamicsState initial_state;        // wheel_speed_rad_s may be left empty: all wheels at rest
};

enum class WheelCommandKind {
  kTorque,     // N·m per wheel (net torque wanted; through the WheelDriver for the motor model)
  kDutyCycle,  // duty cycle in [−1, 1] per wheel (induction-motor model only)
};

struct ActuatorCommand {
  WheelCommandKind wheel_kind = WheelCommandKind::kTorque;
  WheelVector wheel;                              // size = wheel count (empty = all zero)
  Vec3 thruster_torque_body_nm = Vec3::Zero();    // commanded, body axes
  Vec3 dipole_body_a_m2 = Vec3::Zero();           // commanded magnetorquer dipole (needs magnetorquers)
};

// What the actuators actually did during the last step (truth, for telemetry).
struct AppliedActuation {
  WheelVector wheel_duty_cycle;                   // after driver, clamp and dead zone (motor); empty for ideal
  WheelVector wheel_torque_mean_nm;               // mean net torque on each wheel over Ts
  Vec3 thruster_torque_body_nm = Vec3::Zero();    // after saturation / quantisation
  Vec3 dipole_body_a_m2 = Vec3::Zero();           // after the per-axis limit
  Vec3 magnetorquer_torque_body_nm = Vec3::Zero(); // m × B_body at the tick, held over Ts
};

// The environment at this tick, supplied by the caller (environment/ Sun model etc.).
struct PlantEnvironment {
  Vec3 r_sun_eci_m = Vec3(environment::kAstronomicalUnitM, 0.0, 0.0);  // §VIII: 21 March, Sun on ECI x
  std::vector<BeaconTarget> beacons;                    // other vehicles, ascending vehicle id
  // Moon (ECI, m) for the star tracker's Moon cone; NaN: no Moon model (the cone is not applied).
  Vec3 r_moon_eci_m = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  // Geomagnetic field at the vehicle (ECI, T) for the residual-dipole torque, the magnetometer and
  // the magnetorquers; NaN: none given.
  Vec3 b_eci_t = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
};

class VehiclePlant {
 public:
  explicit VehiclePlant(const PlantParams& params);

  const PlantParams& params() const { return p_; }
  const AttitudeDynamics& dynamics() const { return dynamics_; }
  const Thrusters& thrusters() const { return thrusters_; }
  int wheel_count() const { return dynamics_.wheel_count(); }

  const DynamicsState& truth() const { return x_; }
  std::int64_t tick() const { return tick_; }
  const AppliedActuation& last_applied() const { return applied_; }
  // Truth of the gyro's random-walk drift β (the gyro's constant bias is in params().gyro).
  const Vec3& gyro_random_walk_rad_s() const { return gyro_.random_walk_rad_s(); }
  // Sun visible from the vehicle at the current truth, with params().sun_sensor.shadow (eclipse.hpp).
  bool sunlit(const Vec3& r_sun_eci_m) const;
  // The environment torques evaluated by the last sense() and applied by the next step().
  const EnvironmentTorques& environment_torques() const { return env_torques_; }

  // Sensors sample the current truth (and the environment torques are evaluated there). Throws
  // std::invalid_argument when the residual dipole, the magnetometer or the magnetorquers are on and
  // env.b_eci_t is not finite. `out` is overwritten; its beacon vector's capacity is reused,
  // so after the first call no heap allocation happens while the beacon count does not grow.
  void sense(const PlantEnvironment& env, SensorReadings& out);
  SensorReadings sense(const PlantEnvironment& env);

  // Apply the command over one period and advance the truth to the next tick.
  // Throws std::invalid_argument on a wrong wheel-vector size, a non-finite command, or a duty-cycle
  // command to ideal wheels, or a dipole command without magnetorquers.
  const DynamicsState& step(const ActuatorCommand& command);

 private:
  PlantParams p_;
  AttitudeDynamics dynamics_;
  ReactionWheel wheel_model_;
  WheelDriver driver_;
  Thrusters thrusters_;
  SunSensor sun_;
  HorizonSensor horizon_;
  StarTracker star_tracker_;
  Gyro gyro_;
  Gps gps_;
  BeaconSensor beacon_;
  Magnetometer magnetometer_;
  Vec3 b_body_true_t_ = Vec3::Zero();  // the true field at the last sense(), body axes
  DynamicsState x_;
  std::int64_t tick_ = 0;
  AppliedActuation applied_;
  WheelVector last_wheel_torque_;
  EnvironmentTorques env_torques_;
};

}  // namespace formsim::vehicle
