// Exponential atmosphere: the table's own points, the closed form inside a band, near-continuity at
// the band edges, and the order of magnitude against the U.S. Standard Atmosphere 1976.
#include "environment/atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace formsim::environment {
namespace {

TEST(ExponentialAtmosphere, TablePointsAndClosedForm) {
  EXPECT_DOUBLE_EQ(exponential_density_kg_m3(0.0), 1.225);
  EXPECT_DOUBLE_EQ(exponential_density_kg_m3(500e3), 6.967e-13);
  EXPECT_DOUBLE_EQ(exponential_density_kg_m3(400e3), 3.725e-12);
  // Inside the 500–600 km band: ρ₀ exp(−Δh/H), Δh = 50 km, H = 63.822 km.
  EXPECT_NEAR(exponential_density_kg_m3(550e3), 6.967e-13 * std::exp(-50.0 / 63.822), 1e-25);
  // Above 1000 km the last band continues.
  EXPECT_NEAR(exponential_density_kg_m3(1100e3), 3.019e-15 * std::exp(-100.0 / 268.0), 1e-27);
}

TEST(ExponentialAtmosphere, BandsNearlyMeetAtTheirEdges) {
  // The table is built so that each band's extrapolation reaches the next band's ρ₀ within a few
  // per cent (the largest step, 25 km, is 8 %); a typo in a constant would show as a jump of ×2+.
  const double edges_km[] = {25, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 180, 200, 250,
                             300, 350, 400, 450, 500, 600, 700, 800, 900, 1000};
  for (double e : edges_km) {
    const double below = exponential_density_kg_m3(e * 1e3 - 1e-3);
    const double at = exponential_density_kg_m3(e * 1e3);
    EXPECT_LT(std::fabs(below / at - 1.0), 0.10) << e << " km";
  }
}

TEST(ExponentialAtmosphere, OrderOfMagnitudeOfTheStandardAtmosphere) {
  // U.S. Standard Atmosphere 1976: 5.215e-13 kg/m³ at 500 km, 2.803e-12 at 400 km (a different,
  // temperature-profile model; the exponential table is from CIRA-72 at mean activity): within ×1.5.
  EXPECT_LT(std::fabs(std::log(exponential_density_kg_m3(500e3) / 5.215e-13)), std::log(1.5));
  EXPECT_LT(std::fabs(std::log(exponential_density_kg_m3(400e3) / 2.803e-12)), std::log(1.5));
}

TEST(ExponentialAtmosphere, BadAltitudesAreErrors) {
  EXPECT_THROW(exponential_density_kg_m3(-1.0), std::out_of_range);
  EXPECT_THROW(exponential_density_kg_m3(std::numeric_limits<double>::quiet_NaN()), std::out_of_range);
}

}  // namespace
}  // namespace formsim::environment
