// The small fixed-size Cholesky behind every covariance check and gain solve, against Eigen's LLT.
#include "vehicle/estimator_health.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "vehicle/random.hpp"

namespace formsim::vehicle {
namespace {

template <int N>
Eigen::Matrix<double, N, N> random_spd(Rng& rng, double scale) {
  Eigen::Matrix<double, N, N> m;
  for (int i = 0; i < N * N; ++i) m(i / N, i % N) = rng.gaussian();
  return scale * (m * m.transpose() + 0.1 * Eigen::Matrix<double, N, N>::Identity());
}

template <int N>
void check_against_eigen(std::uint64_t seed) {
  Rng rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const double scale = std::pow(10.0, -12.0 + 12.0 * rng.uniform());  // covariances from 1e-12 to 1
    const Eigen::Matrix<double, N, N> a = random_spd<N>(rng, scale);
    Eigen::Matrix<double, N, N> l;
    ASSERT_TRUE(small_cholesky<N>(a, l));
    const Eigen::Matrix<double, N, N> ref = Eigen::LLT<Eigen::Matrix<double, N, N>>(a).matrixL();
    // Same algorithm up to operation order: a few ulp of √scale per entry, amplified by the
    // condition number (≤ ~1e3 here).
    ASSERT_LT((l - ref).cwiseAbs().maxCoeff(), 1e-12 * std::sqrt(scale));
    Eigen::Matrix<double, N, 2> b;
    for (int i = 0; i < 2 * N; ++i) b(i % N, i / N) = rng.gaussian();
    Eigen::Matrix<double, N, 2> x = b;
    small_cholesky_solve<N, 2>(l, x);
    // Backward-stable solve: residual ≈ ε·cond·|b| ≈ 1e-16 · 1e3 · 3, whatever the scale.
    ASSERT_LT((a * x - b).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(SmallCholesky, AgreesWithEigenLlt) {
  check_against_eigen<3>(1);
  check_against_eigen<4>(2);
  check_against_eigen<6>(3);
}

TEST(SmallCholesky, RejectsIndefiniteSingularAndNonFinite) {
  Eigen::Matrix3d l;
  EXPECT_FALSE(small_cholesky<3>(Eigen::Vector3d(1.0, -1e-12, 1.0).asDiagonal().toDenseMatrix(), l));
  EXPECT_FALSE(small_cholesky<3>(Eigen::Matrix3d::Zero(), l));
  Eigen::Matrix3d rank1 = Eigen::Vector3d(1.0, 2.0, 3.0) * Eigen::Vector3d(1.0, 2.0, 3.0).transpose();
  EXPECT_FALSE(small_cholesky<3>(rank1, l));
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = NAN;
  EXPECT_FALSE(small_cholesky<3>(nan, l));
  EXPECT_STREQ(covariance_defect<3>(nan), "covariance has a NaN or Inf entry");
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 1e-3;
  EXPECT_STREQ(covariance_defect<3>(asym), "covariance is not symmetric");
  EXPECT_STREQ(covariance_defect<3>(Eigen::Matrix3d(-Eigen::Matrix3d::Identity())), "covariance is not positive definite");
  EXPECT_EQ(covariance_defect<3>(Eigen::Matrix3d::Identity()), nullptr);
}

}  // namespace
}  // namespace formsim::vehicle
