// PI OPT, the seed's first baseline (sec 4.5, after Aghasadeghi & Bretl 2011 as the seed
// characterises it): instead of local samples drawn around each demonstration, each
// iteration adds to every demonstration's sample set the optimum of the current cost, then
// refits eq 4.6 on the grown sets. After k iterations each demonstration has k samples, so
// "the number of samples" of Fig 4.3 is the iteration count.
//
// The optimiser is the caller's: `optimum(k, i, w)` returns the features of what it finds for
// demonstration i under cost weights w in iteration k (IK from a start, STOMP from a straight
// line, each with whatever randomness the caller gives it). The fit is path-integral IRL
// with lambda by cross-validation, as PI LOC's (at chosen iterations, held in between).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/irl/path_integral_irl.hpp"

namespace motif {

struct PiOptParameters {
  int iterations = 100;
  int folds = 5;  ///< of the cross-validation (at most the demonstrations)
  IrlParameters irl{};
  Eigen::VectorXd initial_weights;  ///< w_0, the first cost optimised (the seed's: all ones)
  /// Iterations at which lambda is chosen by cross-validation (the first always is); at the
  /// others the last lambda is kept and the fit warm-started from the last weights (a refit
  /// with lambda * folds / (folds - 1), as cross_validate_irl's final one). Empty: every one.
  std::vector<int> cross_validate_at;
};

struct PiOptResult {
  std::vector<Eigen::VectorXd> weights;  ///< w_k after iteration k = 1 .. iterations
  std::vector<double> lambdas;           ///< in use at each iteration
  std::vector<IrlExample> examples;      ///< the final sample sets
};

/// No per-iteration report.
struct NoPiOptReport {
  void operator()(int, const Eigen::VectorXd&, double) const noexcept {}
};

/// Runs PI OPT on the demonstrations' features. `optimum(int k, std::size_t i, const
/// Eigen::VectorXd& w)` -> Eigen::VectorXd (F features) is called for every demonstration i
/// in iteration k = 1, 2, ... with w = w_{k-1}; `report(k, w_k, lambda)` after each fit.
template <class Optimum, class Report = NoPiOptReport>
PiOptResult pi_opt(const std::vector<Eigen::VectorXd>& demonstrations, Optimum&& optimum, const PiOptParameters& params,
                   Report&& report = {}) {
  constexpr std::string_view where = "motif::pi_opt";
  if (demonstrations.empty()) detail::fail_argument(where, "demonstrations", "is empty");
  const Index f = demonstrations.front().size();
  for (std::size_t i = 0; i < demonstrations.size(); ++i) {
    detail::require_size(where, "demonstrations[" + std::to_string(i) + "]", demonstrations[i].size(), f);
    detail::require_finite(where, "demonstrations[" + std::to_string(i) + "]", demonstrations[i]);
  }
  detail::require_at_least(where, "params.iterations", params.iterations, 1);
  detail::require_at_least(where, "params.folds", params.folds, 2);
  detail::require_size(where, "params.initial_weights", params.initial_weights.size(), f);
  detail::require_finite(where, "params.initial_weights", params.initial_weights);
  PiOptResult out;
  for (const Eigen::VectorXd& d : demonstrations) out.examples.push_back({d, Eigen::MatrixXd(0, f)});
  Eigen::VectorXd w = params.initial_weights;
  double lambda = 0.0;
  const double refit = static_cast<double>(params.folds) / static_cast<double>(params.folds - 1);
  for (int k = 1; k <= params.iterations; ++k) {
    for (std::size_t i = 0; i < demonstrations.size(); ++i) {
      const Eigen::VectorXd phi = optimum(k, i, static_cast<const Eigen::VectorXd&>(w));
      detail::require_size(where, "optimum(k, i, w)", phi.size(), f);
      Eigen::MatrixXd& s = out.examples[i].samples;
      s.conservativeResize(s.rows() + 1, Eigen::NoChange);
      s.row(s.rows() - 1) = phi.transpose();
    }
    const auto& at = params.cross_validate_at;
    if (k == 1 || at.empty() || std::find(at.begin(), at.end(), k) != at.end()) {
      const IrlCrossValidation cv = cross_validate_irl(out.examples, params.folds, params.irl);
      lambda = cv.lambda;
      w = cv.fit.weights;
    } else {
      w = fit_irl(out.examples, lambda * refit, params.irl, w).weights;
    }
    out.weights.push_back(w);
    out.lambdas.push_back(lambda);
    report(k, static_cast<const Eigen::VectorXd&>(w), lambda);
  }
  return out;
}

}  // namespace motif
