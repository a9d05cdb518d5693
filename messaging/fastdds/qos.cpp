#include <string_view>

#include "messaging/fastdds/qos.hpp"

namespace formsim::messaging::fastdds {

namespace dds = eprosima::fastdds::dds;

eprosima::fastrtps::Duration_t to_duration(std::int64_t ns) {
  if (ns == kInfinite) {
    return eprosima::fastrtps::c_TimeInfinite;
  }
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                                        static_cast<std::uint32_t>(ns % 1'000'000'000));
}

namespace {

// The policies topics, writers and readers share, set on any of the three QoS classes.
template <class Qos>
void set_common(Qos& q, const QosProfile& p) {
  q.reliability().kind =
      p.reliability == Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = to_duration(p.max_blocking_time_ns);
  q.durability().kind =
      p.durability == Durability::kTransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = p.history == HistoryKind::kKeepLast ? dds::KEEP_LAST_HISTORY_QOS : dds::KEEP_ALL_HISTORY_QOS;
  q.history().depth = p.history_depth;
  q.resource_limits().max_samples = p.max_samples;
  q.resource_limits().max_instances = p.max_instances;
  q.resource_limits().max_samples_per_instance = p.max_samples_per_instance;
  // Fast DDS only: preallocate a little and grow on demand up to the limits above.
  q.resource_limits().allocated_samples = std::min(p.max_samples, 64);
  q.resource_limits().extra_samples = 1;
  switch (p.liveliness) {
    case LivelinessKind::kAutomatic: q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS; break;
    case LivelinessKind::kManualByParticipant:
      q.liveliness().kind = dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
      break;
    case LivelinessKind::kManualByTopic: q.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS; break;
  }
  q.liveliness().lease_duration = to_duration(p.liveliness_lease_ns);
  q.liveliness().announcement_period = to_duration(p.liveliness_lease_ns);
  q.deadline().period = to_duration(p.deadline_ns);
  q.latency_budget().duration = to_duration(p.latency_budget_ns);
  q.lifespan().duration = to_duration(p.lifespan_ns);
  q.ownership().kind = p.ownership == Ownership::kShared ? dds::SHARED_OWNERSHIP_QOS : dds::EXCLUSIVE_OWNERSHIP_QOS;
  // Only TRANSIENT/PERSISTENT use it in Fast DDS; Cyclone sizes its transient-local history from it, so
  // both vendors get the same values (mirroring history and resource limits).
  q.durability_service().service_cleanup_delay = eprosima::fastrtps::c_TimeZero;
  q.durability_service().history_kind = q.history().kind;
  q.durability_service().history_depth = p.history_depth;
  q.durability_service().max_samples = p.max_samples;
  q.durability_service().max_instances = p.max_instances;
  q.durability_service().max_samples_per_instance = p.max_samples_per_instance;
  q.destination_order().kind = p.destination_order == DestinationOrder::kByReceptionTimestamp
                                   ? dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS
                                   : dds::BY_SOURCE_TIMESTAMP_DESTINATIONORDER_QOS;
}

void set_xcdr1(dds::DataRepresentationQosPolicy& r) {
  r.m_value.clear();
  r.m_value.push_back(dds::XCDR_DATA_REPRESENTATION);
}

// Loss repair (docs/LOCKSTEP.md "Lost packets"): a reliable writer heartbeats every profile period
// while it has unacknowledged data and answers a NACK at once (Fast DDS waits 5 ms by default); a
// reader answers a heartbeat at once (5 ms by default). A lost lockstep sample then costs about one
// heartbeat period plus a round trip instead of 5-10 ms more.
void set_loss_repair(dds::DataWriterQos& q, const QosProfile& p) {
  q.reliable_writer_qos().times.heartbeatPeriod = to_duration(p.heartbeat_period_ns);
  q.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::c_TimeZero;
  q.reliable_writer_qos().times.nackSupressionDuration = eprosima::fastrtps::c_TimeZero;
}
void set_loss_repair(dds::DataReaderQos& q) {
  q.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::c_TimeZero;
}

}  // namespace

dds::TopicQos topic_qos(const QosProfile& p) {
  dds::TopicQos q;
  set_common(q, p);
  q.transport_priority().value = 0;
  q.topic_data().clear();
  set_xcdr1(q.representation());
  return q;
}

dds::DataWriterQos writer_qos(const QosProfile& p) {
  dds::DataWriterQos q;
  set_common(q, p);
  set_xcdr1(q.representation());
  q.transport_priority().value = 0;
  q.ownership_strength().value = 0;
  q.writer_data_lifecycle().autodispose_unregistered_instances = true;
  q.user_data().clear();
  q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  set_loss_repair(q, p);
  return q;
}

void apply_configured_times(const dds::Publisher& publisher, const QosProfile& p, dds::DataWriterQos& q) {
  if (std::string_view(p.name) != "lockstep") return;  // only the lockstep profile is configurable
  dds::DataWriterQos configured;
  if (publisher.get_datawriter_qos_from_profile("formsim_lockstep", configured) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    q.reliable_writer_qos().times.heartbeatPeriod = configured.reliable_writer_qos().times.heartbeatPeriod;
}

dds::DataReaderQos reader_qos(const QosProfile& p) {
  dds::DataReaderQos q;
  set_common(q, p);
  set_xcdr1(q.type_consistency().representation);
  q.time_based_filter().minimum_separation = eprosima::fastrtps::c_TimeZero;
  q.reader_data_lifecycle().autopurge_no_writer_samples_delay = eprosima::fastrtps::c_TimeInfinite;
  q.reader_data_lifecycle().autopurge_disposed_samples_delay = eprosima::fastrtps::c_TimeInfinite;
  q.user_data().clear();
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  set_loss_repair(q);
  return q;
}

namespace {
template <class Qos>
Qos group_qos(const std::string& partition) {
  Qos q;
  q.presentation().access_scope = dds::INSTANCE_PRESENTATION_QOS;
  q.presentation().coherent_access = false;
  q.presentation().ordered_access = false;
  q.partition().clear();
  if (!partition.empty()) {
    q.partition().push_back(partition.c_str());
  }
  q.group_data().clear();
  q.entity_factory().autoenable_created_entities = true;
  return q;
}
}  // namespace

dds::PublisherQos publisher_qos(const std::string& partition) { return group_qos<dds::PublisherQos>(partition); }
dds::SubscriberQos subscriber_qos(const std::string& partition) { return group_qos<dds::SubscriberQos>(partition); }

void add_security_properties(dds::DomainParticipantQos& qos, const SecurityFiles& files) {
  const auto uri = [](const std::string& path) { return "file://" + path; };  // Fast DDS wants file:///abs
  const std::pair<const char*, std::string> props[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.identity_certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [key, value] : props) qos.properties().properties().emplace_back(key, value);
}

}  // namespace formsim::messaging::fastdds
