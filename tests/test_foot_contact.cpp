// Where a foot sphere set down on a height map rests (locomotion/foot_contact.hpp): on a
// plane the plane's slope, on top of a step zero, beyond a step's edge the corner's tilt
// d / sqrt(r^2 - d^2) in closed form, at random points on rocks within a resolution of the
// highest resting centre of a dense search over the whole disc (brute force at 0.1 mm).
#include <gtest/gtest.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/foot_contact.hpp>

namespace {

constexpr double r = 0.0103;  // LittleDog's foot

motif::HeightMap plane(double a, double b) {
  const Eigen::Index n = 201;
  Eigen::MatrixXd h(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) h(i, j) = a * 0.001 * double(i) + b * 0.001 * double(j);
  return motif::HeightMap(Eigen::Vector2d::Zero(), 0.001, h);
}

TEST(FootContact, OnAPlaneTheSlopePointsDownhill) {
  for (const auto& [a, b] : {std::pair{0.0, 0.0}, {0.3, 0.0}, {0.0, -0.5}, {0.4, 0.4}}) {
    const motif::HeightMap m = plane(a, b);
    const Eigen::Vector2d s = motif::foot_contact_slope(m, {0.1, 0.1}, r);
    // The normal of z = a x + b y is (-a, -b, 1): its horizontal part over its vertical one.
    // The contact is found among the map's samples, 1 mm apart: within about res / r.
    EXPECT_NEAR(s.x(), -a, 0.1) << a << " " << b;
    EXPECT_NEAR(s.y(), -b, 0.1) << a << " " << b;
    EXPECT_NEAR(motif::foot_contact_tilt(m, {0.1, 0.1}, r), std::hypot(a, b), 0.1);
  }
}

TEST(FootContact, BeyondAStepsEdgeTheCornerTilts) {
  motif::TerrainScene s;
  motif::add_board(s, {Eigen::Vector2d(0.0, -0.1), Eigen::Vector2d(0.1, 0.1)}, 0.04);
  motif::add_board(s, {Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d(0.2, 0.1)}, 0.0);
  const motif::HeightMap m = motif::rasterise(s, {Eigen::Vector2d(0.0, -0.1), Eigen::Vector2d(0.2, 0.1)}, 0.0005);
  EXPECT_NEAR(motif::foot_contact_tilt(m, {0.05, 0.0}, r), 0.0, 1e-12);  // on top
  EXPECT_NEAR(motif::foot_contact_tilt(m, {0.15, 0.0}, r), 0.0, 1e-12);  // on the lower board
  for (double d : {0.002, 0.005, 0.008}) {
    // The centre d beyond the edge (the top's last sample at x = 0.1): it rests on the corner.
    const Eigen::Vector2d slope = motif::foot_contact_slope(m, {0.1 + d, 0.0}, r);
    EXPECT_NEAR(slope.x(), d / std::sqrt(r * r - d * d), 0.06) << d;
    EXPECT_NEAR(slope.y(), 0.0, 1e-12);
  }
}

TEST(FootContact, TheRestingContactIsTheHighestCentreOfADenseSearch) {
  motif::TerrainScene s;
  motif::Xoshiro256 rng(3);
  const Eigen::AlignedBox2d box(Eigen::Vector2d(0.0, -0.15), Eigen::Vector2d(0.3, 0.15));
  motif::add_rock_field(s, box, {}, rng);
  const motif::HeightMap m = motif::rasterise(s, box, 0.001);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d xy(0.03 + 0.24 * rng.uniform(), -0.12 + 0.24 * rng.uniform());
    const Eigen::Vector2d slope = motif::foot_contact_slope(m, xy, r);
    // The centre's height where the function says the sphere rests ...
    const double lift = r / std::sqrt(1.0 + slope.squaredNorm());
    const Eigen::Vector2d at = -slope * lift;
    const double centre = m.height(xy + at) + lift;
    // ... is the highest over a dense search of the disc on the bilinear surface, to within
    // the map's resolution: the function searches the map's samples only, and against a
    // rock's side the sphere can rest on the interpolated face between two of them (up to
    // 0.76 mm higher measured on these 50 points).
    double top = -1.0;
    for (double u = -r; u <= r; u += 0.0001)
      for (double v = -r; v <= r; v += 0.0001) {
        const double d2 = u * u + v * v;
        if (d2 <= r * r) top = std::max(top, m.height(xy + Eigen::Vector2d(u, v)) + std::sqrt(r * r - d2));
      }
    EXPECT_LE(centre, top + 1e-12) << k;
    EXPECT_GT(centre, top - m.resolution()) << k;
  }
}

}  // namespace
