// Convention tests for vehicle/attitude.hpp against independent constructions: the elementary
// rotation matrices, the product rule A(p⊗q) = A(p)A(q), the kinematics q̇ = ½Ω(ω)q by finite
// differences, and the physical statement that inertially fixed vectors seen from a body turning
// at ω change as ḃ = −ω × b.
#include "vehicle/attitude.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/random.hpp"

namespace formsim::vehicle {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Products of a few unit-norm doubles: round-off is a few ulp, 1e-14 leaves a margin of ~50.
constexpr double kRoundOff = 1e-14;

Quaternion random_quaternion(Rng& rng) {
  return Quaternion(rng.gaussian(), rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized();
}

Vec3 random_vector(Rng& rng, double scale) {
  return scale * Vec3(rng.gaussian(), rng.gaussian(), rng.gaussian());
}

TEST(Attitude, FrameRotationAboutZMatchesElementaryMatrix) {
  // GIVEN a frame rotated by θ about z, WHEN we express inertial x in it, THEN x_body = [cos θ, −sin θ, 0].
  const double theta = 0.7;
  const Mat3 a = attitude_matrix(from_axis_angle(Vec3::UnitZ(), theta));
  Mat3 r3;
  r3 << std::cos(theta), std::sin(theta), 0, -std::sin(theta), std::cos(theta), 0, 0, 0, 1;
  EXPECT_LT((a - r3).norm(), kRoundOff);
}

TEST(Attitude, ProductRuleMatchesMatrixProduct) {
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Quaternion p = random_quaternion(rng);
    const Quaternion q = random_quaternion(rng);
    const Mat3 lhs = attitude_matrix(compose(p, q));
    const Mat3 rhs = attitude_matrix(p) * attitude_matrix(q);
    ASSERT_LT((lhs - rhs).norm(), kRoundOff) << "sample " << i;
  }
}

TEST(Attitude, AttitudeMatrixIsProperOrthogonal) {
  Rng rng(2);
  for (int i = 0; i < 200; ++i) {
    const Mat3 a = attitude_matrix(random_quaternion(rng));
    ASSERT_LT((a * a.transpose() - Mat3::Identity()).norm(), kRoundOff);
    ASSERT_NEAR(a.determinant(), 1.0, kRoundOff);
  }
}

TEST(Attitude, InverseUndoesComposition) {
  Rng rng(3);
  const Quaternion q = random_quaternion(rng);
  const Quaternion e = compose(q, inverse(q));
  EXPECT_LT((e.coeffs() - Quaternion::identity().coeffs()).norm(), kRoundOff);
}

TEST(Attitude, MatrixRoundTripIncludingHalfTurns) {
  Rng rng(4);
  for (int i = 0; i < 1000; ++i) {
    Quaternion q = random_quaternion(rng);
    if (i % 4 == 0) q = Quaternion(Vec3(q.vec().normalized()), 1e-9).normalized();  // near 180°
    const Quaternion back = quaternion_from_matrix(attitude_matrix(q));
    // Same attitude up to sign; Shepperd's pivoting keeps the error at round-off level.
    ASSERT_LT(angle_between(back, q), 1e-7) << "sample " << i;
    ASSERT_LT((attitude_matrix(back) - attitude_matrix(q)).norm(), 1e-14);
  }
}

TEST(Attitude, OmegaAndXiGiveTheSameKinematics) {
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const Quaternion q = random_quaternion(rng);
    const Vec3 w = random_vector(rng, 0.3);
    const Vec4 via_omega = 0.5 * omega_matrix(w) * q.coeffs();
    const Vec4 via_xi = 0.5 * xi_matrix(q) * w;
    ASSERT_LT((via_omega - via_xi).norm(), kRoundOff);
  }
}

TEST(Attitude, PropagationMatchesKinematicsByFiniteDifference) {
  Rng rng(6);
  const double h = 1e-6;
  for (int i = 0; i < 50; ++i) {
    const Quaternion q = random_quaternion(rng);
    const Vec3 w = random_vector(rng, 0.5);
    // Central difference: truncation O(h² |ω|³) ≈ 1e-13, round-off O(ε/h) ≈ 1e-10.
    const Vec4 fd = (propagate(q, w, h).coeffs() - propagate(q, w, -h).coeffs()) / (2.0 * h);
    const Vec4 exact = 0.5 * omega_matrix(w) * q.coeffs();
    ASSERT_LT((fd - exact).norm(), 1e-9);
  }
}

TEST(Attitude, InertialVectorsSeenFromTurningBodyObeyTransportTheorem) {
  // A fixed inertial r has body components b = A r; for body rate ω, ḃ = −ω × b.
  Rng rng(7);
  const double h = 1e-6;
  const Quaternion q = random_quaternion(rng);
  const Vec3 w(0.1, -0.2, 0.3);
  const Vec3 r = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 b = attitude_matrix(q) * r;
  const Vec3 bdot = (attitude_matrix(propagate(q, w, h)) * r - attitude_matrix(propagate(q, w, -h)) * r) / (2 * h);
  EXPECT_LT((bdot + w.cross(b)).norm(), 1e-9);  // same finite-difference budget as above
}

TEST(Attitude, PropagationIsExactForConstantRate) {
  // exp(½Ω(ω)T) applied in 100 steps equals one step of length T and equals δq(ωT) ⊗ q.
  Rng rng(8);
  const Quaternion q0 = random_quaternion(rng);
  const Vec3 w(0.35, -0.087, 0.02);
  const double dt = 0.1;
  Quaternion q = q0;
  for (int k = 0; k < 100; ++k) q = propagate(q, w, dt);
  const Quaternion one_step = propagate(q0, w, 100 * dt);
  const Quaternion rotated = compose(from_rotation_vector(w * 100 * dt), q0);
  // 100 multiplications by an orthogonal matrix: error grows ~ sqrt(100)·ε per component.
  EXPECT_LT((q.coeffs() - one_step.coeffs()).norm(), 1e-13);
  EXPECT_LT((one_step.coeffs() - rotated.coeffs()).norm(), kRoundOff);
  EXPECT_NEAR(q.norm(), 1.0, 1e-14);
}

TEST(Attitude, SmallAngleQuaternionAgreesWithExactToThirdOrder) {
  // δq̄(a) = [a/2, 1]/‖·‖ differs from the exact rotation by O(|a|³).
  for (double mag : {1e-2, 1e-3, 1e-4}) {
    const Vec3 a = mag * Vec3(0.6, -0.48, 0.64);
    const double err = angle_between(small_angle_quaternion(a), from_rotation_vector(a));
    EXPECT_LT(err, mag * mag * mag) << mag;
  }
}

TEST(Attitude, RotationVectorRoundTrip) {
  Rng rng(9);
  for (int i = 0; i < 200; ++i) {
    const Vec3 a = random_vector(rng, 1.0);
    if (a.norm() >= kPi) continue;  // the inverse returns the shortest rotation
    EXPECT_LT((rotation_vector(from_rotation_vector(a)) - a).norm(), 1e-13);
  }
  EXPECT_LT((rotation_vector(from_rotation_vector(Vec3(1e-12, 0, 0))) - Vec3(1e-12, 0, 0)).norm(), 1e-27);
}

TEST(Attitude, AngleBetweenIgnoresSign) {
  const Quaternion p = from_axis_angle(Vec3(1, 2, 3), 0.4);
  const Quaternion q = from_axis_angle(Vec3(1, 2, 3), 0.1);
  EXPECT_NEAR(angle_between(p, q), 0.3, kRoundOff);
  EXPECT_NEAR(angle_between(p, q.negated()), 0.3, kRoundOff);
}

TEST(Attitude, SlerpHalfWayIsEquidistant) {
  Rng rng(10);
  for (int i = 0; i < 100; ++i) {
    const Quaternion p = random_quaternion(rng);
    const Quaternion q = random_quaternion(rng);
    const Quaternion mid = slerp(p, q, 0.5);
    const double total = angle_between(p, q);
    ASSERT_NEAR(angle_between(p, mid), 0.5 * total, 1e-12);
    ASSERT_NEAR(angle_between(mid, q), 0.5 * total, 1e-12);
  }
}

TEST(Attitude, RotationBetweenVectorsIsExact) {
  // Pillet, §4.1: p1 (its Sun vector, as printed in §4.1) onto p2. The thesis's own quaternion
  // misses p2 by ~0.02 (it says so); the exact construction hits it to machine precision.
  const Vec3 p1 = Vec3(-0.17482, -0.86934, 0.46226).normalized();
  const Vec3 p2 = Vec3(-0.86934, -0.17482, 0.46226).normalized();
  const Quaternion q = rotation_between(p1, p2);
  EXPECT_LT((attitude_matrix(q) * p1 - p2).norm(), kRoundOff);
  // The angle printed by the thesis, α = 58.826°, to its 3 decimals.
  EXPECT_NEAR(angle_between(q, Quaternion::identity()) * 180.0 / kPi, 58.826, 5e-4);

  Rng rng(11);
  for (int i = 0; i < 500; ++i) {
    const Vec3 u = random_vector(rng, 1.0).normalized();
    Vec3 v = random_vector(rng, 1.0).normalized();
    if (i % 50 == 0) v = -u;  // antiparallel
    if (i % 50 == 1) v = u;   // parallel
    ASSERT_LT((attitude_matrix(rotation_between(u, v)) * u - v).norm(), 1e-14) << i;
  }
}

TEST(Attitude, Euler321RoundTripAndElementaryOrder) {
  const Quaternion q = quaternion_from_euler321(0.1, -0.2, 0.3);
  const Vec3 rpy = euler321_from_quaternion(q);
  EXPECT_NEAR(rpy[0], 0.1, kRoundOff);
  EXPECT_NEAR(rpy[1], -0.2, kRoundOff);
  EXPECT_NEAR(rpy[2], 0.3, kRoundOff);
  // Pure yaw is a rotation about z.
  EXPECT_LT((attitude_matrix(quaternion_from_euler321(0, 0, 0.3)) -
             attitude_matrix(from_axis_angle(Vec3::UnitZ(), 0.3))).norm(), kRoundOff);
}

TEST(Random, SameSeedSameBitsAndStreamsDiffer) {
  Rng a(42);
  Rng b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
  Rng s1 = Rng::for_stream(7, 1, NoiseStream::kGyro);
  Rng s2 = Rng::for_stream(7, 2, NoiseStream::kGyro);
  Rng s3 = Rng::for_stream(7, 1, NoiseStream::kStarTracker);
  const auto x1 = s1.next_u64();
  EXPECT_NE(x1, s2.next_u64());
  EXPECT_NE(x1, s3.next_u64());
}

TEST(Random, GaussianMomentsWithinSamplingBounds) {
  // n = 10⁶ samples: the sample mean has σ = 1e-3 and the sample variance σ ≈ √(2/n) = 1.4e-3;
  // 5σ bounds fail by chance with probability < 1e-6.
  Rng rng(2024);
  const int n = 1000000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.gaussian();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_LT(std::abs(mean), 5e-3);
  EXPECT_LT(std::abs(var - 1.0), 7e-3);
  // Fourth moment of N(0,1) is 3; its estimator has σ = √(96/n) ≈ 0.0098.
  EXPECT_LT(std::abs(sum4 / n - 3.0), 0.05);
}

}  // namespace
}  // namespace formsim::vehicle
