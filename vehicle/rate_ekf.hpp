#pragma once
// EKF for the body angular rate, Santos, §IV eq. 24.
//
// State ω (rad/s, body axes). Euler's equation (eq. 18) discretised with forward Euler (eq. 24):
//   ω_{k+1} = ω_k + Δt I⁻¹ (M − W^a M^w − ω_k × (I ω_k + h_r))
//   Φ_k = ∂ω_{k+1}/∂ω_k = I₃ − Δt I⁻¹ ([ω×] I − [(Iω)×] − [h_r×])
// (the paper's "I₃×₃ × Iω" generalised cross products are −[(Iω)×] and −[h_r×]).
// Observation: the gyro, z = ω + n, H = I₃, R = σ_v² I₃. P_{k+1} = Φ P Φᵀ + Q_ω.
//
// The mean can be propagated with eq. 24 as printed (kEuler) or with one classical Runge–Kutta
// step of eq. 18 over Δt (kRungeKutta4, default; Φ stays the eq. 24 Jacobian). Forward Euler grows
// a nutation of frequency λ by (λΔt)²/2 per step: with wheel momentum λ ≈ ‖h‖/I (1500 rpm wheels:
// λ ≈ 0.56 rad/s, 1.6e-3 per step) this model error is far larger than Q_ω = 1e-14 admits and the
// estimate is biased well beyond the gyro noise (see rate_ekf_test). RK4's error is O((λΔt)⁵).
// Inputs are held constant over the step (zero-order hold).
// Joseph-form update and the checks of vehicle/estimator_health.hpp after every step.
#include <string>

#include "vehicle/attitude.hpp"
#include "vehicle/estimator_health.hpp"
#include "vehicle/measurements.hpp"

namespace formsim::vehicle {

enum class RateIntegration { kEuler, kRungeKutta4 };  // eq. 24 as printed, or RK4 of eq. 18

struct RateEkfParameters {
  double dt_s = 0.1;                                            // Δt, the paper's T_s
  RateIntegration integration = RateIntegration::kRungeKutta4;  // mean propagation, see above
  Mat3 inertia_kg_m2 = Vec3(18.5, 18.5, 12.0).asDiagonal();     // I, symmetric positive definite
  double process_noise_variance = 1e-14;                        // Q_ω per step, (rad/s)² (§VIII)
  double gyro_noise_sigma_rad_s = 0.6957 / 206264.80624709636;  // σ_v = 0.6957 arcsec/s (§II)
  double initial_rate_variance = 1e-4;                          // P₀ = σ² I, (rad/s)²; (0.01 rad/s)²
};

// What acted on the body over the interval being predicted (all body axes).
struct RateEkfInput {
  Vec3 external_torque_body_nm = Vec3::Zero();   // M: thrusters + disturbances
  Vec3 wheel_momentum_body_nms = Vec3::Zero();   // h_r = W^I ω_w
  Vec3 wheel_torque_body_nm = Vec3::Zero();      // W^a M^w: motor torques on the wheels, summed in body axes
};

class RateEkf {
 public:
  explicit RateEkf(const RateEkfParameters& parameters = {}, const Vec3& w0_body_rad_s = Vec3::Zero());

  // Time update over dt with eq. 24.
  StepResult predict(const RateEkfInput& input);
  // Gyro update, R = σ_v² I from the parameters.
  StepResult update(const Vec3& w_gyro_body_rad_s);
  StepResult update(const GyroReading& gyro);  // kNoData when !gyro.valid
  // One tick: predict with the input of the past interval, then update with this tick's gyro.
  StepResult step(const RateEkfInput& input, const GyroReading& gyro);

  // Restart from a given state (P must be symmetric positive definite, else std::invalid_argument).
  void reset(const Vec3& w_body_rad_s, const Mat3& covariance);

  const Vec3& rate() const { return w_; }
  const Mat3& covariance() const { return p_; }
  FilterHealth health() const { return health_; }
  const std::string& message() const { return message_; }  // empty while healthy
  const RateEkfParameters& parameters() const { return parameters_; }

 private:
  StepResult commit(const Vec3& w, const Mat3& p, const char* what);

  RateEkfParameters parameters_;
  Mat3 inertia_inv_;
  Vec3 w_;
  Mat3 p_;
  FilterHealth health_ = FilterHealth::kHealthy;
  std::string message_;
};

}  // namespace formsim::vehicle
