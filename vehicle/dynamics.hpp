#pragma once
// Rigid-body attitude dynamics with reaction wheels and the vehicle's orbit (Santos, §III).
//
// Frames and units: q_body_eci in the convention of vehicle/attitude.hpp; ω = w_body_rad_s the body
// rate relative to ECI in body axes; wheel speeds s_i (rad/s) relative to the body about the unit
// axes e_i (columns of W^a, body axes); r_eci_m, v_eci_m_s the translational state in ECI.
//
// Equations (eq. 13–18), with I the inertia of the whole vehicle including its wheels:
//   H = I ω + W^I s = J_s ω + I^w W^a Ω                (eq. 14, W^I = I^w W^a)
//   Ω_i = e_iᵀ ω + s_i                                   absolute (inertial) spin of wheel i
//   J_s = I − I^w W^a W^aᵀ                               inertia without the wheels' axial spin
//   J_s ω̇ = M − ω × H − W^a M^w                          (eq. 18)
//   I^w Ω̇_i = M^w_i                                       wheel torque (motor − friction, eq. 5)
//   q̄̇ = ½ Ω(ω) q̄                                         (eq. 13)
//   r̈ = environment::gravity_acceleration_m_s2 (two-body eq. 10 by default, J2 optional)
// This is eq. 18 exactly, with the paper's M^w = I^w ω̇^w read as the torque on the wheel and ω^w
// as the wheel's inertial spin Ω; the motor sees the relative speed s = Ω − e_iᵀω (the slip of
// eq. 6). Treating I^w ṡ_i itself as the motor torque instead would drop the reaction I^w e_iᵀω̇,
// a relative error I^w/I ≈ 0.2 % of the wheel torque, and would make an unpowered wheel keep its
// relative rather than its inertial speed. External torque M = thrusters + disturbances
// (gravity gradient 3μ/r⁵ r_b × I r_b, vehicle/disturbances.hpp, and a constant body torque).
//
// Integration: fixed-step RK4, `substeps` steps per period Ts (default 4, h = 25 ms: the stiffest
// mode, a driven wheel settling near synchronous speed with a 0.14 s time constant, has λh = 0.18,
// and the body turns by ωh ≤ 0.01 rad per substep at the paper's 20°/s; with 2 substeps the inertial
// angular momentum of a body tumbling at 13°/s drifts by 1e-9 in 10 min, with 4 by 6e-11). The
// wheel command (duty cycle or ideal torque) and the thruster torque are held over Ts (zero-order
// hold); the motor torque, the gravity gradient and the orbit acceleration are evaluated at every
// RK4 stage. After every substep the quaternion is renormalised (projected back onto ‖q̄‖ = 1);
// RK4 keeps ‖q̄‖ − 1 at O((ω h)⁶) per substep for this linear kinematics, so the projection only
// removes a drift of the order of round-off.
//
// Wheel friction at rest (stiction): the Coulomb sign of each wheel is frozen over a substep at its
// value at the start of the substep. A wheel at s = 0 whose drive torque (less the torque needed to
// turn with the body) is within M_c stays stuck to the body for that substep; a wheel whose speed
// crosses zero under friction with |drive| ≤ M_c is stopped there with an internal impulse that
// conserves the total angular momentum H exactly. Ideal wheels have no friction; their torque is
// held at zero (or reduced to what remains) once |s| would pass s_max.
#include <array>

#include "environment/orbit.hpp"
#include "vehicle/attitude.hpp"
#include "vehicle/disturbances.hpp"
#include "vehicle/wheel.hpp"
#include "vehicle/wheel_vector.hpp"

namespace formsim::vehicle {

// Solid cylinder of uniform density, symmetry axis along body z: diag(m(3r²+h²)/12, same, m r²/2).
Mat3 solid_cylinder_inertia(double mass_kg, double radius_m, double height_m);
// The Santos vehicle: cylinder r = 0.4 m, h = 1 m, m = 150 kg → diag(18.5, 18.5, 12) kg·m².
Mat3 default_inertia();
// Three wheels along body x, y, z (Santos, Fig. 14 uses three wheel speeds).
WheelAxes orthogonal_wheel_axes();
// Four wheels: body x, y, z and a skew wheel along (1, 1, 1)/√3 (the "set of four" of §II).
WheelAxes four_wheel_axes();

struct DynamicsParams {
  Mat3 inertia_kg_m2 = default_inertia();        // I, whole vehicle including wheels (body axes)
  WheelAxes wheel_axes_body = orthogonal_wheel_axes();  // W^a, unit columns, 0..kMaxWheelCount wheels
  ReactionWheelParams wheel;                     // Table 1, the same for every wheel
  DisturbanceParams disturbances;
  environment::GravityModel gravity;             // orbit and gravity-gradient μ; J2 off (eq. 10)
  double period_s = 0.1;                         // Ts, the sensor/control period
  int substeps = 4;                              // RK4 steps per period (h = Ts / substeps = 25 ms)
};

void validate(const DynamicsParams& p);

struct DynamicsState {
  Quaternion q_body_eci;
  Vec3 w_body_rad_s = Vec3::Zero();
  WheelVector wheel_speed_rad_s;                 // s_i relative to the body, size = wheel count
  Vec3 r_eci_m = Vec3(0.0, 9.4e6, 0.0);          // Santos, §VIII initial orbit (the same as
  Vec3 v_eci_m_s = Vec3(6400.0, 0.0, 0.0);       // environment::seed001_initial_state())
};

// What happened inside one period (for telemetry and for the error-free wheel sensor of §VIII).
struct DynamicsStepReport {
  WheelVector wheel_torque_mean_nm;              // I^w ΔΩ / Ts: mean net torque on each wheel
};

class AttitudeDynamics {
 public:
  explicit AttitudeDynamics(const DynamicsParams& params);

  const DynamicsParams& params() const { return p_; }
  int wheel_count() const { return n_; }
  const Mat3& inertia() const { return p_.inertia_kg_m2; }
  const WheelAxes& wheel_axes() const { return p_.wheel_axes_body; }

  // A state at rest with the wheels stopped (right wheel-vector size), at the §VIII orbit.
  DynamicsState initial_state() const;

  // Advance x by one period Ts. wheel_input: duty cycles in [−1, 1] for the induction-motor model,
  // torques (N·m) for the ideal model; size = wheel count. control_torque_body_nm: thrusters.
  // Throws std::invalid_argument on a wrong wheel-vector size or a non-finite input.
  DynamicsStepReport step(DynamicsState& x, const WheelVector& wheel_input,
                          const Vec3& control_torque_body_nm) const;

  // H in body axes, I ω + I^w W^a s (N·m·s), and in ECI: A(q)ᵀ H.
  Vec3 angular_momentum_body(const DynamicsState& x) const;
  Vec3 angular_momentum_eci(const DynamicsState& x) const;
  // Rotational kinetic energy ½ ωᵀ J_s ω + ½ I^w Σ Ω_i² (J).
  double kinetic_energy(const DynamicsState& x) const;
  // Disturbance torque (body axes, N·m) at the state: gravity gradient + constant torque.
  Vec3 disturbance_torque(const DynamicsState& x) const;
  // Orbit acceleration (ECI, m/s²) at r: environment::gravity_acceleration_m_s2 with params().gravity.
  Vec3 orbit_acceleration(const Vec3& r_eci_m) const;

 private:
  using Packed = Eigen::Matrix<double, 13 + kMaxWheelCount, 1>;  // q(4) ω(3) Ω(N max) r(3) v(3)
  struct Substep;
  using WheelTorques = std::array<double, kMaxWheelCount>;

  Packed derivative(const Packed& x, const Substep& c) const;
  Vec3 body_rate_derivative(const Packed& x, const Substep& c, WheelTorques& tau) const;
  void classify_wheels(const Packed& x, const WheelVector& input, Substep& c) const;
  void stick(Packed& x, unsigned stuck_mask) const;

  DynamicsParams p_;
  ReactionWheel wheel_;
  int n_;
  double h_;
  Mat3 j_spin_;                             // J_s
  std::array<Mat3, 1u << kMaxWheelCount> j_inv_;  // (J_s + I^w Σ_{i∈S} e_i e_iᵀ)⁻¹ for every stuck set S
  std::array<double, kMaxWheelCount> torque_per_slip_rate_{};  // 1 / (1/I^w + e_iᵀ J_s⁻¹ e_i)
};

}  // namespace formsim::vehicle
