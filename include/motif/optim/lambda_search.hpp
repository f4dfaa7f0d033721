// The seed's choice of an L1 weight by cross-validation (ch. 4 and 5: path-integral IRL and
// the foothold ranking both use it), for any L1-regularised fit: a halving path of lambdas,
// folds by example, warm starts along the path, stopped once the held-out loss rises; and
// the checks of a fit's lambda and start.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

/// Where a cross-validated lambda path stops. The seed's code stopped at the first rise of
/// the held-out loss; that rule ends a path at its top (w = 0) whenever the first step down
/// overfits, even when a smaller lambda would have been far better. `WholePath` walks the
/// whole grid and keeps its minimum: ordinary cross-validation, at the cost of every fit.
enum class LambdaPath { StopAtFirstRise, WholePath };

}  // namespace motif

namespace motif::detail {

// A fit's lambda (finite, >= 0) and its start: w0, or zero if w0 is empty, with f entries.
inline Eigen::VectorXd check_lambda_and_start(std::string_view where, double lambda, const Eigen::VectorXd& w0,
                                              Index f) {
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    fail_argument(where, "lambda", "must be finite and non-negative, but is " + describe(lambda));
  const Eigen::VectorXd start = w0.size() == 0 ? Eigen::VectorXd::Zero(f) : w0;
  require_size(where, "w0", start.size(), f);
  require_finite(where, "w0", start);
  return start;
}

inline void check_lambda_search(std::string_view where, std::size_t examples, int folds, double largest,
                                double smallest) {
  require_at_least(where, "folds", folds, 2);
  if (static_cast<std::size_t>(folds) > examples)
    fail_argument(where, "folds", "exceeds the number of examples (" + std::to_string(examples) + ")");
  require_positive(where, "largest", largest);
  require_positive(where, "smallest", smallest);
  if (smallest > largest) fail_argument(where, "smallest", "exceeds largest");
}

// Grouped folds: one per example, each in [0, folds), every fold used.
inline void check_folds(std::string_view where, const std::vector<int>& fold_of, std::size_t examples, int folds) {
  if (fold_of.empty()) return;
  require_size(where, "fold_of", static_cast<Index>(fold_of.size()), static_cast<Index>(examples));
  std::vector<char> used(static_cast<std::size_t>(folds), 0);
  for (int f : fold_of) {
    if (f < 0 || f >= folds)
      fail_argument(where, "fold_of", "holds fold " + describe(f) + " outside [0, " + describe(folds) + ")");
    used[static_cast<std::size_t>(f)] = 1;
  }
  for (int f = 0; f < folds; ++f)
    if (!used[static_cast<std::size_t>(f)]) fail_argument(where, "fold_of", "leaves fold " + describe(f) + " empty");
}

// The seed's lambda search, for any L1-regularised fit: lambda from `largest` down to
// `smallest` (halving), fold of example i = i mod folds, each fold's fit warm-started from its
// fit at the previous lambda; stops once the held-out loss rises (the largest lambda of the
// lowest loss wins ties). `fit_fold(lambda, warm, train, test)` returns {weights, held-out
// loss}; a Loss is anything ordered by < that sums with += from Loss{} (a double, or a
// lexicographic pair). `best_mean`, if given, gets the mean of the folds' weights at the best
// lambda: a warm start for the refit on all examples. `fold_of`, if not empty, gives each
// example's fold instead of i mod folds (grouped folds: examples that share a source, such
// as demonstrations on one terrain, kept together; check_folds validates it). `path`
// WholePath walks on past a rise to the end of the grid.
template <class Loss, class FitFold>
void search_lambda(int folds, double largest, double smallest, Index features, FitFold&& fit_fold,
                   std::vector<double>& lambdas, std::vector<Loss>& held_out_loss, double& best_lambda,
                   Eigen::VectorXd* best_mean = nullptr, const std::vector<int>& fold_of = {},
                   LambdaPath path = LambdaPath::StopAtFirstRise) {
  std::vector<Eigen::VectorXd> warm(static_cast<std::size_t>(folds), Eigen::VectorXd::Zero(features));
  std::size_t best = 0;
  best_lambda = largest;
  for (double lambda = largest; lambda >= smallest * (1.0 - 1e-12); lambda *= 0.5) {
    Loss held_out{};
    for (int k = 0; k < folds; ++k) {
      const auto train = [&](std::size_t i) {
        return (fold_of.empty() ? static_cast<int>(i % static_cast<std::size_t>(folds)) : fold_of[i]) != k;
      };
      const auto test = [&](std::size_t i) { return !train(i); };
      auto [weights, loss] = fit_fold(lambda, warm[static_cast<std::size_t>(k)], train, test);
      warm[static_cast<std::size_t>(k)] = std::move(weights);
      held_out += loss;
    }
    lambdas.push_back(lambda);
    held_out_loss.push_back(held_out);
    if (held_out_loss.size() == 1 || held_out < held_out_loss[best]) {
      best = held_out_loss.size() - 1;
      best_lambda = lambda;
      if (best_mean) {
        best_mean->setZero(features);
        for (const auto& w : warm) *best_mean += w / static_cast<double>(folds);
      }
    } else if (held_out_loss[best] < held_out && path == LambdaPath::StopAtFirstRise) {
      break;  // the held-out loss rose (a plateau, e.g. w = 0 at large lambda, is walked on)
    }
  }
}

}  // namespace motif::detail
