// Coordinator-model costs: one FAMD, one three-vehicle determination (FAMD + TRIAD), one
// coordinator tick for N vehicles (relative attitudes over all triples + strategy + monitoring).
// The lockstep targets thousands of ticks per second, so a tick for N = 3 should stay ≲ 10 µs.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "coordinator/group_coordinator.hpp"
#include "coordinator/relative_attitude.hpp"
#include "vehicle/random.hpp"

namespace {

using formsim::coordinator::VehicleId;
using formsim::vehicle::Mat3;
using formsim::vehicle::Quaternion;
using formsim::vehicle::Rng;
using formsim::vehicle::Vec3;

Quaternion random_quaternion(Rng& rng) {
  return Quaternion(formsim::vehicle::Vec4(rng.gaussian(), rng.gaussian(), rng.gaussian(), rng.gaussian())).normalized();
}

struct Formation {
  std::vector<VehicleId> ids;
  std::vector<Vec3> p;
  std::vector<Quaternion> q;
  Vec3 los(std::size_t o, std::size_t t) const {
    return formsim::vehicle::attitude_matrix(q[o]) * (p[t] - p[o]).normalized();
  }
};

Formation formation(std::size_t n) {
  Rng rng(12345 + n);
  Formation f;
  for (std::size_t i = 0; i < n; ++i) {
    f.ids.push_back(static_cast<VehicleId>(i + 1));
    f.p.push_back(Vec3(100.0 * rng.uniform(), 100.0 * rng.uniform(), 100.0 * rng.uniform()));
    f.q.push_back(random_quaternion(rng));
  }
  return f;
}

void BM_Famd(benchmark::State& state) {
  Rng rng(1);
  const Mat3 a = formsim::vehicle::attitude_matrix(random_quaternion(rng));
  formsim::coordinator::FamdProblem p;
  p.v1 = Vec3(0.3, -0.5, 0.8).normalized();
  p.v2 = Vec3(-0.7, 0.1, 0.2).normalized();
  p.s = Vec3(0.2, 0.9, -0.1).normalized();
  p.w1 = a * p.v1;
  p.d = p.s.dot(a * p.v2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    auto f = formsim::coordinator::famd(p);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_Famd);

void BM_ThreeVehicleDetermination(benchmark::State& state) {
  const Formation f = formation(3);
  formsim::coordinator::TripleLos los{f.los(0, 1), f.los(0, 2), f.los(1, 0), f.los(1, 2), f.los(2, 0), f.los(2, 1), 6e-10};
  for (auto _ : state) {
    benchmark::DoNotOptimize(los);
    auto s = formsim::coordinator::solve_three_vehicles(los);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ThreeVehicleDetermination);

void BM_DetermineRelativeAttitudes(benchmark::State& state, formsim::coordinator::PairSelection pairs) {
  const Formation f = formation(static_cast<std::size_t>(state.range(0)));
  std::vector<formsim::coordinator::LosObservation> obs;
  for (std::size_t o = 0; o < f.ids.size(); ++o) {
    for (std::size_t t = 0; t < f.ids.size(); ++t) {
      if (o == t) continue;
      const Vec3 u = f.los(o, t);
      obs.push_back({f.ids[o], f.ids[t], u, 1e-10 * (Mat3::Identity() - u * u.transpose())});
    }
  }
  formsim::coordinator::RelativeAttitudeOptions options;
  options.pairs = pairs;
  for (auto _ : state) {
    auto r = formsim::coordinator::determine_relative_attitudes(f.ids, obs, 1, options);
    benchmark::DoNotOptimize(r);
  }
}
// Every pair (C(N,3) triples) and only the pairs with the chief (relative_pairs = "chief": C(N−1,2)).
BENCHMARK_CAPTURE(BM_DetermineRelativeAttitudes, all, formsim::coordinator::PairSelection::kAll)
    ->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Arg(32);
BENCHMARK_CAPTURE(BM_DetermineRelativeAttitudes, chief, formsim::coordinator::PairSelection::kWithChief)
    ->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Arg(32);

// One coordinator tick with every vehicle reporting (attitude, rate, three wheels, LOS to all others).
void BM_CoordinatorTick(benchmark::State& state, formsim::coordinator::Strategy strategy,
                        formsim::coordinator::PairSelection pairs = formsim::coordinator::PairSelection::kAll) {
  const Formation f = formation(static_cast<std::size_t>(state.range(0)));
  formsim::coordinator::CoordinatorConfig config;
  config.strategy = strategy;
  config.relative.pairs = pairs;
  config.chief = 1;
  formsim::coordinator::GroupCoordinator gc(config, f.ids);
  formsim::coordinator::TickInput in;
  for (std::size_t o = 0; o < f.ids.size(); ++o) {
    formsim::coordinator::VehicleReport r;
    r.id = f.ids[o];
    r.q_body_eci = f.q[o];
    r.wheel_speed_rad_s = {10.0, -20.0, 5.0};
    for (std::size_t t = 0; t < f.ids.size(); ++t) {
      if (o == t) continue;
      const Vec3 u = f.los(o, t);
      r.los.push_back({f.ids[o], f.ids[t], u, 1e-10 * (Mat3::Identity() - u * u.transpose())});
    }
    in.vehicles.push_back(r);
  }
  std::int64_t tick = 0;
  for (auto _ : state) {
    in.tick = tick++;
    auto out = gc.step(in);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK_CAPTURE(BM_CoordinatorTick, converse, formsim::coordinator::Strategy::kConverse)->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Arg(32);
BENCHMARK_CAPTURE(BM_CoordinatorTick, leader, formsim::coordinator::Strategy::kLeaderFollowing)->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Arg(32);
BENCHMARK_CAPTURE(BM_CoordinatorTick, converse_chief_pairs, formsim::coordinator::Strategy::kConverse,
                  formsim::coordinator::PairSelection::kWithChief)
    ->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Arg(32);

}  // namespace
