#pragma once
// Sine and cosine of one angle together, for the joint rotations (8 angles per evaluation).
//
// Hand-written because the libm call was a tenth of an equations-of-motion evaluation: glibc's
// sincos costs ~160 instructions per call (callgrind), this one ~45, for the same accuracy class
// (within 1 ulp of glibc over the test sweep, tests/math/test_sincos.cpp). The method is the
// classic one of fdlibm / FreeBSD msun: Cody-Waite reduction by pi/2 with a two-part constant,
// then the minimax kernels __kernel_sin and __kernel_cos on [-pi/4, pi/4] (coefficients from
// msun's k_sin.c and k_cos.c). Arguments beyond +-1e5 rad, infinities and NaN go to libm.
#include <cmath>

namespace prps::math {

/// s = sin(x), c = cos(x).
inline void sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) < 1e5)) {
    ::sincos(x, &s, &c);
    return;
  }
  // x = n pi/2 + r, |r| <= pi/4 (+ rounding). pio2_1 has 33 significant bits, so n * pio2_1 is
  // exact for |n| < 2^20; pio2_1t is pi/2 - pio2_1.
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_1t = 6.07710050650619224932e-11;
  constexpr double kRoundShift = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to integer
  const double fn = (x * kInvPio2 + kRoundShift) - kRoundShift;
  const int n = static_cast<int>(fn);
  const double r = (x - fn * kPio2_1) - fn * kPio2_1t;
  const double z = r * r;
  // __kernel_sin(r, 0)
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double sr = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  const double sin_r = r + (z * r) * (S1 + z * sr);
  // __kernel_cos(r, 0)
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double cr = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cos_r = w + (((1.0 - w) - hz) + z * cr);
  switch (n & 3) {
    case 0:
      s = sin_r;
      c = cos_r;
      break;
    case 1:
      s = cos_r;
      c = -sin_r;
      break;
    case 2:
      s = -sin_r;
      c = -cos_r;
      break;
    default:
      s = -cos_r;
      c = sin_r;
      break;
  }
}

}  // namespace prps::math
