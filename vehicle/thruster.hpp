#pragma once
// Attitude thrusters, Santos, §II eq. 8 and Table 2: M = T × b. Six thrusters, one pair per body
// axis, fire as pure couples, so the model works in torque per body axis (N·m) and exerts no net
// force on the orbit (the paper neglects it too). |M_axis| ≤ M_max = T_max b = 0.5 N·m.
//
//   kContinuous   ideal thrusters: each axis clamped to ±M_max.
//   kPulsed       the command is latched once per pulse period (Table 2: 0.1 s) and quantised:
//                 M = Δ · round(clamp(M_cmd, ±M_max) / Δ), Δ = 0.01 N·m, rounding to the nearest
//                 step with halves away from zero (std::round). The output is exactly k·Δ for an
//                 integer k with |k| ≤ floor(M_max/Δ + 1e-9), and is held until the next latch.
#include "vehicle/attitude.hpp"

namespace formsim::vehicle {

enum class ThrusterMode { kContinuous, kPulsed };

struct ThrusterParams {
  ThrusterMode mode = ThrusterMode::kContinuous;
  double lever_arm_m = 0.5;              // b (Table 2)
  double max_thrust_n = 1.0;             // T_max (Table 2); M_max = T_max b = 0.5 N·m
  double pulse_period_s = 0.1;           // Table 2; a positive integer multiple of the plant period
  double quantization_step_nm = 0.01;    // Δ (Table 2)
};

void validate(const ThrusterParams& p, double plant_period_s);

class Thrusters {
 public:
  // plant_period_s: the period at which update() is called (Ts = 0.1 s).
  Thrusters(const ThrusterParams& params, double plant_period_s);

  const ThrusterParams& params() const { return p_; }
  double max_torque_nm() const { return max_torque_; }

  // Pure function of the command (no latching): the torque the thrusters would produce.
  Vec3 torque(const Vec3& commanded_torque_body_nm) const;
  // One plant period: latches a new command at each pulse-period boundary (pulsed mode) and
  // returns the body torque applied during this period.
  Vec3 update(const Vec3& commanded_torque_body_nm);

 private:
  ThrusterParams p_;
  double max_torque_;
  long long max_steps_;  // quantisation steps in M_max
  int periods_per_pulse_;
  int phase_ = 0;
  Vec3 held_ = Vec3::Zero();
};

}  // namespace formsim::vehicle
