#pragma once
// Monte-Carlo dispersions: the [dispersions] table of a scenario (DispersionSpec, scenario.hpp) and
// the per-run draw.
//
//   [dispersions]
//   inertia_percent = 5            # J_ii × (1 + 0.05 g), each moment its own g
//   inertia_product_kg_m2 = 0.05   # J_ij + 0.05 g (i < j), symmetric
//   initial_attitude_deg = 2       # q₀ ← δq(a) ⊗ q₀, a ~ N(0, (2°)² I)
//   initial_rate_deg_s = 0.5       # ω₀ + N(0, (0.5°/s)² I)
//   sensor_noise_percent = 10      # σ of the Sun, horizon, star-tracker sensors and the gyro (σ_v, σ_u)
//   thruster_magnitude_percent = 3 # T_max
//   sensor_misalignment_deg = 0.1  # Sun and horizon sensor axes: δq(a) ⊗ q_sensor_body, a ~ N(0, σ² I)
//   star_tracker_misalignment_deg = 0.02  # tracker axes δq(a) ⊗ body: each reading off by δq(a)
//   gyro_misalignment_deg = 0.05   # gyro axes: it reads A(δq(a)) ω
//   wheel_friction_percent = 10    # Coulomb M_c and viscous f (eq. 7), each its own factor
//   beacon_noise_percent = 10      # σ_m of the LOS (beacon) sensor, eq. 57
//   formation_offset_m = 2         # initial position r_eci + N(0, (2 m)² I), velocity kept
//
// They disperse the TRUTH (the plant); the onboard models keep the nominal values: the MEKF and
// the rate EKF their noise and inertia, the controller the nominal inertia
// (VehicleSpec::onboard_inertia_kg_m2), the readings the nominal sensor mounting, the wheel driver
// the nominal friction (PlantParams::driver_wheel), the LOS covariance the nominal σ_m. Each quantity of each vehicle is drawn from its own stream
// (scenario seed, vehicle id, quantity), so adding a key does not move the others' draws and the
// noise streams of vehicle/random.hpp are not touched. A scenario without the table is unchanged.
#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::sim {

// Reads [dispersions] if present (unknown keys and ill-typed or out-of-range values are errors).
DispersionSpec read_dispersions(const TableReader& root);

// The scenario of one run (scenario.seed) with its dispersions drawn; `record` gets what was drawn
// per vehicle ("1": {inertia_kg_m2, initial_attitude_rotation_deg, …}); null without dispersions.
// Throws ScenarioError when no positive-definite inertia is drawn in 100 tries.
Scenario disperse(const Scenario& scenario, nlohmann::json& record);

}  // namespace formsim::sim
