// Terrain templates and features (locomotion/terrain_templates.hpp): patches exact on planes
// at any heading, the quadric features exact on planes and paraboloids, mirroring for right
// legs, eq 5.4 by hand, the median bandwidth, windows leaving the map, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/locomotion/terrain_templates.hpp>

#include "message_of.hpp"

using motif::Index;

namespace {

// A 1 mm map of f over [-0.3, 0.3]^2 (nodes on whole millimetres, 0 among them).
template <class F>
motif::HeightMap map_of(F f) {
  Eigen::MatrixXd h(601, 601);
  for (Index i = 0; i < 601; ++i)
    for (Index j = 0; j < 601; ++j) h(i, j) = f(-0.3 + 0.001 * double(i), -0.3 + 0.001 * double(j));
  return motif::HeightMap(Eigen::Vector2d(-0.3, -0.3), 0.001, h);
}

using Small = motif::TemplateGrid<8, 8>;   // 24 x 24 mm at 3 mm
using Large = motif::TemplateGrid<16, 6>;  // 144 x 54 mm at 9 mm

TEST(TerrainTemplates, PatchesAndFeaturesExactOnPlanesAtAnyHeading) {
  const double a = 0.3, b = -0.2;
  const motif::HeightMap plane = map_of([&](double x, double y) { return 0.05 + a * x + b * y; });
  const Large grid(0.144, 0.054, 0.009, Eigen::Vector2d(-0.03, 0.0));
  Large::Patch t;
  Large::TerrainFeatures f;
  for (double heading : {0.0, 0.4, -1.3, 2.9}) {
    const Eigen::Vector2d foot(0.0123, -0.0371);
    ASSERT_TRUE(grid.sample(plane, foot, heading, false, t));
    const double c = std::cos(heading), s = std::sin(heading);
    const double along = a * c + b * s, across = -a * s + b * c;  // slopes in the heading frame
    for (int k = 0; k < Large::points; ++k) {
      const Eigen::Vector2d p = grid.local_points().col(k);
      EXPECT_NEAR(t(k), along * p.x() + across * p.y(), 1e-12);
    }
    grid.terrain_features(t, f);
    EXPECT_NEAR(f(0) - f(1), along, 1e-10);
    EXPECT_NEAR(f(2) - f(3), across, 1e-10);
    EXPECT_TRUE(f(0) == 0.0 || f(1) == 0.0);  // a split: one part is zero
    EXPECT_NEAR(f.segment<4>(4).cwiseAbs().maxCoeff(), 0.0, 1e-9);
    EXPECT_NEAR(f(8), 0.0, 1e-12);
  }
}

TEST(TerrainTemplates, QuadricFeaturesExactOnParaboloids) {
  const double kx = 4.0, ky = -2.5, kxy = 1.5;
  const motif::HeightMap bowl = map_of([&](double x, double y) { return kx * x * x + kxy * x * y + ky * y * y; });
  // Foothold half a millimetre off the nodes: the 3 mm grid's points (at +-1.5, +-4.5 ...
  // mm) then land on nodes, where the map is exact.
  const Small grid(0.024, 0.024, 0.003);
  const Eigen::Vector2d foot(0.0205, -0.0105);
  Small::Patch t;
  Small::TerrainFeatures f;
  ASSERT_TRUE(grid.sample(bowl, foot, 0.0, false, t));
  grid.terrain_features(t, f);
  EXPECT_NEAR(f(0) - f(1), 2 * kx * foot.x() + kxy * foot.y(), 1e-9);  // dz/dx at the foothold
  EXPECT_NEAR(f(2) - f(3), 2 * ky * foot.y() + kxy * foot.x(), 1e-9);
  EXPECT_NEAR(f(4) - f(5), 2 * kx, 1e-7);
  EXPECT_NEAR(f(6) - f(7), 2 * ky, 1e-7);
  EXPECT_GT(f(4), 0.0);
  EXPECT_GT(f(7), 0.0);  // negative curvature across: its minus part
  EXPECT_NEAR(f(8), 0.0, 1e-12);
  // A bump the quadric cannot follow shows as residual roughness.
  Small::Patch rough = t;
  rough(27) += 0.004;
  grid.terrain_features(rough, f);
  EXPECT_GT(f(8), 1e-4);
}

TEST(TerrainTemplates, RightLegsSeeTheMirrorImage) {
  motif::Xoshiro256 rng(4);
  Eigen::MatrixXd bumps(12, 3);
  for (Index i = 0; i < 12; ++i)
    bumps.row(i) << -0.1 + 0.2 * rng.uniform(), -0.1 + 0.2 * rng.uniform(), 0.01 + 0.03 * rng.uniform();
  const auto f = [&](double x, double y) {
    double z = 0.0;
    for (Index i = 0; i < 12; ++i)
      z += bumps(i, 2) *
           std::exp(-((x - bumps(i, 0)) * (x - bumps(i, 0)) + (y - bumps(i, 1)) * (y - bumps(i, 1))) / 0.001);
    return z;
  };
  const motif::HeightMap left = map_of(f);
  const motif::HeightMap right = map_of([&](double x, double y) { return f(x, -y); });
  const Large grid(0.144, 0.054, 0.009, Eigen::Vector2d(-0.02, 0.01));
  Large::Patch a, b;
  ASSERT_TRUE(grid.sample(left, Eigen::Vector2d(0.03, 0.04), 0.7, true, a));
  ASSERT_TRUE(grid.sample(right, Eigen::Vector2d(0.03, -0.04), -0.7, false, b));
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(a.cwiseAbs().maxCoeff(), 1e-3);  // not a flat patch
  ASSERT_TRUE(grid.sample(left, Eigen::Vector2d(0.03, 0.04), 0.7, false, b));
  EXPECT_GT((a - b).cwiseAbs().maxCoeff(), 1e-3);  // and mirroring changes it
}

TEST(TerrainTemplates, Eq54ByHandAndTheMedianBandwidth) {
  motif::Xoshiro256 rng(8);
  motif::TemplateSet<64>::Centres centres(5, 64), patches(40, 64);
  for (Index i = 0; i < centres.size(); ++i) centres.data()[i] = 0.01 * motif::standard_normal(rng);
  for (Index i = 0; i < patches.size(); ++i) patches.data()[i] = 0.01 * motif::standard_normal(rng);
  const double h = motif::median_bandwidth<64>(patches, centres);
  const motif::TemplateSet<64> set(centres, h);
  Eigen::VectorXd out(5);
  std::vector<double> all;
  for (Index i = 0; i < patches.rows(); ++i) {
    const Eigen::Matrix<double, 64, 1> t = patches.row(i).transpose();
    set.features(t, out);
    for (Index k = 0; k < 5; ++k) {
      double d = 0.0;
      for (int p = 0; p < 64; ++p) d += (t(p) - centres(k, p)) * (t(p) - centres(k, p));
      EXPECT_NEAR(out(k), std::exp(-h * d), 1e-12);
      all.push_back(out(k));
    }
  }
  std::sort(all.begin(), all.end());
  EXPECT_NEAR(all[all.size() / 2 - 1], 0.5, 0.05);  // the median feature is 1/2 (by construction of h)
  const Eigen::Matrix<double, 64, 1> c0 = centres.row(0).transpose();
  set.features(c0, out);
  EXPECT_NEAR(out(0), 1.0, 1e-12);  // a template matches itself
}

TEST(TerrainTemplates, WindowsLeavingTheMapAreReported) {
  const motif::HeightMap flat = map_of([](double, double) { return 0.0; });
  const Large grid(0.144, 0.054, 0.009);
  Large::Patch t;
  EXPECT_TRUE(grid.sample(flat, Eigen::Vector2d(0.2, 0.0), 0.0, false, t));
  EXPECT_FALSE(grid.sample(flat, Eigen::Vector2d(0.25, 0.0), 0.0, false, t));  // 72 mm ahead reaches past 0.3
  EXPECT_TRUE(grid.sample(flat, Eigen::Vector2d(0.0, 0.25), 0.0, false, t));
  EXPECT_FALSE(grid.sample(flat, Eigen::Vector2d(0.0, 0.25), 1.5708, false, t));  // turned: now along y
}

TEST(TerrainTemplates, BadInputIsNamed) {
  const auto throws_naming = [](auto&& call, const std::string& name) {
    const std::string what = motif::test::message_of(call);
    EXPECT_NE(what.find(name), std::string::npos) << "expected an error naming " << name << ", got '" << what << "'";
  };
  throws_naming([] { Small(0.025, 0.024, 0.003); }, "length");
  throws_naming([] { Small(0.024, 0.021, 0.003); }, "width");
  throws_naming([] { Small(0.024, 0.024, 0.0); }, "resolution");
  throws_naming([] { Small(0.024, 0.024, 0.003, Eigen::Vector2d(std::nan(""), 0)); }, "offset");
  motif::TemplateSet<64>::Centres c = motif::TemplateSet<64>::Centres::Zero(2, 64);
  throws_naming([&] { motif::TemplateSet<64>(c, 0.0); }, "h");
  c(1, 3) = std::nan("");
  throws_naming([&] { motif::TemplateSet<64>(c, 1.0); }, "centres");
  const motif::TemplateSet<64> set(motif::TemplateSet<64>::Centres::Zero(2, 64), 1.0);
  Eigen::VectorXd wrong(3);
  throws_naming([&] { set.features(Eigen::Matrix<double, 64, 1>::Zero(), wrong); }, "out");
  const motif::HeightMap flat = map_of([](double, double) { return 0.0; });
  Small::Patch t;
  throws_naming([&] { Small(0.024, 0.024, 0.003).sample(flat, Eigen::Vector2d(std::nan(""), 0), 0, false, t); },
                "foothold");
  throws_naming([&] { motif::median_bandwidth<64>(motif::TemplateSet<64>::Centres(0, 64), c); }, "patches");
}

}  // namespace
