// TRIAD (Santos, eq. 82–84) against the matrix that generated noise-free vector pairs, its exact
// first-vector property, and agreement with the q-method.
#include "vehicle/triad.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/qmethod.hpp"
#include "vehicle/random.hpp"
#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

using test::random_quaternion;
using test::random_unit_vector;

// Products of three orthonormal 3×3 matrices built from normalised cross products: a few ulp per
// entry, amplified by 1/sin(angle) ≤ 3 for pairs ≥ 20° apart. 1e-14 keeps a margin of ~10.
constexpr double kExact = 1e-14;

TEST(Triad, NoiseFreePairsGiveTheTrueMatrix) {
  Rng rng(21);
  for (int trial = 0; trial < 1000; ++trial) {
    const Quaternion truth = random_quaternion(rng);
    const Mat3 a = attitude_matrix(truth);
    const Vec3 d1 = random_unit_vector(rng);
    Vec3 d2 = random_unit_vector(rng);
    while (d1.cross(d2).norm() < std::sin(20.0 * test::kDeg)) d2 = random_unit_vector(rng);
    // Unnormalised inputs: TRIAD must not care about lengths.
    const TriadResult result = triad(2.0 * (a * d1), 0.5 * (a * d2), 3.0 * d1, 7.0 * d2);
    ASSERT_TRUE(result.valid);
    ASSERT_LT((result.a - a).norm(), kExact) << "trial " << trial;
    ASSERT_LT((attitude_matrix(result.q) - a).norm(), kExact) << "trial " << trial;
  }
}

TEST(Triad, FirstVectorIsMatchedExactlyEvenWithInconsistentData) {
  // GIVEN a second pair with a 1° inconsistency, THEN A d1 = c1 still holds to round-off and A is a
  // proper rotation.
  Rng rng(22);
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 a = attitude_matrix(random_quaternion(rng));
    const Vec3 d1 = random_unit_vector(rng);
    const Vec3 d2 = random_unit_vector(rng);
    const Vec3 c2 = attitude_matrix(from_axis_angle(random_unit_vector(rng), 1.0 * test::kDeg)) * (a * d2);
    const TriadResult result = triad(a * d1, c2, d1, d2);
    ASSERT_TRUE(result.valid);
    ASSERT_LT((result.a * d1 - a * d1).norm(), kExact);
    ASSERT_LT((result.a * result.a.transpose() - Mat3::Identity()).norm(), kExact);
    ASSERT_NEAR(result.a.determinant(), 1.0, kExact);
  }
}

TEST(Triad, RelativeAttitudeBetweenTwoArbitraryFrames) {
  // The coordinator's use: c_i in frame C, d_i in frame D, A = A_D→C. Build two body attitudes
  // and check A = A_C A_Dᵀ, the relative attitude of C with respect to D.
  Rng rng(23);
  const Quaternion q_c = random_quaternion(rng);
  const Quaternion q_d = random_quaternion(rng);
  const Vec3 los1 = random_unit_vector(rng);  // two inertial lines of sight
  const Vec3 los2 = random_unit_vector(rng);
  const TriadResult result =
      triad(attitude_matrix(q_c) * los1, attitude_matrix(q_c) * los2, attitude_matrix(q_d) * los1,
            attitude_matrix(q_d) * los2);
  ASSERT_TRUE(result.valid);
  const Mat3 expected = attitude_matrix(q_c) * attitude_matrix(q_d).transpose();
  EXPECT_LT((result.a - expected).norm(), kExact);
  EXPECT_LT((attitude_matrix(result.q) - attitude_matrix(compose(q_c, inverse(q_d)))).norm(), kExact);
}

TEST(Triad, AgreesWithQMethodOnNoiseFreeData) {
  Rng rng(24);
  const Quaternion truth = random_quaternion(rng);
  const Mat3 a = attitude_matrix(truth);
  const Vec3 r1 = Vec3::UnitX();
  const Vec3 r2 = Vec3(0.2, 1.0, -0.3).normalized();
  const VectorObservation obs[2] = {{a * r1, r1, 1.0}, {a * r2, r2, 1.0}};
  const QMethodResult q = q_method(obs, 2);
  const TriadResult t = triad(a * r1, a * r2, r1, r2);
  ASSERT_TRUE(q.valid && t.valid);
  EXPECT_LT((attitude_matrix(q.q_body_ref) - t.a).norm(), 1e-13);  // sum of both bounds
}

TEST(Triad, ParallelOrNonFiniteInputIsInvalid) {
  EXPECT_FALSE(triad(Vec3::UnitX(), 2.0 * Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()).valid);
  EXPECT_FALSE(triad(Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitY(), -Vec3::UnitY()).valid);
  EXPECT_FALSE(triad(Vec3::Zero(), Vec3::UnitY(), Vec3::UnitX(), Vec3::UnitY()).valid);
  EXPECT_FALSE(triad(Vec3(NAN, 0, 0), Vec3::UnitY(), Vec3::UnitX(), Vec3::UnitY()).valid);
}

}  // namespace
}  // namespace formsim::vehicle
