// formsim-probe: publish deterministic samples of any formsim topic, or watch one and print what
// arrives as JSON lines. For checking a formation's DDS set-up by hand and for the multi-process tests.
//
// Reads:  the chosen topic (receive), formsim/participant_status (handshake);
//         inject: formsim/run_control, formsim/group_targets (to follow a formation run)
// Writes: the chosen topic (publish), formsim/participant_status (handshake);
//         inject: forged formsim/vehicle_state and formsim/group_targets (apps/probe/inject.hpp)
// attack: reads every topic, writes forged samples of every topic but truth (apps/probe/attack.hpp)
// --security DIR --identity ID: DDS Security (docs/SECURITY.md); watch is receive's other name.
//
// Handshake (on by default): a receiver announces READY on the status topic once its reader matched
// the expected writers; a publisher waits until its writer matched the expected readers AND that many
// probes said READY. Even then a sample written just after a match can be lost (docs/REFERENCES.md),
// so the publisher repeats a "sync" sample (source id "formsim-probe-sync", not printed or counted)
// until every receiver announced RUNNING, which a receiver does on its first sync sample. Only then
// are the real samples written: none is lost, whichever process starts first.

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/cli/cli.hpp"
#include "apps/probe/attack.hpp"
#include "apps/probe/inject.hpp"
#include "apps/probe/json.hpp"
#include "formsim/version.hpp"
#include "messaging/participant.hpp"
#include "messaging/presence.hpp"
#include "messaging/testing/samples.hpp"
#include "messaging/topics.hpp"

namespace {

namespace m = formsim::messaging;
namespace mt = formsim::messaging::testing;
using Seconds = std::chrono::duration<double>;

struct Config {
  std::string dds = "cyclonedds";  // as every process's default
  int domain = 0;
  std::string dds_config;
  std::string partition;
  std::string name;
  std::string security;              // --security DIR
  std::string identity = "observer";  // --identity
  std::optional<m::SecurityFiles> security_files;
  std::string type = "vehicle_state";
  std::string qos;
  bool hex = false;
  bool handshake = true;
  bool verbose = false;
  double timeout_s = 30.0;
  // publish
  std::uint64_t count = 10;
  std::uint64_t first_index = 0;
  std::vector<std::string> ids{"vehicle-1"};
  std::string peer = "vehicle-2";
  std::vector<std::string> defects;
  int readers = 1;
  double period_s = 0.0;
  bool print = false;
  // receive
  std::uint64_t expect = 10;
  std::uint64_t expect_rejections = 0;
  int writers = 1;
  std::vector<std::string> known_ids;
  double linger_s = 5.0;
};

// CLI name of a topic type: its topic name without the "formsim/" prefix ("vehicle_state").
std::string type_cli_name(m::TopicKind kind) {
  const std::string_view topic = m::topic_name(kind);
  return std::string(topic.substr(topic.find('/') + 1));
}

std::vector<std::string> type_cli_names() {
  std::vector<std::string> names;
#define FORMSIM_X(Type, topic, profile) names.push_back(type_cli_name(m::TopicKind::k##Type));
  FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
  return names;
}

template <class T>
struct Tag {
  using type = T;
};

// Calls f(Tag<T>{}) for the topic type named `name` (a value of type_cli_names()).
template <class F>
int with_type(const std::string& name, F&& f) {
#define FORMSIM_X(Type, topic, profile)                     \
  if (name == type_cli_name(m::TopicKind::k##Type)) {       \
    return f(Tag<m::Type>{});                               \
  }
  FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
  throw CLI::ValidationError("--type", "unknown type '" + name + "'");
}

constexpr const char* kUnknownIdDefect = "unknown-id";
constexpr std::string_view kSyncSource = "formsim-probe-sync";
constexpr const char* kUnknownId = "intruder";

std::optional<mt::Defect> parse_defect(const std::string& s) {
  if (s == "nan-quaternion") return mt::Defect::kNanQuaternion;
  if (s == "non-unit-quaternion") return mt::Defect::kNonUnitQuaternion;
  if (s == "wrong-schema") return mt::Defect::kWrongSchema;
  return std::nullopt;
}

m::Participant make_participant(const Config& c) {
  m::ParticipantOptions o;
  o.name = c.name;
  o.config_dir = c.dds_config;
  o.partition = c.partition;
  o.security = c.security_files;
  return m::Participant::create(*m::parse_vendor(c.dds), c.domain, o);
}

std::chrono::nanoseconds to_ns(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Seconds(s));
}

void print_line(const nlohmann::ordered_json& j) {
  std::cout << j.dump() << '\n' << std::flush;
}

// Deadline helper: time left until the overall --timeout, and progress notes for --verbose.
class Deadline {
 public:
  Deadline(double seconds, bool verbose)
      : start_(std::chrono::steady_clock::now()), end_(start_ + to_ns(seconds)), verbose_(verbose) {}
  std::chrono::nanoseconds left() const {
    return std::max(std::chrono::nanoseconds(0),
                    std::chrono::duration_cast<std::chrono::nanoseconds>(end_ - std::chrono::steady_clock::now()));
  }
  void note(const std::string& what) const {
    if (verbose_) {
      const Seconds t = std::chrono::steady_clock::now() - start_;
      std::fprintf(stderr, "formsim-probe: %8.3f s  %s\n", t.count(), what.c_str());
    }
  }

 private:
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point end_;
  bool verbose_;
};

template <class T>
int run_publish(const Config& c) {
  const Deadline deadline(c.timeout_s, c.verbose);
  m::Participant participant = make_participant(c);
  m::Writer<T> writer = participant.make_writer<T>({c.qos});
  std::optional<m::Presence> presence;
  if (c.handshake) {
    presence.emplace(participant, m::Id(c.name), m::ParticipantRole::kProbe);
    presence->announce(m::ParticipantState::kStarting, 0);
  }
  deadline.note("participant created (" + c.dds + ", domain " + std::to_string(c.domain) + ")");
  if (c.readers > 0) {
    if (!writer.wait_for_readers(c.readers, deadline.left())) {
      std::cerr << "formsim-probe: " << writer.matched_readers() << " of " << c.readers << " readers matched "
                << writer.topic() << " within " << c.timeout_s << " s (same --domain, --partition and DDS "
                << "configuration on both sides?)\n";
      return 1;
    }
    deadline.note(std::to_string(writer.matched_readers()) + " readers matched");
    if (presence && !presence->wait_until(
                        [&] {
                          return presence->count_in_state(m::ParticipantState::kReady, m::ParticipantRole::kProbe) >=
                                 static_cast<std::size_t>(c.readers);
                        },
                        deadline.left())) {
      std::cerr << "formsim-probe: " << c.readers << " receivers matched but did not all report ready within "
                << c.timeout_s << " s (run them with the handshake on, or pass --no-handshake to both)\n";
      return 1;
    }
  }
  if (presence && c.readers > 0) {
    deadline.note("receivers ready");
    const T marker = mt::make_sample<T>(c.first_index, c.ids.front(), kSyncSource, c.peer);
    auto all_synced = [&] {
      return presence->count_in_state(m::ParticipantState::kRunning, m::ParticipantRole::kProbe) >=
             static_cast<std::size_t>(c.readers);
    };
    for (;;) {
      if (deadline.left().count() == 0) {
        std::cerr << "formsim-probe: receivers never confirmed a sync sample within " << c.timeout_s << " s\n";
        return 1;
      }
      writer.write(marker);
      if (presence->wait_until(all_synced, std::min(deadline.left(), to_ns(0.1)))) {
        break;
      }
    }
    deadline.note("receivers in sync");
  }
  if (presence) {
    presence->announce(m::ParticipantState::kRunning, 0);
  }

  const auto format = c.hex ? formsim::probe::DoubleFormat::kHex : formsim::probe::DoubleFormat::kNumber;
  std::uint64_t index = c.first_index;
  auto send = [&](T sample) {
    if (c.print) {
      print_line(formsim::probe::to_json(sample, format));
    }
    if (!writer.write(sample)) {
      std::cerr << "formsim-probe: write failed on " << writer.topic() << "\n";
      return false;
    }
    if (c.period_s > 0) {
      std::this_thread::sleep_for(to_ns(c.period_s));
    }
    return true;
  };
  // Deliberately bad samples first, one per --defect, then the good ones.
  for (const std::string& d : c.defects) {
    T sample = mt::make_sample<T>(index++, c.ids.front(), c.name, c.peer);
    if (d == kUnknownIdDefect) {
      sample = mt::make_sample<T>(index - 1, kUnknownId, c.name, c.peer);
    } else if (!mt::apply_defect(sample, *parse_defect(d))) {
      std::cerr << "formsim-probe: defect '" << d << "' does not apply to --type " << c.type << "\n";
      return 2;
    }
    if (!send(sample)) {
      return 1;
    }
  }
  for (std::uint64_t i = 0; i < c.count; ++i, ++index) {
    if (!send(mt::make_sample<T>(index, c.ids[i % c.ids.size()], c.name, c.peer))) {
      return 1;
    }
  }
  deadline.note("published " + std::to_string(index - c.first_index) + " samples");
  if (!writer.wait_for_acknowledgments(deadline.left())) {
    std::cerr << "formsim-probe: not every reader acknowledged the samples within " << c.timeout_s << " s\n";
    return 1;
  }
  deadline.note("all samples acknowledged");
  if (presence) {
    presence->announce(m::ParticipantState::kDone, 0);
    presence->writer().wait_for_acknowledgments(std::chrono::seconds(2));
  }
  return 0;
}

template <class T>
int run_receive(const Config& c) {
  const Deadline deadline(c.timeout_s, c.verbose);
  m::Participant participant = make_participant(c);
  m::ReaderOptions options;
  options.qos = c.qos;
  for (const std::string& id : c.known_ids) {
    options.filter.known_ids.emplace_back(id);
  }
  m::Reader<T> reader = participant.make_reader<T>(options);
  std::optional<m::Presence> presence;
  if (c.handshake) {
    presence.emplace(participant, m::Id(c.name), m::ParticipantRole::kProbe);
    presence->announce(m::ParticipantState::kStarting, 0);
    if (c.writers > 0 && !reader.wait_for_writers(c.writers, deadline.left())) {
      std::cerr << "formsim-probe: " << reader.matched_writers() << " of " << c.writers << " writers matched "
                << reader.topic() << " within " << c.timeout_s << " s\n";
      return 1;
    }
    deadline.note(std::to_string(reader.matched_writers()) + " writers matched, ready");
    presence->announce(m::ParticipantState::kReady, 0);
  }

  const auto format = c.hex ? formsim::probe::DoubleFormat::kHex : formsim::probe::DoubleFormat::kNumber;
  std::vector<T> samples;
  std::uint64_t received = 0;
  int matched_writers = 0;  // most writers matched at once (0: nobody could reach this probe)
  std::uint64_t sync_samples = 0;
  auto done = [&] {
    return c.expect > 0 && received >= c.expect && reader.stats().rejected_total() >= c.expect_rejections;
  };
  while (!done()) {
    const auto left = c.timeout_s > 0 ? deadline.left() : std::chrono::nanoseconds(std::chrono::hours(24));
    if (left.count() == 0 || !reader.wait(left)) {
      break;
    }
    samples.clear();
    reader.take(samples);
    matched_writers = std::max(matched_writers, reader.matched_writers());
    for (const T& s : samples) {
      if (s.header.source_id == kSyncSource) {
        if (sync_samples++ == 0 && presence) {
          presence->announce(m::ParticipantState::kRunning, 0);  // tells the publisher we are in sync
        }
        continue;
      }
      print_line(formsim::probe::to_json(s, format));
      ++received;
    }
  }

  matched_writers = std::max(matched_writers, reader.matched_writers());
  deadline.note("received " + std::to_string(received) + " samples");
  const m::ReaderStats& stats = reader.stats();
  nlohmann::ordered_json rejected = nlohmann::ordered_json::object();
  for (std::size_t r = 1; r < m::kRejectReasonCount; ++r) {
    rejected[std::string(m::to_string(static_cast<m::RejectReason>(r)))] = stats.rejected[r];
  }
  print_line({{"type", "summary"},
              {"topic", reader.topic()},
              {"accepted", stats.accepted - sync_samples},
              {"sync_samples", sync_samples},
              {"matched_writers", matched_writers},
              {"rejected", rejected}});
  // Stay until the publishers are done (they finish once we acknowledged everything): a reader that
  // exits before acknowledging leaves a Fast DDS writer waiting until Cyclone's lease (10 s) expires,
  // and Fast DDS notices a Cyclone writer leaving only then as well.
  if (c.expect > 0 && c.linger_s > 0) {
    if (presence) {
      presence->wait_until(
          [&] {
            return presence->count_in_state(m::ParticipantState::kDone, m::ParticipantRole::kProbe) >=
                   static_cast<std::size_t>(std::max(c.writers, 1));
          },
          to_ns(c.linger_s));
    } else {
      reader.wait_for_no_writers(to_ns(c.linger_s));
    }
  }
  if (presence) {
    presence->announce(m::ParticipantState::kDone, 0);
    // Grace for our readers to acknowledge the publishers' DONE: both vendors answer the next
    // heartbeat, which comes within the 20 ms heartbeat period of the QoS profiles.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (c.expect == 0) {
    return 0;  // watch mode: ran until the timeout
  }
  if (!done()) {
    std::cerr << "formsim-probe: timeout after " << c.timeout_s << " s: received " << received << " of " << c.expect
              << " samples on " << reader.topic() << ", " << stats.rejected_total() << " of at least "
              << c.expect_rejections << " expected rejections\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  c.name = "probe-" + std::to_string(::getpid());

  CLI::App app{"formsim-probe: publish deterministic samples of a formsim topic, or watch one and print "
               "each sample as a JSON line. Both DDS vendors are built in; pick one with --dds."};
  app.set_version_flag("--version", std::string("formsim-probe ") + formsim::kVersion);
  formsim::cli::add_config_option(app, "Read options from a TOML file (keys are the long option names; "
                                      "subcommand options go in a [publish] or [receive] section)");
  app.footer(
      "Examples (two terminals, any start order):\n"
      "  formsim-probe --dds cyclonedds --domain 7 receive --expect 10\n"
      "  formsim-probe --dds fastdds    --domain 7 publish --count 10\n"
      "Bad samples (rejected and counted by the receiver):\n"
      "  formsim-probe receive --known-ids vehicle-1 --expect 1 --expect-rejections 4\n"
      "  formsim-probe publish --count 1 --defect nan-quaternion --defect non-unit-quaternion \\\n"
      "                        --defect wrong-schema --defect unknown-id\n"
      "DDS configuration: --dds-config DIR, else $FORMSIM_DDS_CONFIG, else config/ found next to the\n"
      "executable (see config/README.md).");
  app.require_subcommand(1);
  app.fallthrough();  // global options may also follow the subcommand

  const std::vector<std::string> types = type_cli_names();
  std::vector<std::string> qos_names;
  for (const m::QosProfile* p : m::kQosProfiles) {
    qos_names.emplace_back(p->name);
  }
  app.add_option("--dds", c.dds, "DDS vendor")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}))
      ->envname("FORMSIM_DDS")
      ->capture_default_str();
  app.add_option("--domain", c.domain, "DDS domain id; every process of one test or formation uses the same")
      ->transform(formsim::cli::decimal_range(0, 232))
      ->envname("FORMSIM_DOMAIN")
      ->capture_default_str();
  app.add_option("--dds-config", c.dds_config, "Folder with fastdds.xml and cyclonedds.xml")->check(CLI::ExistingDirectory);
  app.add_option("--partition", c.partition, "DDS partition (isolates runs sharing a domain); default: none");
  app.add_option("--name", c.name, "Participant name and id on the status topic (default probe-<pid>)")
      ->check([](const std::string& s) { return s.empty() || s.size() > 32 ? "must have 1..32 characters" : ""; });
  app.add_flag("-v,--verbose", c.verbose, "Print progress (participant, matches, handshake) with timestamps to stderr");
  app.add_option("--timeout", c.timeout_s, "Give up after this many seconds (0: never, receive only)")
      ->check(formsim::cli::positive_finite(true))
      ->capture_default_str();

  auto add_common = [&](CLI::App* sub) {
    sub->add_option("--type", c.type, "Topic type")->check(CLI::IsMember(types))->capture_default_str();
    sub->add_option("--qos", c.qos, "QoS profile (default: the topic's own, messaging/topics.hpp)")
        ->check(CLI::IsMember(qos_names));
    sub->add_flag("--hex", c.hex, "Print doubles as the hex of their bits");
    sub->add_flag("!--no-handshake", c.handshake, "Skip the READY handshake on the status topic");
  };

  CLI::App* publish = app.add_subcommand("publish", "Publish --count deterministic samples, then exit");
  add_common(publish);
  publish->add_option("--count", c.count, "Number of good samples")->capture_default_str();
  publish->add_option("--first-index", c.first_index, "Index (and tick) of the first sample")->capture_default_str();
  publish->add_option("--ids", c.ids, "Vehicle/participant ids, used in turn")->delimiter(',')->capture_default_str();
  publish->add_option("--peer", c.peer, "LOS target / reference vehicle id")->capture_default_str();
  publish->add_option("--defect", c.defects,
                      "Also publish one bad sample of this kind first (repeatable): nan-quaternion, "
                      "non-unit-quaternion, wrong-schema, unknown-id")
      ->check(CLI::IsMember({"nan-quaternion", "non-unit-quaternion", "wrong-schema", kUnknownIdDefect}));
  publish->add_option("--readers", c.readers, "Wait for this many matched (and ready) readers first; 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  publish->add_option("--period", c.period_s, "Seconds between samples")->check(formsim::cli::positive_finite(true));
  publish->add_flag("--print", c.print, "Print each sample sent as a JSON line");

  CLI::App* receive = app.add_subcommand("receive", "Print samples as JSON lines until --expect arrived");
  receive->alias("watch");
  add_common(receive);
  receive->add_option("--expect", c.expect, "Exit 0 after this many valid samples, 1 on timeout; 0: watch until timeout")
      ->capture_default_str();
  receive->add_option("--expect-rejections", c.expect_rejections, "Also wait for this many rejected samples")
      ->capture_default_str();
  receive->add_option("--writers", c.writers, "Matched writers to wait for before saying READY")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  receive->add_option("--linger", c.linger_s,
                      "After the last expected sample, wait at most this many seconds for the publishers to finish")
      ->check(formsim::cli::positive_finite(true))
      ->capture_default_str();
  receive->add_option("--known-ids", c.known_ids, "Accept only these vehicle/participant ids (default: any)")
      ->delimiter(',');

  app.add_option("--security", c.security, "DDS Security: PKI folder of `formsim pki init` (docs/SECURITY.md)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--identity", c.identity, "With --security: the identity to authenticate as (observer may only read, "
                                           "so the READY handshake is skipped)")
      ->capture_default_str();
  receive->alias("watch");

  formsim::probe::AttackConfig attack_config;
  CLI::App* attack = app.add_subcommand(
      "attack", "Mount issue 11's attacks on a running formation for --duration seconds (eavesdrop, forged targets, "
                "chief state, FAILED status, ABORT, START); one JSON line per attack; see apps/probe/attack.hpp");
  attack->add_option("--duration", attack_config.duration_s, "Seconds to attack")->check(formsim::cli::positive_finite())->capture_default_str();
  attack->add_option("--period", attack_config.period_s, "Seconds between two rounds of forgeries")
      ->check(formsim::cli::positive_finite())
      ->capture_default_str();

  formsim::probe::InjectConfig inject_config;
  CLI::App* inject = app.add_subcommand(
      "inject", "Forge one bad sample per kind into a running formation (vehicle_state to the coordinator, group_targets "
                "to the vehicles) for the rejection tests; see apps/probe/inject.hpp");
  inject->add_option("--victim", inject_config.victim, "Vehicle whose identity the forged states use")->capture_default_str();
  inject->add_option("--unknown", inject_config.unknown, "An id the run does not know")->capture_default_str();
  inject->add_option("--to", inject_config.to, "Which side to feed")
      ->check(CLI::IsMember({"coordinator", "vehicles", "both"}))
      ->capture_default_str();
  inject->add_option("--after-tick", inject_config.after_tick, "Start once the run passed this tick")->capture_default_str();
  inject->add_option("--rounds", inject_config.rounds, "Rounds of one sample per kind")->check(CLI::PositiveNumber)->capture_default_str();
  inject->add_option("--round-gap", inject_config.round_gap_s, "Seconds between rounds")->check(formsim::cli::positive_finite(true))->capture_default_str();
  inject->add_option("--vehicles", inject_config.vehicles, "group_targets readers to wait for")->check(CLI::PositiveNumber)->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "formsim-probe: " << formsim::cli::one_line(e.what()) << " (see formsim-probe --help)\n";
    return 2;
  }

  if (!c.security.empty()) {
    try {
      c.security_files = m::load_security_files(c.security, c.identity);
    } catch (const m::SecurityError& e) {
      std::cerr << "formsim-probe: " << e.what() << "\n";
      return 2;
    }
    if (c.identity == m::kObserverIdentity) c.handshake = false;  // may not publish its status
  }
  try {
    if (attack->parsed()) {
      attack_config.dds = c.dds;
      attack_config.domain = c.domain;
      attack_config.dds_config = c.dds_config;
      attack_config.name = c.name;
      attack_config.security = c.security_files;
      return formsim::probe::run_attack(attack_config);
    }
    if (inject->parsed()) {
      inject_config.dds = c.dds;
      inject_config.domain = c.domain;
      inject_config.dds_config = c.dds_config;
      inject_config.name = c.name;
      inject_config.timeout_s = c.timeout_s > 0 ? c.timeout_s : 1e9;
      return formsim::probe::run_inject(inject_config);
    }
    if (publish->parsed()) {
      return with_type(c.type, [&](auto tag) { return run_publish<typename decltype(tag)::type>(c); });
    }
    return with_type(c.type, [&](auto tag) { return run_receive<typename decltype(tag)::type>(c); });
  } catch (const std::exception& e) {
    std::cerr << "formsim-probe: " << e.what() << "\n";
    return 1;
  }
}
