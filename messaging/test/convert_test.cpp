// Neutral -> generated -> neutral for every type and field, on both back ends, bit for bit
// (messaging/fastdds/convert.cpp, messaging/cyclonedds/convert.cpp).
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "messaging/cyclonedds/convert.hpp"
#include "messaging/fastdds/convert.hpp"
#include "messaging/testing/samples.hpp"
#include "messaging/topics.hpp"

namespace formsim::messaging {
namespace {

using testing::make_sample;
using testing::same_bits;

double from_bits(std::uint64_t b) {
  double x = 0;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// Indices 0..17 cover every wheel count 0..8 (twice), 0..2 LOS, 0..3 roster entries, both target
// frames, every enum value and the full 32-character strings (every 4th index).
constexpr std::uint64_t kIndices = 18;

template <class T>
T via_fastdds(const T& in) {
  typename fastdds::FastType<T>::Gen gen;
  fastdds::to_fastdds(in, gen);
  T out;
  EXPECT_EQ(fastdds::from_fastdds(gen, out), RejectReason::kNone);
  return out;
}

// Through Fast DDS's own CDR serialisation too: the generated (de)serialisers keep every bit.
template <class T>
T via_fastdds_cdr(const T& in) {
  typename fastdds::FastType<T>::Gen gen;
  typename fastdds::FastType<T>::PubSub type;
  fastdds::to_fastdds(in, gen);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&gen, &payload));
  typename fastdds::FastType<T>::Gen back;
  EXPECT_TRUE(type.deserialize(&payload, &back));
  T out;
  EXPECT_EQ(fastdds::from_fastdds(back, out), RejectReason::kNone);
  return out;
}

template <class T>
T via_cyclonedds(const T& in) {
  typename cyclonedds::CycloneType<T>::C c{};
  cyclonedds::CycloneScratch<T> scratch;
  cyclonedds::to_cyclone(in, c, scratch);
  T out;
  EXPECT_EQ(cyclonedds::from_cyclone(c, out), RejectReason::kNone);
  return out;
}

template <class T>
void expect_round_trips() {
  for (std::uint64_t i = 0; i < kIndices; ++i) {
    const T in = make_sample<T>(i, i % 4 == 3 ? std::string(32, 'k') : "vehicle-" + std::to_string(i), "src",
                                "vehicle-peer");
    EXPECT_TRUE(same_bits(in, via_fastdds(in))) << TopicTraits<T>::kTypeName << " index " << i;
    EXPECT_TRUE(same_bits(in, via_fastdds_cdr(in))) << TopicTraits<T>::kTypeName << " index " << i;
    EXPECT_TRUE(same_bits(in, via_cyclonedds(in))) << TopicTraits<T>::kTypeName << " index " << i;
  }
}

TEST(MessagingConvert, VehicleStateRoundTripsBitExactly) { expect_round_trips<VehicleState>(); }
TEST(MessagingConvert, GroupTargetsRoundTripsBitExactly) { expect_round_trips<GroupTargets>(); }
TEST(MessagingConvert, ParticipantStatusRoundTripsBitExactly) { expect_round_trips<ParticipantStatus>(); }
TEST(MessagingConvert, RunControlRoundTripsBitExactly) { expect_round_trips<RunControl>(); }
TEST(MessagingConvert, TruthTelemetryRoundTripsBitExactly) { expect_round_trips<TruthTelemetry>(); }

TEST(MessagingConvert, AStateOfA32VehicleFormationRoundTripsBitExactly) {
  // The largest formation: 31 LOS (every other vehicle), the bound of VehicleState.los on both
  // vendors; the largest GroupTargets: 32 targets and 32 beacons.
  VehicleState s = make_sample<VehicleState>(8, "vehicle-32", "vehicle-32");
  s.los.clear();
  for (std::uint64_t k = 0; k < kMaxLosPerState; ++k)
    s.los.push_back(make_sample<VehicleState>(3 * k + 1, "x", "x", "vehicle-" + std::to_string(k + 1)).los[0]);  // index % 3 = 1: one LOS
  ASSERT_EQ(s.los.size(), 31u);
  EXPECT_TRUE(same_bits(s, via_fastdds(s)));
  EXPECT_TRUE(same_bits(s, via_fastdds_cdr(s)));
  EXPECT_TRUE(same_bits(s, via_cyclonedds(s)));
  GroupTargets t = make_sample<GroupTargets>(8, "vehicle-1", "coordinator", "vehicle-2");  // even index: two targets
  ASSERT_FALSE(t.targets.empty());
  ASSERT_FALSE(t.beacons.empty());
  const GroupTarget target = t.targets[0];
  const BeaconEmission beacon = t.beacons[0];
  t.targets.clear();
  t.beacons.clear();
  for (std::size_t k = 0; k < kMaxFormationVehicles; ++k) {
    t.targets.push_back(target);
    t.targets[k].vehicle_id = "vehicle-" + std::to_string(k + 1);
    t.beacons.push_back(beacon);
    t.beacons[k].vehicle_id = t.targets[k].vehicle_id;
  }
  EXPECT_TRUE(same_bits(t, via_fastdds(t)));
  EXPECT_TRUE(same_bits(t, via_fastdds_cdr(t)));
  EXPECT_TRUE(same_bits(t, via_cyclonedds(t)));
}

TEST(MessagingConvert, SpecialDoublesAndBadValuesSurviveForTheReaderToJudge) {
  // The conversion must not "fix" anything: NaN payloads, infinities, -0, subnormals, out-of-range
  // enums and wrong schema numbers reach validation unchanged.
  VehicleState s = make_sample<VehicleState>(8, "vehicle-1", "src");
  s.q_body_eci = {from_bits(0x7ff8000000000123ull), -0.0, std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::denorm_min()};
  s.wheel_speed_rad_s[7] = -std::numeric_limits<double>::infinity();
  s.mode = static_cast<VehicleMode>(1234567);
  s.header.schema_id = 1;
  s.header.schema_version = 65535;
  EXPECT_TRUE(same_bits(s, via_fastdds(s)));
  EXPECT_TRUE(same_bits(s, via_fastdds_cdr(s)));
  EXPECT_TRUE(same_bits(s, via_cyclonedds(s)));
  EXPECT_EQ(static_cast<std::uint32_t>(via_cyclonedds(s).mode), 1234567u);
}

TEST(MessagingConvert, ReusedGeneratedSamplesCarryNoTailOfALongerEarlierId) {
  // The back ends reuse one generated sample per writer/reader: a short id after a full-length one
  // must not keep the longer one's tail (Fast DDS 2.9 fixed_string::assign leaves it unterminated).
  ::formsim::VehicleState gen;
  typename fastdds::FastType<VehicleState>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  fastdds::to_fastdds(make_sample<VehicleState>(3, std::string(32, 'L'), std::string(32, 'S')), gen);
  const VehicleState short_ids = make_sample<VehicleState>(4, "v1", "s");
  fastdds::to_fastdds(short_ids, gen);
  ASSERT_TRUE(type.serialize(&gen, &payload));
  ::formsim::VehicleState back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  VehicleState out;
  ASSERT_EQ(fastdds::from_fastdds(back, out), RejectReason::kNone);
  EXPECT_TRUE(same_bits(out, short_ids)) << "'" << out.vehicle_id.str() << "'";
}

TEST(MessagingConvert, GeneratedTypesNameTheSameTypeOnBothVendors) {
  // Cross-vendor matching needs identical type names: "formsim::VehicleState" etc.
#define FORMSIM_X(Type, topic, profile)                                               \
  EXPECT_EQ(std::string(fastdds::FastType<Type>::PubSub().getName()), TopicTraits<Type>::kTypeName); \
  EXPECT_EQ(std::string(cyclonedds::CycloneType<Type>::descriptor()->m_typename), TopicTraits<Type>::kTypeName);
  FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
}

TEST(MessagingConvert, OverlongWireFieldsAreInvalidNotTruncated) {
  // fastcdr does not check the IDL bound of a sequence: nine wheel speeds must not become eight.
  ::formsim::VehicleState gen;
  fastdds::to_fastdds(make_sample<VehicleState>(1, "vehicle-1", "src"), gen);
  gen.wheel_speed_rad_s().assign(9, 1.0);
  VehicleState out;
  EXPECT_EQ(fastdds::from_fastdds(gen, out), RejectReason::kInvalidField);

  formsim_VehicleState c{};
  cyclonedds::CycloneScratch<VehicleState> scratch;
  const VehicleState in = make_sample<VehicleState>(1, "vehicle-1", "src");
  cyclonedds::to_cyclone(in, c, scratch);
  double nine[9] = {};
  c.wheel_speed_rad_s._buffer = nine;
  c.wheel_speed_rad_s._length = c.wheel_speed_rad_s._maximum = 9;
  EXPECT_EQ(cyclonedds::from_cyclone(c, out), RejectReason::kInvalidField);

  // A C string<32> without its terminating NUL cannot be an id.
  cyclonedds::to_cyclone(in, c, scratch);
  std::memset(c.vehicle_id, 'z', sizeof c.vehicle_id);
  EXPECT_EQ(cyclonedds::from_cyclone(c, out), RejectReason::kInvalidField);

  // 32 LOS and 33 targets are over their bounds (31, 32) on both back ends.
  ::formsim::VehicleState gen_los;
  fastdds::to_fastdds(make_sample<VehicleState>(2, "vehicle-1", "src"), gen_los);
  gen_los.los().resize(32);
  EXPECT_EQ(fastdds::from_fastdds(gen_los, out), RejectReason::kInvalidField);
  ::formsim::GroupTargets gen_targets;
  fastdds::to_fastdds(make_sample<GroupTargets>(2, "vehicle-1", "src"), gen_targets);
  gen_targets.targets().resize(33);
  GroupTargets targets;
  EXPECT_EQ(fastdds::from_fastdds(gen_targets, targets), RejectReason::kInvalidField);
  formsim_GroupTargets ct{};
  cyclonedds::CycloneScratch<GroupTargets> scratch_t;
  cyclonedds::to_cyclone(make_sample<GroupTargets>(2, "vehicle-1", "src"), ct, scratch_t);
  formsim_GroupTarget many[33] = {};
  ct.targets._buffer = many;
  ct.targets._length = ct.targets._maximum = 33;
  EXPECT_EQ(cyclonedds::from_cyclone(ct, targets), RejectReason::kInvalidField);
}

}  // namespace
}  // namespace formsim::messaging
