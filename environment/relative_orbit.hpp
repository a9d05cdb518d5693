#pragma once
// Relative orbits in the chief's LVLH (Hill) frame: x̂ = r̂ (radial), ŷ = ĥ × r̂ (along-track),
// ẑ = ĥ (orbit normal), rotating at ω = ‖h‖/r² about ẑ (exact for a Keplerian chief).
//
//   r_d = r_c + R ρ,   v_d = v_c + R (ρ̇ + ω × ρ)      (transport theorem; R = eci_from_lvlh)
//
// Bounded relative motion: in two-body, equal specific energies give equal semi-major axes, hence
// equal periods, and the relative orbit closes every period (Alfriend et al., "Spacecraft Formation
// Flying", §5: the energy-matching condition; for a circular chief and small ρ it reduces to the
// Clohessy–Wiltshire no-drift condition ẏ₀ = −2 n x₀). With J2 or other perturbations the
// relative motion drifts as physics gives; callers report it. ECI components, SI units.
#include <Eigen/Core>

#include "environment/constants.hpp"
#include "environment/orbit.hpp"

namespace formsim::environment {

struct RelativeState {
  Eigen::Vector3d rho_lvlh_m = Eigen::Vector3d::Zero();        // deputy − chief, LVLH components
  Eigen::Vector3d rho_dot_lvlh_m_s = Eigen::Vector3d::Zero();  // its rate seen in the rotating frame
};

// Columns are the LVLH axes in ECI. Throws std::invalid_argument for r ∥ v (no orbit plane).
Eigen::Matrix3d eci_from_lvlh(const OrbitState& chief);
OrbitState deputy_from_relative(const OrbitState& chief, const RelativeState& relative);
RelativeState relative_from_deputy(const OrbitState& chief, const OrbitState& deputy);

// The deputy with its velocity changed along the chief's along-track axis ŷ by the smallest
// amount that makes its two-body specific energy equal the chief's (no secular drift in
// two-body). Throws std::invalid_argument when no along-track change reaches that energy.
OrbitState without_drift(const OrbitState& chief, const OrbitState& deputy, double mu_m3_s2 = kEarthGmM3_S2);

}  // namespace formsim::environment
