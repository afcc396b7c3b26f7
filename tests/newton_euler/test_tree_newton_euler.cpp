// Cross-formulation tests of the clusters (DESIGN rule 12; issue 12, item 5): the tree
// Newton-Euler equations of motion (tree_newton_euler.hpp) against the Kane core at random states
// of the three-canopy payload and confluence forms with every load on, against the chain
// Newton-Euler for one canopy, over a vacuum history, and the joint reactions against each body's
// Newton equation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cluster_support.hpp"
#include "prps/io/scenario.hpp"
#include "prps/newton_euler/newton_euler.hpp"
#include "prps/newton_euler/tree_newton_euler.hpp"
#include "prps/sim/integrator.hpp"
#include "prps/system/prps_model.hpp"
#include "prps/system/state_mapping.hpp"
#include "test_support.hpp"

namespace prps::newton_euler {
namespace {

using system::AttachmentForm;
using system::ClusterLayout;
using Payload3 = ClusterLayout<3, AttachmentForm::kPayload>;
using Confluence3 = ClusterLayout<3, AttachmentForm::kConfluence>;
using test::ClusterOptions;

template <class V>
double relative_difference(const V& a, const V& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The SRB on three mains (scenarios/srb_three_mains.toml): reefed inflation with the canopy mass
// model (apparent mass and its rates), aerodynamics with the wake, wind, contact, deployment.
// Read in Euler attitude: the random states are drawn in the Euler layout (random_state_in
// converts them for a quaternion one).
std::string three_mains_toml() {
  return std::regex_replace(
      read_text(std::string(PRPS_SOURCE_DIR) + "/scenarios/srb_three_mains.toml"),
      std::regex("attitude = \"quaternion\""), "attitude = \"euler\"");
}

// The same canopies in the confluence form: the legs from the end of a 10 m main riser, without
// the payload deployment (the form does not have it).
io::Scenario three_mains_confluence() {
  std::string s = three_mains_toml();
  s = std::regex_replace(s, std::regex("attachment = \"payload\""), "attachment = \"confluence\"");
  s = std::regex_replace(s, std::regex("\nattachment_m = [^\n]*"), "");
  s = std::regex_replace(s, std::regex("\\[canopy\\.deployment\\][^\\[]*"), "");
  s += test::confluence_riser_toml(24.0, 5e4, "tension_only");
  return io::scenario_from_toml(s, "<three mains, confluence>");
}

// A random state near the scenario's start: joint angles and rates, a shifted and faster CG,
// risers between just slack (deployment pays out) and stretched, paying out or in, and a time
// anywhere in the inflation (line stretch, reefed, disreefing, open).
template <class L>
void random_state(std::mt19937& rng, const io::Scenario& sc, double& t, Vec<L::kNq>& q,
                  Vec<L::kNu>& u) {
  std::uniform_real_distribution<double> angle(-0.3, 0.3), rate(-0.3, 0.3), shift(-20.0, 20.0),
      stretch(-0.05, 0.1), pay_out(-0.5, 0.5), time(0.0, 12.0);
  q = sc.q0;
  u = sc.u0;
  for (int i = 0; i < L::kTranslation; ++i) {
    q[i] += angle(rng);
    u[i] = rate(rng);
  }
  for (int i = L::kTranslation; i < L::kTranslation + 3; ++i) {
    q[i] += shift(rng);
    u[i] += 0.5 * shift(rng);
  }
  for (int e = L::kTranslation + 3; e < L::kNu; ++e) {
    const double l0 = e == L::kConfluenceExtension
                          ? sc.params.confluence.riser.unstretched_length_m
                          : sc.params.legs[e - L::kFirstLegExtension].riser.unstretched_length_m;
    q[e] = l0 + stretch(rng);
    u[e] = pay_out(rng);
  }
  t = time(rng);
}

struct RandomStateResult {
  double worst = 0.0;  // max over states of |udot_NE - udot_Kane| / |udot_Kane|
  int contact_states = 0;
  int deploying_states = 0;
};

// A random state of layout L from an Euler scenario: drawn in the Euler layout of the same
// system, then converted (same attitudes and angular velocities) for a quaternion layout.
template <class L>
void random_state_in(std::mt19937& rng, const io::Scenario& sc, double& t, Vec<L::kNq>& q,
                     Vec<L::kNu>& u) {
  if constexpr (!L::kQuaternion) {
    random_state<L>(rng, sc, t, q, u);
  } else {
    using E = ClusterLayout<L::kCanopies, L::kForm>;
    Vec<E::kNq> qe;
    Vec<E::kNu> ue;
    random_state<E>(rng, sc, t, qe, ue);
    const system::LayoutId euler{L::kCanopies, L::kForm};
    const system::LayoutId quaternion{L::kCanopies, L::kForm, system::Attitude::kQuaternion};
    Eigen::VectorXd qq, uq;
    system::join_state(quaternion, system::split_state(euler, qe, ue), qq, uq);
    q = qq;
    u = uq;
  }
}

template <class L>
RandomStateResult compare_at_random_states(const io::Scenario& sc, unsigned seed, int n) {
  system::PrpsParams params = sc.params;
  params.attitude = L::kAttitude;
  const system::PrpsModel model(params);
  system::WorkspaceOf<L> kane;
  TreeWorkspace<L> ne;
  std::mt19937 rng(seed);
  RandomStateResult r;
  for (int i = 0; i < n; ++i) {
    double t = 0.0;
    Vec<L::kNq> q;
    Vec<L::kNu> u;
    random_state_in<L>(rng, sc, t, q, u);
    system::evaluate<L>(model, t, q, u, kane);
    evaluate_tree<L>(model, t, q, u, ne);
    const double d = relative_difference(ne.udot, kane.udot);
    EXPECT_LT(d, 1e-10) << "state " << i << " at t = " << t;
    r.worst = std::max(r.worst, d);
    EXPECT_EQ(ne.prep.qdot, kane.qdot);
    if (kane.inputs.contact_pairs > 0) ++r.contact_states;
    for (const auto& c : kane.inputs.canopies) {
      if (c.transfer_mass_rate_kg_per_s > 0.0) {
        ++r.deploying_states;
        break;
      }
    }
  }
  return r;
}

// Both forms with every load: the tolerance is on the norm of the difference relative to the
// norm of Kane's udot (rad/s^2 and m/s^2 together, as the chain test).
template <system::Attitude A>
void expect_match_in_both_forms(unsigned seed, int states) {
  const io::Scenario payload_sc = io::scenario_from_toml(three_mains_toml(), "<three mains>");
  const RandomStateResult payload =
      compare_at_random_states<ClusterLayout<3, AttachmentForm::kPayload, A>>(payload_sc, seed,
                                                                              states);
  const RandomStateResult confluence =
      compare_at_random_states<ClusterLayout<3, AttachmentForm::kConfluence, A>>(
          three_mains_confluence(), seed + 1, states);
  ::testing::Test::RecordProperty("max_rel_udot_diff_payload",
                                  fmt::format("{:.3e}", payload.worst));
  ::testing::Test::RecordProperty("max_rel_udot_diff_confluence",
                                  fmt::format("{:.3e}", confluence.worst));
  // The states must exercise the loads that are only in clusters or only in one form.
  EXPECT_GT(payload.contact_states, 0);
  EXPECT_GT(payload.deploying_states, 0);
  EXPECT_GT(confluence.contact_states, 0);
  EXPECT_LT(payload.worst, 1e-10);
  EXPECT_LT(confluence.worst, 1e-10);
}

TEST(TreeNewtonEuler, MatchesKaneAtRandomStatesInBothForms) {
  expect_match_in_both_forms<system::Attitude::kEuler>(11u, 40);
}

// Quaternion attitude (issue 14): the payload's free joint and every canopy's ball joint carry
// quaternions; the Newton-Euler side writes the ball joint's relations out itself (G = 1).
TEST(TreeNewtonEuler, MatchesKaneWithQuaternionJoints) {
  expect_match_in_both_forms<system::Attitude::kQuaternion>(21u, 30);
}

// Rigid risers (MODEL.md 4, switch): the leg risers in the payload form, the main riser in the
// confluence form. Ldot = 0 and the constraint tensions agree.
TEST(TreeNewtonEuler, MatchesKaneWithRigidRisers) {
  ClusterOptions o;
  o.density = 0.6;
  o.vacuum = false;
  o.damping = true;
  o.extra = "";
  for (bool confluence : {false, true}) {
    o.confluence = confluence;
    io::Scenario sc = test::cluster_scenario(o);
    if (confluence) {
      sc.params.confluence.riser.law = models::RiserLaw::kRigid;
    } else {
      for (auto& leg : sc.params.legs) leg.riser.law = models::RiserLaw::kRigid;
    }
    const auto check = [&](auto layout) {
      using L = decltype(layout);
      const system::PrpsModel model(sc.params);
      system::WorkspaceOf<L> kane;
      TreeWorkspace<L> ne;
      std::mt19937 rng(13u);
      for (int i = 0; i < 20; ++i) {
        double t = 0.0;
        Vec<L::kNq> q;
        Vec<L::kNu> u;
        random_state<L>(rng, sc, t, q, u);
        for (int e = L::kTranslation + 3; e < L::kNu; ++e) {
          const bool rigid = confluence ? e == L::kConfluenceExtension : true;
          if (rigid) u[e] = 0.0;
        }
        system::evaluate<L>(model, t, q, u, kane);
        evaluate_tree<L>(model, t, q, u, ne);
        EXPECT_LT(relative_difference(ne.udot, kane.udot), 1e-10);
        if (confluence) {
          EXPECT_EQ(ne.udot[L::kConfluenceExtension], 0.0);
          EXPECT_NEAR(ne.prep.confluence_tension_N, kane.confluence_tension_N,
                      1e-9 * std::abs(kane.confluence_tension_N) + 1e-6);
        } else {
          for (int c = 0; c < L::kCanopies; ++c) {
            EXPECT_EQ(ne.udot[L::riser_extension(c)], 0.0);
            EXPECT_NEAR(ne.prep.riser_tension_N[c], kane.riser_tension_N[c],
                        1e-9 * std::abs(kane.riser_tension_N[c]) + 1e-6);
          }
        }
      }
    };
    if (confluence) {
      check(Confluence3{});
    } else {
      check(Payload3{});
    }
  }
}

// One canopy in the payload form is the paper's chain: the tree code gives the chain
// Newton-Euler's udot and reactions, and Kane's udot.
TEST(TreeNewtonEuler, OneCanopyIsTheChain) {
  using L = system::PaperLayout;
  const system::PrpsModel model(test::srb_params());
  system::Workspace kane;
  Workspace chain;
  TreeWorkspace<L> tree;
  static_assert(tree_unknowns<L>() == kNz);
  std::mt19937 rng(14u);
  double worst_chain = 0.0, worst_kane = 0.0, worst_reaction = 0.0;
  for (int i = 0; i < 200; ++i) {
    system::QVec q;
    system::UVec u;
    test::random_state(rng, q, u);
    system::evaluate(model, 0.0, q, u, kane);
    evaluate(model, 0.0, q, u, chain);
    evaluate_tree<L>(model, 0.0, q, u, tree);
    worst_chain = std::max(worst_chain, relative_difference(tree.udot, chain.udot));
    worst_kane = std::max(worst_kane, relative_difference(tree.udot, kane.udot));
    // The chain's reactions: F_J1 on the riser, mu along Y_B1 x Z_B2, F_J2 on the parachute.
    const JointReactions& r = chain.reactions;
    const double scale = r.f_J1_N.norm() + r.f_J2_N.norm() + 1.0;
    worst_reaction = std::max(
        {worst_reaction, (tree.reactions[system::kRiser].force_N - r.f_J1_N).norm() / scale,
         (tree.reactions[system::kParachute].force_N - r.f_J2_N).norm() / scale,
         std::abs(tree.reactions[system::kRiser].couple_Nm - r.couple_J1_Nm) / scale});
    EXPECT_LT((tree.reactions[system::kRiser].axis_N - r.axis_J1_N).norm(), 1e-15);
  }
  RecordProperty("max_rel_udot_diff_chain", fmt::format("{:.3e}", worst_chain));
  RecordProperty("max_rel_udot_diff_kane", fmt::format("{:.3e}", worst_kane));
  RecordProperty("max_rel_reaction_diff_chain", fmt::format("{:.3e}", worst_reaction));
  EXPECT_LT(worst_chain, 1e-10);
  EXPECT_LT(worst_kane, 1e-10);
  EXPECT_LT(worst_reaction, 1e-10);
}

// A vacuum history (gravity and the springs, massive risers, as the clusters' energy-balance
// test) integrated by both right sides with the same fixed-step RK4: the same steps, so the
// histories differ by the round-off of the two formulations only. Differences of the coordinates
// at the output times are |dq_i| / max(1, |q_i|) (rad, and m relative to the size of the
// coordinate). The yardstick of how far round-off alone carries: the Kane history from an initial
// state with one speed changed by one part in 1e15.
struct HistoryDifference {
  double newton_euler = 0.0;        // over the whole run
  double newton_euler_early = 0.0;  // up to t_early
  double perturbed = 0.0;           // Kane from the perturbed start, over the whole run
  /// The predictability horizon: the last output time at which the perturbed run is still within
  /// 1e-9 of the Kane run, and the Newton-Euler difference up to it.
  double horizon_s = 0.0;
  double newton_euler_in_horizon = 0.0;
};

template <class L>
HistoryDifference vacuum_history_difference(const io::Scenario& sc, double t_end, double step_s,
                                            double t_early) {
  constexpr int NY = L::kNy;
  const system::PrpsModel model(sc.params);
  sim::IntegratorSettings s = sc.integrator;
  s.method = sim::Method::kRk4;
  s.step_s = step_s;
  const auto history = [&](const Vec<NY>& y0, auto&& rhs) {
    std::vector<Vec<L::kNq>> q;
    const auto r = sim::integrate(rhs, 0.0, y0, t_end, s, {}, 0.1, [&](double, const Vec<NY>& y) {
      q.push_back(y.template head<L::kNq>());
      return true;
    });
    EXPECT_EQ(r.reason, sim::StopReason::kEndTime) << r.message;
    return q;
  };
  system::WorkspaceOf<L> kane;
  TreeWorkspace<L> ne;
  const auto kane_rhs = [&](double t, const Vec<NY>& y, Vec<NY>& dy) {
    system::derivatives<L>(model, t, y, dy, kane);
  };
  Vec<NY> y0;
  y0 << sc.q0, sc.u0;
  const auto q_kane = history(y0, kane_rhs);
  const auto q_ne = history(y0, [&](double t, const Vec<NY>& y, Vec<NY>& dy) {
    tree_derivatives<L>(model, t, y, dy, ne);
  });
  Vec<NY> y0_perturbed = y0;
  y0_perturbed[L::kNq] *= 1.0 + 1e-15;
  const auto q_perturbed = history(y0_perturbed, kane_rhs);
  EXPECT_EQ(q_kane.size(), q_ne.size());
  EXPECT_GE(q_kane.size(), static_cast<std::size_t>(t_end / 0.1));  // every output time reached
  const auto difference = [](const Vec<L::kNq>& a, const Vec<L::kNq>& b) {
    return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
  };
  HistoryDifference d;
  for (std::size_t i = 0; i < std::min(q_kane.size(), q_ne.size()); ++i) {
    const double ne_i = difference(q_ne[i], q_kane[i]);
    d.newton_euler = std::max(d.newton_euler, ne_i);
    if (0.1 * static_cast<double>(i) <= t_early + 1e-9) {
      d.newton_euler_early = std::max(d.newton_euler_early, ne_i);
    }
    const double perturbed_i = difference(q_perturbed[i], q_kane[i]);
    d.perturbed = std::max(d.perturbed, perturbed_i);
    if (d.perturbed <= 1e-9) {
      d.horizon_s = 0.1 * static_cast<double>(i);
      d.newton_euler_in_horizon = std::max(d.newton_euler_in_horizon, ne_i);
    }
  }
  // The run must have moved: the legs swing and the risers stretch.
  EXPECT_GT((q_kane.back() - q_kane.front()).template head<L::kTranslation>().norm(), 0.1);
  return d;
}

// The payload form over 20 s agrees to 1e-8 (round-off stays near 1e-13). The confluence form
// swings chaotically: one part in 1e15 of one initial speed moves its Kane history by 1e-9
// within a few seconds and by O(1) by 20 s (how soon depends on the initial state and on the
// build's rounding), so there the formulations are held to 1e-8 over the predictability horizon,
// the time the perturbed run stays within 1e-9, which must be at least 1.5 s; it runs 8 s, because
// beyond that the chaotic swing may carry a canopy to right angles with its riser (the Y-Z-X
// joint's singularity, free to happen in vacuum where no aerodynamics holds the canopy up; at
// 12.5 s in the sanitizer build). Its fast axial mode (the light confluence point between the
// stiff risers) needs the smaller step.
TEST(TreeNewtonEuler, VacuumHistoriesMatchKane) {
  ClusterOptions o;
  o.canopies = 3;
  const HistoryDifference payload =
      vacuum_history_difference<Payload3>(test::cluster_scenario(o), 20.0, 0.01, 20.0);
  o.confluence = true;
  const HistoryDifference confluence =
      vacuum_history_difference<Confluence3>(test::cluster_scenario(o), 8.0, 0.002, 8.0);
  RecordProperty("max_rel_q_diff_payload_20s", fmt::format("{:.3e}", payload.newton_euler));
  RecordProperty("confluence_horizon_s", fmt::format("{:.1f}", confluence.horizon_s));
  RecordProperty("max_rel_q_diff_confluence_horizon",
                 fmt::format("{:.3e}", confluence.newton_euler_in_horizon));
  RecordProperty("max_rel_q_diff_confluence_8s",
                 fmt::format("{:.3e}", confluence.newton_euler_early));
  RecordProperty("max_rel_q_diff_confluence_perturbed_8s",
                 fmt::format("{:.3e}", confluence.perturbed));
  EXPECT_LT(payload.newton_euler, 1e-8);
  EXPECT_GE(confluence.horizon_s, 1.5);
  EXPECT_LT(confluence.newton_euler_in_horizon, 1e-8);
}

// Each body's Newton equation with the reported reactions, the CG accelerations taken by central
// differences of the CG velocities along the flow (independent of both formulations'
// kinematics): m_k a_k = F_k + F_Jk - sum of k's children's F_Jc, the variable-mass force
// included.
template <class L>
void check_reactions(const io::Scenario& sc, unsigned seed) {
  const system::PrpsModel model(sc.params);
  TreeWorkspace<L> ne;
  system::WorkspaceOf<L> plus, minus;
  std::mt19937 rng(seed);
  const auto& bodies = L::kTopology.bodies;
  for (int i = 0; i < 10; ++i) {
    double t = 0.0;
    Vec<L::kNq> q;
    Vec<L::kNu> u;
    random_state<L>(rng, sc, t, q, u);
    evaluate_tree<L>(model, t, q, u, ne);
    const double h = 1e-5;
    const Vec<L::kNq> qdot = ne.prep.qdot;
    system::prepare<L>(model, t + h, q + h * qdot, u + h * ne.udot, plus);
    system::prepare<L>(model, t - h, q - h * qdot, u - h * ne.udot, minus);
    const double scale = sc.params.payload.mass_kg * sc.params.environment.gravity_m_per_s2;
    for (int k = 0; k < L::kNb; ++k) {
      const Vec3 a = (plus.kin[k].cg.v_N - minus.kin[k].cg.v_N) / (2.0 * h);
      const auto& in = ne.prep.inertia[k];
      Vec3 force =
          ne.prep.loads[k].force_N -
          in.mass_rate_kg_per_s * (ne.prep.kin[k].cg.v_N - in.mass_rate_reference_velocity_N);
      if (k > 0) force += ne.reactions[k].force_N;
      for (int c = k + 1; c < L::kNb; ++c) {
        if (bodies[c].joint.parent == k) force -= ne.reactions[c].force_N;
      }
      EXPECT_LT((in.mass_kg * a - force).norm(), 1e-6 * scale) << "body " << k << ", state " << i;
      // A universal joint's couple is normal to both of its rotation axes.
      if (ne.reactions[k].has_couple) {
        const int p = bodies[k].joint.parent;
        EXPECT_NEAR(ne.reactions[k].couple_N.dot(ne.prep.kin[p].C_N_B.col(1)), 0.0, 1e-9 * scale);
        EXPECT_NEAR(ne.reactions[k].couple_N.dot(ne.prep.kin[k].C_N_B.col(2)), 0.0, 1e-9 * scale);
      }
    }
  }
}

// The fixture's canopies (fixed mass and CG): the three mains' canopy model moves the CG with the
// inflation and the density, which the kinematics neglect (Lcm_dot, MODEL.md 2), so differences
// of CG velocities along the flow would see it. Air, aerodynamics, dampers and contact on.
TEST(TreeNewtonEuler, ReactionsSatisfyEachBodysNewtonEquation) {
  ClusterOptions o;
  o.vacuum = false;
  o.density = 0.6;
  o.damping = true;
  o.contact = true;
  o.contact_radius_m = 11.0;  // the legs' spheres 1 m apart at t = 0
  check_reactions<Payload3>(test::cluster_scenario(o), 15u);
  o.confluence = true;
  check_reactions<Confluence3>(test::cluster_scenario(o), 16u);
}

// A cluster at rest in vacuum with every riser at its free length falls as one at g: no joint
// carries anything, whatever the legs' angles. Then held up at the payload CG by the total weight,
// nose down with every leg hanging straight below its joint and every riser stretched to carry
// what hangs from it (the canopy and half its own weight; the main riser also every leg), the
// system stays at rest and the joints carry the weights: in the confluence form each joint the
// weight of the subtree it holds; in the payload form the springs (loads on the payload and the
// canopies) carry each canopy, and each riser end half the riser's weight.
template <class L>
void check_free_fall_and_hanging(const io::Scenario& sc) {
  const system::PrpsParams& par = sc.params;
  const double g = par.environment.gravity_m_per_s2;
  const auto riser = [&par](int e) -> const models::RiserParams& {
    return e == L::kConfluenceExtension ? par.confluence.riser
                                        : par.legs[e - L::kFirstLegExtension].riser;
  };
  Vec<L::kNq> q = sc.q0;
  Vec<L::kNu> u = Vec<L::kNu>::Zero();
  for (int e = L::kTranslation + 3; e < L::kNu; ++e) q[e] = riser(e).unstretched_length_m;
  const system::PrpsModel model(par);
  TreeWorkspace<L> ne;
  evaluate_tree<L>(model, 0.0, q, u, ne);
  std::array<double, L::kNb> mass_g{};  // each body's weight
  double weight = 0.0;
  for (int k = 0; k < L::kNb; ++k) {
    mass_g[k] = -model.weight_N(k).x();
    weight += mass_g[k];
  }
  for (int k = 1; k < L::kNb; ++k) {
    EXPECT_LT(ne.reactions[k].force_N.norm(), 1e-9 * weight) << k;
    EXPECT_LT(std::abs(ne.reactions[k].couple_Nm), 1e-9 * weight) << k;
  }
  Vec<L::kNu> falling = Vec<L::kNu>::Zero();
  falling[L::kTranslation] = -g;
  EXPECT_LT((ne.udot - falling).norm(), 1e-12);

  // Held nose down: theta_pay = 180 deg turns X_B1 to -X_N, and the zero joint angles hang every
  // riser and canopy along it.
  q.setZero();
  u.setZero();
  q[L::kTranslation] = 1000.0;
  q[L::kPayloadRotation] = 3.14159265358979323846;
  std::array<double, L::kNb> subtree = mass_g;  // weight of each body and all below it
  for (int k = L::kNb - 1; k > 0; --k) subtree[L::kTopology.bodies[k].joint.parent] += subtree[k];
  for (int k = 1; k < L::kNb; ++k) {
    const int e = L::kTopology.bodies[k].cg.extension_index;
    if (e < 0) continue;
    const double tension = subtree[k] - 0.5 * mass_g[k];
    q[e] = riser(e).unstretched_length_m + tension / riser(e).stiffness_N_per_m;
  }
  system::prepare<L>(model, 0.0, q, u, ne.prep);
  ne.prep.loads[L::kPayloadBody].force_N.x() += weight;
  solve_tree_prepared<L>(model, q, u, ne);
  EXPECT_LT(ne.udot.norm(), 1e-9);
  for (int k = 1; k < L::kNb; ++k) {
    Vec3 expected = Vec3(subtree[k], 0, 0);
    if (!L::kConfluence) {
      const bool is_riser = L::kTopology.bodies[k].cg.extension_index >= 0;
      expected = Vec3((is_riser ? 0.5 : -0.5) * mass_g[is_riser ? k : k - 1], 0, 0);
    }
    EXPECT_LT((ne.reactions[k].force_N - expected).norm(), 1e-9 * weight) << "joint of body " << k;
    EXPECT_LT(std::abs(ne.reactions[k].couple_Nm), 1e-9 * weight) << "joint of body " << k;
  }
}

TEST(TreeNewtonEuler, FreeFallCarriesNothingAndAHeldClusterHangsItsWeight) {
  ClusterOptions o;
  o.canopies = 3;
  check_free_fall_and_hanging<Payload3>(test::cluster_scenario(o));
  o.confluence = true;
  check_free_fall_and_hanging<Confluence3>(test::cluster_scenario(o));
}

}  // namespace
}  // namespace prps::newton_euler
