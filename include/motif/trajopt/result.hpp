// What the trajectory optimisers return, and what their callbacks see.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <vector>

#include "motif/core/callback.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"

namespace motif {

template <int Dof>
struct Result {
  Status status = Status::NotRun;
  int iterations = 0;                           ///< iterations carried out
  Trajectory<Dof> trajectory;                   ///< final mean trajectory, endpoints included
  double cost = 0.0;                            ///< its total cost (state + weighted control)
  std::vector<double> cost_history;             ///< [0] initial, [i] after iteration i
  std::vector<JointVector<Dof>> sigma_history;  ///< STOMP: noise used in iteration i (i >= 1)
  std::size_t nonfinite_rollouts = 0;           ///< STOMP: rollouts whose cost was not finite
};

/// Handed to an iteration callback after every iteration.
template <int Dof>
struct IterationInfo {
  int iteration;                       ///< 1-based
  double cost;                         ///< total cost of the current mean trajectory
  const Trajectory<Dof>& trajectory;   ///< current mean trajectory
  const JointVector<Dof>* sigma;       ///< STOMP's noise for the next iteration; null for CHOMP
  const Eigen::VectorXd* state_costs;  ///< the mean's state cost per column (N + 2)
};

namespace detail {

/// Histories are reserved up to this many iterations; a longer run grows them as it goes.
inline constexpr std::size_t history_reserve_limit = 4096;

/// True when the cost has improved by at most tol (relative) over the last `window`
/// iterations; tol <= 0 disables the test.
inline bool stalled(const std::vector<double>& history, double tol, int window) noexcept {
  if (tol <= 0.0 || window < 1 || history.size() <= static_cast<std::size_t>(window)) return false;
  const double before = history[history.size() - 1 - static_cast<std::size_t>(window)];
  const double now = history.back();
  return before - now <= tol * std::max(std::abs(before), 1e-300);
}

/// The loop that STOMP and CHOMP share: iterate until the budget is used, the callback
/// stops the run, the cost stalls, or a cost is not finite. `opt` provides step(executor),
/// iteration(), cost(), trajectory() and iteration_info(); `before` runs ahead of each step.
template <int Dof, class Optimiser, class Executor, class Callback, class Before>
Result<Dof> run_iterations(Optimiser& opt, int max_iterations, double tol, int window, Executor& executor,
                           Callback& callback, Before&& before) {
  Result<Dof> result;
  result.cost_history.reserve(std::min(static_cast<std::size_t>(max_iterations), history_reserve_limit) + 1);
  result.cost_history.push_back(opt.cost());
  result.status = std::isfinite(opt.cost()) ? Status::MaxIterations : Status::NonFinite;
  callback_begin(callback, opt.iteration_info());
  while (result.status == Status::MaxIterations && opt.iteration() < max_iterations) {
    before(result);
    if (!opt.step(executor)) {
      result.status = Status::NonFinite;
      break;
    }
    result.cost_history.push_back(opt.cost());
    if (callback_iteration(callback, opt.iteration_info()) == Control::Stop)
      result.status = Status::Cancelled;
    else if (stalled(result.cost_history, tol, window))
      result.status = Status::Converged;
  }
  result.iterations = opt.iteration();
  result.trajectory = opt.trajectory();
  result.cost = opt.cost();
  callback_end(callback, result);
  return result;
}

}  // namespace detail
}  // namespace motif
