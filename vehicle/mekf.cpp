#include "vehicle/mekf.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace formsim::vehicle {

namespace {

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("MekfParameters.") + name + " must be finite and > 0, got " +
                                std::to_string(value));
  }
}

// Φ blocks of eq. 29 for the propagation rate ω over dt.
void transition_blocks(MekfTransition model, const Vec3& w, double dt, Mat3& f, Mat3& g) {
  const Mat3 wx = skew(w);
  if (model == MekfTransition::kFirstOrder) {
    f = Mat3::Identity() - dt * wx;
    g = dt * Mat3::Identity();
    return;
  }
  // exp(−[ω×]t) = I − sin(|ω|t)/|ω| [ω×] + (1 − cos|ω|t)/|ω|² [ω×]², and its integral over [0, Δt].
  const double wn = w.norm();
  const double theta = wn * dt;
  double s_over_w;  // sin θ / |ω|
  double c1;        // (1 − cos θ)/|ω|²
  double c2;        // (Δt − sin θ/|ω|)/|ω|²
  if (theta < 1e-2) {
    // Series: the next terms are below 1e-16 relative at θ = 1e-2.
    const double t2 = theta * theta;
    s_over_w = dt * (1.0 - t2 / 6.0 + t2 * t2 / 120.0);
    c1 = dt * dt * (0.5 - t2 / 24.0 + t2 * t2 / 720.0);
    c2 = dt * dt * dt * (1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0);
  } else {
    const double sh = std::sin(0.5 * theta);
    s_over_w = std::sin(theta) / wn;
    c1 = 2.0 * sh * sh / (wn * wn);
    c2 = (dt - s_over_w) / (wn * wn);
  }
  const Mat3 wx2 = wx * wx;
  f = Mat3::Identity() - s_over_w * wx + c1 * wx2;
  g = dt * Mat3::Identity() - c1 * wx + c2 * wx2;
}

}  // namespace

Mekf::Mekf(const MekfParameters& parameters, const Quaternion& q0_body_eci, const Vec3& mu0_rad_s)
    : parameters_(parameters) {
  require_positive(parameters.dt_s, "dt_s");
  require_positive(parameters.attitude_noise_variance, "attitude_noise_variance");
  require_positive(parameters.drift_noise_variance, "drift_noise_variance");
  require_positive(parameters.initial_attitude_variance, "initial_attitude_variance");
  require_positive(parameters.initial_drift_variance, "initial_drift_variance");
  require_positive(parameters.sun_variance, "sun_variance");
  require_positive(parameters.earth_variance, "earth_variance");
  require_positive(parameters.star_tracker_variance, "star_tracker_variance");
  require_positive(parameters.rate_dependent_noise.g, "rate_dependent_noise.g");
  require_positive(parameters.rate_dependent_noise.f_s, "rate_dependent_noise.f_s");
  if (!(parameters.rate_dependent_noise.b_rad_s >= 0.0) || !std::isfinite(parameters.rate_dependent_noise.n) ||
      !std::isfinite(parameters.rate_dependent_noise.p)) {
    throw std::invalid_argument("MekfParameters.rate_dependent_noise: b_rad_s must be >= 0 and n, p finite");
  }
  if (!parameters.known_drift_rad_s.allFinite()) {
    throw std::invalid_argument("MekfParameters.known_drift_rad_s must be finite");
  }
  if (!q0_body_eci.is_finite() || !(q0_body_eci.norm() > 0.0)) {
    throw std::invalid_argument("Mekf: q0_body_eci must be a finite non-zero quaternion");
  }
  if (!mu0_rad_s.allFinite()) throw std::invalid_argument("Mekf: mu0_rad_s must be finite");
  q_ = q0_body_eci.normalized();
  p_.setZero();
  p_.topLeftCorner<3, 3>() = parameters.initial_attitude_variance * Mat3::Identity();
  if (attitude_only()) {
    mu_ = parameters.known_drift_rad_s;
  } else {
    mu_ = mu0_rad_s;
    p_.bottomRightCorner<3, 3>() = parameters.initial_drift_variance * Mat3::Identity();
  }
}

void Mekf::reset(const Quaternion& q_body_eci, const Vec3& mu_rad_s, const Mat6& covariance) {
  if (!q_body_eci.is_finite() || !(q_body_eci.norm() > 0.0) || !mu_rad_s.allFinite()) {
    throw std::invalid_argument("Mekf::reset: q_body_eci and mu_rad_s must be finite, q non-zero");
  }
  const char* defect = attitude_only() ? covariance_defect<3>(Mat3(covariance.topLeftCorner<3, 3>()))
                                       : covariance_defect<6>(covariance);
  if (defect != nullptr) throw std::invalid_argument(std::string("Mekf::reset: covariance: ") + defect);
  q_ = q_body_eci.normalized();
  p_ = covariance;
  if (attitude_only()) {
    mu_ = parameters_.known_drift_rad_s;
    p_.bottomRows<3>().setZero();
    p_.rightCols<3>().setZero();
  } else {
    mu_ = mu_rad_s;
  }
  health_ = FilterHealth::kHealthy;
  message_.clear();
}

double Mekf::attitude_noise(double w_norm_rad_s) const {
  if (parameters_.attitude_noise == AttitudeProcessNoise::kConstant) return parameters_.attitude_noise_variance;
  const RateDependentNoise& c = parameters_.rate_dependent_noise;
  return c.g * std::pow(w_norm_rad_s + c.b_rad_s, c.n) * std::pow(parameters_.dt_s / c.f_s, c.p);  // eq. 43
}

StepResult Mekf::diverge(const char* what, const char* defect) {
  health_ = FilterHealth::kDiverged;
  message_ = std::string("MEKF diverged at ") + what + ": " + defect + "; holding the last good estimate";
  return StepResult::kDiverged;
}

StepResult Mekf::propagate(const Vec3& w_gyro_body_rad_s) {
  if (health_ == FilterHealth::kDiverged) return StepResult::kFilterDiverged;
  // Time must advance: a missing rate cannot be skipped silently, so this stops the filter.
  if (!w_gyro_body_rad_s.allFinite()) return diverge("propagate", "gyro rate is not finite");
  const double dt = parameters_.dt_s;
  const Vec3 w = w_gyro_body_rad_s + mu_;  // eq. 32
  const Quaternion q_next = vehicle::propagate(q_, w, dt).normalized();  // eq. 31
  Mat3 f;
  Mat3 g;
  transition_blocks(parameters_.transition, w, dt, f, g);
  // Eq. 30 with Φ = [[F, G], [0, I]] written by blocks (the zero block costs nothing):
  // T = [F G] P (top rows of ΦP), P_aa ← T [Fᵀ; Gᵀ], P_aμ ← T [0; I], P_μμ unchanged.
  const Eigen::Matrix<double, 3, 6> t = f * p_.topRows<3>() + g * p_.bottomRows<3>();
  Mat6 p_next;
  p_next.topLeftCorner<3, 3>() = t.leftCols<3>() * f.transpose() + t.rightCols<3>() * g.transpose();
  p_next.topRightCorner<3, 3>() = t.rightCols<3>();
  p_next.bottomLeftCorner<3, 3>() = t.rightCols<3>().transpose();
  p_next.bottomRightCorner<3, 3>() = p_.bottomRightCorner<3, 3>();
  p_next.topLeftCorner<3, 3>().diagonal().array() += attitude_noise(w.norm());
  if (!attitude_only()) p_next.bottomRightCorner<3, 3>().diagonal().array() += parameters_.drift_noise_variance;
  return commit(q_next, mu_, p_next, "propagate");
}

StepResult Mekf::commit(const Quaternion& q, const Vec3& mu, const Mat6& p, const char* what) {
  if (!q.is_unit(1e-9)) return diverge(what, "attitude quaternion is not a finite unit quaternion");
  if (!mu.allFinite()) return diverge(what, "drift estimate is not finite");
  const char* defect = attitude_only() ? covariance_defect<3>(Mat3(p.topLeftCorner<3, 3>())) : covariance_defect<6>(p);
  if (defect != nullptr) return diverge(what, defect);
  q_ = q;
  mu_ = mu;
  p_ = 0.5 * (p + p.transpose());
  return StepResult::kApplied;
}

template <int M>
StepResult Mekf::update(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 3>& h_a,
                        const Eigen::Matrix<double, M, M>& r, const char* what) {
  using MatM = Eigen::Matrix<double, M, M>;
  using Mat6M = Eigen::Matrix<double, 6, M>;
  // H = [h_a 0]: only the attitude columns of P enter.
  const Mat6M pht = p_.leftCols<3>() * h_a.transpose();
  const MatM s = h_a * pht.template topRows<3>() + r;
  MatM l;
  if (!small_cholesky<M>(s, l)) {
    ++rejected_;
    return StepResult::kRejectedSingular;
  }
  Eigen::Matrix<double, M, 6> kt = pht.transpose();
  small_cholesky_solve<M, 6>(l, kt);  // Kᵀ = S⁻¹ (P Hᵀ)ᵀ, S symmetric
  const Mat6M k = kt.transpose();     // eq. 39
  const Vec6 dx = k * innovation;                           // eq. 41 with a_{k+1|k} = 0
  // Joseph form of eq. 40, (I − KH) P (I − KH)ᵀ + K R Kᵀ, using H = [h_a 0]:
  // X = (I − KH) P = P − K (h_a P_a·), then X (I − KH)ᵀ = X − (X_·a h_aᵀ) Kᵀ.
  const Eigen::Matrix<double, M, 6> hp = h_a * p_.topRows<3>();
  const Mat6 x = p_ - k * hp;
  const Mat6 p_post = x - (x.leftCols<3>() * h_a.transpose()) * k.transpose() + k * r * k.transpose();
  // Reset: q̄⁺ = δq̄(a⁺) ⊗ q̄_ref, a⁺ → 0 (eq. 26), and the covariance carried into the new error
  // frame with J = ∂a_new/∂a = (I − [â/2×]) / (1 + ‖â‖²/4) (Gibbs composition; I to first order),
  // i.e. P ← diag(J, I) P diag(J, I)ᵀ by blocks.
  const Vec3 a_hat = dx.head<3>();
  const Mat3 j = (Mat3::Identity() - 0.5 * skew(a_hat)) / (1.0 + 0.25 * a_hat.squaredNorm());
  Mat6 p_next;
  p_next.topLeftCorner<3, 3>() = j * p_post.topLeftCorner<3, 3>() * j.transpose();
  p_next.topRightCorner<3, 3>() = j * p_post.topRightCorner<3, 3>();
  p_next.bottomLeftCorner<3, 3>() = p_next.topRightCorner<3, 3>().transpose();
  p_next.bottomRightCorner<3, 3>() = p_post.bottomRightCorner<3, 3>();
  const Quaternion q_next = compose(small_angle_quaternion(a_hat), q_);
  const Vec3 mu_next = attitude_only() ? mu_ : Vec3(mu_ + dx.tail<3>());
  return commit(q_next, mu_next, p_next, what);
}

StepResult Mekf::update_vector(const Vec3& z_body, const Vec3& v_ref, const Mat3& r) {
  if (health_ == FilterHealth::kDiverged) return StepResult::kFilterDiverged;
  if (!z_body.allFinite() || !v_ref.allFinite() || !r.allFinite()) {
    ++rejected_;
    return StepResult::kRejectedNonFinite;
  }
  const double zn = z_body.norm();
  const double vn = v_ref.norm();
  if (!(zn > 0.0) || !(vn > 0.0)) {
    ++rejected_;
    return StepResult::kRejectedSingular;
  }
  const Vec3 v_hat = attitude_matrix(q_) * (v_ref / vn);  // predicted measurement, eq. 34
  const Vec3 z = z_body / zn;
  const Vec3 innovation = z - v_hat;
  // H_s = [[v̂×] 0] (eq. 35) or the Gibbs-exact midpoint form, see the header.
  const Vec3 m = parameters_.vector_sensitivity == VectorSensitivity::kPredicted ? v_hat : Vec3(0.5 * (z + v_hat));
  return update<3>(innovation, skew(m), r, "vector update");
}

namespace {
Mat3 vector_covariance(const VectorReading& reading, const Vec3& z, MeasurementCovariance model, double variance) {
  if (model == MeasurementCovariance::kPaperConstant) return variance * Mat3::Identity();
  const Mat3 rc = body_direction_covariance(reading);  // rank 2, z in its null space
  return rc + (0.5 * rc.trace()) * z * z.transpose();
}
}  // namespace

StepResult Mekf::update_sun(const VectorReading& sun, const Vec3& sun_eci) {
  if (health_ == FilterHealth::kDiverged) return StepResult::kFilterDiverged;
  if (!sun.valid) return StepResult::kNoData;
  const Vec3 z = body_direction(sun);
  return update_vector(z, sun_eci, vector_covariance(sun, z, parameters_.vector_covariance, parameters_.sun_variance));
}

StepResult Mekf::update_earth(const VectorReading& earth, const Vec3& nadir_eci) {
  if (health_ == FilterHealth::kDiverged) return StepResult::kFilterDiverged;
  if (!earth.valid) return StepResult::kNoData;
  const Vec3 z = body_direction(earth);
  return update_vector(z, nadir_eci,
                       vector_covariance(earth, z, parameters_.vector_covariance, parameters_.earth_variance));
}

StepResult Mekf::update_star_tracker(const Quaternion& q_measured_body_eci, const Mat4& r) {
  if (health_ == FilterHealth::kDiverged) return StepResult::kFilterDiverged;
  if (!q_measured_body_eci.is_finite() || !r.allFinite()) {
    ++rejected_;
    return StepResult::kRejectedNonFinite;
  }
  if (!(q_measured_body_eci.norm() > 0.0)) {
    ++rejected_;
    return StepResult::kRejectedSingular;
  }
  // q̄_m and −q̄_m are the same attitude: take the one next to the prediction (eq. 36).
  const Quaternion z = sign_aligned(q_measured_body_eci.normalized(), q_);
  const Vec4 innovation = z.coeffs() - q_.coeffs();                                     // h_T(0) = q̄_ref, eq. 37
  const Eigen::Matrix<double, 4, 3> h_a = 0.5 * xi_matrix(q_);                           // eq. 38
  return update<4>(innovation, h_a, r, "star-tracker update");
}

StepResult Mekf::update_star_tracker(const StarTrackerReading& reading) {
  if (health_ == FilterHealth::kDiverged) return StepResult::kFilterDiverged;
  if (!reading.valid) return StepResult::kNoData;
  if (parameters_.star_tracker_covariance == MeasurementCovariance::kPaperConstant) {
    return update_star_tracker(reading.q_body_eci, parameters_.star_tracker_variance * Mat4::Identity());
  }
  const double sigma = reading.sigma_per_axis_rad;
  if (!std::isfinite(sigma)) {
    ++rejected_;
    return StepResult::kRejectedNonFinite;
  }
  // ¼ Ξ (σ² I₃) Ξᵀ + (σ²/4) q̄ q̄ᵀ = (σ²/4) I₄, see the header.
  return update_star_tracker(reading.q_body_eci, (0.25 * sigma * sigma) * Mat4::Identity());
}

StepResult Mekf::update_magnetometer(const MagnetometerReading& reading, const Vec3& b_eci_model) {
  if (health_ == FilterHealth::kDiverged) return StepResult::kFilterDiverged;
  if (!reading.valid) return StepResult::kNoData;
  const double bn = reading.b_body_t.norm();
  if (!(reading.sigma_t > 0.0) || !(bn > 0.0)) {
    ++rejected_;
    return StepResult::kRejectedSingular;
  }
  const double unit_sigma = reading.sigma_t / bn;  // σ of each unit-vector component
  return update_vector(reading.b_body_t, b_eci_model, unit_sigma * unit_sigma * Mat3::Identity());
}

MekfStepReport Mekf::step(const SensorReadings& readings, const Vec3& sun_eci, const Vec3& nadir_eci) {
  return step(readings, sun_eci, nadir_eci, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
}

MekfStepReport Mekf::step(const SensorReadings& readings, const Vec3& sun_eci, const Vec3& nadir_eci,
                          const Vec3& b_eci_model) {
  MekfStepReport report;
  if (has_gyro_) report.propagation = propagate(last_gyro_);
  report.sun = update_sun(readings.sun, sun_eci);
  report.earth = update_earth(readings.earth, nadir_eci);
  report.star_tracker = update_star_tracker(readings.star_tracker);
  report.magnetometer = update_magnetometer(readings.magnetometer, b_eci_model);
  if (readings.gyro.valid) {
    last_gyro_ = readings.gyro.w_body_rad_s;
    has_gyro_ = true;
  }
  return report;
}

}  // namespace formsim::vehicle
