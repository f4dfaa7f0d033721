// A dense, strictly convex quadratic program (the quadruped's body trajectory, seed sec 5.3.5:
// quintic COG segments, the ZMP kept inside the support triangles):
//
//   minimise 1/2 x'Hx + g'x   subject to   A x = b,   C x <= d,        H positive definite,
//
// by the dual active-set method of Goldfarb and Idnani ("A numerically stable dual method for
// solving strictly convex quadratic programs", Math. Programming 27, 1983). It starts at the
// unconstrained minimum -H^-1 g, which is dual feasible, and adds violated constraints one at
// a time, dropping active ones whose multipliers would turn negative; the objective only
// rises. It keeps J = L^-T Q and the upper triangular R of J'N = [R; 0] (N the active
// constraints' normals) up to date with Givens rotations, so a step costs O(n^2).
//
// No suitable QP solver is packaged for Debian in C++ headers; the tests check this one
// against CGAL's exact solver and the KKT conditions.
//
// Warm start: the active set of a previous, similar problem is tried first when a violated
// constraint is chosen (any violated constraint is a valid choice in the dual method, so the
// answer is the same; only the path is shorter). A QpSolver keeps H's factor between solves
// with the same H (a receding-horizon body trajectory changes only g, b and d).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"

namespace motif {

struct QpParameters {
  int max_iterations = 0;    ///< additions and drops of constraints; 0: 10 (n + m) + 10
  double tolerance = 1e-10;  ///< a constraint is violated below -tolerance (after scaling its row to unit norm)

  void validate(std::string_view where) const {
    detail::require_at_least(where, "params.max_iterations", max_iterations, 0);
    detail::require_positive(where, "params.tolerance", tolerance);
  }
};

struct QpResult {
  /// Converged (x optimal), Infeasible (no x satisfies the constraints; x is the last dual
  /// iterate) or MaxIterations.
  Status status = Status::NotRun;
  Eigen::VectorXd x;
  double objective = 0.0;  ///< 1/2 x'Hx + g'x
  /// KKT multipliers: H x + g + A' lambda + C' mu = 0, mu >= 0, mu_i (d - C x)_i = 0.
  Eigen::VectorXd lambda, mu;
  std::vector<Index> active;  ///< the inequalities active at x (a warm start for a similar problem)
  int iterations = 0;
};

class QpSolver {
 public:
  QpSolver() = default;
  explicit QpSolver(const Eigen::MatrixXd& H) { set_hessian(H); }

  /// Factorises H (symmetric positive definite, n x n); kept for every solve until changed.
  void set_hessian(const Eigen::MatrixXd& H) {
    constexpr std::string_view where = "motif::QpSolver::set_hessian";
    if (H.rows() != H.cols() || H.rows() == 0)
      detail::fail_argument(
          where, "H",
          "must be square and non-empty, got " + detail::describe(H.rows()) + " x " + detail::describe(H.cols()));
    detail::require_finite(where, "H", H);
    const double scale = std::max(1.0, H.cwiseAbs().maxCoeff());
    if (!((H - H.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * scale))
      detail::fail_argument(where, "H", "must be symmetric");
    llt_.compute(H);
    if (llt_.info() != Eigen::Success || llt_.matrixLLT().diagonal().minCoeff() <= 1e-12 * std::sqrt(scale))
      detail::fail_argument(where, "H", "must be positive definite");
    H_ = H;
    // J0 = L^-T: J0' H J0 = I.
    J0_ = llt_.matrixU().solve(Eigen::MatrixXd::Identity(H.rows(), H.cols()));
  }

  Index size() const noexcept { return H_.rows(); }

  /// Solves the QP with the stored H. A, b (equalities) and C, d (inequalities) may have no
  /// rows; `warm` lists inequalities to try first (e.g. a previous result's `active`).
  QpResult solve(const Eigen::VectorXd& g, const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::MatrixXd& C,
                 const Eigen::VectorXd& d, const QpParameters& params = {}, const std::vector<Index>& warm = {}) {
    constexpr std::string_view where = "motif::QpSolver::solve";
    const Index n = H_.rows();
    if (n == 0) detail::fail_argument(where, "H", "has not been set (call set_hessian first)");
    params.validate(where);
    detail::require_size(where, "g", g.size(), n);
    detail::require_finite(where, "g", g);
    if (A.rows() > 0) detail::require_size(where, "A", A.cols(), n, "columns");
    detail::require_size(where, "b", b.size(), A.rows());
    if (C.rows() > 0) detail::require_size(where, "C", C.cols(), n, "columns");
    detail::require_size(where, "d", d.size(), C.rows());
    detail::require_finite(where, "A", A);
    detail::require_finite(where, "b", b);
    detail::require_finite(where, "C", C);
    detail::require_finite(where, "d", d);
    for (Index w : warm)
      if (w < 0 || w >= C.rows())
        detail::fail_argument(where, "warm",
                              "names inequality " + detail::describe(w) + " of " + detail::describe(C.rows()));
    return run(g, A, b, C, d, params, warm);
  }

 private:
  // A constraint in the method's form n'x + c >= 0 (an equality: = 0), its row scaled to unit
  // norm; `scale` maps the multiplier back, `sign` flips an equality approached from above.
  struct Row {
    Eigen::VectorXd n;
    double c = 0.0, scale = 1.0, sign = 1.0;
  };

  static void givens(double a, double b, double& cs, double& sn) noexcept {
    const double h = std::hypot(a, b);
    if (h == 0.0) {
      cs = 1.0;
      sn = 0.0;
    } else {
      cs = a / h;
      sn = b / h;
    }
  }

  QpResult run(const Eigen::VectorXd& g, const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::MatrixXd& C,
               const Eigen::VectorXd& dvec, const QpParameters& params, const std::vector<Index>& warm) {
    const Index n = H_.rows(), me = A.rows(), mi = C.rows();
    const int budget = params.max_iterations > 0 ? params.max_iterations : static_cast<int>(10 * (n + me + mi) + 10);
    const double tol = params.tolerance;
    QpResult res;
    res.lambda = Eigen::VectorXd::Zero(me);
    res.mu = Eigen::VectorXd::Zero(mi);
    J_ = J0_;
    R_.setZero(n, n);
    q_ = 0;
    active_.clear();
    u_.clear();
    // Rows: equalities -A x + b = 0, inequalities -C x + d >= 0, each of unit norm.
    rows_.resize(static_cast<std::size_t>(me + mi));
    for (Index i = 0; i < me + mi; ++i) {
      Row& r = rows_[static_cast<std::size_t>(i)];
      const bool eq = i < me;
      r.n = eq ? Eigen::VectorXd(-A.row(i).transpose()) : Eigen::VectorXd(-C.row(i - me).transpose());
      r.c = eq ? b(i) : dvec(i - me);
      const double norm = r.n.norm();
      r.sign = 1.0;
      if (norm == 0.0) {  // 0 = b or 0 <= d: holds or never does
        r.scale = 0.0;
        if ((eq && std::abs(r.c) > tol) || (!eq && r.c < -tol)) {
          res.status = Status::Infeasible;
          res.x = -llt_.solve(g);
          res.objective = objective(g, res.x);
          return res;
        }
        continue;
      }
      r.n /= norm;
      r.c /= norm;
      r.scale = 1.0 / norm;
    }
    x_ = -llt_.solve(g);
    int iterations = 0;
    const auto finish = [&](Status s) {
      res.status = s;
      res.x = x_;
      res.objective = objective(g, x_);
      for (Index k = 0; k < q_; ++k) {
        const Index i = active_[static_cast<std::size_t>(k)];
        const Row& r = rows_[static_cast<std::size_t>(i)];
        // H x + g = sum u_k n_k = sum u_k sign scale (-row): the multipliers of H x + g + A'l + C'mu = 0.
        const double m = u_[static_cast<std::size_t>(k)] * r.sign * r.scale;
        if (i < me)
          res.lambda(i) = m;
        else
          res.mu(i - me) = m, res.active.push_back(i - me);
      }
      std::sort(res.active.begin(), res.active.end());
      res.iterations = iterations;
      return res;
    };
    // The equalities first: each a full step (no inequality is active to limit it).
    for (Index i = 0; i < me; ++i) {
      Row& r = rows_[static_cast<std::size_t>(i)];
      if (r.scale == 0.0) continue;
      double s = r.n.dot(x_) + r.c;
      if (s > 0.0) r.n = -r.n, r.c = -r.c, r.sign = -1.0, s = -s;
      direction(r.n);
      const double zn = z_.dot(r.n);
      if (dependent(zn)) {  // dependent on the equalities already active
        if (std::abs(s) > std::sqrt(tol)) return finish(Status::Infeasible);
        continue;
      }
      const double t = -s / zn;
      x_ += t * z_;
      for (Index k = 0; k < q_; ++k) u_[static_cast<std::size_t>(k)] -= t * r_(k);
      add(i, t);
      ++iterations;
    }
    std::vector<char> is_active(static_cast<std::size_t>(me + mi), 0);
    for (Index k = 0; k < q_; ++k) is_active[static_cast<std::size_t>(active_[static_cast<std::size_t>(k)])] = 1;
    while (true) {
      if (iterations >= budget) return finish(Status::MaxIterations);
      // The violated inequality to add: the most violated of the warm set, else of all.
      Index p = -1;
      double worst = -tol;
      for (Index w : warm) {
        const Index i = me + w;
        if (is_active[static_cast<std::size_t>(i)] || rows_[static_cast<std::size_t>(i)].scale == 0.0) continue;
        const double s = rows_[static_cast<std::size_t>(i)].n.dot(x_) + rows_[static_cast<std::size_t>(i)].c;
        if (s < worst) worst = s, p = i;
      }
      if (p < 0)
        for (Index i = me; i < me + mi; ++i) {
          if (is_active[static_cast<std::size_t>(i)] || rows_[static_cast<std::size_t>(i)].scale == 0.0) continue;
          const double s = rows_[static_cast<std::size_t>(i)].n.dot(x_) + rows_[static_cast<std::size_t>(i)].c;
          if (s < worst) worst = s, p = i;
        }
      if (p < 0) return finish(Status::Converged);
      const Row& rp = rows_[static_cast<std::size_t>(p)];
      double s = worst, up = 0.0;
      while (true) {  // steps towards making p active
        if (++iterations > budget) return finish(Status::MaxIterations);
        direction(rp.n);
        // Partial step: the first active inequality whose multiplier reaches zero.
        double t1 = std::numeric_limits<double>::infinity();
        Index drop = -1;
        const double r_scale = q_ > 0 ? std::max(1.0, r_.cwiseAbs().maxCoeff()) : 1.0;
        for (Index k = 0; k < q_; ++k) {
          if (active_[static_cast<std::size_t>(k)] < me || r_(k) <= 1e-14 * r_scale) continue;
          const double t = u_[static_cast<std::size_t>(k)] / r_(k);
          if (t < t1) t1 = t, drop = k;
        }
        const double zn = z_.dot(rp.n);
        const double t2 = dependent(zn) ? std::numeric_limits<double>::infinity() : -s / zn;
        const double t = std::min(t1, t2);
        if (!std::isfinite(t)) return finish(Status::Infeasible);  // p cannot be satisfied with the active set
        for (Index k = 0; k < q_; ++k) u_[static_cast<std::size_t>(k)] -= t * r_(k);
        up += t;
        if (std::isfinite(t2)) {
          x_ += t * z_;
          s += t * zn;
        }
        if (t == t2) {
          add(p, up);
          is_active[static_cast<std::size_t>(p)] = 1;
          break;
        }
        is_active[static_cast<std::size_t>(active_[static_cast<std::size_t>(drop)])] = 0;
        remove(drop);
      }
    }
  }

  double objective(const Eigen::VectorXd& g, const Eigen::VectorXd& x) const { return 0.5 * x.dot(H_ * x) + g.dot(x); }

  // z'n = |J2'n|^2 against |J'n|^2 = n'H^-1 n: n lies (to 1e-10) in the span of the active
  // normals, so no primal step can change its residual.
  bool dependent(double zn) const noexcept { return zn <= 1e-20 * dv_.squaredNorm(); }

  // z = J2 J2' np (the primal step, within the active constraints' null space) and
  // r = R^-1 J1' np (the change of the active multipliers per unit step).
  void direction(const Eigen::VectorXd& np) {
    const Index n = H_.rows();
    dv_.noalias() = J_.transpose() * np;
    z_.noalias() = J_.rightCols(n - q_) * dv_.tail(n - q_);
    r_ = dv_.head(q_);
    if (q_ > 0) R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_);
  }

  // Adds constraint i with multiplier u: rotates dv_ (= J' n_i) so that its entries below q
  // vanish, then appends it as R's column q.
  void add(Index i, double u) {
    const Index n = H_.rows();
    for (Index j = n - 1; j > q_; --j) {
      double cs, sn;
      givens(dv_(j - 1), dv_(j), cs, sn);
      if (sn == 0.0) continue;
      dv_(j - 1) = std::hypot(dv_(j - 1), dv_(j));
      dv_(j) = 0.0;
      rotate_columns(j - 1, j, cs, sn);
    }
    R_.col(q_).head(q_ + 1) = dv_.head(q_ + 1);
    active_.push_back(i);
    u_.push_back(u);
    ++q_;
  }

  // Drops the active constraint at position k: R loses column k and is made triangular again.
  void remove(Index k) {
    for (Index j = k; j + 1 < q_; ++j) R_.col(j) = R_.col(j + 1);
    R_.col(q_ - 1).setZero();
    active_.erase(active_.begin() + k);
    u_.erase(u_.begin() + k);
    --q_;
    for (Index j = k; j < q_; ++j) {
      double cs, sn;
      givens(R_(j, j), R_(j + 1, j), cs, sn);
      if (sn == 0.0) continue;
      for (Index c = j; c < q_; ++c) {
        const double a = R_(j, c), bb = R_(j + 1, c);
        R_(j, c) = cs * a + sn * bb;
        R_(j + 1, c) = -sn * a + cs * bb;
      }
      R_(j + 1, j) = 0.0;
      rotate_columns(j, j + 1, cs, sn);
    }
  }

  void rotate_columns(Index a, Index b, double cs, double sn) {
    for (Index r = 0; r < J_.rows(); ++r) {
      const double ja = J_(r, a), jb = J_(r, b);
      J_(r, a) = cs * ja + sn * jb;
      J_(r, b) = -sn * ja + cs * jb;
    }
  }

  Eigen::MatrixXd H_, J0_, J_, R_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd x_, z_, dv_, r_;
  std::vector<Row> rows_;
  std::vector<Index> active_;
  std::vector<double> u_;
  Index q_ = 0;
};

/// One QP, solved from scratch (see QpSolver to keep H's factor between solves).
inline QpResult solve_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                         const Eigen::VectorXd& b, const Eigen::MatrixXd& C, const Eigen::VectorXd& d,
                         const QpParameters& params = {}) {
  QpSolver solver(H);
  return solver.solve(g, A, b, C, d, params);
}

}  // namespace motif
