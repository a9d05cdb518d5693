// The neutral API end to end inside one process, for all four writer->reader vendor pairings:
// delivery of every type bit for bit, rejection and logging of bad samples, transient-local late
// joiners, WaitSet, take_until_tick, Presence. Timeouts below only bound a failing test; nothing
// asserts on how fast anything is (speed is for bench/messaging).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "messaging/log.hpp"
#include "messaging/participant.hpp"
#include "messaging/presence.hpp"
#include "messaging/test/test_support.hpp"
#include "messaging/testing/samples.hpp"

namespace formsim::messaging {
namespace {

using namespace std::chrono_literals;
using testing::make_sample;
using testing::same_bits;

constexpr auto kTimeout = 20s;  // bounds a failing test only
constexpr std::string_view kSyncSource = "sync";

// Removes late "sync" samples (see MessagingEndpoints::wait_matched) from what a test took.
template <class T>
void drop_markers(std::vector<T>& v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](const T& s) { return s.header.source_id == kSyncSource; }), v.end());
}

struct Pairing {
  Vendor writer;
  Vendor reader;
};

std::string pairing_name(const ::testing::TestParamInfo<Pairing>& info) {
  auto short_name = [](Vendor v) { return v == Vendor::kFastDds ? std::string("Fast") : std::string("Cyclone"); };
  return short_name(info.param.writer) + "To" + short_name(info.param.reader);
}

// Log lines captured from the messaging layer.
std::mutex g_log_mutex;
std::vector<std::string> g_log;
void capture(std::string_view line) {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  g_log.emplace_back(line);
}
std::size_t log_lines_containing(const std::string& text) {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  return static_cast<std::size_t>(
      std::count_if(g_log.begin(), g_log.end(), [&](const std::string& l) { return l.find(text) != std::string::npos; }));
}

class MessagingEndpoints : public ::testing::TestWithParam<Pairing> {
 protected:
  MessagingEndpoints()
      : a_(Participant::create(GetParam().writer, test::domain(), test::options("writer-side"))),
        b_(Participant::create(GetParam().reader, test::domain(), test::options("reader-side"))) {}

  // Both directions of the match, then one sample through: a sample written just after a match can
  // still be lost (docs/REFERENCES.md; seen here for Fast DDS -> Cyclone under load), so the test
  // sends "sync" samples until one arrives. Later samples on that writer/reader pair are reliable.
  template <class T>
  void wait_matched(Writer<T>& w, Reader<T>& r) {
    ASSERT_TRUE(w.wait_for_readers(1, kTimeout));
    ASSERT_TRUE(r.wait_for_writers(1, kTimeout));
    const T marker = make_sample<T>(0, "sync-id", kSyncSource, "sync-peer");
    std::vector<T> got;
    for (int attempt = 0; attempt < 100; ++attempt) {
      ASSERT_TRUE(w.write(marker));
      if (r.wait_until([&] { return r.take(got) > 0; }, std::chrono::milliseconds(200))) {
        markers_ += got.size();
        return;
      }
    }
    FAIL() << "no sync sample arrived on " << TopicTraits<T>::kTopicName;
  }

  // Takes until `n` valid samples (and `rejected` rejections) were seen, or the timeout. Late sync
  // samples are dropped.
  template <class T>
  std::vector<T> take_n(Reader<T>& r, std::size_t n, std::uint64_t rejected = 0) {
    std::vector<T> got;
    std::vector<T> batch;
    const auto deadline = std::chrono::steady_clock::now() + kTimeout;
    while ((got.size() < n || r.stats().rejected_total() < rejected) && std::chrono::steady_clock::now() < deadline) {
      if (r.wait(deadline - std::chrono::steady_clock::now())) {
        batch.clear();
        r.take(batch);
        for (const T& s : batch) {
          if (s.header.source_id == kSyncSource) {
            ++markers_;
          } else {
            got.push_back(s);
          }
        }
      }
    }
    return got;
  }

  template <class T>
  void expect_every_sample_arrives_bit_exact() {
    Writer<T> w = a_.make_writer<T>();
    Reader<T> r = b_.make_reader<T>();
    wait_matched(w, r);
    // One instance per sample, so even keep-last-1 topics keep them all. Ids of full length included.
    std::map<std::int64_t, T> sent;
    for (std::uint64_t i = 0; i < 12; ++i) {
      const std::string id = i % 4 == 3 ? std::string(31, 'a') + std::to_string(i % 10) : "vehicle-" + std::to_string(i);
      const T s = make_sample<T>(i, id, "writer-side", "vehicle-peer");
      ASSERT_TRUE(w.write(s));
      sent.emplace(s.header.tick, s);
    }
    const std::vector<T> got = take_n(r, sent.size());
    ASSERT_EQ(got.size(), sent.size()) << TopicTraits<T>::kTopicName;
    for (const T& s : got) {
      auto it = sent.find(s.header.tick);
      ASSERT_NE(it, sent.end());
      EXPECT_TRUE(same_bits(it->second, s)) << TopicTraits<T>::kTopicName << " tick " << s.header.tick;
      sent.erase(it);  // each exactly once
    }
    EXPECT_EQ(r.stats().accepted, got.size() + markers_);
    EXPECT_EQ(r.stats().rejected_total(), 0u);
  }

  Participant a_;
  Participant b_;
  std::uint64_t markers_ = 0;  // sync samples accepted by the reader under test
};

TEST_P(MessagingEndpoints, VehicleStateArrivesBitExact) { expect_every_sample_arrives_bit_exact<VehicleState>(); }
TEST_P(MessagingEndpoints, GroupTargetsArrivesBitExact) { expect_every_sample_arrives_bit_exact<GroupTargets>(); }
TEST_P(MessagingEndpoints, ParticipantStatusArrivesBitExact) { expect_every_sample_arrives_bit_exact<ParticipantStatus>(); }
TEST_P(MessagingEndpoints, RunControlArrivesBitExact) { expect_every_sample_arrives_bit_exact<RunControl>(); }
TEST_P(MessagingEndpoints, TruthTelemetryArrivesBitExact) { expect_every_sample_arrives_bit_exact<TruthTelemetry>(); }

TEST_P(MessagingEndpoints, BadSamplesAreRejectedCountedPerReasonAndLoggedOncePerReason) {
  {
    std::lock_guard<std::mutex> lock(g_log_mutex);
    g_log.clear();
  }
  const LogSink previous = set_log_sink(&capture);
  Writer<VehicleState> w = a_.make_writer<VehicleState>();
  ReaderOptions options;
  options.filter.known_ids = {Id("vehicle-1"), Id("peer"), Id("sync-id")};
  Reader<VehicleState> r = b_.make_reader<VehicleState>(options);
  wait_matched(w, r);

  auto bad = [](std::uint64_t i, testing::Defect d) {
    VehicleState s = make_sample<VehicleState>(i, "vehicle-1", "writer-side");
    testing::apply_defect(s, d);
    return s;
  };
  ASSERT_TRUE(w.write(bad(0, testing::Defect::kNanQuaternion)));
  ASSERT_TRUE(w.write(bad(1, testing::Defect::kNanQuaternion)));
  ASSERT_TRUE(w.write(bad(2, testing::Defect::kNonUnitQuaternion)));
  ASSERT_TRUE(w.write(bad(3, testing::Defect::kWrongSchema)));
  ASSERT_TRUE(w.write(make_sample<VehicleState>(4, "intruder", "writer-side")));
  const VehicleState good = make_sample<VehicleState>(5, "vehicle-1", "writer-side");
  ASSERT_TRUE(w.write(good));

  const std::vector<VehicleState> got = take_n(r, 1, 5);
  set_log_sink(previous);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(same_bits(got[0], good));
  const ReaderStats& stats = r.stats();
  EXPECT_EQ(stats.accepted, 1u + markers_);
  EXPECT_EQ(stats.rejected_for(RejectReason::kNonFinite), 2u);
  EXPECT_EQ(stats.rejected_for(RejectReason::kNonUnitVector), 1u);
  EXPECT_EQ(stats.rejected_for(RejectReason::kSchemaMismatch), 1u);
  EXPECT_EQ(stats.rejected_for(RejectReason::kUnknownId), 1u);
  EXPECT_EQ(stats.rejected_total(), 5u);
  // The first rejection per reason is logged, the second NaN only counted (rate limit).
  EXPECT_EQ(log_lines_containing("rejected a sample on topic 'formsim/vehicle_state': non_finite"), 1u);
  EXPECT_EQ(log_lines_containing("rejected a sample on topic 'formsim/vehicle_state': non_unit_vector"), 1u);
  EXPECT_EQ(log_lines_containing("rejected a sample on topic 'formsim/vehicle_state': schema_mismatch"), 1u);
  EXPECT_EQ(log_lines_containing("rejected a sample on topic 'formsim/vehicle_state': unknown_id"), 1u);
}

TEST_P(MessagingEndpoints, FilterAndTickWindowCanChangeWhileTheReaderRuns) {
  Writer<VehicleState> w = a_.make_writer<VehicleState>();
  Reader<VehicleState> r = b_.make_reader<VehicleState>();
  wait_matched(w, r);
  // Tick window [5, 7]; the writer "writer-side" admitted with the nonce of the sample of index 6.
  const VehicleState in_window = make_sample<VehicleState>(6, "vehicle-1", "writer-side");
  ReaderFilter f = r.filter();
  f.instances = {{Id("writer-side"), in_window.header.instance_nonce}};
  r.set_filter(f);
  r.set_tick_window(5, 7);
  VehicleState first = in_window;
  first.header.tick = 3;
  VehicleState wrong_nonce = in_window;
  wrong_nonce.header.instance_nonce ^= 0xff;
  VehicleState past = in_window;
  past.header.tick = 4;
  VehicleState future = in_window;
  future.header.tick = 8;
  ASSERT_TRUE(w.write(first));  // tick 3: in the past
  ASSERT_TRUE(w.write(past));
  ASSERT_TRUE(w.write(future));
  ASSERT_TRUE(w.write(wrong_nonce));
  ASSERT_TRUE(w.write(in_window));
  const std::vector<VehicleState> got = take_n(r, 1, 4);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(same_bits(got[0], in_window));
  EXPECT_EQ(r.stats().rejected_for(RejectReason::kTickInPast), 2u);
  EXPECT_EQ(r.stats().rejected_for(RejectReason::kTickTooFarAhead), 1u);
  EXPECT_EQ(r.stats().rejected_for(RejectReason::kDuplicateId), 1u);
}

TEST_P(MessagingEndpoints, LockstepDataWrittenBeforeTheReaderExistedIsStillDelivered) {
  // "lockstep" QoS is transient-local: the start of a run does not depend on who matched first.
  Writer<VehicleState> w = a_.make_writer<VehicleState>();
  ASSERT_EQ(w.qos().name, "lockstep");
  const VehicleState early = make_sample<VehicleState>(0, "vehicle-1", "writer-side");
  ASSERT_TRUE(w.write(early));
  Reader<VehicleState> r = b_.make_reader<VehicleState>();
  const std::vector<VehicleState> got = take_n(r, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(same_bits(got[0], early));
}

TEST_P(MessagingEndpoints, TransientLocalLateJoinerGetsTheLatestSampleOfEachInstance) {
  Writer<ParticipantStatus> w = a_.make_writer<ParticipantStatus>();  // "status": transient-local, depth 1
  std::vector<ParticipantStatus> written;
  for (std::uint64_t i = 0; i < 5; ++i) {
    written.push_back(make_sample<ParticipantStatus>(i, i < 3 ? "vehicle-a" : "vehicle-b", "writer-side"));
    ASSERT_TRUE(w.write(written.back()));
  }
  // The reader exists only now: it must still get a's third and b's second status, nothing older.
  Reader<ParticipantStatus> r = b_.make_reader<ParticipantStatus>();
  std::vector<ParticipantStatus> got = take_n(r, 2);
  ASSERT_EQ(got.size(), 2u);
  std::sort(got.begin(), got.end(), [](const auto& x, const auto& y) { return x.header.tick < y.header.tick; });
  EXPECT_TRUE(same_bits(got[0], written[2]));
  EXPECT_TRUE(same_bits(got[1], written[4]));
}

TEST_P(MessagingEndpoints, WaitSetWakesForWhicheverAttachedReaderGetsData) {
  Reader<VehicleState> states = b_.make_reader<VehicleState>();
  Reader<GroupTargets> targets = b_.make_reader<GroupTargets>();
  Writer<GroupTargets> w = a_.make_writer<GroupTargets>();
  wait_matched(w, targets);
  WaitSet ws;
  ws.attach(states);
  ws.attach(targets);
  const GroupTargets t = make_sample<GroupTargets>(0, "vehicle-1", "writer-side");
  ASSERT_TRUE(w.write(t));
  ASSERT_TRUE(ws.wait(kTimeout));
  std::vector<VehicleState> s_got;
  EXPECT_EQ(states.take(s_got), 0u);
  std::vector<GroupTargets> t_got;
  ASSERT_TRUE(ws.wait_until(
      [&] {
        targets.take(t_got);
        drop_markers(t_got);
        return !t_got.empty();
      },
      kTimeout));
  ASSERT_EQ(t_got.size(), 1u);
  EXPECT_TRUE(same_bits(t_got[0], t));
  ws.detach(targets);
  // Detached: the reader's own wait still works.
  ASSERT_TRUE(w.write(make_sample<GroupTargets>(1, "vehicle-1", "writer-side", "vehicle-2")));
  EXPECT_TRUE(targets.wait(kTimeout));
}

TEST_P(MessagingEndpoints, TakeUntilTickReturnsOnceTheRequestedTickArrived) {
  Writer<VehicleState> w = a_.make_writer<VehicleState>();
  Reader<VehicleState> r = b_.make_reader<VehicleState>();
  wait_matched(w, r);
  for (std::uint64_t tick = 0; tick < 5; ++tick) {
    ASSERT_TRUE(w.write(make_sample<VehicleState>(tick, "vehicle-1", "writer-side")));
  }
  std::vector<VehicleState> got;
  ASSERT_TRUE(r.take_until_tick(got, 4, kTimeout));
  drop_markers(got);
  ASSERT_EQ(got.size(), 5u);  // reliable, one writer, one instance: in order, none lost
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header.tick, static_cast<std::int64_t>(i));
  }
}

TEST_P(MessagingEndpoints, PresenceSeesReadyPeersAndDuplicateIds) {
  Presence pa(a_, Id("vehicle-1"), ParticipantRole::kVehicle);
  Presence pb(b_, Id("coordinator"), ParticipantRole::kCoordinator);
  ASSERT_TRUE(pa.announce(ParticipantState::kReady, 0));
  ASSERT_TRUE(pb.wait_until([&] { return pb.all_in_state({Id("vehicle-1"), Id("coordinator")}, ParticipantState::kReady); },
                            kTimeout));
  const ParticipantStatus* seen = pb.find(Id("vehicle-1"));
  ASSERT_NE(seen, nullptr);
  EXPECT_EQ(seen->role, ParticipantRole::kVehicle);
  EXPECT_EQ(seen->heartbeat, 1u);
  EXPECT_EQ(seen->header.instance_nonce, pa.instance_nonce());
  EXPECT_EQ(seen->vendor, to_string(GetParam().writer));
  EXPECT_EQ(pb.count_in_state(ParticipantState::kReady, ParticipantRole::kVehicle), 1u);
  EXPECT_TRUE(pb.duplicates().empty());

  // A second process instance claiming "vehicle-1" (another nonce) is reported by the first.
  Presence impostor(b_, Id("vehicle-1"), ParticipantRole::kVehicle);
  ASSERT_TRUE(impostor.announce(ParticipantState::kStarting, 0));
  ASSERT_TRUE(pa.wait_until([&] { return !pa.duplicates().empty(); }, kTimeout));
  EXPECT_EQ(pa.duplicates(), std::vector<Id>{Id("vehicle-1")});
}

INSTANTIATE_TEST_SUITE_P(AllPairings, MessagingEndpoints,
                         ::testing::Values(Pairing{Vendor::kFastDds, Vendor::kFastDds},
                                           Pairing{Vendor::kCycloneDds, Vendor::kCycloneDds},
                                           Pairing{Vendor::kFastDds, Vendor::kCycloneDds},
                                           Pairing{Vendor::kCycloneDds, Vendor::kFastDds}),
                         pairing_name);

TEST(MessagingParticipant, RejectsBadArgumentsWithMessagesThatSayWhatToDo) {
  EXPECT_THROW(Participant::create(Vendor::kCycloneDds, 233, test::options("x")), std::runtime_error);
  EXPECT_THROW(Participant::create(Vendor::kFastDds, -1, test::options("x")), std::runtime_error);
  ParticipantOptions o = test::options("x");
  o.config_dir = "/nonexistent-formsim-config";
  try {
    Participant::create(Vendor::kFastDds, test::domain(), o);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not hold fastdds.xml and cyclonedds.xml"), std::string::npos) << e.what();
  }
  Participant p = Participant::create(Vendor::kCycloneDds, test::domain(), test::options("x"));
  WriterOptions wo;
  wo.qos = "no-such-profile";
  EXPECT_THROW(p.make_writer<VehicleState>(wo), std::invalid_argument);
  WriterOptions ok;
  ok.qos = "telemetry";
  EXPECT_EQ(p.make_writer<VehicleState>(ok).qos().name, "telemetry");
}

TEST(MessagingParticipant, VendorNamesParseAndPrint) {
  EXPECT_EQ(parse_vendor("fastdds"), Vendor::kFastDds);
  EXPECT_EQ(parse_vendor("cyclonedds"), Vendor::kCycloneDds);
  EXPECT_EQ(parse_vendor("opendds"), std::nullopt);
  EXPECT_EQ(to_string(Vendor::kFastDds), "fastdds");
  EXPECT_EQ(to_string(Vendor::kCycloneDds), "cyclonedds");
}

}  // namespace
}  // namespace formsim::messaging
