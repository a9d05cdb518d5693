#include "vehicle/plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "environment/eclipse.hpp"

namespace formsim::vehicle {

namespace {

const PlantParams& checked(const PlantParams& p) {
  const double ts = p.dynamics.period_s;
  if (!(std::abs(p.gyro.sample_period_s - ts) <= 1e-12 * ts))
    throw std::invalid_argument("PlantParams.gyro.sample_period_s must equal dynamics.period_s");
  const DynamicsState& x = p.initial_state;
  const Eigen::Index n = p.dynamics.wheel_axes_body.cols();
  if (x.wheel_speed_rad_s.size() != 0 && x.wheel_speed_rad_s.size() != n)
    throw std::invalid_argument("PlantParams.initial_state.wheel_speed_rad_s must be empty or have one entry per wheel");
  if (!x.q_body_eci.is_unit(1e-9))
    throw std::invalid_argument("PlantParams.initial_state.q_body_eci must be a unit quaternion");
  if (!x.w_body_rad_s.allFinite() || !x.wheel_speed_rad_s.allFinite() || !x.v_eci_m_s.allFinite())
    throw std::invalid_argument("PlantParams.initial_state must be finite");
  if (!x.r_eci_m.allFinite() || x.r_eci_m.norm() <= 0.0)
    throw std::invalid_argument("PlantParams.initial_state.r_eci_m must be finite and non-zero");
  try {
    validate(p.environment_torques);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("PlantParams.environment_torques: ") + e.what());
  }
  for (int i = 0; i < 3; ++i)
    if (!(p.magnetorquer.max_dipole_a_m2[i] > 0.0 && std::isfinite(p.magnetorquer.max_dipole_a_m2[i])))
      throw std::invalid_argument("PlantParams.magnetorquer.max_dipole_a_m2 must be finite and > 0 on every axis");
  return p;
}

Rng stream(const PlantParams& p, NoiseStream s) { return Rng::for_stream(p.scenario_seed, p.vehicle_index, s); }

}  // namespace

VehiclePlant::VehiclePlant(const PlantParams& params)
    : p_(checked(params)),
      dynamics_(p_.dynamics),
      wheel_model_(p_.dynamics.wheel),
      driver_(p_.driver_wheel.value_or(p_.dynamics.wheel)),
      thrusters_(p_.thrusters, p_.dynamics.period_s),
      sun_(p_.sun_sensor, stream(p_, NoiseStream::kSunSensor)),
      horizon_(p_.horizon_sensor, stream(p_, NoiseStream::kHorizonSensor)),
      star_tracker_(p_.star_tracker, stream(p_, NoiseStream::kStarTracker)),
      gyro_(p_.gyro, stream(p_, NoiseStream::kGyro)),
      gps_(p_.gps, stream(p_, NoiseStream::kGps)),
      beacon_(p_.beacon_sensor, stream(p_, NoiseStream::kBeaconSensor)),
      magnetometer_(p_.magnetometer, stream(p_, NoiseStream::kMagnetometer)),
      x_(p_.initial_state) {
  x_.q_body_eci = x_.q_body_eci.normalized();
  const int n = dynamics_.wheel_count();
  if (x_.wheel_speed_rad_s.size() == 0) x_.wheel_speed_rad_s = WheelVector::Zero(n);
  last_wheel_torque_ = WheelVector::Zero(n);
  applied_.wheel_torque_mean_nm = WheelVector::Zero(n);
  if (p_.dynamics.wheel.model == WheelModel::kInductionMotor) applied_.wheel_duty_cycle = WheelVector::Zero(n);
}

bool VehiclePlant::sunlit(const Vec3& r_sun_eci_m) const {
  if (p_.sun_sensor.shadow == ShadowModel::kCylindrical) return !environment::occulted_seed001(x_.r_eci_m, r_sun_eci_m);
  return environment::illuminated_fraction(x_.r_eci_m, r_sun_eci_m) >= p_.sun_sensor.min_sun_fraction;
}

void VehiclePlant::sense(const PlantEnvironment& env, SensorReadings& out) {
  const Quaternion& q = x_.q_body_eci;
  const EnvironmentTorqueParams& et = p_.environment_torques;
  if (et.any()) {
    if (et.residual_dipole && !env.b_eci_t.allFinite())
      throw std::invalid_argument("PlantEnvironment.b_eci_t must be finite with the residual dipole on");
    env_torques_ = vehicle::environment_torques(et, q, x_.r_eci_m, x_.v_eci_m_s, env.r_sun_eci_m, env.b_eci_t);
  }
  if (p_.sensors.magnetometer || p_.magnetorquers) {
    if (!env.b_eci_t.allFinite())
      throw std::invalid_argument("PlantEnvironment.b_eci_t must be finite with the magnetometer or magnetorquers on");
    b_body_true_t_ = attitude_matrix(q) * env.b_eci_t;
  }
  out.magnetometer = MagnetometerReading{};
  if (p_.sensors.magnetometer) out.magnetometer = magnetometer_.read(q, env.b_eci_t);
  out.sun = VectorReading{};
  out.earth = VectorReading{};
  out.star_tracker = StarTrackerReading{};
  out.gyro = GyroReading{};
  out.gps = GpsReading{};
  out.wheels.valid = false;
  if (p_.sensors.sun_sensor) {
    const Vec3 to_sun = p_.sun_sensor.albedo > 0.0 ? albedo_biased_sun_direction(x_.r_eci_m, env.r_sun_eci_m, p_.sun_sensor.albedo)
                                                   : Vec3((env.r_sun_eci_m - x_.r_eci_m).normalized());
    out.sun = sun_.measure(q, to_sun, sunlit(env.r_sun_eci_m));
  }
  if (p_.sensors.horizon_sensor) out.earth = horizon_.measure(q, x_.r_eci_m, x_.w_body_rad_s);
  if (p_.sensors.star_tracker) {
    const bool blinded = p_.star_tracker.has_exclusions() &&
                         star_tracker_exclusion(p_.star_tracker, q, x_.r_eci_m, env.r_sun_eci_m, env.r_moon_eci_m).blinded;
    out.star_tracker = star_tracker_.measure(q, blinded);
  }
  if (p_.sensors.gyro) out.gyro = gyro_.measure(x_.w_body_rad_s);
  if (p_.sensors.gps) out.gps = gps_.measure(x_.r_eci_m);
  if (p_.sensors.beacon_sensor) {
    beacon_.measure_all(q, x_.r_eci_m, env.beacons, out.beacons);
  } else {
    out.beacons.clear();
  }
  if (p_.sensors.wheel_tachometer) {
    out.wheels.valid = true;
    out.wheels.speed_rad_s = x_.wheel_speed_rad_s;
    out.wheels.torque_mean_nm = last_wheel_torque_;
  } else {
    out.wheels.speed_rad_s.resize(0);
    out.wheels.torque_mean_nm.resize(0);
  }
}

SensorReadings VehiclePlant::sense(const PlantEnvironment& env) {
  SensorReadings out;
  sense(env, out);
  return out;
}

const DynamicsState& VehiclePlant::step(const ActuatorCommand& command) {
  const int n = dynamics_.wheel_count();
  WheelVector wheel_cmd = command.wheel.size() == 0 ? WheelVector::Zero(n) : command.wheel;
  if (wheel_cmd.size() != n) throw std::invalid_argument("ActuatorCommand.wheel must be empty or have one entry per wheel");
  if (!wheel_cmd.allFinite()) throw std::invalid_argument("ActuatorCommand.wheel must be finite");
  if (!command.thruster_torque_body_nm.allFinite())
    throw std::invalid_argument("ActuatorCommand.thruster_torque_body_nm must be finite");

  WheelVector wheel_input;
  if (p_.dynamics.wheel.model == WheelModel::kIdeal) {
    if (command.wheel_kind == WheelCommandKind::kDutyCycle)
      throw std::invalid_argument("ActuatorCommand.wheel_kind: duty cycles need the induction-motor wheel model");
    wheel_input = wheel_cmd;
  } else {
    wheel_input = command.wheel_kind == WheelCommandKind::kTorque ? driver_.duty_cycles(wheel_cmd, x_.wheel_speed_rad_s)
                                                                  : wheel_cmd;
    applied_.wheel_duty_cycle.resize(n);
    for (int k = 0; k < n; ++k) applied_.wheel_duty_cycle[k] = wheel_model_.effective_duty(wheel_input[k]);
  }
  if (!command.dipole_body_a_m2.allFinite()) throw std::invalid_argument("ActuatorCommand.dipole_body_a_m2 must be finite");
  if (!p_.magnetorquers && !command.dipole_body_a_m2.isZero(0.0))
    throw std::invalid_argument("ActuatorCommand.dipole_body_a_m2: the vehicle has no magnetorquers");
  const Vec3 thruster_torque = thrusters_.update(command.thruster_torque_body_nm);
  Vec3 external = thruster_torque;
  // Each model off adds nothing, so that the bits are those without it.
  if (p_.environment_torques.any()) external = thruster_torque + env_torques_.total();
  if (p_.magnetorquers) {
    applied_.dipole_body_a_m2 = saturate_dipole(command.dipole_body_a_m2, p_.magnetorquer);
    applied_.magnetorquer_torque_body_nm = applied_.dipole_body_a_m2.cross(b_body_true_t_);  // τ = m × B
    external += applied_.magnetorquer_torque_body_nm;
  }
  const DynamicsStepReport report = dynamics_.step(x_, wheel_input, external);

  applied_.thruster_torque_body_nm = thruster_torque;
  applied_.wheel_torque_mean_nm = report.wheel_torque_mean_nm;
  last_wheel_torque_ = report.wheel_torque_mean_nm;
  ++tick_;
  return x_;
}

}  // namespace formsim::vehicle
