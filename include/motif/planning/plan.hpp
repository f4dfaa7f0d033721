// The generic planner: run STOMP or CHOMP on a problem and a cost from an initial trajectory
// (a straight line, or a warm start), with the test of a valid plan given explicitly, and stop
// a few iterations after the first valid plan as the original STOMP did (seed sec 3.4). The
// arm planner (arm_planner.hpp) is one configuration of it.
//
//   motif::Plan<7> p = motif::plan(problem, cost, motif::StompPlanner{params, seed}, is_valid,
//                                  problem.minimum_control(), executor);
//
// `validity` is called with the iteration's IterationInfo<Dof> if it accepts one (it may
// then use info.state_costs for a cheap first test), otherwise with the mean trajectory.
#pragma once

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include "motif/core/executor.hpp"
#include "motif/core/status.hpp"
#include "motif/trajopt/chomp.hpp"
#include "motif/trajopt/problem.hpp"
#include "motif/trajopt/result.hpp"
#include "motif/trajopt/stomp.hpp"
#include "motif/trajopt/stop_after_valid.hpp"

namespace motif {

/// STOMP with its parameters and seed.
struct StompPlanner {
  StompParameters params{};
  std::uint64_t seed = 0;
  int extra_iterations = 20;    ///< run on after the first valid plan (original STOMP)
  bool accept_initial = false;  ///< a valid initial trajectory (a warm start) counts as iteration 0
};
/// CHOMP with its parameters.
struct ChompPlanner {
  ChompParameters params{};
  int extra_iterations = 20;
  bool accept_initial = false;  ///< a valid initial trajectory (a warm start) counts as iteration 0
};

template <int Dof>
struct Plan {
  Status status = Status::NotRun;  ///< of the optimiser run (Converged once valid), or Infeasible
  bool valid = false;              ///< a valid plan was found (by the caller's test)
  Trajectory<Dof> trajectory;      ///< the lowest-cost valid plan, else the final one
  int iterations = 0;              ///< iterations run
  int iterations_to_valid = -1;    ///< first valid iteration (-1: none)
  double seconds_to_valid = 0.0;   ///< wall time to it
  double seconds = 0.0;            ///< wall time of the whole run
  std::vector<double> cost_history;
  std::size_t nonfinite_rollouts = 0;  ///< STOMP rollouts whose cost was not finite
};

template <int Dof, class Cost, class Optimiser, class Validity, class Executor = SequentialExecutor>
requires(std::is_same_v<Optimiser, StompPlanner> ||
         std::is_same_v<Optimiser, ChompPlanner>) Plan<Dof> plan(const Problem<Dof>& problem, const Cost& cost,
                                                                 const Optimiser& optimiser, Validity&& validity,
                                                                 const Trajectory<Dof>& initial,
                                                                 Executor&& executor = {}) {
  constexpr std::string_view where = "motif::plan";
  detail::require_at_least(where, "optimiser.extra_iterations", optimiser.extra_iterations, 0);
  auto test = [&validity](const IterationInfo<Dof>& info) -> bool {
    if constexpr (requires { validity(info); })
      return validity(info);
    else
      return validity(info.trajectory);
  };
  StopAfterValid<Dof, decltype(test)> callback(test, optimiser.extra_iterations, optimiser.accept_initial);
  const auto t0 = std::chrono::steady_clock::now();
  Result<Dof> r;
  if constexpr (std::is_same_v<Optimiser, StompPlanner>) {
    Stomp<Dof, Cost> opt(problem, cost, optimiser.params);
    r = opt.solve(initial, optimiser.seed, executor, callback);
  } else {
    Chomp<Dof, Cost> opt(problem, cost, optimiser.params);
    r = opt.solve(initial, executor, callback);
  }
  Plan<Dof> p;
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  p.status = r.status == Status::Cancelled && callback.found() ? Status::Converged : r.status;
  p.iterations = r.iterations;
  p.cost_history = std::move(r.cost_history);
  p.nonfinite_rollouts = r.nonfinite_rollouts;
  p.valid = callback.found();
  p.iterations_to_valid = callback.first_valid_iteration();
  p.seconds_to_valid = callback.seconds_to_valid();
  p.trajectory = p.valid ? callback.best() : std::move(r.trajectory);
  return p;
}

}  // namespace motif
