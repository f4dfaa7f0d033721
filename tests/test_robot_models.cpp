// The RobotModel seam with two models that are not the WAM: a 3-link planar arm and a
// free-flying body that is not a chain. Each goes through the obstacle cost's gradient (vs
// central differences) and through the planner, whose plan around a ball that the straight
// line hits is checked here by an independent computation of the spheres' positions.
#include <gtest/gtest.h>

#include <cmath>
#include <motif/costs/obstacle.hpp>
#include <motif/planning/arm_planner.hpp>

#include "test_models.hpp"

using motif::Index;
using motif::test::BallField;
using motif::test::FreeFlyer;

namespace {

// Sphere centres computed without motif's kinematics: planar angles summed along the arm.
std::vector<Eigen::Vector3d> own_centers(const motif::SerialChain<3>&, const Eigen::Vector3d& q) {
  std::vector<Eigen::Vector3d> out;
  Eigen::Vector2d base = Eigen::Vector2d::Zero();
  double angle = 0.0;
  for (int link = 0; link < 3; ++link) {
    angle += q(link);
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    for (double x : {0.25, 0.5}) out.emplace_back((base + x * dir).x(), (base + x * dir).y(), 0.0);
    base += 0.5 * dir;
  }
  return out;
}
std::vector<Eigen::Vector3d> own_centers(const FreeFlyer&, const Eigen::Vector4d& q) {
  std::vector<Eigen::Vector3d> out;
  for (double x : {-0.3, 0.0, 0.3}) out.emplace_back(q(0) + x * std::cos(q(3)), q(1) + x * std::sin(q(3)), q(2));
  return out;
}

template <class Robot>
struct Case;
template <>
struct Case<motif::SerialChain<3>> {
  static motif::SerialChain<3> robot() { return motif::test::planar_arm(); }
  static std::vector<motif::BodySphere> spheres() { return motif::test::planar_arm_spheres(); }
  static BallField field() { return {Eigen::Vector3d(1.0, 0.0, 0.0), 0.15}; }
  static Eigen::Vector3d start() { return {-1.0, 0.5, 0.5}; }
  static Eigen::Vector3d goal() { return {1.0, -0.5, -0.5}; }
};
template <>
struct Case<FreeFlyer> {
  static FreeFlyer robot() { return {}; }
  static std::vector<motif::BodySphere> spheres() { return motif::test::flyer_spheres(); }
  static BallField field() { return {Eigen::Vector3d(0.0, 0.0, 0.0), 0.2}; }
  static Eigen::Vector4d start() { return {-1.0, 0.05, 0.0, 0.3}; }
  static Eigen::Vector4d goal() { return {1.0, 0.0, 0.0, -0.3}; }
};

template <class Robot>
class RobotModelSeam : public ::testing::Test {};
using Models = ::testing::Types<motif::SerialChain<3>, FreeFlyer>;
TYPED_TEST_SUITE(RobotModelSeam, Models);

TYPED_TEST(RobotModelSeam, ObstacleGradientMatchesCentralDifferences) {
  using Robot = TypeParam;
  constexpr int Dof = Robot::compile_time_dof;
  using C = Case<Robot>;
  const Robot robot = C::robot();
  const BallField field = C::field();
  const motif::ObstacleCost<Robot, BallField> cost(robot, C::spheres(), field, 0.1);
  // A line through the ball, bent a little so that no sphere speed is zero.
  motif::Trajectory<Dof> x(Dof, 12);
  for (Index t = 0; t < x.cols(); ++t) {
    const double s = static_cast<double>(t) / 11.0;
    x.col(t) = (1 - s) * C::start() + s * C::goal();
    x(0, t) += 0.05 * std::sin(3.0 * s);
  }
  const double dt = 0.1;
  auto ws = cost.make_workspace();
  motif::Trajectory<Dof> g(Dof, x.cols()), y = x;
  const double total = cost.gradient(x, dt, g, ws);
  ASSERT_GT(total, 0.0) << "the test trajectory must touch the obstacle";
  Eigen::VectorXd c(x.cols());
  double worst = 0.0;
  for (Index t = 0; t < x.cols(); ++t)
    for (Index d = 0; d < Dof; ++d) {
      const double h = 1e-6;
      y(d, t) = x(d, t) + h;
      cost.evaluate(y, dt, c, ws);
      const double up = c.sum();
      y(d, t) = x(d, t) - h;
      cost.evaluate(y, dt, c, ws);
      const double down = c.sum();
      y(d, t) = x(d, t);
      worst = std::max(worst, std::abs((up - down) / (2 * h) - g(d, t)));
    }
  EXPECT_LT(worst, 1e-5 * std::max(1.0, g.cwiseAbs().maxCoeff()));
  cost.evaluate(x, dt, c, ws);
  EXPECT_NEAR(c.sum(), total, 1e-12 * total);
}

TYPED_TEST(RobotModelSeam, PlansAroundABallTheStraightLineHits) {
  using Robot = TypeParam;
  constexpr int Dof = Robot::compile_time_dof;
  using C = Case<Robot>;
  const Robot robot = C::robot();
  const BallField field = C::field();
  motif::ArmPlanningParameters params;
  params.waypoints = 60;
  const motif::ArmPlanner<Robot, BallField> planner(
      robot, C::spheres(), field, motif::UprightViolation<Robot>(robot, 1, motif::RigidTransform{}), params);
  const auto straight = planner.problem(C::start(), C::goal()).minimum_control();
  ASSERT_FALSE(planner.valid(straight)) << "the straight line must hit the ball";
  // Constant noise of 1 rad: on the planar arm it found a valid plan for 40 of 40 seeds
  // (0-39), with the noise draws before and after 2026-12-24 alike; 0.5, used before, found
  // one for only 8-9 of 40, and the test passed because seed 3 was one of them.
  motif::StompParameters stomp;
  stomp.rollouts = 10;
  stomp.reused_rollouts = 5;
  stomp.reevaluate_reused = false;
  stomp.noise_update = motif::NoiseUpdate::GeometricDecay;
  stomp.decay = 1.0;
  stomp.sigma0 = 1.0;
  for (std::uint64_t seed : {1, 2, 3}) {
    const motif::ArmPlan<Dof> plan = planner.plan_stomp(C::start(), C::goal(), stomp, seed);
    ASSERT_TRUE(plan.valid) << "seed " << seed << ", iterations " << plan.iterations;
    EXPECT_EQ(plan.status, motif::Status::Converged);
    // Independent check: every sphere outside the ball, at 10 points along every segment.
    double worst = std::numeric_limits<double>::infinity();
    const std::vector<motif::BodySphere> spheres = C::spheres();
    for (Index t = 1; t < plan.trajectory.cols(); ++t)
      for (int k = 0; k <= 10; ++k) {
        const double a = k / 10.0;
        const Eigen::Matrix<double, Dof, 1> q = (1 - a) * plan.trajectory.col(t - 1) + a * plan.trajectory.col(t);
        const auto centers = own_centers(robot, q);
        for (std::size_t s = 0; s < centers.size(); ++s)
          worst = std::min(worst, (centers[s] - field.center).norm() - field.radius - spheres[s].radius);
      }
    EXPECT_GT(worst, 0.0) << "seed " << seed;
    EXPECT_TRUE(plan.trajectory.col(0).isApprox(C::start()));
    EXPECT_TRUE(plan.trajectory.col(plan.trajectory.cols() - 1).isApprox(C::goal()));
  }
}

}  // namespace
