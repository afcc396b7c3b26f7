#pragma once
// The PRPS equations of motion written the Newton-Euler way (Ibrahim & Engdahl 1974, Fallon 1991),
// independent of the Kane pipeline: the cross-check of the paper's Fig. 2 and the baseline of its
// Table 4.
//
// Each body gets its translational equation in N and its rotational (Euler) equation about its CG
// in its own frame, with the variable-mass terms the Kane side carries (Eq. 3: -Idot w, -mdot v):
//
//   m_k a_Ok = F_k - mdot_k (v_Ok - v_ref,k) + (joint forces on k)
//   I_k alpha_k + Idot_k w_k + w_k x I_k w_k = M_k + (moments of the joint forces and couples)
//
// The joint reactions are explicit unknowns: the force F_J1 and the constraint couple mu n of the
// universal joint at J1 (n = Y_B1 x Z_B2, the one direction a Y-Z joint cannot turn about), and the
// force F_J2 of the spherical joint at J2. The body accelerations are written in terms of udot
// through the joints' own acceleration relations (centripetal, Coriolis and the riser-extension
// Coriolis terms of Eq. 21), so the unknowns are z = [udot (12), F_J1 (3), mu (1), F_J2 (3)] and
// the 18 body equations plus one riser-length relation form one 19 x 19 linear system.
//
// The riser-length relation: the riser is a rigid rod whose CG stays at the middle (Eq. 16), so
// its ends slide by Ldot/2 relative to it; the joints do no work on that sliding, which gives
// F_J1 . X_B2 + F_J2 . X_B2 = 0 (the axial spring force is an active load between payload and
// parachute). A rigid riser (MODEL.md 4, switch) replaces it by Lddot = 0 and the axial reaction
// becomes the riser tension.
//
// Shared with the Kane path: system::prepare() (kinematic equations, positions, velocities, angular
// velocities, attitudes, mass properties and loads). Not shared: partial velocities, remainder
// accelerations, the mass matrix and the Kane solve.
#include "prps/math/types.hpp"
#include "prps/system/prps_model.hpp"
#include "prps/system/state_layout.hpp"

namespace prps::newton_euler {

/// Unknowns of the Newton-Euler system: udot, then the joint reactions.
inline constexpr int kForceJ1 = system::kNu;    // F_J1 in N: force of the payload on the riser
inline constexpr int kCoupleJ1 = kForceJ1 + 3;  // mu: couple of the payload on the riser along n
inline constexpr int kForceJ2 = kCoupleJ1 + 1;  // F_J2 in N: force of the riser on the parachute
inline constexpr int kNz = kForceJ2 + 3;        // 19 unknowns and equations

/// Joint reactions at one state: what structural engineers size the joints and riser for.
/// Each acts on the outboard body; the inboard body feels the opposite.
struct JointReactions {
  Vec3 f_J1_N = Vec3::Zero();      // force of the payload on the riser at J1, in N [N]
  Vec3 m_J1_N = Vec3::Zero();      // constraint couple of the universal joint on the riser [N m]
  Vec3 axis_J1_N = Vec3::UnitZ();  // n = Y_B1 x Z_B2, direction of that couple
  double couple_J1_Nm = 0.0;       // mu: m_J1 = mu n
  Vec3 f_J2_N = Vec3::Zero();      // force of the riser on the parachute at J2, in N [N]
};

/// Preallocated state of one Newton-Euler evaluation.
struct Workspace {
  system::Workspace prep;  // kinematics, mass properties and loads from system::prepare
  Mat<kNz, kNz> A = Mat<kNz, kNz>::Zero();
  Vec<kNz> b = Vec<kNz>::Zero();
  Vec<kNz> z = Vec<kNz>::Zero();
  system::UVec udot = system::UVec::Zero();
  JointReactions reactions;
};

/// Newton-Euler equations of motion at (t, q, u): fills ws.prep (qdot, kinematics, loads; the riser
/// tension is the constraint tension for a rigid riser), ws.udot and ws.reactions. Throws
/// system::DynamicsError at the payload attitude singularity.
void evaluate(const system::PrpsModel& model, double t, const system::QVec& q,
              const system::UVec& u, Workspace& ws);

/// The Newton-Euler solve alone, on kinematics, mass properties and loads already in ws.prep
/// (from system::prepare at the same q, u): lets a caller adjust the prepared inputs first.
void solve_prepared(const system::PrpsModel& model, const system::QVec& q, const system::UVec& u,
                    Workspace& ws);

/// Integrator right-hand side over y = [q; u].
void derivatives(const system::PrpsModel& model, double t, const system::YVec& y,
                 system::YVec& dydt, Workspace& ws);

/// Kinetic energy from the body velocities, sum 1/2 m v.v + 1/2 w.I w [J] (after prepare).
double kinetic_energy_J(const system::Workspace& ws);

}  // namespace prps::newton_euler
