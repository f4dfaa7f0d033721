#include <gtest/gtest.h>

#include <motif/core/executor.hpp>
#include <motif/core/random.hpp>
#include <motif/geometry/distance_field.hpp>

namespace {

// Brute force: the signed distance of every voxel centre by scanning all voxels.
double brute_force(const motif::VoxelGrid& g, int i, int j, int k) {
  const bool occ = g.occupied(i, j, k);
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < g.size().z(); ++c)
    for (int b = 0; b < g.size().y(); ++b)
      for (int a = 0; a < g.size().x(); ++a)
        if (g.occupied(a, b, c) != occ) best = std::min(best, (g.center(a, b, c) - g.center(i, j, k)).norm());
  const double half = 0.5 * g.resolution();
  return occ ? half - best : best - half;
}

motif::VoxelGrid random_grid(motif::Xoshiro256& gen, Eigen::Vector3i size, double fill) {
  motif::VoxelGrid g(Eigen::Vector3d(-0.3, 0.1, 0.2), 0.05, size);
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j)
      for (int i = 0; i < size.x(); ++i)
        if (gen.uniform() < fill) g.set_occupied(i, j, k);
  return g;
}

}  // namespace

TEST(DistanceField, ExactAgainstBruteForceOnRandomGrids) {
  motif::Xoshiro256 gen(7);
  const Eigen::Vector3i sizes[] = {{9, 7, 5}, {1, 12, 8}, {16, 1, 1}, {6, 6, 6}, {11, 3, 9}};
  for (const auto& size : sizes)
    for (double fill : {0.02, 0.2, 0.6}) {
      const auto g = random_grid(gen, size, fill);
      bool any_occupied = false, any_free = false;
      for (auto c : g.cells()) (c ? any_occupied : any_free) = true;
      if (!any_occupied || !any_free) continue;
      const motif::SignedDistanceField sdf(g);
      for (int k = 0; k < size.z(); ++k)
        for (int j = 0; j < size.y(); ++j)
          for (int i = 0; i < size.x(); ++i)
            ASSERT_NEAR(sdf.at(i, j, k), brute_force(g, i, j, k), 1e-12)
                << "size " << size.transpose() << " fill " << fill << " at " << i << " " << j << " " << k;
    }
}

TEST(DistanceField, BitIdenticalOnAnyThreadCount) {
  // Slabs are the executor's tasks; which worker runs a slab must not change a single bit.
  motif::Xoshiro256 gen(11);
  const Eigen::Vector3i size(37, 29, 23);
  const auto g = random_grid(gen, size, 0.05);
  const motif::SignedDistanceField sequential(g);
  for (std::size_t threads : {1, 2, 3}) {
    motif::ThreadPool pool(threads);
    const motif::SignedDistanceField parallel(g, pool);
    for (int k = 0; k < size.z(); ++k)
      for (int j = 0; j < size.y(); ++j)
        for (int i = 0; i < size.x(); ++i)
          ASSERT_EQ(parallel.at(i, j, k), sequential.at(i, j, k))
              << threads << " threads at " << i << " " << j << " " << k;
  }
  // And the field is the exact one (spot checks against brute force).
  for (int c = 0; c < 200; ++c) {
    const int i = int(gen.uniform() * size.x()), j = int(gen.uniform() * size.y()), k = int(gen.uniform() * size.z());
    ASSERT_NEAR(sequential.at(i, j, k), brute_force(g, i, j, k), 1e-12);
  }
}

TEST(DistanceField, SignZeroAtTheBoundaryAndEmptyGrid) {
  motif::VoxelGrid g(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(10, 10, 10));
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 5; i < 10; ++i) g.set_occupied(i, j, k);  // half space x >= 0.45
  const motif::SignedDistanceField sdf(g);
  EXPECT_NEAR(sdf.at(4, 5, 5), 0.05, 1e-12);   // free voxel next to the wall
  EXPECT_NEAR(sdf.at(5, 5, 5), -0.05, 1e-12);  // occupied voxel next to free space
  // Interpolated: zero on the face between them, slope 1 across it.
  Eigen::Vector3d grad;
  EXPECT_NEAR(sdf.distance(Eigen::Vector3d(0.45, 0.5, 0.5), &grad), 0.0, 1e-12);
  EXPECT_NEAR(grad.x(), -1.0, 1e-12);
  EXPECT_NEAR(grad.y(), 0.0, 1e-12);
  EXPECT_NEAR(sdf.distance(Eigen::Vector3d(0.1, 0.5, 0.5)), 0.35, 1e-12);

  motif::VoxelGrid empty(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(4, 4, 4));
  const motif::SignedDistanceField far(empty, 5.0);
  EXPECT_EQ(far.at(1, 1, 1), 5.0);
}

// The interpolated gradient is the derivative of the interpolated distance.
TEST(DistanceField, GradientMatchesFiniteDifferences) {
  motif::Xoshiro256 gen(9);
  const auto g = random_grid(gen, Eigen::Vector3i(12, 10, 8), 0.1);
  const motif::SignedDistanceField sdf(g);
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d p =
        g.origin() + Eigen::Vector3d(gen.uniform() * 0.55, gen.uniform() * 0.45, gen.uniform() * 0.35);
    Eigen::Vector3d grad;
    sdf.distance(p, &grad);
    const double h = 1e-7;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(a) = h;
      const double fd = (sdf.distance(p + e) - sdf.distance(p - e)) / (2 * h);
      // Trilinear interpolation is smooth inside a cell; skip points on a cell face.
      const double u = (p(a) - g.origin()(a)) / g.resolution();
      if (std::abs(u - std::round(u)) < 1e-5) continue;
      EXPECT_NEAR(grad(a), fd, 1e-6);
    }
  }
}

TEST(DistanceField, OutsideTheGridAndBadInput) {
  motif::VoxelGrid g(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(5, 5, 5));
  g.set_occupied(2, 2, 2);
  const motif::SignedDistanceField sdf(g);
  // Outside: clamped to the boundary, so the value equals that at the nearest grid point.
  EXPECT_DOUBLE_EQ(sdf.distance(Eigen::Vector3d(-3.0, 0.2, 0.2)), sdf.distance(Eigen::Vector3d(0.0, 0.2, 0.2)));
  Eigen::Vector3d grad;
  sdf.distance(Eigen::Vector3d(-3.0, 0.2, 0.2), &grad);
  EXPECT_EQ(grad.x(), 0.0);
  EXPECT_THROW(sdf.distance(Eigen::Vector3d(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_THROW(motif::VoxelGrid(Eigen::Vector3d::Zero(), 0.0, Eigen::Vector3i(2, 2, 2)), std::invalid_argument);
  EXPECT_THROW(motif::VoxelGrid(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(0, 2, 2)), std::invalid_argument);
  EXPECT_THROW(g.set_occupied(5, 0, 0), std::invalid_argument);
}

// The block bound is below the interpolated distance everywhere, including outside the grid
// and on cell faces (where a product and a division may pick neighbouring cells), and not
// far below it where the field is smooth: against dense sampling of random grids.
TEST(DistanceField, LowerBoundHoldsEverywhere) {
  motif::Xoshiro256 gen(21);
  const Eigen::Vector3i sizes[] = {{13, 9, 6}, {1, 10, 7}, {17, 1, 1}, {4, 4, 4}, {23, 19, 11}};
  for (const auto& size : sizes)
    for (double fill : {0.01, 0.1}) {
      const auto g = random_grid(gen, size, fill);
      const motif::SignedDistanceField sdf(g);
      const Eigen::Vector3d extent = size.cast<double>() * g.resolution();
      std::size_t tight = 0, points = 0;
      for (int n = 0; n < 4000; ++n) {
        Eigen::Vector3d p;
        for (int a = 0; a < 3; ++a) {
          const double u = gen.uniform() * 1.4 - 0.2;  // a fifth beyond either end
          // Every third point a whole number of voxels from the origin: a voxel centre, where
          // the interpolation's cells meet and a product and a division may round apart.
          p(a) = g.origin()(a) + (n % 3 == 0 ? std::round(u * size(a)) * g.resolution() : u * extent(a));
        }
        const double d = sdf.distance(p), bound = sdf.distance_lower_bound(p);
        ASSERT_LE(bound, d) << "size " << size.transpose() << " at " << p.transpose();
        ++points;
        if (d - bound < 20 * g.resolution()) ++tight;  // within the block's diagonal of where p is
      }
      EXPECT_EQ(tight, points) << "size " << size.transpose();
    }
  motif::VoxelGrid g(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(5, 5, 5));
  g.set_occupied(2, 2, 2);
  EXPECT_THROW(motif::SignedDistanceField(g).distance_lower_bound(Eigen::Vector3d(0, std::nan(""), 0)),
               std::invalid_argument);
}
