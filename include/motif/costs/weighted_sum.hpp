// A weighted sum of cost terms (seed eq 3.29): cost(t) = sum_i w_i term_i(t), with the
// weights a runtime vector. Its unweighted terms are its features (one row per term), so
// that inverse RL learns the very weights the planner then uses. Terms with weight 0 are
// not evaluated in evaluate() or gradient().
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <tuple>
#include <utility>

#include "motif/concepts/trajectory_cost.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

template <int Dof, class... Terms>
class WeightedSum {
  static_assert(sizeof...(Terms) > 0, "motif::WeightedSum needs at least one term");
  static_assert((TrajectoryCost<Terms, Dof> && ...),
                "motif::WeightedSum: every term must have `void evaluate(const motif::Trajectory<Dof>&, "
                "double dt, Eigen::Ref<Eigen::VectorXd> cost) const`");

 public:
  static constexpr Index term_count = sizeof...(Terms);

  WeightedSum(Eigen::VectorXd weights, Terms... terms) : terms_(std::move(terms)...) { set_weights(std::move(weights)); }

  const Eigen::VectorXd& weights() const noexcept { return weights_; }
  void set_weights(Eigen::VectorXd w) {
    constexpr std::string_view where = "motif::WeightedSum";
    detail::require_size(where, "weights", w.size(), term_count);
    detail::require_finite(where, "weights", w);
    if ((w.array() < 0.0).any()) detail::fail_argument(where, "weights", "must be non-negative");
    weights_ = std::move(w);
  }

  template <std::size_t I>
  const auto& term() const noexcept {
    return std::get<I>(terms_);
  }

  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    thread_local Eigen::VectorXd part;
    part.resize(x.cols());
    cost.setZero();
    for_each_term([&](const auto& term, Index i) {
      if (weights_(i) == 0.0) return;
      term.evaluate(x, dt, part);
      cost += weights_(i) * part;
    });
  }

  Index feature_count() const noexcept { return term_count; }

  /// Row i: term i per column, unweighted.
  void features(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) const {
    detail::require_size("motif::WeightedSum::features", "f", f.rows(), term_count, "rows");
    detail::require_size("motif::WeightedSum::features", "f", f.cols(), x.cols(), "columns");
    thread_local Eigen::VectorXd part;
    part.resize(x.cols());
    for_each_term([&](const auto& term, Index i) {
      term.evaluate(x, dt, part);
      f.row(i) = part.transpose();
    });
  }

  /// Available when every term is a DifferentiableCost.
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const
    requires(DifferentiableCost<Terms, Dof> && ...)
  {
    thread_local Trajectory<Dof> part;
    part.resize(x.rows(), x.cols());
    grad.setZero();
    double total = 0.0;
    for_each_term([&](const auto& term, Index i) {
      if (weights_(i) == 0.0) return;
      total += weights_(i) * term.gradient(x, dt, part);
      grad += weights_(i) * part;
    });
    return total;
  }

 private:
  template <class F>
  void for_each_term(F&& f) const {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f(std::get<I>(terms_), static_cast<Index>(I)), ...);
    }(std::index_sequence_for<Terms...>{});
  }
  std::tuple<Terms...> terms_;
  Eigen::VectorXd weights_;
};

}  // namespace motif
