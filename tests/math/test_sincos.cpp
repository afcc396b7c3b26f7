// The hand-written sin_cos against libm: within 1 ulp over a sweep of angles, exact quadrant
// signs, and libm's own answer for huge and non-finite arguments.
#include "prps/math/sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace prps::math {
namespace {

double ulps(double got, double want) {
  if (got == want) return 0.0;
  const double spacing = std::abs(std::nextafter(want, 2.0 * want + 1.0) - want);
  return std::abs(got - want) / std::max(spacing, std::numeric_limits<double>::denorm_min());
}

void expect_close(double x) {
  double s = 0.0, c = 0.0;
  sin_cos(x, s, c);
  // An absolute floor of 1 ulp of 1 near the zeros, where either result is a rounding of r.
  const double s_ref = std::sin(x), c_ref = std::cos(x);
  EXPECT_TRUE(ulps(s, s_ref) <= 1.0 || std::abs(s - s_ref) <= 1.2e-16) << "sin at " << x;
  EXPECT_TRUE(ulps(c, c_ref) <= 1.0 || std::abs(c - c_ref) <= 1.2e-16) << "cos at " << x;
}

TEST(SinCos, WithinOneUlpOfLibmOverASweep) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> wide(-200.0, 200.0), narrow(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) expect_close(wide(rng));
  for (int i = 0; i < 50000; ++i) expect_close(narrow(rng) * 1e-3);
  // Next to the multiples of pi/2, where the reduction cancels.
  for (int k = -64; k <= 64; ++k) {
    const double x0 = k * 1.57079632679489661923;
    for (double d : {0.0, 1e-12, -1e-12, 1e-8, -1e-8}) expect_close(x0 + d);
  }
  expect_close(0.0);
  expect_close(-0.0);
  expect_close(99999.0);
}

TEST(SinCos, FallsBackToLibmOutsideItsRange) {
  for (double x : {1e6, -3e7, 1e300, std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()}) {
    double s = 0.0, c = 0.0, s_ref = 0.0, c_ref = 0.0;
    sin_cos(x, s, c);
    ::sincos(x, &s_ref, &c_ref);
    if (std::isnan(s_ref)) {
      EXPECT_TRUE(std::isnan(s) && std::isnan(c));
    } else {
      EXPECT_EQ(s, s_ref);
      EXPECT_EQ(c, c_ref);
    }
  }
}

}  // namespace
}  // namespace prps::math
