#pragma once
// Wheel reset with thruster compensation, Santos, §V "Wheel reset operation".
//
// Each wheel is driven to rest by M^c = −K_w ω_w with K_w = I^w/τ, so on an ideal wheel
// (ω̇_w = M^c/I^w) ω_w decays as exp(−t/τ): a pole at −1/τ, τ = 40 s in the paper. The thrusters
// hold the attitude with the MLQR in thruster mode, whose trim adds W^a M^c so the wheels'
// reaction torque −W^a M^c on the body is cancelled:
//   M = ω_ref × (I ω_ref + W^I ω_w) + W^a M^c − K x.
#include "vehicle/mlqr.hpp"

namespace formsim::vehicle {

struct WheelResetParameters {
  ControlPlantModel plant;
  double time_constant_s = 40.0;  // τ: pole at −1/τ s⁻¹ (§V)
  bool compensate = true;         // add W^a M^c to the thruster trim (false only to show why it is needed)
  LqrWeights thruster_weights = kThrusterWeights;
  SupervisorParameters supervisor;
};

class WheelResetController {
 public:
  explicit WheelResetController(const WheelResetParameters& parameters = {});

  // q_hold: attitude to hold (usually the current target). Returns wheel torques M^c and the
  // thruster torque; ω_w must have one entry per wheel axis.
  ControlCommand control(const Quaternion& q_hold, const Quaternion& q_est, const Vec3& w_est_body_rad_s,
                         const WheelVector& w_wheels_rad_s);

  double wheel_gain() const { return k_w_; }  // K_w = I^w/τ (N·m·s/rad)
  const Mlqr& attitude_controller() const { return mlqr_; }

 private:
  WheelResetParameters parameters_;
  double k_w_;
  Mlqr mlqr_;
};

}  // namespace formsim::vehicle
