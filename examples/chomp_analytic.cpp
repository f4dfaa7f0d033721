// CHOMP with an analytic gradient: a cost that is a DifferentiableCost (evaluate + gradient)
// is descended with its own gradient; the same run with finite differences gives the same
// path to within the differences' error, at a multiple of the cost.
#include <chrono>
#include <cstdio>
#include <motif/motif.hpp>

// A Gaussian hill at (0.5, 0.5) that the path should go around: c(x) = A exp(-|x - m|^2 / s^2)
// per waypoint, with its exact gradient.
struct Hill {
  Eigen::Vector2d m{0.5, 0.5};
  double height = 5.0, width = 0.2;
  double at(const Eigen::Vector2d& p, Eigen::Vector2d* g) const {
    const double c = height * std::exp(-(p - m).squaredNorm() / (width * width));
    if (g) *g = -2.0 * c * (p - m) / (width * width);
    return c;
  }
  void evaluate(const motif::Trajectory<2>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    for (motif::Index t = 0; t < x.cols(); ++t) cost(t) = dt * at(x.col(t), nullptr);
  }
  double gradient(const motif::Trajectory<2>& x, double dt, Eigen::Ref<motif::Trajectory<2>> grad) const {
    double total = 0.0;
    Eigen::Vector2d g;
    for (motif::Index t = 0; t < x.cols(); ++t) {
      total += dt * at(x.col(t), &g);
      grad.col(t) = dt * g;
    }
    return total;
  }
};
static_assert(motif::DifferentiableCost<Hill, 2>);

int main() {
  motif::Problem<2> problem{.start = {0, 0}, .goal = {1, 1}, .waypoints = 60, .control_weight = 1e-3};
  problem.smoothness = {0.0, 1.0, 0.0};
  const Hill hill;
  // Start a little off the diagonal: on it the hill's gradient has no sideways component.
  motif::Trajectory<2> initial = problem.minimum_control();
  for (motif::Index t = 1; t + 1 < initial.cols(); ++t)
    initial(0, t) += 0.02 * std::sin(M_PI * t / (initial.cols() - 1.0));
  motif::ChompParameters params;
  params.step_size = 0.05;
  params.max_iterations = 300;
  double seconds[2];
  motif::Result<2> results[2];
  for (int k = 0; k < 2; ++k) {
    params.gradient = k == 0 ? motif::GradientSource::Automatic : motif::GradientSource::FiniteDifference;
    motif::Chomp<2, Hill> chomp(problem, hill, params);
    const auto t0 = std::chrono::steady_clock::now();
    results[k] = chomp.solve(initial);
    seconds[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double gap = (results[0].trajectory - results[1].trajectory).cwiseAbs().maxCoeff();
  double closest = 1.0;
  for (motif::Index t = 0; t < results[0].trajectory.cols(); ++t)
    closest = std::min(closest, (results[0].trajectory.col(t) - hill.m).norm());
  std::printf(
      "CHOMP, analytic gradient: cost %.4f -> %.4f in %.2f ms; finite differences: %.4f in %.2f ms; "
      "paths differ by %.1e; closest approach to the hill %.3f\n",
      results[0].cost_history.front(), results[0].cost, 1e3 * seconds[0], results[1].cost, 1e3 * seconds[1], gap,
      closest);
  return results[0].cost < 0.5 * results[0].cost_history.front() && gap < 1e-4 ? 0 : 1;
}
