// Bad input tried as a new user would (issue 10, section 5): every case that crashed, passed
// silently or blamed an inner class before the fix, each a test that fails without it.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>
#include <motif/motif.hpp>
#include <string>

#include "message_of.hpp"
#include "test_helpers.hpp"
#include "test_models.hpp"

using motif::Index;

namespace {

using motif::test::message_of;
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// A ball whose field is NaN in a shell around it (a broken or undefined field near obstacles).
struct NanNearBall {
  motif::test::BallField ball;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* g) const {
    const double d = ball.distance(p, g);
    return d < 0.3 ? std::numeric_limits<double>::quiet_NaN() : d;
  }
};

}  // namespace

TEST(BadInput, NanDistanceNeverCountsAsFree) {
  const auto arm = motif::test::planar_arm();
  const NanNearBall field{{Eigen::Vector3d(1.0, 0.0, 0.0), 0.15}};
  motif::ArmPlanningParameters params;
  params.waypoints = 30;
  const motif::ArmPlanner<motif::SerialChain<3>, NanNearBall> planner(
      arm, motif::test::planar_arm_spheres(), field, motif::UprightViolation<motif::SerialChain<3>>(arm, 1, {}),
      params);
  const Eigen::Vector3d start(-1.0, 0.5, 0.5), goal(1.0, -0.5, -0.5);
  const auto line = planner.problem(start, goal).minimum_control();
  EXPECT_FALSE(planner.valid(line)) << "a straight line through a NaN region passed the validity test";
  Eigen::VectorXd c(line.cols());
  planner.cost().term<0>().evaluate(line, 0.1, c);
  EXPECT_TRUE(std::isnan(c.sum()));
  motif::StompParameters stomp;
  stomp.max_iterations = 30;
  const motif::ArmPlan<3> plan = planner.plan_stomp(start, goal, stomp, 1);
  if (plan.valid) {  // then truly clear: by the ball's own distance, every sphere outside it
    motif::ChainData<3> data;
    Eigen::Matrix3Xd centers;
    for (Index t = 0; t < plan.trajectory.cols(); ++t) {
      motif::forward_kinematics(arm, plan.trajectory.col(t), data);
      motif::sphere_centers(arm, data, motif::test::planar_arm_spheres(), centers);
      for (Index s = 0; s < centers.cols(); ++s) EXPECT_GT(field.ball.distance(centers.col(s), nullptr), 0.3);
    }
  }
}

namespace {
// A cost undefined (NaN) where the second coordinate strays more than 0.04 below the line
// y = x (the problem's straight line, which the mean and the target stay near).
struct Undefined {
  motif::test::QuadraticCost<2> inner;
  void evaluate(const motif::Trajectory<2>& x, double dt, Eigen::Ref<Eigen::VectorXd> c) const {
    inner.evaluate(x, dt, c);
    for (Index t = 0; t < x.cols(); ++t)
      if (x(1, t) < x(0, t) - 0.04) c(t) = std::numeric_limits<double>::quiet_NaN();
  }
};
}  // namespace

TEST(BadInput, NanRolloutsGetZeroProbabilityAndTheRunGoesOn) {
  motif::Problem<2> p{.start = {0, 0}, .goal = {0.5, 0.5}, .waypoints = 20, .control_weight = 1e-3};
  Undefined cost{{p.straight_line(), 1.0}};
  motif::StompParameters sp;
  sp.sigma0 = 1.0;
  sp.noise_update = motif::NoiseUpdate::GeometricDecay;
  sp.decay = 1.0;  // constant noise: rollouts keep crossing into the undefined region
  sp.max_iterations = 40;
  motif::Stomp<2, Undefined> stomp(p, cost, sp);
  motif::Trajectory<2> bump = p.straight_line();  // above the line: defined, and costly
  for (Index t = 1; t + 1 < bump.cols(); ++t) bump(1, t) += 0.2 * std::sin(M_PI * double(t) / double(bump.cols() - 1));
  const motif::Result<2> r = stomp.solve(bump, 5);
  EXPECT_GT(r.nonfinite_rollouts, 0u);
  EXPECT_NE(r.status, motif::Status::NonFinite);
  EXPECT_EQ(r.iterations, 40);
  EXPECT_TRUE(std::isfinite(r.cost));
  EXPECT_LT(r.cost, 0.5 * r.cost_history.front());
  // A mean that is itself undefined ends the run with NonFinite.
  motif::Trajectory<2> bad = p.straight_line();
  bad(1, 5) -= 0.5;
  const motif::Result<2> r2 = stomp.solve(bad, 5);
  EXPECT_EQ(r2.status, motif::Status::NonFinite);
  EXPECT_EQ(r2.iterations, 0);
}

TEST(BadInput, ArmPlannerOnADynamicChainWithoutLimits) {
  const auto wam = motif::robots::barrett_wam();
  auto chain = motif::dynamic_chain(wam.chain);
  const motif::test::BallField field{Eigen::Vector3d(2, 0, 0), 0.1};
  auto none = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); };
  for (int size : {0, 3}) {
    chain.lower = Eigen::VectorXd::Constant(size, -1.0);
    chain.upper = Eigen::VectorXd::Constant(size, 1.0);
    const std::string m = message_of([&] {
      motif::ArmPlanner<motif::SerialChain<Eigen::Dynamic>, motif::test::BallField, decltype(none)> planner(
          chain, wam.spheres, field, none);
    });
    EXPECT_TRUE(contains(m, "motif::ArmPlanner") && contains(m, "chain.lower")) << m;
  }
}

TEST(BadInput, Pi2StepBeforeReset) {
  struct Task {
    void run(const Eigen::MatrixXd&, motif::Xoshiro256&, Eigen::Ref<Eigen::VectorXd> c) const { c.setZero(); }
  };
  const Task task;
  motif::Pi2<Task> pi2(Eigen::MatrixXd::Ones(5, 2), Eigen::MatrixXd::Identity(2, 2), task);
  EXPECT_THROW(pi2.step(), std::logic_error);
}

TEST(BadInput, InverseDynamicsWithMissingInertias) {
  auto chain = motif::dynamic_chain(motif::robots::barrett_wam().chain);
  chain.links.pop_back();
  motif::ChainData<Eigen::Dynamic> data;
  Eigen::VectorXd tau(7);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  const std::string m =
      message_of([&] { motif::inverse_dynamics(chain, q, q, q, Eigen::Vector3d(0, 0, -9.81), data, tau); });
  EXPECT_TRUE(contains(m, "chain.links")) << m;
}

TEST(BadInput, VoxelGridWhoseCellCountOverflowsInt) {
  const std::string m =
      message_of([] { motif::VoxelGrid g(Eigen::Vector3d::Zero(), 0.01, Eigen::Vector3i(1 << 11, 1 << 11, 1 << 11)); });
  EXPECT_TRUE(contains(m, "motif::VoxelGrid") && contains(m, "size")) << m;
}

TEST(BadInput, SphereOnALinkTheChainDoesNotHave) {
  const auto wam = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  motif::forward_kinematics(wam.chain, wam.home, data);
  Eigen::Matrix3Xd c;
  const std::string m = message_of([&] {
    motif::sphere_centers(wam.chain, data, {{9, Eigen::Vector3d::Zero(), 0.1}}, c);
  });
  EXPECT_TRUE(contains(m, "spheres[0].link")) << m;
}

TEST(BadInput, Pi2UpdateWithACostMatrixNarrowerThanTheNoise) {
  const Eigen::MatrixXd basis = Eigen::MatrixXd::Ones(5, 2), r = Eigen::MatrixXd::Identity(2, 2);
  const std::vector<Eigen::MatrixXd> noise(4, Eigen::MatrixXd::Zero(1, 2));
  Eigen::MatrixXd update;
  const std::string m = message_of([&] {
    motif::pi2_update(basis, r, r, Eigen::MatrixXd::Zero(1, 2), noise, Eigen::MatrixXd::Zero(6, 3), {}, update);
  });
  EXPECT_TRUE(contains(m, "costs")) << m;
}

TEST(BadInput, OwlqnObjectiveThatResizesItsGradient) {
  auto f = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = Eigen::VectorXd::Ones(x.size() + 3);
    return x.squaredNorm();
  };
  const std::string m = message_of([&] { motif::minimize_l1(f, Eigen::VectorXd::Ones(4), Eigen::VectorXd::Zero(4)); });
  EXPECT_TRUE(contains(m, "motif::minimize_l1") && contains(m, "'f'")) << m;
}

TEST(BadInput, ObstacleCostIntoATooShortOutput) {
  const auto arm = motif::test::planar_arm();
  const motif::test::BallField field{Eigen::Vector3d(1, 0, 0), 0.1};
  const motif::ObstacleCost cost(arm, motif::test::planar_arm_spheres(), field, 0.05);
  const motif::Trajectory<3> x = motif::Trajectory<3>::Zero(3, 10);
  Eigen::VectorXd c(4);
  const std::string m = message_of([&] { cost.evaluate(x, 0.1, c); });
  EXPECT_TRUE(contains(m, "motif::ObstacleCost") && contains(m, "'cost'")) << m;
}

TEST(BadInput, RolloutCountsThatOverflow) {
  motif::Problem<2> p{.start = {0, 0}, .goal = {1, 1}};
  motif::test::QuadraticCost<2> q{p.straight_line(), 1.0};
  motif::StompParameters sp;
  sp.rollouts = INT_MAX;
  sp.reused_rollouts = INT_MAX;
  EXPECT_TRUE(
      contains(message_of([&] { motif::Stomp<2, motif::test::QuadraticCost<2>> s(p, q, sp); }), "params.rollouts"));
  motif::Pi2Parameters pp;
  pp.rollouts = 10;
  pp.reused_rollouts = INT_MAX;
  EXPECT_TRUE(contains(message_of([&] { pp.validate("motif::Pi2"); }), "params.reused_rollouts"));
}

TEST(BadInput, WaypointsThatOverflowNameTheProblem) {
  motif::Problem<2> p{.start = {0, 0}, .goal = {1, 1}};
  p.waypoints = std::numeric_limits<Index>::max();
  const std::string m = message_of([&] { p.validate("motif::Stomp"); });
  EXPECT_TRUE(contains(m, "problem.waypoints")) << m;
}

TEST(BadInput, HugeIterationBudgetDoesNotReserveIt) {
  motif::Problem<2> p{.start = {0, 0}, .goal = {1, 1}, .waypoints = 10};
  motif::test::QuadraticCost<2> q{p.straight_line(), 1.0};
  motif::StompParameters sp;
  sp.max_iterations = INT_MAX;
  motif::Stomp<2, motif::test::QuadraticCost<2>> stomp(p, q, sp);
  int calls = 0;
  auto stop_after_three = [&](const motif::IterationInfo<2>&) {
    return ++calls >= 3 ? motif::Control::Stop : motif::Control::Continue;
  };
  const motif::Result<2> r = stomp.solve(p.straight_line(), 1, motif::SequentialExecutor{}, stop_after_three);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(r.status, motif::Status::Cancelled);
}

TEST(BadInput, ZeroOrNanJointAxisIsRejectedByTheCosts) {
  auto arm = motif::test::planar_arm();
  const motif::test::BallField field{Eigen::Vector3d(1, 0, 0), 0.1};
  for (double v : {0.0, std::nan("")}) {
    arm.joints[1].axis = Eigen::Vector3d(0, 0, v);
    const std::string m =
        message_of([&] { motif::ObstacleCost cost(arm, motif::test::planar_arm_spheres(), field, 0.05); });
    EXPECT_TRUE(contains(m, "motif::ObstacleCost") && contains(m, "chain.joints[1].axis")) << m;
  }
}

TEST(BadInput, IkOrientationThatIsNotARotation) {
  const auto wam = motif::robots::barrett_wam();
  motif::IkTarget target{7, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0, 0.5), Eigen::Matrix3d::Identity() * 2.0};
  const std::string m = message_of([&] { motif::solve_ik(wam.chain, target, wam.home); });
  EXPECT_TRUE(contains(m, "target.orientation")) << m;
  target.orientation = Eigen::Matrix3d(Eigen::Vector3d(1, 1, -1).asDiagonal());  // a reflection
  EXPECT_TRUE(contains(message_of([&] { motif::solve_ik(wam.chain, target, wam.home); }), "target.orientation"));
}

TEST(BadInput, MessagesNameTheEntryPointCalled) {
  motif::Problem<2> p{.start = {0, 0}, .goal = {1, 1}};
  p.smoothness = {0.0, 0.0, 0.0};
  motif::test::QuadraticCost<2> q{motif::Trajectory<2>::Zero(2, 102), 1.0};
  const std::string m = message_of([&] { motif::Stomp<2, motif::test::QuadraticCost<2>> s(p, q); });
  EXPECT_TRUE(contains(m, "motif::Stomp") && contains(m, "problem.smoothness")) << m;
  std::vector<motif::IrlExample> examples(1);
  examples[0].demonstration = Eigen::VectorXd::Zero(2);
  examples[0].samples = Eigen::MatrixXd::Ones(3, 2);
  const std::string m2 = message_of([&] { motif::fit_irl(examples, 0.1, {}, Eigen::Vector2d(std::nan(""), 0)); });
  EXPECT_TRUE(contains(m2, "motif::fit_irl") && contains(m2, "w0")) << m2;
}

TEST(BadInput, ResultTypesDefaultToANonSuccessStatus) {
  EXPECT_EQ(motif::Result<2>{}.status, motif::Status::NotRun);
  EXPECT_EQ(motif::Plan<2>{}.status, motif::Status::NotRun);
  EXPECT_EQ(motif::OwlqnResult{}.status, motif::Status::NotRun);
  EXPECT_EQ(motif::IrlFit{}.status, motif::Status::NotRun);
  EXPECT_EQ(motif::IkResult<7>{}.status, motif::Status::NotRun);
}
