#include "messaging/participant.hpp"

#include <algorithm>
#include <stdexcept>

#include "messaging/config.hpp"
#include "messaging/log.hpp"

namespace formsim::messaging {

std::string_view to_string(Vendor v) noexcept {
  switch (v) {
    case Vendor::kFastDds: return "fastdds";
    case Vendor::kCycloneDds: return "cyclonedds";
  }
  return "invalid";
}

std::optional<Vendor> parse_vendor(std::string_view name) noexcept {
  if (name == "fastdds") {
    return Vendor::kFastDds;
  }
  if (name == "cyclonedds") {
    return Vendor::kCycloneDds;
  }
  return std::nullopt;
}

// Both vendors map domain d to UDP ports 7400 + 250 d + ...; above 232 the ports leave the 16-bit range.
static constexpr int kMaxDomainId = 232;

Participant Participant::create(Vendor vendor, int domain_id, const ParticipantOptions& options) {
  if (domain_id < 0 || domain_id > kMaxDomainId) {
    throw std::runtime_error("DDS domain id " + std::to_string(domain_id) + " is out of range 0.." +
                             std::to_string(kMaxDomainId));
  }
  if (options.name.empty() || options.name.size() > Id::kCapacity) {
    throw std::runtime_error("participant name '" + options.name + "' must have 1.." +
                             std::to_string(Id::kCapacity) + " characters");
  }
  const std::string file = config_file(find_config_dir(options.config_dir), vendor);
  std::shared_ptr<detail::ParticipantBackend> backend =
      vendor == Vendor::kFastDds ? detail::make_fastdds_participant(domain_id, options, file)
                                 : detail::make_cyclonedds_participant(domain_id, options, file);
  return Participant(std::move(backend), vendor, domain_id, options.name);
}

Participant::Participant(std::shared_ptr<detail::ParticipantBackend> backend, Vendor vendor, int domain_id,
                         std::string name)
    : backend_(std::move(backend)), vendor_(vendor), domain_id_(domain_id), name_(std::move(name)) {}

namespace detail {

const QosProfile& resolve_qos(std::string_view name, TopicKind kind) {
  const std::string_view wanted = name.empty() ? default_qos_name(kind) : name;
  if (const QosProfile* p = find_qos_profile(wanted)) {
    return *p;
  }
  std::string known;
  for (const QosProfile* p : kQosProfiles) {
    known += known.empty() ? "" : ", ";
    known += p->name;
  }
  throw std::invalid_argument("unknown QoS profile '" + std::string(wanted) + "' (known: " + known + ")");
}

ReaderCore::ReaderCore(ParticipantBackend& participant, TopicKind kind, const QosProfile& qos, ReaderFilter filter)
    : kind_(kind),
      secure_(participant.secure()),
      qos_(qos),
      filter_(std::move(filter)),
      backend_(participant.create_reader(kind, qos, slot_)) {}

ReaderCore::~ReaderCore() {
  if (waitset_ != nullptr) {
    waitset_->detach_core(*this);
  }
}

bool ReaderCore::next(void* sample) {
  for (;;) {
    RejectReason reason = RejectReason::kNone;
    switch (backend_->take_next(sample, reason, secure_ ? &writer_ : nullptr)) {
      case Next::kEmpty: return false;
      case Next::kSample: return true;
      case Next::kInvalid: reject(reason, nullptr); break;
    }
  }
}

void ReaderCore::reject(RejectReason reason, const SampleHeader* header) {
  const auto index = static_cast<std::size_t>(reason);
  ++stats_.rejected[index];
  // First rejection per reason: logged at once. Later ones: counted, summarised at most every 10 s, so
  // a misbehaving writer at 1 kHz cannot flood the log.
  constexpr auto kSummaryPeriod = std::chrono::seconds(10);
  LogState& log = log_[index];
  const auto now = Clock::now();
  if (!log.logged) {
    log.logged = true;
    log.last_log = now;
    log_line("formsim-messaging: rejected a sample on topic '" + std::string(topic_name(kind_)) + "': " +
             std::string(to_string(reason)) +
             (header != nullptr ? " (source '" + header->source_id.str() + "', tick " + std::to_string(header->tick) + ")"
                                : std::string(" (could not be decoded)")) +
             "; further rejections for this reason are summarised every " +
             std::to_string(kSummaryPeriod.count()) + " s");
    return;
  }
  ++log.suppressed;
  if (now - log.last_log >= kSummaryPeriod) {
    log_line("formsim-messaging: rejected " + std::to_string(log.suppressed) + " more samples on topic '" +
             std::string(topic_name(kind_)) + "': " + std::string(to_string(reason)) + " (total " +
             std::to_string(stats_.rejected[index]) + ")");
    log.suppressed = 0;
    log.last_log = now;
  }
}

}  // namespace detail

WaitSet::~WaitSet() {
  while (!readers_.empty()) {
    detach_core(*readers_.back());
  }
}

void WaitSet::attach_core(detail::ReaderCore& core) {
  if (core.waitset_ == this) {
    return;
  }
  if (core.waitset_ != nullptr) {
    core.waitset_->detach_core(core);
  }
  core.waitset_ = this;
  core.slot_.retarget(&signal_);
  readers_.push_back(&core);
  signal_.notify();  // wake a waiter so it re-checks with the new reader included
}

void WaitSet::detach_core(detail::ReaderCore& core) {
  auto it = std::find(readers_.begin(), readers_.end(), &core);
  if (it == readers_.end()) {
    return;
  }
  readers_.erase(it);
  core.slot_.retarget(&core.own_signal_);
  core.waitset_ = nullptr;
}

bool WaitSet::wait(Duration timeout) {
  return wait_until(
      [&] { return std::any_of(readers_.begin(), readers_.end(), [](detail::ReaderCore* r) { return r->has_data(); }); },
      timeout);
}

}  // namespace formsim::messaging
