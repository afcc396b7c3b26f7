#include "prps/io/eom_report.hpp"

#include <fstream>

#include <fmt/format.h>

#include "prps/io/output_files.hpp"
#include "prps/io/toml_reader.hpp"

namespace prps::io {

namespace {

nlohmann::json vec_json(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

template <int R, int C>
nlohmann::json mat_json(const Mat<R, C>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < R; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < C; ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

template <std::size_t N>
void read_named(const nlohmann::json& obj, const std::array<std::string_view, N>& names,
                const std::string& group, const std::string& file, double* out) {
  if (!obj.is_object()) {
    throw ScenarioError(
        fmt::format("{}: key '{}': expected an object {{name: value}}", file, group));
  }
  for (const auto& [key, value] : obj.items()) {
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      std::string known;
      for (auto n : names) known += fmt::format("{}{}", known.empty() ? "" : ", ", n);
      throw ScenarioError(
          fmt::format("{}: unknown key '{}.{}': expected one of {}", file, group, key, known));
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    const std::string key(names[i]);
    if (!obj.contains(key)) {
      throw ScenarioError(
          fmt::format("{}: missing key '{}.{}': expected a number (SI units)", file, group, key));
    }
    const auto& v = obj.at(key);
    if (!v.is_number()) {
      throw ScenarioError(
          fmt::format("{}: key '{}.{}': expected a number, got {}", file, group, key, v.dump()));
    }
    out[i] = v.get<double>();
  }
}

}  // namespace

StateInput state_from_json(const nlohmann::json& j, const std::string& name) {
  if (!j.is_object())
    throw ScenarioError(fmt::format("{}: expected an object with keys 'q' and 'u'", name));
  for (const auto& [key, value] : j.items()) {
    if (key != "q" && key != "u") {
      throw ScenarioError(
          fmt::format("{}: unknown key '{}': expected only 'q' and 'u'", name, key));
    }
  }
  for (const char* key : {"q", "u"}) {
    if (!j.contains(key)) throw ScenarioError(fmt::format("{}: missing key '{}'", name, key));
  }
  StateInput s;
  read_named(j.at("q"), system::kQNames, "q", name, s.q.data());
  read_named(j.at("u"), system::kUNames, "u", name, s.u.data());
  return s;
}

StateInput read_state_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(fmt::format("{}: cannot read state file", file));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw ScenarioError(fmt::format("{}: JSON syntax error: {}", file, e.what()));
  }
  return state_from_json(j, file);
}

nlohmann::json eom_report(const system::PrpsModel& model, double t, const system::QVec& q,
                          const system::UVec& u) {
  system::Workspace ws;
  system::evaluate(model, t, q, u, ws);
  const system::PrpsParams& p = model.params();
  nlohmann::json out;
  out["t"] = t;
  // The resolved parameter values at this state.
  out["params"] = {
      {"g", p.environment.gravity_m_per_s2},
      {"m1", p.payload.mass_kg},
      {"I1", mat_json<3, 3>(p.payload.inertia_B1_kg_m2)},
      {"r_J1", vec_json(p.payload.r_J1_O1_B1_m)},
      {"m2", p.riser.mass_kg},
      {"L0", p.riser.unstretched_length_m},
      {"K", p.riser.stiffness_N_per_m},
      {"zeta", p.riser.damping_N_s_per_m},
      {"m3", model.canopy() ? model.canopy()->parachute_mass_kg() : p.parachute.mass_kg},
      {"m3A", model.canopy() ? ws.inputs.canopy.apparent_mass_kg : p.parachute.apparent_mass_kg},
      {"f_inf", ws.inputs.f_inf},
      {"I3", mat_json<3, 3>(ws.inertia[system::kParachute].inertia_B)},
      {"Lcm", ws.geometry.cg_offset_B[system::kParachute].x()}};
  out["q"] = q_json(q);
  out["u"] = u_json(u);
  out["qdot"] = q_json(ws.qdot);
  out["udot"] = u_json(ws.udot);
  out["mass_matrix"] = mat_json<system::kNu, system::kNu>(ws.kane.mass_matrix);
  nlohmann::json loads = nlohmann::json::object();
  for (int k = 0; k < system::kNb; ++k) {
    nlohmann::json body = nlohmann::json::object();
    for (int s = 0; s < system::kNumLoadSources; ++s) {
      const auto& l = ws.load_by_source[k][s];
      body[system::kLoadSourceNames[s]] = {{"force_N", vec_json(l.force_N)},
                                           {"moment_B", vec_json(l.moment_B)}};
    }
    loads[std::string(system::kBodyNames[k])] = body;
  }
  out["loads"] = loads;
  out["riser_tension_N"] = ws.riser_tension_N;
  return out;
}

}  // namespace prps::io
