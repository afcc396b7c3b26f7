#include "prps/io/scenario.hpp"

#include <cmath>

#include <fmt/format.h>

namespace prps::io {

namespace {

using system::kNq;

void read_environment(TableReader t, system::EnvironmentParams& env) {
  env.gravity_m_per_s2 = t.number_or("gravity_m_per_s2", 9.80665, "m/s^2", Range::non_negative());
  // Only vacuum exists until the atmosphere models are wired in (docs/scenario.md).
  t.choice_or("atmosphere", "none", {"none"});
  t.finish();
}

void read_payload(TableReader t, system::PayloadParams& p) {
  p.mass_kg = t.number("mass_kg", "kg", Range::positive());
  p.inertia_B1_kg_m2 = t.inertia("inertia_kg_m2");
  p.r_J1_O1_B1_m = t.vec3("riser_attachment_m", "m");
  t.finish();
}

void read_riser(TableReader t, models::RiserParams& r) {
  r.mass_kg = t.number("mass_kg", "kg", Range::positive());
  r.unstretched_length_m = t.number("unstretched_length_m", "m", Range::positive());
  r.stiffness_N_per_m = t.number("stiffness_N_per_m", "N/m", Range::positive());
  r.damping_N_s_per_m = t.number_or("damping_N_s_per_m", 0.0, "N*s/m", Range::non_negative());
  const std::string law = t.choice_or("law", "tension_only", {"tension_only", "linear_two_way", "rigid"});
  r.law = law == "rigid"            ? models::RiserLaw::kRigid
          : law == "linear_two_way" ? models::RiserLaw::kLinearTwoWay
                                    : models::RiserLaw::kTensionOnly;
  t.finish();
}

void read_parachute(TableReader t, system::ParachuteParams& p) {
  p.mass_kg = t.number("mass_kg", "kg", Range::positive());
  p.apparent_mass_kg = t.number_or("apparent_mass_kg", 0.0, "kg", Range::non_negative());
  p.inertia_B3_kg_m2 = t.inertia("inertia_kg_m2");
  p.cg_distance_m = t.number("cg_distance_m", "m", Range::non_negative());
  t.finish();
}

// Initial state: angles in degrees and rates in deg/s at the boundary, SI inside.
void read_initial(TableReader t, const models::RiserParams& riser, system::QVec& q,
                  system::UVec& u) {
  const Range angle = Range::closed(-360.0, 360.0);
  for (int i = 0; i < kNq; ++i) {
    const std::string_view name = system::kQNames[i];
    if (system::is_angle(i)) {
      q[i] = kDegToRad * t.number_or(fmt::format("{}_deg", name), 0.0, "deg", angle);
    } else if (i == system::kLRiser) {
      q[i] = t.number_or("L_riser_m", riser.unstretched_length_m, "m", Range::positive());
    } else if (i == system::kX0) {
      q[i] = t.number("x0_m", "m");
    } else {
      q[i] = t.number_or(fmt::format("{}_m", name), 0.0, "m");
    }
  }
  for (int i = 0; i < system::kNu; ++i) {
    const std::string_view name = system::kUNames[i];
    if (system::is_angle(i)) {
      u[i] = kDegToRad * t.number_or(fmt::format("{}_deg_per_s", name), 0.0, "deg/s");
    } else {
      u[i] = t.number_or(fmt::format("{}_m_per_s", name), 0.0, "m/s");
    }
  }
  if (std::abs(std::cos(q[system::kPsiPay])) < 1e-3) {
    t.fail("psi_pay_deg", "the payload yaw must not start at +-90 deg (Euler singularity)");
  }
  if (riser.law == models::RiserLaw::kRigid && u[system::kLRiser] != 0.0) {
    t.fail("L_riser_dot_m_per_s", "a rigid riser (riser.law = \"rigid\") cannot start lengthening; "
                                  "expected 0");
  }
  t.finish();
}

void read_integrator(TableReader t, sim::IntegratorSettings& s) {
  const std::string method = t.choice_or("method", "dopri45", {"rk4", "dopri45"});
  s.method = method == "rk4" ? sim::Method::kRk4 : sim::Method::kDormandPrince45;
  s.step_s = t.number_or("step_s", s.method == sim::Method::kRk4 ? 1e-3 : 0.0, "s",
                         s.method == sim::Method::kRk4 ? Range::positive() : Range::non_negative());
  s.rel_tol = t.number_or("rel_tol", 1e-9, "", Range::closed(1e-15, 1.0));
  s.abs_tol = t.number_or("abs_tol", 1e-9, "", Range::closed(1e-15, 1e6));
  s.min_step_s = t.number_or("min_step_s", 1e-12, "s", Range::positive());
  s.max_step_s = t.number_or("max_step_s", 1.0, "s", Range::positive());
  s.max_steps = t.integer_or("max_steps", 10'000'000, 1, 2'000'000'000);
  if (s.min_step_s > s.max_step_s) {
    t.fail("min_step_s", fmt::format("expected min_step_s <= max_step_s = {} s", s.max_step_s));
  }
  t.finish();
}

void read_run(TableReader t, sim::RunSettings& r, const sim::IntegratorSettings& integrator) {
  r.end_time_s = t.number("end_time_s", "s", Range::positive());
  r.output_interval_s = t.number_or("output_interval_s", 0.01, "s", Range::positive());
  r.stop_at_ground = t.boolean_or("stop_at_ground", true);
  if (integrator.method == sim::Method::kRk4 && r.output_interval_s < integrator.step_s) {
    t.fail("output_interval_s",
           fmt::format("expected an output interval >= integrator.step_s = {} s", integrator.step_s));
  }
  t.finish();
}

}  // namespace

Scenario scenario_from_table(const toml::table& doc, const std::string& name) {
  Scenario sc;
  sc.source = name;
  TableReader root(doc, "", name);
  {
    TableReader meta = root.table_or_empty("scenario");
    sc.name = meta.string_or("name", "unnamed");
    sc.description = meta.string_or("description", "");
    meta.finish();
  }
  read_environment(root.table_or_empty("environment"), sc.params.environment);
  read_payload(root.table("payload"), sc.params.payload);
  read_riser(root.table("riser"), sc.params.riser);
  read_parachute(root.table("parachute"), sc.params.parachute);
  read_initial(root.table("initial"), sc.params.riser, sc.q0, sc.u0);
  read_integrator(root.table_or_empty("integrator"), sc.integrator);
  read_run(root.table("run"), sc.run, sc.integrator);
  root.finish();
  return sc;
}

Scenario scenario_from_toml(std::string_view text, const std::string& name) {
  return scenario_from_table(parse_toml_text(text, name), name);
}

Scenario load_scenario(const std::string& file) {
  return scenario_from_table(parse_toml_file(file), file);
}

}  // namespace prps::io
