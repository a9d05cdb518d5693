#pragma once
// Attitudes of a group, Santos, §VII: the converse attitude and the average attitude.
// Quaternions in the convention of vehicle/attitude.hpp (q̄ = [q1 q2 q3 q4], A(q̄) maps ECI → body).
#include <vector>

#include "vehicle/attitude.hpp"

namespace formsim::coordinator {

// The converse attitude of a vehicle whose two partners are at q̄_a and q̄_b (seed §VII with the
// docs/REFERENCES.md erratum): the half-way rotation from q̄_a to q̄_b applied to q̄_a,
//   q̄_ba = q̄_b ⊗ q̄_a⁻¹ (sign with q4 ≥ 0, the shorter way),  θ = 2 arccos(q_ba,4),  e = q_ba/‖q_ba‖,
//   q̄_half = [e sin(θ/4), cos(θ/4)],  q̄_con = q̄_half ⊗ q̄_a.
// For SV1 of the seed: converse_attitude(q̄2, q̄3). Equidistant from both, at half their separation
// (= slerp(q̄_a, q̄_b, ½)). Result canonical (q4 ≥ 0).
vehicle::Quaternion converse_attitude(const vehicle::Quaternion& q_a, const vehicle::Quaternion& q_b);

// Normalised quaternion average Q = Σ s_i q̄_i, q̄ = Q/‖Q‖ (seed §VII, q̄_w), where each sign
// s_i = ±1 makes s_i q̄_i · q̄_0 ≥ 0 (q̄_0 = the first input): q̄ and −q̄ are the same attitude, and
// without the alignment an input could cancel instead of add. The result is canonical (q4 ≥ 0), so
// it is bit-identical whatever the signs of the inputs (negation is exact in IEEE 754; the one
// exception is an input exactly orthogonal to q̄_0, i.e. 180° away, whose sign is then arbitrary). It is the chordal L2 mean, close to the
// geodesic mean for clustered attitudes; if ‖Q‖ < 1e-9 (inputs cancel) the first input is returned.
// Empty input: identity.
vehicle::Quaternion average_attitude(const std::vector<vehicle::Quaternion>& q);

// Largest angle_between over all pairs (rad); 0 for fewer than two attitudes.
double max_pairwise_separation(const std::vector<vehicle::Quaternion>& q);

}  // namespace formsim::coordinator
