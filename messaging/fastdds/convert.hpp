#pragma once
// Conversions between the neutral types (messaging/types.hpp) and the fastddsgen types (::formsim::*).
// Internal to the Fast DDS back end and its tests.

#include <fastcdr/exceptions/Exception.h>

#include "fastdds/formsim.h"
#include "fastdds/formsimPubSubTypes.h"
#include "messaging/topics.hpp"
#include "messaging/types.hpp"
#include "messaging/validation.hpp"

namespace formsim::messaging::fastdds {

// The generated TopicDataType with a deserialize that cannot throw. fastddsgen's catches only
// fastcdr's NotEnoughMemoryException: a malformed sample from the network (a boolean byte other than
// 0 or 1, a string longer than its bound, ...) threw BadParamException out of
// DataReader::take_next_sample and ended the process (found by fuzz/wire_fuzz). A sample that cannot
// be read is refused (false) like one that is too short.
template <class Generated>
class SafePubSub : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

// The generated type and its TopicDataType for a neutral type.
template <class T>
struct FastType;
#define FORMSIM_X(Type, topic, profile)                       \
  template <>                                                 \
  struct FastType<Type> {                                     \
    using Gen = ::formsim::Type;                              \
    using PubSub = SafePubSub<::formsim::Type##PubSubType>;   \
  };
FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X

// Neutral -> generated. Never fails: every neutral value has a wire form (bad values included, so a
// probe can publish them). `out` keeps its allocations between calls.
// Generated -> neutral: kNone, or kInvalidField if a field does not fit the neutral type (a sequence
// longer than its IDL bound, which fastcdr does not check).
#define FORMSIM_X(Type, topic, profile)                   \
  void to_fastdds(const Type& in, ::formsim::Type& out);  \
  RejectReason from_fastdds(const ::formsim::Type& in, Type& out);
FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X

}  // namespace formsim::messaging::fastdds
