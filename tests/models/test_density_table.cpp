// The density table against the analytic atmospheres it tabulates: within 1e-12 of ρ over the
// whole range, the analytic value itself next to the layer bases and outside the table.
#include "prps/models/density_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace prps::models {
namespace {

class DensityTableTest : public ::testing::TestWithParam<AtmosphereKind> {};

TEST_P(DensityTableTest, MatchesTheAnalyticAtmosphere) {
  const Atmosphere atm(GetParam());
  const DensityTable table(atm);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> altitude(DensityTable::kLowest_m,
                                                  DensityTable::kHighest_m);
  double worst_rho = 0.0, worst_grad = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double h = altitude(rng);
    const AtmosphereSample exact = atm.sample(h);
    const DensitySample d = table.at(h, atm);
    worst_rho = std::max(worst_rho, std::abs(d.density_kg_per_m3 / exact.density_kg_per_m3 - 1));
    worst_grad =
        std::max(worst_grad, std::abs(d.gradient_kg_per_m4 - exact.density_gradient_kg_per_m4) /
                                 std::abs(exact.density_gradient_kg_per_m4));
  }
  EXPECT_LT(worst_rho, 1e-12);
  EXPECT_LT(worst_grad, 1e-8);
}

TEST_P(DensityTableTest, AnalyticNextToLayerBasesAndOutside) {
  const Atmosphere atm(GetParam());
  const DensityTable table(atm);
  int count = 0;
  const auto bases = atm.layer_bases_m(count);
  ASSERT_GT(count, 0);
  for (int k = 0; k < count; ++k) {
    for (double d : {-10.0, -1e-6, 0.0, 1e-6, 10.0}) {  // within one spacing of the base
      const double h = bases[k] + d;
      if (h > DensityTable::kHighest_m) continue;
      EXPECT_EQ(table.at(h, atm).density_kg_per_m3, atm.sample(h).density_kg_per_m3) << h;
    }
  }
  for (double h : {-5000.0, -1000.1, 30000.0, 45000.0}) {
    EXPECT_EQ(table.at(h, atm).density_kg_per_m3, atm.sample(h).density_kg_per_m3) << h;
    EXPECT_EQ(table.at(h, atm).gradient_kg_per_m4, atm.sample(h).density_gradient_kg_per_m4);
  }
}

INSTANTIATE_TEST_SUITE_P(Atmospheres, DensityTableTest,
                         ::testing::Values(AtmosphereKind::kIndianTropical, AtmosphereKind::kUS76));

}  // namespace
}  // namespace prps::models
