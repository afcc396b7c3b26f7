// The block solve of a cluster's generalized mass matrix (kane.hpp, solve_udot_blocks): the plan
// finds one block per leg and the border, the assembled matrix is zero between blocks, and the
// block elimination gives the full matrix's solution, in every cluster layout of both forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "cluster_support.hpp"
#include "prps/multibody/kane.hpp"
#include "prps/multibody/linear_solve.hpp"
#include "prps/system/prps_model.hpp"

namespace prps::multibody {
namespace {

using system::ClusterLayout;

// Evaluates a cluster with every load active (air, aerodynamics, dampers, a tilted and
// spinning start) and checks the block structure and the solve at that state.
template <class L>
void check_layout(const io::Scenario& sc) {
  constexpr int NU = L::kNu;
  constexpr const auto& plan = detail::kBlockPlan<L::kTopology>;
  ASSERT_EQ(plan.block_count, L::kCanopies);
  EXPECT_EQ(plan.block_size, 6);  // riser Y-Z, canopy Y-X-Z, riser length
  EXPECT_EQ(plan.border_size, L::kConfluence ? 9 : 6);
  for (int c = 0; c < plan.block_count; ++c) {
    EXPECT_EQ(plan.block[c][0], L::riser_rotation(c));
    EXPECT_EQ(plan.block[c][5], L::riser_extension(c));
  }

  const system::PrpsModel model(sc.params);
  system::WorkspaceOf<L> ws;
  Vec<NU> q = sc.q0, u = sc.u0;
  // Risers stretched and paying out, so the extension speeds carry load too.
  for (int i = 0; i < L::kCanopies; ++i) {
    q[L::riser_extension(i)] *= 1.01;
    u[L::riser_extension(i)] = 0.5 + 0.1 * i;
  }
  system::evaluate<L>(model, 1.0, q, u, ws);
  const Mat<NU, NU> M = ws.kane.mass_matrix.template selfadjointView<Eigen::Upper>();

  // Speeds of different legs move no common body: their entries are exactly zero.
  for (int c = 0; c < plan.block_count; ++c) {
    for (int d = c + 1; d < plan.block_count; ++d) {
      for (int a = 0; a < plan.block_size; ++a) {
        for (int e = 0; e < plan.block_size; ++e) {
          EXPECT_EQ(M(plan.block[c][a], plan.block[d][e]), 0.0);
        }
      }
    }
  }

  const Vec<NU> x_blocks = solve_udot<L::kTopology>(ws.kane);
  const Vec<NU> x_full = lu_solve<NU>(M, ws.kane.rhs);
  const double scale = x_full.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.0);
  EXPECT_LE((x_blocks - x_full).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_EQ(ws.udot, x_blocks);  // evaluate solves by blocks
  // The residual of the original system, relative to its right side.
  EXPECT_LE((M * x_blocks - ws.kane.rhs).cwiseAbs().maxCoeff(),
            1e-9 * ws.kane.rhs.cwiseAbs().maxCoeff());
}

template <int N, system::AttachmentForm Form>
void check(bool confluence) {
  test::ClusterOptions o;
  o.canopies = N;
  o.confluence = confluence;
  o.vacuum = false;
  o.density = 0.6;
  o.damping = true;
  o.riser_mass_kg = 14.594;
  check_layout<ClusterLayout<N, Form>>(test::cluster_scenario(o));
}

TEST(BlockSolve, EveryClusterLayoutSolvesByLegBlocks) {
  using system::AttachmentForm;
  check<2, AttachmentForm::kPayload>(false);
  check<3, AttachmentForm::kPayload>(false);
  check<4, AttachmentForm::kPayload>(false);
  check<2, AttachmentForm::kConfluence>(true);
  check<3, AttachmentForm::kConfluence>(true);
  check<4, AttachmentForm::kConfluence>(true);
}

// A leg block that is not positive definite (no physical state gives one: here one leg's
// riser-length pivot is made negative) sends the solve to the full fallback, which still solves
// the system; the other legs' blocks being fine does not matter.
TEST(BlockSolve, AnIndefiniteLegFallsBackToTheFullSolve) {
  using L = ClusterLayout<3, system::AttachmentForm::kPayload>;
  constexpr int NU = L::kNu;
  test::ClusterOptions o;
  o.damping = true;
  const io::Scenario sc = test::cluster_scenario(o);
  const system::PrpsModel model(sc.params);
  system::WorkspaceOf<L> ws;
  system::evaluate<L>(model, 0.0, sc.q0, sc.u0, ws);
  KaneSystem<NU> sys = ws.kane;
  const int e = L::riser_extension(1);
  sys.mass_matrix(e, e) = -sys.mass_matrix(e, e);
  const Mat<NU, NU> M = sys.mass_matrix.template selfadjointView<Eigen::Upper>();
  Vec<NU> x_chol;
  ASSERT_FALSE(cholesky_solve<NU>(M, sys.rhs, x_chol));  // indefinite
  const Vec<NU> x_blocks = solve_udot<L::kTopology>(sys);
  const Vec<NU> x_full = lu_solve<NU>(M, sys.rhs);
  ASSERT_TRUE(x_blocks.allFinite());
  EXPECT_LE((x_blocks - x_full).cwiseAbs().maxCoeff(), 1e-10 * x_full.cwiseAbs().maxCoeff());
}

// The batched factorization (linear_solve.hpp, interleaved pivot by pivot) gives each system
// the factors and forward substitution it gets alone, bit for bit: the batch reorders
// independent operations only.
TEST(BlockSolve, BatchedFactorizationEqualsOneAtATime) {
  constexpr int N = 6, K = 7, B = 3;
  std::array<Mat<N, N>, B> W;
  std::array<Mat<K, N>, B> X;
  for (int b = 0; b < B; ++b) {
    const Mat<N, N> A = Mat<N, N>::Random();
    W[b] = A * A.transpose() + (1.0 + b) * Mat<N, N>::Identity();
    X[b] = Mat<K, N>::Random();
  }
  const std::array<Mat<N, N>, B> W0 = W;
  std::array<Mat<N, N>, B> W_batch = W;
  std::array<Mat<K, N>, B> X_batch = X;
  std::array<Vec<N>, B> inv_d_batch;
  ASSERT_TRUE((detail::ldlt_forward_unrolled<N, Triangle::kLower, B>(
      W_batch.data(), inv_d_batch.data(), X_batch.data())));
  for (int b = 0; b < B; ++b) {
    Vec<N> inv_d;
    ASSERT_TRUE((detail::ldlt_forward_unrolled<N, Triangle::kLower, 1>(&W[b], &inv_d, &X[b])));
    EXPECT_EQ(inv_d, inv_d_batch[b]);
    EXPECT_EQ(X[b], X_batch[b]);
    EXPECT_EQ(W[b].triangularView<Eigen::StrictlyLower>().toDenseMatrix(),
              W_batch[b].triangularView<Eigen::StrictlyLower>().toDenseMatrix());
  }
  // A pivot that is not positive in any member of the batch is reported.
  W_batch = W0;
  W_batch[2](0, 0) = -1.0;
  ASSERT_FALSE((detail::ldlt_forward_unrolled<N, Triangle::kLower, B>(
      W_batch.data(), inv_d_batch.data(), X_batch.data())));
}

TEST(BlockSolve, ChainsWithoutBranchesKeepTheFullSolve) {
  EXPECT_EQ(
      (detail::kBlockPlan<ClusterLayout<1, system::AttachmentForm::kPayload>::kTopology>.block_count),
      0);
  EXPECT_EQ(
      (detail::kBlockPlan<ClusterLayout<1, system::AttachmentForm::kConfluence>::kTopology>.block_count),
      0);
}

}  // namespace
}  // namespace prps::multibody
