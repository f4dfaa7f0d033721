// An iteration callback for planners that stop "soon after a valid plan" (the original
// STOMP ran 20 more iterations after the first collision-free one): it tests every mean
// trajectory with the user's validity predicate, remembers the first valid iteration and
// the time it took, keeps the valid trajectory of lowest cost, and stops the run a given
// number of iterations after the first valid one.
#pragma once

#include <chrono>
#include <limits>
#include <utility>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/trajopt/result.hpp"

namespace motif {

/// Valid: callable as valid(const IterationInfo<Dof>&) -> bool (the info carries the mean
/// trajectory and its per-column state costs, which allow a cheap first test).
template <int Dof, class Valid>
class StopAfterValid {
 public:
  /// With `test_initial`, the initial trajectory (iteration 0, seen by begin()) counts too: a
  /// warm start that is already valid is found at iteration 0.
  StopAfterValid(Valid valid, int extra_iterations, bool test_initial = false)
      : valid_(std::move(valid)), extra_(extra_iterations), test_initial_(test_initial) {
    detail::require_at_least("motif::StopAfterValid", "extra_iterations", extra_iterations, 0);
    restart();
  }

  /// Forgets earlier runs and starts the clock (call right before solve()).
  void restart() {
    first_valid_ = -1;
    seconds_ = 0.0;
    best_cost_ = std::numeric_limits<double>::infinity();
    start_ = std::chrono::steady_clock::now();
  }

  void begin(const IterationInfo<Dof>& info) {
    if (test_initial_) record(info);
  }
  Control iteration(const IterationInfo<Dof>& info) {
    record(info);
    return first_valid_ >= 0 && info.iteration >= first_valid_ + extra_ ? Control::Stop : Control::Continue;
  }
  Control operator()(const IterationInfo<Dof>& info) { return iteration(info); }

  bool found() const noexcept { return first_valid_ >= 0; }
  int first_valid_iteration() const noexcept { return first_valid_; }  ///< -1 if none
  double seconds_to_valid() const noexcept { return seconds_; }        ///< wall time to it
  const Trajectory<Dof>& best() const noexcept { return best_; }       ///< lowest-cost valid one
  double best_cost() const noexcept { return best_cost_; }

 private:
  void record(const IterationInfo<Dof>& info) {
    if (!valid_(info)) return;
    if (first_valid_ < 0) {
      first_valid_ = info.iteration;
      seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    if (info.cost < best_cost_) {
      best_cost_ = info.cost;
      best_ = info.trajectory;
    }
  }

  Valid valid_;
  int extra_;
  bool test_initial_;
  int first_valid_ = -1;
  double seconds_ = 0.0, best_cost_ = 0.0;
  Trajectory<Dof> best_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace motif
