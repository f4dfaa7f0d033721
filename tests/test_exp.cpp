#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <motif/core/exp.hpp>
#include <motif/core/random.hpp>
#include <vector>

namespace {

// Error of y against the long-double reference exp(x), in units of the double ulp there.
double ulps_from_reference(double x, double y) {
  const long double ref = std::exp(static_cast<long double>(x));
  const double rounded = static_cast<double>(ref);
  const double ulp = std::nextafter(rounded, std::numeric_limits<double>::infinity()) - rounded;
  return static_cast<double>(std::fabs(static_cast<long double>(y) - ref) / ulp);
}

std::vector<double> arguments() {
  motif::Xoshiro256 gen(11);
  std::vector<double> x;
  for (int i = 0; i < 100000; ++i) x.push_back(-708.0 + 1417.0 * gen.uniform());    // the whole range
  for (int i = 0; i < 100000; ++i) x.push_back(-10.0 * gen.uniform());              // STOMP's weights
  for (int j = -64 * 20; j <= 64 * 20; ++j) x.push_back(j * std::log(2.0) / 64.0);  // table boundaries
  return x;
}

// The range's edges and beyond, for the lanes' selects (0 below, +inf above, NaN through).
std::vector<double> edge_arguments() {
  const double inf = std::numeric_limits<double>::infinity();
  return {-inf,
          -1e300,
          -745.0,
          -708.5,
          -708.0,
          -707.9,
          708.9,
          709.0,
          709.5,
          1e300,
          inf,
          0.0,
          -0.0,
          1.0,
          -1.0,
          2.5,
          std::numeric_limits<double>::quiet_NaN()};
}

}  // namespace

TEST(TableExp, WithinOneUlpOfALongDoubleReference) {
  double worst = 0.0;
  for (double x : arguments()) worst = std::max(worst, ulps_from_reference(x, motif::table_exp(x)));
  EXPECT_LE(worst, 1.0);
}

TEST(TableExp, EdgesOfItsRange) {
  EXPECT_EQ(motif::table_exp(0.0), 1.0);
  EXPECT_EQ(motif::table_exp(-0.0), 1.0);
  EXPECT_EQ(motif::table_exp(-708.5), 0.0);
  EXPECT_EQ(motif::table_exp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(motif::table_exp(709.5), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(motif::table_exp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_GT(motif::table_exp(-708.0), 0.0);  // still normal at the bottom
  EXPECT_LE(ulps_from_reference(-708.0, motif::table_exp(-708.0)), 1.0);
  EXPECT_LE(ulps_from_reference(709.0, motif::table_exp(709.0)), 1.0);
}

// The lane paths (two lanes, and four where AVX2 runs) give the scalar function's bits,
// including the tails of arrays whose length is not a multiple of the lane count.
TEST(TableExp, LanesGiveTheScalarBits) {
  const std::vector<double> x = arguments();
  for (std::size_t n : {0u, 1u, 2u, 3u, 5u, 7u, 9u, 100u}) {
    std::vector<double> y(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    motif::table_exp_in_place(y.data(), n);
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(y[i]), std::bit_cast<std::uint64_t>(motif::table_exp(x[i]))) << n;
  }
  const std::vector<double> edges = edge_arguments();
  std::vector<double> ye = edges;
  motif::table_exp_in_place(ye.data(), ye.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (std::isnan(edges[i])) {
      EXPECT_TRUE(std::isnan(ye[i]));
      continue;
    }
    ASSERT_EQ(std::bit_cast<std::uint64_t>(ye[i]), std::bit_cast<std::uint64_t>(motif::table_exp(edges[i])))
        << edges[i];
  }
  std::vector<double> y = x;
  motif::table_exp_in_place(y.data(), y.size());
#if MOTIF_HAS_LANES
  std::vector<double> two = x;
  for (std::size_t i = 0; i + 2 <= two.size(); i += 2) motif::detail::table_exp_lanes<2>(&two[i], &two[i]);
#endif
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(y[i]), std::bit_cast<std::uint64_t>(motif::table_exp(x[i]))) << x[i];
#if MOTIF_HAS_LANES
    if (i + 1 < x.size() || x.size() % 2 == 0) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(two[i]), std::bit_cast<std::uint64_t>(motif::table_exp(x[i]))) << x[i];
    }
#endif
  }
}
