// Banded Cholesky factorisation R = L L' of a symmetric positive definite band matrix, and
// the triangular solves that STOMP's sampler and projector need. Cost O(N p^2) to factor
// and O(N p) per right-hand side, for half-bandwidth p.
//
// The solves act on the *columns* of a (rows x N) matrix: every row is one right-hand side
// (one trajectory dimension), so each step of the recurrence is a vector operation across
// dimensions.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

class BandedCholesky {
 public:
  BandedCholesky() = default;

  /// band(k, i) = R(i, i - k) for k = 0..p (entries with i - k < 0 are ignored).
  explicit BandedCholesky(const Eigen::MatrixXd& band) { factor(band); }

  void factor(const Eigen::MatrixXd& band) {
    if (!try_factor(band)) detail::fail_argument("motif::BandedCholesky", "band", "is not positive definite");
  }

  /// As factor, but returns false (and leaves the factor unusable) where the matrix is not
  /// positive definite: the test itself, for callers to whom that is an outcome, not an error.
  bool try_factor(const Eigen::MatrixXd& band) {
    const Index p = band.rows() - 1;
    const Index n = band.cols();
    if (p < 0 || n < 1) detail::fail_argument("motif::BandedCholesky", "band", "is empty");
    l_.setZero(p + 1, n);
    inv_diag_.resize(n);
    for (Index i = 0; i < n; ++i) {
      for (Index k = std::min(p, i); k >= 1; --k) {  // L(i, j), j = i - k
        const Index j = i - k;
        double s = band(k, i);
        for (Index m = std::max<Index>(0, i - p); m < j; ++m) s -= at(i, m) * at(j, m);
        l_(k, i) = s * inv_diag_(j);
      }
      double d = band(0, i);
      for (Index m = std::max<Index>(0, i - p); m < i; ++m) d -= at(i, m) * at(i, m);
      if (!(d > 0.0)) {
        l_.resize(0, 0);
        return false;
      }
      l_(0, i) = std::sqrt(d);
      inv_diag_(i) = 1.0 / l_(0, i);
    }
    // Off-diagonal entries divided by the diagonal of their row (lower solve) or column
    // (upper solve): each step of a solve is then one multiply-subtract per band entry after
    // a scaling that does not wait on the previous step.
    lower_scaled_.setZero(p + 1, n);
    upper_scaled_.setZero(p + 1, n);
    for (Index i = 0; i < n; ++i)
      for (Index k = 1; k <= p; ++k) {
        if (i - k >= 0) lower_scaled_(k, i) = l_(k, i) * inv_diag_(i);
        if (i + k < n) upper_scaled_(k, i) = l_(k, i + k) * inv_diag_(i);
      }
    return true;
  }

  /// log det R = 2 sum log L(i, i).
  double log_determinant() const noexcept { return 2.0 * l_.row(0).array().log().sum(); }

  /// The band of R^{-1}: z(k, i) = R^{-1}(i, i - k), k = 0..p, without forming the dense inverse
  /// (Takahashi's recurrence on Z L = L^{-T}, from the last column back: O(N p^2)). The entries
  /// of an inverse inside the band are what a trace tr(R^{-1} B) with a band matrix B needs.
  Eigen::MatrixXd inverse_band() const {
    const Index p = bandwidth(), n = size();
    Eigen::MatrixXd z = Eigen::MatrixXd::Zero(p + 1, n);
    auto zat = [&](Index i, Index j) { return i >= j ? z(i - j, i) : z(j - i, j); };
    for (Index j = n - 1; j >= 0; --j) {
      const Index last = std::min(n - 1, j + p);
      for (Index i = last; i >= j; --i) {  // Z(i, j), i > j first: Z(j, j) needs them
        double s = i == j ? inv_diag_(j) : 0.0;
        for (Index k = j + 1; k <= last; ++k) s -= zat(i, k) * at(k, j);
        z(i - j, i) = s * inv_diag_(j);
      }
    }
    return z;
  }

  Index size() const noexcept { return l_.cols(); }
  Index bandwidth() const noexcept { return l_.rows() - 1; }

  /// L(i, j) for i - p <= j <= i.
  double at(Index i, Index j) const noexcept { return l_(i - j, i); }

  /// X <- L^{-1} X, on columns (each row of X is a right-hand side).
  template <class Derived>
  void solve_lower_in_place(Eigen::MatrixBase<Derived>& x) const noexcept {
    if (try_solve_carried<false>(x)) return;
    const Index p = bandwidth();
    for (Index i = 0; i < size(); ++i) {
      x.col(i) *= inv_diag_(i);
      for (Index k = 1; k <= std::min(p, i); ++k) x.col(i) -= lower_scaled_(k, i) * x.col(i - k);
    }
  }

  /// X <- L^{-T} X, on columns.
  template <class Derived>
  void solve_upper_in_place(Eigen::MatrixBase<Derived>& x) const noexcept {
    if (try_solve_carried<true>(x)) return;
    const Index p = bandwidth();
    const Index n = size();
    for (Index i = n - 1; i >= 0; --i) {
      x.col(i) *= inv_diag_(i);
      for (Index k = std::min(p, n - 1 - i); k >= 1; --k) x.col(i) -= upper_scaled_(k, i) * x.col(i + k);
    }
  }

  /// X <- R^{-1} X, on columns.
  template <class Derived>
  void solve_in_place(Eigen::MatrixBase<Derived>& x) const noexcept {
    solve_lower_in_place(x);
    solve_upper_in_place(x);
  }

 private:
  // The register-carried solves below where they apply: a compile-time row count up to 16,
  // or a run-time one from 1 to 8 (Eigen::Dynamic Dof, e.g. a URDF robot), and bandwidth
  // 1-3. False where the general loop must run.
  template <bool Upper, class Derived>
  bool try_solve_carried(Eigen::MatrixBase<Derived>& x) const noexcept {
    constexpr int rows = Derived::RowsAtCompileTime;
    if constexpr (rows == Eigen::Dynamic) {
      return try_rows<Upper>(x, std::integer_sequence<int, 1, 2, 3, 4, 5, 6, 7, 8>{});
    } else if constexpr (rows <= 16) {
      return try_bandwidths<rows, Upper>(x);
    } else {
      return false;
    }
  }

  template <bool Upper, class Derived, int... Rows>
  bool try_rows(Eigen::MatrixBase<Derived>& x, std::integer_sequence<int, Rows...>) const noexcept {
    bool done = false;
    ((done = done || (x.rows() == Rows && try_bandwidths<Rows, Upper>(x))), ...);
    return done;
  }

  template <int Rows, bool Upper, class Derived>
  bool try_bandwidths(Eigen::MatrixBase<Derived>& x) const noexcept {
    const Index p = bandwidth();
    if (p == 1) solve_carried<1, Rows, Upper>(x);
    if (p == 2) solve_carried<2, Rows, Upper>(x);
    if (p == 3) solve_carried<3, Rows, Upper>(x);
    return p >= 1 && p <= 3;
  }

  // The solves with the last P solved columns carried in registers: each step then waits on
  // a multiply and a subtract, not on a store and a reload of the column it just wrote
  // (2.5x on 7 x 100, docs/performance.md). Every entry is computed by the same operations
  // in the same order as the general loop above, so the bits are the same (tested); the
  // first steps subtract 0 * 0 for the columns before the first, which changes no value.
  // Plain arrays with compile-time bounds (Rows = x.rows()), not Eigen vectors: the
  // compiler then keeps them in registers in every translation unit (an out-of-line copy of
  // a 7-vector was measured).
  template <int P, int Rows, bool Upper, class Derived>
  void solve_carried(Eigen::MatrixBase<Derived>& x) const noexcept {
    const Index n = size();
    const double* scaled = (Upper ? upper_scaled_ : lower_scaled_).data();  // (p + 1) x n
    const Index stride = bandwidth() + 1;
    double last[P][Rows] = {};  // last[k - 1]: the column solved k steps ago
    for (Index step = 0; step < n; ++step) {
      const Index i = Upper ? n - 1 - step : step;
      const double* band = scaled + i * stride;  // band[k]: the entry that multiplies last[k - 1]
      double c[Rows];
      for (int r = 0; r < Rows; ++r) c[r] = x(r, i) * inv_diag_(i);
      for (int j = 1; j <= P; ++j) {
        const int k = Upper ? P + 1 - j : j;  // upper: farthest first, lower: nearest first
        const double a = step >= k ? band[k] : 0.0;
        for (int r = 0; r < Rows; ++r) c[r] -= a * last[k - 1][r];
      }
      for (int k = P - 1; k > 0; --k)
        for (int r = 0; r < Rows; ++r) last[k][r] = last[k - 1][r];
      for (int r = 0; r < Rows; ++r) last[0][r] = c[r], x(r, i) = c[r];
    }
  }

  Eigen::MatrixXd l_;                            // l_(k, i) = L(i, i - k)
  Eigen::VectorXd inv_diag_;                     // 1 / L(i, i)
  Eigen::MatrixXd lower_scaled_, upper_scaled_;  // L(i, i-k) / L(i, i) and L(i+k, i) / L(i, i)
};

}  // namespace motif
