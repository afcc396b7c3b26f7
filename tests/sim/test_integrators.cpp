// Tests of src/prps/sim/integrator.hpp and its building blocks (rk4.hpp, dopri5.hpp, events.hpp):
// convergence orders against exact solutions, tolerance on a Kepler orbit, dense output, event
// location, stop reasons, the output grid and determinism. Tolerances are stated in each test.
#include "prps/sim/integrator.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace prps::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kG = 9.81;

// x'' = -omega^2 x as y = [x, v]; exact x = cos(omega t), v = -omega sin(omega t) from [1, 0]
struct Oscillator {
  double omega = 1.0;
  void operator()(double /*t*/, const Vec<2>& y, Vec<2>& dydt) const {
    dydt << y[1], -omega * omega * y[0];
  }
  Vec<2> exact(double t) const { return Vec<2>(std::cos(omega * t), -omega * std::sin(omega * t)); }
};

// y' = -lambda y; exact y0 exp(-lambda t)
struct Decay {
  double lambda = 0.7;
  void operator()(double /*t*/, const Vec<1>& y, Vec<1>& dydt) const { dydt[0] = -lambda * y[0]; }
};

// Vertical fall in vacuum, y = [x, v]: x(t) = x0 - g t^2 / 2
struct FreeFall {
  void operator()(double /*t*/, const Vec<2>& y, Vec<2>& dydt) const { dydt << y[1], -kG; }
};

// Kepler two-body problem, mu = 1, y = [x, y, vx, vy]
struct Kepler {
  void operator()(double /*t*/, const Vec<4>& y, Vec<4>& dydt) const {
    const double r2 = y[0] * y[0] + y[1] * y[1];
    const double r3 = r2 * std::sqrt(r2);
    dydt << y[2], y[3], -y[0] / r3, -y[1] / r3;
  }
  // Periapsis of the orbit with semi-major axis 1 and eccentricity e; the period is 2 pi
  static Vec<4> periapsis(double e) {
    return Vec<4>(1.0 - e, 0.0, 0.0, std::sqrt((1.0 + e) / (1.0 - e)));
  }
};

// Van der Pol oscillator x'' = mu (1 - x^2) x' - x
struct VanDerPol {
  double mu = 5.0;
  void operator()(double /*t*/, const Vec<2>& y, Vec<2>& dydt) const {
    dydt << y[1], mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
  }
};

IntegratorSettings rk4_settings(double h) {
  IntegratorSettings s;
  s.method = Method::kRk4;
  s.step_s = h;
  return s;
}

IntegratorSettings dp45_settings(double tol) {
  IntegratorSettings s;
  s.method = Method::kDormandPrince45;
  s.rel_tol = tol;
  s.abs_tol = tol;
  s.step_s = 0.0;
  return s;
}

double observed_order(double e_coarse, double e_fine, double ratio = 2.0) {
  return std::log(e_coarse / e_fine) / std::log(ratio);
}

// ---------------------------------------------------------------------------------------------
// Convergence orders

TEST(Rk4, GlobalErrorIsFourthOrderOnHarmonicOscillator) {
  const Oscillator osc{2.0};
  const double t_end = 10.0;
  std::vector<double> errors;
  for (double h : {0.04, 0.02, 0.01}) {
    const auto r = integrate(osc, 0.0, Vec<2>(1.0, 0.0), t_end, rk4_settings(h));
    ASSERT_EQ(r.reason, StopReason::kEndTime);
    EXPECT_EQ(r.t, t_end);
    EXPECT_EQ(r.steps, std::lround(t_end / h));
    EXPECT_EQ(r.rhs_evaluations, 4 * r.steps + 1);
    errors.push_back((r.y - osc.exact(t_end)).norm());
  }
  // Error ratio 16 per halving of h: order 4 within 0.1
  EXPECT_NEAR(observed_order(errors[0], errors[1]), 4.0, 0.1);
  EXPECT_NEAR(observed_order(errors[1], errors[2]), 4.0, 0.1);
}

TEST(Rk4, GlobalErrorIsFourthOrderOnExponentialDecay) {
  const Decay decay;
  std::vector<double> errors;
  for (double h : {0.2, 0.1, 0.05}) {
    const auto r = integrate(decay, 0.0, Vec<1>(3.0), 5.0, rk4_settings(h));
    errors.push_back(std::fabs(r.y[0] - 3.0 * std::exp(-decay.lambda * 5.0)));
  }
  EXPECT_NEAR(observed_order(errors[0], errors[1]), 4.0, 0.1);
  EXPECT_NEAR(observed_order(errors[1], errors[2]), 4.0, 0.1);
}

TEST(Rk4, SingleStepBuildingBlocksAgree) {
  Oscillator osc;
  const Vec<2> y0(1.0, 0.0);
  Vec<2> a, b, c, f0;
  Rk4Workspace<2> ws;
  rk4_step(osc, 0.0, y0, 0.1, a, ws);
  rk4_step(osc, 0.0, y0, 0.1, b);
  osc(0.0, y0, f0);
  rk4_step_from_derivative(osc, 0.0, y0, f0, 0.1, c, ws);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  // The step's Taylor series to h^4 for x' = v, v' = -x
  const double h = 0.1;
  EXPECT_NEAR(a[0], 1.0 - h * h / 2 + h * h * h * h / 24, 1e-15);
  // In-place stepping (y_next aliases y) gives the same result
  Vec<2> y = y0;
  rk4_step(osc, 0.0, y, 0.1, y, ws);
  EXPECT_EQ(y, a);
}

TEST(Dopri5, LocalErrorIsFifthOrderAndEstimateIsFourth) {
  Oscillator osc{1.0};
  const Vec<2> y0(1.0, 0.0);
  Vec<2> k1;
  osc(0.0, y0, k1);
  Dopri5Workspace<2> ws;
  std::vector<double> local, estimate;
  for (double h : {0.4, 0.2, 0.1}) {
    dopri5_step(osc, 0.0, y0, k1, h, ws);
    local.push_back((ws.y_new - osc.exact(h)).norm());
    estimate.push_back(ws.err.norm());
    // FSAL stage is the derivative at the new point
    Vec<2> f_new;
    osc(h, ws.y_new, f_new);
    EXPECT_EQ(ws.k7, f_new);
  }
  // Order-5 method: local error O(h^6); the embedded 4th-order difference is O(h^5)
  EXPECT_NEAR(observed_order(local[0], local[1]), 6.0, 0.25);
  EXPECT_NEAR(observed_order(local[1], local[2]), 6.0, 0.25);
  EXPECT_NEAR(observed_order(estimate[0], estimate[1]), 5.0, 0.25);
  EXPECT_NEAR(observed_order(estimate[1], estimate[2]), 5.0, 0.25);
}

TEST(Dopri5, LocalErrorIsFifthOrderOnExponentialDecay) {
  Decay decay;
  const Vec<1> y0(1.0);
  Vec<1> k1;
  decay(0.0, y0, k1);
  Dopri5Workspace<1> ws;
  std::vector<double> local;
  for (double h : {0.8, 0.4, 0.2}) {
    dopri5_step(decay, 0.0, y0, k1, h, ws);
    local.push_back(std::fabs(ws.y_new[0] - std::exp(-decay.lambda * h)));
  }
  EXPECT_NEAR(observed_order(local[0], local[1]), 6.0, 0.25);
  EXPECT_NEAR(observed_order(local[1], local[2]), 6.0, 0.25);
}

TEST(Dopri5, GlobalErrorFollowsTolerance) {
  // Tolerance proportionality on the oscillator over 5 periods: error <= 20 tol at every tol
  const Oscillator osc{1.0};
  const double t_end = 10.0 * kPi;
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    const auto r = integrate(osc, 0.0, Vec<2>(1.0, 0.0), t_end, dp45_settings(tol));
    ASSERT_EQ(r.reason, StopReason::kEndTime);
    EXPECT_EQ(r.t, t_end);
    EXPECT_LT((r.y - osc.exact(t_end)).norm(), 20.0 * tol) << "tol " << tol;
    EXPECT_EQ(r.rhs_evaluations, 6 * (r.steps + r.rejected_steps) + 2);  // + f(t0) + initial step
  }
}

// ---------------------------------------------------------------------------------------------
// Harder problems

TEST(Dopri5, MeetsToleranceOnEccentricKeplerOrbit) {
  // e = 0.5 over one period (the orbit closes). The controller bounds the local error per step;
  // globally, through the periapsis passages, the error stays within 200 tol (relative for v)
  // (Boost.Odeint's dopri5 at the same tolerance: 161, 102 and 56 tol), energy and angular momentum
  // within 20 tol, and the error is proportional to tol (ratio > 30 per factor 100)
  const double e = 0.5;
  const Vec<4> y0 = Kepler::periapsis(e);
  const double energy0 = 0.5 * y0.tail<2>().squaredNorm() - 1.0 / y0.head<2>().norm();
  const double momentum0 = y0[0] * y0[3] - y0[1] * y0[2];
  long previous_steps = 0;
  double previous_error = 0.0;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    const auto r = integrate(Kepler{}, 0.0, y0, 2.0 * kPi, dp45_settings(tol));
    ASSERT_EQ(r.reason, StopReason::kEndTime);
    const double error = (r.y.head<2>() - y0.head<2>()).norm();
    EXPECT_LT(error, 200.0 * tol) << "tol " << tol;
    EXPECT_LT((r.y.tail<2>() - y0.tail<2>()).norm(), 200.0 * tol * y0.tail<2>().norm())
        << "tol " << tol;
    const double energy = 0.5 * r.y.tail<2>().squaredNorm() - 1.0 / r.y.head<2>().norm();
    const double momentum = r.y[0] * r.y[3] - r.y[1] * r.y[2];
    EXPECT_LT(std::fabs(energy - energy0), 20.0 * tol);
    EXPECT_LT(std::fabs(momentum - momentum0), 20.0 * tol);
    if (previous_error > 0.0) {
      EXPECT_GT(previous_error / error, 30.0);
    }
    // Tighter tolerance costs more steps (about tol^(-1/5))
    EXPECT_GT(r.steps, previous_steps);
    previous_steps = r.steps;
    previous_error = error;
  }
}

TEST(Dopri5, MeetsToleranceOnVanDerPol) {
  // mu = 5 over two relaxation cycles against a reference at tol 1e-13: error within 100 tol
  const Vec<2> y0(2.0, 0.0);
  const auto ref = integrate(VanDerPol{}, 0.0, y0, 20.0, dp45_settings(1e-13));
  ASSERT_EQ(ref.reason, StopReason::kEndTime);
  for (double tol : {1e-6, 1e-8}) {
    const auto r = integrate(VanDerPol{}, 0.0, y0, 20.0, dp45_settings(tol));
    ASSERT_EQ(r.reason, StopReason::kEndTime);
    EXPECT_LT((r.y - ref.y).norm(), 100.0 * tol * std::max(1.0, ref.y.norm())) << "tol " << tol;
    EXPECT_GT(r.rejected_steps, 0);  // the controller had to work
  }
}

// ---------------------------------------------------------------------------------------------
// Dense output and the output grid

TEST(Dopri5, DenseOutputIsFourthOrderInsideAStep) {
  // Interpolation error at mid-step is O(h^5); end points reproduce y and y_new
  Oscillator osc{1.0};
  const Vec<2> y0(1.0, 0.0);
  Vec<2> k1, mid;
  osc(0.0, y0, k1);
  Dopri5Workspace<2> ws;
  std::vector<double> errors;
  for (double h : {0.4, 0.2, 0.1}) {
    dopri5_step(osc, 0.0, y0, k1, h, ws);
    dopri5_prepare_dense(y0, k1, h, ws);
    Vec<2> start, end;
    ws.dense.eval(0.0, start);
    ws.dense.eval(1.0, end);
    EXPECT_EQ(start, y0);
    EXPECT_LT((end - ws.y_new).norm(), 1e-15);
    ws.dense.eval(0.5, mid);
    errors.push_back((mid - osc.exact(0.5 * h)).norm());
  }
  EXPECT_NEAR(observed_order(errors[0], errors[1]), 5.0, 0.3);
  EXPECT_NEAR(observed_order(errors[1], errors[2]), 5.0, 0.3);
}

TEST(Dopri5, DenseOutputAccurateOnFineGrid) {
  // Grid several times finer than the steps: every grid state within 20 tol of the exact solution
  const Oscillator osc{1.0};
  const double tol = 1e-10;
  double max_error = 0.0;
  long calls = 0;
  const auto r = integrate(osc, 0.0, Vec<2>(1.0, 0.0), 10.0, dp45_settings(tol), {}, 0.005,
                           [&](double t, const Vec<2>& y) {
                             max_error = std::max(max_error, (y - osc.exact(t)).norm());
                             ++calls;
                             return true;
                           });
  ASSERT_EQ(r.reason, StopReason::kEndTime);
  EXPECT_EQ(calls, 2001);
  EXPECT_LT(5 * r.steps, calls);
  EXPECT_LT(max_error, 20.0 * tol);
}

void expect_exact_grid(const IntegratorSettings& s) {
  // t0 = 0.3, dt = 0.1, t_end = 1.25: calls at 0.3 + k 0.1 (k = 0..9) exactly, then 1.25
  const Oscillator osc{1.0};
  std::vector<double> times;
  std::vector<Vec<2>> states;
  const auto r =
      integrate(osc, 0.3, osc.exact(0.3), 1.25, s, {}, 0.1, [&](double t, const Vec<2>& y) {
        times.push_back(t);
        states.push_back(y);
        return true;
      });
  ASSERT_EQ(r.reason, StopReason::kEndTime);
  ASSERT_EQ(times.size(), 11u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(times[k], 0.3 + k * 0.1) << "k = " << k;
  EXPECT_EQ(times.back(), 1.25);
  EXPECT_EQ(r.t, 1.25);
  EXPECT_EQ(states.back(), r.y);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_LT((states[k] - osc.exact(times[k])).norm(), 1e-8) << "t = " << times[k];
  }
}

TEST(Observer, CalledExactlyOnGridWithRk4) {
  // Step 0.03 does not divide the grid: steps are shortened to land on it
  expect_exact_grid(rk4_settings(0.003));
}

TEST(Observer, CalledExactlyOnGridWithDopri5) {
  expect_exact_grid(dp45_settings(1e-11));
}

TEST(Observer, WithoutGridOnlyStartAndEnd) {
  for (const IntegratorSettings& s : {rk4_settings(0.01), dp45_settings(1e-9)}) {
    std::vector<double> times;
    integrate(Oscillator{}, 0.0, Vec<2>(1.0, 0.0), 2.0, s, {}, 0.0, [&](double t, const Vec<2>&) {
      times.push_back(t);
      return true;
    });
    EXPECT_EQ(times, (std::vector<double>{0.0, 2.0}));
  }
}

TEST(Observer, ReturningFalseStopsTheRun) {
  for (const IntegratorSettings& s : {rk4_settings(0.01), dp45_settings(1e-9)}) {
    int calls = 0;
    const auto r = integrate(Oscillator{}, 0.0, Vec<2>(1.0, 0.0), 10.0, s, {}, 0.25,
                             [&](double t, const Vec<2>&) {
                               ++calls;
                               return t < 1.0;
                             });
    EXPECT_EQ(r.reason, StopReason::kObserverStop);
    EXPECT_EQ(r.t, 1.0);
    EXPECT_EQ(calls, 5);
    EXPECT_LT((r.y - Oscillator{}.exact(1.0)).norm(), 1e-7);
    EXPECT_THAT(r.message, HasSubstr("observer"));
  }
}

TEST(Observer, VoidObserverAccepted) {
  int calls = 0;
  const auto r = integrate(Oscillator{}, 0.0, Vec<2>(1.0, 0.0), 1.0, dp45_settings(1e-9), {}, 0.5,
                           [&](double, const Vec<2>&) { ++calls; });
  EXPECT_EQ(r.reason, StopReason::kEndTime);
  EXPECT_EQ(calls, 3);
}

TEST(Integrate, ZeroLengthInterval) {
  int calls = 0;
  const auto r = integrate(Oscillator{}, 1.0, Vec<2>(1.0, 0.0), 1.0, dp45_settings(1e-9), {}, 0.1,
                           [&](double, const Vec<2>&) { return ++calls > 0; });
  EXPECT_EQ(r.reason, StopReason::kEndTime);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(calls, 1);
}

// ---------------------------------------------------------------------------------------------
// Events

std::vector<Event<2>> ground_event() {
  return {Event<2>{"ground", [](double, const Vec<2>& y) { return y[0]; }, -1, true}};
}

void expect_ground_hit(const IntegratorSettings& s) {
  // x0 = 100 m: impact at sqrt(2 x0 / g), located to 1e-10 s with the interpolated state
  const double x0 = 100.0;
  const double t_hit = std::sqrt(2.0 * x0 / kG);
  std::vector<double> times;
  const auto r = integrate(FreeFall{}, 0.0, Vec<2>(x0, 0.0), 10.0, s, ground_event(), 1.0,
                           [&](double t, const Vec<2>&) {
                             times.push_back(t);
                             return true;
                           });
  ASSERT_EQ(r.reason, StopReason::kTerminalEvent);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].name, "ground");
  EXPECT_EQ(r.events[0].index, 0);
  EXPECT_NEAR(r.events[0].t, t_hit, 1e-10);
  EXPECT_EQ(r.t, r.events[0].t);
  EXPECT_EQ(r.y, r.events[0].y);
  EXPECT_NEAR(r.y[0], 0.0, 1e-9);
  EXPECT_LE(r.y[0], 0.0);  // the reported state has crossed
  EXPECT_NEAR(r.y[1], -kG * t_hit, 1e-9);
  EXPECT_THAT(r.message, HasSubstr("ground"));
  // Observer: t0, grid 1..4 s, then the hit as the final call
  EXPECT_EQ(times, (std::vector<double>{0.0, 1.0, 2.0, 3.0, 4.0, r.t}));
}

TEST(Events, FallingBodyHitsGroundWithRk4) {
  expect_ground_hit(rk4_settings(0.01));
}
TEST(Events, FallingBodyHitsGroundWithRk4LargeStep) {
  expect_ground_hit(rk4_settings(0.7));
}
TEST(Events, FallingBodyHitsGroundWithDopri5) {
  expect_ground_hit(dp45_settings(1e-9));
}

TEST(Events, RestartFromTerminalEventDoesNotRefire) {
  const auto first =
      integrate(FreeFall{}, 0.0, Vec<2>(100.0, 0.0), 10.0, dp45_settings(1e-9), ground_event());
  ASSERT_EQ(first.reason, StopReason::kTerminalEvent);
  // Rising back through zero would be a new crossing; continuing the fall is not
  const auto second =
      integrate(FreeFall{}, first.t, first.y, first.t + 1.0, dp45_settings(1e-9), ground_event());
  EXPECT_EQ(second.reason, StopReason::kEndTime);
  EXPECT_TRUE(second.events.empty());
}

TEST(Events, DirectionFiltering) {
  // x = cos t: falling zero at pi/2, rising zero at 3 pi/2
  for (const IntegratorSettings& s : {rk4_settings(0.001), dp45_settings(1e-12)}) {
    const double tol = s.method == Method::kRk4 ? 1e-10 : 1e-10;
    auto run = [&](int direction) {
      std::vector<Event<2>> ev{
          {"zero", [](double, const Vec<2>& y) { return y[0]; }, direction, true}};
      return integrate(Oscillator{}, 0.0, Vec<2>(1.0, 0.0), 10.0, s, ev);
    };
    const auto rising = run(+1);
    ASSERT_EQ(rising.reason, StopReason::kTerminalEvent);
    EXPECT_NEAR(rising.t, 1.5 * kPi, tol);
    EXPECT_GT(rising.y[1], 0.0);
    const auto falling = run(-1);
    ASSERT_EQ(falling.reason, StopReason::kTerminalEvent);
    EXPECT_NEAR(falling.t, 0.5 * kPi, tol);
    EXPECT_LT(falling.y[1], 0.0);
    const auto both = run(0);
    EXPECT_NEAR(both.t, 0.5 * kPi, tol);
  }
}

TEST(Events, NonTerminalEventsRecordedAndRunContinues) {
  // Zeros of cos t in [0, 10]: pi/2, 3pi/2, 5pi/2; observer sees each hit in time order
  for (const IntegratorSettings& s : {rk4_settings(0.01), dp45_settings(1e-12)}) {
    const double tol = s.method == Method::kRk4 ? 1e-8 : 1e-10;
    std::vector<Event<2>> ev{{"zero", [](double, const Vec<2>& y) { return y[0]; }, 0, false}};
    std::vector<double> times;
    const auto r = integrate(Oscillator{}, 0.0, Vec<2>(1.0, 0.0), 10.0, s, ev, 0.0,
                             [&](double t, const Vec<2>&) {
                               times.push_back(t);
                               return true;
                             });
    ASSERT_EQ(r.reason, StopReason::kEndTime);
    EXPECT_EQ(r.t, 10.0);
    ASSERT_EQ(r.events.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r.events[k].t, (0.5 + k) * kPi, tol);
      EXPECT_NEAR(r.events[k].y[0], 0.0, tol);
    }
    ASSERT_EQ(times.size(), 5u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(times[k + 1], r.events[k].t);
    EXPECT_EQ(times.back(), 10.0);
  }
}

TEST(Events, SeveralInOneStepEarliestFirst) {
  // One RK4 step of 1 s crosses four events; kept: 0.1 (non-terminal), 0.2 (terminal)
  auto at = [](const char* name, double t_event, bool terminal) {
    return Event<1>{name, [t_event](double t, const Vec<1>&) { return t - t_event; }, 0, terminal};
  };
  const std::vector<Event<1>> ev{at("late_terminal", 0.3, true), at("mid", 0.25, false),
                                 at("terminal", 0.2, true), at("early", 0.1, false)};
  std::vector<double> times;
  const auto r = integrate(Decay{}, 0.0, Vec<1>(1.0), 5.0, rk4_settings(1.0), ev, 0.0,
                           [&](double t, const Vec<1>&) {
                             times.push_back(t);
                             return true;
                           });
  ASSERT_EQ(r.reason, StopReason::kTerminalEvent);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].name, "early");
  EXPECT_EQ(r.events[0].index, 3);
  EXPECT_NEAR(r.events[0].t, 0.1, 1e-12);
  EXPECT_EQ(r.events[1].name, "terminal");
  EXPECT_NEAR(r.events[1].t, 0.2, 1e-12);
  EXPECT_EQ(r.t, r.events[1].t);
  EXPECT_EQ(r.steps, 1);
  EXPECT_EQ(times.size(), 3u);
}

TEST(Events, ZeroAtStartIsNotACrossing) {
  std::vector<Event<2>> ev{{"x", [](double, const Vec<2>& y) { return y[0]; }, 0, true}};
  const auto r =
      integrate(Oscillator{}, 0.5 * kPi, Vec<2>(0.0, -1.0), 3.0, dp45_settings(1e-9), ev);
  EXPECT_EQ(r.reason, StopReason::kEndTime);
  EXPECT_TRUE(r.events.empty());
}

TEST(Events, BrentFindsRootToTolerance) {
  int evaluations = 0;
  auto g = [&](double t) {
    ++evaluations;
    return std::cos(t) - t;
  };
  const double root = 0.7390851332151607;
  const double t = find_root_brent(g, 0.0, 1.0, g(0.0), g(1.0), 1e-13);
  EXPECT_NEAR(t, root, 2e-13);
  EXPECT_LE(g(t), 0.0);  // on the side of the bracket's right end
  EXPECT_LT(evaluations, 15);
}

// ---------------------------------------------------------------------------------------------
// Stop reasons

struct NanAfter {
  double t_bad;
  int component;
  void operator()(double t, const Vec<4>& y, Vec<4>& dydt) const {
    dydt = -y;
    if (t > t_bad) dydt[component] = std::numeric_limits<double>::quiet_NaN();
  }
};

TEST(StopReasons, NonFiniteDerivativeNamesTimeAndComponent) {
  for (const IntegratorSettings& s : {rk4_settings(0.01), dp45_settings(1e-9)}) {
    const auto r = integrate(NanAfter{0.5, 3}, 0.0, Vec<4>(Vec<4>::Ones()), 2.0, s);
    ASSERT_EQ(r.reason, StopReason::kNonFinite);
    EXPECT_EQ(r.nonfinite_component, 3);
    EXPECT_THAT(r.message, HasSubstr("derivative component 3"));
    EXPECT_THAT(r.message, HasSubstr("at t = 0.5"));
    EXPECT_TRUE(r.y.allFinite());
    EXPECT_LE(r.t, 0.5);
    EXPECT_GT(r.t, 0.3);
  }
}

TEST(StopReasons, NonFiniteInitialState) {
  Vec<4> y0 = Vec<4>::Ones();
  y0[2] = std::numeric_limits<double>::infinity();
  const auto r = integrate(NanAfter{1.0, 0}, 0.0, y0, 1.0, dp45_settings(1e-9));
  EXPECT_EQ(r.reason, StopReason::kNonFinite);
  EXPECT_EQ(r.nonfinite_component, 2);
  EXPECT_THAT(r.message, HasSubstr("initial state component 2"));
}

TEST(StopReasons, NonFiniteStateFromOverflow) {
  // y' = y^2 from 1e200: the state overflows to inf in one RK4 step
  auto blowup = [](double, const Vec<1>& y, Vec<1>& dydt) { dydt[0] = y[0] * y[0] * 1e-200; };
  const auto r = integrate(blowup, 0.0, Vec<1>(1e200), 1.0, rk4_settings(0.5));
  EXPECT_EQ(r.reason, StopReason::kNonFinite);
  EXPECT_EQ(r.nonfinite_component, 0);
  EXPECT_EQ(r.t, 0.0);
}

TEST(StopReasons, NaNEventFunctionStops) {
  // An event that returns NaN could never fire: the run stops and names it
  std::vector<Event<2>> ev{
      {"sqrt_of_x", [](double, const Vec<2>& y) { return std::sqrt(y[0]); }, 0, true}};
  const auto r = integrate(Oscillator{}, 0.0, Vec<2>(1.0, 0.0), 3.0, dp45_settings(1e-9), ev);
  EXPECT_EQ(r.reason, StopReason::kNonFinite);
  EXPECT_THAT(r.message, HasSubstr("event 'sqrt_of_x'"));
  EXPECT_GT(r.t, 0.5 * kPi);
  EXPECT_LT(r.y[0], 0.0);
}

TEST(StopReasons, MaxSteps) {
  IntegratorSettings rk4 = rk4_settings(0.01);
  rk4.max_steps = 10;
  const auto a = integrate(Oscillator{}, 0.0, Vec<2>(1.0, 0.0), 1.0, rk4);
  EXPECT_EQ(a.reason, StopReason::kMaxSteps);
  EXPECT_EQ(a.steps, 10);
  EXPECT_NEAR(a.t, 0.1, 1e-15);
  EXPECT_THAT(a.message, HasSubstr("max_steps = 10"));

  IntegratorSettings dp = dp45_settings(1e-12);
  dp.max_steps = 10;
  const auto b = integrate(VanDerPol{}, 0.0, Vec<2>(2.0, 0.0), 20.0, dp);
  EXPECT_EQ(b.reason, StopReason::kMaxSteps);
  EXPECT_EQ(b.steps + b.rejected_steps, 10);
  EXPECT_LT(b.t, 20.0);
}

TEST(StopReasons, StepTooSmallNearBlowUp) {
  // y' = y^2, y(0) = 1 blows up at t = 1: the controller shrinks the step below min_step_s
  auto blowup = [](double, const Vec<1>& y, Vec<1>& dydt) { dydt[0] = y[0] * y[0]; };
  IntegratorSettings s = dp45_settings(1e-8);
  s.min_step_s = 1e-6;
  const auto r = integrate(blowup, 0.0, Vec<1>(1.0), 2.0, s);
  EXPECT_EQ(r.reason, StopReason::kStepTooSmall);
  EXPECT_LT(r.t, 1.0);
  EXPECT_GT(r.t, 0.999);
  EXPECT_NEAR(r.y[0], 1.0 / (1.0 - r.t), 1e-3 * r.y[0]);
  EXPECT_THAT(r.message, HasSubstr("min_step_s"));
}

struct RhsFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

TEST(StopReasons, RhsExceptionPropagatesUnchanged) {
  auto failing = [](double t, const Vec<1>& y, Vec<1>& dydt) {
    if (t > 0.25) throw RhsFailure("riser model failed");
    dydt = y;
  };
  for (const IntegratorSettings& s : {rk4_settings(0.01), dp45_settings(1e-9)}) {
    try {
      integrate(failing, 0.0, Vec<1>(1.0), 1.0, s);
      FAIL() << "no exception";
    } catch (const RhsFailure& e) {
      EXPECT_STREQ(e.what(), "riser model failed");
    }
  }
}

TEST(StopReasons, InvalidSettingsThrow) {
  const Vec<2> y0(1.0, 0.0);
  auto expect_invalid = [&](IntegratorSettings s, double t_end, const std::string& word) {
    try {
      integrate(Oscillator{}, 0.0, y0, t_end, s);
      FAIL() << "accepted " << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(word));
    }
  };
  expect_invalid(rk4_settings(0.0), 1.0, "step_s");
  expect_invalid(dp45_settings(1e-9), -1.0, "t_end");
  IntegratorSettings s = dp45_settings(1e-9);
  s.rel_tol = s.abs_tol = 0.0;
  expect_invalid(s, 1.0, "rel_tol");
  s = dp45_settings(1e-9);
  s.max_step_s = 0.0;
  expect_invalid(s, 1.0, "max_step_s");
  std::vector<Event<2>> ev{{"bad", nullptr, 0, true}};
  EXPECT_THROW(integrate(Oscillator{}, 0.0, y0, 1.0, dp45_settings(1e-9), ev),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Determinism

TEST(Determinism, TwoRunsIdenticalBitForBit) {
  auto run = [](const IntegratorSettings& s, std::vector<double>& trace) {
    std::vector<Event<4>> ev{
        {"crossing", [](double, const Vec<4>& y) { return y[1]; }, 0, false},
        {"past_apoapsis", [](double, const Vec<4>& y) { return y[0] + 1.4; }, +1, true}};
    return integrate(Kepler{}, 0.0, Kepler::periapsis(0.5), 20.0, s, ev, 0.05,
                     [&](double t, const Vec<4>& y) {
                       trace.push_back(t);
                       trace.insert(trace.end(), y.data(), y.data() + 4);
                       return true;
                     });
  };
  for (const IntegratorSettings& s : {rk4_settings(0.001), dp45_settings(1e-10)}) {
    std::vector<double> trace_a, trace_b;
    const auto a = run(s, trace_a);
    const auto b = run(s, trace_b);
    ASSERT_EQ(trace_a.size(), trace_b.size());
    EXPECT_EQ(std::memcmp(trace_a.data(), trace_b.data(), trace_a.size() * sizeof(double)), 0);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.rhs_evaluations, b.rhs_evaluations);
    EXPECT_EQ(std::memcmp(&a.t, &b.t, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a.y.data(), b.y.data(), 4 * sizeof(double)), 0);
    ASSERT_EQ(a.events.size(), b.events.size());
    EXPECT_GE(a.events.size(), 2u);
  }
}

}  // namespace
}  // namespace prps::sim
