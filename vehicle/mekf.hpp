#pragma once
// Multiplicative EKF for attitude and gyro drift, Santos, §IV eq. 25–43.
//
// Attitude q̄ = δq̄(a) ⊗ q̄_ref (eq. 26), q̄_ref = q_body_eci held by the filter; the error state is
// x* = [a; μ] (a rad, body axes; μ rad/s). After every update the error is moved into q̄_ref and a is
// reset to zero. Drift: the paper's sign, μ = ω_true − ω_gyro (eq. 25, 32), so a gyro that reads
// ω_true + d has μ = −d; gyro_drift() returns d = −μ.
//
// Propagation (eq. 28–32), ω_k = ω_gyro,k + μ_k:
//   q̄_{k+1} = exp(½ Ω(ω_k) Δt) q̄_k                                      (eq. 31, exact for constant ω)
//   Φ = [F  G; 0  I],  first order (eq. 29): F = I − [ω_k Δt×], G = I Δt
//                       exact:               F = exp(−[ω_k Δt×]), G = ∫₀^Δt exp(−[ω_k×]s) ds
//   P = Φ P Φᵀ + diag(Q_a,k, Q_μ)                                         (eq. 30, 42)
//   Q_a,k = σ_a² I, or rate dependent g (‖ω_k‖ + b)^n (Δt/f)^p I            (eq. 43)
// The first-order F is not orthogonal: it inflates P_aa by ≈ (1 + ‖ω‖²Δt²) per step, a hidden
// process noise that matters above ~10°/s. The exact form removes it; the paper's form is default.
//
// Vector update (Sun, Earth; eq. 33–35): z = measured body unit vector, v̂ = A(q̄_ref) v_ref,
//   innovation z − v̂,  H = [[v̂×] 0] (eq. 35, kPredicted) or H = [[m×] 0] with m = (z + v̂)/2
//   (kMidpoint, default). δq̄(a) = [a/2, 1]/‖·‖ (eq. 3, 26) is the Gibbs parametrisation g = a/2, and
//   for it the Cayley form A = (I + [g×])⁻¹(I − [g×]) gives z − v̂ = [((z + v̂)/2)×] a EXACTLY for
//   noise-free z. The midpoint sensitivity therefore equals eq. 35 as a → 0 (m → v̂; the difference
//   is O(‖a‖·noise) in steady state) but does not lose most of a large initial error in the first
//   update: with eq. 35 the first update removes only 2 atan(sin θ/2) of an error θ (87° → 53°),
//   P collapses to ≈ R, and the rest decays like 1/k (hundreds of seconds from 72°).
// Star-tracker update (eq. 36–38): z = q̄_m (sign-aligned with q̄_ref first: q̄_m and −q̄_m are the
//   same attitude, and the innovation z − q̄_ref must be small), H = [½ Ξ(q̄_ref) 0].
// Gain and covariance (eq. 39–41): K = P Hᵀ S⁻¹, S = H P Hᵀ + R, and the Joseph form
//   P⁺ = (I − KH) P (I − KH)ᵀ + K R Kᵀ, then symmetrised. Reset (eq. 26): q̄ ← δq̄(â) ⊗ q̄_ref and
//   P_a· ← J P_a· with J = (I − [â/2×])/(1 + ‖â‖²/4), the Jacobian of the Gibbs composition that
//   re-expresses the error in the new reference (I + O(‖â‖): negligible in steady state, but it
//   carries the unobserved axis of a large first update onto the measured line of sight). Joseph because P spans ~1 rad² at a
//   72° start to ~1e-9 rad² in steady state: the short form (I − KH)P loses symmetry and can lose
//   positive definiteness to round-off, and it is only right for the optimal gain.
//
// Measurement covariance. Paper constants: R_Sun = R_Earth = 3.5e-6 I₃, R_ST = 0.2388e-6 I₄.
// From the readings: R_c = H_m R_m H_mᵀ (body_direction_covariance) is rank 2, with the measured
// direction in its null space, and H P Hᵀ = [v̂×]P_aa[v̂×]ᵀ has v̂ in its null space, so S would be
// singular. We add ½ tr(R_c) z zᵀ along the measured direction: the radial component of the
// innovation is second order (unit vectors) and Hᵀ = −[v̂×]-rows annihilate it, so this fill makes
// S invertible without changing the update (exactly so when z = v̂); the paper's σ² I does the
// same thing implicitly. For the star tracker, R = ¼ Ξ R_a Ξᵀ with R_a = σ² I₃ (H_a^q = ½Ξ) is
// rank 3 with q̄_ref in its null space; filling (σ²/4) q̄_ref q̄_refᵀ gives R = (σ²/4) I₄ exactly
// (Ξ Ξᵀ = I₄ − q̄ q̄ᵀ), equivalent to a 3-vector update on 2 vec(q̄_m ⊗ q̄_ref⁻¹) with R_a. (The
// paper's 0.2388e-6 I₄ is R_a itself, i.e. 4× the variance of this form.)
//
// Health: see vehicle/estimator_health.hpp.
#include <string>

#include "vehicle/attitude.hpp"
#include "vehicle/estimator_health.hpp"
#include "vehicle/measurements.hpp"

namespace formsim::vehicle {


enum class MekfMode {
  kAttitudeAndDrift,  // x* = [a; μ]
  kAttitudeOnly,      // the paper's "MEKF with no drift estimate": μ fixed to known_drift_rad_s
};
enum class MekfTransition { kFirstOrder, kExact };  // Φ of eq. 29 as printed, or its exact form
enum class AttitudeProcessNoise { kConstant, kRateDependent };  // σ_a² I, or eq. 43
enum class MeasurementCovariance { kPaperConstant, kFromReading };
enum class VectorSensitivity { kPredicted, kMidpoint };  // H = [v̂×] (eq. 35) or [((z + v̂)/2)×]

// Eq. 43 and Table 3 ("three-component covariance parameters").
struct RateDependentNoise {
  double n = 2.0;          // exponent of (‖ω‖ + b)
  double g = 2.0556e-8;    // gain, rad² per step per (rad/s)^n
  double b_rad_s = 3e-2;   // rate offset b (rad/s)
  double f_s = 0.1;        // reference period f (s)
  double p = 2.0;          // exponent of Δt/f
};

struct MekfParameters {
  double dt_s = 0.1;  // Δt (s)
  MekfMode mode = MekfMode::kAttitudeAndDrift;
  MekfTransition transition = MekfTransition::kFirstOrder;
  AttitudeProcessNoise attitude_noise = AttitudeProcessNoise::kConstant;
  double attitude_noise_variance = 1.85e-11;  // σ_a², rad² per step (Q_a of §VIII)
  RateDependentNoise rate_dependent_noise;    // Q_a,k of eq. 43
  double drift_noise_variance = 1e-16;        // Q_μ, (rad/s)² per step (§VIII)
  double initial_attitude_variance = 1e-6;    // P_aa(0) = σ² I, rad² (the paper's good start)
  double initial_drift_variance = 1e-8;       // P_μμ(0) = σ² I, (rad/s)²; (1e-4 rad/s)², not in the paper
  Vec3 known_drift_rad_s = Vec3::Zero();      // μ used in kAttitudeOnly (rad/s)
  VectorSensitivity vector_sensitivity = VectorSensitivity::kMidpoint;
  MeasurementCovariance vector_covariance = MeasurementCovariance::kPaperConstant;
  double sun_variance = 3.5e-6;    // R_Sun: variance of each unit-vector component
  double earth_variance = 3.5e-6;  // R_Earth
  MeasurementCovariance star_tracker_covariance = MeasurementCovariance::kPaperConstant;
  double star_tracker_variance = 0.2388e-6;  // R_ST = value · I₄ (paper constant)
};

// What one step() did.
struct MekfStepReport {
  StepResult propagation = StepResult::kNoData;  // kNoData on the first step (no gyro yet)
  StepResult sun = StepResult::kNoData;
  StepResult earth = StepResult::kNoData;
  StepResult star_tracker = StepResult::kNoData;
  StepResult magnetometer = StepResult::kNoData;
};

class Mekf {
 public:
  // q0 = initial q_body_eci; mu0 = initial μ (ignored in kAttitudeOnly, which uses known_drift_rad_s).
  explicit Mekf(const MekfParameters& parameters = {}, const Quaternion& q0_body_eci = Quaternion::identity(),
                const Vec3& mu0_rad_s = Vec3::Zero());

  // Time update over dt with the gyro rate held constant over the interval (eq. 28–32).
  StepResult propagate(const Vec3& w_gyro_body_rad_s);

  // Vector update with an explicit 3×3 covariance r (must make S positive definite).
  StepResult update_vector(const Vec3& z_body, const Vec3& v_ref, const Mat3& r);
  // Sun / Earth readings with the reference direction in ECI (any length): the covariance comes
  // from the parameters (paper constant or from the reading, see above).
  StepResult update_sun(const VectorReading& sun, const Vec3& sun_eci);
  StepResult update_earth(const VectorReading& earth, const Vec3& nadir_eci);
  // Star-tracker update with an explicit 4×4 covariance.
  StepResult update_star_tracker(const Quaternion& q_measured_body_eci, const Mat4& r);
  StepResult update_star_tracker(const StarTrackerReading& reading);
  // Magnetometer as a vector observation: z = b/‖b‖ against the model field's direction
  // b_eci/‖b_eci‖, R = (σ_B/‖b‖)² I₃ (white noise σ_B per axis, T, projected on the unit sphere; the
  // radial fill as for the Sun, see above). σ_B = 0 is refused (S would be singular): kRejectedSingular.
  StepResult update_magnetometer(const MagnetometerReading& reading, const Vec3& b_eci_model);

  // One tick k: propagate from k−1 to k with the previous tick's gyro (if any; the last valid one
  // when a tick had none), then update with this tick's Sun, Earth and star-tracker readings,
  // then remember this tick's gyro. The estimate afterwards is the posterior at tick k.
  MekfStepReport step(const SensorReadings& readings, const Vec3& sun_eci, const Vec3& nadir_eci);
  // The same, then the magnetometer reading (when valid) against the model field b_eci_model.
  MekfStepReport step(const SensorReadings& readings, const Vec3& sun_eci, const Vec3& nadir_eci,
                      const Vec3& b_eci_model);

  // Restart (covariance symmetric positive definite on the active block, else std::invalid_argument).
  void reset(const Quaternion& q_body_eci, const Vec3& mu_rad_s, const Mat6& covariance);

  const Quaternion& attitude() const { return q_; }     // q_body_eci
  const Vec3& drift() const { return mu_; }             // μ = ω_true − ω_gyro (rad/s)
  Vec3 gyro_drift() const { return -mu_; }              // d in ω_gyro = ω_true + d (rad/s)
  Vec3 rate() const { return last_gyro_ + mu_; }        // ω estimate from the last gyro (rad/s)
  const Mat6& covariance() const { return p_; }         // of [a; μ]; μ block zero in kAttitudeOnly
  FilterHealth health() const { return health_; }
  const std::string& message() const { return message_; }  // empty while healthy
  int rejected_measurements() const { return rejected_; }
  const MekfParameters& parameters() const { return parameters_; }

  // Q_a,k (rad², per axis) for a rate ‖ω‖ (eq. 43 or the constant σ_a²).
  double attitude_noise(double w_norm_rad_s) const;

 private:
  template <int M>
  StepResult update(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 3>& h_a,
                    const Eigen::Matrix<double, M, M>& r, const char* what);
  StepResult diverge(const char* what, const char* defect);
  StepResult commit(const Quaternion& q, const Vec3& mu, const Mat6& p, const char* what);
  bool attitude_only() const { return parameters_.mode == MekfMode::kAttitudeOnly; }

  MekfParameters parameters_;
  Quaternion q_;
  Vec3 mu_;
  Mat6 p_;
  Vec3 last_gyro_ = Vec3::Zero();
  bool has_gyro_ = false;
  FilterHealth health_ = FilterHealth::kHealthy;
  std::string message_;
  int rejected_ = 0;
};

}  // namespace formsim::vehicle
