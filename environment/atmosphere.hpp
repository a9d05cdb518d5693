#pragma once
// Exponential atmosphere (Vallado, "Fundamentals of Astrodynamics and Applications", Table 8-4):
// ρ(h) = ρ₀ exp(−(h − h₀)/H) with the base altitude h₀, nominal density ρ₀ and scale height H of
// the band h₀ ≤ h < next h₀ (28 bands from 0 to 1000 km; above 1000 km the last band continues).
// Static, no solar or geomagnetic activity: an order-of-magnitude model for drag torques (the
// true density at 500 km varies by ×10 over a solar cycle).
namespace formsim::environment {

// Density, kg/m³, at a geometric altitude above the ellipsoid (m). Throws std::out_of_range for a
// negative or non-finite altitude.
double exponential_density_kg_m3(double altitude_m);

}  // namespace formsim::environment
