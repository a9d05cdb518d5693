// Fuzz target: every wire decoder, on the path a received sample takes — CDR bytes -> the vendor's
// generated type -> the neutral type (messaging/{fastdds,cyclonedds}/convert.cpp) -> validate().
//
// Input: one byte choosing the topic type, then the serialized payload as it travels (a 4-byte
// encapsulation header, CDR_BE or CDR_LE, then XCDR1 data). The same bytes go to both vendors'
// decoders, because they are one wire format (every type is @final XCDR1, docs/LOCKSTEP.md): what one
// vendor accepts from the network the other must read the same way. So besides "no crash, no hang,
// no sanitizer report", where both decoders accept a sample the two neutral values must be equal bit
// for bit, and validate() must give both the same verdict (a mixed formation must not see two runs).
//   Fast DDS: TopicDataType::deserialize on a SerializedPayload_t (what DataReader::take calls);
//             an exception escaping it is a finding (it would escape take_next_sample).
//   Cyclone:  fuzz/wire_cyclonedds.cpp (its own file: Cyclone's internal headers define macros that
//             clash with Fast DDS's).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <exception>

#include "fuzz/fuzz.hpp"
#include "fuzz/wire_cyclonedds.hpp"
#include "messaging/fastdds/convert.hpp"
#include "messaging/testing/samples.hpp"
#include "messaging/topics.hpp"
#include "messaging/validation.hpp"

namespace {

namespace m = formsim::messaging;

template <class T>
bool decode_fastdds(const std::uint8_t* data, std::size_t size, T& out) {
  typename m::fastdds::FastType<T>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename m::fastdds::FastType<T>::Gen gen;
  try {
    if (!type.deserialize(&payload, &gen)) return false;
  } catch (const std::exception&) {
    formsim::fuzz::fail("an exception escaped Fast DDS's deserialize (it would escape DataReader::take)");
  }
  return m::fastdds::from_fastdds(gen, out) == m::RejectReason::kNone;
}

template <class T>
void decode_both(const std::uint8_t* data, std::size_t size) {
  T fast{};
  T cyclone{};
  const bool fast_ok = decode_fastdds(data, size, fast);
  const bool cyclone_ok = formsim::fuzz::decode_cyclonedds(data, size, cyclone);
  m::ReaderFilter any;  // the always-on checks
  const m::RejectReason fast_verdict = fast_ok ? m::validate(fast, any) : m::RejectReason::kInvalidField;
  const m::RejectReason cyclone_verdict = cyclone_ok ? m::validate(cyclone, any) : m::RejectReason::kInvalidField;
  if (fast_ok && cyclone_ok) {
    if (!m::testing::same_bits(fast, cyclone)) formsim::fuzz::fail("Fast DDS and Cyclone DDS decode the same bytes differently");
    if (fast_verdict != cyclone_verdict) formsim::fuzz::fail("validate() judges the two vendors' decodings differently");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  switch (data[0] % 5) {
    case 0: decode_both<m::VehicleState>(data + 1, size - 1); break;
    case 1: decode_both<m::GroupTargets>(data + 1, size - 1); break;
    case 2: decode_both<m::ParticipantStatus>(data + 1, size - 1); break;
    case 3: decode_both<m::RunControl>(data + 1, size - 1); break;
    default: decode_both<m::TruthTelemetry>(data + 1, size - 1); break;
  }
  return 0;
}
