// Relative orbits in LVLH: the transport-theorem map and its inverse, Clohessy–Wiltshire's
// closed forms for a circular chief (secular drift, no-drift rate), and closure of energy-matched
// relative orbits over many periods of an eccentric chief (two-body, Kepler's equation).
#include "environment/relative_orbit.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

#include "environment/constants.hpp"
#include "environment/orbit.hpp"

namespace formsim::environment {
namespace {

OrbitState circular_chief(double r_m) {
  const double v = std::sqrt(kEarthGmM3_S2 / r_m);
  return OrbitState{Eigen::Vector3d(r_m, 0.0, 0.0), Eigen::Vector3d(0.0, v * std::cos(0.3), v * std::sin(0.3))};
}

TEST(RelativeOrbit, LvlhAxesAndRoundTrip) {
  const OrbitState chief = seed001_initial_state();
  const Eigen::Matrix3d r = eci_from_lvlh(chief);
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
  // §VIII chief at apoapsis: radial +y, along-track +x (v), normal r × v = −z.
  EXPECT_NEAR((r.col(0) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.col(1) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.col(2) + Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  RelativeState rel;
  rel.rho_lvlh_m = Eigen::Vector3d(90.0, 40.0, 30.0);
  rel.rho_dot_lvlh_m_s = Eigen::Vector3d(0.01, -0.02, 0.03);
  const RelativeState back = relative_from_deputy(chief, deputy_from_relative(chief, rel));
  // Round-off of positions of 9.4e6 m: ≈ 2e-9 m; velocities 6.4e3 m/s: ≈ 1e-12 m/s.
  EXPECT_NEAR((back.rho_lvlh_m - rel.rho_lvlh_m).norm(), 0.0, 1e-8);
  EXPECT_NEAR((back.rho_dot_lvlh_m_s - rel.rho_dot_lvlh_m_s).norm(), 0.0, 1e-11);
  EXPECT_THROW(eci_from_lvlh(OrbitState{Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d(1e3, 0, 0)}), std::invalid_argument);
}

TEST(RelativeOrbit, ClohessyWiltshireSecularDriftOverOnePeriod) {
  // CW (circular chief): y(t) has the secular term −(6 n x₀ + 3 ẏ₀) t; the periodic terms return
  // after T = 2π/n, so a deputy released at rest in LVLH 10 m above drifts Δy = −12π x₀ = −377 m.
  // The exact two-body motion differs by the terms CW drops, of order ρ²/r (≈ 0.02 m at 377 m
  // and 7000 km) and x₀Δy/r: 0.1 m bounds both.
  const OrbitState chief = circular_chief(7000e3);
  const double n = std::sqrt(kEarthGmM3_S2 / std::pow(7000e3, 3));
  const double period = kTwoPi / n;
  RelativeState rel;
  rel.rho_lvlh_m = Eigen::Vector3d(10.0, 0.0, 5.0);
  const OrbitState deputy = deputy_from_relative(chief, rel);
  const RelativeState after = relative_from_deputy(propagate_kepler(chief, period), propagate_kepler(deputy, period));
  EXPECT_NEAR(after.rho_lvlh_m.y(), -12.0 * kPi * 10.0, 0.1);
  EXPECT_NEAR(after.rho_lvlh_m.x(), 10.0, 0.1);
  EXPECT_NEAR(after.rho_lvlh_m.z(), 5.0, 0.1);
}

TEST(RelativeOrbit, NoDriftReducesToClohessyWiltshireForACircularChief) {
  // CW no-drift: ẏ₀ = −2 n x₀. The energy-matched change differs by terms of order x₀/r
  // (1.4e-6 relative at 10 m and 7000 km): 1e-4 relative is a safe bound.
  const OrbitState chief = circular_chief(7000e3);
  const double n = std::sqrt(kEarthGmM3_S2 / std::pow(7000e3, 3));
  RelativeState rel;
  rel.rho_lvlh_m = Eigen::Vector3d(10.0, 25.0, -5.0);
  const OrbitState bounded = without_drift(chief, deputy_from_relative(chief, rel));
  const RelativeState r = relative_from_deputy(chief, bounded);
  EXPECT_NEAR(r.rho_dot_lvlh_m_s.y(), -2.0 * n * 10.0, 1e-4 * 2.0 * n * 10.0);
  EXPECT_NEAR(r.rho_dot_lvlh_m_s.x(), 0.0, 1e-15);
  EXPECT_NEAR(specific_energy_m2_s2(bounded), specific_energy_m2_s2(chief), 1e-8);
}

TEST(RelativeOrbit, EnergyMatchedRelativeOrbitClosesEveryPeriod) {
  // Equal energies ⇒ equal periods (two-body): after k chief periods both are back where they
  // started, for the eccentric §VIII chief (e ≈ 0.034) and a 100 m formation. Energy round-off
  // (1e-16 relative) shifts the period by ≈ 1e-12 s: position error far below 1e-4 m after 10 periods.
  const OrbitState chief = seed001_initial_state();
  const double period = orbital_period_s(elements_from_state(chief).a_m);
  RelativeState rel;
  rel.rho_lvlh_m = Eigen::Vector3d(90.0, 40.0, 30.0);
  const OrbitState deputy = without_drift(chief, deputy_from_relative(chief, rel));
  double max_excursion = 0.0;
  for (int k = 1; k <= 10; ++k) {
    const double t = k * period;
    const RelativeState r = relative_from_deputy(propagate_kepler(chief, t), propagate_kepler(deputy, t));
    EXPECT_NEAR((r.rho_lvlh_m - rel.rho_lvlh_m).norm(), 0.0, 1e-4) << k;
  }
  for (int i = 1; i < 100; ++i) {  // and it stays bounded in between (a 2×1 ellipse about ±100 m)
    const double t = i * period / 100.0;
    const RelativeState r = relative_from_deputy(propagate_kepler(chief, t), propagate_kepler(deputy, t));
    max_excursion = std::fmax(max_excursion, r.rho_lvlh_m.norm());
  }
  EXPECT_LT(max_excursion, 400.0);
  // Without the condition, the same deputy drifts by hundreds of metres per orbit.
  const OrbitState drifting = deputy_from_relative(chief, rel);
  const RelativeState d = relative_from_deputy(propagate_kepler(chief, period), propagate_kepler(drifting, period));
  EXPECT_GT((d.rho_lvlh_m - rel.rho_lvlh_m).norm(), 500.0);
}

// Largest |x|, |y|, |z| of the deputy in the chief's LVLH over one chief period (two-body).
Eigen::Vector3d lvlh_amplitudes(const OrbitState& chief, const OrbitState& deputy, double period) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (int i = 0; i < 720; ++i) {
    const double t = i * period / 720.0;
    a = a.cwiseMax(relative_from_deputy(propagate_kepler(chief, t), propagate_kepler(deputy, t)).rho_lvlh_m.cwiseAbs());
  }
  return a;
}

TEST(RelativeElements, ZeroDifferencesGiveTheChief) {
  // The element round trip (state → elements → mean anomaly → state): 1e-6 m of 7000 km is round-off.
  const OrbitState chief = seed001_initial_state();
  const OrbitState d = deputy_from_relative_elements(chief, RelativeElements{});
  EXPECT_LT((d.r_eci_m - chief.r_eci_m).norm(), 1e-6);
  EXPECT_LT((d.v_eci_m_s - chief.v_eci_m_s).norm(), 1e-9);
  for (double nu : {0.3, 2.0, -2.5})
    for (double e : {0.0, 0.034, 0.6}) EXPECT_NEAR(true_anomaly_from_mean(mean_anomaly_from_true(nu, e), e), nu, 1e-12);
}

TEST(RelativeElements, FirstOrderAmplitudesForACircularChief) {
  // Circular chief at a = 7000 km (i = 0.3 rad). δe = 1e-5 alone: radial amplitude a δe = 70 m,
  // along-track 2 a δe = 140 m; δi = 1e-5 alone: cross-track a δi = 70 m; δΩ = 1e-5 alone:
  // cross-track a sin i δΩ = 20.7 m. Those are the linear (Clohessy–Wiltshire) amplitudes; the
  // exact two-body motion differs by terms of relative order δe, δi (1e-5) and ρ/a (1e-5), so 1e-3
  // relative bounds them with room; the sampling (720 points per orbit) misses a peak by at most
  // 1 − cos(π/720) = 1e-5 relative. δa = 0 in all: equal energies (1e-12 relative: round-off of
  // the element conversions), no drift.
  const double a = 7000e3;
  const OrbitState chief = circular_chief(a);
  const double period = orbital_period_s(a);
  RelativeElements de;
  de.de = 1e-5;
  const OrbitState d1 = deputy_from_relative_elements(chief, de);
  const Eigen::Vector3d a1 = lvlh_amplitudes(chief, d1, period);
  EXPECT_NEAR(a1.x(), a * 1e-5, 1e-3 * a * 1e-5);
  EXPECT_NEAR(a1.y(), 2.0 * a * 1e-5, 1e-3 * 2.0 * a * 1e-5);
  EXPECT_LT(a1.z(), 1e-3 * a * 1e-5);
  EXPECT_NEAR(specific_energy_m2_s2(d1), specific_energy_m2_s2(chief), 1e-12 * std::abs(specific_energy_m2_s2(chief)));
  RelativeElements di;
  di.di_rad = 1e-5;
  const Eigen::Vector3d a2 = lvlh_amplitudes(chief, deputy_from_relative_elements(chief, di), period);
  EXPECT_NEAR(a2.z(), a * 1e-5, 1e-3 * a * 1e-5);
  EXPECT_LT(a2.x(), 1e-3 * a * 1e-5);
  RelativeElements dr;
  dr.draan_rad = 1e-5;
  const Eigen::Vector3d a3 = lvlh_amplitudes(chief, deputy_from_relative_elements(chief, dr), period);
  EXPECT_NEAR(a3.z(), a * std::sin(0.3) * 1e-5, 1e-3 * a * 1e-5);
  // A mean-anomaly difference alone is a pure along-track offset a δM, constant in two-body.
  RelativeElements dm;
  dm.dmean_anomaly_rad = 1e-5;
  const Eigen::Vector3d a4 = lvlh_amplitudes(chief, deputy_from_relative_elements(chief, dm), period);
  EXPECT_NEAR(a4.y(), a * 1e-5, 1e-3 * a * 1e-5);
  EXPECT_LT(a4.x(), 1e-3 * a * 1e-5);
}

TEST(RelativeElements, RejectsElementsThatAreNoEllipse) {
  const OrbitState chief = circular_chief(7000e3);
  RelativeElements bad;
  bad.de = -1e-3;  // e < 0 around a circular chief
  EXPECT_THROW(deputy_from_relative_elements(chief, bad), std::invalid_argument);
  bad.de = 0.0;
  bad.da_m = -8000e3;
  EXPECT_THROW(deputy_from_relative_elements(chief, bad), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::environment
