#pragma once
// The vendor-neutral messaging API of formsim: a Participant on a DDS domain, typed Writers and
// Readers for the topic types of messaging/types.hpp, and a WaitSet over several readers.
//
//   auto p = Participant::create(Vendor::kCycloneDds, domain_id, {"vehicle-1"});
//   auto w = p.make_writer<VehicleState>();          // topic and QoS from messaging/topics.hpp
//   auto r = p.make_reader<GroupTargets>();
//   w.wait_for_readers(1, 5s);
//   w.write(state);
//   std::vector<GroupTarget> got;                    // reuse it: take() appends, never reallocates
//   if (r.wait(100ms)) r.take(got);                  // only validated samples (messaging/validation.hpp)
//
// Threads: vendor threads only notify; an endpoint (and a WaitSet) is used by one thread at a time.

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "messaging/backend.hpp"
#include "messaging/security.hpp"
#include "messaging/topics.hpp"
#include "messaging/types.hpp"
#include "messaging/validation.hpp"

namespace formsim::messaging {

using Duration = std::chrono::nanoseconds;

std::string_view to_string(Vendor v) noexcept;              // "fastdds" | "cyclonedds"
std::optional<Vendor> parse_vendor(std::string_view name) noexcept;
inline constexpr std::string_view kVendorNames = "fastdds|cyclonedds";

struct ParticipantOptions {
  std::string name = "formsim";  // participant name shown by discovery tools
  std::string config_dir;        // folder with fastdds.xml and cyclonedds.xml; empty: find_config_dir()
  std::string partition;         // DDS partition of every endpoint; empty: the default partition
  // This process replaces one that crashed (a restart from its journal): Fast DDS avoids the
  // participant ids whose shared-memory ports a killed process left behind, which its peers may
  // still write into (measured: a restarted vehicle on the dead one's id then never received the
  // coordinator's samples).
  bool replaces_crashed = false;
  // DDS Security (docs/SECURITY.md): authenticate with these files, encrypt, and accept a sample only
  // from a writer authenticated as its header.source_id. Unset: a plain participant.
  std::optional<SecurityFiles> security;
};

struct WriterOptions {
  std::string qos;  // a profile name of messaging/topics.hpp; empty: the topic's default
};

struct ReaderOptions {
  std::string qos;      // a profile name of messaging/topics.hpp; empty: the topic's default
  ReaderFilter filter;  // known ids; empty: accept any
};

template <class T>
class Writer;
template <class T>
class Reader;
class WaitSet;

namespace detail {
const QosProfile& resolve_qos(std::string_view name, TopicKind kind);

// The untyped part of a Reader: back end, event signal, validation statistics and rejection log.
class ReaderCore {
 public:
  ReaderCore(ParticipantBackend& participant, TopicKind kind, const QosProfile& qos, ReaderFilter filter);
  // (a secure participant's readers check the writer of each sample: check())
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  // Next converted sample into *sample; conversion failures are counted and skipped. False if none left.
  bool next(void* sample);
  void accept() noexcept { ++stats_.accepted; }
  // `reason` of the validation, or kForgedSource if the reader is secure and the writer of the sample
  // last returned by next() is not authenticated as header.source_id.
  RejectReason check(RejectReason reason, const SampleHeader& header) const {
    if (reason != RejectReason::kNone || !secure_) return reason;
    return writer_may_speak_as(writer_, header.source_id.view()) ? RejectReason::kNone : RejectReason::kForgedSource;
  }
  // Counts a rejection and logs the first one per reason, then a summary at most every 10 s.
  void reject(RejectReason reason, const SampleHeader* header);  // header: nullptr if unknown

  bool has_data() { return backend_->has_data(); }
  int matched_count() { return backend_->matched_count(); }
  // Waits until pred() holds, re-checking whenever the reader (or its WaitSet) is notified.
  template <class Pred>
  bool wait_until(Pred&& pred, Clock::time_point deadline) {
    Signal* signal = slot_.target();
    for (;;) {
      const std::uint64_t seen = signal->generation();
      if (pred()) {
        return true;
      }
      if (!signal->wait_changed(seen, deadline)) {
        return pred();
      }
    }
  }

  const ReaderFilter& filter() const noexcept { return filter_; }
  void set_filter(ReaderFilter filter) { filter_ = std::move(filter); }
  void set_tick_window(std::int64_t min_tick, std::int64_t max_tick) noexcept {
    filter_.min_tick = min_tick;
    filter_.max_tick = max_tick;
  }
  const ReaderStats& stats() const noexcept { return stats_; }
  const QosProfile& qos() const noexcept { return qos_; }
  TopicKind kind() const noexcept { return kind_; }

 private:
  friend class formsim::messaging::WaitSet;
  struct LogState {
    Clock::time_point last_log{};
    std::uint64_t suppressed = 0;
    bool logged = false;
  };

  TopicKind kind_;
  bool secure_;
  GuidHead writer_{};  // of the sample last returned by next() (secure readers only)
  const QosProfile& qos_;
  ReaderFilter filter_;
  ReaderStats stats_;
  std::array<LogState, kRejectReasonCount> log_{};
  WaitSet* waitset_ = nullptr;
  Signal own_signal_;
  SignalSlot slot_{&own_signal_};
  std::unique_ptr<ReaderBackend> backend_;  // last: destroyed first, so no callback outlives the rest
};
}  // namespace detail

class Participant {
 public:
  // Joins domain_id (0..232) with the vendor's file from the configuration folder (messaging/config.hpp).
  // Throws std::runtime_error naming what failed: configuration file, domain id or vendor error.
  static Participant create(Vendor vendor, int domain_id, const ParticipantOptions& options = {});

  Vendor vendor() const noexcept { return vendor_; }
  int domain_id() const noexcept { return domain_id_; }
  const std::string& name() const noexcept { return name_; }

  // Topic and default QoS come from TopicTraits<T>. Throw std::invalid_argument for an unknown QoS
  // profile name and std::runtime_error if the vendor refuses the endpoint.
  template <class T>
  Writer<T> make_writer(const WriterOptions& options = {}) {
    const QosProfile& qos = detail::resolve_qos(options.qos, TopicTraits<T>::kKind);
    return Writer<T>(backend_->create_writer(TopicTraits<T>::kKind, qos), qos);
  }
  template <class T>
  Reader<T> make_reader(ReaderOptions options = {}) {
    const QosProfile& qos = detail::resolve_qos(options.qos, TopicTraits<T>::kKind);
    return Reader<T>(std::make_unique<detail::ReaderCore>(*backend_, TopicTraits<T>::kKind, qos,
                                                          std::move(options.filter)));
  }

 private:
  Participant(std::shared_ptr<detail::ParticipantBackend> backend, Vendor vendor, int domain_id,
              std::string name);
  std::shared_ptr<detail::ParticipantBackend> backend_;
  Vendor vendor_;
  int domain_id_;
  std::string name_;
};

template <class T>
class Writer {
 public:
  // Publishes one sample as is: the writer does not validate (readers do), so a probe can send bad
  // ones. False if the vendor refused it (logged).
  bool write(const T& sample) { return impl_->write(&sample); }

  int matched_readers() const { return impl_->matched_count(); }
  // True once at least n readers are matched; false on timeout.
  bool wait_for_readers(int n, Duration timeout) const {
    const auto deadline = detail::Clock::now() + timeout;
    detail::Signal& signal = impl_->signal();
    for (;;) {
      const std::uint64_t seen = signal.generation();
      if (impl_->matched_count() >= n) {
        return true;
      }
      if (!signal.wait_changed(seen, deadline)) {
        return impl_->matched_count() >= n;
      }
    }
  }
  // True once every matched reader has acknowledged everything written so far (reliable QoS); call it
  // before exiting so the last samples are not lost with the process. False on timeout.
  bool wait_for_acknowledgments(Duration timeout) const { return impl_->wait_for_acknowledgments(timeout); }
  const QosProfile& qos() const noexcept { return *qos_; }
  static constexpr std::string_view topic() noexcept { return TopicTraits<T>::kTopicName; }

 private:
  friend class Participant;
  Writer(std::unique_ptr<detail::WriterBackend> impl, const QosProfile& qos) : impl_(std::move(impl)), qos_(&qos) {}
  std::unique_ptr<detail::WriterBackend> impl_;
  const QosProfile* qos_;
};

template <class T>
class Reader {
 public:
  // Appends every valid sample available (at most max) to out; returns how many. Reuse `out` across
  // calls (clear() keeps its capacity) and taking allocates nothing.
  std::size_t take(std::vector<T>& out, std::size_t max = std::numeric_limits<std::size_t>::max()) {
    std::size_t n = 0;
    T sample;
    while (n < max && core_->next(&sample)) {
      const RejectReason reason = core_->check(validate(sample, core_->filter()), sample.header);
      if (reason == RejectReason::kNone) {
        core_->accept();
        out.push_back(sample);
        ++n;
      } else {
        core_->reject(reason, &sample.header);
      }
    }
    return n;
  }
  // The next valid sample, if one is available now.
  std::optional<T> take_one() {
    T sample;
    while (core_->next(&sample)) {
      const RejectReason reason = core_->check(validate(sample, core_->filter()), sample.header);
      if (reason == RejectReason::kNone) {
        core_->accept();
        return sample;
      }
      core_->reject(reason, &sample.header);
    }
    return std::nullopt;
  }

  // True as soon as a sample is waiting (it may still be rejected by take); false on timeout.
  bool wait(Duration timeout) {
    return wait_until([&] { return core_->has_data(); }, timeout);
  }
  // Calls pred() now and whenever this reader is notified (data, matches), until it returns true
  // (-> true) or the timeout passes (-> false, after a last call). pred typically takes and checks.
  template <class Pred>
  bool wait_until(Pred&& pred, Duration timeout) {
    return core_->wait_until(pred, detail::Clock::now() + timeout);
  }
  // Takes samples into out until one with header.tick >= min_tick has been taken (true) or the
  // timeout passes (false). Earlier-tick samples taken meanwhile are kept in out too.
  bool take_until_tick(std::vector<T>& out, std::int64_t min_tick, Duration timeout) {
    std::size_t checked = out.size();
    auto reached = [&] {
      take(out);
      for (; checked < out.size(); ++checked) {
        if (out[checked].header.tick >= min_tick) {
          return true;
        }
      }
      return false;
    };
    return wait_until(reached, timeout);
  }

  int matched_writers() const { return core_->matched_count(); }
  // True once at least n writers are matched; false on timeout.
  bool wait_for_writers(int n, Duration timeout) {
    return wait_until([&] { return core_->matched_count() >= n; }, timeout);
  }

  // True once no writer is matched any more (they all left); false on timeout.
  bool wait_for_no_writers(Duration timeout) {
    return wait_until([&] { return core_->matched_count() == 0; }, timeout);
  }

  const ReaderStats& stats() const noexcept { return core_->stats(); }
  const QosProfile& qos() const noexcept { return core_->qos(); }
  static constexpr std::string_view topic() noexcept { return TopicTraits<T>::kTopicName; }

  // What take() accepts from now on (messaging/validation.hpp). Same thread as take().
  const ReaderFilter& filter() const noexcept { return core_->filter(); }
  void set_filter(ReaderFilter filter) { core_->set_filter(std::move(filter)); }
  // Accept only samples with min_tick <= header.tick <= max_tick (kTickInPast / kTickTooFarAhead).
  void set_tick_window(std::int64_t min_tick, std::int64_t max_tick) noexcept {
    core_->set_tick_window(min_tick, max_tick);
  }

 private:
  friend class Participant;
  friend class WaitSet;
  explicit Reader(std::unique_ptr<detail::ReaderCore> core) : core_(std::move(core)) {}
  std::unique_ptr<detail::ReaderCore> core_;
};

// Waits on several readers at once (for example one per topic the lockstep loop needs). A reader is
// attached to at most one WaitSet; destroying either side detaches.
class WaitSet {
 public:
  WaitSet() = default;
  ~WaitSet();
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;

  template <class T>
  void attach(Reader<T>& reader) {
    attach_core(*reader.core_);
  }
  template <class T>
  void detach(Reader<T>& reader) {
    detach_core(*reader.core_);
  }

  // True as soon as any attached reader has a sample waiting; false on timeout.
  bool wait(Duration timeout);
  // Calls poll() now and again whenever an attached reader is notified, until poll() returns true
  // (-> true) or the timeout passes (-> false, after a last poll). poll typically takes from the
  // readers and checks whether everything for the current tick has arrived.
  template <class Poll>
  bool wait_until(Poll&& poll, Duration timeout) {
    const auto deadline = detail::Clock::now() + timeout;
    for (;;) {
      const std::uint64_t seen = signal_.generation();
      if (poll()) {
        return true;
      }
      if (!signal_.wait_changed(seen, deadline)) {
        return poll();
      }
    }
  }

 private:
  friend class detail::ReaderCore;
  void attach_core(detail::ReaderCore& core);
  void detach_core(detail::ReaderCore& core);
  detail::Signal signal_;
  std::vector<detail::ReaderCore*> readers_;
};

}  // namespace formsim::messaging
