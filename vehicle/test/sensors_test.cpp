// Sensor models (vehicle/sensors.hpp): noise statistics against Table 3 with stated sampling bounds,
// field of view, the star-tracker σ arithmetic, the gyro's random-walk growth and signs.
//
// Sampling bounds used below (n independent samples, 5σ of the estimator, so a correct model fails a
// check with probability ~6e-7, and the seeds are fixed anyway):
//   sample std s of N(0, σ²):  |s/σ − 1| ≤ 5/√(2n)        (s²/σ² ~ χ²_{n−1}/(n−1))
//   sample mean:               |mean − μ| ≤ 5σ/√n
#include "vehicle/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace formsim::vehicle {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kSamples = 20000;

struct Moments {
  double mean = 0.0;
  double std = 0.0;
};

Moments moments(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / v.size();
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / (v.size() - 1))};
}

double std_bound(std::size_t n) { return 5.0 / std::sqrt(2.0 * n); }

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

Rng stream(NoiseStream s, std::uint64_t seed = 42) { return Rng::for_stream(seed, 1, s); }

const Quaternion kAttitude = Quaternion(0.3948, 0.5090, -0.4679, 0.6051).normalized();

TEST(Sensors, SunSensorAngleNoiseHasTable3Sigma) {
  SunSensor sensor(SunSensorParams(), stream(NoiseStream::kSunSensor));
  const Vec3 sun_eci = Vec3(1.0, 0.2, -0.1).normalized();
  const DirectionAngles truth = angles_from_direction(attitude_matrix(kAttitude) * sun_eci);
  ASSERT_LT(std::abs(truth.elevation_rad), 1.2);  // away from the poles, where azimuth is ill-defined
  std::vector<double> d_az, d_el;
  for (int i = 0; i < kSamples; ++i) {
    const VectorReading r = sensor.measure(kAttitude, sun_eci, true);
    ASSERT_TRUE(r.valid);
    d_az.push_back(wrap(r.angles.azimuth_rad - truth.azimuth_rad));
    d_el.push_back(r.angles.elevation_rad - truth.elevation_rad);
    EXPECT_EQ(r.sigma_azimuth_rad, 0.1 * kDeg);
  }
  const double sigma = 0.1 * kDeg;
  for (const auto* v : {&d_az, &d_el}) {
    const Moments m = moments(*v);
    EXPECT_LE(std::abs(m.std / sigma - 1.0), std_bound(kSamples));
    EXPECT_LE(std::abs(m.mean), 5.0 * sigma / std::sqrt(kSamples));
  }
  std::printf("sun sensor: std az %.5f deg, el %.5f deg (sigma 0.1)\n", moments(d_az).std / kDeg,
              moments(d_el).std / kDeg);
}

TEST(Sensors, MisalignedSunAndHorizonSensorsStateTheNominalMountingAndReadTheRotatedAxes) {
  // GIVEN noise-free sensors whose actual axes are δq̄ ⊗ mounting (δq̄: 0.5° about body y) at attitude q
  const Quaternion dq = from_rotation_vector(Vec3(0.0, 0.5 * environment::kDegToRad, 0.0));
  const Quaternion q = from_rotation_vector(Vec3(0.3, -0.2, 0.1));
  SunSensorParams sp;
  sp.sigma_rad = 0.0;
  sp.misalignment = dq;
  HorizonSensorParams hp;
  hp.sigma_rad = 0.0;
  hp.rate_coefficient_s = 0.0;
  hp.misalignment = dq;
  SunSensor sun(sp, Rng(1));
  HorizonSensor horizon(hp, Rng(2));
  const Vec3 s_eci = Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 r_eci = Vec3(-7e6, 1e6, 2e5);
  const VectorReading rs = sun.measure(q, s_eci, true);
  const VectorReading rh = horizon.measure(q, r_eci, Vec3::Zero());
  // THEN the readings state the nominal mounting (identity), and converted with it
  // (body_direction) they are A(δq̄) A(q) v, not the true body direction A(q) v
  EXPECT_EQ(rs.mounting.q_sensor_body[3], 1.0);
  const Vec3 want_s = attitude_matrix(compose(dq, q)) * s_eci;
  const Vec3 want_h = attitude_matrix(compose(dq, q)) * (-r_eci.normalized());
  EXPECT_LT((body_direction(rs) - want_s).norm(), 1e-12);  // round-off of the angle round trip
  EXPECT_LT((body_direction(rh) - want_h).norm(), 1e-12);
  EXPECT_GT((body_direction(rs) - attitude_matrix(q) * s_eci).norm(), 1e-4) << "the misalignment is seen";
}

TEST(Sensors, SunSensorHasNoDataInShadowOrOutsideItsFieldOfView) {
  SunSensorParams p;
  p.half_fov_rad = 30.0 * kDeg;  // cone about sensor +z
  SunSensor sensor(p, stream(NoiseStream::kSunSensor));
  const Quaternion identity;
  const Vec3 at_20deg(std::sin(20 * kDeg), 0.0, std::cos(20 * kDeg));
  const Vec3 at_40deg(std::sin(40 * kDeg), 0.0, std::cos(40 * kDeg));
  EXPECT_TRUE(sensor.measure(identity, at_20deg, true).valid);
  EXPECT_FALSE(sensor.measure(identity, at_40deg, true).valid);
  EXPECT_FALSE(sensor.measure(identity, at_20deg, false).valid);  // occulted
  // Default: the whole sphere, even straight "behind" the sensor.
  SunSensor all(SunSensorParams(), stream(NoiseStream::kSunSensor));
  EXPECT_TRUE(all.measure(identity, -Vec3::UnitZ(), true).valid);
}

TEST(Sensors, HorizonSensorNoiseGrowsWithBodyRate) {
  // σ = √(σ_HS,1² + (k‖ω‖)²) with σ_HS,1 = 0.2°, k = 0.1 s (chosen here to make the rate term
  // large enough to measure), ‖ω‖ = 1°/s ⇒ √(0.04 + 0.01)° = 0.2236°.
  HorizonSensorParams params;
  params.rate_coefficient_s = 0.1;
  HorizonSensor sensor(params, stream(NoiseStream::kHorizonSensor));
  const Vec3 r_eci(2e6, 6.5e6, -1e6);
  const Vec3 w = 1.0 * kDeg * Vec3(0.6, 0.0, 0.8);
  const DirectionAngles truth = angles_from_direction(attitude_matrix(kAttitude) * (-r_eci.normalized()));
  ASSERT_LT(std::abs(truth.elevation_rad), 1.2);
  std::vector<double> d_az, d_el;
  for (int i = 0; i < kSamples; ++i) {
    const VectorReading r = sensor.measure(kAttitude, r_eci, w);
    ASSERT_TRUE(r.valid);
    d_az.push_back(wrap(r.angles.azimuth_rad - truth.azimuth_rad));
    d_el.push_back(r.angles.elevation_rad - truth.elevation_rad);
  }
  const double sigma = std::sqrt(0.05) * kDeg;
  for (const auto* v : {&d_az, &d_el}) {
    EXPECT_LE(std::abs(moments(*v).std / sigma - 1.0), std_bound(kSamples));
  }
  EXPECT_NEAR(sensor.measure(kAttitude, r_eci, w).sigma_elevation_rad, sigma, 1e-15);
  // At rest only σ_HS,1 remains.
  EXPECT_NEAR(sensor.measure(kAttitude, r_eci, Vec3::Zero()).sigma_azimuth_rad, 0.2 * kDeg, 1e-15);
}

TEST(Sensors, StarTrackerPerAxisSigmaIsTable3TotalOverRoot3) {
  // (0.0485° in rad)² / 3 = (8.46485e-4)² / 3 = 2.38846e-7 rad², §IV's R_a = 0.2388e-6 (the paper
  // rounds to 4 digits: 2e-4 relative), so 5e-4 relative checks the arithmetic, not the rounding.
  const StarTracker st(StarTrackerParams(), stream(NoiseStream::kStarTracker));
  const double var = st.sigma_per_axis_rad() * st.sigma_per_axis_rad();
  EXPECT_NEAR(var, 0.2388e-6, 5e-4 * 0.2388e-6);
}

TEST(Sensors, StarTrackerTotalAngleRmsIsTable3) {
  StarTracker st(StarTrackerParams(), stream(NoiseStream::kStarTracker));
  double sum_sq = 0.0;
  std::vector<double> ax[3];
  for (int i = 0; i < kSamples; ++i) {
    const StarTrackerReading r = st.measure(kAttitude);
    ASSERT_TRUE(r.valid);
    ASSERT_NEAR(r.q_body_eci.norm(), 1.0, 1e-15);
    const double angle = angle_between(r.q_body_eci, kAttitude);
    sum_sq += angle * angle;
    const Vec3 a = rotation_vector(compose(r.q_body_eci, inverse(kAttitude)));  // δq̄ of eq. 2
    for (int k = 0; k < 3; ++k) ax[k].push_back(a[k]);
  }
  const double rms = std::sqrt(sum_sq / kSamples);
  std::printf("star tracker: total-angle RMS %.6f deg (Table 3: 0.0485)\n", rms / kDeg);
  // θ² = σ_axis² χ²₃: the RMS has relative std 1/√(6n) = 0.0029 at n = 20 000; 5× that.
  EXPECT_LE(std::abs(rms / (0.0485 * kDeg) - 1.0), 5.0 / std::sqrt(6.0 * kSamples));
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(moments(ax[k]).std / st.sigma_per_axis_rad() - 1.0), std_bound(kSamples));
  }
}

TEST(Sensors, MisalignedStarTrackerAndGyroReadTheRotatedAttitudeAndRate) {
  // GIVEN a star tracker and a gyro whose axes are rotated by δq̄ (0.5° about body y) from the body's
  const double angle = 0.5 * kDeg;
  const Quaternion dq = from_rotation_vector(Vec3(0.0, angle, 0.0));
  StarTrackerParams sp;
  sp.misalignment = dq;
  StarTracker tracker(sp, stream(NoiseStream::kStarTracker));
  GyroParams gp;
  gp.sigma_v_rad_s = 0.0;
  gp.sigma_u_rad_s2 = 0.0;
  gp.misalignment = dq;
  Gyro gyro(gp, stream(NoiseStream::kGyro));
  // THEN the tracker's error δq̄_m ⊗ q̄_true⁻¹ averages to δq̄: its rotation vector's mean is
  // (0, 0.5°, 0) within 5σ/√n per axis (the white error of eq. 2 around it is σ_ST/√3 per axis)
  std::vector<double> ax[3];
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 a = rotation_vector(compose(tracker.measure(kAttitude).q_body_eci, inverse(kAttitude)));
    for (int k = 0; k < 3; ++k) ax[k].push_back(a[k]);
  }
  const Vec3 want = rotation_vector(dq);
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(std::abs(moments(ax[k]).mean - want[k]), 5.0 * tracker.sigma_per_axis_rad() / std::sqrt(kSamples)) << k;
  // AND the noise-free gyro reads ω rotated by 0.5° about y: |ω| kept, the y component kept, and
  // the angle to ω is 0.5° for an ω perpendicular to y (to round-off of the rotation, 1e-12)
  const Vec3 w(0.01, 0.0, -0.02);
  const Vec3 m = gyro.measure(w).w_body_rad_s;
  EXPECT_NEAR(m.norm(), w.norm(), 1e-15);
  EXPECT_EQ(m.y(), 0.0);
  EXPECT_NEAR(std::acos(m.dot(w) / (m.norm() * w.norm())), angle, 1e-12);
}

TEST(Sensors, GyroWhiteNoiseAndConstantDriftSign) {
  GyroParams p;
  p.sigma_u_rad_s2 = 0.0;  // no random walk: the error is n_v + b_const
  p.constant_bias_rad_s = 1e-5 * Vec3(1.0, -2.0, -7.0);  // §VIII μ_const
  Gyro gyro(p, stream(NoiseStream::kGyro));
  const Vec3 w(0.01, -0.02, 0.03);
  std::vector<double> err[3];
  for (int i = 0; i < kSamples; ++i) {
    const GyroReading r = gyro.measure(w);
    ASSERT_TRUE(r.valid);
    for (int k = 0; k < 3; ++k) err[k].push_back(r.w_body_rad_s[k] - w[k]);
  }
  const double sigma_v = 0.6957 / 3600.0 * kDeg;  // 3.373e-6 rad/s
  for (int k = 0; k < 3; ++k) {
    const Moments m = moments(err[k]);
    EXPECT_LE(std::abs(m.std / sigma_v - 1.0), std_bound(kSamples));
    // The reading is the truth PLUS the drift (the MEKF's μ then converges to −b_const).
    EXPECT_LE(std::abs(m.mean - p.constant_bias_rad_s[k]), 5.0 * sigma_v / std::sqrt(kSamples));
  }
}

TEST(Sensors, GyroRandomWalkVarianceGrowsLinearlyInTime) {
  // β_{k+1} = β_k + σ_u Ts N ⇒ Var β_k = k (σ_u Ts)². 4000 independent gyros × 3 axes = 12 000
  // samples per time: sample-variance relative std √(2/12000) = 0.013; bound 5× that.
  GyroParams p;
  p.sigma_v_rad_s = 0.0;
  const double step_var = std::pow(2.5743e-4 / 3600.0 * kDeg * 0.1, 2);
  const int gyros = 4000;
  const int checkpoints[3] = {250, 500, 1000};
  double sum_sq[3] = {0.0, 0.0, 0.0};
  for (int g = 0; g < gyros; ++g) {
    Gyro gyro(p, Rng::for_stream(1000 + g, 0, NoiseStream::kGyro));
    int next = 0;
    for (int k = 1; k <= 1000; ++k) {
      gyro.measure(Vec3::Zero());  // advances β to β_k
      if (k == checkpoints[next]) {
        sum_sq[next] += gyro.random_walk_rad_s().squaredNorm();
        ++next;
        if (next == 3) break;
      }
    }
  }
  const double n = 3.0 * gyros;
  for (int i = 0; i < 3; ++i) {
    const double var = sum_sq[i] / n;  // zero-mean walk: E β² is the variance
    const double expected = checkpoints[i] * step_var;
    std::printf("gyro random walk: k=%d var %.4e expected %.4e ratio %.4f\n", checkpoints[i], var, expected,
                var / expected);
    EXPECT_LE(std::abs(var / expected - 1.0), 5.0 * std::sqrt(2.0 / n));
  }
}

TEST(Sensors, GpsNoiseIsTenMetresPerAxis) {
  Gps gps(GpsParams(), stream(NoiseStream::kGps));
  const Vec3 r(0.0, 9.4e6, 0.0);
  std::vector<double> err[3];
  for (int i = 0; i < kSamples; ++i) {
    const GpsReading g = gps.measure(r);
    for (int k = 0; k < 3; ++k) err[k].push_back(g.r_eci_m[k] - r[k]);
  }
  for (int k = 0; k < 3; ++k) {
    const Moments m = moments(err[k]);
    EXPECT_LE(std::abs(m.std / 10.0 - 1.0), std_bound(kSamples));
    EXPECT_LE(std::abs(m.mean), 5.0 * 10.0 / std::sqrt(kSamples));
  }
}

TEST(Sensors, MountingRotatesTheMeasuredDirection) {
  // GIVEN a noiseless sensor frame turned 90° about body x.
  SunSensorParams p;
  p.sigma_rad = 0.0;
  p.mounting.q_sensor_body = from_axis_angle(Vec3::UnitX(), 0.5 * kPi);
  SunSensor sensor(p, stream(NoiseStream::kSunSensor));
  const VectorReading r = sensor.measure(Quaternion(), Vec3::UnitZ(), true);
  ASSERT_TRUE(r.valid);
  // A = R1(90°) maps body z to [0, sin 90°, cos 90°] = +y in sensor axes; the body direction the
  // estimator recovers is the original body +z.
  EXPECT_LT((direction_from_angles(r.angles) - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((body_direction(r) - Vec3::UnitZ()).norm(), 1e-15);
}

TEST(Sensors, ParametersAreValidatedByName) {
  SunSensorParams s;
  s.sigma_rad = -1.0;
  try {
    SunSensor bad(s, stream(NoiseStream::kSunSensor));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SunSensorParams.sigma_rad"), std::string::npos);
  }
  GyroParams g;
  g.sample_period_s = 0.0;
  EXPECT_THROW(Gyro(g, stream(NoiseStream::kGyro)), std::invalid_argument);
  HorizonSensorParams h;
  h.mounting.q_sensor_body = Quaternion(1.0, 1.0, 0.0, 0.0);
  EXPECT_THROW(HorizonSensor(h, stream(NoiseStream::kHorizonSensor)), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vehicle
