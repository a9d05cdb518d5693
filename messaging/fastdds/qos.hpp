#pragma once
// QosProfile (messaging/topics.hpp) -> Fast DDS QoS objects. Every policy is set explicitly, starting
// from default-constructed objects (never from the factory defaults, which an XML file could change).

#include <string>

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "messaging/security.hpp"
#include "messaging/topics.hpp"

namespace formsim::messaging::fastdds {

eprosima::fastrtps::Duration_t to_duration(std::int64_t ns);

eprosima::fastdds::dds::TopicQos topic_qos(const QosProfile& p);
eprosima::fastdds::dds::DataWriterQos writer_qos(const QosProfile& p);
// Loss repair (docs/LOCKSTEP.md "Lost packets"): the heartbeat period of the profile's writers as the
// configuration folder sets it, a <data_writer profile_name="formsim_<profile>"> with <times> in
// fastdds.xml (the shipped loopback file keeps 20 ms for lockstep; the multi-host files 0.2 ms); else
// the profile's own.
void apply_configured_times(const eprosima::fastdds::dds::Publisher& publisher, const QosProfile& p,
                            eprosima::fastdds::dds::DataWriterQos& q);
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosProfile& p);
// Presentation INSTANCE / not coherent / not ordered; partition = {partition} or the default one.
eprosima::fastdds::dds::PublisherQos publisher_qos(const std::string& partition);
eprosima::fastdds::dds::SubscriberQos subscriber_qos(const std::string& partition);
// The DDS Security properties of `files` (builtin PKI-DH, Access-Permissions, AES-GCM-GMAC).
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

}  // namespace formsim::messaging::fastdds
