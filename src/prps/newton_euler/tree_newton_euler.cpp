#include "prps/newton_euler/tree_newton_euler.hpp"

#include <Eigen/LU>

#include "prps/math/rotations.hpp"
#include "prps/newton_euler/newton_euler_terms.hpp"

namespace prps::newton_euler {

namespace {

using multibody::Axis;
using multibody::BodySpec;
using multibody::JointSpec;
using multibody::PointSpec;

// The joints whose relations are written out in newton_euler_terms.hpp: the free root (Euler
// angles or a quaternion), the risers' universal Y-Z and the canopies' spherical Y-X-Z or Y-Z-X
// or ball joint (quaternion). A layout with any other joint would need its own relation, so it
// does not compile here.
constexpr bool is_universal(const JointSpec& j) {
  return j.rotation.count == 2 && j.rotation.axes[0] == Axis::kY && j.rotation.axes[1] == Axis::kZ;
}
// A canopy's spherical joint: Y-X-Z (one canopy, Eq. 6) or Y-Z-X (a cluster, twist last).
constexpr bool is_twist_last(const JointSpec& j) {
  return j.rotation.count == 3 && j.rotation.axes[0] == Axis::kY &&
         j.rotation.axes[1] == Axis::kZ && j.rotation.axes[2] == Axis::kX;
}
constexpr bool is_spherical(const JointSpec& j) {
  return is_twist_last(j) || (j.rotation.count == 3 && j.rotation.axes[0] == Axis::kY &&
                              j.rotation.axes[1] == Axis::kX && j.rotation.axes[2] == Axis::kZ);
}
template <class L>
constexpr bool has_known_joints() {
  const auto& bodies = L::kTopology.bodies;
  if (bodies[0].joint.kind != JointSpec::Kind::kFree) return false;
  for (int k = 1; k < L::kNb; ++k) {
    if (!is_universal(bodies[k].joint) && !is_spherical(bodies[k].joint)) return false;
  }
  return true;
}

// Where each joint's reaction sits in z: the first column of F_Jk (3), then mu_k for a riser.
template <class L>
constexpr std::array<int, L::kNb> reaction_columns() {
  std::array<int, L::kNb> col{};
  int next = L::kNu;
  col[0] = -1;  // the free joint carries nothing
  for (int k = 1; k < L::kNb; ++k) {
    col[k] = next;
    next += is_universal(L::kTopology.bodies[k].joint) ? 4 : 3;
  }
  return col;
}

// The velocity of a point sliding with an extension (PointSpec) in the frame of body `frame`,
// and its acceleration column: scale * Ldot * axis, and scale * axis on the Lddot column.
template <int NU>
Vec3 sliding_rate_N(const PointSpec& spec, const Mat3& C_N_frame, const Vec<NU>& u) {
  if (spec.extension_index < 0) return Vec3::Zero();
  return spec.extension_scale * u[spec.extension_index] *
         C_N_frame.col(static_cast<int>(spec.extension_axis));
}
template <int NU>
void add_sliding_column(const PointSpec& spec, const Mat3& C_N_frame, detail::Affine<NU>& a) {
  if (spec.extension_index < 0) return;
  a.J.col(spec.extension_index) +=
      spec.extension_scale * C_N_frame.col(static_cast<int>(spec.extension_axis));
}

// The equations: six per body and one per riser (the bodies whose CG slides with a length).
template <class L>
constexpr int tree_equations() {
  int n = 6 * L::kNb;
  for (int k = 1; k < L::kNb; ++k) n += L::kTopology.bodies[k].cg.extension_index >= 0 ? 1 : 0;
  return n;
}

template <class L>
struct TreeSolve {
  static constexpr int NU = L::kNu, NB = L::kNb, NZ = tree_unknowns<L>();
  static_assert(tree_equations<L>() == NZ, "as many equations as unknowns");
  static_assert(has_known_joints<L>(),
                "the tree Newton-Euler knows the free, Y-Z and Y-X-Z joints");
  static constexpr std::array<BodySpec, NB> kBodies = L::kTopology.bodies;
  static constexpr std::array<int, NB> kReaction = reaction_columns<L>();
  using Affine = detail::Affine<NU>;

  static void solve(const system::PrpsModel& model, const Vec<L::kNq>& q, const Vec<NU>& u,
                    TreeWorkspace<L>& ws) {
    system::WorkspaceOf<L>& p = ws.prep;
    // Body accelerations from the payload outwards (parents come first).
    std::array<Affine, NB> alpha_B, a_origin_N, a_cg_N;
    for (int k = 0; k < NB; ++k) {
      const JointSpec& joint = kBodies[k].joint;
      const auto& kin = p.kin[k];
      if (joint.kind == JointSpec::Kind::kFree) {
        // Payload: body rates and CG velocity are speeds, so alpha_B1 = (pdot, qdot, rdot) and
        // a_O1 = (vx0dot, vy0dot, vz0dot) (Eqs. 7-8); its origin is its CG.
        alpha_B[k] = Affine{};
        alpha_B[k].J.template middleCols<3>(joint.rate_index).setIdentity();
        a_origin_N[k] = Affine{};
        a_origin_N[k].J.template middleCols<3>(joint.velocity_index).setIdentity();
        a_cg_N[k] = a_origin_N[k];
        continue;
      }
      const int parent = joint.parent;
      const auto& pk = p.kin[parent];
      // Angular acceleration through the joint (Eqs. 5-6, 10, 14b, 14d).
      const int r = joint.rate_index, n = joint.rotation.count;
      const detail::JointRates rates =
          joint.quaternion      ? detail::ball_joint()
          : is_universal(joint) ? detail::universal_joint(q[joint.angle_index + 1], u[r], u[r + 1])
          : is_twist_last(joint)
              ? detail::spherical_joint_yzx(q[joint.angle_index + 1], q[joint.angle_index + 2],
                                            u.template segment<3>(r))
              : detail::spherical_joint(q[joint.angle_index + 1], q[joint.angle_index + 2],
                                        u.template segment<3>(r));
      const Vec3 w_rel_C = rates.G.leftCols(n) * u.segment(r, n);
      const Mat3 C_C_P = kin.C_N_B.transpose() * pk.C_N_B;
      alpha_B[k] = detail::child_angular_acceleration(alpha_B[parent], C_C_P, pk.w_NB_B, rates,
                                                      w_rel_C, r, n);
      // The joint point rides on the parent from the parent's origin (sliding with the parent's
      // length when it is a riser's far end); the CG rides on the body from the joint point
      // (sliding with its own length when it is a riser's middle).
      const PointSpec& attachment = joint.attachment;
      a_origin_N[k] = detail::point_acceleration(a_origin_N[parent], alpha_B[parent], pk.C_N_B,
                                                 pk.w_NB_N, kin.origin.r_N - pk.origin.r_N,
                                                 sliding_rate_N<NU>(attachment, pk.C_N_B, u));
      add_sliding_column(attachment, pk.C_N_B, a_origin_N[k]);
      const PointSpec& cg = kBodies[k].cg;
      a_cg_N[k] = detail::point_acceleration(a_origin_N[k], alpha_B[k], kin.C_N_B, kin.w_NB_N,
                                             kin.cg.r_N - kin.origin.r_N,
                                             sliding_rate_N<NU>(cg, kin.C_N_B, u));
      add_sliding_column(cg, kin.C_N_B, a_cg_N[k]);
    }

    // Body equations (rows 6k .. 6k + 5) with the active loads and variable-mass terms.
    Eigen::MatrixXd& A = ws.A;
    Eigen::VectorXd& b = ws.b;
    A.setZero(NZ, NZ);
    b.setZero(NZ);
    for (int k = 0; k < NB; ++k) {
      detail::body_equations<NU>(p.inertia[k], p.loads[k], p.kin[k], a_cg_N[k], alpha_B[k], 6 * k,
                                 A, b);
    }

    // Joint reactions, moved to the left side: body k gets F_Jk at J_k and mu_k n_k, its parent
    // the opposite. Moments about each CG, in each body's frame.
    for (int k = 1; k < NB; ++k) {
      const int parent = kBodies[k].joint.parent, f = kReaction[k];
      const auto& kin = p.kin[k];
      const auto& pk = p.kin[parent];
      const Vec3& r_J_N = kin.origin.r_N;
      A.block<3, 3>(6 * k, f) = -Mat3::Identity();
      A.block<3, 3>(6 * k + 3, f) = -kin.C_N_B.transpose() * math::skew(r_J_N - kin.cg.r_N);
      A.block<3, 3>(6 * parent, f) = Mat3::Identity();
      A.block<3, 3>(6 * parent + 3, f) = pk.C_N_B.transpose() * math::skew(r_J_N - pk.cg.r_N);
      TreeJointReaction& reaction = ws.reactions[k];
      reaction.has_couple = is_universal(kBodies[k].joint);
      if (reaction.has_couple) {
        // Y_parent x Z_body: unit, since the joint keeps the two axes normal.
        reaction.axis_N = pk.C_N_B.col(1).cross(kin.C_N_B.col(2));
        A.block<3, 1>(6 * k + 3, f + 3) = -kin.C_N_B.transpose() * reaction.axis_N;
        A.block<3, 1>(6 * parent + 3, f + 3) = pk.C_N_B.transpose() * reaction.axis_N;
      }
    }

    // One relation per riser (see the header): its own joint force plus its children's along its
    // axis balance its direct generalized force, or Lddot = 0 if rigid.
    std::array<int, NB> length_row{};
    int row = 6 * NB;
    for (int k = 1; k < NB; ++k) {
      const int e = kBodies[k].cg.extension_index;
      length_row[k] = -1;
      if (e < 0) continue;
      length_row[k] = row;
      if (is_rigid(model, e)) {
        A.col(e).setZero();
        A(row, e) = 1.0;
        b[row] = 0.0;
      } else {
        const Vec3 x_N = p.kin[k].C_N_B.col(0);
        A.block<1, 3>(row, kReaction[k]) = x_N.transpose();
        for (int c = k + 1; c < NB; ++c) {
          if (kBodies[c].joint.parent == k) A.block<1, 3>(row, kReaction[c]) = x_N.transpose();
        }
        b[row] = 2.0 * p.direct_force[e];
      }
      ++row;
    }

    // One solve for accelerations and reactions.
    ws.z = Eigen::PartialPivLU<Eigen::MatrixXd>(A).solve(b);
    for (int k = 1; k < NB; ++k) {
      const int e = kBodies[k].cg.extension_index;
      if (e >= 0 && is_rigid(model, e)) ws.z[e] = 0.0;  // its column was removed: exactly zero
    }
    ws.udot = ws.z.head(NU);
    p.udot = ws.udot;  // the shared workspace reports the accelerations too
    for (int k = 1; k < NB; ++k) {
      TreeJointReaction& reaction = ws.reactions[k];
      reaction.force_N = ws.z.template segment<3>(kReaction[k]);
      reaction.couple_Nm = reaction.has_couple ? ws.z[kReaction[k] + 3] : 0.0;
      reaction.couple_N = reaction.couple_Nm * reaction.axis_N;
    }
    // A rigid riser's tension from its axial reactions (the relation it no longer obeys).
    for (int k = 1; k < NB; ++k) {
      const int e = kBodies[k].cg.extension_index;
      if (e < 0 || !is_rigid(model, e)) continue;
      const Vec3 x_N = p.kin[k].C_N_B.col(0);
      Vec3 axial = ws.reactions[k].force_N;
      for (int c = k + 1; c < NB; ++c) {
        if (kBodies[c].joint.parent == k) axial += ws.reactions[c].force_N;
      }
      const double tension = p.direct_force[e] - 0.5 * x_N.dot(axial);
      if (L::kConfluence && e == L::kConfluenceExtension) {
        p.confluence_tension_N = tension;
      } else {
        p.riser_tension_N[e - L::kFirstLegExtension] = tension;
      }
    }
  }

  // Whether the riser whose length is speed e is rigid (MODEL.md 4, switch).
  static bool is_rigid(const system::PrpsModel& model, int e) {
    if (L::kConfluence && e == L::kConfluenceExtension) {
      return model.params().confluence.riser.law == models::RiserLaw::kRigid;
    }
    return model.leg(e - L::kFirstLegExtension).riser.law == models::RiserLaw::kRigid;
  }
};

}  // namespace

template <class L>
void evaluate_tree(const system::PrpsModel& model, double t, const Vec<L::kNq>& q,
                   const Vec<L::kNu>& u, TreeWorkspace<L>& ws) {
  system::prepare<L>(model, t, q, u, ws.prep);
  solve_tree_prepared<L>(model, q, u, ws);
}

template <class L>
void solve_tree_prepared(const system::PrpsModel& model, const Vec<L::kNq>& q, const Vec<L::kNu>& u,
                         TreeWorkspace<L>& ws) {
  TreeSolve<L>::solve(model, q, u, ws);
}

template <class L>
void tree_derivatives(const system::PrpsModel& model, double t, const Vec<L::kNy>& y,
                      Vec<L::kNy>& dydt, TreeWorkspace<L>& ws) {
  evaluate_tree<L>(model, t, y.template head<L::kNq>(), y.template tail<L::kNu>(), ws);
  dydt.template head<L::kNq>() = ws.prep.qdot;
  dydt.template tail<L::kNu>() = ws.udot;
}

// Every cluster layout (cluster_layout.hpp: 1 to kMaxCanopies canopies, both forms, both
// attitudes); the list
// below is written out, so it must grow with kMaxCanopies.
static_assert(system::kMaxCanopies == 4, "instantiate the tree Newton-Euler for every layout");
#define PRPS_TREE_NEWTON_EULER_L(L)                                                       \
  template void evaluate_tree<L>(const system::PrpsModel&, double, const Vec<L::kNq>&,    \
                                 const Vec<L::kNu>&, TreeWorkspace<L>&);                  \
  template void solve_tree_prepared<L>(const system::PrpsModel&, const Vec<L::kNq>&,      \
                                       const Vec<L::kNu>&, TreeWorkspace<L>&);            \
  template void tree_derivatives<L>(const system::PrpsModel&, double, const Vec<L::kNy>&, \
                                    Vec<L::kNy>&, TreeWorkspace<L>&);
#define PRPS_TREE_NEWTON_EULER(N, FORM)                                                      \
  using Euler##N##FORM = system::ClusterLayout<N, system::AttachmentForm::FORM>;             \
  using Quaternion##N##FORM =                                                                \
      system::ClusterLayout<N, system::AttachmentForm::FORM, system::Attitude::kQuaternion>; \
  PRPS_TREE_NEWTON_EULER_L(Euler##N##FORM)                                                   \
  PRPS_TREE_NEWTON_EULER_L(Quaternion##N##FORM)
PRPS_TREE_NEWTON_EULER(1, kPayload)
PRPS_TREE_NEWTON_EULER(2, kPayload)
PRPS_TREE_NEWTON_EULER(3, kPayload)
PRPS_TREE_NEWTON_EULER(4, kPayload)
PRPS_TREE_NEWTON_EULER(1, kConfluence)
PRPS_TREE_NEWTON_EULER(2, kConfluence)
PRPS_TREE_NEWTON_EULER(3, kConfluence)
PRPS_TREE_NEWTON_EULER(4, kConfluence)
#undef PRPS_TREE_NEWTON_EULER

}  // namespace prps::newton_euler
