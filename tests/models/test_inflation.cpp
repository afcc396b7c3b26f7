// Unit tests of the inflation schedule: Eq. 33 against an independent piecewise-linear
// implementation, stages and boundaries, continuity, the rate against finite differences,
// the exponent and over-inflation shapes, the fully-open case, and validation.
#include "prps/models/inflation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace {

using prps::models::InflationParams;
using prps::models::InflationSample;
using prps::models::InflationSchedule;
using prps::models::InflationStage;

// Eq. 33 written directly: linear interpolation between the stage end points.
double eq33(double t, double ts, double tinf, double tcut, double tdis, double fr) {
  if (t < ts) return 0.0;
  if (t < ts + tinf) return fr * (t - ts) / tinf;
  if (t < ts + tcut) return fr;
  if (t < ts + tcut + tdis) return fr + (1.0 - fr) * (t - ts - tcut) / tdis;
  return 1.0;
}

TEST(Inflation, DefaultsReproduceEq33) {
  const InflationSchedule schedule{InflationParams{}};
  for (double t = 0.0; t < 12.0; t += 0.01) {
    EXPECT_NEAR(schedule.evaluate(t).factor, eq33(t, 1.28, 0.63, 7.0, 1.4, 0.45), 1e-14) << t;
  }
}

TEST(Inflation, StagesAndBoundaries) {
  const InflationSchedule schedule{InflationParams{}};
  const auto& b = schedule.boundaries();
  EXPECT_DOUBLE_EQ(b.line_stretch_s, 1.28);
  EXPECT_DOUBLE_EQ(b.reefed_s, 1.28 + 0.63);
  EXPECT_DOUBLE_EQ(b.reefed_relaxed_s, b.reefed_s);
  EXPECT_DOUBLE_EQ(b.reef_cut_s, 8.28);
  EXPECT_DOUBLE_EQ(b.full_open_s, 8.28 + 1.4);
  EXPECT_DOUBLE_EQ(b.full_open_relaxed_s, b.full_open_s);
  EXPECT_EQ(schedule.evaluate(0.0).stage, InflationStage::kBeforeStretch);
  // Each boundary belongs to the stage it starts (Eq. 33's ≤ on the left).
  EXPECT_EQ(schedule.evaluate(b.line_stretch_s).stage, InflationStage::kReefedInflation);
  EXPECT_EQ(schedule.evaluate(b.reefed_s).stage, InflationStage::kReefed);
  EXPECT_EQ(schedule.evaluate(b.reef_cut_s).stage, InflationStage::kDisreefInflation);
  EXPECT_EQ(schedule.evaluate(b.full_open_s).stage, InflationStage::kFullOpen);
  EXPECT_STREQ(prps::models::to_string(InflationStage::kDisreefInflation), "disreef_inflation");
  EXPECT_STREQ(prps::models::to_string(InflationStage::kBeforeStretch), "before_stretch");
}

TEST(Inflation, RatesMatchFiniteDifferencesAndSlopes) {
  InflationParams p;
  for (double n : {1.0, 1.7, 3.0}) {
    for (double ck : {1.0, 1.3}) {
      p.exponent = n;
      p.overinflation_factor = ck;
      const InflationSchedule schedule(p);
      for (double t : {0.5, 1.5, 1.8, 2.0, 2.1, 5.0, 8.5, 9.0, 9.9, 10.2, 11.0}) {
        SCOPED_TRACE(testing::Message() << "n=" << n << " ck=" << ck << " t=" << t);
        const double h = 1e-6;
        const double fd =
            (schedule.evaluate(t + h).factor - schedule.evaluate(t - h).factor) / (2.0 * h);
        EXPECT_NEAR(schedule.evaluate(t).rate_per_s, fd, 1e-6 * (1.0 + std::abs(fd)));
      }
    }
  }
  const InflationSchedule linear{InflationParams{}};
  EXPECT_NEAR(linear.evaluate(1.5).rate_per_s, 0.45 / 0.63, 1e-12);
  EXPECT_NEAR(linear.evaluate(9.0).rate_per_s, 0.55 / 1.4, 1e-12);
  EXPECT_EQ(linear.evaluate(5.0).rate_per_s, 0.0);
}

TEST(Inflation, ContinuousAtStageBoundaries) {
  InflationParams p;
  for (double ck : {1.0, 1.25}) {
    p.overinflation_factor = ck;
    p.exponent = 2.0;
    const InflationSchedule schedule(p);
    const auto& b = schedule.boundaries();
    for (double tb : {b.line_stretch_s, b.reefed_s, b.reefed_relaxed_s, b.reef_cut_s, b.full_open_s,
                      b.full_open_relaxed_s}) {
      EXPECT_NEAR(schedule.evaluate(tb - 1e-9).factor, schedule.evaluate(tb).factor, 1e-8) << tb;
    }
  }
}

TEST(Inflation, ExponentShapesTheRamp) {
  InflationParams p;
  p.exponent = 2.0;
  const InflationSchedule schedule(p);
  // Halfway through each ramp: τ² = 1/4 of the rise.
  EXPECT_NEAR(schedule.evaluate(1.28 + 0.315).factor, 0.45 / 4.0, 1e-14);
  EXPECT_NEAR(schedule.evaluate(8.28 + 0.7).factor, 0.45 + 0.55 / 4.0, 1e-14);
  // τⁿ with n > 1 starts with zero rate.
  EXPECT_EQ(schedule.evaluate(1.28).rate_per_s, 0.0);
}

TEST(Inflation, OverinflationPeaksThenRelaxes) {
  InflationParams p;
  p.overinflation_factor = 1.2;
  p.overinflation_relax_ratio = 0.5;
  const InflationSchedule schedule(p);
  const auto& b = schedule.boundaries();
  EXPECT_DOUBLE_EQ(b.reefed_relaxed_s, b.reefed_s + 0.315);
  EXPECT_DOUBLE_EQ(b.full_open_relaxed_s, b.full_open_s + 0.7);
  EXPECT_NEAR(schedule.evaluate(b.reefed_s).factor, 1.2 * 0.45, 1e-14);
  EXPECT_NEAR(schedule.evaluate(b.reefed_relaxed_s).factor, 0.45, 1e-14);
  EXPECT_NEAR(schedule.evaluate(b.full_open_s).factor, 1.2, 1e-14);
  EXPECT_NEAR(schedule.evaluate(b.full_open_relaxed_s + 1.0).factor, 1.0, 1e-14);
  EXPECT_LT(schedule.evaluate(b.full_open_s + 0.1).rate_per_s, 0.0);
  EXPECT_EQ(schedule.max_factor(), 1.2);
}

TEST(Inflation, FullyOpenFromTheStart) {
  const InflationSchedule schedule(prps::models::fully_open_inflation());
  for (double t : {0.0, 0.1, 50.0}) {
    const InflationSample s = schedule.evaluate(t);
    EXPECT_EQ(s.factor, 1.0);
    EXPECT_EQ(s.rate_per_s, 0.0);
    EXPECT_EQ(s.stage, InflationStage::kFullOpen);
  }
}

TEST(Inflation, RejectsInvalidParameters) {
  auto expect_invalid = [](InflationParams p, const std::string& field) {
    try {
      InflationSchedule schedule(p);
      ADD_FAILURE() << "expected std::invalid_argument for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  InflationParams p;
  p.line_stretch_time_s = -1.0;
  expect_invalid(p, "line_stretch_time_s");
  p = {};
  p.inflation_duration_s = std::nan("");
  expect_invalid(p, "inflation_duration_s");
  p = {};
  p.reef_cut_time_s = 0.5;  // before the reefed inflation ends at 0.63 s
  expect_invalid(p, "reef_cut_time_s");
  p = {};
  p.disreef_duration_s = -0.1;
  expect_invalid(p, "disreef_duration_s");
  p = {};
  p.reef_ratio = 0.0;
  expect_invalid(p, "reef_ratio");
  p.reef_ratio = 1.1;
  expect_invalid(p, "reef_ratio");
  p = {};
  p.exponent = 0.5;
  expect_invalid(p, "exponent");
  p = {};
  p.overinflation_factor = 0.9;
  expect_invalid(p, "overinflation_factor");
  p = {};
  p.overinflation_factor = 1.2;
  p.overinflation_relax_ratio = 20.0;  // 0.63 * 21 > 7 s
  expect_invalid(p, "reef cut");
}

}  // namespace
