// What the trajectory optimisers return, and what their callbacks see.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <vector>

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

/// The default callback: never stops a run.
struct NoCallback {
  template <class Info>
  constexpr Control operator()(const Info&) const noexcept {
    return Control::Continue;
  }
};

/// Callbacks. A callback is either callable with the iteration's info (returning Control, or
/// void for Continue), or an object with any of
///   void begin(const IterationInfo<Dof>&)      before the first iteration (iteration 0)
///   Control iteration(const IterationInfo<Dof>&)  after every iteration (or void)
///   void end(const Result<Dof>&)               once the run has ended
/// Several are combined with callbacks(a, b, ...): each sees every event, and the run stops
/// when any asks to.
template <class... C>
struct CallbackList {
  std::tuple<C...> items;
};
template <class... C>
CallbackList<C&...> callbacks(C&... c) {
  return {std::tuple<C&...>(c...)};
}

namespace detail {

template <class C, class Info>
void callback_begin(C& c, const Info& info) {
  if constexpr (requires { c.begin(info); }) c.begin(info);
}
template <class C, class Info>
Control callback_iteration(C& c, const Info& info) {
  if constexpr (requires { c.iteration(info); }) {
    if constexpr (std::is_void_v<decltype(c.iteration(info))>)
      return c.iteration(info), Control::Continue;
    else
      return c.iteration(info);
  } else if constexpr (requires { c(info); }) {
    if constexpr (std::is_void_v<decltype(c(info))>)
      return c(info), Control::Continue;
    else
      return c(info);
  } else {
    return Control::Continue;
  }
}
template <class C, class R>
void callback_end(C& c, const R& result) {
  if constexpr (requires { c.end(result); }) c.end(result);
}
template <class... C, class Info>
void callback_begin(CallbackList<C...>& list, const Info& info) {
  std::apply([&](auto&... c) { (callback_begin(c, info), ...); }, list.items);
}
template <class... C, class Info>
Control callback_iteration(CallbackList<C...>& list, const Info& info) {
  bool stop = false;
  std::apply([&](auto&... c) { ((stop = callback_iteration(c, info) == Control::Stop || stop), ...); }, list.items);
  return stop ? Control::Stop : Control::Continue;
}
template <class... C, class R>
void callback_end(CallbackList<C...>& list, const R& result) {
  std::apply([&](auto&... c) { (callback_end(c, result), ...); }, list.items);
}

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
