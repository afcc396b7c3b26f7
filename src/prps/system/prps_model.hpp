#pragma once
// The recovery system: the payload and its legs (a riser and a canopy each, cluster_layout.hpp)
// assembled with the force and mass models, and its equations of motion. The paper's 12-DoF
// Parachute-Riser-Payload System (Sections 3.1-3.4) is the one-leg case.
//
// Data flow (DESIGN.md): PrpsParams (validated) -> PrpsModel (immutable) -> evaluate(model, state,
// workspace). Nothing here is global, so two models can run side by side. The model is one type
// for every layout; the equations of motion are templates on the layout (compiled for each
// (N, form) in prps_model.cpp) and dispatch_layout picks the instance a model needs.
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "prps/math/types.hpp"
#include "prps/models/density_table.hpp"
#include "prps/multibody/chain.hpp"
#include "prps/multibody/kane.hpp"
#include "prps/system/cluster_layout.hpp"
#include "prps/system/state_layout.hpp"
#include "prps/system/system_params.hpp"

namespace prps::system {

/// Largest number of bodies of any compiled layout (confluence form, kMaxCanopies legs).
inline constexpr int kMaxBodies = 2 + 2 * kMaxCanopies;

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
  kContact = 6,
  kNumLoadSources = 7
};
inline constexpr std::array<const char*, kNumLoadSources> kLoadSourceNames{
    "gravity", "riser", "aero", "thrust", "mass_ejection", "mass_rate", "contact"};

/// Every model input and output of one canopy in one evaluation (DESIGN rule 9).
struct CanopyInputs {
  double f_inf = 1.0;  // Eq. 33
  double f_inf_rate_per_s = 0.0;
  models::InflationStage stage = models::InflationStage::kFullOpen;
  double density_kg_per_m3 = 0.0;           // at the canopy CG (MODEL.md 3)
  Vec3 wind_N = Vec3::Zero();               // wind velocity there
  double density_gradient_kg_per_m4 = 0.0;  // drho/dh at O3 (with the canopy model)
  double density_rate_kg_per_m3_s = 0.0;    // rho_dot = drho/dh hdot at O3
  models::CanopyProperties canopy;          // when the canopy model is on
  double cg_distance_rate_m_per_s = 0.0;    // Lcm_dot (neglected in the kinematics, MODEL.md 2)
  double wake_ratio = 1.0;                  // Q_par / Q_inf (Eq. 31), shadowing included
  double shadow_ratio = 1.0;  // the other canopies' wakes alone (CLUSTERS.md 2, optional)
  models::AeroLoads aero;
  Vec3 aero_force_N = Vec3::Zero();
  double transfer_mass_rate_kg_per_s = 0.0;  // lambda Ldot while its riser pays out
  double contact_drag_factor = 1.0;     // drag area kept while overlapping others (contact.hpp)
  Vec3 contact_force_N = Vec3::Zero();  // sum of the contact pushes on it, N
};

/// Every model input and output of one evaluation, kept for output (DESIGN rule 9).
template <int NCanopies>
struct ModelInputs {
  double density_payload_kg_per_m3 = 0.0;  // at the payload CG
  Vec3 wind_payload_N = Vec3::Zero();
  models::AeroLoads aero_payload;
  Vec3 aero_force_payload_N = Vec3::Zero();
  std::array<CanopyInputs, NCanopies> canopies{};
  int contact_pairs = 0;           // pairs of canopies overlapping
  double min_contact_gap_m = 0.0;  // smallest gap between contact spheres (< 0: overlap)
};

/// A failure of the equations of motion at a state (singular attitude, non-finite result).
class DynamicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything one evaluation of layout L computes, preallocated and reused: the kinematics, mass
/// properties, loads per body and per source, the assembled system and the results.
template <class L>
struct WorkspaceOf {
  using Layout = L;
  std::array<multibody::BodyKinematics<L::kNu>, L::kNb> kin;
  std::array<multibody::BodyInertia, L::kNb> inertia;
  std::array<multibody::BodyLoad, L::kNb> loads;  // totals
  std::array<std::array<multibody::BodyLoad, kNumLoadSources>, L::kNb> load_by_source;
  multibody::ChainGeometry<L::kNb> geometry;
  multibody::KaneSystem<L::kNu> kane;
  std::array<double, L::kCanopies> riser_tension_N{};  // each leg's riser (Eq. 27)
  double confluence_tension_N = 0.0;                   // the main riser (confluence form)
  /// Generalized active forces added to the right side as they are (confluence form): a riser
  /// spring whose inboard end is the massless confluence point is not a load on a body, but its
  /// pair of forces along the riser has the virtual power -T Ldot, so it is exactly -T on its own
  /// extension speed and nothing on the others (docs/model.md, "Clusters").
  Vec<L::kNu> direct_force = Vec<L::kNu>::Zero();
  ModelInputs<L::kCanopies> inputs;
  Vec<L::kNq> qdot = Vec<L::kNq>::Zero();
  Vec<L::kNu> udot = Vec<L::kNu>::Zero();
};
/// The paper's system's workspace.
using Workspace = WorkspaceOf<PaperLayout>;

/// A canopy's compiled models.
struct LegModels {
  std::optional<models::CanopyModel> canopy;
  std::optional<models::InflationSchedule> inflation;
};

/// The compiled, immutable model.
class PrpsModel {
 public:
  /// Builds the models; throws std::invalid_argument for invalid model parameters.
  explicit PrpsModel(const PrpsParams& params);

  const PrpsParams& params() const { return params_; }
  LayoutId layout() const { return layout_; }
  int canopies() const { return layout_.canopies; }
  const LegParams& leg(int i) const { return params_.legs[i]; }
  const models::Atmosphere& atmosphere() const { return atmosphere_; }
  const models::WindProfile& wind() const { return wind_; }
  const std::optional<models::CanopyModel>& canopy(int leg) const { return legs_[leg].canopy; }
  const std::optional<models::InflationSchedule>& inflation(int leg) const {
    return legs_[leg].inflation;
  }

  /// Air at a geometric altitude: the atmosphere, or the uniform density when one is set.
  models::AtmosphereSample air(double altitude_m) const;

  /// Density and its altitude gradient as air() gives them, from the density table (to ~1e-13)
  /// for the standard atmospheres: what the equations of motion need, at a seventh of the cost.
  models::DensitySample density(double altitude_m) const;

  /// The chain's point offsets at the start of every evaluation (Eqs. 15-17) by body index: the
  /// risers' attachments on the payload and Lcm (with the canopy model Lcm is set per
  /// evaluation). Entries past the layout's body count are unused.
  const multibody::ChainGeometry<kMaxBodies>& geometry() const { return geometry_; }

  /// Whether any riser of the layout (the confluence riser included) is rigid: the equations
  /// then hold those lengths by a constraint (MODEL.md 4, switch).
  bool any_rigid_riser() const { return any_rigid_riser_; }

  /// Gravity on body k's own mass (Eq. 26; the apparent mass is not weighed, MODEL.md 3), N.
  const Vec3& weight_N(int k) const { return weight_N_[k]; }

  /// The singularity band of the Euler angles (payload psi_pay, each canopy joint's middle angle):
  /// |cos| below this stops a run at a located event (sim/), and an initial state there is
  /// refused (io/).
  static constexpr double kSingularityCos = 1e-3;
  /// The evaluation itself refuses only far inside the band, so the located event always comes
  /// first and an integrator stage that steps a little past it still has equations of motion.
  static constexpr double kEulerSingularityCos = kSingularityCos * 1e-3;

 private:
  PrpsParams params_;
  LayoutId layout_;
  // Constant per model, so built once: a vector assembled from scalars at every evaluation was
  // read back as packets right after (a store-forwarding stall each).
  std::array<Vec3, kMaxBodies> weight_N_{};
  multibody::ChainGeometry<kMaxBodies> geometry_;
  bool any_rigid_riser_ = false;
  models::Atmosphere atmosphere_;
  std::optional<models::DensityTable> density_table_;
  models::WindProfile wind_;
  std::vector<LegModels> legs_;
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

struct Energy;
struct Momentum;

/// The equations of motion of layout L, compiled once per layout in the library
/// (equations_*.cpp); the free functions below are what callers use.
template <class L>
struct Equations {
  using Q = Vec<L::kNq>;
  using U = Vec<L::kNu>;
  using Y = Vec<L::kNy>;
  static void prepare(const PrpsModel& model, double t, const Q& q, const U& u, WorkspaceOf<L>& ws,
                      Fill fill);
  static void evaluate(const PrpsModel& model, double t, const Q& q, const U& u, WorkspaceOf<L>& ws,
                       Fill fill);
  static void derivatives(const PrpsModel& model, double t, const Y& y, Y& dydt,
                          WorkspaceOf<L>& ws);
  static Energy energy(const PrpsModel& model, const U& u, const WorkspaceOf<L>& ws);
  static Momentum momentum(const WorkspaceOf<L>& ws);
};

/// Everything but the dynamics at (t, q, u): kinematic equations (ws.qdot), mass properties,
/// chain kinematics and every active load. Shared with any other formulation of the dynamics
/// (the Newton-Euler cross-check uses the kinematics, mass properties and loads from here).
/// The model's layout must be L (dispatch_layout).
template <class L>
void prepare(const PrpsModel& model, double t, const Vec<L::kNq>& q, const Vec<L::kNu>& u,
             WorkspaceOf<L>& ws, Fill fill = Fill::kAll) {
  Equations<L>::prepare(model, t, q, u, ws, fill);
}

/// Equations of motion at (t, q, u): fills ws.qdot (kinematic equations) and ws.udot (Eq. 3),
/// with every intermediate kept in `ws` for output. Throws DynamicsError at the payload attitude
/// singularity.
template <class L>
void evaluate(const PrpsModel& model, double t, const Vec<L::kNq>& q, const Vec<L::kNu>& u,
              WorkspaceOf<L>& ws, Fill fill = Fill::kAll) {
  Equations<L>::evaluate(model, t, q, u, ws, fill);
}

/// Integrator right-hand side over y = [q; u]: evaluate with Fill::kDynamics.
template <class L>
void derivatives(const PrpsModel& model, double t, const Vec<L::kNy>& y, Vec<L::kNy>& dydt,
                 WorkspaceOf<L>& ws) {
  Equations<L>::derivatives(model, t, y, dydt, ws);
}

/// Mechanical energy parts at the state in `ws` (after evaluate with Fill::kAll: the kinetic part
/// needs the full mass matrix): kinetic 1/2 u^T M u, gravity potential sum m_i g x_i, strain
/// energy of every riser (models/riser.hpp).
struct Energy {
  double kinetic_J = 0.0;
  double gravity_J = 0.0;
  double strain_J = 0.0;
  double total() const { return kinetic_J + gravity_J + strain_J; }
};
template <class L>
Energy energy(const PrpsModel& model, const Vec<L::kNu>& u, const WorkspaceOf<L>& ws) {
  return Equations<L>::energy(model, u, ws);
}

/// System CG in N and the angular momentum about it, in N (after evaluate).
struct Momentum {
  Vec3 r_cm_N = Vec3::Zero();
  Vec3 linear_N = Vec3::Zero();
  Vec3 angular_about_cm_N = Vec3::Zero();
};
template <class L>
Momentum momentum(const WorkspaceOf<L>& ws) {
  return Equations<L>::momentum(ws);
}

/// Inertial pitch (about Y_N) and yaw of a body's X axis: the first two angles of the Y-Z-X
/// sequence of C_N_B (for the payload they equal theta_pay and psi_pay).
struct PitchYaw {
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};
PitchYaw inertial_pitch_yaw(const Mat3& C_N_B);

}  // namespace prps::system
