// Wheel reset (Santos, §V): the commanded wheel torque gives the pole −1/40 s⁻¹ on an ideal
// wheel, and the thruster compensation W^a M^c keeps the attitude while the momentum is dumped.
#include "vehicle/wheel_reset.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

using test::kDeg;

TEST(WheelReset, IdealWheelDecaysWithThePoleMinusOneFortieth) {
  // GIVEN an ideal wheel ω̇_w = M^c/I^w with M^c = −K_w ω_w held over each period dt (exactly
  // integrated: the wheel is an integrator), THEN ω_w(t) = ω₀ (1 − dt/τ)^(t/dt): the measured rate
  // ln(ω(T)/ω₀)/T equals ln(1 − dt/τ)/dt, which tends to −1/τ = −1/40 s⁻¹ with the zero-order-hold
  // offset dt/(2τ) relative (1.25e-4 at dt = 0.01 s).
  WheelResetController reset;
  EXPECT_DOUBLE_EQ(reset.wheel_gain(), 0.038 / 40.0);
  const double dt = 0.01;
  const double i_w = 0.038;
  WheelVector w = WheelVector::Constant(3, 1500.0 * 2.0 * test::kPi / 60.0);  // Fig. 14: 1500 rpm
  const WheelVector w0 = w;
  const double t_end = 100.0;
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k < steps; ++k) {
    const ControlCommand c = reset.control(Quaternion::identity(), Quaternion::identity(), Vec3::Zero(), w);
    w += (dt / i_w) * c.wheel_torque_nm;
  }
  const double rate = std::log(w[0] / w0[0]) / t_end;
  // Exactly the discrete decay (1 − dt/τ) per step, to the round-off of 1000 products and a log.
  EXPECT_NEAR(rate, std::log(1.0 - dt / 40.0) / dt, 1e-12);
  EXPECT_NEAR(rate, -1.0 / 40.0, (dt / (2.0 * 40.0)) * (1.0 / 40.0) * 1.01);
  RecordProperty("measured_decay_rate_per_s", test::sci(rate));
}

struct ResetRun {
  double max_error_deg = 0.0;
  double final_error_deg = 0.0;
  double final_wheel_rpm = 0.0;
  double max_thruster_nm = 0.0;
};

ResetRun reset_run(bool compensate, double initial_error_deg) {
  WheelResetParameters p;
  p.compensate = compensate;
  WheelResetController reset(p);
  const Quaternion hold = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  test::RigidBodyTruth truth;
  truth.q = compose(from_axis_angle(Vec3(1.0, 0.0, 1.0), initial_error_deg * kDeg), hold);
  truth.w_wheels = WheelVector::Constant(3, 1500.0 * 2.0 * test::kPi / 60.0);
  ResetRun r;
  for (int k = 0; k < 2000; ++k) {  // 200 s = 5 τ
    const ControlCommand c = reset.control(hold, truth.q, truth.w, truth.w_wheels);
    r.max_thruster_nm = std::max(r.max_thruster_nm, c.thruster_torque_body_nm.cwiseAbs().maxCoeff());
    truth.advance(0.1, 10, c.thruster_torque_body_nm, c.wheel_torque_nm);
    r.max_error_deg = std::max(r.max_error_deg, angle_between(truth.q, hold) / kDeg);
  }
  r.final_error_deg = angle_between(truth.q, hold) / kDeg;
  r.final_wheel_rpm = truth.w_wheels.cwiseAbs().maxCoeff() * 60.0 / (2.0 * test::kPi);
  return r;
}

TEST(WheelReset, ThrusterCompensationHoldsTheAttitude) {
  // With W^a M^c in the thruster trim the wheels' reaction torque is cancelled within each tick:
  // starting on the target the attitude moves by round-off only: ~1e-16 rad per tick over 2000
  // ticks, 2e-13 rad ≈ 1e-11°; 1e-10° (measured 4.5e-15°).
  const ResetRun with = reset_run(true, 0.0);
  EXPECT_LT(with.max_error_deg, 1e-10);
  RecordProperty("max_error_deg_compensated", test::sci(with.max_error_deg));
  // 5 τ: 1500 rpm · e⁻⁵ ≈ 10 rpm (ZOH at 0.1 s makes it 0.1 % faster); the discrete formula
  // exactly, to the round-off of 2000 steps (≈ 1e-10 rpm): 1e-6 rpm.
  EXPECT_NEAR(with.final_wheel_rpm, 1500.0 * std::pow(1.0 - 0.1 / 40.0, 2000), 1e-6);
  EXPECT_LT(with.max_thruster_nm, 0.5);  // within the thrusters' 0.5 N·m (Table 2)
  // Without it the LQR alone fights 0.15 N·m per axis: error of order M/(J ω_n²) ≈ 5°.
  const ResetRun without = reset_run(false, 0.0);
  EXPECT_GT(without.max_error_deg, 1.0);
  RecordProperty("uncompensated_max_error_deg", test::sci(without.max_error_deg));
}

TEST(WheelReset, AttitudeConvergesWhileWheelsSpinDown) {
  // Fig. 14: "drive the attitude closer to the target while the wheels speed is damped".
  const ResetRun r = reset_run(true, 3.0);
  EXPECT_LT(r.final_error_deg, 0.01);
  EXPECT_LE(r.max_error_deg, 3.0 + 1e-9);
}

TEST(WheelReset, ParametersAreValidated) {
  WheelResetParameters p;
  p.time_constant_s = 0.0;
  EXPECT_THROW(WheelResetController{p}, std::invalid_argument);
  WheelResetController ok;
  EXPECT_THROW(ok.control(Quaternion::identity(), Quaternion::identity(), Vec3::Zero(), WheelVector::Zero(2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vehicle
