// Cross-formulation tests (DESIGN rule 12): the Newton-Euler equations of motion against the Kane
// model at random states and over the SRB validation run, and the joint reactions against each
// body's Newton equation (issue 4).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <fmt/format.h>

#include "prps/io/scenario.hpp"
#include "prps/newton_euler/newton_euler.hpp"
#include "prps/sim/compare.hpp"
#include "prps/sim/simulation.hpp"
#include "prps/system/prps_model.hpp"
#include "test_support.hpp"

namespace prps::newton_euler {
namespace {

using system::kLRiser;
using system::kNq;
using system::kNu;
using system::kParachute;
using system::kPayload;
using system::kRiser;
using system::QVec;
using system::UVec;

// The SRB validation scenario once it exists (with aerodynamics), else the vacuum check.
std::string validation_scenario() {
  const std::string dir = std::string(PRPS_SOURCE_DIR) + "/scenarios/";
  if (std::filesystem::exists(dir + "srb_validation.toml")) return dir + "srb_validation.toml";
  return dir + "vacuum_check.toml";
}

double relative_difference(const UVec& a, const UVec& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

// Worst relative udot difference of the two formulations over random states.
double max_relative_difference(const system::PrpsParams& p, unsigned seed, int n) {
  const system::PrpsModel model(p);
  system::Workspace kane;
  Workspace ne;
  std::mt19937 rng(seed);
  QVec q;
  UVec u;
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    test::random_state(rng, q, u);
    system::evaluate(model, 0.0, q, u, kane);
    evaluate(model, 0.0, q, u, ne);
    worst = std::max(worst, relative_difference(ne.udot, kane.udot));
    EXPECT_EQ(ne.prep.qdot, kane.qdot);
  }
  return worst;
}

TEST(NewtonEuler, MatchesKaneAtRandomStates) {
  // The test riser (14.594 kg) and the SRB's near-massless one (1e-6 kg, tiny pivots).
  system::PrpsParams p = test::srb_params();
  const double heavy = max_relative_difference(p, 4u, 500);
  p.legs[0].riser.mass_kg = 1e-6;
  const double light = max_relative_difference(p, 5u, 500);
  RecordProperty("max_rel_udot_diff_heavy_riser", fmt::format("{:.3e}", heavy));
  RecordProperty("max_rel_udot_diff_light_riser", fmt::format("{:.3e}", light));
  EXPECT_LT(heavy, 1e-10);
  EXPECT_LT(light, 1e-10);
}

TEST(NewtonEuler, MatchesKaneWithVariableMassTerms) {
  // Idot, mdot and the mdot reference velocity as the time-varying parachute models will set them
  // (and a lengthening riser's Idot_2 from Eq. 36): both formulations read them from the prepared
  // workspace, so inject them there and solve both on the same inputs.
  system::PrpsParams p = test::srb_params();
  p.legs[0].parachute.apparent_mass_kg = 3455.15;
  const system::PrpsModel model(p);
  Workspace ne;
  multibody::KaneSystem<kNu> kane;
  std::mt19937 rng(6u);
  QVec q;
  UVec u;
  for (int i = 0; i < 200; ++i) {
    test::random_state(rng, q, u);
    system::prepare(model, 0.0, q, u, ne.prep);
    auto& chute = ne.prep.inertia[kParachute];
    chute.inertia_rate_B = Vec3(-3.0e4, 2.0e5, 1.5e5).asDiagonal();
    chute.mass_rate_kg_per_s = 800.0;
    chute.mass_rate_reference_velocity_N = Vec3(1.0, 4.0, -2.0);
    ne.prep.inertia[kPayload].inertia_rate_B = Vec3(10.0, -20.0, 30.0).asDiagonal();
    multibody::assemble_mass_matrix<system::PaperLayout::kTopology>(ne.prep.kin, ne.prep.inertia,
                                                                    kane.mass_matrix);
    multibody::assemble_rhs<system::PaperLayout::kTopology>(ne.prep.kin, ne.prep.inertia,
                                                            ne.prep.loads, kane.rhs);
    const UVec udot_kane = multibody::solve_udot<system::PaperLayout::kTopology>(kane);
    solve_prepared(model, q, u, ne);
    EXPECT_LT(relative_difference(ne.udot, udot_kane), 1e-10);
    // The terms matter: without them the answer moves far beyond the tolerance.
    chute.mass_rate_kg_per_s = 0.0;
    chute.inertia_rate_B.setZero();
    solve_prepared(model, q, u, ne);
    EXPECT_GT(relative_difference(ne.udot, udot_kane), 1e-6);
  }
}

TEST(NewtonEuler, MatchesKaneWithRigidAndTwoWayRisers) {
  system::PrpsParams p = test::srb_params();
  for (const auto law : {models::RiserLaw::kRigid, models::RiserLaw::kLinearTwoWay}) {
    p.legs[0].riser.law = law;
    const system::PrpsModel model(p);
    system::Workspace kane;
    Workspace ne;
    std::mt19937 rng(7u);
    QVec q;
    UVec u;
    for (int i = 0; i < 200; ++i) {
      test::random_state(rng, q, u);
      if (law == models::RiserLaw::kRigid) u[kLRiser] = 0.0;
      system::evaluate(model, 0.0, q, u, kane);
      evaluate(model, 0.0, q, u, ne);
      EXPECT_LT(relative_difference(ne.udot, kane.udot), 1e-10) << models::to_string(law);
      if (law == models::RiserLaw::kRigid) {
        EXPECT_EQ(ne.udot[kLRiser], 0.0);
        EXPECT_NEAR(ne.prep.riser_tension_N[0], kane.riser_tension_N[0],
                    1e-9 * std::abs(kane.riser_tension_N[0]) + 1e-6);
      }
    }
  }
}

// Each body's Newton equation with the reported reactions, the CG accelerations taken by central
// differences of the CG velocities along the flow (independent of both formulations' kinematics).
TEST(NewtonEuler, ReactionsSatisfyEachBodysNewtonEquation) {
  const system::PrpsParams p = test::srb_params();
  const system::PrpsModel model(p);
  Workspace ne;
  system::Workspace plus, minus;
  std::mt19937 rng(8u);
  QVec q;
  UVec u;
  for (int i = 0; i < 20; ++i) {
    test::random_state(rng, q, u);
    evaluate(model, 0.0, q, u, ne);
    const double h = 1e-5;
    const QVec qdot = ne.prep.qdot;
    system::prepare(model, h, q + h * qdot, u + h * ne.udot, plus);
    system::prepare(model, -h, q - h * qdot, u - h * ne.udot, minus);
    std::array<Vec3, 3> a;
    for (int k = 0; k < 3; ++k) a[k] = (plus.kin[k].cg.v_N - minus.kin[k].cg.v_N) / (2.0 * h);
    const JointReactions& r = ne.reactions;
    const auto& in = ne.prep.inertia;
    const auto& f = ne.prep.loads;
    const double scale = p.payload.mass_kg * p.environment.gravity_m_per_s2;
    EXPECT_LT((in[kPayload].mass_kg * a[kPayload] - (f[kPayload].force_N - r.f_J1_N)).norm(),
              1e-6 * scale);
    EXPECT_LT((in[kRiser].mass_kg * a[kRiser] - (f[kRiser].force_N + r.f_J1_N - r.f_J2_N)).norm(),
              1e-6 * scale);
    EXPECT_LT((in[kParachute].mass_kg * a[kParachute] - (f[kParachute].force_N + r.f_J2_N)).norm(),
              1e-6 * scale);
    // The universal joint's couple is normal to both of its rotation axes.
    EXPECT_NEAR(r.m_J1_N.dot(ne.prep.kin[kPayload].C_N_B.col(1)), 0.0, 1e-9 * scale);
    EXPECT_NEAR(r.m_J1_N.dot(ne.prep.kin[kRiser].C_N_B.col(2)), 0.0, 1e-9 * scale);
  }
}

// The straight system at rest in vacuum with the riser at its free length falls as one at g: no
// joint carries anything (the parachute's weight is its own to carry in free fall).
TEST(NewtonEuler, FreeFallingStraightSystemHasNoJointReactions) {
  const system::PrpsParams p = test::srb_params();
  const system::PrpsModel model(p);
  Workspace ne;
  for (double tilt : {0.0, 0.35, -1.2}) {
    QVec q = QVec::Zero();
    UVec u = UVec::Zero();
    q[system::kThetaPay] = tilt;
    q[system::kX0] = 1000.0;
    q[kLRiser] = p.legs[0].riser.unstretched_length_m;
    u[system::kX0] = -60.0;
    evaluate(model, 0.0, q, u, ne);
    const double weight = p.legs[0].parachute.mass_kg * p.environment.gravity_m_per_s2;
    EXPECT_LT(ne.reactions.f_J1_N.norm(), 1e-9 * weight) << tilt;
    EXPECT_LT(ne.reactions.f_J2_N.norm(), 1e-9 * weight) << tilt;
    EXPECT_LT(std::abs(ne.reactions.couple_J1_Nm), 1e-9 * weight) << tilt;
    EXPECT_NEAR(ne.udot[system::kX0], -p.environment.gravity_m_per_s2, 1e-12);
  }
}

// A stretched straight system: the spring (an active load) carries the axial load, so with a
// near-massless riser the joints carry almost nothing along the riser and nothing across it; with a
// heavy riser the axial reactions are the riser's own inertia, shared equally by its two ends.
TEST(NewtonEuler, StretchedStraightSystemLeavesTheAxialLoadToTheSpring) {
  for (double riser_mass : {1e-6, 14.594}) {
    system::PrpsParams p = test::srb_params();
    p.legs[0].riser.mass_kg = riser_mass;
    const system::PrpsModel model(p);
    Workspace ne;
    QVec q = QVec::Zero();
    UVec u = UVec::Zero();
    q[system::kThetaPay] = 0.3;
    q[system::kX0] = 1000.0;
    q[kLRiser] = p.legs[0].riser.unstretched_length_m + 0.05;
    evaluate(model, 0.0, q, u, ne);
    const double T = ne.prep.riser_tension_N[0];
    ASSERT_GT(T, 1e5);
    const Vec3 x = ne.prep.kin[kRiser].C_N_B.col(0);
    const JointReactions& r = ne.reactions;
    EXPECT_NEAR(x.dot(r.f_J1_N) + x.dot(r.f_J2_N), 0.0, 1e-12 * T);
    EXPECT_LT((r.f_J1_N - x.dot(r.f_J1_N) * x).norm(), 1e-9 * T);
    EXPECT_LT((r.f_J2_N - x.dot(r.f_J2_N) * x).norm(), 1e-9 * T);
    // Riser axial equation m2 a_O2 . x = -m2 g x_N + 2 F_J1 . x with a_O2 the mean of the ends'
    // accelerations, T/m1 up and T/m3 down (to first order in m2/m).
    const double expected =
        0.25 * riser_mass * T * (1.0 / p.payload.mass_kg - 1.0 / p.legs[0].parachute.mass_kg);
    EXPECT_NEAR(x.dot(r.f_J1_N), expected, 0.02 * std::abs(expected) + 1e-9 * T) << riser_mass;
    if (riser_mass < 1e-3) {
      EXPECT_LT(std::abs(x.dot(r.f_J1_N)), 1e-9 * T);
    }
  }
}

// Over the validation run both formulations give the same payload and parachute pitch at every
// output time (the paper's Fig. 2). Fixed-step RK4 (the Table 4 integrator) so both take the same
// steps: with the adaptive DP45 a round-off difference in one error estimate can move a step
// boundary and the histories then differ at the tolerance level (1e-9), not at round-off.
TEST(NewtonEuler, PitchHistoriesMatchKaneOverTheValidationRun) {
  const io::Scenario sc = io::load_scenario(validation_scenario());
  const system::PrpsModel model(sc.params);
  sim::IntegratorSettings integrator = sc.integrator;
  integrator.method = sim::Method::kRk4;
  integrator.step_s = 0.005;
  const sim::Comparison c = sim::compare_formulations(model, sc.q0, sc.u0, integrator, sc.run);
  ASSERT_EQ(c.kane.status, c.newton_euler.status) << c.newton_euler.message;
  ASSERT_EQ(c.kane.history.rows(), c.newton_euler.history.rows());
  ASSERT_GT(c.kane.history.rows(), 100u);
  const sim::TimeHistory& a = c.kane.history;
  const sim::TimeHistory& b = c.newton_euler.history;
  double worst = 0.0;
  for (const char* name : {"pitch_pay", "pitch_par"}) {
    const std::size_t j = a.index(name);
    for (std::size_t i = 0; i < a.rows(); ++i) {
      const double d = std::abs(b.at(i, j) - a.at(i, j));
      worst = std::max(worst, d);
      ASSERT_LT(d, 1e-8) << name << " at t = " << a.at(i, 0) << " s (" << sc.source << ")";
    }
  }
  EXPECT_EQ(worst, std::max(sim::difference(c, "pitch_pay").max_abs,
                            sim::difference(c, "pitch_par").max_abs));
  RecordProperty("scenario", sc.name);
  RecordProperty("rows", static_cast<int>(a.rows()));
  RecordProperty("max_pitch_diff_rad", fmt::format("{:.3e}", worst));
}

}  // namespace
}  // namespace prps::newton_euler
