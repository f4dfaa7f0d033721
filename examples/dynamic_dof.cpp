// A problem whose dimension is known only at run time: Dof = Eigen::Dynamic. Here the
// number of joints comes from the command line (default 12), the cost pulls each joint
// towards its own target in the middle of the motion, and STOMP solves it on two threads;
// the result is bit-identical to the one-thread run.
#include <cstdio>
#include <cstdlib>
#include <motif/motif.hpp>

// q_t = 100 dt sum_j (x_{j,t} - target_j)^2 for the middle third of the waypoints.
struct MiddleTargets {
  Eigen::VectorXd target;
  void evaluate(const motif::Trajectory<Eigen::Dynamic>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    const motif::Index n = x.cols();
    for (motif::Index t = 0; t < n; ++t)
      cost(t) = (t > n / 3 && t < 2 * n / 3) ? 100.0 * dt * (x.col(t) - target).squaredNorm() : 0.0;
  }
};

int main(int argc, char** argv) {
  const motif::Index dof = argc > 1 ? std::atoi(argv[1]) : 12;
  if (dof < 1) {
    std::fprintf(stderr, "usage: motif_dynamic_dof [JOINTS >= 1]\n");
    return 2;
  }
  motif::Problem<Eigen::Dynamic> problem;
  problem.start = Eigen::VectorXd::Zero(dof);
  problem.goal = Eigen::VectorXd::Ones(dof);
  problem.waypoints = 50;
  problem.control_weight = 1e-3;
  MiddleTargets cost{Eigen::VectorXd::LinSpaced(dof, -0.5, 1.5)};
  motif::StompParameters params;
  params.max_iterations = 300;
  motif::Stomp<Eigen::Dynamic, MiddleTargets> stomp(problem, cost, params);
  const auto one = stomp.solve(problem.minimum_control(), /*seed=*/3);
  motif::ThreadPool pool(2);
  const auto two = stomp.solve(problem.minimum_control(), /*seed=*/3, pool);
  const bool same = one.trajectory == two.trajectory;
  const motif::Index mid = problem.waypoints / 2 + 1;
  const double miss0 = (problem.minimum_control().col(mid) - cost.target).cwiseAbs().maxCoeff();
  const double miss = (one.trajectory.col(mid) - cost.target).cwiseAbs().maxCoeff();
  std::printf(
      "%ld joints: cost %.4f -> %.4f in %d iterations; mid-motion miss %.3f -> %.3f (the control cost pulls back); 1 "
      "and 2 threads %s\n",
      static_cast<long>(dof), one.cost_history.front(), one.cost, one.iterations, miss0, miss,
      same ? "bit-identical" : "DIFFER");
  return same && one.cost < 0.5 * one.cost_history.front() && miss < 0.5 * miss0 ? 0 : 1;
}
