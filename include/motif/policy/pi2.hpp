// PI2, policy improvement with path integrals (Theodorou, Buchli & Schaal 2010; seed sec
// 3.2.3, eqs 3.15-3.21), with the seed's additions of sec 3.5.1: exploration noise adapted
// from the probability-weighted rollouts (in the manner of PI2-CMA, Stulp & Sigaud 2012) and
// reuse of the best rollouts, re-run at every iteration so that on a stochastic task a lucky
// rollout cannot dominate.
//
// The policy has D dimensions, each a parameter vector theta_d in R^B acting through
// per-timestep basis vectors g_t in R^B (t = 0..N-1; g_t are the rows of the N x B matrix G).
// A rollout k runs the task with theta + eps_k (eps_k fixed over the episode) and reports a
// cost per timestep q_{k,t} and a terminal cost phi_k. Then, per timestep,
//   M_t = R^-1 g_t g_t' / (g_t' R^-1 g_t)                                      (3.18)
//   J_{k,t} = phi_k + sum_{j>=t} q_{k,j} + 1/2 sum_{j>=t} sum_d (theta_d + M_j eps_{k,d})' R (...)  (3.19)
//   P_{k,t} = exp(-h (J_{k,t} - min_k J) / (max_k J - min_k J)), normalised over k   (3.20)
//   dtheta_t = sum_k P_{k,t} M_t eps_k,   dtheta = (1/N) sum_t dtheta_t             (3.21)
// The min-max form of (3.20) replaces the temperature lambda, as in STOMP and the original
// code. With CostToGo::PerTimestep the sums over j >= t in (3.19) shrink to j = t: on the
// tracking system of eq 3.22 the update is then STOMP's (tested).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "motif/core/callback.hpp"
#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
#include "motif/core/random.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"

namespace motif {

/// Plug-in point: one episode of the user's task. run() executes the policy with parameters
/// theta (D x B) and writes N + 1 costs: q_0 .. q_{N-1}, then the terminal cost. It may be
/// stochastic, drawing only from `rng`; it must be const and safe to call concurrently.
template <class T>
concept Episode = requires(const T& task, const Eigen::MatrixXd& theta, Xoshiro256& rng,
                           Eigen::Ref<Eigen::VectorXd> c) {
  {task.run(theta, rng, c)};
};

enum class CostToGo {
  Cumulative,   ///< eq 3.19: the current and all later costs (PI2 proper)
  PerTimestep,  ///< the current cost only (STOMP's simplification, sec 3.2.3)
};

enum class Pi2Noise {
  Constant,  ///< sigma stays sigma0
  Shaped,    ///< adapted, eps_d ~ N(0, sigma_d^2 R^-1): one scale per dimension
  Diagonal,  ///< adapted, eps_{d,b} ~ N(0, sigma_{d,b}^2): one scale per parameter
};

struct Pi2Parameters {
  int rollouts = 10;              ///< K: new rollouts per iteration
  int reused_rollouts = 0;        ///< best earlier rollouts kept ...
  bool reevaluate_reused = true;  ///< ... and run again every iteration (sec 3.5.1)
  double sigma0 = 1.0;
  Pi2Noise noise = Pi2Noise::Constant;
  double adaptation_inertia = 0.5;  ///< weight of the new fit in the noise update
  double min_sigma = 1e-6;
  double h = 10.0;
  double control_weight = 1.0;  ///< factor on the quadratic control term of eq 3.19
  CostToGo cost_to_go = CostToGo::Cumulative;
  int max_iterations = 100;  ///< for solve()

  void validate(std::string_view where) const {
    // Each slot holds a parameter matrix: keep the sum far below int overflow and memory limits.
    detail::require_in_range(where, "params.rollouts", rollouts, 1, 1 << 20);
    detail::require_in_range(where, "params.reused_rollouts", reused_rollouts, 0, 1 << 20);
    detail::require_positive(where, "params.sigma0", sigma0);
    detail::require_in_range(where, "params.adaptation_inertia", adaptation_inertia, 0.0, 1.0);
    detail::require_non_negative(where, "params.min_sigma", min_sigma);
    detail::require_positive(where, "params.h", h);
    detail::require_non_negative(where, "params.control_weight", control_weight);
    detail::require_at_least(where, "params.max_iterations", max_iterations, 0);
  }
};

/// What Pi2::solve returns: the final parameters and, per iteration, the mean total cost of
/// that iteration's rollouts ([0] is the first iteration's).
struct Pi2Result {
  Status status = Status::NotRun;  ///< MaxIterations, Cancelled (by a callback) or NonFinite
  int iterations = 0;
  Eigen::MatrixXd theta;
  std::vector<double> rollout_cost_history;
};

/// What a PI2 callback sees after each iteration.
struct Pi2IterationInfo {
  int iteration;                 ///< 1-based
  const Eigen::MatrixXd& theta;  ///< the updated parameters
  const Eigen::MatrixXd& sigma;  ///< noise for the next iteration
  double rollout_cost;           ///< mean total cost of this iteration's rollouts
};

namespace detail {

/// Scratch of the PI2 update, sized once (no allocation per iteration).
struct Pi2Workspace {
  Eigen::MatrixXd u;                   // B x N: R^-1 g_t
  Eigen::VectorXd s;                   // N: g_t' R^-1 g_t
  Eigen::MatrixXd theta_g;             // D x N: theta_d' g_t
  Eigen::MatrixXd j, p;                // N x K: cost-to-go, probabilities
  Eigen::VectorXd r_theta;             // B: R theta_d
  std::vector<Eigen::MatrixXd> g_eps;  // per rollout, D x N: g_t' eps_d

  void prepare(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& r_inverse, Index dims, std::size_t rollouts) {
    const Index n = basis.rows();
    u = r_inverse * basis.transpose();
    s.resize(n);
    for (Index t = 0; t < n; ++t) s(t) = basis.row(t).dot(u.col(t));
    theta_g.resize(dims, n);
    r_theta.resize(basis.cols());
    j.resize(n, static_cast<Index>(rollouts));
    p.resize(n, static_cast<Index>(rollouts));
    g_eps.assign(rollouts, Eigen::MatrixXd(dims, n));
  }
};

// The update of eqs 3.18-3.21 for the first `count` rollouts; the workspace must be prepared.
template <class Noise, class Costs>
void pi2_update_into(Pi2Workspace& w, const Eigen::MatrixXd& basis, const Eigen::MatrixXd& r,
                     const Eigen::MatrixXd& theta, const Noise& noise, std::size_t count,
                     const Eigen::MatrixBase<Costs>& costs, const Pi2Parameters& params, Eigen::MatrixXd& update) {
  const Index n = basis.rows(), d = theta.rows();
  const auto k_count = static_cast<Index>(count);
  // M_t eps = u_t (g_t' eps) / s_t, and (theta + M_t eps)' R (theta + M_t eps) =
  // theta' R theta + 2 (theta' g_t)(g_t' eps) / s_t + (g_t' eps)^2 / s_t.
  double theta_r_theta = 0.0;
  for (Index i = 0; i < d; ++i) {
    w.r_theta.noalias() = r * theta.row(i).transpose();
    theta_r_theta += theta.row(i).dot(w.r_theta.transpose());
  }
  w.theta_g.noalias() = theta * basis.transpose();
  for (Index k = 0; k < k_count; ++k) {
    Eigen::MatrixXd& g_eps = w.g_eps[static_cast<std::size_t>(k)];
    g_eps.noalias() = noise[static_cast<std::size_t>(k)] * basis.transpose();
    for (Index t = 0; t < n; ++t) {
      double control = theta_r_theta;
      for (Index i = 0; i < d; ++i)
        control += (2.0 * w.theta_g(i, t) * g_eps(i, t) + g_eps(i, t) * g_eps(i, t)) / w.s(t);
      w.j(t, k) = costs(t, k) + 0.5 * params.control_weight * control;
    }
    if (params.cost_to_go == CostToGo::Cumulative) {
      double acc = costs(n, k);  // terminal
      for (Index t = n - 1; t >= 0; --t) w.j(t, k) = acc += w.j(t, k);
    }
  }
  for (Index t = 0; t < n; ++t) {
    const double lo = w.j.row(t).head(k_count).minCoeff(), range = w.j.row(t).head(k_count).maxCoeff() - lo;
    double sum = 0.0;
    for (Index k = 0; k < k_count; ++k)
      sum += w.p(t, k) = range > 0.0 ? std::exp(-params.h * (w.j(t, k) - lo) / range) : 1.0;
    w.p.row(t).head(k_count) /= sum;
  }
  // dtheta = (1/N) sum_t u_t sum_k P_{k,t} (g_t' eps_k) / s_t, one rank-one term per t.
  update.setZero(d, basis.cols());
  for (Index t = 0; t < n; ++t) {
    const double scale = 1.0 / (w.s(t) * static_cast<double>(n));
    for (Index i = 0; i < d; ++i) {
      double a = 0.0;
      for (Index k = 0; k < k_count; ++k) a += w.p(t, k) * w.g_eps[static_cast<std::size_t>(k)](i, t);
      update.row(i) += (scale * a) * w.u.col(t).transpose();
    }
  }
}

}  // namespace detail

/// The PI2 update from given rollouts (no sampling, no task): the parameter change of eqs
/// 3.18-3.21 for exploration noise `noise[k]` (D x B) and costs `costs` ((N + 1) x K, the
/// last row terminal; PerTimestep ignores it), written into `update` (D x B). Also returns
/// the per-timestep probabilities in `prob` (N x K) if given. r is R, r_inverse its inverse.
inline void pi2_update(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& r, const Eigen::MatrixXd& r_inverse,
                       const Eigen::MatrixXd& theta, const std::vector<Eigen::MatrixXd>& noise,
                       const Eigen::MatrixXd& costs, const Pi2Parameters& params, Eigen::MatrixXd& update,
                       Eigen::MatrixXd* prob = nullptr) {
  constexpr std::string_view where = "motif::pi2_update";
  params.validate(where);
  const Index n = basis.rows(), b = basis.cols();
  if (n < 1 || b < 1) detail::fail_argument(where, "basis", "is empty");
  detail::require_size(where, "r", r.rows(), b, "rows");
  detail::require_size(where, "r", r.cols(), b, "columns");
  detail::require_size(where, "r_inverse", r_inverse.rows(), b, "rows");
  detail::require_size(where, "r_inverse", r_inverse.cols(), b, "columns");
  detail::require_size(where, "theta", theta.cols(), b, "columns");
  if (noise.empty()) detail::fail_argument(where, "noise", "is empty");
  for (const Eigen::MatrixXd& e : noise) {
    detail::require_size(where, "noise[k]", e.rows(), theta.rows(), "rows");
    detail::require_size(where, "noise[k]", e.cols(), b, "columns");
  }
  detail::require_size(where, "costs", costs.rows(), n + 1, "rows (N + 1)");
  detail::require_size(where, "costs", costs.cols(), static_cast<Index>(noise.size()), "columns (one per rollout)");
  detail::require_finite(where, "costs", costs);
  detail::Pi2Workspace w;
  w.prepare(basis, r_inverse, theta.rows(), noise.size());
  detail::pi2_update_into(w, basis, r, theta, noise, noise.size(), costs, params, update);
  if (prob) *prob = w.p;
}

template <class Task>
class Pi2 {
  static_assert(Episode<Task>,
                "motif::Pi2: Task must have `void run(const Eigen::MatrixXd& theta, motif::Xoshiro256& rng, "
                "Eigen::Ref<Eigen::VectorXd> costs) const` writing N + 1 costs");

 public:
  static constexpr std::string_view where = "motif::Pi2";

  /// basis: N x B (row t is g_t); control: B x B symmetric positive definite R. The task is
  /// held by reference and must outlive the optimiser.
  Pi2(const Eigen::MatrixXd&, const Eigen::MatrixXd&, Task&&, const Pi2Parameters& = {}) = delete;  // would dangle
  Pi2(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& control, const Task& task, const Pi2Parameters& params = {})
      : basis_(basis), task_(&task), params_(params) {
    params_.validate(where);
    if (basis.rows() < 1 || basis.cols() < 1) detail::fail_argument(where, "basis", "is empty");
    detail::require_finite(where, "basis", basis);
    detail::require_size(where, "control", control.rows(), basis.cols(), "rows");
    detail::require_size(where, "control", control.cols(), basis.cols(), "columns");
    detail::require_finite(where, "control", control);
    Eigen::LLT<Eigen::MatrixXd> llt(control);
    if (llt.info() != Eigen::Success || !control.isApprox(control.transpose()))
      detail::fail_argument(where, "control", "must be symmetric positive definite");
    for (Index t = 0; t < basis.rows(); ++t)
      if (basis.row(t).isZero(0.0)) detail::fail_argument(where, "basis", "has a zero row " + detail::describe(t));
    control_llt_ = llt;
    r_ = control;
    r_inverse_ = llt.solve(Eigen::MatrixXd::Identity(basis.cols(), basis.cols()));
    r_inverse_frobenius_squared_ = r_inverse_.squaredNorm();
  }

  /// Starts from theta0 (D x B) with the given seed. Sizes the workspace; step() then
  /// allocates nothing (the task's own episodes aside).
  void reset(const Eigen::MatrixXd& theta0, std::uint64_t seed) {
    detail::require_size(where, "theta0", theta0.cols(), basis_.cols(), "columns");
    detail::require_at_least(where, "theta0.rows()", theta0.rows(), 1);
    detail::require_finite(where, "theta0", theta0);
    theta_ = theta0;
    seed_ = seed;
    iteration_ = 0;
    sigma_ = Eigen::MatrixXd::Constant(theta0.rows(), params_.noise == Pi2Noise::Diagonal ? basis_.cols() : 1,
                                       params_.sigma0);
    const auto slots = static_cast<std::size_t>(params_.rollouts + params_.reused_rollouts);
    const Index b = basis_.cols();
    noise_.assign(slots, Eigen::MatrixXd::Zero(theta0.rows(), b));
    params_of_.assign(slots, theta0);
    scratch_.assign(slots, Eigen::VectorXd::Zero(b));
    costs_.setZero(basis_.rows() + 1, static_cast<Index>(slots));
    pool_.assign(static_cast<std::size_t>(params_.reused_rollouts), theta0);
    pool_costs_.setZero(basis_.rows() + 1, params_.reused_rollouts);
    pool_count_ = 0;
    totals_.setZero(static_cast<Index>(slots));
    traj_prob_.setZero(static_cast<Index>(slots));
    order_.resize(slots);
    update_.setZero(theta0.rows(), b);
    work_.prepare(basis_, r_inverse_, theta0.rows(), slots);
    evaluations_ = 0;
  }

  /// One iteration: sample, run the episodes (through the executor), update theta and the
  /// noise, keep the best rollouts. Returns false if a cost was not finite (theta unchanged).
  template <class Executor = SequentialExecutor>
  bool step(Executor&& executor = {}) {
    if (theta_.size() == 0) throw std::logic_error("motif::Pi2::step: call reset(theta0, seed) first");
    const auto fresh = static_cast<std::size_t>(params_.rollouts);
    const std::size_t active = fresh + pool_count_;
    const auto act = static_cast<Index>(active);
    last_active_ = active;
    for (std::size_t j = 0; j < pool_count_; ++j) params_of_[fresh + j] = pool_[j];
    executor.parallel_for(active, [&](std::size_t k, std::size_t) {
      Xoshiro256 gen = rollout_stream(seed_, static_cast<std::uint64_t>(iteration_), k);
      Eigen::MatrixXd& eps = noise_[k];
      if (k < fresh) {
        sample(gen, eps, scratch_[k]);
        params_of_[k] = theta_ + eps;
      } else {
        eps = params_of_[k] - theta_;
      }
      if (k < fresh || params_.reevaluate_reused) {
        Xoshiro256 episode = rollout_stream(~seed_, static_cast<std::uint64_t>(iteration_), k);
        task_->run(params_of_[k], episode, costs_.col(static_cast<Index>(k)));
      } else {
        costs_.col(static_cast<Index>(k)) = pool_costs_.col(static_cast<Index>(k - fresh));
      }
    });
    evaluations_ += static_cast<long>(fresh + (params_.reevaluate_reused ? pool_count_ : 0));
    if (!costs_.leftCols(act).allFinite()) return false;
    detail::pi2_update_into(work_, basis_, r_, theta_, noise_, active, costs_.leftCols(act), params_, update_);
    // Trajectory probabilities of the rollouts' total costs (min-max, as per timestep), for
    // the noise fit and the choice of rollouts to keep.
    totals_.head(act) = costs_.leftCols(act).colwise().sum().transpose();
    const double lo = totals_.head(act).minCoeff(), range = totals_.head(act).maxCoeff() - lo;
    for (Index k = 0; k < act; ++k)
      traj_prob_(k) = range > 0.0 ? std::exp(-params_.h * (totals_(k) - lo) / range) : 1.0;
    traj_prob_.head(act) /= traj_prob_.head(act).sum();
    theta_ += update_;
    adapt_noise(active);
    // Keep the best rollouts by their total cost, ties by index.
    const std::size_t keep = std::min<std::size_t>(pool_.size(), active);
    std::iota(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(active), std::size_t{0});
    // (std::sort with an index tie-break: stable_sort would allocate a buffer.)
    std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(active), [&](std::size_t a, std::size_t b) {
      const double ca = totals_(static_cast<Index>(a)), cb = totals_(static_cast<Index>(b));
      return ca < cb || (ca == cb && a < b);
    });
    for (std::size_t j = 0; j < keep; ++j) {
      pool_[j] = params_of_[order_[j]];
      pool_costs_.col(static_cast<Index>(j)) = costs_.col(static_cast<Index>(order_[j]));
    }
    pool_count_ = keep;
    ++iteration_;
    return true;
  }

  /// Runs one noise-free episode of the current policy (for learning curves).
  Eigen::VectorXd evaluate(std::uint64_t episode_seed) const {
    Eigen::VectorXd c(basis_.rows() + 1);
    Xoshiro256 rng(episode_seed);
    task_->run(theta_, rng, c);
    return c;
  }

  /// Runs params.max_iterations iterations from theta0, the same shape as Stomp::solve: the
  /// callback (see trajopt/result.hpp) gets a Pi2IterationInfo after each and may stop the run.
  template <class Executor = SequentialExecutor, class Callback = NoCallback>
  Pi2Result solve(const Eigen::MatrixXd& theta0, std::uint64_t seed, Executor&& executor = {},
                  Callback&& callback = {}) {
    reset(theta0, seed);
    Pi2Result r;
    r.status = Status::MaxIterations;
    detail::callback_begin(callback, Pi2IterationInfo{0, theta_, sigma_, std::numeric_limits<double>::quiet_NaN()});
    r.rollout_cost_history.reserve(std::min<std::size_t>(static_cast<std::size_t>(params_.max_iterations), 4096));
    while (iteration_ < params_.max_iterations) {
      if (!step(executor)) {
        r.status = Status::NonFinite;
        break;
      }
      const double mean = totals_.head(static_cast<Index>(last_active_)).mean();
      r.rollout_cost_history.push_back(mean);
      if (detail::callback_iteration(callback, Pi2IterationInfo{iteration_, theta_, sigma_, mean}) == Control::Stop) {
        r.status = Status::Cancelled;
        break;
      }
    }
    r.iterations = iteration_;
    r.theta = theta_;
    detail::callback_end(callback, r);
    return r;
  }

  const Eigen::MatrixXd& theta() const noexcept { return theta_; }
  const Eigen::MatrixXd& sigma() const noexcept { return sigma_; }  ///< D x 1, or D x B (Diagonal)
  int iteration() const noexcept { return iteration_; }
  long evaluations() const noexcept { return evaluations_; }  ///< episodes run so far
  std::size_t kept() const noexcept { return pool_count_; }
  const Eigen::MatrixXd& r_inverse() const noexcept { return r_inverse_; }

 private:
  void sample(Xoshiro256& gen, Eigen::MatrixXd& eps, Eigen::VectorXd& z) const {
    for (Index i = 0; i < eps.rows(); ++i)
      for (Index b = 0; b < eps.cols(); ++b) eps(i, b) = standard_normal(gen);
    if (params_.noise == Pi2Noise::Diagonal) {
      eps.array() *= sigma_.array();
      return;
    }
    // eps_d = sigma_d L^-T z with R = L L': covariance sigma_d^2 R^-1.
    for (Index i = 0; i < eps.rows(); ++i) {
      z = eps.row(i).transpose();
      control_llt_.matrixU().solveInPlace(z);
      eps.row(i) = sigma_(i, 0) * z.transpose();
    }
  }

  // PI2-CMA: the probability-weighted second moment of the noise, constrained to the shape
  // of R^-1 as STOMP's (eq 3.26) or to a diagonal.
  void adapt_noise(std::size_t active) {
    if (params_.noise == Pi2Noise::Constant) return;
    const double g = params_.adaptation_inertia;
    Eigen::VectorXd& r_eps = scratch_[0];  // free again after the rollouts
    for (Index i = 0; i < theta_.rows(); ++i) {
      if (params_.noise == Pi2Noise::Shaped) {
        // Eqs 3.25-3.26: the least-squares sigma^2 with sum_k P_k eps_k eps_k' ~ sigma^2 R^-1
        // (Frobenius), i.e. sum_k P_k eps_k' R^-1 eps_k / ||R^-1||_F^2. (The likelihood form
        // eps' R eps / B would hardly move: it is a chi-square of B degrees of freedom for
        // every rollout, whichever the probabilities favour.)
        double fit = 0.0;
        for (std::size_t k = 0; k < active; ++k) {
          r_eps.noalias() = r_inverse_ * noise_[k].row(i).transpose();
          fit += traj_prob_(static_cast<Index>(k)) * noise_[k].row(i).dot(r_eps.transpose());
        }
        fit = std::sqrt(fit / r_inverse_frobenius_squared_);
        sigma_(i, 0) = std::max(g * fit + (1.0 - g) * sigma_(i, 0), params_.min_sigma);
      } else {
        for (Index b = 0; b < basis_.cols(); ++b) {
          double fit = 0.0;
          for (std::size_t k = 0; k < active; ++k)
            fit += traj_prob_(static_cast<Index>(k)) * noise_[k](i, b) * noise_[k](i, b);
          sigma_(i, b) = std::max(g * std::sqrt(fit) + (1.0 - g) * sigma_(i, b), params_.min_sigma);
        }
      }
    }
  }

  Eigen::MatrixXd basis_;
  const Task* task_;
  Pi2Parameters params_;
  Eigen::LLT<Eigen::MatrixXd> control_llt_;
  Eigen::MatrixXd r_, r_inverse_, theta_, sigma_, costs_, pool_costs_, update_;
  Eigen::VectorXd totals_, traj_prob_;
  double r_inverse_frobenius_squared_ = 1.0;
  std::vector<Eigen::MatrixXd> noise_, params_of_, pool_;
  std::vector<Eigen::VectorXd> scratch_;  // per rollout
  std::vector<std::size_t> order_;
  std::size_t pool_count_ = 0;
  detail::Pi2Workspace work_;
  std::uint64_t seed_ = 0;
  int iteration_ = 0;
  long evaluations_ = 0;
  std::size_t last_active_ = 0;  // rollouts of the last step (fresh + reused)
};

}  // namespace motif
