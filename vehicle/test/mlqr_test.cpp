// Manoeuvre supervisor and MLQR (Santos, §V): 10° reference steps along the geodesic, the
// re-linearisation flags and the cached gain, and closed-loop manoeuvres on an RK4 rigid-body
// truth with saturated thrusters or ideal wheels (the §VIII cases).
#include "vehicle/mlqr.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "vehicle/random.hpp"
#include "vehicle/supervisor.hpp"
#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

using test::kDeg;

// Angles built from unit quaternions through compose/atan2: a few ulp of π.
constexpr double kAngleTol = 1e-12;

TEST(Supervisor, StepsTenDegreesAlongTheGeodesicTowardTheTarget) {
  Rng rng(41);
  const Quaternion q0 = test::random_quaternion(rng);
  const Vec3 axis = Vec3(0.3, -1.0, 0.4).normalized();
  const Quaternion target = compose(from_axis_angle(axis, 60.0 * kDeg), q0);
  ManoeuvreSupervisor sup;
  const WheelVector no_wheels;
  // Far from the target: a reference 10° ahead of the estimate, 50° short of the target.
  SupervisorOutput out = sup.update(target, q0, Vec3::Zero(), no_wheels);
  EXPECT_TRUE(out.attitude_reference_changed);
  EXPECT_NEAR(angle_between(out.q_ref, q0), 10.0 * kDeg, kAngleTol);
  EXPECT_NEAR(angle_between(out.q_ref, target), 50.0 * kDeg, kAngleTol);
  EXPECT_NEAR(out.target_error_rad, 60.0 * kDeg, kAngleTol);
  EXPECT_EQ(sup.reference_steps(), 1);
  const Quaternion first_ref = out.q_ref;
  // Estimate has not moved: 10° from the reference > threshold_2 = 5°, the reference is kept.
  out = sup.update(target, q0, Vec3::Zero(), no_wheels);
  EXPECT_FALSE(out.attitude_reference_changed);
  EXPECT_EQ(out.q_ref.coeffs(), first_ref.coeffs());
  // Estimate 6° along: 4° from the reference ⇒ a new step, 10° ahead of the estimate.
  const Quaternion q6 = compose(from_axis_angle(axis, 6.0 * kDeg), q0);
  out = sup.update(target, q6, Vec3::Zero(), no_wheels);
  EXPECT_TRUE(out.attitude_reference_changed);
  EXPECT_NEAR(angle_between(out.q_ref, q0), 16.0 * kDeg, kAngleTol);
  EXPECT_NEAR(angle_between(out.q_ref, target), 44.0 * kDeg, kAngleTol);
  EXPECT_EQ(sup.reference_steps(), 2);
  // Within threshold_1 = 10° of the target: the reference is the target.
  const Quaternion q52 = compose(from_axis_angle(axis, 52.0 * kDeg), q0);
  out = sup.update(target, q52, Vec3::Zero(), no_wheels);
  EXPECT_EQ(out.q_ref.coeffs(), target.coeffs());
  EXPECT_EQ(sup.reference_steps(), 2);
  EXPECT_EQ(sup.reference_changes(), 3);
  EXPECT_EQ(sup.linearization_changes(), 0);  // never turned
}

TEST(Supervisor, ShortestWayRoundWhateverTheSignOfTheInputs) {
  // q̄ and −q̄ are the same attitude: the step must not go the long way (350°).
  const Quaternion q0 = Quaternion::identity();
  const Quaternion target = from_axis_angle(Vec3::UnitZ(), 30.0 * kDeg).negated();
  ManoeuvreSupervisor sup;
  const SupervisorOutput out = sup.update(target, q0, Vec3::Zero(), WheelVector());
  EXPECT_NEAR(angle_between(out.q_ref, target), 20.0 * kDeg, kAngleTol);
}

TEST(Supervisor, LinearisationPointMovesOnlyBeyondItsThresholds) {
  ManoeuvreSupervisor sup;
  const Quaternion q = Quaternion::identity();
  const WheelVector w0 = WheelVector::Zero(3);
  const double thr_w = sup.parameters().rate_threshold_rad_s;
  // Below threshold_ω1: kept at 0.
  SupervisorOutput out = sup.update(q, q, Vec3(0.9 * thr_w, 0.0, 0.0), w0);
  EXPECT_FALSE(out.linearization_changed);
  EXPECT_EQ(out.linearization.w_body_rad_s, Vec3::Zero());
  // Beyond: ω_ref,1 = ω_est.
  const Vec3 w1(1.1 * thr_w, 0.0, 0.0);
  out = sup.update(q, q, w1, w0);
  EXPECT_TRUE(out.linearization_changed);
  EXPECT_EQ(out.linearization.w_body_rad_s, w1);
  // Wheel speeds: 9 rad/s change kept, 11 rad/s taken.
  out = sup.update(q, q, w1, WheelVector::Constant(3, 9.0 / std::sqrt(3.0)));
  EXPECT_FALSE(out.linearization_changed);
  const WheelVector w11 = WheelVector::Constant(3, 11.0 / std::sqrt(3.0));
  out = sup.update(q, q, w1, w11);
  EXPECT_TRUE(out.linearization_changed);
  EXPECT_EQ(out.linearization.w_wheels_rad_s, w11);
  EXPECT_EQ(sup.linearization_changes(), 2);
}

TEST(Supervisor, RelativeTrackingIsTargetIdentity) {
  Rng rng(42);
  const Quaternion q21 = compose(from_axis_angle(test::random_unit_vector(rng), 40.0 * kDeg), Quaternion::identity());
  ManoeuvreSupervisor a;
  ManoeuvreSupervisor b;
  const SupervisorOutput ra = a.update_relative(q21, Vec3::Zero(), WheelVector());
  const SupervisorOutput rb = b.update(Quaternion::identity(), q21, Vec3::Zero(), WheelVector());
  EXPECT_EQ(ra.q_ref.coeffs(), rb.q_ref.coeffs());
  EXPECT_NEAR(angle_between(ra.q_ref, Quaternion::identity()), 30.0 * kDeg, kAngleTol);
}

TEST(Supervisor, ParametersAreValidated) {
  SupervisorParameters p;
  p.step_threshold_rad = p.step_angle_rad;
  EXPECT_THROW(ManoeuvreSupervisor{p}, std::invalid_argument);
}

TEST(Mlqr, GainIsCachedAndRecomputedOnlyOnFlaggedChanges) {
  Mlqr mlqr;
  const Quaternion q = Quaternion::identity();
  const WheelVector w0 = WheelVector::Zero(3);
  const GainMatrix k_rest = mlqr.regulator().gain();
  for (int i = 0; i < 100; ++i) {
    // Small rate noise under threshold_ω1 and a reference that steps: no CARE.
    const ControlCommand c = mlqr.control(from_axis_angle(Vec3::UnitX(), 40.0 * kDeg), q,
                                          Vec3(1e-4 * std::sin(i), 0.0, 0.0), w0);
    EXPECT_FALSE(c.gain_updated);
  }
  EXPECT_EQ(mlqr.gain_updates(), 0);
  EXPECT_EQ(mlqr.regulator().gain(), k_rest);
  const Vec3 w_fast(0.0, 0.05, 0.0);  // 2.9°/s
  ControlCommand c = mlqr.control(q, q, w_fast, w0);
  EXPECT_TRUE(c.gain_updated);
  EXPECT_EQ(mlqr.gain_updates(), 1);
  EXPECT_NE(mlqr.regulator().gain(), k_rest);
  for (int i = 0; i < 50; ++i) c = mlqr.control(q, q, w_fast, w0);
  EXPECT_EQ(mlqr.gain_updates(), 1);
  // On the reference with the linearisation rate: u = trim (eq. 54) − K [0; ω] exactly.
  const Vec3 trim = w_fast.cross(Mlqr().parameters().plant.inertia_kg_m2 * w_fast);
  Vec6 x = Vec6::Zero();
  x.tail<3>() = w_fast;
  EXPECT_LT((c.thruster_torque_body_nm - (trim - mlqr.regulator().gain() * x)).norm(), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Closed loop on the RK4 truth, perfect state knowledge, 0.1 s control period.

struct ManoeuvreResult {
  double final_error_deg = 0.0;
  double time_to_1deg_s = -1.0;   // first time the error stays below 1°
  double max_reference_error_deg = 0.0;
  int reference_steps = 0;
  int gain_updates = 0;
  double final_rate_deg_s = 0.0;
};

ManoeuvreResult fly(ActuatorMode mode, const Quaternion& q0, const Vec3& w0, const Quaternion& target, double t_end) {
  MlqrParameters p;
  p.actuator = mode;
  Mlqr mlqr(p);
  test::RigidBodyTruth truth;
  truth.q = q0;
  truth.w = w0;
  truth.w_wheels = WheelVector::Zero(3);
  const double dt = 0.1;
  const double m_max = 0.5;  // thruster torque per axis (Table 2)
  ManoeuvreResult r;
  const int steps = static_cast<int>(t_end / dt);
  for (int k = 0; k < steps; ++k) {
    const ControlCommand c = mlqr.control(target, truth.q, truth.w, truth.w_wheels);
    r.max_reference_error_deg = std::max(r.max_reference_error_deg, mlqr.last_supervisor_output().reference_error_rad / kDeg);
    const double err = angle_between(truth.q, target) / kDeg;
    if (err < 1.0 && r.time_to_1deg_s < 0.0) r.time_to_1deg_s = k * dt;
    if (err >= 1.0) r.time_to_1deg_s = -1.0;
    if (mode == ActuatorMode::kThrusters) {
      truth.advance(dt, 10, c.thruster_torque_body_nm.cwiseMax(-m_max).cwiseMin(m_max), WheelVector::Zero(3));
    } else {
      truth.advance(dt, 10, Vec3::Zero(), c.wheel_torque_nm);
    }
  }
  r.final_error_deg = angle_between(truth.q, target) / kDeg;
  r.final_rate_deg_s = truth.w.norm() / kDeg;
  r.reference_steps = mlqr.supervisor().reference_steps();
  r.gain_updates = mlqr.gain_updates();
  return r;
}

const Quaternion kPaperInit = Quaternion(-0.6480, -0.5437, -0.4473, 0.2905).normalized();  // §VIII

TEST(Mlqr, LargeManoeuvreWithThrusters) {
  // §VIII: 120° manoeuvre from q̄_init at rest. The supervisor keeps the LQR error within
  // ~10° (step) — checked with a 1° margin for the motion during one tick — and the vehicle settles.
  const Quaternion target = compose(from_axis_angle(Vec3(1.0, 1.0, -0.5), 120.0 * kDeg), kPaperInit);
  const ManoeuvreResult r = fly(ActuatorMode::kThrusters, kPaperInit, Vec3::Zero(), target, 400.0);
  // Settled: a tenth of the scenarios' settle threshold (0.1°) and the rate to match (0.01° in 10 s).
  EXPECT_LT(r.final_error_deg, 0.01);
  EXPECT_LT(r.final_rate_deg_s, 1e-3);
  EXPECT_LE(r.max_reference_error_deg, 11.0);
  EXPECT_GE(r.reference_steps, 11);  // ≥ (120 − 10)/10
  EXPECT_GT(r.time_to_1deg_s, 0.0);
  RecordProperty("thruster_120deg_time_to_1deg_s", test::sci(r.time_to_1deg_s));
  RecordProperty("thruster_120deg_reference_steps", test::sci(r.reference_steps));
  RecordProperty("thruster_120deg_gain_updates", test::sci(r.gain_updates));
}

TEST(Mlqr, ManoeuvreFromAFiveDegreePerSecondSpin) {
  // §VIII Fig. 12: ω₀ = [−0.087 0.0038 0.0048] rad/s, 137.3° to the target. The rate
  // linearisation point follows the spin (gain updates happen) and the vehicle settles.
  const Quaternion q0 = Quaternion(-0.5766, 0.3462, -0.5867, 0.4512).normalized();
  const Quaternion target = Quaternion(-0.8905, -0.0610, 0.3915, 0.2237).normalized();
  EXPECT_NEAR(angle_between(q0, target) / kDeg, 137.3, 0.1);
  const ManoeuvreResult r = fly(ActuatorMode::kThrusters, q0, Vec3(-0.087, 0.0038, 0.0048), target, 500.0);
  EXPECT_LT(r.final_error_deg, 0.01);
  EXPECT_GE(r.gain_updates, 1);
  RecordProperty("spin_time_to_1deg_s", test::sci(r.time_to_1deg_s));
  RecordProperty("spin_gain_updates", test::sci(r.gain_updates));
}

TEST(Mlqr, ManoeuvreWithWheels) {
  const Quaternion target = compose(from_axis_angle(Vec3(0.0, 1.0, 1.0), 30.0 * kDeg), kPaperInit);
  const ManoeuvreResult r = fly(ActuatorMode::kWheels, kPaperInit, Vec3::Zero(), target, 600.0);
  EXPECT_LT(r.final_error_deg, 0.01);
  EXPECT_LE(r.max_reference_error_deg, 11.0);
}

TEST(Mlqr, ThrustersManoeuvreFasterThanWheels) {
  // Fig. 10: the 5° manoeuvre, thrusters faster (weights, see vehicle/controller.hpp).
  const Quaternion target = compose(from_axis_angle(Vec3(1.0, -0.5, 0.2), 5.0 * kDeg), kPaperInit);
  const ManoeuvreResult thr = fly(ActuatorMode::kThrusters, kPaperInit, Vec3::Zero(), target, 200.0);
  const ManoeuvreResult whl = fly(ActuatorMode::kWheels, kPaperInit, Vec3::Zero(), target, 200.0);
  ASSERT_GT(thr.time_to_1deg_s, 0.0);
  ASSERT_GT(whl.time_to_1deg_s, 0.0);
  // Pole ratio ≈ 3.7 predicts ≈ 3× in settling time; require 2×.
  EXPECT_LT(2.0 * thr.time_to_1deg_s, whl.time_to_1deg_s)
      << "thrusters " << thr.time_to_1deg_s << " s, wheels " << whl.time_to_1deg_s << " s";
  RecordProperty("small_manoeuvre_thrusters_s", test::sci(thr.time_to_1deg_s));
  RecordProperty("small_manoeuvre_wheels_s", test::sci(whl.time_to_1deg_s));
}

TEST(Mlqr, RelativeTrackingNullsTheRelativeAttitude) {
  // Vehicle 1 holds an inertial attitude; vehicle 2 sees only q̄₂₁ = q̄₂ ⊗ q̄₁⁻¹ and nulls it.
  Rng rng(43);
  const Quaternion q1 = test::random_quaternion(rng);
  Mlqr mlqr;
  test::RigidBodyTruth v2;
  v2.q = compose(from_axis_angle(test::random_unit_vector(rng), 70.0 * kDeg), q1);
  v2.w_wheels = WheelVector::Zero(3);
  for (int k = 0; k < 3000; ++k) {
    const Quaternion q21 = compose(v2.q, inverse(q1));
    const ControlCommand c = mlqr.control_relative(q21, v2.w, v2.w_wheels);
    v2.advance(0.1, 10, c.thruster_torque_body_nm.cwiseMax(-0.5).cwiseMin(0.5), WheelVector::Zero(3));
  }
  EXPECT_LT(angle_between(v2.q, q1) / kDeg, 0.01);
}

}  // namespace
}  // namespace formsim::vehicle
