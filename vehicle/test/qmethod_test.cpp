// q-method (Santos, eq. 19–23) against the known attitude that generated noise-free vectors, the
// loss identity L = Σa − λ_max, and the sign supervision on a rotation through q4 = 0.
#include "vehicle/qmethod.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vehicle/random.hpp"
#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

using test::kDeg;
using test::random_quaternion;
using test::random_unit_vector;

// Attitude-matrix error of the q-method on exact data: the eigenvector of a 4×4 with ‖K‖ ≤ Σa is
// accurate to ~eps ‖K‖/gap; with vectors ≥ 20° apart the gap is ≥ 0.1 Σa, so errors are ≲ 1e-14.
// 1e-13 leaves a factor ~10 and is still ~500 ulp: "machine precision".
constexpr double kExact = 1e-13;

Mat3 a_of(const Quaternion& q) { return attitude_matrix(q); }

TEST(QMethod, TwoNoiseFreeVectorsGiveTheTrueAttitude) {
  Rng rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const Quaternion truth = random_quaternion(rng);
    Vec3 r1 = random_unit_vector(rng);
    Vec3 r2 = random_unit_vector(rng);
    while (std::acos(std::abs(r1.dot(r2))) < 20.0 * kDeg) r2 = random_unit_vector(rng);
    const Mat3 a = a_of(truth);
    const VectorObservation obs[2] = {{a * r1, r1, 1.0}, {a * r2, r2, 1.0}};
    const QMethodResult result = q_method(obs, 2);
    ASSERT_TRUE(result.valid);
    ASSERT_LT((a_of(result.q_body_ref) - a).norm(), kExact) << "trial " << trial;
    ASSERT_GE(result.q_body_ref.scalar(), 0.0);
    // Noise-free data: the loss Σa − λ_max of eq. 20 is zero (round-off of a sum of 2 terms).
    ASSERT_NEAR(result.lambda_max, 2.0, 1e-13);
  }
}

TEST(QMethod, ManyWeightedVectorsNoiseFree) {
  Rng rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const Quaternion truth = random_quaternion(rng);
    const Mat3 a = a_of(truth);
    VectorObservation obs[5];
    double weight_sum = 0.0;
    for (auto& o : obs) {
      o.r_ref = 3.0 * random_unit_vector(rng);  // length must not matter
      o.b_body = a * o.r_ref;
      o.weight = 0.1 + rng.uniform();
      weight_sum += o.weight;
    }
    const QMethodResult result = q_method(obs, 5);
    ASSERT_TRUE(result.valid);
    ASSERT_LT((a_of(result.q_body_ref) - a).norm(), kExact) << "trial " << trial;
    ASSERT_NEAR(result.lambda_max, weight_sum, 1e-13 * weight_sum);
  }
}

TEST(QMethod, KIsSymmetricTracelessAndReproducesTheLoss) {
  // tr(A Bᵀ) = q̄ᵀ K q̄ for any unit q̄ (the identity behind eq. 21), checked on random data.
  Rng rng(13);
  VectorObservation obs[3];
  Mat3 b = Mat3::Zero();
  for (auto& o : obs) {
    o.b_body = random_unit_vector(rng);
    o.r_ref = random_unit_vector(rng);
    o.weight = rng.uniform() + 0.5;
    b += o.weight * o.b_body * o.r_ref.transpose();
  }
  const Mat4 k = davenport_matrix(obs, 3);
  EXPECT_LT((k - k.transpose()).norm(), 1e-15);
  EXPECT_NEAR(k.trace(), 0.0, 1e-15);
  for (int i = 0; i < 50; ++i) {
    const Quaternion q = random_quaternion(rng);
    EXPECT_NEAR((a_of(q) * b.transpose()).trace(), q.coeffs().dot(k * q.coeffs()), 1e-14);
  }
}

TEST(QMethod, WeightsFollowTheChosenRule) {
  EXPECT_DOUBLE_EQ(wahba_weight(0.002, WahbaWeighting::kInverseSigma), 500.0);
  EXPECT_DOUBLE_EQ(wahba_weight(0.002, WahbaWeighting::kInverseVariance), 250000.0);
  EXPECT_THROW(wahba_weight(0.0, WahbaWeighting::kInverseSigma), std::invalid_argument);
}

TEST(QMethod, InverseVarianceWeightsAttainTheCramerRaoBound) {
  // GIVEN vectors 45° apart with σ = 1e-4 and 1e-3 rad (tangent-plane noise), WHEN weighted
  // 1/σ², THEN the per-axis error variance (reference axes) equals the Cramér–Rao covariance
  // (Σ (I − r rᵀ)/σ²)⁻¹ = diag(2.01e-6, 1.0e-8, 9.90e-9); with equal weights the axis normal to
  // both vectors is 25× worse (2.52e-7). No weighting helps about the accurate vector's axis (x):
  // only the poor vector sees it. 4000 runs: a variance estimate scatters by √(2/4000) = 2.2 %;
  // 12 % is > 5σ.
  Rng rng(14);
  const double sigma_good = 1e-4;
  const double sigma_bad = 1e-3;
  const Vec3 r1 = Vec3::UnitX();
  const Vec3 r2 = Vec3(1.0, 1.0, 0.0).normalized();
  Vec3 var_ml = Vec3::Zero();
  Vec3 var_equal = Vec3::Zero();
  const int runs = 4000;
  for (int run = 0; run < runs; ++run) {
    const Quaternion truth = random_quaternion(rng);
    const Mat3 a = a_of(truth);
    const Vec3 b1 = test::noisy_direction(a * r1, sigma_good, rng);
    const Vec3 b2 = test::noisy_direction(a * r2, sigma_bad, rng);
    const VectorObservation equal[2] = {{b1, r1, 1.0}, {b2, r2, 1.0}};
    const VectorObservation ml[2] = {{b1, r1, wahba_weight(sigma_good, WahbaWeighting::kInverseVariance)},
                                     {b2, r2, wahba_weight(sigma_bad, WahbaWeighting::kInverseVariance)}};
    // Error rotation in reference axes: A_true⁻¹ A_est.
    var_ml += rotation_vector(compose(inverse(truth), q_method(ml, 2).q_body_ref)).cwiseAbs2();
    var_equal += rotation_vector(compose(inverse(truth), q_method(equal, 2).q_body_ref)).cwiseAbs2();
  }
  var_ml /= runs;
  var_equal /= runs;
  const Mat3 info = (Mat3::Identity() - r1 * r1.transpose()) / (sigma_good * sigma_good) +
                    (Mat3::Identity() - r2 * r2.transpose()) / (sigma_bad * sigma_bad);
  const Vec3 crb = info.inverse().diagonal();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(var_ml[i], crb[i], 0.12 * crb[i]) << "axis " << i;
  EXPECT_LT(var_ml.z(), 0.1 * var_equal.z());
}

TEST(QMethod, ParallelVectorsAreReportedInvalid) {
  const VectorObservation obs[2] = {{Vec3::UnitX(), Vec3::UnitY(), 1.0}, {Vec3::UnitX(), Vec3::UnitY(), 1.0}};
  EXPECT_FALSE(q_method(obs, 2).valid);
  EXPECT_FALSE(q_method(obs, 1).valid);
}

TEST(QMethodObserver, SignSupervisionKeepsTheSequenceContinuous) {
  // GIVEN a body turning 1° per sample about a fixed axis through 720° (q4 crosses zero twice),
  // WHEN the raw q-method (canonical q4 ≥ 0) and the supervised observer see the same exact vectors,
  // THEN the raw sequence jumps to the other sign and the supervised one never does.
  QMethodObserver observer;
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  const Vec3 r1 = Vec3::UnitX();
  const Vec3 r2 = Vec3::UnitZ();
  const double step_rad = 1.0 * kDeg;
  // Consecutive true quaternions differ by ‖Δq̄‖ = 2 sin(step/4) = 0.0087; a sign jump is ≈ 2.
  const double continuity_bound = 2.0 * std::sin(step_rad / 4.0) + 1e-12;
  double max_raw_jump = 0.0;
  double max_supervised_jump = 0.0;
  Quaternion previous_raw;
  Quaternion previous_supervised;
  for (int k = 0; k <= 720; ++k) {
    const Quaternion truth = from_axis_angle(axis, k * step_rad);
    const Mat3 a = a_of(truth);
    const VectorObservation obs[2] = {{a * r1, r1, 1.0}, {a * r2, r2, 1.0}};
    const QMethodResult raw = q_method(obs, 2);
    const QMethodResult supervised = observer.update(obs, 2);
    ASSERT_TRUE(supervised.valid);
    // Same attitude, whatever the sign.
    ASSERT_LT((a_of(supervised.q_body_ref) - a).norm(), kExact);
    if (k > 0) {
      max_raw_jump = std::max(max_raw_jump, (raw.q_body_ref.coeffs() - previous_raw.coeffs()).norm());
      max_supervised_jump =
          std::max(max_supervised_jump, (supervised.q_body_ref.coeffs() - previous_supervised.coeffs()).norm());
    }
    previous_raw = raw.q_body_ref;
    previous_supervised = supervised.q_body_ref;
  }
  EXPECT_GT(max_raw_jump, 1.9);
  EXPECT_LE(max_supervised_jump, continuity_bound);
  EXPECT_GE(observer.sign_flips(), 2);
}

TEST(QMethodObserver, SensorReadingsGiveTheTrueAttitude) {
  // GIVEN exact Sun and Earth readings built from angles (vehicle/measurements.hpp), a mounted sensor,
  // THEN the observer recovers the paper's §VIII attitude to machine precision.
  const Quaternion truth(0.3948, 0.5090, -0.4679, 0.6051);
  const Quaternion q = truth.normalized();
  const Vec3 sun_eci = Vec3::UnitX();
  const Vec3 nadir_eci = -Vec3::UnitY();  // r = [0, 9400 km, 0]
  VectorReading sun;
  sun.valid = true;
  sun.mounting.q_sensor_body = from_axis_angle(Vec3(0.3, 1.0, 0.0), 0.4);
  sun.angles = angles_from_direction(attitude_matrix(sun.mounting.q_sensor_body) * attitude_matrix(q) * sun_eci);
  sun.sigma_azimuth_rad = sun.sigma_elevation_rad = 0.1 * kDeg;
  VectorReading earth;
  earth.valid = true;
  earth.angles = angles_from_direction(attitude_matrix(q) * nadir_eci);
  earth.sigma_azimuth_rad = earth.sigma_elevation_rad = 0.2 * kDeg;
  QMethodObserver observer;
  const QMethodResult result = observer.update(sun, sun_eci, earth, nadir_eci);
  ASSERT_TRUE(result.valid);
  EXPECT_LT((a_of(result.q_body_ref) - attitude_matrix(q)).norm(), kExact);
  earth.valid = false;
  EXPECT_FALSE(observer.update(sun, sun_eci, earth, nadir_eci).valid);
}

TEST(QMethodObserver, RejectsBadThreshold) {
  QMethodObserverParameters p;
  p.sign_threshold = 2.5;
  EXPECT_THROW(QMethodObserver{p}, std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vehicle
