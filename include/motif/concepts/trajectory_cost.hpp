// Plug-in point: the state cost of a trajectory (DESIGN.md "Plug-in points").
//
// A TrajectoryCost sees a whole rollout, so that its terms may depend on velocities and
// accelerations (eq 3.28 needs them), and answers one cost per column:
//
//   struct MyCost {
//     void evaluate(const motif::Trajectory<Dof>& x,   // Dof x (N + 2), endpoints included
//                   double dt,                         // time between columns
//                   Eigen::Ref<Eigen::VectorXd> cost)  // N + 2 entries, one per column
//         const;
//   };
//
// STOMP credits cost(t) to waypoint t (t = 1..N) and counts every entry in the total.
// evaluate must be const and safe to call from several threads at once.
//
// A DifferentiableCost also has
//   double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const;
// returning the summed cost and writing its gradient with respect to every entry of x.
//
// A FeatureCost also has
//   Index feature_count() const;
//   void features(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) const;
// writing its unweighted terms per column (feature_count() x (N + 2)), so that inverse RL
// learns exactly the weights that the planner then uses.
#pragma once

#include <Eigen/Core>
#include <concepts>

#include "motif/core/types.hpp"

namespace motif {

template <class C, int Dof>
concept TrajectoryCost =
    requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> out) {
      { c.evaluate(x, dt, out) };
    };

template <class C, int Dof>
concept DifferentiableCost =
    TrajectoryCost<C, Dof> &&
    requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> g) {
      { c.gradient(x, dt, g) } -> std::convertible_to<double>;
    };

template <class C, int Dof>
concept FeatureCost =
    TrajectoryCost<C, Dof> &&
    requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) {
      { c.feature_count() } -> std::convertible_to<Index>;
      { c.features(x, dt, f) };
    };

}  // namespace motif
