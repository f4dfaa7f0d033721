// Terrain scenes and generators (geometry/terrain.hpp): primitive tops by hand, the raster
// against the scene sample by sample, determinism per seed, what each generator promises
// (shapes inside the region, gaps showing the floor, steps rising and falling back), bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <motif/geometry/terrain.hpp>
#include <numbers>

#include "message_of.hpp"

using motif::Index;

namespace {

const Eigen::AlignedBox2d module(Eigen::Vector2d(0.0, -0.305), Eigen::Vector2d(0.61, 0.305));

TEST(Terrain, PrimitiveTopsByHand) {
  motif::TerrainScene s;
  s.floor = -0.1;
  EXPECT_DOUBLE_EQ(motif::terrain_height(s, 0.3, 0.2), -0.1);
  // A box tilted by pitch -0.2 about y: its top is the plane through the top-face centre.
  motif::TerrainBox b;
  b.centre << 0.0, 0.0, 0.05;
  b.half_extents << 0.1, 0.1, 0.02;
  b.rotation = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.boxes.push_back(b);
  const Eigen::Vector3d n = b.rotation.col(2), c = b.centre + 0.02 * n;
  for (double x : {-0.05, 0.0, 0.04}) {
    const double plane = c.z() - (n.x() * (x - c.x())) / n.z();
    EXPECT_NEAR(motif::terrain_height(s, x, 0.03), plane, 1e-12) << x;
  }
  EXPECT_DOUBLE_EQ(motif::terrain_height(s, 0.2, 0.0), -0.1);  // beyond the box
  s.boxes.clear();
  s.cylinders.push_back({Eigen::Vector3d(0.0, 0.0, 0.01), 0.03, 0.2, 0.5 * std::numbers::pi});  // axis along y
  EXPECT_NEAR(motif::terrain_height(s, 0.02, 0.1), 0.01 + std::sqrt(0.03 * 0.03 - 0.02 * 0.02), 1e-12);
  EXPECT_DOUBLE_EQ(motif::terrain_height(s, 0.0, 0.25), -0.1);  // past its end
  s.cylinders.clear();
  s.spheres.push_back({Eigen::Vector3d(0.1, 0.1, -0.02), 0.05});
  EXPECT_NEAR(motif::terrain_height(s, 0.13, 0.1), -0.02 + 0.04, 1e-12);
  s.waves.push_back({Eigen::AlignedBox2d(Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 2)), 0.0, 0.04,
                     Eigen::Vector2d(2.0 * std::numbers::pi, 0.0), Eigen::Vector2d::Zero()});
  EXPECT_NEAR(motif::terrain_height(s, 1.25, 1.5), 0.04, 1e-12);  // a crest: sin(pi / 2) = 1
  EXPECT_NEAR(motif::terrain_height(s, 1.75, 1.5), 0.0, 1e-12);
}

// Every generator at once, then the raster sample by sample against terrain_height.
motif::TerrainScene every_generator(std::uint64_t seed) {
  motif::TerrainScene s;
  motif::Xoshiro256 rng(seed);
  auto at = [](double x0) { return Eigen::AlignedBox2d(Eigen::Vector2d(x0, -0.3), Eigen::Vector2d(x0 + 0.6, 0.3)); };
  motif::add_gap(s, at(0.0), 0.25, 0.1);
  motif::add_barrier(s, at(0.6), 0.9, 0.04, 0.06);
  motif::RockFieldParameters rocks;
  rocks.slope = 0.2;
  motif::add_rock_field(s, at(1.2), rocks, rng);
  motif::add_round_rocks(s, at(1.8), 20, 0.03, 0.06, 0.01, 0.04, rng);
  motif::add_logs(s, at(2.4), 4, 0.03, 0.05, 0.02, 0.05, 0.2, rng);
  motif::add_steps(s, at(3.0), 5, 0.02, 0.06, rng);
  motif::add_block_grid(s, at(3.6), 6, 6, 0.0, 0.04, 0.3, rng);
  motif::add_dunes(s, at(4.2), 0.05, 0.2, 0.3, rng);
  return s;
}

TEST(Terrain, RasterIsTheSceneAtEverySample) {
  const motif::TerrainScene s = every_generator(5);
  const Eigen::AlignedBox2d area(Eigen::Vector2d(-0.05, -0.35), Eigen::Vector2d(4.85, 0.35));
  const motif::HeightMap m = motif::rasterise(s, area, 0.004);
  ASSERT_EQ(m.heights().rows(), 1226);
  ASSERT_EQ(m.heights().cols(), 176);
  for (Index i = 0; i < m.heights().rows(); ++i)
    for (Index j = 0; j < m.heights().cols(); ++j)
      ASSERT_EQ(m.heights()(i, j), motif::terrain_height(s, -0.05 + 0.004 * double(i), -0.35 + 0.004 * double(j)))
          << i << " " << j;
}

TEST(Terrain, SameSeedSameSceneOtherSeedOtherScene) {
  const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(4.8, 0.3));
  const Eigen::MatrixXd a = motif::rasterise(every_generator(9), area, 0.005).heights();
  EXPECT_EQ(a, motif::rasterise(every_generator(9), area, 0.005).heights());
  EXPECT_GT((a - motif::rasterise(every_generator(10), area, 0.005).heights()).cwiseAbs().maxCoeff(), 0.01);
}

TEST(Terrain, GeneratorsKeepTheirPromises) {
  motif::Xoshiro256 rng(3);
  {  // a gap shows the floor across its width and the board on both sides
    motif::TerrainScene s;
    motif::add_gap(s, module, 0.2, 0.12);
    for (double y : {-0.3, 0.0, 0.3}) {
      EXPECT_EQ(motif::terrain_height(s, 0.19, y), 0.0);
      EXPECT_EQ(motif::terrain_height(s, 0.26, y), s.floor);
      EXPECT_EQ(motif::terrain_height(s, 0.33, y), 0.0);
    }
  }
  {  // rocks stay inside their region and above the board
    motif::TerrainScene s;
    motif::RockFieldParameters p;
    p.count = 200;
    motif::add_rock_field(s, module, p, rng);
    ASSERT_GT(s.boxes.size(), 100u);
    for (std::size_t k = 1; k < s.boxes.size(); ++k) EXPECT_TRUE(module.contains(motif::detail::footprint(s.boxes[k])));
    const motif::HeightMap m = motif::rasterise(s, module, 0.002);
    EXPECT_GE(m.heights().minCoeff(), 0.0);
    EXPECT_LE(m.heights().maxCoeff(), p.max_height + 2.0 * std::sqrt(2.0) * p.max_half_size * std::sin(p.max_tilt));
  }
  {  // steps rise to the middle and fall back to the board
    motif::TerrainScene s;
    motif::add_steps(s, module, 5, 0.03, 0.05, rng);
    std::vector<double> h;
    for (int k = 0; k < 5; ++k) h.push_back(motif::terrain_height(s, 0.061 + 0.122 * k, 0.0));
    EXPECT_EQ(h[0], 0.0);
    EXPECT_GT(h[1], h[0] + 0.029);
    EXPECT_GT(h[2], h[1] + 0.029);
    EXPECT_DOUBLE_EQ(h[3], h[1]);
    EXPECT_NEAR(h[4], 0.0, 1e-12);
  }
  {  // a sloped rock field's base rises to the middle
    motif::TerrainScene s;
    motif::RockFieldParameters p;
    p.count = 0;
    p.slope = 0.2;
    motif::add_rock_field(s, module, p, rng);
    EXPECT_NEAR(motif::terrain_height(s, 0.305, 0.0), std::tan(0.2) * 0.305, 1e-3);
    EXPECT_NEAR(motif::terrain_height(s, 0.1, 0.0), std::tan(0.2) * 0.1, 1e-9);
  }
}

TEST(Terrain, BadInputIsNamed) {
  motif::TerrainScene s;
  motif::Xoshiro256 rng(1);
  const auto throws_naming = [](auto&& call, const std::string& name) {
    const std::string what = motif::test::message_of(call);
    EXPECT_NE(what.find(name), std::string::npos) << "expected an error naming " << name << ", got '" << what << "'";
  };
  throws_naming([&] { motif::rasterise(s, module, 0.0); }, "resolution");
  throws_naming([&] { motif::rasterise(s, Eigen::AlignedBox2d(), 0.01); }, "area");
  throws_naming([&] { motif::add_gap(s, module, 0.55, 0.1); }, "start");
  throws_naming([&] { motif::add_gap(s, module, 0.2, -0.1); }, "width");
  throws_naming([&] { motif::add_board(s, module, -1.0); }, "top");
  throws_naming([&] { motif::add_steps(s, module, 4, 0.05, 0.02, rng); }, "rise");
  throws_naming([&] { motif::add_logs(s, module, 3, 0.01, 0.02, 0.01, 0.05, 0.1, rng); }, "max_protrusion");
  throws_naming([&] { motif::add_block_grid(s, module, 0, 3, 0.0, 0.02, 0.0, rng); }, "cells_x");
  motif::RockFieldParameters p;
  p.min_height = std::nan("");
  throws_naming([&] { motif::add_rock_field(s, module, p, rng); }, "height");
  motif::TerrainScene bad;
  bad.boxes.push_back({});
  bad.boxes.back().half_extents.x() = 0.0;
  throws_naming([&] { motif::rasterise(bad, module, 0.01); }, "half_extents");
  bad.boxes.back().half_extents.x() = 0.1;
  bad.boxes.back().rotation(0, 1) = 0.5;
  throws_naming([&] { motif::rasterise(bad, module, 0.01); }, "rotation");
  bad.boxes.clear();
  bad.spheres.push_back({Eigen::Vector3d(std::nan(""), 0, 0), 0.1});
  throws_naming([&] { motif::rasterise(bad, module, 0.01); }, "spheres.centre");
}

}  // namespace
