// A URDF robot planned with STOMP: the WAM is loaded from robots/urdf/barrett_wam.urdf (its
// links' collision spheres become the planner's body spheres) and plans past a ball that the
// straight joint-space line hits. Usage: motif_urdf_robot [FILE.urdf BASE TIP].
#include <cstdio>
#include <motif/motif.hpp>
#include <motif/urdf/urdf.hpp>
#include <string>

struct Ball {  // an analytic DistanceField
  Eigen::Vector3d center;
  double radius;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* g) const {
    if (g) *g = (p - center).normalized();
    return (p - center).norm() - radius;
  }
};

int main(int argc, char** argv) {
  const std::string file = argc > 3 ? argv[1] : std::string(MOTIF_URDF_DIR) + "/barrett_wam.urdf";
  const std::string base = argc > 3 ? argv[2] : "wam_base", tip = argc > 3 ? argv[3] : "wam_link7";
  const auto robot = motif::urdf::load<Eigen::Dynamic>(file, base, tip);
  std::printf("%s: %ld joints, %zu collision spheres\n", file.c_str(), static_cast<long>(robot.chain.dof()),
              robot.spheres.size());
  if (robot.chain.dof() != 7) return 0;  // the scene below is set up for the WAM

  Eigen::VectorXd start(7), goal(7);
  start << 0.9, 1.3, 0.0, 1.2, 0.0, 0.3, 0.0;
  goal << -0.9, 1.3, 0.0, 1.2, 0.0, 0.3, 0.0;
  const Ball ball{Eigen::Vector3d(0.65, 0.0, 0.1), 0.12};
  auto none = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); };  // no task constraint
  using Planner = motif::ArmPlanner<motif::SerialChain<Eigen::Dynamic>, Ball, decltype(none)>;
  const Planner planner(robot.chain, robot.spheres, ball, none);
  const bool line_hits = !planner.valid(planner.problem(start, goal).minimum_control());
  motif::StompParameters stomp;
  stomp.rollouts = 5;
  stomp.reused_rollouts = 5;
  stomp.reevaluate_reused = false;
  stomp.noise_update = motif::NoiseUpdate::GeometricDecay;
  stomp.decay = 1.0;
  stomp.sigma0 = 0.4;
  const motif::ArmPlan<Eigen::Dynamic> plan = planner.plan_stomp(start, goal, stomp, /*seed=*/1);
  std::printf("straight line %s the ball; STOMP: %s after %d iterations, %.1f ms\n", line_hits ? "hits" : "misses",
              plan.valid ? "valid plan" : "no valid plan", plan.iterations, 1e3 * plan.seconds);
  return line_hits && plan.valid ? 0 : 1;
}
