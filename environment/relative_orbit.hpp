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

// Relative orbital elements: the deputy's classical elements minus the chief's (Alfriend et al.,
// "Spacecraft Formation Flying", §2.6, the "orbital element differences"): δa, δe, δi, δΩ, δω and
// the mean-anomaly difference δM. For a near-circular chief of semi-major axis a, to first order:
// radial amplitude a δe and along-track 2 a δe (the Clohessy–Wiltshire 2:1 ellipse), cross-track
// amplitude a √(δi² + sin² i δΩ²), along-track offset a (δω + δM + cos i δΩ); δa = 0 is the two-body
// no-drift condition (equal energies). The chief's elements follow the singular-case conventions of
// elements_from_state (circular: ω = 0, ν the argument of latitude).
struct RelativeElements {
  double da_m = 0.0;
  double de = 0.0;
  double di_rad = 0.0;
  double draan_rad = 0.0;
  double darg_periapsis_rad = 0.0;
  double dmean_anomaly_rad = 0.0;
};
// Throws std::invalid_argument when the deputy's elements are not an elliptic orbit (e outside
// [0, 1), a ≤ 0, i outside [0, π]).
OrbitState deputy_from_relative_elements(const OrbitState& chief, const RelativeElements& d,
                                         double mu_m3_s2 = kEarthGmM3_S2);
double mean_anomaly_from_true(double true_anomaly_rad, double e);
double true_anomaly_from_mean(double mean_anomaly_rad, double e);

}  // namespace formsim::environment
