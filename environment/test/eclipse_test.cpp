// Eclipse: the Santos occultation condition (eq. 11, corrected) and the conical model, against
// geometry done independently (numerical integration over the solar disk, analytic areas).
#include "environment/eclipse.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "environment/orbit.hpp"
#include "environment/sun.hpp"

namespace formsim::environment {
namespace {

const Eigen::Vector3d kSun(kAstronomicalUnitM, 0.0, 0.0);  // Santos, §VIII: 21 March, Sun on +x

TEST(SeedEclipse, OccultationConditionOfEq11) {
  // Behind the Earth on the anti-Sun line: occulted. In front, or beside the shadow: not.
  EXPECT_TRUE(occulted_seed001(Eigen::Vector3d(-7000e3, 0, 0), kSun));
  EXPECT_TRUE(occulted_seed001(Eigen::Vector3d(-7000e3, 6000e3, 0), kSun));
  EXPECT_FALSE(occulted_seed001(Eigen::Vector3d(-7000e3, 6400e3, 0), kSun));
  EXPECT_FALSE(occulted_seed001(Eigen::Vector3d(7000e3, 0, 0), kSun));
  EXPECT_FALSE(occulted_seed001(Eigen::Vector3d(0, 7000e3, 0), kSun));
  // The printed eq. 11, d = r − (ŝ·r̂) r, makes |d| = 2|r| behind the Earth and would never see
  // the shadow there — the garbled form cannot be what the seed means.
  const Eigen::Vector3d r(-7000e3, 0, 0);
  const Eigen::Vector3d s_hat = kSun.normalized();
  const Eigen::Vector3d printed_d = r - s_hat.dot(r.normalized()) * r;
  EXPECT_GT(printed_d.norm(), kEarthEquatorialRadiusM);
}

TEST(Eclipse, CapOverlapFormula) {
  // Hemispheres: the overlap is a lune of area 2(π − d).
  for (double d : {0.3, 1.0, 2.5}) {
    EXPECT_NEAR(cap_overlap_sr(kHalfPi, kHalfPi, d), 2.0 * (kPi - d), 1e-12);
  }
  // Small equal caps tend to the planar lens 2r² acos(d/2r) − (d/2)√(4r² − d²) (relative error
  // O(r²) = 1e-6 here).
  const double r = 1e-3;
  const double d = 1.2e-3;
  const double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
  EXPECT_NEAR(cap_overlap_sr(r, r, d) / lens, 1.0, 1e-5);
  // Containment and separation.
  EXPECT_NEAR(cap_overlap_sr(0.1, 0.5, 0.2), 4 * kPi * std::pow(std::sin(0.05), 2), 1e-15);
  EXPECT_EQ(cap_overlap_sr(0.1, 0.2, 0.31), 0.0);
}

// Visible fraction of the solar disk by direct numerical integration: equal-solid-angle cells over
// the Sun's cap; a cell is hidden when its direction is within the Earth's angular radius.
double fraction_by_integration(const Eigen::Vector3d& r_sat, const Eigen::Vector3d& r_sun) {
  const Eigen::Vector3d to_sun = (r_sun - r_sat).normalized();
  const double alpha_s = std::asin(kSunRadiusM / (r_sun - r_sat).norm());
  const double alpha_e = std::asin(kEarthEquatorialRadiusM / r_sat.norm());
  const Eigen::Vector3d to_earth = (-r_sat).normalized();
  const Eigen::Vector3d e1 = to_sun.unitOrthogonal();
  const Eigen::Vector3d e2 = to_sun.cross(e1);
  const int rings = 1500;
  const int sectors = 1500;
  const double u_max = 1.0 - std::cos(alpha_s);
  const double cos_e = std::cos(alpha_e);
  long visible = 0;
  for (int i = 0; i < rings; ++i) {
    const double u = (i + 0.5) / rings * u_max;
    const double ct = 1.0 - u;
    const double st = std::sqrt(u * (2.0 - u));
    for (int j = 0; j < sectors; ++j) {
      const double p = (j + 0.5) / sectors * kTwoPi;
      const Eigen::Vector3d dir = ct * to_sun + st * (std::cos(p) * e1 + std::sin(p) * e2);
      if (dir.dot(to_earth) < cos_e) {
        ++visible;
      }
    }
  }
  return static_cast<double>(visible) / (static_cast<double>(rings) * sectors);
}

TEST(Eclipse, ConicalFractionAgainstNumericalIntegration) {
  // Through the penumbra of a 400 km circular orbit (Sun on +x, spacecraft near −x): the closed-form
  // cap overlap against 2.25 million equal-area cells. The cells cut by the limb are ≈ 1500 × 2 of
  // weight 4.4e-7 each, with random signs: 1e-3 bounds the integration error.
  const double r = 6778e3;
  int penumbra = 0;
  for (double y = 6.30e6; y < 6.46e6; y += 2.0e3) {
    const Eigen::Vector3d sat(-std::sqrt(r * r - y * y), y, 0.0);
    const Illumination ill = illumination_conical(sat, kSun);
    if (ill.region == ShadowRegion::kPenumbra) {
      ++penumbra;
      EXPECT_NEAR(ill.fraction, fraction_by_integration(sat, kSun), 1e-3) << y;
    }
  }
  EXPECT_GE(penumbra, 5);
}

TEST(Eclipse, RegionsAndMonotonicTransition) {
  EXPECT_EQ(illumination_conical(Eigen::Vector3d(7000e3, 0, 0), kSun).region, ShadowRegion::kSunlit);
  EXPECT_EQ(illumination_conical(Eigen::Vector3d(7000e3, 0, 0), kSun).fraction, 1.0);
  EXPECT_EQ(illumination_conical(Eigen::Vector3d(-7000e3, 0, 0), kSun).region, ShadowRegion::kUmbra);
  EXPECT_EQ(illumination_conical(Eigen::Vector3d(-7000e3, 0, 0), kSun).fraction, 0.0);
  // Far behind the Earth, beyond the umbra's tip (1.38e9 m), the Earth is smaller than the Sun.
  EXPECT_EQ(illumination_conical(Eigen::Vector3d(-2.0e9, 0, 0), kSun).region, ShadowRegion::kAntumbra);
  const double annular = illumination_conical(Eigen::Vector3d(-2.0e9, 0, 0), kSun).fraction;
  EXPECT_GT(annular, 0.0);
  EXPECT_LT(annular, 1.0);
  // Walking out of the shadow the fraction never decreases.
  double previous = -1.0;
  for (double y = 6.0e6; y < 6.6e6; y += 500.0) {
    const double f = illumination_conical(Eigen::Vector3d(-6.778e6, y, 0), kSun).fraction;
    EXPECT_GE(f, previous - 1e-15);
    previous = f;
  }
  EXPECT_EQ(previous, 1.0);
  EXPECT_THROW(illumination_conical(Eigen::Vector3d(6.0e6, 0, 0), kSun), std::invalid_argument);
  EXPECT_STREQ(to_string(ShadowRegion::kPenumbra), "penumbra");
}

TEST(SeedEclipse, CylindricalShadowLiesBetweenUmbraAndPenumbraOnTheSeedOrbit) {
  // Over one period of the Santos orbit (equatorial, Sun on +x), the time the cylindrical model
  // (eq. 11) reports occultation is longer than the conical umbra and shorter than umbra +
  // penumbra, since the cylinder lies between the two cones.
  const OrbitState s0 = seed001_initial_state();
  const double period = orbital_period_s(elements_from_state(s0).a_m);
  const double dt = 1.0;
  double cylinder = 0.0;
  double umbra = 0.0;
  double any_shadow = 0.0;
  for (double t = 0.0; t < period; t += dt) {
    const OrbitState s = propagate_kepler(s0, t);
    const Illumination ill = illumination_conical(s.r_eci_m, kSun);
    cylinder += occulted_seed001(s.r_eci_m, kSun) ? dt : 0.0;
    umbra += ill.region == ShadowRegion::kUmbra ? dt : 0.0;
    any_shadow += ill.fraction < 1.0 ? dt : 0.0;
  }
  EXPECT_GT(umbra, 1000.0);  // ≈ 35 min of eclipse per 2.4 h orbit
  EXPECT_GT(cylinder, umbra);
  EXPECT_LT(cylinder, any_shadow);
}

}  // namespace
}  // namespace formsim::environment
