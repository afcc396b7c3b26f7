#pragma once
// The PRPS generalized coordinates and speeds (Eqs. 7-8; MODEL.md section 1) and their names.
#include <array>
#include <string_view>

#include "prps/math/types.hpp"
#include "prps/system/cluster_layout.hpp"

namespace prps::system {

inline constexpr int kNq = 12;  // generalized coordinates
inline constexpr int kNu = 12;  // generalized speeds
inline constexpr int kNb = 3;   // bodies
inline constexpr int kNy = kNq + kNu;

using QVec = Vec<kNq>;
using UVec = Vec<kNu>;
using YVec = Vec<kNy>;  // integrator state [q; u]

/// q = [theta_pay, psi_pay, phi_pay, theta_riser, psi_riser, theta_par, phi_par, psi_par,
///      x0, y0, z0, L_riser]; u = [p, q, r (omega of B1 in B1), theta_riser_dot, psi_riser_dot,
///      theta_par_dot, phi_par_dot, psi_par_dot, vx0, vy0, vz0 (velocity of O1 in N), L_riser_dot].
/// The same index addresses a coordinate and the speed that drives it.
enum Index : int {
  kThetaPay = 0,
  kPsiPay = 1,
  kPhiPay = 2,
  kThetaRiser = 3,
  kPsiRiser = 4,
  kThetaPar = 5,
  kPhiPar = 6,
  kPsiPar = 7,
  kX0 = 8,
  kY0 = 9,
  kZ0 = 10,
  kLRiser = 11,
};

enum Body : int { kPayload = 0, kRiser = 1, kParachute = 2 };

inline constexpr std::array<std::string_view, kNq> kQNames{
    "theta_pay", "psi_pay", "phi_pay", "theta_riser", "psi_riser", "theta_par",
    "phi_par",   "psi_par", "x0",      "y0",          "z0",        "L_riser"};
inline constexpr std::array<std::string_view, kNu> kUNames{
    "p_pay",         "q_pay",         "r_pay",       "theta_riser_dot",
    "psi_riser_dot", "theta_par_dot", "phi_par_dot", "psi_par_dot",
    "vx0",           "vy0",           "vz0",         "L_riser_dot"};
/// Units of q and u in SI (angles in rad, lengths in m).
inline constexpr std::array<std::string_view, kNq> kQUnits{"rad", "rad", "rad", "rad", "rad", "rad",
                                                           "rad", "rad", "m",   "m",   "m",   "m"};
inline constexpr std::array<std::string_view, kNu> kUUnits{"rad/s", "rad/s", "rad/s", "rad/s",
                                                           "rad/s", "rad/s", "rad/s", "rad/s",
                                                           "m/s",   "m/s",   "m/s",   "m/s"};
inline constexpr std::array<std::string_view, kNb> kBodyNames{"payload", "riser", "parachute"};

// The paper's order is the first cluster layout's (cluster_layout.hpp).
static_assert(PaperLayout::kNu == kNu && PaperLayout::kNb == kNb);
static_assert(PaperLayout::riser_rotation(0) == kThetaRiser &&
              PaperLayout::canopy_rotation(0) == kThetaPar);
static_assert(PaperLayout::kTranslation == kX0 && PaperLayout::riser_extension(0) == kLRiser);
static_assert(PaperLayout::riser_body(0) == kRiser && PaperLayout::canopy_body(0) == kParachute);

/// True for the coordinates that are angles (converted to degrees at the io boundary).
constexpr bool is_angle(int i) {
  return i < kX0;
}

}  // namespace prps::system
