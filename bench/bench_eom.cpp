// Cost of one equations-of-motion evaluation and one RK4 step of the 12-DoF PRPS
// (issue targets: < 0.5 us per evaluation, < 2 us per RK4 step on the project machine).
#include <benchmark/benchmark.h>

#include "cluster_support.hpp"
#include "prps/io/scenario.hpp"
#include "prps/sim/rk4.hpp"
#include "prps/system/prps_model.hpp"
#include "prps/system/state_mapping.hpp"

namespace {

using namespace prps;

io::Scenario vacuum_check() {
  return io::load_scenario(std::string(PRPS_SOURCE_DIR) + "/scenarios/vacuum_check.toml");
}

// A scenario's system and initial state in the attitude form A (issue 14: quaternion attitude
// costs <= 10 % over Euler per evaluation).
template <class L>
struct SystemIn {
  system::PrpsParams params;
  Vec<L::kNy> y;
};
template <class L>
SystemIn<L> system_in(const io::Scenario& sc) {
  SystemIn<L> out;
  out.params = sc.params;
  out.params.attitude = L::kAttitude;
  const system::LayoutId from = system::PrpsModel(sc.params).layout();
  Eigen::VectorXd q, u;
  system::join_state(system::PrpsModel(out.params).layout(),
                     system::split_state(from, sc.q0, sc.u0), q, u);
  out.y << q, u;
  return out;
}

// Times derivatives() of the scenario's system in layout L at time t, with every riser of the
// state stretched to `riser_length_m` at rest when it is given.
template <class L>
void time_derivatives(benchmark::State& state, const io::Scenario& sc, double t,
                      double riser_length_m = 0.0) {
  const SystemIn<L> s = system_in<L>(sc);
  const system::PrpsModel model(s.params);
  system::WorkspaceOf<L> ws;
  Vec<L::kNy> y = s.y, dydt;
  if (riser_length_m > 0.0) {
    for (int i = 0; i < L::kCanopies; ++i) {
      y[L::riser_extension_q(i)] = riser_length_m;
      y[L::kNq + L::riser_extension(i)] = 0.0;
    }
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(y.data());
    system::derivatives<L>(model, t, y, dydt, ws);
    benchmark::DoNotOptimize(dydt.data());
  }
}

io::Scenario shipped(const char* name) {
  return io::load_scenario(std::string(PRPS_SOURCE_DIR) + "/scenarios/" + name);
}

template <system::Attitude A>
void BM_EomEvaluation(benchmark::State& state) {
  time_derivatives<system::ClusterLayout<1, system::AttachmentForm::kPayload, A>>(
      state, vacuum_check(), 0.0);
}
BENCHMARK(BM_EomEvaluation<system::Attitude::kEuler>)->Name("BM_EomEvaluation");
BENCHMARK(BM_EomEvaluation<system::Attitude::kQuaternion>)->Name("BM_EomEvaluationQuaternion");

// One evaluation of the three-canopy cluster in the payload form (24 DoF), at the SRB
// three-mains case's state during the reefed stage, every load active. Issue 12's <= 3x is taken
// against its like-for-like counterpart, BM_EomEvaluationReefed (and BM_EomEvaluationCluster3Vacuum
// against BM_EomEvaluation), docs/performance.md.
template <system::Attitude A>
void BM_EomEvaluationCluster3(benchmark::State& state) {
  // Risers stretched and canopies reefed (t = 3 s): every model is active.
  time_derivatives<system::ClusterLayout<3, system::AttachmentForm::kPayload, A>>(
      state, shipped("srb_three_mains.toml"), 3.0, 20.3);
}
BENCHMARK(BM_EomEvaluationCluster3<system::Attitude::kEuler>)->Name("BM_EomEvaluationCluster3");
BENCHMARK(BM_EomEvaluationCluster3<system::Attitude::kQuaternion>)
    ->Name("BM_EomEvaluationCluster3Quaternion");

// Like for like (docs/performance.md, issue 12): BM_EomEvaluation is the paper's system in
// vacuum (gravity and riser only) and BM_EomEvaluationCluster3 the three mains with every load
// (air, wind, payload and canopy aerodynamics, wake, inflation, apparent mass, contact). These
// two pair each with its counterpart: the paper's system with every load, reefed at t = 3 s of
// the end-to-end case (the cluster benchmark's state), and three of the vacuum case's legs (the
// same payload, riser and fixed-mass parachute, no air: the tests' cluster fixture) on one
// payload, every body moving relative to the others.
void BM_EomEvaluationReefed(benchmark::State& state) {
  time_derivatives<system::ClusterLayout<1, system::AttachmentForm::kPayload>>(
      state, shipped("end_to_end.toml"), 3.0, 20.3);
}
BENCHMARK(BM_EomEvaluationReefed);

template <system::Attitude A>
void BM_EomEvaluationCluster3Vacuum(benchmark::State& state) {
  test::ClusterOptions o;
  o.canopies = 3;
  o.damping = true;
  time_derivatives<system::ClusterLayout<3, system::AttachmentForm::kPayload, A>>(
      state, test::cluster_scenario(o), 0.0);
}
BENCHMARK(BM_EomEvaluationCluster3Vacuum<system::Attitude::kEuler>)
    ->Name("BM_EomEvaluationCluster3Vacuum");
BENCHMARK(BM_EomEvaluationCluster3Vacuum<system::Attitude::kQuaternion>)
    ->Name("BM_EomEvaluationCluster3VacuumQuaternion");

void BM_Rk4Step(benchmark::State& state) {
  const io::Scenario sc = vacuum_check();
  const system::PrpsModel model(sc.params);
  system::Workspace ws;
  sim::Rk4Workspace<system::kNy> rk;
  system::YVec y0, y;
  y0 << sc.q0, sc.u0;
  auto rhs = [&](double t, const system::YVec& x, system::YVec& dx) {
    system::derivatives(model, t, x, dx, ws);
  };
  double t = 0.0;
  y = y0;
  long n = 0;
  for (auto _ : state) {
    sim::rk4_step(rhs, t, y, 1e-3, y, rk);
    t += 1e-3;
    // Restart from the initial state now and then so the state stays representative.
    if (++n % 1000 == 0) {
      y = y0;
      t = 0.0;
    }
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_Rk4Step);

}  // namespace

namespace {

// The two forms of the generalized mass matrix (multibody/kane.hpp), same inputs.
template <bool kBlockAware>
void mass_matrix_bench(benchmark::State& state) {
  const io::Scenario sc = vacuum_check();
  const system::PrpsModel model(sc.params);
  system::Workspace ws;
  system::evaluate(model, 0.0, sc.q0, sc.u0, ws);
  Mat<system::kNu, system::kNu> M;
  for (auto _ : state) {
    if constexpr (kBlockAware) {
      multibody::assemble_mass_matrix<system::PaperLayout::kTopology>(ws.kin, ws.inertia, M);
    } else {
      multibody::assemble_mass_matrix_dense<system::PaperLayout::kTopology>(ws.kin, ws.inertia, M);
    }
    benchmark::DoNotOptimize(M.data());
  }
}
void BM_MassMatrixBlockAware(benchmark::State& state) {
  mass_matrix_bench<true>(state);
}
void BM_MassMatrixDense(benchmark::State& state) {
  mass_matrix_bench<false>(state);
}
BENCHMARK(BM_MassMatrixBlockAware);
BENCHMARK(BM_MassMatrixDense);

}  // namespace

namespace {

// The two solves of multibody/linear_solve.hpp on the same PRPS mass matrix.
template <bool kCholesky>
void solve_bench(benchmark::State& state) {
  const io::Scenario sc = vacuum_check();
  const system::PrpsModel model(sc.params);
  system::Workspace ws;
  system::evaluate(model, 0.0, sc.q0, sc.u0, ws);
  Vec<system::kNu> x;
  for (auto _ : state) {
    if constexpr (kCholesky) {
      multibody::cholesky_solve<system::kNu>(ws.kane.mass_matrix, ws.kane.rhs, x);
    } else {
      x = multibody::lu_solve<system::kNu>(ws.kane.mass_matrix, ws.kane.rhs);
    }
    benchmark::DoNotOptimize(x.data());
  }
}
void BM_SolveCholesky(benchmark::State& state) {
  solve_bench<true>(state);
}
void BM_SolveEigenLu(benchmark::State& state) {
  solve_bench<false>(state);
}
BENCHMARK(BM_SolveCholesky);
BENCHMARK(BM_SolveEigenLu);

}  // namespace
