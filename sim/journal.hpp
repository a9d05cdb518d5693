#pragma once
// Input journals: what makes a formation process restartable (docs/LOCKSTEP.md "Faults").
//
// A node is a deterministic function of its inputs (VehicleNode::tick, CoordinatorNode::tick), so
// its complete state at tick k — plant, sensors' random streams, estimator, controller,
// supervisor, the telemetry rows written so far — is reproduced exactly by re-running a fresh
// node on the inputs of ticks 0..k. A process therefore appends each tick's input to a journal
// *before* it publishes that tick's output; a restarted process replays the journal (rewriting its
// telemetry file row for row: the same bytes) and goes on live from the tick after the last
// complete record. Replay costs the model time only (≈ 20 µs per vehicle tick), far below the
// DDS work it replaces.
//
// File format (little-endian as written by this host; a journal is read back by the same build):
//   magic "FSJ1", u32 kind, u32 header length, header bytes,
//   then records: u32 length, payload, u32 FNV-1a of the payload.
// Each record leaves in one write(2), so a process killed with SIGKILL loses at most the record it
// was writing: the reader stops at the first incomplete or corrupt record (a torn tail).
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "sim/node.hpp"

namespace formsim::sim {

// Bytes in, bytes out: fixed-width integers and IEEE 754 doubles bit for bit.
class ByteWriter {
 public:
  void u8(std::uint8_t x) { bytes_.push_back(x); }
  void u32(std::uint32_t x);
  void u64(std::uint64_t x);
  void i32(std::int32_t x) { u32(static_cast<std::uint32_t>(x)); }
  void i64(std::int64_t x) { u64(static_cast<std::uint64_t>(x)); }
  void f64(double x);
  void boolean(bool x) { u8(x ? 1 : 0); }
  void str(const std::string& s);
  template <std::size_t N>
  void f64s(const std::array<double, N>& a) {
    for (double x : a) f64(x);
  }
  const std::vector<std::uint8_t>& bytes() const noexcept { return bytes_; }
  void clear() noexcept { bytes_.clear(); }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Reads what ByteWriter wrote; throws std::runtime_error on reading past the end.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  explicit ByteReader(const std::vector<std::uint8_t>& b) : ByteReader(b.data(), b.size()) {}
  std::uint8_t u8();
  std::uint32_t u32();
  std::uint64_t u64();
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64();
  bool boolean() { return u8() != 0; }
  std::string str();
  template <std::size_t N>
  void f64s(std::array<double, N>& a) {
    for (double& x : a) x = f64();
  }
  // Reads a count that must not exceed `max` (a corrupt count must not allocate gigabytes).
  std::uint32_t count(std::uint32_t max);
  bool done() const noexcept { return p_ == end_; }

 private:
  void need(std::size_t n) const;
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

// The codecs of the tick inputs (every field, in declaration order).
void encode(ByteWriter& w, const VehicleTickInput& in);
void decode(ByteReader& r, VehicleTickInput& in);
void encode(ByteWriter& w, const BeaconEmission& b);
void decode(ByteReader& r, BeaconEmission& b);
void encode(ByteWriter& w, const VehicleReportValue& v);
void decode(ByteReader& r, VehicleReportValue& v);
void encode(ByteWriter& w, const CoordinatorTickInput& in);
void decode(ByteReader& r, CoordinatorTickInput& in);

// A coordinator's record of tick k: the node's input, the beacons of k+1 it relays (GroupTargets
// of k) and how each loss of tick k was decided (for its stats; the node sees only the ids).
struct LossNote {
  std::uint32_t vehicle_id = 0;
  std::string reason;
  double silent_s = 0.0;
  double last_heard_wall_s = 0.0;
  double declared_wall_s = 0.0;
};
struct CoordinatorRecord {
  CoordinatorTickInput input;
  std::vector<BeaconEmission> beacons;  // of tick k+1, the active vehicles', ascending id
  std::vector<LossNote> losses;         // in input.lost order
};
void encode(ByteWriter& w, const CoordinatorRecord& rec);
// The same bytes from the parts (no copy of the input on the coordinator's hot path).
void encode_record(ByteWriter& w, const CoordinatorTickInput& input, const std::vector<BeaconEmission>& beacons,
                   const std::vector<LossNote>& losses);
void decode(ByteReader& r, CoordinatorRecord& rec);

enum class JournalKind : std::uint32_t { kVehicle = 1, kCoordinator = 2 };

// Appends records to a journal file. Throws std::runtime_error naming the file on I/O errors.
class JournalWriter {
 public:
  // Creates (truncates) `path` and writes the header.
  static JournalWriter create(const std::string& path, JournalKind kind, const std::vector<std::uint8_t>& header);
  // Opens an existing journal for appending after its last complete record (`valid_size` from
  // read_journal: a torn tail is cut off first).
  static JournalWriter append_to(const std::string& path, std::uint64_t valid_size);
  JournalWriter(JournalWriter&& o) noexcept;
  JournalWriter& operator=(JournalWriter&& o) noexcept;
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;
  ~JournalWriter();

  void append(const std::vector<std::uint8_t>& payload);  // one write(2)

 private:
  JournalWriter(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  void write_all(const std::vector<std::uint8_t>& b);
  int fd_ = -1;
  std::string path_;
};

// An exclusive lock (flock) on a journal file: held by the process that writes the journal,
// released by the kernel when that process dies, however it dies. A coordinator standby takes the
// run over only once it holds the lock, so two coordinators never drive one run (fencing), also
// when the active one is merely stalled.
class JournalLock {
 public:
  // The lock on `path` (a lock file beside the journal, created if needed: the writer takes it
  // before it creates the journal), or nullopt while another process holds it.
  static std::optional<JournalLock> try_acquire(const std::string& path);
  JournalLock(JournalLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  JournalLock& operator=(JournalLock&& o) noexcept;
  JournalLock(const JournalLock&) = delete;
  JournalLock& operator=(const JournalLock&) = delete;
  ~JournalLock();

 private:
  explicit JournalLock(int fd) : fd_(fd) {}
  int fd_;
};

struct JournalContents {
  JournalKind kind = JournalKind::kVehicle;
  std::vector<std::uint8_t> header;
  std::vector<std::vector<std::uint8_t>> records;  // every complete record, in order
  std::uint64_t valid_size = 0;                    // bytes up to the end of the last complete record
  bool torn_tail = false;                          // bytes after it (a record cut by a kill)
};

// Reads a journal; throws std::runtime_error naming the file when it is missing or not a journal.
JournalContents read_journal(const std::string& path);

// Who wrote a journal: the process instance a restart resumes (its nonce in the run's roster).
struct JournalIdentity {
  std::uint64_t instance_nonce = 0;
  std::uint64_t scenario_digest = 0;
  std::string participant;  // "vehicle-2", "coordinator"
  std::vector<std::uint8_t> extra;  // what else the process keeps (the coordinator: its run control)
};
std::vector<std::uint8_t> encode(const JournalIdentity& id);
JournalIdentity decode_identity(const std::vector<std::uint8_t>& header);

// Replays every record of a vehicle journal into a fresh `node` (its telemetry file open): the
// node then holds the state after the last journalled tick. Returns that tick (-1: none) and its
// output, which the restarted process publishes again (the coordinator may not have it).
struct VehicleReplay {
  std::int64_t last_tick = -1;
  VehicleTickOutput last_output;
};
VehicleReplay replay(VehicleNode& node, const JournalContents& journal);

// OUT/journal/vehicle-<id>.bin and OUT/journal/coordinator.bin (outside telemetry/: not hashed).
std::string vehicle_journal_path(const std::string& out_dir, VehicleId id);
std::string coordinator_journal_path(const std::string& out_dir);
std::string lock_path(const std::string& journal_path);  // <journal>.lock

}  // namespace formsim::sim
