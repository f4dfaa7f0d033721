// The README's sample: a user-defined cost optimised by STOMP.
#include <iostream>
#include <motif/motif.hpp>

// Keep a point at least 0.35 from (0.5, 0.5): a disc of radius 0.3 with 0.05 clearance.
struct AvoidDisc {  // a TrajectoryCost: one cost per column of a Dof x (N + 2) trajectory
  void evaluate(const motif::Trajectory<2>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    for (Eigen::Index t = 0; t < x.cols(); ++t)
      cost(t) = dt * 100.0 * std::max(0.0, 0.35 - (x.col(t) - Eigen::Vector2d(0.5, 0.5)).norm());
  }
};

int main() {
  motif::Problem<2> problem{.start = {0, 0}, .goal = {1, 1}, .control_weight = 1e-3};
  AvoidDisc cost;
  motif::Stomp<2, AvoidDisc> stomp(problem, cost);
  auto result = stomp.solve(problem.minimum_control(), /*seed=*/42);  // result.trajectory

  double closest = 1.0;
  for (Eigen::Index t = 0; t < result.trajectory.cols(); ++t)
    closest = std::min(closest, (result.trajectory.col(t) - Eigen::Vector2d(0.5, 0.5)).norm());
  std::cout << "cost " << result.cost_history.front() << " -> " << result.cost << " after " << result.iterations
            << " iterations (" << motif::to_string(result.status) << "); closest approach to the disc centre "
            << closest << " (radius 0.3)\n";
  return closest >= 0.3 ? 0 : 1;
}
