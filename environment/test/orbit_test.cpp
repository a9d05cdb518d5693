// Orbits: Santos, eq. 10 and its initial condition; elements ↔ state; Kepler propagation against
// conservation laws and an independent anomaly-based path; RK4 order; adaptive integrator; J2.
#include "environment/orbit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "environment/constants.hpp"
#include "environment/time.hpp"

namespace formsim::environment {
namespace {

double relative(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() / b.norm(); }

// Position on an orbit from elements at time t after periapsis passage, by the anomaly chain
// M → E → ν (independent of the f and g functions).
OrbitState from_mean_anomaly(ClassicalElements el, double mean_anomaly) {
  const double big_e = solve_kepler_elliptic(mean_anomaly, el.e);
  el.true_anomaly_rad = wrap_two_pi(2.0 * std::atan2(std::sqrt(1 + el.e) * std::sin(big_e / 2),
                                                     std::sqrt(1 - el.e) * std::cos(big_e / 2)));
  return state_from_elements(el);
}

std::vector<ClassicalElements> element_sets() {
  std::vector<ClassicalElements> out;
  const double eccentricities[] = {0.001, 0.034, 0.2, 0.5, 0.75, 0.9, 0.99};
  int k = 0;
  for (double e : eccentricities) {
    for (int j = 0; j < 6; ++j, ++k) {
      ClassicalElements el;
      el.e = e;
      el.a_m = 6778e3 / (1.0 - e) * (1.0 + 0.3 * j);  // periapsis ≥ 400 km altitude
      el.i_rad = 0.05 + 3.0 * std::fmod(0.37 * k, 1.0);
      el.raan_rad = std::fmod(1.3 * k, kTwoPi);
      el.arg_periapsis_rad = std::fmod(2.1 * k + 0.4, kTwoPi);
      el.true_anomaly_rad = std::fmod(0.9 * k + 0.2, kTwoPi);
      out.push_back(el);
    }
  }
  return out;
}

// ---------------------------------------------------------------- Santos

TEST(SeedOrbit, InitialConditionOfSeed001) {
  // r = [0, 9400 km, 0], v = [6.4 km/s, 0, 0]: v ⊥ r and below circular speed √(μ/r) = 6.512 km/s,
  // so this is the apoapsis; r × v = −z: a retrograde equatorial orbit.
  const OrbitState s = seed001_initial_state();
  EXPECT_EQ(s.r_eci_m, Eigen::Vector3d(0.0, 9.4e6, 0.0));
  EXPECT_EQ(s.v_eci_m_s, Eigen::Vector3d(6.4e3, 0.0, 0.0));
  const double mu = kEarthGmM3_S2;
  const double a = 1.0 / (2.0 / 9.4e6 - 6.4e3 * 6.4e3 / mu);  // vis-viva
  const ClassicalElements el = elements_from_state(s);
  EXPECT_NEAR(el.a_m, a, 1e-6);
  EXPECT_NEAR(el.e, 9.4e6 / a - 1.0, 1e-12);  // r_apo = a(1 + e)
  EXPECT_NEAR(el.i_rad, kPi, 1e-12);
  EXPECT_NEAR(el.true_anomaly_rad, kPi, 1e-9);
  EXPECT_NEAR(orbital_period_s(el.a_m), kTwoPi * std::sqrt(a * a * a / mu), 1e-9);
  // Periapsis 2a − 9400 km ≈ 8781 km: the orbit never meets the Earth.
  EXPECT_GT(2.0 * a - 9.4e6, 8.7e6);
}

TEST(SeedOrbit, ReturnsToTheStartAfterOnePeriod) {
  // Kepler path: after exactly one period the state repeats to rounding (the reduction removes the
  // whole revolution before the f and g functions): 1e-12 relative.
  const OrbitState s = seed001_initial_state();
  const double period = orbital_period_s(elements_from_state(s).a_m);
  const OrbitState back = propagate_kepler(s, period);
  EXPECT_LT(relative(back.r_eci_m, s.r_eci_m), 1e-12);
  EXPECT_LT(relative(back.v_eci_m_s, s.v_eci_m_s), 1e-12);
  // And via 1000 chained steps (accumulating rounding): 1e-11.
  OrbitState x = s;
  for (int k = 0; k < 1000; ++k) {
    x = propagate_kepler(x, period / 1000.0);
  }
  EXPECT_LT(relative(x.r_eci_m, s.r_eci_m), 1e-11);
  EXPECT_LT(relative(x.v_eci_m_s, s.v_eci_m_s), 1e-11);
}

// ---------------------------------------------------------------- elements ↔ state

TEST(Orbit, ElementsStateRoundTrip) {
  for (const ClassicalElements& el : element_sets()) {
    const OrbitState s = state_from_elements(el);
    const ClassicalElements back = elements_from_state(s);
    // 1e-9: the acceptance bound of the issue. Not round-off: at e = 0.001 the periapsis direction
    // (ω, ν) is ill-defined and at e = 0.99 a = p/(1 − e²) amplifies rounding ~100×.
    EXPECT_NEAR(back.a_m / el.a_m, 1.0, 1e-9);
    EXPECT_NEAR(back.e, el.e, 1e-9 * std::fmax(el.e, 1.0));
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-9);
    EXPECT_NEAR(wrap_pi(back.raan_rad - el.raan_rad), 0.0, 1e-9);
    EXPECT_NEAR(wrap_pi(back.arg_periapsis_rad - el.arg_periapsis_rad), 0.0, 1e-9);
    EXPECT_NEAR(wrap_pi(back.true_anomaly_rad - el.true_anomaly_rad), 0.0, 1e-9);
    const OrbitState again = state_from_elements(back);
    EXPECT_LT(relative(again.r_eci_m, s.r_eci_m), 1e-9);
    EXPECT_LT(relative(again.v_eci_m_s, s.v_eci_m_s), 1e-9);
  }
}

TEST(Orbit, SingularCasesRoundTripThroughTheState) {
  // Circular, equatorial, circular-equatorial, retrograde equatorial (the Santos orbit): the
  // elements follow Vallado's conventions and the state survives the round trip.
  const double v_circ = std::sqrt(kEarthGmM3_S2 / 7.0e6);
  const OrbitState cases[] = {
      {Eigen::Vector3d(7.0e6, 0, 0), Eigen::Vector3d(0, v_circ * std::cos(0.9), v_circ * std::sin(0.9))},  // circular inclined
      {Eigen::Vector3d(7.0e6, 0, 0), Eigen::Vector3d(0, v_circ * 1.1, 0)},                                  // elliptic equatorial
      {Eigen::Vector3d(0, 7.0e6, 0), Eigen::Vector3d(-v_circ, 0, 0)},                                       // circular equatorial
      seed001_initial_state(),                                                                              // retrograde equatorial
  };
  for (const OrbitState& s : cases) {
    const OrbitState back = state_from_elements(elements_from_state(s));
    EXPECT_LT(relative(back.r_eci_m, s.r_eci_m), 1e-9);
    EXPECT_LT(relative(back.v_eci_m_s, s.v_eci_m_s), 1e-9);
  }
  const ClassicalElements circular = elements_from_state(cases[2]);
  EXPECT_EQ(circular.raan_rad, 0.0);
  EXPECT_EQ(circular.arg_periapsis_rad, 0.0);
  EXPECT_NEAR(circular.true_anomaly_rad, kHalfPi, 1e-12);  // true longitude of +y
  EXPECT_THROW(elements_from_state(OrbitState{Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d(0, 12e3, 0)}),
               std::invalid_argument);  // hyperbolic
}

// ---------------------------------------------------------------- Kepler

TEST(Orbit, KeplerEquationToMachinePrecision) {
  double worst = 0.0;
  for (double e : {0.0, 0.1, 0.5, 0.9, 0.97, 0.99, 0.999}) {
    for (double m = -7.0; m <= 7.0; m += 0.013) {
      const double big_e = solve_kepler_elliptic(m, e);
      worst = std::fmax(worst, std::fabs(big_e - e * std::sin(big_e) - m));
    }
  }
  EXPECT_LT(worst, 4e-15);  // a few ulp of |M| ≤ 7
  EXPECT_THROW(solve_kepler_elliptic(1.0, 1.0), std::invalid_argument);
}

TEST(Orbit, KeplerPropagationConservesEnergyAndMomentumOver100Orbits) {
  // GIVEN orbits with e from 0.001 to 0.99 WHEN the Kepler path is evaluated from the epoch at 10 000
  // instants spread over 100 periods THEN specific energy and angular momentum equal the epoch's to
  // ≤ 1e-10 relative.
  for (const ClassicalElements& el : element_sets()) {
    const OrbitState s0 = state_from_elements(el);
    const double e0 = specific_energy_m2_s2(s0);
    const Eigen::Vector3d h0 = specific_angular_momentum_m2_s(s0);
    const double period = orbital_period_s(el.a_m);
    double worst_e = 0.0;
    double worst_h = 0.0;
    for (int k = 1; k <= 10000; ++k) {
      const OrbitState s = propagate_kepler(s0, k * 0.01003 * period);
      worst_e = std::fmax(worst_e, std::fabs(specific_energy_m2_s2(s) / e0 - 1.0));
      worst_h = std::fmax(worst_h, (specific_angular_momentum_m2_s(s) - h0).norm() / h0.norm());
    }
    EXPECT_LT(worst_e, 1e-10) << "e = " << el.e;
    EXPECT_LT(worst_h, 1e-10) << "e = " << el.e;
  }
}

TEST(Orbit, ChainedKeplerStepsConserveEnergyAndMomentum) {
  // The same through 10 000 chained steps of a hundredth of a period (each step starts from the
  // rounded state of the previous one). For e ≤ 0.9: ≤ 1e-10 relative. At e = 0.99 the problem
  // itself is ill-conditioned at periapsis: the energy there is the difference of terms 4/(1 − e) − 1
  // ≈ 400 times larger, and the f and g functions carry a step from apoapsis scale (2a) to periapsis
  // scale (0.01a), so one rounding ε = 1.1e-16 becomes ≈ 400 · 200 · ε ≈ 9e-12 per periapsis
  // passage; 100 passages add up (random walk, 3σ) to ≈ 3e-10, the bound used for e = 0.99.
  for (const ClassicalElements& el : element_sets()) {
    OrbitState s = state_from_elements(el);
    const double e0 = specific_energy_m2_s2(s);
    const Eigen::Vector3d h0 = specific_angular_momentum_m2_s(s);
    const double period = orbital_period_s(el.a_m);
    double worst_e = 0.0;
    double worst_h = 0.0;
    for (int k = 0; k < 10000; ++k) {
      s = propagate_kepler(s, period / 100.0);
      worst_e = std::fmax(worst_e, std::fabs(specific_energy_m2_s2(s) / e0 - 1.0));
      worst_h = std::fmax(worst_h, (specific_angular_momentum_m2_s(s) - h0).norm() / h0.norm());
    }
    const double bound = el.e <= 0.9 ? 1e-10 : 3e-10;
    EXPECT_LT(worst_e, bound) << "e = " << el.e;
    EXPECT_LT(worst_h, bound) << "e = " << el.e;
  }
}

TEST(Orbit, KeplerPropagationMatchesTheAnomalyChain) {
  // f and g functions against M → E → ν → state, for many times (both signs, many revolutions).
  // The start is the apoapsis (M = π): there the state fixes a to rounding, whereas a periapsis
  // state of an e = 0.99 orbit fixes it only to ε/(1 − e) (vis-viva cancels), which makes any two
  // exact paths drift 1e-9 apart per period near periapsis.
  for (const ClassicalElements& el0 : element_sets()) {
    ClassicalElements el = el0;
    el.true_anomaly_rad = kPi;
    const OrbitState s0 = state_from_elements(el);
    const double n = kTwoPi / orbital_period_s(el.a_m);
    for (double t_periods : {-3.3, -0.5, 0.01, 0.25, 0.49, 0.5, 0.51, 1.0, 7.77, 100.5}) {
      const double dt = t_periods * kTwoPi / n;
      const OrbitState a = propagate_kepler(s0, dt);
      const OrbitState b = from_mean_anomaly(el, kPi + n * dt);
      // Both paths are exact and share only Kepler's equation; what separates them is rounding of
      // the time and of M = n·t (ε|M| each) and of E (≈ 1 ulp), which moves the body along its
      // track. So the discrepancy is measured as the equivalent timing error |Δr|/|v|: ≤ 1e-13 of
      // the interval (≈ 1000 ulp of it; measured ≤ 1.7e-14). Within 10 periods the positions also
      // agree to 1e-9 relative; beyond, at an e = 0.99 periapsis (where |dr/dM|/r = √(1 − e²)/(1 − e)²
      // ≈ 1400) the same timing error is 1.1e-9 of r after 100 periods.
      const double timing_s = (a.r_eci_m - b.r_eci_m).norm() / b.v_eci_m_s.norm();
      EXPECT_LT(timing_s, 1e-13 * std::fmax(std::fabs(dt), kTwoPi / n)) << el.e << " " << t_periods;
      if (std::fabs(t_periods) <= 10.0) {
        EXPECT_LT(relative(a.r_eci_m, b.r_eci_m), 1e-9) << el.e << " " << t_periods;
        EXPECT_LT(relative(a.v_eci_m_s, b.v_eci_m_s), 1e-9) << el.e << " " << t_periods;
      }
    }
  }
  EXPECT_THROW(propagate_kepler(OrbitState{Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d(0, 11e3, 0)}, 10.0),
               std::invalid_argument);
}

// ---------------------------------------------------------------- numerical integrators

TEST(Orbit, Rk4IsFourthOrder) {
  // Error after one period of the Santos orbit with steps dt and dt/2: ratio 2⁴ = 16 for a
  // 4th-order method (14–18 allows for the higher-order terms at these step sizes).
  const OrbitState s = seed001_initial_state();
  const double period = orbital_period_s(elements_from_state(s).a_m);
  const GravityModel gravity;
  const auto error_with = [&](int steps) {
    OrbitState x = s;
    for (int k = 0; k < steps; ++k) {
      x = rk4_step(x, period / steps, gravity);
    }
    return (x.r_eci_m - s.r_eci_m).norm();
  };
  const double e1 = error_with(200);
  const double e2 = error_with(400);
  EXPECT_GT(e1 / e2, 14.0);
  EXPECT_LT(e1 / e2, 18.0);
  // With 10 s steps (863 per orbit) one orbit closes to well under a metre: the h⁴ scaling just
  // checked takes the 200-step error down by (200/863)⁴ ≈ 3e-3.
  EXPECT_LT(error_with(863), 0.1);
}

TEST(Orbit, AdaptiveIntegratorMatchesKepler) {
  // Dormand–Prince 5(4) at rtol 1e-12 against the exact Kepler state after 10 periods, for a
  // circular LEO, the seed orbit and e = 0.75: the global error grows to ≈ steps × tolerance ×
  // |r| ≈ 1e3 × 1e-12 × 1e7 m per orbit; 0.05 m after 10 orbits bounds it with margin.
  for (const OrbitState& s : {OrbitState{Eigen::Vector3d(6778e3, 0, 0), Eigen::Vector3d(0, 7668.6, 0)}, seed001_initial_state(),
                              state_from_elements(ClassicalElements{2.0e7, 0.75, 1.0, 0.3, 0.2, 0.0})}) {
    const double period = orbital_period_s(elements_from_state(s).a_m);
    const AdaptiveResult r = propagate_adaptive(s, 10.0 * period, GravityModel{});
    const OrbitState k = propagate_kepler(s, 10.0 * period);
    EXPECT_LT((r.state.r_eci_m - k.r_eci_m).norm(), 0.05);
    EXPECT_GT(r.accepted_steps, 100);
    // Backwards gets back to the start: the forward and backward errors add, 2 × 0.05 m.
    const AdaptiveResult back = propagate_adaptive(r.state, -10.0 * period, GravityModel{});
    EXPECT_LT((back.state.r_eci_m - s.r_eci_m).norm(), 0.1);
  }
}

TEST(Orbit, J2AccelerationIsMinusTheGradientOfItsPotential) {
  const GravityModel j2{kEarthGmM3_S2, true};
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(6.8e6, 1.0e6, 2.0e6), Eigen::Vector3d(-3e6, 4e6, -5e6)}) {
    Eigen::Vector3d grad;
    const double h = 1.0;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = h;
      grad[k] = (gravity_potential_m2_s2(r + d, j2) - gravity_potential_m2_s2(r - d, j2)) / (2 * h);
    }
    // Potential ≈ 6e7 m²/s²: rounding 1e-8 over 2 m is 5e-9 m/s²; 1e-7 m/s² bounds it.
    EXPECT_LT((gravity_acceleration_m_s2(r, j2) + grad).norm(), 1e-7);
    // J2 perturbs the point mass by ≈ 1e-3.
    const double ratio = (gravity_acceleration_m_s2(r, j2) - gravity_acceleration_m_s2(r, GravityModel{})).norm() /
                         gravity_acceleration_m_s2(r, GravityModel{}).norm();
    EXPECT_GT(ratio, 1e-4);
    EXPECT_LT(ratio, 3e-3);
  }
}

TEST(Orbit, J2ConservesEnergyAndPolarMomentumAndRegressesTheNode) {
  // An axisymmetric field: total energy v²/2 + Φ and h_z are constants of motion; the node regresses
  // at dΩ/dt = −(3/2) n J2 (R/p)² cos i (secular theory). Over 20 orbits of a 51.6° LEO, the
  // osculating Ω oscillates by ≈ 0.01° about that line: 2 % of the 7.7° drift.
  const GravityModel j2{kEarthGmM3_S2, true};
  const ClassicalElements el{6778e3, 0.001, 51.6 * kDegToRad, 0.0, 0.0, 0.0};
  const OrbitState s = state_from_elements(el);
  const double period = orbital_period_s(el.a_m);
  const double energy0 = 0.5 * s.v_eci_m_s.squaredNorm() + gravity_potential_m2_s2(s.r_eci_m, j2);
  const double hz0 = specific_angular_momentum_m2_s(s).z();
  const AdaptiveResult r = propagate_adaptive(s, 20.0 * period, j2);
  const double energy1 = 0.5 * r.state.v_eci_m_s.squaredNorm() + gravity_potential_m2_s2(r.state.r_eci_m, j2);
  // The conservation bound of the issue (1e-10), with J2 too: energy and h_z are its integrals.
  EXPECT_LT(std::fabs(energy1 / energy0 - 1.0), 1e-10);
  EXPECT_LT(std::fabs(specific_angular_momentum_m2_s(r.state).z() / hz0 - 1.0), 1e-10);
  const double n = kTwoPi / period;
  const double p = el.a_m * (1 - el.e * el.e);
  const double rate = -1.5 * n * kEarthJ2 * std::pow(kEarthEquatorialRadiusM / p, 2) * std::cos(el.i_rad);
  const double drift = wrap_pi(elements_from_state(r.state).raan_rad - el.raan_rad);
  // The secular rate is first order in J2 (1.1e-3): the J2² terms and the short-period RAAN
  // oscillation at the end point leave a few 1e-3; 2 %.
  EXPECT_NEAR(drift / (rate * 20.0 * period), 1.0, 0.02);
  // RK4 with 10 s steps sees the same J2 drift.
  OrbitState x = s;
  for (int k = 0; k < static_cast<int>(20.0 * period / 10.0); ++k) {
    x = rk4_step(x, 10.0, j2);
  }
  EXPECT_NEAR(wrap_pi(elements_from_state(x).raan_rad - el.raan_rad) / drift, 1.0, 1e-3);
}

TEST(Orbit, RejectsBadParameters) {
  EXPECT_THROW(orbital_period_s(-1.0), std::invalid_argument);
  EXPECT_THROW(state_from_elements(ClassicalElements{7e6, 1.2, 0.1, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(state_from_elements(ClassicalElements{7e6, 0.1, 3.5, 0, 0, 0}), std::invalid_argument);
  AdaptiveOptions bad;
  bad.relative_tolerance = 0.0;
  EXPECT_THROW(propagate_adaptive(seed001_initial_state(), 10.0, GravityModel{}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::environment
