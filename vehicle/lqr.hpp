#pragma once
// Infinite-horizon LQR (Santos, eq. 51–53): minimise J = ∫ xᵀQx + uᵀRu dt for ẋ = Ax + Bu;
// u = −Kx with K = R⁻¹BᵀP, P from the CARE (vehicle/care.hpp).
#include <Eigen/Core>

#include "vehicle/care.hpp"

namespace formsim::vehicle {

struct LqrResult {
  CareResult care;                            // P, residual, status
  Eigen::MatrixXd k;                          // m×n gain (empty unless care.ok())
  Eigen::VectorXcd closed_loop_eigenvalues;   // eig(A − BK), computed independently of the Hamiltonian
  double max_real_part = 0.0;                 // of closed_loop_eigenvalues (< 0: stable)
  bool ok() const { return care.ok(); }
};

LqrResult lqr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

}  // namespace formsim::vehicle
