// QoS mapping: every profile of messaging/topics.hpp is applied to real entities of both vendors and
// every policy is read back through the vendor's own API. The vendors' defaults differ (Fast DDS
// writers default to TRANSIENT_LOCAL, Cyclone's to VOLATILE; resource limits, heartbeats...), so each
// policy must be set, and kept, explicitly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <dds/dds.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "messaging/cyclonedds/convert.hpp"
#include "messaging/cyclonedds/qos.hpp"
#include "messaging/fastdds/convert.hpp"
#include "messaging/fastdds/qos.hpp"
#include "messaging/test/test_support.hpp"
#include "messaging/topics.hpp"

namespace formsim::messaging {
namespace {

namespace fdds = eprosima::fastdds::dds;

class MessagingQos : public ::testing::TestWithParam<const QosProfile*> {};

std::string profile_name(const ::testing::TestParamInfo<const QosProfile*>& info) {
  return std::string(info.param->name);
}

// ---- the profiles themselves: what docs/REFERENCES.md asks for ----

TEST(MessagingQosProfiles, MatchTheDesign) {
  // Live data: reliable, volatile, keep-last.
  EXPECT_EQ(kStateQos.reliability, Reliability::kReliable);
  EXPECT_EQ(kStateQos.durability, Durability::kVolatile);
  EXPECT_EQ(kStateQos.history, HistoryKind::kKeepLast);
  EXPECT_GE(kStateQos.history_depth, 2);
  // Lockstep data: reliable, transient-local (a sample written before the reader's side of the match
  // completed still arrives), keep-last deeper than the two samples per instance in flight.
  EXPECT_EQ(kLockstepQos.reliability, Reliability::kReliable);
  EXPECT_EQ(kLockstepQos.durability, Durability::kTransientLocal);
  EXPECT_EQ(kLockstepQos.history, HistoryKind::kKeepLast);
  EXPECT_GE(kLockstepQos.history_depth, 4);
  EXPECT_GE(kLockstepQos.max_instances, static_cast<std::int32_t>(kMaxFormationVehicles));
  // Start-up handshake and commands: reliable, transient-local (late joiners see the latest), keep-last.
  for (const QosProfile* p : {&kStatusQos, &kCommandQos}) {
    EXPECT_EQ(p->reliability, Reliability::kReliable) << p->name;
    EXPECT_EQ(p->durability, Durability::kTransientLocal) << p->name;
    EXPECT_EQ(p->history, HistoryKind::kKeepLast) << p->name;
  }
  for (const QosProfile* p : kQosProfiles) {
    EXPECT_EQ(p->deadline_ns, kInfinite) << p->name;  // deadline off
    EXPECT_EQ(p->ownership, Ownership::kShared) << p->name;
    EXPECT_EQ(p->latency_budget_ns, 0) << p->name;
    EXPECT_EQ(p->max_samples_per_instance, p->history_depth) << p->name;
    EXPECT_GE(p->max_samples, p->max_instances * p->history_depth) << p->name;
    EXPECT_EQ(find_qos_profile(p->name), p);
  }
  EXPECT_EQ(find_qos_profile("no-such-profile"), nullptr);
  EXPECT_EQ(default_qos_name(TopicKind::kVehicleState), "lockstep");
  EXPECT_EQ(default_qos_name(TopicKind::kGroupTargets), "lockstep");
  EXPECT_EQ(default_qos_name(TopicKind::kParticipantStatus), "status");
  EXPECT_EQ(default_qos_name(TopicKind::kRunControl), "command");
}

// ---- Fast DDS ----

eprosima::fastrtps::Duration_t fast_duration(std::int64_t ns) { return fastdds::to_duration(ns); }

template <class Qos>
void expect_fast_common(const Qos& q, const QosProfile& p) {
  EXPECT_EQ(q.reliability().kind, p.reliability == Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                          : fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(q.reliability().max_blocking_time, fast_duration(p.max_blocking_time_ns));
  EXPECT_EQ(q.durability().kind, p.durability == Durability::kTransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                             : fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(q.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(q.history().depth, p.history_depth);
  EXPECT_EQ(q.resource_limits().max_samples, p.max_samples);
  EXPECT_EQ(q.resource_limits().max_instances, p.max_instances);
  EXPECT_EQ(q.resource_limits().max_samples_per_instance, p.max_samples_per_instance);
  EXPECT_EQ(q.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(q.liveliness().lease_duration, fast_duration(p.liveliness_lease_ns));
  EXPECT_EQ(q.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(q.latency_budget().duration, eprosima::fastrtps::c_TimeZero);
  EXPECT_EQ(q.ownership().kind, fdds::SHARED_OWNERSHIP_QOS);
  EXPECT_EQ(q.destination_order().kind, fdds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS);
  EXPECT_EQ(q.durability_service().history_depth, p.history_depth);
  EXPECT_EQ(q.durability_service().max_instances, p.max_instances);
}

void expect_xcdr1(const fdds::DataRepresentationQosPolicy& r) {
  ASSERT_EQ(r.m_value.size(), 1u);
  EXPECT_EQ(r.m_value[0], fdds::XCDR_DATA_REPRESENTATION);
}

TEST_P(MessagingQos, FastDdsEntitiesKeepEveryPolicy) {
  const QosProfile& p = *GetParam();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(test::domain(), fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(participant, nullptr);
  fdds::TypeSupport type(new fastdds::FastType<VehicleState>::PubSub());
  ASSERT_EQ(type.register_type(participant), ReturnCode_t::RETCODE_OK);
  const std::string partition = test::partition();
  fdds::Publisher* pub = participant->create_publisher(fastdds::publisher_qos(partition));
  fdds::Subscriber* sub = participant->create_subscriber(fastdds::subscriber_qos(partition));
  ASSERT_NE(pub, nullptr);
  ASSERT_NE(sub, nullptr);
  fdds::Topic* topic =
      participant->create_topic("formsim_qos_test_" + std::string(p.name), type.get_type_name(), fastdds::topic_qos(p));
  ASSERT_NE(topic, nullptr);
  fdds::DataWriter* writer = pub->create_datawriter(topic, fastdds::writer_qos(p));
  fdds::DataReader* reader = sub->create_datareader(topic, fastdds::reader_qos(p));
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);

  const fdds::TopicQos tq = topic->get_qos();
  expect_fast_common(tq, p);
  expect_xcdr1(tq.representation());
  EXPECT_EQ(tq.lifespan().duration, fast_duration(p.lifespan_ns));
  EXPECT_EQ(tq.transport_priority().value, 0u);

  const fdds::DataWriterQos wq = writer->get_qos();
  expect_fast_common(wq, p);
  expect_xcdr1(wq.representation());
  EXPECT_EQ(wq.lifespan().duration, fast_duration(p.lifespan_ns));
  EXPECT_EQ(wq.transport_priority().value, 0u);
  EXPECT_EQ(wq.ownership_strength().value, 0u);
  EXPECT_TRUE(wq.writer_data_lifecycle().autodispose_unregistered_instances);
  EXPECT_TRUE(wq.user_data().empty());
  EXPECT_EQ(wq.publish_mode().kind, fdds::SYNCHRONOUS_PUBLISH_MODE);
  EXPECT_EQ(wq.data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(wq.endpoint().history_memory_policy, eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE);
  EXPECT_EQ(wq.reliable_writer_qos().times.heartbeatPeriod, fast_duration(p.heartbeat_period_ns));

  const fdds::DataReaderQos rq = reader->get_qos();
  expect_fast_common(rq, p);
  expect_xcdr1(rq.type_consistency().representation);
  EXPECT_EQ(rq.time_based_filter().minimum_separation, eprosima::fastrtps::c_TimeZero);
  EXPECT_EQ(rq.reader_data_lifecycle().autopurge_no_writer_samples_delay, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(rq.reader_data_lifecycle().autopurge_disposed_samples_delay, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_TRUE(rq.user_data().empty());
  EXPECT_EQ(rq.data_sharing().kind(), fdds::OFF);

  const fdds::PublisherQos pq = pub->get_qos();
  EXPECT_EQ(pq.presentation().access_scope, fdds::INSTANCE_PRESENTATION_QOS);
  EXPECT_FALSE(pq.presentation().coherent_access);
  EXPECT_FALSE(pq.presentation().ordered_access);
  ASSERT_EQ(pq.partition().size(), 1u);
  EXPECT_EQ(std::string(pq.partition().names()[0]), partition);
  const fdds::SubscriberQos sq = sub->get_qos();
  EXPECT_EQ(sq.presentation().access_scope, fdds::INSTANCE_PRESENTATION_QOS);
  ASSERT_EQ(sq.partition().size(), 1u);
  EXPECT_EQ(std::string(sq.partition().names()[0]), partition);

  participant->delete_contained_entities();
  factory->delete_participant(participant);
}

// ---- Cyclone DDS ----

// Cyclone's getters return false for a policy that is not set in a QoS object: so the objects the
// back end builds are checked for presence (set explicitly), and the created entities for values.
void expect_cyclone_common(const dds_qos_t* q, const QosProfile& p) {
  dds_reliability_kind_t rel{};
  dds_duration_t blocking = 0;
  ASSERT_TRUE(dds_qget_reliability(q, &rel, &blocking));
  EXPECT_EQ(rel, p.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT);
  EXPECT_EQ(blocking, p.max_blocking_time_ns);
  dds_durability_kind_t dur{};
  ASSERT_TRUE(dds_qget_durability(q, &dur));
  EXPECT_EQ(dur, p.durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_history_kind_t hist{};
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(q, &hist, &depth));
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, p.history_depth);
  int32_t ms = 0, mi = 0, mspi = 0;
  ASSERT_TRUE(dds_qget_resource_limits(q, &ms, &mi, &mspi));
  EXPECT_EQ(ms, p.max_samples);
  EXPECT_EQ(mi, p.max_instances);
  EXPECT_EQ(mspi, p.max_samples_per_instance);
  dds_liveliness_kind_t live{};
  dds_duration_t lease = 0;
  ASSERT_TRUE(dds_qget_liveliness(q, &live, &lease));
  EXPECT_EQ(live, DDS_LIVELINESS_AUTOMATIC);
  EXPECT_EQ(lease, DDS_INFINITY);
  dds_duration_t deadline = 0;
  ASSERT_TRUE(dds_qget_deadline(q, &deadline));
  EXPECT_EQ(deadline, DDS_INFINITY);
  dds_duration_t budget = -1;
  ASSERT_TRUE(dds_qget_latency_budget(q, &budget));
  EXPECT_EQ(budget, 0);
  dds_ownership_kind_t own{};
  ASSERT_TRUE(dds_qget_ownership(q, &own));
  EXPECT_EQ(own, DDS_OWNERSHIP_SHARED);
  dds_destination_order_kind_t order{};
  ASSERT_TRUE(dds_qget_destination_order(q, &order));
  EXPECT_EQ(order, DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  uint32_t n = 0;
  dds_data_representation_id_t* reps = nullptr;
  ASSERT_TRUE(dds_qget_data_representation(q, &n, &reps));
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(reps[0], DDS_DATA_REPRESENTATION_XCDR1);
  dds_free(reps);
}

void expect_cyclone_offered(const dds_qos_t* q, const QosProfile& p) {
  dds_duration_t lifespan = 0;
  ASSERT_TRUE(dds_qget_lifespan(q, &lifespan));
  EXPECT_EQ(lifespan, DDS_INFINITY);
  int32_t prio = -1;
  ASSERT_TRUE(dds_qget_transport_priority(q, &prio));
  EXPECT_EQ(prio, 0);
  dds_duration_t cleanup = -1;
  dds_history_kind_t hist{};
  int32_t depth = 0, ms = 0, mi = 0, mspi = 0;
  ASSERT_TRUE(dds_qget_durability_service(q, &cleanup, &hist, &depth, &ms, &mi, &mspi));
  EXPECT_EQ(cleanup, 0);
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, p.history_depth);
  EXPECT_EQ(ms, p.max_samples);
  EXPECT_EQ(mi, p.max_instances);
  EXPECT_EQ(mspi, p.max_samples_per_instance);
}

void expect_cyclone_writer(const dds_qos_t* q, const QosProfile& p) {
  expect_cyclone_common(q, p);
  expect_cyclone_offered(q, p);
  int32_t strength = -1;
  ASSERT_TRUE(dds_qget_ownership_strength(q, &strength));
  EXPECT_EQ(strength, 0);
  bool autodispose = false;
  ASSERT_TRUE(dds_qget_writer_data_lifecycle(q, &autodispose));
  EXPECT_TRUE(autodispose);
  dds_ignorelocal_kind_t ignore{};
  ASSERT_TRUE(dds_qget_ignorelocal(q, &ignore));
  EXPECT_EQ(ignore, DDS_IGNORELOCAL_NONE);
}

void expect_cyclone_reader(const dds_qos_t* q, const QosProfile& p) {
  expect_cyclone_common(q, p);
  dds_duration_t nowriter = 0, disposed = 0;
  ASSERT_TRUE(dds_qget_reader_data_lifecycle(q, &nowriter, &disposed));
  EXPECT_EQ(nowriter, DDS_INFINITY);
  EXPECT_EQ(disposed, DDS_INFINITY);
  dds_duration_t separation = -1;
  ASSERT_TRUE(dds_qget_time_based_filter(q, &separation));
  EXPECT_EQ(separation, 0);
  dds_ignorelocal_kind_t ignore{};
  ASSERT_TRUE(dds_qget_ignorelocal(q, &ignore));
  EXPECT_EQ(ignore, DDS_IGNORELOCAL_NONE);
}

void expect_cyclone_group(const dds_qos_t* q, const std::string& partition) {
  dds_presentation_access_scope_kind_t scope{};
  bool coherent = true, ordered = true;
  ASSERT_TRUE(dds_qget_presentation(q, &scope, &coherent, &ordered));
  EXPECT_EQ(scope, DDS_PRESENTATION_INSTANCE);
  EXPECT_FALSE(coherent);
  EXPECT_FALSE(ordered);
  uint32_t n = 0;
  char** names = nullptr;
  ASSERT_TRUE(dds_qget_partition(q, &n, &names));
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(std::string(names[0]), partition);
  for (uint32_t i = 0; i < n; ++i) {
    dds_free(names[i]);
  }
  dds_free(names);
}

TEST_P(MessagingQos, CycloneQosObjectsSetEveryPolicyExplicitly) {
  const QosProfile& p = *GetParam();
  expect_cyclone_common(cyclonedds::topic_qos(p).get(), p);
  expect_cyclone_offered(cyclonedds::topic_qos(p).get(), p);
  expect_cyclone_writer(cyclonedds::writer_qos(p).get(), p);
  expect_cyclone_reader(cyclonedds::reader_qos(p).get(), p);
  expect_cyclone_group(cyclonedds::group_qos("part").get(), "part");
}

TEST_P(MessagingQos, CycloneEntitiesKeepEveryPolicy) {
  const QosProfile& p = *GetParam();
  const dds_entity_t participant = dds_create_participant(test::domain(), nullptr, nullptr);
  ASSERT_GT(participant, 0);
  const std::string partition = test::partition();
  const dds_entity_t pub = dds_create_publisher(participant, cyclonedds::group_qos(partition).get(), nullptr);
  const dds_entity_t sub = dds_create_subscriber(participant, cyclonedds::group_qos(partition).get(), nullptr);
  const std::string name = "formsim_qos_test_" + std::string(p.name);
  const dds_entity_t topic = dds_create_topic(participant, cyclonedds::CycloneType<VehicleState>::descriptor(),
                                              name.c_str(), cyclonedds::topic_qos(p).get(), nullptr);
  ASSERT_GT(topic, 0);
  const dds_entity_t writer = dds_create_writer(pub, topic, cyclonedds::writer_qos(p).get(), nullptr);
  const dds_entity_t reader = dds_create_reader(sub, topic, cyclonedds::reader_qos(p).get(), nullptr);
  ASSERT_GT(writer, 0);
  ASSERT_GT(reader, 0);

  cyclonedds::QosPtr q(dds_create_qos());
  ASSERT_EQ(dds_get_qos(topic, q.get()), DDS_RETCODE_OK);
  expect_cyclone_common(q.get(), p);
  expect_cyclone_offered(q.get(), p);
  q.reset(dds_create_qos());
  ASSERT_EQ(dds_get_qos(writer, q.get()), DDS_RETCODE_OK);
  expect_cyclone_writer(q.get(), p);
  q.reset(dds_create_qos());
  ASSERT_EQ(dds_get_qos(reader, q.get()), DDS_RETCODE_OK);
  expect_cyclone_reader(q.get(), p);
  q.reset(dds_create_qos());
  ASSERT_EQ(dds_get_qos(pub, q.get()), DDS_RETCODE_OK);
  expect_cyclone_group(q.get(), partition);
  q.reset(dds_create_qos());
  ASSERT_EQ(dds_get_qos(sub, q.get()), DDS_RETCODE_OK);
  expect_cyclone_group(q.get(), partition);

  dds_delete(participant);
}

INSTANTIATE_TEST_SUITE_P(EveryProfile, MessagingQos, ::testing::ValuesIn(kQosProfiles), profile_name);

}  // namespace
}  // namespace formsim::messaging
