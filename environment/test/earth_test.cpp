// Earth shape and frames: Nguyen, §2.4 worked example (with its erratum), ERFA cross-checks,
// Pillet, §3.2 orbit/body frames.
#include "environment/earth.hpp"

#include <erfa.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "environment/orbit.hpp"
#include "environment/test/test_support.hpp"

namespace formsim::environment {
namespace {

// ERFA stores r-matrices row by row (m[row][column]): read them as a row-major map, independently
// of the library's own conversion (earth.cpp), so a transposition there would show here.
Eigen::Matrix3d from_erfa(const double m[3][3]) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&m[0][0]);
}

TEST(SeedEarth, TorontoSiteVector) {
  // Nguyen, Code 2.1/2.2: φ_gd = 43.6532°, λ = −79.2832°, h = 0.076 (km: the toolbox takes km,
  // the comment's "0.076 M" notwithstanding) with R⊕ = 6378.1363 km, e⊕ = 0.081 819 221 456 →
  // [859.52248524, −4541.5945528, 4380.34474178] km. Tolerances: half a unit in each printed digit.
  const Geodetic toronto{43.6532 * kDegToRad, -79.2832 * kDegToRad, 76.0};
  const Eigen::Vector3d r_km = site_position_ecef_m(toronto, kSeedEllipsoid) / 1000.0;
  EXPECT_NEAR(r_km.x(), 859.52248524, 5e-9);
  EXPECT_NEAR(r_km.y(), -4541.5945528, 5e-8);
  EXPECT_NEAR(r_km.z(), 4380.34474178, 5e-9);

  // Erratum: the seed prints S⊕ = R⊕(1 − e⊕)/√(1 − e⊕² sin²φ); its own printed z needs (1 − e⊕²).
  const double s = std::sin(toronto.latitude_rad);
  const double w = std::sqrt(1.0 - kEarthEccentricity * kEarthEccentricity * s * s);
  const double z_printed_formula_km = (6378.1363 * (1.0 - kEarthEccentricity) / w + 0.076) * s;
  EXPECT_GT(std::fabs(z_printed_formula_km - 4380.34474178), 300.0);  // off by ≈ 330 km
}

TEST(Earth, SiteVectorMatchesErfaGd2gce) {
  for (double lat = -90.0; lat <= 90.0; lat += 7.5) {
    for (double lon = -180.0; lon < 180.0; lon += 33.0) {
      for (double h : {-400.0, 0.0, 3.5e3, 7.0e5, 3.6e7}) {
        double xyz[3];
        ASSERT_EQ(eraGd2gce(kWgs84.a_m, kWgs84.f, lon * kDegToRad, lat * kDegToRad, h, xyz), 0);
        const Eigen::Vector3d r = site_position_ecef_m({lat * kDegToRad, lon * kDegToRad, h}, kWgs84);
        // Same closed form; each operation rounds by ≤ ε|r| ≈ 1e-8 m at |r| ≤ 4.2e7 m, and the two
        // codes order a handful of them differently: 1e-7 m.
        EXPECT_NEAR((r - Eigen::Vector3d(xyz[0], xyz[1], xyz[2])).norm(), 0.0, 1e-7);
      }
    }
  }
}

TEST(Earth, GeodeticFromEcefMatchesErfaGc2gde) {
  // The iteration against ERFA's closed-form (Fukushima) inverse, from 5 km below the surface to
  // GEO. Our iteration round-trips to 2e-16 rad; ERFA's closed form is itself off by up to 2.3e-11
  // rad at GEO (1 mm) and 5e-14 rad at 400 km, so the comparison is held to 2 mm along the meridian
  // and the round trip to 1e-14 rad (60 nm).
  for (double lat = -89.5; lat <= 89.5; lat += 4.25) {
    for (double lon = -179.0; lon < 180.0; lon += 47.0) {
      for (double h : {-5.0e3, 0.0, 1.0e3, 4.0e5, 3.6e7}) {
        const Eigen::Vector3d r = site_position_ecef_m({lat * kDegToRad, lon * kDegToRad, h}, kWgs84);
        double xyz[3] = {r.x(), r.y(), r.z()};
        double elong = 0.0, phi = 0.0, height = 0.0;
        ASSERT_EQ(eraGc2gde(kWgs84.a_m, kWgs84.f, xyz, &elong, &phi, &height), 0);
        const Geodetic g = geodetic_from_ecef(r, kWgs84);
        EXPECT_LT(std::fabs(g.latitude_rad - phi) * r.norm(), 2e-3);
        EXPECT_NEAR(wrap_pi(g.longitude_rad - elong), 0.0, 1e-12);
        EXPECT_NEAR(g.height_m, height, 1e-6);
        EXPECT_NEAR(g.latitude_rad, lat * kDegToRad, 1e-14);  // and the round trip
        EXPECT_NEAR(g.height_m, h, 1e-6);
      }
    }
  }
  EXPECT_THROW(geodetic_from_ecef(Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(Earth, GeocentricLatitudeOnTheSurface) {
  for (double lat = -89.0; lat <= 89.0; lat += 1.0) {
    const Eigen::Vector3d r = site_position_ecef_m({lat * kDegToRad, 0.3, 0.0}, kWgs84);
    const double gc = std::atan2(r.z(), std::hypot(r.x(), r.y()));
    EXPECT_NEAR(geocentric_latitude_rad(lat * kDegToRad), gc, 1e-14);
    EXPECT_NEAR(geodetic_latitude_rad(gc), lat * kDegToRad, 1e-14);
    EXPECT_NEAR(ellipsoid_radius_m(gc), r.norm(), 1e-7);
  }
  // The classic value: at 45° geodetic, geocentric latitude is 11.5′ less (44.8076°).
  EXPECT_NEAR(geocentric_latitude_rad(45.0 * kDegToRad) * kRadToDeg, 44.80757678, 1e-8);
}

TEST(Earth, RigorousRotationIsErfaAndEqualsTheEquinoxRoute) {
  const JulianDate tt{2459663.0, 0.0021896297};
  const JulianDate ut1{2459663.0, 0.0013888889};
  double m[3][3];
  eraC2t06a(tt.jd1, tt.jd2, ut1.jd1, ut1.jd2, 1e-6, 2e-6, m);
  EXPECT_EQ(itrs_from_gcrs(tt, ut1, 1e-6, 2e-6), from_erfa(m));
  // CIO route (eraC2t06a) vs equinox route R3(GAST)·NPB (eraGst06a, eraPnm06a) without polar
  // motion: the IAU 2006/2000A models make them agree to a few µas (1e-10 rad).
  const Eigen::Matrix3d cio = itrs_from_gcrs(tt, ut1);
  const double gast = eraGst06a(ut1.jd1, ut1.jd2, tt.jd1, tt.jd2);
  const Eigen::Matrix3d equinox = ecef_from_eci_simple(gast) * tod_from_gcrs(tt);
  EXPECT_LT((cio - equinox).cwiseAbs().maxCoeff(), 1e-10);
  // Orthonormal.
  EXPECT_LT((cio * cio.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  eraPmat06(tt.jd1, tt.jd2, m);
  EXPECT_EQ(mod_from_gcrs(tt), from_erfa(m));
}

TEST(Earth, SimpleRotationIsGmstAboutZ) {
  const Eigen::Matrix3d r = ecef_from_eci_simple(0.5 * kPi);
  // The frame turns +90°: the inertial x axis appears at −y of the Earth-fixed frame.
  EXPECT_LT((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((r * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(Earth, NorthEastDown) {
  const Eigen::Matrix3d ned = ned_from_ecef(0.0, 0.0);
  EXPECT_LT((ned * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);  // north
  EXPECT_LT((ned * Eigen::Vector3d::UnitY() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);  // east
  EXPECT_LT((ned * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15); // up
  const Eigen::Matrix3d m = ned_from_ecef(0.7, -2.1);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-15);
}

TEST(SeedFrames, OrbitFrameOfSeed002) {
  // Pillet, §3.2.3: x toward the motion, z toward the Earth's centre, y completing the triad.
  // At the Santos initial condition (apoapsis, v ⊥ r) x is exactly v̂.
  const OrbitState s = seed001_initial_state();
  const Eigen::Matrix3d m = orbit_from_eci(s.r_eci_m, s.v_eci_m_s);
  EXPECT_LT((m.row(0).transpose() - s.v_eci_m_s.normalized()).norm(), 1e-15);
  EXPECT_LT((m.row(2).transpose() + s.r_eci_m.normalized()).norm(), 1e-15);
  EXPECT_LT((m * m.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-15);
  // y is opposite the orbit normal.
  EXPECT_LT((m.row(1).transpose() + s.r_eci_m.cross(s.v_eci_m_s).normalized()).norm(), 1e-15);
  // Off apoapsis x leans from v̂ by the flight-path angle but stays ⊥ r.
  const OrbitState later = propagate_kepler(s, 1000.0);
  const Eigen::Matrix3d m2 = orbit_from_eci(later.r_eci_m, later.v_eci_m_s);
  EXPECT_NEAR(m2.row(0).dot(later.r_eci_m), 0.0, 1e-6);
  EXPECT_GT(m2.row(0).dot(later.v_eci_m_s), 0.0);
  EXPECT_THROW(orbit_from_eci(s.r_eci_m, 2.0 * s.r_eci_m), std::invalid_argument);
}

TEST(SeedFrames, BodyFrameFromOrbitFrame) {
  // Pillet, §3.2.4: body x front, z down. Zero angles: body = orbit frame.
  EXPECT_LT((body_from_orbit_321(0, 0, 0) - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  // Pitch up by 10°: the nose (body x) expressed in the orbit frame rises toward −z (away from
  // the Earth).
  const Eigen::Matrix3d b = body_from_orbit_321(0.0, 10.0 * kDegToRad, 0.0);
  const Eigen::Vector3d nose_in_orbit = b.transpose() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose_in_orbit.z(), -std::sin(10.0 * kDegToRad), 1e-15);
  // 3-2-1 composition and orthonormality.
  const Eigen::Matrix3d c = body_from_orbit_321(0.3, -0.2, 1.1);
  EXPECT_LT((c - frame_rotation_x(0.3) * frame_rotation_y(-0.2) * frame_rotation_z(1.1)).norm(), 1e-15);
  EXPECT_NEAR(c.determinant(), 1.0, 1e-15);
  // Passive rotations are the transposes of Eigen's active ones.
  const Eigen::Matrix3d active = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((frame_rotation_y(0.4) - active.transpose()).norm(), 1e-15);
}

TEST(Earth, EarthDirection) {
  const Eigen::Vector3d d = earth_direction_eci(Eigen::Vector3d(7.0e6, 0.0, 0.0));
  EXPECT_EQ(d, Eigen::Vector3d(-1.0, 0.0, 0.0));
  EXPECT_THROW(earth_direction_eci(Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::environment
