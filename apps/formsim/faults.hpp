#pragma once
// Fault injection and the record of faults of a distributed run (docs/LOCKSTEP.md "Faults"):
// `formsim run --kill PROCESS@TICK` and summary.json `distributed.faults`. The launcher sends the
// signals and restarts processes; this file parses the option and keeps the books.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace formsim::app {

// --kill PROCESS@TICK: PROCESS is "coordinator" (the active one), "standby" (needs a standby) or
// "vehicle-N" of the scenario; TICK in 0..ticks-1.
struct KillPlan {
  std::string process;
  std::int64_t tick = 0;
  bool done = false;
};

// Throws std::invalid_argument with one line naming --kill and what is expected.
KillPlan parse_kill(const std::string& spec, const std::vector<std::string>& vehicles, std::int64_t ticks, bool standby);

class FaultLog {
 public:
  using Clock = std::chrono::steady_clock;

  // A fault now: `process` as --kill names it, `child` the launcher's child it hit, after `tick`
  // ticks of the run; kind "kill" (--kill) or "crash" (died of a signal on its own).
  void hit(const std::string& process, const std::string& child, std::int64_t tick, const char* kind);
  // True while some fault has not recovered.
  bool pending() const;
  // A line a child printed. A vehicle's "resumed at tick ..." recovers its faults, a coordinator's
  // "took over the run ..." the coordinator's, a restarted standby's "standing by" its own.
  // Returns true when the line recovered a fault.
  bool line(const std::string& child, bool vehicle, const std::string& text);
  // distributed.faults: process, child, tick, kind, recovered, recovery_s (null if not), recovery.
  nlohmann::json json() const;

 private:
  struct Fault {
    std::string process;
    std::string child;
    std::int64_t tick = 0;
    std::string kind;
    Clock::time_point at{};
    bool recovered = false;
    double recovery_s = 0.0;
    std::string recovery;  // the line that ended it, with the child's name
  };
  std::vector<Fault> faults_;
};

}  // namespace formsim::app
