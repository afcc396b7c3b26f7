#pragma once
// What a run reports beyond the state: the events of each canopy's opening sequence and the
// summary metrics (peaks, swings, touchdown), per canopy and for the system, accumulated over the
// steps and output rows.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "prps/sim/events.hpp"
#include "prps/sim/history_columns.hpp"
#include "prps/system/prps_model.hpp"

namespace prps::sim {

struct RunSettings;

/// Peaks and extremes of one canopy and its riser.
struct CanopyMetrics {
  std::string name;
  double peak_riser_tension_N = 0.0;
  double t_peak_riser_tension_s = 0.0;
  double peak_aero_force_N = 0.0;  // opening shock
  double t_peak_aero_force_s = 0.0;
  double max_swing_rad = 0.0;                 // angle of X_B3 from the vertical X_N
  double max_cg_distance_rate_m_per_s = 0.0;  // max |Lcm_dot| (neglected in the kinematics)
  long alpha_limited_rows = 0;                // rows above the alpha limit
  /// Free-stream dynamic pressure at the payload CG at this canopy's line stretch, and the
  /// opening-load factor C_k = peak riser tension / (q_ls C_A(0) S), its full-open drag area
  /// (CLUSTERS.md 5); NaN when the run has no line stretch of the canopy or it has no aero.
  double line_stretch_dynamic_pressure_Pa = std::numeric_limits<double>::quiet_NaN();
  double opening_load_factor = std::numeric_limits<double>::quiet_NaN();
};

/// Peaks and extremes over every accepted step and output row (MODEL.md and issue 3 item 4). The
/// system-level riser and canopy values are the largest over the canopies (for one canopy, its
/// own).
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
  std::array<long, 2> alpha_limited_rows{0, 0};  // payload, canopies: rows above the alpha limit
  double peak_confluence_tension_N = 0.0;        // confluence form
  double t_peak_confluence_tension_s = 0.0;
  /// Peak of the canopies' summed riser tension, and the cluster load factor at the peaks,
  /// k_N = N max_i(peak T_i) / peak(sum_i T_i): what one canopy must carry over an even share of
  /// the system's opening load (1 for one canopy; set by finish_metrics).
  double peak_total_riser_tension_N = 0.0;
  double t_peak_total_riser_tension_s = 0.0;
  double peak_cluster_load_factor = 1.0;
  /// The same from the canopies' aerodynamic forces (the inflation loads, without the snatch
  /// of a riser at line stretch, which in a staggered opening makes the tension factor ~N).
  double peak_total_aero_force_N = 0.0;
  double t_peak_total_aero_force_s = 0.0;
  double peak_cluster_aero_load_factor = 1.0;
  std::vector<CanopyMetrics> canopies;
  long rows = 0;
  Vec3 final_velocity_N = Vec3::Zero();  // payload CG at the last row (touchdown if ground)
  Vec3 final_position_N = Vec3::Zero();
  /// Rate of descent at the last row at standard sea level (rate_of_descent_sl) [m/s].
  double final_rate_of_descent_sl_m_per_s = 0.0;
  double final_east_m = 0.0, final_north_m = 0.0;  // landing point from the launch point
};

namespace detail {

inline void peak(double t, double value, double& best, double& t_best) {
  if (value > best) {
    best = value;
    t_best = t;
  }
}

}  // namespace detail

/// Updates the peaks and extremes with one evaluated state (every accepted integrator step and
/// every output row, so that the peaks do not depend on the output interval).
template <class L>
void accumulate_peaks(const system::PrpsModel& model, double t, const system::WorkspaceOf<L>& ws,
                      RunMetrics& m) {
  using detail::peak;
  const double g = model.params().environment.gravity_m_per_s2;
  if (m.canopies.size() != static_cast<std::size_t>(L::kCanopies)) {
    m.canopies.resize(L::kCanopies);
    for (int i = 0; i < L::kCanopies; ++i) m.canopies[i].name = model.leg(i).name;
  }
  double total_tension = 0.0, total_aero = 0.0;
  for (int i = 0; i < L::kCanopies; ++i) {
    CanopyMetrics& c = m.canopies[i];
    const system::CanopyInputs& in = ws.inputs.canopies[i];
    const double tension = ws.riser_tension_N[i], aero = in.aero_force_N.norm();
    total_tension += tension;
    total_aero += aero;
    const double swing = swing_angle(ws.kin[L::canopy_body(i)].C_N_B);
    peak(t, tension, c.peak_riser_tension_N, c.t_peak_riser_tension_s);
    peak(t, aero, c.peak_aero_force_N, c.t_peak_aero_force_s);
    c.max_swing_rad = std::max(c.max_swing_rad, swing);
    c.max_cg_distance_rate_m_per_s =
        std::max(c.max_cg_distance_rate_m_per_s, std::abs(in.cg_distance_rate_m_per_s));
    peak(t, tension, m.peak_riser_tension_N, m.t_peak_riser_tension_s);
    peak(t, aero, m.peak_parachute_aero_force_N, m.t_peak_parachute_aero_force_s);
    m.max_parachute_swing_rad = std::max(m.max_parachute_swing_rad, swing);
    m.max_cg_distance_rate_m_per_s =
        std::max(m.max_cg_distance_rate_m_per_s, c.max_cg_distance_rate_m_per_s);
  }
  peak(t, total_tension, m.peak_total_riser_tension_N, m.t_peak_total_riser_tension_s);
  peak(t, total_aero, m.peak_total_aero_force_N, m.t_peak_total_aero_force_s);
  if constexpr (L::kConfluence) {
    peak(t, ws.confluence_tension_N, m.peak_confluence_tension_N, m.t_peak_confluence_tension_s);
  }
  if (g > 0.0) {
    const Vec3 a_O1_N = ws.udot.template segment<3>(L::kTranslation);
    peak(t, a_O1_N.norm() / g, m.peak_payload_acceleration_g, m.t_peak_payload_acceleration_s);
    peak(t, (a_O1_N + Vec3(g, 0, 0)).norm() / g, m.peak_payload_load_factor_g,
         m.t_peak_payload_load_factor_s);
  }
  m.max_payload_swing_rad =
      std::max(m.max_payload_swing_rad, swing_angle(ws.kin[L::kPayloadBody].C_N_B));
}

/// Updates the metrics with one output row whose state was evaluated into `ws`: the peaks, the
/// row counts and the final state.
template <class L>
void accumulate_metrics(const system::PrpsModel& model, double t, const Vec<L::kNy>& y,
                        const system::WorkspaceOf<L>& ws, RunMetrics& m) {
  accumulate_peaks<L>(model, t, ws, m);
  if (ws.inputs.aero_payload.alpha_limited) ++m.alpha_limited_rows[0];
  bool any_canopy_limited = false;
  for (int i = 0; i < L::kCanopies; ++i) {
    if (!ws.inputs.canopies[i].aero.alpha_limited) continue;
    ++m.canopies[i].alpha_limited_rows;
    any_canopy_limited = true;
  }
  if (any_canopy_limited) ++m.alpha_limited_rows[1];
  ++m.rows;
  m.final_velocity_N = y.template segment<3>(L::kNq + L::kTranslation);
  m.final_position_N = y.template segment<3>(L::kTranslationQ);
  m.final_rate_of_descent_sl_m_per_s =
      rate_of_descent_sl(-m.final_velocity_N.x(), ws.inputs.density_payload_kg_per_m3);
  const auto en = east_north(m.final_position_N, model.params().environment.launch_azimuth_rad);
  m.final_east_m = en[0];
  m.final_north_m = en[1];
}

/// The metrics that need the whole run: the cluster load factor at the peaks and, from the state
/// at each canopy's located line stretch (evaluated into `ws`, `leg` its canopy), the opening-load
/// factor. Call line_stretch_metrics once per line-stretch event, then finish_metrics.
template <class L>
void line_stretch_metrics(int leg, const system::WorkspaceOf<L>& ws, RunMetrics& m) {
  const auto& b1 = ws.kin[L::kPayloadBody];
  const double q = 0.5 * ws.inputs.density_payload_kg_per_m3 *
                   (b1.cg.v_N - ws.inputs.wind_payload_N).squaredNorm();
  m.canopies[leg].line_stretch_dynamic_pressure_Pa = q;
}

void finish_metrics(const system::PrpsModel& model, RunMetrics& m);

/// C_k = peak riser tension / (q at line stretch x the full-open drag area C_A(0) S) of one
/// canopy (CLUSTERS.md 5), NaN without a line stretch or aerodynamics.
void opening_load_factor(const system::LegParams& leg, CanopyMetrics& c);

/// The name of an event kind in outputs ("line_stretch", "ground", ...).
const char* to_string(EventKind kind);

/// Absolute times of the located boundaries of one inflation schedule, with their kinds and
/// names: Eq. 33's end of reefed inflation, reef cut and full open, or every stage start and end of
/// a general schedule ("stage1_start"), and the ends of a collapse.
std::vector<std::tuple<EventKind, std::string, double>> inflation_boundaries(
    const models::InflationSchedule& schedule);

/// Events of each canopy's opening sequence: line stretch (L reaching L0 while paying out) and the
/// boundaries of its inflation schedule, named with the canopy's suffix ("reef_cut_main2").
template <class L>
std::vector<Event<L::kNy>> model_events(const system::PrpsModel& model, const Vec<L::kNy>& y0) {
  using Y = Vec<L::kNy>;
  std::vector<Event<L::kNy>> events;
  for (int i = 0; i < L::kCanopies; ++i) {
    const std::string suffix = system::canopy_suffix(model, i);
    const int ext = L::riser_extension_q(i);
    const double l0 = model.leg(i).riser.unstretched_length_m;
    if (y0[ext] < l0) {
      events.push_back({std::string(to_string(EventKind::kLineStretch)) + suffix,
                        [l0, ext](double, const Y& y) { return y[ext] - l0; }, +1, false,
                        EventKind::kLineStretch, i});
    }
    if (!model.inflation(i)) continue;
    for (const auto& [kind, name, time] : inflation_boundaries(*model.inflation(i))) {
      if (time <= 0.0) continue;
      const double t_b = time;
      events.push_back(
          {name + suffix, [t_b](double t, const Y&) { return t - t_b; }, +1, false, kind, i});
    }
  }
  return events;
}

}  // namespace prps::sim
