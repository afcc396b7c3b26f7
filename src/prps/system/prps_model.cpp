#include "prps/system/prps_model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

namespace prps::system {

using multibody::Axis;
using multibody::BodySpec;
using multibody::JointSpec;

multibody::ChainTopology<kNu, kNb> make_prps_topology() {
  multibody::ChainTopology<kNu, kNb> topo;

  // Payload: free body, attitude N -> B1 by Y (theta), Z (psi), X (phi) (Eq. 4); rates in B1,
  // CG velocity in N (Eq. 8).
  BodySpec& payload = topo.bodies[kPayload];
  payload.joint.kind = JointSpec::Kind::kFree;
  payload.joint.rotation = {{Axis::kY, Axis::kZ, Axis::kX}, 3};
  payload.joint.angle_index = kThetaPay;
  payload.joint.rate_index = kThetaPay;  // p, q, r occupy u[0..2]
  payload.joint.position_index = kX0;
  payload.joint.velocity_index = kX0;

  // Riser: universal joint at J1, B1 -> B2 by Y then Z (Eq. 5); its CG at L/2 along X_B2 (Eq. 16).
  BodySpec& riser = topo.bodies[kRiser];
  riser.joint.kind = JointSpec::Kind::kEuler;
  riser.joint.rotation = {{Axis::kY, Axis::kZ, Axis::kX}, 2};
  riser.joint.angle_index = kThetaRiser;
  riser.joint.rate_index = kThetaRiser;
  riser.joint.parent = kPayload;
  riser.cg = {kLRiser, Vec3::UnitX(), 0.5};

  // Parachute: spherical joint at J2 = J1 + L X_B2, B2 -> B3 by Y, X, Z (Eq. 6); CG at Lcm along
  // X_B3 (Eq. 17, geometry set per evaluation).
  BodySpec& parachute = topo.bodies[kParachute];
  parachute.joint.kind = JointSpec::Kind::kEuler;
  parachute.joint.rotation = {{Axis::kY, Axis::kX, Axis::kZ}, 3};
  parachute.joint.angle_index = kThetaPar;
  parachute.joint.rate_index = kThetaPar;
  parachute.joint.parent = kRiser;
  parachute.joint.attachment = {kLRiser, Vec3::UnitX(), 1.0};
  return topo;
}

PrpsModel::PrpsModel(const PrpsParams& params)
    : params_(params), topology_(make_prps_topology()) {}

namespace {

// Mass properties of every body at this state (Eqs. 34a, 36).
void update_mass_properties(const PrpsParams& p, const QVec& q, const UVec& u, Workspace& ws) {
  multibody::BodyInertia& payload = ws.inertia[kPayload];
  payload.mass_kg = p.payload.mass_kg;
  payload.inertia_B = p.payload.inertia_B1_kg_m2;

  multibody::BodyInertia& riser = ws.inertia[kRiser];
  riser.mass_kg = p.riser.mass_kg;
  riser.inertia_B = models::riser_inertia_B2(p.riser, q[kLRiser]);
  riser.inertia_rate_B = models::riser_inertia_rate_B2(p.riser, q[kLRiser], u[kLRiser]);

  multibody::BodyInertia& parachute = ws.inertia[kParachute];
  parachute.mass_kg = p.parachute.mass_kg + p.parachute.apparent_mass_kg;  // Eq. 34a
  parachute.inertia_B = p.parachute.inertia_B3_kg_m2;
}

// Point offsets that are not carried by the riser extension (Eqs. 15-17).
void update_geometry(const PrpsParams& p, Workspace& ws) {
  ws.geometry.cg_offset_B = {Vec3::Zero(), Vec3::Zero(), Vec3(p.parachute.cg_distance_m, 0, 0)};
  ws.geometry.attachment_offset_B = {Vec3::Zero(), p.payload.r_J1_O1_B1_m, Vec3::Zero()};
}

// A force applied at a point of a body: the same force at the CG plus its moment, body frame.
multibody::BodyLoad load_at_point(const Vec3& force_N, const Vec3& point_N,
                                  const multibody::BodyKinematics<kNu>& body) {
  multibody::BodyLoad load;
  load.force_N = force_N;
  load.moment_B = body.C_N_B.transpose() * (point_N - body.cg.r_N).cross(force_N);
  return load;
}

// Every active load of Eqs. 23-27 from the current kinematics; the one place model inputs are set.
void compute_loads(const PrpsParams& p, const QVec& q, const UVec& u, Workspace& ws) {
  for (auto& body : ws.load_by_source) body.fill(multibody::BodyLoad{});

  // Gravity (Eq. 26) on each body's own mass: the apparent mass is not weighed (MODEL.md 3).
  const double g = p.environment.gravity_m_per_s2;
  ws.load_by_source[kPayload][kGravity].force_N = Vec3(-p.payload.mass_kg * g, 0, 0);
  ws.load_by_source[kRiser][kGravity].force_N = Vec3(-p.riser.mass_kg * g, 0, 0);
  ws.load_by_source[kParachute][kGravity].force_N = Vec3(-p.parachute.mass_kg * g, 0, 0);

  // Riser tension (Eq. 27) pulls J1 towards J2 and J2 towards J1 along X_B2.
  ws.riser_tension_N = models::riser_tension_N(p.riser, q[kLRiser], u[kLRiser]);
  const Vec3 x_B2_N = ws.kin[kRiser].C_N_B.col(0);
  const Vec3 f_on_payload_N = ws.riser_tension_N * x_B2_N;
  ws.load_by_source[kPayload][kRiserForce] =
      load_at_point(f_on_payload_N, ws.kin[kRiser].origin.r_N, ws.kin[kPayload]);
  ws.load_by_source[kParachute][kRiserForce] =
      load_at_point(-f_on_payload_N, ws.kin[kParachute].origin.r_N, ws.kin[kParachute]);

  // Totals per body.
  for (int k = 0; k < kNb; ++k) {
    ws.loads[k] = multibody::BodyLoad{};
    for (const auto& l : ws.load_by_source[k]) {
      ws.loads[k].force_N += l.force_N;
      ws.loads[k].moment_B += l.moment_B;
    }
  }
}

// Kinematic differential equations qdot = N(q) u (MODEL.md section 1). The payload's Euler rates
// invert its joint partial matrix; the joint angles and positions are driven by their speeds.
void kinematic_equations(double t, const QVec& q, const UVec& u, Workspace& ws) {
  const double cos_psi = std::cos(q[kPsiPay]);
  if (std::abs(cos_psi) < PrpsModel::kEulerSingularityCos) {
    throw DynamicsError(fmt::format(
        "payload attitude singularity at t = {:.6f} s: psi_pay = {:.6f} deg is at +-90 deg, where "
        "the Y-Z-X Euler angles of the payload (Eq. 4) are undefined",
        t, q[kPsiPay] * kRadToDeg));
  }
  const double s_phi = std::sin(q[kPhiPay]), c_phi = std::cos(q[kPhiPay]);
  const double pitch_rate_body = u[kThetaPay + 1] * c_phi - u[kThetaPay + 2] * s_phi;
  ws.qdot = u;
  ws.qdot[kThetaPay] = pitch_rate_body / cos_psi;
  ws.qdot[kPsiPay] = u[kThetaPay + 1] * s_phi + u[kThetaPay + 2] * c_phi;
  ws.qdot[kPhiPay] = u[kThetaPay] - std::tan(q[kPsiPay]) * pitch_rate_body;
}

}  // namespace

void prepare(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws) {
  const PrpsParams& p = model.params();
  kinematic_equations(t, q, u, ws);
  update_mass_properties(p, q, u, ws);
  update_geometry(p, ws);
  multibody::evaluate_chain<kNu, kNb>(model.topology(), ws.geometry, q, u, ws.kin);
  compute_loads(p, q, u, ws);
}

void evaluate(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws) {
  const PrpsParams& p = model.params();
  prepare(model, t, q, u, ws);
  multibody::assemble_mass_matrix<kNu, kNb>(ws.kin, ws.inertia, ws.kane.mass_matrix);
  multibody::assemble_rhs<kNu, kNb>(ws.kin, ws.inertia, ws.loads, ws.kane.rhs);
  if (p.riser.law == models::RiserLaw::kRigid) {
    // Rigid riser: L is prescribed (Ldot = 0), so its equation becomes Lddot = 0; the removed
    // row's residual is the constraint tension, the only generalized force along L.
    multibody::KaneSystem<kNu> constrained = ws.kane;
    constrained.mass_matrix.row(kLRiser).setZero();
    constrained.mass_matrix(kLRiser, kLRiser) = 1.0;
    constrained.rhs[kLRiser] = 0.0;
    ws.udot = multibody::solve_udot<kNu>(constrained);
    ws.riser_tension_N = ws.kane.rhs[kLRiser] - ws.kane.mass_matrix.row(kLRiser).dot(ws.udot);
  } else {
    ws.udot = multibody::solve_udot<kNu>(ws.kane);
  }
}

void derivatives(const PrpsModel& model, double t, const YVec& y, YVec& dydt, Workspace& ws) {
  evaluate(model, t, y.head<kNq>(), y.tail<kNu>(), ws);
  dydt.head<kNq>() = ws.qdot;
  dydt.tail<kNu>() = ws.udot;
}

Energy energy(const PrpsModel& model, const UVec& u, const Workspace& ws) {
  const PrpsParams& p = model.params();
  Energy e;
  e.kinetic_J = 0.5 * u.dot(ws.kane.mass_matrix * u);
  const double g = p.environment.gravity_m_per_s2;
  e.gravity_J = g * (p.payload.mass_kg * ws.kin[kPayload].cg.r_N.x() +
                     p.riser.mass_kg * ws.kin[kRiser].cg.r_N.x() +
                     p.parachute.mass_kg * ws.kin[kParachute].cg.r_N.x());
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
