// The swing's first trajectory (locomotion/swing_trajectory.hpp): the upper hull by brute
// force, the minimum-acceleration spline against GSL's natural cubic (free ends) and against
// perturbations (at-rest ends), the swing over a step clear of the terrain, bad input.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/swing_trajectory.hpp>

#include "message_of.hpp"

#ifdef MOTIF_HAVE_GSL
#include <gsl/gsl_spline.h>
#endif

namespace {

using motif::Index;

TEST(SwingTrajectory, UpperHullMatchesBruteForce) {
  motif::Xoshiro256 rng(21);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + static_cast<int>(rng.uniform() * 40);
    std::vector<Eigen::Vector2d> pts;
    double x = 0.0;
    for (int i = 0; i < n; ++i) {
      x += 0.01 + rng.uniform();
      pts.emplace_back(x, rng.uniform() * 3.0);
    }
    // Brute force: an inner point is a vertex iff it lies strictly above every chord of a
    // point on its left and one on its right.
    std::vector<Index> expected = {0};
    for (int i = 1; i + 1 < n; ++i) {
      bool vertex = true;
      for (int j = 0; j < i && vertex; ++j)
        for (int k = i + 1; k < n && vertex; ++k) {
          const double t =
              (pts[std::size_t(i)].x() - pts[std::size_t(j)].x()) / (pts[std::size_t(k)].x() - pts[std::size_t(j)].x());
          const double chord = pts[std::size_t(j)].y() + t * (pts[std::size_t(k)].y() - pts[std::size_t(j)].y());
          if (pts[std::size_t(i)].y() <= chord) vertex = false;
        }
      if (vertex) expected.push_back(i);
    }
    expected.push_back(n - 1);
    EXPECT_EQ(motif::upper_hull(pts), expected) << "trial " << trial;
  }
}

// The integral of |p''|^2 by Simpson's rule on each segment.
double acceleration_cost(const motif::HermiteSpline& s) {
  double c = 0.0;
  for (std::size_t k = 0; k + 1 < s.times().size(); ++k) {
    const double a = s.times()[k], b = s.times()[k + 1];
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      c += w * s(a + (b - a) * i / n, 2).squaredNorm() * (b - a) / (3.0 * n);
    }
  }
  return c;
}

TEST(SwingTrajectory, SplineInterpolatesAndIsC2) {
  const std::vector<double> t = {0.0, 0.1, 0.25, 0.3, 0.5};
  Eigen::MatrixXd p(5, 2);
  p << 0, 0, 0.02, 0.05, 0.06, 0.07, 0.08, 0.06, 0.1, 0.0;
  const auto s = motif::min_acceleration_spline(t, p, motif::SplineEnd::at_rest(2), motif::SplineEnd::at_rest(2));
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_LE((s(t[k]) - p.row(Index(k)).transpose()).norm(), 1e-12);
  EXPECT_LE(s(0.0, 1).norm(), 1e-12);
  EXPECT_LE(s(0.5, 2).norm(), 1e-9);
  for (std::size_t k = 1; k + 1 < t.size(); ++k)
    for (int d = 0; d < 3; ++d)
      EXPECT_LE((s(t[k] - 1e-9, d) - s(t[k] + 1e-9, d)).norm(), d == 2 ? 1e-4 : 1e-6) << "knot " << k << " d " << d;
}

TEST(SwingTrajectory, SplineBeatsItsPerturbations) {
  // The minimum: moving any free knot velocity or acceleration raises the cost.
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.35};
  Eigen::MatrixXd p(4, 1);
  p << 0.0, 0.05, 0.04, 0.0;
  const auto s = motif::min_acceleration_spline(t, p, motif::SplineEnd::at_rest(1), motif::SplineEnd::at_rest(1));
  const double best = acceleration_cost(s);
  motif::Xoshiro256 rng(22);
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::MatrixXd v = s.velocities(), a = s.accelerations();
    for (Index k = 1; k + 1 < 4; ++k) {
      v(k, 0) += 0.05 * (rng.uniform() - 0.5);
      a(k, 0) += 2.0 * (rng.uniform() - 0.5);
    }
    EXPECT_GT(acceleration_cost(motif::HermiteSpline(t, p, v, a)), best);
  }
}

#ifdef MOTIF_HAVE_GSL
TEST(SwingTrajectory, FreeEndsGiveGslsNaturalCubic) {
  motif::Xoshiro256 rng(23);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 3 + trial;
    std::vector<double> t(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
    Eigen::MatrixXd p(n, 1);
    double x = 0.0;
    for (int i = 0; i < n; ++i) {
      t[std::size_t(i)] = x;
      x += 0.05 + 0.2 * rng.uniform();
      y[std::size_t(i)] = p(i, 0) = rng.uniform();
    }
    const auto s = motif::min_acceleration_spline(t, p);
    gsl_interp_accel* acc = gsl_interp_accel_alloc();
    gsl_spline* g = gsl_spline_alloc(gsl_interp_cspline, std::size_t(n));
    gsl_spline_init(g, t.data(), y.data(), std::size_t(n));
    for (int i = 0; i <= 200; ++i) {
      const double at = t.front() + (t.back() - t.front()) * i / 200.0;
      EXPECT_NEAR(s(at)(0), gsl_spline_eval(g, at, acc), 1e-9);
      EXPECT_NEAR(s(at, 1)(0), gsl_spline_eval_deriv(g, at, acc), 1e-7);
      EXPECT_NEAR(s(at, 2)(0), gsl_spline_eval_deriv2(g, at, acc), 1e-5);
    }
    gsl_spline_free(g);
    gsl_interp_accel_free(acc);
  }
}
#endif

TEST(SwingTrajectory, SwingOverAStepClearsTheTerrain) {
  // A 6 cm box across the path between start and goal.
  motif::TerrainScene scene;
  scene.floor = 0.0;
  scene.boxes.push_back(
      {Eigen::Vector3d(0.05, 0.0, 0.03), Eigen::Vector3d(0.015, 0.1, 0.03), Eigen::Matrix3d::Identity()});
  const motif::HeightMap map =
      motif::rasterise(scene, Eigen::AlignedBox2d(Eigen::Vector2d(-0.05, -0.1), Eigen::Vector2d(0.15, 0.1)), 0.001);
  const double r = 0.0103;
  const Eigen::Vector3d start(0.0, 0.0, r), goal(0.1, 0.0, r);
  motif::SwingParameters params;
  params.clearance = 0.02;
  const motif::SwingPath path = motif::initial_swing(map, start, goal, 0.4, params);
  EXPECT_GE(path.waypoints.size(), 4u);  // start, the box's two top corners, goal
  const auto samples = path.sample(0.01);
  EXPECT_EQ(samples.size(), 41u);
  EXPECT_LE((samples.front() - start).norm(), 1e-12);
  EXPECT_LE((samples.back() - goal).norm(), 1e-12);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& p : samples) {
    if (std::abs(p.x() - 0.05) > 0.015 + r) continue;  // over the box: the foot sphere's clearance
    lowest = std::min(lowest, p.z() - r - 0.06);
  }
  EXPECT_GE(lowest, 0.0);
  // Flat ground: a lift in the middle anyway.
  motif::TerrainScene flat;
  flat.floor = 0.0;
  const motif::HeightMap level =
      motif::rasterise(flat, Eigen::AlignedBox2d(Eigen::Vector2d(-0.05, -0.1), Eigen::Vector2d(0.15, 0.1)), 0.001);
  const motif::SwingPath lift = motif::initial_swing(level, start, goal, 0.3, params);
  EXPECT_NEAR(lift.spline(0.15)(2), r + params.clearance, 0.005);
}

TEST(SwingTrajectory, BadInputNamesTheArgument) {
  const auto message = [](auto&& f) { return motif::test::message_of(f); };
  EXPECT_NE(message([] { motif::upper_hull({}); }).find("'points'"), std::string::npos);
  EXPECT_NE(message([] {
              motif::upper_hull({Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0)});
            }).find("sorted"),
            std::string::npos);
  Eigen::MatrixXd p(3, 1);
  p << 0, 1, 0;
  EXPECT_NE(message([&] { motif::min_acceleration_spline({0.0, 0.2, 0.1}, p); }).find("'times'"), std::string::npos);
  EXPECT_NE(message([&] { motif::min_acceleration_spline({0.0, 0.1}, p); }).find("'points'"), std::string::npos);
  EXPECT_NE(message([&] {
              motif::min_acceleration_spline({0.0, 0.1, 0.2}, p, motif::SplineEnd::at_rest(2));
            }).find("end velocity"),
            std::string::npos);
  motif::TerrainScene flat;
  const motif::HeightMap level =
      motif::rasterise(flat, Eigen::AlignedBox2d(Eigen::Vector2d(-0.05, -0.1), Eigen::Vector2d(0.15, 0.1)), 0.001);
  EXPECT_NE(message([&] {
              motif::initial_swing(level, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0), 0.0);
            }).find("'duration'"),
            std::string::npos);
  EXPECT_NE(message([&] {
              motif::initial_swing(level, Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d(0.1, 0, 0), 0.3);
            }).find("'start'"),
            std::string::npos);
  motif::SwingParameters bad;
  bad.clearance = -0.01;
  EXPECT_NE(message([&] {
              motif::initial_swing(level, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0), 0.3, bad);
            }).find("params.clearance"),
            std::string::npos);
}

}  // namespace
