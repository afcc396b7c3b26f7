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
  Mat3 Gamma;           // only the first `count` columns are meaningful; the rest are zero
  Vec3 w_rel_C;         // Gamma * qdot: angular velocity of child w.r.t. parent, child frame
  Vec3 gamma_dot_qdot;  // Gammadot * qdot (Eqs. 14b, 14d)
  std::array<double, 3> sin_angle{}, cos_angle{};  // of each angle, for reuse by callers
};

namespace detail {

/// M <- M * R_axis(s, c) (transpose = false) or M * R_axis^T (transpose = true), in place. An
/// elementary rotation mixes only the two columns of the other axes, so this is 12 multiplies
/// instead of the 27 of a full 3x3 product (evaluate_euler went from ~1000 to ~400 instructions).
inline void rotate_columns(Mat3& M, Axis axis, double s, double c, bool transpose) {
  const int i = (static_cast<int>(axis) + 1) % 3, j = (static_cast<int>(axis) + 2) % 3;
  const double sj = transpose ? -s : s;
  const Vec3 mi = M.col(i), mj = M.col(j);
  M.col(i) = c * mi + sj * mj;
  M.col(j) = c * mj - sj * mi;
}

}  // namespace detail

/// Sines and cosines of the first `count` angles, one sincos call each: glibc's sincos returns
/// the same values as sin and cos and costs one call instead of two (10 vs ~17 ns measured).
inline void sin_cos(int count, const double* angles, std::array<double, 3>& s,
                    std::array<double, 3>& c) {
  for (int j = 0; j < count; ++j) ::sincos(angles[j], &s[j], &c[j]);
}

/// Rotation only (C_P_C = R_1 R_2 ... R_n) and the angles' sines and cosines, into `out`; Gamma
/// and the rate terms are left untouched. The free root needs no more: its rates are speeds.
inline void evaluate_euler_rotation(const EulerSequence& seq, const double* angles,
                                    EulerJointState& out) {
  sin_cos(seq.count, angles, out.sin_angle, out.cos_angle);
  out.C_P_C.setIdentity();
  for (int j = 0; j < seq.count; ++j) {
    detail::rotate_columns(out.C_P_C, seq.axes[j], out.sin_angle[j], out.cos_angle[j], false);
  }
}

/// Rotation, joint partial matrix and its rate term of `seq` at `angles` with rates `rates`,
/// written into `out` (no temporaries: the joint state is 30 doubles, copying it cost ~5 % of an
/// evaluation).
///
/// omega_rel_C = sum_j (R_{j+1} ... R_n)^T e_j qdot_j, so column j of Gamma is e_j carried through
/// the rotations that follow it. Differentiating, Gammadot*qdot = sum_{j<i} (Gamma_j qdot_j) x
/// (Gamma_i qdot_i): each axis is swept by the angular velocity of the rotations after it. This
/// reproduces the printed Eqs. 14b and 14d term by term (checked in the tests).
inline void evaluate_euler(const EulerSequence& seq, const double* angles, const double* rates,
                           EulerJointState& out) {
  evaluate_euler_rotation(seq, angles, out);
  const std::array<double, 3>& s = out.sin_angle;
  const std::array<double, 3>& c = out.cos_angle;
  // Gamma column j = (R_{j+1} ... R_n)^T e_j, built from the last axis backwards.
  out.Gamma.setZero();
  Mat3 tail_T = Mat3::Identity();  // (R_{j+1} ... R_n)^T
  for (int j = seq.count - 1; j >= 0; --j) {
    out.Gamma.col(j) = tail_T.col(static_cast<int>(seq.axes[j]));
    if (j > 0) detail::rotate_columns(tail_T, seq.axes[j], s[j], c[j], true);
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
}

/// evaluate_euler returning the state by value (tests, one-off uses).
inline EulerJointState evaluate_euler(const EulerSequence& seq, const double* angles,
                                      const double* rates) {
  EulerJointState out;
  evaluate_euler(seq, angles, rates, out);
  return out;
}

}  // namespace prps::multibody
