#include "prps/models/density_table.hpp"

#include <cmath>

namespace prps::models {

DensityTable::DensityTable(const Atmosphere& atmosphere) {
  const auto n = static_cast<std::size_t>(std::lround((kHighest_m - kLowest_m) / kSpacing_m)) + 1;
  nodes_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const AtmosphereSample s = atmosphere.sample(kLowest_m + kSpacing_m * static_cast<double>(i));
    nodes_[i] = {s.density_kg_per_m3, s.density_gradient_kg_per_m4};
  }
  // An interval with a layer base strictly inside, or at either end (the one-sided slopes differ
  // there), is not smooth.
  smooth_.assign(n - 1, true);
  int count = 0;
  const auto bases = atmosphere.layer_bases_m(count);
  for (int k = 0; k < count; ++k) {
    const double s = (bases[k] - kLowest_m) / kSpacing_m;
    if (s < -1.0 || s > static_cast<double>(n)) continue;
    const auto i = static_cast<long>(std::floor(s));
    for (long j = i - 1; j <= i + 1; ++j) {
      if (j >= 0 && j < static_cast<long>(n - 1)) smooth_[static_cast<std::size_t>(j)] = false;
    }
  }
}

}  // namespace prps::models
