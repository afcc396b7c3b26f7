// Integrator cost: prps::sim (RK4 step, DP45 run) against Boost.Odeint on the same 24-state
// systems at the same tolerance. The right side is shared code, so differences are the
// integrators' own. Two systems: Pendulums (12 sines per evaluation, ~120 ns, like a model) and
// Springs (its small-angle linearisation, ~15 ns, which exposes the integrator overhead).
// Counters: steps and rhs evaluations per run, ns per evaluation.
#include <array>
#include <cmath>

#include <benchmark/benchmark.h>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

// Odeint copies its default-constructed (uninitialised) Eigen stage vectors when a stepper is
// copied; GCC flags that inside Eigen's headers when they are not included as system headers.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "prps/sim/integrator.hpp"

namespace {

constexpr int kN = 24;  // 12 pendulums: [theta_1..12, omega_1..12]
constexpr int kBodies = 12;
constexpr double kTol = 1e-9;
constexpr double kRunEnd_s = 10.0;

// Chain of 12 damped pendulums with spring coupling and a driven first pendulum:
// theta_i'' = -(g / L_i) s(theta_i) + k (theta_{i-1} - 2 theta_i + theta_{i+1}) - c omega_i with
// s = sin (Pendulums) or s(x) = x (Springs). On raw pointers, so every state type runs the same
// code.
template <bool kSine>
inline void pendulum_chain(double t, const double* y, double* dydt) {
  constexpr double g = 9.81, k = 4.0, c = 0.05;
  for (int i = 0; i < kBodies; ++i) {
    const double left = i > 0 ? y[i - 1] : 0.0;
    const double right = i < kBodies - 1 ? y[i + 1] : 0.0;
    const double length_m = 1.0 + 0.1 * i;
    const double s = kSine ? std::sin(y[i]) : y[i];
    dydt[i] = y[kBodies + i];
    dydt[kBodies + i] = -(g / length_m) * s + k * (left - 2.0 * y[i] + right) - c * y[kBodies + i];
  }
  dydt[kBodies] += 0.5 * std::cos(2.0 * t);
}

struct Pendulums {
  static void eval(double t, const double* y, double* dydt) { pendulum_chain<true>(t, y, dydt); }
};
struct Springs {
  static void eval(double t, const double* y, double* dydt) { pendulum_chain<false>(t, y, dydt); }
};

template <class State>
State initial_state() {
  State y{};
  for (int i = 0; i < kBodies; ++i) y[i] = 0.6 * std::sin(0.7 * (i + 1));
  for (int i = 0; i < kBodies; ++i) y[kBodies + i] = 0.0;
  return y;
}

using Vec24 = prps::Vec<kN>;
using Array24 = std::array<double, kN>;

template <class System>
struct PrpsRhs {
  void operator()(double t, const Vec24& y, Vec24& dydt) const {
    System::eval(t, y.data(), dydt.data());
  }
};

template <class System>
struct OdeintRhs {
  long* evaluations;
  template <class State>
  void operator()(const State& y, State& dydt, double t) const {
    ++*evaluations;
    System::eval(t, y.data(), dydt.data());
  }
};

// ---------------------------------------------------------------------------------------------
// One RK4 step (h = 1 ms); the state evolves from step to step

template <class System>
void BM_Rk4Step_Prps(benchmark::State& state) {
  PrpsRhs<System> rhs;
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
BENCHMARK_TEMPLATE(BM_Rk4Step_Prps, Pendulums);
BENCHMARK_TEMPLATE(BM_Rk4Step_Prps, Springs);

template <class System, class State, class Stepper>
void rk4_step_odeint(benchmark::State& state) {
  long evaluations = 0;
  Stepper stepper;
  State y = initial_state<State>();
  double t = 0.0;
  for (auto _ : state) {
    stepper.do_step(OdeintRhs<System>{&evaluations}, y, t, 1e-3);
    t += 1e-3;
    benchmark::DoNotOptimize(y.data());
  }
}

template <class System>
void BM_Rk4Step_OdeintArray(benchmark::State& state) {
  rk4_step_odeint<System, Array24, boost::numeric::odeint::runge_kutta4<Array24>>(state);
}
BENCHMARK_TEMPLATE(BM_Rk4Step_OdeintArray, Pendulums);
BENCHMARK_TEMPLATE(BM_Rk4Step_OdeintArray, Springs);

template <class System>
void BM_Rk4Step_OdeintEigen(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  rk4_step_odeint<System, Vec24,
                  ode::runge_kutta4<Vec24, double, Vec24, double, ode::vector_space_algebra>>(
      state);
}
BENCHMARK_TEMPLATE(BM_Rk4Step_OdeintEigen, Pendulums);
BENCHMARK_TEMPLATE(BM_Rk4Step_OdeintEigen, Springs);

// ---------------------------------------------------------------------------------------------
// DP45 run over 10 s at rtol = atol = 1e-9, final state only (each run starts from y0)

void report_run(benchmark::State& state, long steps, long evaluations) {
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs_evals"] = static_cast<double>(evaluations);
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(steps) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

prps::sim::IntegratorSettings dp45_settings() {
  prps::sim::IntegratorSettings settings;
  settings.method = prps::sim::Method::kDormandPrince45;
  settings.rel_tol = settings.abs_tol = kTol;
  settings.step_s = 1e-3;  // the same first step as odeint below
  return settings;
}

template <class System>
void BM_Dopri5Run_Prps(benchmark::State& state) {
  const prps::sim::IntegratorSettings settings = dp45_settings();
  const Vec24 y0 = initial_state<Vec24>();
  prps::sim::IntegrationResult<kN> r;
  for (auto _ : state) {
    r = prps::sim::integrate(PrpsRhs<System>{}, 0.0, y0, kRunEnd_s, settings);
    benchmark::DoNotOptimize(r.y.data());
  }
  report_run(state, r.steps, r.rhs_evaluations);
}
BENCHMARK_TEMPLATE(BM_Dopri5Run_Prps, Pendulums)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Dopri5Run_Prps, Springs)->Unit(benchmark::kMicrosecond);

template <class System, class State, class Stepper>
void dopri5_run_odeint(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  long evaluations = 0;
  std::size_t steps = 0;
  for (auto _ : state) {
    evaluations = 0;
    State y = initial_state<State>();
    steps = ode::integrate_adaptive(ode::make_controlled<Stepper>(kTol, kTol),
                                    OdeintRhs<System>{&evaluations}, y, 0.0, kRunEnd_s, 1e-3);
    benchmark::DoNotOptimize(y.data());
  }
  report_run(state, static_cast<long>(steps), evaluations);
}

template <class System>
void BM_Dopri5Run_OdeintArray(benchmark::State& state) {
  dopri5_run_odeint<System, Array24, boost::numeric::odeint::runge_kutta_dopri5<Array24>>(state);
}
BENCHMARK_TEMPLATE(BM_Dopri5Run_OdeintArray, Pendulums)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Dopri5Run_OdeintArray, Springs)->Unit(benchmark::kMicrosecond);

template <class System>
void BM_Dopri5Run_OdeintEigen(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  dopri5_run_odeint<
      System, Vec24,
      ode::runge_kutta_dopri5<Vec24, double, Vec24, double, ode::vector_space_algebra>>(state);
}
BENCHMARK_TEMPLATE(BM_Dopri5Run_OdeintEigen, Pendulums)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Dopri5Run_OdeintEigen, Springs)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------
// DP45 run with output every 10 ms from the dense output (the recorder's use)

constexpr double kOutput_s = 0.01;

void BM_Dopri5Grid_Prps(benchmark::State& state) {
  const prps::sim::IntegratorSettings settings = dp45_settings();
  const Vec24 y0 = initial_state<Vec24>();
  prps::sim::IntegrationResult<kN> r;
  double checksum = 0.0;
  for (auto _ : state) {
    r = prps::sim::integrate(PrpsRhs<Pendulums>{}, 0.0, y0, kRunEnd_s, settings, {}, kOutput_s,
                             [&](double, const Vec24& y) { return (checksum += y[0]) < 1e300; });
    benchmark::DoNotOptimize(checksum);
  }
  report_run(state, r.steps, r.rhs_evaluations);
}
BENCHMARK(BM_Dopri5Grid_Prps)->Unit(benchmark::kMicrosecond);

void BM_Dopri5Grid_OdeintArray(benchmark::State& state) {
  namespace ode = boost::numeric::odeint;
  long evaluations = 0;
  std::size_t steps = 0;
  double checksum = 0.0;
  for (auto _ : state) {
    evaluations = 0;
    Array24 y = initial_state<Array24>();
    steps =
        ode::integrate_const(ode::make_dense_output(kTol, kTol, ode::runge_kutta_dopri5<Array24>()),
                             OdeintRhs<Pendulums>{&evaluations}, y, 0.0, kRunEnd_s, kOutput_s,
                             [&](const Array24& x, double) { checksum += x[0]; });
    benchmark::DoNotOptimize(checksum);
  }
  report_run(state, static_cast<long>(steps), evaluations);
}
BENCHMARK(BM_Dopri5Grid_OdeintArray)->Unit(benchmark::kMicrosecond);

}  // namespace
