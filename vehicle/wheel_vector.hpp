#pragma once
// Fixed-capacity vectors for a vehicle's reaction wheels (3 or 4 in Santos; 0..kMaxWheelCount).
// Eigen's fixed maximum size keeps them on the stack: no heap allocation in any step.
// vehicle/linearization.hpp declares the same two aliases (identical types, so both headers can be
// included together); this header is the one the sensor/estimator contract includes.
#include <Eigen/Core>

namespace formsim::vehicle {

inline constexpr int kMaxWheelCount = 4;

// One value per wheel (speed rad/s, torque N·m, duty cycle), size N ≤ kMaxWheelCount.
using WheelVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWheelCount, 1>;
// W^a of eq. 17: 3×N, column i = unit spin axis e_i of wheel i in body axes.
using WheelAxes = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxWheelCount>;

}  // namespace formsim::vehicle
