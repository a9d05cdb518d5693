#pragma once
// The Cyclone DDS half of wire_fuzz: CDR bytes (encapsulation + XCDR1) through what Cyclone's receive
// path does — dds_stream_normalize_data (bounds, booleans, enums, string terminators; byte swap) and
// dds_stream_read into the idlc C type (as dds_take does) — then from_cyclone. True when the sample
// reaches the neutral type (from_cyclone gave kNone).
#include <cstddef>
#include <cstdint>

#include "messaging/types.hpp"

namespace formsim::fuzz {

template <class T>
bool decode_cyclonedds(const std::uint8_t* data, std::size_t size, T& out);

}  // namespace formsim::fuzz
