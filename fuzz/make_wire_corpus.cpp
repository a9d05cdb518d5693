// Writes the seed corpus of wire_fuzz: samples of every topic type (messaging/testing/samples.hpp,
// indices 0..17: every wheel count, LOS count, roster size and enum value) serialized by Fast DDS in
// both byte orders, prefixed by the type byte wire_fuzz reads. Usage: make_wire_corpus DIR
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "messaging/fastdds/convert.hpp"
#include "messaging/testing/samples.hpp"
#include "messaging/topics.hpp"

namespace {

namespace m = formsim::messaging;

template <class T>
int write_samples(const std::filesystem::path& dir, std::uint8_t type_byte) {
  int n = 0;
  for (std::uint64_t i = 0; i < 18; ++i) {
    for (const auto endian : {eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::BIG_ENDIANNESS}) {
      const T in = m::testing::make_sample<T>(i, i % 4 == 3 ? std::string(32, 'k') : "vehicle-" + std::to_string(i), "src",
                                              "vehicle-peer");
      typename m::fastdds::FastType<T>::Gen gen;
      m::fastdds::to_fastdds(in, gen);
      typename m::fastdds::FastType<T>::PubSub type;
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
      eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.max_size);
      eprosima::fastcdr::Cdr ser(buffer, endian, eprosima::fastcdr::Cdr::DDS_CDR);
      ser.serialize_encapsulation();
      gen.serialize(ser);
      const std::string name = std::string(m::TopicTraits<T>::kTopicName.substr(8)) + "-" + std::to_string(i) +
                               (endian == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? "-be" : "-le");
      std::ofstream out(dir / name, std::ios::binary);
      out.put(static_cast<char>(type_byte));
      out.write(reinterpret_cast<const char*>(payload.data), static_cast<std::streamsize>(ser.getSerializedDataLength()));
      ++n;
    }
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_wire_corpus DIR\n");
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);
  int n = write_samples<m::VehicleState>(dir, 0);
  n += write_samples<m::GroupTargets>(dir, 1);
  n += write_samples<m::ParticipantStatus>(dir, 2);
  n += write_samples<m::RunControl>(dir, 3);
  n += write_samples<m::TruthTelemetry>(dir, 4);
  std::printf("make_wire_corpus: %d samples in %s\n", n, argv[1]);
  return 0;
}
