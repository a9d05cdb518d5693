#pragma once
// The seam between the vendor-neutral layer and its two back ends (messaging/fastdds/,
// messaging/cyclonedds/). Users include messaging/participant.hpp; only back ends implement these.
// No vendor header here.

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "messaging/topics.hpp"
#include "messaging/validation.hpp"

namespace formsim::messaging {

enum class Vendor : std::uint8_t { kFastDds, kCycloneDds };
struct ParticipantOptions;

namespace detail {

using Clock = std::chrono::steady_clock;

// A generation counter with a condition variable: back-end callbacks notify, user threads wait for a
// change. Waiting this way (not polling) wakes a waiter within the scheduler latency of an arrival.
class Signal {
 public:
  std::uint64_t generation() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return generation_;
  }
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
    }
    cv_.notify_all();
  }
  // Waits until the generation differs from `seen`; false if the deadline passed first.
  bool wait_changed(std::uint64_t seen, Clock::time_point deadline) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_until(lock, deadline, [&] { return generation_ != seen; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::uint64_t generation_ = 0;
};

// Where a reader's back end reports its events (data available, matches changed). The target can be
// switched between the reader's own Signal and a WaitSet's; the mutex guarantees no notification is
// still running on the old target once retarget() returns.
class SignalSlot {
 public:
  explicit SignalSlot(Signal* target) : target_(target) {}
  void notify() {
    std::lock_guard<std::mutex> lock(mutex_);
    target_->notify();
  }
  void retarget(Signal* target) {
    std::lock_guard<std::mutex> lock(mutex_);
    target_ = target;
  }
  Signal* target() {
    std::lock_guard<std::mutex> lock(mutex_);
    return target_;
  }

 private:
  std::mutex mutex_;
  Signal* target_;
};

// Result of taking one sample from a vendor reader.
enum class Next : std::uint8_t {
  kEmpty,    // nothing left
  kSample,   // *sample holds the converted sample (not yet validated)
  kInvalid,  // a sample arrived but could not be converted; reason says why
};

class WriterBackend {
 public:
  WriterBackend() = default;
  WriterBackend(const WriterBackend&) = delete;
  WriterBackend& operator=(const WriterBackend&) = delete;
  virtual ~WriterBackend() = default;

  // sample points to the neutral type of the writer's topic. False if the vendor refused it.
  virtual bool write(const void* sample) = 0;
  virtual int matched_count() = 0;
  // True once every matched reader acknowledged every sample written so far; false on timeout.
  virtual bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) = 0;
  // Notified by the back end whenever the matched readers change.
  Signal& signal() noexcept { return signal_; }

 private:
  Signal signal_;
};

class ReaderBackend {
 public:
  ReaderBackend() = default;
  ReaderBackend(const ReaderBackend&) = delete;
  ReaderBackend& operator=(const ReaderBackend&) = delete;
  virtual ~ReaderBackend() = default;

  // sample points to the neutral type of the reader's topic. If writer is not null, it receives the
  // first 6 bytes of the GUID (prefix) of the sample's writer: its authenticated identity in a secure
  // participant (messaging/security.hpp).
  virtual Next take_next(void* sample, RejectReason& reason, std::array<std::uint8_t, 6>* writer) = 0;
  // True if a sample is waiting (cheap: no copy).
  virtual bool has_data() = 0;
  virtual int matched_count() = 0;
};

class ParticipantBackend {
 public:
  ParticipantBackend() = default;
  ParticipantBackend(const ParticipantBackend&) = delete;
  ParticipantBackend& operator=(const ParticipantBackend&) = delete;
  virtual ~ParticipantBackend() = default;

  // The endpoints keep the participant alive. slot receives the reader's events until the reader is
  // destroyed. Both throw std::runtime_error if the vendor refuses.
  virtual std::unique_ptr<WriterBackend> create_writer(TopicKind kind, const QosProfile& qos) = 0;
  virtual std::unique_ptr<ReaderBackend> create_reader(TopicKind kind, const QosProfile& qos,
                                                       SignalSlot& slot) = 0;
  // True if the participant runs with DDS Security (ParticipantOptions::security).
  virtual bool secure() const noexcept = 0;
};

// Factories of the two back ends; config_file is the vendor's XML file (resolved by the caller).
std::shared_ptr<ParticipantBackend> make_fastdds_participant(int domain_id, const ParticipantOptions& options,
                                                             const std::string& config_file);
std::shared_ptr<ParticipantBackend> make_cyclonedds_participant(int domain_id, const ParticipantOptions& options,
                                                                const std::string& config_file);

}  // namespace detail
}  // namespace formsim::messaging
