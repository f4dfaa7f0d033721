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
// Scratch memory. A cost that needs scratch (forward kinematics, per-column buffers)
// declares it instead of hiding it in statics:
//   using Workspace = ...;
//   Workspace make_workspace() const;
//   void evaluate(x, dt, cost, Workspace& ws) const;      // and gradient / features with ws
// The optimisers keep one workspace per worker and pass it in; the call then allocates
// nothing once the workspace has seen the trajectory's size. evaluate_cost(cost, x, dt,
// out, ws) below calls whichever form a cost has. A cost with a workspace may also offer
// the plain form (it then makes a workspace per call) for one-off use.
//
// A DifferentiableCost also has
//   double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const;
// (or with a trailing Workspace&) returning the summed cost and writing its gradient with
// respect to every entry of x.
//
// A FeatureCost also has
//   Index feature_count() const;
//   void features(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) const;
// (or with a trailing Workspace&) writing its unweighted terms per column
// (feature_count() x (N + 2)), so that inverse RL learns exactly the weights that the
// planner then uses. Invariant: evaluate(x) summed over columns equals w . (features(x)
// summed over columns) for the cost's weights w (costs/weighted_sum.hpp).
//
// Projection. A cost may have `void project(Trajectory<Dof>& x) const`, which STOMP, CHOMP
// and PI2 call after sampling and after each update to bring an iterate back to where the
// cost is defined (joint limits, a quaternion's norm). It must leave the two endpoint columns
// alone.
#pragma once

#include <Eigen/Core>
#include <concepts>

#include "motif/core/types.hpp"

namespace motif {

/// The workspace of a cost that needs none.
struct NoWorkspace {};

template <class C>
concept HasWorkspace = requires(const C& c) {
  typename C::Workspace;
  { c.make_workspace() } -> std::same_as<typename C::Workspace>;
};

namespace detail {
template <class C>
struct workspace_of {
  using type = NoWorkspace;
};
template <HasWorkspace C>
struct workspace_of<C> {
  using type = typename C::Workspace;
};
}  // namespace detail

/// C::Workspace, or NoWorkspace for a cost without one.
template <class C>
using workspace_t = typename detail::workspace_of<C>::type;

template <class C>
workspace_t<C> make_workspace_for(const C& cost) {
  if constexpr (HasWorkspace<C>)
    return cost.make_workspace();
  else
    return {};
}

template <class C, int Dof>
concept TrajectoryCost = requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> out) {
  {c.evaluate(x, dt, out)};
}
|| (HasWorkspace<C> && requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> out,
                                workspace_t<C>& ws) { {c.evaluate(x, dt, out, ws)}; });

template <class C, int Dof>
concept DifferentiableCost = TrajectoryCost<C, Dof> &&(requires(const C& c, const Trajectory<Dof>& x, double dt,
                                                                Eigen::Ref<Trajectory<Dof>> g) {
  { c.gradient(x, dt, g) } -> std::convertible_to<double>;
} || (HasWorkspace<C> &&
      requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> g, workspace_t<C>& ws) {
        { c.gradient(x, dt, g, ws) } -> std::convertible_to<double>;
      }));

template <class C, int Dof>
concept FeatureCost = TrajectoryCost<C, Dof> && requires(const C& c) {
  { c.feature_count() } -> std::convertible_to<Index>;
} &&(requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) {
  {c.features(x, dt, f)};
} || (HasWorkspace<C> && requires(const C& c, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f,
                                  workspace_t<C>& ws) { {c.features(x, dt, f, ws)}; }));

/// Per-column cost of x into `out`, with the cost's workspace if it has one.
template <int Dof, class C>
void evaluate_cost(const C& cost, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> out,
                   workspace_t<C>& ws) {
  if constexpr (requires { cost.evaluate(x, dt, out, ws); })
    cost.evaluate(x, dt, out, ws);
  else
    cost.evaluate(x, dt, out);
}

/// Summed cost of x; its gradient by every entry of x into `grad`.
template <int Dof, class C>
double cost_gradient(const C& cost, const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad,
                     workspace_t<C>& ws) {
  if constexpr (requires { cost.gradient(x, dt, grad, ws); })
    return cost.gradient(x, dt, grad, ws);
  else
    return cost.gradient(x, dt, grad);
}

/// Unweighted features of x (feature_count() x columns) into `f`.
template <int Dof, class C>
void cost_features(const C& cost, const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f,
                   workspace_t<C>& ws) {
  if constexpr (requires { cost.features(x, dt, f, ws); })
    cost.features(x, dt, f, ws);
  else
    cost.features(x, dt, f);
}

/// Calls cost.project(x) when the cost has that hook; otherwise leaves x alone.
template <class C, class T>
void project_iterate(const C& cost, T& x) {
  if constexpr (requires { cost.project(x); }) cost.project(x);
}

}  // namespace motif
