#pragma once
// The 12-DoF Parachute-Riser-Payload System: bodies and joints of the paper (Sections 3.1-3.4)
// assembled with the force and mass models, and its equations of motion.
//
// Data flow (DESIGN.md): PrpsParams (validated) -> PrpsModel (immutable) -> evaluate(model, state,
// workspace). Nothing here is global, so two models can run side by side.
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "prps/math/types.hpp"
#include "prps/models/aerodynamics.hpp"
#include "prps/models/atmosphere.hpp"
#include "prps/models/canopy.hpp"
#include "prps/models/density_table.hpp"
#include "prps/models/inflation.hpp"
#include "prps/models/riser.hpp"
#include "prps/models/wake.hpp"
#include "prps/models/wind.hpp"
#include "prps/multibody/chain.hpp"
#include "prps/multibody/kane.hpp"
#include "prps/system/prps_topology.hpp"
#include "prps/system/state_layout.hpp"

namespace prps::system {

struct PayloadParams {
  double mass_kg = 0.0;                  // m1
  Mat3 inertia_B1_kg_m2 = Mat3::Zero();  // I_B1/O1
  Vec3 r_J1_O1_B1_m = Vec3::Zero();      // riser attachment from the payload CG
};

/// Parachute mass properties. Without a canopy model they are the constant inputs below; with
/// one (`canopy`) they follow the inflation factor and the air density (Eqs. 17, 35, 37-38) and
/// the constant inputs are unused.
struct ParachuteParams {
  double mass_kg = 0.0;                  // m3 = mC + mL: the mass gravity acts on
  double apparent_mass_kg = 0.0;         // m3A, added to the translational mass only (Eq. 34a)
  Mat3 inertia_B3_kg_m2 = Mat3::Zero();  // I_B3/O3
  double cg_distance_m = 0.0;            // Lcm: O3 = J2 + Lcm X_B3 (Eq. 17)
  std::optional<models::CanopyParams> canopy;  // variable mass properties (MODEL.md section 3)
  /// Switch (MODEL.md section 3): translational mass m3 + mI + m3A instead of m3 + m3A.
  bool included_mass_in_translation = false;
  /// Eq. 33 schedule; absent: f_inf = 1 at all times (the canopy is open from t = 0).
  std::optional<models::InflationParams> inflation;
};

struct EnvironmentParams {
  double gravity_m_per_s2 = 9.80665;
  models::AtmosphereKind atmosphere = models::AtmosphereKind::kNone;
  models::TropicalAtmosphereParams tropical;         // for kIndianTropical
  std::optional<double> constant_density_kg_per_m3;  // uniform air (overrides `atmosphere`)
  std::vector<models::WindPoint> wind;               // empty: calm
  double launch_azimuth_rad = 0.0;                   // psi_L (MODEL.md section 1)
};

/// Aerodynamics of both bodies (Eqs. 30, 39; MODEL.md section 4). An absent body has none.
struct AeroOptions {
  std::optional<models::AeroParams> payload;    // moment reference at the payload CG
  std::optional<models::AeroParams> parachute;  // force and moment reference at J2 + L1 X_B3
  /// L1: J2 to the parachute's reference point along X_B3 (the canopy model's L1 when present).
  double parachute_reference_distance_m = 93.0;
  /// Option: air-relative velocity at the reference point instead of the CG.
  bool velocity_at_reference_point = false;
  /// Switch: the payload's force factor is f_inf too (default 1).
  bool inflation_factor_on_payload = false;
  /// Forebody wake on the parachute's dynamic pressure (Eqs. 31-32); absent: off.
  std::optional<models::WakeParams> wake;
};

/// Deployment (MODEL.md section 4): the slack riser pays out from the payload and its mass moves
/// at mdot = lambda Ldot while L < L0, loading the parachute with F_GT and the payload with
/// F_ME, M_ME (Eqs. 28-29).
struct DeploymentParams {
  bool enabled = false;
  double mass_per_length_kg_per_m = 0.0;  // lambda (default m2/L0)
};

struct PrpsParams {
  PayloadParams payload;
  models::RiserParams riser;
  ParachuteParams parachute;
  EnvironmentParams environment;
  AeroOptions aero;
  DeploymentParams deployment;
};

/// The sources of active loads, reported separately by `prps eom`. `mass_rate` holds the
/// -mdot (v - v_air) and -Idot omega terms of Eq. 3 as a force at the CG and a moment: the Kane
/// core applies them through BodyInertia, so they are reported but not part of Workspace::loads
/// (the riser's Idot_2 omega_2 is only inside the core).
enum LoadSource : int {
  kGravity = 0,
  kRiserForce = 1,
  kAero = 2,
  kThrust = 3,
  kMassEjection = 4,
  kMassRate = 5,
  kNumLoadSources = 6
};
inline constexpr std::array<const char*, kNumLoadSources> kLoadSourceNames{
    "gravity", "riser", "aero", "thrust", "mass_ejection", "mass_rate"};

/// Every model input and output of one evaluation, kept for output (DESIGN rule 9).
struct ModelInputs {
  double f_inf = 1.0;  // Eq. 33
  double f_inf_rate_per_s = 0.0;
  models::InflationStage stage = models::InflationStage::kFullOpen;
  std::array<double, kNb> density_kg_per_m3{};  // at the payload and parachute CGs (MODEL.md 3)
  std::array<Vec3, kNb> wind_N{};               // wind velocity there (the riser has no aero)
  double density_gradient_parachute_kg_per_m4 = 0.0;  // drho/dh at O3 (with the canopy model)
  double density_rate_parachute_kg_per_m3_s = 0.0;    // rho_dot = drho/dh hdot at O3
  models::CanopyProperties canopy;                    // when the canopy model is on
  double cg_distance_rate_m_per_s = 0.0;  // Lcm_dot (neglected in the kinematics, MODEL.md 2)
  double wake_ratio = 1.0;                // Q_par / Q_inf (Eq. 31)
  models::AeroLoads aero_payload;
  models::AeroLoads aero_parachute;
  Vec3 aero_force_payload_N = Vec3::Zero();
  Vec3 aero_force_parachute_N = Vec3::Zero();
  double transfer_mass_rate_kg_per_s = 0.0;  // lambda Ldot while paying out
};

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
  ModelInputs inputs;
  QVec qdot = QVec::Zero();
  UVec udot = UVec::Zero();
};

/// The compiled, immutable model.
class PrpsModel {
 public:
  /// Builds the models; throws std::invalid_argument for invalid model parameters.
  explicit PrpsModel(const PrpsParams& params);

  const PrpsParams& params() const { return params_; }
  const multibody::ChainTopology<kNu, kNb>& topology() const { return kPrpsTopology; }
  const models::Atmosphere& atmosphere() const { return atmosphere_; }
  const models::WindProfile& wind() const { return wind_; }
  const std::optional<models::CanopyModel>& canopy() const { return canopy_; }
  const std::optional<models::InflationSchedule>& inflation() const { return inflation_; }

  /// Air at a geometric altitude: the atmosphere, or the uniform density when one is set.
  models::AtmosphereSample air(double altitude_m) const;

  /// Density and its altitude gradient as air() gives them, from the density table (to ~1e-13)
  /// for the standard atmospheres: what the equations of motion need, at a seventh of the cost.
  models::DensitySample density(double altitude_m) const;

  /// The chain's point offsets at the start of every evaluation (Eqs. 15-17): the riser's
  /// attachment on the payload and Lcm (with the canopy model Lcm is set per evaluation).
  const multibody::ChainGeometry<kNb>& geometry() const { return geometry_; }

  /// Gravity on body k's own mass (Eq. 26; the apparent mass is not weighed, MODEL.md 3), N.
  const Vec3& weight_N(int k) const { return weight_N_[k]; }

  /// Payload attitude singularity threshold: |cos psi_pay| below this stops the run.
  static constexpr double kEulerSingularityCos = 1e-6;

 private:
  PrpsParams params_;
  // Constant per model, so built once: a vector assembled from scalars at every evaluation was
  // read back as packets right after (a store-forwarding stall each).
  std::array<Vec3, kNb> weight_N_{};
  multibody::ChainGeometry<kNb> geometry_;
  models::Atmosphere atmosphere_;
  std::optional<models::DensityTable> density_table_;
  models::WindProfile wind_;
  std::optional<models::CanopyModel> canopy_;
  std::optional<models::InflationSchedule> inflation_;
};

/// How much of the Workspace an evaluation fills.
enum class Fill {
  /// Everything: output rows, `prps eom`, energy and momentum, tests.
  kAll,
  /// What the integrator stages and the per-step peaks read (sim/run_metrics.hpp): the
  /// per-source load table ws.load_by_source is left untouched and ws.kane.mass_matrix holds
  /// its upper triangle only. The results (qdot, udot, loads, tension, inputs) are the same.
  kDynamics,
};

/// Everything but the dynamics at (t, q, u): kinematic equations (ws.qdot), mass properties,
/// chain kinematics and every active load. Shared with any other formulation of the dynamics
/// (the Newton-Euler cross-check uses the kinematics, mass properties and loads from here).
void prepare(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws,
             Fill fill = Fill::kAll);

/// Equations of motion at (t, q, u): fills ws.qdot (kinematic equations) and ws.udot (Eq. 3),
/// with every intermediate kept in `ws` for output. Throws DynamicsError at the payload attitude
/// singularity.
void evaluate(const PrpsModel& model, double t, const QVec& q, const UVec& u, Workspace& ws,
              Fill fill = Fill::kAll);

/// Integrator right-hand side over y = [q; u]: evaluate with Fill::kDynamics.
void derivatives(const PrpsModel& model, double t, const YVec& y, YVec& dydt, Workspace& ws);

/// Mechanical energy parts at the state in `ws` (after evaluate with Fill::kAll: the kinetic part
/// needs the full mass matrix): kinetic 1/2 u^T M u, gravity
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
