#pragma once
// Air density and its altitude gradient from a precomputed table, for the equations of motion.
//
// The SRB and end-to-end cases sample the atmosphere three times per evaluation (payload CG,
// riser end J2 and parachute CG), and each analytic sample costs an exp and a log (~200
// instructions, 5 % of an evaluation). The table holds ρ and dρ/dh at nodes every 25 m and
// interpolates with cubic Hermite polynomials, which match both at every node: the error bound
// (Δh)⁴/384 · max|ρ''''| is ~3e-13 of ρ for a 7-9 km density scale height (tests check 1e-12
// against the analytic atmosphere). Intervals that contain a layer base (a kink of the lapse
// rate) and altitudes outside the table go to the analytic atmosphere.
#include <vector>

#include "prps/models/atmosphere.hpp"

namespace prps::models {

/// Density and its gradient with respect to the geometric altitude.
struct DensitySample {
  double density_kg_per_m3 = 0.0;
  double gradient_kg_per_m4 = 0.0;
};

class DensityTable {
 public:
  static constexpr double kSpacing_m = 25.0;
  static constexpr double kLowest_m = -1000.0;
  static constexpr double kHighest_m = 30000.0;

  /// Tabulates `atmosphere` on [kLowest_m, kHighest_m].
  explicit DensityTable(const Atmosphere& atmosphere);

  /// ρ and dρ/dh at `altitude_m`; `atmosphere` (the one tabulated) answers outside the table and
  /// next to layer bases. Holding no pointer keeps the table safe to copy with its owner.
  DensitySample at(double altitude_m, const Atmosphere& atmosphere) const {
    const double s = (altitude_m - kLowest_m) * (1.0 / kSpacing_m);
    if (s >= 0.0 && s < static_cast<double>(nodes_.size() - 1)) {
      const auto i = static_cast<std::size_t>(s);
      if (smooth_[i]) {
        const Node& a = nodes_[i];
        const Node& b = nodes_[i + 1];
        // Cubic Hermite on [0, 1]: values and slopes (scaled by the spacing) at both ends.
        const double x = s - static_cast<double>(i), x2 = x * x, x3 = x2 * x;
        const double h00 = 2 * x3 - 3 * x2 + 1, h10 = x3 - 2 * x2 + x;
        const double h01 = -2 * x3 + 3 * x2, h11 = x3 - x2;
        const double ma = a.gradient * kSpacing_m, mb = b.gradient * kSpacing_m;
        const double d00 = 6 * x2 - 6 * x, d10 = 3 * x2 - 4 * x + 1;
        const double d01 = -6 * x2 + 6 * x, d11 = 3 * x2 - 2 * x;
        return {h00 * a.density + h10 * ma + h01 * b.density + h11 * mb,
                (d00 * a.density + d10 * ma + d01 * b.density + d11 * mb) * (1.0 / kSpacing_m)};
      }
    }
    const AtmosphereSample s_exact = atmosphere.sample(altitude_m);
    return {s_exact.density_kg_per_m3, s_exact.density_gradient_kg_per_m4};
  }

 private:
  struct Node {
    double density, gradient;
  };
  std::vector<Node> nodes_;
  std::vector<bool> smooth_;  // per interval: no layer base inside (or on its far end)
};

}  // namespace prps::models
