// FAMD, Santos, eq. 66–81, on noise-free data from known random attitudes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coordinator/relative_attitude.hpp"
#include "coordinator/test/formation_fixture.hpp"

namespace formsim::coordinator {
namespace {

using test::random_quaternion;
using test::random_unit;
using vehicle::attitude_matrix;
using vehicle::Rng;

// A well-posed problem from a known A: B ≥ 0.05 and |ρ| ≤ 0.99, so that round-off is amplified by at
// most 1/B · 1/√(1−ρ²) ≈ 140 (ill-posed draws are drawn again, not skipped).
struct Drawn {
  Mat3 a;
  FamdProblem p;
};

Drawn draw_well_posed(Rng& rng) {
  for (int draw = 0;; ++draw) {
    Drawn x;
    x.a = attitude_matrix(random_quaternion(rng));
    x.p.v1 = random_unit(rng);
    x.p.v2 = random_unit(rng);
    x.p.s = random_unit(rng);
    x.p.w1 = x.a * x.p.v1;
    x.p.d = x.p.s.dot(x.a * x.p.v2);
    const FamdSolution f = famd(x.p);
    // The data come from A, so a solution exists: FAMD may not refuse it (only the conditioning
    // picks which draws the callers use).
    if (f.status != FamdStatus::kOk) ADD_FAILURE() << "consistent data refused (status " << static_cast<int>(f.status) << ")";
    if (f.conditioning >= 0.05 && std::abs(f.rho) <= 0.99) return x;
    if (draw == 1000) {  // 1000 ill-conditioned draws in a row is a bug, not bad luck
      ADD_FAILURE() << "no well-posed draw in 1000";
      return x;
    }
  }
}

TEST(Famd, BothBranchesSolveEq66And67AndOneIsTheTruth) {
  // GIVEN 2000 random attitudes and vectors, WHEN FAMD runs on w1 = A v1, d = sᵀ A v2,
  // THEN both arccos branches satisfy eq. 66–67 and exactly one of them is A.
  Rng rng(20240601);
  int truth_branch[2] = {0, 0};
  double worst_fit = 0.0;
  double worst_truth = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Drawn x = draw_well_posed(rng);
    const FamdSolution f = famd(x.p);
    ASSERT_EQ(f.status, FamdStatus::kOk);
    for (int k = 0; k < 2; ++k) {
      worst_fit = std::max(worst_fit, (f.a[k] * x.p.v1 - x.p.w1).norm());
      worst_fit = std::max(worst_fit, std::abs(x.p.s.dot(f.a[k] * x.p.v2) - x.p.d));
      // Proper orthogonal to round-off.
      EXPECT_LT((f.a[k] * f.a[k].transpose() - Mat3::Identity()).norm(), 1e-14);
      EXPECT_NEAR(f.a[k].determinant(), 1.0, 1e-14);
    }
    const double e0 = (f.a[0] - x.a).norm();
    const double e1 = (f.a[1] - x.a).norm();
    const int truth = e0 < e1 ? 0 : 1;
    ++truth_branch[truth];
    worst_truth = std::max(worst_truth, std::min(e0, e1));
    // The other branch is a genuinely different attitude (the mirror solution).
    EXPECT_GT(std::max(e0, e1), 1e-6);
    // Eq. 81 cannot tell them apart: the residuals are both round-off.
    EXPECT_LT(std::max(f.residual[0], f.residual[1]), 1e-14);
    EXPECT_EQ(f.preferred, 0);  // documented tie rule
    // One extra pair (a vector not along v1) picks the truth.
    Vec3 v3 = random_unit(rng);
    while (v3.cross(x.p.v1).norm() < 0.1) v3 = random_unit(rng);
    EXPECT_EQ(famd_select(f, v3, x.a * v3), truth);
  }
  // 1e-12: round-off (1e-16) times the amplification bound of draw_well_posed (≈ 140), with margin.
  EXPECT_LT(worst_fit, 1e-12);
  EXPECT_LT(worst_truth, 1e-12);
  // Both branches occur: neither is "the" solution.
  EXPECT_GT(truth_branch[0], 500);
  EXPECT_GT(truth_branch[1], 500);
  std::printf("[ figure ] FAMD: worst eq.66/67 residual %.2e, worst |A - A_true| %.2e, truth on branch +: %d, -: %d\n",
              worst_fit, worst_truth, truth_branch[0], truth_branch[1]);
}

TEST(Famd, SpecialCaseW1EqualsV1) {
  // GIVEN A a rotation about v1 (so w1 = v1), THEN A0 = I exactly and FAMD recovers A.
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 v1 = random_unit(rng);
    const Mat3 a = attitude_matrix(vehicle::from_axis_angle(v1, 6.0 * rng.uniform() - 3.0));
    EXPECT_EQ(famd_initial_matrix(v1, v1), Mat3::Identity());
    FamdProblem p;
    p.v1 = v1;
    p.w1 = v1;
    FamdSolution f;
    int draws = 0;
    do {  // well posed as in draw_well_posed; consistent data (from A) may not be refused
      p.v2 = random_unit(rng);
      p.s = random_unit(rng);
      p.d = p.s.dot(a * p.v2);
      f = famd(p);
      ASSERT_EQ(f.status, FamdStatus::kOk);
      ASSERT_LT(++draws, 1000);
    } while (!(f.conditioning >= 0.05 && std::abs(f.rho) <= 0.99));
    Vec3 v3 = v1.unitOrthogonal();
    const int k = famd_select(f, v3, a * v3);
    // 1e-12: round-off times at most 1/B · 1/√(1−ρ²) ≈ 140 for these draws; see the first test.
    EXPECT_LT((f.a[k] - a).norm(), 1e-12);
    EXPECT_LT((f.a[k] * v1 - v1).norm(), 1e-15);
  }
}

TEST(Famd, SpecialCaseW1EqualsMinusV1) {
  // GIVEN A that maps v1 to −v1, THEN A0 is a half turn about an axis ⟂ v1 and FAMD recovers A.
  Rng rng(8);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 v1 = random_unit(rng);
    const Vec3 n = v1.unitOrthogonal();
    const Mat3 a = attitude_matrix(vehicle::from_axis_angle(v1, 6.0 * rng.uniform() - 3.0)) *
                   attitude_matrix(vehicle::from_axis_angle(n, 3.14159265358979323846));
    const Vec3 w1 = -v1;  // exactly
    const Mat3 a0 = famd_initial_matrix(w1, v1);
    EXPECT_LT((a0 * v1 - w1).norm(), 1e-15);  // eq. 70: A0 v1 = w1, to round-off
    // Frobenius norm over nine entries, each a rounded 3-term dot product (a few ulp): ≤ 4e-15.
    EXPECT_LT((a0 * a0.transpose() - Mat3::Identity()).norm(), 4e-15);
    EXPECT_NEAR(a0.determinant(), 1.0, 1e-15);
    EXPECT_NEAR(std::abs((a0.trace() - 1.0) / 2.0), 1.0, 1e-15);  // rotation angle π: trace = −1
    FamdProblem p;
    p.v1 = v1;
    p.w1 = w1;
    FamdSolution f;
    int draws = 0;
    do {  // well posed as in draw_well_posed; consistent data (from A) may not be refused
      p.v2 = random_unit(rng);
      p.s = random_unit(rng);
      p.d = p.s.dot(a * p.v2);
      f = famd(p);
      ASSERT_EQ(f.status, FamdStatus::kOk);
      ASSERT_LT(++draws, 1000);
    } while (!(f.conditioning >= 0.05 && std::abs(f.rho) <= 0.99));
    const Vec3 v3 = n.cross(v1);
    const int k = famd_select(f, v3, a * v3);
    EXPECT_LT((f.a[k] - a).norm(), 1e-12);  // as above
  }
}

TEST(Famd, InitialMatrixStaysAccurateNearAntiparallel) {
  // w1 = −v1 tilted by 1e-9 rad: the direct eq. 73 divides by 1 + w1·v1 ≈ 5e-19; our split form does not.
  Rng rng(9);
  double worst_direct = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 v1 = random_unit(rng);
    const Vec3 w1 = (-v1 + 1e-9 * v1.unitOrthogonal()).normalized();
    const Mat3 a0 = famd_initial_matrix(w1, v1);
    EXPECT_LT((a0 * v1 - w1).norm(), 1e-15);
    EXPECT_LT((a0 * a0.transpose() - Mat3::Identity()).norm(), 4e-15);  // as above
    // The unsplit eq. 73 on the same vectors loses about half the digits (error ~ ulp / 1e-9 rad).
    const Mat3 k = vehicle::skew(w1.cross(v1));
    const Mat3 direct = Mat3::Identity() - k + k * k / (1.0 + w1.dot(v1));
    worst_direct = std::max(worst_direct, (direct * v1 - w1).norm());
  }
  EXPECT_GT(worst_direct, 1e-9);
}

TEST(Famd, PrintedEq73MapsW1ToV1Erratum) {
  // The seed's eq. 73 as printed, I + [(w1×v1)×] + [(w1×v1)×]²/(1 + w1·v1), maps w1 onto v1,
  // not v1 onto w1 as eq. 70 requires; the passive form used here does the latter.
  Rng rng(10);
  const Vec3 v1 = random_unit(rng);
  const Vec3 w1 = random_unit(rng);
  const Mat3 k = vehicle::skew(w1.cross(v1));
  const Mat3 printed = Mat3::Identity() + k + k * k / (1.0 + w1.dot(v1));
  EXPECT_LT((printed * w1 - v1).norm(), 1e-14);
  EXPECT_GT((printed * v1 - w1).norm(), 1e-3);
  EXPECT_LT((famd_initial_matrix(w1, v1) * v1 - w1).norm(), 1e-14);
}

TEST(Famd, RotationIsPassiveAttitudeMatrix) {
  // R(n, θ) used with eq. 78 is A(q̄(n, θ)) of vehicle/attitude.hpp.
  Rng rng(11);
  for (int i = 0; i < 50; ++i) {
    const Vec3 n = random_unit(rng);
    const double theta = 6.0 * rng.uniform() - 3.0;
    EXPECT_LT((famd_rotation(n, theta) - attitude_matrix(vehicle::from_axis_angle(n, theta))).norm(), 1e-15);
  }
}

TEST(Famd, ExistenceConditionRejectsInconsistentData) {
  // GIVEN a consistent problem, the achievable arc lengths are c ± B with c = (s·w1)(w1·w3):
  // d inside passes, d outside (eq. 79 violated) is rejected with no attitude returned.
  Rng rng(12);
  int rejected = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Drawn x = draw_well_posed(rng);
    const FamdSolution ok = famd(x.p);
    ASSERT_EQ(ok.status, FamdStatus::kOk);
    const double centre = x.p.d + ok.rho * ok.conditioning;  // x = c − d  ⇒  c = d + ρB
    for (double f : {1.01, -1.01}) {
      FamdProblem bad = x.p;
      bad.d = centre + f * ok.conditioning;
      if (std::abs(bad.d) > 1.0) continue;  // not an arc length
      const FamdSolution r = famd(bad);
      EXPECT_EQ(r.status, FamdStatus::kNoSolution);
      EXPECT_GT(std::abs(r.rho), 1.0);
      ++rejected;
    }
    for (double f : {0.99, -0.99}) {
      FamdProblem good = x.p;
      good.d = centre + f * ok.conditioning;
      if (std::abs(good.d) > 1.0) continue;
      EXPECT_EQ(famd(good).status, FamdStatus::kOk);
    }
  }
  EXPECT_GT(rejected, 300);
}

TEST(Famd, DegenerateAndInvalidInputs) {
  FamdProblem p;
  p.w1 = Vec3::UnitZ();
  p.v1 = Vec3::UnitX();
  p.s = Vec3::UnitZ();  // s ∥ w1: the arc length does not depend on θ
  p.v2 = Vec3::UnitY();
  p.d = 0.0;
  EXPECT_EQ(famd(p).status, FamdStatus::kDegenerate);
  p.s = Vec3::UnitX();
  p.v2 = Vec3(std::nan(""), 0.0, 0.0);
  EXPECT_EQ(famd(p).status, FamdStatus::kInvalidInput);
  p.v2 = Vec3::UnitY();
  p.d = 1.5;
  EXPECT_EQ(famd(p).status, FamdStatus::kInvalidInput);
}

}  // namespace
}  // namespace formsim::coordinator
