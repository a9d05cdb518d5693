#include "messaging/lockstep.hpp"

#include "messaging/security.hpp"

#include <csignal>
#include <cstring>
#include <limits>

namespace formsim::messaging {

static_assert(kCoordinatorIdentity == kCoordinatorId, "the coordinator's DDS Security identity is its participant id");

Id vehicle_participant_id(std::uint32_t vehicle) { return Id("vehicle-" + std::to_string(vehicle)); }

std::optional<std::uint32_t> parse_vehicle_participant_id(std::string_view id) {
  constexpr std::string_view kPrefix = "vehicle-";
  if (id.size() <= kPrefix.size() || id.substr(0, kPrefix.size()) != kPrefix) {
    return std::nullopt;
  }
  const std::string_view digits = id.substr(kPrefix.size());
  if (digits.size() > 10 || (digits.size() > 1 && digits[0] == '0')) {
    return std::nullopt;
  }
  std::uint64_t n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') {
      return std::nullopt;
    }
    n = n * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(n);
}

std::uint64_t scenario_digest(std::string_view file_sha256_hex, std::uint64_t seed) {
  // FNV-1a over the hex digest and the seed's bytes: the SHA-256 already separates files; this only
  // folds it (and the seed) into the 64 bits the wire carries.
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](unsigned char byte) {
    h ^= byte;
    h *= 0x100000001b3ull;
  };
  for (char c : file_sha256_hex) {
    mix(static_cast<unsigned char>(c));
  }
  for (int i = 0; i < 8; ++i) {
    mix(static_cast<unsigned char>(seed >> (8 * i)));
  }
  return h == 0 ? 1 : h;  // 0 means "none" on the wire
}

double wall_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// ---- Heartbeat ----

Heartbeat::Heartbeat(Presence& presence, std::chrono::nanoseconds period, ParticipantState initial)
    : presence_(presence), period_(period), state_(initial) {
  thread_ = std::thread([this] { run(); });
}

Heartbeat::~Heartbeat() { stop(); }

void Heartbeat::set_state(ParticipantState state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = state;
    changed_ = true;
  }
  cv_.notify_all();
}

ParticipantState Heartbeat::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

double Heartbeat::max_gap_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return max_gap_s_;
}

void Heartbeat::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) {  // stop() is called from the owning thread only
    thread_.join();
  }
}

void Heartbeat::run() {
  using Clock = std::chrono::steady_clock;
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<Clock::time_point> last;
  for (;;) {
    const ParticipantState state = state_;
    changed_ = false;
    const bool last_one = stopping_;
    lock.unlock();
    presence_.announce(state, tick_.load(std::memory_order_relaxed));
    const Clock::time_point now = Clock::now();
    lock.lock();
    if (last) {
      max_gap_s_ = std::max(max_gap_s_, std::chrono::duration<double>(now - *last).count());
    }
    last = now;
    if (last_one) {
      return;
    }
    cv_.wait_for(lock, period_, [this] { return changed_ || stopping_; });
  }
}

// ---- Liveness ----

double Liveness::silent_s(const Id& id, Clock::time_point now) const {
  auto it = last_.find(id);
  if (it == last_.end()) {
    return std::numeric_limits<double>::infinity();
  }
  return std::chrono::duration<double>(now - it->second).count();
}

std::optional<Liveness::Clock::time_point> Liveness::last_heard(const Id& id) const {
  auto it = last_.find(id);
  if (it == last_.end()) {
    return std::nullopt;
  }
  return it->second;
}

// ---- stop signals ----

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }
}  // namespace

void install_stop_signals() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = &on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);  // a launcher that went away must not kill us mid-write
}

int stop_signal() noexcept { return static_cast<int>(g_stop_signal); }

}  // namespace formsim::messaging
