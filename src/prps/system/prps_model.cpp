#include "prps/system/prps_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/LU>

#include "prps/math/rotations.hpp"

namespace prps::system {

namespace {

models::WindProfile make_wind(const EnvironmentParams& env) {
  if (env.wind.empty()) return models::WindProfile::constant(0.0, 0.0, env.launch_azimuth_rad);
  return models::WindProfile(env.wind, env.launch_azimuth_rad);
}

}  // namespace

PrpsModel::PrpsModel(const PrpsParams& params)
    : params_(params),
      atmosphere_(params.environment.atmosphere, params.environment.tropical),
      wind_(make_wind(params.environment)) {
  if (params_.environment.atmosphere != models::AtmosphereKind::kNone &&
      !params_.environment.constant_density_kg_per_m3) {
    density_table_.emplace(atmosphere_);
  }
  if (params_.parachute.canopy) canopy_.emplace(*params_.parachute.canopy);
  if (params_.parachute.inflation) inflation_.emplace(*params_.parachute.inflation);
  if (params_.aero.payload) models::validate(*params_.aero.payload);
  if (params_.aero.parachute) models::validate(*params_.aero.parachute);
  if (params_.aero.wake) models::validate(*params_.aero.wake);
  // The parachute's aerodynamic reference is the canopy's L1 (MODEL.md section 4).
  if (canopy_) params_.aero.parachute_reference_distance_m = canopy_->params().canopy_cm_distance_m;
  const double g = params_.environment.gravity_m_per_s2;
  const double m3 = canopy_ ? canopy_->parachute_mass_kg() : params_.parachute.mass_kg;
  weight_N_ = {Vec3(-params_.payload.mass_kg * g, 0, 0), Vec3(-params_.riser.mass_kg * g, 0, 0),
               Vec3(-m3 * g, 0, 0)};
  // Point offsets not carried by the riser extension (Eqs. 15-17). With the canopy model, Lcm is
  // set while the chain is evaluated (update_canopy).
  const double lcm = canopy_ ? 0.0 : params_.parachute.cg_distance_m;
  geometry_.cg_offset_B = {Vec3::Zero(), Vec3::Zero(), Vec3(lcm, 0, 0)};
  geometry_.attachment_offset_B = {Vec3::Zero(), params_.payload.r_J1_O1_B1_m, Vec3::Zero()};
}

models::AtmosphereSample PrpsModel::air(double altitude_m) const {
  if (params_.environment.constant_density_kg_per_m3) {
    models::AtmosphereSample s = atmosphere_.sample(altitude_m);
    s.density_kg_per_m3 = *params_.environment.constant_density_kg_per_m3;
    s.density_gradient_kg_per_m4 = 0.0;
    return s;
  }
  return atmosphere_.sample(altitude_m);
}

models::DensitySample PrpsModel::density(double altitude_m) const {
  if (density_table_) return density_table_->at(altitude_m, atmosphere_);
  // Without a table and without a uniform density there is no atmosphere: zero, what air()
  // answers there, without sampling it.
  if (!params_.environment.constant_density_kg_per_m3) return {};
  const models::AtmosphereSample s = air(altitude_m);
  return {s.density_kg_per_m3, s.density_gradient_kg_per_m4};
}

namespace {

// Inflation factor (Eq. 33) at this time.
void update_inflation(const PrpsModel& model, double t, Workspace& ws) {
  if (!model.inflation()) return;
  const models::InflationSample s = model.inflation()->evaluate(t);
  ws.inputs.f_inf = s.factor;
  ws.inputs.f_inf_rate_per_s = s.rate_per_s;
  ws.inputs.stage = s.stage;
}

// The parachute's mass properties from the canopy model at the density of its CG, once the chain
// has placed J2 and X_B3: the CG is at altitude h_J2 + Lcm x3 and Lcm depends on that density
// (Eq. 17). One fixed-point pass: Lcm from the density at J2, then the density at J2 + Lcm X_B3;
// the remaining error is dLcm/drho * drho/dh * dLcm, below 1e-6 m. The density gradient of that
// sample serves the density rate at O3 (same order of approximation). Returns Lcm.
double update_canopy(const PrpsModel& model, const multibody::BodyKinematics<kNu>& parachute,
                     Workspace& ws) {
  ModelInputs& in = ws.inputs;
  const models::CanopyModel& canopy = *model.canopy();
  const double h_J2 = parachute.origin.r_N.x(), x3 = parachute.C_N_B(0, 0);
  const double rho_j2 = model.density(h_J2).density_kg_per_m3;
  const double lcm_guess = canopy.cm_distance_m(in.f_inf, rho_j2);
  const models::DensitySample at_cg = model.density(h_J2 + lcm_guess * x3);
  in.density_kg_per_m3[kParachute] = at_cg.density_kg_per_m3;
  in.density_gradient_parachute_kg_per_m4 = at_cg.gradient_kg_per_m4;
  in.canopy = canopy.evaluate(in.f_inf, in.density_kg_per_m3[kParachute]);
  return in.canopy.cm_distance_m;
}

// Mass properties of every body at this state (Eqs. 34a, 36, 37-38).
void update_mass_properties(const PrpsModel& model, const QVec& q, const UVec& u, Workspace& ws) {
  const PrpsParams& p = model.params();
  multibody::BodyInertia& payload = ws.inertia[kPayload];
  payload.mass_kg = p.payload.mass_kg;
  payload.inertia_B = p.payload.inertia_B1_kg_m2;

  multibody::BodyInertia& riser = ws.inertia[kRiser];
  riser.mass_kg = p.riser.mass_kg;
  riser.inertia_B = models::riser_inertia_B2(p.riser, q[kLRiser]);
  riser.inertia_rate_B = models::riser_inertia_rate_B2(p.riser, q[kLRiser], u[kLRiser]);

  multibody::BodyInertia& parachute = ws.inertia[kParachute];
  if (!model.canopy()) {
    parachute.mass_kg = p.parachute.mass_kg + p.parachute.apparent_mass_kg;  // Eq. 34a
    parachute.inertia_B = p.parachute.inertia_B3_kg_m2;
    return;
  }
  // Eq. 34a: m3 + m3A (switch: + mI); the inertia of Eqs. 37-38 about O3.
  const models::CanopyProperties& c = ws.inputs.canopy;
  parachute.mass_kg = model.canopy()->parachute_mass_kg() + c.apparent_mass_kg +
                      (p.parachute.included_mass_in_translation ? c.included_mass_kg : 0.0);
  parachute.inertia_B = Vec3(c.ixx_kg_m2, c.iyy_kg_m2, c.iyy_kg_m2).asDiagonal();
}

// Rates of the parachute's mass properties (MODEL.md section 2) by the chain rule through the
// canopy model's sensitivities: xdot = dx/df fdot + dx/drho rho_dot, rho_dot = drho/dh hdot(O3).
// mdot acts on the air-relative velocity of O3 (Eq. 3's -mdot v with v = v_rel).
void update_mass_rates(const PrpsModel& model, Workspace& ws) {
  ModelInputs& in = ws.inputs;
  const auto& o3 = ws.kin[kParachute].cg;
  if (!model.canopy()) {
    in.density_rate_parachute_kg_per_m3_s =
        model.density(o3.r_N.x()).gradient_kg_per_m4 * o3.v_N.x();
    return;
  }
  in.density_rate_parachute_kg_per_m3_s = in.density_gradient_parachute_kg_per_m4 * o3.v_N.x();
  multibody::BodyInertia& parachute = ws.inertia[kParachute];
  const models::CanopyProperties& c = in.canopy;
  const double fdot = in.f_inf_rate_per_s, rhodot = in.density_rate_parachute_kg_per_m3_s;
  double mdot = c.apparent_mass.rate(fdot, rhodot);
  if (model.params().parachute.included_mass_in_translation) {
    mdot += c.included_mass.rate(fdot, rhodot);
  }
  const double iyy_dot = c.iyy.rate(fdot, rhodot);
  parachute.inertia_rate_B = Vec3(c.ixx.rate(fdot, rhodot), iyy_dot, iyy_dot).asDiagonal();
  parachute.mass_rate_kg_per_s = mdot;
  parachute.mass_rate_reference_velocity_N = in.wind_N[kParachute];
  in.cg_distance_rate_m_per_s = c.cm_distance.rate(fdot, rhodot);
}

// A force applied at a point of a body: the same force at the CG plus its moment, body frame.
multibody::BodyLoad load_at_point(const Vec3& force_N, const Vec3& point_N,
                                  const multibody::BodyKinematics<kNu>& body) {
  multibody::BodyLoad load;
  load.force_N = force_N;
  load.moment_B = body.C_N_B.transpose() * (point_N - body.cg.r_N).cross(force_N);
  return load;
}

// Where the loads of one evaluation go: the body totals (ws.loads) always, the per-source table
// (ws.load_by_source) for Fill::kAll. Each load is recorded and added as it is computed: summing
// the table afterwards re-read every entry just stored (a store-to-load stall each) and cost an
// eighth of a vacuum evaluation. The mass-rate report is not a load source of the total: the
// core applies those terms through BodyInertia.
struct LoadSink {
  Workspace& ws;
  bool by_source;
  void add(int k, LoadSource source, const multibody::BodyLoad& load) const {
    if (by_source) ws.load_by_source[k][source] = load;
    ws.loads[k].force_N += load.force_N;
    ws.loads[k].moment_B += load.moment_B;
  }
};

// Air at the payload and parachute CGs: density (MODEL.md section 3) and wind (MODEL.md section
// 4). The riser carries no aerodynamic load (Section 3.1), so it needs no air.
void update_air(const PrpsModel& model, Workspace& ws) {
  ModelInputs& in = ws.inputs;
  for (int k : {kPayload, kParachute}) {
    const double h = ws.kin[k].cg.r_N.x();
    if (k != kParachute || !model.canopy())
      in.density_kg_per_m3[k] = model.density(h).density_kg_per_m3;
    in.wind_N[k] = model.wind().velocity_N(h);
  }
}

// Aerodynamic loads of both bodies (Eqs. 30-32, 39; MODEL.md section 4) as loads at the CGs.
void aero_loads(const PrpsModel& model, const LoadSink& sink) {
  Workspace& ws = sink.ws;
  const PrpsParams& p = model.params();
  ModelInputs& in = ws.inputs;
  in.aero_payload = models::AeroLoads{};
  in.aero_parachute = models::AeroLoads{};
  in.aero_force_payload_N.setZero();
  in.aero_force_parachute_N.setZero();
  in.wake_ratio = 1.0;
  const auto& b1 = ws.kin[kPayload];
  const auto& b3 = ws.kin[kParachute];
  const Vec3 v_air_O1_N = b1.cg.v_N - in.wind_N[kPayload];

  // Payload: velocity, density and moment reference at its CG; f = 1 (switch: f_inf).
  if (p.aero.payload) {
    models::AeroInput a;
    a.v_air_B_m_per_s = b1.C_N_B.transpose() * v_air_O1_N;
    a.density_kg_per_m3 = in.density_kg_per_m3[kPayload];
    a.force_factor = p.aero.inflation_factor_on_payload ? in.f_inf : 1.0;
    in.aero_payload = models::aero_loads(*p.aero.payload, a);
    in.aero_force_payload_N = b1.C_N_B * in.aero_payload.force_B_N;
    sink.add(kPayload, kAero, {in.aero_force_payload_N, in.aero_payload.moment_ref_B_Nm});
  }

  // Parachute: reference point J2 + L1 X_B3, velocity at the CG (option: at the reference
  // point), density at the CG, f = f_inf, wake of the forebody on Q.
  if (p.aero.parachute) {
    const double l1 = p.aero.parachute_reference_distance_m;
    const Vec3 r_ref_N = b3.origin.r_N + l1 * b3.C_N_B.col(0);
    Vec3 v_air_N = b3.cg.v_N - in.wind_N[kParachute];
    if (p.aero.velocity_at_reference_point) {
      const Vec3 w_N = b3.C_N_B * b3.w_NB_B;
      v_air_N = b3.cg.v_N + w_N.cross(r_ref_N - b3.cg.r_N) - model.wind().velocity_N(r_ref_N.x());
    }
    if (p.aero.wake) {
      // Z: distance from the payload CG (wake origin) to the reference point, downstream along
      // the payload's air-relative flow (MODEL.md section 4).
      const double speed = v_air_O1_N.norm();
      const double z = speed > 0.0 ? -(r_ref_N - b1.cg.r_N).dot(v_air_O1_N) / speed : 0.0;
      const double radius = model.canopy() ? in.canopy.radius_m : 0.0;
      in.wake_ratio =
          models::wake_dynamic_pressure_ratio(*p.aero.wake, radius, z).dynamic_pressure_ratio;
    }
    models::AeroInput a;
    a.v_air_B_m_per_s = b3.C_N_B.transpose() * v_air_N;
    a.density_kg_per_m3 = in.density_kg_per_m3[kParachute];
    a.force_factor = in.f_inf;
    a.dynamic_pressure_ratio = in.wake_ratio;
    in.aero_parachute = models::aero_loads(*p.aero.parachute, a);
    // M = M_ref + (r_ref - r_CG) x F about the CG (MODEL.md section 4).
    const Vec3 ref_from_cg_B = b3.C_N_B.transpose() * (r_ref_N - b3.cg.r_N);
    in.aero_force_parachute_N = b3.C_N_B * in.aero_parachute.force_B_N;
    sink.add(kParachute, kAero,
             {in.aero_force_parachute_N, in.aero_parachute.moment_ref_B_Nm +
                                             ref_from_cg_B.cross(in.aero_parachute.force_B_N)});
  }
}

// Deployment (MODEL.md section 4, Eqs. 28-29): while the slack riser pays out, its mass moves
// from the payload at mdot = lambda Ldot; the generalized thrust F_GT = -mdot Ldot X_B2 retards
// the parachute at J2 and F_ME = mdot (w1 x r_J1) acts on the payload at J1 (M_ME = r_J1 x F_ME).
void deployment_loads(const PrpsParams& p, const QVec& q, const UVec& u, const LoadSink& sink) {
  Workspace& ws = sink.ws;
  ws.inputs.transfer_mass_rate_kg_per_s = 0.0;
  if (!p.deployment.enabled) return;
  const double l_dot = u[kLRiser];
  if (!(q[kLRiser] < p.riser.unstretched_length_m && l_dot > 0.0)) return;
  const double mdot = p.deployment.mass_per_length_kg_per_m * l_dot;
  ws.inputs.transfer_mass_rate_kg_per_s = mdot;
  const Vec3 f_gt_N = -mdot * l_dot * ws.kin[kRiser].C_N_B.col(0);
  sink.add(kParachute, kThrust,
           load_at_point(f_gt_N, ws.kin[kParachute].origin.r_N, ws.kin[kParachute]));
  const auto& b1 = ws.kin[kPayload];
  const Vec3 f_me_B1 = mdot * b1.w_NB_B.cross(p.payload.r_J1_O1_B1_m);
  sink.add(kPayload, kMassEjection,
           load_at_point(b1.C_N_B * f_me_B1, ws.kin[kRiser].origin.r_N, b1));
}

// The -mdot (v - v_air) and -Idot omega terms the core applies for the payload and the parachute
// (Eq. 3), for the `mass_rate` report only.
void mass_rate_report(Workspace& ws) {
  for (int k : {kPayload, kParachute}) {
    const multibody::BodyInertia& in = ws.inertia[k];
    multibody::BodyLoad& l = ws.load_by_source[k][kMassRate];
    l.force_N = -in.mass_rate_kg_per_s * (ws.kin[k].cg.v_N - in.mass_rate_reference_velocity_N);
    l.moment_B = -in.inertia_rate_B * ws.kin[k].w_NB_B;
  }
}

// Every active load of Eqs. 23-32 from the current kinematics: the one place where the model
// inputs (air, wind, inflation, mass rates) are filled and the force models called.
void compute_loads(const PrpsModel& model, const QVec& q, const UVec& u, Workspace& ws, Fill fill) {
  const PrpsParams& p = model.params();
  const LoadSink sink{ws, fill == Fill::kAll};
  if (sink.by_source) {
    for (auto& body : ws.load_by_source) body.fill(multibody::BodyLoad{});
  }
  ws.loads.fill(multibody::BodyLoad{});
  update_air(model, ws);
  update_mass_rates(model, ws);

  // Gravity (Eq. 26) on each body's own mass: the apparent mass is not weighed (MODEL.md 3).
  for (int k = 0; k < kNb; ++k) sink.add(k, kGravity, {model.weight_N(k), Vec3::Zero()});

  // Riser tension (Eq. 27) pulls J1 towards J2 and J2 towards J1 along X_B2.
  ws.riser_tension_N = models::riser_tension_N(p.riser, q[kLRiser], u[kLRiser]);
  const Vec3 x_B2_N = ws.kin[kRiser].C_N_B.col(0);
  const Vec3 f_on_payload_N = ws.riser_tension_N * x_B2_N;
  sink.add(kPayload, kRiserForce,
           load_at_point(f_on_payload_N, ws.kin[kRiser].origin.r_N, ws.kin[kPayload]));
  sink.add(kParachute, kRiserForce,
           load_at_point(-f_on_payload_N, ws.kin[kParachute].origin.r_N, ws.kin[kParachute]));

  aero_loads(model, sink);
  deployment_loads(p, q, u, sink);
  if (sink.by_source) mass_rate_report(ws);
}

// Kinematic differential equations qdot = N(q) u (MODEL.md section 1). The payload's Euler rates
// invert its joint partial matrix; the joint angles and positions are driven by their speeds.
void kinematic_equations(double t, const QVec& q, const UVec& u, Workspace& ws) {
  // Sines and cosines of the payload's Euler angles, from the chain (Y, Z, X order).
  const multibody::EulerJointState& attitude = ws.kin[kPayload].joint;
  const double cos_psi = attitude.cos_angle[1];
  if (std::abs(cos_psi) < PrpsModel::kEulerSingularityCos) {
    throw DynamicsError(fmt::format(
        "payload attitude singularity at t = {:.6f} s: psi_pay = {:.6f} deg is at +-90 deg, where "
        "the Y-Z-X Euler angles of the payload (Eq. 4) are undefined",
        t, q[kPsiPay] * kRadToDeg));
  }
  const double s_phi = attitude.sin_angle[2], c_phi = attitude.cos_angle[2];
  const double pitch_rate_body = u[kThetaPay + 1] * c_phi - u[kThetaPay + 2] * s_phi;
  ws.qdot = u;
  ws.qdot[kThetaPay] = pitch_rate_body / cos_psi;
  ws.qdot[kPsiPay] = u[kThetaPay + 1] * s_phi + u[kThetaPay + 2] * c_phi;
  ws.qdot[kPhiPay] = u[kThetaPay] - attitude.sin_angle[1] / cos_psi * pitch_rate_body;
}

}  // namespace

void prepare(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws,
             Fill fill) {
  update_inflation(model, t, ws);
  ws.geometry = model.geometry();
  multibody::evaluate_chain<kPrpsTopology>(
      ws.geometry, q, u, ws.kin,
      [&](int k, const multibody::BodyKinematics<kNu>& body, Vec3& cg_offset_B) {
        if (k == kParachute && model.canopy())
          cg_offset_B = Vec3(update_canopy(model, body, ws), 0, 0);
      });
  kinematic_equations(t, q, u, ws);
  update_mass_properties(model, q, u, ws);
  compute_loads(model, q, u, ws, fill);
}

void evaluate(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws,
              Fill fill) {
  const PrpsParams& p = model.params();
  prepare(model, t, q, u, ws, fill);
  multibody::assemble_mass_matrix<kPrpsTopology>(
      ws.kin, ws.inertia, ws.kane.mass_matrix,
      fill == Fill::kAll ? multibody::Triangle::kFull : multibody::Triangle::kUpper);
  multibody::assemble_rhs<kPrpsTopology>(ws.kin, ws.inertia, ws.loads, ws.kane.rhs);
  if (p.riser.law == models::RiserLaw::kRigid) {
    // Rigid riser: L is prescribed (Ldot = 0), so its equation becomes Lddot = 0; the removed
    // row's residual is the constraint tension, the only generalized force along L. Row and
    // column go together (the column multiplies Lddot = 0) so the system stays symmetric.
    multibody::KaneSystem<kNu> constrained = ws.kane;
    constrained.mass_matrix.row(kLRiser).setZero();
    constrained.mass_matrix.col(kLRiser).setZero();
    constrained.mass_matrix(kLRiser, kLRiser) = 1.0;
    constrained.rhs[kLRiser] = 0.0;
    ws.udot = multibody::solve_udot<kPrpsTopology>(constrained);
    ws.riser_tension_N = ws.kane.rhs[kLRiser] - ws.kane.mass_matrix.col(kLRiser).dot(ws.udot);
  } else {
    ws.udot = multibody::solve_udot<kPrpsTopology>(ws.kane);
  }
}

void derivatives(const PrpsModel& model, double t, const YVec& y, YVec& dydt, Workspace& ws) {
  // A stage state that has already blown up has no equations of motion (the models reject NaN
  // altitudes); answer NaN so the integrator stops with its non-finite diagnosis ("diverged").
  // x - x is 0 for every finite x and NaN for an infinity or NaN, so one vectorized sum checks
  // all 24 entries (allFinite tested them one by one: 120 instructions per evaluation).
  if (!((y - y).sum() == 0.0)) {
    dydt.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  evaluate(model, t, y.head<kNq>(), y.tail<kNu>(), ws, Fill::kDynamics);
  dydt.head<kNq>() = ws.qdot;
  dydt.tail<kNu>() = ws.udot;
}

Energy energy(const PrpsModel& model, const UVec& u, const Workspace& ws) {
  const PrpsParams& p = model.params();
  Energy e;
  e.kinetic_J = 0.5 * u.dot(ws.kane.mass_matrix * u);
  for (int k = 0; k < kNb; ++k) e.gravity_J -= model.weight_N(k).x() * ws.kin[k].cg.r_N.x();
  // Strain energy of the spring part of Eq. 27 (the damper dissipates; a slack riser stores none).
  const double stretch = (ws.kin[kParachute].origin.r_N - ws.kin[kRiser].origin.r_N).norm() -
                         p.riser.unstretched_length_m;
  const bool loaded = p.riser.law == models::RiserLaw::kLinearTwoWay ||
                      (p.riser.law == models::RiserLaw::kTensionOnly && stretch > 0.0);
  if (loaded) e.strain_J = 0.5 * p.riser.stiffness_N_per_m * stretch * stretch;
  return e;
}

Momentum momentum(const Workspace& ws) {
  Momentum h;
  double mass = 0.0;
  for (int k = 0; k < kNb; ++k) {
    mass += ws.inertia[k].mass_kg;
    h.r_cm_N += ws.inertia[k].mass_kg * ws.kin[k].cg.r_N;
    h.linear_N += ws.inertia[k].mass_kg * ws.kin[k].cg.v_N;
  }
  h.r_cm_N /= mass;
  for (int k = 0; k < kNb; ++k) {
    const auto& b = ws.kin[k];
    h.angular_about_cm_N += b.C_N_B * (ws.inertia[k].inertia_B * b.w_NB_B) +
                            ws.inertia[k].mass_kg * (b.cg.r_N - h.r_cm_N).cross(b.cg.v_N);
  }
  return h;
}

PitchYaw inertial_pitch_yaw(const Mat3& C_N_B) {
  // First column of Ry(theta) Rz(psi) Rx(phi) is (cos t cos p, sin p, -sin t cos p).
  return {std::atan2(-C_N_B(2, 0), C_N_B(0, 0)), std::asin(std::clamp(C_N_B(1, 0), -1.0, 1.0))};
}

}  // namespace prps::system
