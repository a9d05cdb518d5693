#pragma once
// The one place that names every topic and every QoS profile of formsim.
//
// Each topic type (messaging/types.hpp) has exactly one topic and a default QoS profile. The back ends
// set EVERY policy of a profile explicitly on both vendors (their defaults differ: Fast DDS writers
// default to TRANSIENT_LOCAL, Cyclone's to VOLATILE; resource limits and heartbeat timing differ too),
// and the QoS tests read them back from each vendor's API (messaging/test/qos_test.cpp).

#include <array>
#include <cstdint>
#include <string_view>

#include "messaging/types.hpp"

namespace formsim::messaging {

// X(Type, topic name, default QoS profile name). Adding a topic type: add a line here and see
// messaging/README.md for the other places (IDL, neutral struct, two conversions, validation).
//
// Who writes and reads what in a formation run (docs/LOCKSTEP.md):
//   vehicle_state       each formsim-vehicle, once per tick k  -> formsim-coordinator
//   group_targets       formsim-coordinator, once per tick k   -> every formsim-vehicle (applied at k+1)
//   participant_status  every process, on change and as a heartbeat -> every process
//   run_control         formsim-coordinator (start with the roster, stop, abort) -> every vehicle
//   truth_telemetry     each formsim-vehicle, when a reader is matched -> evaluation tools only
#define FORMSIM_TOPIC_TYPES(X)                                        \
  X(VehicleState, "formsim/vehicle_state", "lockstep")                \
  X(GroupTargets, "formsim/group_targets", "lockstep")                \
  X(ParticipantStatus, "formsim/participant_status", "status")        \
  X(RunControl, "formsim/run_control", "command")                     \
  X(TruthTelemetry, "formsim/truth_telemetry", "telemetry")

enum class TopicKind : std::uint8_t {
#define FORMSIM_X(Type, topic, profile) k##Type,
  FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
};

template <class T>
struct TopicTraits;  // defined for every type of FORMSIM_TOPIC_TYPES only

#define FORMSIM_X(Type, topic, profile)                                    \
  template <>                                                             \
  struct TopicTraits<Type> {                                              \
    static constexpr TopicKind kKind = TopicKind::k##Type;                \
    static constexpr std::string_view kTopicName = topic;                 \
    static constexpr std::string_view kTypeName = "formsim::" #Type;      \
    static constexpr std::string_view kDefaultQos = profile;              \
  };
FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X

// Name of the topic / registered type / default QoS profile of a kind.
std::string_view topic_name(TopicKind kind) noexcept;
std::string_view type_name(TopicKind kind) noexcept;
std::string_view default_qos_name(TopicKind kind) noexcept;

// ---- QoS ----

inline constexpr std::int64_t kInfinite = INT64_MAX;  // a duration that never expires [ns]
inline constexpr std::int32_t kUnlimited = -1;        // a resource limit that is not limited

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
enum class HistoryKind : std::uint8_t { kKeepLast, kKeepAll };
enum class LivelinessKind : std::uint8_t { kAutomatic, kManualByParticipant, kManualByTopic };
enum class Ownership : std::uint8_t { kShared, kExclusive };
enum class DestinationOrder : std::uint8_t { kByReceptionTimestamp, kBySourceTimestamp };

// All DDS policies that matter for a formsim endpoint. Policies that are the same for every endpoint
// are constants of the back ends, listed here so the whole contract reads in one place:
//   presentation INSTANCE, not coherent, not ordered; partition = ParticipantOptions::partition;
//   transport priority 0; ownership strength 0; writer_data_lifecycle autodispose_unregistered true;
//   reader_data_lifecycle both delays infinite; time_based_filter 0; user/topic/group data empty;
//   data representation XCDR1 (the @final types interoperate only in XCDR1, see docs/REFERENCES.md).
// Vendor-only knobs (set explicitly too): Fast DDS publish mode SYNCHRONOUS, data sharing OFF,
// memory policy PREALLOCATED_WITH_REALLOC; Cyclone writer batching off (the default; not a QoS).
struct QosProfile {
  std::string_view name;
  Reliability reliability;
  std::int64_t max_blocking_time_ns;  // a reliable write blocks at most this long on full resources
  Durability durability;
  HistoryKind history;
  std::int32_t history_depth;         // keep-last depth per instance
  std::int32_t max_samples;           // resource limits (per endpoint)
  std::int32_t max_instances;
  std::int32_t max_samples_per_instance;
  LivelinessKind liveliness;
  std::int64_t liveliness_lease_ns;
  std::int64_t deadline_ns;           // kInfinite: off
  std::int64_t latency_budget_ns;     // 0: no batching hint
  std::int64_t lifespan_ns;           // kInfinite: samples do not expire
  Ownership ownership;
  DestinationOrder destination_order;
  std::int64_t heartbeat_period_ns;   // reliable writer heartbeat (Fast DDS; Cyclone adapts its own)
};

// Instances: one per vehicle for states and targets, one per (observer, target) pair for LOS; 1024
// covers 32 vehicles' LOS pairs (32*31 = 992) with room to spare.
inline constexpr std::int32_t kMaxInstances = 1024;

// Lockstep data (vehicle state, LOS, targets): reliable, only live data, a few ticks of slack per
// instance. Heartbeat 20 ms instead of Fast DDS's 3 s so a lost sample is repaired within a tick or two
// (docs/REFERENCES.md: Fast DDS stalls under loss with the default).
inline constexpr QosProfile kStateQos{
    "state", Reliability::kReliable, 100'000'000, Durability::kVolatile, HistoryKind::kKeepLast, 8,
    8 * kMaxInstances, kMaxInstances, 8, LivelinessKind::kAutomatic, kInfinite, kInfinite, 0, kInfinite,
    Ownership::kShared, DestinationOrder::kByReceptionTimestamp, 20'000'000};

// The lockstep data of a formation (vehicle states, group targets): reliable and TRANSIENT-LOCAL, so
// a sample written before the reader's side of the match completed is still delivered when it does
// (a volatile sample written just after a match can be lost, docs/REFERENCES.md); keep-last 16 per
// instance. The lockstep keeps at most two samples per instance in flight, so 16 leaves room for a
// few forged samples of the same key (rejected by validation) without evicting a genuine one. At
// most 64 instances: 32 vehicles plus room for samples naming unknown ids (rejected, counted).
// Heartbeat 20 ms on loopback (nothing is lost there); a configuration folder for several hosts sets
// 0.2 ms in fastdds.xml (profile formsim_lockstep, docs/LOCKSTEP.md "Lost packets").
inline constexpr QosProfile kLockstepQos{
    "lockstep", Reliability::kReliable, 100'000'000, Durability::kTransientLocal, HistoryKind::kKeepLast, 16,
    16 * 64, 64, 16, LivelinessKind::kAutomatic, kInfinite, kInfinite, 0, kInfinite,
    Ownership::kShared, DestinationOrder::kByReceptionTimestamp, 20'000'000};

// Evaluation telemetry: as "state", deeper so a recorder may fall behind by up to 64 ticks.
inline constexpr QosProfile kTelemetryQos{
    "telemetry", Reliability::kReliable, 100'000'000, Durability::kVolatile, HistoryKind::kKeepLast, 64,
    64 * kMaxInstances, kMaxInstances, 64, LivelinessKind::kAutomatic, kInfinite, kInfinite, 0, kInfinite,
    Ownership::kShared, DestinationOrder::kByReceptionTimestamp, 20'000'000};

// Run control: the latest command per run survives for late joiners (transient-local, keep-last 1).
inline constexpr QosProfile kCommandQos{
    "command", Reliability::kReliable, 100'000'000, Durability::kTransientLocal, HistoryKind::kKeepLast, 1,
    kMaxInstances, kMaxInstances, 1, LivelinessKind::kAutomatic, kInfinite, kInfinite, 0, kInfinite,
    Ownership::kShared, DestinationOrder::kByReceptionTimestamp, 20'000'000};

// Participant status ("ready" handshake and heartbeat): the latest status of each participant survives
// for late joiners, so start-up does not depend on the start order.
inline constexpr QosProfile kStatusQos{
    "status", Reliability::kReliable, 100'000'000, Durability::kTransientLocal, HistoryKind::kKeepLast, 1,
    kMaxInstances, kMaxInstances, 1, LivelinessKind::kAutomatic, kInfinite, kInfinite, 0, kInfinite,
    Ownership::kShared, DestinationOrder::kByReceptionTimestamp, 20'000'000};

inline constexpr std::array<const QosProfile*, 5> kQosProfiles{&kStateQos, &kLockstepQos, &kTelemetryQos,
                                                               &kCommandQos, &kStatusQos};

// The profile of that name, or nullptr.
const QosProfile* find_qos_profile(std::string_view name) noexcept;

}  // namespace formsim::messaging
