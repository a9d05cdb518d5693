#include "fuzz/wire_cyclonedds.hpp"

#include <cstring>
#include <vector>

#include <dds/ddsi/ddsi_cdrstream.h>

#include "messaging/cyclonedds/convert.hpp"

namespace formsim::fuzz {

namespace m = formsim::messaging;
constexpr std::uint32_t kXcdr1 = 1;  // CDR_ENC_VERSION_1

template <class T>
bool decode_cyclonedds(const std::uint8_t* data, std::size_t size, T& out) {
  if (size < 4 || data[0] != 0 || (data[1] != 0 && data[1] != 1)) return false;  // CDR_BE / CDR_LE only
  const bool big_endian = data[1] == 0;  // to swap on a little-endian host (x86-64, arm64)
  const auto body = static_cast<std::uint32_t>(size - 4);
  std::vector<std::uint64_t> aligned((body + 7) / 8 + 1);  // the receive path copies into aligned memory
  char* buf = reinterpret_cast<char*>(aligned.data());
  if (body > 0) std::memcpy(buf, data + 4, body);
  const dds_topic_descriptor_t* desc = m::cyclonedds::CycloneType<T>::descriptor();
  std::uint32_t offset = 0;
  if (dds_stream_normalize_data(buf, &offset, body, big_endian, kXcdr1, desc->m_ops) == nullptr) return false;
  dds_istream_t is;
  dds_istream_init(&is, body, buf, kXcdr1);
  typename m::cyclonedds::CycloneType<T>::C c;
  std::memset(&c, 0, sizeof c);
  dds_stream_read(&is, reinterpret_cast<char*>(&c), desc->m_ops);
  const bool ok = m::cyclonedds::from_cyclone(c, out) == m::RejectReason::kNone;
  dds_stream_free_sample(&c, desc->m_ops);
  dds_istream_fini(&is);
  return ok;
}

template bool decode_cyclonedds(const std::uint8_t*, std::size_t, m::VehicleState&);
template bool decode_cyclonedds(const std::uint8_t*, std::size_t, m::GroupTargets&);
template bool decode_cyclonedds(const std::uint8_t*, std::size_t, m::ParticipantStatus&);
template bool decode_cyclonedds(const std::uint8_t*, std::size_t, m::RunControl&);
template bool decode_cyclonedds(const std::uint8_t*, std::size_t, m::TruthTelemetry&);

}  // namespace formsim::fuzz
