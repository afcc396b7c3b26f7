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

/// Generalized mass matrix sum_k Omega_k^T I_k Omega_k + V_k^T m_k V_k (left side of Eq. 3).
///
/// Block-aware: each body's non-zero columns (BodyKinematics::active_speeds) are gathered into a
/// compact 6 x n matrix J = [Omega; V] and its weighted copy [I Omega; m V], only the lower
/// triangle of J^T D J is summed, then mirrored. Same sums as the dense products to round-off, in
/// a fixed order (deterministic); measured 3.5x faster than the dense Eigen products for the PRPS
/// (206 vs 720 ns CPU, bench/bench_eom.cpp BM_MassMatrix*).
template <int NU, int NB>
void assemble_mass_matrix(const std::array<BodyKinematics<NU>, NB>& kin,
                          const std::array<BodyInertia, NB>& inertia, Mat<NU, NU>& M) {
  M.setZero();
  Mat<6, NU> J, DJ;
  for (int k = 0; k < NB; ++k) {
    const BodyKinematics<NU>& b = kin[k];
    const Mat3& I = inertia[k].inertia_B;
    const double m = inertia[k].mass_kg;
    for (int a = 0; a < b.active_count; ++a) {
      const int i = b.active_speeds[a];
      J.template block<3, 1>(0, a) = b.Omega_B.col(i);
      J.template block<3, 1>(3, a) = b.cg.V_N.col(i);
      DJ.template block<3, 1>(0, a) = I * b.Omega_B.col(i);
      DJ.template block<3, 1>(3, a) = m * b.cg.V_N.col(i);
    }
    for (int a = 0; a < b.active_count; ++a) {
      const int i = b.active_speeds[a];
      for (int c = 0; c <= a; ++c) M(i, b.active_speeds[c]) += J.col(a).dot(DJ.col(c));
    }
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
    const Mat<3, NU> I_Omega = inertia[k].inertia_B * kin[k].Omega_B;
    M.noalias() += kin[k].Omega_B.transpose() * I_Omega;
    M.noalias() += inertia[k].mass_kg * (kin[k].cg.V_N.transpose() * kin[k].cg.V_N);
  }
}

/// Right side of Eq. 3: generalized active forces plus the velocity-only inertia terms.
template <int NU, int NB>
void assemble_rhs(const std::array<BodyKinematics<NU>, NB>& kin,
                  const std::array<BodyInertia, NB>& inertia, const std::array<BodyLoad, NB>& loads,
                  Vec<NU>& rhs) {
  rhs.setZero();
  for (int k = 0; k < NB; ++k) {
    const BodyInertia& in = inertia[k];
    const Vec3& w = kin[k].w_NB_B;
    const Vec3 moment = loads[k].moment_B - in.inertia_B * kin[k].alpha_r_B -
                        in.inertia_rate_B * w - w.cross(in.inertia_B * w);
    const Vec3 force = loads[k].force_N -
                       in.mass_rate_kg_per_s * (kin[k].cg.v_N - in.mass_rate_reference_velocity_N) -
                       in.mass_kg * kin[k].cg.a_r_N;
    rhs.noalias() += kin[k].Omega_B.transpose() * moment;
    rhs.noalias() += kin[k].cg.V_N.transpose() * force;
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
