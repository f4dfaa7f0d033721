// PI OPT, the seed's first baseline (sec 4.5, after Aghasadeghi & Bretl 2011 as the seed
// characterises it): instead of local samples drawn around each demonstration, each
// iteration adds to every demonstration's sample set the optimum of the current cost, then
// refits eq 4.6 on the grown sets. After k iterations each demonstration has k samples, so
// "the number of samples" of Fig 4.3 is the iteration count.
//
// The optimiser is the caller's: `optimum(i, w)` returns the features of what it finds for
// demonstration i under cost weights w (IK from a start, STOMP from a straight line). The
// fit is path-integral IRL with lambda by cross-validation, as PI LOC's.
#pragma once

#include <Eigen/Core>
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
};

struct PiOptResult {
  std::vector<Eigen::VectorXd> weights;  ///< w_k after iteration k = 1 .. iterations
  std::vector<double> lambdas;           ///< chosen at each iteration
  std::vector<IrlExample> examples;      ///< the final sample sets
};

/// Runs PI OPT on the demonstrations' features. `optimum(std::size_t i, const Eigen::VectorXd&
/// w)` -> Eigen::VectorXd (F features).
template <class Optimum>
PiOptResult pi_opt(const std::vector<Eigen::VectorXd>& demonstrations, Optimum&& optimum,
                   const PiOptParameters& params) {
  constexpr std::string_view where = "motif::pi_opt";
  if (demonstrations.empty()) detail::fail_argument(where, "demonstrations", "is empty");
  const Index f = demonstrations.front().size();
  for (std::size_t i = 0; i < demonstrations.size(); ++i) {
    detail::require_size(where, "demonstrations[" + std::to_string(i) + "]", demonstrations[i].size(), f);
    detail::require_finite(where, "demonstrations[" + std::to_string(i) + "]", demonstrations[i]);
  }
  detail::require_at_least(where, "params.iterations", params.iterations, 1);
  detail::require_size(where, "params.initial_weights", params.initial_weights.size(), f);
  detail::require_finite(where, "params.initial_weights", params.initial_weights);
  PiOptResult out;
  for (const Eigen::VectorXd& d : demonstrations) out.examples.push_back({d, Eigen::MatrixXd(0, f)});
  Eigen::VectorXd w = params.initial_weights;
  for (int k = 1; k <= params.iterations; ++k) {
    for (std::size_t i = 0; i < demonstrations.size(); ++i) {
      const Eigen::VectorXd phi = optimum(i, static_cast<const Eigen::VectorXd&>(w));
      detail::require_size(where, "optimum(i, w)", phi.size(), f);
      Eigen::MatrixXd& s = out.examples[i].samples;
      s.conservativeResize(s.rows() + 1, Eigen::NoChange);
      s.row(s.rows() - 1) = phi.transpose();
    }
    const IrlCrossValidation cv = cross_validate_irl(out.examples, params.folds, params.irl);
    w = cv.fit.weights;
    out.weights.push_back(w);
    out.lambdas.push_back(cv.lambda);
  }
  return out;
}

}  // namespace motif
