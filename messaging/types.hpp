#pragma once
// Vendor-neutral mirrors of the topic types in idl/formsim.idl (one struct per IDL struct, same field
// names, same units). No DDS header appears here: processes and tests use these, the back ends convert
// (messaging/fastdds/convert.cpp, messaging/cyclonedds/convert.cpp).
//
// Every type is trivially copyable and has a fixed size: ids are BoundedString, the wheel speeds a
// BoundedVector, so taking or writing a sample never allocates.
//
// Quaternions are [q1 q2 q3 q4]: vector part first, scalar q4 last (Santos, docs/ARCHITECTURE.md).

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace formsim::messaging {

// Must equal FORMSIM_SCHEMA_ID / FORMSIM_SCHEMA_VERSION in idl/formsim.idl (checked by static_assert in
// both back ends). Bump the version with every change of a topic type.
inline constexpr std::uint32_t kSchemaId = 0x4653494d;  // "FSIM"
inline constexpr std::uint16_t kSchemaVersion = 2;

// A string of at most N characters stored inline (mirrors IDL string<N>). No heap, no NUL inside.
template <std::size_t N>
class BoundedString {
 public:
  static constexpr std::size_t kCapacity = N;

  constexpr BoundedString() = default;
  // Both throw std::length_error if s is longer than N characters.
  explicit BoundedString(std::string_view s) { assign(s); }
  BoundedString& operator=(std::string_view s) {
    assign(s);
    return *this;
  }

  void assign(std::string_view s) {
    if (!try_assign(s)) {
      throw std::length_error("id '" + std::string(s.substr(0, 64)) + "' is longer than " +
                              std::to_string(N) + " characters");
    }
  }
  // Returns false (and leaves the value unchanged) if s does not fit.
  bool try_assign(std::string_view s) noexcept {
    if (s.size() > N) {
      return false;
    }
    std::memcpy(data_.data(), s.data(), s.size());
    data_[s.size()] = '\0';
    size_ = static_cast<std::uint8_t>(s.size());
    return true;
  }

  std::string_view view() const noexcept { return {data_.data(), size_}; }
  std::string str() const { return std::string(view()); }
  const char* c_str() const noexcept { return data_.data(); }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }

  friend bool operator==(const BoundedString& a, const BoundedString& b) noexcept { return a.view() == b.view(); }
  friend bool operator!=(const BoundedString& a, const BoundedString& b) noexcept { return !(a == b); }
  friend bool operator<(const BoundedString& a, const BoundedString& b) noexcept { return a.view() < b.view(); }
  friend bool operator==(const BoundedString& a, std::string_view b) noexcept { return a.view() == b; }
  friend bool operator!=(const BoundedString& a, std::string_view b) noexcept { return a.view() != b; }

 private:
  static_assert(N < 256, "size is stored in one byte");
  std::array<char, N + 1> data_{};
  std::uint8_t size_ = 0;
};

// At most N values stored inline (mirrors IDL sequence<T, N>).
template <class T, std::size_t N>
class BoundedVector {
 public:
  static constexpr std::size_t kCapacity = N;

  constexpr BoundedVector() = default;
  // Throws std::length_error if values has more than N elements.
  BoundedVector(std::initializer_list<T> values) {
    if (values.size() > N) {
      throw std::length_error("more than " + std::to_string(N) + " values");
    }
    for (const T& v : values) {
      data_[size_++] = v;
    }
  }

  // Returns false if full.
  bool push_back(const T& v) noexcept {
    if (size_ == N) {
      return false;
    }
    data_[size_++] = v;
    return true;
  }
  // Returns false if n > N.
  bool resize(std::size_t n) noexcept {
    if (n > N) {
      return false;
    }
    for (std::size_t i = size_; i < n; ++i) {
      data_[i] = T{};
    }
    size_ = n;
    return true;
  }
  void clear() noexcept { size_ = 0; }

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  T* data() noexcept { return data_.data(); }
  const T* data() const noexcept { return data_.data(); }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }
  T* begin() noexcept { return data_.data(); }
  T* end() noexcept { return data_.data() + size_; }
  const T* begin() const noexcept { return data_.data(); }
  const T* end() const noexcept { return data_.data() + size_; }

  friend bool operator==(const BoundedVector& a, const BoundedVector& b) noexcept {
    if (a.size_ != b.size_) {
      return false;
    }
    for (std::size_t i = 0; i < a.size_; ++i) {
      if (!(a.data_[i] == b.data_[i])) {
        return false;
      }
    }
    return true;
  }
  friend bool operator!=(const BoundedVector& a, const BoundedVector& b) noexcept { return !(a == b); }

 private:
  std::array<T, N> data_{};
  std::size_t size_ = 0;
};

using Id = BoundedString<32>;          // IDL string<32>: vehicle, participant, run and strategy names
using VendorName = BoundedString<16>;  // IDL string<16>

// Common header of every sample. Default-constructed samples carry the current schema id and version.
struct SampleHeader {
  std::uint32_t schema_id = kSchemaId;
  std::uint16_t schema_version = kSchemaVersion;
  std::int64_t tick = 0;            // ticks since the scenario epoch
  Id source_id;                     // participant that wrote the sample
  std::uint64_t instance_nonce = 0; // random per process start of the writer (duplicate-id detection)
};

enum class VehicleMode : std::uint32_t { kIdle = 0, kDetumble = 1, kPointing = 2, kSafe = 3 };
inline constexpr std::uint32_t kVehicleModeCount = 4;

// Bits of VehicleState::health_flags.
enum HealthFlag : std::uint32_t {
  kHealthEstimatorDiverged = 1u << 0,
  kHealthWheelSaturated = 1u << 1,
  kHealthSensorFault = 1u << 2,
  kHealthLosLost = 1u << 3,
};

enum class EstimatorKind : std::uint32_t { kMekf = 0, kQMethod = 1, kTriad = 2 };
inline constexpr std::uint32_t kEstimatorKindCount = 3;

// Sequence bounds of the IDL (sequence<T, N>).
inline constexpr std::size_t kMaxWheels = 8;
inline constexpr std::size_t kMaxFormationVehicles = 32;
inline constexpr std::size_t kMaxLosPerState = kMaxFormationVehicles - 1;  // the LOS to every other vehicle
inline constexpr std::size_t kMaxRoster = kMaxFormationVehicles + 1;  // the vehicles and the coordinator

// One focal-plane LOS of another vehicle's beacon, in the observer's body frame (nested in VehicleState).
struct LosMeasurement {
  Id target_id;                                   // vehicle whose beacon was seen
  double alpha_focal = 0;                         // image-plane coordinate, focal length 1 [-]
  double beta_focal = 0;                          // image-plane coordinate, focal length 1 [-]
  std::array<double, 3> los_observer_body{0, 0, 1};  // unit LOS observer->target, observer body frame
  std::array<double, 9> los_covariance{};         // 3x3 row-major [-^2]
};

// The emitter's TRUE position, for the beam model of the other vehicles (simulation physics, not a
// measurement; no estimator reads it).
struct BeaconEmission {
  Id vehicle_id;
  std::int64_t tick = 0;                          // tick at which the beacon is at r_eci_m
  std::array<double, 3> r_eci_m{};                // [m], ECI
};

struct VehicleState {
  SampleHeader header;
  Id vehicle_id;                                  // key
  std::array<double, 4> q_body_eci{0, 0, 0, 1};   // estimated attitude, [q1 q2 q3 q4]
  std::array<double, 3> w_body_rad_s{};           // estimated body rate w.r.t. ECI, body frame [rad/s]
  BoundedVector<double, kMaxWheels> wheel_speed_rad_s;  // [rad/s]
  VehicleMode mode = VehicleMode::kIdle;
  std::uint32_t health_flags = 0;                 // HealthFlag bits
  bool has_inertial_attitude = true;              // false: q_body_eci is no inertial estimate (§VII deputy)
  EstimatorKind active_estimator = EstimatorKind::kMekf;
  BoundedVector<LosMeasurement, kMaxLosPerState> los;  // ascending target id
  BeaconEmission beacon;                          // this vehicle's beacon at tick header.tick + 1
};

enum class TargetFrame : std::uint32_t { kAbsolute = 0, kRelative = 1 };
inline constexpr std::uint32_t kTargetFrameCount = 2;
enum class TargetKind : std::uint32_t { kAbsolute = 0, kHold = 1, kAlignWithChief = 2, kConverse = 3, kAverage = 4 };
inline constexpr std::uint32_t kTargetKindCount = 5;
enum class RelativeSource : std::uint32_t { kNone = 0, kLos = 1, kEstimates = 2 };
inline constexpr std::uint32_t kRelativeSourceCount = 3;
enum class AttitudeSource : std::uint32_t { kNone = 0, kOwnEstimate = 1, kFromChief = 2 };
inline constexpr std::uint32_t kAttitudeSourceCount = 3;

// The coordinator's command for one vehicle (nested in GroupTargets).
struct GroupTarget {
  Id vehicle_id;                                  // the vehicle the target is for
  TargetKind kind = TargetKind::kAbsolute;
  TargetFrame frame = TargetFrame::kAbsolute;
  std::array<double, 4> q_body_ref{0, 0, 0, 1};   // target attitude w.r.t. the reference frame
  bool target_valid = true;
  std::array<double, 3> w_body_ref_rad_s{};       // target rate w.r.t. the reference frame, body [rad/s]
  Id reference_vehicle_id;                        // set iff frame == kRelative
  RelativeSource relative_source = RelativeSource::kNone;
  std::array<double, 4> q_body_chief_measured{0, 0, 0, 1};
  AttitudeSource attitude_source = AttitudeSource::kNone;
  std::array<double, 4> q_body_eci_used{0, 0, 0, 1};
  bool supplied_attitude_valid = false;
  std::array<double, 4> q_supplied_body_eci{0, 0, 0, 1};
  bool wheel_reset = false;
  bool estimator_change = false;
  EstimatorKind estimator = EstimatorKind::kMekf;
  bool stale = false;
};

// One per coordinator tick k: every active vehicle's target and, relayed, its beacon at tick k+1.
struct GroupTargets {
  SampleHeader header;
  Id run_id;                                      // key
  Id strategy;                                    // empty: no group coordinator (time master only)
  Id chief_id;                                    // empty: none
  BoundedVector<GroupTarget, kMaxFormationVehicles> targets;     // ascending vehicle number
  BoundedVector<BeaconEmission, kMaxFormationVehicles> beacons;  // ascending vehicle number: the active set
};

enum class ParticipantRole : std::uint32_t { kVehicle = 0, kCoordinator = 1, kProbe = 2 };
inline constexpr std::uint32_t kParticipantRoleCount = 3;
enum class ParticipantState : std::uint32_t { kStarting = 0, kReady = 1, kRunning = 2, kDone = 3, kFailed = 4 };
inline constexpr std::uint32_t kParticipantStateCount = 5;

struct ParticipantStatus {
  SampleHeader header;                            // header.instance_nonce identifies the process instance
  Id participant_id;                              // key
  ParticipantRole role = ParticipantRole::kVehicle;
  ParticipantState state = ParticipantState::kStarting;
  std::uint64_t heartbeat = 0;                    // increments with every status sample
  std::uint32_t process_id = 0;                   // OS process id of the writer
  VendorName vendor;                              // "fastdds" | "cyclonedds"
  std::uint64_t scenario_digest = 0;              // scenario (file and seed) the process runs; 0: none
};

enum class RunCommand : std::uint32_t { kStart = 0, kStop = 1, kAbort = 2 };
inline constexpr std::uint32_t kRunCommandCount = 3;

struct RosterEntry {
  Id participant_id;
  std::uint64_t instance_nonce = 0;               // the only instance accepted for this id
  std::uint32_t process_id = 0;
  VendorName vendor;
};

struct RunControl {
  SampleHeader header;
  Id run_id;                                      // key
  RunCommand command = RunCommand::kStart;
  std::int64_t start_tick = 0;                    // first tick
  std::int64_t end_tick = 0;                      // last tick, inclusive
  std::int64_t tick_period_ns = 0;                // simulated time per tick [ns]
  std::uint64_t scenario_digest = 0;              // every process must run this scenario
  BoundedVector<RosterEntry, kMaxRoster> roster;  // coordinator and admitted vehicles
};

// Ground truth for evaluation only: no flight process reads it.
struct TruthTelemetry {
  SampleHeader header;
  Id vehicle_id;                                  // key
  std::array<double, 4> q_body_eci{0, 0, 0, 1};   // true attitude, [q1 q2 q3 q4]
  std::array<double, 3> w_body_rad_s{};           // true body rate w.r.t. ECI, body frame [rad/s]
  std::array<double, 3> r_eci_m{};                // true position, ECI [m]
};

std::string_view to_string(VehicleMode v) noexcept;
std::string_view to_string(TargetFrame v) noexcept;
std::string_view to_string(TargetKind v) noexcept;
std::string_view to_string(RelativeSource v) noexcept;
std::string_view to_string(AttitudeSource v) noexcept;
std::string_view to_string(EstimatorKind v) noexcept;
std::string_view to_string(ParticipantRole v) noexcept;
std::string_view to_string(ParticipantState v) noexcept;
std::string_view to_string(RunCommand v) noexcept;

}  // namespace formsim::messaging
