// The coordinator's geometry watch: the conditioning it reports each tick is the smallest interior
// angle of the beacon triangle (closed form from the positions), and it decides "degraded" on the
// first tick below the warning angle or with a pair lost, "restored" once above it by the hysteresis.
#include <gtest/gtest.h>

#include <cmath>

#include "coordinator/group_coordinator.hpp"
#include "coordinator/test/formation_fixture.hpp"

namespace formsim::coordinator {
namespace {

constexpr double kDeg = 0.017453292519943295;

// Vehicles 1 (0, 0, 0), 2 (100, 0, 0), 3 (50, h, 0) m: the angles at 1 and 2 are atan(h/50).
test::Formation isoceles(double h_m) {
  test::Formation f;
  f.ids = {1, 2, 3};
  f.p_eci_m = {Vec3(0, 0, 0), Vec3(100, 0, 0), Vec3(50, h_m, 0)};
  f.q_body_eci = {Quaternion(0, 0, 0, 1), Quaternion(0.1, -0.2, 0.3, 0.9).normalized(),
                  Quaternion(-0.4, 0.1, 0.2, 0.8).normalized()};
  return f;
}

TickInput input_of(const test::Formation& f, std::int64_t tick, bool drop_one_los = false) {
  TickInput in;
  in.tick = tick;
  const std::vector<LosObservation> all = f.observations(0.0, nullptr);
  for (std::size_t k = 0; k < f.ids.size(); ++k) {
    VehicleReport r;
    r.id = f.ids[k];
    r.q_body_eci = f.q_body_eci[k];
    for (const LosObservation& o : all) {
      if (o.observer != r.id) continue;
      if (drop_one_los && o.observer == 3 && o.target == 1) continue;
      r.los.push_back(o);
    }
    in.vehicles.push_back(r);
  }
  return in;
}

int count(const TickOutput& o, DecisionKind kind) {
  int n = 0;
  for (const Decision& d : o.decisions) n += d.kind == kind ? 1 : 0;
  return n;
}

TEST(GeometryWatch, ReportsTheSmallestInteriorAngleAndDecidesWithHysteresis) {
  CoordinatorConfig config;
  config.strategy = Strategy::kConverse;
  GroupCoordinator gc(config, {1, 2, 3});
  // The triangle flattens from 45° base angles to 2° and opens again; noise-free LOS, so the
  // reported angle is the geometric one to round-off (1e-9 rad).
  const double angles_deg[] = {45, 30, 15, 10.5, 9.5, 5, 2, 5, 9.5, 11, 11.9, 12.1, 20, 45};
  int degraded_at = -1, restored_at = -1;
  for (int k = 0; k < static_cast<int>(std::size(angles_deg)); ++k) {
    const double a = angles_deg[k] * kDeg;
    const TickOutput o = gc.step(input_of(isoceles(50.0 * std::tan(a)), k));
    ASSERT_TRUE(o.geometry.evaluated);
    EXPECT_EQ(o.geometry.pairs, 3);
    EXPECT_EQ(o.geometry.valid_pairs, 3) << angles_deg[k];  // every angle is above the 1° degeneracy
    EXPECT_NEAR(o.geometry.min_angle_rad, a, 1e-9) << angles_deg[k];
    if (count(o, DecisionKind::kGeometryDegraded) > 0) degraded_at = k;
    if (count(o, DecisionKind::kGeometryRestored) > 0) restored_at = k;
    EXPECT_EQ(count(o, DecisionKind::kGeometryDegraded) + count(o, DecisionKind::kGeometryRestored),
              (k == 4 || k == 11) ? 1 : 0)
        << "one decision on entering (9.5° < 10°) and one on leaving (12.1° ≥ 12°), none in between";
  }
  EXPECT_EQ(degraded_at, 4);
  EXPECT_EQ(restored_at, 11);
}

TEST(GeometryWatch, ALostLineOfSightIsDegradedAndNamesThePair) {
  CoordinatorConfig config;
  GroupCoordinator gc(config, {1, 2, 3});
  const test::Formation f = isoceles(86.6);
  EXPECT_TRUE(gc.step(input_of(f, 0)).decisions.empty());
  const TickOutput o = gc.step(input_of(f, 1, true));
  EXPECT_LT(o.geometry.valid_pairs, 3);
  EXPECT_EQ(o.geometry.min_angle_rad, 0.0);
  ASSERT_EQ(count(o, DecisionKind::kGeometryDegraded), 1);
  EXPECT_NE(o.decisions.back().reason.find("pairs valid"), std::string::npos) << o.decisions.back().reason;
  EXPECT_TRUE(o.geometry.degraded);
  const TickOutput back = gc.step(input_of(f, 2));
  EXPECT_EQ(count(back, DecisionKind::kGeometryRestored), 1);
  EXPECT_FALSE(back.geometry.degraded);
}

TEST(GeometryWatch, FewerThanThreeVehiclesIsNotWatched) {
  GroupCoordinator gc(CoordinatorConfig{}, {1, 2});
  test::Formation f = isoceles(10.0);
  f.ids = {1, 2};
  f.p_eci_m.pop_back();
  f.q_body_eci.pop_back();
  const TickOutput o = gc.step(input_of(f, 0));
  EXPECT_FALSE(o.geometry.evaluated);
  EXPECT_TRUE(o.decisions.empty());
}

TEST(GeometryWatch, ParametersAreValidated) {
  CoordinatorConfig c;
  c.monitoring.geometry_warning_angle_rad = -0.1;
  EXPECT_THROW(GroupCoordinator(c, {1, 2, 3}), std::invalid_argument);
  c.monitoring.geometry_warning_angle_rad = 0.1;
  c.monitoring.geometry_hysteresis = 0.5;
  EXPECT_THROW(GroupCoordinator(c, {1, 2, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::coordinator
