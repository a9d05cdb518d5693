#include "apps/formsim/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace formsim::app {
namespace {

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string eta(double elapsed_s, double fraction) {
  if (!(fraction > 0.0)) return "?";
  char b[32];
  std::snprintf(b, sizeof b, "%.0f s", elapsed_s * (1.0 - fraction) / fraction);
  return b;
}

}  // namespace

Progress::Progress(std::string label, bool quiet, double interval_s)
    : label_(std::move(label)),
      quiet_(quiet),
      terminal_(isatty(STDOUT_FILENO) == 1),
      interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

bool Progress::due(bool last) {
  if (quiet_) return false;
  const auto now = std::chrono::steady_clock::now();
  const double since = seconds(now - last_);
  if (!last && since < (terminal_ ? 0.1 : interval_s_)) return false;
  last_ = now;
  return true;
}

void Progress::emit(const std::string& text, bool last) {
  if (terminal_) {
    std::printf("\r%s%s", text.c_str(), last ? "\n" : "");
  } else if (!last || printed_) {  // a line per interval; the closing line only after others
    std::printf("%s\n", text.c_str());
  }
  printed_ = true;
  std::fflush(stdout);
}

void Progress::ticks(std::int64_t tick, std::int64_t ticks, double step_s) {
  const bool last = tick >= ticks;
  if (!due(last)) return;
  const double elapsed = seconds(std::chrono::steady_clock::now() - start_);
  const double fraction = ticks > 0 ? static_cast<double>(tick) / static_cast<double>(ticks) : 1.0;
  char b[256];
  if (terminal_) {
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::snprintf(b, sizeof b, "%s [%-*s] %3.0f%% tick %lld/%lld, ETA %s   ", label_.c_str(), width,
                  std::string(static_cast<std::size_t>(filled), '#').c_str(), 100.0 * fraction, static_cast<long long>(tick),
                  static_cast<long long>(ticks), eta(elapsed, fraction).c_str());
  } else {
    std::snprintf(b, sizeof b, "progress: %s tick %lld/%lld, t = %.1f s, %.0f ticks/s, ETA %s", label_.c_str(),
                  static_cast<long long>(tick), static_cast<long long>(ticks), static_cast<double>(tick) * step_s,
                  elapsed > 0.0 ? static_cast<double>(tick) / elapsed : 0.0, eta(elapsed, fraction).c_str());
  }
  emit(b, last);
}

void Progress::runs(std::size_t done, std::size_t total, const std::string& what) {
  const bool last = done >= total;
  if (!due(last)) return;
  const double elapsed = seconds(std::chrono::steady_clock::now() - start_);
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  char b[256];
  std::snprintf(b, sizeof b, "%s%s runs %zu/%zu done (last: %s), %.1f s, ETA %s%s", terminal_ ? "" : "progress: ",
                label_.c_str(), done, total, what.c_str(), elapsed, eta(elapsed, fraction).c_str(), terminal_ ? "   " : "");
  emit(b, last);
}

}  // namespace formsim::app
