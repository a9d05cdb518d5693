#pragma once
// Relative attitude determination from line-of-sight (LOS) beacon measurements, Santos, §VI:
// FAMD (eq. 66–81) followed by TRIAD (eq. 82–84, vehicle/triad.hpp), three vehicles at a time.
//
// Notation (quaternions in the convention of vehicle/attitude.hpp):
//   q̄_ij  attitude of frame i relative to frame j:  q̄_i = q̄_ij ⊗ q̄_j,  A(q̄_ij) = A(q̄_i) A(q̄_j)ᵀ.
//         A(q̄_ij) maps j-frame components to i-frame components; the seed writes it A_j^i.
//   u^o_{o→t}  the measured unit LOS from observer o to target t, in o's BODY axes (LosObservation).
//   The beams are assumed parallel (seed §VI): the line between i and j is seen by both detectors.
//   The seed's b^i_{i/j} ("the i–j line in i's axes") is u^i_{i→j}; the same line in j's axes is
//   b^j_{i/j} = −u^j_{j→i}. Hence, for true LOS,   u^i_{i→j} = A(q̄_ij) (−u^j_{j→i}).
//
// Three vehicles, chief c and deputies d1, d2 (eq. 62–65 in the notation above):
//   FAMD for A(q̄_{d2,d1}):  w1 = u^{d2}_{d2→d1},  v1 = −u^{d1}_{d1→d2}              (eq. 64)
//                           s  = −u^{d2}_{d2→c},  v2 = −u^{d1}_{d1→c},
//                           d  = u^c_{c→d2} · u^c_{c→d1}                              (eq. 65)
//   TRIAD for A(q̄_{c,d1}):  c1 = u^c_{c→d1},  c2 = u^c_{c→d2},
//                           d1 = −u^{d1}_{d1→c},  d2 = A(q̄_{d2,d1})ᵀ (−u^{d2}_{d2→c})  (eq. 82–84)
//   q̄_{c,d2} = q̄_{c,d1} ⊗ q̄_{d2,d1}⁻¹.
//
// Sign errata of the seed's FAMD text. Eq. 69 prints R(n, θ) with +sin θ [n×] (an active rotation),
// but eq. 78's β belongs to the passive form. We use the passive form throughout,
//   R(n, θ) = cos θ I + (1 − cos θ) n nᵀ − sin θ [n×] = A(q̄(n, θ)),
// with which eq. 76–80 hold as printed and eq. 73 must read
//   A0 = I − [(w1×v1)×] + [(w1×v1)×]² / (1 + w1·v1)      (the printed +[(w1×v1)×] gives A0 w1 = v1).
//
// Why the three-vehicle solution does not use eq. 80's arccos branches (derived in
// coordinator/README.md, checked by the tests): three points are always coplanar, so s, w1 and the
// true A v2 lie in one plane. Then the FAMD cones are tangent: the argument of eq. 80 is exactly −1
// for every non-degenerate triangle, the two branches coincide at θ = β + π, and eq. 81 cannot pick
// between them. With noise the argument moves off −1 by O(σ): half the time eq. 79 fails (the seed's
// "another set must be used"), otherwise the two branches split into mirror images of each other
// about the (w1, s) plane, each O(√σ) wrong. The coplanarity of the three LOS pairs is the extra
// information; it selects θ = β + π (the tangent point) always, whose error is O(σ). That is the
// default policy; the literal eq. 79–81 policy is kept for comparison. The test of eq. 79 is
// replaced by an equivalent noise-aware one: the interior angles of the measured triangle must sum
// to π within n_σ of their first-order uncertainty.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "vehicle/attitude.hpp"
#include "vehicle/measurements.hpp"

namespace formsim::coordinator {

using vehicle::Mat3;
using vehicle::Quaternion;
using vehicle::Vec3;

using VehicleId = std::uint32_t;

// ---------------------------------------------------------------------------------------------
// FAMD, eq. 66–81: find A with w1 = A v1 (eq. 66) and d = sᵀ A v2 (eq. 67). Vectors are
// normalised on entry; d is a cosine.

struct FamdProblem {
  Vec3 w1 = Vec3::UnitX();
  Vec3 v1 = Vec3::UnitX();
  Vec3 s = Vec3::UnitY();
  Vec3 v2 = Vec3::UnitY();
  double d = 1.0;
};

struct FamdOptions {
  // Slack on eq. 79, |ρ| ≤ 1 + tolerance with ρ = x / B of eq. 80: data at the tangent point
  // (ρ = ±1) can round to |ρ| = 1 + a few ulp.
  double existence_tolerance = 1e-12;
  // B of eq. 77 below this: θ is unobservable (s ∥ w1 or w1 ∥ A0 v2), reported as degenerate.
  double min_conditioning = 1e-9;
  // Eq. 81 residuals closer than this count as a tie.
  double tie_tolerance = 1e-12;
};

enum class FamdStatus {
  kOk,
  kInvalidInput,  // a non-finite or zero vector, or |d| > 1
  kDegenerate,    // B < min_conditioning
  kNoSolution,    // eq. 79 violated: no θ satisfies eq. 75
};
const char* to_string(FamdStatus status);

struct FamdSolution {
  FamdStatus status = FamdStatus::kInvalidInput;
  // Branches of eq. 80: [0] θ = β + arccos ρ, [1] θ = β − arccos ρ. Both satisfy eq. 66–67
  // exactly whenever eq. 79 holds, so eq. 81 cannot separate them (see famd_select).
  std::array<double, 2> theta_rad{};
  std::array<Mat3, 2> a{Mat3::Identity(), Mat3::Identity()};
  std::array<Quaternion, 2> q{};  // q4 ≥ 0
  std::array<double, 2> residual{};  // |d − sᵀ A v2|, eq. 81
  // Eq. 81 choice: the branch with the smaller residual; a tie (always, up to round-off) gives 0.
  int preferred = 0;
  double rho = 0.0;    // x / B, argument of the arccos in eq. 80
  double beta_rad = 0.0;  // eq. 78
  double conditioning = 0.0;  // B, eq. 77
};

// A0 of eq. 70–73 (sign as in the header comment): a rotation with A0 v1 = w1. Special cases of
// the text: w1 = v1 gives I; w1 = −v1 gives the half turn about an axis ⟂ v1. For w1·v1 < 0 it is
// computed as [eq. 73 for (−v1 → w1)] · [half turn ⟂ v1], which stays accurate near w1 = −v1.
Mat3 famd_initial_matrix(const Vec3& w1, const Vec3& v1);

// R(n, θ) of eq. 69, passive form (header comment); n unit.
Mat3 famd_rotation(const Vec3& n, double theta_rad);

FamdSolution famd(const FamdProblem& problem, const FamdOptions& options = {});

// Uses one more observation pair (w_extra = A v_extra, not collinear with v1) to choose the branch:
// the index minimising |w_extra − A v_extra|; ties give 0.
int famd_select(const FamdSolution& solution, const Vec3& v_extra, const Vec3& w_extra);

// ---------------------------------------------------------------------------------------------
// Measurements.

// Unit LOS from `observer` to `target` in the observer's body axes, with its covariance (rank 2,
// Ω of eq. 61 rotated into body axes).
struct LosObservation {
  VehicleId observer = 0;
  VehicleId target = 0;
  Vec3 u_observer = Vec3::UnitZ();
  Mat3 covariance_observer = Mat3::Zero();
};

// b_body = A(q_sensor_body)ᵀ los_sensor, Ω_body = A(q_sensor_body)ᵀ Ω A(q_sensor_body).
// std::nullopt when the reading is invalid or not finite.
std::optional<LosObservation> los_from_beacon(VehicleId observer, const vehicle::BeaconReading& reading);

// ---------------------------------------------------------------------------------------------
// Three vehicles.

// Which pairs determine_relative_attitudes solves.
enum class PairSelection {
  kAll,        // every pair (the coordinator's telemetry shows them all): C(N,3) triples checked
  kWithChief,  // only the pairs (chief, v): all the strategies use (q̄_{v,c}, Santos §VII); the
               // triples containing the chief are checked, C(N−1,2), and N − 1 pairs solved
};

enum class BranchPolicy {
  kCoplanar,  // θ = β + π, the tangent point selected by the coplanarity of the triangle (default)
  kSeedEq81,  // eq. 79–81 literally: reject when |ρ| > 1 + tolerance, else branch `preferred`
};

struct RelativeAttitudeOptions {
  BranchPolicy branch_policy = BranchPolicy::kCoplanar;
  FamdOptions famd;
  // Triangles with an interior angle below this (or above π minus it) are degenerate: the
  // rotation about each LOS comes from the triangle's plane normal, whose error grows as
  // σ / sin(angle).
  double min_interior_angle_rad = 0.017453292519943295;  // 1°
  // Closure test (noise-aware eq. 79): |∠c + ∠d1 + ∠d2 − π| ≤ closure_sigmas · σ_closure + closure_floor,
  // σ_closure² = Σ over the six LOS of tr(Ω)/2 (first-order variance of the sum of the angles).
  double closure_sigmas = 6.0;
  double closure_floor_rad = 1e-9;  // round-off allowance for noise-free data
  PairSelection pairs = PairSelection::kAll;
};

enum class SetStatus {
  kOk,
  kMissingLos,   // one of the six LOS was not measured
  kDegenerate,   // an interior angle is too small: (nearly) collinear vehicles
  kInconsistent, // closure test failed: the LOS do not form one triangle
  kFamdFailed,   // kSeedEq81 only: eq. 79 violated (or FAMD degenerate)
  kTriadFailed,  // TRIAD's vector pairs parallel (cannot happen after the degeneracy test; kept as a guard)
};
const char* to_string(SetStatus status);

// The six LOS of one triple, named u_<observer>_<target>.
struct TripleLos {
  Vec3 u_c_d1, u_c_d2, u_d1_c, u_d1_d2, u_d2_c, u_d2_d1;
  double sum_half_traces = 0.0;  // Σ tr(Ω)/2 over the six (rad²), for the closure test
};

struct TripleSolution {
  SetStatus status = SetStatus::kMissingLos;
  Quaternion q_d2_d1;  // FAMD
  Quaternion q_c_d1;   // TRIAD
  Quaternion q_c_d2;   // q̄_{c,d1} ⊗ q̄_{d2,d1}⁻¹
  double closure_rad = 0.0;  // ∠c + ∠d1 + ∠d2 − π
  double closure_bound_rad = 0.0;
  double quality = 0.0;      // min sine of the interior angles
  double famd_rho = 0.0;     // −1 for consistent data
};

TripleSolution solve_three_vehicles(const TripleLos& los, const RelativeAttitudeOptions& options = {});

// ---------------------------------------------------------------------------------------------
// A formation of N ≥ 3 vehicles: combinations of three (seed §VI).
//
// Rule: every unordered pair {i, j} takes its relative attitude from one triple {i, j, k}: among
// the triples whose six LOS exist and pass the degeneracy and closure tests, the one with the
// largest geometric quality (smallest interior-angle sine, the factor that limits accuracy); ties
// go to the smallest k. If that triple's solution fails (kSeedEq81 policy), the next one in the
// same order is used. In every triple the formation chief plays the chief if it is a member,
// otherwise the member with the smallest id; d1 < d2 are the others.

enum class PairStatus {
  kOk,
  kNoLos,       // i and j do not see each other both ways
  kNoValidSet,  // no triple containing i and j passed
};
const char* to_string(PairStatus status);

struct PairAttitude {
  VehicleId first = 0;   // first < second
  VehicleId second = 0;
  PairStatus status = PairStatus::kNoValidSet;
  bool valid = false;
  Quaternion q_second_first;  // q̄_{second,first}, q4 ≥ 0
  std::array<VehicleId, 3> vehicle_set{};  // the triple used, {chief, d1, d2} roles
  double quality = 0.0;
  int sets_tried = 0;  // triples whose solution was attempted (1 unless a solution failed)
};

struct SetReport {
  std::array<VehicleId, 3> vehicles{};  // {chief, d1, d2}
  SetStatus status = SetStatus::kMissingLos;
  double quality = 0.0;
  double closure_rad = 0.0;
  bool solved = false;  // solved because some pair chose it
};

struct RelativeAttitudeResult {
  std::vector<VehicleId> vehicles;  // ascending
  std::vector<PairAttitude> pairs;  // (first, second) lexicographic, first < second; kWithChief: those with the chief
  std::vector<SetReport> sets;      // every triple checked (kAll: every triple), lexicographic in sorted ids

  // q̄_ij (attitude of i relative to j) when the pair is valid.
  std::optional<Quaternion> relative(VehicleId i, VehicleId j) const;
  const PairAttitude* pair(VehicleId i, VehicleId j) const;
};

// `vehicles` ascending and unique (std::invalid_argument otherwise); observations whose observer
// or target is not in `vehicles`, or that are not finite, are ignored; of two observations of the
// same ordered pair the first is used. `chief` need not be in `vehicles` (kWithChief: then no pair).
// A pair's result is the same bits under kAll and kWithChief (the same triples, checks and order).
RelativeAttitudeResult determine_relative_attitudes(const std::vector<VehicleId>& vehicles,
                                                    const std::vector<LosObservation>& observations,
                                                    VehicleId chief,
                                                    const RelativeAttitudeOptions& options = {});

// Sign of a quaternion chosen so that q4 ≥ 0 (with q4 = 0, the first non-zero component > 0).
Quaternion canonical(const Quaternion& q);

}  // namespace formsim::coordinator
