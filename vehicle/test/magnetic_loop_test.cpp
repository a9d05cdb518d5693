// Closed magnetic loops on a rigid body flying a LEO orbit through the IGRF-14 field (model level,
// no scenario): B-dot detumbling with a noisy magnetometer and saturated magnetorquers, and
// cross-product momentum management keeping the wheel momentum bounded under a constant torque.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "environment/constants.hpp"
#include "environment/earth.hpp"
#include "environment/igrf.hpp"
#include "environment/orbit.hpp"
#include "vehicle/attitude.hpp"
#include "vehicle/magnetic_control.hpp"
#include "vehicle/random.hpp"

namespace formsim::vehicle {
namespace {

constexpr double kDeg = 0.017453292519943295;

// A circular 500 km orbit inclined 51.6° and the field along it (ECI, T).
struct LeoField {
  environment::IgrfField field = environment::IgrfModel::igrf14().at(2026.2);
  environment::OrbitState orbit;
  LeoField() {
    const double r = environment::kEarthEquatorialRadiusM + 500e3;
    const double v = std::sqrt(environment::kEarthGmM3_S2 / r);
    orbit = {Vec3(r, 0, 0), Vec3(0, v * std::cos(51.6 * kDeg), v * std::sin(51.6 * kDeg))};
  }
  double period_s() const { return environment::orbital_period_s(orbit.r_eci_m.norm()); }
  Vec3 b_eci_t(double t) const {
    const environment::OrbitState s = environment::propagate_kepler(orbit, t);
    const Mat3 ecef_from_eci = environment::ecef_from_eci_simple(environment::kEarthRotationRateRad_S * t);
    return field.field_eci_nT(s.r_eci_m, ecef_from_eci) * 1e-9;
  }
};

// Rigid body (§III inertia): ω̇ = I⁻¹(τ − ω × (Iω + h_w)), RK4 on ω with q by the exact
// constant-rate step; the torque is held over the step (a zero-order hold, as on board).
struct Body {
  Mat3 inertia = Vec3(18.5, 18.5, 12.0).asDiagonal();
  Quaternion q;
  Vec3 w = Vec3::Zero();
  void step(const Vec3& tau, const Vec3& h_wheels, double dt) {
    const Mat3 inv = inertia.inverse();
    const auto f = [&](const Vec3& x) { return Vec3(inv * (tau - x.cross(inertia * x + h_wheels))); };
    const Vec3 k1 = f(w), k2 = f(w + 0.5 * dt * k1), k3 = f(w + 0.5 * dt * k2), k4 = f(w + dt * k3);
    const Vec3 w_next = w + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    q = propagate(q, 0.5 * (w + w_next), dt);
    w = w_next;
  }
};

struct DetumbleResult {
  double final_rate_deg_s = 0.0;
  double below_from_s = 0.0;  // the last time the rate was ≥ 0.1°/s
  double run_s = 0.0;
};

// 5°/s about a random axis, a 10 nT magnetometer and a gyro (1e-5 rad/s noise) read at 1 Hz,
// 10 A·m² torquers per axis, gain k (A·m²·s/T), two orbits.
DetumbleResult detumble(bool gyro_aided, double k) {
  const LeoField env;
  Body body;
  Rng axis_rng = Rng::for_stream(7, 1, NoiseStream::kInitialState);
  const Vec3 axis = Vec3(axis_rng.gaussian(), axis_rng.gaussian(), axis_rng.gaussian()).normalized();
  body.w = 5.0 * kDeg * axis;
  MagnetometerParams mp;
  mp.sigma_t = 10e-9;
  Magnetometer mag(mp, Rng::for_stream(7, 1, NoiseStream::kDisturbance));
  Rng gyro(11);
  MagnetorquerParams tq;
  tq.max_dipole_a_m2 = Vec3::Constant(10.0);
  const double dt = 1.0;
  DetumbleResult r;
  r.run_s = std::floor(2.0 * env.period_s());
  Vec3 b_prev = mag.read(body.q, env.b_eci_t(0.0)).b_body_t;
  for (double t = dt; t <= r.run_s; t += dt) {
    const Vec3 b_eci = env.b_eci_t(t);
    const Vec3 b_meas = mag.read(body.q, b_eci).b_body_t;
    const Vec3 w_meas = body.w + Vec3(gyro.gaussian(1e-5), gyro.gaussian(1e-5), gyro.gaussian(1e-5));
    const Vec3 m_raw = gyro_aided ? bdot_dipole_from_rate(b_meas, w_meas, k) : bdot_dipole(b_meas, b_prev, dt, k);
    b_prev = b_meas;
    body.step(saturate_dipole(m_raw, tq).cross(attitude_matrix(body.q) * b_eci), Vec3::Zero(), dt);
    if (body.w.norm() >= 0.1 * kDeg) r.below_from_s = t;
  }
  r.final_rate_deg_s = body.w.norm() / kDeg;
  return r;
}

TEST(MagneticLoop, BDotDetumblesFromFiveDegreesPerSecond) {
  // k = 3e7 A·m²·s/T: saturated at the start, time constant I/(k‖B‖²) ≈ 600 s at the end; two
  // orbits of 5 677 s. Gyro-aided B-dot damps the inertial rate below 0.1°/s and keeps it there
  // for the last 10 minutes at least. Classic B-dot (finite differences of the magnetometer)
  // damps the rate relative to the turning field: it ends near the field's turning rate, one to
  // two orbital rates (n = 0.063°/s), so below 2.2 n = 0.14°/s but not below 0.1°/s.
  const DetumbleResult aided = detumble(true, 3e7);
  const DetumbleResult classic = detumble(false, 3e7);
  std::printf("B-dot (gyro-aided): 5 deg/s -> %.4f deg/s, below 0.1 deg/s from t = %.0f s of %.0f s\n",
              aided.final_rate_deg_s, aided.below_from_s, aided.run_s);
  std::printf("B-dot (classic): 5 deg/s -> %.4f deg/s (the field turns at 1-2 orbital rates)\n", classic.final_rate_deg_s);
  RecordProperty("detumble_time_s", std::to_string(aided.below_from_s));
  RecordProperty("classic_final_rate_deg_s", std::to_string(classic.final_rate_deg_s));
  EXPECT_LT(aided.final_rate_deg_s, 0.1);
  EXPECT_LT(aided.below_from_s, aided.run_s - 600.0);
  EXPECT_LT(classic.final_rate_deg_s, 2.2 * 0.0634);
  EXPECT_GT(classic.final_rate_deg_s, 0.5 * 0.0634);
}

TEST(MagneticLoop, CrossProductLawKeepsTheWheelMomentumBounded) {
  // GIVEN a constant body torque of 5e-6 N·m (a residual-dipole/SRP-sized disturbance) that the
  // wheels absorb while holding an inertial attitude: alone it grows the wheel momentum linearly,
  // 5e-6 × 3 orbits ≈ 0.085 N·m·s. WHEN the cross-product law (k = 2e-3 s⁻¹, 10 A·m² per axis)
  // dumps it through the IGRF field, THEN the momentum stays bounded far below that. (Attitude is
  // held ideally here: the wheels take −(τ_d + τ_m); the field direction sweeps in the inclined
  // orbit, so every axis is reachable on average — the part of τ_d along B̂ is dumped later.)
  const LeoField env;
  MagnetorquerParams tq;
  tq.max_dipole_a_m2 = Vec3::Constant(10.0);
  const Vec3 tau_d(5e-6, -3e-6, 2e-6);
  const Quaternion q = Quaternion(0.1, 0.2, -0.3, 0.9).normalized();
  Vec3 h = Vec3::Zero();
  double h_max = 0.0, h_max_first = 0.0, h_max_last = 0.0;
  const double dt = 1.0;
  const int per_orbit = static_cast<int>(env.period_s());
  const int steps = 3 * per_orbit;
  for (int i = 0; i < steps; ++i) {
    const Vec3 b_body = attitude_matrix(q) * env.b_eci_t(i * dt);
    const Vec3 m = saturate_dipole(cross_product_dipole(b_body, h, Vec3::Zero(), 2e-3), tq);
    h += dt * (tau_d + m.cross(b_body));  // the wheels absorb the net external torque
    h_max = std::fmax(h_max, h.norm());
    if (i < per_orbit) h_max_first = std::fmax(h_max_first, h.norm());
    if (i >= 2 * per_orbit) h_max_last = std::fmax(h_max_last, h.norm());
  }
  EXPECT_LT(h_max_last, 1.2 * h_max_first);  // no secular growth: the third orbit is like the first
  const double unmanaged = tau_d.norm() * steps * dt;
  RecordProperty("h_max_nms", std::to_string(h_max));
  std::printf("cross-product: |h| max %.5f N m s over 3 orbits; without it %.4f N m s\n", h_max, unmanaged);
  EXPECT_LT(h_max, 0.1 * unmanaged);
}

}  // namespace
}  // namespace formsim::vehicle
