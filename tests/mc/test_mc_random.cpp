// Monte Carlo random numbers (src/prps/mc/random.hpp): the laws' sample moments and bounds at a
// fixed seed, the inverse normal CDF, and the seed derivation from (master seed, run index).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "prps/mc/random.hpp"

namespace prps::mc {
namespace {

constexpr int kSamples = 200'000;

struct Moments {
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
};

template <class F>
Moments moments(F draw) {
  RunStream s(run_seed(12345, 0));
  std::vector<double> x(kSamples);
  for (double& v : x) v = draw(s.uniform01());
  double sum = 0.0;
  for (const double v : x) sum += v;
  Moments m;
  m.mean = sum / kSamples;
  double sq = 0.0;
  for (const double v : x) sq += (v - m.mean) * (v - m.mean);
  m.std = std::sqrt(sq / (kSamples - 1));
  m.min = *std::min_element(x.begin(), x.end());
  m.max = *std::max_element(x.begin(), x.end());
  return m;
}

// Tolerances: 5 standard errors of the estimate (sigma/sqrt(n) for the mean, about
// sigma/sqrt(2n) for the standard deviation), so a correct law fails with odds below 1e-6.
double se_mean(double sigma) {
  return 5.0 * sigma / std::sqrt(kSamples);
}
double se_std(double sigma) {
  return 5.0 * sigma / std::sqrt(2.0 * kSamples);
}

TEST(McRandom, QuantileInvertsTheCdfToRoundOff) {
  for (const double p :
       {1e-12, 1e-6, 0.001, 0.02425, 0.1, 0.3, 0.5, 0.7, 0.97575, 0.999, 1 - 1e-9}) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 4e-16 + 1e-13 * p) << "p = " << p;
  }
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_EQ(normal_quantile(0.5), 0.0);
}

TEST(McRandom, UniformDrawsAreInsideTheOpenInterval) {
  RunStream s(0);
  for (int i = 0; i < 100000; ++i) {
    const double u = s.uniform01();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(McRandom, NormalMoments) {
  const Moments m = moments([](double u) { return sample_normal(u, 3.0, 2.0); });
  EXPECT_NEAR(m.mean, 3.0, se_mean(2.0));
  EXPECT_NEAR(m.std, 2.0, se_std(2.0));
}

TEST(McRandom, UniformMomentsAndBounds) {
  const Moments m = moments([](double u) { return sample_uniform(u, -1.0, 3.0); });
  const double sigma = 4.0 / std::sqrt(12.0);
  EXPECT_NEAR(m.mean, 1.0, se_mean(sigma));
  EXPECT_NEAR(m.std, sigma, se_std(sigma));
  EXPECT_GE(m.min, -1.0);
  EXPECT_LE(m.max, 3.0);
  EXPECT_LT(m.min, -1.0 + 1e-3);  // the whole interval is reached
  EXPECT_GT(m.max, 3.0 - 1e-3);
}

TEST(McRandom, LognormalMoments) {
  const double mu = 0.1, sigma = 0.25;
  const Moments m = moments([&](double u) { return sample_lognormal(u, mu, sigma); });
  const double mean = std::exp(mu + 0.5 * sigma * sigma);
  const double sd = mean * std::sqrt(std::expm1(sigma * sigma));
  EXPECT_NEAR(m.mean, mean, se_mean(sd));
  EXPECT_NEAR(m.std, sd, 1.5 * se_std(sd));  // skewed: a slightly wider band for the std
  EXPECT_GT(m.min, 0.0);
}

TEST(McRandom, TruncatedNormalMomentsAndBounds) {
  // Symmetric truncation at +-1 sigma: mean 0, variance 1 - 2 phi(1) / (2 Phi(1) - 1).
  const Moments m =
      moments([](double u) { return sample_truncated_normal(u, 0.0, 1.0, -1.0, 1.0); });
  const double phi1 = std::exp(-0.5) / std::sqrt(2.0 * M_PI);
  const double sd = std::sqrt(1.0 - 2.0 * phi1 / (2.0 * normal_cdf(1.0) - 1.0));
  EXPECT_NEAR(m.mean, 0.0, se_mean(sd));
  EXPECT_NEAR(m.std, sd, se_std(sd));
  EXPECT_GE(m.min, -1.0);
  EXPECT_LE(m.max, 1.0);
  // One-sided, far in the tail: every sample still inside.
  const Moments tail =
      moments([](double u) { return sample_truncated_normal(u, 0.0, 1.0, 6.0, 7.0); });
  EXPECT_GE(tail.min, 6.0);
  EXPECT_LE(tail.max, 7.0);
}

TEST(McRandom, SameSeedAndIndexGiveTheSameDraws) {
  RunStream a(run_seed(99, 4711)), b(run_seed(99, 4711));
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.next(), b.next());
}

TEST(McRandom, DifferentIndicesOrSeedsGiveDifferentStreams) {
  std::set<std::uint64_t> seeds, first_draws;
  for (std::uint64_t master : {0ULL, 1ULL, 2ULL, 99ULL}) {
    for (std::uint64_t i = 0; i < 1000; ++i) {
      seeds.insert(run_seed(master, i));
      first_draws.insert(RunStream(run_seed(master, i)).next());
    }
  }
  EXPECT_EQ(seeds.size(), 4000u);
  EXPECT_EQ(first_draws.size(), 4000u);
  // seed ^ index alone would collide here; the index is mixed first.
  EXPECT_NE(run_seed(1, 0), run_seed(0, 1));
}

TEST(McRandom, DerivationIsPinned) {
  // A changed derivation silently changes every published campaign: pin one value.
  EXPECT_EQ(run_seed(0, 0), 0x48218226FF3CD4BFULL);
  EXPECT_EQ(run_seed(4711, 4711), 0x64092AEC36542B41ULL);
  EXPECT_EQ(splitmix64_mix(0x9E3779B97F4A7C15ULL), 0xE220A8397B1DCDAFULL);
}

}  // namespace
}  // namespace prps::mc
