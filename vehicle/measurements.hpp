#pragma once
// What the sensor models (vehicle/sensors.hpp) hand to the estimators (q-method, TRIAD, EKF, MEKF).
// This header is the contract between the two: plain values, SI units, frames in the names.
#include <cstdint>
#include <vector>

#include "vehicle/attitude.hpp"
#include "vehicle/wheel_vector.hpp"

namespace formsim::vehicle {

// Angles of a direction in a sensor frame, eq. 1: azimuth φ = atan2(e_y, e_x),
// elevation α = atan(e_z / √(e_x² + e_y²)).
struct DirectionAngles {
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
};

DirectionAngles angles_from_direction(const Vec3& e_sensor);
// Inverse of eq. 1: e = [cos α cos φ, cos α sin φ, sin α].
Vec3 direction_from_angles(const DirectionAngles& m);
// H_m^v = ∂e/∂m (§IV "Parameter selection"): column 0 = ∂e/∂α (elevation), column 1 = ∂e/∂φ (azimuth).
Eigen::Matrix<double, 3, 2> direction_jacobian(const DirectionAngles& m);
// R_c = H R_m Hᵀ for independent angle noises (rad), in the sensor frame. Rank 2: e is in its null space.
Mat3 direction_covariance(const DirectionAngles& m, double sigma_elevation_rad, double sigma_azimuth_rad);

// Mounting of a sensor on the body: A(q_sensor_body) maps body components to sensor components.
struct Mounting {
  Quaternion q_sensor_body = Quaternion::identity();
};

// Sun sensor or horizon (Earth) sensor output: measured angles of the Sun/nadir line in sensor axes.
struct VectorReading {
  bool valid = false;  // false when there is no data (Sun occulted, outside the field of view)
  DirectionAngles angles;
  double sigma_azimuth_rad = 0.0;    // 1σ noise the sensor model applied to each angle this sample
  double sigma_elevation_rad = 0.0;
  Mounting mounting;
};

// Unit vector of a reading in body axes, and its covariance R_c rotated into body axes.
Vec3 body_direction(const VectorReading& r);
Mat3 body_direction_covariance(const VectorReading& r);

// Star tracker output: measured attitude q_m = δq ⊗ q_true (eq. 2), already in body/ECI terms.
struct StarTrackerReading {
  bool valid = false;
  Quaternion q_body_eci;
  double sigma_per_axis_rad = 0.0;  // 1σ of each small-angle error component
};

// Rate-integrating gyro in rate mode (eq. 4): true rate + n_v + ∫n_u + constant drift, body axes.
struct GyroReading {
  bool valid = false;
  Vec3 w_body_rad_s = Vec3::Zero();
  double sigma_rate_rad_s = 0.0;  // σ_v, for the estimators' R
};

// GPS position in ECI (eq. 9).
struct GpsReading {
  bool valid = false;
  Vec3 r_eci_m = Vec3::Zero();
  double sigma_m = 0.0;
};

// Focal-plane detector image of another vehicle's beacon (eq. 56–61), in this vehicle's sensor axes.
struct BeaconReading {
  bool valid = false;
  std::uint32_t target_vehicle = 0;  // whose beacon was seen
  double alpha = 0.0;                // image-plane coordinates, focal length 1
  double beta = 0.0;
  Vec3 los_sensor = Vec3::Zero();    // eq. 58 unit line of sight
  Mat3 covariance = Mat3::Zero();    // Ω = H R_FOCAL Hᵀ, eq. 61
  Mounting mounting;
};

// Three-axis magnetometer (vehicle/magnetic_control.hpp): the field in body axes, T, with the noise
// level the model applied (for the estimators' R; the bias and misalignment are not known on board).
struct MagnetometerReading {
  bool valid = false;
  Vec3 b_body_t = Vec3::Zero();
  double sigma_t = 0.0;  // 1σ white noise per axis, T
};

// Error-free wheel tachometers (§VIII: the wheel speeds and accelerations are "read from free-error
// sensors"): speeds relative to the body and the mean net torque on each wheel over the last period
// (I^w times its mean inertial angular acceleration; the M^w of eq. 18). Zero torque before any step.
struct WheelReading {
  bool valid = false;
  WheelVector speed_rad_s;
  WheelVector torque_mean_nm;
};

// Everything one vehicle's sensors produced at one tick.
struct SensorReadings {
  VectorReading sun;
  VectorReading earth;
  StarTrackerReading star_tracker;
  GyroReading gyro;
  GpsReading gps;
  std::vector<BeaconReading> beacons;
  WheelReading wheels;
  MagnetometerReading magnetometer;  // invalid unless the vehicle carries one (opt-in)
};

}  // namespace formsim::vehicle
