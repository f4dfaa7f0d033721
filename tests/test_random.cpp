#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <motif/core/random.hpp>
#include <string>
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

// Both ways of drawing normals: one per 64-bit word (54 bits) and two per word (24 bits each,
// the smooth-noise sampler's). One battery over both.
struct NormalSource {
  const char* name;
  void (*fill)(Xoshiro256&, std::vector<double>&);
};

void one_per_word(Xoshiro256& g, std::vector<double>& out) {
  for (double& x : out) x = motif::standard_normal(g);
}
void two_per_word(Xoshiro256& g, std::vector<double>& out) {
  motif::fill_standard_normals(g, out.data(), out.size());
}

class NormalDraws : public ::testing::TestWithParam<NormalSource> {
 protected:
  std::vector<double> draw(std::uint64_t seed, std::size_t n) const {
    Xoshiro256 g(seed);
    std::vector<double> out(n);
    GetParam().fill(g, out);
    return out;
  }
};

INSTANTIATE_TEST_SUITE_P(Random, NormalDraws,
                         ::testing::Values(NormalSource{"one_per_word", one_per_word},
                                           NormalSource{"two_per_word", two_per_word}),
                         [](const ::testing::TestParamInfo<NormalSource>& source) {
                           return std::string(source.param.name);
                         });

// Moments and tail probabilities of the ziggurat normal against N(0, 1).
TEST_P(NormalDraws, MomentsAndTails) {
  const int n = 2000000;
  const std::vector<double> xs = draw(2024, n);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  int beyond1 = 0, beyond2 = 0, beyond3 = 0, beyond_r = 0;
  for (const double x : xs) {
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

// The CDF at a grid of points (a Kolmogorov-style check on 1e6 draws), and a fine grid near
// 0 where a coarse abscissa would show first.
TEST_P(NormalDraws, Cdf) {
  const int n = 1000000;
  const std::vector<double> xs = draw(99, n);
  std::vector<double> grid = {-2.5, -1.5, -0.7, -0.2, 0.0, 0.3, 0.9, 1.7, 2.8, 1e-3, -1e-3, 1e-2};
  std::vector<int> below(grid.size(), 0);
  for (const double x : xs)
    for (std::size_t j = 0; j < grid.size(); ++j) below[j] += x < grid[j];
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const double cdf = 0.5 * std::erfc(-grid[j] / std::sqrt(2.0));
    EXPECT_NEAR(double(below[j]) / n, cdf, 0.0015) << "at " << grid[j];
  }
}

// Neighbouring draws are uncorrelated: in particular the two halves of one word.
TEST_P(NormalDraws, NeighboursUncorrelated) {
  const int n = 1000000;
  const std::vector<double> xs = draw(5, n);
  double even_odd = 0, odd_even = 0, sq = 0;
  for (int i = 0; i + 1 < n; i += 2) {
    even_odd += xs[i] * xs[i + 1];
    sq += xs[i] * xs[i + 1] * xs[i] * xs[i + 1];
  }
  for (int i = 1; i + 1 < n; i += 2) odd_even += xs[i] * xs[i + 1];
  // E[x y] = 0 with sd 1 / sqrt(n / 2) ~ 0.0014; E[x^2 y^2] = 1.
  EXPECT_NEAR(even_odd / (n / 2), 0.0, 0.006);
  EXPECT_NEAR(odd_even / (n / 2), 0.0, 0.006);
  EXPECT_NEAR(sq / (n / 2), 1.0, 0.02);
}

// Two per word: the low half first, an odd count ends on a word of its own, and the stream
// is the same however the count is split into calls of even length.
TEST(Random, PairedNormalsSplitAtEvenCountsGiveTheSameStream) {
  Xoshiro256 a(17), b(17);
  std::vector<double> whole(1001), parts(1001);
  motif::fill_standard_normals(a, whole.data(), whole.size());
  motif::fill_standard_normals(b, parts.data(), 400);
  motif::fill_standard_normals(b, parts.data() + 400, 601);
  EXPECT_EQ(whole, parts);
  EXPECT_EQ(a(), b());
  // A shorter fill is a prefix of a longer one.
  Xoshiro256 c(17);
  std::vector<double> even(1000);
  motif::fill_standard_normals(c, even.data(), even.size());
  EXPECT_EQ(std::vector<double>(whole.begin(), whole.begin() + 1000), even);
}
