// formsim-bench-messaging: round-trip latency of the messaging layer between two processes, the
// lockstep pattern of the formation: a "vehicle" (ping) publishes its VehicleState for tick k and
// waits for the "coordinator" (pong) to answer with the GroupTargets of tick k.
//
//   formsim-bench-messaging pong --dds cyclonedds --domain 60 &
//   formsim-bench-messaging ping --dds fastdds    --domain 60 --count 20000
//
// ping prints one JSON line: round trips, median/p90/p99/max in microseconds, timeouts.
// scripts/bench-messaging runs all four pairings and Cyclone's ddsperf for comparison.
//
// Both sides use the layer exactly as the processes will: validated typed readers, waiting on the
// reader's condition variable (no polling), samples reused (no allocation per round trip).

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/messaging/raw.hpp"
#include "formsim/version.hpp"
#include "messaging/participant.hpp"
#include "messaging/testing/samples.hpp"

namespace {

namespace m = formsim::messaging;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Config {
  std::string dds = "cyclonedds";
  int domain = 60;
  std::string dds_config;
  std::uint64_t count = 20000;
  std::uint64_t warmup = 1000;
  double timeout_s = 60;
  bool raw = false;
};

constexpr std::int64_t kStopTick = -1;  // ping -> pong: finish

m::Participant make_participant(const Config& c, const std::string& name) {
  m::ParticipantOptions o;
  o.name = name;
  o.config_dir = c.dds_config;
  return m::Participant::create(*m::parse_vendor(c.dds), c.domain, o);
}

// Prints the JSON summary line; non-zero if a measured round trip timed out.
int report(const Config& c, std::vector<std::int64_t>& rtt_ns, std::uint64_t timeouts, std::uint64_t warmup_timeouts,
           double seconds) {
  std::sort(rtt_ns.begin(), rtt_ns.end());
  auto pct = [&](double q) {
    if (rtt_ns.empty()) {
      return 0.0;
    }
    const auto i = std::min(rtt_ns.size() - 1, static_cast<std::size_t>(q * static_cast<double>(rtt_ns.size())));
    return static_cast<double>(rtt_ns[i]) / 1000.0;
  };
  std::printf(
      "{\"dds\":\"%s\",\"path\":\"%s\",\"round_trips\":%zu,\"timeouts\":%llu,\"warmup_timeouts\":%llu,"
      "\"median_us\":%.1f,\"p90_us\":%.1f,\"p99_us\":%.1f,\"max_us\":%.1f,\"round_trips_per_s\":%.0f}\n",
      c.dds.c_str(), c.raw ? "raw" : "layer", rtt_ns.size(), static_cast<unsigned long long>(timeouts),
      static_cast<unsigned long long>(warmup_timeouts), pct(0.5), pct(0.9), pct(0.99), pct(1.0),
      seconds > 0 ? static_cast<double>(rtt_ns.size()) / seconds : 0.0);
  return timeouts == 0 ? 0 : 1;
}

formsim::bench::RawConfig raw_config(const Config& c) {
  formsim::bench::RawConfig r;
  r.vendor = *m::parse_vendor(c.dds);
  r.domain = c.domain;
  r.dds_config = c.dds_config;
  r.count = c.count;
  r.warmup = c.warmup;
  r.timeout_s = c.timeout_s;
  return r;
}

int run_raw_ping(const Config& c) {
  const auto start = Clock::now();
  formsim::bench::RawResult r = formsim::bench::raw_ping(raw_config(c));
  return report(c, r.rtt_ns, r.timeouts, 0, std::chrono::duration<double>(Clock::now() - start).count());
}

int run_pong(const Config& c) {
  m::Participant p = make_participant(c, "bench-pong");
  m::Reader<m::VehicleState> states = p.make_reader<m::VehicleState>();
  m::Writer<m::GroupTargets> targets = p.make_writer<m::GroupTargets>();
  m::GroupTargets reply = m::testing::make_sample<m::GroupTargets>(0, "bench-vehicle", "bench-pong");
  std::vector<m::VehicleState> got;
  got.reserve(64);
  auto idle_deadline = Clock::now() + std::chrono::duration<double>(c.timeout_s);
  for (;;) {
    if (Clock::now() > idle_deadline) {
      std::cerr << "formsim-bench-messaging pong: no ping for " << c.timeout_s << " s, exiting\n";
      return 1;
    }
    if (!states.wait(1s)) {
      continue;
    }
    got.clear();
    states.take(got);
    for (const m::VehicleState& s : got) {
      if (s.header.tick == kStopTick) {
        return 0;
      }
      reply.header.tick = s.header.tick;
      targets.write(reply);
    }
    idle_deadline = Clock::now() + std::chrono::duration<double>(c.timeout_s);
  }
}

int run_ping(const Config& c) {
  m::Participant p = make_participant(c, "bench-ping");
  m::Writer<m::VehicleState> states = p.make_writer<m::VehicleState>();
  m::Reader<m::GroupTargets> targets = p.make_reader<m::GroupTargets>();
  const auto match_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(c.timeout_s));
  if (!states.wait_for_readers(1, match_timeout) || !targets.wait_for_writers(1, match_timeout)) {
    std::cerr << "formsim-bench-messaging ping: no pong matched on domain " << c.domain << "\n";
    return 1;
  }
  m::VehicleState state = m::testing::make_sample<m::VehicleState>(4, "bench-vehicle", "bench-ping");
  std::vector<m::GroupTargets> got;
  got.reserve(64);
  std::vector<std::int64_t> rtt_ns;
  rtt_ns.reserve(c.count);
  std::uint64_t timeouts = 0;
  std::int64_t tick = 0;

  // One round trip: write tick k, wait for the target of tick k. Warm-up round trips are repeated
  // until they come back (the first samples after a match may be lost, docs/REFERENCES.md).
  auto round_trip = [&](bool measure) {
    for (;;) {
      state.header.tick = tick;
      got.clear();
      const auto t0 = Clock::now();
      states.write(state);
      if (targets.take_until_tick(got, tick, measure ? 1s : 200ms)) {
        const auto t1 = Clock::now();
        if (measure) {
          rtt_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
        }
        ++tick;
        return;
      }
      ++timeouts;
      ++tick;  // a late answer for the old tick is then simply ignored
      if (measure) {
        return;
      }
    }
  };
  for (std::uint64_t i = 0; i < c.warmup; ++i) {
    round_trip(false);
  }
  const std::uint64_t warmup_timeouts = timeouts;
  timeouts = 0;
  const auto start = Clock::now();
  for (std::uint64_t i = 0; i < c.count; ++i) {
    round_trip(true);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  state.header.tick = kStopTick;
  states.write(state);
  states.wait_for_acknowledgments(2s);

  return report(c, rtt_ns, timeouts, warmup_timeouts, seconds);
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  CLI::App app{"formsim-bench-messaging: round-trip latency of the messaging layer between two processes "
               "(VehicleState out, GroupTargets back). Start `pong` first or second, then `ping`."};
  app.set_version_flag("--version", std::string("formsim-bench-messaging ") + formsim::kVersion);
  app.require_subcommand(1);
  app.fallthrough();
  app.add_option("--dds", c.dds, "DDS vendor of this process")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}))
      ->capture_default_str();
  app.add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--dds-config", c.dds_config, "Folder with fastdds.xml and cyclonedds.xml")->check(CLI::ExistingDirectory);
  app.add_flag("--raw", c.raw, "Use the vendor API directly (same types and QoS): the vendor's own round trip");
  app.add_option("--timeout", c.timeout_s, "Seconds to wait for the peer")->check(CLI::PositiveNumber)->capture_default_str();
  CLI::App* ping = app.add_subcommand("ping", "Measure round trips and print a JSON summary line");
  ping->add_option("--count", c.count, "Measured round trips")->check(CLI::PositiveNumber)->capture_default_str();
  ping->add_option("--warmup", c.warmup, "Round trips before measuring")->capture_default_str();
  app.add_subcommand("pong", "Answer every VehicleState with the GroupTargets of the same tick");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "formsim-bench-messaging: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    if (c.raw) {
      if (ping->parsed()) {
        return run_raw_ping(c);
      }
      formsim::bench::raw_pong(raw_config(c));
      return 0;
    }
    return ping->parsed() ? run_ping(c) : run_pong(c);
  } catch (const std::exception& e) {
    std::cerr << "formsim-bench-messaging: " << e.what() << "\n";
    return 1;
  }
}
