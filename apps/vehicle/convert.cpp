#include "apps/vehicle/convert.hpp"

#include <string>

#include "messaging/lockstep.hpp"

namespace formsim::vehicle_process {
namespace {

namespace m = formsim::messaging;

sim::VehicleId vehicle_of(const m::Id& id, const char* what) {
  const auto v = m::parse_vehicle_participant_id(id.view());
  if (!v) throw ProtocolError(std::string(what) + " names '" + id.str() + "', which is not a vehicle id");
  return *v;
}

std::array<double, 3> vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void to_wire(const sim::VehicleTickOutput& out, m::VehicleState& s) {
  const sim::VehicleReportValue& r = out.report;
  s.vehicle_id = m::vehicle_participant_id(r.vehicle_id);
  s.q_body_eci = r.q_body_eci;
  s.w_body_rad_s = r.w_body_rad_s;
  s.wheel_speed_rad_s.clear();
  for (double w : r.wheel_speed_rad_s) s.wheel_speed_rad_s.push_back(w);  // ≤ kMaxWheelsOnWire = 8
  s.health_flags = r.health_flags;
  s.has_inertial_attitude = r.has_inertial_attitude;
  s.active_estimator = static_cast<m::EstimatorKind>(r.active_estimator);
  s.los.clear();
  for (const sim::LosValue& l : r.los) {  // ≤ kMaxLosPerReport = 31
    m::LosMeasurement w;
    w.target_id = m::vehicle_participant_id(l.target_id);
    w.alpha_focal = l.alpha_focal;
    w.beta_focal = l.beta_focal;
    w.los_observer_body = l.los_observer_body;
    w.los_covariance = l.los_covariance_body;
    s.los.push_back(w);
  }
  s.beacon.vehicle_id = m::vehicle_participant_id(out.beacon.vehicle_id);
  s.beacon.tick = out.beacon.tick;
  s.beacon.r_eci_m = out.beacon.r_eci_m;
}

void initial_state(const sim::BeaconEmission& beacon, m::VehicleState& s) {
  s = m::VehicleState{};
  s.vehicle_id = m::vehicle_participant_id(beacon.vehicle_id);
  s.beacon.vehicle_id = s.vehicle_id;
  s.beacon.tick = beacon.tick;
  s.beacon.r_eci_m = beacon.r_eci_m;
}

bool from_wire(const m::GroupTargets& g, sim::VehicleId me, std::int64_t k, sim::VehicleTickInput& in) {
  in.tick = k;
  in.beacons.clear();
  in.has_command = false;
  bool active = false;
  for (const m::BeaconEmission& b : g.beacons) {  // ascending id: VehicleNode::tick refuses any other order
    const sim::VehicleId v = vehicle_of(b.vehicle_id, "a beacon");
    if (b.tick != k)
      throw ProtocolError("the targets of tick " + std::to_string(g.header.tick) + " carry the beacon of vehicle " +
                          std::to_string(v) + " for tick " + std::to_string(b.tick) + ", not " + std::to_string(k));
    if (v == me) {
      active = true;
      continue;
    }
    in.beacons.push_back(sim::BeaconEmission{b.tick, v, b.r_eci_m});
  }
  if (!active) return false;
  for (const m::GroupTarget& t : g.targets) {
    if (vehicle_of(t.vehicle_id, "a target") != me) continue;
    sim::VehicleCommandValue& c = in.command;
    c.tick = g.header.tick;
    c.vehicle_id = me;
    c.kind = static_cast<std::int32_t>(t.kind);
    c.frame = static_cast<std::int32_t>(t.frame);
    c.q_body_ref = t.q_body_ref;
    c.target_valid = t.target_valid;
    c.w_body_ref_rad_s = t.w_body_ref_rad_s;
    c.reference_vehicle_id = t.reference_vehicle_id.empty() ? 0 : vehicle_of(t.reference_vehicle_id, "a target's reference");
    c.relative_source = static_cast<std::int32_t>(t.relative_source);
    c.q_body_chief_measured = t.q_body_chief_measured;
    c.attitude_source = static_cast<std::int32_t>(t.attitude_source);
    c.q_body_eci_used = t.q_body_eci_used;
    c.supplied_attitude_valid = t.supplied_attitude_valid;
    c.q_supplied_body_eci = t.q_supplied_body_eci;
    c.wheel_reset = t.wheel_reset;
    c.estimator_change = t.estimator_change;
    c.estimator = static_cast<std::int32_t>(t.estimator);
    c.stale = t.stale;
    c.strategy = g.strategy.str();
    in.has_command = true;
  }
  return true;
}

void truth(const vehicle::DynamicsState& x, sim::VehicleId me, m::TruthTelemetry& t) {
  t.vehicle_id = m::vehicle_participant_id(me);
  t.q_body_eci = {x.q_body_eci[0], x.q_body_eci[1], x.q_body_eci[2], x.q_body_eci[3]};
  t.w_body_rad_s = vec3(x.w_body_rad_s);
  t.r_eci_m = vec3(x.r_eci_m);
}

}  // namespace formsim::vehicle_process
