// The block solve of a cluster's generalized mass matrix (kane.hpp, solve_udot_blocks): the plan
// finds one block per leg and the border, the assembled matrix is zero between blocks, and the
// block elimination gives the full matrix's solution, in every cluster layout of both forms.
#include <gtest/gtest.h>

#include <algorithm>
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
