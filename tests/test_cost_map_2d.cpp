#include <gtest/gtest.h>

#include <motif/costs/cost_map_2d.hpp>
#include <motif/trajopt/problem.hpp>

TEST(CostMap2D, ValuesAtKnownPoints) {
  const auto centered = motif::CostMap2D::named("CENTERED");
  EXPECT_DOUBLE_EQ(centered.value({0.5, 0.5}), 1.0);
  EXPECT_NEAR(centered.value({0.65, 0.5}), 1.0 - 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(centered.value({0.9, 0.9}), 0.0);
  const auto boolean = motif::CostMap2D::named("CENTERED-BOOL");
  EXPECT_DOUBLE_EQ(boolean.value({0.65, 0.5}), 1.0);
  EXPECT_TRUE(boolean.boolean());
  // Overlapping ellipses take the max, not the sum.
  const auto saddle = motif::CostMap2D::named("SADDLE");
  const Eigen::Vector2d mid(0.5, 0.5);
  double best = 0.0;
  for (const auto& e : saddle.ellipses()) best = std::max(best, 1.0 - e.normalised_distance_sq(mid));
  EXPECT_DOUBLE_EQ(saddle.value(mid), best);
  // Outside the unit square: 100 x L1 distance.
  EXPECT_NEAR(centered.value({-0.1, 1.2}), 100.0 * 0.3, 1e-9);
  // The gradient points uphill, toward the centre.
  EXPECT_LT(centered.gradient({0.6, 0.5}).x(), 0.0);
  EXPECT_NEAR(centered.gradient({0.6, 0.5}).x(), -2.0 * 0.1 / 0.09, 1e-9);
}

TEST(CostMap2D, AllEightMapsAndBadNames) {
  for (auto name : motif::CostMap2D::map_names) EXPECT_NO_THROW(motif::CostMap2D::named(name));
  EXPECT_THROW(motif::CostMap2D::named("LOCAL"), std::invalid_argument);
  EXPECT_THROW(motif::CostMap2D::named(""), std::invalid_argument);
  EXPECT_THROW(motif::CostMap2D({motif::Ellipse{{0.5, 0.5}, {0.0, 0.1}}}, false), std::invalid_argument);
}

// The straight line from (0.01, 0.01) to (0.99, 0.99) crosses every map's obstacles, and
// its path cost is the line integral of the map.
TEST(PathCost2D, StraightLineCollidesAndIntegrates) {
  motif::Problem<2> p;
  p.start = Eigen::Vector2d(0.01, 0.01);
  p.goal = Eigen::Vector2d(0.99, 0.99);
  p.waypoints = 100;
  for (auto name : motif::CostMap2D::map_names) {
    motif::PathCost2D cost(motif::CostMap2D::named(name));
    EXPECT_FALSE(cost.collision_free(p.straight_line())) << name;
  }
  // CENTERED: along the diagonal d2 = 2 (s - 0.5)^2 / 0.09 in arc length s' = sqrt(2) s.
  motif::PathCost2D cost(motif::CostMap2D::named("CENTERED"), 50);
  Eigen::VectorXd c(p.waypoints + 2);
  cost.evaluate(p.straight_line(), p.dt(), c);
  // Exact: integral of (1 - r^2 / 0.09) dr over |r| < 0.3 = 0.4.
  EXPECT_NEAR(c.sum(), 0.4, 2e-4);
  EXPECT_EQ(c(0), 0.0);
  // A path around the obstacle is collision-free.
  motif::Trajectory<2> around(2, 3);
  around << 0.01, 0.05, 0.99, 0.01, 0.95, 0.99;
  EXPECT_TRUE(cost.collision_free(around));
}
