#pragma once
// Reaction-wheel actuator: the two-phase induction motor of Santos, §II (eq. 5–7, Table 1), the
// driver that turns a commanded wheel torque into a duty cycle, and an ideal-wheel alternative.
//
// Sign convention: a wheel's speed s (rad/s) is its spin relative to the body about its unit axis
// e_i; a positive net torque M speeds it up in the +e_i sense, and the body feels −M e_i (eq. 18).
//
//   dead zone        X = 0 when |X_dc| < X_dz (X_dc clamped to [−1, 1] first)
//   eq. 6            M_em = 2 M0 α r / (α² + r²),  r = 1 − s/s_max (X > 0),  r = 1 + s/s_max (X < 0)
//   eq. 7            M_friction = M_c sgn(s) + f s
//   eq. 5            M = X M_em − M_friction
//
// α is "the value of r for which M_em has its maximum magnitude M0". Table 1 gives S_0 = 500 rpm
// next to s_max = 1500 rpm; we read S_0 as the slip speed of peak torque, so α = S_0 / s_max = 1/3
// (peak torque at s = 1000 rpm when accelerating). s_max is the synchronous speed: M_em → 0 as
// r → 0 and turns into braking beyond it (r < 0), so a driven wheel settles just below s_max and
// never exceeds it.
#include "environment/constants.hpp"
#include "vehicle/wheel_vector.hpp"

namespace formsim::vehicle {

inline constexpr double kRpmToRadPerS = environment::kPi / 30.0;

enum class WheelModel {
  kInductionMotor,  // eq. 5–7; commands are duty cycles (or torques through the WheelDriver)
  kIdeal,           // torque exactly as commanded, saturated at ideal_max_torque_nm and at ±s_max
};

struct ReactionWheelParams {
  WheelModel model = WheelModel::kInductionMotor;
  double inertia_kg_m2 = 0.038;                         // I^w, axial inertia (Table 1)
  double peak_torque_nm = 7.1628;                       // M0 (Table 1)
  double coulomb_friction_nm = 7.06e-3;                 // M_c (Table 1)
  double viscous_friction_nm_s_rad = 1.21e-3;           // f (Table 1)
  double synchronous_speed_rad_s = 1500.0 * kRpmToRadPerS;   // s_max (Table 1), the speed limit
  double peak_torque_slip_rad_s = 500.0 * kRpmToRadPerS;     // S_0 (Table 1): α = S_0 / s_max
  double dead_zone = 0.001;                             // |X_dc| below this gives no torque (§II)
  double ideal_max_torque_nm = 7.1628;                  // kIdeal only: |M| ≤ this (default M0)
};

// Throws std::invalid_argument naming the offending parameter.
void validate(const ReactionWheelParams& p);

// Static motor curves of one wheel (all pure functions of duty cycle and wheel speed).
class ReactionWheel {
 public:
  explicit ReactionWheel(const ReactionWheelParams& params);

  const ReactionWheelParams& params() const { return p_; }
  double alpha() const { return alpha_; }

  // Clamp to [−1, 1] and apply the dead zone.
  double effective_duty(double duty_cycle) const;
  // r of eq. 6 for the sign of the (effective) duty cycle; 0 duty gives r for X > 0.
  double slip_ratio(double duty_cycle, double speed_rad_s) const {
    return duty_cycle < 0.0 ? 1.0 + speed_rad_s * inv_s_max_ : 1.0 - speed_rad_s * inv_s_max_;
  }
  // M_em of eq. 6 (N·m), the electromagnetic torque at unit duty in the direction of sgn(X).
  double electromagnetic_torque(double duty_cycle, double speed_rad_s) const {
    const double r = slip_ratio(duty_cycle, speed_rad_s);
    return two_m0_alpha_ * r / (alpha_ * alpha_ + r * r);
  }
  // X M_em, the drive torque before friction (duty cycle after clamp and dead zone).
  double drive_torque(double duty_cycle, double speed_rad_s) const;
  // M_friction of eq. 7 with sgn(0) = 0 (a wheel at rest: see dynamics.hpp for stiction).
  double friction_torque(double speed_rad_s) const;
  // Net torque M of eq. 5 (N·m) on a wheel turning at speed_rad_s.
  double net_torque(double duty_cycle, double speed_rad_s) const;

  // Ideal wheel: the commanded torque clamped to ±ideal_max_torque_nm.
  double ideal_torque(double torque_nm) const;

 private:
  ReactionWheelParams p_;
  double alpha_;
  double two_m0_alpha_;
  double inv_s_max_;
};

// Inverse of eq. 5–6 at the present speed, with friction compensation: the duty cycle X that makes
// the net torque equal `torque_nm`:
//   D = M_cmd + M_c sgn(s) + f s   (at s = 0 the Coulomb term is M_c sgn(M_cmd), to break away)
//   X = D / M_em(sgn D, s), clamped to [−1, 1].
// Where the motor cannot push in the wanted direction (beyond synchronous speed, M_em ≤ 0) it
// returns 0. Torques that need |X| below the dead zone come out as such and give no torque.
class WheelDriver {
 public:
  explicit WheelDriver(const ReactionWheelParams& params) : wheel_(params) {}
  double duty_cycle(double torque_nm, double speed_rad_s) const;
  WheelVector duty_cycles(const WheelVector& torque_nm, const WheelVector& speed_rad_s) const;

 private:
  ReactionWheel wheel_;
};

}  // namespace formsim::vehicle
