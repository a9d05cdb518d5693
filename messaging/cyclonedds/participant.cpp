// Cyclone DDS back end: domain, participant, typed writers and readers (messaging/backend.hpp).
#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <dds/dds.h>

#include "messaging/backend.hpp"
#include "messaging/cyclonedds/convert.hpp"
#include "messaging/cyclonedds/qos.hpp"
#include "messaging/log.hpp"
#include "messaging/participant.hpp"

namespace formsim::messaging::detail {
namespace {

using cyclonedds::CycloneType;

constexpr std::size_t kKindCount = 0
#define FORMSIM_X(Type, topic, profile) +1
    FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
    ;

std::string error_text(dds_return_t rc) { return dds_strretcode(rc); }

// Cyclone reads its configuration when a domain is created. The first participant on a domain creates
// it from the config file (dds_create_domain, so CYCLONEDDS_URI plays no part); the last one deletes it.
class DomainRegistry {
 public:
  static DomainRegistry& instance() {
    static DomainRegistry registry;
    return registry;
  }
  void acquire(int domain_id, const std::string& config_file) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = domains_[domain_id];
    if (e.refs == 0) {
      const std::string uri = "file://" + config_file;
      const dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(domain_id), uri.c_str());
      if (domain < 0) {
        domains_.erase(domain_id);
        throw std::runtime_error("Cyclone DDS could not create domain " + std::to_string(domain_id) + " from '" +
                                 config_file + "': " + error_text(domain));
      }
      e.domain = domain;
      e.config_file = config_file;
    } else if (e.config_file != config_file) {
      log_line("formsim-messaging: Cyclone DDS domain " + std::to_string(domain_id) + " already uses '" +
               e.config_file + "'; ignoring '" + config_file + "'");
    }
    ++e.refs;
  }
  void release(int domain_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it != domains_.end() && --it->second.refs == 0) {
      dds_delete(it->second.domain);
      domains_.erase(it);
    }
  }

 private:
  struct Entry {
    dds_entity_t domain = 0;
    int refs = 0;
    std::string config_file;
  };
  std::mutex mutex_;
  std::map<int, Entry> domains_;
};

struct ListenerDeleter {
  void operator()(dds_listener_t* l) const noexcept { dds_delete_listener(l); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

class CycloneParticipant final : public ParticipantBackend,
                                 public std::enable_shared_from_this<CycloneParticipant> {
 public:
  CycloneParticipant(int domain_id, const ParticipantOptions& options, const std::string& config_file)
      : domain_id_(domain_id), secure_(options.security.has_value()) {
    DomainRegistry::instance().acquire(domain_id, config_file);
    const cyclonedds::QosPtr qos = secure_ ? cyclonedds::participant_qos(options.name, *options.security)
                                           : cyclonedds::participant_qos(options.name);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id), qos.get(), nullptr);
    if (participant_ < 0) {
      const dds_return_t rc = participant_;
      DomainRegistry::instance().release(domain_id);
      throw std::runtime_error("Cyclone DDS could not create a participant on domain " + std::to_string(domain_id) +
                               ": " + error_text(rc));
    }
    publisher_ = dds_create_publisher(participant_, cyclonedds::group_qos(options.partition).get(), nullptr);
    subscriber_ = dds_create_subscriber(participant_, cyclonedds::group_qos(options.partition).get(), nullptr);
    if (publisher_ < 0 || subscriber_ < 0) {
      destroy();
      throw std::runtime_error("Cyclone DDS could not create a publisher/subscriber (partition '" +
                               options.partition + "')");
    }
  }
  ~CycloneParticipant() override { destroy(); }

  std::unique_ptr<WriterBackend> create_writer(TopicKind kind, const QosProfile& qos) override;
  std::unique_ptr<ReaderBackend> create_reader(TopicKind kind, const QosProfile& qos, SignalSlot& slot) override;

  bool secure() const noexcept override { return secure_; }
  dds_entity_t publisher() const noexcept { return publisher_; }
  dds_entity_t subscriber() const noexcept { return subscriber_; }

  template <class T>
  dds_entity_t topic() {
    std::lock_guard<std::mutex> lock(mutex_);
    dds_entity_t& t = topics_[static_cast<std::size_t>(TopicTraits<T>::kKind)];
    if (t == 0) {
      const std::string name(TopicTraits<T>::kTopicName);
      const dds_entity_t created =
          dds_create_topic(participant_, CycloneType<T>::descriptor(), name.c_str(),
                           cyclonedds::topic_qos(*find_qos_profile(TopicTraits<T>::kDefaultQos)).get(), nullptr);
      if (created < 0) {
        throw std::runtime_error("Cyclone DDS could not create topic " + name + ": " + error_text(created));
      }
      t = created;
    }
    return t;
  }

 private:
  void destroy() {
    if (participant_ > 0) {
      dds_delete(participant_);  // deletes every contained entity
      participant_ = 0;
      DomainRegistry::instance().release(domain_id_);
    }
  }

  int domain_id_;
  bool secure_;
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
  std::mutex mutex_;
  std::array<dds_entity_t, kKindCount> topics_{};
};

template <class T>
class CycloneWriter final : public WriterBackend {
 public:
  CycloneWriter(std::shared_ptr<CycloneParticipant> participant, const QosProfile& qos)
      : participant_(std::move(participant)) {
    ListenerPtr listener(dds_create_listener(this));
    dds_lset_publication_matched(listener.get(), &CycloneWriter::on_matched);
    dds_lset_offered_incompatible_qos(listener.get(), &CycloneWriter::on_incompatible);
    writer_ = dds_create_writer(participant_->publisher(), participant_->topic<T>(),
                                cyclonedds::writer_qos(qos).get(), listener.get());
    if (writer_ < 0) {
      throw std::runtime_error("Cyclone DDS could not create a writer on " + std::string(TopicTraits<T>::kTopicName) +
                               " with QoS '" + std::string(qos.name) + "': " + error_text(writer_));
    }
  }
  ~CycloneWriter() override { dds_delete(writer_); }

  bool write(const void* sample) override {
    typename CycloneType<T>::C c{};
    cyclonedds::to_cyclone(*static_cast<const T*>(sample), c, scratch_);
    const dds_return_t rc = dds_write(writer_, &c);
    if (rc != DDS_RETCODE_OK) {
      log_line("formsim-messaging: Cyclone DDS refused a write on " + std::string(TopicTraits<T>::kTopicName) + ": " +
               error_text(rc));
      return false;
    }
    return true;
  }
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) override {
    return dds_wait_for_acks(writer_, timeout.count()) == DDS_RETCODE_OK;
  }
  int matched_count() override {
    dds_publication_matched_status_t status{};
    dds_get_publication_matched_status(writer_, &status);
    return static_cast<int>(status.current_count);
  }

 private:
  static void on_matched(dds_entity_t, const dds_publication_matched_status_t, void* self) {
    static_cast<CycloneWriter*>(self)->signal().notify();
  }
  static void on_incompatible(dds_entity_t, const dds_offered_incompatible_qos_status_t status, void*) {
    log_line("formsim-messaging: Cyclone DDS writer on " + std::string(TopicTraits<T>::kTopicName) +
             " offers QoS incompatible with a reader (policy id " + std::to_string(status.last_policy_id) + ")");
  }

  std::shared_ptr<CycloneParticipant> participant_;
  dds_entity_t writer_ = 0;
  cyclonedds::CycloneScratch<T> scratch_;  // what the sequences of a written sample point into
};

template <class T>
class CycloneReader final : public ReaderBackend {
 public:
  CycloneReader(std::shared_ptr<CycloneParticipant> participant, const QosProfile& qos, SignalSlot& slot)
      : participant_(std::move(participant)), slot_(slot), report_lost_(qos.durability == Durability::kVolatile) {
    for (std::size_t i = 0; i < kBatch; ++i) {
      pointers_[i] = &samples_[i];
    }
    ListenerPtr listener(dds_create_listener(this));
    dds_lset_data_available(listener.get(), &CycloneReader::on_data);
    dds_lset_subscription_matched(listener.get(), &CycloneReader::on_matched);
    dds_lset_requested_incompatible_qos(listener.get(), &CycloneReader::on_incompatible);
    dds_lset_sample_lost(listener.get(), &CycloneReader::on_lost);
    dds_lset_sample_rejected(listener.get(), &CycloneReader::on_rejected);
    reader_ = dds_create_reader(participant_->subscriber(), participant_->topic<T>(),
                                cyclonedds::reader_qos(qos).get(), listener.get());
    if (reader_ < 0) {
      throw std::runtime_error("Cyclone DDS could not create a reader on " + std::string(TopicTraits<T>::kTopicName) +
                               " with QoS '" + std::string(qos.name) + "': " + error_text(reader_));
    }
    condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
  }
  ~CycloneReader() override {
    dds_delete(reader_);  // also deletes the read condition; no callback runs after this
    for (auto& s : samples_) {
      dds_sample_free(&s, CycloneType<T>::descriptor(), DDS_FREE_CONTENTS);
    }
  }

  Next take_next(void* sample, RejectReason& reason, GuidHead* writer) override {
    for (;;) {
      if (next_ == count_) {
        // Samples are taken in batches into buffers owned here; sequences inside them are allocated
        // by Cyclone once and reused afterwards.
        const dds_return_t n = dds_take(reader_, pointers_.data(), infos_.data(), kBatch, kBatch);
        if (n <= 0) {
          next_ = count_ = 0;
          return Next::kEmpty;
        }
        next_ = 0;
        count_ = static_cast<std::size_t>(n);
      }
      const std::size_t i = next_++;
      if (!infos_[i].valid_data) {
        continue;  // instance state change (disposed, no writers): no sample
      }
      if (writer != nullptr) *writer = writer_of(infos_[i].publication_handle);
      reason = cyclonedds::from_cyclone(samples_[i], *static_cast<T*>(sample));
      return reason == RejectReason::kNone ? Next::kSample : Next::kInvalid;
    }
  }
  bool has_data() override { return next_ < count_ || dds_triggered(condition_) > 0; }
  int matched_count() override {
    dds_subscription_matched_status_t status{};
    dds_get_subscription_matched_status(reader_, &status);
    return static_cast<int>(status.current_count);
  }

 private:
  static constexpr std::size_t kBatch = 16;

  // The participant GUID head of a writer, learnt when it matched (a sample can be taken after its
  // writer left, when Cyclone no longer has the writer's data). Zero if unknown: no identity.
  GuidHead writer_of(dds_instance_handle_t handle) {
    std::lock_guard<std::mutex> lock(writers_mutex_);
    auto it = writers_.find(handle);
    if (it == writers_.end()) it = writers_.emplace(handle, lookup_writer(handle)).first;
    return it->second;
  }
  GuidHead lookup_writer(dds_instance_handle_t handle) const {
    GuidHead head{};
    if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, handle)) {
      std::copy_n(ep->participant_key.v, head.size(), head.begin());
      dds_builtintopic_free_endpoint(ep);
    }
    return head;
  }

  static void on_data(dds_entity_t, void* self) { static_cast<CycloneReader*>(self)->slot_.notify(); }
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t status, void* self) {
    auto* r = static_cast<CycloneReader*>(self);
    if (r->participant_->secure() && status.current_count_change > 0 && r->reader_ > 0) {
      const GuidHead head = r->lookup_writer(status.last_publication_handle);
      std::lock_guard<std::mutex> lock(r->writers_mutex_);
      r->writers_[status.last_publication_handle] = head;
    }
    r->slot_.notify();
  }
  static void on_incompatible(dds_entity_t, const dds_requested_incompatible_qos_status_t status, void*) {
    log_line("formsim-messaging: Cyclone DDS reader on " + std::string(TopicTraits<T>::kTopicName) +
             " requests QoS incompatible with a writer (policy id " + std::to_string(status.last_policy_id) + ")");
  }
  static void on_lost(dds_entity_t, const dds_sample_lost_status_t status, void* self) {
    if (!static_cast<CycloneReader*>(self)->report_lost_) {
      return;
    }
    log_line("formsim-messaging: Cyclone DDS reader on " + std::string(TopicTraits<T>::kTopicName) +
             " lost samples (" + std::to_string(status.total_count) + " in total)");
  }
  static void on_rejected(dds_entity_t, const dds_sample_rejected_status_t status, void*) {
    log_line("formsim-messaging: Cyclone DDS reader on " + std::string(TopicTraits<T>::kTopicName) +
             " rejected samples for lack of resources (" + std::to_string(status.total_count) + " in total)");
  }

  std::shared_ptr<CycloneParticipant> participant_;
  SignalSlot& slot_;
  bool report_lost_;  // as in the Fast DDS back end: only losses of volatile (live) data
  dds_entity_t reader_ = 0;
  dds_entity_t condition_ = 0;
  std::array<typename CycloneType<T>::C, kBatch> samples_{};
  std::array<void*, kBatch> pointers_{};
  std::array<dds_sample_info_t, kBatch> infos_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::mutex writers_mutex_;
  std::map<dds_instance_handle_t, GuidHead> writers_;  // secure participants only
};

std::unique_ptr<WriterBackend> CycloneParticipant::create_writer(TopicKind kind, const QosProfile& qos) {
  switch (kind) {
#define FORMSIM_X(Type, topic, profile) \
  case TopicKind::k##Type:              \
    return std::make_unique<CycloneWriter<Type>>(shared_from_this(), qos);
    FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
  }
  throw std::invalid_argument("unknown topic kind");
}

std::unique_ptr<ReaderBackend> CycloneParticipant::create_reader(TopicKind kind, const QosProfile& qos,
                                                                 SignalSlot& slot) {
  switch (kind) {
#define FORMSIM_X(Type, topic, profile) \
  case TopicKind::k##Type:              \
    return std::make_unique<CycloneReader<Type>>(shared_from_this(), qos, slot);
    FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
  }
  throw std::invalid_argument("unknown topic kind");
}

}  // namespace

std::shared_ptr<ParticipantBackend> make_cyclonedds_participant(int domain_id, const ParticipantOptions& options,
                                                                const std::string& config_file) {
  return std::make_shared<CycloneParticipant>(domain_id, options, config_file);
}

}  // namespace formsim::messaging::detail
