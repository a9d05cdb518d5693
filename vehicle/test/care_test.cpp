// CARE by the Schur method against closed forms (scalar, double integrator), an independent
// Newton–Kleinman iteration on the 6-state attitude plant, the LQR optimal-cost identity
// J = x₀ᵀPx₀ on a simulated closed loop, and the failure cases.
#include "vehicle/care.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include "vehicle/controller.hpp"
#include "vehicle/linearization.hpp"
#include "vehicle/lqr.hpp"
#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

using Eigen::MatrixXd;

MatrixXd m1(double v) { return MatrixXd::Constant(1, 1, v); }

TEST(Care, ScalarClosedForm) {
  // ẋ = a x + b u: P = r (a + √(a² + b² q / r)) / b².
  for (const double a : {-2.0, -0.1, 0.0, 0.5, 3.0}) {
    for (const double q : {0.01, 1.0, 100.0}) {
      const double b = 2.0;
      const double r = 0.5;
      const CareResult result = solve_care(m1(a), m1(b), m1(q), m1(r));
      ASSERT_TRUE(result.ok()) << result.message;
      const double expected = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
      // Schur method is backward stable; a 2×2 Hamiltonian gives a few ulp.
      EXPECT_NEAR(result.p(0, 0), expected, 1e-13 * expected) << "a=" << a << " q=" << q;
      // The residual 2aP − b²P²/r + q cancels terms of size |2aP| ≈ b²P²/r that can be ≫ q (a = 3,
      // q = 0.01: 450×), so relative to q it is ~ε·(sum of term sizes)/q; 10 ε of that bounds it.
      const double p = result.p(0, 0);
      const double terms = std::abs(2.0 * a * p) + b * b * p * p / r + q;
      EXPECT_LT(result.relative_residual, 10.0 * 2.2e-16 * terms / q);
      EXPECT_LE(result.relative_residual, 1e-9);  // the project's CARE acceptance level
      // Closed loop a − b²P/r = −√(a² + b² q / r).
      EXPECT_NEAR(result.closed_loop_eigenvalues(0).real(), -std::sqrt(a * a + b * b * q / r), 1e-12);
    }
  }
}

TEST(Care, DoubleIntegratorClosedForm) {
  // ẍ = u, Q = diag(q1, q2), R = r: p12 = √(q1 r), p22 = √(r (q2 + 2 p12)), p11 = p12 p22 / r.
  MatrixXd a(2, 2);
  a << 0, 1, 0, 0;
  MatrixXd b(2, 1);
  b << 0, 1;
  for (const double q1 : {0.1, 1.0, 50.0}) {
    for (const double q2 : {0.0, 1.0, 7.0}) {
      for (const double r : {0.01, 1.0, 30.0}) {
        MatrixXd q = MatrixXd::Zero(2, 2);
        q(0, 0) = q1;
        q(1, 1) = q2;
        const CareResult result = solve_care(a, b, q, m1(r));
        ASSERT_TRUE(result.ok()) << result.message;
        const double p12 = std::sqrt(q1 * r);
        const double p22 = std::sqrt(r * (q2 + 2.0 * p12));
        MatrixXd expected(2, 2);
        expected << p12 * p22 / r, p12, p12, p22;
        // Condition of this CARE grows with the spread of q1, q2, r (up to ~1e4 here): 1e-11.
        EXPECT_LT((result.p - expected).norm(), 1e-11 * expected.norm()) << q1 << " " << q2 << " " << r;
        EXPECT_LT(result.relative_residual, 1e-9);
      }
    }
  }
}

// Newton–Kleinman: P_{i+1} solves (A − BK_i)ᵀP + P(A − BK_i) + Q + K_iᵀRK_i = 0 (Kronecker form),
// K_{i+1} = R⁻¹BᵀP_{i+1}; converges quadratically from any stabilising K₀.
MatrixXd kleinman(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r, MatrixXd k) {
  const Eigen::Index n = a.rows();
  const MatrixXd id = MatrixXd::Identity(n, n);
  MatrixXd p;
  for (int it = 0; it < 40; ++it) {
    const MatrixXd acl = a - b * k;
    MatrixXd lhs(n * n, n * n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        // vec(Aclᵀ P + P Acl) = (I ⊗ Aclᵀ + Aclᵀ ⊗ I) vec(P)
        lhs.block(i * n, j * n, n, n) = id(i, j) * acl.transpose() + acl(j, i) * id;
      }
    }
    const MatrixXd rhs_m = -(q + k.transpose() * r * k);
    const Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(rhs_m.data(), n * n);
    const Eigen::VectorXd vp = lhs.fullPivLu().solve(rhs);
    p = Eigen::Map<const MatrixXd>(vp.data(), n, n);
    p = 0.5 * (p + p.transpose()).eval();
    k = r.llt().solve(b.transpose() * p);
  }
  return p;
}

struct PlantCase {
  const char* name;
  ActuatorMode mode;
  LinearizationPoint point;
  int wheels;
};

std::vector<PlantCase> plant_cases() {
  std::vector<PlantCase> cases;
  LinearizationPoint rest;
  LinearizationPoint turning;
  turning.w_body_rad_s = Vec3(-0.087, 0.0038, 0.0048);  // §VIII: 5°/s
  LinearizationPoint spinning_wheels = turning;
  spinning_wheels.w_wheels_rad_s = WheelVector::Constant(3, 157.08);  // 1500 rpm (Fig. 14)
  cases.push_back({"thrusters at rest", ActuatorMode::kThrusters, rest, 3});
  cases.push_back({"thrusters at 5 deg/s", ActuatorMode::kThrusters, turning, 3});
  cases.push_back({"thrusters, wheels at 1500 rpm", ActuatorMode::kThrusters, spinning_wheels, 3});
  cases.push_back({"wheels at rest", ActuatorMode::kWheels, rest, 3});
  cases.push_back({"wheels at 5 deg/s, 1500 rpm", ActuatorMode::kWheels, spinning_wheels, 3});
  LinearizationPoint four = turning;
  four.w_wheels_rad_s = WheelVector::Constant(4, 50.0);
  cases.push_back({"four pyramid wheels", ActuatorMode::kWheels, four, 4});
  return cases;
}

ControlPlantModel model_with(int wheels) {
  ControlPlantModel m;
  if (wheels == 4) {
    // Pyramid, 30° elevation, axes at 45°, 135°, 225°, 315° azimuth.
    m.wheel_axes_body.resize(3, 4);
    const double c = std::cos(30.0 * 3.14159265358979323846 / 180.0);
    const double s = std::sin(30.0 * 3.14159265358979323846 / 180.0);
    for (int i = 0; i < 4; ++i) {
      const double az = (45.0 + 90.0 * i) * 3.14159265358979323846 / 180.0;
      m.wheel_axes_body.col(i) = Vec3(c * std::cos(az), c * std::sin(az), s);
    }
  }
  return m;
}

TEST(Care, AttitudePlantResidualStabilityAndKleinman) {
  for (const PlantCase& c : plant_cases()) {
    SCOPED_TRACE(c.name);
    const ControlPlantModel model = model_with(c.wheels);
    const AttitudeLinearModel lin = linearize(model, c.point, c.mode);
    const LqrWeights w = c.mode == ActuatorMode::kThrusters ? kThrusterWeights : kWheelWeights;
    MatrixXd q = MatrixXd::Zero(6, 6);
    q.diagonal() << w.attitude, w.attitude, w.attitude, w.rate, w.rate, w.rate;
    const MatrixXd r = w.control * MatrixXd::Identity(lin.b.cols(), lin.b.cols());
    const LqrResult result = lqr(lin.a, lin.b, q, r);
    ASSERT_TRUE(result.ok()) << result.care.message;
    EXPECT_LE(result.care.relative_residual, 1e-9);
    RecordProperty(std::string("care_residual ") + c.name, test::sci(result.care.relative_residual));
    EXPECT_LT(result.max_real_part, 0.0);
    // Stable Hamiltonian eigenvalues = eig(A − BK), two independent computations (sorted).
    auto key = [](const std::complex<double>& z) { return std::make_pair(z.real(), z.imag()); };
    std::vector<std::complex<double>> h(result.care.closed_loop_eigenvalues.data(),
                                        result.care.closed_loop_eigenvalues.data() + 6);
    std::vector<std::complex<double>> e(result.closed_loop_eigenvalues.data(), result.closed_loop_eigenvalues.data() + 6);
    std::sort(h.begin(), h.end(), [&](auto x, auto y) { return key(x) < key(y); });
    std::sort(e.begin(), e.end(), [&](auto x, auto y) { return key(x) < key(y); });
    for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(h[i] - e[i]), 1e-9) << i;
    // Independent solution: Kleinman from a stabilising PD gain u = −[2kp·J, kd·J] x (thrusters)
    // or its wheel equivalent through W^a+ (both stable for these rates; asserted).
    const Eigen::MatrixXd bp = lin.b.bottomRows<3>();
    const Eigen::MatrixXd bp_pinv = bp.completeOrthogonalDecomposition().pseudoInverse();  // m×3
    MatrixXd k0(lin.b.cols(), 6);
    k0 << bp_pinv * (2.0 * 0.5), bp_pinv * 2.0;  // B'K₀ = [1·I, 2·I]: ω_n = 0.7, ζ = 1.4 per axis
    const MatrixXd acl0 = lin.a - lin.b * k0;
    ASSERT_LT(Eigen::EigenSolver<MatrixXd>(acl0).eigenvalues().real().maxCoeff(), 0.0);
    const MatrixXd pk = kleinman(lin.a, lin.b, q, r, k0);
    // Both converge to the unique stabilising P; P spans 1e1–1e4 here: 1e-9 relative.
    EXPECT_LT((result.care.p - pk).norm(), 1e-9 * pk.norm());
  }
}

TEST(Lqr, DefaultPolesThrustersFasterThanWheels) {
  // At rest the axes decouple into double integrators: the poles are the closed forms quoted in
  // vehicle/controller.hpp, and the slowest thruster pole is ~3.7× faster than the slowest wheel pole.
  const ControlPlantModel model;
  const AttitudeRegulator thrusters(model, ActuatorMode::kThrusters, kThrusterWeights);
  const AttitudeRegulator wheels(model, ActuatorMode::kWheels, kWheelWeights);
  const double slow_t = thrusters.closed_loop_eigenvalues().real().maxCoeff();
  const double slow_w = wheels.closed_loop_eigenvalues().real().maxCoeff();
  // Per axis x = [δq, Δω], δq̇ = Δω/2, Δω̇ = u/J: the LQR closed loop is s² + 2ζω_n s + ω_n² with
  // ω_n = (q_att/(4 r J²))^¼ and 2ζω_n = √(2ω_n² + q_rate/(r J²)). Its slower root, over the
  // axes J = 18.5 (x, y) and 12 kg·m² (z). The eigen-solver and the CARE (residual ≤ 1e-13) agree
  // with it to round-off: 1e-9 rad/s.
  const auto slowest_pole = [](const LqrWeights& w) {
    double slowest = -std::numeric_limits<double>::infinity();
    for (double j : {18.5, 12.0}) {
      const double wn = std::pow(w.attitude / (4.0 * w.control * j * j), 0.25);
      const double zw = 0.5 * std::sqrt(2.0 * wn * wn + w.rate / (w.control * j * j));
      slowest = std::max(slowest, zw < wn ? -zw : -zw + std::sqrt(zw * zw - wn * wn));
    }
    return slowest;
  };
  EXPECT_NEAR(slow_t, slowest_pole(kThrusterWeights), 1e-9);
  EXPECT_NEAR(slow_w, slowest_pole(kWheelWeights), 1e-9);
  EXPECT_LT(slow_t, 3.0 * slow_w);
  for (int i = 0; i < 6; ++i) RecordProperty("thruster_pole_" + test::sci(i),
                                             test::sci(thrusters.closed_loop_eigenvalues()(i).real()) + "+" +
                                                 test::sci(thrusters.closed_loop_eigenvalues()(i).imag()) + "i");
}

TEST(Lqr, LinearClosedLoopNullsASmallErrorWithTheOptimalCost) {
  // GIVEN a 5° error and 0.1°/s rate on the linear plant, WHEN u = −Kx is simulated (RK4, 1 ms),
  // THEN the state decays by > 1e3 and the accumulated cost ∫xᵀQx + uᵀRu equals x₀ᵀPx₀ (LQR identity).
  for (const ActuatorMode mode : {ActuatorMode::kThrusters, ActuatorMode::kWheels}) {
    const ControlPlantModel model;
    LinearizationPoint point;
    point.w_body_rad_s = Vec3(0.01, -0.02, 0.015);
    point.w_wheels_rad_s = WheelVector::Constant(3, 20.0);
    const LqrWeights w = mode == ActuatorMode::kThrusters ? kThrusterWeights : kWheelWeights;
    const AttitudeRegulator reg(model, mode, w, point);
    const AttitudeLinearModel& lin = reg.linear_model();
    const MatrixXd k = reg.gain();
    const MatrixXd acl = lin.a - lin.b * k;
    Eigen::VectorXd q_diag(6);
    q_diag << w.attitude, w.attitude, w.attitude, w.rate, w.rate, w.rate;
    Eigen::VectorXd x(6);
    x << Eigen::Vector3d(1.0, -2.0, 0.5).normalized() * std::sin(2.5 * 3.14159265358979323846 / 180.0),
        Eigen::Vector3d(0.1, 0.0, -0.1) * 3.14159265358979323846 / 180.0;
    const Eigen::VectorXd x0 = x;
    auto cost_rate = [&](const Eigen::VectorXd& s) {
      const Eigen::VectorXd u = -k * s;
      return s.dot(q_diag.asDiagonal() * s) + w.control * u.squaredNorm();
    };
    const double dt = 1e-3;
    const double t_end = mode == ActuatorMode::kThrusters ? 80.0 : 250.0;  // ≥ 20 slowest time constants
    double cost = 0.0;
    for (int i = 0; i < static_cast<int>(t_end / dt); ++i) {
      // RK4 on the augmented system [x; J].
      const Eigen::VectorXd k1 = acl * x;
      const double c1 = cost_rate(x);
      const Eigen::VectorXd x2 = x + 0.5 * dt * k1;
      const Eigen::VectorXd k2 = acl * x2;
      const double c2 = cost_rate(x2);
      const Eigen::VectorXd x3 = x + 0.5 * dt * k2;
      const Eigen::VectorXd k3 = acl * x3;
      const double c3 = cost_rate(x3);
      const Eigen::VectorXd x4 = x + dt * k3;
      const Eigen::VectorXd k4 = acl * x4;
      const double c4 = cost_rate(x4);
      x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      cost += dt / 6.0 * (c1 + 2 * c2 + 2 * c3 + c4);
    }
    // Rebuild P from the CARE for the identity (the regulator keeps only K).
    MatrixXd q = q_diag.asDiagonal();
    const CareResult care = solve_care(lin.a, lin.b, q, w.control * MatrixXd::Identity(lin.b.cols(), lin.b.cols()));
    ASSERT_TRUE(care.ok());
    EXPECT_LT(x.norm(), 1e-3 * x0.norm());
    // RK4 at 1 ms on poles ≤ 0.5 s⁻¹: truncation ~1e-13; the tail beyond t_end < e⁻²⁰ of J.
    EXPECT_NEAR(cost, x0.dot(care.p * x0), 1e-8 * cost);
  }
}

TEST(Care, ImaginaryAxisEigenvaluesAreAnError) {
  // Undamped oscillator, no input: H has ±i, (A, B) not stabilisable.
  MatrixXd a(2, 2);
  a << 0, 1, -1, 0;
  const CareResult result = solve_care(a, MatrixXd::Zero(2, 1), MatrixXd::Identity(2, 2), m1(1.0));
  EXPECT_EQ(result.status, CareStatus::kImaginaryAxisEigenvalues);
  EXPECT_FALSE(result.message.empty());
  // Integrator with no state weight: (A, Q) not detectable at s = 0.
  EXPECT_EQ(solve_care(m1(0.0), m1(1.0), m1(0.0), m1(1.0)).status, CareStatus::kImaginaryAxisEigenvalues);
}

TEST(Care, NoStabilisingSolutionIsAnError) {
  // Unstable mode without input: H eigenvalues ±1, but the stable subspace has U11 = 0.
  const CareResult result = solve_care(m1(1.0), m1(0.0), m1(1.0), m1(1.0));
  EXPECT_EQ(result.status, CareStatus::kSingularU11);
  EXPECT_FALSE(result.ok());
}

TEST(Care, InvalidArgumentsThrow) {
  EXPECT_THROW(solve_care(MatrixXd::Zero(2, 3), m1(1.0), m1(1.0), m1(1.0)), std::invalid_argument);
  EXPECT_THROW(solve_care(m1(0.0), m1(1.0), m1(1.0), m1(0.0)), std::invalid_argument);   // R not PD
  EXPECT_THROW(solve_care(m1(0.0), m1(1.0), m1(-1.0), m1(1.0)), std::invalid_argument);  // Q not PSD
  MatrixXd q(2, 2);
  q << 1, 2, 0, 1;
  EXPECT_THROW(solve_care(MatrixXd::Zero(2, 2), MatrixXd::Identity(2, 2), q, MatrixXd::Identity(2, 2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vehicle
