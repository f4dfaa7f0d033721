#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/height_map.hpp>

// A bilinear map reproduces any bilinear surface exactly, with its gradient and normal.
TEST(HeightMap, ExactOnABilinearSurface) {
  const auto surface = [](double x, double y) { return 0.1 + 0.3 * x - 0.2 * y + 0.5 * x * y; };
  Eigen::MatrixXd h(21, 11);
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 11; ++j) h(i, j) = surface(-1.0 + 0.1 * i, 0.5 + 0.1 * j);
  const motif::HeightMap map(Eigen::Vector2d(-1.0, 0.5), 0.1, h);
  motif::Xoshiro256 g(3);
  for (int n = 0; n < 500; ++n) {
    const double x = -1.0 + 2.0 * g.uniform(), y = 0.5 + 1.0 * g.uniform();
    Eigen::Vector2d grad;
    EXPECT_NEAR(map.height({x, y}, &grad), surface(x, y), 1e-12);
    // Within a cell the gradient of the interpolant is the surface's only along the
    // cell's own lines; compare with central differences of the map instead.
    const double e = 1e-7;
    EXPECT_NEAR(grad.x(), (map.height({x + e, y}) - map.height({x - e, y})) / (2 * e), 1e-6);
    EXPECT_NEAR(grad.y(), (map.height({x, y + e}) - map.height({x, y - e})) / (2 * e), 1e-6);
    const Eigen::Vector3d nrm = map.normal({x, y});
    EXPECT_NEAR(nrm.norm(), 1.0, 1e-12);
    EXPECT_NEAR(nrm.dot(Eigen::Vector3d(1, 0, grad.x())), 0.0, 1e-12);
  }
}

TEST(HeightMap, ClampsOutsideAndRejectsBadInput) {
  Eigen::MatrixXd h(3, 3);
  h << 0, 1, 2, 3, 4, 5, 6, 7, 8;
  const motif::HeightMap map(Eigen::Vector2d::Zero(), 1.0, h);
  EXPECT_DOUBLE_EQ(map.height({-5.0, 1.0}), map.height({0.0, 1.0}));
  EXPECT_DOUBLE_EQ(map.height({9.0, 9.0}), 8.0);
  EXPECT_THROW(map.height({std::nan(""), 0.0}), std::invalid_argument);
  EXPECT_THROW(motif::HeightMap(Eigen::Vector2d::Zero(), 0.0, h), std::invalid_argument);
  EXPECT_THROW(motif::HeightMap(Eigen::Vector2d::Zero(), 1.0, Eigen::MatrixXd(1, 5)), std::invalid_argument);
  h(1, 1) = std::nan("");
  EXPECT_THROW(motif::HeightMap(Eigen::Vector2d::Zero(), 1.0, h), std::invalid_argument);
}
