#include "messaging/cyclonedds/qos.hpp"

namespace formsim::messaging::cyclonedds {

dds_duration_t to_duration(std::int64_t ns) noexcept { return ns == kInfinite ? DDS_INFINITY : ns; }

namespace {

dds_history_kind_t history_kind(const QosProfile& p) noexcept {
  return p.history == HistoryKind::kKeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL;
}

// The policies topics, writers and readers share (Cyclone keeps only the policies an entity kind has,
// so writer/topic-only ones are in set_offered).
void set_common(dds_qos_t* q, const QosProfile& p) {
  dds_qset_reliability(q, p.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       to_duration(p.max_blocking_time_ns));
  dds_qset_durability(q, p.durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                     : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, history_kind(p), p.history_depth);
  dds_qset_resource_limits(q, p.max_samples, p.max_instances, p.max_samples_per_instance);
  dds_liveliness_kind_t liveliness = DDS_LIVELINESS_AUTOMATIC;
  switch (p.liveliness) {
    case LivelinessKind::kAutomatic: liveliness = DDS_LIVELINESS_AUTOMATIC; break;
    case LivelinessKind::kManualByParticipant: liveliness = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT; break;
    case LivelinessKind::kManualByTopic: liveliness = DDS_LIVELINESS_MANUAL_BY_TOPIC; break;
  }
  dds_qset_liveliness(q, liveliness, to_duration(p.liveliness_lease_ns));
  dds_qset_deadline(q, to_duration(p.deadline_ns));
  dds_qset_latency_budget(q, to_duration(p.latency_budget_ns));
  dds_qset_ownership(q, p.ownership == Ownership::kShared ? DDS_OWNERSHIP_SHARED : DDS_OWNERSHIP_EXCLUSIVE);
  dds_qset_destination_order(q, p.destination_order == DestinationOrder::kByReceptionTimestamp
                                    ? DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP
                                    : DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
}

// Policies of topics and writers only.
void set_offered(dds_qos_t* q, const QosProfile& p) {
  // Cyclone sizes a transient-local writer's retained history from durability_service.history.
  dds_qset_durability_service(q, 0, history_kind(p), p.history_depth, p.max_samples, p.max_instances,
                              p.max_samples_per_instance);
  dds_qset_lifespan(q, to_duration(p.lifespan_ns));
  dds_qset_transport_priority(q, 0);
}

QosPtr make() { return QosPtr(dds_create_qos()); }

}  // namespace

QosPtr participant_qos(const std::string& name) {
  QosPtr q = make();
  dds_qset_entity_name(q.get(), name.c_str());
  dds_qset_userdata(q.get(), nullptr, 0);
  return q;
}

QosPtr participant_qos(const std::string& name, const SecurityFiles& files) {
  QosPtr q = participant_qos(name);
  // The plugins by full path: Debian keeps them outside the loader's search path (messaging/CMakeLists.txt).
#ifdef FORMSIM_CYCLONE_SECURITY_DIR
  const std::string dir = std::string(FORMSIM_CYCLONE_SECURITY_DIR) + "/";
#else
  const std::string dir;
#endif
  const auto file_uri = [](const std::string& path) { return "file:" + path; };
  const std::pair<const char*, std::string> props[] = {
      {"dds.sec.auth.library.path", dir + "libdds_security_auth.so"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", dir + "libdds_security_crypto.so"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", dir + "libdds_security_ac.so"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", file_uri(files.identity_ca)},
      {"dds.sec.auth.identity_certificate", file_uri(files.identity_certificate)},
      {"dds.sec.auth.private_key", file_uri(files.private_key)},
      {"dds.sec.access.permissions_ca", file_uri(files.permissions_ca)},
      {"dds.sec.access.governance", file_uri(files.governance)},
      {"dds.sec.access.permissions", file_uri(files.permissions)},
  };
  for (const auto& [key, value] : props) dds_qset_prop(q.get(), key, value.c_str());
  return q;
}

QosPtr topic_qos(const QosProfile& p) {
  QosPtr q = make();
  set_common(q.get(), p);
  set_offered(q.get(), p);
  dds_qset_topicdata(q.get(), nullptr, 0);
  return q;
}

QosPtr writer_qos(const QosProfile& p) {
  QosPtr q = make();
  set_common(q.get(), p);
  set_offered(q.get(), p);
  dds_qset_ownership_strength(q.get(), 0);
  dds_qset_writer_data_lifecycle(q.get(), true);
  dds_qset_userdata(q.get(), nullptr, 0);
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_NONE);
  return q;
}

QosPtr reader_qos(const QosProfile& p) {
  QosPtr q = make();
  set_common(q.get(), p);
  dds_qset_reader_data_lifecycle(q.get(), DDS_INFINITY, DDS_INFINITY);
  dds_qset_time_based_filter(q.get(), 0);
  dds_qset_userdata(q.get(), nullptr, 0);
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_NONE);
  return q;
}

QosPtr group_qos(const std::string& partition) {
  QosPtr q = make();
  dds_qset_presentation(q.get(), DDS_PRESENTATION_INSTANCE, false, false);
  if (partition.empty()) {
    dds_qset_partition(q.get(), 0, nullptr);
  } else {
    dds_qset_partition1(q.get(), partition.c_str());
  }
  dds_qset_groupdata(q.get(), nullptr, 0);
  return q;
}

}  // namespace formsim::messaging::cyclonedds
