#pragma once
// The matrix form of Kane's equations for variable-mass bodies (Eq. 3):
//
//   (Omega^T [I] Omega + V^T [m] V) udot =
//       Omega^T ({M} - [I]{alpha_r} - [Idot]{omega} - {omega} x [I]{omega})
//     + V^T     ({F} - [mdot]{v} - [m]{a_r})
//
// One function per quantity, called in order by `solve_kane`: the chain kinematics (Omega, V,
// remainder accelerations; chain.hpp), the generalized mass matrix, the right-hand side, and the
// LU solve. Bodies are independent terms of the sums, so a new topology changes nothing here.
#include <array>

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

/// M(i, j) += x for the lower triangle, whichever order the indices come in.
template <int NU>
void add_lower(Mat<NU, NU>& M, int i, int j, double x) {
  if (i >= j) {
    M(i, j) += x;
  } else {
    M(j, i) += x;
  }
}

}  // namespace detail

/// Generalized mass matrix sum_k Omega_k^T I_k Omega_k + V_k^T m_k V_k (left side of Eq. 3).
///
/// Works on each body's compact columns (chain.hpp, SpeedColumns): the lower triangle of
/// Omega^T (I Omega) and m V^T V over the non-zero columns, and the root's identity translation
/// columns in closed form (m on the diagonal, m V in the cross terms), then mirrors. Same sums as
/// the dense products (assemble_mass_matrix_dense) to round-off, in a fixed order
/// (deterministic). Measured against the dense Eigen products: BM_MassMatrix* in
/// bench/bench_eom.cpp.
template <int NU, int NB>
void assemble_mass_matrix(const std::array<BodyKinematics<NU>, NB>& kin,
                          const std::array<BodyInertia, NB>& inertia, Mat<NU, NU>& M) {
  M.setZero();
  Mat<3, NU> I_Omega;
  for (int k = 0; k < NB; ++k) {
    const BodyKinematics<NU>& b = kin[k];
    const SpeedColumns<NU>& c = b.columns;
    const Mat3& I = inertia[k].inertia_B;
    const double m = inertia[k].mass_kg;
    for (int a = 0; a < c.omega_count; ++a) I_Omega.col(a).noalias() = I * b.Omega_c_B.col(a);
    for (int a = 0; a < c.omega_count; ++a) {
      for (int e = 0; e <= a; ++e) {
        detail::add_lower(M, c.omega[a], c.omega[e], b.Omega_c_B.col(a).dot(I_Omega.col(e)));
      }
    }
    for (int a = 0; a < c.v_count; ++a) {
      const Vec3 mV = m * b.V_c_N.col(a);
      for (int e = 0; e <= a; ++e) detail::add_lower(M, c.v[a], c.v[e], mV.dot(b.V_c_N.col(e)));
      for (int i = 0; i < 3; ++i) detail::add_lower(M, c.translation + i, c.v[a], mV[i]);
    }
    for (int i = 0; i < 3; ++i) M(c.translation + i, c.translation + i) += m;
  }
  for (int i = 0; i < NU; ++i) {
    for (int j = i + 1; j < NU; ++j) M(i, j) = M(j, i);
  }
}

/// The dense form of assemble_mass_matrix, kept as the reference the tests compare against.
template <int NU, int NB>
void assemble_mass_matrix_dense(const std::array<BodyKinematics<NU>, NB>& kin,
                                const std::array<BodyInertia, NB>& inertia, Mat<NU, NU>& M) {
  M.setZero();
  for (int k = 0; k < NB; ++k) {
    const Mat<3, NU> Omega = dense_Omega_B(kin[k]);
    const Mat<3, NU> V = dense_V_N(kin[k]);
    const Mat<3, NU> I_Omega = inertia[k].inertia_B * Omega;
    M.noalias() += Omega.transpose() * I_Omega;
    M.noalias() += inertia[k].mass_kg * (V.transpose() * V);
  }
}

/// Right side of Eq. 3: generalized active forces plus the velocity-only inertia terms.
template <int NU, int NB>
void assemble_rhs(const std::array<BodyKinematics<NU>, NB>& kin,
                  const std::array<BodyInertia, NB>& inertia, const std::array<BodyLoad, NB>& loads,
                  Vec<NU>& rhs) {
  rhs.setZero();
  for (int k = 0; k < NB; ++k) {
    const BodyKinematics<NU>& b = kin[k];
    const SpeedColumns<NU>& c = b.columns;
    const BodyInertia& in = inertia[k];
    const Vec3& w = b.w_NB_B;
    const Vec3 moment = loads[k].moment_B - in.inertia_B * b.alpha_r_B - in.inertia_rate_B * w -
                        w.cross(in.inertia_B * w);
    const Vec3 force = loads[k].force_N -
                       in.mass_rate_kg_per_s * (b.cg.v_N - in.mass_rate_reference_velocity_N) -
                       in.mass_kg * b.cg.a_r_N;
    for (int a = 0; a < c.omega_count; ++a) rhs[c.omega[a]] += b.Omega_c_B.col(a).dot(moment);
    for (int a = 0; a < c.v_count; ++a) rhs[c.v[a]] += b.V_c_N.col(a).dot(force);
    rhs.template segment<3>(c.translation) += force;
  }
}

/// Generalized accelerations from the assembled system (linear_solve.hpp: fixed-size Cholesky of
/// the symmetric positive definite mass matrix, LU with partial pivoting as the fallback). Only
/// the lower triangle is read when M is positive definite: a prescribed speed must be imposed
/// symmetrically (zero row and column, unit diagonal).
template <int NU>
Vec<NU> solve_udot(const KaneSystem<NU>& sys) {
  return solve_spd_or_lu<NU>(sys.mass_matrix, sys.rhs);
}

/// The Kane pipeline of Eq. 3 given the kinematics, mass properties and loads of every body.
template <int NU, int NB>
Vec<NU> solve_kane(const std::array<BodyKinematics<NU>, NB>& kin,
                   const std::array<BodyInertia, NB>& inertia,
                   const std::array<BodyLoad, NB>& loads, KaneSystem<NU>& sys) {
  assemble_mass_matrix<NU, NB>(kin, inertia, sys.mass_matrix);
  assemble_rhs<NU, NB>(kin, inertia, loads, sys.rhs);
  return solve_udot<NU>(sys);
}

}  // namespace prps::multibody
