// Relative attitude determination, Santos, §VI and §VIII "Relative Attitude".
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "coordinator/relative_attitude.hpp"
#include "coordinator/test/formation_fixture.hpp"
#include "vehicle/measurements.hpp"

namespace formsim::coordinator {
namespace {

using test::deg;
using test::Formation;
using test::relative_truth;
using vehicle::angle_between;
using vehicle::Rng;

constexpr double kPi = 3.14159265358979323846;

double pair_error(const RelativeAttitudeResult& r, const Formation& f, std::size_t i, std::size_t j) {
  const auto q = r.relative(f.ids[i], f.ids[j]);
  EXPECT_TRUE(q.has_value());
  if (!q) return 1.0;
  return angle_between(*q, relative_truth(f.q_body_eci[i], f.q_body_eci[j]));
}

// The three relative attitudes of the seed's Figure 15: q̄21, q̄13, q̄32 (indices into the formation).
constexpr std::array<std::array<std::size_t, 2>, 3> kSeedPairs = {{{1, 0}, {0, 2}, {2, 1}}};

TEST(RelativeAttitude, SeedAttitudesRecoveredExactlyFromNoiseFreeLos) {
  // GIVEN the §VIII attitudes q̄1, q̄2, q̄3 on a triangle we chose, WHEN the LOS they would measure are
  // processed, THEN q̄21, q̄13, q̄32 come back to round-off, whichever vehicle is the chief.
  const Formation f = test::seed_formation();
  const auto obs = f.observations(0.0, nullptr);
  for (VehicleId chief : {1u, 2u, 3u}) {
    const RelativeAttitudeResult r = determine_relative_attitudes(f.ids, obs, chief);
    ASSERT_EQ(r.pairs.size(), 3u);
    for (const auto& ij : kSeedPairs) {
      // 1e-12 rad: round-off (1e-16) amplified by 1/sin of the smallest interior angle (≈ 2) and by
      // the chain FAMD → TRIAD → composition; three orders of margin.
      EXPECT_LT(pair_error(r, f, ij[0], ij[1]), 1e-12) << "chief " << chief;
    }
    for (const PairAttitude& p : r.pairs) {
      EXPECT_EQ(p.status, PairStatus::kOk);
      EXPECT_EQ(p.vehicle_set[0], chief);
      EXPECT_EQ(p.sets_tried, 1);
    }
    ASSERT_EQ(r.sets.size(), 1u);
    EXPECT_EQ(r.sets[0].status, SetStatus::kOk);
    EXPECT_LT(std::abs(r.sets[0].closure_rad), 1e-14);  // interior angles sum to π, to round-off
  }
}

TEST(RelativeAttitude, FamdArgumentIsMinusOneForEveryTriangle) {
  // The reason the coplanar branch policy exists: for three vehicles with parallel beams, eq. 80's
  // arccos argument is exactly −1 (the FAMD cones are tangent), so the two branches coincide and
  // eq. 81 has nothing to choose. Checked on 500 random triangles and attitudes.
  Rng rng(31);
  double worst_rho = 0.0;
  double worst_branch_split = 0.0;
  int literal_ok = 0;
  int redraws = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Formation f;
    TripleLos los;
    TripleSolution s;
    do {  // a nearly collinear draw (kDegenerate) is drawn again, a bounded number of times
      f = test::random_formation(3, rng);
      los = TripleLos{f.los_body(0, 1), f.los_body(0, 2), f.los_body(1, 0),
                      f.los_body(1, 2), f.los_body(2, 0), f.los_body(2, 1), 0.0};
      s = solve_three_vehicles(los);
    } while (s.status == SetStatus::kDegenerate && ++redraws < 50);
    ASSERT_EQ(s.status, SetStatus::kOk);
    worst_rho = std::max(worst_rho, std::abs(s.famd_rho + 1.0));
    // Literal eq. 79–81 on the same data: both branches are (nearly) the same attitude.
    FamdProblem p;
    p.w1 = los.u_d2_d1;
    p.v1 = -los.u_d1_d2;
    p.s = -los.u_d2_c;
    p.v2 = -los.u_d1_c;
    p.d = std::clamp(los.u_c_d2.dot(los.u_c_d1), -1.0, 1.0);
    const FamdSolution lit = famd(p);
    if (lit.status == FamdStatus::kOk) {
      ++literal_ok;
      worst_branch_split = std::max(worst_branch_split, angle_between(lit.q[0], lit.q[1]));
    } else {
      EXPECT_EQ(lit.status, FamdStatus::kNoSolution);  // round-off put ρ a hair below −1 − 1e-12
    }
    EXPECT_LT(pair_error(determine_relative_attitudes(f.ids, f.observations(0.0, nullptr), 1), f, 1, 0), 1e-11);
  }
  // 1e-10: ρ is a ratio of O(1) round-off-level quantities (1e-16) divided by B ≥ sin²(1°) ≈ 3e-4.
  EXPECT_LT(worst_rho, 1e-10);
  // arccos(−1 + ε) ≈ π − √(2ε): round-off ε ~ 1e-13 splits the branches by up to ~1e-6 rad. That
  // is the √-sensitivity of the literal branches; the coplanar choice does not have it.
  EXPECT_LT(worst_branch_split, 1e-5);
  // Random triangles are rarely near-collinear (the generator keeps every angle ≥ a few degrees),
  // and ρ falls a hair below −1 for about half of them: neither may empty the checks above.
  EXPECT_LT(redraws, 50);
  EXPECT_GT(literal_ok, 100) << "the literal branches were compared on too few draws";
  std::printf("[ figure ] |rho + 1| worst %.2e; literal branch split on noise-free data worst %.2e rad\n", worst_rho,
              worst_branch_split);
}

// ---- Monte Carlo against first-order error propagation ----

// The 12 noise parameters: 2 tangent components for each of the 6 LOS (Formation::observations order).
std::vector<LosObservation> perturbed(const Formation& f, const Eigen::Matrix<double, 12, 1>& delta, double sigma) {
  std::vector<LosObservation> obs = f.observations(0.0, nullptr);
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const Vec3 u = obs[k].u_observer;
    const Vec3 e1 = u.unitOrthogonal();
    const Vec3 e2 = u.cross(e1);
    obs[k].u_observer = (u + delta[2 * static_cast<int>(k)] * e1 + delta[2 * static_cast<int>(k) + 1] * e2).normalized();
    obs[k].covariance_observer = sigma * sigma * (Mat3::Identity() - u * u.transpose());
  }
  return obs;
}

Vec3 error_vector(const RelativeAttitudeResult& r, const Formation& f, std::size_t i, std::size_t j) {
  const Quaternion q = *r.relative(f.ids[i], f.ids[j]);
  return vehicle::rotation_vector(vehicle::compose(q, vehicle::inverse(relative_truth(f.q_body_eci[i], f.q_body_eci[j]))));
}

struct McResult {
  std::array<double, 3> rms{};  // rad, per kSeedPairs
  int failures = 0;
};

McResult monte_carlo(const Formation& f, double sigma, int runs, std::uint64_t seed, const RelativeAttitudeOptions& o) {
  Rng rng(seed);
  McResult m;
  std::array<double, 3> sum{};
  int ok = 0;
  for (int run = 0; run < runs; ++run) {
    Eigen::Matrix<double, 12, 1> delta;
    for (int k = 0; k < 12; ++k) delta[k] = rng.gaussian(sigma);
    const RelativeAttitudeResult r = determine_relative_attitudes(f.ids, perturbed(f, delta, sigma), 1, o);
    if (!r.pairs[0].valid) {
      ++m.failures;
      continue;
    }
    ++ok;
    for (std::size_t p = 0; p < 3; ++p) sum[p] += error_vector(r, f, kSeedPairs[p][0], kSeedPairs[p][1]).squaredNorm();
  }
  for (std::size_t p = 0; p < 3; ++p) m.rms[p] = ok > 0 ? std::sqrt(sum[p] / ok) : 0.0;
  return m;
}

// First-order prediction: J = ∂(error vector)/∂δ by central differences, RMS = σ √tr(J Jᵀ).
std::array<double, 3> first_order_rms(const Formation& f, double sigma) {
  constexpr double h = 1e-7;  // truncation O(h²) ~ 1e-14, round-off O(1e-16/h) ~ 1e-9 relative
  std::array<Eigen::Matrix<double, 3, 12>, 3> jac;
  for (int k = 0; k < 12; ++k) {
    Eigen::Matrix<double, 12, 1> plus = Eigen::Matrix<double, 12, 1>::Zero();
    plus[k] = h;
    // Covariance of σ so that the closure test accepts the ±h perturbations.
    const RelativeAttitudeResult rp = determine_relative_attitudes(f.ids, perturbed(f, plus, sigma), 1);
    const RelativeAttitudeResult rm = determine_relative_attitudes(f.ids, perturbed(f, -plus, sigma), 1);
    for (std::size_t p = 0; p < 3; ++p) {
      jac[p].col(k) = (error_vector(rp, f, kSeedPairs[p][0], kSeedPairs[p][1]) -
                       error_vector(rm, f, kSeedPairs[p][0], kSeedPairs[p][1])) / (2.0 * h);
    }
  }
  std::array<double, 3> rms{};
  for (std::size_t p = 0; p < 3; ++p) rms[p] = sigma * std::sqrt((jac[p] * jac[p].transpose()).trace());
  return rms;
}

TEST(RelativeAttitude, MonteCarloMatchesFirstOrderPropagationAndScalesLinearly) {
  // GIVEN the §VIII formation and LOS noise σ = 10 µrad per axis (2 arcsec, a good focal-plane
  // detector; the seed gives no σ), WHEN 4000 noisy sets are processed, THEN each RMS error matches
  // σ √tr(J Jᵀ) and 10σ gives 10× the error.
  const Formation f = test::seed_formation();
  constexpr double sigma = 1e-5;
  constexpr int runs = 4000;
  const RelativeAttitudeOptions o;
  const McResult m1 = monte_carlo(f, sigma, runs, 101, o);
  const McResult m10 = monte_carlo(f, 10.0 * sigma, runs, 202, o);
  const std::array<double, 3> pred = first_order_rms(f, sigma);
  EXPECT_EQ(m1.failures, 0);  // a 6σ closure test rejects ~1e-9 of the sets
  EXPECT_EQ(m10.failures, 0);
  const char* names[3] = {"21", "13", "32"};
  for (std::size_t p = 0; p < 3; ++p) {
    // The mean of |e|² over N runs has relative standard deviation ≤ √(2/N) = 2.2 % (Gaussian e);
    // 5 of those on the mean square is 11 %, i.e. ±5.6 % on the RMS.
    EXPECT_NEAR(m1.rms[p] * m1.rms[p] / (pred[p] * pred[p]), 1.0, 5.0 * std::sqrt(2.0 / runs)) << names[p];
    // Ratio of two independent RMS estimates: ±(5 · 1.6 %) on it.
    EXPECT_NEAR(m10.rms[p] / m1.rms[p], 10.0, 10.0 * 5.0 * std::sqrt(1.0 / runs)) << names[p];
    std::printf("[ figure ] sigma %.0e rad: RMS err %s = %.5f deg (first order %.5f deg); at 10 sigma %.5f deg\n",
                sigma, names[p], deg(m1.rms[p]), deg(pred[p]), deg(m10.rms[p]));
  }
}

TEST(RelativeAttitude, LiteralEq81BranchFailsHalfTheTimeAndErrsAsSqrtSigma) {
  // The seed's literal eq. 79–81 on the same noisy data: ρ lands beyond −1 half the time (eq. 79
  // fails; the seed then needs "another set"), and when it does not, either branch is off by
  // O(√σ): 100× the noise gives only ~10× the error. The coplanar choice is O(σ) (test above).
  const Formation f = test::seed_formation();
  RelativeAttitudeOptions literal;
  literal.branch_policy = BranchPolicy::kSeedEq81;
  constexpr int runs = 4000;
  const McResult a = monte_carlo(f, 1e-6, runs, 303, literal);
  const McResult b = monte_carlo(f, 1e-4, runs, 404, literal);
  const McResult coplanar = monte_carlo(f, 1e-6, runs, 303, RelativeAttitudeOptions{});
  // Binomial(4000, ½): standard deviation 0.8 %; ±5 % is > 6 of them.
  EXPECT_NEAR(static_cast<double>(a.failures) / runs, 0.5, 0.05);
  EXPECT_NEAR(static_cast<double>(b.failures) / runs, 0.5, 0.05);
  for (std::size_t p = 0; p < 3; ++p) {
    const double ratio = b.rms[p] / a.rms[p];
    // √100 = 10; statistical spread of each RMS is ~2 % over ~2000 successes; [8, 12.5] also
    // excludes linear scaling (100) by far.
    EXPECT_GT(ratio, 8.0);
    EXPECT_LT(ratio, 12.5);
    EXPECT_GT(a.rms[p], 20.0 * coplanar.rms[p]);  // √σ ≫ σ at σ = 1 µrad
    std::printf("[ figure ] literal eq.81: fail %.3f / %.3f; RMS err %.5f deg at 1e-6, %.5f deg at 1e-4 (ratio %.2f); "
                "coplanar %.6f deg at 1e-6\n",
                static_cast<double>(a.failures) / runs, static_cast<double>(b.failures) / runs, deg(a.rms[p]),
                deg(b.rms[p]), ratio, deg(coplanar.rms[p]));
  }
}

// ---- N > 3 ----

double interior_sine(const Formation& f, std::size_t at, std::size_t a, std::size_t b) {
  const Vec3 x = (f.p_eci_m[a] - f.p_eci_m[at]).normalized();
  const Vec3 y = (f.p_eci_m[b] - f.p_eci_m[at]).normalized();
  return x.cross(y).norm();
}

TEST(RelativeAttitude, SixVehiclesEveryPairFromItsBestTriple) {
  // GIVEN six vehicles at random positions and attitudes, THEN all 15 pairs are exact, and each
  // comes from the triple that maximises the smallest interior-angle sine (computed here from the
  // positions, independently), chief 1 playing the chief when it is a member.
  Rng rng(41);
  for (int trial = 0; trial < 20; ++trial) {
    const Formation f = test::random_formation(6, rng);
    const RelativeAttitudeResult r = determine_relative_attitudes(f.ids, f.observations(0.0, nullptr), 1);
    ASSERT_EQ(r.pairs.size(), 15u);
    ASSERT_EQ(r.sets.size(), 20u);
    for (const PairAttitude& p : r.pairs) {
      const std::size_t i = p.first - 1;
      const std::size_t j = p.second - 1;
      double best = -1.0;
      std::size_t best_k = 0;
      for (std::size_t k = 0; k < 6; ++k) {
        if (k == i || k == j) continue;
        const double q =
            std::min({interior_sine(f, i, j, k), interior_sine(f, j, i, k), interior_sine(f, k, i, j)});
        if (q < std::sin(1.0 / 57.29577951308232)) continue;  // degenerate sets are not eligible
        if (q > best + 1e-12) {  // noise-free measured and true angles agree to ~1e-15
          best = q;
          best_k = k;
        }
      }
      ASSERT_GT(best, 0.0);
      ASSERT_TRUE(p.valid);
      std::array<VehicleId, 3> used = p.vehicle_set;
      if (std::find(used.begin(), used.end(), 1u) != used.end()) {
        EXPECT_EQ(used[0], 1u);  // the formation chief plays the chief when it is a member
        EXPECT_LT(used[1], used[2]);
      } else {
        EXPECT_TRUE(used[0] < used[1] && used[1] < used[2]);  // otherwise lowest id, then ascending
      }
      std::sort(used.begin(), used.end());
      std::array<VehicleId, 3> expect = {p.first, p.second, static_cast<VehicleId>(best_k + 1)};
      std::sort(expect.begin(), expect.end());
      EXPECT_EQ(used, expect) << "pair " << p.first << "," << p.second;
      EXPECT_NEAR(p.quality, best, 1e-12);
      EXPECT_LT(pair_error(r, f, i, j), 1e-11);  // round-off through one triple; random geometry ≥ 1°
    }
  }
}

TEST(RelativeAttitude, InconsistentSetFallsBackToAnotherSet) {
  // GIVEN four vehicles where vehicle 2's LOS to 3 is wrong by 3° in the triangle plane, THEN the two
  // triples containing the 2–3 line fail the closure test, every other pair is still exact from
  // {1,2,4}, {1,3,4} or {2,3,4}… and the pair {2,3} has no valid set.
  Rng rng(51);
  const Formation f = test::random_formation(4, rng);
  auto obs = f.observations(0.0, nullptr);
  for (LosObservation& o : obs) {
    if (o.observer == 2 && o.target == 3) {
      // Rotate about the normal of the plane (2, 3, 1) in 2's axes: changes the interior angle at 2.
      const Vec3 n = f.los_body(1, 2).cross(f.los_body(1, 0)).normalized();
      o.u_observer = vehicle::attitude_matrix(vehicle::from_axis_angle(n, 0.05236)) * o.u_observer;
    }
  }
  const RelativeAttitudeResult r = determine_relative_attitudes(f.ids, obs, 1);
  int inconsistent = 0;
  for (const SetReport& s : r.sets) {
    std::array<VehicleId, 3> v = s.vehicles;
    std::sort(v.begin(), v.end());
    const bool has23 = (v[0] == 2 || v[1] == 2) && (v[1] == 3 || v[2] == 3);
    if (has23) {
      EXPECT_EQ(s.status, SetStatus::kInconsistent);
      ++inconsistent;
    } else {
      EXPECT_EQ(s.status, SetStatus::kOk);
    }
  }
  EXPECT_EQ(inconsistent, 2);
  for (const PairAttitude& p : r.pairs) {
    if (p.first == 2 && p.second == 3) {
      EXPECT_FALSE(p.valid);
      EXPECT_EQ(p.status, PairStatus::kNoValidSet);
      continue;
    }
    ASSERT_TRUE(p.valid) << p.first << "," << p.second;
    const auto& v = p.vehicle_set;
    const bool uses23 = std::find(v.begin(), v.end(), 2u) != v.end() && std::find(v.begin(), v.end(), 3u) != v.end();
    EXPECT_FALSE(uses23);
    EXPECT_LT(pair_error(r, f, p.first - 1, p.second - 1), 1e-11);
  }
  // The pair {1,2} cannot use {1,2,3}; it must come from {1,2,4}.
  const PairAttitude* p12 = r.pair(1, 2);
  ASSERT_NE(p12, nullptr);
  std::array<VehicleId, 3> used = p12->vehicle_set;
  std::sort(used.begin(), used.end());
  EXPECT_EQ(used, (std::array<VehicleId, 3>{1, 2, 4}));
}

TEST(RelativeAttitude, MissingLosAndDegenerateGeometry) {
  Rng rng(61);
  Formation f = test::random_formation(3, rng);
  auto obs = f.observations(0.0, nullptr);
  obs.erase(std::remove_if(obs.begin(), obs.end(), [](const LosObservation& o) { return o.observer == 3 && o.target == 1; }),
            obs.end());
  RelativeAttitudeResult r = determine_relative_attitudes(f.ids, obs, 1);
  EXPECT_EQ(r.pair(1, 3)->status, PairStatus::kNoLos);
  EXPECT_EQ(r.pair(1, 2)->status, PairStatus::kNoValidSet);
  EXPECT_EQ(r.sets[0].status, SetStatus::kMissingLos);
  EXPECT_FALSE(r.relative(1, 2).has_value());

  // Collinear: vehicle 3 on the line 1–2 (0.1° off it): below the 1° degeneracy limit.
  f.p_eci_m[2] = f.p_eci_m[0] + 0.5 * (f.p_eci_m[1] - f.p_eci_m[0]) +
                 0.001 * (f.p_eci_m[1] - f.p_eci_m[0]).norm() * (f.p_eci_m[1] - f.p_eci_m[0]).unitOrthogonal();
  r = determine_relative_attitudes(f.ids, f.observations(0.0, nullptr), 1);
  EXPECT_EQ(r.sets[0].status, SetStatus::kDegenerate);
  EXPECT_FALSE(r.pair(1, 2)->valid);
  EXPECT_THROW(determine_relative_attitudes({2, 1, 3}, obs, 1), std::invalid_argument);
}

TEST(RelativeAttitude, BeaconReadingToBodyLos) {
  // GIVEN a detector mounted with A(q̄_sensor_body), a body LOS b seen as A b in sensor axes with
  // covariance Ω, THEN los_from_beacon returns b and Aᵀ Ω A (b in its null space).
  Rng rng(71);
  for (int i = 0; i < 50; ++i) {
    const Quaternion q_sb = test::random_quaternion(rng);
    const Vec3 b = test::random_unit(rng);
    const Mat3 a = vehicle::attitude_matrix(q_sb);
    vehicle::BeaconReading reading;
    reading.valid = true;
    reading.target_vehicle = 4;
    reading.los_sensor = a * b;
    reading.covariance = 1e-10 * (Mat3::Identity() - (a * b) * (a * b).transpose());
    reading.mounting.q_sensor_body = q_sb;
    const auto o = los_from_beacon(2, reading);
    ASSERT_TRUE(o.has_value());
    EXPECT_EQ(o->observer, 2u);
    EXPECT_EQ(o->target, 4u);
    EXPECT_LT((o->u_observer - b).norm(), 1e-15);
    EXPECT_LT((o->covariance_observer * b).norm(), 1e-24);  // 1e-10 × round-off
    EXPECT_NEAR(o->covariance_observer.trace(), 2e-10, 1e-24);
  }
  vehicle::BeaconReading invalid;
  EXPECT_FALSE(los_from_beacon(1, invalid).has_value());
}

TEST(RelativeAttitude, SameInputSameBits) {
  Rng rng(81);
  const Formation f = test::random_formation(6, rng);
  Rng noise(82);
  const auto obs = f.observations(1e-5, &noise);
  const RelativeAttitudeResult a = determine_relative_attitudes(f.ids, obs, 2);
  const RelativeAttitudeResult b = determine_relative_attitudes(f.ids, obs, 2);
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t k = 0; k < a.pairs.size(); ++k) {
    EXPECT_EQ(std::memcmp(a.pairs[k].q_second_first.coeffs().data(), b.pairs[k].q_second_first.coeffs().data(),
                          4 * sizeof(double)),
              0);
    EXPECT_EQ(a.pairs[k].vehicle_set, b.pairs[k].vehicle_set);
  }
}

TEST(RelativeAttitude, ChiefPairsAreTheBitsOfTheAllPairsResult) {
  // relative_pairs = "chief" solves only the pairs (chief, v), from the triples containing the chief.
  // The rule (best triple, ties by ascending k, fallbacks) is the same, so each of those pairs must
  // be the all-pairs result bit for bit: with noise, an inconsistent LOS, missing LOS, any chief.
  Rng rng(91);
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial) % 8;  // 3..10 vehicles
    const Formation f = test::random_formation(n, rng);
    Rng noise(92 + static_cast<std::uint64_t>(trial));
    auto obs = f.observations(1e-4, &noise);
    if (trial % 3 == 1) obs.erase(obs.begin() + static_cast<std::ptrdiff_t>(obs.size() / 2));  // one LOS missing
    if (trial % 3 == 2) obs[1].u_observer = vehicle::attitude_matrix(vehicle::from_axis_angle(Vec3::UnitZ(), 0.05)) * obs[1].u_observer;
    const VehicleId chief = f.ids[static_cast<std::size_t>(trial) % n];
    RelativeAttitudeOptions only_chief;
    only_chief.pairs = PairSelection::kWithChief;
    const RelativeAttitudeResult all = determine_relative_attitudes(f.ids, obs, chief);
    const RelativeAttitudeResult mine = determine_relative_attitudes(f.ids, obs, chief, only_chief);
    ASSERT_EQ(mine.pairs.size(), n - 1);
    ASSERT_EQ(mine.sets.size(), (n - 1) * (n - 2) / 2);  // the triples containing the chief
    for (std::size_t k = 0; k < mine.pairs.size(); ++k) {
      const PairAttitude& p = mine.pairs[k];
      EXPECT_TRUE(p.first == chief || p.second == chief);
      if (k > 0) {
        EXPECT_LT(std::make_pair(mine.pairs[k - 1].first, mine.pairs[k - 1].second), std::make_pair(p.first, p.second));
      }
      const PairAttitude* q = all.pair(p.first, p.second);
      ASSERT_NE(q, nullptr);
      EXPECT_EQ(p.status, q->status) << "trial " << trial << " pair " << p.first << "," << p.second;
      EXPECT_EQ(p.valid, q->valid);
      EXPECT_EQ(p.vehicle_set, q->vehicle_set);
      EXPECT_EQ(p.sets_tried, q->sets_tried);
      EXPECT_EQ(std::memcmp(p.q_second_first.coeffs().data(), q->q_second_first.coeffs().data(), 4 * sizeof(double)), 0);
      EXPECT_EQ(std::memcmp(&p.quality, &q->quality, sizeof(double)), 0);
    }
    for (const SetReport& r : mine.sets) EXPECT_EQ(r.vehicles[0], chief);  // the chief plays the chief
  }
  // A chief that is not among the vehicles: no pair.
  const Formation f = test::random_formation(4, rng);
  RelativeAttitudeOptions only_chief;
  only_chief.pairs = PairSelection::kWithChief;
  EXPECT_TRUE(determine_relative_attitudes(f.ids, f.observations(0.0, nullptr), 99, only_chief).pairs.empty());
}

}  // namespace
}  // namespace formsim::coordinator
