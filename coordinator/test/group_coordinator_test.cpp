// The group coordinator driving a simulated group: each vehicle moves a fraction α of the way to its
// target per tick (first-order attitude dynamics), LOS come from the true geometry.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>

#include "coordinator/group_attitude.hpp"
#include "coordinator/group_coordinator.hpp"
#include "coordinator/test/formation_fixture.hpp"

namespace formsim::coordinator {
namespace {

using test::Formation;
using vehicle::angle_between;
using vehicle::compose;
using vehicle::Rng;
using vehicle::slerp;

constexpr double kAlpha = 0.1;  // fraction of the way to the target per tick (dt = 1 s)
constexpr double kDeg = 0.017453292519943295;

class GroupSim {
 public:
  GroupSim(Formation f, const CoordinatorConfig& config, std::vector<bool> inertial, double los_sigma = 0.0,
           std::uint64_t seed = 1)
      : f_(std::move(f)), inertial_(std::move(inertial)), alive_(f_.ids.size(), true),
        w_(f_.ids.size(), Vec3::Zero()), wheels_(f_.ids.size(), std::vector<double>{0.0, 0.0, 0.0}),
        diverged_(f_.ids.size(), false), estimator_(f_.ids.size(), EstimatorKind::kMekf),
        silent_(f_.ids.size(), false), los_lost_(f_.ids.size(), false), sigma_(los_sigma), rng_(seed), gc_(config, f_.ids) {}

  // Kills vehicle id (it stops reporting) and declares it lost this tick.
  void lose(VehicleId id) {
    alive_[index(id)] = false;
    pending_lost_.push_back(id);
  }

  TickInput input() {
    TickInput in;
    in.tick = tick_;
    in.lost = pending_lost_;
    in.estimator_requests = pending_requests_;
    std::vector<LosObservation> all = f_.observations(sigma_, sigma_ > 0.0 ? &rng_ : nullptr);
    for (std::size_t k = 0; k < f_.ids.size(); ++k) {
      if (!alive_[k] || silent_[k]) continue;
      VehicleReport r;
      r.id = f_.ids[k];
      r.has_inertial_attitude = inertial_[k];
      r.q_body_eci = inertial_[k] ? f_.q_body_eci[k] : Quaternion(0.0, 0.0, 0.0, 0.0);
      r.w_body_rad_s = w_[k];
      r.wheel_speed_rad_s = wheels_[k];
      r.health.estimator_diverged = diverged_[k];
      r.health.los_lost = los_lost_[k];
      r.active_estimator = estimator_[k];
      for (const LosObservation& o : all) {
        if (o.observer == r.id && alive_[index(o.target)]) r.los.push_back(o);
      }
      in.vehicles.push_back(r);
    }
    return in;
  }

  TickOutput step() {
    const TickOutput out = gc_.step(input());
    pending_lost_.clear();
    pending_requests_.clear();
    apply(out);
    ++tick_;
    return out;
  }

  void apply(const TickOutput& out) {
    for (const VehicleCommand& c : out.commands) {
      const std::size_t k = index(c.vehicle);
      if (!alive_[k]) continue;
      const Quaternion before = f_.q_body_eci[k];
      std::optional<Quaternion> target;
      if (c.frame == TargetFrame::kAbsolute && c.target_valid) target = c.q_body_ref;
      // Relative: the deputy nulls the measured q̄_{d,c}, i.e. heads for q̄_{d,c}⁻¹ ⊗ q̄_d (= q̄_c).
      if (c.frame == TargetFrame::kRelative && c.relative_source != RelativeSource::kNone) {
        target = compose(c.q_body_chief_measured.conjugate(), f_.q_body_eci[k]);
      }
      if (target) f_.q_body_eci[k] = slerp(f_.q_body_eci[k], *target, kAlpha);
      w_[k] = vehicle::rotation_vector(compose(f_.q_body_eci[k], before.conjugate()));  // per 1 s tick
    }
  }

  std::size_t index(VehicleId id) const {
    for (std::size_t k = 0; k < f_.ids.size(); ++k) {
      if (f_.ids[k] == id) return k;
    }
    ADD_FAILURE() << "no vehicle " << id;
    return 0;
  }

  std::vector<Quaternion> alive_attitudes() const {
    std::vector<Quaternion> q;
    for (std::size_t k = 0; k < f_.ids.size(); ++k) {
      if (alive_[k]) q.push_back(f_.q_body_eci[k]);
    }
    return q;
  }

  Formation f_;
  std::vector<bool> inertial_;
  std::vector<bool> alive_;
  std::vector<Vec3> w_;
  std::vector<std::vector<double>> wheels_;
  std::vector<bool> diverged_;
  std::vector<EstimatorKind> estimator_;
  std::vector<bool> silent_;
  std::vector<bool> los_lost_;  // the vehicle flags its LOS as lost (and still sends them)
  std::vector<VehicleId> pending_lost_;
  std::vector<EstimatorRequest> pending_requests_;
  double sigma_;
  Rng rng_;
  GroupCoordinator gc_;
  std::int64_t tick_ = 0;
};

CoordinatorConfig config_for(Strategy s) {
  CoordinatorConfig c;
  c.strategy = s;
  c.chief = 1;
  c.chief_settled_dwell_ticks = 20;
  return c;
}

const VehicleCommand& command(const TickOutput& out, VehicleId id) {
  for (const VehicleCommand& c : out.commands) {
    if (c.vehicle == id) return c;
  }
  ADD_FAILURE() << "no command for " << id;
  return out.commands.front();
}

// Convergence tolerance: after 400 ticks the errors have decayed by 0.9^400 ≈ 5e-19 (first-order
// dynamics, or (1 − 1.5α)^k for converse); what is left is round-off of the slerp steps (~1e-15
// rad per step, a few hundred steps): 1e-12 rad.
constexpr double kConverged = 1e-12;

TEST(GroupCoordinator, IndependentAllReachTheTarget) {
  const CoordinatorConfig config = config_for(Strategy::kIndependent);
  GroupSim sim(test::seed_formation(), config, {true, true, true});
  for (int k = 0; k < 400; ++k) {
    const TickOutput out = sim.step();
    EXPECT_TRUE(out.decisions.empty());
    for (const VehicleCommand& c : out.commands) {
      EXPECT_EQ(c.kind, TargetKind::kAbsoluteTarget);
      EXPECT_LT(angle_between(c.q_body_ref, config.q_target_eci), 1e-15);
    }
  }
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, config.q_target_eci), kConverged);
}

TEST(GroupCoordinator, LeaderFollowingDeputiesWithoutInertialAttitude) {
  // GIVEN deputies 2, 3 without inertial attitude, THEN they align with the chief using the LOS
  // relative attitude only; the coordinator supplies q̄_d = q̄_{d,c} ⊗ q̄_c, exact for noise-free LOS.
  const CoordinatorConfig config = config_for(Strategy::kLeaderFollowing);
  GroupSim sim(test::seed_formation(), config, {true, false, false});
  double worst_supplied = 0.0;
  double worst_relative = 0.0;
  for (int k = 0; k < 400; ++k) {
    const std::vector<Quaternion> truth = sim.f_.q_body_eci;
    const TickOutput out = sim.step();
    EXPECT_TRUE(out.decisions.empty());
    EXPECT_EQ(command(out, 1).kind, TargetKind::kAbsoluteTarget);
    for (VehicleId d : {2u, 3u}) {
      const VehicleCommand& c = command(out, d);
      EXPECT_EQ(c.kind, TargetKind::kAlignWithChief);
      EXPECT_EQ(c.frame, TargetFrame::kRelative);
      EXPECT_EQ(c.reference_vehicle, 1u);
      ASSERT_EQ(c.relative_source, RelativeSource::kLos);
      ASSERT_TRUE(c.supplied_attitude_valid);
      EXPECT_EQ(c.attitude_source, AttitudeSource::kFromChief);
      worst_relative = std::max(worst_relative, angle_between(c.q_body_chief_measured,
                                                              test::relative_truth(truth[d - 1], truth[0])));
      worst_supplied = std::max(worst_supplied, angle_between(c.q_supplied_body_eci, truth[d - 1]));
    }
  }
  // 1e-11 rad: noise-free LOS, round-off through one triple (see relative_attitude_test).
  EXPECT_LT(worst_relative, 1e-11);
  EXPECT_LT(worst_supplied, 1e-11);
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, config.q_target_eci), kConverged);
  std::printf("[ figure ] leader following: worst relative %.2e rad, worst supplied attitude %.2e rad\n", worst_relative,
              worst_supplied);
}

TEST(GroupCoordinator, ChiefFirstDeputiesHoldThenAlign) {
  const CoordinatorConfig config = config_for(Strategy::kChiefFirst);
  GroupSim sim(test::seed_formation(), config, {true, true, false});
  const std::vector<Quaternion> initial = sim.f_.q_body_eci;
  // Independent prediction of the switch tick: the first tick at which the chief's reported error and
  // rate are below the thresholds, plus the dwell, minus one (that tick counts).
  std::optional<std::int64_t> first_settled;
  std::optional<std::int64_t> switched;
  for (int k = 0; k < 500; ++k) {
    const TickInput in = sim.input();
    const VehicleReport& chief = in.vehicles[0];
    const bool settled = angle_between(chief.q_body_eci, config.q_target_eci) < config.chief_settled_angle_rad &&
                         chief.w_body_rad_s.norm() < config.chief_settled_rate_rad_s;
    if (settled && !first_settled) first_settled = k;
    const TickOutput out = sim.step();
    for (const Decision& d : out.decisions) {
      EXPECT_EQ(d.kind, DecisionKind::kPhaseChange);
      EXPECT_FALSE(switched.has_value());
      switched = d.tick;
    }
    if (!switched) {
      EXPECT_EQ(out.phase, Phase::kChiefManoeuvre);
      for (VehicleId d : {2u, 3u}) {
        EXPECT_EQ(command(out, d).kind, TargetKind::kHold);
        // Held at the attitude of the phase start; 1e-12 for the renormalisation in slerp(q, q, α).
        EXPECT_LT(angle_between(sim.f_.q_body_eci[d - 1], initial[d - 1]), 1e-12);
      }
    } else {
      EXPECT_EQ(out.phase, Phase::kDeputiesAlign);
    }
  }
  ASSERT_TRUE(first_settled.has_value());
  ASSERT_TRUE(switched.has_value());
  EXPECT_EQ(*switched, *first_settled + config.chief_settled_dwell_ticks - 1);
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, config.q_target_eci), kConverged);
  std::printf("[ figure ] chief first: chief settled at tick %lld, deputies released at tick %lld\n",
              static_cast<long long>(*first_settled), static_cast<long long>(*switched));
}

// Runs a converse group to the end; returns the switch tick.
std::int64_t run_converse(GroupSim& sim, int ticks, std::optional<std::pair<int, VehicleId>> loss = std::nullopt) {
  std::optional<std::int64_t> switched;
  std::optional<Quaternion> latched;
  for (int k = 0; k < ticks; ++k) {
    if (loss && loss->first == k) sim.lose(loss->second);
    const std::vector<Quaternion> before = sim.alive_attitudes();
    const double spread = max_pairwise_separation(before);
    const TickOutput out = sim.step();
    bool switch_now = false;
    for (const Decision& d : out.decisions) {
      if (d.kind == DecisionKind::kPhaseChange) switch_now = true;
    }
    if (switch_now) {
      EXPECT_FALSE(switched.has_value());
      switched = k;
      // The switch happens at the first tick whose separations are all < 1°.
      EXPECT_LT(spread, 1.0 * kDeg);
      latched = out.commands.front().q_body_ref;
      // q̄_w of the attitudes at that tick; 1e-11 rad because vehicles without inertial attitude
      // enter through q̄_{v,c} ⊗ q̄_c (round-off of one LOS triple), not their true attitude.
      EXPECT_LT(angle_between(*latched, average_attitude(before)), 1e-11);
    } else if (!switched) {
      EXPECT_GE(spread, 1.0 * kDeg);
      EXPECT_EQ(out.phase, Phase::kConverse);
    }
    if (switched) {
      EXPECT_EQ(out.phase, Phase::kAverage);
      for (const VehicleCommand& c : out.commands) {
        EXPECT_EQ(c.kind, TargetKind::kAverage);
        // Latched: the same bits every tick, the average of the attitudes at the switch tick.
        EXPECT_EQ(std::memcmp(c.q_body_ref.coeffs().data(), latched->coeffs().data(), 4 * sizeof(double)), 0);
      }
    }
  }
  EXPECT_TRUE(switched.has_value());
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, *latched), kConverged);
  return switched.value_or(-1);
}

TEST(GroupCoordinator, ConverseThreeVehiclesSwitchToAverageBelowOneDegree) {
  GroupSim sim(test::seed_formation(), config_for(Strategy::kConverse), {true, true, true});
  // First tick: SV1 heads for the converse attitude of SV2 and SV3.
  const TickOutput first = sim.gc_.step(sim.input());
  const auto q = test::seed_attitudes();
  EXPECT_LT(angle_between(command(first, 1).q_body_ref, converse_attitude(q[1], q[2])), 1e-15);
  EXPECT_LT(angle_between(command(first, 2).q_body_ref, converse_attitude(q[0], q[2])), 1e-15);
  EXPECT_LT(angle_between(command(first, 3).q_body_ref, converse_attitude(q[0], q[1])), 1e-15);
  GroupSim run(test::seed_formation(), config_for(Strategy::kConverse), {true, true, true});
  const std::int64_t switched = run_converse(run, 400);
  std::printf("[ figure ] converse (3, seed attitudes, %.1f deg initial spread): average latched at tick %lld\n",
              test::deg(max_pairwise_separation(q)), static_cast<long long>(switched));
}

TEST(GroupCoordinator, ConverseSixVehiclesWithDeputiesWithoutInertialAttitude) {
  Rng rng(5);
  Formation f = test::random_formation(6, rng);
  GroupSim sim(f, config_for(Strategy::kConverse), {true, false, true, false, true, true});
  const std::int64_t switched = run_converse(sim, 400);
  std::printf("[ figure ] converse (6 random): average latched at tick %lld\n", static_cast<long long>(switched));
}

TEST(GroupCoordinator, LosingAVehicleMidRunGivesOneDecisionAndTheRestConverge) {
  Rng rng(6);
  GroupSim sim(test::random_formation(4, rng), config_for(Strategy::kConverse), {true, true, true, true});
  std::vector<Decision> decisions;
  for (int k = 0; k < 400; ++k) {
    if (k == 5) sim.lose(3);
    const TickOutput out = sim.step();
    decisions.insert(decisions.end(), out.decisions.begin(), out.decisions.end());
    if (k >= 5) {
      EXPECT_EQ(out.active, (std::vector<VehicleId>{1, 2, 4}));
    }
  }
  // Exactly one decision at the loss tick, and the only other decision is the later average switch.
  int at_loss = 0;
  for (const Decision& d : decisions) {
    if (d.tick == 5) {
      ++at_loss;
      EXPECT_EQ(d.kind, DecisionKind::kVehicleLost);
      EXPECT_EQ(d.vehicle, 3u);
      EXPECT_EQ(d.reason,
                "vehicle 3 lost at tick 5: formation continues with 1,2,4; converse targets recomputed over the "
                "remaining vehicles");
    } else {
      EXPECT_EQ(d.kind, DecisionKind::kPhaseChange);
    }
  }
  EXPECT_EQ(at_loss, 1);
  EXPECT_EQ(decisions.size(), 2u);
  const Quaternion avg = sim.gc_.state().q_average;
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, avg), kConverged);
}

TEST(GroupCoordinator, DownToTwoVehiclesTheLossSaysLosIsGone) {
  Rng rng(7);
  GroupSim sim(test::random_formation(3, rng), config_for(Strategy::kConverse), {true, true, true});
  sim.lose(2);
  const TickOutput out = sim.step();
  ASSERT_EQ(out.decisions.size(), 1u);
  EXPECT_EQ(out.decisions[0].reason,
            "vehicle 2 lost at tick 0: formation continues with 1,3; converse targets recomputed over the remaining "
            "vehicles; LOS relative attitude needs three vehicles and is no longer available");
  run_converse(sim, 300);
}

TEST(GroupCoordinator, ChiefLossPromotesLowestRemainingIdWithInertialAttitude) {
  // GIVEN leader following with chief 1, deputy 2 without inertial attitude, WHEN 1 is lost at tick
  // 10, THEN 3 (lowest remaining id with an inertial attitude) becomes chief and everyone converges.
  const CoordinatorConfig config = config_for(Strategy::kLeaderFollowing);
  Rng rng(8);
  GroupSim sim(test::random_formation(4, rng), config, {true, false, true, false});
  for (int k = 0; k < 400; ++k) {
    if (k == 10) sim.lose(1);
    const TickOutput out = sim.step();
    if (k == 10) {
      ASSERT_EQ(out.decisions.size(), 2u);
      EXPECT_EQ(out.decisions[0].kind, DecisionKind::kVehicleLost);
      EXPECT_EQ(out.decisions[0].vehicle, 1u);
      EXPECT_EQ(out.decisions[1].kind, DecisionKind::kChiefPromoted);
      EXPECT_EQ(out.decisions[1].vehicle, 3u);
      EXPECT_EQ(out.decisions[1].reason,
                "vehicle 3 promoted to chief at tick 10 after chief 1 was lost: lowest remaining id with an inertial "
                "attitude; it takes the absolute target, deputies align with it");
    } else {
      EXPECT_TRUE(out.decisions.empty()) << out.decisions.front().reason;
    }
    EXPECT_EQ(out.chief, k < 10 ? 1u : 3u);
    if (k >= 10) {
      EXPECT_EQ(command(out, 3).kind, TargetKind::kAbsoluteTarget);
      for (VehicleId d : {2u, 4u}) {
        EXPECT_EQ(command(out, d).reference_vehicle, 3u);
        EXPECT_EQ(command(out, d).relative_source, RelativeSource::kLos);
      }
    }
  }
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, config.q_target_eci), kConverged);
}

TEST(GroupCoordinator, ChiefLossDuringChiefFirstRestartsTheDwell) {
  // GIVEN chief first with chief 1, WHEN 1 is lost at tick 30 (before it settles), THEN 2 is promoted,
  // the deputies keep holding, and the release comes a full dwell after 2 has settled.
  CoordinatorConfig config = config_for(Strategy::kChiefFirst);
  Rng rng(10);
  GroupSim sim(test::random_formation(4, rng), config, {true, true, false, true});
  const std::vector<Quaternion> initial = sim.f_.q_body_eci;
  std::optional<std::int64_t> first_settled;
  std::optional<std::int64_t> released;
  for (int k = 0; k < 500; ++k) {
    if (k == 30) sim.lose(1);
    const TickInput in = sim.input();
    if (k > 30) {
      const VehicleReport& chief = in.vehicles[0];  // vehicle 2
      const bool settled = angle_between(chief.q_body_eci, config.q_target_eci) < config.chief_settled_angle_rad &&
                           chief.w_body_rad_s.norm() < config.chief_settled_rate_rad_s;
      if (settled && !first_settled) first_settled = k;
    }
    const TickOutput out = sim.step();
    if (k == 30) {
      ASSERT_EQ(out.decisions.size(), 2u);
      EXPECT_EQ(out.decisions[1].reason,
                "vehicle 2 promoted to chief at tick 30 after chief 1 was lost: lowest remaining id with an inertial "
                "attitude; it takes the absolute target, dwell count restarts");
    }
    for (const Decision& d : out.decisions) {
      if (d.kind == DecisionKind::kPhaseChange) released = d.tick;
    }
    if (!released && k >= 30) {
      EXPECT_EQ(command(out, 2).kind, TargetKind::kAbsoluteTarget);
      for (VehicleId d : {3u, 4u}) {
        EXPECT_LT(angle_between(sim.f_.q_body_eci[d - 1], initial[d - 1]), 1e-12);  // as in the test above
      }
    }
  }
  ASSERT_TRUE(first_settled.has_value());
  ASSERT_TRUE(released.has_value());
  EXPECT_EQ(*released, *first_settled + config.chief_settled_dwell_ticks - 1);
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, config.q_target_eci), kConverged);
}

TEST(GroupCoordinator, RelativeSourceFallsBackToEstimatesWhenLosIsLost) {
  // GIVEN leader following with all vehicles inertial, WHEN vehicle 3 flags its LOS lost for ticks
  // 5–7, THEN the only triple is unusable, both deputies get q̄_{d,c} from the estimates (one
  // decision each at 5) and LOS again at 8 (one decision each), the geometry watch says degraded
  // at 5 and restored at 8, and the group still converges.
  const CoordinatorConfig config = config_for(Strategy::kLeaderFollowing);
  GroupSim sim(test::seed_formation(), config, {true, true, true});
  std::vector<Decision> decisions;
  std::vector<Decision> geometry;
  for (int k = 0; k < 400; ++k) {
    sim.los_lost_[2] = k >= 5 && k <= 7;
    const TickOutput out = sim.step();
    for (const Decision& d : out.decisions) {
      const bool watch = d.kind == DecisionKind::kGeometryDegraded || d.kind == DecisionKind::kGeometryRestored;
      (watch ? geometry : decisions).push_back(d);
    }
    for (VehicleId d : {2u, 3u}) {
      EXPECT_EQ(command(out, d).relative_source, sim.los_lost_[2] ? RelativeSource::kEstimates : RelativeSource::kLos);
    }
  }
  ASSERT_EQ(decisions.size(), 4u);
  EXPECT_EQ(decisions[0].reason, "vehicle 2: relative attitude to chief 1 now estimates (was LOS) at tick 5");
  EXPECT_EQ(decisions[1].vehicle, 3u);
  EXPECT_EQ(decisions[2].reason, "vehicle 2: relative attitude to chief 1 now LOS (was estimates) at tick 8");
  EXPECT_EQ(decisions[3].tick, 8);
  ASSERT_EQ(geometry.size(), 2u);
  EXPECT_EQ(geometry[0].kind, DecisionKind::kGeometryDegraded);
  EXPECT_EQ(geometry[0].tick, 5);
  EXPECT_EQ(geometry[1].kind, DecisionKind::kGeometryRestored);
  EXPECT_EQ(geometry[1].tick, 8);
  for (const Quaternion& q : sim.alive_attitudes()) EXPECT_LT(angle_between(q, config.q_target_eci), kConverged);
}

TEST(GroupCoordinator, WheelResetCommandedUntilWheelsAreSlow) {
  GroupSim sim(test::seed_formation(), config_for(Strategy::kIndependent), {true, true, true});
  sim.wheels_[1] = {0.0, -160.0, 20.0};  // above the 150 rad/s limit
  std::vector<Decision> decisions;
  for (int k = 0; k < 30; ++k) {
    const TickOutput out = sim.step();
    decisions.insert(decisions.end(), out.decisions.begin(), out.decisions.end());
    const bool resetting = std::max(std::abs(sim.wheels_[1][1]), std::abs(sim.wheels_[1][2])) > 10.0;
    EXPECT_EQ(command(out, 2).wheel_reset, resetting) << "tick " << k;
    EXPECT_FALSE(command(out, 1).wheel_reset);
    for (double& w : sim.wheels_[1]) w *= 0.7;  // the vehicle damps its wheels
  }
  ASSERT_EQ(decisions.size(), 2u);
  EXPECT_EQ(decisions[0].kind, DecisionKind::kWheelResetCommanded);
  EXPECT_EQ(decisions[0].tick, 0);
  EXPECT_EQ(decisions[0].reason,
            "vehicle 2 wheel speed 160.0 rad/s above limit 150.0 rad/s at tick 0: wheel reset commanded");
  EXPECT_EQ(decisions[1].kind, DecisionKind::kWheelResetComplete);
  EXPECT_EQ(decisions[1].tick, 8);  // 160 · 0.7^8 = 9.2 < 10 rad/s
}

TEST(GroupCoordinator, EstimatorChangeOnDivergenceAndOnRequest) {
  GroupSim sim(test::seed_formation(), config_for(Strategy::kIndependent), {true, true, true});
  std::vector<Decision> decisions;
  for (int k = 0; k < 30; ++k) {
    sim.diverged_[1] = k >= 3 && k < 15;
    if (k == 15) sim.estimator_[1] = EstimatorKind::kQMethod;  // the vehicle obeys
    if (k == 20) sim.pending_requests_.push_back({1, EstimatorKind::kTriad});
    if (k == 22) sim.estimator_[0] = EstimatorKind::kTriad;
    const TickOutput out = sim.step();
    decisions.insert(decisions.end(), out.decisions.begin(), out.decisions.end());
    EXPECT_EQ(command(out, 2).estimator_change, k >= 12 && k < 15) << k;
    if (k >= 12 && k < 15) {
      EXPECT_EQ(command(out, 2).estimator, EstimatorKind::kQMethod);
    }
    EXPECT_EQ(command(out, 1).estimator_change, k >= 20 && k < 22) << k;
    // While vehicle 2's estimator is diverged the coordinator uses q̄_{2,1} ⊗ q̄_1 for it.
    EXPECT_EQ(command(out, 2).attitude_source,
              sim.diverged_[1] ? AttitudeSource::kFromChief : AttitudeSource::kOwnEstimate);
  }
  ASSERT_EQ(decisions.size(), 4u);
  EXPECT_EQ(decisions[0].kind, DecisionKind::kEstimatorChangeCommanded);
  EXPECT_EQ(decisions[0].tick, 12);  // 10th consecutive diverged tick (3..12)
  EXPECT_EQ(decisions[0].reason,
            "vehicle 2 estimator diverged for 10 ticks at tick 12: change from MEKF to q-method commanded");
  EXPECT_EQ(decisions[1].kind, DecisionKind::kEstimatorChangeComplete);
  EXPECT_EQ(decisions[1].tick, 15);
  EXPECT_EQ(decisions[2].kind, DecisionKind::kEstimatorChangeCommanded);
  EXPECT_EQ(decisions[2].tick, 20);
  EXPECT_EQ(decisions[2].reason, "operator request at tick 20: vehicle 1 to change from MEKF to TRIAD");
  EXPECT_EQ(decisions[3].kind, DecisionKind::kEstimatorChangeComplete);
  EXPECT_EQ(decisions[3].tick, 22);
}

TEST(GroupCoordinator, MissingReportRepeatsThePreviousCommand) {
  GroupSim sim(test::seed_formation(), config_for(Strategy::kIndependent), {true, true, true});
  TickOutput previous;
  for (int k = 0; k < 10; ++k) {
    sim.silent_[1] = (k == 5 || k == 6);
    const TickOutput out = sim.step();
    if (k == 5) {
      ASSERT_EQ(out.decisions.size(), 1u);
      EXPECT_EQ(out.decisions[0].kind, DecisionKind::kReportMissing);
    } else if (k == 7) {
      ASSERT_EQ(out.decisions.size(), 1u);
      EXPECT_EQ(out.decisions[0].kind, DecisionKind::kReportRestored);
    } else {
      EXPECT_TRUE(out.decisions.empty());
    }
    EXPECT_EQ(command(out, 2).stale, k == 5 || k == 6);
    if (k == 5 || k == 6) {
      EXPECT_EQ(std::memcmp(command(out, 2).q_body_ref.coeffs().data(), command(previous, 2).q_body_ref.coeffs().data(),
                            4 * sizeof(double)),
                0);
    }
    previous = out;
  }
}

bool same_output(const TickOutput& a, const TickOutput& b) {
  auto eq = [](const Quaternion& x, const Quaternion& y) {
    return std::memcmp(x.coeffs().data(), y.coeffs().data(), 4 * sizeof(double)) == 0;
  };
  if (a.tick != b.tick || a.phase != b.phase || a.chief != b.chief || a.commands.size() != b.commands.size() ||
      a.decisions.size() != b.decisions.size() || a.relative.pairs.size() != b.relative.pairs.size()) {
    return false;
  }
  for (std::size_t k = 0; k < a.commands.size(); ++k) {
    const VehicleCommand& x = a.commands[k];
    const VehicleCommand& y = b.commands[k];
    if (x.vehicle != y.vehicle || x.kind != y.kind || !eq(x.q_body_ref, y.q_body_ref) ||
        !eq(x.q_body_chief_measured, y.q_body_chief_measured) || !eq(x.q_supplied_body_eci, y.q_supplied_body_eci) ||
        x.wheel_reset != y.wheel_reset || x.estimator_change != y.estimator_change) {
      return false;
    }
  }
  for (std::size_t k = 0; k < a.decisions.size(); ++k) {
    if (a.decisions[k].reason != b.decisions[k].reason || a.decisions[k].tick != b.decisions[k].tick) return false;
  }
  for (std::size_t k = 0; k < a.relative.pairs.size(); ++k) {
    if (!eq(a.relative.pairs[k].q_second_first, b.relative.pairs[k].q_second_first) ||
        a.relative.pairs[k].vehicle_set != b.relative.pairs[k].vehicle_set) {
      return false;
    }
  }
  return true;
}

TEST(GroupCoordinator, SameInputsSameBits) {
  // Two coordinators fed the same noisy six-vehicle run (σ = 10 µrad LOS, a loss at tick 30) give
  // identical outputs bit for bit, tick by tick.
  Rng rng(9);
  const Formation f = test::random_formation(6, rng);
  GroupSim a(f, config_for(Strategy::kConverse), {true, false, true, true, false, true}, 1e-5, 77);
  GroupSim b(f, config_for(Strategy::kConverse), {true, false, true, true, false, true}, 1e-5, 77);
  for (int k = 0; k < 200; ++k) {
    if (k == 30) {
      a.lose(4);
      b.lose(4);
    }
    ASSERT_TRUE(same_output(a.step(), b.step())) << "tick " << k;
  }
}

TEST(GroupCoordinator, ContractViolationsThrow) {
  CoordinatorConfig config = config_for(Strategy::kIndependent);
  EXPECT_THROW(GroupCoordinator(config, {2, 3}), std::invalid_argument);     // chief 1 not a member
  EXPECT_THROW(GroupCoordinator(config, {1, 3, 2}), std::invalid_argument);  // not ascending
  config.average_switch_angle_rad = 0.0;
  EXPECT_THROW(GroupCoordinator(config, {1, 2, 3}), std::invalid_argument);
  GroupSim sim(test::seed_formation(), config_for(Strategy::kIndependent), {true, true, true});
  sim.step();
  TickInput in = sim.input();
  in.tick = 0;  // does not follow tick 0
  EXPECT_THROW(sim.gc_.step(in), std::invalid_argument);
  in.tick = 5;
  std::swap(in.vehicles[0], in.vehicles[1]);
  EXPECT_THROW(sim.gc_.step(in), std::invalid_argument);
  std::swap(in.vehicles[0], in.vehicles[1]);
  in.vehicles[0].los[0].observer = 3;
  EXPECT_THROW(sim.gc_.step(in), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::coordinator
