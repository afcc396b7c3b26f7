#include "prps/system/state_mapping.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "prps/math/rotations.hpp"
#include "prps/multibody/euler_sequence.hpp"

namespace prps::system {

namespace {

using OneCanopy = ClusterLayout<1, AttachmentForm::kPayload>;
using Cluster = ClusterLayout<2, AttachmentForm::kPayload>;
static_assert(!OneCanopy::kCanopyTwistLast && Cluster::kCanopyTwistLast);

// Rotation C_P_C and relative angular velocity (child frame) of a canopy joint.
template <multibody::EulerSequence Seq>
void joint_motion(const std::array<double, 3>& angles, const std::array<double, 3>& rates, Mat3& C,
                  Vec3& w_rel_C) {
  multibody::EulerJointState s;
  s.Gamma.setZero();
  multibody::evaluate_euler<Seq>(angles.data(), rates.data(), s);
  C = s.C_P_C;
  w_rel_C = s.w_rel_C;
}

// The angles of Seq that give C (C = R_y(a0) R_x(a1) R_z(a2) or R_y(a0) R_z(a1) R_x(a2)), and the
// rates that give w_rel_C there.
template <multibody::EulerSequence Seq, bool TwistLast>
void joint_coordinates(const Mat3& C, const Vec3& w_rel_C, std::array<double, 3>& angles,
                       std::array<double, 3>& rates) {
  if constexpr (TwistLast) {  // Y-Z-X: C(1,0) = sin a1
    angles = {std::atan2(-C(2, 0), C(0, 0)), std::asin(std::clamp(C(1, 0), -1.0, 1.0)),
              std::atan2(-C(1, 2), C(1, 1))};
  } else {  // Y-X-Z: C(1,2) = -sin a1
    angles = {std::atan2(C(0, 2), C(2, 2)), std::asin(std::clamp(-C(1, 2), -1.0, 1.0)),
              std::atan2(C(1, 0), C(1, 1))};
  }
  multibody::EulerJointState s;
  s.Gamma.setZero();
  const std::array<double, 3> zero{};
  multibody::evaluate_euler<Seq>(angles.data(), zero.data(), s);
  const Vec3 r = s.Gamma.partialPivLu().solve(w_rel_C);
  rates = {r[0], r[1], r[2]};
}

// A leg's canopy angles and rates in the sequence `twist_last`.
void convert_canopy(LegState& leg, bool twist_last) {
  if (!leg.canopy_twist_last) {
    // By axis (Y, X, Z): Y-Z-X takes the Z angle second.
    if (twist_last) {
      std::swap(leg.canopy_angles_rad[1], leg.canopy_angles_rad[2]);
      std::swap(leg.canopy_rates_rad_per_s[1], leg.canopy_rates_rad_per_s[2]);
    }
    leg.canopy_twist_last = twist_last;
    return;
  }
  if (*leg.canopy_twist_last == twist_last) return;
  Mat3 C;
  Vec3 w;
  if (*leg.canopy_twist_last) {
    joint_motion<Cluster::kCanopySequence>(leg.canopy_angles_rad, leg.canopy_rates_rad_per_s, C, w);
    joint_coordinates<OneCanopy::kCanopySequence, false>(C, w, leg.canopy_angles_rad,
                                                         leg.canopy_rates_rad_per_s);
  } else {
    joint_motion<OneCanopy::kCanopySequence>(leg.canopy_angles_rad, leg.canopy_rates_rad_per_s, C,
                                             w);
    joint_coordinates<Cluster::kCanopySequence, true>(C, w, leg.canopy_angles_rad,
                                                      leg.canopy_rates_rad_per_s);
  }
  leg.canopy_twist_last = twist_last;
}

}  // namespace

SystemState split_state(const LayoutId& layout, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& u) {
  return dispatch_layout(layout, [&](auto l) {
    using L = decltype(l);
    SystemState s;
    s.payload_angles_rad = q.template segment<3>(L::kPayloadRotation);
    s.w_NB1_B1_rad_per_s = u.template segment<3>(L::kPayloadRotation);
    s.r_NO1_N_m = q.template segment<3>(L::kTranslation);
    s.v_NO1_N_m_per_s = u.template segment<3>(L::kTranslation);
    if constexpr (L::kConfluence) {
      s.confluence_q = {q[L::kConfluenceRotation], q[L::kConfluenceRotation + 1],
                        q[L::kConfluenceExtension]};
      s.confluence_u = {u[L::kConfluenceRotation], u[L::kConfluenceRotation + 1],
                        u[L::kConfluenceExtension]};
    }
    s.legs.resize(L::kCanopies);
    for (int i = 0; i < L::kCanopies; ++i) {
      LegState& leg = s.legs[i];
      for (int a = 0; a < 2; ++a) {
        leg.riser_angles_rad[a] = q[L::riser_rotation(i) + a];
        leg.riser_rates_rad_per_s[a] = u[L::riser_rotation(i) + a];
      }
      for (int a = 0; a < 3; ++a) {
        leg.canopy_angles_rad[a] = q[L::canopy_rotation(i) + a];
        leg.canopy_rates_rad_per_s[a] = u[L::canopy_rotation(i) + a];
      }
      leg.canopy_twist_last = L::kCanopyTwistLast;
      leg.length_m = q[L::riser_extension(i)];
      leg.length_rate_m_per_s = u[L::riser_extension(i)];
    }
    return s;
  });
}

void join_state(const LayoutId& layout, const SystemState& state, Eigen::VectorXd& q,
                Eigen::VectorXd& u) {
  dispatch_layout(layout, [&](auto l) {
    using L = decltype(l);
    if (static_cast<int>(state.legs.size()) != L::kCanopies) {
      throw std::invalid_argument(fmt::format("join_state: {} legs for a system of {} canopies",
                                              state.legs.size(), L::kCanopies));
    }
    q = Eigen::VectorXd::Zero(L::kNq);
    u = Eigen::VectorXd::Zero(L::kNu);
    q.template segment<3>(L::kPayloadRotation) = state.payload_angles_rad;
    u.template segment<3>(L::kPayloadRotation) = state.w_NB1_B1_rad_per_s;
    q.template segment<3>(L::kTranslation) = state.r_NO1_N_m;
    u.template segment<3>(L::kTranslation) = state.v_NO1_N_m_per_s;
    if constexpr (L::kConfluence) {
      for (int a = 0; a < 2; ++a) {
        q[L::kConfluenceRotation + a] = state.confluence_q[a];
        u[L::kConfluenceRotation + a] = state.confluence_u[a];
      }
      q[L::kConfluenceExtension] = state.confluence_q[2];
      u[L::kConfluenceExtension] = state.confluence_u[2];
    }
    for (int i = 0; i < L::kCanopies; ++i) {
      LegState leg = state.legs[i];
      convert_canopy(leg, L::kCanopyTwistLast);
      for (int a = 0; a < 2; ++a) {
        q[L::riser_rotation(i) + a] = leg.riser_angles_rad[a];
        u[L::riser_rotation(i) + a] = leg.riser_rates_rad_per_s[a];
      }
      for (int a = 0; a < 3; ++a) {
        q[L::canopy_rotation(i) + a] = leg.canopy_angles_rad[a];
        u[L::canopy_rotation(i) + a] = leg.canopy_rates_rad_per_s[a];
      }
      q[L::riser_extension(i)] = leg.length_m;
      u[L::riser_extension(i)] = leg.length_rate_m_per_s;
    }
  });
}

Vec3 jettison(const JettisonParams& part, PrpsParams& params, SystemState& state) {
  PayloadParams& pay = params.payload;
  const double m = pay.mass_kg, mj = part.mass_kg;
  if (!(mj > 0.0) || !(mj < m)) {
    throw std::invalid_argument(fmt::format(
        "a jettisoned part of {} kg from a payload of {} kg: expected 0 < mass < the payload's", mj,
        m));
  }
  const double m_new = m - mj;
  const Vec3& rj = part.r_cg_O1_B1_m;
  // The new CG from the old one: m_new d + mj rj = 0.
  const Vec3 d = -mj / m_new * rj;
  const auto parallel = [](double mass, const Vec3& r) {
    return mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  };
  // About the old CG: I = I_new + m_new [d] + I_j + mj [rj] (parallel axes).
  const Mat3 I_new =
      pay.inertia_B1_kg_m2 - part.inertia_B1_kg_m2 - parallel(mj, rj) - parallel(m_new, d);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (I_new + I_new.transpose()));
  if (eig.eigenvalues().minCoeff() <= 0.0) {
    throw std::invalid_argument(
        "the payload's inertia after the jettison is not positive definite: the part's inertia "
        "or its CG offset is larger than the payload can give");
  }
  pay.mass_kg = m_new;
  pay.inertia_B1_kg_m2 = I_new;
  if (pay.extent_min_B1_m) {
    *pay.extent_min_B1_m -= d;
    *pay.extent_max_B1_m -= d;
  }
  for (LegParams& leg : params.legs) leg.r_J1_O1_B1_m -= d;
  params.confluence.r_J1_O1_B1_m -= d;
  const Vec3 v_part_N = payload_point(state, rj).v_N_m_per_s;
  const PointMotion new_cg = payload_point(state, d);
  state.r_NO1_N_m = new_cg.r_N_m;
  state.v_NO1_N_m_per_s = new_cg.v_N_m_per_s;
  return v_part_N;
}

PointMotion payload_point(const SystemState& state, const Vec3& r_B1_m) {
  multibody::EulerJointState s;
  const std::array<double, 3> a{state.payload_angles_rad[0], state.payload_angles_rad[1],
                                state.payload_angles_rad[2]};
  multibody::evaluate_euler_rotation<OneCanopy::bodies()[0].joint.rotation>(a.data(), s);
  const Mat3& C_N_B1 = s.C_P_C;
  return {state.r_NO1_N_m + C_N_B1 * r_B1_m,
          state.v_NO1_N_m_per_s + C_N_B1 * state.w_NB1_B1_rad_per_s.cross(r_B1_m)};
}

}  // namespace prps::system
