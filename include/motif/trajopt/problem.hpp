// A trajectory optimisation problem: fixed endpoints, N free waypoints over a fixed
// duration, and a control cost (seed sec 3.2.1). The state cost is passed separately to the
// optimiser as a TrajectoryCost.
#pragma once

#include <string_view>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/smoothing/control_cost.hpp"

namespace motif {

template <int Dof>
struct Problem {
  JointVector<Dof> start;
  JointVector<Dof> goal;
  Index waypoints = 100;        ///< N, free waypoints between start and goal
  double duration = 1.0;        ///< T, seconds from start to goal
  Smoothness smoothness{};      ///< derivative weights of the control cost
  double control_weight = 1.0;  ///< factor on J_u in the total cost

  static constexpr Index max_waypoints = Index{1} << 26;

  /// Time between columns: N free waypoints plus both endpoints span T in N + 1 steps.
  double dt() const noexcept { return duration / static_cast<double>(waypoints + 1); }

  /// Throws std::invalid_argument naming the first broken precondition.
  void validate(std::string_view where) const {
    if (start.size() < 1) detail::fail_argument(where, "problem.start", "is empty");
    detail::require_size(where, "problem.goal", goal.size(), start.size());
    detail::require_finite(where, "problem.start", start);
    detail::require_finite(where, "problem.goal", goal);
    // Far below where waypoints + 2 or an (N + 2)-column trajectory would overflow.
    if (waypoints < 3 || waypoints > max_waypoints)
      detail::fail_argument(
          where, "problem.waypoints",
          "must lie in [3, " + detail::describe(max_waypoints) + "], got " + detail::describe(waypoints));
    detail::require_positive(where, "problem.duration", duration);
    detail::require_non_negative(where, "problem.control_weight", control_weight);
    detail::require_non_negative(where, "problem.smoothness.velocity", smoothness.velocity);
    detail::require_non_negative(where, "problem.smoothness.acceleration", smoothness.acceleration);
    detail::require_non_negative(where, "problem.smoothness.jerk", smoothness.jerk);
    if (smoothness.highest_order() == 0)
      detail::fail_argument(where, "problem.smoothness", "needs at least one positive weight");
  }

  ControlCost<Dof> control_cost() const { return ControlCost<Dof>(start, goal, waypoints, dt(), smoothness); }

  /// The trajectory of least control cost (N + 2 columns): the straight line from start to
  /// goal, evenly timed for a velocity cost and easing in and out for higher orders. The
  /// seed's initial trajectory.
  Trajectory<Dof> minimum_control() const { return control_cost().minimum(); }

  /// The evenly timed straight line from start to goal, with endpoints: N + 2 columns.
  Trajectory<Dof> straight_line() const {
    Trajectory<Dof> x(start.size(), waypoints + 2);
    for (Index t = 0; t < waypoints + 2; ++t) {
      const double s = static_cast<double>(t) / static_cast<double>(waypoints + 1);
      x.col(t) = (1.0 - s) * start + s * goal;
    }
    return x;
  }
};

namespace detail {

/// The initial trajectory must match the problem: Dof x (N + 2), finite, with its endpoint
/// columns equal to start and goal.
template <int Dof, class Derived>
void check_initial(std::string_view where, const Problem<Dof>& problem, const Eigen::MatrixBase<Derived>& x) {
  require_size(where, "initial", x.rows(), problem.start.size(), "rows");
  require_size(where, "initial", x.cols(), problem.waypoints + 2, "columns (waypoints + 2)");
  require_finite(where, "initial", x);
  if (x.col(0) != problem.start) fail_argument(where, "initial", "first column must equal problem.start");
  if (x.col(x.cols() - 1) != problem.goal) fail_argument(where, "initial", "last column must equal problem.goal");
}

}  // namespace detail
}  // namespace motif
