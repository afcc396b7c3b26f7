#pragma once
// One PRPS simulation: integrate the equations of motion from an initial state, stop at the end
// time, the ground or a failure, and record the time history at the output interval.
#include <optional>
#include <string>
#include <vector>

#include "prps/sim/integrator.hpp"
#include "prps/sim/run_metrics.hpp"
#include "prps/sim/time_history.hpp"
#include "prps/system/prps_model.hpp"

namespace prps::sim {

/// Which equations of motion a run integrates: the matrix-form Kane model (Eq. 3, the default) or
/// the independent Newton-Euler cross-check (newton_euler/).
enum class Formulation { kKane, kNewtonEuler };
const char* to_string(Formulation formulation);

/// Run control and outputs.
struct RunSettings {
  double end_time_s = 0.0;
  double output_interval_s = 0.01;
  bool stop_at_ground = true;  // terminal event when the payload CG altitude x0 reaches 0
  Formulation formulation = Formulation::kKane;
  /// Terminal event "separation" at this time (end-to-end case: payload release), if set.
  std::optional<double> separation_time_s = std::nullopt;
  /// Store the output rows in RunResult::history; off, the rows still feed the metrics (Monte
  /// Carlo campaigns keep only the summary and skip the cost of the columns).
  bool record_history = true;
  /// Stop with kWallTimeBudget once the run has used this much wall-clock time (checked at the
  /// output times); unset: no limit. A safeguard for campaigns, not a deterministic stop.
  std::optional<double> wall_time_limit_s = std::nullopt;
};

/// How a run ended. `completed` and `ground` are successes.
enum class RunStatus { kCompleted, kGround, kDiverged, kSingularity, kStepBudget, kWallTimeBudget };
const char* to_string(RunStatus status);

struct RunEvent {
  std::string name;
  double t_s = 0.0;
};

struct RunResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  double t_final_s = 0.0;
  system::QVec q_final = system::QVec::Zero();
  system::UVec u_final = system::UVec::Zero();
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  double wall_time_s = 0.0;
  std::vector<RunEvent> events;
  RunMetrics metrics;
  TimeHistory history;
};

/// The columns every run records (SI units; io converts angles to degrees).
std::vector<Column> history_columns();

/// Simulates `model` from (q0, u0) at t = 0. Never throws for a diverging or singular run: the
/// status says what happened and the history keeps what was computed up to then.
RunResult simulate(const system::PrpsModel& model, const system::QVec& q0, const system::UVec& u0,
                   const IntegratorSettings& integrator, const RunSettings& run);

}  // namespace prps::sim
