// The README's sample: a user-defined cost optimised by STOMP.
#include <iostream>
#include <motif/motif.hpp>

// Keep a 2-D point away from a disc of radius 0.3 around (0.5, 0.5).
struct AvoidDisc {
  void evaluate(const motif::Trajectory<2>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    for (Eigen::Index t = 0; t < x.cols(); ++t)
      cost(t) = dt * std::max(0.0, 0.3 - (x.col(t) - Eigen::Vector2d(0.5, 0.5)).norm());
  }
};

int main() {
  motif::Problem<2> problem;
  problem.start = Eigen::Vector2d(0.0, 0.0);
  problem.goal = Eigen::Vector2d(1.0, 1.0);
  problem.control_weight = 1e-3;  // squared accelerations, lightly weighted
  AvoidDisc cost;
  motif::Stomp<2, AvoidDisc> stomp(problem, cost);
  const auto result = stomp.solve(problem.minimum_control(), /*seed=*/42);
  std::cout << "cost " << result.cost_history.front() << " -> " << result.cost << " after "
            << result.iterations << " iterations (" << motif::to_string(result.status) << ")\n";
}
