#include "prps/system/state_names.hpp"

#include <array>

namespace prps::system {

std::string canopy_suffix(const PrpsModel& model, int leg) {
  const LayoutId id = model.layout();
  if (id.canopies == 1 && id.form == AttachmentForm::kPayload && !model.params().name_canopies) {
    return "";
  }
  return "_" + model.leg(leg).name;
}

StateNames state_names(const PrpsModel& model) {
  return dispatch_layout(model.layout(), [&](auto layout) {
    using L = decltype(layout);
    StateNames n;
    n.q.resize(L::kNq);
    n.u.resize(L::kNu);
    n.q_units.assign(L::kNq, "m");
    n.u_units.assign(L::kNu, "m/s");
    n.is_angle.assign(L::kNq, false);
    // The paper's names (state_layout.hpp) of the leg-level coordinates, with a suffix; `speed`
    // is the speed's index, its coordinate is L::q_of(speed).
    const auto name = [&](int speed, int paper_index, const std::string& suffix) {
      const int c = L::q_of(speed);
      n.q[c] = std::string(kQNames[paper_index]) + suffix;
      n.u[speed] = std::string(kUNames[paper_index]) + suffix;
      if (is_angle(paper_index)) {
        n.is_angle[c] = true;
        n.q_units[c] = "rad";
        n.u_units[speed] = "rad/s";
      }
    };
    // A quaternion joint (issue 14): its four coordinates qw..qz and its three speeds, the body's
    // angular velocity relative to its parent in body components (the payload's keep the
    // paper's p, q, r names).
    const auto quaternion = [&](int speed, const std::string& body, bool payload) {
      const int c = L::q_of(speed);
      static constexpr std::array<const char*, 4> kParts{"qw_", "qx_", "qy_", "qz_"};
      for (int a = 0; a < 4; ++a) {
        n.q[c + a] = kParts[a] + body;
        n.q_units[c + a] = "";
      }
      static constexpr std::array<const char*, 3> kAxes{"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        n.u[speed + a] = payload ? std::string(kUNames[kThetaPay + a])
                                 : "w" + std::string(kAxes[a]) + "_rel_" + body;
        n.u_units[speed + a] = "rad/s";
      }
    };
    for (int i = 0; i < 3; ++i) name(L::kTranslation + i, kX0 + i, "");
    if constexpr (L::kQuaternion) {
      quaternion(L::kPayloadRotation, "pay", true);
    } else {
      for (int i = 0; i < 3; ++i) name(L::kPayloadRotation + i, kThetaPay + i, "");
    }
    if constexpr (L::kConfluence) {
      for (int i = 0; i < 2; ++i) name(L::kConfluenceRotation + i, kThetaRiser + i, "_confluence");
      name(L::kConfluenceExtension, kLRiser, "_confluence");
    }
    for (int leg = 0; leg < L::kCanopies; ++leg) {
      const std::string s = canopy_suffix(model, leg);
      for (int i = 0; i < 2; ++i) name(L::riser_rotation(leg) + i, kThetaRiser + i, s);
      if constexpr (L::kQuaternion) {
        quaternion(L::canopy_rotation(leg), "par" + s, false);
      } else {
        for (int i = 0; i < 3; ++i) name(L::canopy_angle(leg, i), kThetaPar + i, s);
      }
      name(L::riser_extension(leg), kLRiser, s);
    }
    return n;
  });
}

std::vector<std::string> body_names(const PrpsModel& model) {
  return dispatch_layout(model.layout(), [&](auto layout) {
    using L = decltype(layout);
    std::vector<std::string> names(L::kNb);
    names[L::kPayloadBody] = "payload";
    if constexpr (L::kConfluence) names[L::kConfluenceBody] = "riser_confluence";
    for (int i = 0; i < L::kCanopies; ++i) {
      const std::string s = canopy_suffix(model, i);
      names[L::riser_body(i)] = "riser" + s;
      names[L::canopy_body(i)] = s.empty() ? std::string("parachute") : model.leg(i).name;
    }
    return names;
  });
}

}  // namespace prps::system
