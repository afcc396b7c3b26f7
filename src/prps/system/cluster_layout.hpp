#pragma once
// The recovery system as a tree of bodies (CLUSTERS.md section 1): the payload B1 on a free
// 6-DoF joint, and N legs, each a riser R_i (universal Y-Z joint plus its extension L_i) and a
// canopy B3_i (spherical joint at the riser's far end J2_i: Y-X-Z for one canopy as in the paper,
// Y-Z-X in a cluster, see kCanopySequence). Two attachment forms:
//   payload:    every leg's riser hangs from its own point r_J1i on B1 (6 + 6N speeds);
//   confluence: one main riser from B1 to a confluence point, the N legs from its far end
//               (9 + 6N speeds).
// The layout is a compile-time constant per (N, form): the Kane core is instantiated for each
// (multibody/chain.hpp), so every index is a constant and the per-body loops unroll (a cluster's
// solve goes by leg blocks, multibody/kane.hpp). One template
// serves every N; nothing is written out per N.
//
// Speed order:
//   payload rotations 0..2 | [confluence riser rotations] | per leg: riser Y-Z, canopy (3) |
//   payload CG translation (3) | [confluence riser length] | per leg: riser length.
// For N = 1 in the payload form with Euler attitude this is the paper's order (Eqs. 7-8,
// state_layout.hpp), so the paper's model is this template's first instance, not a separate
// code path.
//
// Attitude (issue 14): with Attitude::kEuler the payload's attitude and every canopy joint are
// Euler angles and the same index addresses a coordinate and the speed that drives it. With
// Attitude::kQuaternion the payload's attitude and every canopy's joint are unit quaternions
// (4 coordinates for 3 speeds, multibody/chain.hpp; the risers keep their universal joint, whose
// singularity is a riser at right angles to the payload's axis), so the coordinates are the
// speeds' order with one more entry per quaternion: q_of(speed) gives a speed's coordinate.
#include <array>
#include <stdexcept>
#include <type_traits>

#include "prps/multibody/chain.hpp"

namespace prps::system {

/// How the legs hang from the payload (CLUSTERS.md section 1).
enum class AttachmentForm { kPayload, kConfluence };

/// How the payload's attitude and the canopy joints are parametrised (issue 14, docs/model.md).
enum class Attitude { kEuler, kQuaternion };

/// Largest number of canopies a system may have: every (N, form, attitude) up to it is compiled in
/// (one generated file each, CMakeLists.txt: keep the two in step).
inline constexpr int kMaxCanopies = 4;

template <int N, AttachmentForm Form, Attitude A = Attitude::kEuler>
struct ClusterLayout {
  static_assert(N >= 1 && N <= kMaxCanopies, "1 to kMaxCanopies canopies");
  static constexpr int kCanopies = N;
  static constexpr AttachmentForm kForm = Form;
  static constexpr bool kConfluence = Form == AttachmentForm::kConfluence;
  static constexpr Attitude kAttitude = A;
  static constexpr bool kQuaternion = A == Attitude::kQuaternion;

  // Bodies: payload, [confluence riser], then riser and canopy of each leg.
  static constexpr int kPayloadBody = 0;
  static constexpr int kConfluenceBody = kConfluence ? 1 : -1;
  static constexpr int kFirstLegBody = kConfluence ? 2 : 1;
  static constexpr int kNb = kFirstLegBody + 2 * N;
  static constexpr int riser_body(int leg) { return kFirstLegBody + 2 * leg; }
  static constexpr int canopy_body(int leg) { return kFirstLegBody + 2 * leg + 1; }

  // Speeds (the coordinates of an Euler layout too; q_of maps a speed to its coordinate).
  static constexpr int kPayloadRotation = 0;
  static constexpr int kConfluenceRotation = kConfluence ? 3 : -1;
  static constexpr int kFirstLegRotation = kConfluence ? 5 : 3;
  static constexpr int riser_rotation(int leg) { return kFirstLegRotation + 5 * leg; }
  static constexpr int canopy_rotation(int leg) { return kFirstLegRotation + 5 * leg + 2; }
  static constexpr int kTranslation = kFirstLegRotation + 5 * N;
  static constexpr int kConfluenceExtension = kConfluence ? kTranslation + 3 : -1;
  static constexpr int kFirstLegExtension = kTranslation + (kConfluence ? 4 : 3);
  static constexpr int riser_extension(int leg) { return kFirstLegExtension + leg; }
  /// The canopy joint's Euler sequence, riser -> canopy. One canopy: the paper's Y-X-Z (Eq. 6),
  /// whose middle angle phi_par (about the canopy's own axis) fails at +-90 deg. A cluster:
  /// Y-Z-X, the turn about the canopy's axis last. A cluster's payload yaws under its canopies
  /// (the legs' attachments are off its axis, wind and contact push sideways) and nothing in the
  /// model resists the canopies' twist relative to their risers, so with Y-X-Z 5.4 % of the
  /// Orion-like one-out Monte Carlo runs stopped at 90 deg of twist; with Y-Z-X the singularity
  /// (middle angle psi_par = +-90 deg) is a canopy axis at right angles to its riser, which
  /// flight never reaches, and a canopy may twist without limit (docs/model.md).
  static constexpr bool kCanopyTwistLast = N > 1;
  static constexpr multibody::EulerSequence kCanopySequence =
      kCanopyTwistLast ? multibody::EulerSequence{{multibody::Axis::kY, multibody::Axis::kZ,
                                                   multibody::Axis::kX},
                                                  3}
                       : multibody::EulerSequence{
                             {multibody::Axis::kY, multibody::Axis::kX, multibody::Axis::kZ}, 3};
  /// Position in the canopy joint's sequence of its angle about Y (axis 0: theta_par), X (1:
  /// phi_par) or Z (2: psi_par): initial conditions and names go by axis.
  static constexpr int canopy_axis_slot(int axis) {
    if (axis == 0 || !kCanopyTwistLast) return axis;
    return axis == 1 ? 2 : 1;
  }
  /// Coordinate of leg `leg`'s canopy angle about Y, X or Z (Euler attitude only).
  static constexpr int canopy_angle(int leg, int axis) {
    return canopy_rotation(leg) + canopy_axis_slot(axis);
  }
  static constexpr int kNu = kFirstLegExtension + N;
  /// Quaternion joints: the payload's and one per canopy (none with Euler attitude).
  static constexpr int kQuaternionJoints = kQuaternion ? 1 + N : 0;
  static constexpr int kNq = kNu + kQuaternionJoints;
  static constexpr int kNy = kNq + kNu;

  /// The coordinate of `speed` (for a quaternion joint's first speed, the quaternion's w): the
  /// speed's index plus one for every quaternion whose speeds come before it.
  static constexpr int q_of(int speed) {
    if constexpr (!kQuaternion) {
      return speed;
    } else {
      int extra = speed > kPayloadRotation ? 1 : 0;
      for (int i = 0; i < N; ++i) extra += speed > canopy_rotation(i) ? 1 : 0;
      return speed + extra;
    }
  }
  static constexpr int kTranslationQ = q_of(kTranslation);
  static constexpr int riser_rotation_q(int leg) { return q_of(riser_rotation(leg)); }
  static constexpr int canopy_rotation_q(int leg) { return q_of(canopy_rotation(leg)); }
  static constexpr int riser_extension_q(int leg) { return q_of(riser_extension(leg)); }
  static constexpr int kConfluenceRotationQ = kConfluence ? q_of(kConfluenceRotation) : -1;
  static constexpr int kConfluenceExtensionQ = kConfluence ? q_of(kConfluenceExtension) : -1;
  /// Whether `speed` is one of a quaternion joint's three (its coordinate rate is not the speed).
  static constexpr bool is_quaternion_speed(int speed) {
    if constexpr (!kQuaternion) {
      return false;
    } else {
      if (speed >= kPayloadRotation && speed < kPayloadRotation + 3) return true;
      for (int i = 0; i < N; ++i) {
        if (speed >= canopy_rotation(i) && speed < canopy_rotation(i) + 3) return true;
      }
      return false;
    }
  }

  /// Scales every quaternion in the coordinates `q` (the head of a state [q; u] will do) to unit
  /// norm and, with `qdot`, its rate by the same factor: qdot = 1/2 q (x) (0, omega) is linear
  /// in q and nothing else depends on |q| (math/quaternion.hpp), so qdot stays the derivative at
  /// the scaled q. A no-op for Euler attitude.
  template <class QVec>
  static void normalize_quaternions(QVec& q, QVec* qdot = nullptr) {
    if constexpr (kQuaternion) {
      const auto scale = [&](int c) {
        const double n = q.template segment<4>(c).norm();
        if (!(n > 0.0)) return;
        q.template segment<4>(c) /= n;
        if (qdot) qdot->template segment<4>(c) /= n;
      };
      scale(q_of(kPayloadRotation));
      for (int i = 0; i < N; ++i) scale(canopy_rotation_q(i));
    }
  }

  /// Every riser body's extension coordinate (confluence riser first), in body order.
  static constexpr int extension_of_body(int body) {
    if (body == kConfluenceBody) return kConfluenceExtension;
    return riser_extension((body - kFirstLegBody) / 2);
  }

  static constexpr std::array<multibody::BodySpec, kNb> bodies() {
    using multibody::Axis;
    using multibody::JointSpec;
    std::array<multibody::BodySpec, kNb> b{};
    // Payload: free body, attitude N -> B1 by Y, Z, X (Eq. 4); body rates, CG velocity in N.
    multibody::BodySpec& payload = b[kPayloadBody];
    payload.joint.kind = JointSpec::Kind::kFree;
    payload.joint.rotation = {{Axis::kY, Axis::kZ, Axis::kX}, 3};
    payload.joint.quaternion = kQuaternion;
    payload.joint.angle_index = q_of(kPayloadRotation);
    payload.joint.rate_index = kPayloadRotation;
    payload.joint.position_index = kTranslationQ;
    payload.joint.velocity_index = kTranslation;
    // A jointed body: its Euler sequence from the parent, angles and rates from `rotation` on.
    const auto euler_joint = [](multibody::BodySpec& body, multibody::EulerSequence sequence,
                                int rotation, int parent, multibody::PointSpec attachment) {
      body.joint.kind = JointSpec::Kind::kEuler;
      body.joint.rotation = sequence;
      body.joint.angle_index = q_of(rotation);
      body.joint.rate_index = rotation;
      body.joint.parent = parent;
      body.joint.attachment = attachment;
    };
    // A riser: universal joint Y then Z (Eq. 5) at its attachment, CG at L/2 along its X (Eq. 16).
    const auto riser = [&euler_joint](multibody::BodySpec& r, int rotation, int extension,
                                      int parent, multibody::PointSpec attachment) {
      euler_joint(r, {{Axis::kY, Axis::kZ, Axis::kX}, 2}, rotation, parent, attachment);
      r.cg = {extension, Axis::kX, 0.5, q_of(extension)};
    };
    // The legs' joint point: a fixed point of B1 (payload form, offset set per leg), or the far
    // end of the confluence riser.
    multibody::PointSpec leg_attachment{};
    int leg_parent = kPayloadBody;
    if constexpr (kConfluence) {
      riser(b[kConfluenceBody], kConfluenceRotation, kConfluenceExtension, kPayloadBody, {});
      leg_attachment = {kConfluenceExtension, Axis::kX, 1.0, kConfluenceExtensionQ};
      leg_parent = kConfluenceBody;
    }
    for (int i = 0; i < N; ++i) {
      riser(b[riser_body(i)], riser_rotation(i), riser_extension(i), leg_parent, leg_attachment);
      // Canopy: spherical joint at J2 = J1 + L X_B2, riser -> canopy by kCanopySequence (Eq. 6
      // for one canopy); its CG at Lcm along X_B3 (Eq. 17, set per evaluation).
      euler_joint(b[canopy_body(i)], kCanopySequence, canopy_rotation(i), riser_body(i),
                  {riser_extension(i), Axis::kX, 1.0, riser_extension_q(i)});
      b[canopy_body(i)].joint.quaternion = kQuaternion;
    }
    return b;
  }

  static constexpr multibody::ChainTopology<kNu, kNb, kNq> kTopology =
      multibody::make_chain<kNu, kNb, kNq>(bodies());
};

/// Which layout a model has, known at run time (the scenario says it).
struct LayoutId {
  int canopies = 1;
  AttachmentForm form = AttachmentForm::kPayload;
  Attitude attitude = Attitude::kEuler;
};

/// Calls f(ClusterLayout<N, Form, Attitude>{}) for the layout `id`: the one place where a run-time
/// system description picks its compiled instance. Throws std::invalid_argument
/// outside 1..kMaxCanopies.
template <class F>
decltype(auto) dispatch_layout(const LayoutId& id, F&& f) {
  const auto with_attitude = [&](auto n, auto form) -> decltype(auto) {
    constexpr int n_canopies = decltype(n)::value;
    constexpr AttachmentForm attachment = decltype(form)::value;
    if (id.attitude == Attitude::kQuaternion) {
      return f(ClusterLayout<n_canopies, attachment, Attitude::kQuaternion>{});
    }
    return f(ClusterLayout<n_canopies, attachment, Attitude::kEuler>{});
  };
  const auto with_form = [&](auto n) -> decltype(auto) {
    if (id.form == AttachmentForm::kConfluence) {
      return with_attitude(n,
                           std::integral_constant<AttachmentForm, AttachmentForm::kConfluence>{});
    }
    return with_attitude(n, std::integral_constant<AttachmentForm, AttachmentForm::kPayload>{});
  };
  switch (id.canopies) {
    case 1:
      return with_form(std::integral_constant<int, 1>{});
    case 2:
      return with_form(std::integral_constant<int, 2>{});
    case 3:
      return with_form(std::integral_constant<int, 3>{});
    case 4:
      return with_form(std::integral_constant<int, 4>{});
    default:
      throw std::invalid_argument("a system has 1 to 4 canopies");
  }
}

/// The paper's system (N = 1, payload form).
using PaperLayout = ClusterLayout<1, AttachmentForm::kPayload>;

}  // namespace prps::system
