// Input journals (sim/journal.hpp): the codecs carry every field bit for bit, a torn tail (a
// process killed mid-write) is cut off, and — the property restarts rest on — a vehicle and a
// coordinator killed mid-run and rebuilt from their journals give the telemetry of the
// uninterrupted in-process run, byte for byte (no row lost, none duplicated).
#include "sim/journal.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "sim/runner.hpp"
#include "sim/summary.hpp"

namespace formsim::sim {
namespace {

namespace fs = std::filesystem;

const char* kFormation = R"(
duration_s = 12
[coordinator]
strategy = "converse"
[[vehicle]]
id = 1
[vehicle.estimator]
observations = ["sun", "earth"]
[[vehicle]]
id = 2
q_body_eci = [0.6923, 0.2217, -0.6740, 0.1320]
formation_offset_m = [100, 0, 0]
[vehicle.sensors]
sun = { enabled = false }
horizon = { enabled = false }
star_tracker = { enabled = false }
gps = { enabled = false }
[vehicle.estimator]
attitude = "relative"
[[vehicle]]
id = 3
q_body_eci = [-0.3145, 0.0666, 0.6496, 0.6890]
formation_offset_m = [40, 90, -30]
)";

fs::path test_dir(const std::string& name) {
  const fs::path p = fs::path(testing::TempDir()) / ("formsim-journal-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p / "telemetry");
  fs::create_directories(p / "journal");
  return p;
}

std::vector<std::uint8_t> bytes_of(const VehicleTickInput& in) {
  ByteWriter w;
  encode(w, in);
  return w.bytes();
}

TEST(Journal, VehicleInputRoundTripsBitForBit) {
  VehicleTickInput in;
  in.tick = 123456789012LL;
  in.beacons = {BeaconEmission{7, 2, {1e7, -0.0, std::numeric_limits<double>::denorm_min()}}, BeaconEmission{7, 3, {1, 2, 3}}};
  in.has_command = true;
  in.command.tick = 6;
  in.command.vehicle_id = 1;
  in.command.kind = 2;
  in.command.q_body_ref = {0.1, -0.2, 0.3, std::sqrt(1 - 0.14)};
  in.command.w_body_ref_rad_s = {1e-300, 2, 3};
  in.command.reference_vehicle_id = 3;
  in.command.supplied_attitude_valid = true;
  in.command.estimator_change = true;
  in.command.estimator = 2;
  in.command.stale = true;
  in.command.strategy = "converse";
  const std::vector<std::uint8_t> b = bytes_of(in);
  ByteReader r(b);
  VehicleTickInput out;
  decode(r, out);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(bytes_of(out), b);  // every field, also -0.0 and the denormal, bit for bit
  EXPECT_EQ(out.command.strategy, "converse");
  EXPECT_EQ(std::signbit(out.beacons[0].r_eci_m[1]), true);
}

TEST(Journal, CoordinatorRecordRoundTrips) {
  CoordinatorRecord rec;
  rec.input.tick = 41;
  VehicleReportValue v;
  v.tick = 41;
  v.vehicle_id = 2;
  v.wheel_speed_rad_s = {1.5, -2.5, 3.25};
  v.los.resize(2);
  v.los[1].los_covariance_body[8] = 1e-12;
  rec.input.reports = {v};
  rec.input.lost = {3};
  rec.beacons = {BeaconEmission{42, 2, {4, 5, 6}}};
  rec.losses = {LossNote{3, "silent for 2.1 s", 2.1, 100.5, 102.6}};
  ByteWriter w;
  encode(w, rec);
  ByteReader r(w.bytes());
  CoordinatorRecord out;
  decode(r, out);
  ByteWriter again;
  encode(again, out);
  EXPECT_EQ(again.bytes(), w.bytes());
  EXPECT_EQ(out.losses.at(0).reason, "silent for 2.1 s");
}

TEST(Journal, TornTailIsCutOffAndAppendingGoesOn) {
  const std::string path = (test_dir("torn") / "journal" / "j.bin").string();
  {
    JournalWriter j = JournalWriter::create(path, JournalKind::kVehicle, {9, 8, 7});
    for (std::uint8_t i = 0; i < 3; ++i) j.append({i, i, i});
  }
  {  // a kill in the middle of the fourth record: its length and half its payload reached the file
    std::ofstream f(path, std::ios::binary | std::ios::app);
    f.write("\x05\x00\x00\x00\x01\x02", 6);
  }
  JournalContents c = read_journal(path);
  EXPECT_EQ(c.kind, JournalKind::kVehicle);
  EXPECT_EQ(c.header, (std::vector<std::uint8_t>{9, 8, 7}));
  ASSERT_EQ(c.records.size(), 3U);
  EXPECT_EQ(c.records[2], (std::vector<std::uint8_t>{2, 2, 2}));
  EXPECT_TRUE(c.torn_tail);
  {
    JournalWriter j = JournalWriter::append_to(path, c.valid_size);
    j.append({4});
  }
  c = read_journal(path);
  ASSERT_EQ(c.records.size(), 4U);
  EXPECT_EQ(c.records[3], (std::vector<std::uint8_t>{4}));
  EXPECT_FALSE(c.torn_tail);
  EXPECT_THROW(read_journal(path + ".missing"), std::runtime_error);
}

TEST(Journal, OneLockHolderAtATime) {
  const std::string path = lock_path((test_dir("lock") / "journal" / "j.bin").string());
  {
    std::optional<JournalLock> first = JournalLock::try_acquire(path);
    ASSERT_TRUE(first.has_value());
    EXPECT_FALSE(JournalLock::try_acquire(path).has_value());  // flock: per open file, also within a process
  }
  EXPECT_TRUE(JournalLock::try_acquire(path).has_value());  // released with its holder
}

// The in-process lockstep of sim/runner.cpp, with vehicle 2 and the coordinator journalling their
// inputs; at `crash_tick` both are destroyed with half their telemetry file gone (a kill loses
// what was buffered) and rebuilt from their journals, then the run goes on.
void run_with_crash(const Scenario& sc, const fs::path& out, std::int64_t crash_tick) {
  const std::string dir = out.string();
  std::vector<std::optional<VehicleNode>> v(sc.vehicles.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i].emplace(sc, sc.vehicles[i].id, vehicle_telemetry_path(dir, sc.vehicles[i].id));
  std::optional<CoordinatorNode> co(std::in_place, sc, coordinator_telemetry_path(dir));
  const std::size_t victim = 1;  // vehicle 2
  const JournalIdentity me{0x1234, 99, "vehicle-2", {1, 2}};
  std::optional<JournalWriter> vj(JournalWriter::create(vehicle_journal_path(dir, 2), JournalKind::kVehicle, encode(me)));
  std::optional<JournalWriter> cj(JournalWriter::create(coordinator_journal_path(dir), JournalKind::kCoordinator, {}));
  std::vector<BeaconEmission> beacons;
  for (auto& n : v) beacons.push_back(n->initial_beacon());
  CoordinatorTickOutput commands;
  bool have_commands = false;
  for (std::int64_t k = 0; k < sc.ticks(); ++k) {
    if (k == crash_tick) {
      v[victim].reset();
      co.reset();
      vj.reset();
      cj.reset();
      for (const std::string& f : {vehicle_telemetry_path(dir, 2), coordinator_telemetry_path(dir)}) fs::resize_file(f, fs::file_size(f) / 2);
      v[victim].emplace(sc, 2, vehicle_telemetry_path(dir, 2));
      JournalContents c = read_journal(vehicle_journal_path(dir, 2));
      const JournalIdentity back = decode_identity(c.header);
      EXPECT_EQ(back.instance_nonce, me.instance_nonce);
      EXPECT_EQ(back.participant, me.participant);
      EXPECT_EQ(back.extra, me.extra);
      EXPECT_EQ(replay(*v[victim], c).last_tick, k - 1);
      vj.emplace(JournalWriter::append_to(vehicle_journal_path(dir, 2), c.valid_size));
      co.emplace(sc, coordinator_telemetry_path(dir));
      c = read_journal(coordinator_journal_path(dir));
      for (const auto& rec : c.records) {
        ByteReader r(rec);
        CoordinatorRecord cr;
        decode(r, cr);
        co->tick(cr.input.tick, cr.input);
      }
      cj.emplace(JournalWriter::append_to(coordinator_journal_path(dir), c.valid_size));
    }
    std::vector<VehicleTickOutput> outs(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      VehicleTickInput in;
      in.tick = k;
      for (std::size_t j = 0; j < v.size(); ++j)
        if (j != i) in.beacons.push_back(beacons[j]);
      for (const VehicleCommandValue& c : commands.commands)
        if (have_commands && c.vehicle_id == sc.vehicles[i].id) {
          in.command = c;
          in.has_command = true;
        }
      if (i == victim) vj->append(bytes_of(in));  // journalled before the tick's output leaves
      outs[i] = v[i]->tick(k, in);
    }
    CoordinatorRecord rec;
    rec.input.tick = k;
    for (const VehicleTickOutput& o : outs) rec.input.reports.push_back(o.report);
    ByteWriter w;
    encode(w, rec);
    cj->append(w.bytes());
    commands = co->tick(k, rec.input);
    have_commands = true;
    for (std::size_t i = 0; i < v.size(); ++i) beacons[i] = outs[i].beacon;
  }
  for (auto& n : v) n->finish();
  co->finish();
}

TEST(Journal, KilledVehicleAndCoordinatorResumeToTheUninterruptedTelemetry) {
  const Scenario sc = parse_scenario(kFormation, "journal.toml");
  const fs::path ref = test_dir("reference");
  run_inprocess(sc, ref.string());
  const std::string expected = telemetry_sha256(ref.string(), sc);
  for (std::int64_t crash : {std::int64_t{1}, sc.ticks() / 2, sc.ticks() - 1}) {
    const fs::path out = test_dir("crash-" + std::to_string(crash));
    run_with_crash(sc, out, crash);
    EXPECT_EQ(telemetry_sha256(out.string(), sc), expected) << "crash at tick " << crash;
  }
}

}  // namespace
}  // namespace formsim::sim
