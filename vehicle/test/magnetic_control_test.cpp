// Magnetometer statistics and frame, magnetorquer saturation, the cross-product law's torque (the
// part of the wanted torque normal to B), and B-dot's energy decay for a tumbling body in a fixed
// field (the closed form ω·τ = −k ‖ω × B‖²).
#include "vehicle/magnetic_control.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vehicle/attitude.hpp"
#include "vehicle/random.hpp"

namespace formsim::vehicle {
namespace {

TEST(Magnetometer, ReadsTheFieldInBodyAxesWithItsNoiseAndBias) {
  MagnetometerParams p;
  p.sigma_t = 1e-7;  // 100 nT
  p.bias_t = Vec3(2e-7, 0, -1e-7);
  Magnetometer m(p, Rng::for_stream(1, 1, NoiseStream::kDisturbance));
  const Quaternion q = Quaternion(0.2, -0.4, 0.1, 0.9).normalized();
  const Vec3 b_eci(2.5e-5, -0.4e-5, 1.8e-5);
  const Vec3 truth = attitude_matrix(q) * b_eci + p.bias_t;
  const int n = 20000;
  Vec3 mean = Vec3::Zero();
  Vec3 sq = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const MagnetometerReading r = m.read(q, b_eci);
    ASSERT_TRUE(r.valid);
    const Vec3 e = r.b_body_t - truth;
    mean += e / n;
    sq += e.cwiseProduct(e) / n;
  }
  // Mean within 5 standard errors (σ/√n = 7e-10 T); variance within 5 % (its relative standard
  // error is √(2/n) = 1 %).
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::fabs(mean[i]), 5.0 * p.sigma_t / std::sqrt(n)) << i;
    EXPECT_NEAR(std::sqrt(sq[i]) / p.sigma_t, 1.0, 0.05) << i;
  }
  EXPECT_FALSE(m.read(q, Vec3(NAN, 0, 0)).valid);
  MagnetometerParams bad;
  bad.sigma_t = -1.0;
  EXPECT_THROW(Magnetometer(bad, Rng(1)), std::invalid_argument);
}

TEST(Magnetometer, MisalignmentRotatesTheReading) {
  MagnetometerParams p;
  p.q_misalignment = Quaternion(0.0, 0.0, std::sin(0.005), std::cos(0.005));  // 0.01 rad about z
  Magnetometer m(p, Rng(3));
  const Vec3 b(3e-5, 0, 0);
  const Vec3 r = m.read(Quaternion(), b).b_body_t;
  EXPECT_NEAR(std::acos(r.normalized().dot(b.normalized())), 0.01, 1e-12);
}

TEST(Magnetorquers, SaturatePerAxis) {
  MagnetorquerParams p;
  p.max_dipole_a_m2 = Vec3(0.2, 0.2, 0.1);
  const Vec3 m = saturate_dipole(Vec3(0.5, -0.05, -3.0), p);
  EXPECT_EQ(m, Vec3(0.2, -0.05, -0.1));
}

TEST(CrossProductLaw, TorqueIsTheWantedTorqueNormalToTheField) {
  const Vec3 b(2e-5, 1e-5, -3e-5);
  const Vec3 h(0.05, -0.02, 0.01);
  const double k = 1e-3;
  const Vec3 m = cross_product_dipole(b, h, Vec3::Zero(), k);
  const Vec3 tau = m.cross(b);
  const Vec3 wanted = -k * h;
  const Vec3 bh = b.normalized();
  EXPECT_NEAR((tau - (wanted - wanted.dot(bh) * bh)).norm(), 0.0, 1e-18);
  EXPECT_LT(tau.dot(h), 0.0);  // it removes momentum
  EXPECT_EQ(cross_product_dipole(Vec3::Zero(), h, Vec3::Zero(), k), Vec3::Zero());
}

TEST(BDot, DampsATumbleInAFixedField) {
  // A rigid body (I = diag(18.5, 18.5, 12), §III) tumbling at 5°/s in an inertially fixed 30 µT
  // field: with m = −k Ḃ each step, ω·τ = −k ‖ω × B‖² (to O(Δt)) and the kinetic energy never
  // grows; the rate normal to B is damped. 2000 s: ten time constants.
  const Mat3 inertia = Vec3(18.5, 18.5, 12.0).asDiagonal();
  const Vec3 b_eci(3e-5, 0.0, 0.0);
  Quaternion q;
  Vec3 w = Vec3(0.0, 1.0, 1.0).normalized() * (5.0 * 0.017453292519943295);
  const double dt = 0.1;
  // The law alone (no saturation): time constant I/(k‖B‖²) ≈ 200 s with k = 1e8 A·m²·s/T, and
  // k‖B‖²Δt/I ≈ 1e-3 per step, far inside the discrete stability bound. The field is inertially
  // fixed, so H·B̂ is conserved (τ ⟂ B): it is 0 here, and all the momentum can go.
  const double k = 1e8;
  Vec3 b_prev = attitude_matrix(q) * b_eci;
  double energy = 0.5 * w.dot(inertia * w);
  const double energy0 = energy;
  for (int i = 0; i < 20000; ++i) {
    q = propagate(q, w, dt);
    const Vec3 b_now = attitude_matrix(q) * b_eci;
    const Vec3 tau = bdot_dipole(b_now, b_prev, dt, k).cross(b_now);
    b_prev = b_now;
    w += dt * inertia.inverse() * (tau - w.cross(inertia * w));
    const double e = 0.5 * w.dot(inertia * w);
    ASSERT_LE(e, energy * (1.0 + 1e-9)) << "step " << i;  // Euler round-off allowance
    energy = e;
  }
  EXPECT_LT(energy, 0.05 * energy0);
}

}  // namespace
}  // namespace formsim::vehicle
