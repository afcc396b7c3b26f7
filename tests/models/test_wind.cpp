// Unit tests of the wind profile: interpolation, clamping, constant wind, the east/north → N
// rotation for several launch azimuths, and table validation.
#include "prps/models/wind.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

using prps::Vec3;
using prps::models::east_north_to_N;
using prps::models::WindPoint;
using prps::models::WindProfile;

constexpr double kTol = 1e-14;

TEST(Wind, InterpolatesLinearlyAndClampsOutsideTable) {
  const WindProfile wind({{0.0, 2.0, -1.0}, {1000.0, 12.0, 3.0}, {3000.0, 20.0, 3.0}}, 0.0);
  const WindPoint mid = wind.east_north(250.0);
  EXPECT_NEAR(mid.east_m_per_s, 4.5, kTol);
  EXPECT_NEAR(mid.north_m_per_s, 0.0, kTol);
  const WindPoint upper = wind.east_north(2000.0);
  EXPECT_NEAR(upper.east_m_per_s, 16.0, kTol);
  EXPECT_NEAR(upper.north_m_per_s, 3.0, kTol);
  // Exactly at a table altitude.
  EXPECT_NEAR(wind.east_north(1000.0).east_m_per_s, 12.0, kTol);
  // Clamped below and above.
  EXPECT_NEAR(wind.east_north(-50.0).east_m_per_s, 2.0, kTol);
  EXPECT_NEAR(wind.east_north(-50.0).north_m_per_s, -1.0, kTol);
  EXPECT_NEAR(wind.east_north(9000.0).east_m_per_s, 20.0, kTol);
}

TEST(Wind, ZeroAzimuthMapsEastToYAndNorthToZ) {
  const Vec3 w = east_north_to_N(3.0, 4.0, 0.0);
  EXPECT_NEAR(w.x(), 0.0, kTol);
  EXPECT_NEAR(w.y(), 3.0, kTol);
  EXPECT_NEAR(w.z(), 4.0, kTol);
}

TEST(Wind, AzimuthRotatesHorizontalAxes) {
  // ψ_L = 90°: Z_N points east, Y_N = Z_N × X_N points south.
  const double psi = 90.0 * prps::kDegToRad;
  const Vec3 east = east_north_to_N(1.0, 0.0, psi);
  EXPECT_NEAR(east.y(), 0.0, kTol);
  EXPECT_NEAR(east.z(), 1.0, kTol);
  const Vec3 north = east_north_to_N(0.0, 1.0, psi);
  EXPECT_NEAR(north.y(), -1.0, kTol);
  EXPECT_NEAR(north.z(), 0.0, kTol);
  // Independent construction of the N axes in east-north-up components for ψ_L = 30°.
  const double psi30 = 30.0 * prps::kDegToRad;
  const Vec3 x_n(0.0, 0.0, 1.0);
  const Vec3 z_n(std::sin(psi30), std::cos(psi30), 0.0);
  const Vec3 y_n = z_n.cross(x_n);
  const Vec3 wind_enu(5.0, -2.0, 0.0);
  const Vec3 w = east_north_to_N(5.0, -2.0, psi30);
  EXPECT_NEAR(w.x(), wind_enu.dot(x_n), kTol);
  EXPECT_NEAR(w.y(), wind_enu.dot(y_n), kTol);
  EXPECT_NEAR(w.z(), wind_enu.dot(z_n), kTol);
  // The rotation keeps the speed.
  EXPECT_NEAR(w.norm(), wind_enu.norm(), kTol);
}

TEST(Wind, ProfileVelocityUsesItsAzimuth) {
  const double psi = 40.0 * prps::kDegToRad;
  const WindProfile wind({{0.0, 0.0, 0.0}, {2000.0, 10.0, 6.0}}, psi);
  const Vec3 expected = east_north_to_N(5.0, 3.0, psi);
  EXPECT_TRUE(wind.velocity_N(1000.0).isApprox(expected, kTol));
}

TEST(Wind, ConstantAndCalm) {
  const WindProfile wind = WindProfile::constant(7.0, -1.0, 0.0);
  for (double h : {-100.0, 0.0, 1800.0, 50000.0}) {
    EXPECT_NEAR(wind.velocity_N(h).y(), 7.0, kTol);
    EXPECT_NEAR(wind.velocity_N(h).z(), -1.0, kTol);
  }
  EXPECT_EQ(WindProfile::calm().velocity_N(1000.0).norm(), 0.0);
}

TEST(Wind, RejectsInvalidTables) {
  EXPECT_THROW(WindProfile({}, 0.0), std::invalid_argument);
  EXPECT_THROW(WindProfile({{0.0, 1.0, 1.0}, {0.0, 2.0, 2.0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(WindProfile({{100.0, 1.0, 1.0}, {50.0, 2.0, 2.0}}, 0.0), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WindProfile({{0.0, nan, 1.0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(WindProfile({{0.0, 1.0, 1.0}}, nan), std::invalid_argument);
  try {
    WindProfile({{0.0, 1.0, 1.0}, {10.0, 1.0, 1.0}, {5.0, 1.0, 1.0}}, 0.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("strictly increasing"), std::string::npos) << e.what();
  }
}

}  // namespace
