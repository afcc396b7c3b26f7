#pragma once
// Fixed-size solve of the generalized mass matrix system of Eq. 3.
//
// The generalized mass matrix is symmetric positive definite (kinetic energy 1/2 u^T M u > 0 for
// u != 0), so a Cholesky factorization is backward stable without pivoting, however small the
// riser's pivots get (m2 = 1e-6 kg; MODEL.md section 2). Hand-written at fixed size because
// Eigen's PartialPivLU runs its unblocked kernel through runtime-sized references: measured
// 6360 vs ~1500 instructions per 12x12 solve (callgrind, g++ 12 -O3), see BM_Solve* in
// bench/bench_eom.cpp. A matrix that is not positive definite falls back to Eigen's LU with
// partial pivoting, so no input is refused.
#include <cmath>

#include <Eigen/LU>

#include "prps/math/types.hpp"

namespace prps::multibody {

/// Solves M x = b reading only the lower triangle of M. Returns false (x unspecified) when a
/// pivot is not positive, i.e. M is not symmetric positive definite.
template <int N>
bool cholesky_solve(const Mat<N, N>& M, const Vec<N>& b, Vec<N>& x) {
  Mat<N, N> L;  // lower triangle used; L(i, j) for j <= i
  Vec<N> inv_diag;
  for (int j = 0; j < N; ++j) {
    double d = M(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    inv_diag[j] = 1.0 / ljj;
    L(j, j) = ljj;
    for (int i = j + 1; i < N; ++i) {
      double v = M(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v * inv_diag[j];
    }
  }
  // L y = b, then L^T x = y.
  for (int i = 0; i < N; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= L(i, k) * x[k];
    x[i] = v * inv_diag[i];
  }
  for (int i = N - 1; i >= 0; --i) {
    double v = x[i];
    for (int k = i + 1; k < N; ++k) v -= L(k, i) * x[k];
    x[i] = v * inv_diag[i];
  }
  return true;
}

/// Solves M x = b by LU with partial pivoting (Eigen): the reference and the fallback.
template <int N>
Vec<N> lu_solve(const Mat<N, N>& M, const Vec<N>& b) {
  return Eigen::PartialPivLU<Mat<N, N>>(M).solve(b);
}

/// The generalized accelerations: Cholesky when M is positive definite, else LU.
template <int N>
Vec<N> solve_spd_or_lu(const Mat<N, N>& M, const Vec<N>& b) {
  Vec<N> x;
  if (cholesky_solve<N>(M, b, x)) return x;
  return lu_solve<N>(M, b);
}

}  // namespace prps::multibody
