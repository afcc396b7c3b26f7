#pragma once
// The columns of a run's time history, generated from the model: one list of column specs (name,
// unit, whether it repeats per canopy, how to read it) drives both the header and every row, so
// the two cannot disagree. A per-canopy column carries the canopy's suffix
// (system/state_names.hpp): `riser_tension_main2`, `r_NO3_main2_N_x`; the one-canopy payload form
// keeps the paper's names.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "prps/sim/time_history.hpp"
#include "prps/system/prps_model.hpp"
#include "prps/system/state_names.hpp"

namespace prps::sim {

/// ISA standard sea-level density, the reference of the rate of descent ROD_SL [kg/m^3].
inline constexpr double kStandardSeaLevelDensity = 1.225;

/// Rate of descent at standard sea level, ROD_SL = V sqrt(rho / 1.225) (CLUSTERS.md 5, Ray: CPAS
/// rate of descent), from the rate of descent V and the density where it is flown [m/s].
inline double rate_of_descent_sl(double rate_of_descent_m_per_s, double density_kg_per_m3) {
  return rate_of_descent_m_per_s * std::sqrt(density_kg_per_m3 / kStandardSeaLevelDensity);
}

/// East and north components of a horizontal N vector (Y_N, Z_N at azimuth psi_L; MODEL.md 1).
inline std::array<double, 2> east_north(const Vec3& v_N, double azimuth_rad) {
  const double c = std::cos(azimuth_rad), s = std::sin(azimuth_rad);
  // Z_N = (sin psi_L east, cos psi_L north), Y_N = Z_N x X_N = (cos psi_L east, -sin psi_L north).
  return {c * v_N.y() + s * v_N.z(), -s * v_N.y() + c * v_N.z()};
}

/// Angle of a body's X axis from the vertical X_N.
inline double swing_angle(const Mat3& C_N_B) {
  return std::acos(std::clamp(C_N_B(0, 0), -1.0, 1.0));
}

/// What one history row is computed from: a state evaluated into `ws` with Fill::kAll.
template <class L>
struct RowContext {
  const system::PrpsModel& model;
  double t;
  const Vec<L::kNy>& y;
  const system::WorkspaceOf<L>& ws;
  const system::Energy& energy;
  const system::CanopyInputs& canopy(int leg) const { return ws.inputs.canopies[leg]; }
  const multibody::BodyKinematics<L::kNu>& canopy_body(int leg) const {
    return ws.kin[L::canopy_body(leg)];
  }
  const multibody::BodyKinematics<L::kNu>& riser_body(int leg) const {
    return ws.kin[L::riser_body(leg)];
  }
  const multibody::BodyKinematics<L::kNu>& payload() const { return ws.kin[L::kPayloadBody]; }
};

/// Where a column sits in the naming scheme and how it repeats.
enum class ColumnScope {
  kSystem,      // once
  kCanopy,      // once per canopy, suffix appended to the name
  kCanopyAxis,  // once per canopy and axis x, y, z: "<name><suffix>_N_<axis>"
  kSystemAxis,  // once per axis: "<name>_N_<axis>"
  kConfluence,  // once, confluence form only, "<name>_confluence"
  kConfluenceAxis,
  kCluster,        // once, two or more canopies only
  kClusterCanopy,  // once per canopy, two or more canopies only
};

namespace detail {

/// Fly-out angle of canopy i (CLUSTERS.md section 5): between the line from the cluster's apex
/// (the confluence point, or the centroid of the attachments J1) to its vent (taken at the
/// canopy's reference point J2 + L1 X_B3) and the cluster axis (the unit sum of the riser
/// tension vectors; the vertical while every riser is slack).
template <class L>
double flyout_angle(const system::PrpsModel& model, const system::WorkspaceOf<L>& ws, int i) {
  Vec3 apex = Vec3::Zero(), axis = Vec3::Zero();
  for (int k = 0; k < L::kCanopies; ++k) {
    apex += ws.kin[L::riser_body(k)].origin.r_N / L::kCanopies;
    axis += ws.riser_tension_N[k] * ws.kin[L::riser_body(k)].C_N_B.col(0);
  }
  if (!(axis.norm() > 0.0)) axis = Vec3::UnitX();
  const auto& b3 = ws.kin[L::canopy_body(i)];
  const Vec3 vent = b3.origin.r_N + model.leg(i).parachute.reference_distance_m * b3.C_N_B.col(0);
  const Vec3 line = vent - apex;
  return std::atan2(line.cross(axis).norm(), line.dot(axis));
}

/// Riser twist of canopy i (CLUSTERS.md section 5): the rotation of the canopy relative to the
/// payload about the canopy's own axis X_B3, the twist part of the swing-twist decomposition of
/// C_B1_B3 (what winds the canopy's risers and lines up), in (-pi, pi].
template <class L>
double riser_twist(const system::WorkspaceOf<L>& ws, int i) {
  const Mat3 C_B1_B3 = ws.kin[L::kPayloadBody].C_N_B.transpose() * ws.kin[L::canopy_body(i)].C_N_B;
  const Eigen::Quaterniond q(C_B1_B3);
  // The rotation's axis part along X_B3 (its B1 components: the axis is the same in both frames).
  const double along = q.vec().dot(C_B1_B3.col(0));
  double twist = 2.0 * std::atan2(along, q.w());
  if (twist > kPi) twist -= 2.0 * kPi;
  if (twist <= -kPi) twist += 2.0 * kPi;
  return twist;
}

/// Pendulum angle of the payload under the cluster: between the upward vertical X_N and the line
/// from the payload CG to the centroid of the canopy CGs (CLUSTERS.md section 5).
template <class L>
double pendulum_angle(const system::WorkspaceOf<L>& ws) {
  Vec3 centroid = Vec3::Zero();
  for (int k = 0; k < L::kCanopies; ++k) centroid += ws.kin[L::canopy_body(k)].cg.r_N;
  const Vec3 line = centroid / L::kCanopies - ws.kin[L::kPayloadBody].cg.r_N;
  return std::atan2(std::hypot(line.y(), line.z()), line.x());
}

/// Sum of the leg tensions, the load-share denominator (0 while every leg is slack).
template <class L>
double total_leg_tension(const system::WorkspaceOf<L>& ws) {
  double sum = 0.0;
  for (int k = 0; k < L::kCanopies; ++k) sum += ws.riser_tension_N[k];
  return sum;
}

}  // namespace detail

/// One column spec: `value(row, leg, axis)` reads it (leg and axis unused where they do not apply).
template <class L>
struct ColumnSpec {
  const char* name;
  const char* unit;
  ColumnScope scope;
  double (*value)(const RowContext<L>& row, int leg, int axis);
};

namespace detail {

/// The paper's attitude angles of a quaternion layout's row (issue 14): the payload's Y-Z-X
/// angles of C_N_B1 (theta, psi, phi: Eq. 4) and each canopy's angles about Y, X, Z in the
/// Euler layout's sequence of C_B2_B3 (Eq. 6, or Y-Z-X in a cluster), so a quaternion run's
/// history has the same angle columns as an Euler run's.
template <class L>
double payload_angle(const RowContext<L>& r, int index) {
  return multibody::euler_angles<L::kTopology.bodies[0].joint.rotation>(r.payload().C_N_B)[index];
}
template <class L>
double canopy_angle_by_axis(const RowContext<L>& r, int leg, int axis) {
  const Mat3 C_B2_B3 = r.riser_body(leg).C_N_B.transpose() * r.canopy_body(leg).C_N_B;
  return multibody::euler_angles<L::kCanopySequence>(C_B2_B3)[L::canopy_axis_slot(axis)];
}

}  // namespace detail

/// Every history column after t, q and u, in output order.
template <class L>
const std::vector<ColumnSpec<L>>& column_specs() {
  using R = RowContext<L>;
  using S = ColumnScope;
  constexpr int conf = L::kConfluenceBody;
  // With quaternion attitude the paper's angles come first (detail::payload_angle).
  static const std::vector<ColumnSpec<L>> angle_specs =
      L::kQuaternion ? std::vector<ColumnSpec<L>>{{"theta_pay", "rad", S::kSystem,
                                                   [](const R& r, int, int) {
                                                     return detail::payload_angle<L>(r, 0);
                                                   }},
                                                  {"psi_pay", "rad", S::kSystem,
                                                   [](const R& r, int, int) {
                                                     return detail::payload_angle<L>(r, 1);
                                                   }},
                                                  {"phi_pay", "rad", S::kSystem,
                                                   [](const R& r, int, int) {
                                                     return detail::payload_angle<L>(r, 2);
                                                   }},
                                                  {"theta_par", "rad", S::kCanopy,
                                                   [](const R& r, int i, int) {
                                                     return detail::canopy_angle_by_axis<L>(r, i,
                                                                                            0);
                                                   }},
                                                  {"phi_par", "rad", S::kCanopy,
                                                   [](const R& r, int i, int) {
                                                     return detail::canopy_angle_by_axis<L>(r, i,
                                                                                            1);
                                                   }},
                                                  {"psi_par", "rad", S::kCanopy,
                                                   [](const R& r, int i, int) {
                                                     return detail::canopy_angle_by_axis<L>(r, i,
                                                                                            2);
                                                   }}}
                     : std::vector<ColumnSpec<L>>{};
  static const std::vector<ColumnSpec<L>> specs = [] {
    std::vector<ColumnSpec<L>> all = angle_specs;
    const std::vector<ColumnSpec<L>> common{
        // Positions in N of the CGs O1, O2, O3 and the joints J1, J2 (Eq. 15).
        {"r_NO1", "m", S::kSystemAxis,
         [](const R& r, int, int a) { return r.payload().cg.r_N[a]; }},
        {"r_NO2", "m", S::kConfluenceAxis,
         [](const R& r, int, int a) { return r.ws.kin[conf < 0 ? 0 : conf].cg.r_N[a]; }},
        {"r_NJ1", "m", S::kConfluenceAxis,
         [](const R& r, int, int a) { return r.ws.kin[conf < 0 ? 0 : conf].origin.r_N[a]; }},
        {"r_NO2", "m", S::kCanopyAxis,
         [](const R& r, int i, int a) { return r.riser_body(i).cg.r_N[a]; }},
        {"r_NO3", "m", S::kCanopyAxis,
         [](const R& r, int i, int a) { return r.canopy_body(i).cg.r_N[a]; }},
        {"r_NJ1", "m", S::kCanopyAxis,
         [](const R& r, int i, int a) { return r.riser_body(i).origin.r_N[a]; }},
        {"r_NJ2", "m", S::kCanopyAxis,
         [](const R& r, int i, int a) { return r.canopy_body(i).origin.r_N[a]; }},
        {"riser_length", "m", S::kConfluence,
         [](const R& r, int, int) { return L::kConfluence ? r.y[L::kConfluenceExtensionQ] : 0.0; }},
        {"riser_tension", "N", S::kConfluence,
         [](const R& r, int, int) { return r.ws.confluence_tension_N; }},
        {"riser_length", "m", S::kCanopy,
         [](const R& r, int i, int) { return r.y[L::riser_extension_q(i)]; }},
        {"riser_tension", "N", S::kCanopy,
         [](const R& r, int i, int) { return r.ws.riser_tension_N[i]; }},
        {"pitch_pay", "rad", S::kSystem,
         [](const R& r, int, int) {
           return system::inertial_pitch_yaw(r.payload().C_N_B).pitch_rad;
         }},
        {"yaw_pay", "rad", S::kSystem,
         [](const R& r, int, int) {
           return system::inertial_pitch_yaw(r.payload().C_N_B).yaw_rad;
         }},
        {"pitch_par", "rad", S::kCanopy,
         [](const R& r, int i, int) {
           return system::inertial_pitch_yaw(r.canopy_body(i).C_N_B).pitch_rad;
         }},
        {"yaw_par", "rad", S::kCanopy,
         [](const R& r, int i, int) {
           return system::inertial_pitch_yaw(r.canopy_body(i).C_N_B).yaw_rad;
         }},
        {"energy_kinetic", "J", S::kSystem,
         [](const R& r, int, int) { return r.energy.kinetic_J; }},
        {"energy_potential", "J", S::kSystem,
         [](const R& r, int, int) { return r.energy.gravity_J + r.energy.strain_J; }},
        // Model inputs and outputs.
        {"f_inf", "", S::kCanopy, [](const R& r, int i, int) { return r.canopy(i).f_inf; }},
        {"f_inf_rate", "per_s", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).f_inf_rate_per_s; }},
        {"aero_force_payload", "N", S::kSystem,
         [](const R& r, int, int) { return r.ws.inputs.aero_force_payload_N.norm(); }},
        {"aero_force_parachute", "N", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).aero_force_N.norm(); }},
        {"alpha_total_payload", "rad", S::kSystem,
         [](const R& r, int, int) { return r.ws.inputs.aero_payload.alpha_total_rad; }},
        {"alpha_total_parachute", "rad", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).aero.alpha_total_rad; }},
        {"dynamic_pressure_payload", "Pa", S::kSystem,
         [](const R& r, int, int) { return r.ws.inputs.aero_payload.dynamic_pressure_Pa; }},
        {"dynamic_pressure_parachute", "Pa", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).aero.dynamic_pressure_Pa; }},
        {"wake_ratio", "", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).wake_ratio; }},
        {"Lcm", "m", S::kCanopy,
         [](const R& r, int i, int) { return r.ws.geometry.cg_offset_B[L::canopy_body(i)].x(); }},
        {"L1_minus_Lcm", "m", S::kCanopy,
         [](const R& r, int i, int) {
           return r.model.leg(i).parachute.reference_distance_m -
                  r.ws.geometry.cg_offset_B[L::canopy_body(i)].x();
         }},
        {"Lcm_rate", "m/s", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).cg_distance_rate_m_per_s; }},
        {"m3A", "kg", S::kCanopy,
         [](const R& r, int i, int) {
           return r.model.canopy(i) ? r.canopy(i).canopy.apparent_mass_kg
                                    : r.model.leg(i).parachute.apparent_mass_kg;
         }},
        {"mI", "kg", S::kCanopy,
         [](const R& r, int i, int) {
           return r.model.canopy(i) ? r.canopy(i).canopy.included_mass_kg : 0.0;
         }},
        {"density_payload", "kg_per_m3", S::kSystem,
         [](const R& r, int, int) { return r.ws.inputs.density_payload_kg_per_m3; }},
        {"density_parachute", "kg_per_m3", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).density_kg_per_m3; }},
        {"wind_east", "m/s", S::kSystem,
         [](const R& r, int, int) {
           return east_north(r.ws.inputs.wind_payload_N,
                             r.model.params().environment.launch_azimuth_rad)[0];
         }},
        {"wind_north", "m/s", S::kSystem,
         [](const R& r, int, int) {
           return east_north(r.ws.inputs.wind_payload_N,
                             r.model.params().environment.launch_azimuth_rad)[1];
         }},
        {"speed_payload", "m/s", S::kSystem,
         [](const R& r, int, int) {
           return r.y.template segment<3>(L::kNq + L::kTranslation).norm();
         }},
        {"airspeed_payload", "m/s", S::kSystem,
         [](const R& r, int, int) {
           return (r.payload().cg.v_N - r.ws.inputs.wind_payload_N).norm();
         }},
        {"speed_parachute", "m/s", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy_body(i).cg.v_N.norm(); }},
        {"accel_payload_g", "", S::kSystem,
         [](const R& r, int, int) {
           const double g = r.model.params().environment.gravity_m_per_s2;
           return g > 0.0 ? r.ws.udot.template segment<3>(L::kTranslation).norm() / g : 0.0;
         }},
        {"swing_payload", "rad", S::kSystem,
         [](const R& r, int, int) { return swing_angle(r.payload().C_N_B); }},
        {"swing_parachute", "rad", S::kCanopy,
         [](const R& r, int i, int) { return swing_angle(r.canopy_body(i).C_N_B); }},
        {"r_NO1_east", "m", S::kSystem,
         [](const R& r, int, int) {
           return east_north(r.payload().cg.r_N,
                             r.model.params().environment.launch_azimuth_rad)[0];
         }},
        {"r_NO1_north", "m", S::kSystem,
         [](const R& r, int, int) {
           return east_north(r.payload().cg.r_N,
                             r.model.params().environment.launch_azimuth_rad)[1];
         }},
        {"r_NO3_east", "m", S::kCanopy,
         [](const R& r, int i, int) {
           return east_north(r.canopy_body(i).cg.r_N,
                             r.model.params().environment.launch_azimuth_rad)[0];
         }},
        {"r_NO3_north", "m", S::kCanopy,
         [](const R& r, int i, int) {
           return east_north(r.canopy_body(i).cg.r_N,
                             r.model.params().environment.launch_azimuth_rad)[1];
         }},
        // Rate of descent and its standard-sea-level value ROD_SL = V sqrt(rho / 1.225)
        // (CLUSTERS.md section 5, Ray: CPAS rate of descent), at the payload.
        {"rate_of_descent", "m/s", S::kSystem,
         [](const R& r, int, int) { return -r.y[L::kNq + L::kTranslation]; }},
        {"rate_of_descent_sl", "m/s", S::kSystem,
         [](const R& r, int, int) {
           return rate_of_descent_sl(-r.y[L::kNq + L::kTranslation],
                                     r.ws.inputs.density_payload_kg_per_m3);
         }},
        // Cluster quantities (CLUSTERS.md section 5): load share s_i = T_i / sum T, the cluster
        // load factor k_N = N max s_i, fly-out angles, contact count and smallest gap.
        {"load_share", "", S::kClusterCanopy,
         [](const R& r, int i, int) {
           const double sum = detail::total_leg_tension<L>(r.ws);
           return sum > 0.0 ? r.ws.riser_tension_N[i] / sum : 0.0;
         }},
        {"cluster_load_factor", "", S::kCluster,
         [](const R& r, int, int) {
           const double sum = detail::total_leg_tension<L>(r.ws);
           double largest = 0.0;
           for (int k = 0; k < L::kCanopies; ++k)
             largest = std::max(largest, r.ws.riser_tension_N[k]);
           return sum > 0.0 ? L::kCanopies * largest / sum : 0.0;
         }},
        {"flyout", "rad", S::kClusterCanopy,
         [](const R& r, int i, int) { return detail::flyout_angle<L>(r.model, r.ws, i); }},
        {"riser_twist", "rad", S::kClusterCanopy,
         [](const R& r, int i, int) { return detail::riser_twist<L>(r.ws, i); }},
        {"pendulum", "rad", S::kCluster,
         [](const R& r, int, int) { return detail::pendulum_angle<L>(r.ws); }},
        {"shadow_ratio", "", S::kClusterCanopy,
         [](const R& r, int i, int) { return r.canopy(i).shadow_ratio; }},
        {"contact_drag_factor", "", S::kClusterCanopy,
         [](const R& r, int i, int) { return r.canopy(i).contact_drag_factor; }},
        {"contact_pairs", "", S::kCluster,
         [](const R& r, int, int) { return static_cast<double>(r.ws.inputs.contact_pairs); }},
        {"min_contact_gap", "m", S::kCluster,
         [](const R& r, int, int) { return r.ws.inputs.min_contact_gap_m; }},
        // Inflated canopy size (the canopy model's r and h; without it, 0).
        {"canopy_radius", "m", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).canopy.radius_m; }},
        {"canopy_height", "m", S::kCanopy,
         [](const R& r, int i, int) { return r.canopy(i).canopy.height_m; }},
    };
    all.insert(all.end(), common.begin(), common.end());
    return all;
  }();
  return specs;
}

namespace detail {

/// Calls f(spec, leg, axis, name) for every column of the specs in output order; name() builds
/// the column's name (only the header needs it, so rows never build strings).
template <class L, class F>
void for_each_column(const system::PrpsModel& model, F&& f) {
  static constexpr std::array<const char*, 3> kAxes{"x", "y", "z"};
  for (const ColumnSpec<L>& c : column_specs<L>()) {
    const auto each_axis = [&](int leg, const auto& prefix) {
      for (int a = 0; a < 3; ++a) {
        f(c, leg, a, [&] { return prefix() + "_N_" + kAxes[a]; });
      }
    };
    const auto base = [&] { return std::string(c.name); };
    switch (c.scope) {
      case ColumnScope::kSystem:
        f(c, 0, 0, base);
        break;
      case ColumnScope::kSystemAxis:
        each_axis(0, base);
        break;
      case ColumnScope::kCluster:
        if constexpr (L::kCanopies > 1) f(c, 0, 0, base);
        break;
      case ColumnScope::kCanopy:
      case ColumnScope::kCanopyAxis:
      case ColumnScope::kClusterCanopy:
        if (c.scope == ColumnScope::kClusterCanopy && L::kCanopies < 2) break;
        for (int i = 0; i < L::kCanopies; ++i) {
          const auto named = [&] { return base() + system::canopy_suffix(model, i); };
          if (c.scope != ColumnScope::kCanopyAxis) {
            f(c, i, 0, named);
          } else {
            each_axis(i, named);
          }
        }
        break;
      case ColumnScope::kConfluence:
      case ColumnScope::kConfluenceAxis:
        if constexpr (L::kConfluence) {
          const auto named = [&] { return base() + "_confluence"; };
          if (c.scope == ColumnScope::kConfluence) {
            f(c, 0, 0, named);
          } else {
            each_axis(0, named);
          }
        }
        break;
    }
  }
}

}  // namespace detail

/// Every column of a run of `model` (layout L): t, q, u, then column_specs (SI units; io converts
/// angles to degrees).
template <class L>
std::vector<Column> history_columns_of(const system::PrpsModel& model) {
  std::vector<Column> c;
  c.push_back({"t", "s"});
  const system::StateNames names = system::state_names(model);
  for (int i = 0; i < L::kNq; ++i) c.push_back({names.q[i], names.q_units[i]});
  for (int i = 0; i < L::kNu; ++i) c.push_back({names.u[i], names.u_units[i]});
  detail::for_each_column<L>(model, [&](const ColumnSpec<L>& spec, int, int, const auto& name) {
    c.push_back({name(), spec.unit});
  });
  return c;
}

/// One history row from a state evaluated into ws (Fill::kAll), with its energy.
template <class L>
void fill_row(const RowContext<L>& row, std::vector<double>& out) {
  std::size_t i = 0;
  out[i++] = row.t;
  for (int k = 0; k < L::kNy; ++k) out[i++] = row.y[k];
  detail::for_each_column<L>(row.model,
                             [&](const ColumnSpec<L>& spec, int leg, int axis, const auto&) {
                               out[i++] = spec.value(row, leg, axis);
                             });
}

}  // namespace prps::sim
