#pragma once
// Davenport's q-method for Wahba's problem, Santos, eq. 19–23.
//
//   L(A) = ½ Σ a_i |b_i − A r_i|²                                   (eq. 19)
//   B = Σ a_i b_i r_iᵀ,  z = Σ a_i b_i × r_i
//   K = [ B + Bᵀ − tr(B) I   z ; zᵀ   tr(B) ]  (4×4, symmetric, traceless)
//   q̄_opt = eigenvector of K for its largest eigenvalue            (eq. 23)
//
// b_i are unit vectors in the body frame, r_i the same directions in the reference frame (ECI),
// so the result is q_body_ref with A(q̄) r_i ≈ b_i in the convention of vehicle/attitude.hpp.
// Weights: the paper uses a_i = 1/σ_i; the maximum-likelihood choice is a_i = 1/σ_i². Both are
// offered; σ_i is the 1σ angular noise of observation i (rad).
#include <cstddef>

#include "vehicle/attitude.hpp"
#include "vehicle/measurements.hpp"

namespace formsim::vehicle {

struct VectorObservation {
  Vec3 b_body = Vec3::UnitX();  // measured direction, body axes (normalised internally)
  Vec3 r_ref = Vec3::UnitX();   // known direction, reference axes (normalised internally)
  double weight = 1.0;          // a_i ≥ 0
};

enum class WahbaWeighting {
  kInverseSigma,     // a_i = 1/σ_i, Santos, §IV
  kInverseVariance,  // a_i = 1/σ_i², the maximum-likelihood weight (QUEST)
};

// a_i for a 1σ angular noise σ_i (rad, > 0).
double wahba_weight(double sigma_rad, WahbaWeighting weighting);

// Davenport's K matrix of `count` observations (eq. 20–21). No allocation.
Mat4 davenport_matrix(const VectorObservation* observations, std::size_t count);

struct QMethodResult {
  Quaternion q_body_ref;     // optimal quaternion, scalar part q4 ≥ 0 (canonical sign)
  double lambda_max = 0.0;   // largest eigenvalue of K; loss L = Σa_i − λ_max (eq. 20)
  double eigen_gap = 0.0;    // λ_max − λ_2; zero when the observations do not fix the attitude
  bool valid = false;        // finite result and eigen_gap > 1e-9 Σ a_i (≥ 2 non-parallel vectors)
};

// Largest eigenvector of K (Eigen SelfAdjointEigenSolver on the 4×4). The sign of the returned
// quaternion is canonical (q4 ≥ 0), which jumps when q4 crosses zero: see QMethodObserver.
QMethodResult q_method(const Mat4& k, double weight_sum);
QMethodResult q_method(const VectorObservation* observations, std::size_t count);

// Sign supervision of Santos, §IV: if ‖q̄_k − q̄_{k−1}‖ > threshold, use −q̄_k. Both signs are the
// same attitude; the supervision makes the output sequence continuous. ‖q̄ − p̄‖² = 2 − 2 q̄·p̄,
// so the default threshold √2 flips exactly when q̄·p̄ < 0.
struct QMethodObserverParameters {
  double sign_threshold = 1.4142135623730951;  // (0, 2), dimensionless
  WahbaWeighting weighting = WahbaWeighting::kInverseSigma;  // the paper's a_i = 1/σ_i
};

class QMethodObserver {
 public:
  explicit QMethodObserver(const QMethodObserverParameters& parameters = {});

  // One determination from `count` observations; invalid results leave the previous estimate.
  QMethodResult update(const VectorObservation* observations, std::size_t count);
  // Sun + Earth readings (vehicle/measurements.hpp) with their reference directions (ECI, any
  // length); weights from the readings' angle sigmas (RMS of azimuth and elevation σ).
  QMethodResult update(const VectorReading& sun, const Vec3& sun_ref, const VectorReading& earth,
                       const Vec3& earth_ref);
  // The same with a magnetometer reading as a third vector (reference: the model field in ECI, any
  // length), angular σ = σ_B/‖b‖ (white noise per axis over the field's size); any two valid suffice.
  QMethodResult update(const VectorReading& sun, const Vec3& sun_ref, const VectorReading& earth,
                       const Vec3& earth_ref, const MagnetometerReading& magnetometer, const Vec3& field_ref);

  bool has_estimate() const { return has_estimate_; }
  const Quaternion& estimate() const { return previous_; }
  int sign_flips() const { return sign_flips_; }

 private:
  QMethodObserverParameters parameters_;
  Quaternion previous_;
  bool has_estimate_ = false;
  int sign_flips_ = 0;
};

}  // namespace formsim::vehicle
