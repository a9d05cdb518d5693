// formsim-bench-ownership: does exclusive OWNERSHIP with strengths plus a writer liveliness lease work
// across vendors, as a lease for the hot-standby coordinator (issue 9, docs/LOCKSTEP.md "Faults")?
//
//   formsim-bench-ownership writer --dds fastdds    --strength 20 --domain 70 &
//   formsim-bench-ownership writer --dds cyclonedds --strength 10 --domain 70 &
//   formsim-bench-ownership reader --dds cyclonedds --domain 70 --kill <pid of the strength-20 writer>
//
// Both writers publish GroupTargets of one instance (one run_id) every --period-ms, the strength in
// header.instance_nonce. The reader waits until both writers are matched, lets 1 s settle (start-up
// samples of the weak writer are legitimate until the strong one is known), counts for --both-s
// which writer's samples it gets, then sends SIGKILL to the strong writer itself (so it knows the
// kill instant on its own clock) and measures how long until the weak writer's first sample arrives
// (--stop: SIGSTOP, then SIGCONT 1 s after the takeover, counting whose samples come in the next
// 2 s: a stalled primary). Prints one JSON line. bench/messaging/ownership.sh runs the vendor matrix.
//
// QoS: the lockstep profile of the GroupTargets topic (messaging/topics.hpp) with EXCLUSIVE ownership
// and AUTOMATIC (or --liveliness participant: MANUAL_BY_PARTICIPANT) liveliness with a --lease-ms
// lease on writers and reader; the vendors' own APIs.

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

#include <dds/dds.h>
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "messaging/config.hpp"
#include "messaging/cyclonedds/convert.hpp"
#include "messaging/cyclonedds/qos.hpp"
#include "messaging/fastdds/convert.hpp"
#include "messaging/fastdds/qos.hpp"
#include "messaging/testing/samples.hpp"

namespace {

namespace m = formsim::messaging;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct Config {
  std::string dds = "cyclonedds";
  int domain = 70;
  std::string dds_config;
  int strength = 0;
  int period_ms = 10;
  int lease_ms = 200;
  double settle_s = 1.0;
  double both_s = 2.0;
  double takeover_timeout_s = 30.0;
  int kill_pid = 0;
  int strong = 20;
  std::string liveliness = "automatic";
  bool stop = false;  // SIGSTOP instead of SIGKILL, SIGCONT 1 s after the takeover (a stalled primary)
};

// The GroupTargets topic's profile with the ownership and liveliness under test.
m::QosProfile profile(const Config& c) {
  m::QosProfile p = m::kLockstepQos;
  p.name = "ownership";
  p.ownership = m::Ownership::kExclusive;
  // MANUAL_BY_PARTICIPANT: every write asserts the writer's participant alive.
  p.liveliness = c.liveliness == "automatic" ? m::LivelinessKind::kAutomatic : m::LivelinessKind::kManualByParticipant;
  p.liveliness_lease_ns = std::int64_t{c.lease_ms} * 1'000'000;
  return p;
}

// Fast DDS rejects announcement period == lease (set_common's choice); announce 4 times per lease.
template <class Qos>
Qos announce_4x(Qos q, const m::QosProfile& p) {
  q.liveliness().announcement_period = m::fastdds::to_duration(p.liveliness_lease_ns / 4);
  return q;
}

// One endpoint (writer or reader) of the GroupTargets topic on Fast DDS.
class FastSide {
 public:
  FastSide(const Config& c, bool writer) : factory_(fdds::DomainParticipantFactory::get_shared_instance()) {
    const std::string file = m::config_file(m::find_config_dir(c.dds_config), m::Vendor::kFastDds);
    factory_->load_XML_profiles_file(file);
    fdds::DomainParticipantQos pqos;
    if (factory_->get_participant_qos_from_profile("formsim_participant", pqos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no formsim_participant profile in " + file);
    }
    participant_ = factory_->create_participant(static_cast<fdds::DomainId_t>(c.domain), pqos);
    if (participant_ == nullptr) throw std::runtime_error("Fast DDS: no participant");
    fdds::TypeSupport type(new ::formsim::GroupTargetsPubSubType());
    type.register_type(participant_);
    const m::QosProfile p = profile(c);
    fdds::Topic* topic = participant_->create_topic(std::string(m::TopicTraits<m::GroupTargets>::kTopicName),
                                                    type.get_type_name(), announce_4x(m::fastdds::topic_qos(p), p));
    if (topic == nullptr) throw std::runtime_error("Fast DDS: topic QoS rejected");
    if (writer) {
      fdds::DataWriterQos q = announce_4x(m::fastdds::writer_qos(p), p);
      q.ownership_strength().value = static_cast<std::uint32_t>(c.strength);
      writer_ = participant_->create_publisher(m::fastdds::publisher_qos(""))->create_datawriter(topic, q);
    } else {
      reader_ = participant_->create_subscriber(m::fastdds::subscriber_qos(""))
                    ->create_datareader(topic, announce_4x(m::fastdds::reader_qos(p), p));
    }
    if (writer_ == nullptr && reader_ == nullptr) throw std::runtime_error("Fast DDS: no writer/reader");
  }
  ~FastSide() {
    participant_->delete_contained_entities();
    factory_->delete_participant(participant_);
  }
  FastSide(const FastSide&) = delete;
  FastSide& operator=(const FastSide&) = delete;
  void write(::formsim::GroupTargets& s) { writer_->write(&s); }
  int matched() {
    fdds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  int alive() {
    fdds::LivelinessChangedStatus s;
    reader_->get_liveliness_changed_status(s);
    return s.alive_count;
  }
  // The strength tag (instance_nonce) of the next valid sample within `wait`, -1 if none.
  std::int64_t take(std::chrono::milliseconds wait) {
    fdds::SampleInfo info;
    for (int pass = 0; pass < 2; ++pass) {
      while (reader_->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) return static_cast<std::int64_t>(sample_.header().instance_nonce());
      }
      if (pass == 0 && !reader_->wait_for_unread_message(m::fastdds::to_duration(wait.count() * 1'000'000))) break;
    }
    return -1;
  }

 private:
  std::shared_ptr<fdds::DomainParticipantFactory> factory_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  ::formsim::GroupTargets sample_;
};

// The same on Cyclone DDS.
class CycloneSide {
 public:
  CycloneSide(const Config& c, bool writer) {
    const std::string file = m::config_file(m::find_config_dir(c.dds_config), m::Vendor::kCycloneDds);
    domain_ = dds_create_domain(static_cast<dds_domainid_t>(c.domain), ("file://" + file).c_str());
    const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(c.domain), nullptr, nullptr);
    if (participant < 0) throw std::runtime_error("Cyclone DDS: no participant");
    const m::QosProfile p = profile(c);
    const std::string name(m::TopicTraits<m::GroupTargets>::kTopicName);
    const dds_entity_t topic = dds_create_topic(participant, &formsim_GroupTargets_desc, name.c_str(),
                                                m::cyclonedds::topic_qos(p).get(), nullptr);
    if (writer) {
      m::cyclonedds::QosPtr q = m::cyclonedds::writer_qos(p);
      dds_qset_ownership_strength(q.get(), c.strength);
      const dds_entity_t pub = dds_create_publisher(participant, m::cyclonedds::group_qos("").get(), nullptr);
      endpoint_ = dds_create_writer(pub, topic, q.get(), nullptr);
    } else {
      const dds_entity_t sub = dds_create_subscriber(participant, m::cyclonedds::group_qos("").get(), nullptr);
      endpoint_ = dds_create_reader(sub, topic, m::cyclonedds::reader_qos(p).get(), nullptr);
      waitset_ = dds_create_waitset(participant);
      dds_waitset_attach(waitset_, dds_create_readcondition(endpoint_, DDS_ANY_STATE), 0);
    }
    if (endpoint_ < 0) throw std::runtime_error("Cyclone DDS: no writer/reader");
  }
  ~CycloneSide() { dds_delete(domain_); }
  CycloneSide(const CycloneSide&) = delete;
  CycloneSide& operator=(const CycloneSide&) = delete;
  void write(const formsim_GroupTargets& s) { dds_write(endpoint_, &s); }
  int matched() {
    dds_subscription_matched_status_t s{};
    dds_get_subscription_matched_status(endpoint_, &s);
    return static_cast<int>(s.current_count);
  }
  int alive() {
    dds_liveliness_changed_status_t s{};
    dds_get_liveliness_changed_status(endpoint_, &s);
    return static_cast<int>(s.alive_count);
  }
  std::int64_t take(std::chrono::milliseconds wait) {
    for (int pass = 0; pass < 2; ++pass) {
      void* buf[1] = {nullptr};
      dds_sample_info_t info;
      while (dds_take(endpoint_, buf, &info, 1, 1) > 0) {  // loaned sample
        const bool valid = info.valid_data;
        const auto tag = static_cast<std::int64_t>(static_cast<formsim_GroupTargets*>(buf[0])->header.instance_nonce);
        dds_return_loan(endpoint_, buf, 1);
        buf[0] = nullptr;
        if (valid) return tag;
      }
      if (pass == 0 && dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(wait.count())) <= 0) break;
    }
    return -1;
  }

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t endpoint_ = 0;
  dds_entity_t waitset_ = 0;
};

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Writes one sample every period until killed.
template <class Side, class Sample>
int run_writer(const Config& c, Sample sample) {
  Side side(c, true);
  std::fprintf(stderr, "writer strength %d up\n", c.strength);
  auto next = Clock::now();
  for (;;) {
    side.write(sample);
    next += std::chrono::milliseconds(c.period_ms);
    std::this_thread::sleep_until(next);
  }
}

struct Counts {
  long strong = 0;
  long weak = 0;
  void add(std::int64_t tag, int strong_tag) {
    if (tag >= 0) (tag == strong_tag ? strong : weak) += 1;  // -1: nothing within the wait
  }
};

// Both matched, settle, count, SIGKILL the strong writer, wait for the weak writer's first sample.
template <class Side>
int run_reader(const Config& c) {
  Side side(c, false);
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (side.matched() < 2) {
    if (Clock::now() > deadline) throw std::runtime_error("reader: the two writers did not both match in 30 s");
    side.take(std::chrono::milliseconds(10));
  }
  Counts settle, both, after;
  const auto t_match = Clock::now();
  while (ms_since(t_match) < c.settle_s * 1000) settle.add(side.take(std::chrono::milliseconds(10)), c.strong);
  const auto t_both = Clock::now();
  while (ms_since(t_both) < c.both_s * 1000) {
    both.add(side.take(std::chrono::milliseconds(10)), c.strong);
  }
  const int alive_before = side.alive();
  const auto t_kill = Clock::now();
  if (c.kill_pid > 0 && kill(static_cast<pid_t>(c.kill_pid), c.stop ? SIGSTOP : SIGKILL) != 0) {
    throw std::runtime_error("reader: cannot SIGKILL pid " + std::to_string(c.kill_pid));
  }
  double takeover_ms = -1, liveliness_lost_ms = -1;
  while (takeover_ms < 0 && ms_since(t_kill) < c.takeover_timeout_s * 1000) {
    const std::int64_t tag = side.take(std::chrono::milliseconds(5));
    if (liveliness_lost_ms < 0 && side.alive() < alive_before) liveliness_lost_ms = ms_since(t_kill);
    if (tag < 0) continue;
    after.add(tag, c.strong);
    if (tag != c.strong) takeover_ms = ms_since(t_kill);
  }
  Counts resumed;  // --stop: whose samples come in the 2 s after the stalled strong writer continues
  if (c.stop && takeover_ms >= 0) {
    const auto t_takeover = Clock::now();
    while (ms_since(t_takeover) < 1000) side.take(std::chrono::milliseconds(10));
    kill(static_cast<pid_t>(c.kill_pid), SIGCONT);
    const auto t_cont = Clock::now();
    while (ms_since(t_cont) < 2000) {
      resumed.add(side.take(std::chrono::milliseconds(10)), c.strong);
    }
  }
  std::printf(
      "{\"reader\":\"%s\",\"resumed_strong\":%ld,\"resumed_weak\":%ld,\"settle_strong\":%ld,\"settle_weak\":%ld,\"both_"
      "strong\":%ld,\"both_weak\":%ld,"
      "\"alive_before\":%d,\"strong_after_kill\":%ld,\"liveliness_lost_ms\":%.1f,\"takeover_ms\":%.1f}\n",
      c.dds.c_str(), resumed.strong, resumed.weak, settle.strong, settle.weak, both.strong, both.weak, alive_before,
      after.strong, liveliness_lost_ms, takeover_ms);
  return takeover_ms >= 0 ? 0 : 1;
}

int run(const Config& c, bool writer) {
  const bool fast = c.dds == "fastdds";
  auto neutral = m::testing::make_sample<m::GroupTargets>(0, "bench-run", "bench-coordinator");
  neutral.header.instance_nonce = static_cast<std::uint64_t>(c.strength);
  if (!writer) return fast ? run_reader<FastSide>(c) : run_reader<CycloneSide>(c);
  if (fast) {
    ::formsim::GroupTargets s;
    m::fastdds::to_fastdds(neutral, s);
    return run_writer<FastSide>(c, s);
  }
  formsim_GroupTargets s{};
  m::cyclonedds::CycloneScratch<m::GroupTargets> scratch;
  m::cyclonedds::to_cyclone(neutral, s, scratch);  // s points into neutral and scratch, which outlive the loop
  return run_writer<CycloneSide>(c, s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"formsim-bench-ownership: exclusive ownership + liveliness takeover across DDS vendors"};
  app.require_subcommand(1);
  Config c;
  for (const char* name : {"writer", "reader"}) {
    CLI::App* sub =
        app.add_subcommand(name, name == std::string("writer") ? "publish until killed"
                                                               : "count, kill the strong writer, time the takeover");
    sub->add_option("--dds", c.dds, "fastdds | cyclonedds")->check(CLI::IsMember({"fastdds", "cyclonedds"}));
    sub->add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232));
    sub->add_option("--dds-config", c.dds_config, "configuration folder (default: the installed one)");
    sub->add_option("--lease-ms", c.lease_ms, "liveliness lease of writers and reader [ms]")
        ->check(CLI::Range(1, 100000));
    sub->add_option("--liveliness", c.liveliness, "automatic | participant (MANUAL_BY_PARTICIPANT)")
        ->check(CLI::IsMember({"automatic", "participant"}));
    sub->add_option("--strength", c.strength, "writer: ownership strength")->check(CLI::Range(0, 1000000));
    sub->add_option("--period-ms", c.period_ms, "writer: publication period [ms]")->check(CLI::Range(1, 10000));
    sub->add_option("--strong", c.strong, "reader: the strength of the writer to kill");
    sub->add_option("--kill", c.kill_pid, "reader: pid of the strong writer (SIGKILL)")->check(CLI::Range(1, 1 << 30));
    sub->add_flag("--stop", c.stop, "reader: SIGSTOP the strong writer, SIGCONT it 1 s after the takeover");
    sub->add_option("--both-s", c.both_s, "reader: counting window with both writers [s]")
        ->check(CLI::Range(0.1, 600.0));
    sub->add_option("--takeover-timeout-s", c.takeover_timeout_s, "reader: give up after [s]")
        ->check(CLI::Range(0.1, 600.0));
  }
  CLI11_PARSE(app, argc, argv);
  try {
    return run(c, app.got_subcommand("writer"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "formsim-bench-ownership: %s\n", e.what());
    return 2;
  }
}
