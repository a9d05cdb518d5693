#include "coordinator/relative_attitude.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "vehicle/triad.hpp"

namespace formsim::coordinator {

using vehicle::attitude_matrix;
using vehicle::compose;
using vehicle::quaternion_from_matrix;
using vehicle::skew;

namespace {

constexpr double kPi = 3.14159265358979323846;

bool unit_in_place(Vec3& v) {
  if (!v.allFinite()) return false;
  const double n = v.norm();
  if (!(n > 0.0)) return false;
  v /= n;
  return true;
}

// Eq. 73 for w1·v1 ≥ 0 (1 + w1·v1 ≥ 1, no cancellation); passive sign, see the header.
Mat3 initial_matrix_near(const Vec3& w1, const Vec3& v1) {
  const Mat3 k = skew(w1.cross(v1));
  return Mat3::Identity() - k + (k * k) / (1.0 + w1.dot(v1));
}

// Half turn about a deterministic axis ⟂ v: 2 n nᵀ − I maps v to −v.
Mat3 half_turn_perpendicular(const Vec3& v) {
  const Vec3 a = v.cwiseAbs();
  const int least = (a.x() <= a.y() && a.x() <= a.z()) ? 0 : (a.y() <= a.z() ? 1 : 2);
  const Vec3 n = v.cross(Vec3::Unit(least)).normalized();
  return 2.0 * n * n.transpose() - Mat3::Identity();
}

// Eq. 74–78 for a given A0.
struct ThetaEquation {
  Vec3 w3;
  double p = 0.0;  // s · (w1 × (w1 × w3))
  double q = 0.0;  // s · (w1 × w3)
  double x = 0.0;  // (s·w1)(w1·w3) − d, right side of eq. 76
  double b = 0.0;  // eq. 77 (= hypot(p, q))
  double beta = 0.0;  // eq. 78
};

ThetaEquation theta_equation(const Mat3& a0, const Vec3& w1, const Vec3& s, const Vec3& v2, double d) {
  ThetaEquation e;
  e.w3 = a0 * v2;                       // eq. 74
  const Vec3 u = w1.cross(e.w3);
  e.p = s.dot(w1.cross(u));
  e.q = s.dot(u);
  e.x = s.dot(w1) * w1.dot(e.w3) - d;   // eq. 76: B cos(θ − β) = x
  e.b = std::hypot(e.p, e.q);           // = |s×w1||w1×w3|, eq. 77
  e.beta = std::atan2(e.q, e.p);        // eq. 78
  return e;
}

Quaternion canonical_from_matrix(const Mat3& a) { return canonical(quaternion_from_matrix(a)); }

// (cos, sin) of the angle between two unit vectors.
struct CosSin {
  double c = 1.0;
  double s = 0.0;
};
CosSin cos_sin(const Vec3& a, const Vec3& b) { return CosSin{a.dot(b), a.cross(b).norm()}; }
CosSin times(const CosSin& x, const CosSin& y) { return CosSin{x.c * y.c - x.s * y.s, x.c * y.s + x.s * y.c}; }

// Degeneracy and closure tests of one triple; fills status, closure, quality.
void check_triple(const TripleLos& los, const RelativeAttitudeOptions& options, double min_sine, TripleSolution& out) {
  const CosSin at_c = cos_sin(los.u_c_d1, los.u_c_d2);
  const CosSin at_d1 = cos_sin(los.u_d1_c, los.u_d1_d2);
  const CosSin at_d2 = cos_sin(los.u_d2_c, los.u_d2_d1);
  out.quality = std::min({at_c.s, at_d1.s, at_d2.s});
  // ∠c + ∠d1 + ∠d2 − π, from the product of the three (cos, sin) pairs: one atan2 instead of three,
  // and a sum near 0 or 2π (not a triangle) is not mistaken for π.
  const CosSin sum = times(times(at_c, at_d1), at_d2);
  out.closure_rad = std::atan2(-sum.s, -sum.c);
  out.closure_bound_rad =
      options.closure_sigmas * std::sqrt(std::max(0.0, los.sum_half_traces)) + options.closure_floor_rad;
  if (!(out.quality >= min_sine)) {
    out.status = SetStatus::kDegenerate;
  } else if (!(std::abs(out.closure_rad) <= out.closure_bound_rad)) {
    out.status = SetStatus::kInconsistent;
  } else {
    out.status = SetStatus::kOk;
  }
}

// FAMD + TRIAD for a triple that passed check_triple.
void finish_triple(const TripleLos& los, const RelativeAttitudeOptions& options, TripleSolution& out) {
  // Eq. 64–65 mapped onto eq. 66–67 (header).
  const Vec3 w1 = los.u_d2_d1;
  const Vec3 v1 = -los.u_d1_d2;
  const Vec3 s = -los.u_d2_c;
  const Vec3 v2 = -los.u_d1_c;
  const double d = los.u_c_d2.dot(los.u_c_d1);

  Mat3 a_d2_d1;
  if (options.branch_policy == BranchPolicy::kCoplanar) {
    const Mat3 a0 = famd_initial_matrix(w1, v1);
    const ThetaEquation e = theta_equation(a0, w1, s, v2, d);
    out.famd_rho = e.b > 0.0 ? e.x / e.b : 0.0;
    // Tangent point of the FAMD cones: A v2 in the (w1, s) plane, on the far side from s.
    a_d2_d1 = famd_rotation(w1, e.beta + kPi) * a0;
  } else {
    FamdProblem problem;
    problem.w1 = w1;
    problem.v1 = v1;
    problem.s = s;
    problem.v2 = v2;
    problem.d = std::clamp(d, -1.0, 1.0);
    const FamdSolution f = famd(problem, options.famd);
    out.famd_rho = f.rho;
    if (f.status != FamdStatus::kOk) {
      out.status = SetStatus::kFamdFailed;
      return;
    }
    a_d2_d1 = f.a[f.preferred];
  }

  // Eq. 82–84: c-frame vs d1-frame views of the c–d1 and c–d2 lines.
  const vehicle::TriadResult t =
      vehicle::triad(los.u_c_d1, los.u_c_d2, -los.u_d1_c, a_d2_d1.transpose() * (-los.u_d2_c));
  if (!t.valid) {
    out.status = SetStatus::kTriadFailed;
    return;
  }
  out.q_d2_d1 = canonical_from_matrix(a_d2_d1);
  out.q_c_d1 = canonical(t.q);
  out.q_c_d2 = canonical(compose(out.q_c_d1, out.q_d2_d1.conjugate()).normalized());
}

}  // namespace

const char* to_string(FamdStatus status) {
  switch (status) {
    case FamdStatus::kOk: return "ok";
    case FamdStatus::kInvalidInput: return "invalid input";
    case FamdStatus::kDegenerate: return "degenerate geometry (B of eq. 77 ~ 0)";
    case FamdStatus::kNoSolution: return "no solution (eq. 79 violated)";
  }
  return "?";
}

const char* to_string(SetStatus status) {
  switch (status) {
    case SetStatus::kOk: return "ok";
    case SetStatus::kMissingLos: return "missing LOS";
    case SetStatus::kDegenerate: return "degenerate (nearly collinear)";
    case SetStatus::kInconsistent: return "inconsistent (triangle closure)";
    case SetStatus::kFamdFailed: return "FAMD failed (eq. 79)";
    case SetStatus::kTriadFailed: return "TRIAD failed";
  }
  return "?";
}

const char* to_string(PairStatus status) {
  switch (status) {
    case PairStatus::kOk: return "ok";
    case PairStatus::kNoLos: return "no mutual LOS";
    case PairStatus::kNoValidSet: return "no valid vehicle set";
  }
  return "?";
}

Quaternion canonical(const Quaternion& q) {
  const vehicle::Vec4& c = q.coeffs();
  if (c[3] > 0.0) return q;
  if (c[3] < 0.0) return q.negated();
  for (int i = 0; i < 3; ++i) {
    if (c[i] > 0.0) return q;
    if (c[i] < 0.0) return q.negated();
  }
  return q;
}

Mat3 famd_initial_matrix(const Vec3& w1, const Vec3& v1) {
  if (w1.dot(v1) >= 0.0) return initial_matrix_near(w1, v1);  // includes w1 = v1 → I exactly
  // A0 = A73(−v1 → w1) · H with H v1 = −v1; for w1 = −v1 this is H (θ0 = π about n0 ⟂ v1).
  return initial_matrix_near(w1, -v1) * half_turn_perpendicular(v1);
}

Mat3 famd_rotation(const Vec3& n, double theta_rad) {
  const double c = std::cos(theta_rad);
  return c * Mat3::Identity() + (1.0 - c) * n * n.transpose() - std::sin(theta_rad) * skew(n);
}

FamdSolution famd(const FamdProblem& problem, const FamdOptions& options) {
  FamdSolution out;
  Vec3 w1 = problem.w1;
  Vec3 v1 = problem.v1;
  Vec3 s = problem.s;
  Vec3 v2 = problem.v2;
  if (!unit_in_place(w1) || !unit_in_place(v1) || !unit_in_place(s) || !unit_in_place(v2) ||
      !std::isfinite(problem.d) || std::abs(problem.d) > 1.0) {
    out.status = FamdStatus::kInvalidInput;
    return out;
  }
  const Mat3 a0 = famd_initial_matrix(w1, v1);  // eq. 70–73
  const ThetaEquation e = theta_equation(a0, w1, s, v2, problem.d);
  out.conditioning = e.b;
  out.beta_rad = e.beta;
  if (!(e.b >= options.min_conditioning)) {
    out.status = FamdStatus::kDegenerate;
    return out;
  }
  out.rho = e.x / e.b;
  if (!(std::abs(out.rho) <= 1.0 + options.existence_tolerance)) {  // eq. 79
    out.status = FamdStatus::kNoSolution;
    return out;
  }
  const double half_width = std::acos(std::clamp(out.rho, -1.0, 1.0));
  out.theta_rad = {e.beta + half_width, e.beta - half_width};  // eq. 80, both arccos branches
  for (int k = 0; k < 2; ++k) {
    out.a[k] = famd_rotation(w1, out.theta_rad[k]) * a0;  // eq. 68
    out.q[k] = canonical_from_matrix(out.a[k]);
    out.residual[k] = std::abs(problem.d - s.dot(out.a[k] * v2));  // eq. 81
  }
  out.preferred = (out.residual[1] + options.tie_tolerance < out.residual[0]) ? 1 : 0;
  out.status = FamdStatus::kOk;
  return out;
}

int famd_select(const FamdSolution& solution, const Vec3& v_extra, const Vec3& w_extra) {
  const double e0 = (w_extra - solution.a[0] * v_extra).norm();
  const double e1 = (w_extra - solution.a[1] * v_extra).norm();
  return e1 < e0 ? 1 : 0;
}

std::optional<LosObservation> los_from_beacon(VehicleId observer, const vehicle::BeaconReading& reading) {
  if (!reading.valid || !reading.los_sensor.allFinite() || !reading.covariance.allFinite() ||
      !reading.mounting.q_sensor_body.is_finite()) {
    return std::nullopt;
  }
  const Mat3 a = attitude_matrix(reading.mounting.q_sensor_body.normalized());  // body → sensor
  LosObservation o;
  o.observer = observer;
  o.target = reading.target_vehicle;
  o.u_observer = a.transpose() * reading.los_sensor;
  o.covariance_observer = a.transpose() * reading.covariance * a;
  return o;
}

TripleSolution solve_three_vehicles(const TripleLos& los_in, const RelativeAttitudeOptions& options) {
  TripleSolution out;
  TripleLos los = los_in;
  for (Vec3* v : {&los.u_c_d1, &los.u_c_d2, &los.u_d1_c, &los.u_d1_d2, &los.u_d2_c, &los.u_d2_d1}) {
    if (!unit_in_place(*v)) {
      out.status = SetStatus::kMissingLos;
      return out;
    }
  }
  check_triple(los, options, std::sin(options.min_interior_angle_rad), out);
  if (out.status == SetStatus::kOk) finish_triple(los, options, out);
  return out;
}

// ---------------------------------------------------------------------------------------------

const PairAttitude* RelativeAttitudeResult::pair(VehicleId i, VehicleId j) const {
  const VehicleId a = std::min(i, j);
  const VehicleId b = std::max(i, j);
  const auto it = std::lower_bound(pairs.begin(), pairs.end(), std::make_pair(a, b),
                                   [](const PairAttitude& p, const std::pair<VehicleId, VehicleId>& key) {
                                     return std::make_pair(p.first, p.second) < key;
                                   });
  if (it == pairs.end() || it->first != a || it->second != b) return nullptr;
  return &*it;
}

std::optional<Quaternion> RelativeAttitudeResult::relative(VehicleId i, VehicleId j) const {
  if (i == j) return Quaternion::identity();
  const PairAttitude* p = pair(i, j);
  if (p == nullptr || !p->valid) return std::nullopt;
  // Stored: q̄_{second,first}; q̄_{first,second} is its inverse.
  return i == p->second ? p->q_second_first : p->q_second_first.conjugate();
}

namespace {

// Rank of the combination {a < b < c} of {0..n−1} in lexicographic order.
// Triples with first member < a: C(n,3) − C(n−a,3); then, with first = a, second in (a, b):
// Σ_{y=a+1}^{b−1} (n−1−y); then c − b − 1.
std::size_t triple_rank(int n, int a, int b, int c) {
  auto choose3 = [](long m) { return m < 3 ? 0L : m * (m - 1) * (m - 2) / 6; };
  const long gap = b - a - 1;
  const long rank = choose3(n) - choose3(n - a) + gap * (n - 1) - gap * (a + b) / 2 + (c - b - 1);
  return static_cast<std::size_t>(rank);
}

// q̄_{x,y} expressed as q̄_{second,first} of the pair (first, second).
Quaternion as_second_first(const Quaternion& q_x_y, VehicleId x, VehicleId second) {
  return x == second ? q_x_y : q_x_y.conjugate();
}

}  // namespace

namespace {

// Dense table of the measured LOS, [observer][target].
struct LosTable {
  int n = 0;
  std::vector<Vec3> u;
  std::vector<double> half_trace;
  std::vector<char> have;
  std::size_t at(int o, int t) const { return static_cast<std::size_t>(o * n + t); }
};

LosTable los_table(const std::vector<VehicleId>& vehicles, const std::vector<LosObservation>& observations,
                   const std::function<int(VehicleId)>& index_of) {
  LosTable t;
  t.n = static_cast<int>(vehicles.size());
  const std::size_t nn = static_cast<std::size_t>(t.n * t.n);
  t.u.assign(nn, Vec3::Zero());
  t.half_trace.assign(nn, 0.0);
  t.have.assign(nn, 0);
  for (const LosObservation& o : observations) {
    const int io = index_of(o.observer);
    const int it = index_of(o.target);
    if (io < 0 || it < 0 || io == it) continue;
    const std::size_t k = t.at(io, it);
    if (t.have[k]) continue;
    Vec3 v = o.u_observer;
    if (!unit_in_place(v) || !o.covariance_observer.allFinite()) continue;
    t.u[k] = v;
    t.half_trace[k] = 0.5 * o.covariance_observer.trace();
    t.have[k] = 1;
  }
  return t;
}

struct Set {
  std::array<int, 3> role{};  // indices of chief, d1, d2
  TripleLos los;
  TripleSolution solution;
  bool solved = false;
};

// Roles and checks of the triple {a < b < c} (indices): the chief plays the chief if it is a member.
void check_set(const LosTable& t, int a, int b, int c, int chief_index, const RelativeAttitudeOptions& options,
               double min_sine, Set& set) {
  if (chief_index == b) {
    set.role = {b, a, c};
  } else if (chief_index == c) {
    set.role = {c, a, b};
  } else {
    set.role = {a, b, c};
  }
  const int rc = set.role[0], r1 = set.role[1], r2 = set.role[2];
  const std::size_t links[6] = {t.at(rc, r1), t.at(rc, r2), t.at(r1, rc), t.at(r1, r2), t.at(r2, rc), t.at(r2, r1)};
  bool complete = true;
  double sum = 0.0;
  for (std::size_t k : links) {
    complete = complete && t.have[k];
    sum += t.half_trace[k];
  }
  if (complete) {
    set.los = TripleLos{t.u[links[0]], t.u[links[1]], t.u[links[2]], t.u[links[3]], t.u[links[4]], t.u[links[5]], sum};
    check_triple(set.los, options, min_sine, set.solution);
  } else {
    set.solution.status = SetStatus::kMissingLos;
  }
}

// The pair (i < j) from its best triple {i, j, set_of(k)}: candidates in order of quality
// descending, equal quality by ascending k; solved on demand (usually the first one succeeds).
template <class SetOf>
PairAttitude solve_pair(const std::vector<VehicleId>& vehicles, const LosTable& t, int i, int j, SetOf&& set_of,
                        const RelativeAttitudeOptions& options, std::vector<Set*>& candidates) {
  PairAttitude pair;
  pair.first = vehicles[static_cast<std::size_t>(i)];
  pair.second = vehicles[static_cast<std::size_t>(j)];
  if (!t.have[t.at(i, j)] || !t.have[t.at(j, i)]) {
    pair.status = PairStatus::kNoLos;
    return pair;
  }
  candidates.clear();
  for (int k = 0; k < t.n; ++k) {
    if (k == i || k == j) continue;
    Set* set = set_of(k);
    if (set->solution.status == SetStatus::kOk) candidates.push_back(set);
  }
  pair.status = PairStatus::kNoValidSet;
  while (!candidates.empty()) {
    std::size_t pick = 0;
    for (std::size_t c = 1; c < candidates.size(); ++c)
      if (candidates[c]->solution.quality > candidates[pick]->solution.quality) pick = c;
    Set& set = *candidates[pick];
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(pick));
    if (!set.solved) {
      finish_triple(set.los, options, set.solution);
      set.solved = true;
    }
    ++pair.sets_tried;
    if (set.solution.status != SetStatus::kOk) continue;
    const VehicleId c = vehicles[static_cast<std::size_t>(set.role[0])];
    const VehicleId d1 = vehicles[static_cast<std::size_t>(set.role[1])];
    const VehicleId d2 = vehicles[static_cast<std::size_t>(set.role[2])];
    const auto involves = [&](VehicleId x, VehicleId y) {
      return (pair.first == x && pair.second == y) || (pair.first == y && pair.second == x);
    };
    if (involves(c, d1)) {
      pair.q_second_first = as_second_first(set.solution.q_c_d1, c, pair.second);
    } else if (involves(c, d2)) {
      pair.q_second_first = as_second_first(set.solution.q_c_d2, c, pair.second);
    } else {
      pair.q_second_first = as_second_first(set.solution.q_d2_d1, d2, pair.second);
    }
    pair.q_second_first = canonical(pair.q_second_first);
    pair.vehicle_set = {c, d1, d2};
    pair.quality = set.solution.quality;
    pair.status = PairStatus::kOk;
    pair.valid = true;
    break;
  }
  return pair;
}

SetReport report_of(const std::vector<VehicleId>& vehicles, const Set& set) {
  SetReport report;
  report.vehicles = {vehicles[static_cast<std::size_t>(set.role[0])], vehicles[static_cast<std::size_t>(set.role[1])],
                     vehicles[static_cast<std::size_t>(set.role[2])]};
  report.status = set.solution.status;
  report.quality = set.solution.quality;
  report.closure_rad = set.solution.closure_rad;
  report.solved = set.solved;
  return report;
}

// Every pair from every triple: C(N,3) checks.
void all_pairs(const std::vector<VehicleId>& vehicles, const LosTable& t, int chief_index, const RelativeAttitudeOptions& options,
               RelativeAttitudeResult& result) {
  const int n = t.n;
  std::vector<Set> sets;
  if (n >= 3) sets.reserve(static_cast<std::size_t>(n * (n - 1) * (n - 2) / 6));
  const double min_sine = std::sin(options.min_interior_angle_rad);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) check_set(t, a, b, c, chief_index, options, min_sine, sets.emplace_back());
  result.pairs.reserve(static_cast<std::size_t>(n * (n - 1) / 2));
  std::vector<Set*> candidates;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const auto set_of = [&](int k) {
        return &sets[k < i ? triple_rank(n, k, i, j) : (k < j ? triple_rank(n, i, k, j) : triple_rank(n, i, j, k))];
      };
      result.pairs.push_back(solve_pair(vehicles, t, i, j, set_of, options, candidates));
    }
  }
  result.sets.reserve(sets.size());
  for (const Set& set : sets) result.sets.push_back(report_of(vehicles, set));
}

// The pairs (chief, v) from the triples containing the chief: C(N−1,2) checks, N − 1 pairs.
void chief_pairs(const std::vector<VehicleId>& vehicles, const LosTable& t, int ci, const RelativeAttitudeOptions& options,
                 RelativeAttitudeResult& result) {
  const int n = t.n;
  if (ci < 0) return;
  std::vector<Set> sets;
  if (n >= 3) sets.reserve(static_cast<std::size_t>((n - 1) * (n - 2) / 2));
  std::vector<int> slot(static_cast<std::size_t>(n * n), -1);  // [x][y], x < y, the triple {ci, x, y}
  const double min_sine = std::sin(options.min_interior_angle_rad);
  const auto add = [&](int a, int b, int c) {  // a < b < c, one of them ci; lexicographic order
    const int x = a == ci ? b : a;
    const int y = c == ci ? b : c;
    slot[static_cast<std::size_t>(x * n + y)] = static_cast<int>(sets.size());
    check_set(t, a, b, c, ci, options, min_sine, sets.emplace_back());
  };
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (a == ci || b == ci) {
        for (int c = b + 1; c < n; ++c) add(a, b, c);
      } else if (b < ci) {
        add(a, b, ci);
      }
    }
  }
  std::vector<Set*> candidates;
  for (int v = 0; v < n; ++v) {
    if (v == ci) continue;
    const auto set_of = [&](int k) {
      return &sets[static_cast<std::size_t>(slot[static_cast<std::size_t>(std::min(v, k) * n + std::max(v, k))])];
    };
    result.pairs.push_back(solve_pair(vehicles, t, std::min(v, ci), std::max(v, ci), set_of, options, candidates));
  }
  result.sets.reserve(sets.size());
  for (const Set& set : sets) result.sets.push_back(report_of(vehicles, set));
}

}  // namespace

RelativeAttitudeResult determine_relative_attitudes(const std::vector<VehicleId>& vehicles,
                                                    const std::vector<LosObservation>& observations,
                                                    VehicleId chief, const RelativeAttitudeOptions& options) {
  for (std::size_t i = 1; i < vehicles.size(); ++i) {
    if (!(vehicles[i - 1] < vehicles[i])) {
      throw std::invalid_argument("determine_relative_attitudes: vehicles must be ascending and unique");
    }
  }
  RelativeAttitudeResult result;
  result.vehicles = vehicles;
  const std::function<int(VehicleId)> index_of = [&](VehicleId id) -> int {
    const auto it = std::lower_bound(vehicles.begin(), vehicles.end(), id);
    return (it != vehicles.end() && *it == id) ? static_cast<int>(it - vehicles.begin()) : -1;
  };
  const LosTable t = los_table(vehicles, observations, index_of);
  if (options.pairs == PairSelection::kWithChief) {
    chief_pairs(vehicles, t, index_of(chief), options, result);
  } else {
    all_pairs(vehicles, t, index_of(chief), options, result);
  }
  return result;
}

}  // namespace formsim::coordinator
