// Integrator cost: prps::sim (RK4 step, DP45 run) against Boost.Odeint on the same 24-state
// nonlinear system at the same tolerance. The right side is shared, so differences are the
// integrators' own overhead. Counters: steps and rhs evaluations per run, ns per evaluation.
#include <array>
#include <cmath>

#include <benchmark/benchmark.h>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "prps/sim/integrator.hpp"

namespace {

constexpr int kN = 24;  // 12 pendulums: [theta_1..12, omega_1..12]
constexpr int kBodies = 12;
constexpr double kTol = 1e-9;
constexpr double kRunEnd_s = 10.0;

// Chain of 12 damped pendulums with spring coupling and a driven first pendulum:
// theta_i'' = -(g / L_i) sin theta_i + k (theta_{i-1} - 2 theta_i + theta_{i+1}) - c omega_i.
// On raw pointers, so every state type runs the very same code.
inline void pendulum_chain(double t, const double* y, double* dydt) {
  constexpr double g = 9.81, k = 4.0, c = 0.05;
  for (int i = 0; i < kBodies; ++i) {
    const double left = i > 0 ? y[i - 1] : 0.0;
    const double right = i < kBodies - 1 ? y[i + 1] : 0.0;
    const double length_m = 1.0 + 0.1 * i;
    dydt[i] = y[kBodies + i];
    dydt[kBodies + i] =
        -(g / length_m) * std::sin(y[i]) + k * (left - 2.0 * y[i] + right) - c * y[kBodies + i];
  }
  dydt[kBodies] += 0.5 * std::cos(2.0 * t);
}

template <class State>
State initial_state() {
  State y{};
  for (int i = 0; i < kBodies; ++i) y[i] = 0.6 * std::sin(0.7 * (i + 1));
  for (int i = 0; i < kBodies; ++i) y[kBodies + i] = 0.0;
  return y;
}

using Vec24 = prps::Vec<kN>;
using Array24 = std::array<double, kN>;

struct PrpsRhs {
  void operator()(double t, const Vec24& y, Vec24& dydt) const {
    pendulum_chain(t, y.data(), dydt.data());
  }
};

struct OdeintRhs {
  long* evaluations;
  template <class State>
  void operator()(const State& y, State& dydt, double t) const {
    ++*evaluations;
    pendulum_chain(t, y.data(), dydt.data());
  }
};

// ---------------------------------------------------------------------------------------------
// One RK4 step (h = 1 ms)

void BM_Rk4Step_Prps(benchmark::State& state) {
  PrpsRhs rhs;
  prps::sim::Rk4Workspace<kN> ws;
  Vec24 y = initial_state<Vec24>(), y_next;
  double t = 0.0;
  for (auto _ : state) {
    prps::sim::rk4_step(rhs, t, y, 1e-3, y_next, ws);
    y = y_next;
    t += 1e-3;
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_Rk4Step_Prps);

template <class State, class Stepper>
void rk4_step_odeint(benchmark::State& state) {
  long evaluations = 0;
  Stepper stepper;
  State y = initial_state<State>();
  double t = 0.0;
  for (auto _ : state) {
    stepper.do_step(OdeintRhs{&evaluations}, y, t, 1e-3);
    t += 1e-3;
    benchmark::DoNotOptimize(y.data());
  }
}

void BM_Rk4Step_OdeintArray(benchmark::State& state) {
  rk4_step_odeint<Array24, boost::numeric::odeint::runge_kutta4<Array24>>(state);
}
BENCHMARK(BM_Rk4Step_OdeintArray);

void BM_Rk4Step_OdeintEigen(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  rk4_step_odeint<Vec24,
                  ode::runge_kutta4<Vec24, double, Vec24, double, ode::vector_space_algebra>>(
      state);
}
BENCHMARK(BM_Rk4Step_OdeintEigen);

// ---------------------------------------------------------------------------------------------
// DP45 run over 10 s at rtol = atol = 1e-9, final state only

void report_run(benchmark::State& state, long steps, long evaluations) {
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs_evals"] = static_cast<double>(evaluations);
  state.counters["ns_per_eval"] =
      benchmark::Counter(static_cast<double>(evaluations) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Dopri5Run_Prps(benchmark::State& state) {
  prps::sim::IntegratorSettings settings;
  settings.rel_tol = settings.abs_tol = kTol;
  settings.step_s = 1e-3;
  const Vec24 y0 = initial_state<Vec24>();
  prps::sim::IntegrationResult<kN> r;
  for (auto _ : state) {
    r = prps::sim::integrate(PrpsRhs{}, 0.0, y0, kRunEnd_s, settings);
    benchmark::DoNotOptimize(r.y.data());
  }
  report_run(state, r.steps, r.rhs_evaluations);
}
BENCHMARK(BM_Dopri5Run_Prps)->Unit(benchmark::kMicrosecond);

template <class Stepper, class State>
void dopri5_run_odeint(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  long evaluations = 0;
  std::size_t steps = 0;
  for (auto _ : state) {
    evaluations = 0;
    State y = initial_state<State>();
    steps = ode::integrate_adaptive(ode::make_controlled<Stepper>(kTol, kTol),
                                    OdeintRhs{&evaluations}, y, 0.0, kRunEnd_s, 1e-3);
    benchmark::DoNotOptimize(y.data());
  }
  report_run(state, static_cast<long>(steps), evaluations);
}

void BM_Dopri5Run_OdeintArray(benchmark::State& state) {
  dopri5_run_odeint<boost::numeric::odeint::runge_kutta_dopri5<Array24>, Array24>(state);
}
BENCHMARK(BM_Dopri5Run_OdeintArray)->Unit(benchmark::kMicrosecond);

void BM_Dopri5Run_OdeintEigen(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  dopri5_run_odeint<
      ode::runge_kutta_dopri5<Vec24, double, Vec24, double, ode::vector_space_algebra>, Vec24>(
      state);
}
BENCHMARK(BM_Dopri5Run_OdeintEigen)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------
// DP45 run with output every 10 ms from the dense output (the recorder's use)

constexpr double kOutput_s = 0.01;

void BM_Dopri5Grid_Prps(benchmark::State& state) {
  prps::sim::IntegratorSettings settings;
  settings.rel_tol = settings.abs_tol = kTol;
  settings.step_s = 1e-3;
  const Vec24 y0 = initial_state<Vec24>();
  prps::sim::IntegrationResult<kN> r;
  double checksum = 0.0;
  for (auto _ : state) {
    r = prps::sim::integrate(PrpsRhs{}, 0.0, y0, kRunEnd_s, settings, {}, kOutput_s,
                             [&](double, const Vec24& y) { return (checksum += y[0]) < 1e300; });
    benchmark::DoNotOptimize(checksum);
  }
  report_run(state, r.steps, r.rhs_evaluations);
}
BENCHMARK(BM_Dopri5Grid_Prps)->Unit(benchmark::kMicrosecond);

void BM_Dopri5Grid_OdeintArray(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  long evaluations = 0;
  double checksum = 0.0;
  for (auto _ : state) {
    evaluations = 0;
    Array24 y = initial_state<Array24>();
    ode::integrate_const(ode::make_dense_output(kTol, kTol, ode::runge_kutta_dopri5<Array24>()),
                         OdeintRhs{&evaluations}, y, 0.0, kRunEnd_s, kOutput_s,
                         [&](const Array24& x, double) { checksum += x[0]; });
    benchmark::DoNotOptimize(checksum);
  }
  report_run(state, 0, evaluations);
}
BENCHMARK(BM_Dopri5Grid_OdeintArray)->Unit(benchmark::kMicrosecond);

}  // namespace
