#include "prps/io/output_files.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <unistd.h>

namespace prps::io {

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", tmp));
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(fmt::format("failed writing '{}'", tmp));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(
        fmt::format("cannot rename '{}' to '{}': {}", tmp, path, ec.message()));
  }
}

double output_column_scale(const sim::Column& c) {
  return (c.unit == "rad" || c.unit == "rad/s") ? kRadToDeg : 1.0;
}

std::string output_column_name(const sim::Column& c) {
  std::string unit;
  if (c.unit == "rad") {
    unit = "deg";
  } else if (c.unit == "rad/s") {
    unit = "deg_per_s";
  } else if (c.unit == "m/s") {
    unit = "m_per_s";
  } else {
    unit = c.unit;
  }
  return unit.empty() ? c.name : fmt::format("{}_{}", c.name, unit);
}

std::string history_csv(const sim::TimeHistory& history) {
  const auto& cols = history.columns();
  std::string out;
  out.reserve((history.rows() + 1) * cols.size() * 24);
  for (std::size_t j = 0; j < cols.size(); ++j) {
    if (j) out += ',';
    out += output_column_name(cols[j]);
  }
  out += '\n';
  std::vector<double> scale(cols.size());
  for (std::size_t j = 0; j < cols.size(); ++j) scale[j] = output_column_scale(cols[j]);
  for (std::size_t i = 0; i < history.rows(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (j) out += ',';
      fmt::format_to(std::back_inserter(out), "{:.17g}", history.at(i, j) * scale[j]);
    }
    out += '\n';
  }
  return out;
}

nlohmann::json q_json(const system::QVec& q) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < system::kNq; ++i) j[std::string(system::kQNames[i])] = q[i];
  return j;
}

nlohmann::json u_json(const system::UVec& u) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < system::kNu; ++i) j[std::string(system::kUNames[i])] = u[i];
  return j;
}

nlohmann::json run_summary(const Scenario& scenario, const sim::RunResult& result,
                           bool include_wall_time) {
  nlohmann::json s;
  s["format_version"] = 1;  // checked by prps report (prps/report/run_data.hpp)
  s["scenario"] = {{"name", scenario.name}, {"file", scenario.source}};
  s["status"] = sim::to_string(result.status);
  s["message"] = result.message;
  s["final"] = {{"t_s", result.t_final_s},
                {"q", q_json(result.q_final)},
                {"u", u_json(result.u_final)},
                {"units", "SI: rad, rad/s, m, m/s"}};
  // Extrema of every recorded column, in the CSV's units, with the times they occur.
  nlohmann::json extrema = nlohmann::json::object();
  const auto& h = result.history;
  const auto& cols = h.columns();
  for (std::size_t j = 1; j < cols.size() && h.rows() > 0; ++j) {
    std::size_t imin = 0, imax = 0;
    for (std::size_t i = 1; i < h.rows(); ++i) {
      if (h.at(i, j) < h.at(imin, j)) imin = i;
      if (h.at(i, j) > h.at(imax, j)) imax = i;
    }
    const double k = output_column_scale(cols[j]);
    extrema[output_column_name(cols[j])] = {{"min", h.at(imin, j) * k},
                                            {"t_min_s", h.at(imin, 0)},
                                            {"max", h.at(imax, j) * k},
                                            {"t_max_s", h.at(imax, 0)}};
  }
  s["extrema"] = extrema;
  nlohmann::json stats = {{"steps", result.steps},
                          {"rejected_steps", result.rejected_steps},
                          {"rhs_evaluations", result.rhs_evaluations},
                          {"output_rows", h.rows()}};
  if (include_wall_time) stats["wall_time_s"] = result.wall_time_s;
  s["statistics"] = stats;
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : result.events) events.push_back({{"name", e.name}, {"t_s", e.t_s}});
  s["events"] = events;
  // Stage times by name (the first occurrence), null when the stage was not reached.
  nlohmann::json times = nlohmann::json::object();
  for (const char* name :
       {"line_stretch", "reefed_inflation_end", "reef_cut", "full_open", "ground", "separation"}) {
    times[fmt::format("{}_s", name)] = nullptr;
  }
  for (const auto& e : result.events) {
    nlohmann::json& slot = times[fmt::format("{}_s", e.name)];
    if (slot.is_null()) slot = e.t_s;
  }
  s["event_times"] = times;
  const sim::RunMetrics& m = result.metrics;
  const bool landed = result.status == sim::RunStatus::kGround;
  s["metrics"] = {
      {"peak_riser_tension_N", m.peak_riser_tension_N},
      {"t_peak_riser_tension_s", m.t_peak_riser_tension_s},
      {"peak_parachute_aero_force_N", m.peak_parachute_aero_force_N},
      {"t_peak_parachute_aero_force_s", m.t_peak_parachute_aero_force_s},
      {"peak_payload_acceleration_g", m.peak_payload_acceleration_g},
      {"t_peak_payload_acceleration_s", m.t_peak_payload_acceleration_s},
      {"peak_payload_load_factor_g", m.peak_payload_load_factor_g},
      {"t_peak_payload_load_factor_s", m.t_peak_payload_load_factor_s},
      {"max_payload_swing_deg", m.max_payload_swing_rad * kRadToDeg},
      {"max_parachute_swing_deg", m.max_parachute_swing_rad * kRadToDeg},
      {"max_abs_Lcm_rate_m_per_s", m.max_cg_distance_rate_m_per_s},
      {"alpha_limited_rows",
       {{"payload", m.alpha_limited_rows[0]},
        {"parachute", m.alpha_limited_rows[1]},
        {"of_rows", m.rows}}},
      {"touchdown", landed ? nlohmann::json{{"velocity_N_m_per_s",
                                             {m.final_velocity_N.x(), m.final_velocity_N.y(),
                                              m.final_velocity_N.z()}},
                                            {"vertical_speed_m_per_s", -m.final_velocity_N.x()},
                                            {"speed_m_per_s", m.final_velocity_N.norm()},
                                            {"east_m", m.final_east_m},
                                            {"north_m", m.final_north_m}}
                           : nlohmann::json(nullptr)},
      {"note", "peaks over every accepted integrator step and output row"}};
  return s;
}

}  // namespace prps::io
