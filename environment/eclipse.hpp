#pragma once
// Eclipses by a spherical Earth: the Santos occultation condition (eq. 11, point Sun,
// cylindrical shadow) and a conical umbra/penumbra model giving the visible fraction of the solar
// disk (sun sensors, solar power).
//
// Santos, eq. 11 as printed, d = r − (ŝ·r̂) r, is garbled; the normal component of r to the
// Earth–Sun line is d = r − (ŝ·r) ŝ, ŝ = s_p/|s_p|. Occultation: R⊕ > |d| and X > P, with X the
// Sun → spacecraft and P the Sun → Earth distance.

#include <Eigen/Core>

#include "environment/constants.hpp"

namespace formsim::environment {

// r_sat_m, r_sun_m: geocentric, same frame.
bool occulted_seed001(const Eigen::Vector3d& r_sat_m, const Eigen::Vector3d& r_sun_m,
                      double earth_radius_m = kEarthEquatorialRadiusM);

enum class ShadowRegion { kSunlit, kPenumbra, kUmbra, kAntumbra };
const char* to_string(ShadowRegion region);

struct Illumination {
  double fraction = 1.0;  // visible fraction of the solar disk (uniform disk), [0, 1]
  ShadowRegion region = ShadowRegion::kSunlit;
  double sun_angular_radius_rad = 0.0;
  double earth_angular_radius_rad = 0.0;
  double separation_rad = 0.0;  // angle between the Sun's and the Earth's centres seen from r_sat
};

// Conical model: the Sun and the Earth are disks of angular radius asin(R/d) seen from the
// spacecraft; the hidden part is the exact overlap of the two spherical caps (no small-angle or
// planar approximation). Throws std::invalid_argument inside the Earth.
Illumination illumination_conical(const Eigen::Vector3d& r_sat_m, const Eigen::Vector3d& r_sun_m,
                                  double earth_radius_m = kEarthEquatorialRadiusM,
                                  double sun_radius_m = kSunRadiusM);

// Convenience for sensors: just the fraction.
double illuminated_fraction(const Eigen::Vector3d& r_sat_m, const Eigen::Vector3d& r_sun_m);

// Solid-angle overlap of two spherical caps (angular radii r1, r2 ≤ π/2, centre separation d, rad),
// sr. Throws invalid_argument outside that domain.
double cap_overlap_sr(double r1_rad, double r2_rad, double d_rad);

}  // namespace formsim::environment
