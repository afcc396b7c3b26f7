// The block-aware mass matrix equals the dense products of Eq. 3, and the chain's active-speed
// lists cover every non-zero column of Omega and V.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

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
    test::evaluate_at_random_state(rng, model, ws);
    Mat<12, 12> dense;
    assemble_mass_matrix_dense<system::PaperLayout::kTopology>(ws.kin, ws.inertia, dense);
    EXPECT_LT((ws.kane.mass_matrix - dense).cwiseAbs().maxCoeff(),
              1e-12 * dense.cwiseAbs().maxCoeff());
  }
}

TEST(KaneAssembly, SpeedColumnsOfThePrpsChain) {
  // Omega: the payload rates, then the riser's and the parachute's joint rates; V: every rotation
  // above the body plus the riser extension (the translation columns are implicit).
  const auto& topo = system::PaperLayout::kTopology;
  const int omega_counts[3] = {3, 5, 8}, v_counts[3] = {0, 6, 9};
  for (int k = 0; k < 3; ++k) {
    const SpeedColumns<12>& c = topo.plan.bodies[k].columns;
    EXPECT_EQ(c.omega_count, omega_counts[k]) << "body " << k;
    EXPECT_EQ(c.v_count, v_counts[k]) << "body " << k;
    EXPECT_EQ(c.translation, system::kX0);
    for (int a = 0; a < c.omega_count; ++a) EXPECT_EQ(c.omega[a], a);
    for (int a = 0; a < c.v_count; ++a) {
      EXPECT_EQ(c.v[a], a + 1 == c.v_count ? system::kLRiser : a) << "body " << k;
    }
  }
}

TEST(KaneAssembly, CompactColumnsAgreeWithTheRecursiveEquations) {
  // Eqs. 12 and 20 built the paper's way, by carrying whole 3 x 12 matrices down the chain:
  // Omega_k = C_k_p Omega_p + [Gamma_k], V of a point = V of the body origin - [rho]x Omega_N.
  std::mt19937 rng(8);
  const system::PrpsModel model(test::srb_params());
  system::Workspace ws;
  for (int trial = 0; trial < 10; ++trial) {
    test::evaluate_at_random_state(rng, model, ws);
    const auto& kin = ws.kin;
    std::array<Mat<3, 12>, 3> Omega, V_origin, V_cg;
    Omega[0].setZero();
    Omega[0].leftCols<3>().setIdentity();
    V_cg[0].setZero();
    V_cg[0].middleCols<3>(system::kX0).setIdentity();
    V_origin[0] = V_cg[0];
    for (int k = 1; k < 3; ++k) {
      const auto& joint = system::PaperLayout::kTopology.bodies[k].joint;
      const Mat3 C_k_p = kin[k].joint.C_P_C.transpose();
      Omega[k] = C_k_p * Omega[k - 1];
      Omega[k].middleCols(joint.rate_index, joint.rotation.count) +=
          kin[k].joint.Gamma.leftCols(joint.rotation.count);
      const Mat<3, 12> Omega_parent_N = kin[k - 1].C_N_B * Omega[k - 1];
      const Mat<3, 12> Omega_N = kin[k].C_N_B * Omega[k];
      const Vec3 rho_origin = kin[k].origin.r_N - kin[k - 1].origin.r_N;
      const Vec3 rho_cg = kin[k].cg.r_N - kin[k].origin.r_N;
      const Vec3 x_B2_N = kin[1].C_N_B.col(0);
      for (int j = 0; j < 12; ++j) {
        V_origin[k].col(j) = V_origin[k - 1].col(j) + Omega_parent_N.col(j).cross(rho_origin);
      }
      if (k == 2) V_origin[k].col(system::kLRiser) += x_B2_N;  // J2 = J1 + L X_B2 (Eq. 16)
      for (int j = 0; j < 12; ++j) {
        V_cg[k].col(j) = V_origin[k].col(j) + Omega_N.col(j).cross(rho_cg);
      }
      if (k == 1) V_cg[k].col(system::kLRiser) += 0.5 * x_B2_N;  // O2 = J1 + L/2 X_B2
    }
    for (int k = 0; k < 3; ++k) {
      const double scale = 1.0 + V_cg[k].cwiseAbs().maxCoeff();
      EXPECT_LT(
          (dense_Omega_B<system::PaperLayout::kTopology>(kin, k) - Omega[k]).cwiseAbs().maxCoeff(),
          1e-13)
          << "body " << k;
      EXPECT_LT((dense_V_N<system::PaperLayout::kTopology>(kin, k) - V_cg[k]).cwiseAbs().maxCoeff(),
                1e-12 * scale)
          << "body " << k;
    }
  }
}

TEST(KaneAssembly, SchurSolveEqualsLuOnPrpsSystems) {
  // solve_udot<Topo> eliminates the translation speeds (block m_total I) before its Cholesky;
  // the answer is Eigen's LU on the full system to round-off, with the 1e-6 kg riser too.
  std::mt19937 rng(11);
  for (double riser_mass : {1e-6, 25.0}) {
    auto params = test::srb_params();
    params.legs[0].riser.mass_kg = riser_mass;
    const system::PrpsModel model(params);
    system::Workspace ws;
    for (int trial = 0; trial < 20; ++trial) {
      test::evaluate_at_random_state(rng, model, ws);
      const auto& M = ws.kane.mass_matrix;
      const Mat3 translation_block = M.block<3, 3>(system::kX0, system::kX0);
      EXPECT_TRUE(translation_block == Mat3::Identity() * M(system::kX0, system::kX0));
      const Vec<12> lu = lu_solve<12>(M, ws.kane.rhs);
      const Vec<12> schur = solve_udot<system::PaperLayout::kTopology>(ws.kane);
      EXPECT_LT((schur - lu).norm(), 1e-9 * (1.0 + lu.norm())) << "riser mass " << riser_mass;
      EXPECT_LT((M * schur - ws.kane.rhs).norm(), 1e-10 * (1.0 + ws.kane.rhs.norm()));
    }
  }
}

TEST(KaneAssembly, SchurSolveFallsBackWhenTheComplementIsNotPositiveDefinite) {
  // An indefinite rotational block (not a mass matrix, but a caller may build one): the
  // factorization refuses it and the LU answer comes back.
  KaneSystem<12> sys;
  sys.mass_matrix = Mat<12, 12>::Identity();
  sys.mass_matrix.block<3, 3>(system::kX0, system::kX0) *= 5.0;
  sys.mass_matrix(0, 0) = -2.0;
  sys.mass_matrix(1, 0) = sys.mass_matrix(0, 1) = 0.5;
  sys.rhs = Vec<12>::LinSpaced(12, 1.0, 12.0);
  const Vec<12> x = solve_udot<system::PaperLayout::kTopology>(sys);
  EXPECT_LT((sys.mass_matrix * x - sys.rhs).norm(), 1e-12);
}

TEST(KaneAssembly, MakeChainRejectsInvalidTopologies) {
  const auto bodies = system::PaperLayout::bodies();
  auto child_first = bodies;
  child_first[2].joint.parent = 2;
  EXPECT_THROW(static_cast<void>(make_chain<12, 3>(child_first)), std::invalid_argument);
  auto shared_speed = bodies;
  shared_speed[2].joint.rate_index = 3;  // the riser's theta rate
  EXPECT_THROW(static_cast<void>(make_chain<12, 3>(shared_speed)), std::invalid_argument);
  auto no_root = bodies;
  no_root[0].joint.kind = JointSpec::Kind::kEuler;
  EXPECT_THROW(static_cast<void>(make_chain<12, 3>(no_root)), std::invalid_argument);
  auto out_of_range = bodies;
  out_of_range[1].cg.extension_index = 12;
  EXPECT_THROW(static_cast<void>(make_chain<12, 3>(out_of_range)), std::invalid_argument);
  EXPECT_NO_THROW(static_cast<void>(make_chain<12, 3>(bodies)));
}

}  // namespace
}  // namespace prps::multibody
