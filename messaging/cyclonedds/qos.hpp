#pragma once
// QosProfile (messaging/topics.hpp) -> Cyclone DDS QoS objects. Every policy is set explicitly on a
// fresh dds_qos_t (which is empty: an unset policy would mean "Cyclone's default").

#include <memory>
#include <string>

#include <dds/dds.h>

#include "messaging/security.hpp"
#include "messaging/topics.hpp"

namespace formsim::messaging::cyclonedds {

struct QosDeleter {
  void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

dds_duration_t to_duration(std::int64_t ns) noexcept;

QosPtr participant_qos(const std::string& name);
// With the DDS Security properties of `files` (plugins, identity, access control).
QosPtr participant_qos(const std::string& name, const SecurityFiles& files);
QosPtr topic_qos(const QosProfile& p);
QosPtr writer_qos(const QosProfile& p);
QosPtr reader_qos(const QosProfile& p);
// Presentation INSTANCE / not coherent / not ordered; partition = {partition} or the default one.
QosPtr group_qos(const std::string& partition);

}  // namespace formsim::messaging::cyclonedds
