#pragma once
// Linear attitude model for the LQR, Santos, §V eq. 44–55, in a consistent multiplicative form.
//
// State x = [δq; Δω] (6): δq = vector part of δq̄ = q̄ ⊗ q̄_ref⁻¹ (sign with δq4 ≥ 0; ≈ half the
// error rotation vector, body axes), Δω = ω − ω_sp (rad/s, body axes).
//
// Derivation (convention of vehicle/attitude.hpp, q̄̇ = ½ ω̄ ⊗ q̄ with ω̄ = [ω; 0]). Let the reference
// attitude move with its own rate ω_r: q̄̇_ref = ½ ω̄_r ⊗ q̄_ref (ω_r = 0 for a held reference). Then
//   δq̄̇ = ½ ω̄ ⊗ δq̄ − ½ δq̄ ⊗ ω̄_r  ⇒  δq̇ = ½ δq4 (ω − ω_r) − ½ (ω + ω_r) × δq        (exact)
// and to first order, with ω frozen at the linearisation rate ω_lin in the cross term,
//   δq̇ ≈ −½ [(ω_lin + ω_r)×] δq + ½ Δω.
// Trajectory tracking (ω_lin = ω_r): δq̇ ≈ −[ω_r×] δq + ½ Δω. Held reference (ω_r = 0, the MLQR):
// δq̇ ≈ −½ [ω_lin×] δq + ½ Δω — this is the top-left block −½[ω_ref×] of the paper's A.
// Rate dynamics, eq. 49–50, about ω_lin with the wheel momentum h = W^I ω_w held:
//   Δω̇ = I⁻¹ (−[ω_lin×] I + [(I ω_lin)×] + [h×]) Δω + B' u
//   thrusters: B' = I⁻¹, u = ΔM (N·m, body);  wheels: B' = −I⁻¹ W^a, u = ΔM^w (N·m per wheel).
//
// Relation to eq. 44–52: eq. 44 is right for the additive 4-vector Δq̄ = q̄ − q̄_ref:
// Δq̄̇ = ½Ω(ω_ref)Δq̄ + ½Ξ(q̄_ref)Δω. Keeping its first three rows as the paper's A does drops the
// Δq4 column, and the printed block ½(q4 I − [q×]) has the wrong sign of [q×] for the convention
// (the top rows of ½Ξ are ½(q4 I + [q×])). The additive form also makes B depend on q̄_ref and lose
// rank when q_ref,4 = 0 (det(q4 I + [q×]) = q4), so the gain is not defined for references at 180°,
// and the 4-vector form carries the unit-norm direction as an uncontrollable marginal mode, which
// a Schur CARE rejects. The multiplicative error is the projection δq = Ξ(q̄_ref)ᵀ Δq̄ of the
// additive one onto the tangent space (Ξᵀ q̄_ref = 0, Ξᵀ Ξ = I₃): its B block is ½ I₃ whatever
// q̄_ref is, A and B do not depend on q̄_ref at all, and x = 0 is exactly "on the reference".
#include <Eigen/Core>

#include "vehicle/attitude.hpp"
#include "vehicle/wheel_vector.hpp"  // WheelVector, WheelAxes (W^a: one unit spin axis per wheel, body axes)

namespace formsim::vehicle {

using WheelAxesPinv = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxWheelCount, 3>;
// B: 6×m with m = 3 (thrusters) or the number of wheels.
using InputMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxWheelCount>;
// K: m×6.
using GainMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxWheelCount, 6>;
using ControlVector = WheelVector;

// What the controller knows of the vehicle (defaults: Santos, §II–III).
struct ControlPlantModel {
  Mat3 inertia_kg_m2 = Vec3(18.5, 18.5, 12.0).asDiagonal();  // I, body axes, symmetric positive definite
  WheelAxes wheel_axes_body = WheelAxes::Identity(3, 3);      // W^a: three wheels along x, y, z
  double wheel_inertia_kg_m2 = 0.038;                         // I^w (Table 1)
};

// Throws std::invalid_argument naming `owner`.field when the model is not usable; with
// `needs_wheel_control` the wheel axes must also span three dimensions (rank 3).
void validate(const ControlPlantModel& model, const char* owner, bool needs_wheel_control);

enum class ActuatorMode {
  kThrusters,  // u = body torque M (N·m)
  kWheels,     // u = wheel torques M^w (N·m per wheel)
};

struct LinearizationPoint {
  Vec3 w_body_rad_s = Vec3::Zero();       // ω_lin (the paper's ω_ref,1): gyroscopic terms are evaluated here
  Vec3 w_reference_rad_s = Vec3::Zero();  // ω_r, rate of a moving reference attitude; 0 for a held one
  WheelVector w_wheels_rad_s;             // (ω_w)_ref; empty means all wheels at rest
};

struct AttitudeLinearModel {
  Mat6 a;
  InputMatrix b;
};

AttitudeLinearModel linearize(const ControlPlantModel& model, const LinearizationPoint& point, ActuatorMode mode);

// h = W^I ω_w = I^w W^a ω_w (N·m·s, body); zero when ω_w is empty.
Vec3 wheel_momentum(const ControlPlantModel& model, const WheelVector& w_wheels_rad_s);
// Eq. 47 / 54: M_trim = ω × (I ω + W^I ω_w) (N·m, body).
Vec3 thruster_trim(const ControlPlantModel& model, const Vec3& w_rad_s, const WheelVector& w_wheels_rad_s);
// W^a+ = W^aᵀ (W^a W^aᵀ)⁻¹ (wheel axes must span 3 dimensions).
WheelAxesPinv wheel_axes_pseudo_inverse(const WheelAxes& axes);
// Eq. 48 / 55: M^w_trim = −W^a+ (ω × (I ω + W^I ω_w)) (N·m per wheel).
WheelVector wheel_trim(const ControlPlantModel& model, const WheelAxesPinv& pinv, const Vec3& w_rad_s,
                       const WheelVector& w_wheels_rad_s);

// x = [vec(q̄_est ⊗ q̄_ref⁻¹) with δq4 ≥ 0; ω_est − ω_sp].
Vec6 attitude_error_state(const Quaternion& q_est, const Quaternion& q_ref, const Vec3& w_est_rad_s,
                          const Vec3& w_setpoint_rad_s);

}  // namespace formsim::vehicle
