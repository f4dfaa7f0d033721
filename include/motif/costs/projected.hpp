// A cost with a projection: any TrajectoryCost, seen through a reference, plus a project()
// hook (concepts/trajectory_cost.hpp) that STOMP, CHOMP and PI2 apply to every rollout and
// iterate. For example a planner's weighted cost plus UprightProjection
// (costs/task_constraint.hpp), so that the optimiser explores along a task constraint.
#pragma once

#include <Eigen/Core>
#include <utility>

#include "motif/concepts/trajectory_cost.hpp"
#include "motif/core/types.hpp"

namespace motif {

/// `cost` is held by reference and must outlive this object. Projection: callable as
/// projection(x) with x a Trajectory<Dof>&, leaving the endpoint columns alone, safe to call
/// from several threads at once.
template <int Dof, class Cost, class Projection>
class WithProjection {
 public:
  using Workspace = workspace_t<Cost>;

  WithProjection(const Cost& cost, Projection projection) : cost_(cost), projection_(std::move(projection)) {}
  WithProjection(Cost&&, Projection) = delete;

  Workspace make_workspace() const { return make_workspace_for(cost_); }

  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> c, Workspace& ws) const {
    evaluate_cost<Dof>(cost_, x, dt, c, ws);
  }
  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> c) const {
    Workspace ws = make_workspace();
    evaluate(x, dt, c, ws);
  }

  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> g, Workspace& ws) const requires
      requires(const Cost& c) {
    c.gradient(x, dt, g, ws);
  }
  { return cost_.gradient(x, dt, g, ws); }
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> g) const requires
      requires(const Cost& c) {
    c.gradient(x, dt, g);
  }
  { return cost_.gradient(x, dt, g); }

  void project(Trajectory<Dof>& x) const { projection_(x); }

  const Cost& cost() const noexcept { return cost_; }
  const Projection& projection() const noexcept { return projection_; }

 private:
  const Cost& cost_;
  Projection projection_;
};

}  // namespace motif
