#pragma once
// TRIAD, Santos, eq. 82–84: the attitude matrix from two vector pairs.
//
//   M_c = [c1, c1×c2/‖c1×c2‖, c1×(c1×c2)/‖c1×(c1×c2)‖],  M_d likewise from d1, d2,  A = M_c M_dᵀ.
//
// General form: c_i are the directions in the frame A maps INTO, d_i the same directions in the
// frame A maps FROM, so A d1 = c1 exactly and A d2 ≈ c2 (exactly when the pairs are consistent).
// For attitude determination c = body measurements, d = reference (ECI) vectors and
// A = A(q_body_ref). For relative attitude (coordinator) c and d are LOS vectors in the two vehicles'
// frames. c1 is trusted fully (put the more accurate vector first). Inputs need not be unit length.
#include "vehicle/attitude.hpp"

namespace formsim::vehicle {

struct TriadResult {
  Mat3 a = Mat3::Identity();  // A with A d_i → c_i
  Quaternion q;               // quaternion_from_matrix(a), q4 ≥ 0
  bool valid = false;         // false when c1 ∥ c2 or d1 ∥ d2 (sin of the angle < 1e-12) or input non-finite
};

TriadResult triad(const Vec3& c1, const Vec3& c2, const Vec3& d1, const Vec3& d2);

}  // namespace formsim::vehicle
