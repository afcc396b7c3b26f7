#pragma once
// A body-fixed Euler rotation sequence: the orientation of a child frame relative to its parent
// through up to three successive rotations about the child's current axes.
//
// Such a sequence is what the paper's joints are (Eqs. 4-6): the payload's Y-Z-X attitude, the
// riser's universal Y-Z joint and the parachute's spherical Y-X-Z joint. One generic piece of code
// gives the rotation matrix, the joint partial matrix Gamma (Eq. 10) and its rate term (Eqs. 14b,
// 14d), so a new joint type is a new axis list, not new formulas.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "prps/math/sincos.hpp"
#include "prps/math/static_for.hpp"
#include "prps/math/types.hpp"

namespace prps::multibody {

enum class Axis { kX = 0, kY = 1, kZ = 2 };

/// Up to three body-fixed rotation axes, applied in order (parent -> child).
struct EulerSequence {
  std::array<Axis, 3> axes{Axis::kX, Axis::kY, Axis::kZ};
  int count = 3;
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

/// M <- M * R_axis(s, c) (Transpose = false) or M * R_axis^T (Transpose = true), in place. An
/// elementary rotation mixes only the two columns of the other axes, so this is 12 multiplies
/// instead of the 27 of a full 3x3 product; the axis is a template argument, so the columns are
/// constant offsets.
template <Axis A, bool Transpose>
inline void rotate_columns(Mat3& M, double s, double c) {
  constexpr int i = (static_cast<int>(A) + 1) % 3, j = (static_cast<int>(A) + 2) % 3;
  const double sj = Transpose ? -s : s;
  const Vec3 mi = M.col(i), mj = M.col(j);
  M.col(i) = c * mi + sj * mj;
  M.col(j) = c * mj - sj * mi;
}

}  // namespace detail

/// Rotation only (C_P_C = R_1 R_2 ... R_n) and the angles' sines and cosines (math/sincos.hpp),
/// into `out`; Gamma and the rate terms are left untouched. The free root needs no more: its
/// rates are speeds.
template <EulerSequence Seq>
inline void evaluate_euler_rotation(const double* angles, EulerJointState& out) {
  math::static_for<0, Seq.count>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    math::sin_cos(angles[j], out.sin_angle[j], out.cos_angle[j]);
  });
  out.C_P_C.setIdentity();
  math::static_for<0, Seq.count>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    detail::rotate_columns<Seq.axes[j], false>(out.C_P_C, out.sin_angle[j], out.cos_angle[j]);
  });
}

/// Rotation, joint partial matrix and its rate term of the sequence `Seq` at `angles` with rates
/// `rates`, written into `out`.
///
/// omega_rel_C = sum_j (R_{j+1} ... R_n)^T e_j qdot_j, so column j of Gamma is e_j carried through
/// the rotations that follow it. Differentiating, Gammadot*qdot = sum_{j<i} (Gamma_j qdot_j) x
/// (Gamma_i qdot_i): each axis is swept by the angular velocity of the rotations after it. This
/// reproduces the printed Eqs. 14b and 14d term by term (checked in the tests).
template <EulerSequence Seq>
inline void evaluate_euler(const double* angles, const double* rates, EulerJointState& out) {
  constexpr int n = Seq.count;
  evaluate_euler_rotation<Seq>(angles, out);
  // Gamma column j = (R_{j+1} ... R_n)^T e_j, built from the last axis backwards.
  out.Gamma.setZero();
  Mat3 tail_T = Mat3::Identity();  // (R_{j+1} ... R_n)^T
  math::static_for<0, n>([&](auto ic) {
    constexpr int j = n - 1 - decltype(ic)::value;
    out.Gamma.col(j) = tail_T.col(static_cast<int>(Seq.axes[j]));
    if constexpr (j > 0) {
      detail::rotate_columns<Seq.axes[j], true>(tail_T, out.sin_angle[j], out.cos_angle[j]);
    }
  });
  // Relative angular velocity and the remainder term Gammadot * qdot.
  std::array<Vec3, 3> wj;
  out.w_rel_C.setZero();
  math::static_for<0, n>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    wj[j] = out.Gamma.col(j) * rates[j];
    out.w_rel_C += wj[j];
  });
  out.gamma_dot_qdot.setZero();
  math::static_for<0, n>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    math::static_for<j + 1, n>([&](auto ic) {
      constexpr int i = decltype(ic)::value;
      out.gamma_dot_qdot += wj[j].cross(wj[i]);
    });
  });
}

/// The angles of a three-axis (Tait-Bryan) sequence that give C_P_C = R_i(a0) R_j(a1) R_k(a2),
/// with the middle angle in [-90, 90] deg: sin a1 = e C(i, k), a0 = atan2(-e C(j, k), C(k, k)),
/// a2 = atan2(-e C(i, j), C(i, i)), e = +1 for a cyclic axis order (Y-Z-X), -1 otherwise
/// (Y-X-Z). Outputs of quaternion attitude and state conversions between the two forms.
template <EulerSequence Seq>
inline Vec3 euler_angles(const Mat3& C) {
  static_assert(Seq.count == 3, "three axes");
  constexpr int i = static_cast<int>(Seq.axes[0]), j = static_cast<int>(Seq.axes[1]),
                k = static_cast<int>(Seq.axes[2]);
  static_assert(i != j && j != k && i != k, "a Tait-Bryan sequence (three different axes)");
  constexpr double e = (j == (i + 1) % 3) ? 1.0 : -1.0;
  const double s1 = std::clamp(e * C(i, k), -1.0, 1.0);
  return {std::atan2(-e * C(j, k), C(k, k)), std::asin(s1), std::atan2(-e * C(i, j), C(i, i))};
}

/// evaluate_euler returning the state by value (tests, one-off uses).
template <EulerSequence Seq>
inline EulerJointState evaluate_euler(const double* angles, const double* rates) {
  EulerJointState out;
  evaluate_euler<Seq>(angles, rates, out);
  return out;
}

}  // namespace prps::multibody
