// L1-regularised logistic regression for many examples and many, mostly inactive, columns:
//
//   minimise F(x) = sum_{i in rows} log(1 + exp(-(A x)_i)) + sum_j c_j |x_j|,
//
// each row of A one example with its label folded in (y_i a_i). Proximal Newton steps (Lee,
// Sun & Saunders 2014, "Proximal Newton-type methods for minimizing composite functions"),
// each step's L1-regularised quadratic model solved by coordinate descent as in newGLMNET
// (Yuan, Ho & Lin 2012), then refined exactly by a feature-sign search; the steps run on a
// working set of columns, grown by the columns that violate optimality most and pruned of
// the zero ones, and the whole of A is read once per round to check every column's
// optimality. Where OWL-QN (owlqn.hpp) needs hundreds of passes over A on strongly
// correlated columns, this needs a dozen passes and a few dozen Hessians of the working
// set (rows x |S|^2 / 2 multiply-adds each, formed in single precision: the Hessian only
// steers the step, while the gradient, the line search and so the minimum stay in double).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/optim/owlqn.hpp"

namespace motif {

/// The examples of an L1-regularised logistic regression as the solver reads them: rows()
/// examples (each with its label folded in) of cols() columns; transpose_product(s, g) sets
/// g = A' s for s of rows() entries (one pass over A: the optimality check of every column);
/// gather(columns, p) writes A's listed columns into the rows() x columns.size() block p
/// (the working set). A model need not store A: the foothold ranking's rows are differences
/// of candidates it never forms.
template <class A>
concept LogisticRows = requires(const A& a, const Eigen::VectorXd& s, Eigen::VectorXd& g,
                                const std::vector<Index>& columns, Eigen::MatrixXd& p) {
  { a.rows() } -> std::convertible_to<Index>;
  { a.cols() } -> std::convertible_to<Index>;
  a.transpose_product(s, g);
  a.gather(columns, Eigen::Ref<Eigen::MatrixXd>(p));
};

struct L1LogisticParameters {
  int max_iterations = 200;  ///< Newton steps, over all rounds
  /// Converged when no column's minimum-norm subgradient of F exceeds
  /// tolerance * max(1, max_j c_j) in magnitude.
  double tolerance = 1e-7;
  int working_set_growth = 40;  ///< columns added per round at most
  int coordinate_cycles = 20;   ///< per Newton step, over the working set, before the exact refinement
  int max_line_search = 40;
  double sufficient_decrease = 1e-2;  ///< Armijo constant on the model's predicted decrease (newGLMNET's)

  void validate(std::string_view where) const {
    detail::require_at_least(where, "params.max_iterations", max_iterations, 1);
    detail::require_positive(where, "params.tolerance", tolerance);
    detail::require_at_least(where, "params.working_set_growth", working_set_growth, 1);
    detail::require_at_least(where, "params.coordinate_cycles", coordinate_cycles, 0);
    detail::require_at_least(where, "params.max_line_search", max_line_search, 1);
    detail::require_in_range(where, "params.sufficient_decrease", sufficient_decrease, 1e-12, 0.5);
  }
};

struct L1LogisticResult {
  Eigen::VectorXd x;
  double value = 0.0;  ///< F(x), the L1 term included
  int iterations = 0;  ///< Newton steps taken
  int rounds = 0;      ///< working sets solved
  Index working_set = 0;
  double largest_subgradient = 0.0;  ///< max_j |minimum-norm subgradient_j| at x
  /// Converged (the subgradient tolerance met, or a predicted decrease below F's rounding),
  /// MaxIterations, LineSearchFailed (no step along a Newton direction decreased F), or
  /// NonFinite (F or its gradient not finite: a model's entries are its own to check).
  Status status = Status::NotRun;
};

namespace detail {

// log(1 + exp(-m)) without overflow, and s = 1 / (1 + exp(m)), minus its derivative.
inline double log1p_exp_minus(double m) noexcept {
  return std::max(-m, 0.0) + std::log1p(std::exp(-std::abs(m)));
}
inline double logistic_of_minus(double m) noexcept {
  return m >= 0.0 ? std::exp(-m) / (1.0 + std::exp(-m)) : 1.0 / (1.0 + std::exp(m));
}

inline double logistic_loss(const Eigen::VectorXd& margins) {
  double loss = 0.0;
  for (Index i = 0; i < margins.size(); ++i) loss += log1p_exp_minus(margins(i));
  return loss;
}

// The minimiser of a/2 z^2 - r z + c |z| (a > 0): soft thresholding.
inline double soft_threshold(double r, double c, double a) noexcept {
  return r > c ? (r - c) / a : (r < -c ? (r + c) / a : 0.0);
}

struct L1ModelScratch {
  std::vector<Index> active;
  Eigen::MatrixXd h;
  Eigen::VectorXd rhs, solved, z, gz;
};

// Refines a point of the model by exact solves on its non-zero set (the feature-sign search
// of Lee, Battle, Raina & Ng 2007): with the signs fixed the model is a quadratic whose
// minimiser is one linear solve; move towards it, stopping where a coordinate reaches zero
// (it leaves the set), and once the signs hold, let the zero coordinate that violates
// optimality most enter by one coordinate step. Every move decreases the model, so the
// result is never worse than the start. Returns whether the model's optimality holds.
inline bool refine_l1_model(const Eigen::MatrixXd& h, const Eigen::VectorXd& g, const Eigen::VectorXd& x,
                            const Eigen::VectorXd& c, Eigen::VectorXd& d, Eigen::VectorXd& hd, L1ModelScratch& s) {
  const Index n = x.size();
  s.z = x + d;
  for (Index round = 0; round < 4 * n + 4; ++round) {
    s.active.clear();
    for (Index j = 0; j < n; ++j)
      if (s.z(j) != 0.0) s.active.push_back(j);
    const Index m = static_cast<Index>(s.active.size());
    bool crossed = false;
    if (m > 0) {
      // Stationarity with the signs fixed: H_AA z_A = (H x)_A - g_A - c_A sign(z_A).
      s.h.resize(m, m);
      s.rhs.resize(m);
      for (Index a = 0; a < m; ++a) {
        const Index j = s.active[static_cast<std::size_t>(a)];
        s.rhs(a) = h.row(j).dot(x) - g(j) - c(j) * (s.z(j) > 0.0 ? 1.0 : -1.0);
        for (Index b = 0; b < m; ++b) s.h(a, b) = h(j, s.active[static_cast<std::size_t>(b)]);
      }
      const Eigen::LLT<Eigen::MatrixXd> llt(s.h);
      if (llt.info() != Eigen::Success) break;
      s.solved = llt.solve(s.rhs);
      double t = 1.0;
      Index leaving = -1;
      for (Index a = 0; a < m; ++a) {
        const double from = s.z(s.active[static_cast<std::size_t>(a)]), to = s.solved(a);
        if (from * to <= 0.0 && from / (from - to) < t) t = from / (from - to), leaving = a;
      }
      for (Index a = 0; a < m; ++a) {
        const Index j = s.active[static_cast<std::size_t>(a)];
        s.z(j) = a == leaving ? 0.0 : s.z(j) + t * (s.solved(a) - s.z(j));
      }
      crossed = leaving >= 0;
    }
    if (crossed) continue;
    s.gz.noalias() = h * (s.z - x);
    s.gz += g;
    Index entering = -1;
    double worst = 0.0;
    for (Index j = 0; j < n; ++j) {
      const double excess = std::abs(s.gz(j)) - c(j) * (1.0 + 1e-9) - 1e-12 * std::abs(g(j));
      if (s.z(j) == 0.0 && excess > worst) worst = excess, entering = j;
    }
    if (entering < 0) {
      d = s.z - x;
      hd.noalias() = h * d;
      return true;
    }
    const double hjj = h(entering, entering);
    s.z(entering) = soft_threshold(-s.gz(entering), c(entering), hjj);
  }
  d = s.z - x;
  hd.noalias() = h * d;
  return false;
}

// min_d g'd + d'Hd / 2 + c . |x + d| (H positive definite): a few cycles of coordinate
// descent, which find most of the non-zero set, then the exact refinement: cycling alone
// converges slowly where columns are strongly correlated.
inline void solve_l1_model(const Eigen::MatrixXd& h, const Eigen::VectorXd& g, const Eigen::VectorXd& x,
                           const Eigen::VectorXd& c, int cycles, Eigen::VectorXd& d, Eigen::VectorXd& hd,
                           L1ModelScratch& scratch) {
  const Index n = x.size();
  d.setZero(n);
  hd.setZero(n);
  const double scale = 1.0 + x.cwiseAbs().maxCoeff();
  for (int cycle = 1; cycle <= cycles; ++cycle) {
    double moved = 0.0;
    for (Index j = 0; j < n; ++j) {
      const double hjj = h(j, j), z = x(j) + d(j);
      const double step = soft_threshold(hjj * z - (g(j) + hd(j)), c(j), hjj) - z;
      if (step == 0.0) continue;
      d(j) += step;
      hd.noalias() += step * h.col(j);
      moved = std::max(moved, std::abs(step));
    }
    if (moved <= 1e-13 * scale) break;
  }
  refine_l1_model(h, g, x, c, d, hd, scratch);
}

// Scratch of the Newton steps on one working set (p: its gathered columns).
struct L1NewtonScratch {
  Eigen::VectorXd margins, trial, pd, s, root_h, g, pg, d, hd;
  Eigen::MatrixXf scaled, hf;  // scaled: rows x capacity (fresh pages are dear: grown, not reallocated)
  Eigen::MatrixXd h;
  L1ModelScratch model;
};

// Newton steps on min sum_i log(1 + exp(-(P x)_i)) + c . |x| from x until the subgradient is
// at most `stop`, at most `budget` steps. Returns the status; `steps` counts them, and
// `at_floor` says whether it stopped at the floating-point floor instead (below).
inline Status newton_l1_logistic(const Eigen::Ref<const Eigen::MatrixXd>& p, Eigen::VectorXd& x,
                                 const Eigen::VectorXd& c, double stop, int budget, const L1LogisticParameters& params,
                                 L1NewtonScratch& w, int& steps, bool& at_floor) {
  at_floor = false;
  const Index rows = p.rows(), n = p.cols();
  w.margins.noalias() = p * x;
  double value = logistic_loss(w.margins) + l1_norm(x, c);
  w.s.resize(rows);
  w.root_h.resize(rows);
  w.g.resize(n);
  w.pg.resize(n);
  for (steps = 0;; ++steps) {
    for (Index i = 0; i < rows; ++i) {
      w.s(i) = logistic_of_minus(w.margins(i));
      w.root_h(i) = std::sqrt(w.s(i) * (1.0 - w.s(i)));
    }
    w.g.noalias() = -(p.transpose() * w.s);
    pseudo_gradient(x, w.g, c, nullptr, w.pg);
    if (w.pg.cwiseAbs().maxCoeff() <= stop) return Status::Converged;
    if (steps == budget) return Status::MaxIterations;
    // The Hessian P' diag(s (1 - s)) P, in single precision; a ridge of its rounding (1e-7 of
    // the largest diagonal entry) keeps it definite where columns are nearly dependent.
    if (w.scaled.rows() != rows || w.scaled.cols() < n) w.scaled.resize(rows, std::max(n, w.scaled.cols() * 3 / 2));
    auto scaled = w.scaled.leftCols(n);
    scaled = (w.root_h.asDiagonal() * p).cast<float>();
    w.hf.setZero(n, n);
    w.hf.selfadjointView<Eigen::Lower>().rankUpdate(scaled.transpose());
    w.hf.triangularView<Eigen::StrictlyUpper>() = w.hf.transpose();
    w.h = w.hf.cast<double>();
    w.h.diagonal().array() += 1e-7 * std::max(w.h.diagonal().maxCoeff(), 1.0);
    solve_l1_model(w.h, w.g, x, c, params.coordinate_cycles, w.d, w.hd, w.model);
    // A predicted decrease below F's rounding cannot be measured by a line search: the
    // point is optimal to what floating point can tell.
    const double l1_now = l1_norm(x, c);
    const double predicted = w.g.dot(w.d) + l1_norm(x + w.d, c) - l1_now;
    if (!(predicted < -1e-13 * std::max(1.0, std::abs(value)))) {
      at_floor = true;
      return Status::Converged;
    }
    w.pd.noalias() = p * w.d;
    double t = 1.0;
    for (int k = 0;; ++k, t *= 0.5) {
      if (k == params.max_line_search) return Status::LineSearchFailed;
      w.trial = w.margins + t * w.pd;
      const double trial_value = logistic_loss(w.trial) + l1_norm(x + t * w.d, c);
      if (trial_value <= value + params.sufficient_decrease * t * predicted) {
        value = trial_value;
        break;
      }
    }
    x += t * w.d;
    w.margins.swap(w.trial);
  }
}

// The dense model of LogisticRows: the listed rows of a matrix.
struct DenseLogisticRows {
  const Eigen::MatrixXd* a;
  const std::vector<Index>* list;
  mutable Eigen::VectorXd scattered;

  Index rows() const { return static_cast<Index>(list->size()); }
  Index cols() const { return a->cols(); }
  void transpose_product(const Eigen::VectorXd& s, Eigen::VectorXd& g) const {
    scattered.setZero(a->rows());
    for (std::size_t i = 0; i < list->size(); ++i) scattered((*list)[i]) = s(static_cast<Index>(i));
    g.noalias() = a->transpose() * scattered;
  }
  void gather(const std::vector<Index>& columns, Eigen::Ref<Eigen::MatrixXd> p) const {
    for (std::size_t q = 0; q < columns.size(); ++q)
      for (std::size_t i = 0; i < list->size(); ++i)
        p(static_cast<Index>(i), static_cast<Index>(q)) = (*a)((*list)[i], columns[q]);
  }
};

inline void check_l1_logistic(std::string_view where, Index rows, Index cols, const Eigen::VectorXd& x0,
                              const Eigen::VectorXd& c, const L1LogisticParameters& params) {
  params.validate(where);
  if (rows < 1 || cols < 1) fail_argument(where, "a", "is empty");
  require_size(where, "x0", x0.size(), cols);
  require_finite(where, "x0", x0);
  require_size(where, "c", c.size(), cols);
  require_finite(where, "c", c);
  if ((c.array() < 0.0).any()) fail_argument(where, "c", "must be non-negative");
}

}  // namespace detail

/// Minimises sum_i log(1 + exp(-(A x)_i)) + sum_j c_j |x_j| from x0 (c >= 0 per column) for
/// the examples of any LogisticRows model. Bad input (no rows, wrong sizes, NaN, negative c)
/// throws std::invalid_argument; the model's own entries are its own to check.
template <LogisticRows Rows>
L1LogisticResult minimize_l1_logistic(const Rows& a, const Eigen::VectorXd& x0, const Eigen::VectorXd& c,
                                      const L1LogisticParameters& params = {}) {
  constexpr std::string_view where = "motif::minimize_l1_logistic";
  const Index n = a.cols(), m = a.rows();
  detail::check_l1_logistic(where, m, n, x0, c, params);
  const double stop = params.tolerance * std::max(1.0, c.maxCoeff());

  L1LogisticResult r;
  r.x = x0;
  std::vector<Index> set;  // the working set: x0's support to start with
  for (Index j = 0; j < n; ++j)
    if (x0(j) != 0.0) set.push_back(j);
  // The working set's columns, in a block that grows but is not reallocated every round.
  Eigen::MatrixXd store;
  Eigen::VectorXd xs, cs, margins = Eigen::VectorXd::Zero(m), s(m), g(n), pg(n);
  detail::L1NewtonScratch scratch;
  const auto gather = [&] {
    const Index k = static_cast<Index>(set.size());
    if (store.cols() < k) store.resize(m, std::max(k, store.cols() * 3 / 2));
    a.gather(set, store.leftCols(k));
    xs.resize(k);
    cs.resize(k);
    for (Index q = 0; q < k; ++q)
      xs(q) = r.x(set[static_cast<std::size_t>(q)]), cs(q) = c(set[static_cast<std::size_t>(q)]);
  };
  gather();
  if (!set.empty()) margins.noalias() = store.leftCols(static_cast<Index>(set.size())) * xs;
  std::vector<std::pair<double, Index>> violators;
  bool last_at_floor = false, line_search_failed = false;
  for (;;) {
    // Every column's optimality from one pass over A.
    for (Index i = 0; i < m; ++i) s(i) = detail::logistic_of_minus(margins(i));
    a.transpose_product(s, g);
    g = -g;
    detail::pseudo_gradient(r.x, g, c, nullptr, pg);
    r.largest_subgradient = pg.cwiseAbs().maxCoeff();
    r.value = detail::logistic_loss(margins) + detail::l1_norm(r.x, c);
    if (!std::isfinite(r.value) || !std::isfinite(r.largest_subgradient)) {
      r.status = Status::NonFinite;
      break;
    }
    if (r.largest_subgradient <= stop) {
      r.status = Status::Converged;
      break;
    }
    if (line_search_failed) {
      r.status = Status::LineSearchFailed;
      break;
    }
    // The next working set: its non-zero columns and those whose subgradient is not zero,
    // then the largest violators among the others.
    std::vector<char> in(static_cast<std::size_t>(n), 0);
    std::vector<Index> next;
    for (Index j : set)
      if (r.x(j) != 0.0 || pg(j) != 0.0) next.push_back(j), in[static_cast<std::size_t>(j)] = 1;
    violators.clear();
    for (Index j = 0; j < n; ++j)
      if (!in[static_cast<std::size_t>(j)] && std::abs(pg(j)) > stop) violators.emplace_back(std::abs(pg(j)), j);
    const std::size_t added = std::min(violators.size(), static_cast<std::size_t>(params.working_set_growth));
    std::partial_sort(
        violators.begin(), violators.begin() + static_cast<std::ptrdiff_t>(added), violators.end(),
        [](const auto& u, const auto& v) { return u.first > v.first || (u.first == v.first && u.second < v.second); });
    // The last round could not decrease F further and no column outside asks to enter: the
    // point is optimal to what floating point can tell.
    if (last_at_floor && violators.empty()) {
      r.status = Status::Converged;
      break;
    }
    if (r.iterations >= params.max_iterations) {
      r.status = Status::MaxIterations;
      break;
    }
    for (std::size_t k = 0; k < added; ++k) next.push_back(violators[k].second);
    std::sort(next.begin(), next.end());
    set = std::move(next);
    // While violators wait outside, the round need not be solved finer than a tenth of them.
    double round_stop = stop;
    if (added < violators.size()) {
      double waiting = 0.0;
      for (std::size_t k = added; k < violators.size(); ++k) waiting = std::max(waiting, violators[k].first);
      round_stop = std::max(stop, 0.1 * waiting);
    }
    gather();
    int steps = 0;
    bool at_floor = false;
    const Status st =
        detail::newton_l1_logistic(store.leftCols(static_cast<Index>(set.size())), xs, cs, round_stop,
                                   params.max_iterations - r.iterations, params, scratch, steps, at_floor);
    r.iterations += steps;
    ++r.rounds;
    for (Index q = 0; q < static_cast<Index>(set.size()); ++q) r.x(set[static_cast<std::size_t>(q)]) = xs(q);
    margins.swap(scratch.margins);
    last_at_floor = at_floor;
    line_search_failed = st == Status::LineSearchFailed;
  }
  r.working_set = static_cast<Index>(set.size());
  return r;
}

/// The same for the rows of a dense matrix A listed in `rows` (strictly increasing). Bad input
/// (empty A, NaN entries, a row outside A, wrong sizes, negative c) throws std::invalid_argument.
inline L1LogisticResult minimize_l1_logistic(const Eigen::MatrixXd& a, const std::vector<Index>& rows,
                                             const Eigen::VectorXd& x0, const Eigen::VectorXd& c,
                                             const L1LogisticParameters& params = {}) {
  constexpr std::string_view where = "motif::minimize_l1_logistic";
  if (a.rows() < 1 || a.cols() < 1) detail::fail_argument(where, "a", "is empty");
  detail::require_finite(where, "a", a);
  if (rows.empty()) detail::fail_argument(where, "rows", "is empty");
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k] < 0 || rows[k] >= a.rows())
      detail::fail_argument(
          where, "rows",
          "holds " + detail::describe(rows[k]) + ", outside A's " + detail::describe(a.rows()) + " rows");
    if (k > 0 && rows[k] <= rows[k - 1]) detail::fail_argument(where, "rows", "must be strictly increasing");
  }
  return minimize_l1_logistic(detail::DenseLogisticRows{&a, &rows, {}}, x0, c, params);
}

/// The same over all rows of A.
inline L1LogisticResult minimize_l1_logistic(const Eigen::MatrixXd& a, const Eigen::VectorXd& x0,
                                             const Eigen::VectorXd& c, const L1LogisticParameters& params = {}) {
  std::vector<Index> rows(static_cast<std::size_t>(a.rows()));
  for (Index i = 0; i < a.rows(); ++i) rows[static_cast<std::size_t>(i)] = i;
  return minimize_l1_logistic(a, rows, x0, c, params);
}

/// The same with one weight lambda >= 0 on every column.
inline L1LogisticResult minimize_l1_logistic(const Eigen::MatrixXd& a, const Eigen::VectorXd& x0, double lambda,
                                             const L1LogisticParameters& params = {}) {
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    detail::fail_argument("motif::minimize_l1_logistic", "lambda",
                          "must be finite and non-negative, but is " + detail::describe(lambda));
  return minimize_l1_logistic(a, x0, Eigen::VectorXd::Constant(a.cols(), lambda), params);
}

}  // namespace motif
