// A weighted sum of cost terms (seed eq 3.29): cost(t) = sum_r w_r feature_r(t), with the
// weights a runtime vector, one entry per feature row. A term gives one row (a plain
// TrajectoryCost: its per-column cost) or several (a term with feature_count() and
// features(): e.g. a learned feature set, or another WeightedSum). The rows are the sum's
// features, so that inverse RL learns the very weights the planner then uses; the invariant
// (tested on every shipped cost): summed over columns, evaluate() equals w . features().
//
// Weights are non-negative by default (a hand-tuned cost); SignedWeightedSum accepts any
// finite weights (a learned cost, where a feature may be a reward). Terms whose weights are
// all zero are not evaluated in evaluate() or gradient(). Terms are reached by position,
// by type (term<ObstacleCost<...>>()) or by name (`name()` of a term, or term<i>), and a
// weight by its feature name.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "motif/concepts/trajectory_cost.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

/// Weight policies of BasicWeightedSum.
struct NonNegativeWeights {
  static constexpr bool allows_negative = false;
};
struct SignedWeights {
  static constexpr bool allows_negative = true;
};

/// A term that gives several feature rows: feature_count() and features(x, dt, f[, ws]).
template <class T, int Dof>
concept FeatureRows = requires(const T& t) {
  { t.feature_count() } -> std::convertible_to<Index>;
}
&&(
    requires(const T& t, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) {
      t.features(x, dt, f);
    } ||
    requires(const T& t, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f, workspace_t<T>& ws) {
      t.features(x, dt, f, ws);
    });

/// A term whose gradient a WeightedSum can take: a one-row DifferentiableCost, or a term of
/// several rows with weighted_gradient(x, dt, w, grad) (summed cost w . features, gradient).
template <class T, int Dof>
concept WeightedGradientTerm = (FeatureRows<T, Dof> &&
                                requires(const T& t, const Trajectory<Dof>& x, double dt, const Eigen::VectorXd& w,
                                         Eigen::Ref<Trajectory<Dof>> g) {
                                  { t.weighted_gradient(x, dt, w, g) } -> std::convertible_to<double>;
                                }) ||
                               (!FeatureRows<T, Dof> && DifferentiableCost<T, Dof>);

template <int Dof, class Policy, class... Terms>
class BasicWeightedSum {
  static_assert(sizeof...(Terms) > 0, "motif::WeightedSum needs at least one term");
  static_assert(((TrajectoryCost<Terms, Dof> || FeatureRows<Terms, Dof>)&&...),
                "motif::WeightedSum: every term must have `void evaluate(const motif::Trajectory<Dof>&, "
                "double dt, Eigen::Ref<Eigen::VectorXd> cost) const` or feature_count() and features()");

  template <class T>
  static constexpr bool multi_row = FeatureRows<T, Dof>;

 public:
  static constexpr Index term_count = sizeof...(Terms);
  static constexpr std::string_view where = "motif::WeightedSum";

  /// One workspace per worker: the terms' own, and buffers for one term's output.
  struct Workspace {
    std::tuple<workspace_t<Terms>...> terms;
    Eigen::VectorXd part;
    Eigen::MatrixXd rows;
    Trajectory<Dof> part_gradient;
  };

  BasicWeightedSum(Eigen::VectorXd weights, Terms... terms) : terms_(std::move(terms)...) {
    offsets_[0] = 0;
    for_each_term([&](const auto& term, Index i) {
      offsets_[static_cast<std::size_t>(i) + 1] = offsets_[static_cast<std::size_t>(i)] + rows_of(term);
    });
    set_weights(std::move(weights));
  }

  Workspace make_workspace() const {
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
      return Workspace{std::tuple<workspace_t<Terms>...>(make_workspace_for(std::get<I>(terms_))...), {}, {}, {}};
    }
    (std::index_sequence_for<Terms...>{});
  }

  const Eigen::VectorXd& weights() const noexcept { return weights_; }
  /// One weight per feature row; negative ones only with SignedWeights.
  void set_weights(Eigen::VectorXd w) {
    detail::require_size(where, "weights", w.size(), feature_count());
    detail::require_finite(where, "weights", w);
    if constexpr (!Policy::allows_negative)
      for (Index i = 0; i < w.size(); ++i)
        if (w(i) < 0.0)
          detail::fail_argument(where, "weights",
                                "must be non-negative (use SignedWeightedSum for learned weights), but entry " +
                                    detail::describe(i) + " is " + detail::describe(w(i)));
    weights_ = std::move(w);
  }

  /// The weight of the feature called `name` (see feature_names()).
  double weight(std::string_view name) const { return weights_(feature_index(name)); }
  void set_weight(std::string_view name, double value) {
    Eigen::VectorXd w = weights_;
    w(feature_index(name)) = value;
    set_weights(std::move(w));
  }

  Index feature_count() const noexcept { return offsets_.back(); }
  /// First feature row of term I, and of the term of type T.
  template <std::size_t I>
  Index feature_offset() const noexcept {
    return offsets_[I];
  }
  template <class T>
  Index feature_offset() const noexcept {
    return offsets_[index_of<T>()];
  }

  /// Names of the feature rows: a one-row term's name() (or "term<i>"), and for a term of
  /// several rows its feature_names() (or its name with "[r]").
  std::vector<std::string> feature_names() const {
    std::vector<std::string> names;
    names.reserve(static_cast<std::size_t>(feature_count()));
    for_each_term([&](const auto& term, Index i) {
      const std::string base = term_name(term, i);
      if constexpr (multi_row<std::decay_t<decltype(term)>>) {
        if constexpr (requires { term.feature_names(); }) {
          for (const auto& n : term.feature_names()) names.push_back(base + "." + std::string(n));
        } else {
          for (Index r = 0; r < term.feature_count(); ++r) names.push_back(base + "[" + detail::describe(r) + "]");
        }
      } else {
        names.push_back(base);
      }
    });
    return names;
  }

  template <std::size_t I>
  const auto& term() const noexcept {
    return std::get<I>(terms_);
  }
  /// The term of type T (which must occur once).
  template <class T>
  const T& term() const noexcept {
    return std::get<T>(terms_);
  }

  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost, Workspace& ws) const {
    detail::require_size(where, "cost", cost.size(), x.cols());
    ws.part.resize(x.cols());
    cost.setZero();
    for_each_term(
        [&](const auto& term, Index i, auto& term_ws) {
          using T = std::decay_t<decltype(term)>;
          const auto [off, rows] = rows_of_term(i);
          if (weights_.segment(off, rows).isZero(0.0)) return;
          if constexpr (multi_row<T>) {
            ws.rows.resize(rows, x.cols());
            cost_features<Dof>(term, x, dt, ws.rows, term_ws);
            cost.noalias() += ws.rows.transpose() * weights_.segment(off, rows);
          } else {
            evaluate_cost<Dof>(term, x, dt, ws.part, term_ws);
            cost += weights_(off) * ws.part;
          }
        },
        ws);
  }
  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    Workspace ws = make_workspace();
    evaluate(x, dt, cost, ws);
  }

  /// Rows offset .. offset + rows of term i: its features per column, unweighted.
  void features(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f, Workspace& ws) const {
    detail::require_size("motif::WeightedSum::features", "f", f.rows(), feature_count(), "rows");
    detail::require_size("motif::WeightedSum::features", "f", f.cols(), x.cols(), "columns");
    ws.part.resize(x.cols());
    for_each_term(
        [&](const auto& term, Index i, auto& term_ws) {
          using T = std::decay_t<decltype(term)>;
          const auto [off, rows] = rows_of_term(i);
          if constexpr (multi_row<T>) {
            cost_features<Dof>(term, x, dt, f.middleRows(off, rows), term_ws);
          } else {
            evaluate_cost<Dof>(term, x, dt, ws.part, term_ws);
            f.row(off) = ws.part.transpose();
          }
        },
        ws);
  }
  void features(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) const {
    Workspace ws = make_workspace();
    features(x, dt, f, ws);
  }

  /// Available when every one-row term is a DifferentiableCost and every term of several rows
  /// has weighted_gradient(x, dt, w, grad[, ws]).
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad, Workspace& ws) const
      requires(WeightedGradientTerm<Terms, Dof>&&...) {
    detail::require_size(where, "grad", grad.cols(), x.cols(), "columns");
    ws.part_gradient.resize(x.rows(), x.cols());
    grad.setZero();
    double total = 0.0;
    for_each_term(
        [&](const auto& term, Index i, auto& term_ws) {
          using T = std::decay_t<decltype(term)>;
          const auto [off, rows] = rows_of_term(i);
          if (weights_.segment(off, rows).isZero(0.0)) return;
          if constexpr (multi_row<T>) {
            const Eigen::VectorXd w = weights_.segment(off, rows);
            total += term.weighted_gradient(x, dt, w, ws.part_gradient);
          } else {
            total += weights_(off) * cost_gradient<Dof>(term, x, dt, ws.part_gradient, term_ws);
            ws.part_gradient *= weights_(off);
          }
          grad += ws.part_gradient;
        },
        ws);
    return total;
  }
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const
      requires(WeightedGradientTerm<Terms, Dof>&&...) {
    Workspace ws = make_workspace();
    return gradient(x, dt, grad, ws);
  }

 private:
  // First feature row and row count of term i.
  std::pair<Index, Index> rows_of_term(Index i) const noexcept {
    const auto k = static_cast<std::size_t>(i);
    return {offsets_[k], offsets_[k + 1] - offsets_[k]};
  }
  template <class T>
  static Index rows_of(const T& term) {
    if constexpr (multi_row<T>) {
      const Index r = term.feature_count();
      detail::require_at_least(where, "a term's feature_count()", r, 1);
      return r;
    } else {
      return 1;
    }
  }
  template <class T>
  static std::string term_name(const T& term, Index i) {
    if constexpr (requires { term.name(); })
      return std::string(term.name());
    else
      return "term" + detail::describe(i);
  }
  Index feature_index(std::string_view name) const {
    const std::vector<std::string> names = feature_names();
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<Index>(i);
    detail::fail_argument(where, "name", "names no feature: '" + std::string(name) + "'");
  }
  template <class T>
  static constexpr std::size_t index_of() {
    static_assert((std::is_same_v<T, Terms> + ...) == 1, "motif::WeightedSum: the term type must occur exactly once");
    constexpr std::array<bool, sizeof...(Terms)> same{std::is_same_v<T, Terms>...};
    std::size_t at = 0;
    while (!same[at]) ++at;
    return at;
  }
  template <class F>
  void for_each_term(F&& f) const {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f(std::get<I>(terms_), static_cast<Index>(I)), ...);
    }
    (std::index_sequence_for<Terms...>{});
  }
  template <class F>
  void for_each_term(F&& f, Workspace& ws) const {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f(std::get<I>(terms_), static_cast<Index>(I), std::get<I>(ws.terms)), ...);
    }
    (std::index_sequence_for<Terms...>{});
  }
  std::tuple<Terms...> terms_;
  std::array<Index, sizeof...(Terms) + 1> offsets_{};
  Eigen::VectorXd weights_;
};

/// Non-negative weights: a hand-tuned cost.
template <int Dof, class... Terms>
using WeightedSum = BasicWeightedSum<Dof, NonNegativeWeights, Terms...>;
/// Any finite weights: a learned cost.
template <int Dof, class... Terms>
using SignedWeightedSum = BasicWeightedSum<Dof, SignedWeights, Terms...>;

}  // namespace motif
