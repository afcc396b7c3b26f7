#pragma once
// Fixed-size solve of the generalized mass matrix system of Eq. 3.
//
// The generalized mass matrix is symmetric positive definite (kinetic energy 1/2 u^T M u > 0 for
// u != 0), so a Cholesky factorization is backward stable without pivoting, however small the
// riser's pivots get (m2 = 1e-6 kg; MODEL.md section 2). Hand-written at fixed size because
// Eigen's PartialPivLU and LLT run their kernels through runtime-sized blocks: on the 12 x 12
// system PartialPivLU takes 461 ns against 138 ns for cholesky_solve below (BM_Solve* in
// bench/bench_eom.cpp, AVX2 build), and LLT took 489 ns in a one-off comparison. A matrix that is
// not positive definite falls back to Eigen's LU with partial pivoting, so no input is refused.
#include <cmath>

#include <Eigen/LU>

#include "prps/math/static_for.hpp"
#include "prps/math/types.hpp"

namespace prps::multibody {

/// Which triangle of a symmetric matrix a routine reads or writes.
enum class Triangle { kLower, kUpper, kFull };

namespace detail {

/// Element (R, C), R >= C, of the lower triangle of a symmetric matrix stored in the triangle
/// `Part`: at (R, C), or at (C, R) when the upper triangle holds the matrix.
template <Triangle Part, int R, int C, class MatT>
[[gnu::always_inline]] inline auto& lower_at(MatT& W) {
  static_assert(R >= C, "an element of the lower triangle");
  if constexpr (Part == Triangle::kUpper) {
    return W(C, R);
  } else {
    return W(R, C);
  }
}

}  // namespace detail

/// Solves M x = b reading only the triangle `Part` of M (kLower or kUpper), by the
/// square-root-free Cholesky factorization M = L D L^T (L unit lower triangular, D diagonal).
/// Returns false (x unspecified) when a pivot of D is not positive, i.e. M is not symmetric
/// positive definite.
///
/// Right-looking (outer-product) form with the forward substitution carried along as an extra
/// column: each pivot updates the trailing lower triangle and the right side by independent
/// operations, so the only serial chain is pivot -> reciprocal -> next pivot; no square roots;
/// every loop unrolled at compile time. 12 x 12 (callgrind, g++ 12 -O3): 3 390 instructions for
/// the loop-based L L^T form with dot-product inner loops, ~2 100 for this one, and about 40 %
/// less time (the old form was bound by the latency of its reductions); BM_SolveCholesky in
/// bench/bench_eom.cpp.
template <int N, Triangle Part = Triangle::kLower>
bool cholesky_solve(const Mat<N, N>& M, const Vec<N>& b, Vec<N>& x) {
  static_assert(Part == Triangle::kLower || Part == Triangle::kUpper, "one triangle is read");
  using detail::lower_at;
  using math::static_for;
  Mat<N, N> W = M;  // the trailing matrix, then L (unit diagonal implied), in the triangle Part
  Vec<N> inv_d;
  bool positive = true;
  x = b;
  static_for<0, N>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    const double d = lower_at<Part, j, j>(W);
    positive = positive && d > 0.0;
    inv_d[j] = 1.0 / d;
    static_for<j + 1, N>([&](auto cc) {
      constexpr int c = decltype(cc)::value;
      const double l_cj = lower_at<Part, c, j>(W) * inv_d[j];
      static_for<c, N>([&](auto rc) {
        constexpr int r = decltype(rc)::value;
        lower_at<Part, r, c>(W) -= l_cj * lower_at<Part, r, j>(W);
      });
      x[c] -= l_cj * x[j];  // L y = b, one column at a time
    });
    static_for<j + 1, N>([&](auto rc) {
      constexpr int r = decltype(rc)::value;
      lower_at<Part, r, j>(W) *= inv_d[j];
    });
  });
  if (!positive) return false;
  // D z = y, L^T x = z. Each x[j] sums its terms from the last row up, so the newest unknown,
  // x[j + 1], enters last: the serial chain of the back substitution is one multiply-add per
  // unknown instead of N - 1 - j (the older terms are summed while x[j + 1] is computed).
  x = x.cwiseProduct(inv_d);
  static_for<0, N>([&](auto ic) {
    constexpr int j = N - 1 - decltype(ic)::value;
    static_for<j + 1, N>([&](auto rc) {
      constexpr int r = N + j - decltype(rc)::value;
      x[j] -= lower_at<Part, r, j>(W) * x[r];
    });
  });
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
