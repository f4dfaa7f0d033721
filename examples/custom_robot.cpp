// A robot of your own among a distance field of your own: a 3-link planar arm (a SerialChain
// built in code) plans around two discs with the arm planner, and the program checks the
// plan with its own geometry. The field is any type with `double distance(p, gradient*)`.
#include <cmath>
#include <cstdio>
#include <motif/motif.hpp>

// The user's analytic field: two discs (cylinders along z) in the arm's plane.
struct TwoDiscs {
  Eigen::Vector3d a{1.0, 0.15, 0.0}, b{0.2, 1.0, 0.0};
  double radius = 0.12;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
    const Eigen::Vector3d da(p.x() - a.x(), p.y() - a.y(), 0.0), db(p.x() - b.x(), p.y() - b.y(), 0.0);
    const Eigen::Vector3d& d = da.norm() < db.norm() ? da : db;
    if (gradient) *gradient = d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
    return d.norm() - radius;
  }
};

motif::SerialChain<3> planar_arm() {
  motif::SerialChain<3> arm;  // revolute joints about z, links of 0.5 m along x
  for (std::size_t i = 0; i < 3; ++i) {
    arm.joints[i].before.translation = Eigen::Vector3d(i == 0 ? 0.0 : 0.5, 0, 0);
    arm.links[i] = motif::LinkInertia::from(1.0, Eigen::Vector3d(0.25, 0, 0), 1e-3, 0.02, 0.02, 0, 0, 0);
  }
  arm.lower.setConstant(-2.6);
  arm.upper.setConstant(2.6);
  return arm;
}

int main() {
  const motif::SerialChain<3> arm = planar_arm();
  std::vector<motif::BodySphere> spheres;
  for (motif::Index link = 1; link <= 3; ++link)
    for (double x : {0.0, 0.25, 0.5}) spheres.push_back({link, Eigen::Vector3d(x, 0, 0), 0.05});
  const TwoDiscs field;
  motif::ArmPlanningParameters params;
  params.waypoints = 60;
  using Upright = motif::UprightViolation<motif::SerialChain<3>>;  // not weighted here
  const motif::ArmPlanner<motif::SerialChain<3>, TwoDiscs> planner(arm, spheres, field, Upright(arm, 3, {}), params);

  const Eigen::Vector3d start(-0.6, 0.4, 0.3), goal(1.2, -0.9, 0.6);  // the straight line between them hits a disc
  motif::StompParameters stomp;
  stomp.rollouts = 10;
  stomp.reused_rollouts = 5;
  stomp.noise_update = motif::NoiseUpdate::GeometricDecay;
  stomp.decay = 1.0;  // constant noise
  stomp.sigma0 = 0.5;
  const motif::ArmPlan<3> plan = planner.plan_stomp(start, goal, stomp, /*seed=*/7);

  // Our own check: every sphere outside both discs at every waypoint.
  double clearance = INFINITY;
  motif::ChainData<3> data;
  for (motif::Index t = 0; t < plan.trajectory.cols(); ++t) {
    motif::forward_kinematics(arm, plan.trajectory.col(t), data);
    for (const auto& s : spheres)
      clearance =
          std::min(clearance, field.distance(motif::link_point(arm, data, s.link, s.center), nullptr) - s.radius);
  }
  std::printf("custom robot: %s after %d iterations (%.1f ms), smallest clearance %.3f m\n",
              plan.valid ? "valid plan" : "no valid plan", plan.iterations, 1e3 * plan.seconds, clearance);
  return plan.valid && clearance > 0.0 ? 0 : 1;
}
