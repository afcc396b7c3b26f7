#pragma once
// Definitions of the equations of motion (prps_model.hpp's Equations<L>), included only by the
// files CMake generates from equations_instance.cpp.in, one per layout.
//
// prepare() reads as the pipeline: inflation of each canopy, the chain kinematics (with each
// canopy's CG placed by its mass model), the kinematic equations, the mass properties and every
// active load; evaluate() adds the Kane assembly and solve (Eq. 3). Every per-body model input is
// filled in compute_loads, the one visible place (DESIGN rule 9).
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "prps/math/quaternion.hpp"
#include "prps/math/static_for.hpp"
#include "prps/system/prps_model.hpp"

namespace prps::system::detail {

template <class L>
struct EquationsImpl {
  static constexpr int NU = L::kNu, NB = L::kNb, NC = L::kCanopies;
  using Q = Vec<L::kNq>;
  using U = Vec<NU>;
  using Ws = WorkspaceOf<L>;
  using Kin = multibody::BodyKinematics<NU>;

  // Inflation factor (Eq. 33) of each canopy at this time.
  static void update_inflation(const PrpsModel& model, double t, Ws& ws) {
    for (int i = 0; i < NC; ++i) {
      if (!model.inflation(i)) continue;
      const models::InflationSample s = model.inflation(i)->evaluate(t);
      CanopyInputs& in = ws.inputs.canopies[i];
      in.f_inf = s.factor;
      in.f_inf_rate_per_s = s.rate_per_s;
      in.stage = s.stage;
    }
  }

  // A canopy's mass properties from its model at the density of its CG, once the chain has
  // placed J2 and X_B3: the CG is at altitude h_J2 + Lcm x3 and Lcm depends on that density
  // (Eq. 17). One fixed-point pass: Lcm from the density at J2, then the density at J2 + Lcm
  // X_B3; the remaining error is dLcm/drho * drho/dh * dLcm, below 1e-6 m. The density gradient
  // of that sample serves the density rate at O3 (same order of approximation). Returns Lcm.
  static double update_canopy(const PrpsModel& model, int leg, const Kin& canopy_body, Ws& ws) {
    CanopyInputs& in = ws.inputs.canopies[leg];
    const models::CanopyModel& canopy = *model.canopy(leg);
    const double h_J2 = canopy_body.origin.r_N.x(), x3 = canopy_body.C_N_B(0, 0);
    const double rho_j2 = model.density(h_J2).density_kg_per_m3;
    const double lcm_guess = canopy.cm_distance_m(in.f_inf, rho_j2);
    const models::DensitySample at_cg = model.density(h_J2 + lcm_guess * x3);
    in.density_kg_per_m3 = at_cg.density_kg_per_m3;
    in.density_gradient_kg_per_m4 = at_cg.gradient_kg_per_m4;
    in.canopy = canopy.evaluate(in.f_inf, in.density_kg_per_m3);
    return in.canopy.cm_distance_m;
  }

  // Mass and inertia of a riser body at its length (Eq. 36) with the rate (MODEL.md 2).
  static void riser_inertia(const models::RiserParams& riser, double length_m, double rate_m_s,
                            multibody::BodyInertia& out) {
    out.mass_kg = riser.mass_kg;
    out.inertia_B = models::riser_inertia_B2(riser, length_m);
    out.inertia_rate_B = models::riser_inertia_rate_B2(riser, length_m, rate_m_s);
  }

  // Mass properties of every body at this state (Eqs. 34a, 36, 37-38).
  static void update_mass_properties(const PrpsModel& model, const Q& q, const U& u, Ws& ws) {
    const PrpsParams& p = model.params();
    multibody::BodyInertia& payload = ws.inertia[L::kPayloadBody];
    payload.mass_kg = p.payload.mass_kg;
    payload.inertia_B = p.payload.inertia_B1_kg_m2;
    if constexpr (L::kConfluence) {
      riser_inertia(p.confluence.riser, q[L::kConfluenceExtensionQ], u[L::kConfluenceExtension],
                    ws.inertia[L::kConfluenceBody]);
    }
    for (int i = 0; i < NC; ++i) {
      const LegParams& leg = p.legs[i];
      riser_inertia(leg.riser, q[L::riser_extension_q(i)], u[L::riser_extension(i)],
                    ws.inertia[L::riser_body(i)]);
      multibody::BodyInertia& canopy = ws.inertia[L::canopy_body(i)];
      if (!model.canopy(i)) {
        canopy.mass_kg = leg.parachute.mass_kg + leg.parachute.apparent_mass_kg;  // Eq. 34a
        canopy.inertia_B = leg.parachute.inertia_B3_kg_m2;
        continue;
      }
      // Eq. 34a: m3 + m3A (switch: + mI); the inertia of Eqs. 37-38 about O3.
      const models::CanopyProperties& c = ws.inputs.canopies[i].canopy;
      canopy.mass_kg = model.canopy(i)->parachute_mass_kg() + c.apparent_mass_kg +
                       (leg.parachute.included_mass_in_translation ? c.included_mass_kg : 0.0);
      canopy.inertia_B = Vec3(c.ixx_kg_m2, c.iyy_kg_m2, c.iyy_kg_m2).asDiagonal();
    }
  }

  // Rates of each canopy's mass properties (MODEL.md section 2) by the chain rule through the
  // canopy model's sensitivities: xdot = dx/df fdot + dx/drho rho_dot, rho_dot = drho/dh
  // hdot(O3). mdot acts on the air-relative velocity of O3 (Eq. 3's -mdot v with v = v_rel).
  static void update_mass_rates(const PrpsModel& model, Ws& ws) {
    for (int i = 0; i < NC; ++i) {
      CanopyInputs& in = ws.inputs.canopies[i];
      const auto& o3 = ws.kin[L::canopy_body(i)].cg;
      if (!model.canopy(i)) {
        in.density_rate_kg_per_m3_s = model.density(o3.r_N.x()).gradient_kg_per_m4 * o3.v_N.x();
        continue;
      }
      in.density_rate_kg_per_m3_s = in.density_gradient_kg_per_m4 * o3.v_N.x();
      multibody::BodyInertia& canopy = ws.inertia[L::canopy_body(i)];
      const models::CanopyProperties& c = in.canopy;
      const double fdot = in.f_inf_rate_per_s, rhodot = in.density_rate_kg_per_m3_s;
      double mdot = c.apparent_mass.rate(fdot, rhodot);
      if (model.leg(i).parachute.included_mass_in_translation) {
        mdot += c.included_mass.rate(fdot, rhodot);
      }
      const double iyy_dot = c.iyy.rate(fdot, rhodot);
      canopy.inertia_rate_B = Vec3(c.ixx.rate(fdot, rhodot), iyy_dot, iyy_dot).asDiagonal();
      canopy.mass_rate_kg_per_s = mdot;
      canopy.mass_rate_reference_velocity_N = in.wind_N;
      in.cg_distance_rate_m_per_s = c.cm_distance.rate(fdot, rhodot);
    }
  }

  // A force applied at a point of a body: the same force at the CG plus its moment, body frame.
  static multibody::BodyLoad load_at_point(const Vec3& force_N, const Vec3& point_N,
                                           const Kin& body) {
    multibody::BodyLoad load;
    load.force_N = force_N;
    load.moment_B = body.C_N_B.transpose() * (point_N - body.cg.r_N).cross(force_N);
    return load;
  }

  // Where the loads of one evaluation go: the body totals (ws.loads) always, the per-source
  // table (ws.load_by_source) for Fill::kAll. Each load is recorded and added as it is computed:
  // summing the table afterwards re-read every entry just stored (a store-to-load stall each)
  // and cost an eighth of a vacuum evaluation. The mass-rate report is not a load source of the
  // total: the core applies those terms through BodyInertia.
  struct LoadSink {
    Ws& ws;
    bool by_source;
    void add(int k, LoadSource source, const multibody::BodyLoad& load) const {
      if (by_source) ws.load_by_source[k][source] = load;
      ws.loads[k].force_N += load.force_N;
      ws.loads[k].moment_B += load.moment_B;
    }
  };

  // Air at the payload and canopy CGs: density (MODEL.md section 3) and wind (MODEL.md section
  // 4). The risers carry no aerodynamic load (Section 3.1), so they need no air.
  static void update_air(const PrpsModel& model, Ws& ws) {
    ModelInputs<NC>& in = ws.inputs;
    const double h1 = ws.kin[L::kPayloadBody].cg.r_N.x();
    in.density_payload_kg_per_m3 = model.density(h1).density_kg_per_m3;
    in.wind_payload_N = model.wind().velocity_N(h1);
    for (int i = 0; i < NC; ++i) {
      const double h = ws.kin[L::canopy_body(i)].cg.r_N.x();
      if (!model.canopy(i)) in.canopies[i].density_kg_per_m3 = model.density(h).density_kg_per_m3;
      in.canopies[i].wind_N = model.wind().velocity_N(h);
    }
  }

  // Wake shadowing (CLUSTERS.md section 2, optional): each canopy's Q in the wakes of the others,
  // taken about their contact spheres (centre and inflated radius) and their air-relative flow at
  // the CG; the ratios of several upstream canopies multiply.
  static void shadow_ratios(const PrpsModel& model, Ws& ws) {
    ModelInputs<NC>& in = ws.inputs;
    for (CanopyInputs& c : in.canopies) c.shadow_ratio = 1.0;
    const ContactOptions& options = model.params().contact;
    if (NC < 2 || !options.wake_shadowing) return;
    std::array<models::ContactBody, NC> bodies;
    for (int i = 0; i < NC; ++i) bodies[i] = contact_body(model, i, ws);
    models::WakeParams wake = model.params().aero.wake.value_or(models::WakeParams{});
    for (int j = 0; j < NC; ++j) {
      const Vec3 v_air_N = ws.kin[L::canopy_body(j)].cg.v_N - in.canopies[j].wind_N;
      const double speed = v_air_N.norm(), diameter = 2.0 * bodies[j].radius_m;
      if (!(speed > 0.0) || !(diameter > 0.0)) continue;
      const Vec3 downstream_N = -v_air_N / speed;  // the air leaves canopy j along -v_air
      wake.forebody_diameter_m = diameter;
      for (int i = 0; i < NC; ++i) {
        if (i == j) continue;
        const Vec3 d_N = bodies[i].centre_N - bodies[j].centre_N;
        const double z = d_N.dot(downstream_N);
        in.canopies[i].shadow_ratio *= models::shadow_dynamic_pressure_ratio(
            wake, bodies[i].radius_m, z, (d_N - z * downstream_N).norm(),
            options.shadow_length_diameters * diameter);
      }
    }
  }

  // Aerodynamic loads of the payload and every canopy (Eqs. 30-32, 39; MODEL.md section 4) as
  // loads at the CGs.
  static void aero_loads(const PrpsModel& model, const LoadSink& sink) {
    Ws& ws = sink.ws;
    const PrpsParams& p = model.params();
    ModelInputs<NC>& in = ws.inputs;
    in.aero_payload = models::AeroLoads{};
    in.aero_force_payload_N.setZero();
    const auto& b1 = ws.kin[L::kPayloadBody];
    const Vec3 v_air_O1_N = b1.cg.v_N - in.wind_payload_N;

    // Payload: velocity, density and moment reference at its CG; f = 1 (switch: f_inf).
    if (p.payload.aero) {
      models::AeroInput a;
      a.v_air_B_m_per_s = b1.C_N_B.transpose() * v_air_O1_N;
      a.w_B_rad_per_s = b1.w_NB_B;
      a.density_kg_per_m3 = in.density_payload_kg_per_m3;
      a.force_factor = p.aero.inflation_factor_on_payload ? in.canopies[0].f_inf : 1.0;
      in.aero_payload = models::aero_loads(*p.payload.aero, a);
      in.aero_force_payload_N = b1.C_N_B * in.aero_payload.force_B_N;
      sink.add(L::kPayloadBody, kAero, {in.aero_force_payload_N, in.aero_payload.moment_ref_B_Nm});
    }

    shadow_ratios(model, ws);
    // Each canopy: reference point J2 + L1 X_B3, velocity at the CG (option: at the reference
    // point), density at the CG, f = f_inf, wake of the forebody (and of the other canopies) on Q.
    for (int i = 0; i < NC; ++i) {
      CanopyInputs& c = in.canopies[i];
      c.aero = models::AeroLoads{};
      c.aero_force_N.setZero();
      c.wake_ratio = 1.0;
      const ParachuteParams& par = p.legs[i].parachute;
      if (!par.aero) continue;
      const auto& b3 = ws.kin[L::canopy_body(i)];
      const double l1 = par.reference_distance_m;
      const Vec3 r_ref_N = b3.origin.r_N + l1 * b3.C_N_B.col(0);
      Vec3 v_air_N = b3.cg.v_N - c.wind_N;
      if (p.aero.velocity_at_reference_point) {
        const Vec3 w_N = b3.C_N_B * b3.w_NB_B;
        v_air_N = b3.cg.v_N + w_N.cross(r_ref_N - b3.cg.r_N) - model.wind().velocity_N(r_ref_N.x());
      }
      if (p.aero.wake) {
        // Z: distance from the payload CG (wake origin) to the reference point, downstream
        // along the payload's air-relative flow (MODEL.md section 4).
        const double speed = v_air_O1_N.norm();
        const double z = speed > 0.0 ? -(r_ref_N - b1.cg.r_N).dot(v_air_O1_N) / speed : 0.0;
        const double radius = model.canopy(i) ? c.canopy.radius_m : 0.0;
        c.wake_ratio =
            models::wake_dynamic_pressure_ratio(*p.aero.wake, radius, z).dynamic_pressure_ratio;
      }
      c.wake_ratio *= c.shadow_ratio;
      models::AeroInput a;
      a.v_air_B_m_per_s = b3.C_N_B.transpose() * v_air_N;
      a.w_B_rad_per_s = b3.w_NB_B;
      a.density_kg_per_m3 = c.density_kg_per_m3;
      a.force_factor = c.f_inf * c.contact_drag_factor;
      a.dynamic_pressure_ratio = c.wake_ratio;
      c.aero = models::aero_loads(*par.aero, a);
      // M = M_ref + (r_ref - r_CG) x F about the CG (MODEL.md section 4).
      const Vec3 ref_from_cg_B = b3.C_N_B.transpose() * (r_ref_N - b3.cg.r_N);
      c.aero_force_N = b3.C_N_B * c.aero.force_B_N;
      sink.add(L::canopy_body(i), kAero,
               {c.aero_force_N, c.aero.moment_ref_B_Nm + ref_from_cg_B.cross(c.aero.force_B_N)});
    }
  }

  // Riser tensions (Eq. 27). Payload form: each riser pulls its attachment J1_i on B1 towards
  // J2_i and J2_i towards J1_i along its X axis, loads on the payload and the canopy. Confluence
  // form: the risers' inboard ends are the massless confluence point, so every riser spring
  // enters as -T on its own extension speed (ws.direct_force; exact, see WorkspaceOf).
  static void riser_loads(const PrpsModel& model, const Q& q, const U& u, const LoadSink& sink) {
    Ws& ws = sink.ws;
    const PrpsParams& p = model.params();
    if constexpr (L::kConfluence) {
      const int ext = L::kConfluenceExtension;
      ws.confluence_tension_N =
          models::riser_tension_N(p.confluence.riser, q[L::kConfluenceExtensionQ], u[ext]);
      ws.direct_force[ext] = -ws.confluence_tension_N;
    }
    for (int i = 0; i < NC; ++i) {
      const int ext = L::riser_extension(i);
      const double tension =
          models::riser_tension_N(p.legs[i].riser, q[L::riser_extension_q(i)], u[ext]);
      ws.riser_tension_N[i] = tension;
      if constexpr (L::kConfluence) {
        ws.direct_force[ext] = -tension;
      } else {
        const Kin& riser = ws.kin[L::riser_body(i)];
        const Kin& canopy = ws.kin[L::canopy_body(i)];
        const Vec3 f_on_payload_N = tension * riser.C_N_B.col(0);
        sink.add(L::kPayloadBody, kRiserForce,
                 load_at_point(f_on_payload_N, riser.origin.r_N, ws.kin[L::kPayloadBody]));
        sink.add(L::canopy_body(i), kRiserForce,
                 load_at_point(-f_on_payload_N, canopy.origin.r_N, canopy));
      }
    }
  }

  // A canopy as a contact sphere (CLUSTERS.md section 2): centre J2 + (L1 - h/2) X_B3, radius the
  // inflated one (canopy model) or contact_radius_m scaled by f_inf, q of the air at its CG.
  static models::ContactBody contact_body(const PrpsModel& model, int i, const Ws& ws) {
    const Kin& b = ws.kin[L::canopy_body(i)];
    const CanopyInputs& in = ws.inputs.canopies[i];
    const ParachuteParams& par = model.leg(i).parachute;
    models::ContactBody body;
    const double height = model.canopy(i) ? in.canopy.height_m : 0.0;
    body.radius_m = model.canopy(i) ? in.canopy.radius_m : in.f_inf * par.contact_radius_m;
    body.centre_N = b.origin.r_N + (par.reference_distance_m - 0.5 * height) * b.C_N_B.col(0);
    body.velocity_N = b.cg.v_N + b.w_NB_N.cross(body.centre_N - b.cg.r_N);
    body.dynamic_pressure_Pa = 0.5 * in.density_kg_per_m3 * (b.cg.v_N - in.wind_N).squaredNorm();
    body.mass_kg = ws.inertia[L::canopy_body(i)].mass_kg;
    return body;
  }

  // Canopy-canopy contact (CLUSTERS.md section 2): every overlapping pair pushes apart along the
  // line of centres, at the centres (equal and opposite), and loses drag area; the drag factors
  // are set before the aerodynamics uses them.
  static void contact_loads(const PrpsModel& model, const LoadSink& sink) {
    Ws& ws = sink.ws;
    ModelInputs<NC>& in = ws.inputs;
    in.contact_pairs = 0;
    in.min_contact_gap_m = 0.0;
    for (CanopyInputs& c : in.canopies) {
      c.contact_drag_factor = 1.0;
      c.contact_force_N.setZero();
    }
    if (NC < 2 || !model.params().contact.enabled) return;
    std::array<models::ContactBody, NC> bodies;
    for (int i = 0; i < NC; ++i) bodies[i] = contact_body(model, i, ws);
    bool first = true;
    for (int i = 0; i < NC; ++i) {
      for (int j = i + 1; j < NC; ++j) {
        const models::ContactPair pair =
            models::contact(model.params().contact.law, bodies[i], bodies[j]);
        in.min_contact_gap_m = first ? pair.gap_m : std::min(in.min_contact_gap_m, pair.gap_m);
        first = false;
        if (pair.gap_m >= 0.0) continue;
        ++in.contact_pairs;
        in.canopies[i].contact_drag_factor *= pair.drag_factor_i;
        in.canopies[j].contact_drag_factor *= pair.drag_factor_j;
        in.canopies[i].contact_force_N += pair.force_on_i_N;
        in.canopies[j].contact_force_N -= pair.force_on_i_N;
        sink.add(L::canopy_body(i), kContact,
                 load_at_point(pair.force_on_i_N, bodies[i].centre_N, ws.kin[L::canopy_body(i)]));
        sink.add(L::canopy_body(j), kContact,
                 load_at_point(-pair.force_on_i_N, bodies[j].centre_N, ws.kin[L::canopy_body(j)]));
      }
    }
  }

  // Deployment (MODEL.md section 4, Eqs. 28-29): while a slack riser pays out, its mass moves
  // from the payload at mdot = lambda Ldot; the generalized thrust F_GT = -mdot Ldot X_B2 retards
  // the canopy at J2 and F_ME = mdot (w1 x r_J1) acts on the payload at J1 (M_ME = r_J1 x F_ME).
  static void deployment_loads(const PrpsModel& model, const Q& q, const U& u,
                               const LoadSink& sink) {
    Ws& ws = sink.ws;
    for (int i = 0; i < NC; ++i) {
      const LegParams& leg = model.leg(i);
      CanopyInputs& in = ws.inputs.canopies[i];
      in.transfer_mass_rate_kg_per_s = 0.0;
      if (!leg.deployment.enabled) continue;
      const double l_dot = u[L::riser_extension(i)];
      if (!(q[L::riser_extension_q(i)] < leg.riser.unstretched_length_m && l_dot > 0.0)) continue;
      const double mdot = leg.deployment.mass_per_length_kg_per_m * l_dot;
      in.transfer_mass_rate_kg_per_s = mdot;
      const Kin& riser = ws.kin[L::riser_body(i)];
      const Kin& canopy = ws.kin[L::canopy_body(i)];
      const Vec3 f_gt_N = -mdot * l_dot * riser.C_N_B.col(0);
      sink.add(L::canopy_body(i), kThrust, load_at_point(f_gt_N, canopy.origin.r_N, canopy));
      const auto& b1 = ws.kin[L::kPayloadBody];
      const Vec3 f_me_B1 = mdot * b1.w_NB_B.cross(leg.r_J1_O1_B1_m);
      sink.add(L::kPayloadBody, kMassEjection,
               load_at_point(b1.C_N_B * f_me_B1, riser.origin.r_N, b1));
    }
  }

  // The -mdot (v - v_air) and -Idot omega terms the core applies for the payload and the
  // canopies (Eq. 3), for the `mass_rate` report only.
  static void mass_rate_report(Ws& ws) {
    const auto report = [&ws](int k) {
      const multibody::BodyInertia& in = ws.inertia[k];
      multibody::BodyLoad& l = ws.load_by_source[k][kMassRate];
      l.force_N = -in.mass_rate_kg_per_s * (ws.kin[k].cg.v_N - in.mass_rate_reference_velocity_N);
      l.moment_B = -in.inertia_rate_B * ws.kin[k].w_NB_B;
    };
    report(L::kPayloadBody);
    for (int i = 0; i < NC; ++i) report(L::canopy_body(i));
  }

  // Every active load of Eqs. 23-32 from the current kinematics: the one place where the model
  // inputs (air, wind, inflation, mass rates) are filled and the force models called.
  static void compute_loads(const PrpsModel& model, const Q& q, const U& u, Ws& ws, Fill fill) {
    const LoadSink sink{ws, fill == Fill::kAll};
    if (sink.by_source) {
      for (auto& body : ws.load_by_source) body.fill(multibody::BodyLoad{});
    }
    ws.loads.fill(multibody::BodyLoad{});
    update_air(model, ws);
    update_mass_rates(model, ws);

    // Gravity (Eq. 26) on each body's own mass: the apparent mass is not weighed (MODEL.md 3).
    for (int k = 0; k < NB; ++k) sink.add(k, kGravity, {model.weight_N(k), Vec3::Zero()});

    riser_loads(model, q, u, sink);
    contact_loads(model, sink);
    aero_loads(model, sink);
    deployment_loads(model, q, u, sink);
    if (sink.by_source) mass_rate_report(ws);
  }

  // Kinematic differential equations qdot = N(q) u (MODEL.md section 1). The payload's Euler
  // rates invert its joint partial matrix; the joint angles and positions are driven by their
  // speeds. With quaternion attitude (issue 14) every quaternion turns at 1/2 q (x) (0, omega)
  // (math/quaternion.hpp), never singular, and every other coordinate is driven by its speed.
  static void kinematic_equations(double t, const Q& q, const U& u, Ws& ws) {
    if constexpr (L::kQuaternion) {
      math::static_for<0, NU>([&](auto sc) {
        constexpr int s = decltype(sc)::value;
        if constexpr (!L::is_quaternion_speed(s)) ws.qdot[L::q_of(s)] = u[s];
      });
      const auto turn = [&](int speed) {
        const int c = L::q_of(speed);
        math::quaternion_rate(q.data() + c, u.template segment<3>(speed), ws.qdot.data() + c);
      };
      turn(L::kPayloadRotation);
      for (int i = 0; i < NC; ++i) turn(L::canopy_rotation(i));
    } else {
      euler_kinematic_equations(t, q, u, ws);
    }
  }

  // The Euler form: the payload's Y-Z-X rates from its body rates (Eq. 11a inverted).
  static void euler_kinematic_equations(double t, const Q& q, const U& u, Ws& ws) {
    constexpr int r = L::kPayloadRotation;
    // Sines and cosines of the payload's Euler angles, from the chain (Y, Z, X order).
    const multibody::EulerJointState& attitude = ws.kin[L::kPayloadBody].joint;
    const double cos_psi = attitude.cos_angle[1];
    if (std::abs(cos_psi) < PrpsModel::kEulerSingularityCos) {
      throw DynamicsError(fmt::format(
          "payload attitude singularity at t = {:.6f} s: psi_pay = {:.6f} deg is at +-90 deg, "
          "where the Y-Z-X Euler angles of the payload (Eq. 4) are undefined",
          t, q[L::q_of(r) + 1] * kRadToDeg));
    }
    const double s_phi = attitude.sin_angle[2], c_phi = attitude.cos_angle[2];
    const double pitch_rate_body = u[r + 1] * c_phi - u[r + 2] * s_phi;
    ws.qdot = u;
    ws.qdot[r] = pitch_rate_body / cos_psi;
    ws.qdot[r + 1] = u[r + 1] * s_phi + u[r + 2] * c_phi;
    ws.qdot[r + 2] = u[r] - attitude.sin_angle[1] / cos_psi * pitch_rate_body;
  }

  static void prepare(const PrpsModel& model, double t, const Q& q, const U& u, Ws& ws, Fill fill) {
    update_inflation(model, t, ws);
    const multibody::ChainGeometry<kMaxBodies>& g = model.geometry();
    math::static_for<0, NB>([&](auto kc) {
      constexpr int k = decltype(kc)::value;
      ws.geometry.cg_offset_B[k] = g.cg_offset_B[k];
      ws.geometry.attachment_offset_B[k] = g.attachment_offset_B[k];
    });
    multibody::evaluate_chain<L::kTopology>(
        ws.geometry, q, u, ws.kin, [&](int k, const Kin& body, Vec3& cg_offset_B) {
          const int leg = (k - L::kFirstLegBody) / 2;
          if (k >= L::kFirstLegBody && k == L::canopy_body(leg) && model.canopy(leg)) {
            cg_offset_B = Vec3(update_canopy(model, leg, body, ws), 0, 0);
          }
        });
    kinematic_equations(t, q, u, ws);
    update_mass_properties(model, q, u, ws);
    compute_loads(model, q, u, ws, fill);
  }

  // A rigid riser (MODEL.md 4, switch) holds its length: its extension speed is prescribed.
  static bool is_rigid(const PrpsModel& model, int extension) {
    const PrpsParams& p = model.params();
    if constexpr (L::kConfluence) {
      if (extension == L::kConfluenceExtension) {
        return p.confluence.riser.law == models::RiserLaw::kRigid;
      }
    }
    return p.legs[extension - L::kFirstLegExtension].riser.law == models::RiserLaw::kRigid;
  }

  static void evaluate(const PrpsModel& model, double t, const Q& q, const U& u, Ws& ws,
                       Fill fill) {
    prepare(model, t, q, u, ws, fill);
    multibody::assemble_mass_matrix<L::kTopology>(
        ws.kin, ws.inertia, ws.kane.mass_matrix,
        fill == Fill::kAll ? multibody::Triangle::kFull : multibody::Triangle::kUpper);
    multibody::assemble_rhs<L::kTopology>(ws.kin, ws.inertia, ws.loads, ws.kane.rhs);
    if constexpr (L::kConfluence) ws.kane.rhs += ws.direct_force;
    if (!model.any_rigid_riser()) {
      ws.udot = multibody::solve_udot<L::kTopology>(ws.kane);
      return;
    }
    constexpr int first_ext = L::kConfluence ? L::kConfluenceExtension : L::kFirstLegExtension;
    // Rigid risers: each such L is prescribed (Ldot = 0), so its equation becomes Lddot = 0; the
    // removed row's residual is the constraint tension, the only generalized force along L. Row
    // and column go together (the column multiplies Lddot = 0) so the system stays symmetric.
    multibody::KaneSystem<NU> constrained = ws.kane;
    for (int e = first_ext; e < NU; ++e) {
      if (!is_rigid(model, e)) continue;
      constrained.mass_matrix.row(e).setZero();
      constrained.mass_matrix.col(e).setZero();
      constrained.mass_matrix(e, e) = 1.0;
      constrained.rhs[e] = 0.0;
    }
    ws.udot = multibody::solve_udot<L::kTopology>(constrained);
    const Mat<NU, NU> M = ws.kane.mass_matrix.template selfadjointView<Eigen::Upper>();
    for (int e = first_ext; e < NU; ++e) {
      if (!is_rigid(model, e)) continue;
      const double tension = ws.kane.rhs[e] - M.col(e).dot(ws.udot);
      if (L::kConfluence && e == L::kConfluenceExtension) {
        ws.confluence_tension_N = tension;
      } else {
        ws.riser_tension_N[e - L::kFirstLegExtension] = tension;
      }
    }
  }

  static void derivatives(const PrpsModel& model, double t, const Vec<L::kNy>& y, Vec<L::kNy>& dydt,
                          Ws& ws) {
    // A stage state that has already blown up has no equations of motion (the models reject NaN
    // altitudes); answer NaN so the integrator stops with its non-finite diagnosis
    // ("diverged"). x - x is 0 for every finite x and NaN for an infinity or NaN, so one
    // vectorized sum checks every entry (allFinite tested them one by one: 120 instructions
    // per evaluation).
    if (!((y - y).sum() == 0.0)) {
      dydt.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    evaluate(model, t, y.template head<L::kNq>(), y.template tail<NU>(), ws, Fill::kDynamics);
    dydt.template head<L::kNq>() = ws.qdot;
    dydt.template tail<NU>() = ws.udot;
  }

  static Energy energy(const PrpsModel& model, const U& u, const Ws& ws) {
    const PrpsParams& p = model.params();
    Energy e;
    e.kinetic_J = 0.5 * u.dot(ws.kane.mass_matrix * u);
    for (int k = 0; k < NB; ++k) e.gravity_J -= model.weight_N(k).x() * ws.kin[k].cg.r_N.x();
    // Strain energy of the spring part of Eq. 27 (the damper dissipates), from the distance
    // between each riser's ends.
    if constexpr (L::kConfluence) {
      e.strain_J += models::riser_strain_energy_J(
          p.confluence.riser,
          (ws.kin[L::riser_body(0)].origin.r_N - ws.kin[L::kConfluenceBody].origin.r_N).norm());
    }
    for (int i = 0; i < NC; ++i) {
      e.strain_J += models::riser_strain_energy_J(
          p.legs[i].riser,
          (ws.kin[L::canopy_body(i)].origin.r_N - ws.kin[L::riser_body(i)].origin.r_N).norm());
    }
    return e;
  }

  static Momentum momentum(const Ws& ws) {
    Momentum h;
    double mass = 0.0;
    for (int k = 0; k < NB; ++k) {
      mass += ws.inertia[k].mass_kg;
      h.r_cm_N += ws.inertia[k].mass_kg * ws.kin[k].cg.r_N;
      h.linear_N += ws.inertia[k].mass_kg * ws.kin[k].cg.v_N;
    }
    h.r_cm_N /= mass;
    for (int k = 0; k < NB; ++k) {
      const auto& b = ws.kin[k];
      h.angular_about_cm_N += b.C_N_B * (ws.inertia[k].inertia_B * b.w_NB_B) +
                              ws.inertia[k].mass_kg * (b.cg.r_N - h.r_cm_N).cross(b.cg.v_N);
    }
    return h;
  }
};

}  // namespace prps::system::detail

namespace prps::system {

template <class L>
void Equations<L>::prepare(const PrpsModel& model, double t, const Q& q, const U& u,
                           WorkspaceOf<L>& ws, Fill fill) {
  detail::EquationsImpl<L>::prepare(model, t, q, u, ws, fill);
}
template <class L>
void Equations<L>::evaluate(const PrpsModel& model, double t, const Q& q, const U& u,
                            WorkspaceOf<L>& ws, Fill fill) {
  detail::EquationsImpl<L>::evaluate(model, t, q, u, ws, fill);
}
template <class L>
void Equations<L>::derivatives(const PrpsModel& model, double t, const Y& y, Y& dydt,
                               WorkspaceOf<L>& ws) {
  detail::EquationsImpl<L>::derivatives(model, t, y, dydt, ws);
}
template <class L>
Energy Equations<L>::energy(const PrpsModel& model, const U& u, const WorkspaceOf<L>& ws) {
  return detail::EquationsImpl<L>::energy(model, u, ws);
}
template <class L>
Momentum Equations<L>::momentum(const WorkspaceOf<L>& ws) {
  return detail::EquationsImpl<L>::momentum(ws);
}

}  // namespace prps::system
