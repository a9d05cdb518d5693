#pragma once
// Manoeuvre supervisor of the MLQR, Santos, §V (pseudo-code "sets_ref"), reconstructed.
//
// The printed pseudo-code is garbled; its intent, as implemented here, per tick:
//   q̄_rot = q̄_est ⊗ q̄_target⁻¹,  δθ₁ = 2 arccos|q_rot,4|                  (error to the target)
//   if δθ₁ ≤ threshold_1:        q̄_ref = q̄_target                          (final approach)
//   else:
//     δθ₂ = angle between q̄_est and the previous reference q̄_ref^p
//     if δθ₂ ≤ threshold_2:      q̄_ref = δq̄_rot ⊗ q̄_est                   (a new step)
//                                δq̄_rot = rotation by min(step, δθ₁) about −e, e the axis of q̄_rot,
//                                i.e. `step` along the geodesic from q̄_est toward q̄_target
//     else:                      q̄_ref = q̄_ref^p                           (still chasing the last step)
//   ω_ref,1 = ω_est  if ‖ω_ref,1^p − ω_est‖ > threshold_ω1, else ω_ref,1^p  (rate linearisation point)
//   (ω_w)_ref = ω_w  if ‖ω_w − ω_w^p‖ > threshold_w, else ω_w^p            (wheel-speed linearisation point)
// The previous values start as (q̄_est at the first call, 0, 0), so the first far call steps at
// once and the initial gain (at rest) stays valid until the rate or wheel speeds move.
// The reference steps bound the error the LQR sees to ≈ step, where the linearisation holds.
//
// Flags: `linearization_changed` when ω_ref,1 or (ω_w)_ref changed — the A matrix of the
// multiplicative linearisation depends only on these, so the MLQR solves its CARE only then;
// `attitude_reference_changed` when q̄_ref changed (no new gain needed: A and B do not depend on q̄_ref).
//
// Not reconstructed: the rate set-point ω_ref,2 = q_rot δθ₁/(sin(δθ₁/2) π) of the pseudo-code. As
// printed it is a rate of δθ₁/π rad/s along the error axis (38°/s for a 120° manoeuvre, far beyond
// what 0.5 N·m thrusters on 18.5 kg·m² can stop), and a non-zero rate set-point with a held attitude
// reference makes the two set-points contradict. The rate set-point is zero; the reference steps
// do the guidance.
//
// Relative tracking (§V "Adaptation for relative attitude tracking"): update_relative(q̄₂₁, …) is
// update(identity, q̄₂₁, …).
#include "vehicle/attitude.hpp"
#include "vehicle/linearization.hpp"

namespace formsim::vehicle {

struct SupervisorParameters {
  double target_threshold_rad = 10.0 * 3.14159265358979323846 / 180.0;  // threshold_1
  double step_threshold_rad = 5.0 * 3.14159265358979323846 / 180.0;     // threshold_2 (< step)
  double step_angle_rad = 10.0 * 3.14159265358979323846 / 180.0;        // δq̄_rot, 10° (§V)
  double rate_threshold_rad_s = 0.5 * 3.14159265358979323846 / 180.0;   // threshold_ω1, 0.5°/s
  double wheel_speed_threshold_rad_s = 10.0;                            // threshold_w (≈ 95 rpm)
};

struct SupervisorOutput {
  Quaternion q_ref;                  // attitude reference for the LQR error (same frame pair as q̄_est)
  LinearizationPoint linearization;  // ω_ref,1 and (ω_w)_ref (ω_r = 0: held reference)
  double target_error_rad = 0.0;     // δθ₁
  double reference_error_rad = 0.0;  // angle between q̄_est and q̄_ref
  bool attitude_reference_changed = false;
  bool linearization_changed = false;
};

class ManoeuvreSupervisor {
 public:
  explicit ManoeuvreSupervisor(const SupervisorParameters& parameters = {});

  SupervisorOutput update(const Quaternion& q_target, const Quaternion& q_est, const Vec3& w_est_rad_s,
                          const WheelVector& w_wheels_rad_s);
  // q̄₂₁: attitude of frame 2 relative to frame 1; the target is the identity.
  SupervisorOutput update_relative(const Quaternion& q_21, const Vec3& w_est_rad_s, const WheelVector& w_wheels_rad_s);

  int reference_changes() const { return reference_changes_; }      // times q̄_ref changed
  int reference_steps() const { return reference_steps_; }          // of which 10° steps
  int linearization_changes() const { return linearization_changes_; }
  const SupervisorParameters& parameters() const { return parameters_; }

 private:
  SupervisorParameters parameters_;
  bool started_ = false;
  Quaternion q_ref_prev_;
  Vec3 w_ref_prev_ = Vec3::Zero();
  WheelVector w_wheels_prev_;
  int reference_changes_ = 0;
  int reference_steps_ = 0;
  int linearization_changes_ = 0;
};

}  // namespace formsim::vehicle
