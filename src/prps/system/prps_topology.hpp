#pragma once
// The joints of the paper as a chain (Sections 3.1-3.2): free Y-Z-X payload (Eq. 4), universal
// Y-Z riser joint with the elastic length (Eqs. 5, 16), spherical Y-X-Z parachute joint (Eq. 6).
// A compile-time constant, so the Kane core is instantiated for it (multibody/chain.hpp).
#include <array>

#include "prps/multibody/chain.hpp"
#include "prps/system/state_layout.hpp"

namespace prps::system {

constexpr std::array<multibody::BodySpec, kNb> prps_bodies() {
  using multibody::Axis;
  using multibody::JointSpec;
  std::array<multibody::BodySpec, kNb> bodies{};

  // Payload: free body, attitude N -> B1 by Y (theta), Z (psi), X (phi) (Eq. 4); rates p, q, r in
  // B1 occupy u[0..2], CG velocity in N (Eq. 8).
  multibody::BodySpec& payload = bodies[kPayload];
  payload.joint.kind = JointSpec::Kind::kFree;
  payload.joint.rotation = {{Axis::kY, Axis::kZ, Axis::kX}, 3};
  payload.joint.angle_index = kThetaPay;
  payload.joint.rate_index = kThetaPay;
  payload.joint.position_index = kX0;
  payload.joint.velocity_index = kX0;

  // Riser: universal joint at J1, B1 -> B2 by Y then Z (Eq. 5); its CG at L/2 along X_B2 (Eq. 16).
  multibody::BodySpec& riser = bodies[kRiser];
  riser.joint.kind = JointSpec::Kind::kEuler;
  riser.joint.rotation = {{Axis::kY, Axis::kZ, Axis::kX}, 2};
  riser.joint.angle_index = kThetaRiser;
  riser.joint.rate_index = kThetaRiser;
  riser.joint.parent = kPayload;
  riser.cg = {kLRiser, Axis::kX, 0.5};

  // Parachute: spherical joint at J2 = J1 + L X_B2, B2 -> B3 by Y, X, Z (Eq. 6); CG at Lcm along
  // X_B3 (Eq. 17, geometry set per evaluation).
  multibody::BodySpec& parachute = bodies[kParachute];
  parachute.joint.kind = JointSpec::Kind::kEuler;
  parachute.joint.rotation = {{Axis::kY, Axis::kX, Axis::kZ}, 3};
  parachute.joint.angle_index = kThetaPar;
  parachute.joint.rate_index = kThetaPar;
  parachute.joint.parent = kRiser;
  parachute.joint.attachment = {kLRiser, Axis::kX, 1.0};
  return bodies;
}

inline constexpr multibody::ChainTopology<kNu, kNb> kPrpsTopology =
    multibody::make_chain<kNu, kNb>(prps_bodies());

}  // namespace prps::system
