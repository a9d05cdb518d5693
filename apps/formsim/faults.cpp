#include "apps/formsim/faults.hpp"

#include <algorithm>
#include <stdexcept>

namespace formsim::app {

KillPlan parse_kill(const std::string& spec, const std::vector<std::string>& vehicles, std::int64_t ticks, bool standby) {
  std::string names;
  for (const std::string& n : vehicles) names += (names.empty() ? "" : ", ") + n;
  const std::string usage = "--kill " + spec + ": expected PROCESS@TICK with PROCESS coordinator, " +
                            (standby ? "standby" : "standby (with --standby-coordinator)") + " or one of " + names +
                            " and TICK in 0.." + std::to_string(ticks - 1);
  const std::size_t at = spec.rfind('@');
  if (at == std::string::npos || at == 0 || at + 1 == spec.size()) throw std::invalid_argument(usage);
  KillPlan k;
  k.process = spec.substr(0, at);
  const std::string t = spec.substr(at + 1);
  if (t.find_first_not_of("0123456789") != std::string::npos || t.size() > 18) throw std::invalid_argument(usage);
  k.tick = std::stoll(t);
  const bool known = k.process == "coordinator" || (k.process == "standby" && standby) ||
                     std::find(vehicles.begin(), vehicles.end(), k.process) != vehicles.end();
  if (!known || k.tick >= ticks) throw std::invalid_argument(usage);
  return k;
}

void FaultLog::hit(const std::string& process, const std::string& child, std::int64_t tick, const char* kind) {
  Fault f;
  f.process = process;
  f.child = child;
  f.tick = tick;
  f.kind = kind;
  f.at = Clock::now();
  faults_.push_back(f);
}

bool FaultLog::pending() const {
  return std::any_of(faults_.begin(), faults_.end(), [](const Fault& f) { return !f.recovered; });
}

bool FaultLog::line(const std::string& child, bool vehicle, const std::string& text) {
  const char* what = vehicle ? "resumed at tick" : text.find("took over the run") != std::string::npos ? "took over the run" : "standing by";
  const std::size_t p = text.find(what);
  if (p == std::string::npos) return false;
  const bool took_over = !vehicle && std::string(what) == "took over the run";
  bool any = false;
  for (Fault& f : faults_) {
    if (f.recovered) continue;
    const bool coordinator = f.process == "coordinator";
    if ((vehicle && f.child == child) || (took_over && coordinator) || (!vehicle && !took_over && !coordinator && f.child == child)) {
      f.recovered = true;
      f.recovery_s = std::chrono::duration<double>(Clock::now() - f.at).count();
      f.recovery = child + " " + text.substr(p);
      any = true;
    }
  }
  return any;
}

nlohmann::json FaultLog::json() const {
  nlohmann::json a = nlohmann::json::array();
  for (const Fault& f : faults_) {
    nlohmann::json j{{"process", f.process}, {"child", f.child}, {"tick", f.tick}, {"kind", f.kind}, {"recovered", f.recovered}};
    j["recovery_s"] = f.recovered ? nlohmann::json(f.recovery_s) : nlohmann::json(nullptr);
    if (f.recovered) j["recovery"] = f.recovery;
    a.push_back(j);
  }
  return a;
}

}  // namespace formsim::app
