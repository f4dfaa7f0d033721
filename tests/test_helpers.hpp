// Small conforming costs used across the tests (DESIGN.md: a minimal type per concept).
#pragma once

#include <Eigen/Cholesky>
#include <motif/motif.hpp>

namespace motif::test {

/// q_t = weight * ||x_t - target_t||^2 for the free waypoints: convex, with a closed-form
/// optimum together with the control cost. Also a DifferentiableCost.
template <int Dof>
struct QuadraticCost {
  Trajectory<Dof> target;  // Dof x (N + 2)
  double weight = 1.0;

  void evaluate(const Trajectory<Dof>& x, double, Eigen::Ref<Eigen::VectorXd> cost) const {
    cost(0) = 0.0;
    cost(x.cols() - 1) = 0.0;
    for (Index t = 1; t + 1 < x.cols(); ++t) cost(t) = weight * (x.col(t) - target.col(t)).squaredNorm();
  }
  double gradient(const Trajectory<Dof>& x, double, Eigen::Ref<Trajectory<Dof>> g) const {
    g.setZero();
    double total = 0.0;
    for (Index t = 1; t + 1 < x.cols(); ++t) {
      g.col(t) = 2.0 * weight * (x.col(t) - target.col(t));
      total += weight * (x.col(t) - target.col(t)).squaredNorm();
    }
    return total;
  }
};

/// The exact minimiser of sum_t weight ||theta_t - c_t||^2 + cw * J_u(theta).
template <int Dof>
Trajectory<Dof> quadratic_optimum(const Problem<Dof>& p, const QuadraticCost<Dof>& q) {
  const auto cc = p.control_cost();
  const Index n = p.waypoints;
  const Eigen::MatrixXd h = p.control_weight * cc.dense() + q.weight * Eigen::MatrixXd::Identity(n, n);
  Trajectory<Dof> x = q.target;
  for (Index d = 0; d < x.rows(); ++d) {
    const Eigen::VectorXd rhs =
        q.weight * q.target.row(d).segment(1, n).transpose() - p.control_weight * cc.linear_term().row(d).transpose();
    x.row(d).segment(1, n) = h.ldlt().solve(rhs).transpose();
  }
  x.col(0) = p.start;
  x.col(n + 1) = p.goal;
  return x;
}

template <int Dof>
Problem<Dof> line_problem(Index dims, Index n) {
  Problem<Dof> p;
  p.start = JointVector<Dof>::Zero(dims);
  p.goal = JointVector<Dof>::LinSpaced(dims, 1.0, 2.0);
  p.waypoints = n;
  p.duration = 1.0;
  p.smoothness = Smoothness{0.0, 1.0, 0.0};
  p.control_weight = 1e-3;
  return p;
}

/// A target that bends away from the straight line, so the optimum is not trivial.
template <int Dof>
QuadraticCost<Dof> bent_target(const Problem<Dof>& p) {
  QuadraticCost<Dof> q;
  q.target = p.straight_line();
  for (Index t = 0; t < q.target.cols(); ++t) {
    const double s = static_cast<double>(t) / static_cast<double>(q.target.cols() - 1);
    q.target.col(t).array() += 0.5 * std::sin(3.14159265358979 * s);
  }
  return q;
}

}  // namespace motif::test
