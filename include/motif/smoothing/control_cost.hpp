// The control (smoothness) cost of a trajectory, its matrix R, R^{-1} and STOMP's update
// projector M (seed sec 3.2.1, 3.2.3, 3.2.5).
//
// For every dimension, with theta the N free waypoints and x_s, x_g the fixed endpoints,
//   J_u = dt * sum_d w_d ||A_d theta + b_d||^2 = theta' R theta + 2 r' theta + const,
//   R   = dt * sum_d w_d A_d' A_d        (symmetric positive definite, half-bandwidth max d).
// This is the integral over time of the squared derivatives. The seed writes (1/2) theta' R
// theta; motif folds the 1/2 into the problem's control weight, so that the 2-D experiment's
// "0.0001 theta' R theta" (eq 3.28) is a control weight of 0.0001.
//
// Because the columns of A_d are shifted copies of one stencil, A_d' A_d is Toeplitz: R is
// built from the stencils' autocorrelations in O(N p) without forming A_d.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>  // dense inverse for dense_projector()
#include <algorithm>
#include <array>
#include <cmath>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/smoothing/banded.hpp"
#include "motif/smoothing/finite_difference.hpp"

namespace motif {

/// Weights w_d of the squared derivatives in the control cost (eq 3.4).
struct Smoothness {
  double velocity = 0.0;
  double acceleration = 1.0;  // the seed's choice: minimise squared accelerations
  double jerk = 0.0;

  double weight(int order) const noexcept { return order == 1 ? velocity : order == 2 ? acceleration : jerk; }
  /// Highest order with a non-zero weight: the half-bandwidth of R.
  int highest_order() const noexcept { return jerk != 0.0 ? 3 : acceleration != 0.0 ? 2 : velocity != 0.0 ? 1 : 0; }
};

template <int Dof>
class ControlCost {
 public:
  ControlCost() = default;

  ControlCost(const JointVector<Dof>& start, const JointVector<Dof>& goal, Index waypoints, double dt,
              const Smoothness& smoothness)
      : start_(start), goal_(goal), n_(waypoints), dt_(dt), w_(smoothness) {
    constexpr std::string_view where = "motif::ControlCost";
    detail::require_at_least(where, "waypoints", waypoints, 1);
    detail::require_positive(where, "dt", dt);
    detail::require_non_negative(where, "smoothness.velocity", smoothness.velocity);
    detail::require_non_negative(where, "smoothness.acceleration", smoothness.acceleration);
    detail::require_non_negative(where, "smoothness.jerk", smoothness.jerk);
    if (smoothness.highest_order() == 0)
      detail::fail_argument(where, "smoothness", "needs at least one positive weight");
    detail::require_size(where, "goal", goal.size(), start.size());
    detail::require_finite(where, "start", start);
    detail::require_finite(where, "goal", goal);
    p_ = smoothness.highest_order();
    for (int d = 1; d <= max_difference_order; ++d)
      term_scale_[static_cast<std::size_t>(d)] = dt_ * w_.weight(d) / std::pow(dt_, 2 * d);

    // Band of R: R(i, i - k) = dt * sum_d w_d / dt^(2d) * autocorr_d(k).
    band_.setZero(p_ + 1, n_);
    for (int d = 1; d <= max_difference_order; ++d) {
      if (w_.weight(d) == 0.0) continue;
      const Eigen::VectorXd s = difference_stencil(d);
      const double scale = dt_ * w_.weight(d) / std::pow(dt_, 2 * d);
      for (int k = 0; k <= d; ++k) {
        const double ac = s.head(d + 1 - k).dot(s.tail(d + 1 - k));
        band_.row(k).array() += scale * ac;
      }
    }
    chol_.factor(band_);

    // Linear term r = dt * sum_d w_d A_d' b_d, one row per dimension.
    linear_.setZero(start.size(), n_);
    for (int d = 1; d <= max_difference_order; ++d) {
      if (w_.weight(d) == 0.0) continue;
      // (A_d' b)_i = sum_j A(i + j, i) b(i + j) with A(i + j, i) = s(d - j).
      const Eigen::VectorXd s = difference_stencil(d).reverse() / std::pow(dt_, d);
      for (Index dim = 0; dim < start.size(); ++dim) {
        const Eigen::VectorXd b = difference_offset(d, n_, dt_, start(dim), goal(dim));
        for (Index i = 0; i < n_; ++i) linear_(dim, i) += dt_ * w_.weight(d) * s.dot(b.segment(i, d + 1));
      }
    }

    // diag(R^{-1}) and ||R^{-1}||_F^2, one column of R^{-1} at a time: O(N^2 p), setup only.
    inverse_diagonal_.resize(n_);
    inverse_frobenius_sq_ = 0.0;
    Eigen::RowVectorXd e(n_);
    for (Index i = 0; i < n_; ++i) {
      e.setZero();
      e(i) = 1.0;
      chol_.solve_in_place(e);
      inverse_diagonal_(i) = e(i);
      inverse_frobenius_sq_ += e.squaredNorm();
    }
    projector_scale_ = (1.0 / (static_cast<double>(n_) * inverse_diagonal_.array())).matrix();
  }

  Index dimensions() const noexcept { return start_.size(); }
  Index waypoints() const noexcept { return n_; }
  double dt() const noexcept { return dt_; }
  int bandwidth() const noexcept { return p_; }
  const JointVector<Dof>& start() const noexcept { return start_; }
  const JointVector<Dof>& goal() const noexcept { return goal_; }
  const BandedCholesky& cholesky() const noexcept { return chol_; }
  /// band(k, i) = R(i, i - k).
  const Eigen::MatrixXd& band() const noexcept { return band_; }
  const Eigen::VectorXd& inverse_diagonal() const noexcept { return inverse_diagonal_; }
  double inverse_frobenius_squared() const noexcept { return inverse_frobenius_sq_; }
  /// Column scale of M = R^{-1} diag(1 / (N R^{-1}_ii)) (p. 18): max entry of each column 1/N.
  const Eigen::VectorXd& projector_scale() const noexcept { return projector_scale_; }
  /// r: the linear term (Dof x N).
  const Eigen::Matrix<double, Dof, Eigen::Dynamic>& linear_term() const noexcept { return linear_; }

  /// R as a dense matrix (tests, documentation).
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n_, n_);
    for (Index i = 0; i < n_; ++i)
      for (Index k = 0; k <= std::min<Index>(p_, i); ++k) r(i, i - k) = r(i - k, i) = band_(k, i);
    return r;
  }
  /// M as a dense matrix (tests, documentation).
  Eigen::MatrixXd dense_projector() const {
    Eigen::MatrixXd m = dense().inverse();
    return m * projector_scale_.asDiagonal();
  }

  /// J_u of a full trajectory (N + 2 columns, endpoints included), summed over dimensions.
  /// Uses the trajectory's own endpoint columns.
  template <class Derived>
  double value(const Eigen::MatrixBase<Derived>& x) const noexcept {
    double total = 0.0;
    for_each_term(x, [&](Index, double c) { total += c; });
    return total;
  }

  /// J_u split over the columns of x: each squared difference is credited to the column at
  /// the centre of its stencil (for velocities, the column it arrives at), so that STOMP can
  /// charge every waypoint its own share. Adds into `out` (N + 2 entries); sums to value(x).
  template <class Derived, class Out>
  void add_per_column(const Eigen::MatrixBase<Derived>& x, double weight, Out&& out) const noexcept {
    for_each_term(x, [&](Index column, double c) { out(column) += weight * c; });
  }

  /// grad = d J_u / d theta = 2 (theta R + r), for the free waypoints of x (Dof x N out).
  template <class Derived, class Out>
  void gradient(const Eigen::MatrixBase<Derived>& x, Eigen::MatrixBase<Out>& grad) const noexcept {
    multiply(x.middleCols(1, n_), grad);
    for (Index i = 0; i < n_; ++i) grad.col(i) = 2.0 * (grad.col(i) + linear_.col(i));
  }

  /// The trajectory of least control cost between the endpoints: theta = -R^{-1} r. For a
  /// velocity cost it is the evenly timed straight line; for higher orders the same line with
  /// smooth start and stop.
  Trajectory<Dof> minimum() const {
    Trajectory<Dof> x(start_.size(), n_ + 2);
    x.col(0) = start_;
    x.col(n_ + 1) = goal_;
    Eigen::Matrix<double, Dof, Eigen::Dynamic> theta = -linear_;
    chol_.solve_in_place(theta);
    x.middleCols(1, n_) = theta;
    return x;
  }

  /// X <- M X on columns: the smoothing projection of a per-timestep update (Dof x N).
  template <class Derived>
  void project_in_place(Eigen::MatrixBase<Derived>& x) const noexcept {
    for (Index i = 0; i < n_; ++i) x.col(i) *= projector_scale_(i);
    chol_.solve_in_place(x);
  }

  /// out = M^{-1} in = diag(N R^{-1}_ii) R in on columns (Dof x N each, distinct objects):
  /// the noise that M maps onto a given displacement of the free waypoints.
  template <class In, class Out>
  void unproject(const Eigen::MatrixBase<In>& in, Eigen::MatrixBase<Out>& out) const noexcept {
    multiply(in, out);
    for (Index i = 0; i < n_; ++i) out.col(i) /= projector_scale_(i);
  }

 private:
  // out = in R on columns (Dof x N each, distinct objects), from the band.
  template <class In, class Out>
  void multiply(const Eigen::MatrixBase<In>& in, Eigen::MatrixBase<Out>& out) const noexcept {
    for (Index i = 0; i < n_; ++i) {
      out.col(i) = band_(0, i) * in.col(i);
      for (Index k = 1; k <= p_; ++k) {
        if (i - k >= 0) out.col(i) += band_(k, i) * in.col(i - k);
        if (i + k < n_) out.col(i) += band_(k, i + k) * in.col(i + k);
      }
    }
  }

  static std::array<double, max_difference_order + 1> binomial(int d) noexcept {
    std::array<double, max_difference_order + 1> s{};
    double c = 1.0;
    for (int j = 0; j <= d; ++j) {
      s[j] = ((d - j) % 2 == 0 ? 1.0 : -1.0) * c;
      c = c * (d - j) / (j + 1);
    }
    return s;
  }
  // Calls f(column, dt w_d |difference_m|^2) for every order d and row m. Rows that touch
  // only real columns are vector expressions over the dimensions; the few rows at each end
  // that read the repeated endpoints go through padded_column.
  template <class Derived, class F>
  void for_each_term(const Eigen::MatrixBase<Derived>& x, F&& f) const noexcept {
    for (int d = 1; d <= max_difference_order; ++d) {
      if (w_.weight(d) == 0.0) continue;
      const double scale = term_scale_[static_cast<std::size_t>(d)];
      const Index centre = 1 - d / 2;  // row m is credited to column m + centre
      for (Index m = 0; m < n_ + d; ++m) {
        const Index a = m - d + 1;  // first column of the row when nothing is clamped
        double sq = 0.0;
        if (a >= 0 && m + 1 <= n_ + 1) {
          switch (d) {
            case 1:
              sq = (x.col(a + 1) - x.col(a)).squaredNorm();
              break;
            case 2:
              sq = (x.col(a) - 2.0 * x.col(a + 1) + x.col(a + 2)).squaredNorm();
              break;
            default:
              sq = (x.col(a + 3) - 3.0 * x.col(a + 2) + 3.0 * x.col(a + 1) - x.col(a)).squaredNorm();
          }
        } else {
          const auto stencil = binomial(d);
          for (Index dim = 0; dim < x.rows(); ++dim) {
            double v = 0.0;
            for (int j = 0; j <= d; ++j) v += stencil[static_cast<std::size_t>(j)] * x(dim, padded_column(m + j, d));
            sq += v * v;
          }
        }
        f(std::clamp<Index>(m + centre, 0, n_ + 1), scale * sq);
      }
    }
  }

  Index padded_column(Index q, int d) const noexcept {
    if (q < d) return 0;
    if (q >= n_ + d) return n_ + 1;
    return q - d + 1;
  }

  JointVector<Dof> start_, goal_;
  Index n_ = 0;
  double dt_ = 0.0;
  Smoothness w_;
  int p_ = 0;
  std::array<double, max_difference_order + 1> term_scale_{};  // dt w_d / dt^(2d)
  Eigen::MatrixXd band_;
  BandedCholesky chol_;
  Eigen::Matrix<double, Dof, Eigen::Dynamic> linear_;
  Eigen::VectorXd inverse_diagonal_, projector_scale_;
  double inverse_frobenius_sq_ = 0.0;
};

}  // namespace motif
