#pragma once
// Progress of `formsim run`: on a terminal (stdout) a bar redrawn in place; otherwise a line every
// few seconds (tick, simulated time, ticks/s, ETA) so a log or a pipe shows the run moving; `-q`
// silences both. Wall-clock reads here are display only: nothing a model sees depends on them.
#include <chrono>
#include <cstdint>
#include <string>

namespace formsim::app {

class Progress {
 public:
  // `interval_s`: seconds between lines when stdout is not a terminal.
  Progress(std::string label, bool quiet, double interval_s = 5.0);
  // One run: `tick` of `ticks` done, `step_s` of simulated time per tick.
  void ticks(std::int64_t tick, std::int64_t ticks, double step_s);
  // A Monte-Carlo set: `done` of `total` runs finished; `what` names the last one.
  void runs(std::size_t done, std::size_t total, const std::string& what);

 private:
  bool due(bool last);
  void emit(const std::string& text, bool last);
  std::string label_;
  bool quiet_;
  bool terminal_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  bool printed_ = false;
};

}  // namespace formsim::app
