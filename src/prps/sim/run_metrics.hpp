#pragma once
// What a run reports beyond the state: the model columns of the time history (f_inf, aero loads,
// angles of attack, parachute mass properties, air), the stage events of the opening sequence,
// and the summary metrics (peaks, swings, touchdown) accumulated over the steps and output rows.
#include <array>
#include <vector>

#include "prps/sim/events.hpp"
#include "prps/sim/time_history.hpp"
#include "prps/system/prps_model.hpp"

namespace prps::sim {

struct RunSettings;

/// Model columns appended to every history (SI units).
void append_model_columns(std::vector<Column>& columns);

/// Writes the model columns of one row from a state evaluated into `ws`; returns the count.
std::size_t fill_model_columns(const system::PrpsModel& model, const system::YVec& y,
                               const system::Workspace& ws, double* out);

/// Events of the opening sequence and the run end: line stretch (L reaching L0 while paying out),
/// end of reefed inflation, reef cut, full open (from the Eq. 33 schedule) and separation.
std::vector<Event<system::kNy>> model_events(const system::PrpsModel& model, const RunSettings& run,
                                             const system::YVec& y0);

/// Peaks and extremes over every accepted step and output row (MODEL.md and issue 3 item 4).
struct RunMetrics {
  double peak_riser_tension_N = 0.0;
  double t_peak_riser_tension_s = 0.0;
  double peak_parachute_aero_force_N = 0.0;  // opening shock
  double t_peak_parachute_aero_force_s = 0.0;
  double peak_payload_acceleration_g = 0.0;  // |a_O1| / g
  double t_peak_payload_acceleration_s = 0.0;
  double peak_payload_load_factor_g = 0.0;  // |a_O1 - g_N| / g (what an accelerometer reads)
  double t_peak_payload_load_factor_s = 0.0;
  double max_payload_swing_rad = 0.0;            // angle of X_B1 from the vertical X_N
  double max_parachute_swing_rad = 0.0;          // angle of X_B3 from the vertical X_N
  double max_cg_distance_rate_m_per_s = 0.0;     // max |Lcm_dot| (neglected in the kinematics)
  std::array<long, 2> alpha_limited_rows{0, 0};  // payload, parachute: rows above the alpha limit
  long rows = 0;
  Vec3 final_velocity_N = Vec3::Zero();  // payload CG at the last row (touchdown if ground)
  Vec3 final_position_N = Vec3::Zero();
  double final_east_m = 0.0, final_north_m = 0.0;  // landing point from the launch point
};

/// Updates the peaks and extremes with one evaluated state (every accepted integrator step and
/// every output row, so that the peaks do not depend on the output interval).
void accumulate_peaks(const system::PrpsModel& model, double t, const system::Workspace& ws,
                      RunMetrics& m);

/// Updates the metrics with one output row whose state was evaluated into `ws`: the peaks, the
/// row counts and the final state.
void accumulate_metrics(const system::PrpsModel& model, double t, const system::YVec& y,
                        const system::Workspace& ws, RunMetrics& m);

}  // namespace prps::sim
