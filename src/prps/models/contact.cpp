#include "prps/models/contact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace prps::models {

void validate(const ContactParams& p) {
  if (!(std::isfinite(p.pressure_coefficient) && p.pressure_coefficient > 0.0)) {
    throw std::invalid_argument("contact: pressure_coefficient must be finite and > 0");
  }
  if (!(std::isfinite(p.damping_ratio) && p.damping_ratio >= 0.0)) {
    throw std::invalid_argument("contact: damping_ratio must be finite and >= 0");
  }
  if (!(p.drag_loss >= 0.0 && p.drag_loss <= 1.0)) {
    throw std::invalid_argument("contact: drag_loss must be in [0, 1]");
  }
}

ContactPair contact(const ContactParams& params, const ContactBody& i, const ContactBody& j) {
  ContactPair out;
  const Vec3 d_N = i.centre_N - j.centre_N;
  const double distance = d_N.norm();
  out.gap_m = distance - i.radius_m - j.radius_m;
  if (!(out.gap_m < 0.0) || distance == 0.0) return out;
  const double overlap = -out.gap_m;
  const Vec3 n = d_N / distance;  // from j to i
  out.overlap_rate_m_per_s =
      i.radius_rate_m_per_s + j.radius_rate_m_per_s - n.dot(i.velocity_N - j.velocity_N);
  // Pressure-like stiffness per metre of overlap and the pair's damper.
  const double q_mean = 0.5 * (i.dynamic_pressure_Pa + j.dynamic_pressure_Pa);
  const double r_mean = 0.5 * (i.radius_m + j.radius_m);
  const double k = params.pressure_coefficient * q_mean * 3.14159265358979323846 * r_mean;
  const double m_red = i.mass_kg * j.mass_kg / (i.mass_kg + j.mass_kg);
  const double c = 2.0 * params.damping_ratio * std::sqrt(std::max(k * m_red, 0.0));
  out.force_N = std::max(0.0, k * overlap + c * out.overlap_rate_m_per_s);
  out.force_on_i_N = out.force_N * n;
  // Drag area lost while overlapping, at most all of it.
  out.drag_factor_i = std::max(0.0, 1.0 - params.drag_loss * overlap / (2.0 * i.radius_m));
  out.drag_factor_j = std::max(0.0, 1.0 - params.drag_loss * overlap / (2.0 * j.radius_m));
  return out;
}

}  // namespace prps::models
