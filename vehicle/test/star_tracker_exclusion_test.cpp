// Star-tracker exclusion cones: the angles from the boresight to the Sun, the Earth's limb and the
// Moon (closed forms), a reading invalid exactly inside a cone, and the same noise draws either way.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "environment/constants.hpp"
#include "vehicle/attitude.hpp"
#include "vehicle/random.hpp"
#include "vehicle/sensors.hpp"

namespace formsim::vehicle {
namespace {

constexpr double kDeg = 0.017453292519943295;

TEST(StarTrackerExclusion, AnglesFromTheBoresight) {
  StarTrackerParams p;  // boresight body +z; identity attitude: boresight along ECI +z
  p.sun_exclusion_rad = 30.0 * kDeg;
  p.earth_exclusion_rad = 20.0 * kDeg;
  p.moon_exclusion_rad = 10.0 * kDeg;
  const double r = 2.0 * environment::kEarthEquatorialRadiusM;  // the Earth's disk: 30° radius
  const Vec3 pos(r, 0, 0);
  const double far = 1.5e11;
  for (double a_deg : {10.0, 29.9, 30.1, 60.0}) {
    const Vec3 sun = pos + far * Vec3(std::sin(a_deg * kDeg), 0, std::cos(a_deg * kDeg));
    const StarTrackerExclusion e = star_tracker_exclusion(p, Quaternion(), pos, sun, Vec3::Constant(NAN));
    EXPECT_NEAR(e.sun_angle_rad, a_deg * kDeg, 1e-9);
    EXPECT_EQ(e.blinded, a_deg < 30.0) << a_deg;  // the Earth's limb is 90° − 30° = 60° away: only the Sun counts
    EXPECT_NEAR(e.earth_limb_angle_rad, 60.0 * kDeg, 1e-12);
    EXPECT_TRUE(std::isnan(e.moon_angle_rad));
  }
  // Looking at the Earth's centre: the limb is 30° on the other side (negative: inside the disk).
  const Quaternion down(0.0, std::sin(-kDeg * 45.0), 0.0, std::cos(-kDeg * 45.0));  // boresight → −x
  const StarTrackerExclusion d = star_tracker_exclusion(p, down, pos, pos + far * Vec3::UnitZ(), Vec3::Constant(NAN));
  EXPECT_NEAR((attitude_matrix(down).transpose() * Vec3::UnitZ() - (-Vec3::UnitX())).norm(), 0.0, 1e-15);
  EXPECT_NEAR(d.earth_limb_angle_rad, -30.0 * kDeg, 1e-12);
  EXPECT_TRUE(d.blinded);
  // The Moon 5° from the boresight blinds; without a Moon model (NaN) its cone is not applied.
  const Vec3 moon = pos + 3.8e8 * Vec3(std::sin(5 * kDeg), 0, std::cos(5 * kDeg));
  EXPECT_TRUE(star_tracker_exclusion(p, Quaternion(), pos, pos - far * Vec3::UnitZ(), moon).blinded);
  EXPECT_FALSE(star_tracker_exclusion(p, Quaternion(), pos, pos - far * Vec3::UnitZ(), Vec3::Constant(NAN)).blinded);
}

TEST(StarTrackerExclusion, BlindedReadingIsInvalidAndTheStreamUnchanged) {
  StarTracker a(StarTrackerParams{}, Rng(5));
  StarTracker b(StarTrackerParams{}, Rng(5));
  const Quaternion q = Quaternion(0.1, 0.2, 0.3, 0.9).normalized();
  EXPECT_FALSE(a.measure(q, true).valid);
  (void)b.measure(q);
  const StarTrackerReading ra = a.measure(q, false);
  const StarTrackerReading rb = b.measure(q);
  ASSERT_TRUE(ra.valid);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ra.q_body_eci[i], rb.q_body_eci[i]);  // same draws after a blinded tick
  StarTrackerParams bad;
  bad.sun_exclusion_rad = -1.0;
  EXPECT_THROW(StarTracker(bad, Rng(1)), std::invalid_argument);
}

TEST(SunSensorAlbedo, LambertianEarthClosedForms) {
  // Above the subsolar point at r = 2 R⊕: f = a (R⊕/r)² = 0.3/4 = 0.075, toward the Earth, i.e.
  // opposite the Sun: the measured direction stays on the Sun (it is shortened, not turned). At
  // the terminator (ψ = 90°) f = a/8 and the Earth is 90° from the Sun: the direction turns by
  // atan(f) = 2.15°. Over the night side f = 0.
  const double r = 2.0 * environment::kEarthEquatorialRadiusM;
  const Vec3 sun = 1.5e11 * Vec3::UnitX();
  EXPECT_NEAR(earth_albedo_ratio(Vec3(r, 0, 0), sun, 0.3), 0.075, 1e-12);
  EXPECT_NEAR(earth_albedo_ratio(Vec3(-r, 0, 0), sun, 0.3), 0.0, 1e-12);
  EXPECT_NEAR(earth_albedo_ratio(Vec3(0, r, 0), sun, 0.3), 0.0375, 1e-12);
  const Vec3 biased = albedo_biased_sun_direction(Vec3(0, r, 0), sun, 0.3);
  const Vec3 direct = (sun - Vec3(0, r, 0)).normalized();
  EXPECT_NEAR(std::acos(biased.dot(direct)), std::atan(0.0375 * std::sqrt(1.0 - direct.y() * direct.y()) /
                                                       (1.0 - 0.0375 * direct.dot(Vec3(0, 1, 0)))),
              1e-9);
  EXPECT_NEAR(std::acos(biased.dot(direct)) / kDeg, 2.15, 0.01);
  EXPECT_EQ(albedo_biased_sun_direction(Vec3(0, r, 0), sun, 0.0), direct);
}

}  // namespace
}  // namespace formsim::vehicle
