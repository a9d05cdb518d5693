#include "apps/cli/cli.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <cmath>
#include <stdexcept>
#include <istream>
#include <iterator>
#include <memory>
#include <sstream>
#include <vector>

#include "sim/toml_reader.hpp"

namespace formsim::cli {

namespace {

constexpr std::size_t kMaxConfigBytes = 1u << 20;
constexpr int kMaxConfigKeyParts = 8;  // [env.igrf] lat: 3; the deepest subcommand is two levels down

// The stream's first `limit` + 1 bytes at most, in chunks (a buffer of the limit's size would be
// cleared for every file read: 1 MiB per --config, most of the fuzz target's time).
std::string read_at_most(std::istream& input, std::size_t limit) {
  std::string text;
  std::array<char, 1 << 14> chunk{};
  while (text.size() <= limit) {
    input.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto n = static_cast<std::size_t>(input.gcount());
    text.append(chunk.data(), std::min(n, limit + 1 - text.size()));
    if (n < chunk.size()) break;
  }
  return text;
}

// CLI11's TOML reader behind the bounds of sim::toml_bounds_problem.
class BoundedConfig : public CLI::ConfigTOML {
 public:
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    const std::string text = read_at_most(input, kMaxConfigBytes);
    if (text.size() > kMaxConfigBytes)
      throw CLI::ConfigError("the file is larger than " + std::to_string(kMaxConfigBytes) + " bytes");
    if (const auto p = sim::toml_bounds_problem(text, sim::TomlLimits{kMaxConfigBytes, kMaxConfigKeyParts}))
      throw CLI::ConfigError("line " + std::to_string(p->line) + ": " + p->problem);
    std::istringstream bounded(text);
    return CLI::ConfigTOML::from_config(bounded);
  }
};

}  // namespace

void add_config_option(CLI::App& app, const std::string& help) {
  app.set_config("--config", "", help);
  app.allow_config_extras(CLI::config_extras_mode::error);  // a misspelt key is an error, not ignored
  app.config_formatter(std::make_shared<BoundedConfig>());
}

CLI::Validator decimal_range(std::int64_t lo, std::int64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& value) -> std::string {
        const std::string shown = one_line(value, 40);
        const bool digits = !value.empty() && value.find_first_not_of("0123456789", value[0] == '-' ? 1 : 0) == std::string::npos &&
                            value != "-";
        if (!digits) return "'" + shown + "' is not a decimal integer in " + range;
        std::int64_t v = 0;
        const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
        if (r.ec != std::errc() || r.ptr != value.data() + value.size() || v < lo || v > hi)
          return shown + " is not in " + range;
        value = std::to_string(v);  // "010" -> "10": CLI11 converts with base 0
        return std::string();
      },
      "INT in " + range);
}

namespace {
// The number in `value`, or why it is none or not finite.
std::string read_finite(const std::string& value, double& v) {
  const std::string shown = one_line(value, 40);
  std::size_t used = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    return "'" + shown + "' is not a number";
  }
  if (used != value.size()) return "'" + shown + "' is not a number";
  if (!std::isfinite(v)) return shown + " is not a finite number";
  return std::string();
}
}  // namespace

CLI::Validator positive_finite(bool allow_zero) {
  const std::string what = allow_zero ? "a finite number >= 0" : "a finite number > 0";
  return CLI::Validator(
      [allow_zero, what](const std::string& value) -> std::string {
        double v = 0.0;
        if (std::string e = read_finite(value, v); !e.empty()) return e + " (must be " + what + ")";
        if (allow_zero ? v < 0.0 : v <= 0.0) return one_line(value, 40) + " is not " + what;
        return std::string();
      },
      allow_zero ? "FINITE >= 0" : "FINITE > 0");
}

CLI::Validator finite_range(double lo, double hi) {
  std::ostringstream r;
  r << "[" << lo << ", " << hi << "]";
  const std::string range = r.str();
  return CLI::Validator(
      [lo, hi, range](const std::string& value) -> std::string {
        double v = 0.0;
        if (std::string e = read_finite(value, v); !e.empty()) return e + " (must be in " + range + ")";
        if (v < lo || v > hi) return one_line(value, 40) + " is not in " + range;
        return std::string();
      },
      "FINITE in " + range);
}

namespace {
std::mutex claims_mutex;
std::map<std::string, int> claims;  // OUT/.owners/<name> -> the descriptor holding its flock
}  // namespace

long claim_output(const std::string& out_dir, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(out_dir) / ".owners";
  const std::string path = (dir / name).string();
  std::lock_guard<std::mutex> lock(claims_mutex);
  if (claims.count(path) != 0) return 0;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return -1;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    const long pid = n > 0 ? std::strtol(buf, nullptr, 10) : 0;
    return pid > 0 ? pid : -1;
  }
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) < 0) { /* the pid is only for messages */ }
  claims[path] = fd;  // kept open (and locked) until the process ends
  return 0;
}

std::string one_line(std::string_view what, std::size_t max_bytes) {
  std::string text = sim::cut_for_message(what, max_bytes);
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace formsim::cli
