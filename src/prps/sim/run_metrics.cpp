#include "prps/sim/run_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "prps/sim/simulation.hpp"

namespace prps::sim {

using system::kParachute;
using system::kPayload;

void append_model_columns(std::vector<Column>& c) {
  c.push_back({"f_inf", ""});
  c.push_back({"f_inf_rate", "per_s"});
  c.push_back({"aero_force_payload", "N"});
  c.push_back({"aero_force_parachute", "N"});
  c.push_back({"alpha_total_payload", "rad"});
  c.push_back({"alpha_total_parachute", "rad"});
  c.push_back({"dynamic_pressure_payload", "Pa"});
  c.push_back({"dynamic_pressure_parachute", "Pa"});
  c.push_back({"wake_ratio", ""});
  c.push_back({"Lcm", "m"});
  c.push_back({"L1_minus_Lcm", "m"});
  c.push_back({"Lcm_rate", "m/s"});
  c.push_back({"m3A", "kg"});
  c.push_back({"mI", "kg"});
  c.push_back({"density_payload", "kg_per_m3"});
  c.push_back({"density_parachute", "kg_per_m3"});
  c.push_back({"wind_east", "m/s"});
  c.push_back({"wind_north", "m/s"});
  c.push_back({"speed_payload", "m/s"});
  c.push_back({"airspeed_payload", "m/s"});
  c.push_back({"speed_parachute", "m/s"});
  c.push_back({"accel_payload_g", ""});
  c.push_back({"swing_payload", "rad"});
  c.push_back({"swing_parachute", "rad"});
  c.push_back({"r_NO1_east", "m"});
  c.push_back({"r_NO1_north", "m"});
  c.push_back({"r_NO3_east", "m"});
  c.push_back({"r_NO3_north", "m"});
}

namespace {

// East and north components of a horizontal N vector (Y_N, Z_N at azimuth psi_L; MODEL.md 1).
std::array<double, 2> east_north(const Vec3& v_N, double azimuth_rad) {
  const double c = std::cos(azimuth_rad), s = std::sin(azimuth_rad);
  // Z_N = (sin psi_L east, cos psi_L north), Y_N = Z_N x X_N = (cos psi_L east, -sin psi_L north).
  return {c * v_N.y() + s * v_N.z(), -s * v_N.y() + c * v_N.z()};
}

double swing_angle(const Mat3& C_N_B) {
  return std::acos(std::clamp(C_N_B(0, 0), -1.0, 1.0));
}

}  // namespace

std::size_t fill_model_columns(const system::PrpsModel& model, const system::YVec& y,
                               const system::Workspace& ws, double* out) {
  const system::ModelInputs& in = ws.inputs;
  const system::PrpsParams& p = model.params();
  const double lcm = ws.geometry.cg_offset_B[kParachute].x();
  const double az = p.environment.launch_azimuth_rad;
  const auto wind = east_north(in.wind_N[kPayload], az);
  const auto o1 = east_north(ws.kin[kPayload].cg.r_N, az);
  const auto o3 = east_north(ws.kin[kParachute].cg.r_N, az);
  const double g = p.environment.gravity_m_per_s2;
  const Vec3 a_O1_N = ws.udot.segment<3>(system::kX0);
  std::size_t i = 0;
  out[i++] = in.f_inf;
  out[i++] = in.f_inf_rate_per_s;
  out[i++] = in.aero_force_payload_N.norm();
  out[i++] = in.aero_force_parachute_N.norm();
  out[i++] = in.aero_payload.alpha_total_rad;
  out[i++] = in.aero_parachute.alpha_total_rad;
  out[i++] = in.aero_payload.dynamic_pressure_Pa;
  out[i++] = in.aero_parachute.dynamic_pressure_Pa;
  out[i++] = in.wake_ratio;
  out[i++] = lcm;
  out[i++] = p.aero.parachute_reference_distance_m - lcm;
  out[i++] = in.cg_distance_rate_m_per_s;
  out[i++] = model.canopy() ? in.canopy.apparent_mass_kg : p.parachute.apparent_mass_kg;
  out[i++] = model.canopy() ? in.canopy.included_mass_kg : 0.0;
  out[i++] = in.density_kg_per_m3[kPayload];
  out[i++] = in.density_kg_per_m3[kParachute];
  out[i++] = wind[0];
  out[i++] = wind[1];
  out[i++] = y.segment<3>(system::kNq + system::kX0).norm();
  out[i++] = (ws.kin[kPayload].cg.v_N - in.wind_N[kPayload]).norm();
  out[i++] = ws.kin[kParachute].cg.v_N.norm();
  out[i++] = g > 0.0 ? a_O1_N.norm() / g : 0.0;
  out[i++] = swing_angle(ws.kin[kPayload].C_N_B);
  out[i++] = swing_angle(ws.kin[kParachute].C_N_B);
  out[i++] = o1[0];
  out[i++] = o1[1];
  out[i++] = o3[0];
  out[i++] = o3[1];
  return i;
}

std::vector<Event<system::kNy>> model_events(const system::PrpsModel& model, const RunSettings& run,
                                             const system::YVec& y0) {
  using system::YVec;
  std::vector<Event<system::kNy>> events;
  const system::PrpsParams& p = model.params();
  const double l0 = p.riser.unstretched_length_m;
  if (y0[system::kLRiser] < l0) {
    events.push_back({"line_stretch",
                      [l0](double, const YVec& y) { return y[system::kLRiser] - l0; }, +1, false});
  }
  if (model.inflation()) {
    const models::InflationBoundaries& b = model.inflation()->boundaries();
    const std::array<std::pair<const char*, double>, 3> stages{
        {{"reefed_inflation_end", b.reefed_s},
         {"reef_cut", b.reef_cut_s},
         {"full_open", b.full_open_s}}};
    for (const auto& [name, time] : stages) {
      if (time <= 0.0) continue;
      const double t_b = time;
      events.push_back({name, [t_b](double t, const YVec&) { return t - t_b; }, +1, false});
    }
  }
  if (run.separation_time_s) {
    const double t_sep = *run.separation_time_s;
    events.push_back(
        {"separation", [t_sep](double t, const YVec&) { return t - t_sep; }, +1, true});
  }
  return events;
}

void accumulate_peaks(const system::PrpsModel& model, double t, const system::Workspace& ws,
                      RunMetrics& m) {
  const double g = model.params().environment.gravity_m_per_s2;
  auto peak = [t](double value, double& best, double& t_best) {
    if (value > best) {
      best = value;
      t_best = t;
    }
  };
  peak(ws.riser_tension_N, m.peak_riser_tension_N, m.t_peak_riser_tension_s);
  peak(ws.inputs.aero_force_parachute_N.norm(), m.peak_parachute_aero_force_N,
       m.t_peak_parachute_aero_force_s);
  if (g > 0.0) {
    const Vec3 a_O1_N = ws.udot.segment<3>(system::kX0);
    peak(a_O1_N.norm() / g, m.peak_payload_acceleration_g, m.t_peak_payload_acceleration_s);
    peak((a_O1_N + Vec3(g, 0, 0)).norm() / g, m.peak_payload_load_factor_g,
         m.t_peak_payload_load_factor_s);
  }
  m.max_payload_swing_rad = std::max(m.max_payload_swing_rad, swing_angle(ws.kin[kPayload].C_N_B));
  m.max_parachute_swing_rad =
      std::max(m.max_parachute_swing_rad, swing_angle(ws.kin[kParachute].C_N_B));
  m.max_cg_distance_rate_m_per_s =
      std::max(m.max_cg_distance_rate_m_per_s, std::abs(ws.inputs.cg_distance_rate_m_per_s));
}

void accumulate_metrics(const system::PrpsModel& model, double t, const system::YVec& y,
                        const system::Workspace& ws, RunMetrics& m) {
  const system::PrpsParams& p = model.params();
  accumulate_peaks(model, t, ws, m);
  if (ws.inputs.aero_payload.alpha_limited) ++m.alpha_limited_rows[0];
  if (ws.inputs.aero_parachute.alpha_limited) ++m.alpha_limited_rows[1];
  ++m.rows;
  m.final_velocity_N = y.segment<3>(system::kNq + system::kX0);
  m.final_position_N = y.segment<3>(system::kX0);
  const auto en = east_north(m.final_position_N, p.environment.launch_azimuth_rad);
  m.final_east_m = en[0];
  m.final_north_m = en[1];
}

}  // namespace prps::sim
