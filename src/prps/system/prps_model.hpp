#pragma once
// The 12-DoF Parachute-Riser-Payload System: bodies and joints of the paper (Sections 3.1-3.4)
// assembled with the force and mass models, and its equations of motion.
//
// Data flow (DESIGN.md): PrpsParams (validated) -> PrpsModel (immutable) -> evaluate(model, state,
// workspace). Nothing here is global, so two models can run side by side.
#include <array>
#include <stdexcept>
#include <string>

#include "prps/math/types.hpp"
#include "prps/models/riser.hpp"
#include "prps/multibody/chain.hpp"
#include "prps/multibody/kane.hpp"
#include "prps/system/state_layout.hpp"

namespace prps::system {

struct PayloadParams {
  double mass_kg = 0.0;                          // m1
  Mat3 inertia_B1_kg_m2 = Mat3::Zero();          // I_B1/O1
  Vec3 r_J1_O1_B1_m = Vec3::Zero();              // riser attachment from the payload CG
};

/// Parachute mass properties; inputs for now (the canopy models derive them later).
struct ParachuteParams {
  double mass_kg = 0.0;           // m3 = mC + mL: the mass gravity acts on
  double apparent_mass_kg = 0.0;  // m3A, added to the translational mass only (Eq. 34a)
  Mat3 inertia_B3_kg_m2 = Mat3::Zero();  // I_B3/O3
  double cg_distance_m = 0.0;     // Lcm: O3 = J2 + Lcm X_B3 (Eq. 17)
};

struct EnvironmentParams {
  double gravity_m_per_s2 = 9.80665;
};

struct PrpsParams {
  PayloadParams payload;
  models::RiserParams riser;
  ParachuteParams parachute;
  EnvironmentParams environment;
};

/// The sources of active loads, reported separately by `prps eom`.
enum LoadSource : int { kGravity = 0, kRiserForce = 1, kNumLoadSources = 2 };
inline constexpr std::array<const char*, kNumLoadSources> kLoadSourceNames{"gravity", "riser"};

/// A failure of the equations of motion at a state (singular attitude, non-finite result).
class DynamicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything one evaluation computes, preallocated and reused: the kinematics, mass properties,
/// loads per body and per source, the assembled system and the results.
struct Workspace {
  std::array<multibody::BodyKinematics<kNu>, kNb> kin;
  std::array<multibody::BodyInertia, kNb> inertia;
  std::array<multibody::BodyLoad, kNb> loads;  // totals
  std::array<std::array<multibody::BodyLoad, kNumLoadSources>, kNb> load_by_source;
  multibody::ChainGeometry<kNb> geometry;
  multibody::KaneSystem<kNu> kane;
  double riser_tension_N = 0.0;
  QVec qdot = QVec::Zero();
  UVec udot = UVec::Zero();
};

/// The compiled, immutable model.
class PrpsModel {
 public:
  explicit PrpsModel(const PrpsParams& params);

  const PrpsParams& params() const { return params_; }
  const multibody::ChainTopology<kNu, kNb>& topology() const { return topology_; }

  /// Payload attitude singularity threshold: |cos psi_pay| below this stops the run.
  static constexpr double kEulerSingularityCos = 1e-6;

 private:
  PrpsParams params_;
  multibody::ChainTopology<kNu, kNb> topology_;
};

/// The joints of the paper as a chain: free Y-Z-X payload (Eq. 4), universal Y-Z riser joint with
/// the elastic length (Eqs. 5, 16), spherical Y-X-Z parachute joint (Eq. 6).
multibody::ChainTopology<kNu, kNb> make_prps_topology();

/// Everything but the dynamics at (t, q, u): kinematic equations (ws.qdot), mass properties,
/// chain kinematics and every active load. Shared with any other formulation of the dynamics
/// (the Newton-Euler cross-check uses the kinematics, mass properties and loads from here).
void prepare(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws);

/// Equations of motion at (t, q, u): fills ws.qdot (kinematic equations) and ws.udot (Eq. 3),
/// with every intermediate kept in `ws` for output. Throws DynamicsError at the payload attitude
/// singularity.
void evaluate(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws);

/// Integrator right-hand side over y = [q; u].
void derivatives(const PrpsModel& model, double t, const YVec& y, YVec& dydt, Workspace& ws);

/// Mechanical energy parts at the state in `ws` (after evaluate): kinetic 1/2 u^T M u, gravity
/// potential sum m_i g x_i, riser strain energy.
struct Energy {
  double kinetic_J = 0.0;
  double gravity_J = 0.0;
  double strain_J = 0.0;
  double total() const { return kinetic_J + gravity_J + strain_J; }
};
Energy energy(const PrpsModel& model, const UVec& u, const Workspace& ws);

/// System CG in N and the angular momentum about it, in N (after evaluate).
struct Momentum {
  Vec3 r_cm_N = Vec3::Zero();
  Vec3 linear_N = Vec3::Zero();
  Vec3 angular_about_cm_N = Vec3::Zero();
};
Momentum momentum(const Workspace& ws);

/// Inertial pitch (about Y_N) and yaw of a body's X axis: the first two angles of the Y-Z-X
/// sequence of C_N_B (for the payload they equal theta_pay and psi_pay).
struct PitchYaw {
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};
PitchYaw inertial_pitch_yaw(const Mat3& C_N_B);

}  // namespace prps::system
