#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <motif/core/random.hpp>
#include <vector>

using motif::Xoshiro256;

TEST(Random, SameSeedSameStream) {
  Xoshiro256 a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto va = a();
    EXPECT_EQ(va, b());
    EXPECT_NE(va, c());
  }
}

TEST(Random, RolloutStreamsDifferByEveryKey) {
  auto first = [](Xoshiro256 g) { return g(); };
  const auto base = first(motif::rollout_stream(1, 2, 3));
  EXPECT_EQ(base, first(motif::rollout_stream(1, 2, 3)));
  EXPECT_NE(base, first(motif::rollout_stream(2, 2, 3)));
  EXPECT_NE(base, first(motif::rollout_stream(1, 3, 3)));
  EXPECT_NE(base, first(motif::rollout_stream(1, 2, 4)));
  EXPECT_NE(first(motif::rollout_stream(1, 2, 3)), first(motif::rollout_stream(1, 3, 2)));
}

TEST(Random, UniformInUnitInterval) {
  Xoshiro256 g(7);
  double sum = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = g.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
}

// Moments and tail probabilities of the ziggurat normal against N(0, 1).
TEST(Random, ZigguratNormalMomentsAndTails) {
  Xoshiro256 g(2024);
  const int n = 2000000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  int beyond1 = 0, beyond2 = 0, beyond3 = 0, beyond_r = 0;
  for (int i = 0; i < n; ++i) {
    const double x = motif::standard_normal(g);
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
    const double a = std::abs(x);
    beyond1 += a > 1.0;
    beyond2 += a > 2.0;
    beyond3 += a > 3.0;
    beyond_r += a > 3.6541528853610088;
  }
  EXPECT_NEAR(m1 / n, 0.0, 0.003);
  EXPECT_NEAR(m2 / n, 1.0, 0.004);
  EXPECT_NEAR(m3 / n, 0.0, 0.01);
  EXPECT_NEAR(m4 / n, 3.0, 0.03);
  // Two-sided tail probabilities: 0.3173, 0.0455, 0.0027, 2.58e-4 (the ziggurat's own tail).
  EXPECT_NEAR(double(beyond1) / n, 0.317311, 0.002);
  EXPECT_NEAR(double(beyond2) / n, 0.0455003, 0.0006);
  EXPECT_NEAR(double(beyond3) / n, 0.0026998, 0.00015);
  EXPECT_NEAR(double(beyond_r) / n, 2.5807e-4, 0.00005);
}

// The CDF at a grid of points (a Kolmogorov-style check on 1e6 draws).
TEST(Random, ZigguratNormalCdf) {
  Xoshiro256 g(99);
  const int n = 1000000;
  std::vector<double> grid = {-2.5, -1.5, -0.7, -0.2, 0.0, 0.3, 0.9, 1.7, 2.8};
  std::vector<int> below(grid.size(), 0);
  for (int i = 0; i < n; ++i) {
    const double x = motif::standard_normal(g);
    for (std::size_t j = 0; j < grid.size(); ++j) below[j] += x < grid[j];
  }
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const double cdf = 0.5 * std::erfc(-grid[j] / std::sqrt(2.0));
    EXPECT_NEAR(double(below[j]) / n, cdf, 0.0015) << "at " << grid[j];
  }
}
