// A program outside the formsim tree (tests/install.cmake builds it against an installed formsim):
// the vehicle plant under the LQR attitude regulator, from a 0.5 deg/s tumble. Exit 0 when the rate
// falls, as a closed loop must; the numbers are printed.
#include <cmath>
#include <cstdio>

#include "vehicle/controller.hpp"
#include "vehicle/plant.hpp"

int main() {
  using namespace formsim::vehicle;
  PlantParams params;
  params.initial_state.w_body_rad_s = Vec3(0.5, -0.3, 0.2) * M_PI / 180.0;
  VehiclePlant plant(params);
  const AttitudeRegulator lqr(ControlPlantModel{}, ActuatorMode::kThrusters, kThrusterWeights);
  const double w0 = plant.truth().w_body_rad_s.norm();
  for (int k = 0; k < 200; ++k) {  // 20 s at 0.1 s: the reference is the inertial frame (q = [0 0 0 1])
    const DynamicsState& x = plant.truth();
    Vec6 error;
    error << x.q_body_eci[0], x.q_body_eci[1], x.q_body_eci[2], x.w_body_rad_s;
    if (x.q_body_eci[3] < 0) error.head<3>() = -error.head<3>();
    ActuatorCommand u;
    u.thruster_torque_body_nm = lqr.feedback(error).head<3>();
    plant.step(u);
  }
  const double w1 = plant.truth().w_body_rad_s.norm();
  std::printf("closed loop: |w| %.6g -> %.6g rad/s over %lld ticks\n", w0, w1, static_cast<long long>(plant.tick()));
  return w1 < 0.2 * w0 ? 0 : 1;
}
