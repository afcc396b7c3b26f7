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
constexpr multibody::EulerSequence kPayloadSequence = OneCanopy::bodies()[0].joint.rotation;

// Rotation C_P_C and relative angular velocity (child frame) of Euler angles and rates in Seq.
template <multibody::EulerSequence Seq>
void joint_motion(const double* angles, const double* rates, Mat3& C, Vec3& w_rel_C) {
  multibody::EulerJointState s;
  s.Gamma.setZero();
  multibody::evaluate_euler<Seq>(angles, rates, s);
  C = s.C_P_C;
  w_rel_C = s.w_rel_C;
}

// The angles of Seq that give C and the rates that give w_rel_C there.
template <multibody::EulerSequence Seq>
void joint_coordinates(const Mat3& C, const Vec3& w_rel_C, double* angles, double* rates) {
  const Vec3 a = multibody::euler_angles<Seq>(C);
  multibody::EulerJointState s;
  s.Gamma.setZero();
  const std::array<double, 3> zero{};
  multibody::evaluate_euler<Seq>(a.data(), zero.data(), s);
  const Vec3 r = s.Gamma.partialPivLu().solve(w_rel_C);
  for (int i = 0; i < 3; ++i) {
    angles[i] = a[i];
    rates[i] = r[i];
  }
}

// A leg's canopy rotation and relative angular velocity, whatever its form (not by axis).
void canopy_motion(const LegState& leg, Mat3& C, Vec3& w) {
  switch (leg.canopy_form) {
    case CanopyForm::kEulerYXZ:
      joint_motion<OneCanopy::kCanopySequence>(leg.canopy_q.data(), leg.canopy_u.data(), C, w);
      return;
    case CanopyForm::kEulerYZX:
      joint_motion<Cluster::kCanopySequence>(leg.canopy_q.data(), leg.canopy_u.data(), C, w);
      return;
    case CanopyForm::kQuaternion:
      C = math::quaternion_rotation(leg.canopy_q.data());
      w = Vec3(leg.canopy_u[0], leg.canopy_u[1], leg.canopy_u[2]);
      return;
    case CanopyForm::kByAxis:
      break;
  }
  throw std::logic_error("canopy_motion: angles by axis have no sequence yet");
}

// A leg's canopy coordinates in the form `target` (by-axis angles are first read in the Euler
// sequence `by_axis_twist_last` says: that of the layout the leg joins).
void convert_canopy(LegState& leg, CanopyForm target, bool by_axis_twist_last) {
  if (leg.canopy_form == CanopyForm::kByAxis) {
    // By axis (Y, X, Z): Y-Z-X takes the Z angle second.
    if (by_axis_twist_last) {
      std::swap(leg.canopy_q[1], leg.canopy_q[2]);
      std::swap(leg.canopy_u[1], leg.canopy_u[2]);
    }
    leg.canopy_form = by_axis_twist_last ? CanopyForm::kEulerYZX : CanopyForm::kEulerYXZ;
  }
  if (leg.canopy_form == target) return;
  Mat3 C;
  Vec3 w;
  canopy_motion(leg, C, w);
  leg.canopy_q = {};
  switch (target) {
    case CanopyForm::kEulerYXZ:
      joint_coordinates<OneCanopy::kCanopySequence>(C, w, leg.canopy_q.data(), leg.canopy_u.data());
      break;
    case CanopyForm::kEulerYZX:
      joint_coordinates<Cluster::kCanopySequence>(C, w, leg.canopy_q.data(), leg.canopy_u.data());
      break;
    case CanopyForm::kQuaternion: {
      const Vec4 q = math::quaternion_of(C);
      for (int i = 0; i < 4; ++i) leg.canopy_q[i] = q[i];
      leg.canopy_u = {w.x(), w.y(), w.z()};
      break;
    }
    case CanopyForm::kByAxis:
      throw std::logic_error("convert_canopy: no target sequence");
  }
  leg.canopy_form = target;
}

// The canopy form of layout L.
template <class L>
constexpr CanopyForm canopy_form_of() {
  if (L::kQuaternion) return CanopyForm::kQuaternion;
  return L::kCanopyTwistLast ? CanopyForm::kEulerYZX : CanopyForm::kEulerYXZ;
}

}  // namespace

Mat3 payload_rotation(const SystemState& state) {
  if (state.payload_quaternion) return math::quaternion_rotation(state.payload_attitude.data());
  multibody::EulerJointState s;
  multibody::evaluate_euler_rotation<kPayloadSequence>(state.payload_attitude.data(), s);
  return s.C_P_C;
}

SystemState split_state(const LayoutId& layout, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& u) {
  return dispatch_layout(layout, [&](auto l) {
    using L = decltype(l);
    SystemState s;
    s.payload_quaternion = L::kQuaternion;
    s.payload_attitude.head<3>() = q.template segment<3>(0);
    if constexpr (L::kQuaternion) s.payload_attitude = q.template segment<4>(0);
    s.w_NB1_B1_rad_per_s = u.template segment<3>(L::kPayloadRotation);
    s.r_NO1_N_m = q.template segment<3>(L::kTranslationQ);
    s.v_NO1_N_m_per_s = u.template segment<3>(L::kTranslation);
    if constexpr (L::kConfluence) {
      s.confluence_q = {q[L::kConfluenceRotationQ], q[L::kConfluenceRotationQ + 1],
                        q[L::kConfluenceExtensionQ]};
      s.confluence_u = {u[L::kConfluenceRotation], u[L::kConfluenceRotation + 1],
                        u[L::kConfluenceExtension]};
    }
    s.legs.resize(L::kCanopies);
    for (int i = 0; i < L::kCanopies; ++i) {
      LegState& leg = s.legs[i];
      for (int a = 0; a < 2; ++a) {
        leg.riser_angles_rad[a] = q[L::riser_rotation_q(i) + a];
        leg.riser_rates_rad_per_s[a] = u[L::riser_rotation(i) + a];
      }
      leg.canopy_form = canopy_form_of<L>();
      for (int a = 0; a < (L::kQuaternion ? 4 : 3); ++a) {
        leg.canopy_q[a] = q[L::canopy_rotation_q(i) + a];
      }
      for (int a = 0; a < 3; ++a) leg.canopy_u[a] = u[L::canopy_rotation(i) + a];
      leg.length_m = q[L::riser_extension_q(i)];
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
    if (state.payload_quaternion == L::kQuaternion) {
      q.head(L::kQuaternion ? 4 : 3) = state.payload_attitude.head(L::kQuaternion ? 4 : 3);
    } else if constexpr (L::kQuaternion) {
      q.template head<4>() = math::quaternion_of(payload_rotation(state));
    } else {
      q.template head<3>() = multibody::euler_angles<kPayloadSequence>(payload_rotation(state));
    }
    u.template segment<3>(L::kPayloadRotation) = state.w_NB1_B1_rad_per_s;
    q.template segment<3>(L::kTranslationQ) = state.r_NO1_N_m;
    u.template segment<3>(L::kTranslation) = state.v_NO1_N_m_per_s;
    if constexpr (L::kConfluence) {
      for (int a = 0; a < 2; ++a) {
        q[L::kConfluenceRotationQ + a] = state.confluence_q[a];
        u[L::kConfluenceRotation + a] = state.confluence_u[a];
      }
      q[L::kConfluenceExtensionQ] = state.confluence_q[2];
      u[L::kConfluenceExtension] = state.confluence_u[2];
    }
    for (int i = 0; i < L::kCanopies; ++i) {
      LegState leg = state.legs[i];
      convert_canopy(leg, canopy_form_of<L>(), L::kCanopyTwistLast);
      for (int a = 0; a < 2; ++a) {
        q[L::riser_rotation_q(i) + a] = leg.riser_angles_rad[a];
        u[L::riser_rotation(i) + a] = leg.riser_rates_rad_per_s[a];
      }
      for (int a = 0; a < (L::kQuaternion ? 4 : 3); ++a) {
        q[L::canopy_rotation_q(i) + a] = leg.canopy_q[a];
      }
      for (int a = 0; a < 3; ++a) u[L::canopy_rotation(i) + a] = leg.canopy_u[a];
      q[L::riser_extension_q(i)] = leg.length_m;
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
  const Mat3 C_N_B1 = payload_rotation(state);
  return {state.r_NO1_N_m + C_N_B1 * r_B1_m,
          state.v_NO1_N_m_per_s + C_N_B1 * state.w_NB1_B1_rad_per_s.cross(r_B1_m)};
}

}  // namespace prps::system
