#include <gtest/gtest.h>

#include <limits>
#include <motif/motif.hpp>

#include "test_helpers.hpp"

using motif::Index;
using motif::test::QuadraticCost;

namespace {
// The same quadratic without a gradient: CHOMP must fall back to finite differences.
struct QuadraticNoGradient {
  QuadraticCost<3> q;
  void evaluate(const motif::Trajectory<3>& x, double dt, Eigen::Ref<Eigen::VectorXd> c) const { q.evaluate(x, dt, c); }
};
static_assert(!motif::DifferentiableCost<QuadraticNoGradient, 3>);
static_assert(motif::DifferentiableCost<QuadraticCost<3>, 3>);
static_assert(motif::DifferentiableCost<motif::PathCost2D, 2>);
}  // namespace

TEST(Chomp, ConvergesToAnalyticOptimum) {
  auto p = motif::test::line_problem<3>(3, 30);
  p.control_weight = 1.0;  // the high frequencies converge at rate 2 eta control_weight
  const auto q = motif::test::bent_target(p);
  const auto best = motif::test::quadratic_optimum(p, q);
  motif::ChompParameters cp;
  cp.step_size = 0.25;
  cp.max_iterations = 400;
  motif::Chomp<3, QuadraticCost<3>> chomp(p, q, cp);
  const auto r = chomp.solve(p.straight_line());
  EXPECT_LT((r.trajectory - best).cwiseAbs().maxCoeff(), 1e-6);
  for (std::size_t i = 1; i < r.cost_history.size(); ++i) EXPECT_LE(r.cost_history[i], r.cost_history[i - 1] + 1e-12);
}

TEST(Chomp, FiniteDifferenceGradientMatchesAnalytic) {
  auto p = motif::test::line_problem<3>(3, 15);
  const auto q = motif::test::bent_target(p);
  motif::Trajectory<3> x = p.straight_line();
  for (Index t = 1; t <= p.waypoints; ++t) x.col(t).array() += 0.1 * std::cos(0.7 * t);

  motif::ChompParameters analytic, fd;
  fd.gradient = motif::GradientSource::FiniteDifference;
  motif::Chomp<3, QuadraticCost<3>> a(p, q, analytic), f(p, q, fd);
  QuadraticNoGradient plain{q};
  motif::Chomp<3, QuadraticNoGradient> auto_fd(p, plain);
  motif::Trajectory<3> ga(3, x.cols()), gf(3, x.cols()), gp(3, x.cols());
  motif::SequentialExecutor seq;
  motif::ThreadPool pool(2);
  a.state_gradient(x, seq, ga);
  f.state_gradient(x, pool, gf);
  auto_fd.state_gradient(x, seq, gp);
  EXPECT_LT((ga - gf).middleCols(1, p.waypoints).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((ga - gp).middleCols(1, p.waypoints).cwiseAbs().maxCoeff(), 1e-6);
}

// The analytic gradient of the 2-D path cost (eq 3.28) against central differences of the
// cost, on the smooth maps at trajectories that cross the obstacles.
TEST(Chomp, PathCost2DGradientMatchesFiniteDifferences) {
  // SADDLE is left out: where its two ellipses meet, the max has a kink.
  for (const char* name : {"OFFSET", "CENTERED", "MAZE"}) {
    motif::PathCost2D cost(motif::CostMap2D::named(name), 7);
    const Index n = 25;
    motif::Trajectory<2> x(2, n + 2);
    for (Index t = 0; t < n + 2; ++t) {
      const double s = static_cast<double>(t) / (n + 1);
      x.col(t) = Eigen::Vector2d(0.05 + 0.9 * s + 0.07 * std::sin(9 * s), 0.05 + 0.9 * s + 0.05 * std::cos(5 * s));
    }
    motif::Trajectory<2> g(2, n + 2);
    const double total = cost.gradient(x, 0.01, g);
    Eigen::VectorXd c(n + 2);
    cost.evaluate(x, 0.01, c);
    EXPECT_NEAR(total, c.sum(), 1e-12);
    const double h = 1e-7;
    int compared = 0;
    for (Index t = 1; t <= n; ++t)
      for (Index d = 0; d < 2; ++d) {
        motif::Trajectory<2> xp = x, xm = x;
        xp(d, t) += h;
        xm(d, t) -= h;
        cost.evaluate(xp, 0.01, c);
        const double up = c.sum();
        cost.evaluate(xm, 0.01, c);
        const double fd = (up - c.sum()) / (2 * h);
        // The map gradient is itself a 0.002 central difference: exact for the quadratic
        // interior, not across an ellipse boundary. Skip waypoints next to a boundary.
        bool near_boundary = false;
        for (Index u = t - 1; u <= t + 1; u += 2)
          for (int k = 0; k <= 20; ++k) {
            const Eigen::Vector2d pnt = x.col(t) + (k / 20.0) * (x.col(u) - x.col(t));
            for (const auto& e : cost.map().ellipses())
              if (std::abs(std::sqrt(e.normalised_distance_sq(pnt)) - 1.0) < 0.03) near_boundary = true;
          }
        if (near_boundary) continue;
        ++compared;
        EXPECT_NEAR(g(d, t), fd, 1e-6) << name << " t=" << t << " d=" << d;
      }
    EXPECT_GT(compared, 20) << name;
  }
}

TEST(Chomp, NonFiniteGradientIsReported) {
  struct NanAfterStart {
    void evaluate(const motif::Trajectory<2>& x, double, Eigen::Ref<Eigen::VectorXd> c) const {
      c.setZero();
      // Finite at the initial line, NaN a finite-difference step away from it.
      if (x(0, 1) > 1.0 / 21.0 + 1e-9) c(1) = std::numeric_limits<double>::quiet_NaN();
    }
  } cost;
  auto p = motif::test::line_problem<2>(2, 20);
  motif::Chomp<2, NanAfterStart> chomp(p, cost);
  const auto r = chomp.solve(p.straight_line());
  EXPECT_EQ(r.status, motif::Status::NonFinite);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(r.trajectory.allFinite());
  EXPECT_TRUE(std::isfinite(r.cost));
}

TEST(Chomp, RejectsBadInput) {
  auto p = motif::test::line_problem<3>(3, 20);
  const auto q = motif::test::bent_target(p);
  motif::ChompParameters cp;
  cp.step_size = 0;
  EXPECT_THROW((motif::Chomp<3, QuadraticCost<3>>(p, q, cp)), std::invalid_argument);
  cp = {};
  cp.fd_step = -1;
  EXPECT_THROW((motif::Chomp<3, QuadraticCost<3>>(p, q, cp)), std::invalid_argument);
  p.waypoints = 1;
  EXPECT_THROW((motif::Chomp<3, QuadraticCost<3>>(p, q)), std::invalid_argument);
}
