#include "sim/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace formsim::sim {

namespace {
constexpr char kMagic[4] = {'F', 'S', 'J', '1'};
constexpr std::uint32_t kMaxRecordBytes = 1u << 24;  // far above any tick's input (32 reports × 31 LOS, ≈ 140 KB)

std::uint32_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 16777619u;
  return h;
}

std::string sys_error(const std::string& path, const char* what) {
  return path + ": cannot " + what + " the journal (" + std::strerror(errno) + ")";
}
}  // namespace

// ---- bytes ----

void ByteWriter::u32(std::uint32_t x) {
  for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}
void ByteWriter::u64(std::uint64_t x) {
  for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}
void ByteWriter::f64(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  u64(b);
}
void ByteWriter::str(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size()));
  bytes_.insert(bytes_.end(), s.begin(), s.end());
}

void ByteReader::need(std::size_t n) const {
  if (static_cast<std::size_t>(end_ - p_) < n) throw std::runtime_error("journal record ends early");
}
std::uint8_t ByteReader::u8() {
  need(1);
  return *p_++;
}
std::uint32_t ByteReader::u32() {
  need(4);
  std::uint32_t x = 0;
  for (int i = 0; i < 4; ++i) x |= static_cast<std::uint32_t>(*p_++) << (8 * i);
  return x;
}
std::uint64_t ByteReader::u64() {
  need(8);
  std::uint64_t x = 0;
  for (int i = 0; i < 8; ++i) x |= static_cast<std::uint64_t>(*p_++) << (8 * i);
  return x;
}
double ByteReader::f64() {
  const std::uint64_t b = u64();
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}
std::string ByteReader::str() {
  const std::uint32_t n = count(kMaxRecordBytes);
  need(n);
  std::string s(reinterpret_cast<const char*>(p_), n);
  p_ += n;
  return s;
}
std::uint32_t ByteReader::count(std::uint32_t max) {
  const std::uint32_t n = u32();
  if (n > max) throw std::runtime_error("journal record has a count of " + std::to_string(n) + " (at most " + std::to_string(max) + ")");
  return n;
}

// ---- codecs ----

void encode(ByteWriter& w, const BeaconEmission& b) {
  w.i64(b.tick);
  w.u32(b.vehicle_id);
  w.f64s(b.r_eci_m);
}
void decode(ByteReader& r, BeaconEmission& b) {
  b.tick = r.i64();
  b.vehicle_id = r.u32();
  r.f64s(b.r_eci_m);
}

namespace {
void encode(ByteWriter& w, const VehicleCommandValue& c) {
  w.i64(c.tick);
  w.u32(c.vehicle_id);
  w.i32(c.kind);
  w.i32(c.frame);
  w.f64s(c.q_body_ref);
  w.boolean(c.target_valid);
  w.f64s(c.w_body_ref_rad_s);
  w.u32(c.reference_vehicle_id);
  w.i32(c.relative_source);
  w.f64s(c.q_body_chief_measured);
  w.i32(c.attitude_source);
  w.f64s(c.q_body_eci_used);
  w.boolean(c.supplied_attitude_valid);
  w.f64s(c.q_supplied_body_eci);
  w.boolean(c.wheel_reset);
  w.boolean(c.estimator_change);
  w.i32(c.estimator);
  w.boolean(c.stale);
  w.str(c.strategy);
}
void decode(ByteReader& r, VehicleCommandValue& c) {
  c.tick = r.i64();
  c.vehicle_id = r.u32();
  c.kind = r.i32();
  c.frame = r.i32();
  r.f64s(c.q_body_ref);
  c.target_valid = r.boolean();
  r.f64s(c.w_body_ref_rad_s);
  c.reference_vehicle_id = r.u32();
  c.relative_source = r.i32();
  r.f64s(c.q_body_chief_measured);
  c.attitude_source = r.i32();
  r.f64s(c.q_body_eci_used);
  c.supplied_attitude_valid = r.boolean();
  r.f64s(c.q_supplied_body_eci);
  c.wheel_reset = r.boolean();
  c.estimator_change = r.boolean();
  c.estimator = r.i32();
  c.stale = r.boolean();
  c.strategy = r.str();
}
void encode(ByteWriter& w, const LosValue& l) {
  w.u32(l.observer_id);
  w.u32(l.target_id);
  w.f64(l.alpha_focal);
  w.f64(l.beta_focal);
  w.f64s(l.los_observer_body);
  w.f64s(l.los_covariance_body);
}
void decode(ByteReader& r, LosValue& l) {
  l.observer_id = r.u32();
  l.target_id = r.u32();
  l.alpha_focal = r.f64();
  l.beta_focal = r.f64();
  r.f64s(l.los_observer_body);
  r.f64s(l.los_covariance_body);
}
}  // namespace

void encode(ByteWriter& w, const VehicleTickInput& in) {
  w.i64(in.tick);
  w.u32(static_cast<std::uint32_t>(in.beacons.size()));
  for (const BeaconEmission& b : in.beacons) encode(w, b);
  w.boolean(in.has_command);
  encode(w, in.command);
}
void decode(ByteReader& r, VehicleTickInput& in) {
  in.tick = r.i64();
  in.beacons.resize(r.count(kMaxFormationSize));
  for (BeaconEmission& b : in.beacons) decode(r, b);
  in.has_command = r.boolean();
  decode(r, in.command);
}

void encode(ByteWriter& w, const VehicleReportValue& v) {
  w.i64(v.tick);
  w.u32(v.vehicle_id);
  w.boolean(v.has_inertial_attitude);
  w.f64s(v.q_body_eci);
  w.f64s(v.w_body_rad_s);
  w.u32(static_cast<std::uint32_t>(v.wheel_speed_rad_s.size()));
  for (double x : v.wheel_speed_rad_s) w.f64(x);
  w.u32(v.health_flags);
  w.i32(v.active_estimator);
  w.u32(static_cast<std::uint32_t>(v.los.size()));
  for (const LosValue& l : v.los) encode(w, l);
}
void decode(ByteReader& r, VehicleReportValue& v) {
  v.tick = r.i64();
  v.vehicle_id = r.u32();
  v.has_inertial_attitude = r.boolean();
  r.f64s(v.q_body_eci);
  r.f64s(v.w_body_rad_s);
  v.wheel_speed_rad_s.resize(r.count(kMaxWheelsOnWire));
  for (double& x : v.wheel_speed_rad_s) x = r.f64();
  v.health_flags = r.u32();
  v.active_estimator = r.i32();
  v.los.resize(r.count(kMaxLosPerReport));
  for (LosValue& l : v.los) decode(r, l);
}

void encode(ByteWriter& w, const CoordinatorTickInput& in) {
  w.i64(in.tick);
  w.u32(static_cast<std::uint32_t>(in.reports.size()));
  for (const VehicleReportValue& v : in.reports) encode(w, v);
  w.u32(static_cast<std::uint32_t>(in.lost.size()));
  for (std::uint32_t id : in.lost) w.u32(id);
  w.u32(static_cast<std::uint32_t>(in.estimator_requests.size()));
  for (const EstimatorRequestValue& e : in.estimator_requests) {
    w.u32(e.vehicle_id);
    w.i32(e.estimator);
  }
}
void decode(ByteReader& r, CoordinatorTickInput& in) {
  in.tick = r.i64();
  in.reports.resize(r.count(kMaxFormationSize));
  for (VehicleReportValue& v : in.reports) decode(r, v);
  in.lost.resize(r.count(kMaxFormationSize));
  for (std::uint32_t& id : in.lost) id = r.u32();
  in.estimator_requests.resize(r.count(kMaxFormationSize));
  for (EstimatorRequestValue& e : in.estimator_requests) {
    e.vehicle_id = r.u32();
    e.estimator = r.i32();
  }
}

void encode(ByteWriter& w, const CoordinatorRecord& rec) { encode_record(w, rec.input, rec.beacons, rec.losses); }

void encode_record(ByteWriter& w, const CoordinatorTickInput& input, const std::vector<BeaconEmission>& beacons,
                   const std::vector<LossNote>& losses) {
  encode(w, input);
  w.u32(static_cast<std::uint32_t>(beacons.size()));
  for (const BeaconEmission& b : beacons) encode(w, b);
  w.u32(static_cast<std::uint32_t>(losses.size()));
  for (const LossNote& l : losses) {
    w.u32(l.vehicle_id);
    w.str(l.reason);
    w.f64(l.silent_s);
    w.f64(l.last_heard_wall_s);
    w.f64(l.declared_wall_s);
  }
}
void decode(ByteReader& r, CoordinatorRecord& rec) {
  decode(r, rec.input);
  rec.beacons.resize(r.count(kMaxFormationSize));
  for (BeaconEmission& b : rec.beacons) decode(r, b);
  rec.losses.resize(r.count(kMaxFormationSize));
  for (LossNote& l : rec.losses) {
    l.vehicle_id = r.u32();
    l.reason = r.str();
    l.silent_s = r.f64();
    l.last_heard_wall_s = r.f64();
    l.declared_wall_s = r.f64();
  }
}

// ---- files ----

JournalWriter JournalWriter::create(const std::string& path, JournalKind kind, const std::vector<std::uint8_t>& header) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(sys_error(path, "create"));
  JournalWriter j(fd, path);
  ByteWriter w;
  for (char c : kMagic) w.u8(static_cast<std::uint8_t>(c));
  w.u32(static_cast<std::uint32_t>(kind));
  w.u32(static_cast<std::uint32_t>(header.size()));
  std::vector<std::uint8_t> b = w.bytes();
  b.insert(b.end(), header.begin(), header.end());
  j.write_all(b);
  return j;
}

JournalWriter JournalWriter::append_to(const std::string& path, std::uint64_t valid_size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(sys_error(path, "open"));
  JournalWriter j(fd, path);
  if (::ftruncate(fd, static_cast<off_t>(valid_size)) != 0 || ::lseek(fd, 0, SEEK_END) < 0)
    throw std::runtime_error(sys_error(path, "cut the torn tail of"));
  return j;
}

JournalWriter::JournalWriter(JournalWriter&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) { o.fd_ = -1; }
JournalWriter& JournalWriter::operator=(JournalWriter&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    o.fd_ = -1;
  }
  return *this;
}
JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::append(const std::vector<std::uint8_t>& payload) {
  // One writev(2): length, payload, checksum; no copy of the payload.
  std::uint8_t head[4];
  std::uint8_t tail[4];
  const std::uint32_t n = static_cast<std::uint32_t>(payload.size());
  const std::uint32_t sum = fnv1a(payload.data(), payload.size());
  for (int i = 0; i < 4; ++i) {
    head[i] = static_cast<std::uint8_t>(n >> (8 * i));
    tail[i] = static_cast<std::uint8_t>(sum >> (8 * i));
  }
  iovec v[3] = {{head, 4}, {const_cast<std::uint8_t*>(payload.data()), payload.size()}, {tail, 4}};
  const std::size_t total = payload.size() + 8;
  ssize_t done = ::writev(fd_, v, 3);
  while (done < 0 && errno == EINTR) done = ::writev(fd_, v, 3);
  if (done < 0) throw std::runtime_error(sys_error(path_, "write"));
  if (static_cast<std::size_t>(done) < total) {  // a short write (disk full, a signal): finish it, or fail
    std::vector<std::uint8_t> b(head, head + 4);
    b.insert(b.end(), payload.begin(), payload.end());
    b.insert(b.end(), tail, tail + 4);
    b.erase(b.begin(), b.begin() + done);
    write_all(b);
  }
}

void JournalWriter::write_all(const std::vector<std::uint8_t>& b) {
  std::size_t done = 0;
  while (done < b.size()) {
    const ssize_t n = ::write(fd_, b.data() + done, b.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(sys_error(path_, "write"));
    done += static_cast<std::size_t>(n);
  }
}

std::optional<JournalLock> JournalLock::try_acquire(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return std::nullopt;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  return JournalLock(fd);
}

JournalLock& JournalLock::operator=(JournalLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

JournalLock::~JournalLock() {
  if (fd_ >= 0) ::close(fd_);
}

JournalContents read_journal(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": no journal to resume from");
  const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < 12 || std::memcmp(b.data(), kMagic, 4) != 0) throw std::runtime_error(path + ": not a formsim journal");
  JournalContents j;
  ByteReader head(b.data() + 4, 8);
  j.kind = static_cast<JournalKind>(head.u32());
  const std::uint32_t header_size = head.u32();
  if (b.size() < 12 + static_cast<std::size_t>(header_size)) throw std::runtime_error(path + ": journal header cut short");
  j.header.assign(b.begin() + 12, b.begin() + 12 + header_size);
  std::size_t p = 12 + header_size;
  j.valid_size = p;
  while (p + 4 <= b.size()) {
    ByteReader len(b.data() + p, 4);
    const std::uint32_t n = len.u32();
    if (n > kMaxRecordBytes || p + 8 + n > b.size()) break;
    ByteReader sum(b.data() + p + 4 + n, 4);
    if (sum.u32() != fnv1a(b.data() + p + 4, n)) break;
    j.records.emplace_back(b.begin() + static_cast<std::ptrdiff_t>(p + 4), b.begin() + static_cast<std::ptrdiff_t>(p + 4 + n));
    p += 8 + n;
    j.valid_size = p;
  }
  j.torn_tail = j.valid_size != b.size();
  return j;
}

std::vector<std::uint8_t> encode(const JournalIdentity& id) {
  ByteWriter w;
  w.u64(id.instance_nonce);
  w.u64(id.scenario_digest);
  w.str(id.participant);
  w.u32(static_cast<std::uint32_t>(id.extra.size()));
  for (std::uint8_t b : id.extra) w.u8(b);
  return w.bytes();
}

JournalIdentity decode_identity(const std::vector<std::uint8_t>& header) {
  ByteReader r(header);
  JournalIdentity id;
  id.instance_nonce = r.u64();
  id.scenario_digest = r.u64();
  id.participant = r.str();
  id.extra.resize(r.count(kMaxRecordBytes));
  for (std::uint8_t& b : id.extra) b = r.u8();
  return id;
}

VehicleReplay replay(VehicleNode& node, const JournalContents& journal) {
  VehicleReplay out;
  VehicleTickInput in;
  for (const std::vector<std::uint8_t>& rec : journal.records) {
    ByteReader r(rec);
    decode(r, in);
    out.last_output = node.tick(in.tick, in);
    out.last_tick = in.tick;
  }
  return out;
}

std::string vehicle_journal_path(const std::string& out_dir, VehicleId id) {
  return (std::filesystem::path(out_dir) / "journal" / ("vehicle-" + std::to_string(id) + ".bin")).string();
}
std::string lock_path(const std::string& journal_path) { return journal_path + ".lock"; }
std::string coordinator_journal_path(const std::string& out_dir) {
  return (std::filesystem::path(out_dir) / "journal" / "coordinator.bin").string();
}

}  // namespace formsim::sim
