#pragma once
// The matrix form of Kane's equations for variable-mass bodies (Eq. 3):
//
//   (Omega^T [I] Omega + V^T [m] V) udot =
//       Omega^T ({M} - [I]{alpha_r} - [Idot]{omega} - {omega} x [I]{omega})
//     + V^T     ({F} - [mdot]{v} - [m]{a_r})
//
// One function per quantity, called in order by system::evaluate: the chain kinematics (Omega,
// V, remainder accelerations; chain.hpp), the generalized mass matrix, the right-hand side, and
// the solve (Cholesky of the symmetric positive definite mass matrix, LU as the fallback). Bodies
// are independent terms of the sums, so a new topology changes nothing here.
#include <array>
#include <cassert>
#include <type_traits>

#include "prps/math/static_for.hpp"
#include "prps/math/types.hpp"
#include "prps/multibody/chain.hpp"
#include "prps/multibody/linear_solve.hpp"

namespace prps::multibody {

/// Mass properties of one body at one instant, with their rates (the variable-mass terms).
struct BodyInertia {
  double mass_kg = 0.0;                // translational mass in [m] (may include apparent mass)
  Mat3 inertia_B = Mat3::Zero();       // about the CG, body frame
  Mat3 inertia_rate_B = Mat3::Zero();  // [Idot]
  double mass_rate_kg_per_s = 0.0;     // [mdot]
  Vec3 mass_rate_reference_velocity_N = Vec3::Zero();  // mdot acts on v - this (air-relative)
};

/// Resultant active load on one body: force at the CG in N, moment about the CG in the body frame.
struct BodyLoad {
  Vec3 force_N = Vec3::Zero();
  Vec3 moment_B = Vec3::Zero();
};

/// The assembled linear system of Eq. 3.
template <int NU>
struct KaneSystem {
  Mat<NU, NU> mass_matrix;
  Vec<NU> rhs;
};

namespace detail {

/// Copies the strict upper triangle onto the lower one (loops above kUnrolledSolveSize).
template <int NU>
void mirror_upper(Mat<NU, NU>& M) {
  if constexpr (NU > kUnrolledSolveSize) {
    for (int j = 0; j < NU; ++j) {
      for (int i = j + 1; i < NU; ++i) M(i, j) = M(j, i);
    }
  } else {
    math::static_for<0, NU>([&](auto jc) {
      constexpr int j = decltype(jc)::value;
      math::static_for<j + 1, NU>([&](auto ic) {
        constexpr int i = decltype(ic)::value;
        M(i, j) = M(j, i);
      });
    });
  }
}

/// A run of consecutive speed indices in a sorted compact column list: compact slots
/// slot .. slot + length - 1 stand for speeds index .. index + length - 1.
struct Run {
  int slot = 0;
  int index = 0;
  int length = 0;
};
template <int NU>
struct Runs {
  std::array<Run, NU> run{};
  int count = 0;
};

/// The maximal runs of a sorted list of `count` speed indices.
template <int NU>
constexpr Runs<NU> runs_of(const std::array<int, NU>& index, int count) {
  Runs<NU> r;
  for (int a = 0; a < count; ++a) {
    Run* last = r.count > 0 ? &r.run[r.count - 1] : nullptr;
    if (last != nullptr && last->index + last->length == index[a]) {
      ++last->length;
    } else {
      r.run[r.count++] = {a, index[a], 1};
    }
  }
  return r;
}

/// The runs of body K's Omega and V columns (SpeedColumns) in the topology `Topo`.
template <const auto& Topo, int K>
inline constexpr auto kOmegaRuns = runs_of<kNuOf<Topo>>(Topo.plan.bodies[K].columns.omega,
                                                        Topo.plan.bodies[K].columns.omega_count);
template <const auto& Topo, int K>
inline constexpr auto kVRuns = runs_of<kNuOf<Topo>>(Topo.plan.bodies[K].columns.v,
                                                    Topo.plan.bodies[K].columns.v_count);

/// dst[index] += src[slot] for the entries of the runs `R` whose speed index is at most
/// `MaxIndex`: the scatter of a compact column into M or the right side. Element by element:
/// adding whole segments (vector loads of M entries another body had just stored with another
/// width) stalled on store forwarding: 156 against 124 ns for BM_MassMatrixBlockAware.
template <const auto& R, int MaxIndex, class Dst, class Src>
[[gnu::always_inline]] inline void add_runs(Dst&& dst, const Src& src) {
  math::static_for<0, R.count>([&](auto rc) {
    constexpr int index = R.run[decltype(rc)::value].index;
    constexpr int slot = R.run[decltype(rc)::value].slot;
    constexpr int length = std::min(R.run[decltype(rc)::value].length, MaxIndex - index + 1);
    math::static_for<0, (length > 0 ? length : 0)>([&](auto ec) {
      constexpr int e = decltype(ec)::value;
      dst[index + e] += src[slot + e];
    });
  });
}

/// Compact columns times a 3-vector: out[a] = col(a) . x for the first N columns of a row-major
/// 3 x n_u partial matrix, as three scaled rows (contiguous, so vectorized).
template <int N, class Rows>
[[gnu::always_inline]] inline Vec<N> columns_dot(const Rows& P, const Vec3& x) {
  return P.row(0).template head<N>().transpose() * x[0] +
         P.row(1).template head<N>().transpose() * x[1] +
         P.row(2).template head<N>().transpose() * x[2];
}

}  // namespace detail

namespace detail {

/// Sums per-body quantities over subtrees, in place: after the call x[k] holds the sum over body
/// k and every body outboard of it (children come after their parents, so one reverse pass).
template <const auto& Topo, class T>
void sum_over_subtrees(std::array<T, kNbOf<Topo>>& x) {
  constexpr int NB = kNbOf<Topo>;
  math::static_for<0, NB - 1>([&](auto ic) {
    constexpr int k = NB - 1 - decltype(ic)::value;
    x[Topo.bodies[k].joint.parent] += x[k];
  });
}

}  // namespace detail

/// Generalized mass matrix sum_k Omega_k^T I_k Omega_k + V_k^T m_k V_k (left side of Eq. 3) for
/// the topology `Topo` (chain.hpp).
///
/// Rotational part, grouped by subtree: a rotation speed j has the same axis h_j (in N) in every
/// body outboard of its joint, so sum_k Omega_k,i^T I_k Omega_k,j = h_i^T Ic h_j, Ic the sum of
/// C_N_Bk I_k C_Bk_N over the bodies both speeds move (the subtree of the deeper joint): per speed
/// j of a body's own joint, f = Ic h_j and the column M(i, j) = h_i . f for every speed i above or
/// at it. Translational part per body: the Gram matrix m V^T V of its compact V columns, and the
/// root's identity translation columns in closed form (m on the diagonal, m V in the cross
/// terms). Both are computed a whole column at a time from the rows of the row-major compact
/// matrices (columns_dot) and added to M in runs of consecutive speeds (add_runs): vector work,
/// where one dot product per entry was scalar code (BM_MassMatrix* in bench/bench_eom.cpp).
/// Upper triangle (column j, rows i <= j), then mirrored unless `part` is kUpper. Same sums as
/// the dense products (assemble_mass_matrix_dense) to round-off, in a fixed order
/// (deterministic).
template <const auto& Topo>
void assemble_mass_matrix(const KinematicsOf<Topo>& kin,
                          const std::array<BodyInertia, kNbOf<Topo>>& inertia,
                          Mat<kNuOf<Topo>, kNuOf<Topo>>& M, Triangle part = Triangle::kFull) {
  // kUpper is all the solves read (solve_udot); kFull is for reports and products with u.
  assert(part != Triangle::kLower && "the assembly writes the upper triangle");
  constexpr int NU = kNuOf<Topo>, NB = kNbOf<Topo>;
  using math::static_for;
  M.setZero();
  std::array<Mat3, NB> I_sub_N;  // inertia of each subtree about its own CGs, N components
  static_for<0, NB>([&](auto kc) {
    constexpr int k = decltype(kc)::value;
    const Mat3& C = kin[k].C_N_B;
    I_sub_N[k].noalias() = C * inertia[k].inertia_B * C.transpose();
  });
  detail::sum_over_subtrees<Topo>(I_sub_N);
  static_for<0, NB>([&](auto kc) {
    constexpr int k = decltype(kc)::value;
    constexpr const SpeedColumns<NU>& c = Topo.plan.bodies[k].columns;
    constexpr const auto& omega_runs = detail::kOmegaRuns<Topo, k>;
    constexpr const auto& v_runs = detail::kVRuns<Topo, k>;
    // The counts again as plain constants: GCC 12 rejects c.omega_count (a member of a local
    // constexpr reference) as a template argument inside the nested lambdas.
    constexpr int n_omega = Topo.plan.bodies[k].columns.omega_count;
    constexpr int n_v = Topo.plan.bodies[k].columns.v_count;
    const BodyKinematics<NU>& b = kin[k];
    // Rotation: column j for each speed j of this body's own joint.
    static_for<0, c.omega_count>([&](auto jc) {
      constexpr int aj = decltype(jc)::value;
      constexpr int j = c.omega[aj];
      if constexpr (Topo.plan.speed_owner[j] == k) {
        const Vec<n_omega> col =
            detail::columns_dot<n_omega>(b.Omega_c_N, I_sub_N[k] * b.Omega_c_N.col(aj));
        detail::add_runs<omega_runs, j>(M.col(j), col);
        // A speed above the joint with a larger index than j lies below the diagonal of column
        // j: its entry goes to row j (none in the PRPS, whose speeds are numbered root first).
        static_for<0, c.omega_count>([&](auto ic) {
          constexpr int ai = decltype(ic)::value;
          constexpr int i = c.omega[ai];
          if constexpr (i > j && Topo.plan.speed_owner[i] != k) M(j, i) += col[ai];
        });
      }
    });
    // Translation of the CG: Gram columns (v[a] <= v[e] for a <= e, the list being sorted).
    const double m = inertia[k].mass_kg;
    static_for<0, c.v_count>([&](auto ec) {
      constexpr int e = decltype(ec)::value;
      const Vec<n_v> col = detail::columns_dot<n_v>(b.V_c_N, m * b.V_c_N.col(e));
      detail::add_runs<v_runs, c.v[e]>(M.col(c.v[e]), col);
    });
    // Root translation columns t: rows v[a] < t from the rows of m V, rows v[a] > t in row t.
    static_for<0, 3>([&](auto ic) {
      constexpr int i = decltype(ic)::value;
      constexpr int t = c.translation + i;
      if constexpr (n_v > 0) {
        const Vec<n_v> mV_i = m * b.V_c_N.row(i).template head<n_v>().transpose();
        detail::add_runs<v_runs, t - 1>(M.col(t), mV_i);
        static_for<0, c.v_count>([&](auto ac) {
          constexpr int a = decltype(ac)::value;
          if constexpr (c.v[a] > t) M(t, c.v[a]) += mV_i[a];
        });
      }
      M(t, t) += m;
    });
  });
  if (part == Triangle::kFull) detail::mirror_upper(M);
}

/// The dense form of assemble_mass_matrix, kept as the reference the tests compare against.
template <const auto& Topo>
void assemble_mass_matrix_dense(const KinematicsOf<Topo>& kin,
                                const std::array<BodyInertia, kNbOf<Topo>>& inertia,
                                Mat<kNuOf<Topo>, kNuOf<Topo>>& M) {
  M.setZero();
  for (int k = 0; k < kNbOf<Topo>; ++k) {
    const Mat<3, kNuOf<Topo>> Omega = dense_Omega_B<Topo>(kin, k);
    const Mat<3, kNuOf<Topo>> V = dense_V_N<Topo>(kin, k);
    const Mat<3, kNuOf<Topo>> I_Omega = inertia[k].inertia_B * Omega;
    M.noalias() += Omega.transpose() * I_Omega;
    M.noalias() += inertia[k].mass_kg * (V.transpose() * V);
  }
}

/// Right side of Eq. 3: generalized active forces plus the velocity-only inertia terms. The
/// moments enter grouped by subtree like the mass matrix: sum_k Omega_k,j^T M_k = h_j . (sum of
/// C_N_Bk M_k over the bodies outboard of speed j's joint).
template <const auto& Topo>
void assemble_rhs(const KinematicsOf<Topo>& kin,
                  const std::array<BodyInertia, kNbOf<Topo>>& inertia,
                  const std::array<BodyLoad, kNbOf<Topo>>& loads, Vec<kNuOf<Topo>>& rhs) {
  constexpr int NU = kNuOf<Topo>, NB = kNbOf<Topo>;
  using math::static_for;
  rhs.setZero();
  std::array<Vec3, NB> moment_sub_N;
  static_for<0, NB>([&](auto kc) {
    constexpr int k = decltype(kc)::value;
    constexpr const SpeedColumns<NU>& c = Topo.plan.bodies[k].columns;
    const BodyKinematics<NU>& b = kin[k];
    const BodyInertia& in = inertia[k];
    const Vec3& w = b.w_NB_B;
    const Vec3 moment = loads[k].moment_B - in.inertia_B * b.alpha_r_B - in.inertia_rate_B * w -
                        w.cross(in.inertia_B * w);
    moment_sub_N[k].noalias() = b.C_N_B * moment;
    const Vec3 force = loads[k].force_N -
                       in.mass_rate_kg_per_s * (b.cg.v_N - in.mass_rate_reference_velocity_N) -
                       in.mass_kg * b.cg.a_r_N;
    constexpr int n_v = Topo.plan.bodies[k].columns.v_count;
    if constexpr (n_v > 0) {
      detail::add_runs<detail::kVRuns<Topo, k>, NU>(rhs, detail::columns_dot<n_v>(b.V_c_N, force));
    }
    rhs.template segment<3>(c.translation) += force;
  });
  detail::sum_over_subtrees<Topo>(moment_sub_N);
  static_for<0, NB>([&](auto kc) {
    constexpr int k = decltype(kc)::value;
    constexpr const SpeedColumns<NU>& c = Topo.plan.bodies[k].columns;
    static_for<0, c.omega_count>([&](auto ac) {
      constexpr int a = decltype(ac)::value;
      if constexpr (Topo.plan.speed_owner[c.omega[a]] == k) {
        rhs[c.omega[a]] += kin[k].Omega_c_N.col(a).dot(moment_sub_N[k]);
      }
    });
  });
}

/// Generalized accelerations from the assembled system (linear_solve.hpp: fixed-size Cholesky of
/// the symmetric positive definite mass matrix, LU with partial pivoting as the fallback). Only
/// the upper triangle is read (what assemble_mass_matrix writes with Triangle::kUpper): a
/// prescribed speed must be imposed symmetrically (zero row and column, unit diagonal).
template <int NU>
Vec<NU> solve_udot(const KaneSystem<NU>& sys) {
  const Mat<NU, NU> M = sys.mass_matrix.template selfadjointView<Eigen::Upper>();
  return solve_spd_or_lu<NU>(M, sys.rhs);
}

namespace detail {

/// The speeds other than the root's translation, in increasing order (solve_udot<Topo>).
template <const auto& Topo>
inline constexpr std::array<int, kNuOf<Topo> - 3> kNonTranslationSpeeds = [] {
  constexpr int t = Topo.plan.bodies[0].columns.translation;
  std::array<int, kNuOf<Topo> - 3> r{};
  int n = 0;
  for (int i = 0; i < kNuOf<Topo>; ++i) {
    if (i < t || i >= t + 3) r[n++] = i;
  }
  return r;
}();

/// solve_udot<Topo> fully unrolled (kUnrolledSolveSize or fewer non-translation speeds).
template <const auto& Topo>
Vec<kNuOf<Topo>> solve_udot_schur_unrolled(const KaneSystem<kNuOf<Topo>>& sys) {
  constexpr int NU = kNuOf<Topo>;
  constexpr int NR = NU - 3;
  constexpr int t = Topo.plan.bodies[0].columns.translation;
  constexpr const std::array<int, NR>& R = kNonTranslationSpeeds<Topo>;
  using math::static_for;
  const Mat<NU, NU>& M = sys.mass_matrix;
  const double inv_m = 1.0 / M(t, t);
  // B = M(R, T) from the upper triangle: rows R[a] < t + i in column t + i, the others in row
  // t + i.
  Mat<NR, 3> B;
  static_for<0, 3>([&](auto ic) {
    constexpr int i = decltype(ic)::value;
    static_for<0, NR>([&](auto ac) {
      constexpr int a = decltype(ac)::value;
      B(a, i) = R[a] < t + i ? M(R[a], t + i) : M(t + i, R[a]);
    });
  });
  // S = M_RR - B B^T / m, upper triangle, a column at a time: S(0..a, a) = M(R[0..a], R[a]) -
  // B(0..a, :) b_a with b_a = B(a, :)^T / m, a vector expression over B's contiguous columns
  // instead of one dot product per entry (about 65 instructions less per evaluation).
  Mat<NR, NR> S;
  static_for<0, NR>([&](auto ac) {
    constexpr int a = decltype(ac)::value;
    const Vec3 b_a = inv_m * B.row(a).transpose();
    Vec<a + 1> m_col;
    static_for<0, a + 1>([&](auto ec) {
      constexpr int e = decltype(ec)::value;
      m_col[e] = M(R[e], R[a]);
    });
    S.col(a).template head<a + 1>() = m_col - B.template topRows<a + 1>() * b_a;
  });
  const Vec3 r_T = sys.rhs.template segment<3>(t);
  Vec<NR> r_R;
  static_for<0, NR>([&](auto ac) {
    constexpr int a = decltype(ac)::value;
    r_R[a] = sys.rhs[R[a]];
  });
  const Vec<NR> y = r_R - B * (inv_m * r_T);
  Vec<NR> x_R;
  if (!cholesky_solve<NR, Triangle::kUpper>(S, y, x_R)) return solve_udot<NU>(sys);
  Vec<NU> x;
  static_for<0, NR>([&](auto ac) {
    constexpr int a = decltype(ac)::value;
    x[R[a]] = x_R[a];
  });
  // x_T = (r_T - B x_R) / m, x_R[0] (the last unknown the back substitution finds) added last.
  Vec3 r_left = r_T;
  static_for<0, NR>([&](auto ac) {
    constexpr int a = NR - 1 - decltype(ac)::value;
    r_left -= B.row(a).transpose() * x_R[a];
  });
  x.template segment<3>(t) = inv_m * r_left;
  return x;
}

/// How a topology's generalized mass matrix splits for the block solve (solve_udot_blocks).
/// The first body with two or more children (the payload of a cluster, or its confluence
/// riser) branches the tree. The speeds that move only bodies of one of its child subtrees (a
/// leg: its riser's and canopy's rotations and its riser length) form that subtree's block;
/// every other speed (the root's, the branching path's) is on the border. Speeds of different
/// blocks move no common body, so M is zero between blocks: a block-arrowhead matrix.
/// block_count stays 0 when the tree does not branch or its blocks differ in size.
template <int NU, int NB>
struct BlockPlan {
  int block_count = 0;
  int block_size = 0;
  int border_size = 0;
  std::array<std::array<int, NU>, NB> block{};  // speeds of each block, ascending
  std::array<int, NU> border{};                 // the border speeds, ascending
};

template <const auto& Topo>
constexpr BlockPlan<kNuOf<Topo>, kNbOf<Topo>> make_block_plan() {
  constexpr int NU = kNuOf<Topo>, NB = kNbOf<Topo>;
  static_assert(NB <= 32, "body sets are 32-bit masks");
  BlockPlan<NU, NB> plan;
  // The bodies each speed moves: those whose Omega or V has its column (every body for the
  // root's translation).
  std::array<unsigned, NU> moves{};
  for (int k = 0; k < NB; ++k) {
    const SpeedColumns<NU>& c = Topo.plan.bodies[k].columns;
    for (int a = 0; a < c.omega_count; ++a) moves[c.omega[a]] |= 1u << k;
    for (int a = 0; a < c.v_count; ++a) moves[c.v[a]] |= 1u << k;
    for (int i = 0; i < 3; ++i) moves[c.translation + i] |= 1u << k;
  }
  std::array<int, NB> children{};
  std::array<unsigned, NB> subtree{};
  for (int k = NB - 1; k >= 0; --k) {
    subtree[k] |= 1u << k;
    const int parent = Topo.bodies[k].joint.parent;
    if (parent >= 0) {
      ++children[parent];
      subtree[parent] |= subtree[k];
    }
  }
  int branch = -1;
  for (int k = 0; k < NB && branch < 0; ++k) {
    if (children[k] >= 2) branch = k;
  }
  if (branch < 0) return plan;
  std::array<bool, NU> in_block{};
  int count = 0;
  for (int k = 0; k < NB; ++k) {
    if (Topo.bodies[k].joint.parent != branch) continue;
    int n = 0;
    for (int j = 0; j < NU; ++j) {
      if (moves[j] != 0 && (moves[j] & ~subtree[k]) == 0) {
        plan.block[count][n++] = j;
        in_block[j] = true;
      }
    }
    if (count > 0 && n != plan.block_size) return BlockPlan<NU, NB>{};
    plan.block_size = n;
    ++count;
  }
  for (int j = 0; j < NU; ++j) {
    if (!in_block[j]) plan.border[plan.border_size++] = j;
  }
  plan.block_count = plan.block_size > 0 ? count : 0;
  return plan;
}

template <const auto& Topo>
inline constexpr BlockPlan<kNuOf<Topo>, kNbOf<Topo>> kBlockPlan = make_block_plan<Topo>();

/// solve_udot for a branching tree (a cluster) by block elimination of the arrowhead matrix
/// (BlockPlan). Each block A_c (a leg, 6 x 6) is factorized, A_c = L D L^T, and carries its
/// coupling C_c to the border and its right side r_c through the forward substitution only:
/// [W_c w_c] = L^-1 [C_c r_c]. The border then solves its Schur complement
/// S = M_bb - sum W_c^T D^-1 W_c, y = r_b - sum W_c^T D^-1 w_c, and each block back-substitutes
/// x_c = L^-T D^-1 (w_c - W_c x_b). That is A_c^-1 applied once per block instead of to all of
/// [C_c r_c] (BM_EomEvaluationCluster3Vacuum, docs/performance.md). Every block is its own
/// unrolled instance (its speeds are constants), every factorization a small fixed-size one; the
/// work grows with the number of legs instead of with the cube of the number of speeds. Falls
/// back to the full solve when a block or the border is not positive definite.
template <const auto& Topo>
Vec<kNuOf<Topo>> solve_udot_blocks(const KaneSystem<kNuOf<Topo>>& sys) {
  constexpr int NU = kNuOf<Topo>;
  constexpr const auto& plan = kBlockPlan<Topo>;
  constexpr int P = plan.block_size, NBd = plan.border_size, NC = plan.block_count;
  using math::static_for;
  const Mat<NU, NU>& M = sys.mass_matrix;
  // Entry (I, J) of the symmetric M from its upper triangle.
  const auto upper = [&M]<int I, int J>() { return I <= J ? M(I, J) : M(J, I); };
  Mat<NBd, NBd> S;
  Vec<NBd> y;
  static_for<0, NBd>([&](auto ac) {
    constexpr int a = decltype(ac)::value;
    static_for<0, NBd>([&](auto ec) {
      constexpr int e = decltype(ec)::value;
      S(a, e) = upper.template operator()<plan.border[a], plan.border[e]>();
    });
    y[a] = sys.rhs[plan.border[a]];
  });
  // Per block: L and 1/D of A_c, and [W_c w_c]^T (one row per right side, contiguous per
  // unknown, as the forward substitution updates them).
  std::array<Mat<P, P>, NC> L;
  std::array<Vec<P>, NC> inv_d;
  std::array<Mat<NBd + 1, P>, NC> Wt;
  static_for<0, NC>([&](auto cc) {
    constexpr int c = decltype(cc)::value;
    constexpr const std::array<int, NU>& speeds = plan.block[c];
    static_for<0, P>([&](auto ac) {
      constexpr int a = decltype(ac)::value;
      static_for<a, P>([&](auto ec) {
        constexpr int e = decltype(ec)::value;
        L[c](e, a) = upper.template operator()<speeds[e], speeds[a]>();
      });
      static_for<0, NBd>([&](auto mc) {
        constexpr int m = decltype(mc)::value;
        Wt[c](m, a) = upper.template operator()<speeds[a], plan.border[m]>();
      });
      Wt[c](NBd, a) = sys.rhs[speeds[a]];
    });
  });
  const bool positive =
      ldlt_forward_unrolled<P, Triangle::kLower, NC>(L.data(), inv_d.data(), Wt.data());
  // [S y] -= sum over the block's unknowns a of (1/d_a) w_a [w_a^T w_r,a]: w_a, row a of W_c, is
  // column a of Wt (contiguous), so each term is a few vector multiply-adds, on the lower
  // triangle of S only (all the border's factorization reads). Eigen's product of the transposed
  // blocks ran as scalar code: 30 % of the solve.
  static_for<0, NC>([&](auto cc) {
    constexpr int c = decltype(cc)::value;
    static_for<0, P>([&](auto ac) {
      constexpr int a = decltype(ac)::value;
      const Vec<NBd> g = inv_d[c][a] * Wt[c].col(a).template head<NBd>();
      static_for<0, NBd>([&](auto ec) {
        constexpr int e = decltype(ec)::value;
        S.col(e).template tail<NBd - e>() -= g.template tail<NBd - e>() * Wt[c](e, a);
      });
      y -= g * Wt[c](NBd, a);
    });
  });
  Vec<NBd> x_b;
  if (!positive || !cholesky_solve<NBd>(S, y, x_b)) return solve_udot<NU>(sys);
  Vec<NU> x;
  static_for<0, NBd>([&](auto mc) {
    constexpr int m = decltype(mc)::value;
    x[plan.border[m]] = x_b[m];
  });
  static_for<0, NC>([&](auto cc) {
    constexpr int c = decltype(cc)::value;
    Vec<P> x_c = Wt[c].row(NBd).transpose() - Wt[c].template topRows<NBd>().transpose() * x_b;
    ldlt_back_unrolled<P, Triangle::kLower>(L[c], inv_d[c], x_c);
    static_for<0, P>([&](auto ac) {
      constexpr int a = decltype(ac)::value;
      x[plan.block[c][a]] = x_c[a];
    });
  });
  return x;
}

}  // namespace detail

/// solve_udot for a system assembled for the topology `Topo`, using what the assembly guarantees:
/// the root's three translation speeds have the block m_total * I (every body's V holds the
/// identity there), so they are eliminated in closed form first and the Cholesky factorization
/// runs on the 9 x 9 Schur complement S = M_RR - B B^T / m (B = M_RT). The serial chain of pivots
/// shrinks from 12 to 9 (6 % of an evaluation's time, docs/performance.md). Falls back to
/// the full solve when S is not positive definite.
/// A branching tree (a cluster) is solved by blocks instead (solve_udot_blocks).
template <const auto& Topo>
Vec<kNuOf<Topo>> solve_udot(const KaneSystem<kNuOf<Topo>>& sys) {
  if constexpr (detail::kBlockPlan<Topo>.block_count >= 2) {
    return detail::solve_udot_blocks<Topo>(sys);
  } else if constexpr (kNuOf<Topo> - 3 <= kUnrolledSolveSize) {
    return detail::solve_udot_schur_unrolled<Topo>(sys);
  } else {
    return solve_udot<kNuOf<Topo>>(sys);
  }
}

}  // namespace prps::multibody
