// Arm motion planning with STOMP or CHOMP (seed sec 3.4): the cost of eq 3.29 - obstacles
// (eq 3.30), a task constraint (eqs 3.31-3.32), torques (eq 3.34) and joint limits (eq 3.35)
// with runtime weights, plus the acceleration control cost - from a straight line in joint
// space, stopping a few iterations after the first valid plan as the original did.
//
// A plan is valid for the planner when no body sphere comes within the clearance of an
// obstacle (by the distance field), every waypoint is within the joint limits, and, when the
// constraint is weighted, every |violation| is within the tolerance. An exact check (FCL, at
// fine interpolation) belongs to the caller: see collision/scene.hpp.
//
// Endpoints: a start or goal outside the joint limits is a broken precondition
// (std::invalid_argument naming it); one that the planner's validity test rejects (too close
// to an obstacle, or violating the constraint) cannot lead to a valid plan, so plan_*()
// returns Status::Infeasible at once, without iterating.
#pragma once

#include <chrono>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/concepts/distance_field.hpp"
#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
#include "motif/costs/joint_limits.hpp"
#include "motif/costs/obstacle.hpp"
#include "motif/costs/task_constraint.hpp"
#include "motif/costs/torque.hpp"
#include "motif/costs/weighted_sum.hpp"
#include "motif/robot/body.hpp"
#include "motif/robot/chain.hpp"
#include "motif/trajopt/chomp.hpp"
#include "motif/trajopt/problem.hpp"
#include "motif/trajopt/stomp.hpp"
#include "motif/trajopt/stop_after_valid.hpp"

namespace motif {

/// Weights of the terms of eq 3.29 (the control cost has Problem::control_weight).
struct ArmCostWeights {
  double obstacle = 1.0;
  double constraint = 0.0;  ///< > 0: the constrained planner (and the tolerance test applies)
  double torque = 0.0;
  double joint_limits = 1.0;
};

struct ArmPlanningParameters {
  double clearance = 0.04;      ///< eps of eq 3.30 (m)
  double duration = 5.0;        ///< s
  Index waypoints = 100;
  Smoothness smoothness{0.0, 1.0, 0.0};  ///< squared accelerations, as the seed
  double control_weight = 1e-4;
  ArmCostWeights weights{};
  double constraint_tolerance = 0.2;  ///< rad, for the seed's upright gripper
  double constraint_deadband = 0.0;   ///< violations below this cost nothing (0: eq 3.32)
  int extra_iterations = 20;          ///< run on after the first valid plan (original STOMP)
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);

  void validate(std::string_view where) const {
    detail::require_non_negative(where, "params.clearance", clearance);
    detail::require_positive(where, "params.duration", duration);
    detail::require_at_least(where, "params.waypoints", waypoints, 3);
    detail::require_non_negative(where, "params.control_weight", control_weight);
    detail::require_non_negative(where, "params.weights.obstacle", weights.obstacle);
    detail::require_non_negative(where, "params.weights.constraint", weights.constraint);
    detail::require_non_negative(where, "params.weights.torque", weights.torque);
    detail::require_non_negative(where, "params.weights.joint_limits", weights.joint_limits);
    detail::require_positive(where, "params.constraint_tolerance", constraint_tolerance);
    detail::require_non_negative(where, "params.constraint_deadband", constraint_deadband);
    detail::require_at_least(where, "params.extra_iterations", extra_iterations, 0);
  }
};

template <int Dof>
struct ArmPlan {
  Status status = Status::MaxIterations;  ///< of the optimiser run, or Infeasible
  bool valid = false;                     ///< a valid plan was found (by the planner's test)
  Trajectory<Dof> trajectory;             ///< the lowest-cost valid plan, else the final one
  int iterations = 0;                     ///< iterations run
  int iterations_to_valid = -1;           ///< first valid iteration (-1: none)
  double seconds_to_valid = 0.0;          ///< wall time to it
  double seconds = 0.0;                   ///< wall time of the whole run
  std::vector<double> cost_history;
};

template <int Dof, DistanceField Field, class Violation = UprightViolation<Dof>>
class ArmPlanner {
 public:
  using Cost = WeightedSum<Dof, ObstacleCost<Dof, Field>, TaskConstraintCost<Dof, Violation>, TorqueCost<Dof>,
                           JointLimitCost<Dof>>;
  static constexpr std::string_view where = "motif::ArmPlanner";

  /// `field` is held by reference and must outlive the planner.
  ArmPlanner(const SerialChain<Dof>& chain, std::vector<BodySphere> spheres, const Field& field, Violation violation,
             const ArmPlanningParameters& params = {})
      : chain_(chain), params_((params.validate(where), params)),
        cost_(weight_vector(params.weights),
              ObstacleCost<Dof, Field>(chain, std::move(spheres), field, params.clearance),
              TaskConstraintCost<Dof, Violation>(std::move(violation), chain.dof(), params.constraint_deadband),
              TorqueCost<Dof>(chain, params.gravity), JointLimitCost<Dof>(chain.lower, chain.upper)) {}

  const Cost& cost() const noexcept { return cost_; }
  const ArmPlanningParameters& parameters() const noexcept { return params_; }

  /// Changes the term weights (e.g. learned by inverse RL).
  void set_weights(const ArmCostWeights& w) {
    params_.weights = w;
    cost_.set_weights(weight_vector(w));
  }

  Problem<Dof> problem(const JointVector<Dof>& start, const JointVector<Dof>& goal) const {
    Problem<Dof> p;
    p.start = start;
    p.goal = goal;
    p.waypoints = params_.waypoints;
    p.duration = params_.duration;
    p.smoothness = params_.smoothness;
    p.control_weight = params_.control_weight;
    return p;
  }

  /// The planner's test of a trajectory (Dof x T, endpoints included).
  bool valid(const Trajectory<Dof>& x) const {
    if (!cost_.template term<3>().within(x)) return false;
    if (params_.weights.constraint > 0.0 && cost_.template term<1>().max_violation(x) > params_.constraint_tolerance)
      return false;
    return cost_.template term<0>().clear(x);
  }

  template <class Executor = SequentialExecutor>
  ArmPlan<Dof> plan_stomp(const JointVector<Dof>& start, const JointVector<Dof>& goal, const StompParameters& stomp,
                          std::uint64_t seed, Executor&& executor = {}) const {
    return run(start, goal, [&](const Problem<Dof>& p, auto& callback) {
      Stomp<Dof, Cost> opt(p, cost_, stomp);
      return opt.solve(p.minimum_control(), seed, executor, callback);
    });
  }

  template <class Executor = SequentialExecutor>
  ArmPlan<Dof> plan_chomp(const JointVector<Dof>& start, const JointVector<Dof>& goal, const ChompParameters& chomp,
                          Executor&& executor = {}) const {
    return run(start, goal, [&](const Problem<Dof>& p, auto& callback) {
      Chomp<Dof, Cost> opt(p, cost_, chomp);
      return opt.solve(p.minimum_control(), executor, callback);
    });
  }

 private:
  static Eigen::VectorXd weight_vector(const ArmCostWeights& w) {
    Eigen::VectorXd v(4);
    v << w.obstacle, w.constraint, w.torque, w.joint_limits;
    return v;
  }

  template <class Solve>
  ArmPlan<Dof> run(const JointVector<Dof>& start, const JointVector<Dof>& goal, Solve&& solve) const {
    for (const auto& [name, q] : {std::pair<std::string_view, const JointVector<Dof>*>{"start", &start}, {"goal", &goal}}) {
      detail::check_configuration(where, name, chain_, *q);
      if ((q->array() < chain_.lower.array()).any() || (q->array() > chain_.upper.array()).any())
        detail::fail_argument(where, name, "lies outside the joint limits");
    }
    const Problem<Dof> p = problem(start, goal);
    ArmPlan<Dof> plan;
    const auto t0 = std::chrono::steady_clock::now();
    Trajectory<Dof> ends(start.size(), 2);
    ends << start, goal;
    if (!valid(ends)) {  // a fixed endpoint fails the test: no plan can pass it
      plan.status = Status::Infeasible;
      plan.trajectory = p.minimum_control();
      return plan;
    }
    // With only obstacles and limits weighted, a valid mean has zero state cost at every
    // column: a free first test that spares most full checks.
    const bool zero_when_valid = params_.weights.constraint == 0.0 && params_.weights.torque == 0.0 &&
                                 params_.weights.obstacle > 0.0 && params_.weights.joint_limits > 0.0;
    auto is_valid = [this, zero_when_valid](const IterationInfo<Dof>& info) {
      if (zero_when_valid && info.state_costs && !info.state_costs->isZero(0.0)) return false;
      return valid(info.trajectory);
    };
    StopAfterValid<Dof, decltype(is_valid)> callback(is_valid, params_.extra_iterations);
    Result<Dof> r = solve(p, callback);
    plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    plan.status = r.status == Status::Cancelled && callback.found() ? Status::Converged : r.status;
    plan.iterations = r.iterations;
    plan.cost_history = std::move(r.cost_history);
    plan.valid = callback.found();
    plan.iterations_to_valid = callback.first_valid_iteration();
    plan.seconds_to_valid = callback.seconds_to_valid();
    plan.trajectory = plan.valid ? callback.best() : std::move(r.trajectory);
    return plan;
  }

  SerialChain<Dof> chain_;
  ArmPlanningParameters params_;
  Cost cost_;
};

}  // namespace motif
