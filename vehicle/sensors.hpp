#pragma once
// Attitude and position sensor models of Santos, §II (eq. 1–4, 9) with the Table 3 (§VIII) noise
// levels as defaults. Each sensor owns its random stream (Rng::for_stream(seed, vehicle, source))
// and produces the reading structs of vehicle/measurements.hpp. A sensor draws the same count of
// random numbers, in the order stated below, on every call, whether or not it has data, so each
// stream stays aligned with the tick count and a run is bit-identical for the same seed.
//
// Mounting: A(q_sensor_body) maps body components to sensor components; e_sensor = A(q_sb) A(q) v.
// Field of view: a cone of half angle half_fov_rad about the sensor +z axis (elevation +90°);
// the default π is the whole sphere (the paper assumes the sensors always see their target).
#include <optional>

#include "environment/constants.hpp"
#include "vehicle/attitude.hpp"
#include "vehicle/measurements.hpp"
#include "vehicle/random.hpp"

namespace formsim::vehicle {

// ---- Sun sensor (eq. 1): m̂ = m + n_ss, n_ss ~ N(0, σ_ss² I₂) ----
// No data in the Earth's shadow. The plant decides "in shadow" with environment/eclipse.hpp:
// kCylindrical is Santos's occultation test (eq. 11, point Sun, cylindrical shadow, the default);
// kConical uses the visible fraction of the solar disk and needs at least min_sun_fraction.
enum class ShadowModel { kCylindrical, kConical };

struct SunSensorParams {
  double sigma_rad = 0.1 * environment::kDegToRad;  // σ_ss per angle (Table 3)
  double half_fov_rad = environment::kPi;           // whole sphere
  Mounting mounting;
  // The truth only (a Monte-Carlo dispersion): the sensor's actual axes are δq̄ ⊗ q̄_sensor_body
  // while its readings state `mounting`, so the vehicle converts them with the wrong mounting.
  std::optional<Quaternion> misalignment;
  ShadowModel shadow = ShadowModel::kCylindrical;
  double min_sun_fraction = 0.5;                    // kConical only
  double albedo = 0.0;                              // Earth's mean albedo (0: off; ≈ 0.3), earth_albedo_ratio
};

// Earth albedo seen by a sun sensor (first-order model: a uniform Lambertian Earth of albedo a).
// Irradiance of the Earth relative to the direct Sun at the vehicle:
//   f = a (R⊕/r)² (1 + cos ψ)/2,  ψ the angle between Earth→Sun and Earth→vehicle,
// (the (R⊕/r)² solid-angle factor and the lit fraction of the visible disk, Lambert phase taken
// linear), and a sensor that sums the light measures the direction of ŝ + f ê, ê toward the Earth.
// Above the subsolar point f = a (R⊕/r)², over the night side 0. (Bhanderi's albedo model
// resolves the reflectivity map; this keeps its order of magnitude.)
double earth_albedo_ratio(const Vec3& r_eci_m, const Vec3& r_sun_eci_m, double albedo);
Vec3 albedo_biased_sun_direction(const Vec3& r_eci_m, const Vec3& r_sun_eci_m, double albedo);

class SunSensor {
 public:
  SunSensor(const SunSensorParams& params, Rng rng);
  // sun_direction_eci: unit vector from the vehicle to the Sun. illuminated = false in the Earth's
  // shadow (no data). Draws, in order: azimuth noise, elevation noise.
  VectorReading measure(const Quaternion& q_body_eci, const Vec3& sun_direction_eci, bool illuminated);
  const SunSensorParams& params() const { return p_; }

 private:
  SunSensorParams p_;
  Rng rng_;
  double cos_half_fov_;
};

// ---- Horizon (Earth) sensor: nadir angles + n_HS,1 + n_HS,2 ----
// n_HS,1 ~ N(0, σ_HS,1²) per angle; n_HS,2 ~ N(0, σ_HS,2²) with σ_HS,2 = k‖ω‖ (‖ω‖ the true body
// rate). §II prints σ_HS,2 = 0.1‖ω‖ while Table 3 prints 0.5°/s. The default reads §II with ‖ω‖
// in rad/s and σ in degrees, σ_HS,2 = 0.1° per rad/s (k = 0.1·π/180 s): §VIII's fast-rate results
// (0.0393° / 0.0289° at 10°/s with R_Earth = 3.5e-6 ≈ (0.11°)²) are consistent only with a small
// rate term; the dimensionally plain reading k = 0.1 s (0.1° per °/s) adds 1° of Earth-sensor noise
// at 10°/s and makes eq. 43's variable Q worse than the constant one (scenarios/README.md). The two
// independent terms are drawn as one N(0, σ_HS,1² + σ_HS,2²) per angle (same distribution).
// The sensor is infrared: it has data in eclipse too.
struct HorizonSensorParams {
  double sigma_rad = 0.2 * environment::kDegToRad;            // σ_HS,1 (Table 3)
  double rate_coefficient_s = 0.1 * environment::kDegToRad;  // k of σ_HS,2 = k ‖ω‖ (§II), see above
  double half_fov_rad = environment::kPi;  // whole sphere
  Mounting mounting;
  std::optional<Quaternion> misalignment;  // as SunSensorParams::misalignment
};

class HorizonSensor {
 public:
  HorizonSensor(const HorizonSensorParams& params, Rng rng);
  // Nadir = −r/‖r‖. Draws, in order: azimuth noise, elevation noise.
  VectorReading measure(const Quaternion& q_body_eci, const Vec3& r_eci_m, const Vec3& w_body_rad_s);
  const HorizonSensorParams& params() const { return p_; }

 private:
  HorizonSensorParams p_;
  Rng rng_;
  double cos_half_fov_;
};

// ---- Star tracker (eq. 2–3): q̄_m = δq̄(a) ⊗ q̄_true, a ~ N(0, σ² I₃) ----
// Table 3's σ_ST = 0.0485° is the RMS of the total error angle ‖a‖; per axis σ = σ_ST/√3, which
// gives σ² = (8.4648e-4 rad)²/3 = 2.388e-7 rad², the R_a = 0.2388e-6 of §IV. The error is
// isotropic, so the tracker's mounting does not matter. Draws, in order: a_x, a_y, a_z.
struct StarTrackerParams {
  double sigma_total_rad = 0.0485 * environment::kDegToRad;  // σ_ST, RMS of the total angle (Table 3)
  // Exclusion cones (0: off, the seed's tracker is never blinded): the reading is invalid while the
  // angle from the boresight to the Sun, to the Earth's limb (negative: inside the disk) or to the
  // Moon is below the cone's half angle.
  Vec3 boresight_body = Vec3::UnitZ();
  // Truth only: the tracker's axes are δq̄ ⊗ the body's, while the vehicle takes its readings for
  // the body's attitude: every reading carries the constant error δq̄ (q̄_m = δq̄(a) ⊗ δq̄ ⊗ q̄_true).
  std::optional<Quaternion> misalignment;
  double sun_exclusion_rad = 0.0;
  double earth_exclusion_rad = 0.0;
  double moon_exclusion_rad = 0.0;
  bool has_exclusions() const { return sun_exclusion_rad > 0.0 || earth_exclusion_rad > 0.0 || moon_exclusion_rad > 0.0; }
};

// Angles from the boresight (rad) and the verdict; NaN for a body not given.
struct StarTrackerExclusion {
  double sun_angle_rad = 0.0;
  double earth_limb_angle_rad = 0.0;
  double moon_angle_rad = 0.0;
  bool blinded = false;
};
// r_moon_eci_m may be non-finite (no Moon model): the Moon cone is then not applied.
StarTrackerExclusion star_tracker_exclusion(const StarTrackerParams& p, const Quaternion& q_body_eci, const Vec3& r_eci_m,
                                            const Vec3& r_sun_eci_m, const Vec3& r_moon_eci_m);

class StarTracker {
 public:
  StarTracker(const StarTrackerParams& params, Rng rng);
  StarTrackerReading measure(const Quaternion& q_body_eci);
  // The same draws; invalid when blinded (an exclusion cone).
  StarTrackerReading measure(const Quaternion& q_body_eci, bool blinded);
  double sigma_per_axis_rad() const { return sigma_axis_; }

 private:
  StarTrackerParams p_;
  Rng rng_;
  double sigma_axis_;
};

// ---- Rate-integrating gyro in rate mode (eq. 4) ----
//   ω_m,k = ω_true,k + n_v,k + β_k + b_const          (body axes, rad/s)
//   β_{k+1} = β_k + σ_u Ts N_k,  N_k ~ N(0, I₃)
// §II gives n_v and n_u as per-sample Gaussians at Ts = 0.1 s with σ_v in arcsec/s (a rate) and
// σ_u in arcsec/s² (a rate of change of rate). ∫n_u dτ over one sample with n_u held at one
// N(0, σ_u²) value is σ_u Ts N — the only form in which those units agree (σ_u √Ts would need
// σ_u in rad/s^{3/2}). Hence Var β_k = k (σ_u Ts)² = t σ_u² Ts, growing linearly in t.
// Sign: the reading is the truth PLUS the drift b_const + β. The MEKF of §IV defines its drift as
// μ = ω_true − ω_gyr (ω = ω_gyr + μ, eq. 32), so its μ converges to −(b_const + β). §VIII's
// "constant drift μ_const = 1e-5 [1, −2, −7] rad/s introduced in the gyro readings" is
// constant_bias_rad_s here. Draws, in order: n_v x, y, z, then N_k x, y, z.
struct GyroParams {
  double sigma_v_rad_s = 0.6957 * environment::kArcsecToRad;          // σ_v (Table 3)
  double sigma_u_rad_s2 = 2.5743e-4 * environment::kArcsecToRad;      // σ_u (Table 3)
  double sample_period_s = 0.1;                          // Ts of the σ values above
  Vec3 constant_bias_rad_s = Vec3::Zero();               // b_const (§VIII: 1e-5 [1, −2, −7])
  Vec3 initial_random_walk_rad_s = Vec3::Zero();         // β_0
  // Truth only: the gyro's axes are rotated from the body's by δq̄: it measures A(δq̄) ω_true.
  std::optional<Quaternion> misalignment;
};

class Gyro {
 public:
  Gyro(const GyroParams& params, Rng rng);
  GyroReading measure(const Vec3& w_body_rad_s);
  // Truth of the random-walk part β_k that the next reading will contain (for tests/telemetry).
  const Vec3& random_walk_rad_s() const { return beta_; }

 private:
  GyroParams p_;
  Rng rng_;
  Vec3 beta_;
  double walk_step_;
};

// ---- GPS (eq. 9): p̂ = p_ECI + n, n ~ N(0, σ² I₃). Draws, in order: x, y, z. ----
struct GpsParams {
  double sigma_m = 10.0;  // σ_GPS (§II)
};

class Gps {
 public:
  Gps(const GpsParams& params, Rng rng);
  GpsReading measure(const Vec3& r_eci_m);

 private:
  GpsParams p_;
  Rng rng_;
};

// Angle of `e` (sensor axes, any length) from the sensor +z axis is within the cone cos_half_fov.
bool in_field_of_view(const Vec3& e_sensor_unit, double cos_half_fov);

}  // namespace formsim::vehicle
