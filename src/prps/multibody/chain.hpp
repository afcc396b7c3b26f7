#pragma once
// Topology and kinematics of a tree of rigid bodies for the matrix form of Kane's method.
//
// Bodies are listed parent before child. Each body hangs from its parent by a joint (or from the
// inertial frame N by a free 6-DoF joint, the root). A joint is an Euler sequence of relative
// rotations, optionally with one extension speed that stretches the parent-to-child distance along
// a body axis (the paper's elastic riser length, Eq. 16). Evaluating the chain gives, per body,
// the partial angular velocity matrix Omega (Eq. 12), the partial velocity matrix V of its CG
// (Eq. 20), the remainder accelerations (Eqs. 14a, 14c, 22) and the velocities, for any n_u.
//
// Frames and names follow the monogram convention: C_N_B maps body components to N; Omega_B and
// w_NB_B are in the body frame; positions, V, v and a_r of points are in N.
#include <array>
#include <initializer_list>
#include <utility>

#include "prps/math/types.hpp"
#include "prps/multibody/euler_sequence.hpp"

namespace prps::multibody {

/// A point fixed in a body, optionally sliding along a body axis with an extension coordinate:
/// rho_B = offset_B + extension_scale * q[extension_index] * extension_axis_B.
/// With an extension, rho_B's rate is extension_scale * u[extension_index] * extension_axis_B.
struct PointSpec {
  int extension_index = -1;  // index into q and u of the extension coordinate, -1 for none
  Vec3 extension_axis_B = Vec3::UnitX();
  double extension_scale = 0.0;
};

/// How a body is connected to its parent.
struct JointSpec {
  enum class Kind { kFree, kEuler };
  Kind kind = Kind::kEuler;
  EulerSequence rotation;  // kFree: attitude sequence N -> body; kEuler: parent -> body
  int angle_index = 0;     // first Euler angle in q
  int rate_index =
      0;  // kFree: first body rate (omega in body frame) in u; kEuler: first angle rate
  int position_index = 0;  // kFree only: position of the CG in N, in q
  int velocity_index = 0;  // kFree only: velocity of the CG in N, in u
  int parent = -1;         // -1 for the root (kFree)
  PointSpec attachment;    // kEuler: joint point on the parent, measured from the parent's origin
};

/// One body: its joint and where its CG lies relative to its origin (the root's origin is its CG;
/// a jointed body's origin is its inboard joint point).
struct BodySpec {
  JointSpec joint;
  PointSpec cg;
};

/// Geometry that may change between evaluations (extension-free parts of the point offsets).
template <int NB>
struct ChainGeometry {
  std::array<Vec3, NB> cg_offset_B{};  // CG from the body origin, body frame
  std::array<Vec3, NB>
      attachment_offset_B{};  // inboard joint from the parent's origin, parent frame
};

/// Kinematics of one point: position, partial velocity matrix, velocity, remainder acceleration.
template <int NU>
struct PointKinematics {
  Vec3 r_N = Vec3::Zero();
  Mat<3, NU> V_N = Mat<3, NU>::Zero();
  Vec3 v_N = Vec3::Zero();
  Vec3 a_r_N = Vec3::Zero();
};

/// Kinematics of one body at one state.
template <int NU>
struct BodyKinematics {
  Mat3 C_N_B = Mat3::Identity();
  Mat<3, NU> Omega_B = Mat<3, NU>::Zero();  // Eq. 12 rows of this body
  Vec3 w_NB_B = Vec3::Zero();
  Vec3 alpha_r_B = Vec3::Zero();  // Eqs. 14a, 14c
  EulerJointState joint;          // the joint's own rotation, Gamma and rate term
  PointKinematics<NU> origin;     // the root's CG, or the inboard joint point
  PointKinematics<NU> cg;
  // The speeds this body's Omega and V can depend on (its own and its ancestors' joints), in
  // increasing order; every other column of Omega_B and cg.V_N is zero. The Kane assembly skips
  // the zero columns (the payload of the PRPS has 6 of 12, the riser 9).
  std::array<int, NU> active_speeds{};
  int active_count = 0;
};

/// A static tree topology: n_u speeds, NB bodies.
template <int NU, int NB>
struct ChainTopology {
  std::array<BodySpec, NB> bodies;
};

namespace detail {

/// Carries a point rigidly attached (with optional extension) to a body from the body's origin:
/// r_P = r_O + rho, V_P = V_O - [rho]x C Omega + extension column,
/// a_r,P = a_r,O + (C alpha_r) x rho + w x (w x rho) + 2 w x rho_dot (the last is the Coriolis
/// term of the extending riser that Eq. 21 shows and Eq. 22 omits; MODEL.md section 2).
template <int NU>
void carry_point(const BodyKinematics<NU>& body, const Mat<3, NU>& C_Omega_N, const Vec3& w_NB_N,
                 const Vec3& alpha_r_N, const Vec3& offset_B, const PointSpec& spec,
                 const Vec<NU>& q, const Vec<NU>& u, PointKinematics<NU>& out) {
  Vec3 rho_B = offset_B;
  Vec3 rho_dot_N = Vec3::Zero();
  Vec3 ext_dir_N = Vec3::Zero();
  if (spec.extension_index >= 0) {
    rho_B += spec.extension_scale * q[spec.extension_index] * spec.extension_axis_B;
    ext_dir_N = spec.extension_scale * (body.C_N_B * spec.extension_axis_B);
    rho_dot_N = ext_dir_N * u[spec.extension_index];
  }
  const Vec3 rho_N = body.C_N_B * rho_B;
  out.r_N = body.origin.r_N + rho_N;
  // -[rho]x Omega_N, one cross product per column: (omega_j x rho).
  out.V_N = body.origin.V_N;
  for (int j = 0; j < NU; ++j) out.V_N.col(j) += C_Omega_N.col(j).cross(rho_N);
  if (spec.extension_index >= 0) out.V_N.col(spec.extension_index) += ext_dir_N;
  out.v_N = body.origin.v_N + w_NB_N.cross(rho_N) + rho_dot_N;
  out.a_r_N = body.origin.a_r_N + alpha_r_N.cross(rho_N) + w_NB_N.cross(w_NB_N.cross(rho_N)) +
              2.0 * w_NB_N.cross(rho_dot_N);
}

/// Sorted union of the parent's active speeds and `extra` (indices < 0 ignored).
template <int NU>
void merge_active(const BodyKinematics<NU>* parent,
                  std::initializer_list<std::pair<int, int>> ranges, BodyKinematics<NU>& b) {
  std::array<bool, NU> used{};
  if (parent) {
    for (int i = 0; i < parent->active_count; ++i) used[parent->active_speeds[i]] = true;
  }
  for (const auto& [first, count] : ranges) {
    for (int i = first; i >= 0 && i < first + count; ++i) used[i] = true;
  }
  b.active_count = 0;
  for (int i = 0; i < NU; ++i) {
    if (used[i]) b.active_speeds[b.active_count++] = i;
  }
}

}  // namespace detail

/// Evaluates the kinematics of every body of `topo` at (q, u) with the current `geometry`.
///
/// `before_cg(k, body, cg_offset_B)` is called for each body once its orientation, angular
/// velocity and origin are known and before its CG is placed; it may change the CG offset (the
/// parachute's CG depends on the air density where it lies, Eq. 17), which is written back to
/// `geometry`.
template <int NU, int NB, class BeforeCg>
void evaluate_chain(const ChainTopology<NU, NB>& topo, ChainGeometry<NB>& geometry,
                    const Vec<NU>& q, const Vec<NU>& u, std::array<BodyKinematics<NU>, NB>& out,
                    BeforeCg&& before_cg) {
  std::array<Mat<3, NU>, NB> C_Omega_N;  // Omega expressed in N, reused by every point on a body
  std::array<Vec3, NB> w_N, alpha_r_N;
  for (int k = 0; k < NB; ++k) {
    const JointSpec& joint = topo.bodies[k].joint;
    BodyKinematics<NU>& b = out[k];
    if (joint.kind == JointSpec::Kind::kFree) {
      // Root: attitude from its Euler sequence, body rates and CG velocity are speeds (Eqs. 11a,
      // 19a).
      static constexpr std::array<double, 3> kNoRates{0.0, 0.0, 0.0};  // root rates are u, not qdot
      b.joint = evaluate_euler(joint.rotation, q.data() + joint.angle_index, kNoRates.data());
      b.C_N_B = b.joint.C_P_C;
      b.Omega_B.setZero();
      b.Omega_B.template middleCols<3>(joint.rate_index).setIdentity();
      b.w_NB_B = u.template segment<3>(joint.rate_index);
      b.alpha_r_B.setZero();
      b.origin.r_N = q.template segment<3>(joint.position_index);
      b.origin.V_N.setZero();
      b.origin.V_N.template middleCols<3>(joint.velocity_index).setIdentity();
      b.origin.v_N = u.template segment<3>(joint.velocity_index);
      b.origin.a_r_N.setZero();
      detail::merge_active<NU>(nullptr, {{joint.rate_index, 3}, {joint.velocity_index, 3}}, b);
    } else {
      // Jointed body: angular velocity and remainder acceleration through the joint (Eqs. 11, 14).
      const int p = joint.parent;
      const BodyKinematics<NU>& parent = out[p];
      b.joint =
          evaluate_euler(joint.rotation, q.data() + joint.angle_index, u.data() + joint.rate_index);
      const Mat3 C_B_P = b.joint.C_P_C.transpose();
      b.C_N_B = parent.C_N_B * b.joint.C_P_C;
      b.Omega_B = C_B_P * parent.Omega_B;
      b.Omega_B.middleCols(joint.rate_index, joint.rotation.count) +=
          b.joint.Gamma.leftCols(joint.rotation.count);
      const Vec3 w_parent_B = C_B_P * parent.w_NB_B;
      b.w_NB_B = w_parent_B + b.joint.w_rel_C;
      b.alpha_r_B =
          C_B_P * parent.alpha_r_B + b.joint.gamma_dot_qdot + w_parent_B.cross(b.joint.w_rel_C);
      // The joint point rides on the parent (Eqs. 15b, 15d).
      detail::carry_point(parent, C_Omega_N[p], w_N[p], alpha_r_N[p],
                          geometry.attachment_offset_B[k], joint.attachment, q, u, b.origin);
      detail::merge_active<NU>(
          &parent,
          {{joint.rate_index, joint.rotation.count}, {joint.attachment.extension_index, 1}}, b);
    }
    if (topo.bodies[k].cg.extension_index >= 0) {
      detail::merge_active<NU>(&b, {{topo.bodies[k].cg.extension_index, 1}}, b);
    }
    C_Omega_N[k] = b.C_N_B * b.Omega_B;
    w_N[k] = b.C_N_B * b.w_NB_B;
    alpha_r_N[k] = b.C_N_B * b.alpha_r_B;
    // The CG rides on the body (Eqs. 15c, 15e, 19, 20, 21, 22).
    before_cg(k, static_cast<const BodyKinematics<NU>&>(b), geometry.cg_offset_B[k]);
    detail::carry_point(b, C_Omega_N[k], w_N[k], alpha_r_N[k], geometry.cg_offset_B[k],
                        topo.bodies[k].cg, q, u, b.cg);
  }
}

/// evaluate_chain with fixed CG offsets.
template <int NU, int NB>
void evaluate_chain(const ChainTopology<NU, NB>& topo, const ChainGeometry<NB>& geometry,
                    const Vec<NU>& q, const Vec<NU>& u, std::array<BodyKinematics<NU>, NB>& out) {
  ChainGeometry<NB> g = geometry;
  evaluate_chain(topo, g, q, u, out, [](int, const BodyKinematics<NU>&, Vec3&) {});
}

}  // namespace prps::multibody
