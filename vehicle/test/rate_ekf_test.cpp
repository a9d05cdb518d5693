// Rate EKF (Santos, eq. 24) against an RK4 truth of Euler's equation with wheels: the estimate
// beats the raw gyro, Φ matches a finite-difference Jacobian of eq. 24, and bad input is caught.
#include "vehicle/rate_ekf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vehicle/random.hpp"
#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

struct RmsPair {
  double ekf = 0.0;
  double gyro = 0.0;
};

// Runs the paper's §VIII case (ω₀ = [−0.0336 −0.0044 −0.0085] rad/s, ‖ω₀‖ = 2°/s) for `steps`
// ticks, with optional wheel momentum and a torque history, and returns the RMS errors after the
// first `settle` ticks.
RmsPair run_rate_case(bool with_wheels_and_torque, int steps, int settle,
                      RateIntegration integration = RateIntegration::kRungeKutta4) {
  RateEkfParameters params;
  params.integration = integration;
  test::RigidBodyTruth truth;
  truth.model.inertia_kg_m2 = params.inertia_kg_m2;
  truth.w = Vec3(-0.0336, -0.0044, -0.0085);
  truth.w_wheels = with_wheels_and_torque ? WheelVector(Vec3(30.0, -20.0, 50.0)) : WheelVector::Zero(3);
  RateEkf ekf(params);
  Rng rng = Rng::for_stream(7, 1, NoiseStream::kGyro);
  double se_ekf = 0.0;
  double se_gyro = 0.0;
  int n = 0;
  RateEkfInput input;
  for (int k = 0; k < steps; ++k) {
    GyroReading gyro;
    gyro.valid = true;
    gyro.w_body_rad_s = truth.w + test::gaussian_vector(rng, params.gyro_noise_sigma_rad_s);
    const StepResult result = (k == 0) ? ekf.update(gyro) : ekf.step(input, gyro);
    EXPECT_EQ(result, StepResult::kApplied);
    if (k >= settle) {
      se_ekf += (ekf.rate() - truth.w).squaredNorm();
      se_gyro += (gyro.w_body_rad_s - truth.w).squaredNorm();
      ++n;
    }
    // Inputs over the coming interval, held constant (what the truth integrates).
    Vec3 torque = Vec3::Zero();
    WheelVector wheel_torque = WheelVector::Zero(3);
    if (with_wheels_and_torque) {
      torque = 0.01 * Vec3(std::sin(0.01 * k), std::cos(0.013 * k), 0.5);
      wheel_torque = WheelVector(Vec3(0.002, -0.001, 0.003));
    }
    input.external_torque_body_nm = torque;
    input.wheel_momentum_body_nms = truth.model.wheel_inertia_kg_m2 * (truth.model.wheel_axes_body * truth.w_wheels);
    input.wheel_torque_body_nm = truth.model.wheel_axes_body * wheel_torque;
    truth.advance(params.dt_s, 50, torque, wheel_torque);
  }
  return {std::sqrt(se_ekf / n), std::sqrt(se_gyro / n)};
}

TEST(RateEkf, EstimateBeatsTheRawGyroTorqueFree) {
  // Steady-state gain K ≈ √(Q/R) = √(1e-14/1.14e-11) ≈ 0.03 ⇒ error ≈ √(K/2) σ_v ≈ 0.12 of the gyro's.
  // Requiring < 0.5 leaves room for the forward-Euler model error of eq. 24 while still
  // demanding a clear improvement.
  const RmsPair rms = run_rate_case(false, 3000, 500);
  EXPECT_LT(rms.ekf, 0.5 * rms.gyro) << "EKF " << rms.ekf << " rad/s, gyro " << rms.gyro << " rad/s";
  RecordProperty("torque_free_ekf_over_gyro", test::sci(rms.ekf / rms.gyro));
}

TEST(RateEkf, EstimateBeatsTheRawGyroWithWheelsAndTorques) {
  // Wheel momentum ‖h‖ = 2.3 N·m·s: nutation at ≈ 0.13 rad/s. RK4 mean propagation.
  const RmsPair rms = run_rate_case(true, 3000, 500);
  EXPECT_LT(rms.ekf, 0.5 * rms.gyro) << "EKF " << rms.ekf << " rad/s, gyro " << rms.gyro << " rad/s";
  RecordProperty("rk4_ekf_over_gyro", test::sci(rms.ekf / rms.gyro));
}

TEST(RateEkf, ForwardEulerOfEq24IsBiasedWithWheelMomentum) {
  // Why RK4 is the default: eq. 24's forward Euler grows the nutation by (λΔt)²/2 ≈ 8e-5 per step,
  // ≈ 3e-6 rad/s per step at ‖ω‖ = 0.035 rad/s; with K ≈ 0.03 that is a bias ≈ 1e-4 rad/s, well
  // above the gyro's own 3.4e-6 rad/s noise per axis.
  const RmsPair euler = run_rate_case(true, 3000, 500, RateIntegration::kEuler);
  EXPECT_GT(euler.ekf, euler.gyro) << "EKF " << euler.ekf << " rad/s, gyro " << euler.gyro << " rad/s";
  // Torque-free and without wheels (the paper's §VIII case) the forward-Euler error is negligible.
  const RmsPair plain = run_rate_case(false, 3000, 500, RateIntegration::kEuler);
  EXPECT_LT(plain.ekf, 0.5 * plain.gyro);
  RecordProperty("euler_ekf_over_gyro_with_wheels", test::sci(euler.ekf / euler.gyro));
}

TEST(RateEkf, RungeKuttaMeanMatchesAFineTruthStep) {
  // One RK4 step of 0.1 s against 1000 RK4 substeps of the independent truth (constant wheel
  // speeds and torque): O((λΔt)⁵) with λΔt ≈ 0.03 ⇒ < 1e-10 of ‖ω‖.
  RateEkf ekf;
  test::RigidBodyTruth truth;
  truth.w = Vec3(0.05, -0.03, 0.08);
  truth.w_wheels = WheelVector(Vec3(40.0, 10.0, -60.0));
  ekf.reset(truth.w, 1e-6 * Mat3::Identity());
  RateEkfInput input;
  input.external_torque_body_nm = Vec3(0.02, -0.01, 0.03);
  input.wheel_momentum_body_nms = truth.model.wheel_inertia_kg_m2 * (truth.model.wheel_axes_body * truth.w_wheels);
  ASSERT_EQ(ekf.predict(input), StepResult::kApplied);
  truth.advance(0.1, 1000, input.external_torque_body_nm, WheelVector::Zero(3));
  EXPECT_LT((ekf.rate() - truth.w).norm(), 1e-10 * truth.w.norm());
}

TEST(RateEkf, CovariancePropagationUsesTheJacobianOfEq24) {
  // P₁ = Φ P₀ Φᵀ + Q: compare with Φ from central differences of eq. 24 written out here.
  RateEkfParameters params;
  params.integration = RateIntegration::kEuler;  // the mean of eq. 24 is checked too
  params.inertia_kg_m2 << 18.5, 0.3, -0.2, 0.3, 17.0, 0.1, -0.2, 0.1, 12.0;
  RateEkf ekf(params);
  const Vec3 w0(0.05, -0.02, 0.08);
  const Mat3 p0 = Vec3(1e-4, 2e-4, 3e-4).asDiagonal();
  ekf.reset(w0, p0);
  RateEkfInput input;
  input.external_torque_body_nm = Vec3(0.1, 0.0, -0.05);
  input.wheel_momentum_body_nms = Vec3(0.5, 1.0, -0.7);
  input.wheel_torque_body_nm = Vec3(0.01, 0.02, 0.0);
  const Mat3& i = params.inertia_kg_m2;
  auto f = [&](const Vec3& w) {
    return Vec3(w + params.dt_s * i.inverse() *
                        (input.external_torque_body_nm - input.wheel_torque_body_nm -
                         w.cross(i * w + input.wheel_momentum_body_nms)));
  };
  Mat3 phi;
  const double h = 1e-6;
  for (int c = 0; c < 3; ++c) phi.col(c) = (f(w0 + h * Vec3::Unit(c)) - f(w0 - h * Vec3::Unit(c))) / (2 * h);
  ASSERT_EQ(ekf.predict(input), StepResult::kApplied);
  const Mat3 expected = phi * p0 * phi.transpose() + params.process_noise_variance * Mat3::Identity();
  // f is quadratic, so central differences are exact up to round-off ε‖f‖/h ≈ 1e-10 in Φ;
  // in P that is 1e-10 · 1e-4 = 1e-14.
  EXPECT_LT((ekf.covariance() - expected).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((ekf.rate() - f(w0)).norm(), 1e-15);  // a few ulp of ‖ω‖ ≈ 0.1 rad/s
}

TEST(RateEkf, BadInputIsDetectedAndNotPropagated) {
  RateEkf ekf;
  ASSERT_EQ(ekf.update(Vec3(0.01, 0.0, 0.0)), StepResult::kApplied);
  const Vec3 before = ekf.rate();
  // A NaN gyro sample is rejected; the filter stays healthy.
  EXPECT_EQ(ekf.update(Vec3(NAN, 0.0, 0.0)), StepResult::kRejectedNonFinite);
  EXPECT_EQ(ekf.health(), FilterHealth::kHealthy);
  EXPECT_EQ(ekf.rate(), before);
  // A NaN torque cannot be skipped: time must advance. The filter stops and says why.
  RateEkfInput bad;
  bad.external_torque_body_nm = Vec3(0.0, NAN, 0.0);
  EXPECT_EQ(ekf.predict(bad), StepResult::kDiverged);
  EXPECT_EQ(ekf.health(), FilterHealth::kDiverged);
  EXPECT_NE(ekf.message().find("non-finite torque"), std::string::npos) << ekf.message();
  EXPECT_EQ(ekf.rate(), before);
  EXPECT_EQ(ekf.update(Vec3(0.01, 0.0, 0.0)), StepResult::kFilterDiverged);
  EXPECT_EQ(ekf.predict(RateEkfInput{}), StepResult::kFilterDiverged);
  ekf.reset(Vec3::Zero(), 1e-4 * Mat3::Identity());
  EXPECT_EQ(ekf.health(), FilterHealth::kHealthy);
  EXPECT_TRUE(ekf.message().empty());
  EXPECT_EQ(ekf.predict(RateEkfInput{}), StepResult::kApplied);
}

TEST(RateEkf, ParametersAreValidated) {
  RateEkfParameters p;
  p.dt_s = 0.0;
  try {
    RateEkf ekf(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt_s"), std::string::npos);
  }
  p = RateEkfParameters{};
  p.inertia_kg_m2(0, 0) = -1.0;
  EXPECT_THROW(RateEkf{p}, std::invalid_argument);
  EXPECT_THROW(RateEkf().reset(Vec3::Zero(), -Mat3::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vehicle
