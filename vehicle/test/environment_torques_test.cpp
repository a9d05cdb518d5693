// Disturbance torques against closed forms: a flat plate normal to the Sun (absorbing, specular,
// diffuse), the far face dark, the eclipse gate, drag on a plate normal to the flow with a
// centre-of-pressure offset, co-rotating air, and the residual dipole (zero when aligned).
#include "vehicle/environment_torques.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "environment/atmosphere.hpp"
#include "environment/constants.hpp"

namespace formsim::vehicle {
namespace {

FlatPanel plate(const Vec3& n, double area, const Vec3& c, double spec = 0.0, double diff = 0.0) {
  FlatPanel p;
  p.normal_body = n;
  p.area_m2 = area;
  p.centre_body_m = c;
  p.specular = spec;
  p.diffuse = diff;
  return p;
}

TEST(SolarPressure, AtOneAstronomicalUnitAndInEclipse) {
  // Φ/c = 1361 / 299 792 458 = 4.5398e-6 N/m² (Montenbruck & Gill quote 4.56e-6 for 1367 W/m²).
  EXPECT_NEAR(solar_pressure_n_m2(environment::kAstronomicalUnitM, 1.0), 4.5398e-6, 1e-10);
  EXPECT_NEAR(solar_pressure_n_m2(2.0 * environment::kAstronomicalUnitM, 1.0), 4.5398e-6 / 4.0, 1e-10);
  EXPECT_EQ(solar_pressure_n_m2(environment::kAstronomicalUnitM, 0.0), 0.0);  // umbra: no torque
}

TEST(SolarPressure, FlatPlateNormalToTheSun) {
  const double p = 4.5e-6;
  const Vec3 s = Vec3::UnitX();
  // Black plate: F = −P A ŝ. Perfect mirror: F = −2 P A n̂. Lambertian: F = −P A (1 + 2/3) n̂.
  EXPECT_NEAR((srp_force_body_n({plate(s, 2.0, Vec3::Zero())}, s, p) - (-p * 2.0 * s)).norm(), 0.0, 1e-20);
  EXPECT_NEAR((srp_force_body_n({plate(s, 2.0, Vec3::Zero(), 1.0)}, s, p) - (-2.0 * p * 2.0 * s)).norm(), 0.0, 1e-20);
  EXPECT_NEAR((srp_force_body_n({plate(s, 2.0, Vec3::Zero(), 0.0, 1.0)}, s, p) - (-p * 2.0 * (5.0 / 3.0) * s)).norm(), 0.0, 1e-20);
  // Torque = c × F with the centre of pressure 0.3 m along y: τ = 0.3 ŷ × (−P A x̂) = +0.3 P A ẑ.
  const Vec3 t = srp_torque_body_nm({plate(s, 2.0, Vec3(0, 0.3, 0))}, s, p);
  EXPECT_NEAR((t - Vec3(0, 0, 0.3 * p * 2.0)).norm(), 0.0, 1e-20);
  // The dark side gives nothing; a plate at 60° gets cos 60° of the flux.
  EXPECT_EQ(srp_force_body_n({plate(-s, 2.0, Vec3::Zero())}, s, p).norm(), 0.0);
  const Vec3 n60(std::cos(environment::kPi / 3), std::sin(environment::kPi / 3), 0.0);
  EXPECT_NEAR((srp_force_body_n({plate(n60, 2.0, Vec3::Zero())}, s, p) - (-p * 2.0 * 0.5 * s)).norm(), 0.0, 1e-20);
}

TEST(Drag, PlateNormalToTheFlowAndCoRotatingAir) {
  // F = −½ ρ C_D A v² v̂ at 500 km (ρ = 6.967e-13 kg/m³, Vallado Table 8-4), v = 7.6 km/s, A = 0.5 m²,
  // C_D = 2.2: 2.2e-5 N; with the centre of pressure 0.1 m off the CoM: 2.2e-6 N·m.
  const double rho = environment::exponential_density_kg_m3(500e3);
  const Vec3 v(7600.0, 0.0, 0.0);
  const Vec3 f = drag_force_body_n({plate(Vec3::UnitX(), 0.5, Vec3::Zero())}, v, rho, 2.2);
  EXPECT_NEAR(f.x(), -0.5 * rho * 2.2 * 0.5 * 7600.0 * 7600.0, 1e-18);
  EXPECT_NEAR(f.tail<2>().norm(), 0.0, 1e-25);
  const Vec3 t = drag_torque_body_nm({plate(Vec3::UnitX(), 0.5, Vec3(0, 0, 0.1))}, v, rho, 2.2);
  EXPECT_NEAR(t.y(), 0.1 * f.x(), 1e-22);  // τ = 0.1 ẑ × F x̂ = 0.1 F ŷ
  EXPECT_EQ(drag_force_body_n({plate(-Vec3::UnitX(), 0.5, Vec3::Zero())}, v, rho, 2.2).norm(), 0.0);  // wake side
  // Co-rotating air at the equator, prograde: v_rel = v − ω⊕ r (465 m/s at 6378 km).
  const Vec3 vr = air_relative_velocity_eci_m_s(Vec3(6378e3, 0, 0), Vec3(0, 7600, 0));
  EXPECT_NEAR(vr.y(), 7600.0 - environment::kEarthRotationRateRad_S * 6378e3, 1e-9);
}

TEST(ResidualDipole, AlignedGivesZeroPerpendicularGivesTheProduct) {
  const Vec3 b(2e-5, -1e-5, 3e-5);
  EXPECT_NEAR(dipole_torque_body_nm(0.4 * b.normalized(), b).norm(), 0.0, 1e-20);
  const Vec3 m = 0.4 * b.unitOrthogonal();
  EXPECT_NEAR(dipole_torque_body_nm(m, b).norm(), 0.4 * b.norm(), 1e-18);
}

TEST(EnvironmentTorques, PanelsAreValidated) {
  EXPECT_THROW(validate({plate(Vec3::Zero(), 1.0, Vec3::Zero())}), std::invalid_argument);
  EXPECT_THROW(validate({plate(Vec3::UnitX(), -1.0, Vec3::Zero())}), std::invalid_argument);
  EXPECT_THROW(validate({plate(Vec3::UnitX(), 1.0, Vec3::Zero(), 0.7, 0.5)}), std::invalid_argument);
  EXPECT_NO_THROW(validate({plate(Vec3::UnitX(), 1.0, Vec3::Zero(), 0.5, 0.5)}));
}

}  // namespace
}  // namespace formsim::vehicle
