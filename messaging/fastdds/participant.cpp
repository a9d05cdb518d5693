// Fast DDS back end: participant, typed writers and readers (messaging/backend.hpp).
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <memory>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "messaging/backend.hpp"
#include "messaging/fastdds/convert.hpp"
#include "messaging/fastdds/qos.hpp"
#include "messaging/log.hpp"
#include "messaging/participant.hpp"

namespace formsim::messaging::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
using fastdds::FastType;

// Participant profile every formsim process uses (config/fastdds.xml).
constexpr const char* kParticipantProfile = "formsim_participant";
constexpr std::size_t kKindCount = 0
#define FORMSIM_X(Type, topic, profile) +1
    FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
    ;

// Fast DDS keeps XML profiles in a process-wide registry: load each file once, before any participant.
void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file) != 0) {
    return;
  }
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS could not load the XML profiles in '" + file + "'");
  }
  loaded.insert(file);
}

bool udp_port_free(std::uint32_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {
    return false;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool free = ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return free;
}

// Fast DDS numbers automatic participant ids with a per-process counter that only grows, and its
// unicast discovery reaches only the ids below the UDP transport's maxInitialPeersRange: the 33rd
// participant one process creates could never meet another new one. So the back end picks the lowest
// id that no participant of this process holds and whose discovery port is free on this host
// (Cyclone's participant indices use the same ports). The port test alone is not enough inside one
// process: a participant created a moment ago may not have bound its port yet.
// Fast DDS names a shared-memory port after its UDP port number (metatraffic unicast port p,
// user unicast p + 1); a killed process leaves the segments in /dev/shm.
bool shm_port_left(std::uint32_t port) {
  std::error_code ec;
  return std::filesystem::exists("/dev/shm/fastrtps_port" + std::to_string(port), ec) ||
         std::filesystem::exists("/dev/shm/fastrtps_port" + std::to_string(port + 1), ec);
}

class ParticipantIds {
 public:
  static ParticipantIds& instance() {
    static ParticipantIds ids;
    return ids;
  }
  // -1: let Fast DDS choose (the XML fixed an id, or every id in range is taken).
  std::int32_t acquire(const dds::DomainParticipantQos& qos, int domain_id, bool avoid_stale_shm) {
    if (qos.wire_protocol().participant_id >= 0) {
      return qos.wire_protocol().participant_id;  // set in the XML: respected
    }
    std::uint32_t range = 4;  // Fast DDS's built-in UDP transport
    for (const auto& t : qos.transport().user_transports) {
      if (const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get())) {
        range = udp->max_initial_peers_range();
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::uint32_t id = 0; id < range; ++id) {
      const auto key = std::make_pair(domain_id, static_cast<std::int32_t>(id));
      const std::uint32_t port = qos.wire_protocol().port.getUnicastPort(static_cast<std::uint32_t>(domain_id), id);
      if (held_.count(key) == 0 && udp_port_free(port) && !(avoid_stale_shm && shm_port_left(port))) {
        held_.insert(key);
        return key.second;
      }
    }
    return -1;
  }
  void release(int domain_id, std::int32_t id) {
    std::lock_guard<std::mutex> lock(mutex_);
    held_.erase(std::make_pair(domain_id, id));
  }

 private:
  std::mutex mutex_;
  std::set<std::pair<int, std::int32_t>> held_;
};

std::string policy_name(dds::QosPolicyId_t id) {
  return std::to_string(static_cast<int>(id));
}

class FastParticipant final : public ParticipantBackend, public std::enable_shared_from_this<FastParticipant> {
 public:
  FastParticipant(int domain_id, const ParticipantOptions& options, const std::string& config_file)
      : factory_(dds::DomainParticipantFactory::get_shared_instance()),
        domain_id_(domain_id),
        secure_(options.security.has_value()) {
    load_profiles_once(config_file);
    dds::DomainParticipantQos qos;
    if (factory_->get_participant_qos_from_profile(kParticipantProfile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("'" + config_file + "' has no Fast DDS participant profile '" + kParticipantProfile +
                               "'");
    }
    qos.name(options.name);
    if (options.security) fastdds::add_security_properties(qos, *options.security);
    participant_id_ = ParticipantIds::instance().acquire(qos, domain_id, options.replaces_crashed);
    qos.wire_protocol().participant_id = participant_id_;
    participant_ = factory_->create_participant(static_cast<dds::DomainId_t>(domain_id), qos, nullptr,
                                                dds::StatusMask::none());
    if (participant_ == nullptr) {
      ParticipantIds::instance().release(domain_id, participant_id_);
      throw std::runtime_error("Fast DDS could not create a participant on domain " + std::to_string(domain_id) +
                               " with profile '" + kParticipantProfile + "' of '" + config_file + "'");
    }
    publisher_ = participant_->create_publisher(fastdds::publisher_qos(options.partition), nullptr,
                                                dds::StatusMask::none());
    subscriber_ = participant_->create_subscriber(fastdds::subscriber_qos(options.partition), nullptr,
                                                  dds::StatusMask::none());
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      destroy();
      throw std::runtime_error("Fast DDS could not create a publisher/subscriber (partition '" +
                               options.partition + "')");
    }
  }
  ~FastParticipant() override { destroy(); }

  std::unique_ptr<WriterBackend> create_writer(TopicKind kind, const QosProfile& qos) override;
  std::unique_ptr<ReaderBackend> create_reader(TopicKind kind, const QosProfile& qos, SignalSlot& slot) override;

  bool secure() const noexcept override { return secure_; }
  dds::Publisher* publisher() const noexcept { return publisher_; }
  dds::Subscriber* subscriber() const noexcept { return subscriber_; }

  // The topic of a kind, created (and its type registered) on first use.
  template <class T>
  dds::Topic* topic() {
    constexpr TopicKind kind = TopicTraits<T>::kKind;
    std::lock_guard<std::mutex> lock(mutex_);
    dds::Topic*& t = topics_[static_cast<std::size_t>(kind)];
    if (t == nullptr) {
      dds::TypeSupport type(new typename FastType<T>::PubSub());
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("Fast DDS could not register type " + std::string(TopicTraits<T>::kTypeName));
      }
      t = participant_->create_topic(std::string(TopicTraits<T>::kTopicName), type.get_type_name(),
                                     fastdds::topic_qos(*find_qos_profile(TopicTraits<T>::kDefaultQos)));
      if (t == nullptr) {
        throw std::runtime_error("Fast DDS could not create topic " + std::string(TopicTraits<T>::kTopicName));
      }
    }
    return t;
  }

 private:
  void destroy() {
    if (participant_ != nullptr) {
      participant_->delete_contained_entities();
      factory_->delete_participant(participant_);
      participant_ = nullptr;
      ParticipantIds::instance().release(domain_id_, participant_id_);
    }
  }

  std::shared_ptr<dds::DomainParticipantFactory> factory_;  // outlives the participant
  int domain_id_;
  bool secure_;
  std::int32_t participant_id_ = -1;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::array<dds::Topic*, kKindCount> topics_{};
};

template <class T>
class FastWriter final : public WriterBackend, private dds::DataWriterListener {
 public:
  FastWriter(std::shared_ptr<FastParticipant> participant, const QosProfile& qos)
      : participant_(std::move(participant)) {
    dds::DataWriterQos wq = fastdds::writer_qos(qos);
    fastdds::apply_configured_times(*participant_->publisher(), qos, wq);
    writer_ = participant_->publisher()->create_datawriter(
        participant_->topic<T>(), wq, this,
        dds::StatusMask::publication_matched() << dds::StatusMask::offered_incompatible_qos());
    if (writer_ == nullptr) {
      throw std::runtime_error("Fast DDS could not create a writer on " + std::string(TopicTraits<T>::kTopicName) +
                               " with QoS '" + std::string(qos.name) + "'");
    }
  }
  ~FastWriter() override { participant_->publisher()->delete_datawriter(writer_); }

  bool write(const void* sample) override {
    fastdds::to_fastdds(*static_cast<const T*>(sample), scratch_);
    if (!writer_->write(&scratch_)) {
      log_line("formsim-messaging: Fast DDS refused a write on " + std::string(TopicTraits<T>::kTopicName));
      return false;
    }
    return true;
  }
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) override {
    return writer_->wait_for_acknowledgments(fastdds::to_duration(timeout.count())) == ReturnCode_t::RETCODE_OK;
  }
  int matched_count() override {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus&) override { signal().notify(); }
  void on_offered_incompatible_qos(dds::DataWriter*, const dds::OfferedIncompatibleQosStatus& status) override {
    log_line("formsim-messaging: Fast DDS writer on " + std::string(TopicTraits<T>::kTopicName) +
             " offers QoS incompatible with a reader (policy id " + policy_name(status.last_policy_id) + ")");
  }

  std::shared_ptr<FastParticipant> participant_;
  dds::DataWriter* writer_ = nullptr;
  typename FastType<T>::Gen scratch_;  // reused: no allocation per write
};

template <class T>
class FastReader final : public ReaderBackend, private dds::DataReaderListener {
 public:
  FastReader(std::shared_ptr<FastParticipant> participant, const QosProfile& qos, SignalSlot& slot)
      : participant_(std::move(participant)), slot_(slot), report_lost_(qos.durability == Durability::kVolatile) {
    reader_ = participant_->subscriber()->create_datareader(
        participant_->topic<T>(), fastdds::reader_qos(qos), this,
        dds::StatusMask::data_available() << dds::StatusMask::subscription_matched()
                                          << dds::StatusMask::requested_incompatible_qos()
                                          << dds::StatusMask::sample_lost() << dds::StatusMask::sample_rejected());
    if (reader_ == nullptr) {
      throw std::runtime_error("Fast DDS could not create a reader on " + std::string(TopicTraits<T>::kTopicName) +
                               " with QoS '" + std::string(qos.name) + "'");
    }
  }
  ~FastReader() override { participant_->subscriber()->delete_datareader(reader_); }

  Next take_next(void* sample, RejectReason& reason, GuidHead* writer) override {
    dds::SampleInfo info;
    while (reader_->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        continue;  // instance state change (disposed, no writers): no sample
      }
      if (writer != nullptr) {
        const auto& prefix = info.sample_identity.writer_guid().guidPrefix.value;
        std::copy_n(prefix, writer->size(), writer->begin());
      }
      reason = fastdds::from_fastdds(scratch_, *static_cast<T*>(sample));
      return reason == RejectReason::kNone ? Next::kSample : Next::kInvalid;
    }
    return Next::kEmpty;
  }
  bool has_data() override { return reader_->get_unread_count() > 0; }
  int matched_count() override {
    dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  void on_data_available(dds::DataReader*) override { slot_.notify(); }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus&) override { slot_.notify(); }
  void on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus& status) override {
    log_line("formsim-messaging: Fast DDS reader on " + std::string(TopicTraits<T>::kTopicName) +
             " requests QoS incompatible with a writer (policy id " + policy_name(status.last_policy_id) + ")");
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    if (!report_lost_) {
      return;
    }
    log_line("formsim-messaging: Fast DDS reader on " + std::string(TopicTraits<T>::kTopicName) + " lost samples (" +
             std::to_string(status.total_count) + " in total)");
  }
  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& status) override {
    log_line("formsim-messaging: Fast DDS reader on " + std::string(TopicTraits<T>::kTopicName) +
             " rejected samples for lack of resources (" + std::to_string(status.total_count) + " in total)");
  }

  std::shared_ptr<FastParticipant> participant_;
  SignalSlot& slot_;
  // A transient-local late joiner is told that history the writer no longer keeps is "lost"; only
  // losses of live (volatile) data are worth a line.
  bool report_lost_;
  dds::DataReader* reader_ = nullptr;
  typename FastType<T>::Gen scratch_;  // reused: no allocation per sample in steady state
};

std::unique_ptr<WriterBackend> FastParticipant::create_writer(TopicKind kind, const QosProfile& qos) {
  switch (kind) {
#define FORMSIM_X(Type, topic, profile) \
  case TopicKind::k##Type:              \
    return std::make_unique<FastWriter<Type>>(shared_from_this(), qos);
    FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
  }
  throw std::invalid_argument("unknown topic kind");
}

std::unique_ptr<ReaderBackend> FastParticipant::create_reader(TopicKind kind, const QosProfile& qos, SignalSlot& slot) {
  switch (kind) {
#define FORMSIM_X(Type, topic, profile) \
  case TopicKind::k##Type:              \
    return std::make_unique<FastReader<Type>>(shared_from_this(), qos, slot);
    FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
  }
  throw std::invalid_argument("unknown topic kind");
}

}  // namespace

std::shared_ptr<ParticipantBackend> make_fastdds_participant(int domain_id, const ParticipantOptions& options,
                                                             const std::string& config_file) {
  return std::make_shared<FastParticipant>(domain_id, options, config_file);
}

}  // namespace formsim::messaging::detail
