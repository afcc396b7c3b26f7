#pragma once
// The Newton-Euler equations of motion of a cluster (the tree of system/cluster_layout.hpp),
// independent of the Kane assembly: the cross-check of the Kane core's clusters, as
// newton_euler.hpp is for the paper's chain. Its conventions and body equations are that file's
// (the shared pieces are in newton_euler_terms.hpp); what is new is the bookkeeping of a tree.
//
// Bodies: the payload B1 on the free joint (no reaction), [the confluence riser], and per leg a
// riser B2_i and a canopy B3_i. Each body k gets its Newton equation in N and its Euler equation
// about its CG in its frame, with the variable-mass terms (Eq. 3: -Idot w, -mdot (v - v_ref)):
//
//   m_k a_Ok = F_k - mdot_k (v_Ok - v_ref,k) + F_Jk - sum_(children c) F_Jc
//   I_k alpha_k + Idot_k w_k + w_k x I_k w_k = M_k + (moments of those forces and couples)
//
// F_Jk is the force of k's parent on k at k's joint point J_k. Each riser joint (universal Y-Z,
// from the payload or from the confluence riser's far end) also carries the constraint couple
// mu_k n_k of the one direction it cannot turn about, n_k = Y_parent x Z_k; each canopy joint
// (spherical, at its riser's far end) carries the force only. The body accelerations are written
// in terms of udot through the joints' own acceleration relations (newton_euler_terms.hpp), walking
// the tree from the payload outwards: across a joint the angular acceleration of the child
// (Eqs. 14b, 14d), along a body the acceleration of a point on it, sliding with a riser's
// length (the extension Coriolis terms of Eq. 21).
//
// Each riser of length L adds one relation: its CG stays at the middle (Eq. 16), so its inboard
// end slides by -Ldot/2 and its far end by +Ldot/2 relative to it, and everything outboard moves
// with the far end. The generalized equation of Ldot written with the reactions is then
//
//   X_R . (F_JR + sum_(children c of R) F_Jc) = 2 Q_L
//
// with Q_L the generalized force the prepared workspace applies directly to that speed
// (WorkspaceOf::direct_force: the confluence form's riser springs, -T; zero in the payload form,
// where the springs are loads on the payload and the canopies). For one leg in the payload form
// this is newton_euler.hpp's F_J1 . X_B2 + F_J2 . X_B2 = 0. A rigid riser (MODEL.md 4, switch)
// replaces it by Lddot = 0, and its constraint tension is Q_L - X_R . (F_JR + sum F_Jc) / 2.
//
// Unknowns z = [udot; per jointed body in body order: F_Jk (3), then mu_k (1) for a riser]:
//   payload form:    (6 + 6N) + N (3 + 1 + 3)           = 6 + 13N  (the chain's 19 for N = 1)
//   confluence form: (9 + 6N) + (3 + 1) + N (3 + 1 + 3) = 13 + 13N
// against 6 per body plus one per riser: one square linear system, solved by LU with partial
// pivoting on a dynamic-size matrix (a cross-check, not the hot path: no unrolled solve to
// compile per layout).
//
// Shared with the Kane path: system::prepare<L>() (kinematic equations, positions, velocities,
// angular velocities, attitudes, mass properties and loads) and the tree's description (each
// body's parent and which riser length slides which point, L::kTopology.bodies). Not shared:
// partial velocities, remainder accelerations, the mass matrix and the Kane solve.
//
// Compiled for every cluster layout (1 to kMaxCanopies canopies, both forms) in
// tree_newton_euler.cpp.
#include <array>

#include <Eigen/Core>

#include "prps/math/types.hpp"
#include "prps/system/prps_model.hpp"

namespace prps::newton_euler {

/// The reaction at one joint of the tree, acting on the body the joint carries (its parent feels
/// the opposite).
struct TreeJointReaction {
  Vec3 force_N = Vec3::Zero();   // force of the parent on the body at the joint point, in N [N]
  bool has_couple = false;       // a universal (riser) joint
  Vec3 axis_N = Vec3::Zero();    // n = Y_parent x Z_body, direction of the couple
  double couple_Nm = 0.0;        // mu
  Vec3 couple_N = Vec3::Zero();  // mu n [N m]
};

/// Number of unknowns (and equations) of the tree Newton-Euler system of layout L.
template <class L>
constexpr int tree_unknowns() {
  int n = L::kNu;
  for (int k = 1; k < L::kNb; ++k) n += L::kTopology.bodies[k].joint.rotation.count == 2 ? 4 : 3;
  return n;
}

/// Preallocated state of one evaluation of layout L.
template <class L>
struct TreeWorkspace {
  system::WorkspaceOf<L> prep;  // kinematics, mass properties and loads from system::prepare<L>
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(tree_unknowns<L>(), tree_unknowns<L>());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(tree_unknowns<L>());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(tree_unknowns<L>());
  Vec<L::kNu> udot = Vec<L::kNu>::Zero();
  std::array<TreeJointReaction, L::kNb> reactions{};  // by body; the payload's stays zero
};

/// Newton-Euler equations of motion at (t, q, u) of a model of layout L: fills ws.prep (qdot,
/// kinematics, loads; a rigid riser's tension is its constraint tension), ws.udot and
/// ws.reactions. Throws system::DynamicsError at the payload attitude singularity.
template <class L>
void evaluate_tree(const system::PrpsModel& model, double t, const Vec<L::kNq>& q,
                   const Vec<L::kNu>& u, TreeWorkspace<L>& ws);

/// The solve alone, on kinematics, mass properties and loads already in ws.prep (from
/// system::prepare<L> at the same q, u).
template <class L>
void solve_tree_prepared(const system::PrpsModel& model, const Vec<L::kNq>& q, const Vec<L::kNu>& u,
                         TreeWorkspace<L>& ws);

/// Integrator right-hand side over y = [q; u].
template <class L>
void tree_derivatives(const system::PrpsModel& model, double t, const Vec<L::kNy>& y,
                      Vec<L::kNy>& dydt, TreeWorkspace<L>& ws);

}  // namespace prps::newton_euler
