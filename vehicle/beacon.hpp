#pragma once
// Focal-plane detector (FPD) that sees other vehicles' beacons, Santos, §VI "The Sensor Model"
// (eq. 56–61, after ref. [15] and Cheng, Crassidis & Markley, "Attitude estimation for large
// field-of-view sensors", J. Astronaut. Sci. 54, 2006). Sensor axes: boresight +z, focal length 1.
//
//   image point        (α, β) = (e_x/e_z, e_y/e_z) of the true unit LOS e (eq. 56 without noise)
//   measurement        m̃ = m + n_m, n_m ~ N(0, R_FOCAL(α, β))                            (eq. 56)
//   R_FOCAL            σ_m²/(1 + d(α²+β²)) [[(1+dα²)², (dαβ)²], [(dαβ)², (1+dβ²)²]]      (eq. 57)
//   unit LOS           b = [α, β, 1]ᵀ / √(1+α²+β²)                                        (eq. 58)
//   Jacobian           H = ∂b/∂m = [I₂; 0]/√(1+α²+β²) − b mᵀ/(1+α²+β²)                   (eq. 60)
//   LOS covariance     Ω = H R_FOCAL Hᵀ (rank 2, Ω b = 0)                                 (eq. 61)
//
// Seed errata, checked: eq. 57 prints (1+dα²)² in both diagonal entries; the model of Cheng et al.
// has (1+dβ²)² in the second — the printed form is not symmetric under swapping the x and y axes
// of a round optic. Eq. 60 prints the second term over √(1+α²+β²); differentiating eq. 58 gives
// 1/(1+α²+β²), the only form for which bᵀH = 0 (Ω has b in its null space, as §VI states).
//
// Defaults: d = 1 ("of an order of magnitude of 1"). σ_m = 1e-5 rad (2 arcsec): near the boresight
// the LOS error is σ_m per axis, growing off-axis as R_FOCAL does; a relative attitude from
// FAMD + TRIAD combines six LOS of three vehicles and the off-axis growth, so its error is a few σ_m.
// A Monte Carlo with the coordinator's FAMD + TRIAD (§VIII attitudes q̄1..q̄3, triangles of ~100 m
// sides, the six-face heads below) gives RMS errors of 0.0013°…0.0019° for σ_m = 1e-5 on three
// of four triangles tried (0.0034° on a flatter one) and 0.0023°…0.0025° for 1.5e-5: 1e-5
// reproduces §VIII's σ21 = 0.0015°, σ13 = 0.0015°, σ32 = 0.0014°.
//
// Head layout: by default six FPD heads, one on each face of the body (boresights ±x, ±y, ±z) with
// a 60° half field of view, so every direction is seen (the largest angle to the nearest face
// normal is 54.7°) as the paper assumes. A beacon is imaged by the head that sees it closest to its
// boresight (largest e_z); the reading carries that head's mounting.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vehicle/attitude.hpp"
#include "vehicle/measurements.hpp"
#include "vehicle/random.hpp"

namespace formsim::vehicle {

using Mat2 = Eigen::Matrix2d;

// Focal-plane maths (sensor axes), usable by the relative-attitude code to weight LOS vectors.
// eq. 57, with the (1 + dβ²)² correction.
Mat2 focal_plane_covariance(double alpha, double beta, double sigma_m_rad, double d);
// eq. 58.
Vec3 los_from_focal_plane(double alpha, double beta);
// eq. 60 (3×2), with the 1/(1+α²+β²) correction.
Eigen::Matrix<double, 3, 2> focal_plane_jacobian(double alpha, double beta);
// eq. 61: Ω = H R_FOCAL Hᵀ.
Mat3 los_covariance(double alpha, double beta, double sigma_m_rad, double d);

struct BeaconHead {
  Mounting mounting;                   // A(q_sensor_body): body → this head's sensor axes
  double half_fov_rad = 60.0 * 3.14159265358979323846 / 180.0;  // e_z > cos(half FOV); < 90°
};

// The six-face layout of the default (boresights +x, −x, +y, −y, +z, −z in that order).
std::vector<BeaconHead> six_face_beacon_heads(double half_fov_rad);

struct BeaconSensorParams {
  double sigma_m_rad = 1e-5;           // σ_m of eq. 57 (rad in the focal plane, focal length 1)
  // σ_m the readings' Ω states (what the vehicle believes); empty: sigma_m_rad. A Monte-Carlo
  // dispersion scales the true sigma_m_rad and keeps this one nominal.
  std::optional<double> stated_sigma_m_rad;
  double d = 1.0;                      // d of eq. 57
  std::vector<BeaconHead> heads = six_face_beacon_heads(60.0 * 3.14159265358979323846 / 180.0);
};

// One beacon another vehicle shows at this tick: its id and position (ECI, m).
struct BeaconTarget {
  std::uint32_t vehicle = 0;
  Vec3 r_eci_m = Vec3::Zero();
};

class BeaconSensor {
 public:
  BeaconSensor(const BeaconSensorParams& params, Rng rng);
  const BeaconSensorParams& params() const { return p_; }

  // One beacon, given the true unit LOS from this vehicle to it in BODY axes. Draws, in order, two
  // standard normals (N_1, N_2) whether or not any head sees the beacon; the noise is
  // n_m = L [N_1, N_2]ᵀ with L the Cholesky factor of R_FOCAL at the true (α, β).
  // The reading holds the measured α̃, β̃, b̃ = eq. 58 at (α̃, β̃) and Ω at (α̃, β̃) — what the
  // vehicle itself can compute — in the axes of the head that took it.
  BeaconReading measure(const Vec3& los_body, std::uint32_t target_vehicle);

  // Every target in order (ascending vehicle id, as docs/REFERENCES.md orders same-tick data; throws
  // std::invalid_argument otherwise): LOS = (r_target − r_self)/‖·‖ in body axes; appends a
  // reading for each target some head sees. `out` is cleared first; its capacity is reused.
  void measure_all(const Quaternion& q_body_eci, const Vec3& r_eci_m, const std::vector<BeaconTarget>& targets,
                   std::vector<BeaconReading>& out);

 private:
  BeaconSensorParams p_;
  Rng rng_;
  std::vector<Mat3> head_from_body_;
  std::vector<double> cos_half_fov_;
};

}  // namespace formsim::vehicle
