// Finite-difference matrices with the fixed endpoints padded in (seed eqs 3.4-3.5).
//
// A trajectory of N free waypoints theta is padded with d copies of the start before it and
// d copies of the goal after it (the robot rests at both ends). The order-d difference of
// the padded sequence has N + d rows:  A_d theta + b_d, with A_d the (N + d) x N "full
// convolution" matrix of the binomial stencil divided by dt^d, and b_d the part that comes
// from the padding. For d = 2 the columns of A_d are (1, -2, 1) / dt^2 shifted down by one
// row each, exactly the matrix of eq 3.5.
#pragma once

#include <Eigen/Core>
#include <array>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

/// Orders of differentiation that the control cost knows about.
inline constexpr int max_difference_order = 3;

/// Binomial stencil of order d (1..3): forward difference coefficients, sum to zero.
inline Eigen::VectorXd difference_stencil(int order) {
  detail::require_in_range("motif::difference_stencil", "order", order, 1, max_difference_order);
  Eigen::VectorXd s(order + 1);
  double c = 1.0;
  for (int j = 0; j <= order; ++j) {
    s(j) = ((order - j) % 2 == 0 ? 1.0 : -1.0) * c;
    c = c * (order - j) / (j + 1);
  }
  return s;
}

/// Dense A_d ((N + d) x N), divided by dt^d. For tests and documentation; the solvers use
/// the band of R directly.
inline Eigen::MatrixXd difference_matrix(int order, Index waypoints, double dt) {
  detail::require_at_least("motif::difference_matrix", "waypoints", waypoints, 1);
  detail::require_positive("motif::difference_matrix", "dt", dt);
  const Eigen::VectorXd s = difference_stencil(order) / std::pow(dt, order);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(waypoints + order, waypoints);
  // Row m is sum_j s_j p(m + j); theta_i sits at padded index i + d, so A(i + j, i) = s(d - j).
  for (Index i = 0; i < waypoints; ++i) a.col(i).segment(i, order + 1) = s.reverse();
  return a;
}

/// b_d: the padding's contribution to the order-d differences of one dimension.
inline Eigen::VectorXd difference_offset(int order, Index waypoints, double dt, double start, double goal) {
  const Eigen::VectorXd s = difference_stencil(order) / std::pow(dt, order);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(waypoints + order);
  // Row m covers padded entries m .. m + d; padded index < d is the start, >= N + d the goal.
  for (Index m = 0; m < waypoints + order; ++m)
    for (int j = 0; j <= order; ++j) {
      const Index q = m + j;
      if (q < order)
        b(m) += s(j) * start;
      else if (q >= waypoints + order)
        b(m) += s(j) * goal;
    }
  return b;
}

}  // namespace motif
