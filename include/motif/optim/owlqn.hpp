// OWL-QN: L-BFGS for L1-regularised objectives (Andrew & Gao 2007, "Scalable training of
// L1-regularized log-linear models"). The solver of the seed's path-integral IRL objective
// (eq 4.6) and of its L1-regularised foothold ranking (eq 5.5):
//
//   minimise F(x) = f(x) + sum_i c_i |x_i|,  f smooth,
//
// with the pseudo-gradient of F in place of the gradient, search directions kept in the
// orthant of the current point, and a backtracking line search that projects each trial
// point back onto that orthant. Coordinates with c_i = 0 are left unconstrained, so with
// c = 0 it is plain L-BFGS (with a backtracking Armijo line search).
//
// Optionally some coordinates are held non-negative (x_i >= 0): their orthant is fixed to the
// positive one, which the same projection then keeps (inverse RL's sign constraints on
// weights that would make a planner's objective unbounded).
//
// The objective is either a callable f(x, gradient) or a `SplitObjective` (value(x), then
// gradient(g) at that x): the line search then asks for the gradient only at the point it
// accepts, which saves the gradient of every rejected trial (about half of all trials on
// the inverse-RL fits) and leaves the iterates bit for bit the same.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <string_view>
#include <type_traits>
#include <utility>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"

namespace motif {

struct OwlqnParameters {
  int history = 10;  ///< m: (s, y) pairs kept for the inverse-Hessian estimate
  int max_iterations = 1000;
  double tolerance = 1e-10;  ///< stop when F decreases by less than this, relatively, over `past` iterations
  int past = 3;
  double gradient_tolerance = 1e-8;  ///< ... or when |pseudo-gradient| <= this * max(1, |x|)
  int max_line_search = 50;
  double sufficient_decrease = 1e-4;  ///< Armijo constant of the line search

  void validate(std::string_view where) const {
    detail::require_at_least(where, "params.history", history, 1);
    detail::require_at_least(where, "params.max_iterations", max_iterations, 1);
    detail::require_non_negative(where, "params.tolerance", tolerance);
    detail::require_at_least(where, "params.past", past, 1);
    detail::require_non_negative(where, "params.gradient_tolerance", gradient_tolerance);
    detail::require_at_least(where, "params.max_line_search", max_line_search, 1);
    detail::require_in_range(where, "params.sufficient_decrease", sufficient_decrease, 1e-12, 0.5);
  }
};

/// An objective evaluated in two steps: value(x) returns f(x) and keeps what the gradient
/// needs; gradient(g) then writes the gradient at that last x into g (sized as x).
template <class F>
concept SplitObjective = requires(F& f, const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  { f.value(x) } -> std::convertible_to<double>;
  f.gradient(g);
};

struct OwlqnResult {
  Eigen::VectorXd x;
  double value = 0.0;  ///< F(x), the L1 term included
  int iterations = 0;
  int evaluations = 0;           ///< values of f computed
  int gradient_evaluations = 0;  ///< gradients of f computed (fewer for a SplitObjective)
  /// Converged (a tolerance met, or no further decrease possible in floating point),
  /// MaxIterations, or NonFinite (f or its gradient was not finite at the start point).
  Status status = Status::NotRun;
};

namespace detail {

using SignMask = Eigen::Array<bool, Eigen::Dynamic, 1>;

// Pseudo-gradient of F = f + sum c_i |x_i| (the minimum-norm subgradient); on a coordinate
// held non-negative and at zero, only a descent into x_i > 0 counts.
inline void pseudo_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& c,
                            const SignMask* non_negative, Eigen::VectorXd& pg) {
  for (Index i = 0; i < x.size(); ++i) {
    if (non_negative && (*non_negative)(i) && x(i) <= 0.0) {
      pg(i) = g(i) + c(i) < 0.0 ? g(i) + c(i) : 0.0;
    } else if (x(i) > 0.0) {
      pg(i) = g(i) + c(i);
    } else if (x(i) < 0.0) {
      pg(i) = g(i) - c(i);
    } else if (g(i) + c(i) < 0.0) {
      pg(i) = g(i) + c(i);
    } else if (g(i) - c(i) > 0.0) {
      pg(i) = g(i) - c(i);
    } else {
      pg(i) = 0.0;
    }
  }
}

inline double l1_norm(const Eigen::VectorXd& x, const Eigen::VectorXd& c) {
  return c.dot(x.cwiseAbs());
}

}  // namespace detail

namespace detail {

template <class Objective>
OwlqnResult minimize_l1(Objective&& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& l1,
                        const SignMask* non_negative, const OwlqnParameters& params) {
  constexpr std::string_view where = "motif::minimize_l1";
  params.validate(where);
  if (x0.size() < 1) detail::fail_argument(where, "x0", "is empty");
  detail::require_finite(where, "x0", x0);
  detail::require_size(where, "l1", l1.size(), x0.size());
  detail::require_finite(where, "l1", l1);
  if ((l1.array() < 0.0).any()) detail::fail_argument(where, "l1", "must be non-negative");
  if (non_negative) {
    detail::require_size(where, "non_negative", non_negative->size(), x0.size());
    if ((non_negative->select(x0.array(), 0.0) < 0.0).any())
      detail::fail_argument(where, "x0", "is negative on a coordinate held non-negative");
  }
  auto held = [&](Index i) { return non_negative && (*non_negative)(i); };

  const Index n = x0.size();
  const int m = params.history;
  OwlqnResult out;
  out.x = x0;  // sized here, so that nothing after the first call of f allocates
  Eigen::VectorXd x = x0, g(n), pg(n), d(n), x_new(n), g_new(n), orthant(n), alpha(m);
  Eigen::MatrixXd s(n, m), y(n, m);
  Eigen::VectorXd rho(m);
  Eigen::VectorXd history_values = Eigen::VectorXd::Zero(params.past + 1);
  int stored = 0, next = 0;

  // The objective must keep its gradient's size: a resize would be written past the buffers.
  auto check_size = [&](const Eigen::VectorXd& grad) {
    if (grad.size() != n) [[unlikely]]
      detail::fail_argument(
          where, "f",
          "resized its gradient to " + detail::describe(grad.size()) + " entries, expected " + detail::describe(n));
  };
  // f's value at `at`; a callable writes its gradient into grad now, a split objective later.
  auto value_at = [&](const Eigen::VectorXd& at, Eigen::VectorXd& grad) {
    ++out.evaluations;
    if constexpr (SplitObjective<std::remove_cvref_t<Objective>>) {
      return static_cast<double>(f.value(at));
    } else {
      ++out.gradient_evaluations;
      const double v = f(at, grad);
      check_size(grad);
      return v;
    }
  };
  // The gradient at the last point valued (a callable's is there already).
  auto gradient_into = [&](Eigen::VectorXd& grad) {
    if constexpr (SplitObjective<std::remove_cvref_t<Objective>>) {
      ++out.gradient_evaluations;
      f.gradient(grad);
      check_size(grad);
    }
  };
  double fx = value_at(x, g);
  gradient_into(g);
  if (!std::isfinite(fx) || !g.allFinite()) {
    out.x = x;
    out.value = fx;
    out.status = Status::NonFinite;
    return out;
  }
  double value = fx + detail::l1_norm(x, l1);
  history_values(0) = value;
  detail::pseudo_gradient(x, g, l1, non_negative, pg);
  out.status = Status::MaxIterations;

  for (int it = 0; it < params.max_iterations; ++it) {
    if (pg.norm() <= params.gradient_tolerance * std::max(1.0, x.norm())) {
      out.status = Status::Converged;
      break;
    }
    // Two-loop recursion on the pseudo-gradient.
    d = -pg;
    for (int j = 0; j < stored; ++j) {
      const int k = (next - 1 - j + m) % m;
      alpha(k) = rho(k) * s.col(k).dot(d);
      d -= alpha(k) * y.col(k);
    }
    if (stored > 0) {
      const int last = (next - 1 + m) % m;
      d *= s.col(last).dot(y.col(last)) / y.col(last).squaredNorm();
    }
    for (int j = stored - 1; j >= 0; --j) {
      const int k = (next - 1 - j + m) % m;
      const double beta = rho(k) * y.col(k).dot(d);
      d += (alpha(k) - beta) * s.col(k);
    }
    // On regularised coordinates keep only the components that descend along -pg, and
    // choose the orthant of the step; unregularised ones move as in L-BFGS.
    for (Index i = 0; i < n; ++i) {
      if (l1(i) == 0.0 && !held(i)) {
        orthant(i) = 0.0;
        continue;
      }
      if (d(i) * pg(i) >= 0.0) d(i) = 0.0;
      orthant(i) = held(i)     ? 1.0
                   : x(i) != 0 ? (x(i) > 0.0 ? 1.0 : -1.0)
                               : (pg(i) < 0.0   ? 1.0
                                  : pg(i) > 0.0 ? -1.0
                                                : 0.0);
    }
    if (d.squaredNorm() == 0.0) {
      out.status = Status::Converged;
      break;
    }

    // Backtracking with projection onto the orthant.
    double step = stored == 0 ? 1.0 / std::max(1.0, d.norm()) : 1.0;
    bool accepted = false;
    double fx_new = 0.0, value_new = 0.0;
    for (int ls = 0; ls < params.max_line_search; ++ls) {
      x_new = x + step * d;
      for (Index i = 0; i < n; ++i)
        if ((l1(i) != 0.0 || held(i)) && x_new(i) * orthant(i) <= 0.0) x_new(i) = 0.0;
      fx_new = value_at(x_new, g_new);
      if (std::isfinite(fx_new)) {
        value_new = fx_new + detail::l1_norm(x_new, l1);
        if (value_new <= value + params.sufficient_decrease * pg.dot(x_new - x)) {
          gradient_into(g_new);
          if (g_new.allFinite()) {
            accepted = true;
            break;
          }
        }
      }
      step *= 0.5;
    }
    out.iterations = it + 1;
    if (!accepted) {  // no decrease along the direction: say so rather than claim a minimum
      out.status = Status::LineSearchFailed;
      break;
    }

    // Curvature pair from the smooth part's gradient.
    s.col(next) = x_new - x;
    y.col(next) = g_new - g;
    const double sy = s.col(next).dot(y.col(next));
    if (sy > 1e-16 * y.col(next).squaredNorm()) {
      rho(next) = 1.0 / sy;
      next = (next + 1) % m;
      stored = std::min(stored + 1, m);
    }
    x.swap(x_new);
    g.swap(g_new);
    fx = fx_new;
    const double previous = value;
    value = value_new;
    detail::pseudo_gradient(x, g, l1, non_negative, pg);

    // Relative decrease over the last `past` iterations (a ring of past + 1 values).
    const int k = it + 1;
    const double old = k >= params.past ? history_values((k - params.past) % (params.past + 1)) : previous;
    history_values(k % (params.past + 1)) = value;
    if (k >= params.past && (old - value) <= params.tolerance * std::max(1.0, std::abs(value))) {
      out.status = Status::Converged;
      break;
    }
  }
  out.x = x;
  out.value = value;
  return out;
}

}  // namespace detail

/// Minimises f(x) + sum_i l1(i) |x_i| from x0. f is called as `double f(const
/// Eigen::VectorXd& x, Eigen::VectorXd& gradient)` and returns the smooth part's value, writing
/// its gradient. l1 holds the non-negative weight of each coordinate (0: unregularised).
template <class Objective>
OwlqnResult minimize_l1(Objective&& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& l1,
                        const OwlqnParameters& params = {}) {
  return detail::minimize_l1(std::forward<Objective>(f), x0, l1, nullptr, params);
}

/// The same with the coordinates where `non_negative` is true held at x_i >= 0 (x0 must
/// satisfy it).
template <class Objective>
OwlqnResult minimize_l1(Objective&& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& l1,
                        const Eigen::Array<bool, Eigen::Dynamic, 1>& non_negative, const OwlqnParameters& params = {}) {
  return detail::minimize_l1(std::forward<Objective>(f), x0, l1, &non_negative, params);
}

/// The same with one weight lambda >= 0 on every coordinate.
template <class Objective>
OwlqnResult minimize_l1(Objective&& f, const Eigen::VectorXd& x0, double lambda, const OwlqnParameters& params = {}) {
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    detail::fail_argument("motif::minimize_l1", "lambda",
                          "must be finite and non-negative, but is " + detail::describe(lambda));
  return minimize_l1(std::forward<Objective>(f), x0, Eigen::VectorXd::Constant(x0.size(), lambda), params);
}

}  // namespace motif
