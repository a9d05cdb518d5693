// The 6-state linearisation against central differences of the exact nonlinear error dynamics
// (quaternion product rule and Euler's equation written out here), and the trims of eq. 47/48/54/55.
#include "vehicle/linearization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vehicle/random.hpp"
#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

// Exact ẋ for x = [vec(q ⊗ q_ref⁻¹); ω − ω_sp] with q̇ = ½Ω(ω)q, q̇_ref = ½Ω(ω_r)q_ref, and eq. 18.
struct ErrorDynamics {
  ControlPlantModel model;
  Quaternion q_ref;
  Vec3 w_r;          // reference attitude rate
  Vec3 w_setpoint;   // ω_sp
  WheelVector w_wheels;
  ActuatorMode mode;
  Vec3 trim_torque = Vec3::Zero();      // thruster trim
  WheelVector trim_wheels;              // wheel trim

  Vec6 operator()(const Vec6& x, const ControlVector& u) const {
    const Vec3 dqv = x.head<3>();
    const Quaternion dq(dqv, std::sqrt(1.0 - dqv.squaredNorm()));
    const Quaternion q = compose(dq, q_ref);
    const Vec3 w = w_setpoint + x.tail<3>();
    const Quaternion q_dot(Vec4(0.5 * omega_matrix(w) * q.coeffs()));
    const Quaternion q_ref_dot(Vec4(0.5 * omega_matrix(w_r) * q_ref.coeffs()));
    const Quaternion q_ref_inv = inverse(q_ref);
    // d(q_ref⁻¹)/dt = −q_ref⁻¹ ⊗ q̇_ref ⊗ q_ref⁻¹ for a unit q_ref.
    const Quaternion inv_dot(Vec4(-compose(compose(q_ref_inv, q_ref_dot), q_ref_inv).coeffs()));
    const Vec4 dq_dot = compose(q_dot, q_ref_inv).coeffs() + compose(q, inv_dot).coeffs();
    const Mat3& i = model.inertia_kg_m2;
    const Vec3 h = model.wheel_inertia_kg_m2 * (model.wheel_axes_body * w_wheels);
    Vec3 torque = Vec3::Zero();
    Vec3 wheel_reaction = Vec3::Zero();
    if (mode == ActuatorMode::kThrusters) {
      torque = trim_torque + u;
    } else {
      wheel_reaction = model.wheel_axes_body * (trim_wheels + u);
    }
    Vec6 f;
    f.head<3>() = dq_dot.head<3>();
    f.tail<3>() = i.inverse() * (torque - wheel_reaction - w.cross(i * w + h));
    return f;
  }
};

void expect_jacobians_match(const ErrorDynamics& dyn, const Vec6& x0, const AttitudeLinearModel& lin) {
  const Eigen::Index m = lin.b.cols();
  const ControlVector u0 = ControlVector::Zero(m);
  const double e = 1e-6;
  Mat6 a_num;
  for (int c = 0; c < 6; ++c) {
    a_num.col(c) = (dyn(x0 + e * Vec6::Unit(c), u0) - dyn(x0 - e * Vec6::Unit(c), u0)) / (2 * e);
  }
  InputMatrix b_num(6, m);
  for (Eigen::Index c = 0; c < m; ++c) {
    const ControlVector du = e * ControlVector::Unit(m, c);
    b_num.col(c) = (dyn(x0, u0 + du) - dyn(x0, u0 - du)) / (2 * e);
  }
  // Central differences: truncation e² f''' ~ 1e-12, round-off ε‖f‖/e ~ 1e-10: 1e-8 is generous
  // yet far below the entries being checked (≳ 1e-3).
  EXPECT_LT((a_num - lin.a).cwiseAbs().maxCoeff(), 1e-8) << "numeric\n" << a_num << "\nmodel\n" << lin.a;
  EXPECT_LT((b_num - lin.b).cwiseAbs().maxCoeff(), 1e-8);
}

ControlPlantModel skewed_model() {
  ControlPlantModel m;
  m.inertia_kg_m2 << 18.5, 0.4, -0.3, 0.4, 17.9, 0.2, -0.3, 0.2, 12.0;  // products of inertia too
  return m;
}

TEST(Linearization, TrajectoryTrackingMatchesTheExactJacobian) {
  // Reference moving with ω_r, linearised at ω_lin = ω_r, trims cancel the gyroscopic torque:
  // x = 0 is an equilibrium and A, B must be the exact Jacobians there.
  Rng rng(31);
  for (const ActuatorMode mode : {ActuatorMode::kThrusters, ActuatorMode::kWheels}) {
    ErrorDynamics dyn;
    dyn.model = skewed_model();
    dyn.q_ref = test::random_quaternion(rng);
    dyn.w_r = Vec3(0.05, -0.08, 0.03);
    dyn.w_setpoint = dyn.w_r;
    dyn.w_wheels = WheelVector(Vec3(120.0, -40.0, 80.0));
    dyn.mode = mode;
    dyn.trim_torque = thruster_trim(dyn.model, dyn.w_r, dyn.w_wheels);
    dyn.trim_wheels = wheel_trim(dyn.model, wheel_axes_pseudo_inverse(dyn.model.wheel_axes_body), dyn.w_r, dyn.w_wheels);
    LinearizationPoint point;
    point.w_body_rad_s = dyn.w_r;
    point.w_reference_rad_s = dyn.w_r;
    point.w_wheels_rad_s = dyn.w_wheels;
    const AttitudeLinearModel lin = linearize(dyn.model, point, mode);
    // Equilibrium.
    EXPECT_LT(dyn(Vec6::Zero(), ControlVector::Zero(lin.b.cols())).norm(), 1e-15);
    expect_jacobians_match(dyn, Vec6::Zero(), lin);
    // The brief's form: δq̇ ≈ −[ω_r×]δq + ½Δω.
    EXPECT_LT((Mat3(lin.a.topLeftCorner<3, 3>()) + skew(dyn.w_r)).norm(), 1e-16);
  }
}

TEST(Linearization, HeldReferenceMatchesTheExactJacobianAtTheCurrentRate) {
  // Held reference (ω_r = 0, the MLQR), rate set-point 0, body turning at ω_lin: at δq = 0,
  // ω = ω_lin the Jacobian is A with the paper's top-left block −½[ω_lin×].
  Rng rng(32);
  ErrorDynamics dyn;
  dyn.model = skewed_model();
  dyn.q_ref = test::random_quaternion(rng);
  dyn.w_r = Vec3::Zero();
  dyn.w_setpoint = Vec3::Zero();
  dyn.w_wheels = WheelVector(Vec3(10.0, 20.0, -30.0));
  dyn.mode = ActuatorMode::kThrusters;
  const Vec3 w_lin(-0.087, 0.0038, 0.0048);
  dyn.trim_torque = thruster_trim(dyn.model, w_lin, dyn.w_wheels);
  LinearizationPoint point;
  point.w_body_rad_s = w_lin;
  point.w_wheels_rad_s = dyn.w_wheels;
  const AttitudeLinearModel lin = linearize(dyn.model, point, ActuatorMode::kThrusters);
  Vec6 x0 = Vec6::Zero();
  x0.tail<3>() = w_lin;
  expect_jacobians_match(dyn, x0, lin);
  EXPECT_LT((Mat3(lin.a.topLeftCorner<3, 3>()) + 0.5 * skew(w_lin)).norm(), 1e-16);
}

TEST(Linearization, IndependentOfTheReferenceAttitude) {
  // The multiplicative form has no q̄_ref in A or B (LinearizationPoint has none): the kinematic
  // block is ½I at every reference attitude, so there is no loss of rank at q_ref,4 = 0, where the
  // additive form's ½(q4 I + [q×]) block is singular (e.g. q̄_ref = [1 0 0 0]).
  const ControlPlantModel model;
  LinearizationPoint point;
  point.w_body_rad_s = Vec3(0.02, 0.01, -0.03);
  const AttitudeLinearModel lin = linearize(model, point, ActuatorMode::kThrusters);
  EXPECT_EQ(Mat3(lin.a.topRightCorner<3, 3>()), Mat3(0.5 * Mat3::Identity()));
}

TEST(Linearization, TrimsCancelTheGyroscopicTorque) {
  // Eq. 47/54 and 48/55, also with four non-orthogonal wheels (pseudo-inverse): with the trim
  // applied the rate derivative of eq. 18 is zero.
  ControlPlantModel model;
  model.wheel_axes_body.resize(3, 4);
  model.wheel_axes_body << 1, 0, 0, 0.57735026918962573, 0, 1, 0, 0.57735026918962573, 0, 0, 1, 0.57735026918962573;
  const Vec3 w(0.1, -0.05, 0.2);
  const WheelVector ww = WheelVector(Eigen::Vector4d(100.0, -50.0, 30.0, 70.0));
  const Mat3& i = model.inertia_kg_m2;
  const Vec3 h = model.wheel_inertia_kg_m2 * (model.wheel_axes_body * ww);
  const Vec3 gyro = w.cross(i * w + h);
  EXPECT_LT((thruster_trim(model, w, ww) - gyro).norm(), 1e-15);
  const WheelAxesPinv pinv = wheel_axes_pseudo_inverse(model.wheel_axes_body);
  EXPECT_LT((Mat3(model.wheel_axes_body * pinv) - Mat3::Identity()).norm(), 1e-15);
  const WheelVector mw = wheel_trim(model, pinv, w, ww);
  EXPECT_LT((-(model.wheel_axes_body * mw) - gyro).norm(), 1e-14);  // −W^a M^w_trim = ω × (Iω + h)
}

TEST(Linearization, ErrorStateUsesTheShortestRotation) {
  Rng rng(33);
  const Quaternion q_ref = test::random_quaternion(rng);
  const Quaternion dq = from_axis_angle(Vec3(1.0, 2.0, -1.0), 0.1);
  const Vec6 x = attitude_error_state(compose(dq, q_ref).negated(), q_ref, Vec3(0.1, 0.2, 0.3), Vec3(0.1, 0.0, 0.0));
  EXPECT_LT((x.head<3>() - dq.vec()).norm(), 1e-15);
  EXPECT_LT((x.tail<3>() - Vec3(0.0, 0.2, 0.3)).norm(), 1e-16);
}

TEST(Linearization, ModelValidation) {
  ControlPlantModel m;
  m.wheel_axes_body.col(0) = Vec3(2.0, 0.0, 0.0);
  EXPECT_THROW(validate(m, "Test", false), std::invalid_argument);
  ControlPlantModel coplanar;
  coplanar.wheel_axes_body.col(2) = Vec3(1.0, 1.0, 0.0).normalized();
  EXPECT_NO_THROW(validate(coplanar, "Test", false));
  EXPECT_THROW(validate(coplanar, "Test", true), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vehicle
