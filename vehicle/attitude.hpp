#pragma once
// Attitude maths in the convention of Santos (Shuster/Markley), written once for all of formsim.
//
//   q̄ = [q1 q2 q3 q4]ᵀ = [qᵀ q4]ᵀ, vector part first, scalar last.
//   A(q̄) = (q4² − |q|²) I + 2 q qᵀ − 2 q4 [q×]   maps reference-frame components to body components.
//   p̄ ⊗ q̄ = [p4 q + q4 p − p × q ; p4 q4 − p·q]   so that A(p̄ ⊗ q̄) = A(p̄) A(q̄).
//   q̄̇ = ½ Ω(ω) q̄ = ½ Ξ(q̄) ω                      (eq. 13), ω the body rate in body axes.
//
// `q_body_eci` reads "attitude of the body frame relative to ECI": A(q_body_eci) r_eci = r_body.
// A rotation of the frame by angle θ about unit axis e is q̄ = [e sin(θ/2), cos(θ/2)].
// Eigen::Quaterniond (Hamilton, x y z w storage) is deliberately not used anywhere in formsim.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace formsim::vehicle {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

class Quaternion {
 public:
  Quaternion() : q_(0.0, 0.0, 0.0, 1.0) {}
  Quaternion(double q1, double q2, double q3, double q4) : q_(q1, q2, q3, q4) {}
  explicit Quaternion(const Vec4& q) : q_(q) {}
  Quaternion(const Vec3& vector_part, double scalar_part)
      : q_(vector_part.x(), vector_part.y(), vector_part.z(), scalar_part) {}

  static Quaternion identity() { return Quaternion(); }

  const Vec4& coeffs() const { return q_; }
  Vec3 vec() const { return q_.head<3>(); }
  double scalar() const { return q_[3]; }
  double operator[](int i) const { return q_[i]; }

  double norm() const { return q_.norm(); }
  Quaternion normalized() const { return Quaternion(q_ / q_.norm()); }
  Quaternion negated() const { return Quaternion(-q_); }
  // Conjugate = inverse for a unit quaternion: [−q, q4].
  Quaternion conjugate() const { return Quaternion(-q_[0], -q_[1], -q_[2], q_[3]); }
  bool is_finite() const { return q_.allFinite(); }
  // True when |‖q̄‖ − 1| ≤ tolerance.
  bool is_unit(double tolerance) const;

 private:
  Vec4 q_;
};

// [v×]: skew-symmetric matrix with [v×] w = v × w.
Mat3 skew(const Vec3& v);

// A(q̄) for a unit quaternion (reference → body).
Mat3 attitude_matrix(const Quaternion& q);

// Inverse of attitude_matrix for a proper orthogonal A (Shepperd's method); result has q4 ≥ 0.
Quaternion quaternion_from_matrix(const Mat3& a);

// p̄ ⊗ q̄ with A(p̄ ⊗ q̄) = A(p̄) A(q̄).
Quaternion compose(const Quaternion& p, const Quaternion& q);

// q̄⁻¹ = q̄* / ‖q̄‖².
Quaternion inverse(const Quaternion& q);

// Ω(ω) of eq. 13 (4×4).
Mat4 omega_matrix(const Vec3& w);

// Ξ(q̄) of eq. 38 (4×3): [q4 I + [q×] ; −qᵀ].
Eigen::Matrix<double, 4, 3> xi_matrix(const Quaternion& q);

// Exact propagation for constant ω over dt, eq. 31: q̄ₖ₊₁ = exp(½ Ω(ω) dt) q̄ₖ.
Quaternion propagate(const Quaternion& q, const Vec3& w_rad_s, double dt_s);

// Rotation by |a| about a/|a| (rotation vector a, rad).
Quaternion from_rotation_vector(const Vec3& a_rad);
// Rotation vector of a unit quaternion, shortest path (angle ≤ π).
Vec3 rotation_vector(const Quaternion& q);
Quaternion from_axis_angle(const Vec3& axis, double angle_rad);

// Small-angle error quaternion δq̄(a) of eq. 3 / eq. 26: [a/2, 1] normalised (a in rad).
Quaternion small_angle_quaternion(const Vec3& a_rad);

// Angle (rad, in [0, π]) of the rotation taking attitude q to attitude p, sign of either ignored.
double angle_between(const Quaternion& p, const Quaternion& q);

// Spherical linear interpolation from p (t = 0) to q (t = 1) along the shorter arc.
Quaternion slerp(const Quaternion& p, const Quaternion& q, double t);

// The smallest rotation q̄ with A(q̄) from = to (unit vectors; exact to machine precision,
// unlike the worked example of Pillet, §4.1). Antiparallel vectors get a half turn about an
// axis perpendicular to `from`.
Quaternion rotation_between(const Vec3& from, const Vec3& to);

// Euler angles of the 3-2-1 sequence (yaw ψ about z, then pitch θ about y, then roll φ about x):
// A = R1(φ) R2(θ) R3(ψ). Returned as [roll, pitch, yaw] (rad).
Vec3 euler321_from_quaternion(const Quaternion& q);
Quaternion quaternion_from_euler321(double roll_rad, double pitch_rad, double yaw_rad);

// Same attitude, sign chosen so that q̄ · reference ≥ 0 (continuity of estimates).
Quaternion sign_aligned(const Quaternion& q, const Quaternion& reference);

}  // namespace formsim::vehicle
