#pragma once
// formsim-probe inject: garbage into a running formation, one sample per kind of defect, for the
// rejection tests (tests/formation/). It follows the run (RunControl roster, the latest
// GroupTargets tick) and forges samples that a reader must reject for exactly one reason each:
//
//   kind                 VehicleState (-> coordinator)          GroupTargets (-> every vehicle)
//   non_finite           victim's state, a NaN in q_body_eci    a NaN in a target's q_body_ref
//   non_unit_vector      q_body_eci of norm 1.01                q_body_ref of norm 1.01
//   tick_in_past         valid, stamped 5 ticks back            valid, stamped 5 ticks back
//   tick_too_far_ahead   valid, stamped 1000 ticks ahead        valid, stamped 1000 ticks ahead
//   unknown_id           from and about an unknown vehicle      a target for an unknown vehicle
//   duplicate_id         victim's id with another nonce         the coordinator's id, other nonce
//
// The first four carry the victim's (or coordinator's) real instance nonce from the roster, so they
// pass the writer check and reach the content check they are meant for; each is stamped relative to
// the latest targets seen just before it is written (two ticks ahead, or 5 behind, or 1000 ahead),
// inside both readers' windows while the run moves less than a tick in the time one write takes
// (run the formation with --realtime). Forged samples are never valid: none can
// change the run. Prints one JSON line per sample sent, then a summary line.
#include <cstdint>
#include <string>

namespace formsim::probe {

struct InjectConfig {
  std::string dds = "cyclonedds";
  int domain = 0;
  std::string dds_config;
  std::string name;
  std::string victim = "vehicle-2";     // a vehicle of the run
  std::string unknown = "vehicle-999";  // an id the run does not know
  std::string to = "both";              // coordinator | vehicles | both
  std::int64_t after_tick = 50;         // start once the run passed this tick
  int rounds = 1;
  double round_gap_s = 0.2;
  int vehicles = 1;                     // readers of group_targets to wait for
  double timeout_s = 60.0;
};

// 0 when every sample was sent and acknowledged; 1 on timeout or DDS failure.
int run_inject(const InjectConfig& c);

}  // namespace formsim::probe
