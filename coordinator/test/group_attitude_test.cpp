// Converse and average attitudes, Santos, §VII (with the docs/REFERENCES.md erratum).
#include <gtest/gtest.h>

#include <cstring>

#include "coordinator/group_attitude.hpp"
#include "coordinator/relative_attitude.hpp"
#include "coordinator/test/formation_fixture.hpp"

namespace formsim::coordinator {
namespace {

using test::random_quaternion;
using vehicle::angle_between;
using vehicle::Rng;

bool same_bits(const Quaternion& a, const Quaternion& b) {
  return std::memcmp(a.coeffs().data(), b.coeffs().data(), 4 * sizeof(double)) == 0;
}

TEST(ConverseAttitude, EquidistantAtHalfTheSeparation) {
  // GIVEN random q̄2, q̄3, THEN q̄_con1 is θ/2 from each (θ their separation), and equals the geodesic
  // midpoint computed independently by vehicle::slerp.
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Quaternion q2 = random_quaternion(rng);
    const Quaternion q3 = random_quaternion(rng);
    const Quaternion con = converse_attitude(q2, q3);
    const double theta = angle_between(q2, q3);
    // 1e-12 rad: a handful of rounded products and atan2/sin/cos (≤ 1e-15 each) — margin for
    // angle_between's cancellation near θ = π.
    EXPECT_NEAR(angle_between(con, q2), 0.5 * theta, 1e-12);
    EXPECT_NEAR(angle_between(con, q3), 0.5 * theta, 1e-12);
    EXPECT_LT(angle_between(con, vehicle::slerp(q2, q3, 0.5)), 1e-12);
    EXPECT_GE(con.scalar(), 0.0);
    // Two inputs: the normalised sign-aligned sum is the same midpoint.
    EXPECT_LT(angle_between(con, average_attitude({q2, q3})), 1e-12);
  }
}

TEST(ConverseAttitude, SeedFormationPrintedForReference) {
  const auto q = test::seed_attitudes();
  const Quaternion con1 = converse_attitude(q[1], q[2]);
  EXPECT_NEAR(angle_between(con1, q[1]), angle_between(con1, q[2]), 1e-12);
  std::printf("[ figure ] seed q_con1 = [%.4f %.4f %.4f %.4f], %.3f deg from q2 and q3 (q2-q3 %.3f deg)\n", con1[0],
              con1[1], con1[2], con1[3], test::deg(angle_between(con1, q[1])), test::deg(angle_between(q[1], q[2])));
}

TEST(AverageAttitude, InvariantToTheSignOfAnyInput) {
  // GIVEN 5 attitudes within ~60° of each other, THEN flipping the sign of any subset of inputs
  // leaves the average bit-identical.
  Rng rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const Quaternion base = random_quaternion(rng);
    std::vector<Quaternion> q;
    for (int i = 0; i < 5; ++i) {
      q.push_back(vehicle::compose(vehicle::from_rotation_vector(0.6 * test::random_unit(rng) * rng.uniform()), base));
    }
    const Quaternion ref = average_attitude(q);
    for (unsigned mask = 1; mask < 32; ++mask) {
      std::vector<Quaternion> flipped = q;
      for (int i = 0; i < 5; ++i) {
        if (mask & (1u << i)) flipped[static_cast<std::size_t>(i)] = flipped[static_cast<std::size_t>(i)].negated();
      }
      EXPECT_TRUE(same_bits(average_attitude(flipped), ref)) << "mask " << mask;
    }
  }
}

TEST(AverageAttitude, EquivariantUnderACommonRotation) {
  // Independent property of the chordal mean: right-multiplying every input by r̄ (an orthogonal map
  // of R⁴) right-multiplies the average by r̄. Also: it lies within the spread of the inputs.
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Quaternion base = random_quaternion(rng);
    const Quaternion r = random_quaternion(rng);
    std::vector<Quaternion> q;
    std::vector<Quaternion> qr;
    for (int i = 0; i < 4; ++i) {
      q.push_back(vehicle::compose(vehicle::from_rotation_vector(0.5 * test::random_unit(rng) * rng.uniform()), base));
      qr.push_back(vehicle::compose(q.back(), r));
    }
    const Quaternion avg = average_attitude(q);
    EXPECT_LT(angle_between(average_attitude(qr), vehicle::compose(avg, r)), 1e-12);  // round-off
    for (const Quaternion& x : q) EXPECT_LE(angle_between(avg, x), max_pairwise_separation(q) + 1e-12);
  }
}

TEST(AverageAttitude, EdgeCases) {
  EXPECT_TRUE(same_bits(average_attitude({}), Quaternion::identity()));
  const Quaternion q = Quaternion(0.1, -0.2, 0.3, -0.9).normalized();
  EXPECT_LT(angle_between(average_attitude({q}), q), 1e-15);
  EXPECT_GE(average_attitude({q}).scalar(), 0.0);
  EXPECT_EQ(max_pairwise_separation({q}), 0.0);
  const Quaternion a = vehicle::from_axis_angle(Vec3::UnitZ(), 0.3);
  const Quaternion b = vehicle::from_axis_angle(Vec3::UnitZ(), -0.2);
  EXPECT_NEAR(max_pairwise_separation({a, b, Quaternion::identity()}), 0.5, 1e-15);
}

}  // namespace
}  // namespace formsim::coordinator
