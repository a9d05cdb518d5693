#include "sim/scenario.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "environment/constants.hpp"
#include "environment/moon.hpp"
#include "environment/orbit.hpp"
#include "environment/relative_orbit.hpp"
#include "environment/sun.hpp"
#include "sim/dispersions.hpp"
#include "sim/toml_reader.hpp"
#include "vehicle/random.hpp"

namespace formsim::sim {

namespace {

using vehicle::Mat3;
using vehicle::Quaternion;
using vehicle::Vec3;
constexpr double kDeg = environment::kDegToRad;
constexpr double kRpm = vehicle::kRpmToRadPerS;

// Quaternions in a file may carry the 4 printed decimals of the paper (|‖q̄‖ − 1| up to ~2e-4 for
// four rounded components); anything further than 1e-3 from unit length is a typo, not rounding.
constexpr double kUnitQuaternionTolerance = 1e-3;

Vec3 vec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

Vec3 read_vec3(const TableReader& t, const std::string& key, const Vec3& fallback) {
  return vec3(t.numbers(key, 3, {fallback.x(), fallback.y(), fallback.z()}));
}

Quaternion read_quaternion(const TableReader& t, const std::string& key) {
  const std::vector<double> v = t.numbers(key, 4);
  const Quaternion q(v[0], v[1], v[2], v[3]);
  if (!q.is_unit(kUnitQuaternionTolerance)) {
    t.fail(key, "not a unit quaternion: norm " + std::to_string(q.norm()) +
                    " differs from 1 by more than 1e-3 (components [q1 q2 q3 q4], scalar last)");
  }
  return q.normalized();
}

Quaternion read_quaternion(const TableReader& t, const std::string& key, const Quaternion& fallback) {
  return t.has(key) ? read_quaternion(t, key) : fallback;
}

Vec3 read_unit_axis(const TableReader& t, const std::string& key) {
  const Vec3 a = vec3(t.numbers(key, 3));
  if (!(a.norm() > 1e-12)) t.fail(key, "must be a non-zero axis");
  return a.normalized();
}

// Exactly one of two unit variants of a key (e.g. w_body_deg_s / w_body_rad_s).
Vec3 read_rate(const TableReader& t, const std::string& deg_key, const std::string& rad_key) {
  if (t.has(deg_key) && t.has(rad_key)) t.fail(rad_key, "give either " + deg_key + " or " + rad_key + ", not both");
  if (t.has(deg_key)) return read_vec3(t, deg_key, Vec3::Zero()) * kDeg;
  return read_vec3(t, rad_key, Vec3::Zero());
}

double positive(const TableReader& t, const std::string& key, double fallback) {
  const double v = t.number(key, fallback);
  if (!(v > 0.0)) t.fail(key, "must be > 0, got " + std::to_string(v));
  return v;
}

double non_negative(const TableReader& t, const std::string& key, double fallback) {
  const double v = t.number(key, fallback);
  if (!(v >= 0.0)) t.fail(key, "must be >= 0, got " + std::to_string(v));
  return v;
}

environment::CalendarDateTime read_utc(const TableReader& t, const std::string& key, const std::string& fallback) {
  const std::string text = t.string(key, fallback);
  try {
    environment::CalendarDateTime c = environment::parse_iso8601(text);
    environment::time_scales_from_utc(c);  // UTC defined (1960 on), leap seconds valid
    return c;
  } catch (const std::exception& e) {
    t.fail(key, std::string("not a UTC time (YYYY-MM-DDThh:mm:ssZ): ") + e.what());
  }
}

Mat3 read_inertia(const TableReader& v) {
  if (!v.has("inertia_kg_m2")) return vehicle::default_inertia();
  const auto rows = v.number_rows("inertia_kg_m2", 3);
  if (rows.size() != 3) v.fail("inertia_kg_m2", "must be 3 rows of 3 numbers (kg·m², body axes)");
  Mat3 i;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) i(r, c) = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  const double scale = i.cwiseAbs().maxCoeff();
  // A file gives the matrix to a handful of decimals; 1e-9 of the largest entry only trips on a
  // matrix that was typed asymmetric, not on rounding.
  if ((i - i.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    v.fail("inertia_kg_m2", "must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> es(i);
  const Vec3 j = es.eigenvalues();
  if (!(j.minCoeff() > 0.0))
    v.fail("inertia_kg_m2", "must be positive definite (principal moments " + std::to_string(j[0]) + ", " +
                                std::to_string(j[1]) + ", " + std::to_string(j[2]) + " kg·m²; negative inertia)");
  // Physical bodies obey the triangle inequality of principal moments (each ≤ the sum of the
  // others); 1e-9 relative slack for a flat body typed with round numbers.
  if (j[2] > (j[0] + j[1]) * (1.0 + 1e-9))
    v.fail("inertia_kg_m2", "principal moments violate J3 <= J1 + J2: no rigid body has this inertia");
  return i;
}

// ---- [vehicle.wheels] ----
void read_wheels(const TableReader& v, vehicle::DynamicsParams& d) {
  auto w = v.table("wheels");
  vehicle::ReactionWheelParams& p = d.wheel;
  if (!w) return;  // defaults: three orthogonal induction-motor wheels, Table 1
  if (w->has("count") && w->has("axes")) w->fail("axes", "give either count or axes, not both");
  if (w->has("axes")) {
    const auto rows = w->number_rows("axes", 3);
    if (rows.size() > static_cast<std::size_t>(vehicle::kMaxWheelCount))
      w->fail("axes", "at most " + std::to_string(vehicle::kMaxWheelCount) + " wheels");
    vehicle::WheelAxes a(3, static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Vec3 e = vec3(rows[i]);
      if (!(e.norm() > 1e-12)) w->fail("axes", "wheel " + std::to_string(i + 1) + " has a zero axis");
      a.col(static_cast<Eigen::Index>(i)) = e.normalized();
    }
    d.wheel_axes_body = a;
  } else {
    const std::int64_t n = w->integer("count", 3);
    if (n == 0) {
      d.wheel_axes_body = vehicle::WheelAxes(3, 0);
    } else if (n == 3) {
      d.wheel_axes_body = vehicle::orthogonal_wheel_axes();
    } else if (n == 4) {
      d.wheel_axes_body = vehicle::four_wheel_axes();
    } else {
      w->fail("count", "must be 0, 3 (body x, y, z) or 4 (x, y, z and (1,1,1)/√3); give axes for other layouts");
    }
  }
  const std::string model = w->choice("model", {"induction", "ideal"}, "induction");
  p.model = model == "ideal" ? vehicle::WheelModel::kIdeal : vehicle::WheelModel::kInductionMotor;
  p.inertia_kg_m2 = positive(*w, "inertia_kg_m2", p.inertia_kg_m2);
  p.peak_torque_nm = positive(*w, "peak_torque_nm", p.peak_torque_nm);
  p.coulomb_friction_nm = non_negative(*w, "coulomb_friction_nm", p.coulomb_friction_nm);
  p.viscous_friction_nm_s_rad = non_negative(*w, "viscous_friction_nm_s_rad", p.viscous_friction_nm_s_rad);
  p.synchronous_speed_rad_s = positive(*w, "synchronous_speed_rpm", p.synchronous_speed_rad_s / kRpm) * kRpm;
  p.peak_torque_slip_rad_s = positive(*w, "peak_torque_slip_rpm", p.peak_torque_slip_rad_s / kRpm) * kRpm;
  p.dead_zone = non_negative(*w, "dead_zone", p.dead_zone);
  p.ideal_max_torque_nm = positive(*w, "max_torque_nm", p.ideal_max_torque_nm);
  w->reject_unknown_keys();
}

void read_thrusters(const TableReader& v, vehicle::ThrusterParams& p) {
  auto t = v.table("thrusters");
  if (!t) return;
  p.mode = t->choice("mode", {"ideal", "pulsed"}, "ideal") == "pulsed" ? vehicle::ThrusterMode::kPulsed
                                                                        : vehicle::ThrusterMode::kContinuous;
  p.lever_arm_m = positive(*t, "lever_arm_m", p.lever_arm_m);
  p.max_thrust_n = positive(*t, "max_thrust_n", p.max_thrust_n);
  p.pulse_period_s = positive(*t, "pulse_period_s", p.pulse_period_s);
  p.quantization_step_nm = positive(*t, "quantization_step_nm", p.quantization_step_nm);
  t->reject_unknown_keys();
}

vehicle::Mounting read_mounting(const TableReader& t) {
  vehicle::Mounting m;
  m.q_sensor_body = read_quaternion(t, "q_sensor_body", Quaternion::identity());
  return m;
}

void read_sensors(const TableReader& v, vehicle::PlantParams& p) {
  auto s = v.table("sensors");
  if (!s) return;
  vehicle::SensorSuite& suite = p.sensors;
  if (auto t = s->table("sun")) {
    suite.sun_sensor = t->boolean("enabled", true);
    p.sun_sensor.sigma_rad = positive(*t, "sigma_deg", p.sun_sensor.sigma_rad / kDeg) * kDeg;
    p.sun_sensor.half_fov_rad = positive(*t, "half_fov_deg", p.sun_sensor.half_fov_rad / kDeg) * kDeg;
    p.sun_sensor.albedo = non_negative(*t, "albedo", 0.0);
    if (p.sun_sensor.albedo > 1.0) t->fail("albedo", "must be in [0, 1] (the Earth's mean is about 0.3)");
    p.sun_sensor.mounting = read_mounting(*t);
    t->reject_unknown_keys();
  }
  if (auto t = s->table("horizon")) {
    suite.horizon_sensor = t->boolean("enabled", true);
    p.horizon_sensor.sigma_rad = positive(*t, "sigma_deg", p.horizon_sensor.sigma_rad / kDeg) * kDeg;
    p.horizon_sensor.rate_coefficient_s = non_negative(*t, "rate_coefficient_s", p.horizon_sensor.rate_coefficient_s);
    p.horizon_sensor.half_fov_rad = positive(*t, "half_fov_deg", p.horizon_sensor.half_fov_rad / kDeg) * kDeg;
    p.horizon_sensor.mounting = read_mounting(*t);
    t->reject_unknown_keys();
  }
  if (auto t = s->table("star_tracker")) {
    suite.star_tracker = t->boolean("enabled", true);
    p.star_tracker.sigma_total_rad = positive(*t, "sigma_deg", p.star_tracker.sigma_total_rad / kDeg) * kDeg;
    p.star_tracker.boresight_body = read_vec3(*t, "boresight_body", p.star_tracker.boresight_body);
    if (!(p.star_tracker.boresight_body.norm() > 0.0)) t->fail("boresight_body", "must be a non-zero vector");
    for (const auto& [key, angle] : {std::pair<const char*, double*>{"sun_exclusion_deg", &p.star_tracker.sun_exclusion_rad},
                                     std::pair<const char*, double*>{"earth_exclusion_deg", &p.star_tracker.earth_exclusion_rad},
                                     std::pair<const char*, double*>{"moon_exclusion_deg", &p.star_tracker.moon_exclusion_rad}}) {
      *angle = non_negative(*t, key, 0.0) * kDeg;
      if (*angle >= 179.0 * kDeg) t->fail(key, "must be below 179°");
    }
    t->reject_unknown_keys();
  }
  if (auto t = s->table("gyro")) {
    suite.gyro = t->boolean("enabled", true);
    p.gyro.sigma_v_rad_s =
        non_negative(*t, "sigma_v_arcsec_s", p.gyro.sigma_v_rad_s / environment::kArcsecToRad) * environment::kArcsecToRad;
    p.gyro.sigma_u_rad_s2 =
        non_negative(*t, "sigma_u_arcsec_s2", p.gyro.sigma_u_rad_s2 / environment::kArcsecToRad) * environment::kArcsecToRad;
    p.gyro.constant_bias_rad_s = read_vec3(*t, "bias_rad_s", Vec3::Zero());
    p.gyro.initial_random_walk_rad_s = read_vec3(*t, "initial_random_walk_rad_s", Vec3::Zero());
    t->reject_unknown_keys();
  }
  if (auto t = s->table("gps")) {
    suite.gps = t->boolean("enabled", true);
    p.gps.sigma_m = non_negative(*t, "sigma_m", p.gps.sigma_m);
    t->reject_unknown_keys();
  }
  if (auto t = s->table("beacon")) {
    suite.beacon_sensor = t->boolean("enabled", true);
    p.beacon_sensor.sigma_m_rad = positive(*t, "sigma_m_rad", p.beacon_sensor.sigma_m_rad);
    p.beacon_sensor.d = non_negative(*t, "d", p.beacon_sensor.d);
    if (t->has("half_fov_deg")) {
      const double fov = positive(*t, "half_fov_deg", 60.0);
      if (!(fov < 90.0)) t->fail("half_fov_deg", "must be < 90 (a focal-plane head)");
      p.beacon_sensor.heads = vehicle::six_face_beacon_heads(fov * kDeg);
    }
    t->reject_unknown_keys();
  }
  if (auto t = s->table("magnetometer")) {  // opt-in: the table switches it on
    suite.magnetometer = t->boolean("enabled", true);
    p.magnetometer.sigma_t = non_negative(*t, "sigma_nt", 0.0) * 1e-9;
    p.magnetometer.bias_t = read_vec3(*t, "bias_nt", Vec3::Zero()) * 1e-9;
    p.magnetometer.q_misalignment = read_quaternion(*t, "q_sensor_body", Quaternion::identity());
    t->reject_unknown_keys();
  }
  if (auto t = s->table("wheel_tachometer")) {
    suite.wheel_tachometer = t->boolean("enabled", true);
    t->reject_unknown_keys();
  }
  s->reject_unknown_keys();
}

void read_estimator(const TableReader& v, const VehicleSpec& spec, EstimatorSpec& e) {
  auto t = v.table("estimator");
  const vehicle::SensorSuite& s = spec.plant.sensors;
  if (t) {
    const std::string a = t->choice("attitude", {"mekf", "qmethod", "triad", "relative"}, "mekf");
    e.attitude = a == "qmethod"   ? AttitudeEstimator::kQMethod
                 : a == "triad"   ? AttitudeEstimator::kTriad
                 : a == "relative" ? AttitudeEstimator::kRelative
                                   : AttitudeEstimator::kMekf;
    e.rate = t->choice("rate", {"gyro", "ekf"}, "gyro") == "ekf" ? RateEstimator::kEkf : RateEstimator::kGyro;
  }
  // Observations: by default every attitude sensor the vehicle carries.
  std::vector<std::string> obs_default;
  if (s.sun_sensor) obs_default.push_back("sun");
  if (s.horizon_sensor) obs_default.push_back("earth");
  if (s.star_tracker) obs_default.push_back("star_tracker");
  if (s.magnetometer) obs_default.push_back("magnetometer");
  const std::vector<std::string> obs = t ? t->strings("observations", obs_default) : obs_default;
  e.use_sun = e.use_earth = e.use_star_tracker = e.use_magnetometer = false;
  for (const auto& o : obs) {
    if (o == "sun") {
      e.use_sun = true;
    } else if (o == "earth") {
      e.use_earth = true;
    } else if (o == "star_tracker") {
      e.use_star_tracker = true;
    } else if (o == "magnetometer") {
      e.use_magnetometer = true;
    } else {
      t->fail("observations", "\"" + o + "\" is not one of \"sun\", \"earth\", \"star_tracker\", \"magnetometer\"");
    }
  }
  const auto need = [&](bool ok, const std::string& key, const std::string& problem) {
    if (!ok) {
      if (t) t->fail(key, problem);
      v.fail("estimator", problem);
    }
  };

  vehicle::MekfParameters& m = e.mekf;
  if (t) {
    m.mode = t->boolean("drift", true) ? vehicle::MekfMode::kAttitudeAndDrift : vehicle::MekfMode::kAttitudeOnly;
    m.attitude_noise = t->choice("process_noise", {"constant", "variable"}, "constant") == "variable"
                           ? vehicle::AttitudeProcessNoise::kRateDependent
                           : vehicle::AttitudeProcessNoise::kConstant;
    m.attitude_noise_variance = positive(*t, "attitude_noise_variance", m.attitude_noise_variance);
    m.drift_noise_variance = positive(*t, "drift_noise_variance", m.drift_noise_variance);
    if (auto q = t->table("variable_q")) {
      m.rate_dependent_noise.n = q->number("n", m.rate_dependent_noise.n);
      m.rate_dependent_noise.g = positive(*q, "g", m.rate_dependent_noise.g);
      m.rate_dependent_noise.b_rad_s = non_negative(*q, "b_rad_s", m.rate_dependent_noise.b_rad_s);
      m.rate_dependent_noise.f_s = positive(*q, "f_s", m.rate_dependent_noise.f_s);
      m.rate_dependent_noise.p = q->number("p", m.rate_dependent_noise.p);
      q->reject_unknown_keys();
    }
    const bool computed = t->choice("measurement_covariance", {"paper", "computed"}, "paper") == "computed";
    m.vector_covariance =
        computed ? vehicle::MeasurementCovariance::kFromReading : vehicle::MeasurementCovariance::kPaperConstant;
    m.star_tracker_covariance = m.vector_covariance;
    m.sun_variance = positive(*t, "sun_variance", m.sun_variance);
    m.earth_variance = positive(*t, "earth_variance", m.earth_variance);
    m.star_tracker_variance = positive(*t, "star_tracker_variance", m.star_tracker_variance);
    m.transition = t->choice("transition", {"first-order", "exact"}, "first-order") == "exact"
                       ? vehicle::MekfTransition::kExact
                       : vehicle::MekfTransition::kFirstOrder;
    m.vector_sensitivity = t->choice("sensitivity", {"midpoint", "predicted"}, "midpoint") == "predicted"
                               ? vehicle::VectorSensitivity::kPredicted
                               : vehicle::VectorSensitivity::kMidpoint;
    m.initial_attitude_variance = positive(*t, "initial_attitude_variance", m.initial_attitude_variance);
    m.initial_drift_variance = positive(*t, "initial_drift_variance", m.initial_drift_variance);
    m.known_drift_rad_s = -read_vec3(*t, "known_gyro_drift_rad_s", Vec3::Zero());
    e.initial_gyro_drift_rad_s = read_vec3(*t, "initial_gyro_drift_rad_s", Vec3::Zero());
    if (t->has("q_initial") && t->has("initial_error_deg"))
      t->fail("initial_error_deg", "give either q_initial or initial_error_deg, not both");
    if (t->has("q_initial")) e.q_initial = read_quaternion(*t, "q_initial");
    e.initial_error_rad = non_negative(*t, "initial_error_deg", 0.0) * kDeg;
    if (t->has("initial_error_axis")) e.initial_error_axis = read_unit_axis(*t, "initial_error_axis");
    e.qmethod.weighting = t->choice("weighting", {"inverse-sigma", "inverse-variance"}, "inverse-sigma") ==
                                  "inverse-variance"
                              ? vehicle::WahbaWeighting::kInverseVariance
                              : vehicle::WahbaWeighting::kInverseSigma;
    if (auto r = t->table("rate_ekf")) {
      e.rate_ekf.process_noise_variance = positive(*r, "process_noise_variance", e.rate_ekf.process_noise_variance);
      e.rate_ekf.initial_rate_variance = positive(*r, "initial_rate_variance", e.rate_ekf.initial_rate_variance);
      e.rate_ekf.integration = r->choice("integration", {"rk4", "euler"}, "rk4") == "euler"
                                   ? vehicle::RateIntegration::kEuler
                                   : vehicle::RateIntegration::kRungeKutta4;
      r->reject_unknown_keys();
    }
    t->reject_unknown_keys();
  }

  // What each estimator needs from the sensor suite.
  const std::string obs_key = "observations";
  switch (e.attitude) {
    case AttitudeEstimator::kQMethod:
    case AttitudeEstimator::kTriad:
      need((s.sun_sensor ? 1 : 0) + (s.horizon_sensor ? 1 : 0) + (s.magnetometer ? 1 : 0) >= 2, "attitude",
           std::string(e.attitude == AttitudeEstimator::kQMethod ? "qmethod" : "triad") +
               " needs two of the Sun sensor, the horizon sensor and a magnetometer (vehicle.sensors.sun / .horizon / .magnetometer)");
      need(!s.magnetometer || spec.plant.magnetometer.sigma_t > 0.0, "attitude",
           "the magnetometer's weight needs its noise: vehicle.sensors.magnetometer.sigma_nt must be > 0");
      need(s.gps, "attitude", "vector observations need the GPS position for their reference directions");
      break;
    case AttitudeEstimator::kMekf:
      need(e.use_sun || e.use_earth || e.use_star_tracker || e.use_magnetometer, obs_key,
           "the MEKF has no observation: enable a Sun sensor, horizon sensor, star tracker or magnetometer and list it");
      need(!e.use_magnetometer || s.magnetometer, obs_key,
           "lists \"magnetometer\" but the vehicle has no [vehicle.sensors.magnetometer]");
      need(!e.use_magnetometer || s.gps, obs_key,
           "the magnetometer's reference field needs the GPS position (vehicle.sensors.gps)");
      need(!e.use_magnetometer || spec.plant.magnetometer.sigma_t > 0.0, obs_key,
           "the MEKF weighs the magnetometer by its noise: vehicle.sensors.magnetometer.sigma_nt must be > 0");
      need(!e.use_sun || s.sun_sensor, obs_key, "lists \"sun\" but vehicle.sensors.sun is disabled");
      need(!e.use_earth || s.horizon_sensor, obs_key, "lists \"earth\" but vehicle.sensors.horizon is disabled");
      need(!e.use_star_tracker || s.star_tracker, obs_key,
           "lists \"star_tracker\" but vehicle.sensors.star_tracker is disabled");
      need(s.gyro, "attitude", "the MEKF propagates with the gyro: vehicle.sensors.gyro is disabled");
      need(!(e.use_sun || e.use_earth) || s.gps, obs_key,
           "Sun/Earth observations need the GPS position for their reference directions (vehicle.sensors.gps)");
      break;
    case AttitudeEstimator::kRelative:
      need(s.gyro, "attitude", "the relative estimator propagates with the gyro: vehicle.sensors.gyro is disabled");
      need(s.beacon_sensor, "attitude", "the relative estimator needs the beacon sensor (vehicle.sensors.beacon)");
      break;
  }
  if (e.rate == RateEstimator::kEkf) need(s.gyro, "rate", "the rate EKF needs the gyro (vehicle.sensors.gyro)");
  if (e.rate == RateEstimator::kGyro) need(s.gyro, "rate", "the rate estimate needs the gyro (vehicle.sensors.gyro)");
}

void read_controller(const TableReader& v, const VehicleSpec& spec, ControllerSpec& c) {
  auto t = v.table("controller");
  if (!t) return;
  const std::string kind = t->choice("kind", {"none", "mlqr", "wheel-reset"}, "none");
  c.kind = kind == "mlqr" ? ControllerKind::kMlqr : kind == "wheel-reset" ? ControllerKind::kWheelReset : ControllerKind::kNone;
  c.actuator = t->choice("actuator", {"wheels", "thrusters"}, c.kind == ControllerKind::kWheelReset ? "thrusters" : "wheels") ==
                       "thrusters"
                   ? vehicle::ActuatorMode::kThrusters
                   : vehicle::ActuatorMode::kWheels;
  vehicle::LqrWeights& w = c.actuator == vehicle::ActuatorMode::kThrusters ? c.thruster_weights : c.wheel_weights;
  w.attitude = positive(*t, "attitude_weight", w.attitude);
  w.rate = positive(*t, "rate_weight", w.rate);
  w.control = positive(*t, "control_weight", w.control);
  vehicle::SupervisorParameters& s = c.supervisor;
  s.target_threshold_rad = positive(*t, "target_threshold_deg", s.target_threshold_rad / kDeg) * kDeg;
  s.step_threshold_rad = positive(*t, "step_threshold_deg", s.step_threshold_rad / kDeg) * kDeg;
  s.step_angle_rad = positive(*t, "step_deg", s.step_angle_rad / kDeg) * kDeg;
  s.rate_threshold_rad_s = positive(*t, "rate_threshold_deg_s", s.rate_threshold_rad_s / kDeg) * kDeg;
  s.wheel_speed_threshold_rad_s = positive(*t, "wheel_speed_threshold_rpm", s.wheel_speed_threshold_rad_s / kRpm) * kRpm;
  c.wheel_reset_time_constant_s = positive(*t, "time_constant_s", c.wheel_reset_time_constant_s);
  c.wheel_reset_compensate = t->boolean("compensate", true);
  t->reject_unknown_keys();

  const int wheels = static_cast<int>(spec.plant.dynamics.wheel_axes_body.cols());
  if (c.kind == ControllerKind::kMlqr && c.actuator == vehicle::ActuatorMode::kWheels) {
    if (wheels < 3) t->fail("actuator", "wheel control needs at least 3 wheels (vehicle.wheels.count is " + std::to_string(wheels) + ")");
    Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd(spec.plant.dynamics.wheel_axes_body));  // 3 × wheels, wheels ≥ 3
    if (lu.rank() < 3) t->fail("actuator", "wheel control needs wheels whose axes span 3 dimensions");
  }
  if (c.kind == ControllerKind::kWheelReset) {
    if (wheels == 0) t->fail("kind", "wheel-reset needs wheels (vehicle.wheels.count)");
    if (c.actuator != vehicle::ActuatorMode::kThrusters) t->fail("actuator", "wheel-reset holds the attitude with the thrusters");
  }
  if (c.kind != ControllerKind::kNone && wheels > 0 && !spec.plant.sensors.wheel_tachometer)
    t->fail("kind", "the controller needs the wheel speeds (vehicle.sensors.wheel_tachometer)");
}

// [vehicle.magnetorquers]: three rods along the body axes and the law that drives them (opt-in).
void read_magnetorquers(const TableReader& v, VehicleSpec& spec) {
  const auto t = v.table("magnetorquers");
  if (!t) return;
  vehicle::PlantParams& p = spec.plant;
  ControllerSpec& c = spec.controller;
  p.magnetorquers = t->boolean("enabled", true);
  p.magnetorquer.max_dipole_a_m2 = read_vec3(*t, "max_dipole_a_m2", p.magnetorquer.max_dipole_a_m2);
  for (int i = 0; i < 3; ++i)
    if (!(p.magnetorquer.max_dipole_a_m2[i] > 0.0)) t->fail("max_dipole_a_m2", "every axis must be > 0 (A·m²)");
  const std::string law = t->choice("law", {"cross-product", "bdot", "bdot-gyro"}, "cross-product");
  c.magnetic_law = law == "bdot" ? MagneticLaw::kBdot : law == "bdot-gyro" ? MagneticLaw::kBdotGyro : MagneticLaw::kCrossProduct;
  c.magnetic_gain = positive(*t, "gain", c.magnetic_law == MagneticLaw::kCrossProduct ? 2e-3 : 3e7);
  t->reject_unknown_keys();
  if (!p.magnetorquers) {
    c.magnetic_law = MagneticLaw::kNone;
    return;
  }
  const vehicle::SensorSuite& s = p.sensors;
  if (!s.magnetometer) t->fail("law", "the magnetorquers' law needs the magnetometer ([vehicle.sensors.magnetometer])");
  if (c.magnetic_law == MagneticLaw::kCrossProduct) {
    if (p.dynamics.wheel_axes_body.cols() == 0 || !s.wheel_tachometer)
      t->fail("law", "cross-product momentum management needs wheels and their tachometer");
    if (c.kind == ControllerKind::kNone) t->fail("law", "cross-product momentum management needs a controller holding the attitude");
  } else {
    if (c.kind != ControllerKind::kNone) t->fail("law", "B-dot detumbling is the vehicle's only control: vehicle.controller.kind must be \"none\"");
    if (c.magnetic_law == MagneticLaw::kBdotGyro && !s.gyro) t->fail("law", "bdot-gyro needs the gyro (vehicle.sensors.gyro)");
  }
}

void read_targets(const TableReader& v, const Scenario& sc, VehicleSpec& spec) {
  double last = -1.0;
  for (const TableReader& t : v.tables("target")) {
    TargetSpec target;
    target.start_s = non_negative(t, "start_s", 0.0);
    if (!(target.start_s < sc.duration_s)) t.fail("start_s", "must be before the end of the run (duration_s)");
    if (!(target.start_s > last)) t.fail("start_s", "targets must be in increasing start_s order");
    last = target.start_s;
    if (t.has("q_eci") == (t.has("offset_deg") || t.has("offset_axis")))
      t.fail("q_eci", "give either q_eci or offset_deg with offset_axis");
    if (t.has("q_eci")) {
      target.q_target_eci = read_quaternion(t, "q_eci");
    } else {
      // A rotation of the initial attitude: q̄_target = q̄(axis, angle) ⊗ q̄_init.
      const double angle = t.number("offset_deg") * kDeg;
      const Vec3 axis = read_unit_axis(t, "offset_axis");
      target.q_target_eci = vehicle::compose(vehicle::from_axis_angle(axis, angle), spec.plant.initial_state.q_body_eci);
    }
    t.reject_unknown_keys();
    spec.targets.push_back(target);
  }
}

// The vehicle's orbit: r_eci_m / v_eci_m_s (default §VIII) displaced by formation_offset_m (ECI,
// same velocity: the seed scenarios), or that orbit taken as the chief's and the vehicle placed by
// its LVLH relative state [vehicle.relative_orbit] (environment/relative_orbit.hpp).
void read_orbit(const TableReader& v, VehicleSpec& spec) {
  vehicle::DynamicsState& x = spec.plant.initial_state;
  const environment::OrbitState seed = environment::seed001_initial_state();
  const environment::OrbitState reference{read_vec3(v, "r_eci_m", seed.r_eci_m), read_vec3(v, "v_eci_m_s", seed.v_eci_m_s)};
  x.r_eci_m = reference.r_eci_m + read_vec3(v, "formation_offset_m", Vec3::Zero());
  x.v_eci_m_s = reference.v_eci_m_s;
  const auto t = v.table("relative_orbit");
  if (!t) return;
  if (v.has("formation_offset_m")) v.fail("formation_offset_m", "give either formation_offset_m or [vehicle.relative_orbit], not both");
  environment::RelativeState rel;
  rel.rho_lvlh_m = read_vec3(*t, "position_lvlh_m", Vec3::Zero());
  rel.rho_dot_lvlh_m_s = read_vec3(*t, "velocity_lvlh_m_s", Vec3::Zero());
  // Or relative orbital elements (the deputy's classical elements minus the chief's).
  static const char* const kElementKeys[] = {"delta_a_m", "delta_e", "delta_i_deg", "delta_raan_deg",
                                             "delta_arg_periapsis_deg", "delta_mean_anomaly_deg"};
  bool by_elements = false;
  for (const char* k : kElementKeys) by_elements = by_elements || t->has(k);
  if (by_elements && (t->has("position_lvlh_m") || t->has("velocity_lvlh_m_s")))
    t->fail("position_lvlh_m", "give either the LVLH state or the relative elements (delta_*), not both");
  environment::RelativeElements roe;
  roe.da_m = t->number("delta_a_m", 0.0);
  roe.de = t->number("delta_e", 0.0);
  roe.di_rad = t->number("delta_i_deg", 0.0) * kDeg;
  roe.draan_rad = t->number("delta_raan_deg", 0.0) * kDeg;
  roe.darg_periapsis_rad = t->number("delta_arg_periapsis_deg", 0.0) * kDeg;
  roe.dmean_anomaly_rad = t->number("delta_mean_anomaly_deg", 0.0) * kDeg;
  const bool no_drift = t->boolean("no_drift", !by_elements);
  if (by_elements && no_drift && roe.da_m != 0.0)
    t->fail("no_drift", "with relative elements the no-drift condition is delta_a_m = 0; give one or the other");
  t->reject_unknown_keys();
  try {
    environment::OrbitState d = by_elements ? environment::deputy_from_relative_elements(reference, roe)
                                            : environment::deputy_from_relative(reference, rel);
    if (no_drift) d = environment::without_drift(reference, d);
    x.r_eci_m = d.r_eci_m;
    x.v_eci_m_s = d.v_eci_m_s;
  } catch (const std::invalid_argument& e) {
    t->fail("", e.what());
  }
  spec.relative_orbit = true;
}

// [vehicle.disturbances]: the environment torques, each switched by itself (all off by default),
// and the flat panels [[vehicle.disturbances.panel]] that SRP and drag act on.
void read_disturbances(const TableReader& v, vehicle::EnvironmentTorqueParams& e) {
  const auto t = v.table("disturbances");
  if (!t) return;
  e.srp = t->boolean("srp", false);
  e.drag = t->boolean("drag", false);
  e.drag_coefficient = positive(*t, "drag_coefficient", e.drag_coefficient);
  e.residual_dipole = t->boolean("residual_dipole", false);
  e.dipole_body_a_m2 = read_vec3(*t, "dipole_body_a_m2", Vec3::Zero());
  for (const TableReader& pt : t->tables("panel")) {
    vehicle::FlatPanel panel;
    panel.normal_body = read_vec3(pt, "normal_body", panel.normal_body);
    if (!(panel.normal_body.norm() > 0.0)) pt.fail("normal_body", "must be a non-zero vector");
    panel.area_m2 = positive(pt, "area_m2", 1.0);
    panel.centre_body_m = read_vec3(pt, "centre_body_m", Vec3::Zero());
    panel.specular = non_negative(pt, "specular", 0.0);
    panel.diffuse = non_negative(pt, "diffuse", 0.0);
    if (panel.specular + panel.diffuse > 1.0) pt.fail("diffuse", "specular + diffuse must be <= 1");
    pt.reject_unknown_keys();
    e.panels.push_back(panel);
  }
  if ((e.srp || e.drag) && e.panels.empty()) t->fail("panel", "srp and drag need at least one [[vehicle.disturbances.panel]]");
  t->reject_unknown_keys();
}

VehicleSpec read_vehicle(const TableReader& v, const Scenario& sc) {
  VehicleSpec spec;
  const std::int64_t id = v.integer("id");
  // 0 is the coordinator's "no vehicle" (no chief, a decision about the whole formation).
  if (id < 1 || id > 0xFFFFFFFFLL) v.fail("id", "must be in [1, 4294967295]");
  spec.id = static_cast<VehicleId>(id);

  vehicle::PlantParams& p = spec.plant;
  vehicle::DynamicsParams& d = p.dynamics;
  d.inertia_kg_m2 = read_inertia(v);
  d.period_s = sc.step_s;
  d.substeps = sc.substeps;
  p.gyro.sample_period_s = sc.step_s;
  d.disturbances.gravity_gradient = v.boolean("gravity_gradient", true);
  d.disturbances.constant_torque_body_nm = read_vec3(v, "constant_torque_body_nm", Vec3::Zero());
  d.gravity.j2 = v.boolean("j2", false);
  read_disturbances(v, p.environment_torques);
  read_wheels(v, d);
  read_thrusters(v, p.thrusters);
  read_sensors(v, p);
  if (sc.eclipse_model == EclipseModel::kConical) {
    p.sun_sensor.shadow = vehicle::ShadowModel::kConical;
    p.sun_sensor.min_sun_fraction = sc.eclipse_min_sun_fraction;
  } else if (sc.eclipse_model == EclipseModel::kNone) {
    // Conical test with a zero threshold: the visible fraction is always ≥ 0, so never in shadow.
    p.sun_sensor.shadow = vehicle::ShadowModel::kConical;
    p.sun_sensor.min_sun_fraction = 0.0;
  }

  vehicle::DynamicsState& x = p.initial_state;
  x.q_body_eci = read_quaternion(v, "q_body_eci", Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized());
  x.w_body_rad_s = read_rate(v, "w_body_deg_s", "w_body_rad_s");
  const int n = static_cast<int>(d.wheel_axes_body.cols());
  if (v.has("wheel_speed_rpm")) {
    const std::vector<double> s = v.numbers("wheel_speed_rpm", static_cast<std::size_t>(n));
    x.wheel_speed_rad_s = vehicle::WheelVector(n);
    for (int i = 0; i < n; ++i) x.wheel_speed_rad_s[i] = s[static_cast<std::size_t>(i)] * kRpm;
  } else {
    x.wheel_speed_rad_s = vehicle::WheelVector::Zero(n);
  }
  read_orbit(v, spec);
  if (!(x.r_eci_m.norm() > environment::kEarthEquatorialRadiusM))
    v.fail("r_eci_m", "the vehicle must be above the Earth's surface");

  read_estimator(v, spec, spec.estimator);
  spec.estimator.mekf.dt_s = sc.step_s;
  spec.estimator.rate_ekf.dt_s = sc.step_s;
  spec.estimator.rate_ekf.inertia_kg_m2 = d.inertia_kg_m2;
  spec.estimator.rate_ekf.gyro_noise_sigma_rad_s = p.gyro.sigma_v_rad_s > 0.0 ? p.gyro.sigma_v_rad_s : 1e-9;
  read_controller(v, spec, spec.controller);
  read_magnetorquers(v, spec);
  read_targets(v, sc, spec);
  v.reject_unknown_keys();

  // The models validate their own parameters; report their findings at this vehicle's table.
  try {
    vehicle::PlantParams trial = p;
    trial.vehicle_index = spec.id;
    vehicle::VehiclePlant plant(trial);
    vehicle::Mekf mekf(spec.estimator.mekf);
    vehicle::RateEkf ekf(spec.estimator.rate_ekf);
    vehicle::QMethodObserver q(spec.estimator.qmethod);
    (void)plant;
    (void)mekf;
    (void)ekf;
    (void)q;
  } catch (const std::invalid_argument& e) {
    v.fail("", std::string("invalid vehicle parameters: ") + e.what());
  }
  return spec;
}

coordinator::Strategy read_strategy(const TableReader& c) {
  const std::string s = c.choice("strategy", {"independent", "leader-following", "chief-first", "converse"}, "independent");
  if (s == "leader-following") return coordinator::Strategy::kLeaderFollowing;
  if (s == "chief-first") return coordinator::Strategy::kChiefFirst;
  if (s == "converse") return coordinator::Strategy::kConverse;
  return coordinator::Strategy::kIndependent;
}

CoordinatorSpec read_coordinator(const TableReader& c, const Scenario& sc) {
  CoordinatorSpec spec;
  coordinator::CoordinatorConfig& g = spec.config;
  g.strategy = read_strategy(c);
  g.q_target_eci = read_quaternion(c, "q_target_eci", g.q_target_eci);
  const std::int64_t chief = c.integer("chief", sc.vehicles.empty() ? 1 : sc.vehicles.front().id);
  bool found = false;
  for (const auto& v : sc.vehicles) found = found || v.id == chief;
  if (!found) c.fail("chief", "must be the id of one of the [[vehicle]] tables");
  g.chief = static_cast<coordinator::VehicleId>(chief);
  g.chief_settled_angle_rad = positive(c, "chief_settled_angle_deg", g.chief_settled_angle_rad / kDeg) * kDeg;
  g.chief_settled_rate_rad_s = positive(c, "chief_settled_rate_deg_s", g.chief_settled_rate_rad_s / kDeg) * kDeg;
  g.chief_settled_dwell_ticks = static_cast<std::int64_t>(
      std::llround(non_negative(c, "chief_settled_dwell_s", static_cast<double>(g.chief_settled_dwell_ticks) * sc.step_s) /
                   sc.step_s));
  g.average_switch_angle_rad = positive(c, "average_switch_angle_deg", g.average_switch_angle_rad / kDeg) * kDeg;
  spec.alignment_threshold_rad = positive(c, "alignment_threshold_deg", spec.alignment_threshold_rad / kDeg) * kDeg;
  g.monitoring.wheel_speed_limit_rad_s =
      positive(c, "wheel_speed_limit_rpm", g.monitoring.wheel_speed_limit_rad_s / kRpm) * kRpm;
  g.monitoring.wheel_reset_done_rad_s = positive(c, "wheel_reset_done_rpm", g.monitoring.wheel_reset_done_rad_s / kRpm) * kRpm;
  const std::int64_t fault = c.integer("estimator_fault_ticks", g.monitoring.estimator_fault_ticks);
  if (fault < 1) c.fail("estimator_fault_ticks", "must be >= 1");
  g.monitoring.estimator_fault_ticks = fault;
  g.monitoring.geometry_warning_angle_rad =
      non_negative(c, "geometry_warning_angle_deg", g.monitoring.geometry_warning_angle_rad / kDeg) * kDeg;
  const std::string fb = c.choice("fallback_estimator", {"qmethod", "triad", "mekf"}, "qmethod");
  g.monitoring.fallback_estimator = fb == "triad"  ? coordinator::EstimatorKind::kTriad
                                    : fb == "mekf" ? coordinator::EstimatorKind::kMekf
                                                   : coordinator::EstimatorKind::kQMethod;
  g.relative.branch_policy = c.choice("branch_policy", {"coplanar", "seed-eq81"}, "coplanar") == "seed-eq81"
                                 ? coordinator::BranchPolicy::kSeedEq81
                                 : coordinator::BranchPolicy::kCoplanar;
  // "chief": only the pairs the strategies use (every vehicle with the chief, Santos §VII), N − 1
  // instead of N(N−1)/2; coordinator.csv then has the rel_ columns of those pairs only.
  g.relative.pairs = c.choice("relative_pairs", {"all", "chief"}, "all") == "chief" ? coordinator::PairSelection::kWithChief
                                                                                   : coordinator::PairSelection::kAll;
  c.reject_unknown_keys();
  try {
    coordinator::GroupCoordinator trial(g, sc.vehicle_ids());
    (void)trial;
  } catch (const std::invalid_argument& e) {
    c.fail("", std::string("invalid coordinator parameters: ") + e.what());
  }
  return spec;
}

Scenario read(const TomlDocument& doc, const std::string& file) {
  const TableReader root = doc.root();
  Scenario sc;
  sc.file = file;
  sc.name = root.string("name", std::filesystem::path(file).stem().string());
  // The name is a folder (the default out/<name>) and part of the run id: one path component.
  if (sc.name.empty() || sc.name == "." || sc.name == ".." || sc.name.find_first_of("/\\") != std::string::npos)
    root.fail("name", "must be one folder name: not empty, '.', '..', and without '/' or '\\'");
  sc.description = root.string("description", "");
  sc.epoch_utc = read_utc(root, "epoch_utc", "2026-03-21T00:00:00Z");
  sc.duration_s = positive(root, "duration_s", 60.0);
  sc.step_s = positive(root, "step_s", 0.1);
  const std::int64_t substeps = root.integer("substeps", 4);
  if (substeps < 1 || substeps > 1000) root.fail("substeps", "must be in [1, 1000]");
  sc.substeps = static_cast<int>(substeps);
  const std::int64_t seed = root.integer("seed", 1);
  if (seed < 0) root.fail("seed", "must be >= 0");
  sc.seed = static_cast<std::uint64_t>(seed);
  // A whole number of ticks, and a bounded one: every tick writes a telemetry row per vehicle.
  constexpr double kMaxTicks = 1e8;
  const double steps = sc.duration_s / sc.step_s;
  const auto g = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", x);
    return std::string(b);
  };
  if (!(steps <= kMaxTicks))
    root.fail("duration_s", "is " + g(steps) + " steps of step_s; at most 1e8 per run (split a longer study)");
  if (std::fabs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps))
    root.fail("duration_s", "must be a whole number of step_s (" + g(sc.duration_s) + " s / " + g(sc.step_s) + " s = " +
                                g(steps) + " steps)");
  if (sc.ticks() < 1) root.fail("duration_s", "must be at least one step_s");
  sc.steady_state_start_s = non_negative(root, "steady_state_start_s", 0.0);
  if (!(sc.steady_state_start_s < sc.duration_s)) root.fail("steady_state_start_s", "must be before duration_s");
  sc.settle_threshold_rad = positive(root, "settle_threshold_deg", 0.1) * kDeg;
  const std::string sun = root.choice("sun_model", {"fixed", "circular", "almanac", "precise"}, "fixed");
  sc.sun_model = sun == "circular" ? SunModel::kCircular
                 : sun == "almanac" ? SunModel::kAlmanac
                 : sun == "precise" ? SunModel::kPrecise
                                    : SunModel::kFixed;
  sc.sun_equinox_utc = root.has("sun_equinox_utc") ? read_utc(root, "sun_equinox_utc", "") : sc.epoch_utc;
  const std::string ecl = root.choice("eclipse_model", {"cylindrical", "conical", "none"}, "cylindrical");
  sc.eclipse_model = ecl == "conical" ? EclipseModel::kConical : ecl == "none" ? EclipseModel::kNone : EclipseModel::kCylindrical;
  sc.eclipse_min_sun_fraction = non_negative(root, "eclipse_min_sun_fraction", 0.5);
  if (sc.eclipse_min_sun_fraction > 1.0) root.fail("eclipse_min_sun_fraction", "must be in [0, 1]");

  const std::vector<TableReader> vehicles = root.tables("vehicle");
  if (vehicles.empty()) root.fail("vehicle", "missing: at least one [[vehicle]] table is required");
  if (vehicles.size() > kMaxScenarioVehicles)
    root.fail("vehicle", std::to_string(vehicles.size()) + " [[vehicle]] tables; a scenario holds at most " +
                             std::to_string(kMaxScenarioVehicles) + " (one telemetry file each)");
  for (const TableReader& v : vehicles) {
    VehicleSpec spec = read_vehicle(v, sc);
    for (const auto& other : sc.vehicles)
      if (other.id == spec.id) v.fail("id", "duplicate vehicle id " + std::to_string(spec.id));
    sc.vehicles.push_back(std::move(spec));
  }
  std::sort(sc.vehicles.begin(), sc.vehicles.end(), [](const VehicleSpec& a, const VehicleSpec& b) { return a.id < b.id; });
  // Orbit telemetry (ECI position, separations to every other vehicle): opt-in, so that the
  // telemetry (and hash) of scenarios without relative orbits stays what it was.
  bool orbit_telemetry = root.boolean("orbit_telemetry", false);
  for (const VehicleSpec& v : sc.vehicles) orbit_telemetry = orbit_telemetry || v.relative_orbit;
  sc.orbit_telemetry = orbit_telemetry;
  if (orbit_telemetry) {
    for (VehicleSpec& v : sc.vehicles) {
      v.orbit_telemetry = true;
      for (const VehicleSpec& other : sc.vehicles)
        if (other.id != v.id) v.separation_to.push_back(other.id);
    }
  }

  if (auto c = root.table("coordinator")) {
    if (sc.vehicles.size() > kMaxFormationSize)
      c->fail("", std::to_string(sc.vehicles.size()) + " vehicles; a formation holds at most " +
                      std::to_string(kMaxFormationSize) + " (each vehicle reports its lines of sight to at most " +
                      std::to_string(kMaxFormationSize - 1) + " others)");
    sc.coordinator = read_coordinator(*c, sc);
  }
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const TableReader& v = vehicles[i];
    const auto id = static_cast<VehicleId>(v.integer("id"));
    const VehicleSpec& spec = sc.vehicle(id);
    if (spec.estimator.attitude == AttitudeEstimator::kRelative && !sc.coordinator)
      v.fail("estimator", "the relative estimator needs a [coordinator] to supply the attitude (§VII)");
  }
  sc.dispersions = read_dispersions(root);
  root.reject_unknown_keys();
  return sc;
}

}  // namespace

std::int64_t Scenario::ticks() const { return static_cast<std::int64_t>(std::llround(duration_s / step_s)); }

const VehicleSpec& Scenario::vehicle(VehicleId id) const {
  for (const auto& v : vehicles)
    if (v.id == id) return v;
  throw std::out_of_range("scenario '" + name + "' has no vehicle " + std::to_string(id));
}

std::vector<VehicleId> Scenario::vehicle_ids() const {
  std::vector<VehicleId> ids;
  for (const auto& v : vehicles) ids.push_back(v.id);
  return ids;
}

Scenario load_scenario(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ScenarioError(path, 0, "", "no such scenario file");
  TomlDocument doc = TomlDocument::from_file(path);
  return doc.read_unknown_keys_first([&](const TomlDocument& d) { return read(d, path); });
}

Scenario load_scenario(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  if (!std::filesystem::is_regular_file(path)) throw ScenarioError(path, 0, "", "no such scenario file");
  TomlDocument doc = TomlDocument::from_file(path);
  for (const ScenarioOverride& o : overrides) doc.set(o.key, o.value);
  return doc.read_unknown_keys_first([&](const TomlDocument& d) { return read(d, path); });
}

Scenario parse_scenario(const std::string& text, const std::string& name) {
  TomlDocument doc = TomlDocument::from_string(text, name);
  return doc.read_unknown_keys_first([&](const TomlDocument& d) { return read(d, name); });
}

SunEphemeris::SunEphemeris(const Scenario& scenario)
    : model_(scenario.sun_model), epoch_(environment::time_scales_from_utc(scenario.epoch_utc)) {
  if (model_ == SunModel::kCircular) {
    const environment::TimeScales eq = environment::time_scales_from_utc(scenario.sun_equinox_utc);
    equinox_offset_s_ = environment::seconds_between(epoch_.jd_tt, eq.jd_tt);
  }
}

vehicle::Vec3 moon_position_eci_m(const environment::TimeScales& epoch, double t_s) {
  return environment::moon_precise_gcrs_m(environment::add_seconds(epoch.jd_tt, t_s));
}

vehicle::Vec3 SunEphemeris::position_eci_m(double t_s) const {
  switch (model_) {
    case SunModel::kFixed:
      return Vec3(environment::kAstronomicalUnitM, 0.0, 0.0);
    case SunModel::kCircular:
      return environment::sun_circular_eci_m(equinox_offset_s_ + t_s);
    case SunModel::kAlmanac: {
      const environment::SunAlmanac s = environment::sun_almanac(environment::add_seconds(epoch_.jd_tdb, t_s));
      return s.position_mod_au() * environment::kAstronomicalUnitM;
    }
    case SunModel::kPrecise:
      return environment::sun_precise_gcrs(environment::add_seconds(epoch_.jd_tdb, t_s)).position_gcrs_m;
  }
  return Vec3(environment::kAstronomicalUnitM, 0.0, 0.0);
}

const char* to_string(SunModel m) {
  switch (m) {
    case SunModel::kFixed: return "fixed";
    case SunModel::kCircular: return "circular";
    case SunModel::kAlmanac: return "almanac";
    case SunModel::kPrecise: return "precise";
  }
  return "?";
}

const char* to_string(EclipseModel m) {
  switch (m) {
    case EclipseModel::kNone: return "none";
    case EclipseModel::kCylindrical: return "cylindrical";
    case EclipseModel::kConical: return "conical";
  }
  return "?";
}

const char* to_string(AttitudeEstimator e) {
  switch (e) {
    case AttitudeEstimator::kQMethod: return "qmethod";
    case AttitudeEstimator::kTriad: return "triad";
    case AttitudeEstimator::kMekf: return "mekf";
    case AttitudeEstimator::kRelative: return "relative";
  }
  return "?";
}

const char* to_string(MagneticLaw m) {
  switch (m) {
    case MagneticLaw::kNone: return "none";
    case MagneticLaw::kCrossProduct: return "cross-product";
    case MagneticLaw::kBdot: return "bdot";
    case MagneticLaw::kBdotGyro: return "bdot-gyro";
  }
  return "?";
}

const char* to_string(ControllerKind c) {
  switch (c) {
    case ControllerKind::kNone: return "none";
    case ControllerKind::kMlqr: return "mlqr";
    case ControllerKind::kWheelReset: return "wheel-reset";
  }
  return "?";
}

}  // namespace formsim::sim
