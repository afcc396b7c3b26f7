// The block-aware mass matrix equals the dense products of Eq. 3, and the chain's active-speed
// lists cover every non-zero column of Omega and V.
#include <gtest/gtest.h>

#include <random>

#include "prps/multibody/kane.hpp"
#include "prps/system/prps_model.hpp"
#include "test_support.hpp"

namespace prps::multibody {
namespace {

TEST(KaneAssembly, BlockAwareMassMatrixEqualsDenseProducts) {
  std::mt19937 rng(7);
  const system::PrpsModel model(test::srb_params());
  system::Workspace ws;
  for (int trial = 0; trial < 20; ++trial) {
    system::QVec q;
    system::UVec u;
    test::random_state(rng, q, u);
    system::evaluate(model, 0.0, q, u, ws);
    Mat<12, 12> dense;
    assemble_mass_matrix_dense<12, 3>(ws.kin, ws.inertia, dense);
    EXPECT_LT((ws.kane.mass_matrix - dense).cwiseAbs().maxCoeff(),
              1e-12 * dense.cwiseAbs().maxCoeff());
  }
}

TEST(KaneAssembly, ActiveSpeedsCoverEveryNonZeroColumn) {
  std::mt19937 rng(8);
  const system::PrpsModel model(test::srb_params());
  system::Workspace ws;
  system::QVec q;
  system::UVec u;
  test::random_state(rng, q, u);
  system::evaluate(model, 0.0, q, u, ws);
  const int expected_counts[3] = {6, 9, 12};
  for (int k = 0; k < 3; ++k) {
    const auto& b = ws.kin[k];
    EXPECT_EQ(b.active_count, expected_counts[k]);
    for (int j = 0; j < 12; ++j) {
      const bool active =
          std::find(b.active_speeds.begin(), b.active_speeds.begin() + b.active_count, j) !=
          b.active_speeds.begin() + b.active_count;
      if (!active) {
        EXPECT_EQ(b.Omega_B.col(j).norm(), 0.0) << "body " << k << " col " << j;
        EXPECT_EQ(b.cg.V_N.col(j).norm(), 0.0) << "body " << k << " col " << j;
      }
    }
  }
}

}  // namespace
}  // namespace prps::multibody
