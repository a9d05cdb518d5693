// MEKF (Santos, eq. 25–43) against truths generated here (exact constant-rate rotation, gyro and
// vector/star-tracker measurements with known noise): convergence from a large initial error,
// Monte-Carlo NEES consistency, drift convergence, the value of estimating the drift, the
// star-tracker figures of §VIII, the covariance options, and divergence detection.
#include "vehicle/mekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "vehicle/random.hpp"
#include "vehicle/test/gnc_test_support.hpp"

namespace formsim::vehicle {
namespace {

using test::kDeg;

const Vec3 kSunEci = Vec3::UnitX();     // 21 March (§VIII)
const Vec3 kNadirEci = -Vec3::UnitY();  // r = [0, 9400 km, 0]
const double kSigmaV = 0.6957 / 206264.80624709636;   // gyro σ_v (rad/s)
const double kSigmaU = 2.5743e-4 / 206264.80624709636;  // gyro σ_u (rad/s^1.5)

// Error rotation vector a with q_true ≈ δq̄(a) ⊗ q_est (eq. 26).
Vec3 attitude_error(const Quaternion& q_true, const Quaternion& q_est) {
  return rotation_vector(compose(q_true, inverse(q_est)));
}

// A Sun or Earth reading (identity mounting) whose angles carry the noise.
VectorReading angle_reading(const Vec3& body_unit, double sigma_rad, Rng& rng) {
  VectorReading r;
  r.valid = true;
  r.angles = angles_from_direction(body_unit);
  r.angles.azimuth_rad += rng.gaussian(sigma_rad);
  r.angles.elevation_rad += rng.gaussian(sigma_rad);
  r.sigma_azimuth_rad = r.sigma_elevation_rad = sigma_rad;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Convergence from a large initial error through the step() API with SensorReadings.

double converge_case(const Quaternion& q_true, const Quaternion& q0, double* rms_steady_deg,
                     double* predicted_sigma_deg, VectorSensitivity sensitivity = VectorSensitivity::kMidpoint) {
  MekfParameters p;
  p.vector_sensitivity = sensitivity;
  p.mode = MekfMode::kAttitudeOnly;  // §VIII "MEKF for attitude exclusively"
  p.initial_attitude_variance = 1.0;  // rad²: nothing known about the start
  Mekf mekf(p, q0);
  Rng rng(4242);
  const double sigma = 0.1 * kDeg;  // σ_SS; its direction variance ≈ 3.0e-6 ≈ R_Sun = R_Earth = 3.5e-6
  const Mat3 a = attitude_matrix(q_true);
  double error_at_5s = 0.0;
  double se = 0.0;
  double predicted = 0.0;
  int n = 0;
  for (int k = 0; k <= 3000; ++k) {
    SensorReadings readings;
    readings.sun = angle_reading(a * kSunEci, sigma, rng);
    readings.earth = angle_reading(a * kNadirEci, sigma, rng);
    readings.gyro.valid = true;
    readings.gyro.w_body_rad_s = test::gaussian_vector(rng, kSigmaV);  // at rest
    const MekfStepReport report = mekf.step(readings, kSunEci, kNadirEci);
    EXPECT_EQ(report.sun, StepResult::kApplied);
    EXPECT_EQ(report.earth, StepResult::kApplied);
    EXPECT_EQ(report.star_tracker, StepResult::kNoData);
    EXPECT_EQ(report.propagation, k == 0 ? StepResult::kNoData : StepResult::kApplied);
    const double err = angle_between(mekf.attitude(), q_true);
    if (k == 50) error_at_5s = err;
    if (k >= 600) {  // 60 s onward: steady state
      se += err * err;
      predicted += mekf.covariance().topLeftCorner<3, 3>().trace();
      ++n;
    }
  }
  *rms_steady_deg = std::sqrt(se / n) / kDeg;
  *predicted_sigma_deg = std::sqrt(predicted / n) / kDeg;
  EXPECT_EQ(mekf.health(), FilterHealth::kHealthy);
  return error_at_5s / kDeg;
}

TEST(Mekf, ConvergesFromTheSeventyTwoDegreeStart) {
  // §VIII: initial error 72.4°, error below 0.1° in less than 5 s, steady-state RMS 0.0274° (the
  // paper's figure includes the transient; 0.0094° from a good start). Here the same truth and a
  // start exactly 72.4° away about an oblique axis.
  const Quaternion q_true = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  const Quaternion q0 = compose(from_axis_angle(Vec3(1.0, -1.0, 2.0), 72.4 * kDeg), q_true);
  ASSERT_NEAR(angle_between(q0, q_true) / kDeg, 72.4, 1e-9);
  double rms_deg = 0.0;
  double predicted_deg = 0.0;
  const double at_5s = converge_case(q_true, q0, &rms_deg, &predicted_deg);
  EXPECT_LT(at_5s, 0.1) << "error after 5 s (deg)";
  EXPECT_LT(rms_deg, 0.0274) << "steady-state RMS (deg)";
  RecordProperty("from72_error_after_5s_deg", test::sci(at_5s));
  RecordProperty("from72_rms_after_60s_deg", test::sci(rms_deg));
  RecordProperty("from72_filter_sigma_deg", test::sci(predicted_deg));
  // The RMS error against the filter's own σ: at most 2σ (an overconfident filter fails), at least
  // σ/4 (a filter four times too pessimistic is mis-tuned too). Asymmetric on purpose: the constant
  // R here is 15% above the true direction variance, so RMS ≲ σ is expected, not RMS ≈ σ.
  EXPECT_LT(rms_deg, 2.0 * predicted_deg);
  EXPECT_GT(rms_deg, 0.25 * predicted_deg);
}

TEST(Mekf, ConvergesFromThePapersIdentityStart) {
  // The paper's own pair (q̄_true of §VIII, q̄_init = identity) is 105.5° apart by the geodesic
  // angle 2 arccos|q4| (the paper prints 72.4°). The filter must converge from it as well.
  const Quaternion q_true = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  ASSERT_NEAR(angle_between(Quaternion::identity(), q_true) / kDeg, 105.53, 0.01);
  double rms_deg = 0.0;
  double predicted_deg = 0.0;
  const double at_5s = converge_case(q_true, Quaternion::identity(), &rms_deg, &predicted_deg);
  EXPECT_LT(at_5s, 0.1) << "error after 5 s (deg)";
  EXPECT_LT(rms_deg, 0.0274) << "steady-state RMS (deg)";
  RecordProperty("from105_error_after_5s_deg", test::sci(at_5s));
  RecordProperty("from105_rms_after_60s_deg", test::sci(rms_deg));
}

TEST(Mekf, PredictedSensitivityOfEq35RecoversSlowly) {
  // Why the midpoint sensitivity is the default: with H = [v̂×] (eq. 35) the first update from
  // 72.4° leaves ≈ 20° (it removes 2 atan(sin θ/2) of each line-of-sight error), P collapses to
  // ≈ R, and the remainder decays like 1/k: still > 0.3° after 5 s.
  const Quaternion q_true = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  const Quaternion q0 = compose(from_axis_angle(Vec3(1.0, -1.0, 2.0), 72.4 * kDeg), q_true);
  double rms_deg = 0.0;
  double predicted_deg = 0.0;
  const double at_5s = converge_case(q_true, q0, &rms_deg, &predicted_deg, VectorSensitivity::kPredicted);
  EXPECT_GT(at_5s, 0.3);
  RecordProperty("eq35_error_after_5s_deg", test::sci(at_5s));
}

// ---------------------------------------------------------------------------------------------
// Monte-Carlo NEES with a truth that matches the filter model exactly.

struct NeesRun {
  std::vector<double> nees;  // per step
};

NeesRun nees_run(const MekfParameters& p, std::uint64_t seed, int steps, double sigma_vec, double sigma_gyro) {
  Rng rng(seed);
  const int dof = p.mode == MekfMode::kAttitudeOnly ? 3 : 6;
  Quaternion q_true = test::random_quaternion(rng);
  const Vec3 w_true(0.01, -0.005, 0.008);  // 0.8°/s: ‖ω‖Δt = 1.4e-3, first-order Φ exact enough
  // Initial errors drawn from P₀: the truth is the estimate perturbed, as the filter assumes.
  const Vec3 a0 = test::gaussian_vector(rng, std::sqrt(p.initial_attitude_variance));
  Vec3 mu_true = p.mode == MekfMode::kAttitudeOnly ? p.known_drift_rad_s
                                                   : Vec3(test::gaussian_vector(rng, std::sqrt(p.initial_drift_variance)));
  const Quaternion q0 = compose(inverse(from_rotation_vector(a0)), q_true);
  Mekf mekf(p, q0, Vec3::Zero());
  const double sigma_mu_step = std::sqrt(p.drift_noise_variance);
  NeesRun run;
  run.nees.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    const Mat3 a = attitude_matrix(q_true);
    const Mat3 r = sigma_vec * sigma_vec * Mat3::Identity();
    EXPECT_EQ(mekf.update_vector(test::noisy_direction(a * kSunEci, sigma_vec, rng), kSunEci, r), StepResult::kApplied);
    EXPECT_EQ(mekf.update_vector(test::noisy_direction(a * kNadirEci, sigma_vec, rng), kNadirEci, r),
              StepResult::kApplied);
    Vec6 e;
    e.head<3>() = attitude_error(q_true, mekf.attitude());
    e.tail<3>() = mu_true - mekf.drift();
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> pk = mekf.covariance().topLeftCorner(dof, dof);
    const Eigen::VectorXd ek = e.head(dof);
    run.nees.push_back(ek.dot(pk.ldlt().solve(ek)));
    // Gyro of tick k: ω_gyro = ω_true − μ + n_v (μ = ω_true − ω_gyro, eq. 25).
    const Vec3 gyro = w_true - mu_true + test::gaussian_vector(rng, sigma_gyro);
    EXPECT_EQ(mekf.propagate(gyro), StepResult::kApplied);
    q_true = propagate(q_true, w_true, p.dt_s);
    if (p.mode == MekfMode::kAttitudeAndDrift) mu_true += test::gaussian_vector(rng, sigma_mu_step);
  }
  return run;
}

struct NeesSummary {
  double fraction_in_band = 0.0;
  double mean = 0.0;
  double lower = 0.0;
  double upper = 0.0;
};

NeesSummary nees_monte_carlo(const MekfParameters& p, int runs, int steps, double sigma_vec, double sigma_gyro,
                             int skip = 0) {
  std::vector<double> sum(static_cast<std::size_t>(steps), 0.0);
  for (int r = 0; r < runs; ++r) {
    const NeesRun run = nees_run(p, 1000 + static_cast<std::uint64_t>(r), steps, sigma_vec, sigma_gyro);
    for (int k = 0; k < steps; ++k) sum[static_cast<std::size_t>(k)] += run.nees[static_cast<std::size_t>(k)];
  }
  const int dof = p.mode == MekfMode::kAttitudeOnly ? 3 : 6;
  NeesSummary s;
  // runs · NEES̄ ~ χ²(runs·dof); two-sided 95 % band, z = 1.959964.
  s.lower = test::chi_square_quantile(runs * dof, -1.959964) / runs;
  s.upper = test::chi_square_quantile(runs * dof, 1.959964) / runs;
  int inside = 0;
  double total = 0.0;
  for (int k = skip; k < steps; ++k) {
    const double mean_k = sum[static_cast<std::size_t>(k)] / runs;
    total += mean_k;
    if (mean_k >= s.lower && mean_k <= s.upper) ++inside;
  }
  s.fraction_in_band = static_cast<double>(inside) / (steps - skip);
  s.mean = total / (steps - skip);
  return s;
}

// Gyro white noise of the NEES truths: 30× the paper's σ_v. With the paper's value Q_a = 1.1e-13
// and the gain decays like 1/k for thousands of steps, so each run's error is one frozen χ² draw
// and 50 runs give a weak statistic (in-band fraction 0.77–1.00 over six independent seed sets);
// with 1e-4 rad/s the errors decorrelate in ~100 steps (0.91–0.99 over the same six sets). The
// equations under test do not depend on the noise level.
constexpr double kNeesGyroSigma = 1e-4;

TEST(Mekf, MonteCarloNeesIsConsistentWithAttitudeAndDrift) {
  // GIVEN 50 runs whose truth follows the filter model (attitude driven by the gyro white noise,
  // Q_a = σ_v² Δt²; drift a random walk, Q_μ = 1e-14 per step; vector noise 3.5e-6; initial errors
  // drawn from P₀), THEN the run-averaged NEES (6 states) lies in its 95 % band
  // [χ²₀.₀₂₅(300), χ²₀.₉₇₅(300)]/50 = [5.08, 7.00] at most steps: ≥ 85 % (seed sets scatter
  // 0.91–0.99; an over- or under-confident filter sits outside almost always), and its time
  // average within 10 % of 6 (seed sets: 5.84–6.34).
  MekfParameters p;
  p.attitude_noise_variance = kNeesGyroSigma * kNeesGyroSigma * p.dt_s * p.dt_s;
  p.drift_noise_variance = 1e-14;
  p.initial_attitude_variance = 1e-6;
  p.initial_drift_variance = 1e-10;
  const NeesSummary s = nees_monte_carlo(p, 50, 2000, std::sqrt(3.5e-6), kNeesGyroSigma);
  EXPECT_NEAR(s.lower, 5.08, 0.01);
  EXPECT_NEAR(s.upper, 7.00, 0.01);
  EXPECT_GE(s.fraction_in_band, 0.85) << "mean NEES " << s.mean;
  EXPECT_NEAR(s.mean, 6.0, 0.6);
  RecordProperty("nees6_fraction_in_band", test::sci(s.fraction_in_band));
  RecordProperty("nees6_mean", test::sci(s.mean));
}

TEST(Mekf, MonteCarloNeesIsConsistentAttitudeOnly) {
  // Same with the drift known (μ = 0): 3 states, band [χ²(150)]/50 = [2.36, 3.72].
  MekfParameters p;
  p.mode = MekfMode::kAttitudeOnly;
  p.attitude_noise_variance = kNeesGyroSigma * kNeesGyroSigma * p.dt_s * p.dt_s;
  const NeesSummary s = nees_monte_carlo(p, 50, 2000, std::sqrt(3.5e-6), kNeesGyroSigma);
  EXPECT_NEAR(s.lower, 2.36, 0.01);
  EXPECT_NEAR(s.upper, 3.72, 0.01);
  EXPECT_GE(s.fraction_in_band, 0.85) << "mean NEES " << s.mean;
  EXPECT_NEAR(s.mean, 3.0, 0.3);
  RecordProperty("nees3_fraction_in_band", test::sci(s.fraction_in_band));
  RecordProperty("nees3_mean", test::sci(s.mean));
}

TEST(Mekf, PaperTuningIsConservative) {
  // With the paper's Q_a = 1.85e-11 against the paper's gyro (Q_a,true = σ_v²Δt² = 1.1e-13) the
  // steady state has gain K ≈ √(Q_a/R) ≪ 1, P ≈ K R, true error variance ≈ K R / 2 (measurement
  // noise only): NEES ≈ 3/2. A consistent filter gives 3; require < 2.25, the midpoint, after
  // the first 1500 steps (> 3/K steps).
  MekfParameters p;
  p.mode = MekfMode::kAttitudeOnly;
  const NeesSummary s = nees_monte_carlo(p, 20, 3000, std::sqrt(3.5e-6), kSigmaV, 1500);
  EXPECT_LT(s.mean, 2.25);
  RecordProperty("paper_tuning_nees3_mean", test::sci(s.mean));
}

// ---------------------------------------------------------------------------------------------
// Drift: the paper's constant drift μ = 1e-5 [1 −2 −7] rad/s in the gyro, at rest, 0.2° start.

struct DriftCase {
  Vec3 drift_error;
  Vec3 drift_sigma;
  double attitude_rms_rad;
};

DriftCase drift_case(MekfMode mode, const Vec3& w_true, int steps = 10000) {
  MekfParameters p;  // the paper's tuning
  p.mode = mode;
  const Vec3 d(1e-5, -2e-5, -7e-5);  // added to the gyro readings
  Rng rng(99);
  Quaternion q_true = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  Mekf mekf(p, compose(from_axis_angle(Vec3(0.0, 1.0, 1.0), 0.2 * kDeg), q_true));
  const double sigma_vec = std::sqrt(3.5e-6);
  Vec3 walk = Vec3::Zero();  // ∫ n_u of eq. 4
  double se = 0.0;
  int n = 0;
  for (int k = 0; k < steps; ++k) {
    const Mat3 a = attitude_matrix(q_true);
    const Mat3 r = 3.5e-6 * Mat3::Identity();
    mekf.update_vector(test::noisy_direction(a * kSunEci, sigma_vec, rng), kSunEci, r);
    mekf.update_vector(test::noisy_direction(a * kNadirEci, sigma_vec, rng), kNadirEci, r);
    if (k >= steps / 2) {
      se += attitude_error(q_true, mekf.attitude()).squaredNorm();
      ++n;
    }
    walk += test::gaussian_vector(rng, kSigmaU * std::sqrt(p.dt_s));
    mekf.propagate(w_true + d + walk + test::gaussian_vector(rng, kSigmaV));
    q_true = propagate(q_true, w_true, p.dt_s);
  }
  EXPECT_EQ(mekf.health(), FilterHealth::kHealthy) << mekf.message();
  DriftCase c;
  c.drift_error = mekf.gyro_drift() - (d + walk);
  c.drift_sigma = mekf.covariance().bottomRightCorner<3, 3>().diagonal().cwiseSqrt();
  c.attitude_rms_rad = std::sqrt(se / n);
  return c;
}

TEST(Mekf, DriftEstimateConvergesToTheTrueDrift) {
  const DriftCase c = drift_case(MekfMode::kAttitudeAndDrift, Vec3::Zero());
  const double drift_norm = Vec3(1e-5, -2e-5, -7e-5).norm();
  // Within 3σ of the filter's own covariance per axis, and within 5 % of ‖μ‖ = 7.3e-5 rad/s.
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(c.drift_error[i]), 3.0 * c.drift_sigma[i]) << "axis " << i;
  EXPECT_LT(c.drift_error.norm(), 0.05 * drift_norm) << c.drift_error.transpose();
  RecordProperty("drift_error_rel", test::sci(c.drift_error.norm() / drift_norm));
  RecordProperty("drift_sigma_max", test::sci(c.drift_sigma.maxCoeff()));
}

TEST(Mekf, DriftEstimateConvergesWhileTurningAtTwentyDegreesPerSecond) {
  // §VIII second case: ω = [−0.3356 −0.0442 −0.0854] rad/s (20°/s), 2000 s. Turning averages out
  // the effect of the drift components across the spin axis on the attitude, so they are weakly
  // observable ("longer convergence time"): the filter's own σ(‖μ‖)/‖μ‖ is still 0.087 at 2000 s
  // (0.12 at 1000 s; the same in every seed tried). So the checks are against the covariance:
  // each axis within 3σ, total σ below 10 % of ‖μ‖, total error below 3 × 0.087 ≈ 25 %.
  const Vec3 d(1e-5, -2e-5, -7e-5);
  const DriftCase c = drift_case(MekfMode::kAttitudeAndDrift, Vec3(-0.3356, -0.0442, -0.0854), 20000);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(c.drift_error[i]), 3.0 * c.drift_sigma[i]) << "axis " << i;
  EXPECT_LT(c.drift_sigma.norm(), 0.10 * d.norm());
  EXPECT_LT(c.drift_error.norm(), 0.25 * d.norm()) << c.drift_error.transpose();
  RecordProperty("drift20_error_rel", test::sci(c.drift_error.norm() / d.norm()));
  RecordProperty("drift20_sigma_rel", test::sci(c.drift_sigma.norm() / d.norm()));
}

TEST(Mekf, NotEstimatingTheDriftCostsAccuracy) {
  // Fig. 9: attitude-only filter with an uncorrected 7.3e-5 rad/s drift lags by ≈ drift × its
  // time constant (≈ 40 s) ≈ 0.2°, ten times the drift-estimating filter's error. Require 3×.
  const DriftCase with = drift_case(MekfMode::kAttitudeAndDrift, Vec3::Zero());
  const DriftCase without = drift_case(MekfMode::kAttitudeOnly, Vec3::Zero());
  EXPECT_GT(without.attitude_rms_rad, 3.0 * with.attitude_rms_rad)
      << "with drift " << with.attitude_rms_rad / kDeg << "°, without " << without.attitude_rms_rad / kDeg << "°";
  RecordProperty("rms_with_drift_deg", test::sci(with.attitude_rms_rad / kDeg));
  RecordProperty("rms_without_drift_deg", test::sci(without.attitude_rms_rad / kDeg));
}

// ---------------------------------------------------------------------------------------------
// Star tracker.

TEST(Mekf, StarTrackerAccuracyMatchesThePaper) {
  // §VIII: σ_ST = 0.0485° (total, i.e. 0.028° per axis; R_a = 0.2388e-6), filter RMS 0.0024°.
  // Scalar steady state with the paper's R_ST = 0.2388e-6 I₄ (4× R_a in the a-space of this
  // filter): K = √(Q_a/(4R_a)) = 4.4e-3, error variance (K/2)·R_a per axis ⇒ 0.0023° total.
  // Averaging 9000 samples with a 230-step correlation time leaves ±11 % scatter; bound 1.4×.
  MekfParameters p;
  p.mode = MekfMode::kAttitudeOnly;
  const Quaternion q_true = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();
  Mekf mekf(p, compose(from_axis_angle(Vec3::UnitX(), 0.2 * kDeg), q_true));
  Rng rng(5);
  const double sigma_axis = std::sqrt(0.2388e-6);
  double se = 0.0;
  int n = 0;
  for (int k = 0; k < 10000; ++k) {
    StarTrackerReading st;
    st.valid = true;
    const Quaternion meas = compose(small_angle_quaternion(test::gaussian_vector(rng, sigma_axis)), q_true);  // eq. 2
    st.q_body_eci = (k % 2 == 0) ? meas : meas.negated();  // either sign: the filter must align it
    st.sigma_per_axis_rad = sigma_axis;
    ASSERT_EQ(mekf.update_star_tracker(st), StepResult::kApplied);
    if (k >= 1000) {
      se += angle_between(mekf.attitude(), q_true) * angle_between(mekf.attitude(), q_true);
      ++n;
    }
    ASSERT_EQ(mekf.propagate(test::gaussian_vector(rng, kSigmaV)), StepResult::kApplied);
  }
  const double rms_deg = std::sqrt(se / n) / kDeg;
  EXPECT_LT(rms_deg, 1.4 * 0.0023) << rms_deg;
  RecordProperty("star_tracker_rms_deg", test::sci(rms_deg));
}

TEST(Mekf, StarTrackerFourVectorUpdateEqualsTheThreeVectorForm) {
  // With R = (σ²/4) I₄ the 4-vector update of eq. 36–38 equals a Kalman update on
  // y = 2 vec(q̄_m ⊗ q̄_ref⁻¹) with H = [I 0], R = σ² I₃, written out here independently.
  MekfParameters p;
  p.star_tracker_covariance = MeasurementCovariance::kFromReading;
  Rng rng(6);
  const Quaternion q_ref = test::random_quaternion(rng);
  Mekf mekf(p, q_ref);
  Mat6 p0;
  {
    Eigen::Matrix<double, 6, 6> m;
    for (int i = 0; i < 36; ++i) m(i / 6, i % 6) = rng.gaussian();
    p0 = 1e-7 * (m * m.transpose()) + 1e-8 * Mat6::Identity();
  }
  mekf.reset(q_ref, Vec3(1e-5, 0.0, -2e-5), p0);
  StarTrackerReading st;
  st.valid = true;
  st.q_body_eci = compose(small_angle_quaternion(Vec3(3e-4, -1e-4, 2e-4)), q_ref).negated();
  st.sigma_per_axis_rad = 2e-4;
  ASSERT_EQ(mekf.update_star_tracker(st), StepResult::kApplied);

  const Quaternion dq = sign_aligned(compose(st.q_body_eci, inverse(q_ref)), Quaternion::identity());
  const Vec3 y = 2.0 * dq.vec();
  Eigen::Matrix<double, 3, 6> h = Eigen::Matrix<double, 3, 6>::Zero();
  h.leftCols<3>().setIdentity();
  const Mat3 r = st.sigma_per_axis_rad * st.sigma_per_axis_rad * Mat3::Identity();
  const Mat3 s = h * p0 * h.transpose() + r;
  const Eigen::Matrix<double, 6, 3> k = p0 * h.transpose() * s.inverse();
  const Vec6 dx = k * y;
  // Covariance reset into the new error frame (Gibbs composition Jacobian, see mekf.hpp).
  Mat6 j = Mat6::Identity();
  j.topLeftCorner<3, 3>() = (Mat3::Identity() - 0.5 * skew(dx.head<3>())) / (1.0 + 0.25 * dx.head<3>().squaredNorm());
  const Mat6 p1 = j * ((Mat6::Identity() - k * h) * p0) * j.transpose();
  const Quaternion q1 = compose(small_angle_quaternion(dx.head<3>()), q_ref);
  // Different but equivalent algebra (4×4 vs 3×3 solve, Joseph vs short form): agreement to
  // 1e-12 of each quantity's scale is round-off.
  EXPECT_LT((mekf.attitude().coeffs() - sign_aligned(q1, mekf.attitude()).coeffs()).norm(), 1e-12);
  const Vec3 mu1 = Vec3(1e-5, 0.0, -2e-5) + dx.tail<3>();
  EXPECT_LT((mekf.drift() - mu1).norm(), 1e-12 * mu1.norm());
  EXPECT_LT((mekf.covariance() - p1).cwiseAbs().maxCoeff(), 1e-12 * p0.cwiseAbs().maxCoeff());
}

TEST(Mekf, VectorCovarianceFromReadingEqualsTheTangentPlaneUpdate) {
  // The rank-2 R_c plus the fill along the measured direction gives exactly the covariance of a
  // 2-D update in the tangent plane of the measurement (here the measurement is at the prediction,
  // so the fill direction is the null direction of H P Hᵀ too).
  MekfParameters p;
  p.vector_covariance = MeasurementCovariance::kFromReading;
  Rng rng(8);
  const Quaternion q = test::random_quaternion(rng);
  Mekf mekf(p, q);
  const Mat6 p0 = mekf.covariance();
  const Vec3 v_hat = attitude_matrix(q) * kSunEci;
  VectorReading sun;
  sun.valid = true;
  sun.mounting.q_sensor_body = from_axis_angle(Vec3(0.0, 0.0, 1.0), 0.3);
  sun.angles = angles_from_direction(attitude_matrix(sun.mounting.q_sensor_body) * v_hat);
  sun.sigma_elevation_rad = 0.1 * kDeg;
  sun.sigma_azimuth_rad = 0.15 * kDeg;
  ASSERT_EQ(mekf.update_sun(sun, kSunEci), StepResult::kApplied);

  // Tangent basis T ⊥ z, 2-D measurement y = Tᵀ z, H₂ = Tᵀ [[v̂×] 0], R₂ = Tᵀ R_c T.
  const Vec3 z = body_direction(sun);
  const Vec3 t1 = z.unitOrthogonal();
  Eigen::Matrix<double, 3, 2> t;
  t << t1, z.cross(t1);
  Eigen::Matrix<double, 2, 6> h2 = Eigen::Matrix<double, 2, 6>::Zero();
  h2.leftCols<3>() = t.transpose() * skew(v_hat);
  const Eigen::Matrix2d r2 = t.transpose() * body_direction_covariance(sun) * t;
  const Eigen::Matrix2d s2 = h2 * p0 * h2.transpose() + r2;
  const Eigen::Matrix<double, 6, 2> k2 = p0 * h2.transpose() * s2.inverse();
  const Mat6 p1 = (Mat6::Identity() - k2 * h2) * p0;
  // z and v̂ agree to round-off of the angle conversion; P ~ 1e-6: 1e-9 relative is round-off of
  // the 2×2 vs 3×3 algebra amplified by cond(S) ≈ P/R ≈ 300.
  EXPECT_LT((mekf.covariance() - p1).cwiseAbs().maxCoeff(), 1e-9 * p0.cwiseAbs().maxCoeff());
}

TEST(Mekf, VectorCovarianceFromReadingIsConsistent) {
  // Sun σ = 0.1°, Earth σ = 0.2° (§VIII) noise on the angles, R from the readings (R_c + fill);
  // gyro σ = kNeesGyroSigma so the error decorrelates in ≈ 1/(2K) ≈ 90 steps. 3-state NEES
  // averaged over 50 runs × 800 steps (after 200): ≈ 450 independent samples, std of the mean
  // √(6/450) = 0.115; require 3 ± 0.35 (3σ).
  MekfParameters p;
  p.mode = MekfMode::kAttitudeOnly;
  p.vector_covariance = MeasurementCovariance::kFromReading;
  p.attitude_noise_variance = kNeesGyroSigma * kNeesGyroSigma * p.dt_s * p.dt_s;
  double total = 0.0;
  int n = 0;
  for (int run = 0; run < 50; ++run) {
    Rng rng(300 + static_cast<std::uint64_t>(run));
    Quaternion q_true = test::random_quaternion(rng);
    const Vec3 w_true(0.0, 0.01, -0.004);
    Mekf mekf(p, compose(inverse(from_rotation_vector(test::gaussian_vector(rng, 1e-3))), q_true));
    for (int k = 0; k < 1000; ++k) {
      const Mat3 a = attitude_matrix(q_true);
      ASSERT_EQ(mekf.update_sun(angle_reading(a * kSunEci, 0.1 * kDeg, rng), kSunEci), StepResult::kApplied);
      ASSERT_EQ(mekf.update_earth(angle_reading(a * kNadirEci, 0.2 * kDeg, rng), kNadirEci), StepResult::kApplied);
      if (k >= 200) {
        const Vec3 e = attitude_error(q_true, mekf.attitude());
        total += e.dot(Mat3(mekf.covariance().topLeftCorner<3, 3>()).ldlt().solve(e));
        ++n;
      }
      mekf.propagate(w_true + test::gaussian_vector(rng, kNeesGyroSigma));
      q_true = propagate(q_true, w_true, p.dt_s);
    }
  }
  EXPECT_NEAR(total / n, 3.0, 0.35);
  RecordProperty("from_reading_nees3_mean", test::sci(total / n));
}

// ---------------------------------------------------------------------------------------------
// Propagation details.

TEST(Mekf, RateDependentProcessNoiseMatchesEq43) {
  MekfParameters p;
  p.attitude_noise = AttitudeProcessNoise::kRateDependent;
  const Mekf mekf(p);
  // Q_a,k(ω = 0) = 2.0556e-8 · 0.03² · 1 = 1.85004e-11: the paper's σ_a² to its 3 printed digits.
  EXPECT_NEAR(mekf.attitude_noise(0.0), 1.85e-11, 1e-14);
  const double w10 = 10.0 * kDeg;  // the §VIII high-rate case
  EXPECT_DOUBLE_EQ(mekf.attitude_noise(w10), 2.0556e-8 * (w10 + 0.03) * (w10 + 0.03));
  MekfParameters c;
  EXPECT_DOUBLE_EQ(Mekf(c).attitude_noise(w10), 1.85e-11);
}

TEST(Mekf, FirstOrderPropagationIsEq29And30) {
  // P₁ = Φ P₀ Φᵀ + Q with Φ = [[I − [ωΔt×], IΔt], [0, I]] written out here.
  MekfParameters p;
  p.attitude_noise = AttitudeProcessNoise::kRateDependent;
  Rng rng(9);
  Mekf mekf(p);
  Mat6 p0;
  {
    Eigen::Matrix<double, 6, 6> m;
    for (int i = 0; i < 36; ++i) m(i / 6, i % 6) = rng.gaussian();
    p0 = 1e-6 * (m * m.transpose()) + 1e-7 * Mat6::Identity();
  }
  const Vec3 mu(1e-4, -2e-4, 5e-5);
  mekf.reset(Quaternion::identity(), mu, p0);
  const Vec3 gyro(0.1, -0.2, 0.15);
  ASSERT_EQ(mekf.propagate(gyro), StepResult::kApplied);
  const Vec3 w = gyro + mu;  // eq. 32
  Mat6 phi = Mat6::Identity();
  phi.topLeftCorner<3, 3>() -= skew(w * p.dt_s);
  phi.topRightCorner<3, 3>() = p.dt_s * Mat3::Identity();
  Mat6 q = Mat6::Zero();
  q.diagonal().head<3>().setConstant(2.0556e-8 * std::pow(w.norm() + 0.03, 2));
  q.diagonal().tail<3>().setConstant(1e-16);
  const Mat6 expected = phi * p0 * phi.transpose() + q;
  // P entries ~1e-5 (ulp 2e-21) after two 6×6 products and a symmetrisation: 1e-19 ≈ 50 ulp.
  EXPECT_LT((mekf.covariance() - expected).cwiseAbs().maxCoeff(), 1e-19);
  // Eq. 31: the reference quaternion turned by exactly ω Δt.
  EXPECT_LT((attitude_matrix(mekf.attitude()) - attitude_matrix(from_rotation_vector(w * p.dt_s))).norm(), 1e-15);
}

TEST(Mekf, ExactTransitionIsOrthogonalAndIntegratesTheDriftCoupling) {
  // Φ₁₁ = exp(−[ωΔt×]) keeps an isotropic P_aa isotropic; Φ₁₂ = ∫₀^Δt exp(−[ω×]s) ds is checked
  // through P_aa = Φ₁₂ P_μμ Φ₁₂ᵀ + Q against a 20000-point midpoint sum of A(ωs) (error ~1e-9 relative).
  MekfParameters p;
  p.transition = MekfTransition::kExact;
  const Vec3 w(0.3, -0.4, 0.5);  // ‖ω‖Δt = 0.07: far from the series branch
  for (const Vec3& rate : {w, Vec3(1e-3 * w)}) {  // and the series branch (θ = 7e-5)
    Mekf iso(p);
    iso.reset(Quaternion::identity(), Vec3::Zero(), Mat6(Vec6(1e-6, 1e-6, 1e-6, 1e-30, 1e-30, 1e-30).asDiagonal()));
    ASSERT_EQ(iso.propagate(rate), StepResult::kApplied);
    const Mat3 paa = iso.covariance().topLeftCorner<3, 3>();
    EXPECT_LT((paa - (1e-6 + 1.85e-11) * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-20);

    Mekf drift(p);
    drift.reset(Quaternion::identity(), Vec3::Zero(), Mat6(Vec6(1e-30, 1e-30, 1e-30, 1e-2, 1e-2, 1e-2).asDiagonal()));
    ASSERT_EQ(drift.propagate(rate), StepResult::kApplied);
    Mat3 g = Mat3::Zero();
    const int n = 20000;
    const double ds = p.dt_s / n;
    for (int i = 0; i < n; ++i) g += ds * attitude_matrix(from_rotation_vector(rate * ((i + 0.5) * ds)));
    const Mat3 expected = 1e-2 * g * g.transpose() + 1.85e-11 * Mat3::Identity();
    EXPECT_LT((Mat3(drift.covariance().topLeftCorner<3, 3>()) - expected).cwiseAbs().maxCoeff(), 1e-9 * 1e-4);
  }
}

// ---------------------------------------------------------------------------------------------
// Divergence detection.

TEST(Mekf, NonFiniteMeasurementIsRejectedNotPropagated) {
  Mekf mekf;
  const Quaternion q_before = mekf.attitude();
  const Mat6 p_before = mekf.covariance();
  EXPECT_EQ(mekf.update_vector(Vec3(NAN, 0.0, 1.0), kSunEci, 3.5e-6 * Mat3::Identity()), StepResult::kRejectedNonFinite);
  StarTrackerReading st;
  st.valid = true;
  st.q_body_eci = Quaternion(0.0, NAN, 0.0, 1.0);
  EXPECT_EQ(mekf.update_star_tracker(st), StepResult::kRejectedNonFinite);
  EXPECT_EQ(mekf.rejected_measurements(), 2);
  EXPECT_EQ(mekf.health(), FilterHealth::kHealthy);
  EXPECT_EQ(mekf.attitude().coeffs(), q_before.coeffs());
  EXPECT_EQ(mekf.covariance(), p_before);
}

TEST(Mekf, NonFiniteGyroStopsTheFilterAndSaysSo) {
  Mekf mekf;
  ASSERT_EQ(mekf.propagate(Vec3(0.01, 0.0, 0.0)), StepResult::kApplied);
  const Quaternion q_good = mekf.attitude();
  EXPECT_EQ(mekf.propagate(Vec3(0.0, NAN, 0.0)), StepResult::kDiverged);
  EXPECT_EQ(mekf.health(), FilterHealth::kDiverged);
  EXPECT_NE(mekf.message().find("gyro rate is not finite"), std::string::npos) << mekf.message();
  // Stopped: every further call is refused and the last good estimate is held.
  EXPECT_EQ(mekf.update_vector(Vec3::UnitX(), kSunEci, 3.5e-6 * Mat3::Identity()), StepResult::kFilterDiverged);
  EXPECT_EQ(mekf.propagate(Vec3::Zero()), StepResult::kFilterDiverged);
  EXPECT_EQ(mekf.attitude().coeffs(), q_good.coeffs());
  EXPECT_TRUE(mekf.covariance().allFinite());
}

TEST(Mekf, NegativeCovarianceIsDetected) {
  // GIVEN P_aa = σ² I and a measurement covariance with negative variances across the line of
  // sight (S stays positive definite, so the update goes through), THEN the Joseph-form P⁺ has
  // −σ² on those axes; the check catches it, the filter stops and keeps its last good state.
  MekfParameters p;
  p.mode = MekfMode::kAttitudeOnly;
  Mekf mekf(p);
  const double s2 = p.initial_attitude_variance;
  const Mat3 r = Vec3(s2, -0.5 * s2, -0.5 * s2).asDiagonal();  // v̂ = x at the identity attitude
  const Mat6 p_before = mekf.covariance();
  EXPECT_EQ(mekf.update_vector(Vec3(1.0, 1e-4, 0.0), Vec3::UnitX(), r), StepResult::kDiverged);
  EXPECT_EQ(mekf.health(), FilterHealth::kDiverged);
  EXPECT_NE(mekf.message().find("not positive definite"), std::string::npos) << mekf.message();
  EXPECT_EQ(mekf.covariance(), p_before);
  EXPECT_EQ(mekf.attitude().coeffs(), Quaternion::identity().coeffs());
  // reset() brings it back.
  mekf.reset(Quaternion::identity(), Vec3::Zero(), Mat6::Identity() * 1e-6);
  EXPECT_EQ(mekf.health(), FilterHealth::kHealthy);
  EXPECT_EQ(mekf.update_vector(Vec3::UnitX(), Vec3::UnitX(), 3.5e-6 * Mat3::Identity()), StepResult::kApplied);
}

TEST(Mekf, SingularInnovationCovarianceIsRejected) {
  // R = 0 with the rank-2 H P Hᵀ: S is singular, the measurement is refused (not inverted).
  Mekf mekf;
  EXPECT_EQ(mekf.update_vector(Vec3::UnitX(), Vec3::UnitX(), Mat3::Zero()), StepResult::kRejectedSingular);
  EXPECT_EQ(mekf.health(), FilterHealth::kHealthy);
  EXPECT_EQ(mekf.rejected_measurements(), 1);
}

TEST(Mekf, ParametersAreValidated) {
  MekfParameters p;
  p.drift_noise_variance = -1e-16;
  try {
    Mekf mekf(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drift_noise_variance"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Mekf().reset(Quaternion::identity(), Vec3::Zero(), -Mat6::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vehicle
