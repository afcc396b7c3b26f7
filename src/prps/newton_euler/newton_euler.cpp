#include "prps/newton_euler/newton_euler.hpp"

#include <cmath>

#include <Eigen/LU>

#include "prps/math/rotations.hpp"
#include "prps/newton_euler/newton_euler_terms.hpp"

namespace prps::newton_euler {

using system::kLRiser;
using system::kNu;
using system::kParachute;
using system::kPayload;
using system::kRiser;

namespace {

// The shared pieces (newton_euler_terms.hpp) at the paper's 12 speeds.
using Affine = detail::Affine<kNu>;
using detail::body_equations;
using detail::child_angular_acceleration;
using detail::JointRates;
using detail::point_acceleration;
using detail::spherical_joint;
using detail::universal_joint;

}  // namespace

void evaluate(const system::PrpsModel& model, double t, const system::QVec& q,
              const system::UVec& u, Workspace& ws) {
  system::prepare<system::PaperLayout>(model, t, q, u, ws.prep);
  solve_prepared(model, q, u, ws);
}

void solve_prepared(const system::PrpsModel& model, const system::QVec& q, const system::UVec& u,
                    Workspace& ws) {
  system::Workspace& p = ws.prep;
  const auto& k1 = p.kin[kPayload];
  const auto& k2 = p.kin[kRiser];
  const auto& k3 = p.kin[kParachute];
  const Mat3& C_N_B1 = k1.C_N_B;
  const Mat3& C_N_B2 = k2.C_N_B;
  const Mat3& C_N_B3 = k3.C_N_B;
  const Mat3 C_B2_B1 = C_N_B2.transpose() * C_N_B1;
  const Mat3 C_B3_B2 = C_N_B3.transpose() * C_N_B2;
  const Vec3 w_NB1_N = C_N_B1 * k1.w_NB_B;
  const Vec3 w_NB2_N = C_N_B2 * k2.w_NB_B;
  const Vec3 w_NB3_N = C_N_B3 * k3.w_NB_B;

  // Payload: body rates and CG velocity are speeds, so alpha_B1 = (pdot, qdot, rdot) and
  // a_O1 = (vx0dot, vy0dot, vz0dot) (Eqs. 7-8).
  Affine alpha_B1, a_NO1_N;
  alpha_B1.J.middleCols<3>(system::kThetaPay).setIdentity();
  a_NO1_N.J.middleCols<3>(system::kX0).setIdentity();

  // Riser through the universal joint (Eqs. 5, 10, 14b).
  const JointRates j2 =
      universal_joint(q[system::kPsiRiser], u[system::kThetaRiser], u[system::kPsiRiser]);
  const Vec3 w_B1B2_B2 = j2.G.leftCols<2>() * u.segment<2>(system::kThetaRiser);
  const Affine alpha_B2 = child_angular_acceleration(alpha_B1, C_B2_B1, k1.w_NB_B, j2, w_B1B2_B2,
                                                     system::kThetaRiser, 2);

  // Parachute through the spherical joint (Eqs. 6, 10, 14d).
  const Vec3 par_rates = u.segment<3>(system::kThetaPar);
  const JointRates j3 = spherical_joint(q[system::kPhiPar], q[system::kPsiPar], par_rates);
  const Vec3 w_B2B3_B3 = j3.G * par_rates;
  const Affine alpha_B3 =
      child_angular_acceleration(alpha_B2, C_B3_B2, k2.w_NB_B, j3, w_B2B3_B3, system::kThetaPar, 3);

  // J1 on the payload; O2 and J2 on the lengthening riser: the Ldot terms are the riser-extension
  // Coriolis terms of Eq. 21 (w2 x Ldot X_B2 at O2 with half the lever, twice at J2) and Lddot
  // enters along X_B2 with the lever's share (1/2 at O2, 1 at J2; Eq. 16).
  const Vec3 x_B2_N = C_N_B2.col(0);
  const Vec3 r_J1_O1_N = k2.origin.r_N - k1.cg.r_N;
  const Vec3 r_J2_J1_N = k3.origin.r_N - k2.origin.r_N;
  const Vec3 r_O2_J1_N = k2.cg.r_N - k2.origin.r_N;
  const Vec3 r_O3_J2_N = k3.cg.r_N - k3.origin.r_N;
  const Vec3 ext_rate_N = u[kLRiser] * x_B2_N;
  const Affine a_NJ1_N =
      point_acceleration(a_NO1_N, alpha_B1, C_N_B1, w_NB1_N, r_J1_O1_N, Vec3::Zero());
  Affine a_NO2_N =
      point_acceleration(a_NJ1_N, alpha_B2, C_N_B2, w_NB2_N, r_O2_J1_N, 0.5 * ext_rate_N);
  a_NO2_N.J.col(kLRiser) += 0.5 * x_B2_N;
  Affine a_NJ2_N = point_acceleration(a_NJ1_N, alpha_B2, C_N_B2, w_NB2_N, r_J2_J1_N, ext_rate_N);
  a_NJ2_N.J.col(kLRiser) += x_B2_N;
  const Affine a_NO3_N =
      point_acceleration(a_NJ2_N, alpha_B3, C_N_B3, w_NB3_N, r_O3_J2_N, Vec3::Zero());

  // Body equations with the active loads and variable-mass terms (rows 0-5 payload, 6-11 riser,
  // 12-17 parachute).
  Mat<kNz, kNz>& A = ws.A;
  Vec<kNz>& b = ws.b;
  A.setZero();
  body_equations<kNu>(p.inertia[kPayload], p.loads[kPayload], k1, a_NO1_N, alpha_B1, 0, A, b);
  body_equations<kNu>(p.inertia[kRiser], p.loads[kRiser], k2, a_NO2_N, alpha_B2, 6, A, b);
  body_equations<kNu>(p.inertia[kParachute], p.loads[kParachute], k3, a_NO3_N, alpha_B3, 12, A, b);

  // Joint reactions, moved to the left side. J1: the riser gets F_J1 and mu n, the payload the
  // opposite; J2: the parachute gets F_J2, the riser the opposite. Moments about each CG.
  const Vec3 n_N = C_N_B1.col(1).cross(C_N_B2.col(2));  // Y_B1 x Z_B2, unit (the axes are normal)
  const Mat3 I3 = Mat3::Identity();
  A.block<3, 3>(0, kForceJ1) = I3;
  A.block<3, 3>(3, kForceJ1) = C_N_B1.transpose() * math::skew(r_J1_O1_N);
  A.block<3, 1>(3, kCoupleJ1) = C_N_B1.transpose() * n_N;
  A.block<3, 3>(6, kForceJ1) = -I3;
  A.block<3, 3>(6, kForceJ2) = I3;
  const Mat3 arm_O2_x = C_N_B2.transpose() * math::skew(r_O2_J1_N);
  A.block<3, 3>(9, kForceJ1) = arm_O2_x;  // -(r_J1 - r_O2) x F_J1
  A.block<3, 3>(9, kForceJ2) = C_N_B2.transpose() * math::skew(r_J2_J1_N - r_O2_J1_N);
  A.block<3, 1>(9, kCoupleJ1) = -C_N_B2.transpose() * n_N;
  A.block<3, 3>(12, kForceJ2) = -I3;
  A.block<3, 3>(15, kForceJ2) = C_N_B3.transpose() * math::skew(r_O3_J2_N);

  // Riser-length relation (see the header): no work on the ends' sliding, or Lddot = 0 if rigid.
  const bool rigid = model.leg(0).riser.law == models::RiserLaw::kRigid;
  if (rigid) {
    A.col(kLRiser).setZero();
    A(18, kLRiser) = 1.0;
  } else {
    A.block<1, 3>(18, kForceJ1) = x_B2_N.transpose();
    A.block<1, 3>(18, kForceJ2) = x_B2_N.transpose();
  }
  b[18] = 0.0;

  // One solve for accelerations and reactions (LU with partial pivoting, MODEL.md 2).
  ws.z = Eigen::PartialPivLU<Mat<kNz, kNz>>(A).solve(b);
  if (rigid) ws.z[kLRiser] = 0.0;  // its column was removed: exactly zero, like the Kane path
  ws.udot = ws.z.head<kNu>();
  ws.prep.udot = ws.udot;  // the shared workspace reports the accelerations too (metrics, rows)
  JointReactions& r = ws.reactions;
  r.f_J1_N = ws.z.segment<3>(kForceJ1);
  r.couple_J1_Nm = ws.z[kCoupleJ1];
  r.axis_J1_N = n_N;
  r.m_J1_N = r.couple_J1_Nm * n_N;
  r.f_J2_N = ws.z.segment<3>(kForceJ2);
  // A rigid riser's tension is its axial reaction: it pulls the payload by -F_J1 and the
  // parachute by F_J2 towards each other (the mean of the two, equal up to the riser's inertia).
  if (rigid) p.riser_tension_N[0] = -0.5 * x_B2_N.dot(r.f_J1_N + r.f_J2_N);
}

void derivatives(const system::PrpsModel& model, double t, const system::YVec& y,
                 system::YVec& dydt, Workspace& ws) {
  evaluate(model, t, y.head<system::kNq>(), y.tail<kNu>(), ws);
  dydt.head<system::kNq>() = ws.prep.qdot;
  dydt.tail<kNu>() = ws.udot;
}

double kinetic_energy_J(const system::Workspace& ws) {
  double e = 0.0;
  for (int k = 0; k < system::kNb; ++k) {
    const Vec3& w = ws.kin[k].w_NB_B;
    e += 0.5 * ws.inertia[k].mass_kg * ws.kin[k].cg.v_N.squaredNorm() +
         0.5 * w.dot(ws.inertia[k].inertia_B * w);
  }
  return e;
}

}  // namespace prps::newton_euler
