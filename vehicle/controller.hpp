#pragma once
// LQR attitude regulator with a cached gain (Santos, §V): u = u_trim − K x, x from
// vehicle/linearization.hpp. The gain is recomputed (CARE, vehicle/care.hpp) only by relinearize();
// control() does no allocation.
//
// Weights: Q = diag(q_att I₃, q_rate I₃) on x = [δq; Δω], R = r I_m on u. The paper gives none.
// For one axis the plant is θ̈ = u/J with δq ≈ θ/2, so the LQR closed loop has
// ω_n = (q_att / (4 r J²))^¼ and 2ζω_n = √(2ω_n² + q_rate/(r J²)). The defaults give
//   thrusters (r = 1):  ω_n = 0.292 rad/s, ζ = 0.92 (x, y; J = 18.5); ω_n = 0.363, ζ = 1.01 (z; J = 12)
//                       poles at rest −0.268 ± 0.116i (x, y), −0.308 and −0.428 (z)
//   wheels   (r = 75):  ω_n = 0.099 rad/s, ζ = 0.73 (x, y); ω_n = 0.123, ζ = 0.75 (z)
//                       poles at rest −0.073 ± 0.067i (x, y), −0.092 ± 0.082i (z)
// i.e. thrusters ~3× faster ("lesser importance to minimisation of thruster controls", §VIII), a
// 10° error asks ≈ 0.3 N·m of the 0.5 N·m thrusters, and the reference steps of the supervisor
// keep errors at ≲ 10°. Closed-loop poles are reported by the regulator.
#include <string>

#include "vehicle/attitude.hpp"
#include "vehicle/linearization.hpp"

namespace formsim::vehicle {

struct LqrWeights {
  double attitude = 10.0;  // q_att on δq (dimensionless)²
  double rate = 40.0;      // q_rate on Δω, per (rad/s)²
  double control = 1.0;    // r on u, per (N·m)²
};

constexpr LqrWeights kThrusterWeights{10.0, 40.0, 1.0};
constexpr LqrWeights kWheelWeights{10.0, 40.0, 75.0};

// Output of a controller tick. Torques are commands; saturation, quantisation and the duty cycle
// of the wheel driver belong to the actuator models.
struct ControlCommand {
  ActuatorMode mode = ActuatorMode::kThrusters;
  Vec3 thruster_torque_body_nm = Vec3::Zero();  // M, thruster torque on the body (zero in wheel mode)
  WheelVector wheel_torque_nm;                  // M^w, motor torque on each wheel (body gets −W^a M^w)
  Vec6 error_state = Vec6::Zero();              // x = [δq; Δω] that was fed back
  bool gain_updated = false;                    // a CARE was solved in this tick
};

class AttitudeRegulator {
 public:
  // Computes the gain at `point` (throws std::invalid_argument for bad weights/model or when the
  // CARE has no solution there, which for this plant means bad parameters).
  AttitudeRegulator(const ControlPlantModel& model, ActuatorMode mode, const LqrWeights& weights,
                    const LinearizationPoint& point = {});

  // Solves the CARE at a new point. On failure keeps the previous gain and returns false
  // (last_error() says why). Allocates; call only when the linearisation changes.
  bool relinearize(const LinearizationPoint& point);

  // −K x (size m). No allocation.
  ControlVector feedback(const Vec6& x) const { return -(k_ * x); }

  ActuatorMode mode() const { return mode_; }
  const GainMatrix& gain() const { return k_; }
  const LinearizationPoint& point() const { return point_; }
  const AttitudeLinearModel& linear_model() const { return model_lin_; }
  const Eigen::VectorXcd& closed_loop_eigenvalues() const { return poles_; }  // eig(A − BK)
  double care_residual() const { return residual_; }                          // relative, last solve
  int gain_updates() const { return gain_updates_; }                          // CARE solves since construction
  const std::string& last_error() const { return last_error_; }

 private:
  ControlPlantModel model_;
  ActuatorMode mode_;
  LqrWeights weights_;
  LinearizationPoint point_;
  AttitudeLinearModel model_lin_;
  GainMatrix k_;
  Eigen::VectorXcd poles_;
  double residual_ = 0.0;
  int gain_updates_ = 0;
  std::string last_error_;
};

}  // namespace formsim::vehicle
