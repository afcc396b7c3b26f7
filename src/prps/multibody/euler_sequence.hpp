#pragma once
// A body-fixed Euler rotation sequence: the orientation of a child frame relative to its parent
// through up to three successive rotations about the child's current axes.
//
// Such a sequence is what the paper's joints are (Eqs. 4-6): the payload's Y-Z-X attitude, the
// riser's universal Y-Z joint and the parachute's spherical Y-X-Z joint. One generic piece of code
// gives the rotation matrix, the joint partial matrix Gamma (Eq. 10) and its rate term (Eqs. 14b,
// 14d), so a new joint type is a new axis list, not new formulas.
#include <array>
#include <cassert>
#include <cmath>

#include "prps/math/rotations.hpp"
#include "prps/math/types.hpp"

namespace prps::multibody {

enum class Axis { kX = 0, kY = 1, kZ = 2 };

/// Up to three body-fixed rotation axes, applied in order (parent -> child).
struct EulerSequence {
  std::array<Axis, 3> axes{Axis::kX, Axis::kY, Axis::kZ};
  int count = 3;
};

/// Sines and cosines of the sequence angles, computed once per evaluation.
struct EulerTrig {
  std::array<double, 3> s{}, c{};
};

/// Everything one evaluation needs from an Euler sequence at angles q and rates qdot:
/// C_P_C (child to parent), Gamma (omega_rel_C = Gamma * qdot, Eq. 9) and Gammadot * qdot.
struct EulerJointState {
  Mat3 C_P_C;
  Mat3 Gamma;            // only the first `count` columns are meaningful; the rest are zero
  Vec3 w_rel_C;          // Gamma * qdot: angular velocity of child w.r.t. parent, child frame
  Vec3 gamma_dot_qdot;   // Gammadot * qdot (Eqs. 14b, 14d)
};

namespace detail {

inline Mat3 elementary(Axis a, double s, double c) {
  Mat3 m;
  switch (a) {
    case Axis::kX:
      m << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case Axis::kY:
      m << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    case Axis::kZ:
      m << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return m;
}

}  // namespace detail

/// Rotation, joint partial matrix and its rate term of `seq` at `angles` with rates `rates`.
///
/// omega_rel_C = sum_j (R_{j+1} ... R_n)^T e_j qdot_j, so column j of Gamma is e_j carried through
/// the rotations that follow it. Differentiating, Gammadot*qdot = sum_{j<i} (Gamma_j qdot_j) x
/// (Gamma_i qdot_i): each axis is swept by the angular velocity of the rotations after it. This
/// reproduces the printed Eqs. 14b and 14d term by term (checked in the tests).
inline EulerJointState evaluate_euler(const EulerSequence& seq, const double* angles,
                                      const double* rates) {
  EulerJointState out;
  std::array<Mat3, 3> R;
  for (int j = 0; j < seq.count; ++j) {
    R[j] = detail::elementary(seq.axes[j], std::sin(angles[j]), std::cos(angles[j]));
  }
  // Rotation: C_P_C = R_1 R_2 ... R_n.
  out.C_P_C = Mat3::Identity();
  for (int j = 0; j < seq.count; ++j) out.C_P_C = out.C_P_C * R[j];
  // Gamma column j = (R_{j+1} ... R_n)^T e_j, built from the last axis backwards.
  out.Gamma.setZero();
  Mat3 tail_T = Mat3::Identity();  // (R_{j+1} ... R_n)^T
  for (int j = seq.count - 1; j >= 0; --j) {
    out.Gamma.col(j) = tail_T.col(static_cast<int>(seq.axes[j]));
    tail_T = tail_T * R[j].transpose();
  }
  // Relative angular velocity and the remainder term Gammadot * qdot.
  std::array<Vec3, 3> wj;
  out.w_rel_C.setZero();
  for (int j = 0; j < seq.count; ++j) {
    wj[j] = out.Gamma.col(j) * rates[j];
    out.w_rel_C += wj[j];
  }
  out.gamma_dot_qdot.setZero();
  for (int j = 0; j < seq.count; ++j) {
    for (int i = j + 1; i < seq.count; ++i) out.gamma_dot_qdot += wj[j].cross(wj[i]);
  }
  return out;
}

}  // namespace prps::multibody
