#include "sim/summary.hpp"

#include <algorithm>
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

// Rows whose time is at or after the window start (a tick time k·Ts compared with a decimal start:
// a relative slack of 1e-9 s keeps the tick that the file means).
std::size_t window_begin(const std::vector<double>& t, double start_s) {
  std::size_t i = 0;
  while (i < t.size() && t[i] < start_s - 1e-9) ++i;
  return i;
}

double rms(const std::vector<double>& v, std::size_t begin) {
  if (begin >= v.size()) return kNaN;
  double s = 0.0;
  for (std::size_t i = begin; i < v.size(); ++i) s += v[i] * v[i];
  return std::sqrt(s / static_cast<double>(v.size() - begin));
}

// First time after which |v| stays below threshold (NaN counts as above): t[j+1] for the last j
// with v[j] ≥ threshold; 0 … t[0] if never above; NaN if the last row is above.
double settle_time(const std::vector<double>& t, const std::vector<double>& v, double threshold) {
  if (v.empty()) return kNaN;
  std::size_t j = v.size();
  while (j > 0 && v[j - 1] < threshold) --j;  // NaN < threshold is false: stops there
  if (j == v.size()) return kNaN;
  return j == 0 ? t[0] : t[j];
}

Quaternion row_quaternion(const CsvTable& table, std::size_t row, const std::string& prefix) {
  const auto& r = table.rows[row];
  return Quaternion(r[table.index(prefix + "1")], r[table.index(prefix + "2")], r[table.index(prefix + "3")],
                    r[table.index(prefix + "4")]);
}

double last(const std::vector<double>& v) { return v.empty() ? kNaN : v.back(); }

// Per other vehicle: separation at the first and last row, its range, and the largest deviation
// from the first value in percent (the "formation holds" figure); ticks without the beacon (NaN)
// are counted, not averaged over.
// Secular drift of a separation (the J2 drift report): an energy-matched relative orbit closes
// every period in two-body, so the change of the separation over the largest whole number n of
// orbital periods T in the run (T of the vehicle's initial osculating orbit), divided by n, is the
// drift per orbit the physics adds (J2 with `j2 = true`). d(nT) is the tick nearest nT (half a step
// off at most: millimetres at formation speeds). NaN for a run shorter than one period.
double drift_per_orbit(const std::vector<double>& time, const std::vector<double>& d, double period_s) {
  if (d.empty() || !std::isfinite(period_s) || !(period_s > 0.0)) return kNaN;
  const double orbits = std::floor((time.back() - time.front()) / period_s);
  if (!(orbits >= 1.0)) return kNaN;
  const double at = time.front() + orbits * period_s;
  std::size_t k = 0;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (std::abs(time[i] - at) < std::abs(time[k] - at)) k = i;
  return (d[k] - d.front()) / orbits;
}

nlohmann::json separation_summary(const CsvTable& t, const VehicleSpec& spec) {
  nlohmann::json out = nlohmann::json::object();
  const std::vector<double> time = t.column("t_s");
  const vehicle::DynamicsState& x0 = spec.plant.initial_state;
  double period_s = kNaN;
  try {
    period_s = environment::orbital_period_s(environment::elements_from_state({x0.r_eci_m, x0.v_eci_m_s}).a_m);
  } catch (const std::invalid_argument&) {
    // not an elliptic orbit: no period to report the drift in
  }
  for (VehicleId o : spec.separation_to) {
    const std::vector<double> d = t.column("separation_" + std::to_string(o) + "_m");
    double lo = kNaN, hi = kNaN, dev = 0.0;
    std::size_t missing = 0;
    const double d0 = d.empty() ? kNaN : d.front();
    for (double x : d) {
      if (!std::isfinite(x)) {
        ++missing;
        continue;
      }
      lo = std::isfinite(lo) ? std::min(lo, x) : x;
      hi = std::isfinite(hi) ? std::max(hi, x) : x;
      dev = std::max(dev, std::abs(x - d0) / d0 * 100.0);
    }
    nlohmann::json j;
    j["initial_m"] = number_or_null(d0);
    j["final_m"] = number_or_null(last(d));
    j["min_m"] = number_or_null(lo);
    j["max_m"] = number_or_null(hi);
    j["max_deviation_percent"] = number_or_null(std::isfinite(d0) ? dev : kNaN);
    j["ticks_without_beacon"] = missing;
    j["drift_m_per_orbit"] = number_or_null(drift_per_orbit(time, d, period_s));
    out[std::to_string(o)] = j;
  }
  return out;
}

// A vehicle with magnetorquers (opt-in): the largest wheel speed over the whole run, and for a
// B-dot law the detumble time, the first time from which the true rate stays below 0.1°/s to the
// end of the run (null if it never does), and the final rate.
constexpr double kDetumbledRateDegS = 0.1;
void magnetic_summary(const CsvTable& t, const VehicleSpec& spec, nlohmann::json& j) {
  const int n = static_cast<int>(spec.plant.dynamics.wheel_axes_body.cols());
  if (n > 0) {
    double max_rpm = 0.0;
    for (int i = 1; i <= n; ++i)
      for (double v : t.column("wheel_speed_rpm_" + std::to_string(i))) max_rpm = std::max(max_rpm, std::abs(v));
    j["wheel_speed_max_rpm"] = max_rpm;
  }
  if (spec.controller.magnetic_law != MagneticLaw::kBdot && spec.controller.magnetic_law != MagneticLaw::kBdotGyro) return;
  const std::vector<double> time = t.column("t_s");
  const std::vector<double> wx = t.column("w_true_x_rad_s"), wy = t.column("w_true_y_rad_s"), wz = t.column("w_true_z_rad_s");
  double detumbled = kNaN;
  double rate = kNaN;
  for (std::size_t i = time.size(); i-- > 0;) {
    rate = std::sqrt(wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]) * kRadToDeg;
    if (!(rate < kDetumbledRateDegS)) break;
    detumbled = time[i];
  }
  j["detumble_threshold_deg_s"] = kDetumbledRateDegS;
  j["detumble_time_s"] = number_or_null(detumbled);
  j["rate_final_deg_s"] = number_or_null(time.empty() ? kNaN : std::sqrt(wx.back() * wx.back() + wy.back() * wy.back() + wz.back() * wz.back()) * kRadToDeg);
}

nlohmann::json vehicle_summary(const CsvTable& t, const Scenario& sc, const VehicleSpec& spec) {
  const std::vector<double> time = t.column("t_s");
  const std::size_t w = window_begin(time, sc.steady_state_start_s);
  const double thr_deg = sc.settle_threshold_rad * kRadToDeg;
  const std::vector<double> est = t.column("att_est_error_deg");
  const std::vector<double> point = t.column("pointing_error_deg");
  const std::vector<double> rate = t.column("rate_est_error_deg_s");
  nlohmann::json j;
  j["estimator"] = to_string(spec.estimator.attitude);
  j["controller"] = to_string(spec.controller.kind);
  j["attitude_est_error_rms_deg"] = number_or_null(rms(est, w));
  j["attitude_est_error_final_deg"] = number_or_null(last(est));
  j["attitude_est_settle_time_s"] = number_or_null(settle_time(time, est, thr_deg));
  j["pointing_error_rms_deg"] = number_or_null(rms(point, w));
  j["pointing_error_final_deg"] = number_or_null(last(point));
  j["settle_time_s"] = number_or_null(settle_time(time, point, thr_deg));
  j["rate_est_error_rms_deg_s"] = number_or_null(rms(rate, w));
  j["gyro_error_rms_deg_s"] = number_or_null(rms(t.column("gyro_error_deg_s"), w));
  double bias = kNaN;
  if (!t.rows.empty()) {
    const auto& r = t.rows.back();
    double s = 0.0;
    for (const char* a : {"x", "y", "z"}) {
      const double d = r[t.index(std::string("drift_est_") + a + "_rad_s")] - r[t.index(std::string("drift_true_") + a + "_rad_s")];
      s += d * d;
    }
    bias = std::sqrt(s);
  }
  j["bias_est_error_final_rad_s"] = number_or_null(bias);
  const int n = static_cast<int>(spec.plant.dynamics.wheel_axes_body.cols());
  if (n > 0 && !t.rows.empty()) {
    double first = 0.0;
    double final_max = 0.0;
    for (int i = 1; i <= n; ++i) {
      const std::size_t c = t.index("wheel_speed_rpm_" + std::to_string(i));
      first = std::max(first, std::abs(t.rows.front()[c]));
      final_max = std::max(final_max, std::abs(t.rows.back()[c]));
    }
    j["wheel_speed_max_initial_rpm"] = first;
    j["wheel_speed_max_final_rpm"] = final_max;
  }
  if (spec.orbit_telemetry) j["separations"] = separation_summary(t, spec);
  if (spec.plant.magnetorquers) magnetic_summary(t, spec, j);
  return j;
}

// A vehicle file may end early (the vehicle was lost in a distributed run, docs/LOCKSTEP.md), never
// run longer than the coordinator's.
void check_rows(const CsvTable& a, const CsvTable& b) {
  if (a.rows.size() < b.rows.size())
    throw std::runtime_error(b.source + ": " + std::to_string(b.rows.size()) + " rows, but " + a.source + " has " +
                             std::to_string(a.rows.size()));
}

// The formation table (formation.csv) from the vehicle tables v (ascending id, the order of
// sc.vehicles) and the coordinator table c; `source` names it in errors.
CsvTable formation_table(const Scenario& sc, const std::vector<CsvTable>& v, const CsvTable& c, const std::string& source) {
  const std::vector<VehicleId> ids = sc.vehicle_ids();
  for (const CsvTable& t : v) check_rows(c, t);
  const std::vector<PairName> pairs = formation_pairs(ids);
  const auto index_of = [&](VehicleId id) {
    return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
  };

  std::vector<std::string> cols = {"t_s", "tick"};
  for (const PairName& p : pairs) cols.push_back("angle_" + p.name + "_deg");
  const std::vector<PairName> rel_pairs = coordinator_pairs(sc);  // those with rel_ columns
  for (const PairName& p : rel_pairs) cols.push_back("relerr_" + p.name + "_deg");
  cols.emplace_back("max_pairwise_angle_deg");
  for (VehicleId id : ids) cols.push_back("target_error_" + std::to_string(id) + "_deg");
  CsvTable out;
  out.columns = cols;
  out.source = source;
  out.rows.reserve(c.rows.size());
  std::vector<double> row;
  std::vector<Quaternion> q(ids.size());
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    row.clear();
    row.push_back(c.rows[r][c.index("t_s")]);
    row.push_back(c.rows[r][c.index("tick")]);
    for (std::size_t i = 0; i < ids.size(); ++i)  // past the end of a lost vehicle's file: NaN (no angle)
      q[i] = r < v[i].rows.size() ? row_quaternion(v[i], r, "q_true_") : Quaternion(kNaN, kNaN, kNaN, kNaN);
    double max_angle = 0.0;
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t k = i + 1; k < ids.size(); ++k) max_angle = std::max(max_angle, vehicle::angle_between(q[i], q[k]));
    for (const PairName& p : pairs)
      row.push_back(vehicle::angle_between(q[index_of(p.first)], q[index_of(p.second)]) * kRadToDeg);
    for (const PairName& p : rel_pairs) {
      const double valid = c.rows[r][c.index("rel_" + p.name + "_valid")];
      if (valid != 1.0) {
        row.push_back(kNaN);
        continue;
      }
      const Quaternion determined = row_quaternion(c, r, "rel_" + p.name + "_q");
      const Quaternion truth = vehicle::compose(q[index_of(p.first)], vehicle::inverse(q[index_of(p.second)]));
      row.push_back(vehicle::angle_between(determined, truth) * kRadToDeg);
    }
    row.push_back(max_angle * kRadToDeg);
    const double chief = c.rows[r][c.index("chief")];
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const std::string p = "cmd_" + std::to_string(ids[i]) + "_";
      const auto& cr = c.rows[r];
      if (cr[c.index(p + "active")] != 1.0 || cr[c.index(p + "target_valid")] != 1.0) {
        row.push_back(kNaN);
        continue;
      }
      Quaternion target = row_quaternion(c, r, p + "q");
      if (cr[c.index(p + "frame")] == 1.0) {  // relative to the chief's body: q̄_ref ⊗ q̄_chief(true)
        const auto ci = std::find(ids.begin(), ids.end(), static_cast<VehicleId>(chief));
        if (ci == ids.end()) {
          row.push_back(kNaN);
          continue;
        }
        target = vehicle::compose(target, q[static_cast<std::size_t>(ci - ids.begin())]);
      }
      row.push_back(vehicle::angle_between(q[i], target) * kRadToDeg);
    }
    out.rows.push_back(row);
  }
  return out;
}

void write_table(const CsvTable& t) {
  CsvWriter out(t.source, t.columns);
  for (const std::vector<double>& r : t.rows) out.row(r);
  out.close();
}

}  // namespace

void write_formation_telemetry(const std::string& out_dir, const Scenario& sc) {
  if (!sc.coordinator) return;
  std::vector<CsvTable> v;
  for (VehicleId id : sc.vehicle_ids()) v.push_back(read_csv(vehicle_telemetry_path(out_dir, id)));
  write_table(formation_table(sc, v, read_csv(coordinator_telemetry_path(out_dir)), formation_telemetry_path(out_dir)));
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
  std::int64_t steps = 0;
  nlohmann::json vehicles = nlohmann::json::object();
  std::vector<CsvTable> tables;  // each file is read once: the formation table needs them too
  for (const VehicleSpec& v : sc.vehicles) {
    tables.push_back(read_csv(vehicle_telemetry_path(out_dir, v.id)));
    steps = std::max(steps, static_cast<std::int64_t>(tables.back().rows.size()));
    vehicles[std::to_string(v.id)] = vehicle_summary(tables.back(), sc, v);
  }
  s["vehicles"] = vehicles;
  if (sc.coordinator) {
    const CsvTable c = read_csv(coordinator_telemetry_path(out_dir));
    // Written, and summarised from the same values (a file reads back to the same doubles).
    const CsvTable f = formation_table(sc, tables, c, formation_telemetry_path(out_dir));
    write_table(f);
    const std::vector<double> time = f.column("t_s");
    const std::size_t w = window_begin(time, sc.steady_state_start_s);
    nlohmann::json form;
    nlohmann::json rel = nlohmann::json::object();
    for (const PairName& p : coordinator_pairs(sc)) {
      const std::vector<double> e = f.column("relerr_" + p.name + "_deg");
      double sum = 0.0;
      std::size_t n = 0;
      for (std::size_t i = w; i < e.size(); ++i) {
        if (std::isfinite(e[i])) {
          sum += e[i] * e[i];
          ++n;
        }
      }
      rel[p.name] = number_or_null(n > 0 ? std::sqrt(sum / static_cast<double>(n)) : kNaN);
    }
    form["relative_attitude_rms_deg"] = rel;
    const std::vector<double> maxang = f.column("max_pairwise_angle_deg");
    form["max_pairwise_angle_final_deg"] = number_or_null(last(maxang));
    form["max_pairwise_angle_initial_deg"] = number_or_null(maxang.empty() ? kNaN : maxang.front());
    form["alignment_time_s"] =
        number_or_null(settle_time(time, maxang, sc.coordinator->alignment_threshold_rad * kRadToDeg));
    nlohmann::json te = nlohmann::json::object();
    for (VehicleId id : sc.vehicle_ids()) te[std::to_string(id)] = number_or_null(last(f.column("target_error_" + std::to_string(id) + "_deg")));
    form["target_error_final_deg"] = te;
    form["final_phase"] = c.rows.empty() ? -1 : static_cast<int>(c.rows.back()[c.index("phase")]);
    form["strategy"] = coordinator::to_string(sc.coordinator->config.strategy);
    s["formation"] = form;
  }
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
