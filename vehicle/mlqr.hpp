#pragma once
// Modified LQR (MLQR), Santos, §V: the manoeuvre supervisor (vehicle/supervisor.hpp) sets the
// references, the regulator (vehicle/controller.hpp) holds a cached gain that is recomputed by a
// CARE only when the supervisor flags a new linearisation point (ω_ref,1 or (ω_w)_ref).
//
// Per tick:  x = [vec(q̄_est ⊗ q̄_ref⁻¹); ω_est]                 (rate set-point 0, see supervisor.hpp)
//   thrusters: M   = ω_ref,1 × (I ω_ref,1 + W^I (ω_w)_ref) + W^a M^w_applied − K x    (eq. 54, §V wheel reset)
//   wheels:    M^w = −W^a+ (ω_ref,1 × (I ω_ref,1 + W^I (ω_w)_ref)) − K x              (eq. 55)
// M^w_applied is a known wheel torque to compensate with the thrusters (the wheel-reset
// operation); leave it empty otherwise. Units: rad, rad/s, N·m; q̄ = q_body_eci (or q̄₂₁ relative).
#include "vehicle/controller.hpp"
#include "vehicle/supervisor.hpp"

namespace formsim::vehicle {

struct MlqrParameters {
  ControlPlantModel plant;
  ActuatorMode actuator = ActuatorMode::kThrusters;
  LqrWeights thruster_weights = kThrusterWeights;
  LqrWeights wheel_weights = kWheelWeights;
  SupervisorParameters supervisor;
};

class Mlqr {
 public:
  explicit Mlqr(const MlqrParameters& parameters = {});

  // q_target and q_est: attitude of the body relative to the same reference frame (e.g. ECI).
  // w_wheels: measured wheel speeds (rad/s, one per wheel axis; may be empty if there are none).
  ControlCommand control(const Quaternion& q_target, const Quaternion& q_est, const Vec3& w_est_body_rad_s,
                         const WheelVector& w_wheels_rad_s, const WheelVector& wheel_torque_applied_nm = WheelVector());
  // Relative tracking: null the attitude q̄₂₁ of this vehicle (2) relative to frame 1.
  ControlCommand control_relative(const Quaternion& q_21, const Vec3& w_est_body_rad_s,
                                  const WheelVector& w_wheels_rad_s,
                                  const WheelVector& wheel_torque_applied_nm = WheelVector());

  int gain_updates() const { return regulator_.gain_updates(); }   // CARE solves after construction
  int failed_gain_updates() const { return failed_gain_updates_; }  // kept the previous gain
  const ManoeuvreSupervisor& supervisor() const { return supervisor_; }
  const SupervisorOutput& last_supervisor_output() const { return last_; }
  const AttitudeRegulator& regulator() const { return regulator_; }
  const MlqrParameters& parameters() const { return parameters_; }

 private:
  ControlCommand command(const SupervisorOutput& s, const Quaternion& q_est, const Vec3& w_est,
                         const WheelVector& wheel_torque_applied_nm);

  MlqrParameters parameters_;
  ManoeuvreSupervisor supervisor_;
  AttitudeRegulator regulator_;
  WheelAxesPinv wheel_pinv_;
  SupervisorOutput last_;
  int failed_gain_updates_ = 0;
};

}  // namespace formsim::vehicle
