// The optimiser and cost seams of issue 10 (sections 3 and 4): constructors that do not
// evaluate, reset on a new problem reusing buffers, the projection hook, several callbacks
// with begin/iteration/end, PI2's solve, weighted sums of multi-row terms with signed weights
// reached by name and type, the control cost as a feature, and the generic planner's explicit
// validity and warm start.
#include <gtest/gtest.h>

#include <atomic>
#include <motif/motif.hpp>

#include "test_helpers.hpp"
#include "test_models.hpp"

using motif::Index;

namespace {

// Counts its evaluations; a workspace counts how often it was made.
struct Counting {
  motif::test::QuadraticCost<2> inner;
  mutable std::atomic<int> evaluations{0};
  mutable std::atomic<int> workspaces{0};
  struct Workspace {
    int uses = 0;
  };
  Workspace make_workspace() const {
    ++workspaces;
    return {};
  }
  void evaluate(const motif::Trajectory<2>& x, double dt, Eigen::Ref<Eigen::VectorXd> c, Workspace& ws) const {
    ++evaluations;
    ++ws.uses;
    inner.evaluate(x, dt, c);
  }
};

// Keeps the second coordinate at or below 0.3: a projection.
struct Capped {
  motif::test::QuadraticCost<2> inner;
  void evaluate(const motif::Trajectory<2>& x, double dt, Eigen::Ref<Eigen::VectorXd> c) const {
    inner.evaluate(x, dt, c);
  }
  double gradient(const motif::Trajectory<2>& x, double dt, Eigen::Ref<motif::Trajectory<2>> g) const {
    return inner.gradient(x, dt, g);
  }
  void project(motif::Trajectory<2>& x) const {
    for (Index t = 1; t + 1 < x.cols(); ++t) x(1, t) = std::min(x(1, t), 0.3);
  }
};

motif::Problem<2> line_problem(Eigen::Vector2d goal = {1, 1}) {
  return {.start = {0, 0}, .goal = goal, .waypoints = 20, .control_weight = 1e-3};
}

}  // namespace

TEST(Seams, ConstructorsDoNotEvaluateTheCost) {
  const motif::Problem<2> p = line_problem();
  Counting cost{{p.straight_line(), 1.0}};
  motif::Stomp<2, Counting> stomp(p, cost);
  motif::ChompParameters cp;
  cp.gradient = motif::GradientSource::FiniteDifference;
  motif::Chomp<2, Counting> chomp(p, cost, cp);
  EXPECT_EQ(cost.evaluations, 0);
  EXPECT_TRUE(stomp.step());  // the first step evaluates the initial mean, then iterates
  EXPECT_GT(cost.evaluations, 0);
}

TEST(Seams, ResetOnANewProblemReusesTheWorkspaces) {
  const motif::Problem<2> p = line_problem();
  Counting cost{{p.straight_line(), 1.0}};
  motif::StompParameters sp;
  sp.max_iterations = 5;
  motif::Stomp<2, Counting> stomp(p, cost, sp);
  const auto first = stomp.solve(p.straight_line(), 1);
  const int made = cost.workspaces;
  const motif::Problem<2> q = line_problem({1.0, -0.5});
  stomp.reset(q, q.straight_line(), 1);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(stomp.step());
  EXPECT_EQ(cost.workspaces, made) << "no new workspace for a problem of the same size";
  EXPECT_EQ(stomp.trajectory().col(stomp.trajectory().cols() - 1), q.goal);
  // The same problem again reproduces the first run bit for bit.
  stomp.reset(p, p.straight_line(), 1);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(stomp.step());
  EXPECT_EQ(stomp.trajectory(), first.trajectory);
}

TEST(Seams, ProjectionHookKeepsEveryIterateFeasible) {
  const motif::Problem<2> p = line_problem();
  motif::Trajectory<2> target = p.straight_line();
  target.row(1).array() += 0.5;  // pulls above the cap
  const Capped cost{{target, 1.0}};
  motif::StompParameters sp;
  sp.max_iterations = 20;
  motif::Stomp<2, Capped> stomp(p, cost, sp);
  double worst = -1.0;
  auto watch = [&](const motif::IterationInfo<2>& info) {
    worst = std::max(worst, info.trajectory.middleCols(1, p.waypoints).row(1).maxCoeff());
  };
  stomp.solve(p.straight_line(), 2, motif::SequentialExecutor{}, watch);
  for (const auto& r : stomp.rollouts()) EXPECT_LE(r.middleCols(1, p.waypoints).row(1).maxCoeff(), 0.3);
  EXPECT_LE(worst, 0.3);
  EXPECT_GT(worst, 0.25) << "the cost does push against the cap";
  motif::ChompParameters cp;
  cp.max_iterations = 20;
  cp.step_size = 0.05;
  motif::Chomp<2, Capped> chomp(p, cost, cp);
  EXPECT_LE(chomp.solve(p.straight_line()).trajectory.middleCols(1, p.waypoints).row(1).maxCoeff(), 0.3);
}

namespace {
struct Recorder {
  int begins = 0, iterations = 0, ends = 0, stop_at = -1;
  void begin(const motif::IterationInfo<2>& info) { begins += info.iteration == 0; }
  motif::Control iteration(const motif::IterationInfo<2>& info) {
    ++iterations;
    return info.iteration == stop_at ? motif::Control::Stop : motif::Control::Continue;
  }
  void end(const motif::Result<2>& r) { ends += r.status != motif::Status::NotRun; }
};
}  // namespace

TEST(Seams, SeveralCallbacksEachSeeEveryEvent) {
  const motif::Problem<2> p = line_problem();
  const motif::test::QuadraticCost<2> cost{p.straight_line(), 1.0};
  motif::StompParameters sp;
  sp.max_iterations = 30;
  motif::Stomp<2, motif::test::QuadraticCost<2>> stomp(p, cost, sp);
  Recorder a, b;
  b.stop_at = 7;
  int plain = 0;
  auto counter = [&](const motif::IterationInfo<2>&) { ++plain; };
  const auto r = stomp.solve(p.straight_line(), 3, motif::SequentialExecutor{}, motif::callbacks(a, b, counter));
  EXPECT_EQ(r.status, motif::Status::Cancelled);
  EXPECT_EQ(r.iterations, 7);
  for (const Recorder* x : {&a, &b}) {
    EXPECT_EQ(x->begins, 1);
    EXPECT_EQ(x->iterations, 7);
    EXPECT_EQ(x->ends, 1);
  }
  EXPECT_EQ(plain, 7);
}

TEST(Seams, Pi2SolveHasTheOptimisersShape) {
  struct Task {
    void run(const Eigen::MatrixXd& theta, motif::Xoshiro256&, Eigen::Ref<Eigen::VectorXd> c) const {
      c.setZero();  // timestep t is governed by parameter t (an identity basis)
      for (Index t = 0; t < theta.cols(); ++t) c(t) = (theta.col(t).array() - 1.0).square().sum();
    }
  };
  const Task task;
  motif::Pi2Parameters pp;
  pp.max_iterations = 40;
  pp.noise = motif::Pi2Noise::Shaped;
  motif::Pi2<Task> pi2(Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(4, 4), task, pp);
  int seen = 0;
  auto stop_at_30 = [&](const motif::Pi2IterationInfo& info) {
    ++seen;
    return info.iteration == 30 ? motif::Control::Stop : motif::Control::Continue;
  };
  const motif::Pi2Result r = pi2.solve(Eigen::MatrixXd::Zero(2, 4), 9, motif::SequentialExecutor{}, stop_at_30);
  EXPECT_EQ(r.status, motif::Status::Cancelled);
  EXPECT_EQ(r.iterations, 30);
  EXPECT_EQ(seen, 30);
  ASSERT_EQ(r.rollout_cost_history.size(), 30u);
  EXPECT_LT(r.rollout_cost_history.back(), 0.2 * r.rollout_cost_history.front());
  motif::ThreadPool pool(2);
  EXPECT_EQ(pi2.solve(Eigen::MatrixXd::Zero(2, 4), 9, pool, stop_at_30).theta, r.theta);
}

namespace {
// A term of three feature rows: x, y and x*y summed over... per column.
struct ThreeRows {
  static constexpr std::string_view name() { return "poly"; }
  Index feature_count() const { return 3; }
  std::vector<std::string> feature_names() const { return {"x", "y", "xy"}; }
  void features(const motif::Trajectory<2>& x, double, Eigen::Ref<Eigen::MatrixXd> f) const {
    f.row(0) = x.row(0);
    f.row(1) = x.row(1);
    f.row(2) = x.row(0).cwiseProduct(x.row(1));
  }
};
}  // namespace

TEST(Seams, WeightedSumOfMultiRowTermsWithNamesAndSignedWeights) {
  const motif::Problem<2> p = line_problem();
  const motif::PathCost2D path(motif::CostMap2D::named("SADDLE"));
  using Sum = motif::SignedWeightedSum<2, motif::PathCost2D, ThreeRows, motif::ControlTerm<2>>;
  Sum sum(Eigen::Vector<double, 5>(1.0, -2.0, 0.5, 3.0, 1e-3), path, ThreeRows{},
          motif::ControlTerm<2>(p.control_cost()));
  EXPECT_EQ(sum.feature_count(), 5);
  EXPECT_EQ(sum.feature_names(), (std::vector<std::string>{"term0", "poly.x", "poly.y", "poly.xy", "control"}));
  EXPECT_EQ(sum.weight("poly.y"), 0.5);
  sum.set_weight("poly.y", -4.0);
  EXPECT_EQ(sum.weights()(2), -4.0);
  EXPECT_THROW(sum.set_weight("nope", 1.0), std::invalid_argument);
  EXPECT_EQ(sum.feature_offset<motif::ControlTerm<2>>(), 4);
  EXPECT_EQ(&sum.term<ThreeRows>(), &sum.term<1>());
  // evaluate = w . features per column, and the control feature is J_u.
  const motif::Trajectory<2> x = p.straight_line();
  auto ws = sum.make_workspace();
  Eigen::VectorXd c(x.cols());
  Eigen::MatrixXd f(5, x.cols());
  sum.evaluate(x, p.dt(), c, ws);
  sum.features(x, p.dt(), f, ws);
  EXPECT_LT((c - f.transpose() * sum.weights()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(f.row(4).sum(), p.control_cost().value(x), 1e-12);
  // The default policy rejects negative weights and names the entry.
  using Plain = motif::WeightedSum<2, motif::PathCost2D, ThreeRows>;
  try {
    Plain bad(Eigen::Vector4d(1, 1, -1, 1), path, ThreeRows{});
    ADD_FAILURE() << "a negative weight was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry 2"), std::string::npos) << e.what();
  }
}

TEST(Seams, GenericPlanTakesAnExplicitValidityAndAWarmStart) {
  const motif::Problem<2> p = line_problem();
  motif::Trajectory<2> target = p.straight_line();
  target.row(1).array() += 0.4;
  const motif::test::QuadraticCost<2> cost{target, 1.0};
  // Valid: the middle waypoint within 0.05 of its target.
  auto valid = [&](const motif::Trajectory<2>& x) { return (x.col(11) - target.col(11)).norm() < 0.05; };
  motif::StompParameters sp;
  sp.max_iterations = 300;
  const motif::Plan<2> cold = motif::plan(p, cost, motif::StompPlanner{sp, 4, 5}, valid, p.straight_line());
  ASSERT_TRUE(cold.valid);
  EXPECT_EQ(cold.iterations, cold.iterations_to_valid + 5);
  // From the cold plan's answer the test passes at once.
  const motif::Plan<2> warm = motif::plan(p, cost, motif::StompPlanner{sp, 4, 0, true}, valid, cold.trajectory);
  EXPECT_TRUE(warm.valid);
  EXPECT_EQ(warm.iterations_to_valid, 0);
  EXPECT_EQ(warm.iterations, 1);
  // A validity that is never met: no valid plan, the budget used up.
  sp.max_iterations = 20;
  const motif::Plan<2> never = motif::plan(
      p, cost, motif::StompPlanner{sp, 4}, [](const motif::Trajectory<2>&) { return false; }, p.straight_line());
  EXPECT_FALSE(never.valid);
  EXPECT_EQ(never.status, motif::Status::MaxIterations);
  // CHOMP through the same door.
  motif::ChompParameters cp;
  cp.step_size = 0.05;
  cp.max_iterations = 500;
  EXPECT_TRUE(motif::plan(p, cost, motif::ChompPlanner{cp}, valid, p.straight_line()).valid);
}

TEST(Seams, ArmPlannerValidityDoesNotFollowLearnedWeights) {
  const auto arm = motif::test::planar_arm();
  const motif::test::BallField field{Eigen::Vector3d(1.0, 0.0, 0.0), 0.15};
  motif::ArmPlanningParameters params;
  params.waypoints = 30;
  motif::ArmPlanner<motif::SerialChain<3>, motif::test::BallField> planner(
      arm, motif::test::planar_arm_spheres(), field, motif::UprightViolation<motif::SerialChain<3>>(arm, 1, {}),
      params);
  const auto line =
      planner.problem(Eigen::Vector3d(-1.0, 0.5, 0.5), Eigen::Vector3d(1.0, -0.5, -0.5)).minimum_control();
  ASSERT_FALSE(planner.valid(line));
  // A learned vector with a negative obstacle weight changes the cost, not the test.
  planner.set_weights(Eigen::Vector4d(-1.0, 0.0, 0.0, 1.0));
  EXPECT_EQ(planner.cost().weight("obstacle"), -1.0);
  EXPECT_FALSE(planner.valid(line));
  planner.set_validity({.clearance = false, .joint_limits = true, .constraint = false});
  EXPECT_TRUE(planner.valid(line));
}
