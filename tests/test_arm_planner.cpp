// The arm planner (seed sec 3.4) on the WAM: around a wall that the straight line crosses,
// and its answers for endpoints in collision or outside the joint limits.
#include <gtest/gtest.h>

#include <motif/planning/arm_planner.hpp>
#include <motif/robots/barrett_wam.hpp>

using motif::Index;

namespace {

// Signed distance to an axis-aligned box (the minimal DistanceField, exact).
struct BoxField {
  Eigen::Vector3d center, half;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* g) const {
    const Eigen::Vector3d d = p - center;
    const Eigen::Vector3d q = d.cwiseAbs() - half;
    const Eigen::Vector3d sign = d.unaryExpr([](double v) { return v < 0 ? -1.0 : 1.0; });
    if ((q.array() > 0).any()) {
      const Eigen::Vector3d out = q.cwiseMax(0.0);
      if (g) *g = out.cwiseProduct(sign) / out.norm();
      return out.norm();
    }
    Index a;
    const double inside = q.maxCoeff(&a);
    if (g) *g = sign(a) * Eigen::Vector3d::Unit(a);
    return inside;
  }
};

// A wall in the plane y = 0, in front of the arm and below its shoulder.
const BoxField wall{Eigen::Vector3d(0.65, 0.0, -0.2), Eigen::Vector3d(0.35, 0.02, 0.5)};

Eigen::Matrix<double, 7, 1> pose(double q1) {
  Eigen::Matrix<double, 7, 1> q;
  q << q1, 1.3, 0.0, 1.2, 0.0, 0.3, 0.0;
  return q;
}

}  // namespace

TEST(ArmPlanner, GoesAroundAWall) {
  const auto wam = motif::robots::barrett_wam();
  motif::ArmPlanningParameters params;
  const motif::ArmPlanner<motif::SerialChain<7>, BoxField> planner(
      wam.chain, wam.spheres, wall, motif::UprightViolation<motif::SerialChain<7>>(wam.chain, 7, wam.grasp), params);
  const auto start = pose(0.9), goal = pose(-0.9);
  const motif::Problem<7> problem = planner.problem(start, goal);
  ASSERT_FALSE(planner.valid(problem.minimum_control())) << "the straight line must cross the wall";
  motif::StompParameters stomp;
  stomp.rollouts = 5;
  stomp.reused_rollouts = 5;
  stomp.sigma0 = 0.5;
  const motif::ArmPlan<7> plan = planner.plan_stomp(start, goal, stomp, 1);
  ASSERT_TRUE(plan.valid) << "iterations " << plan.iterations;
  EXPECT_EQ(plan.status, motif::Status::Converged);
  EXPECT_EQ(plan.iterations, plan.iterations_to_valid + params.extra_iterations);
  // Exact check against the box: every sphere clear of it at fine interpolation.
  motif::ChainData<7> data;
  Eigen::Matrix3Xd centers;
  double worst = 1e9;
  for (Index t = 1; t < plan.trajectory.cols(); ++t)
    for (int s = 0; s < 10; ++s) {
      const double a = s / 10.0;
      const Eigen::Matrix<double, 7, 1> q = (1 - a) * plan.trajectory.col(t - 1) + a * plan.trajectory.col(t);
      motif::forward_kinematics(wam.chain, q, data);
      motif::sphere_centers(wam.chain, data, wam.spheres, centers);
      for (Index b = 0; b < centers.cols(); ++b)
        worst =
            std::min(worst, wall.distance(centers.col(b), nullptr) - wam.spheres[static_cast<std::size_t>(b)].radius);
    }
  EXPECT_GT(worst, 0.0);
  std::printf("wall: valid after %d iterations (%.1f ms); closest sphere %.3f m from the wall\n",
              plan.iterations_to_valid, 1e3 * plan.seconds_to_valid, worst);
}

// With the rollouts projected onto the upright constraint, every waypoint of the plan is
// level (to the projection's tolerance), and the plan still goes around the wall.
TEST(ArmPlanner, ProjectedRolloutsKeepTheGripperLevel) {
  const auto wam = motif::robots::barrett_wam();
  motif::ArmPlanningParameters params;
  params.weights.constraint = 0.5;
  params.validity.constraint = true;
  const motif::UprightViolation<motif::SerialChain<7>> upright(wam.chain, 7, wam.grasp);
  const motif::UprightProjection<7> projection(wam.chain, 7, wam.grasp);
  const motif::ArmPlanner<motif::SerialChain<7>, BoxField> planner(wam.chain, wam.spheres, wall, upright, params);
  auto data = upright.make_workspace();
  // Level endpoints either side of the wall, the elbow raised (the lower pose of GoesAroundAWall
  // has no level path around it within 500 iterations).
  Eigen::Matrix<double, 7, 1> start = pose(0.9), goal = pose(-0.9);
  start(1) = goal(1) = 0.9;
  start(3) = goal(3) = 2.2;
  ASSERT_TRUE(projection.project(start, data));
  ASSERT_TRUE(projection.project(goal, data));
  ASSERT_FALSE(planner.valid(planner.problem(start, goal).minimum_control())) << "the straight line must fail";
  motif::StompParameters stomp;
  stomp.rollouts = 5;
  stomp.reused_rollouts = 5;
  stomp.sigma0 = 0.3;
  stomp.noise_update = motif::NoiseUpdate::GeometricDecay;
  stomp.decay = 0.995;
  const motif::ArmPlan<7> plan = planner.plan_stomp_projected(start, goal, stomp, 1, projection);
  ASSERT_TRUE(plan.valid) << "iterations " << plan.iterations << " status " << int(plan.status) << " start "
                          << start.transpose() << " goal " << goal.transpose();
  for (Index t = 0; t < plan.trajectory.cols(); ++t)
    EXPECT_LT(upright(Eigen::Matrix<double, 7, 1>(plan.trajectory.col(t)), data).cwiseAbs().maxCoeff(), 1e-5)
        << "column " << t;
  std::printf("wall, level gripper: valid after %d iterations\n", plan.iterations_to_valid);
}

TEST(ArmPlanner, EndpointsInCollisionAreInfeasibleAndOutsideLimitsThrow) {
  const auto wam = motif::robots::barrett_wam();
  const motif::ArmPlanner<motif::SerialChain<7>, BoxField> planner(
      wam.chain, wam.spheres, wall, motif::UprightViolation<motif::SerialChain<7>>(wam.chain, 7, wam.grasp));
  // Straight forward and down: the hand sits in the wall.
  const auto inside = pose(0.0);
  motif::StompParameters stomp;
  const motif::ArmPlan<7> plan = planner.plan_stomp(pose(0.9), inside, stomp, 1);
  EXPECT_EQ(plan.status, motif::Status::Infeasible);
  EXPECT_FALSE(plan.valid);
  EXPECT_EQ(plan.iterations, 0);
  auto outside = pose(0.9);
  outside(3) = 3.5;  // J4's upper limit is 3.142
  EXPECT_THROW(planner.plan_stomp(outside, pose(-0.9), stomp, 1), std::invalid_argument);
  EXPECT_THROW(planner.plan_stomp(pose(0.9), Eigen::Matrix<double, 7, 1>::Constant(std::nan("")), stomp, 1),
               std::invalid_argument);
}
