// Arm motion planning with STOMP or CHOMP (seed sec 3.4) for any RobotModel: the cost of eq
// 3.29 - obstacles (eq 3.30), a task constraint (eqs 3.31-3.32), torques (eq 3.34) and joint
// limits (eq 3.35) with runtime weights, plus the acceleration control cost - from a straight
// line in joint space (or a warm start), stopping a few iterations after the first valid plan
// as the original did. It is a configuration of the generic motif::plan (plan.hpp).
//
// What a valid plan is, is said explicitly (ArmValidity), not inferred from the weights, so
// that learned weights (set_weights with any finite vector) leave the test alone: by default
// no body sphere comes within the clearance of an obstacle (by the distance field) and every
// waypoint is within the joint limits; with `constraint` set, every |violation| is within the
// tolerance too. An exact check (FCL, at fine interpolation) belongs to the caller: see
// collision/scene.hpp.
//
// Endpoints: a start or goal outside the joint limits is a broken precondition
// (std::invalid_argument naming it); one that the validity test rejects (too close to an
// obstacle, or violating the constraint) cannot lead to a valid plan, so plan_*() returns
// Status::Infeasible at once, without iterating.
#pragma once

#include <string_view>
#include <utility>
#include <vector>

#include "motif/concepts/distance_field.hpp"
#include "motif/concepts/robot_model.hpp"
#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
#include "motif/costs/joint_limits.hpp"
#include "motif/costs/obstacle.hpp"
#include "motif/costs/projected.hpp"
#include "motif/costs/task_constraint.hpp"
#include "motif/costs/torque.hpp"
#include "motif/costs/weighted_sum.hpp"
#include "motif/planning/plan.hpp"
#include "motif/robot/body.hpp"
#include "motif/trajopt/problem.hpp"

namespace motif {

/// Weights of the terms of eq 3.29 (the control cost has Problem::control_weight).
struct ArmCostWeights {
  double obstacle = 1.0;
  double constraint = 0.0;
  double torque = 0.0;
  double joint_limits = 1.0;
};

/// The planner's test of a valid plan.
struct ArmValidity {
  bool clearance = true;     ///< every sphere clear of obstacles by the clearance (distance field)
  bool joint_limits = true;  ///< every waypoint within the limits
  bool constraint = false;   ///< every |violation| within constraint_tolerance
};

struct ArmPlanningParameters {
  double clearance = 0.04;  ///< eps of eq 3.30 (m)
  double duration = 5.0;    ///< s
  Index waypoints = 100;
  Smoothness smoothness{0.0, 1.0, 0.0};  ///< squared accelerations, as the seed
  double control_weight = 1e-4;
  ArmCostWeights weights{};
  ArmValidity validity{};
  double constraint_tolerance = 0.2;  ///< rad, for the seed's upright gripper
  double constraint_deadband = 0.0;   ///< violations below this cost nothing (0: eq 3.32)
  int extra_iterations = 20;          ///< run on after the first valid plan (original STOMP)
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);

  void validate(std::string_view where) const {
    detail::require_non_negative(where, "params.clearance", clearance);
    detail::require_positive(where, "params.duration", duration);
    detail::require_in_range(where, "params.waypoints", static_cast<double>(waypoints), 3.0, 1e7);
    detail::require_non_negative(where, "params.control_weight", control_weight);
    for (const auto& [name, w] : {std::pair<std::string_view, double>{"params.weights.obstacle", weights.obstacle},
                                  {"params.weights.constraint", weights.constraint},
                                  {"params.weights.torque", weights.torque},
                                  {"params.weights.joint_limits", weights.joint_limits}})
      if (!std::isfinite(w)) detail::fail_argument(where, name, "must be finite, got " + detail::describe(w));
    detail::require_positive(where, "params.constraint_tolerance", constraint_tolerance);
    detail::require_non_negative(where, "params.constraint_deadband", constraint_deadband);
    detail::require_at_least(where, "params.extra_iterations", extra_iterations, 0);
    detail::require_finite(where, "params.gravity", gravity);
  }
};

/// What plan_stomp / plan_chomp return.
template <int Dof>
using ArmPlan = Plan<Dof>;

template <class Robot, DistanceField Field, class Violation = UprightViolation<Robot>>
class ArmPlanner {
  static_assert(detail::explain_dynamics_model<Robot>(), "motif::ArmPlanner: the robot must be a DynamicsModel");

 public:
  static constexpr int Dof = Robot::compile_time_dof;
  using Cost = SignedWeightedSum<Dof, ObstacleCost<Robot, Field>, TaskConstraintCost<Dof, Violation>, TorqueCost<Robot>,
                                 JointLimitCost<Dof>>;
  static constexpr std::string_view where = "motif::ArmPlanner";

  /// `field` is held by reference and must outlive the planner.
  ArmPlanner(const Robot& robot, std::vector<BodySphere> spheres, const Field& field, Violation violation,
             const ArmPlanningParameters& params = {})
      : robot_((validate_model(robot, where), robot)),
        params_((params.validate(where), params)),
        cost_(weight_vector(params.weights),
              ObstacleCost<Robot, Field>(robot, std::move(spheres), field, params.clearance),
              TaskConstraintCost<Dof, Violation>(std::move(violation), robot.dof(), params.constraint_deadband),
              TorqueCost<Robot>(robot, params.gravity),
              JointLimitCost<Dof>(robot.lower_limits(), robot.upper_limits())),
        workspace_(cost_.make_workspace()) {}
  ArmPlanner(const Robot&, std::vector<BodySphere>, Field&&, Violation, const ArmPlanningParameters& = {}) = delete;

  const Cost& cost() const noexcept { return cost_; }
  const ArmPlanningParameters& parameters() const noexcept { return params_; }

  /// Changes the term weights; the validity test stays as it is.
  void set_weights(const ArmCostWeights& w) {
    cost_.set_weights(weight_vector(w));
    params_.weights = w;
  }
  /// Weights as a vector in the cost's feature order (obstacle, constraint, torque,
  /// joint_limits): e.g. learned by inverse RL, of any sign.
  void set_weights(const Eigen::VectorXd& w) {
    cost_.set_weights(w);
    params_.weights = {w(0), w(1), w(2), w(3)};
  }
  void set_validity(const ArmValidity& v) { params_.validity = v; }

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

  /// The planner's test of a trajectory (Dof x T, endpoints included). Not thread-safe (it
  /// uses the planner's own workspace); valid(x, ws) is, with a workspace per thread.
  bool valid(const Trajectory<Dof>& x) const { return valid(x, workspace_); }
  bool valid(const Trajectory<Dof>& x, typename Cost::Workspace& ws) const {
    const ArmValidity& v = params_.validity;
    if (v.joint_limits && !cost_.template term<3>().within(x)) return false;
    if (v.constraint &&
        !(cost_.template term<1>().max_violation(x, std::get<1>(ws.terms)) <= params_.constraint_tolerance))
      return false;
    return !v.clearance || cost_.template term<0>().clear(x, std::get<0>(ws.terms));
  }

  template <class Executor = SequentialExecutor>
  ArmPlan<Dof> plan_stomp(const JointVector<Dof>& start, const JointVector<Dof>& goal, const StompParameters& stomp,
                          std::uint64_t seed, Executor&& executor = {}) const {
    return run(start, goal, StompPlanner{stomp, seed, params_.extra_iterations}, nullptr, executor);
  }
  /// From a warm start (Dof x (N + 2), endpoints equal to start and goal).
  template <class Executor = SequentialExecutor>
  ArmPlan<Dof> plan_stomp(const Trajectory<Dof>& initial, const StompParameters& stomp, std::uint64_t seed,
                          Executor&& executor = {}) const {
    return run(initial.col(0), initial.col(initial.cols() - 1), StompPlanner{stomp, seed, params_.extra_iterations},
               &initial, executor);
  }

  /// STOMP with every rollout and mean passed through `projection` (callable on a
  /// Trajectory<Dof>&, endpoints left alone, thread-safe), e.g. UprightProjection: the
  /// constraint then holds at every waypoint and exploration follows it.
  template <class Projection, class Executor = SequentialExecutor>
  ArmPlan<Dof> plan_stomp_projected(const JointVector<Dof>& start, const JointVector<Dof>& goal,
                                    const StompParameters& stomp, std::uint64_t seed, const Projection& projection,
                                    Executor&& executor = {}) const {
    const WithProjection<Dof, Cost, Projection> projected(cost_, projection);
    return run(start, goal, StompPlanner{stomp, seed, params_.extra_iterations}, nullptr, executor, projected);
  }

  template <class Executor = SequentialExecutor>
  ArmPlan<Dof> plan_chomp(const JointVector<Dof>& start, const JointVector<Dof>& goal, const ChompParameters& chomp,
                          Executor&& executor = {}) const {
    return run(start, goal, ChompPlanner{chomp, params_.extra_iterations}, nullptr, executor);
  }

 private:
  static Eigen::VectorXd weight_vector(const ArmCostWeights& w) {
    Eigen::VectorXd v(4);
    v << w.obstacle, w.constraint, w.torque, w.joint_limits;
    return v;
  }

  template <class Optimiser, class Executor>
  ArmPlan<Dof> run(const JointVector<Dof>& start, const JointVector<Dof>& goal, const Optimiser& optimiser,
                   const Trajectory<Dof>* initial, Executor& executor) const {
    return run(start, goal, optimiser, initial, executor, cost_);
  }
  template <class Optimiser, class Executor, class PlanCost>
  ArmPlan<Dof> run(const JointVector<Dof>& start, const JointVector<Dof>& goal, const Optimiser& optimiser,
                   const Trajectory<Dof>* initial, Executor& executor, const PlanCost& plan_cost) const {
    const JointVector<Dof> lo = robot_.lower_limits(), hi = robot_.upper_limits();
    for (const auto& [name, q] :
         {std::pair<std::string_view, const JointVector<Dof>*>{"start", &start}, {"goal", &goal}}) {
      detail::require_size(where, name, q->size(), robot_.dof());
      detail::require_finite(where, name, *q);
      if ((q->array() < lo.array()).any() || (q->array() > hi.array()).any())
        detail::fail_argument(where, name, "lies outside the joint limits");
    }
    const Problem<Dof> p = problem(start, goal);
    typename Cost::Workspace ws = cost_.make_workspace();
    Trajectory<Dof> ends(start.size(), 2);
    ends << start, goal;
    if (!valid(ends, ws)) {  // a fixed endpoint fails the test: no plan can pass it
      ArmPlan<Dof> plan;
      plan.status = Status::Infeasible;
      plan.trajectory = initial ? *initial : p.minimum_control();
      return plan;
    }
    // With only obstacles and limits weighted (positively) and tested, a valid mean has zero
    // state cost at every column: a free first test that spares most full checks.
    const ArmCostWeights& w = params_.weights;
    const ArmValidity& v = params_.validity;
    const bool zero_when_valid = w.constraint == 0.0 && w.torque == 0.0 && w.obstacle > 0.0 && w.joint_limits > 0.0 &&
                                 v.clearance && v.joint_limits;
    auto is_valid = [this, zero_when_valid, &ws](const IterationInfo<Dof>& info) {
      if (zero_when_valid && info.state_costs && !info.state_costs->isZero(0.0)) return false;
      return valid(info.trajectory, ws);
    };
    return motif::plan(p, plan_cost, optimiser, is_valid, initial ? *initial : p.minimum_control(), executor);
  }

  Robot robot_;
  ArmPlanningParameters params_;
  Cost cost_;
  mutable typename Cost::Workspace workspace_;  // for valid(x) alone
};

}  // namespace motif
