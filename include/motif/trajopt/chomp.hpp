// CHOMP: covariant gradient descent on the same objective as STOMP (Ratliff et al. 2009;
// the seed's gradient-based peer, sec 3.3.1):
//   theta <- theta - eta R^{-1} (grad J_state + control_weight * grad J_u).
// The state-cost gradient comes from the cost itself when it is a DifferentiableCost, or
// from central finite differences of the summed per-column cost. The cost's workspace (if it
// declares one) is kept per worker; its project() hook (if any) is applied after each step.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "motif/concepts/trajectory_cost.hpp"
#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
#include "motif/core/status.hpp"
#include "motif/smoothing/control_cost.hpp"
#include "motif/trajopt/problem.hpp"
#include "motif/trajopt/result.hpp"

namespace motif {

enum class GradientSource {
  Automatic,         ///< the cost's own gradient if it is a DifferentiableCost, else FD
  FiniteDifference,  ///< always central finite differences of the summed cost
};

struct ChompParameters {
  double step_size = 0.1;  ///< eta
  int max_iterations = 500;
  GradientSource gradient = GradientSource::Automatic;
  double fd_step = 1e-6;  ///< step of the central differences
  double cost_tolerance = 0.0;
  int convergence_window = 10;

  void validate(std::string_view where) const {
    detail::require_positive(where, "params.step_size", step_size);
    detail::require_at_least(where, "params.max_iterations", max_iterations, 0);
    detail::require_positive(where, "params.fd_step", fd_step);
    detail::require_non_negative(where, "params.cost_tolerance", cost_tolerance);
    detail::require_at_least(where, "params.convergence_window", convergence_window, 1);
  }
};

template <int Dof, class Cost>
class Chomp {
  static_assert(TrajectoryCost<Cost, Dof>,
                "motif::Chomp: Cost must have `void evaluate(const motif::Trajectory<Dof>& x, "
                "double dt, Eigen::Ref<Eigen::VectorXd> per_column_cost) const`");

 public:
  using Matrix = Eigen::Matrix<double, Dof, Eigen::Dynamic>;
  static constexpr std::string_view where = "motif::Chomp";

  /// The cost is held by reference: it must outlive the optimiser. The constructor sizes
  /// the workspace but does not evaluate the cost: the first step() or solve() does.
  Chomp(const Problem<Dof>& problem, const Cost& cost, const ChompParameters& params = {})
      : problem_(problem), state_cost_(&cost), params_(params) {
    problem_.validate(where);
    params_.validate(where);
    control_ = problem_.control_cost();
    prepare(problem_.straight_line());
  }
  Chomp(const Problem<Dof>&, Cost&&, const ChompParameters& = {}) = delete;  // the cost would dangle

  const ControlCost<Dof>& control_cost() const noexcept { return control_; }

  /// Starts over from `initial` and evaluates it (buffers reused when the sizes match).
  void reset(const Trajectory<Dof>& initial) {
    prepare(initial);
    evaluate_initial();
  }
  /// The same for a new problem with the same cost and parameters.
  void reset(const Problem<Dof>& problem, const Trajectory<Dof>& initial) {
    problem.validate(where);
    problem_ = problem;
    control_ = problem_.control_cost();
    reset(initial);
  }

 private:
  void evaluate_initial() {
    project_iterate(*state_cost_, theta_);
    cost_ = total_cost(theta_, cost_vector_);
    evaluated_ = true;
  }
  void prepare(const Trajectory<Dof>& initial) {
    detail::check_initial(where, problem_, initial);
    const Index dims = problem_.start.size(), n = problem_.waypoints;
    theta_ = initial;
    previous_theta_ = initial;
    iteration_ = 0;
    grad_.setZero(dims, n + 2);
    control_grad_.setZero(dims, n);
    cost_vector_.setZero(n + 2);
    workers_.resize(1, Worker{initial, Eigen::VectorXd::Zero(n + 2), make_workspace_for(*state_cost_)});
    cost_ = std::numeric_limits<double>::quiet_NaN();
    evaluated_ = false;
  }

 public:
  /// Gradient of the state cost with respect to every entry of x (Dof x (N + 2)).
  template <class Executor>
  void state_gradient(const Trajectory<Dof>& x, Executor& executor, Trajectory<Dof>& grad) {
    if constexpr (DifferentiableCost<Cost, Dof>) {
      if (params_.gradient == GradientSource::Automatic) {
        cost_gradient<Dof>(*state_cost_, x, problem_.dt(), grad, workers_[0].workspace);
        return;
      }
    }
    while (workers_.size() < executor.workers())
      workers_.push_back(Worker{x, Eigen::VectorXd::Zero(x.cols()), make_workspace_for(*state_cost_)});
    const double h = params_.fd_step;
    grad.col(0).setZero();
    grad.col(x.cols() - 1).setZero();
    executor.parallel_for(static_cast<std::size_t>(x.cols() - 2), [&](std::size_t i, std::size_t w) {
      Worker& ws = workers_[w];
      ws.x = x;
      const auto t = static_cast<Index>(i) + 1;
      for (Index d = 0; d < x.rows(); ++d) {
        ws.x(d, t) = x(d, t) + h;
        evaluate_cost<Dof>(*state_cost_, ws.x, problem_.dt(), ws.cost, ws.workspace);
        const double up = ws.cost.sum();
        ws.x(d, t) = x(d, t) - h;
        evaluate_cost<Dof>(*state_cost_, ws.x, problem_.dt(), ws.cost, ws.workspace);
        const double down = ws.cost.sum();
        ws.x(d, t) = x(d, t);
        grad(d, t) = (up - down) / (2.0 * h);
      }
    });
  }

  /// One covariant gradient step. Returns false if the gradient or the new cost is not
  /// finite; the trajectory and its cost are then left as they were.
  template <class Executor>
  bool step(Executor& executor) {
    if (!evaluated_) evaluate_initial();
    if (!std::isfinite(cost_)) return false;
    const Index n = problem_.waypoints;
    state_gradient(theta_, executor, grad_);
    control_.gradient(theta_, control_grad_);
    control_grad_ = grad_.middleCols(1, n) + problem_.control_weight * control_grad_;
    for (Index t = 0; t < n; ++t)
      for (Index d = 0; d < control_grad_.rows(); ++d)
        if (!std::isfinite(control_grad_(d, t))) return false;
    control_.cholesky().solve_in_place(control_grad_);
    previous_theta_ = theta_;
    theta_.middleCols(1, n) -= params_.step_size * control_grad_;
    project_iterate(*state_cost_, theta_);
    const double cost = total_cost(theta_, cost_vector_);
    if (!std::isfinite(cost)) {
      theta_ = previous_theta_;
      return false;
    }
    cost_ = cost;
    ++iteration_;
    return true;
  }

  bool step() {
    SequentialExecutor sequential;
    return step(sequential);
  }

  template <class Executor = SequentialExecutor, class Callback = NoCallback>
  Result<Dof> solve(const Trajectory<Dof>& initial, Executor&& executor = {}, Callback&& callback = {}) {
    reset(initial);
    return detail::run_iterations<Dof>(*this, params_.max_iterations, params_.cost_tolerance,
                                       params_.convergence_window, executor, callback, [](Result<Dof>&) {});
  }

  IterationInfo<Dof> iteration_info() const noexcept { return {iteration_, cost_, theta_, nullptr, &cost_vector_}; }
  int iteration() const noexcept { return iteration_; }
  const Trajectory<Dof>& trajectory() const noexcept { return theta_; }
  double cost() const noexcept { return cost_; }

 private:
  struct Worker {
    Trajectory<Dof> x;
    Eigen::VectorXd cost;
    workspace_t<Cost> workspace;
  };

  double total_cost(const Trajectory<Dof>& x, Eigen::VectorXd& per_column) {
    if (!x.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    evaluate_cost<Dof>(*state_cost_, x, problem_.dt(), per_column, workers_[0].workspace);
    return per_column.sum() + problem_.control_weight * control_.value(x);
  }

  Problem<Dof> problem_;
  const Cost* state_cost_;
  ChompParameters params_;
  ControlCost<Dof> control_;
  Trajectory<Dof> theta_, previous_theta_, grad_;
  Matrix control_grad_;
  Eigen::VectorXd cost_vector_;
  std::vector<Worker> workers_;
  int iteration_ = 0;
  double cost_ = 0.0;
  bool evaluated_ = false;
};

}  // namespace motif
