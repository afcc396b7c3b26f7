// Rotation matrices and joint partial matrices against the paper's printed Eqs. 4-6, 10, 14b, 14d.
#include "prps/multibody/euler_sequence.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace prps::multibody {
namespace {

constexpr double kTol = 1e-14;

constexpr EulerSequence kPayloadSeq{{Axis::kY, Axis::kZ, Axis::kX}, 3};
constexpr EulerSequence kRiserSeq{{Axis::kY, Axis::kZ, Axis::kX}, 2};
constexpr EulerSequence kParachuteSeq{{Axis::kY, Axis::kX, Axis::kZ}, 3};

TEST(EulerSequence, PayloadRotationMatchesEq4) {
  const double t = 0.3, p = -0.4, f = 0.7;  // theta, psi, phi
  const double a[3] = {t, p, f}, r[3] = {0, 0, 0};
  const Mat3 C = evaluate_euler<kPayloadSeq>(a, r).C_P_C;
  using std::cos, std::sin;
  Mat3 eq4;
  eq4 << cos(t) * cos(p), -cos(t) * sin(p) * cos(f) + sin(t) * sin(f),
      cos(t) * sin(p) * sin(f) + sin(t) * cos(f), sin(p), cos(p) * cos(f), -cos(p) * sin(f),
      -sin(t) * cos(p), sin(t) * sin(p) * cos(f) + cos(t) * sin(f),
      -sin(t) * sin(p) * sin(f) + cos(t) * cos(f);
  EXPECT_LT((C - eq4).cwiseAbs().maxCoeff(), kTol);
}

TEST(EulerSequence, RiserRotationMatchesEq5AndGammaEq10) {
  const double t = -0.6, p = 0.25;
  const double a[2] = {t, p}, r[2] = {0.9, -1.3};
  const EulerJointState s = evaluate_euler<kRiserSeq>(a, r);
  using std::cos, std::sin;
  Mat3 eq5;
  eq5 << cos(t) * cos(p), -cos(t) * sin(p), sin(t), sin(p), cos(p), 0, -sin(t) * cos(p),
      sin(t) * sin(p), cos(t);
  EXPECT_LT((s.C_P_C - eq5).cwiseAbs().maxCoeff(), kTol);
  Mat<3, 2> gamma2;
  gamma2 << sin(p), 0, cos(p), 0, 0, 1;
  EXPECT_LT((s.Gamma.leftCols<2>() - gamma2).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT(s.Gamma.col(2).norm(), kTol);
  // Eq. 14b: Gammadot_2 sigma_2.
  Mat<3, 2> gamma2_dot;
  gamma2_dot << r[1] * cos(p), 0, -r[1] * sin(p), 0, 0, 0;
  EXPECT_LT((s.gamma_dot_qdot - gamma2_dot * Vec<2>(r[0], r[1])).norm(), kTol);
}

TEST(EulerSequence, ParachuteRotationMatchesEq6AndGammaEq10) {
  const double t = 0.45, f = -0.35, p = 1.1;  // theta, phi, psi
  const double a[3] = {t, f, p}, r[3] = {0.7, -0.2, 1.6};
  const EulerJointState s = evaluate_euler<kParachuteSeq>(a, r);
  using std::cos, std::sin;
  Mat3 eq6;
  eq6 << sin(t) * sin(f) * sin(p) + cos(t) * cos(p), sin(t) * sin(f) * cos(p) - cos(t) * sin(p),
      sin(t) * cos(f), cos(f) * sin(p), cos(f) * cos(p), -sin(f),
      cos(t) * sin(f) * sin(p) - sin(t) * cos(p), cos(t) * sin(f) * cos(p) + sin(t) * sin(p),
      cos(t) * cos(f);
  EXPECT_LT((s.C_P_C - eq6).cwiseAbs().maxCoeff(), kTol);
  Mat3 gamma3;
  gamma3 << cos(f) * sin(p), cos(p), 0, cos(f) * cos(p), -sin(p), 0, -sin(f), 0, 1;
  EXPECT_LT((s.Gamma - gamma3).cwiseAbs().maxCoeff(), kTol);
  // Eq. 14d: Gammadot_3 sigma_3.
  const double fd = r[1], pd = r[2];
  Mat3 gamma3_dot;
  gamma3_dot << -fd * sin(f) * sin(p) + pd * cos(f) * cos(p), -pd * sin(p), 0,
      -fd * sin(f) * cos(p) - pd * cos(f) * sin(p), -pd * cos(p), 0, -fd * cos(f), 0, 0;
  EXPECT_LT((s.gamma_dot_qdot - gamma3_dot * Vec3(r[0], r[1], r[2])).norm(), 1e-13);
}

TEST(EulerSequence, GammaGivesAngularVelocityOfRotationByFiniteDifference) {
  // omega_rel_C from Gamma qdot equals the skew part of C^T dC/dt by central differences.
  const double a[3] = {0.2, -0.9, 0.4}, r[3] = {0.3, 0.8, -0.5};
  const double h = 1e-6;
  double ap[3], am[3];
  for (int i = 0; i < 3; ++i) {
    ap[i] = a[i] + h * r[i];
    am[i] = a[i] - h * r[i];
  }
  const auto check = [&]<EulerSequence Seq>() {
    const EulerJointState s = evaluate_euler<Seq>(a, r);
    const Mat3 dC = (evaluate_euler<Seq>(ap, r).C_P_C - evaluate_euler<Seq>(am, r).C_P_C) / (2 * h);
    const Mat3 W = s.C_P_C.transpose() * dC;  // [omega]x
    const Vec3 w(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((w - s.w_rel_C).norm(), 1e-9);
    EXPECT_LT((W + W.transpose()).cwiseAbs().maxCoeff(), 1e-9);
  };
  check.template operator()<kPayloadSeq>();
  check.template operator()<kParachuteSeq>();
  check.template operator()<kRiserSeq>();
}

}  // namespace
}  // namespace prps::multibody
