#pragma once
// Magnetometer, magnetorquers and the two classic magnetic control laws, body axes, SI (B in T,
// dipole in A·m², torque N·m).
//
// Magnetometer: b = M A(q) B_eci + bias + noise, M = A(q̄_mis) a fixed small misalignment rotation,
// white Gaussian noise of σ per axis (T), drawn from its own stream.
// Magnetorquers: a commanded dipole clipped per axis to ±m_max; torque τ = m × B.
// Cross-product momentum management (Camillo & Markley 1980; Sidi, "Spacecraft Dynamics and
// Control", §7.5): with the wanted dumping torque τ_w = −k (h_w − h_ref),
//   m = (B × τ_w) / ‖B‖²   ⇒   τ = m × B = τ_w − (τ_w·B̂) B̂   (the part of τ_w normal to B).
// B-dot detumbling (Stickler & Alfriend 1976): m = −k Ḃ_body, with Ḃ from successive
// magnetometer readings; for an inertially fixed field, Ḃ_body = −ω × B and the torque
//   τ = k (ω × B) × B = k [B (ω·B) − ω ‖B‖²]  makes ω·τ = −k ‖ω × B‖² ≤ 0 (kinetic energy decays).
#include <cstdint>

#include "vehicle/attitude.hpp"
#include "vehicle/measurements.hpp"
#include "vehicle/random.hpp"

namespace formsim::vehicle {

struct MagnetometerParams {
  double sigma_t = 0.0;                  // noise per axis, T
  Vec3 bias_t = Vec3::Zero();            // constant bias, T
  Quaternion q_misalignment;             // sensor axes relative to body (identity: aligned)
};

class Magnetometer {
 public:
  // Throws std::invalid_argument for a negative or non-finite σ, non-finite bias or a non-unit q.
  Magnetometer(const MagnetometerParams& params, Rng rng);
  MagnetometerReading read(const Quaternion& q_body_eci, const Vec3& b_eci_t);

 private:
  MagnetometerParams p_;
  Mat3 misalignment_;
  Rng rng_;
};

struct MagnetorquerParams {
  Vec3 max_dipole_a_m2 = Vec3::Constant(1.0);  // per axis, > 0
};

// The dipole each axis can give: m clipped per axis to ±max.
Vec3 saturate_dipole(const Vec3& m_a_m2, const MagnetorquerParams& params);

// Cross-product law (above); zero when ‖B‖ = 0.
Vec3 cross_product_dipole(const Vec3& b_body_t, const Vec3& wheel_momentum_body_nms, const Vec3& reference_momentum_body_nms,
                          double gain_1_s);

// B-dot: m = −k (b_k − b_{k−1}) / Δt. It damps the rate relative to the field, whose direction
// turns at one to two orbital rates along the orbit: that is where it leaves the body.
Vec3 bdot_dipole(const Vec3& b_now_t, const Vec3& b_before_t, double dt_s, double gain);
// Gyro-aided B-dot (Avanzini & Giulietti 2012): Ḃ estimated as the part due to the body's own
// rotation, −ω × b, so m = k ω × b damps the inertial rate (down to the gyro's noise).
Vec3 bdot_dipole_from_rate(const Vec3& b_body_t, const Vec3& w_body_rad_s, double gain);

}  // namespace formsim::vehicle
