#include "sim/summary.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "environment/constants.hpp"
#include "environment/orbit.hpp"
#include "sim/node.hpp"
#include "sim/runner.hpp"
#include "sim/telemetry.hpp"

namespace formsim::sim {

namespace {

using vehicle::Quaternion;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using environment::kRadToDeg;

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The running figures of one column, fed row by row (a summary never holds a column):
//   window: rows whose time is at or after the window start (a tick time k·Ts compared with a
//   decimal start: a relative slack of 1e-9 s keeps the tick that the file means); once a row is
//   in it, every later row is.
class Window {
 public:
  explicit Window(double start_s) : start_s_(start_s) {}
  bool add(double t) { return in_ = in_ || !(t < start_s_ - 1e-9); }

 private:
  double start_s_;
  bool in_ = false;
};

// RMS over the window (NaN propagates: a NaN row makes the RMS NaN); NaN for an empty window.
// `finite_only`: NaN rows are left out (a relative attitude not determined at that tick).
struct Rms {
  bool finite_only = false;
  double sum = 0.0;
  std::size_t n = 0;
  void add(double v) {
    if (finite_only && !std::isfinite(v)) return;
    sum += v * v;
    ++n;
  }
  double value() const { return n == 0 ? kNaN : std::sqrt(sum / static_cast<double>(n)); }
};

// First time after which |v| stays below threshold (NaN counts as above): t[j+1] for the last j
// with v[j] ≥ threshold; t[0] if never above; NaN if the last row is above (or no rows).
struct SettleTime {
  double threshold = 0.0;
  double first_t = kNaN, settled_t = kNaN;
  bool any = false, ever_above = false, last_above = false;
  void add(double t, double v) {
    if (!any) first_t = t;
    any = true;
    const bool above = !(v < threshold);  // NaN < threshold is false: above
    if (!above && last_above) settled_t = t;
    ever_above = ever_above || above;
    last_above = above;
  }
  double value() const { return !any || last_above ? kNaN : (ever_above ? settled_t : first_t); }
};

// Per other vehicle: separation at the first and last row, its range, and the largest deviation
// from the first value in percent (the "formation holds" figure); ticks without the beacon (NaN)
// are counted, not averaged over.
//
// Secular drift of a separation (the J2 drift report): an energy-matched relative orbit closes
// every period in two-body, so the change of the separation over the largest whole number n of
// orbital periods T in the run (T of the vehicle's initial osculating orbit), divided by n, is the
// drift per orbit the physics adds (J2 with `j2 = true`). d(nT) is the tick nearest nT (half a step
// off at most: millimetres at formation speeds). NaN for a run shorter than one period. Streamed:
// n is known only at the end, so the row nearest t₀ + mT is kept for every m (a handful).
struct Separation {
  std::size_t column = 0;
  double period_s = kNaN;
  double d0 = kNaN, final = kNaN, lo = kNaN, hi = kNaN, dev = 0.0;
  double t0 = kNaN, t_last = kNaN;
  std::size_t rows = 0, missing = 0;
  struct Nearest {
    double distance = kNaN, d = kNaN;
  };
  std::vector<Nearest> at_period;  // [m − 1]: the row nearest t₀ + mT (the first of equals)
  void add(double t, double x) {
    if (rows == 0) t0 = t;
    t_last = t;
    if (std::isfinite(period_s) && period_s > 0.0) near_periods(t, x);
    if (rows++ == 0) d0 = x;
    final = x;
    if (!std::isfinite(x)) {
      ++missing;
      return;
    }
    lo = std::isfinite(lo) ? std::min(lo, x) : x;
    hi = std::isfinite(hi) ? std::max(hi, x) : x;
    dev = std::max(dev, std::abs(x - d0) / d0 * 100.0);
  }
  void near_periods(double t, double x) {
    const double m = std::floor((t - t0) / period_s);  // rows next to t₀ + mT are in m − 1 … m + 1
    for (double n = std::max(1.0, m); n <= m + 1.0; n += 1.0) {
      const auto i = static_cast<std::size_t>(n) - 1;
      if (at_period.size() <= i) at_period.resize(i + 1);
      const double distance = std::abs(t - (t0 + n * period_s));
      if (!(at_period[i].distance <= distance)) at_period[i] = {distance, x};  // strictly nearer (or the first)
    }
  }
  double drift_per_orbit() const {
    if (rows == 0 || !std::isfinite(period_s) || !(period_s > 0.0)) return kNaN;
    const double orbits = std::floor((t_last - t0) / period_s);
    if (!(orbits >= 1.0)) return kNaN;
    const auto i = static_cast<std::size_t>(orbits) - 1;
    return i < at_period.size() ? (at_period[i].d - d0) / orbits : kNaN;
  }
  nlohmann::json json() const {
    nlohmann::json j;
    j["initial_m"] = number_or_null(d0);
    j["final_m"] = number_or_null(final);
    j["min_m"] = number_or_null(lo);
    j["max_m"] = number_or_null(hi);
    j["max_deviation_percent"] = number_or_null(std::isfinite(d0) ? dev : kNaN);
    j["ticks_without_beacon"] = missing;
    j["drift_m_per_orbit"] = number_or_null(drift_per_orbit());
    return j;
  }
};

Quaternion row_quaternion(const std::vector<double>& r, const std::size_t (&c)[4]) {
  return Quaternion(r[c[0]], r[c[1]], r[c[2]], r[c[3]]);
}

void quaternion_columns(const CsvReader& f, const std::string& prefix, std::size_t (&c)[4]) {
  for (int i = 0; i < 4; ++i) c[i] = f.index(prefix + std::to_string(i + 1));
}

// T of the vehicle's initial osculating orbit; NaN when it is not an elliptic orbit (no period to
// report a drift in).
double initial_period_s(const VehicleSpec& spec) {
  const vehicle::DynamicsState& x0 = spec.plant.initial_state;
  try {
    return environment::orbital_period_s(environment::elements_from_state({x0.r_eci_m, x0.v_eci_m_s}).a_m);
  } catch (const std::invalid_argument&) {
    return kNaN;
  }
}

// A vehicle with magnetorquers (opt-in): the largest wheel speed over the whole run, and for a
// B-dot law the detumble time, the first time from which the true rate stays below 0.1°/s to the
// end of the run (null if it never does), and the final rate.
class MagneticFigures {
 public:
  static constexpr double kDetumbledRateDegS = 0.1;
  MagneticFigures(const CsvReader& f, const VehicleSpec& spec)
      : bdot_(spec.controller.magnetic_law == MagneticLaw::kBdot || spec.controller.magnetic_law == MagneticLaw::kBdotGyro) {
    for (int i = 1; i <= static_cast<int>(spec.plant.dynamics.wheel_axes_body.cols()); ++i)
      wheels_.push_back(f.index("wheel_speed_rpm_" + std::to_string(i)));
    if (bdot_)
      for (const char* a : {"x", "y", "z"}) w_.push_back(f.index(std::string("w_true_") + a + "_rad_s"));
  }
  void add(double t, const std::vector<double>& row) {
    for (std::size_t c : wheels_) max_rpm_ = std::max(max_rpm_, std::abs(row[c]));
    if (!bdot_) return;
    const double wx = row[w_[0]], wy = row[w_[1]], wz = row[w_[2]];
    rate_ = std::sqrt(wx * wx + wy * wy + wz * wz) * kRadToDeg;
    if (!(rate_ < kDetumbledRateDegS)) detumbled_ = kNaN;  // the run below the threshold starts again
    else if (!std::isfinite(detumbled_)) detumbled_ = t;
  }
  void json(nlohmann::json& j) const {
    if (!wheels_.empty()) j["wheel_speed_max_rpm"] = max_rpm_;
    if (!bdot_) return;
    j["detumble_threshold_deg_s"] = kDetumbledRateDegS;
    j["detumble_time_s"] = number_or_null(detumbled_);
    j["rate_final_deg_s"] = number_or_null(rate_);
  }

 private:
  bool bdot_;
  std::vector<std::size_t> wheels_, w_;
  double max_rpm_ = 0.0, rate_ = kNaN, detumbled_ = kNaN;
};

// One vehicle's file read row by row (sim/summary.hpp lists the figures).
class VehicleFigures {
 public:
  VehicleFigures(const std::string& path, const Scenario& sc, const VehicleSpec& spec)
      : file_(path), spec_(&spec), window_(sc.steady_state_start_s) {
    t_ = file_.index("t_s");
    est_ = file_.index("att_est_error_deg");
    point_ = file_.index("pointing_error_deg");
    rate_ = file_.index("rate_est_error_deg_s");
    gyro_ = file_.index("gyro_error_deg_s");
    quaternion_columns(file_, "q_true_", q_true_);
    const double thr_deg = sc.settle_threshold_rad * kRadToDeg;
    est_settle_.threshold = point_settle_.threshold = thr_deg;
    if (spec.orbit_telemetry) {
      const double period_s = initial_period_s(spec);
      for (VehicleId o : spec.separation_to) {
        Separation sep;
        sep.column = file_.index("separation_" + std::to_string(o) + "_m");
        sep.period_s = period_s;
        separations_.push_back(sep);
      }
    }
    if (spec.plant.magnetorquers) magnetic_.emplace(file_, spec);
  }
  // Reads the next row (false at the end of the file) and adds it to the figures.
  bool next() {
    if (!file_.next(row_)) return false;
    if (file_.rows_read() == 1) first_ = row_;
    const double t = row_[t_];
    if (window_.add(t)) {
      est_rms_.add(row_[est_]);
      point_rms_.add(row_[point_]);
      rate_rms_.add(row_[rate_]);
      gyro_rms_.add(row_[gyro_]);
    }
    est_settle_.add(t, row_[est_]);
    point_settle_.add(t, row_[point_]);
    for (Separation& s : separations_) s.add(t, row_[s.column]);
    if (magnetic_) magnetic_->add(t, row_);
    return true;
  }
  // The true attitude of the row last read.
  Quaternion q_true() const { return row_quaternion(row_, q_true_); }
  std::size_t rows() const { return file_.rows_read(); }
  const std::string& source() const { return file_.source(); }
  nlohmann::json json() const;

 private:
  CsvReader file_;
  const VehicleSpec* spec_;
  Window window_;
  std::size_t t_ = 0, est_ = 0, point_ = 0, rate_ = 0, gyro_ = 0, q_true_[4] = {};
  std::vector<double> row_, first_;
  Rms est_rms_, point_rms_, rate_rms_, gyro_rms_;
  SettleTime est_settle_, point_settle_;
  std::vector<Separation> separations_;
  std::optional<MagneticFigures> magnetic_;
};

nlohmann::json VehicleFigures::json() const {
  const double last_est = rows() > 0 ? row_[est_] : kNaN;
  const double last_point = rows() > 0 ? row_[point_] : kNaN;
  nlohmann::json j;
  j["estimator"] = to_string(spec_->estimator.attitude);
  j["controller"] = to_string(spec_->controller.kind);
  j["attitude_est_error_rms_deg"] = number_or_null(est_rms_.value());
  j["attitude_est_error_final_deg"] = number_or_null(last_est);
  j["attitude_est_settle_time_s"] = number_or_null(est_settle_.value());
  j["pointing_error_rms_deg"] = number_or_null(point_rms_.value());
  j["pointing_error_final_deg"] = number_or_null(last_point);
  j["settle_time_s"] = number_or_null(point_settle_.value());
  j["rate_est_error_rms_deg_s"] = number_or_null(rate_rms_.value());
  j["gyro_error_rms_deg_s"] = number_or_null(gyro_rms_.value());
  double bias = kNaN;
  if (rows() > 0) {  // gyro-drift sign: the gyro reads ω + d; the MEKF's μ = −d
    double s = 0.0;
    for (const char* a : {"x", "y", "z"}) {
      const double d = row_[file_.index(std::string("drift_est_") + a + "_rad_s")] - row_[file_.index(std::string("drift_true_") + a + "_rad_s")];
      s += d * d;
    }
    bias = std::sqrt(s);
  }
  j["bias_est_error_final_rad_s"] = number_or_null(bias);
  const int n = static_cast<int>(spec_->plant.dynamics.wheel_axes_body.cols());
  if (n > 0 && rows() > 0) {
    double first = 0.0;
    double final_max = 0.0;
    for (int i = 1; i <= n; ++i) {
      const std::size_t c = file_.index("wheel_speed_rpm_" + std::to_string(i));
      first = std::max(first, std::abs(first_[c]));
      final_max = std::max(final_max, std::abs(row_[c]));
    }
    j["wheel_speed_max_initial_rpm"] = first;
    j["wheel_speed_max_final_rpm"] = final_max;
  }
  if (spec_->orbit_telemetry) {
    nlohmann::json sep = nlohmann::json::object();
    for (std::size_t i = 0; i < separations_.size(); ++i) sep[std::to_string(spec_->separation_to[i])] = separations_[i].json();
    j["separations"] = sep;
  }
  if (magnetic_) magnetic_->json(j);
  return j;
}

// The coordinator's columns that a formation row needs.
struct CoordinatorColumns {
  std::size_t t = 0, tick = 0, chief = 0, phase = 0;
  std::vector<std::size_t> rel_valid;                  // per pair
  std::vector<std::array<std::size_t, 4>> rel_q;       // per pair
  std::vector<std::size_t> active, target_valid, frame;  // per vehicle
  std::vector<std::array<std::size_t, 4>> cmd_q;       // per vehicle
};

CoordinatorColumns coordinator_columns(const CsvReader& c, const std::vector<PairName>& pairs, const std::vector<VehicleId>& ids) {
  CoordinatorColumns k;
  k.t = c.index("t_s");
  k.tick = c.index("tick");
  k.chief = c.index("chief");
  k.phase = c.index("phase");
  for (const PairName& p : pairs) {
    k.rel_valid.push_back(c.index("rel_" + p.name + "_valid"));
    std::size_t q[4];
    quaternion_columns(c, "rel_" + p.name + "_q", q);
    k.rel_q.push_back({q[0], q[1], q[2], q[3]});
  }
  for (VehicleId id : ids) {
    const std::string p = "cmd_" + std::to_string(id) + "_";
    k.active.push_back(c.index(p + "active"));
    k.target_valid.push_back(c.index(p + "target_valid"));
    k.frame.push_back(c.index(p + "frame"));
    std::size_t q[4];
    quaternion_columns(c, p + "q", q);
    k.cmd_q.push_back({q[0], q[1], q[2], q[3]});
  }
  return k;
}

// pairs: every pair of vehicles (the angles); rel_pairs: those the coordinator determines (its rel_
// columns, coordinator_pairs: every pair, or only the chief's with relative_pairs = "chief").
std::vector<std::string> formation_columns(const std::vector<PairName>& pairs, const std::vector<PairName>& rel_pairs,
                                           const std::vector<VehicleId>& ids) {
  std::vector<std::string> cols = {"t_s", "tick"};
  for (const PairName& p : pairs) cols.push_back("angle_" + p.name + "_deg");
  for (const PairName& p : rel_pairs) cols.push_back("relerr_" + p.name + "_deg");
  cols.emplace_back("max_pairwise_angle_deg");
  for (VehicleId id : ids) cols.push_back("target_error_" + std::to_string(id) + "_deg");
  return cols;
}

// One formation.csv row from the coordinator row `cr` and the vehicles' true attitudes q (NaN past
// the end of a lost vehicle's file).
void formation_row(const std::vector<double>& cr, const CoordinatorColumns& k, const std::vector<PairName>& pairs,
                   const std::vector<PairName>& rel_pairs, const std::vector<VehicleId>& ids, const std::vector<Quaternion>& q, std::vector<double>& row) {
  const auto index_of = [&](VehicleId id) { return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin()); };
  const auto quat = [&](const std::array<std::size_t, 4>& c) { return Quaternion(cr[c[0]], cr[c[1]], cr[c[2]], cr[c[3]]); };
  row.clear();
  row.push_back(cr[k.t]);
  row.push_back(cr[k.tick]);
  double max_angle = 0.0;
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = i + 1; j < ids.size(); ++j) max_angle = std::max(max_angle, vehicle::angle_between(q[i], q[j]));
  for (const PairName& p : pairs) row.push_back(vehicle::angle_between(q[index_of(p.first)], q[index_of(p.second)]) * kRadToDeg);
  for (std::size_t n = 0; n < rel_pairs.size(); ++n) {
    const PairName& p = rel_pairs[n];
    if (cr[k.rel_valid[n]] != 1.0) {
      row.push_back(kNaN);
      continue;
    }
    const Quaternion truth = vehicle::compose(q[index_of(p.first)], vehicle::inverse(q[index_of(p.second)]));
    row.push_back(vehicle::angle_between(quat(k.rel_q[n]), truth) * kRadToDeg);
  }
  row.push_back(max_angle * kRadToDeg);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (cr[k.active[i]] != 1.0 || cr[k.target_valid[i]] != 1.0) {
      row.push_back(kNaN);
      continue;
    }
    Quaternion target = quat(k.cmd_q[i]);
    if (cr[k.frame[i]] == 1.0) {  // relative to the chief's body: q̄_ref ⊗ q̄_chief(true)
      const auto chief = std::find(ids.begin(), ids.end(), static_cast<VehicleId>(cr[k.chief]));
      if (chief == ids.end()) {
        row.push_back(kNaN);
        continue;
      }
      target = vehicle::compose(target, q[static_cast<std::size_t>(chief - ids.begin())]);
    }
    row.push_back(vehicle::angle_between(q[i], target) * kRadToDeg);
  }
}

// The formation figures, fed formation.csv rows as they are written (the same doubles the file
// reads back to).
class FormationFigures {
 public:
  FormationFigures(const Scenario& sc, const std::vector<PairName>& pairs, const std::vector<PairName>& rel_pairs)
      : window_(sc.steady_state_start_s), rel_(rel_pairs.size(), Rms{true}) {
    align_.threshold = sc.coordinator->alignment_threshold_rad * kRadToDeg;
    max_col_ = 2 + pairs.size() + rel_pairs.size();
    relerr_col_ = 2 + pairs.size();
  }
  void add(const std::vector<double>& row, double phase) {
    if (rows_++ == 0) max_initial_ = row[max_col_];
    last_ = row;
    phase_ = phase;
    if (window_.add(row[0]))
      for (std::size_t n = 0; n < rel_.size(); ++n) rel_[n].add(row[relerr_col_ + n]);
    align_.add(row[0], row[max_col_]);
  }
  nlohmann::json json(const Scenario& sc, const std::vector<PairName>& rel_pairs, const std::vector<VehicleId>& ids) const;

 private:
  Window window_;
  std::vector<Rms> rel_;
  SettleTime align_;
  std::size_t max_col_ = 0, relerr_col_ = 0, rows_ = 0;
  double max_initial_ = kNaN, phase_ = -1;
  std::vector<double> last_;
};

nlohmann::json FormationFigures::json(const Scenario& sc, const std::vector<PairName>& rel_pairs, const std::vector<VehicleId>& ids) const {
  nlohmann::json form;
  nlohmann::json rel = nlohmann::json::object();
  for (std::size_t n = 0; n < rel_pairs.size(); ++n) rel[rel_pairs[n].name] = number_or_null(rel_[n].value());
  form["relative_attitude_rms_deg"] = rel;
  form["max_pairwise_angle_final_deg"] = number_or_null(rows_ > 0 ? last_[max_col_] : kNaN);
  form["max_pairwise_angle_initial_deg"] = number_or_null(max_initial_);
  form["alignment_time_s"] = number_or_null(align_.value());
  nlohmann::json te = nlohmann::json::object();
  for (std::size_t i = 0; i < ids.size(); ++i) te[std::to_string(ids[i])] = number_or_null(rows_ > 0 ? last_[max_col_ + 1 + i] : kNaN);
  form["target_error_final_deg"] = te;
  form["final_phase"] = rows_ == 0 ? -1 : static_cast<int>(phase_);
  form["strategy"] = coordinator::to_string(sc.coordinator->config.strategy);
  return form;
}

// A vehicle file may end early (the vehicle was lost in a distributed run, docs/LOCKSTEP.md), never
// run longer than the coordinator's.
void check_rows(const CsvReader& coordinator, const VehicleFigures& v) {
  if (coordinator.rows_read() < v.rows())
    throw std::runtime_error(v.source() + ": " + std::to_string(v.rows()) + " rows, but " + coordinator.source() + " has " +
                             std::to_string(coordinator.rows_read()));
}

// Reads every vehicle file (and the coordinator's) in step, one row of each in memory: vehicle
// figures, and for formations formation.csv written beside them (to a temporary name, renamed
// when complete, so that a file that fails a check leaves no half table) and its figures.
struct Figures {
  std::vector<VehicleFigures> vehicles;
  std::optional<FormationFigures> formation;
};

Figures read_figures(const std::string& out_dir, const Scenario& sc, bool summarise_formation) {
  Figures f;
  f.vehicles.reserve(sc.vehicles.size());
  for (const VehicleSpec& v : sc.vehicles) f.vehicles.emplace_back(vehicle_telemetry_path(out_dir, v.id), sc, v);
  if (!sc.coordinator) {
    for (VehicleFigures& v : f.vehicles)
      while (v.next()) {
      }
    return f;
  }
  const std::vector<VehicleId> ids = sc.vehicle_ids();
  const std::vector<PairName> pairs = formation_pairs(ids);
  const std::vector<PairName> rel_pairs = coordinator_pairs(sc);  // those with rel_ columns
  CsvReader c(coordinator_telemetry_path(out_dir));
  const CoordinatorColumns k = coordinator_columns(c, rel_pairs, ids);
  const std::string path = formation_telemetry_path(out_dir);
  const std::string partial = path + ".partial";
  if (summarise_formation) f.formation.emplace(sc, pairs, rel_pairs);
  try {
    CsvWriter out(partial, formation_columns(pairs, rel_pairs, ids));
    std::vector<double> cr, row;
    std::vector<Quaternion> q(ids.size());
    std::vector<bool> more(ids.size(), true);
    while (c.next(cr)) {
      for (std::size_t i = 0; i < ids.size(); ++i) {  // past the end of a lost vehicle's file: NaN (no angle)
        more[i] = more[i] && f.vehicles[i].next();
        q[i] = more[i] ? f.vehicles[i].q_true() : Quaternion(kNaN, kNaN, kNaN, kNaN);
      }
      formation_row(cr, k, pairs, rel_pairs, ids, q, row);
      out.row(row);
      if (f.formation) f.formation->add(row, cr[k.phase]);
    }
    for (std::size_t i = 0; i < ids.size(); ++i)
      while (more[i] && f.vehicles[i].next()) {
      }
    for (const VehicleFigures& v : f.vehicles) check_rows(c, v);
    out.close();
    std::filesystem::rename(partial, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    throw;
  }
  return f;
}

}  // namespace

void write_formation_telemetry(const std::string& out_dir, const Scenario& sc) {
  if (sc.coordinator) read_figures(out_dir, sc, false);
}

std::string telemetry_sha256(const std::string& out_dir, const Scenario& sc) {
  Sha256 h;
  for (VehicleId id : sc.vehicle_ids()) h.update_file(vehicle_telemetry_path(out_dir, id));
  if (sc.coordinator) h.update_file(coordinator_telemetry_path(out_dir));
  return h.hex_digest();
}

nlohmann::json summarize(const std::string& out_dir, const Scenario& sc, const RunInfo& info) {
  nlohmann::json s;
  s["scenario"] = sc.name;
  s["seed"] = sc.seed;
  s["duration_s"] = sc.duration_s;
  s["step_s"] = sc.step_s;
  s["steady_state_start_s"] = sc.steady_state_start_s;
  s["settle_threshold_deg"] = sc.settle_threshold_rad * kRadToDeg;
  const Figures f = read_figures(out_dir, sc, true);
  std::int64_t steps = 0;
  nlohmann::json vehicles = nlohmann::json::object();
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    steps = std::max(steps, static_cast<std::int64_t>(f.vehicles[i].rows()));
    vehicles[std::to_string(sc.vehicles[i].id)] = f.vehicles[i].json();
  }
  s["vehicles"] = vehicles;
  if (f.formation) s["formation"] = f.formation->json(sc, coordinator_pairs(sc), sc.vehicle_ids());
  s["steps"] = steps;
  s["wall_s"] = info.wall_s;
  s["realtime_factor"] = number_or_null(info.wall_s > 0.0 ? sc.duration_s / info.wall_s : kNaN);
  s["ticks_per_s"] = number_or_null(info.wall_s > 0.0 ? static_cast<double>(steps) / info.wall_s : kNaN);
  s["processes"] = info.processes;
  s["dds"] = info.dds;
  s["telemetry_sha256"] = telemetry_sha256(out_dir, sc);
  return s;
}

void write_summary(const std::string& out_dir, const nlohmann::json& summary) {
  const std::string path = (std::filesystem::path(out_dir) / "summary.json").string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot create the summary");
  out << summary.dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": error while writing the summary");
}

namespace {

const nlohmann::json kNullJson;

// Linear interpolation between order statistics (Hyndman & Fan type 7, NumPy's default).
double percentile(const std::vector<double>& sorted, double p) {
  const double h = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// `seeds[i]` is the seed of `values[i]`: the worst seed is the one with the largest value (every
// metric is an error, a time or a magnitude; the first of equal ones).
nlohmann::json stats_of(const std::vector<const nlohmann::json*>& values, const std::vector<std::uint64_t>& seeds) {
  const nlohmann::json& first = *values.front();
  if (first.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = first.begin(); it != first.end(); ++it) {
      std::vector<const nlohmann::json*> sub;
      for (const nlohmann::json* v : values)
        if (v->is_object() && v->contains(it.key())) sub.push_back(&(*v)[it.key()]);
      if (sub.size() != values.size()) continue;
      nlohmann::json st = stats_of(sub, seeds);
      if (!st.is_null()) out[it.key()] = st;
    }
    return out.empty() ? nlohmann::json(nullptr) : out;
  }
  bool numeric = false;
  for (const nlohmann::json* v : values) {
    if (v->is_number()) numeric = true;
    else if (!v->is_null()) return nullptr;  // strings (hashes, names) have no statistics
  }
  if (!numeric) return nullptr;
  std::vector<double> x;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i]->is_number()) continue;
    const double d = values[i]->get<double>();
    if (x.empty() || d > values[worst]->get<double>()) worst = i;
    x.push_back(d);
  }
  double mean = 0.0;
  for (double d : x) mean += d;
  mean /= static_cast<double>(x.size());
  double ss = 0.0;
  for (double d : x) ss += (d - mean) * (d - mean);
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  nlohmann::json st;
  st["mean"] = mean;
  st["std"] = number_or_null(x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : kNaN);
  st["min"] = sorted.front();
  st["p5"] = percentile(sorted, 0.05);
  st["p50"] = percentile(sorted, 0.50);
  st["p95"] = percentile(sorted, 0.95);
  st["p99"] = percentile(sorted, 0.99);
  st["max"] = sorted.back();
  st["worst_seed"] = seeds[worst];
  st["n"] = x.size();
  st["null"] = values.size() - x.size();
  return st;
}

void table_row(const nlohmann::json& node, const std::string& path, const std::string& label, std::ostringstream& out) {
  char line[384];
  const auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : kNaN; };
  std::snprintf(line, sizeof line, "%-52s%s %11.5g %11.5g %11.5g %11.5g %11.5g %11.5g %11.5g %10llu %4d\n", path.c_str(), label.c_str(), num(node["mean"]), num(node["std"]),
                num(node["p5"]), num(node["p50"]), num(node["p95"]), num(node["p99"]), num(node["max"]),
                static_cast<unsigned long long>(node["worst_seed"].get<std::uint64_t>()), node["n"].get<int>());
  out << line;
}

bool is_stats(const nlohmann::json& node) { return node.is_object() && node.contains("mean") && node.contains("n"); }

// One row per metric and, with `labels`, one per labelled statistics (a sweep's values) under it.
void table_rows(const std::vector<const nlohmann::json*>& nodes, const std::vector<std::string>& labels,
                const std::string& path, std::ostringstream& out) {
  const nlohmann::json& first = *nodes.front();
  if (is_stats(first)) {
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (is_stats(*nodes[i])) table_row(*nodes[i], path, labels[i], out);
    return;
  }
  if (!first.is_object()) return;
  for (auto it = first.begin(); it != first.end(); ++it) {
    std::vector<const nlohmann::json*> sub;
    for (const nlohmann::json* n : nodes) sub.push_back(n->contains(it.key()) ? &(*n)[it.key()] : &kNullJson);
    table_rows(sub, labels, path.empty() ? it.key() : path + "." + it.key(), out);
  }
}

}  // namespace

nlohmann::json monte_carlo_statistics(const std::vector<nlohmann::json>& summaries) {
  if (summaries.empty()) return nlohmann::json::object();
  std::vector<const nlohmann::json*> ptrs;
  std::vector<std::uint64_t> seeds;
  for (const auto& s : summaries) {
    ptrs.push_back(&s);
    seeds.push_back(s.contains("seed") && s["seed"].is_number_unsigned() ? s["seed"].get<std::uint64_t>() : 0);
  }
  nlohmann::json st = stats_of(ptrs, seeds);
  // Settings, and the wall-clock figures: they differ between two runs of the same seed.
  for (const char* drop : {"seed", "duration_s", "step_s", "steady_state_start_s", "settle_threshold_deg", "processes",
                           "steps", "wall_s", "realtime_factor", "ticks_per_s"})
    if (st.is_object()) st.erase(drop);
  return st;
}

std::string monte_carlo_table(const nlohmann::json& statistics) { return monte_carlo_table({&statistics}, {""}, ""); }

std::string monte_carlo_table(const std::vector<const nlohmann::json*>& statistics, const std::vector<std::string>& labels,
                              const std::string& label_head) {
  std::size_t width = 0;
  for (const std::string& l : labels) width = std::max(width, l.size());
  width = labels.size() > 1 || !label_head.empty() ? std::max(width, label_head.size()) : 0;
  const auto pad = [width](const std::string& s) { return width == 0 ? std::string() : " " + s + std::string(width - s.size(), ' '); };
  std::vector<std::string> padded;
  for (const std::string& l : labels) padded.push_back(pad(l));
  std::ostringstream out;
  char head[384];
  std::snprintf(head, sizeof head, "%-52s%s %11s %11s %11s %11s %11s %11s %11s %10s %4s\n", "metric", pad(label_head).c_str(),
                "mean", "std", "p5", "p50", "p95", "p99", "max", "worst_seed", "n");
  out << head;
  if (!statistics.empty()) table_rows(statistics, padded, "", out);
  return out.str();
}

}  // namespace formsim::sim
