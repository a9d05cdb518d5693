#include "sim/node.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "coordinator/relative_attitude.hpp"
#include "environment/constants.hpp"
#include "environment/earth.hpp"
#include "environment/igrf.hpp"
#include "environment/time.hpp"
#include "vehicle/triad.hpp"

namespace formsim::sim {

namespace {

using vehicle::Quaternion;
using vehicle::Vec3;
using vehicle::WheelVector;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using environment::kRadToDeg;

// The telemetry file of a node: opened once, before its first tick; closed by finish().
void open_telemetry_once(std::unique_ptr<CsvWriter>& csv, std::int64_t next_tick, const std::string& path,
                         std::vector<std::string> columns, const std::string& who) {
  if (csv || next_tick != 0) throw std::logic_error(who + ": telemetry opened twice or after the first tick");
  csv = std::make_unique<CsvWriter>(path, std::move(columns));
}
void close_telemetry(std::unique_ptr<CsvWriter>& csv) {
  if (csv) {
    csv->close();
    csv.reset();
  }
}

std::array<double, 4> arr(const Quaternion& q) { return {q[0], q[1], q[2], q[3]}; }
std::array<double, 3> arr(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Quaternion quat(const std::array<double, 4>& a) { return Quaternion(a[0], a[1], a[2], a[3]); }
Vec3 vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

std::int32_t code(coordinator::EstimatorKind k) { return static_cast<std::int32_t>(k); }

coordinator::EstimatorKind estimator_kind(std::int32_t c) {
  if (c < 0 || c > 2) throw std::invalid_argument("estimator code " + std::to_string(c) + " is not 0, 1 or 2");
  return static_cast<coordinator::EstimatorKind>(c);
}

template <class E>
E enum_code(std::int32_t c, std::int32_t count, const char* what) {
  if (c < 0 || c >= count) throw std::invalid_argument(std::string(what) + " code " + std::to_string(c) + " out of range");
  return static_cast<E>(c);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Conversions.

coordinator::VehicleReport to_model(const VehicleReportValue& r) {
  coordinator::VehicleReport m;
  m.id = r.vehicle_id;
  m.has_inertial_attitude = r.has_inertial_attitude;
  m.q_body_eci = quat(r.q_body_eci);
  m.w_body_rad_s = vec(r.w_body_rad_s);
  m.wheel_speed_rad_s = r.wheel_speed_rad_s;
  m.health.estimator_diverged = (r.health_flags & kHealthEstimatorDiverged) != 0;
  m.health.wheel_saturated = (r.health_flags & kHealthWheelSaturated) != 0;
  m.health.sensor_fault = (r.health_flags & kHealthSensorFault) != 0;
  m.health.los_lost = (r.health_flags & kHealthLosLost) != 0;
  m.active_estimator = estimator_kind(r.active_estimator);
  m.los.reserve(r.los.size());
  for (const LosValue& l : r.los) {
    coordinator::LosObservation o;
    o.observer = l.observer_id;
    o.target = l.target_id;
    o.u_observer = vec({l.los_observer_body[0], l.los_observer_body[1], l.los_observer_body[2]});
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) o.covariance_observer(i, j) = l.los_covariance_body[static_cast<std::size_t>(3 * i + j)];
    m.los.push_back(o);
  }
  return m;
}

VehicleCommandValue to_value(const coordinator::VehicleCommand& c, std::int64_t tick, const std::string& strategy) {
  VehicleCommandValue v;
  v.tick = tick;
  v.vehicle_id = c.vehicle;
  v.kind = static_cast<std::int32_t>(c.kind);
  v.frame = static_cast<std::int32_t>(c.frame);
  v.q_body_ref = arr(c.q_body_ref);
  v.target_valid = c.target_valid;
  v.w_body_ref_rad_s = arr(c.w_body_ref_rad_s);
  v.reference_vehicle_id = c.reference_vehicle;
  v.relative_source = static_cast<std::int32_t>(c.relative_source);
  v.q_body_chief_measured = arr(c.q_body_chief_measured);
  v.attitude_source = static_cast<std::int32_t>(c.attitude_source);
  v.q_body_eci_used = arr(c.q_body_eci_used);
  v.supplied_attitude_valid = c.supplied_attitude_valid;
  v.q_supplied_body_eci = arr(c.q_supplied_body_eci);
  v.wheel_reset = c.wheel_reset;
  v.estimator_change = c.estimator_change;
  v.estimator = code(c.estimator);
  v.stale = c.stale;
  v.strategy = strategy;
  return v;
}

coordinator::VehicleCommand to_model(const VehicleCommandValue& v) {
  coordinator::VehicleCommand c;
  c.vehicle = v.vehicle_id;
  c.kind = enum_code<coordinator::TargetKind>(v.kind, 5, "target kind");
  c.frame = enum_code<coordinator::TargetFrame>(v.frame, 2, "target frame");
  c.q_body_ref = quat(v.q_body_ref);
  c.target_valid = v.target_valid;
  c.w_body_ref_rad_s = vec(v.w_body_ref_rad_s);
  c.reference_vehicle = v.reference_vehicle_id;
  c.relative_source = enum_code<coordinator::RelativeSource>(v.relative_source, 3, "relative source");
  c.q_body_chief_measured = quat(v.q_body_chief_measured);
  c.attitude_source = enum_code<coordinator::AttitudeSource>(v.attitude_source, 3, "attitude source");
  c.q_body_eci_used = quat(v.q_body_eci_used);
  c.supplied_attitude_valid = v.supplied_attitude_valid;
  c.q_supplied_body_eci = quat(v.q_supplied_body_eci);
  c.wheel_reset = v.wheel_reset;
  c.estimator_change = v.estimator_change;
  c.estimator = estimator_kind(v.estimator);
  c.stale = v.stale;
  return c;
}

std::vector<PairName> formation_pairs(const std::vector<VehicleId>& ids_in) {
  std::vector<VehicleId> ids = ids_in;
  std::sort(ids.begin(), ids.end());
  std::vector<PairName> out;
  const auto name = [](VehicleId a, VehicleId b) { return PairName{std::to_string(a) + "-" + std::to_string(b), a, b}; };
  if (ids.size() == 3) {
    out.push_back(name(ids[1], ids[0]));
    out.push_back(name(ids[0], ids[2]));
    out.push_back(name(ids[2], ids[1]));
    return out;
  }
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = i + 1; j < ids.size(); ++j) out.push_back(name(ids[j], ids[i]));
  return out;
}

std::vector<PairName> coordinator_pairs(const Scenario& sc) {
  std::vector<PairName> pairs = formation_pairs(sc.vehicle_ids());
  if (sc.coordinator && sc.coordinator->config.relative.pairs == coordinator::PairSelection::kWithChief) {
    const VehicleId chief = sc.coordinator->config.chief;
    pairs.erase(std::remove_if(pairs.begin(), pairs.end(), [&](const PairName& p) { return p.first != chief && p.second != chief; }),
                pairs.end());
  }
  return pairs;
}

// ---------------------------------------------------------------------------------------------
// VehicleNode

struct VehicleNode::Impl {
  VehicleSpec spec;
  double ts;
  std::uint64_t seed;
  bool in_formation;
  SunEphemeris sun;
  environment::TimeScales epoch;  // of the scenario (Moon model)
  // IGRF-14 at the scenario epoch (the residual-dipole torque); the secular variation over a run
  // of hours is < 0.01 % of the field and is not followed.
  std::optional<environment::IgrfField> igrf;
  Eigen::Matrix3d itrs_from_gcrs = Eigen::Matrix3d::Identity();  // of tick k (with igrf)
  vehicle::VehiclePlant plant;
  vehicle::SensorReadings readings;
  vehicle::PlantEnvironment env;
  int wheels;

  // estimation
  AttitudeEstimator active;
  std::optional<vehicle::Mekf> mekf;
  vehicle::QMethodObserver qobs;
  std::optional<vehicle::RateEkf> ekf;
  bool has_estimate = false;
  Quaternion q_est;
  Vec3 w_est = Vec3::Zero();
  bool has_position = false;
  Vec3 r_known = Vec3::Zero();
  bool has_last_gyro = false;
  Vec3 last_gyro = Vec3::Zero();            // the latest valid gyro reading (tick k after estimate())
  bool has_interval_gyro = false;
  Vec3 interval_gyro = Vec3::Zero();        // the gyro of tick k−1: the rate held over k−1 → k
  Vec3 last_h_body = Vec3::Zero();          // wheel momentum at the start of the last interval
  bool rate_diverged = false;
  Vec3 field_ref = Vec3::Constant(kNaN);    // onboard model field (ECI, T) at the GPS position

  // magnetorquers
  bool has_previous_field = false;
  Vec3 previous_field = Vec3::Zero();       // the last valid magnetometer reading (classic B-dot)

  // control
  std::optional<vehicle::Mlqr> mlqr;
  std::optional<vehicle::WheelResetController> reset;
  bool hold_latched = false;
  Quaternion q_hold;

  std::unique_ptr<CsvWriter> csv;
  std::vector<double> row;
  std::int64_t next = 0;

  Impl(const Scenario& sc, const VehicleSpec& v);
  static vehicle::PlantParams plant_params(const Scenario& sc, const VehicleSpec& v) {
    vehicle::PlantParams p = v.plant;
    p.scenario_seed = sc.seed;
    p.vehicle_index = v.id;
    return p;
  }
  vehicle::ControlPlantModel control_model() const {
    vehicle::ControlPlantModel m;
    m.inertia_kg_m2 = spec.onboard_inertia_kg_m2.value_or(spec.plant.dynamics.inertia_kg_m2);
    m.wheel_axes_body = spec.plant.dynamics.wheel_axes_body;
    m.wheel_inertia_kg_m2 = spec.plant.dynamics.wheel.inertia_kg_m2;
    return m;
  }
  void make_mekf(const Quaternion& q0, const Vec3& gyro_drift0) {
    mekf.emplace(spec.estimator.mekf, q0, -gyro_drift0);
  }
  void estimate(std::int64_t k, const VehicleTickInput& in, const Vec3& r_sun);
  bool determine(const Vec3& sun_ref, const Vec3& nadir_ref);
  Vec3 magnetic_dipole(const vehicle::MagnetometerReading& mag, const WheelVector& wheel_speeds);
  void switch_estimator(coordinator::EstimatorKind want);
};

VehicleNode::Impl::Impl(const Scenario& sc, const VehicleSpec& v)
    : spec(v),
      ts(sc.step_s),
      seed(sc.seed),
      in_formation(sc.coordinator.has_value()),
      sun(sc),
      epoch(environment::time_scales_from_utc(sc.epoch_utc)),
      plant(plant_params(sc, v)),
      wheels(plant.wheel_count()),
      active(v.estimator.attitude),
      qobs(v.estimator.qmethod) {
  if (spec.plant.environment_torques.residual_dipole || spec.plant.sensors.magnetometer || spec.plant.magnetorquers)
    igrf.emplace(environment::IgrfModel::igrf14().at(sc.epoch_utc));
  const EstimatorSpec& e = spec.estimator;
  if (e.attitude == AttitudeEstimator::kMekf) {
    Quaternion q0;
    if (e.q_initial) {
      q0 = *e.q_initial;
    } else {
      Vec3 axis = Vec3::UnitX();
      if (e.initial_error_axis) {
        axis = *e.initial_error_axis;
      } else {
        vehicle::Rng rng = vehicle::Rng::for_stream(seed, spec.id, vehicle::NoiseStream::kInitialState);
        do {
          axis = Vec3(rng.gaussian(), rng.gaussian(), rng.gaussian());
        } while (!(axis.norm() > 1e-6));
        axis.normalize();
      }
      q0 = vehicle::compose(vehicle::from_axis_angle(axis, e.initial_error_rad), spec.plant.initial_state.q_body_eci);
    }
    make_mekf(q0, e.initial_gyro_drift_rad_s);
  }
  if (e.rate == RateEstimator::kEkf) ekf.emplace(e.rate_ekf, Vec3::Zero());
  const ControllerSpec& c = spec.controller;
  // MLQR for every controlled vehicle (unused by a wheel-reset vehicle); the wheel-reset controller for
  // wheel-reset vehicles and, in a formation, for every controlled vehicle with wheels (the
  // coordinator may command a reset).
  if (c.kind != ControllerKind::kNone) {
    vehicle::MlqrParameters mp;
    mp.plant = control_model();
    mp.actuator = c.kind == ControllerKind::kMlqr ? c.actuator : vehicle::ActuatorMode::kThrusters;
    mp.thruster_weights = c.thruster_weights;
    mp.wheel_weights = c.wheel_weights;
    mp.supervisor = c.supervisor;
    mlqr.emplace(mp);
  }
  if ((c.kind == ControllerKind::kWheelReset || (in_formation && c.kind != ControllerKind::kNone)) && wheels > 0) {
    vehicle::WheelResetParameters wp;
    wp.plant = control_model();
    wp.time_constant_s = c.wheel_reset_time_constant_s;
    wp.compensate = c.wheel_reset_compensate;
    wp.thruster_weights = c.thruster_weights;
    wp.supervisor = c.supervisor;
    reset.emplace(wp);
  }
  const vehicle::DynamicsState& x0 = plant.truth();
  last_h_body = spec.plant.dynamics.wheel.inertia_kg_m2 * (spec.plant.dynamics.wheel_axes_body * x0.wheel_speed_rad_s);
}

void VehicleNode::Impl::switch_estimator(coordinator::EstimatorKind want) {
  const vehicle::SensorSuite& s = spec.plant.sensors;
  const bool vectors = s.sun_sensor && s.horizon_sensor && s.gps;
  switch (want) {
    case coordinator::EstimatorKind::kQMethod:
      if (vectors && active != AttitudeEstimator::kRelative) active = AttitudeEstimator::kQMethod;
      break;
    case coordinator::EstimatorKind::kTriad:
      if (vectors && active != AttitudeEstimator::kRelative) active = AttitudeEstimator::kTriad;
      break;
    case coordinator::EstimatorKind::kMekf:
      if (active == AttitudeEstimator::kQMethod || active == AttitudeEstimator::kTriad) {
        if (s.gyro && (s.star_tracker || vectors)) {
          // Restart the MEKF at the present estimate with its configured initial covariance.
          const vehicle::MekfParameters& mp = spec.estimator.mekf;
          vehicle::Mat6 p = vehicle::Mat6::Zero();
          p.topLeftCorner<3, 3>() = mp.initial_attitude_variance * vehicle::Mat3::Identity();
          p.bottomRightCorner<3, 3>() = mp.initial_drift_variance * vehicle::Mat3::Identity();
          if (!mekf) make_mekf(q_est, Vec3::Zero());
          mekf->reset(has_estimate ? q_est : Quaternion::identity(), mekf->drift(), p);
          active = AttitudeEstimator::kMekf;
        }
      }
      break;
  }
}

// One q-method or TRIAD determination from this tick's vectors; false when there is none.
bool VehicleNode::Impl::determine(const Vec3& sun_ref, const Vec3& nadir_ref) {
  if (!has_position) return false;
  const vehicle::MagnetometerReading& mag = readings.magnetometer;
  if (spec.plant.sensors.magnetometer) {  // opt-in: any two of Sun, Earth and the field
    if (active == AttitudeEstimator::kQMethod) {
      if (!qobs.update(readings.sun, sun_ref, readings.earth, nadir_ref, mag, field_ref).valid) return false;
      q_est = qobs.estimate();
      return true;
    }
    // TRIAD: the two most accurate valid vectors, Sun first, then Earth, then the field.
    Vec3 c[3], d[3];
    int n = 0;
    const auto add = [&](const Vec3& body, const Vec3& ref) {
      c[n] = body;
      d[n] = ref;
      ++n;
    };
    if (readings.sun.valid) add(vehicle::body_direction(readings.sun), sun_ref);
    if (readings.earth.valid) add(vehicle::body_direction(readings.earth), nadir_ref);
    if (mag.valid && field_ref.allFinite()) add(mag.b_body_t, field_ref);
    if (n < 2) return false;
    const vehicle::TriadResult r = vehicle::triad(c[0], c[1], d[0], d[1]);
    if (!r.valid) return false;
    q_est = has_estimate ? vehicle::sign_aligned(r.q, q_est) : r.q;
    return true;
  }
  if (!(readings.sun.valid && readings.earth.valid)) return false;
  if (active == AttitudeEstimator::kQMethod) {
    const vehicle::QMethodResult r = qobs.update(readings.sun, sun_ref, readings.earth, nadir_ref);
    if (!r.valid) return false;
    q_est = qobs.estimate();
    return true;
  }
  const vehicle::TriadResult r =
      vehicle::triad(vehicle::body_direction(readings.sun), vehicle::body_direction(readings.earth), sun_ref, nadir_ref);
  if (!r.valid) return false;
  q_est = has_estimate ? vehicle::sign_aligned(r.q, q_est) : r.q;
  return true;
}

// The magnetorquers' command of tick k (saturated per axis); zero without data.
Vec3 VehicleNode::Impl::magnetic_dipole(const vehicle::MagnetometerReading& mag, const WheelVector& wheel_speeds) {
  const ControllerSpec& c = spec.controller;
  const vehicle::MagnetorquerParams& limits = spec.plant.magnetorquer;
  Vec3 m = Vec3::Zero();
  if (!mag.valid) return m;
  switch (c.magnetic_law) {
    case MagneticLaw::kNone: break;
    case MagneticLaw::kCrossProduct:
      if (readings.wheels.valid) {
        const Vec3 h = spec.plant.dynamics.wheel.inertia_kg_m2 * (spec.plant.dynamics.wheel_axes_body * wheel_speeds);
        m = vehicle::cross_product_dipole(mag.b_body_t, h, Vec3::Zero(), c.magnetic_gain);
      }
      break;
    case MagneticLaw::kBdot:
      if (has_previous_field) m = vehicle::bdot_dipole(mag.b_body_t, previous_field, ts, c.magnetic_gain);
      previous_field = mag.b_body_t;
      has_previous_field = true;
      break;
    case MagneticLaw::kBdotGyro:
      if (readings.gyro.valid) m = vehicle::bdot_dipole_from_rate(mag.b_body_t, readings.gyro.w_body_rad_s, c.magnetic_gain);
      break;
  }
  return vehicle::saturate_dipole(m, limits);
}

void VehicleNode::Impl::estimate(std::int64_t k, const VehicleTickInput& in, const Vec3& r_sun) {
  const EstimatorSpec& e = spec.estimator;
  if (readings.gps.valid) {
    r_known = readings.gps.r_eci_m;
    has_position = true;
  }
  const Vec3 sun_ref = r_sun - r_known;
  const Vec3 nadir_ref = -r_known;
  // The magnetometer's reference: the same IGRF-14 on board, at the GPS position.
  if (spec.plant.sensors.magnetometer && has_position) field_ref = igrf->field_eci_nT(r_known, itrs_from_gcrs) * 1e-9;
  const vehicle::GyroReading& gyro = readings.gyro;
  has_interval_gyro = has_last_gyro;
  interval_gyro = last_gyro;

  switch (active) {
    case AttitudeEstimator::kMekf: {
      if (!e.use_sun) readings.sun.valid = false;
      if (!e.use_earth) readings.earth.valid = false;
      if (!e.use_star_tracker) readings.star_tracker.valid = false;
      if (!e.use_magnetometer || !has_position) readings.magnetometer.valid = false;
      if (!has_position) readings.sun.valid = readings.earth.valid = false;
      mekf->step(readings, sun_ref, nadir_ref, field_ref);
      q_est = mekf->attitude();
      has_estimate = true;
      break;
    }
    case AttitudeEstimator::kQMethod:
    case AttitudeEstimator::kTriad: {
      const bool fresh = determine(sun_ref, nadir_ref);
      if (fresh) {
        has_estimate = true;
      } else if (has_estimate && has_interval_gyro) {
        q_est = vehicle::propagate(q_est, interval_gyro, ts);  // no determination this tick: dead reckoning
      }
      break;
    }
    case AttitudeEstimator::kRelative: {
      if (in.has_command && in.command.supplied_attitude_valid && has_interval_gyro) {
        q_est = vehicle::propagate(quat(in.command.q_supplied_body_eci).normalized(), interval_gyro, ts);
        has_estimate = true;
      } else if (has_estimate && has_interval_gyro) {
        q_est = vehicle::propagate(q_est, interval_gyro, ts);
      }
      break;
    }
  }

  // Rate.
  if (ekf) {
    if (k == 0) {
      ekf->update(gyro);
    } else {
      vehicle::RateEkfInput u;
      u.external_torque_body_nm = plant.last_applied().thruster_torque_body_nm;
      u.wheel_momentum_body_nms = last_h_body;
      if (readings.wheels.valid && wheels > 0)
        u.wheel_torque_body_nm = spec.plant.dynamics.wheel_axes_body * readings.wheels.torque_mean_nm;
      ekf->step(u, gyro);
    }
    w_est = ekf->rate();
    rate_diverged = ekf->health() == vehicle::FilterHealth::kDiverged;
  } else if (active == AttitudeEstimator::kMekf) {
    w_est = mekf->rate();
  } else if (gyro.valid) {
    w_est = gyro.w_body_rad_s;
  }
  if (gyro.valid) {
    last_gyro = gyro.w_body_rad_s;
    has_last_gyro = true;
  }
  if (readings.wheels.valid && wheels > 0)
    last_h_body = spec.plant.dynamics.wheel.inertia_kg_m2 * (spec.plant.dynamics.wheel_axes_body * readings.wheels.speed_rad_s);
}

namespace {
// r_eci at tick k and the distance to each listed vehicle's beacon of tick k (NaN when absent).
void append_orbit_telemetry(std::vector<double>& row, const VehicleSpec& spec, const Vec3& r_eci_m,
                            const std::vector<BeaconEmission>& beacons) {
  for (int i = 0; i < 3; ++i) row.push_back(r_eci_m[i]);
  for (VehicleId o : spec.separation_to) {
    double d = kNaN;
    for (const BeaconEmission& b : beacons)
      if (b.vehicle_id == o) d = (vec(b.r_eci_m) - r_eci_m).norm();
    row.push_back(d);
  }
}
}  // namespace

namespace {
// σ of a (deg) and of the drift (rad/s) of the active MEKF; NaN without one (another estimator is
// active) and for the drift in attitude-only mode (not estimated: its block of P is zero).
void append_mekf_sigmas(std::vector<double>& row, const vehicle::Mekf* mekf) {
  const bool drift = mekf && mekf->parameters().mode != vehicle::MekfMode::kAttitudeOnly;
  for (int i = 0; i < 3; ++i) row.push_back(mekf ? std::sqrt(mekf->covariance()(i, i)) * kRadToDeg : kNaN);
  for (int i = 3; i < 6; ++i) row.push_back(drift ? std::sqrt(mekf->covariance()(i, i)) : kNaN);
}
}  // namespace

std::vector<std::string> VehicleNode::telemetry_columns(const VehicleSpec& spec) {
  std::vector<std::string> c = {"t_s", "tick"};
  for (int i = 1; i <= 4; ++i) c.push_back("q_true_" + std::to_string(i));
  for (int i = 1; i <= 4; ++i) c.push_back("q_est_" + std::to_string(i));
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("w_true_") + a + "_rad_s");
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("w_est_") + a + "_rad_s");
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("drift_true_") + a + "_rad_s");
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("drift_est_") + a + "_rad_s");
  const int n = static_cast<int>(spec.plant.dynamics.wheel_axes_body.cols());
  for (int i = 1; i <= n; ++i) c.push_back("wheel_speed_rpm_" + std::to_string(i));
  for (int i = 1; i <= n; ++i) c.push_back("wheel_torque_nm_" + std::to_string(i));
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("thruster_torque_") + a + "_nm");
  for (int i = 1; i <= 4; ++i) c.push_back("target_q" + std::to_string(i));
  for (const char* s : {"att_est_error_deg", "pointing_error_deg", "rate_est_error_deg_s", "gyro_error_deg_s", "estimate_valid",
                        "estimator", "estimator_health", "controller_mode", "target_kind", "reference_error_deg",
                        "gain_updates", "sun_valid", "earth_valid", "star_tracker_valid", "los_count"})
    c.emplace_back(s);
  // The MEKF's 1σ (√ of the covariance diagonal) of the attitude error a (body axes) and the drift.
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("att_sigma_") + a + "_deg");
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("drift_sigma_") + a + "_rad_s");
  if (spec.plant.star_tracker.has_exclusions()) {
    for (const char* s : {"st_sun_angle_deg", "st_earth_limb_angle_deg", "st_moon_angle_deg"}) c.emplace_back(s);
  }
  const vehicle::EnvironmentTorqueParams& et = spec.plant.environment_torques;  // opt-in: |τ| of each
  if (et.srp) c.emplace_back("srp_torque_nm");
  if (et.drag) c.emplace_back("drag_torque_nm");
  if (et.residual_dipole) c.emplace_back("dipole_torque_nm");
  if (spec.plant.sensors.magnetometer) {  // opt-in: the reading (T shown in nT)
    c.emplace_back("magnetometer_valid");
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string("b_meas_") + a + "_nt");
  }
  if (spec.plant.magnetorquers) {
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string("dipole_") + a + "_a_m2");
    c.emplace_back("magnetorquer_torque_nm");
  }
  if (spec.orbit_telemetry) {
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string("r_eci_") + a + "_m");
    for (VehicleId o : spec.separation_to) c.push_back("separation_" + std::to_string(o) + "_m");
  }
  return c;
}

VehicleNode::VehicleNode(const Scenario& scenario, VehicleId id, const std::string& telemetry_csv)
    : impl_(std::make_unique<Impl>(scenario, scenario.vehicle(id))) {
  impl_->row.reserve(telemetry_columns(impl_->spec).size());
  if (!telemetry_csv.empty()) open_telemetry(telemetry_csv);
}
VehicleNode::~VehicleNode() = default;
VehicleNode::VehicleNode(VehicleNode&&) noexcept = default;
VehicleNode& VehicleNode::operator=(VehicleNode&&) noexcept = default;

VehicleId VehicleNode::id() const { return impl_->spec.id; }
std::int64_t VehicleNode::next_tick() const { return impl_->next; }
const vehicle::VehiclePlant& VehicleNode::plant() const { return impl_->plant; }

BeaconEmission VehicleNode::initial_beacon() const {
  return BeaconEmission{0, impl_->spec.id, arr(impl_->plant.params().initial_state.r_eci_m)};
}

void VehicleNode::open_telemetry(const std::string& telemetry_csv) {
  open_telemetry_once(impl_->csv, impl_->next, telemetry_csv, telemetry_columns(impl_->spec),
                      "vehicle " + std::to_string(impl_->spec.id));
}

void VehicleNode::finish() { close_telemetry(impl_->csv); }

VehicleTickOutput VehicleNode::tick(std::int64_t k, const VehicleTickInput& in) {
  Impl& m = *impl_;
  const VehicleId me = m.spec.id;
  if (k != m.next || in.tick != k)
    throw std::invalid_argument("vehicle " + std::to_string(me) + ": tick " + std::to_string(k) + " (input stamped " +
                                std::to_string(in.tick) + ") but the next tick is " + std::to_string(m.next));
  for (std::size_t i = 0; i < in.beacons.size(); ++i) {
    const BeaconEmission& b = in.beacons[i];
    if (b.tick != k) throw std::invalid_argument("vehicle " + std::to_string(me) + ": beacon of tick " + std::to_string(b.tick) + " at tick " + std::to_string(k));
    if (b.vehicle_id == me) throw std::invalid_argument("vehicle " + std::to_string(me) + ": its own beacon among the inputs");
    if (i > 0 && !(in.beacons[i - 1].vehicle_id < b.vehicle_id))
      throw std::invalid_argument("vehicle " + std::to_string(me) + ": beacons must be in ascending unique vehicle id");
  }
  if (in.has_command && (in.command.tick != k - 1 || in.command.vehicle_id != me))
    throw std::invalid_argument("vehicle " + std::to_string(me) + ": command of tick " + std::to_string(in.command.tick) +
                                " for vehicle " + std::to_string(in.command.vehicle_id) + " at tick " + std::to_string(k));

  const double t = static_cast<double>(k) * m.ts;
  const Vec3 r_sun = m.sun.position_eci_m(t);

  // Truth at tick k (before sensing: the gyro's random walk is the one this reading contains).
  const vehicle::DynamicsState x = m.plant.truth();
  // A state that overflowed (values beyond the models' range in the scenario) would fill the
  // telemetry with NaN while the run "succeeds": stop instead, naming the vehicle and the tick.
  bool finite = x.w_body_rad_s.allFinite() && x.r_eci_m.allFinite() && x.v_eci_m_s.allFinite() &&
                x.wheel_speed_rad_s.allFinite();
  for (int i = 0; i < 4; ++i) finite = finite && std::isfinite(x.q_body_eci[i]);
  if (!finite)
    throw std::runtime_error("vehicle " + std::to_string(me) + ": the simulated true state is not finite at tick " +
                             std::to_string(k) + " (t = " + std::to_string(t) +
                             " s): the scenario's rates, positions, torques, inertia or noise are beyond the models' range");
  const Vec3 drift_true = m.spec.plant.gyro.constant_bias_rad_s + m.plant.gyro_random_walk_rad_s();

  m.env.r_sun_eci_m = r_sun;
  if (m.spec.plant.star_tracker.moon_exclusion_rad > 0.0) m.env.r_moon_eci_m = moon_position_eci_m(m.epoch, t);
  if (m.igrf) {  // ECI taken as the GCRS (as for the Moon); the field in the ITRS at t
    m.itrs_from_gcrs = environment::itrs_from_gcrs(environment::add_seconds(m.epoch.jd_tt, t),
                                                   environment::add_seconds(m.epoch.jd_ut1, t));
    m.env.b_eci_t = m.igrf->field_eci_nT(x.r_eci_m, m.itrs_from_gcrs) * 1e-9;
  }
  m.env.beacons.resize(in.beacons.size());
  for (std::size_t i = 0; i < in.beacons.size(); ++i)
    m.env.beacons[i] = vehicle::BeaconTarget{in.beacons[i].vehicle_id, vec(in.beacons[i].r_eci_m)};
  m.plant.sense(m.env, m.readings);
  const bool sun_valid = m.readings.sun.valid;
  const bool earth_valid = m.readings.earth.valid;
  const bool st_valid = m.readings.star_tracker.valid;
  const vehicle::MagnetometerReading mag = m.readings.magnetometer;  // before an estimator drops it

  if (in.has_command && in.command.estimator_change) m.switch_estimator(estimator_kind(in.command.estimator));
  m.estimate(k, in, r_sun);

  // ---- control ----
  const ControllerSpec& cs = m.spec.controller;
  vehicle::ActuatorCommand act;
  ControllerMode mode = cs.kind == ControllerKind::kNone ? ControllerMode::kNone : ControllerMode::kIdle;
  std::int32_t target_kind = -1;  // -1: the scenario's own target (stand-alone)
  bool absolute_goal = true;
  Quaternion q_target = m.spec.plant.initial_state.q_body_eci;
  for (const TargetSpec& ts : m.spec.targets)
    if (ts.start_s <= t + 1e-9 * m.ts) q_target = ts.q_target_eci;
  Quaternion q_rel_error;  // relative goal: q̄_{v,c} ⊗ q̄_ref⁻¹ to null
  bool relative_available = false;
  bool wheel_reset = cs.kind == ControllerKind::kWheelReset;
  if (in.has_command) {
    const VehicleCommandValue& c = in.command;
    target_kind = c.kind;
    wheel_reset = wheel_reset || (c.wheel_reset && m.reset.has_value());
    if (c.frame == static_cast<std::int32_t>(coordinator::TargetFrame::kRelative)) {
      absolute_goal = false;
      if (c.relative_source != static_cast<std::int32_t>(coordinator::RelativeSource::kNone) && m.has_interval_gyro) {
        // The measured q̄_{v,c} of tick k−1, carried over the tick with this vehicle's own rate
        // (the chief's motion during one tick is not known here and is neglected).
        const Quaternion q_vc = vehicle::propagate(quat(c.q_body_chief_measured).normalized(), m.interval_gyro, m.ts);
        q_rel_error = vehicle::compose(q_vc, vehicle::inverse(quat(c.q_body_ref).normalized()));
        relative_available = true;
      }
    } else if (c.target_valid) {
      q_target = quat(c.q_body_ref).normalized();
      m.hold_latched = false;
    } else {
      if (!m.hold_latched && m.has_estimate) {
        m.q_hold = m.q_est;
        m.hold_latched = true;
      }
      if (m.hold_latched) q_target = m.q_hold;
    }
  }

  WheelVector wheel_speeds = m.readings.wheels.valid ? m.readings.wheels.speed_rad_s : WheelVector::Zero(m.wheels);
  double reference_error = kNaN;
  if (cs.kind != ControllerKind::kNone && m.has_estimate) {
    vehicle::ControlCommand cmd;
    if (wheel_reset && m.reset) {
      const Quaternion hold = absolute_goal ? q_target : m.q_est;
      cmd = m.reset->control(hold, m.q_est, m.w_est, wheel_speeds);
      act.wheel_kind = vehicle::WheelCommandKind::kTorque;
      act.wheel = cmd.wheel_torque_nm;
      act.thruster_torque_body_nm = cmd.thruster_torque_body_nm;
      mode = ControllerMode::kWheelReset;
      reference_error = m.reset->attitude_controller().last_supervisor_output().reference_error_rad;
    } else if (m.mlqr && (absolute_goal || relative_available)) {
      cmd = absolute_goal ? m.mlqr->control(q_target, m.q_est, m.w_est, wheel_speeds)
                          : m.mlqr->control_relative(q_rel_error, m.w_est, wheel_speeds);
      reference_error = m.mlqr->last_supervisor_output().reference_error_rad;
      if (cs.actuator == vehicle::ActuatorMode::kWheels && cs.kind == ControllerKind::kMlqr) {
        act.wheel_kind = vehicle::WheelCommandKind::kTorque;
        act.wheel = cmd.wheel_torque_nm;
        mode = ControllerMode::kMlqrWheels;
      } else {
        act.thruster_torque_body_nm = cmd.thruster_torque_body_nm;
        mode = ControllerMode::kMlqrThrusters;
      }
    }
  }

  if (cs.magnetic_law != MagneticLaw::kNone) act.dipole_body_a_m2 = m.magnetic_dipole(mag, wheel_speeds);

  // ---- report for the coordinator (tick k) ----
  VehicleTickOutput out;
  VehicleReportValue& rep = out.report;
  rep.tick = k;
  rep.vehicle_id = me;
  rep.has_inertial_attitude = m.active != AttitudeEstimator::kRelative && m.has_estimate;
  rep.q_body_eci = arr(m.has_estimate ? m.q_est : Quaternion::identity());
  rep.w_body_rad_s = arr(m.w_est);
  // The processes refuse to publish a non-finite report (the wire rejects it); fail here, in the
  // one place both paths share, so that the in-process run fails the same way.
  for (double c : rep.q_body_eci)
    if (!std::isfinite(c)) throw std::runtime_error("vehicle " + std::to_string(me) + ": attitude estimate not finite at tick " + std::to_string(k));
  for (double c : rep.w_body_rad_s)
    if (!std::isfinite(c)) throw std::runtime_error("vehicle " + std::to_string(me) + ": rate estimate not finite at tick " + std::to_string(k));
  if (m.readings.wheels.valid)
    for (int i = 0; i < m.wheels && static_cast<std::size_t>(i) < kMaxWheelsOnWire; ++i)
      rep.wheel_speed_rad_s.push_back(m.readings.wheels.speed_rad_s[i]);
  const bool diverged = (m.mekf && m.active == AttitudeEstimator::kMekf && m.mekf->health() == vehicle::FilterHealth::kDiverged) ||
                        m.rate_diverged;
  if (diverged) rep.health_flags |= kHealthEstimatorDiverged;
  if (!m.spec.plant.sensors.beacon_sensor) rep.health_flags |= kHealthLosLost;
  switch (m.active) {
    case AttitudeEstimator::kQMethod: rep.active_estimator = code(coordinator::EstimatorKind::kQMethod); break;
    case AttitudeEstimator::kTriad: rep.active_estimator = code(coordinator::EstimatorKind::kTriad); break;
    default: rep.active_estimator = code(coordinator::EstimatorKind::kMekf); break;
  }
  for (const vehicle::BeaconReading& b : m.readings.beacons) {
    const std::optional<coordinator::LosObservation> o = coordinator::los_from_beacon(me, b);
    if (!o || rep.los.size() >= kMaxLosPerReport) continue;
    LosValue l;
    l.observer_id = me;
    l.target_id = o->target;
    l.alpha_focal = b.alpha;
    l.beta_focal = b.beta;
    l.los_observer_body = arr(o->u_observer);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) l.los_covariance_body[static_cast<std::size_t>(3 * i + j)] = o->covariance_observer(i, j);
    rep.los.push_back(l);
  }

  // ---- telemetry row of tick k, then integrate to k + 1 ----
  std::vector<double>& row = m.row;
  row.clear();
  row.push_back(t);
  row.push_back(static_cast<double>(k));
  for (int i = 0; i < 4; ++i) row.push_back(x.q_body_eci[i]);
  const Quaternion q_est_row = m.has_estimate ? vehicle::sign_aligned(m.q_est, x.q_body_eci) : Quaternion(kNaN, kNaN, kNaN, kNaN);
  for (int i = 0; i < 4; ++i) row.push_back(q_est_row[i]);
  for (int i = 0; i < 3; ++i) row.push_back(x.w_body_rad_s[i]);
  for (int i = 0; i < 3; ++i) row.push_back(m.w_est[i]);
  for (int i = 0; i < 3; ++i) row.push_back(drift_true[i]);
  const Vec3 drift_est = (m.mekf && m.active == AttitudeEstimator::kMekf) ? m.mekf->gyro_drift() : Vec3::Zero();
  for (int i = 0; i < 3; ++i) row.push_back(drift_est[i]);
  for (int i = 0; i < m.wheels; ++i) row.push_back(x.wheel_speed_rad_s[i] / vehicle::kRpmToRadPerS);

  m.plant.step(act);
  const vehicle::AppliedActuation& applied = m.plant.last_applied();
  for (int i = 0; i < m.wheels; ++i) row.push_back(applied.wheel_torque_mean_nm[i]);
  for (int i = 0; i < 3; ++i) row.push_back(applied.thruster_torque_body_nm[i]);
  const bool show_target = absolute_goal && (cs.kind != ControllerKind::kNone || !m.spec.targets.empty() || in.has_command);
  const Quaternion q_target_row = show_target ? vehicle::sign_aligned(q_target, x.q_body_eci) : Quaternion(kNaN, kNaN, kNaN, kNaN);
  for (int i = 0; i < 4; ++i) row.push_back(q_target_row[i]);
  row.push_back(m.has_estimate ? vehicle::angle_between(x.q_body_eci, m.q_est) * kRadToDeg : kNaN);
  row.push_back(show_target ? vehicle::angle_between(x.q_body_eci, q_target) * kRadToDeg : kNaN);
  row.push_back((m.w_est - x.w_body_rad_s).norm() * kRadToDeg);
  row.push_back(m.readings.gyro.valid ? (m.readings.gyro.w_body_rad_s - x.w_body_rad_s).norm() * kRadToDeg : kNaN);
  row.push_back(m.has_estimate ? 1.0 : 0.0);
  row.push_back(static_cast<double>(rep.active_estimator));
  row.push_back(diverged ? 1.0 : 0.0);
  row.push_back(static_cast<double>(static_cast<std::int32_t>(mode)));
  row.push_back(static_cast<double>(target_kind));
  row.push_back(reference_error * kRadToDeg);
  row.push_back(m.mlqr ? static_cast<double>(m.mlqr->gain_updates()) : 0.0);
  row.push_back(sun_valid ? 1.0 : 0.0);
  row.push_back(earth_valid ? 1.0 : 0.0);
  row.push_back(st_valid ? 1.0 : 0.0);
  row.push_back(static_cast<double>(rep.los.size()));
  append_mekf_sigmas(row, m.mekf && m.active == AttitudeEstimator::kMekf ? &*m.mekf : nullptr);
  if (m.spec.plant.star_tracker.has_exclusions()) {  // opt-in: the truth angles of the exclusion cones
    const vehicle::StarTrackerExclusion e =
        vehicle::star_tracker_exclusion(m.spec.plant.star_tracker, x.q_body_eci, x.r_eci_m, r_sun, m.env.r_moon_eci_m);
    row.push_back(e.sun_angle_rad * kRadToDeg);
    row.push_back(e.earth_limb_angle_rad * kRadToDeg);
    row.push_back(e.moon_angle_rad * kRadToDeg);
  }
  const vehicle::EnvironmentTorqueParams& et = m.spec.plant.environment_torques;  // those of tick k
  if (et.srp) row.push_back(m.plant.environment_torques().srp.norm());
  if (et.drag) row.push_back(m.plant.environment_torques().drag.norm());
  if (et.residual_dipole) row.push_back(m.plant.environment_torques().dipole.norm());
  if (m.spec.plant.sensors.magnetometer) {
    row.push_back(mag.valid ? 1.0 : 0.0);
    for (int i = 0; i < 3; ++i) row.push_back(mag.valid ? mag.b_body_t[i] * 1e9 : kNaN);
  }
  if (m.spec.plant.magnetorquers) {
    for (int i = 0; i < 3; ++i) row.push_back(applied.dipole_body_a_m2[i]);
    row.push_back(applied.magnetorquer_torque_body_nm.norm());
  }
  if (m.spec.orbit_telemetry) append_orbit_telemetry(row, m.spec, x.r_eci_m, in.beacons);
  if (m.csv) m.csv->row(row);

  out.beacon = BeaconEmission{k + 1, me, arr(m.plant.truth().r_eci_m)};
  ++m.next;
  return out;
}

// ---------------------------------------------------------------------------------------------
// CoordinatorNode

struct CoordinatorNode::Impl {
  double ts;
  std::vector<VehicleId> ids;
  std::vector<PairName> pairs;
  coordinator::GroupCoordinator gc;
  std::string strategy;
  std::vector<std::string> columns;  // of the telemetry file
  std::unique_ptr<CsvWriter> csv;
  std::vector<double> row;
  std::int64_t next = 0;
  bool geometry_columns = false;
  Impl(const Scenario& sc)
      : ts(sc.step_s),
        ids(sc.vehicle_ids()),
        pairs(coordinator_pairs(sc)),
        gc(sc.coordinator->config, ids),
        strategy(coordinator::to_string(sc.coordinator->config.strategy)),
        columns(CoordinatorNode::telemetry_columns(sc)),
        geometry_columns(sc.orbit_telemetry) {}
};

std::vector<std::string> CoordinatorNode::telemetry_columns(const Scenario& sc) {
  std::vector<std::string> c = {"t_s",     "tick",           "strategy",      "phase",          "chief",
                                "active_count", "decision_count", "decision_mask", "ignored_reports"};
  for (const PairName& p : coordinator_pairs(sc)) {
    c.push_back("rel_" + p.name + "_valid");
    for (int i = 1; i <= 4; ++i) c.push_back("rel_" + p.name + "_q" + std::to_string(i));
  }
  for (VehicleId v : sc.vehicle_ids()) {
    const std::string p = "cmd_" + std::to_string(v) + "_";
    for (const char* s : {"active", "kind", "frame", "target_valid"}) c.push_back(p + s);
    for (int i = 1; i <= 4; ++i) c.push_back(p + "q" + std::to_string(i));
    c.push_back(p + "rel_source");
    for (int i = 1; i <= 4; ++i) c.push_back(p + "rel_q" + std::to_string(i));
    for (const char* s : {"att_source", "wheel_reset", "estimator_change", "stale"}) c.push_back(p + s);
  }
  if (sc.orbit_telemetry) {  // the geometry watch (opt-in with the orbit columns)
    for (const char* s : {"geometry_min_angle_deg", "geometry_valid_pairs", "geometry_degraded"}) c.emplace_back(s);
  }
  return c;
}

CoordinatorNode::CoordinatorNode(const Scenario& scenario, const std::string& telemetry_csv) {
  if (!scenario.coordinator) throw std::invalid_argument("scenario '" + scenario.name + "' has no [coordinator]");
  impl_ = std::make_unique<Impl>(scenario);
  if (!telemetry_csv.empty()) open_telemetry(telemetry_csv);
}
CoordinatorNode::~CoordinatorNode() = default;
CoordinatorNode::CoordinatorNode(CoordinatorNode&&) noexcept = default;
CoordinatorNode& CoordinatorNode::operator=(CoordinatorNode&&) noexcept = default;

void CoordinatorNode::open_telemetry(const std::string& telemetry_csv) {
  open_telemetry_once(impl_->csv, impl_->next, telemetry_csv, impl_->columns, "coordinator");
}

void CoordinatorNode::finish() { close_telemetry(impl_->csv); }

CoordinatorTickOutput CoordinatorNode::tick(std::int64_t k, const CoordinatorTickInput& in) {
  Impl& m = *impl_;
  if (k != m.next || in.tick != k)
    throw std::invalid_argument("coordinator: tick " + std::to_string(k) + " (input stamped " + std::to_string(in.tick) +
                                ") but the next tick is " + std::to_string(m.next));
  coordinator::TickInput ti;
  ti.tick = k;
  ti.vehicles.reserve(in.reports.size());
  for (const VehicleReportValue& r : in.reports) {
    if (r.tick != k) throw std::invalid_argument("coordinator: report of tick " + std::to_string(r.tick) + " at tick " + std::to_string(k));
    ti.vehicles.push_back(to_model(r));
  }
  ti.lost.assign(in.lost.begin(), in.lost.end());
  for (const EstimatorRequestValue& e : in.estimator_requests)
    ti.estimator_requests.push_back(coordinator::EstimatorRequest{e.vehicle_id, estimator_kind(e.estimator)});
  const coordinator::TickOutput o = m.gc.step(ti);

  CoordinatorTickOutput out;
  out.tick = k;
  out.strategy = static_cast<std::int32_t>(o.strategy);
  out.phase = static_cast<std::int32_t>(o.phase);
  out.chief = o.chief;
  out.active.assign(o.active.begin(), o.active.end());
  for (const coordinator::VehicleCommand& c : o.commands) out.commands.push_back(to_value(c, k, m.strategy));
  for (const coordinator::PairAttitude& p : o.relative.pairs) {
    RelativeAttitudeValue r;
    r.first_id = p.first;
    r.second_id = p.second;
    r.status = static_cast<std::int32_t>(p.status);
    r.valid = p.valid;
    r.q_second_first = arr(p.q_second_first);
    r.vehicle_set = {p.vehicle_set[0], p.vehicle_set[1], p.vehicle_set[2]};
    out.relative.push_back(r);
  }
  std::uint32_t mask = 0;
  for (const coordinator::Decision& d : o.decisions) {
    out.decisions.push_back(DecisionValue{d.tick, static_cast<std::int32_t>(d.kind), d.vehicle, d.reason});
    mask |= 1u << static_cast<unsigned>(d.kind);
  }
  out.ignored_reports = o.ignored_reports;

  if (m.csv) {
    std::vector<double>& row = m.row;
    row.clear();
    row.push_back(static_cast<double>(k) * m.ts);
    row.push_back(static_cast<double>(k));
    row.push_back(out.strategy);
    row.push_back(out.phase);
    row.push_back(out.chief);
    row.push_back(static_cast<double>(out.active.size()));
    row.push_back(static_cast<double>(out.decisions.size()));
    row.push_back(mask);
    row.push_back(out.ignored_reports);
    for (const PairName& p : m.pairs) {
      const VehicleId lo = std::min(p.first, p.second);
      const VehicleId hi = std::max(p.first, p.second);
      // out.relative is in (first, second) order, first < second, each pair once: a binary search
      // (a linear scan per column made this loop O(pairs²), 250 000 steps a tick at 32 vehicles).
      const auto it = std::lower_bound(out.relative.begin(), out.relative.end(), std::make_pair(lo, hi),
                                       [](const RelativeAttitudeValue& r, const std::pair<VehicleId, VehicleId>& key) {
                                         return std::make_pair(r.first_id, r.second_id) < key;
                                       });
      const RelativeAttitudeValue* found =
          (it != out.relative.end() && it->first_id == lo && it->second_id == hi) ? &*it : nullptr;
      if (found && found->valid) {
        // The model gives q̄_{hi,lo}; the name asks for q̄_{first,second}.
        Quaternion q = quat(found->q_second_first);
        if (p.first == lo) q = q.conjugate();
        row.push_back(1.0);
        for (int i = 0; i < 4; ++i) row.push_back(q[i]);
      } else {
        row.push_back(0.0);
        for (int i = 0; i < 4; ++i) row.push_back(kNaN);
      }
    }
    for (VehicleId v : m.ids) {  // the scenario's order; out.commands: one per active vehicle, ascending id
      const auto it = std::lower_bound(out.commands.begin(), out.commands.end(), v,
                                       [](const VehicleCommandValue& cmd, VehicleId id) { return cmd.vehicle_id < id; });
      const VehicleCommandValue* c = (it != out.commands.end() && it->vehicle_id == v) ? &*it : nullptr;
      if (!c) {
        row.push_back(0.0);
        row.insert(row.end(), 3 + 4 + 1 + 4 + 4, kNaN);
        continue;
      }
      row.push_back(1.0);
      row.push_back(c->kind);
      row.push_back(c->frame);
      row.push_back(c->target_valid ? 1.0 : 0.0);
      for (int i = 0; i < 4; ++i) row.push_back(c->q_body_ref[static_cast<std::size_t>(i)]);
      row.push_back(c->relative_source);
      const bool rel = c->relative_source != 0;
      for (int i = 0; i < 4; ++i) row.push_back(rel ? c->q_body_chief_measured[static_cast<std::size_t>(i)] : kNaN);
      row.push_back(c->attitude_source);
      row.push_back(c->wheel_reset ? 1.0 : 0.0);
      row.push_back(c->estimator_change ? 1.0 : 0.0);
      row.push_back(c->stale ? 1.0 : 0.0);
    }
    if (m.geometry_columns) {
      row.push_back(o.geometry.evaluated ? o.geometry.min_angle_rad * kRadToDeg : kNaN);
      row.push_back(o.geometry.valid_pairs);
      row.push_back(o.geometry.degraded ? 1.0 : 0.0);
    }
    m.csv->row(row);
  }
  ++m.next;
  return out;
}

}  // namespace formsim::sim
