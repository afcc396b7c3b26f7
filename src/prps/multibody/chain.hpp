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
// Omega and V are kept compact: only the columns of the speeds a body depends on are stored
// (SpeedColumns), because most columns are zero (the PRPS payload's Omega has 3 of 12, the
// riser's 5) and the root's translation columns of V are the identity for every body. Which
// columns those are depends on the topology alone, so make_chain works them out once (ChainPlan).
// Each column is built directly instead of by carrying whole 3 x n_u matrices down the chain:
// a rotation speed j turns everything outboard of its joint about the joint point p_j with the
// axis h_j (in N, the same for every body it moves), so Omega col j = h_j in N (C_B_N h_j in the
// body frame) and V col j = h_j x (r - p_j); an extension speed moves outboard points along its
// axis. This gives
// the same matrices as the recursive Eqs. 12 and 20 (tests compare the two, and both with finite
// differences).
//
// A topology is a compile-time constant (`constexpr auto kTopo = make_chain<NU, NB>(bodies)`)
// and the evaluation is instantiated for it (evaluate_chain<kTopo>): every column index and joint
// axis becomes a constant and every loop unrolls. A new topology (a parachute cluster) is a new
// constant, not new code (system/cluster_layout.hpp makes one per (N, form)). What each step of
// this design saved is measured in docs/performance.md.
//
// Frames and names follow the monogram convention: C_N_B maps body components to N; Omega_B and
// w_NB_B are in the body frame; positions, V, v and a_r of points are in N.
#include <array>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "prps/math/quaternion.hpp"
#include "prps/math/static_for.hpp"
#include "prps/math/types.hpp"
#include "prps/multibody/euler_sequence.hpp"

namespace prps::multibody {

/// A point fixed in a body, optionally sliding along a body axis with an extension coordinate:
/// rho_B = offset_B + extension_scale * q[coordinate()] * e_(extension_axis).
/// With an extension, rho_B's rate is extension_scale * u[extension_index] * e_(extension_axis).
struct PointSpec {
  int extension_index = -1;  // index into u of the extension speed, -1 for none
  Axis extension_axis = Axis::kX;
  double extension_scale = 0.0;
  int extension_coordinate = -1;  // index into q of the extension, -1: the speed's index
  /// Where the extension's coordinate sits in q (a layout with quaternions has more coordinates
  /// than speeds, so the two indices differ past the first quaternion).
  constexpr int coordinate() const {
    return extension_coordinate >= 0 ? extension_coordinate : extension_index;
  }
};

/// How a body is connected to its parent.
///
/// With `quaternion`, the rotation is a unit quaternion (math/quaternion.hpp) in q[angle_index ..
/// angle_index + 3] instead of Euler angles, and the three rotation speeds are the body's
/// angular velocity relative to its parent in body components (the free root: w_NB_B, as with
/// Euler angles; a jointed body: a ball joint, Gamma = identity and no Gammadot term). `rotation`
/// then only says in which sequence initial angles are given and outputs are shown.
struct JointSpec {
  enum class Kind { kFree, kEuler };
  Kind kind = Kind::kEuler;
  EulerSequence rotation;  // kFree: attitude sequence N -> body; kEuler: parent -> body
  bool quaternion = false;
  int angle_index = 0;  // first Euler angle (or the quaternion's w) in q
  int rate_index =
      0;  // kFree: first body rate (omega in body frame) in u; kEuler: first angle rate
  int position_index = 0;  // kFree only: position of the CG in N, in q
  int velocity_index = 0;  // kFree only: velocity of the CG in N, in u
  int parent = -1;         // -1 for the root (kFree)
  PointSpec attachment;    // kEuler: joint point on the parent, measured from the parent's origin
};

/// One body: its joint and where its CG lies relative to its origin (the root's origin is its CG,
/// so the root's `cg` must stay empty; a jointed body's origin is its inboard joint point).
struct BodySpec {
  JointSpec joint;
  PointSpec cg;
};

/// Geometry that may change between evaluations (extension-free parts of the point offsets).
template <int NB>
struct ChainGeometry {
  std::array<Vec3, NB> cg_offset_B{};  // CG from the body origin, body frame (zero for the root)
  std::array<Vec3, NB>
      attachment_offset_B{};  // inboard joint from the parent's origin, parent frame
};

/// Position, velocity and remainder acceleration of a point (Eqs. 15, 19, 21-22).
struct PointKinematics {
  Vec3 r_N = Vec3::Zero();
  Vec3 v_N = Vec3::Zero();
  Vec3 a_r_N = Vec3::Zero();
};

/// The speeds a body's Omega and V depend on, in ascending order. Column a of the compact Omega
/// is column omega[a] of Omega (Eq. 12); column a of the compact V is column v[a] of V (Eq. 20);
/// besides those, V has the identity in the root's three translation columns (translation ..
/// translation + 2), which is left implicit. Every other column is zero.
template <int NU>
struct SpeedColumns {
  std::array<int, NU> omega{};
  int omega_count = 0;
  std::array<int, NU> v{};
  int v_count = 0;
  int translation = -1;
};

/// A 3 x n_u partial matrix stored by rows (compact Omega and V).
template <int NU>
using PartialRows = Eigen::Matrix<double, 3, NU, Eigen::RowMajor>;

/// Kinematics of one body at one state.
template <int NU>
struct BodyKinematics {
  Mat3 C_N_B = Mat3::Identity();
  Vec3 w_NB_B = Vec3::Zero();
  Vec3 w_NB_N = Vec3::Zero();
  Vec3 alpha_r_B = Vec3::Zero();  // Eqs. 14a, 14c
  EulerJointState joint;          // the joint's own rotation, Gamma and rate term
  PointKinematics origin;         // the root's CG, or the inboard joint point
  PointKinematics cg;
  // Compact partial matrices; which speeds their columns stand for is the topology's
  // plan.bodies[k].columns (SpeedColumns). Row-major: the assembly (kane.hpp) works on whole
  // rows, one N component of every column, which vectorize.
  PartialRows<NU> Omega_c_N = PartialRows<NU>::Zero();  // compact Omega in N: the axes h_j
  PartialRows<NU> V_c_N = PartialRows<NU>::Zero();  // compact V of the CG, N (translation implicit)
};

/// What make_chain works out once per topology: per body, its speed columns and how each column
/// is built.
template <int NU, int NB>
struct ChainPlan {
  /// A contribution of an extension speed to a body's V: scale * C_N_frame * e_axis.
  struct ExtensionTerm {
    int slot = 0;        // column of the compact V
    int frame_body = 0;  // body whose frame holds the axis
    Axis axis = Axis::kX;
    double scale = 0.0;
  };
  struct Body {
    SpeedColumns<NU> columns;
    // Compact V column a: the body whose origin the rotation speed pivots about, or -1 for an
    // extension column (built from `extension` terms).
    std::array<int, NU> v_pivot_body{};
    std::array<ExtensionTerm, NB + 1> extension{};
    int extension_count = 0;
  };
  std::array<Body, NB> bodies{};
  std::array<int, NU> speed_owner{};  // body whose joint owns each rotation speed, -1 otherwise
};

/// A topology: n_u speeds, NB bodies, n_q coordinates (n_u plus one per quaternion joint), and
/// the plan derived from them (make_chain).
template <int NU, int NB, int NQ = NU>
struct ChainTopology {
  static constexpr int kNu = NU;
  static constexpr int kNb = NB;
  static constexpr int kNq = NQ;
  std::array<BodySpec, NB> bodies{};
  ChainPlan<NU, NB> plan{};
};

/// The sizes of a topology constant, for the signatures of the functions instantiated for it.
template <const auto& Topo>
inline constexpr int kNuOf = std::remove_cvref_t<decltype(Topo)>::kNu;
template <const auto& Topo>
inline constexpr int kNbOf = std::remove_cvref_t<decltype(Topo)>::kNb;
template <const auto& Topo>
inline constexpr int kNqOf = std::remove_cvref_t<decltype(Topo)>::kNq;
/// The kinematics of every body of a topology.
template <const auto& Topo>
using KinematicsOf = std::array<BodyKinematics<kNuOf<Topo>>, kNbOf<Topo>>;

namespace detail {

template <int NU, int NB>
constexpr void add_extension(typename ChainPlan<NU, NB>::Body& body, int speed, int frame_body,
                             const PointSpec& spec) {
  SpeedColumns<NU>& c = body.columns;
  int slot = 0;
  while (slot < c.v_count && c.v[slot] != speed) ++slot;
  if (slot == c.v_count) {
    c.v[c.v_count] = speed;
    body.v_pivot_body[c.v_count] = -1;
    ++c.v_count;
  }
  body.extension[body.extension_count++] = {slot, frame_body, spec.extension_axis,
                                            spec.extension_scale};
}

/// Orders a body's compact columns by speed index (the slot data moves with them), so that the
/// lower triangle of the mass matrix is M(column a, column e) for e <= a.
template <int NU, int NB>
constexpr void sort_columns(typename ChainPlan<NU, NB>::Body& body) {
  SpeedColumns<NU>& c = body.columns;
  for (int a = 1; a < c.omega_count; ++a) {
    for (int e = a; e > 0 && c.omega[e - 1] > c.omega[e]; --e) {
      std::swap(c.omega[e - 1], c.omega[e]);
    }
  }
  std::array<int, NU> order{};
  for (int a = 0; a < c.v_count; ++a) order[a] = a;
  for (int a = 1; a < c.v_count; ++a) {
    for (int e = a; e > 0 && c.v[order[e - 1]] > c.v[order[e]]; --e) {
      std::swap(order[e - 1], order[e]);
    }
  }
  const std::array<int, NU> old_v = c.v, old_pivot = body.v_pivot_body;
  std::array<int, NU> new_slot{};
  for (int a = 0; a < c.v_count; ++a) {
    c.v[a] = old_v[order[a]];
    body.v_pivot_body[a] = old_pivot[order[a]];
    new_slot[order[a]] = a;
  }
  for (int e = 0; e < body.extension_count; ++e) {
    body.extension[e].slot = new_slot[body.extension[e].slot];
  }
}

}  // namespace detail

/// A topology from its bodies: checks the tree (root first, parents before children, indices in
/// range, each rotation speed used once) and works out the plan. Throws std::invalid_argument;
/// in a constant expression an invalid topology does not compile.
template <int NU, int NB, int NQ = NU>
constexpr ChainTopology<NU, NB, NQ> make_chain(const std::array<BodySpec, NB>& bodies) {
  ChainTopology<NU, NB, NQ> topo;
  topo.bodies = bodies;
  ChainPlan<NU, NB>& plan = topo.plan;
  plan.speed_owner.fill(-1);
  const auto in_range = [](int first, int count) { return first >= 0 && first + count <= NU; };
  const auto in_q = [](int first, int count) { return first >= 0 && first + count <= NQ; };
  const auto extension_in_range = [&](const PointSpec& spec) {
    return in_range(spec.extension_index, 1) && in_q(spec.coordinate(), 1);
  };
  const auto claim_rotation = [&](int k, int first, int count) {
    if (!in_range(first, count)) throw std::invalid_argument("chain: rate indices out of range");
    for (int j = first; j < first + count; ++j) {
      if (plan.speed_owner[j] >= 0) throw std::invalid_argument("chain: a speed is used twice");
      plan.speed_owner[j] = k;
    }
  };
  int translation = -1;
  for (int k = 0; k < NB; ++k) {
    const JointSpec& joint = bodies[k].joint;
    auto& b = plan.bodies[k];
    SpeedColumns<NU>& c = b.columns;
    if (joint.rotation.count < 1 || joint.rotation.count > 3) {
      throw std::invalid_argument("chain: a joint has 1 to 3 rotation axes");
    }
    if (joint.kind == JointSpec::Kind::kFree) {
      if (k != 0 || joint.parent != -1) {
        throw std::invalid_argument("chain: only the first body may be the free root");
      }
      if (bodies[k].cg.extension_index >= 0 || joint.rotation.count != 3) {
        throw std::invalid_argument("chain: the root is a rigid body with a 3-angle attitude");
      }
      if (!in_q(joint.position_index, 3) || !in_range(joint.velocity_index, 3) ||
          !in_q(joint.angle_index, joint.quaternion ? 4 : 3)) {
        throw std::invalid_argument("chain: root coordinate indices out of range");
      }
      claim_rotation(k, joint.rate_index, 3);
      translation = joint.velocity_index;
      for (int i = 0; i < 3; ++i) c.omega[c.omega_count++] = joint.rate_index + i;
      // The root rotates about its CG, so its own rates leave its V empty.
    } else {
      if (k == 0) throw std::invalid_argument("chain: the first body must be the free root");
      if (joint.parent < 0 || joint.parent >= k) {
        throw std::invalid_argument("chain: a parent must come before its child");
      }
      if (joint.quaternion && joint.rotation.count != 3) {
        throw std::invalid_argument("chain: a ball joint turns about three axes");
      }
      if (!in_q(joint.angle_index, joint.quaternion ? 4 : joint.rotation.count)) {
        throw std::invalid_argument("chain: angle indices out of range");
      }
      claim_rotation(k, joint.rate_index, joint.rotation.count);
      const auto& parent = plan.bodies[joint.parent].columns;
      for (int a = 0; a < parent.omega_count; ++a) c.omega[c.omega_count++] = parent.omega[a];
      for (int g = 0; g < joint.rotation.count; ++g)
        c.omega[c.omega_count++] = joint.rate_index + g;
      // Every rotation speed above the body moves its CG about that speed's joint point.
      for (int a = 0; a < c.omega_count; ++a) {
        c.v[c.v_count] = c.omega[a];
        b.v_pivot_body[c.v_count++] = plan.speed_owner[c.omega[a]];
      }
      // Extensions: of every joint on the path to the root (axis in that joint's parent frame),
      // then of the body's own CG (axis in its frame).
      for (int a = k; a > 0; a = bodies[a].joint.parent) {
        const PointSpec& att = bodies[a].joint.attachment;
        if (att.extension_index < 0) continue;
        if (!extension_in_range(att)) {
          throw std::invalid_argument("chain: extension index out of range");
        }
        detail::add_extension<NU, NB>(b, att.extension_index, bodies[a].joint.parent, att);
      }
      const PointSpec& cg = bodies[k].cg;
      if (cg.extension_index >= 0) {
        if (!extension_in_range(cg)) {
          throw std::invalid_argument("chain: extension index out of range");
        }
        detail::add_extension<NU, NB>(b, cg.extension_index, k, cg);
      }
    }
  }
  if (translation < 0) throw std::invalid_argument("chain: the first body must be the free root");
  for (auto& b : plan.bodies) {
    b.columns.translation = translation;
    detail::sort_columns<NU, NB>(b);
  }
  return topo;
}

namespace detail {

/// A point riding on a body with offset rho from the body's origin (optionally extending):
/// r_P = r_O + rho, v_P = v_O + w x rho + rho_dot,
/// a_r,P = a_r,O + alpha_r x rho + w x (w x rho) + 2 w x rho_dot (the last is the Coriolis term of
/// the extending riser that Eq. 21 shows and Eq. 22 omits; MODEL.md section 2). Returns rho_N.
template <PointSpec Spec, int NQ, int NU>
Vec3 carry_point(const BodyKinematics<NU>& body, const Vec3& alpha_r_N, const Vec3& offset_B,
                 const Vec<NQ>& q, const Vec<NU>& u, PointKinematics& out) {
  const Vec3& w = body.w_NB_N;
  if constexpr (Spec.extension_index >= 0) {
    constexpr int axis = static_cast<int>(Spec.extension_axis);
    Vec3 rho_B = offset_B;
    rho_B[axis] += Spec.extension_scale * q[Spec.coordinate()];
    Vec3 rho_N = body.C_N_B * rho_B;
    const Vec3 rho_dot_N = (Spec.extension_scale * u[Spec.extension_index]) * body.C_N_B.col(axis);
    const Vec3 w_x_rho = w.cross(rho_N);
    out.r_N = body.origin.r_N + rho_N;
    out.v_N = body.origin.v_N + w_x_rho + rho_dot_N;
    out.a_r_N = body.origin.a_r_N + alpha_r_N.cross(rho_N) + w.cross(w_x_rho + 2.0 * rho_dot_N);
    return rho_N;
  } else {
    Vec3 rho_N = body.C_N_B * offset_B;
    const Vec3 w_x_rho = w.cross(rho_N);
    out.r_N = body.origin.r_N + rho_N;
    out.v_N = body.origin.v_N + w_x_rho;
    out.a_r_N = body.origin.a_r_N + alpha_r_N.cross(rho_N) + w.cross(w_x_rho);
    return rho_N;
  }
}

}  // namespace detail

/// Evaluates the kinematics of every body of the topology `Topo` (a constant made by make_chain)
/// at (q, u) with the current `geometry`.
///
/// `before_cg(k, body, cg_offset_B)` is called for each body once its orientation, angular
/// velocity and origin are known and before its CG is placed; it may change the CG offset (the
/// parachute's CG depends on the air density where it lies, Eq. 17), which is written back to
/// `geometry`.
template <const auto& Topo, class BeforeCg>
void evaluate_chain(ChainGeometry<kNbOf<Topo>>& geometry, const Vec<kNqOf<Topo>>& q,
                    const Vec<kNuOf<Topo>>& u, KinematicsOf<Topo>& out, BeforeCg&& before_cg) {
  constexpr int NU = kNuOf<Topo>, NB = kNbOf<Topo>;
  using Plan = ChainPlan<NU, NB>;
  std::array<Vec3, NU> h_N;         // axis of each rotation speed, N (shared by all it moves)
  std::array<Vec3, NB> origin_rel;  // body origins from the root's, N: no altitude in differences
  std::array<Vec3, NB> alpha_r_N;
  math::static_for<0, NB>([&](auto kc) {
    constexpr int k = decltype(kc)::value;
    constexpr const JointSpec& joint = Topo.bodies[k].joint;
    constexpr const typename Plan::Body& plan = Topo.plan.bodies[k];
    constexpr const SpeedColumns<NU>& c = plan.columns;
    BodyKinematics<NU>& b = out[k];
    if constexpr (joint.kind == JointSpec::Kind::kFree) {
      // Root: attitude from its Euler sequence (or quaternion), body rates and CG velocity are
      // speeds (Eqs. 11a, 19a); its axes are the columns of C_N_B.
      if constexpr (joint.quaternion) {
        b.joint.C_P_C = math::quaternion_rotation(q.data() + joint.angle_index);
      } else {
        evaluate_euler_rotation<joint.rotation>(q.data() + joint.angle_index, b.joint);
      }
      b.C_N_B = b.joint.C_P_C;
      b.w_NB_B = u.template segment<3>(joint.rate_index);
      b.w_NB_N.noalias() = b.C_N_B * b.w_NB_B;
      b.alpha_r_B.setZero();
      alpha_r_N[k].setZero();
      b.origin.r_N = q.template segment<3>(joint.position_index);
      b.origin.v_N = u.template segment<3>(joint.velocity_index);
      b.origin.a_r_N.setZero();
      origin_rel[k].setZero();
      math::static_for<0, 3>([&](auto ic) {
        constexpr int i = decltype(ic)::value;
        h_N[joint.rate_index + i] = b.C_N_B.col(i);
      });
      before_cg(k, static_cast<const BodyKinematics<NU>&>(b), geometry.cg_offset_B[k]);
      b.cg = b.origin;
    } else {
      // Jointed body: angular velocity and remainder acceleration through the joint (Eqs. 11, 14).
      constexpr int p = joint.parent;
      const BodyKinematics<NU>& parent = out[p];
      if constexpr (joint.quaternion) {
        // Ball joint: the speeds are omega_rel in the body frame, so Gamma = 1 and its rate
        // term vanishes (Eqs. 10, 14 with Phi = identity).
        b.joint.C_P_C = math::quaternion_rotation(q.data() + joint.angle_index);
        b.joint.Gamma.setIdentity();
        b.joint.w_rel_C = u.template segment<3>(joint.rate_index);
        b.joint.gamma_dot_qdot.setZero();
      } else {
        evaluate_euler<joint.rotation>(q.data() + joint.angle_index, u.data() + joint.rate_index,
                                       b.joint);
      }
      const Mat3& C_P_B = b.joint.C_P_C;
      b.C_N_B.noalias() = parent.C_N_B * C_P_B;
      const Vec3 w_parent_B = C_P_B.transpose() * parent.w_NB_B;
      b.w_NB_B = w_parent_B + b.joint.w_rel_C;
      b.alpha_r_B = C_P_B.transpose() * parent.alpha_r_B + b.joint.gamma_dot_qdot +
                    w_parent_B.cross(b.joint.w_rel_C);
      b.w_NB_N.noalias() = b.C_N_B * b.w_NB_B;
      alpha_r_N[k].noalias() = b.C_N_B * b.alpha_r_B;
      math::static_for<0, joint.rotation.count>([&](auto gc) {
        constexpr int g = decltype(gc)::value;
        h_N[joint.rate_index + g].noalias() = b.C_N_B * b.joint.Gamma.col(g);
      });
      // The joint point rides on the parent (Eqs. 15b, 15d).
      origin_rel[k] = origin_rel[p] +
                      detail::carry_point<joint.attachment>(
                          parent, alpha_r_N[p], geometry.attachment_offset_B[k], q, u, b.origin);
      // The CG rides on the body (Eqs. 15c, 15e, 19, 21, 22).
      before_cg(k, static_cast<const BodyKinematics<NU>&>(b), geometry.cg_offset_B[k]);
      const Vec3 cg_rel = origin_rel[k] + detail::carry_point<Topo.bodies[k].cg>(
                                              b, alpha_r_N[k], geometry.cg_offset_B[k], q, u, b.cg);
      // V columns (Eq. 20): rotation about the speed's joint point, extension along its axis.
      math::static_for<0, c.v_count>([&](auto ac) {
        constexpr int a = decltype(ac)::value;
        constexpr int pivot = plan.v_pivot_body[a];
        if constexpr (pivot >= 0) {
          b.V_c_N.col(a) = h_N[c.v[a]].cross(cg_rel - origin_rel[pivot]);
        } else {
          b.V_c_N.col(a).setZero();
        }
      });
      math::static_for<0, plan.extension_count>([&](auto ec) {
        constexpr const auto& term = plan.extension[decltype(ec)::value];
        b.V_c_N.col(term.slot) +=
            term.scale * out[term.frame_body].C_N_B.col(static_cast<int>(term.axis));
      });
    }
    // Omega columns (Eq. 12) in N: the axes of every rotation speed above the body.
    math::static_for<0, c.omega_count>([&](auto ac) {
      constexpr int a = decltype(ac)::value;
      b.Omega_c_N.col(a) = h_N[c.omega[a]];
    });
  });
}

/// The full 3 x n_u partial angular velocity matrix of body k in its frame, Eq. 12 (reports,
/// tests, references).
template <const auto& Topo>
Mat<3, kNuOf<Topo>> dense_Omega_B(const KinematicsOf<Topo>& kin, int k) {
  const SpeedColumns<kNuOf<Topo>>& c = Topo.plan.bodies[k].columns;
  Mat<3, kNuOf<Topo>> out = Mat<3, kNuOf<Topo>>::Zero();
  for (int a = 0; a < c.omega_count; ++a) {
    out.col(c.omega[a]) = kin[k].C_N_B.transpose() * kin[k].Omega_c_N.col(a);
  }
  return out;
}

/// The full 3 x n_u partial velocity matrix of body k's CG, Eq. 20.
template <const auto& Topo>
Mat<3, kNuOf<Topo>> dense_V_N(const KinematicsOf<Topo>& kin, int k) {
  const SpeedColumns<kNuOf<Topo>>& c = Topo.plan.bodies[k].columns;
  Mat<3, kNuOf<Topo>> out = Mat<3, kNuOf<Topo>>::Zero();
  for (int a = 0; a < c.v_count; ++a) out.col(c.v[a]) = kin[k].V_c_N.col(a);
  out.template middleCols<3>(c.translation).setIdentity();
  return out;
}

}  // namespace prps::multibody
