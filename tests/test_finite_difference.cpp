#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <motif/smoothing/control_cost.hpp>
#include <motif/smoothing/finite_difference.hpp>

#include "test_helpers.hpp"

using motif::Index;

TEST(FiniteDifference, StencilsAreBinomial) {
  EXPECT_EQ(motif::difference_stencil(1), Eigen::Vector2d(-1, 1));
  EXPECT_EQ(motif::difference_stencil(2), Eigen::Vector3d(1, -2, 1));
  EXPECT_EQ(motif::difference_stencil(3), Eigen::Vector4d(-1, 3, -3, 1));
  EXPECT_THROW(motif::difference_stencil(4), std::invalid_argument);
}

// Eq 3.5 for N = 4 and dt = 1, written out by hand.
TEST(FiniteDifference, AccelerationMatrixByHand) {
  Eigen::MatrixXd expected(6, 4);
  expected << 1, 0, 0, 0, -2, 1, 0, 0, 1, -2, 1, 0, 0, 1, -2, 1, 0, 0, 1, -2, 0, 0, 0, 1;
  EXPECT_EQ(motif::difference_matrix(2, 4, 1.0), expected);
  EXPECT_TRUE(motif::difference_matrix(2, 4, 0.5).isApprox(expected / 0.25));
}

TEST(FiniteDifference, VelocityMatrixAndOffsetByHand) {
  Eigen::MatrixXd expected(4, 3);
  expected << 1, 0, 0, -1, 1, 0, 0, -1, 1, 0, 0, -1;
  EXPECT_EQ(motif::difference_matrix(1, 3, 1.0), expected);
  // Padded [s, t1, t2, t3, g]: velocities t1 - s, t2 - t1, t3 - t2, g - t3.
  EXPECT_EQ(motif::difference_offset(1, 3, 1.0, 2.0, 5.0), Eigen::Vector4d(-2, 0, 0, 5));
  // Acceleration with two copies of each endpoint: rows s - 2s + t1, s - 2 t1 + t2, ...
  Eigen::VectorXd b2(5);
  b2 << -2.0, 2.0, 0.0, 5.0, -5.0;
  EXPECT_TRUE(motif::difference_offset(2, 3, 1.0, 2.0, 5.0).isApprox(b2));
}

TEST(FiniteDifference, ApplyingToPaddedSequence) {
  // A_d theta + b_d equals the differences of the explicitly padded sequence.
  const Index n = 7;
  const double dt = 0.1, s = 0.3, g = -1.2;
  Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(n, -1, 2).array().sin();
  for (int d = 1; d <= 3; ++d) {
    Eigen::VectorXd padded(n + 2 * d);
    padded << Eigen::VectorXd::Constant(d, s), theta, Eigen::VectorXd::Constant(d, g);
    Eigen::VectorXd direct(n + d);
    const Eigen::VectorXd st = motif::difference_stencil(d);
    for (Index m = 0; m < n + d; ++m) direct(m) = st.dot(padded.segment(m, d + 1)) / std::pow(dt, d);
    const Eigen::VectorXd viaA = motif::difference_matrix(d, n, dt) * theta + motif::difference_offset(d, n, dt, s, g);
    EXPECT_TRUE(viaA.isApprox(direct, 1e-12)) << "order " << d;
  }
}

class ControlCostTest : public ::testing::TestWithParam<motif::Smoothness> {};

TEST_P(ControlCostTest, MatchesDenseDefinition) {
  const motif::Smoothness w = GetParam();
  const Index n = 12;
  const double dt = 0.05;
  Eigen::Vector2d start(0.2, -1.0), goal(1.5, 0.7);
  motif::ControlCost<2> cc(start, goal, n, dt, w);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, n);
  for (int d = 1; d <= 3; ++d) {
    const Eigen::MatrixXd a = motif::difference_matrix(d, n, dt);
    r += dt * w.weight(d) * a.transpose() * a;
  }
  EXPECT_TRUE(cc.dense().isApprox(r, 1e-12));
  // Symmetric positive definite.
  EXPECT_TRUE(r.isApprox(r.transpose()));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cc.dense());
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  // Banded with half-bandwidth = highest order.
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j)
      if (std::abs(i - j) > w.highest_order()) {
        EXPECT_EQ(cc.dense()(i, j), 0.0);
      }

  // Value of a trajectory against dt * sum w ||A theta + b||^2.
  motif::Trajectory<2> x(2, n + 2);
  x.col(0) = start;
  x.col(n + 1) = goal;
  for (Index t = 1; t <= n; ++t) x.col(t) = Eigen::Vector2d(std::sin(0.3 * t), std::cos(0.2 * t));
  double expected = 0.0;
  for (int d = 1; d <= 3; ++d)
    for (Index dim = 0; dim < 2; ++dim) {
      const Eigen::VectorXd v = motif::difference_matrix(d, n, dt) * x.row(dim).segment(1, n).transpose() +
                                motif::difference_offset(d, n, dt, start(dim), goal(dim));
      expected += dt * w.weight(d) * v.squaredNorm();
    }
  EXPECT_NEAR(cc.value(x), expected, 1e-9 * expected);

  // Gradient 2 (R theta + r) against central finite differences of the value.
  Eigen::Matrix<double, 2, Eigen::Dynamic> grad(2, n);
  cc.gradient(x, grad);
  const double h = 1e-3;  // J_u is quadratic: central differences are exact but for rounding
  for (Index t = 1; t <= n; ++t)
    for (Index dim = 0; dim < 2; ++dim) {
      motif::Trajectory<2> xp = x, xm = x;
      xp(dim, t) += h;
      xm(dim, t) -= h;
      const double fd = (cc.value(xp) - cc.value(xm)) / (2 * h);
      // Tolerance: the rounding floor of the differenced values, plus a relative margin.
      EXPECT_NEAR(grad(dim, t - 1), fd, 1e-14 * cc.value(x) / h + 1e-9 * std::abs(fd));
    }

  // R^{-1} diagonal, Frobenius norm and the projector M against dense inverses.
  const Eigen::MatrixXd rinv = r.inverse();
  EXPECT_TRUE(cc.inverse_diagonal().isApprox(rinv.diagonal(), 1e-9));
  EXPECT_NEAR(cc.inverse_frobenius_squared(), rinv.squaredNorm(), 1e-9 * rinv.squaredNorm());
  const Eigen::MatrixXd m = cc.dense_projector();
  for (Index i = 0; i < n; ++i) {
    EXPECT_NEAR(m(i, i), 1.0 / n, 1e-12);
    // For a velocity cost R^{-1} is a Green's function peaked on the diagonal.
    if (w.highest_order() == 1) {
      EXPECT_LE(m.col(i).maxCoeff(), 1.0 / n + 1e-12);
    }
  }
  Eigen::Matrix<double, 2, Eigen::Dynamic> u = x.middleCols(1, n);
  const Eigen::MatrixXd expected_u = u * m.transpose();
  const Eigen::Matrix<double, 2, Eigen::Dynamic> before = u;
  cc.project_in_place(u);
  EXPECT_TRUE(u.isApprox(expected_u, 1e-10));
  // unproject is M^{-1}: it recovers the noise from the displacement M makes of it.
  Eigen::Matrix<double, 2, Eigen::Dynamic> back(2, n);
  cc.unproject(u, back);
  EXPECT_TRUE(back.isApprox(before, 1e-9));
  EXPECT_TRUE(back.isApprox(u * m.inverse().transpose(), 1e-6));
}

INSTANTIATE_TEST_SUITE_P(Weights, ControlCostTest,
                         ::testing::Values(motif::Smoothness{1, 0, 0}, motif::Smoothness{0, 1, 0},
                                           motif::Smoothness{0, 0, 1}, motif::Smoothness{0.5, 2, 0.1}));

TEST(ControlCost, MinimumOfVelocityCostIsTheEvenStraightLine) {
  motif::Problem<3> p = motif::test::line_problem<3>(3, 20);
  p.smoothness = motif::Smoothness{1, 0, 0};
  EXPECT_TRUE(p.control_cost().minimum().isApprox(p.straight_line(), 1e-12));
  // For acceleration the path stays on the line but eases in and out.
  p.smoothness = motif::Smoothness{0, 1, 0};
  const auto m = p.control_cost().minimum();
  const Eigen::Vector3d dir = (p.goal - p.start).normalized();
  for (Index t = 0; t < m.cols(); ++t) {
    const Eigen::Vector3d off = m.col(t) - p.start;
    EXPECT_NEAR((off - off.dot(dir) * dir).norm(), 0.0, 1e-10);
  }
  EXPECT_LT((m.col(1) - m.col(0)).norm(), (m.col(11) - m.col(10)).norm());
}

TEST(ControlCost, RejectsBadInput) {
  Eigen::Vector2d s(0, 0), g(1, 1);
  EXPECT_THROW(motif::ControlCost<2>(s, g, 0, 0.1, {}), std::invalid_argument);
  EXPECT_THROW(motif::ControlCost<2>(s, g, 5, -0.1, {}), std::invalid_argument);
  EXPECT_THROW(motif::ControlCost<2>(s, g, 5, 0.1, motif::Smoothness{0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(motif::ControlCost<2>(s, g, 5, 0.1, motif::Smoothness{-1, 1, 0}), std::invalid_argument);
  Eigen::Vector2d bad(std::nan(""), 0);
  EXPECT_THROW(motif::ControlCost<2>(bad, g, 5, 0.1, {}), std::invalid_argument);
}
