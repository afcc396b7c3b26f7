#include "prps/sim/simulation.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "prps/newton_euler/newton_euler.hpp"

namespace prps::sim {

namespace {

// Terminal events at the singularity bands of the Euler angles (see simulate): the payload's
// Y-Z-X attitude at psi_pay = +-90 deg (Eq. 4) and the parachute's Y-X-Z joint at phi_par = +-90
// deg (Eq. 6, where Gamma_3 of Eq. 10 loses rank and the mass matrix becomes singular).
constexpr std::string_view kSingularityEvent = "payload_attitude_singularity";
constexpr std::string_view kParachuteSingularityEvent = "parachute_joint_singularity";
constexpr double kSingularityCos = 1e-3;  // |cos| below this: within 0.057 deg of 90 deg

// The inflation stage at time t, for failure messages ("fully open" without a schedule).
std::string stage_at(const system::PrpsModel& model, double t) {
  if (!model.inflation()) return "fully open";
  return models::to_string(model.inflation()->evaluate(t).stage);
}

}  // namespace

using system::kNb;
using system::kNq;
using system::kNu;
using system::kNy;
using system::YVec;

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kGround:
      return "ground";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kSingularity:
      return "singularity";
    case RunStatus::kStepBudget:
      return "step_budget";
    case RunStatus::kWallTimeBudget:
      return "wall_time_budget";
  }
  return "unknown";
}

const char* to_string(Formulation formulation) {
  switch (formulation) {
    case Formulation::kKane:
      return "kane";
    case Formulation::kNewtonEuler:
      return "newton_euler";
  }
  return "unknown";
}

std::vector<Column> history_columns() {
  std::vector<Column> c;
  c.push_back({"t", "s"});
  for (int i = 0; i < kNq; ++i)
    c.push_back({std::string(system::kQNames[i]), std::string(system::kQUnits[i])});
  for (int i = 0; i < kNu; ++i)
    c.push_back({std::string(system::kUNames[i]), std::string(system::kUUnits[i])});
  // Positions in N of the CGs O1, O2, O3 and the joints J1, J2 (Eq. 15).
  for (const char* point : {"O1", "O2", "O3", "J1", "J2"}) {
    for (const char* axis : {"x", "y", "z"})
      c.push_back({fmt::format("r_N{}_N_{}", point, axis), "m"});
  }
  c.push_back({"riser_length", "m"});
  c.push_back({"riser_tension", "N"});
  c.push_back({"pitch_pay", "rad"});
  c.push_back({"yaw_pay", "rad"});
  c.push_back({"pitch_par", "rad"});
  c.push_back({"yaw_par", "rad"});
  c.push_back({"energy_kinetic", "J"});
  c.push_back({"energy_potential", "J"});
  append_model_columns(c);
  return c;
}

namespace {

// One history row from a state whose equations of motion were just evaluated into ws, with its
// energy as the formulation computes it.
void fill_row(const system::PrpsModel& model, double t, const YVec& y, const system::Workspace& ws,
              const system::Energy& e, std::vector<double>& row) {
  std::size_t i = 0;
  row[i++] = t;
  for (int k = 0; k < kNy; ++k) row[i++] = y[k];
  const std::array<Vec3, 5> points{ws.kin[system::kPayload].cg.r_N, ws.kin[system::kRiser].cg.r_N,
                                   ws.kin[system::kParachute].cg.r_N,
                                   ws.kin[system::kRiser].origin.r_N,
                                   ws.kin[system::kParachute].origin.r_N};
  for (const Vec3& p : points) {
    for (int a = 0; a < 3; ++a) row[i++] = p[a];
  }
  row[i++] = y[system::kLRiser];
  row[i++] = ws.riser_tension_N;
  const auto pay = system::inertial_pitch_yaw(ws.kin[system::kPayload].C_N_B);
  const auto par = system::inertial_pitch_yaw(ws.kin[system::kParachute].C_N_B);
  row[i++] = pay.pitch_rad;
  row[i++] = pay.yaw_rad;
  row[i++] = par.pitch_rad;
  row[i++] = par.yaw_rad;
  row[i++] = e.kinetic_J;
  row[i++] = e.gravity_J + e.strain_J;
  fill_model_columns(model, y, ws, row.data() + i);
}

// The equations of motion of a run, one type per formulation so the run loop is compiled for each
// without a runtime switch in the right side: rhs for the integrator stages, output for a row.
struct KaneEom {
  system::Workspace ws;
  void rhs(const system::PrpsModel& m, double t, const YVec& y, YVec& dydt) {
    system::derivatives(m, t, y, dydt, ws);
  }
  const system::Workspace& output(const system::PrpsModel& m, double t, const YVec& y) {
    system::evaluate(m, t, y.head<kNq>(), y.tail<kNu>(), ws);
    return ws;
  }
  system::Energy energy(const system::PrpsModel& m, const YVec& y) const {
    return system::energy(m, y.tail<kNu>(), ws);
  }
  const system::Workspace& last() const { return ws; }
};

struct NewtonEulerEom {
  newton_euler::Workspace ws;
  void rhs(const system::PrpsModel& m, double t, const YVec& y, YVec& dydt) {
    newton_euler::derivatives(m, t, y, dydt, ws);
  }
  const system::Workspace& output(const system::PrpsModel& m, double t, const YVec& y) {
    newton_euler::evaluate(m, t, y.head<kNq>(), y.tail<kNu>(), ws);
    return ws.prep;
  }
  // The potential parts from the shared workspace, the kinetic energy from the body velocities
  // (this path assembles no Kane mass matrix).
  system::Energy energy(const system::PrpsModel& m, const YVec& y) const {
    system::Energy e = system::energy(m, y.tail<kNu>(), ws.prep);
    e.kinetic_J = newton_euler::kinetic_energy_J(ws.prep);
    return e;
  }
  const system::Workspace& last() const { return ws.prep; }
};

template <class Eom>
RunResult simulate_with(const system::PrpsModel& model, const system::QVec& q0,
                        const system::UVec& u0, const IntegratorSettings& integrator,
                        const RunSettings& run) {
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  result.history = TimeHistory(history_columns());
  const std::size_t expected_rows =
      static_cast<std::size_t>(std::min(run.end_time_s / run.output_interval_s, 1e6)) + 2;
  if (run.record_history) result.history.reserve_rows(expected_rows);

  Eom stages;   // integrator stages
  Eom outputs;  // output rows: evaluated separately so stage values never leak in
  auto rhs = [&model, &stages](double t, const YVec& y, YVec& dydt) {
    stages.rhs(model, t, y, dydt);
  };
  std::vector<double> row(result.history.columns().size());
  // The last output row's state, for a run that ends in an exception (with or without history).
  double last_output_t = 0.0;
  YVec last_output_y = YVec::Zero();
  bool wall_time_exceeded = false;
  auto observer = [&](double t, const YVec& y) {
    const system::Workspace& ws_output = outputs.output(model, t, y);
    if (run.record_history) {
      fill_row(model, t, y, ws_output, outputs.energy(model, y), row);
      result.history.append(row.data());
    }
    accumulate_metrics(model, t, y, ws_output, result.metrics);
    last_output_t = t;
    last_output_y = y;
    if (run.wall_time_limit_s &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            *run.wall_time_limit_s) {
      wall_time_exceeded = true;
      return false;
    }
    return true;
  };
  YVec y0;
  y0 << q0, u0;
  std::vector<Event<kNy>> events = model_events(model, run, y0);
  if (run.stop_at_ground) {
    events.push_back({"ground", [](double, const YVec& y) { return y[system::kX0]; }, -1, true});
  }
  // The payload's Y-Z-X Euler angles are singular at psi_pay = +-90 deg (Eq. 4): an adaptive step
  // can jump over any pointwise check, but not over a located sign change of |cos psi| - eps.
  events.push_back({std::string(kSingularityEvent),
                    [](double, const YVec& y) {
                      return std::abs(std::cos(y[system::kPsiPay])) - kSingularityCos;
                    },
                    -1, true});
  events.push_back({std::string(kParachuteSingularityEvent),
                    [](double, const YVec& y) {
                      return std::abs(std::cos(y[system::kPhiPar])) - kSingularityCos;
                    },
                    -1, true});

  auto keep_last_output = [&] {
    if (result.metrics.rows == 0) return;
    result.t_final_s = last_output_t;
    result.q_final = last_output_y.head<kNq>();
    result.u_final = last_output_y.tail<kNu>();
  };
  try {
    // Peaks at every accepted step, from the stage evaluation the integrator made there.
    auto on_step = [&](double t, const YVec&) {
      accumulate_peaks(model, t, stages.last(), result.metrics);
    };
    const IntegrationResult<kNy> r = integrate(rhs, 0.0, y0, run.end_time_s, integrator, events,
                                               run.output_interval_s, observer, on_step);
    result.t_final_s = r.t;
    result.q_final = r.y.head<kNq>();
    result.u_final = r.y.tail<kNu>();
    result.steps = r.steps;
    result.rejected_steps = r.rejected_steps;
    result.rhs_evaluations = r.rhs_evaluations;
    for (const auto& hit : r.events) result.events.push_back({hit.name, hit.t});
    result.message = r.message;
    switch (r.reason) {
      case StopReason::kEndTime:
        result.status = RunStatus::kCompleted;
        break;
      case StopReason::kObserverStop:
        result.status = wall_time_exceeded ? RunStatus::kWallTimeBudget : RunStatus::kCompleted;
        if (wall_time_exceeded) {
          result.message = fmt::format("wall-clock budget of {} s used up at t = {:.6f} s",
                                       *run.wall_time_limit_s, r.t);
        }
        break;
      case StopReason::kTerminalEvent:
        if (!r.events.empty() && r.events.back().name == kSingularityEvent) {
          result.status = RunStatus::kSingularity;
          result.message = fmt::format(
              "payload attitude singularity at t = {:.6f} s: psi_pay = {:.3f} deg reached the "
              "band |cos psi_pay| < {} around +-90 deg where the Y-Z-X Euler angles (Eq. 4) fail",
              r.t, r.y[system::kPsiPay] * kRadToDeg, kSingularityCos);
        } else if (!r.events.empty() && r.events.back().name == kParachuteSingularityEvent) {
          result.status = RunStatus::kSingularity;
          result.message = fmt::format(
              "parachute joint singularity at t = {:.6f} s: phi_par = {:.3f} deg reached the band "
              "|cos phi_par| < {} around +-90 deg where the Y-X-Z joint angles (Eq. 6) fail",
              r.t, r.y[system::kPhiPar] * kRadToDeg, kSingularityCos);
        } else if (!r.events.empty() && r.events.back().name == "separation") {
          result.status = RunStatus::kCompleted;
          result.message = fmt::format("separation at t = {:.6f} s", r.t);
        } else {
          result.status = RunStatus::kGround;
          result.message =
              fmt::format("ground contact (payload CG altitude x0 = 0) at t = {:.6f} s", r.t);
        }
        break;
      case StopReason::kMaxSteps:
        result.status = RunStatus::kStepBudget;
        break;
      case StopReason::kStepTooSmall:
      case StopReason::kNonFinite:
        result.status = RunStatus::kDiverged;
        break;
    }
  } catch (const system::DynamicsError& e) {
    // Keep what was computed: the history holds every output time reached before the failure.
    result.status = RunStatus::kSingularity;
    result.message = e.what();
    keep_last_output();
  } catch (const std::domain_error& e) {
    // A force or mass model met a state outside its domain (e.g. a canopy wider than its lines
    // are long): the run has left what the model can represent.
    result.status = RunStatus::kDiverged;
    result.message =
        fmt::format("a model left its domain after t = {:.6f} s: {}", last_output_t, e.what());
    keep_last_output();
  }
  // Every failure names its time and quantity above; add the stage of the descent it happened in.
  if (result.status != RunStatus::kCompleted && result.status != RunStatus::kGround) {
    result.message += fmt::format(" [stage: {}]", stage_at(model, result.t_final_s));
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

RunResult simulate(const system::PrpsModel& model, const system::QVec& q0, const system::UVec& u0,
                   const IntegratorSettings& integrator, const RunSettings& run) {
  if (run.formulation == Formulation::kNewtonEuler) {
    return simulate_with<NewtonEulerEom>(model, q0, u0, integrator, run);
  }
  return simulate_with<KaneEom>(model, q0, u0, integrator, run);
}

}  // namespace prps::sim
