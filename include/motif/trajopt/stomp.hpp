// STOMP: Stochastic Trajectory Optimization for Motion Planning (seed sec 3.2, Tables 3.1
// and 3.2), with noise adaptation (eqs 3.24-3.27) and rollout reuse (sec 3.5.1).
//
// One iteration:
//   1. K noisy rollouts theta + eps_k, eps_k ~ N(0, sigma^2 R^{-1}) per dimension, plus the
//      best reused rollouts of earlier iterations, all (re-)evaluated by the cost; optionally
//      evaluated at theta + M eps_k and joined by the noiseless mean, as the authors' code;
//   2. per-timestep cost S(k, t) = q(k, t) + the control cost's share at t (its squared
//      differences centred on t);
//   3. per-timestep probabilities P(k, t) = exp(-h (S - min S) / (max S - min S)), normalised
//      over k (eq 3.23); min/max per timestep (the seed's text) or over all timesteps;
//   4. theta += M sum_k P(k, t) eps_k(t), with M the column-scaled R^{-1}, each timestep's
//      term scaled by the spread of costs there (as the original code does); the sums run
//      over fixed blocks of rollouts, then over the blocks in order;
//   5. noise: sigma_new = sqrt(<Sigma~, R^{-1}>_F / ||R^{-1}||_F^2) with Sigma~ the
//      probability-weighted covariance of the eps_k, sigma = max(gamma sigma_new +
//      (1 - gamma) sigma, sigma_min) (Table 3.2 steps 5-8); or geometric decay;
//   6. keep the best rollouts for reuse; evaluate the new mean.
//
// The rollouts of iteration i draw from rollout_stream(seed, i, k): results are
// bit-identical for any executor. step() allocates nothing. A rollout whose cost is not
// finite gets zero probability and is counted (nonfinite_rollouts()); only a mean whose cost
// is not finite ends a run (Status::NonFinite). The cost's workspace (if it declares one)
// is kept per worker; its project() hook (if any) is applied to every rollout and mean.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string_view>
#include <vector>

#include "motif/concepts/trajectory_cost.hpp"
#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
#include "motif/core/exp.hpp"
#include "motif/core/random.hpp"
#include "motif/core/status.hpp"
#include "motif/smoothing/control_cost.hpp"
#include "motif/smoothing/sampler.hpp"
#include "motif/trajopt/problem.hpp"
#include "motif/trajopt/result.hpp"

namespace motif {

enum class NoiseUpdate {
  Adaptive,        ///< Table 3.2: fit sigma to the probability-weighted noise
  GeometricDecay,  ///< the original STOMP: sigma *= decay each iteration (1 = constant)
};

enum class ProbabilityScaling {
  PerTimestep,  ///< min/max over rollouts at each timestep (eq 3.23 as the seed writes it)
  Global,       ///< min/max over rollouts and timesteps (the original code)
  /// One weight per rollout from its total cost, min/max over rollouts, the same at every
  /// timestep: the update weighs whole trajectories (the original code's "total cumulation"
  /// switch; not the seed's per-timestep STOMP, docs/stomp.md).
  Trajectory,
};

struct StompParameters {
  int rollouts = 20;        ///< K: new noisy rollouts per iteration
  int reused_rollouts = 0;  ///< best earlier rollouts kept for the next iterations
  /// Evaluate kept rollouts again in every iteration (sec 3.5.1: on a stochastic cost a lucky
  /// rollout must not dominate). A deterministic cost may skip it and reuse their costs.
  bool reevaluate_reused = true;
  double sigma0 = 1.0;  ///< initial noise standard deviation (all dimensions)
  NoiseUpdate noise_update = NoiseUpdate::Adaptive;
  double adaptation_inertia = 0.2;  ///< gamma of eq 3.27
  double min_sigma = 1e-3;          ///< sigma_min of eq 3.27
  double decay = 0.99;              ///< factor per iteration for GeometricDecay
  double h = 10.0;                  ///< sensitivity of the exponentiated cost (eq 3.23)
  /// With PerTimestep scaling: scale the update at timestep t by the spread of the rollouts'
  /// costs there (max - min), relative to the largest spread, so that timesteps where no
  /// rollout did better or worse move little. The original STOMP code does this; the seed's
  /// text does not say. (With Global scaling every timestep has the same spread.)
  bool weight_by_cost_spread = true;
  ProbabilityScaling scaling = ProbabilityScaling::Global;  // measured best: docs/stomp.md
  /// Evaluate each rollout where the update can take the mean, theta + M eps, instead of at
  /// theta + eps. The original code does this, and it is what makes the seed's claim exact
  /// that the new mean is a convex combination of evaluated trajectories (sec 3.2.5). M
  /// shrinks and smooths the noise, so sigma0 needs to be larger (docs/stomp.md).
  bool evaluate_projected = false;
  /// The noiseless mean joins the rollouts (eps = 0) as in the original code: when no
  /// rollout beats it, it keeps most of the weight and the mean moves little.
  bool include_mean = false;
  int max_iterations = 500;
  double cost_tolerance = 0.0;  ///< stop when the cost improved by <= this fraction ...
  int convergence_window = 10;  ///< ... over this many iterations (0 tolerance: never)

  void validate(std::string_view where) const {
    detail::require_at_least(where, "params.rollouts", rollouts, 1);
    detail::require_at_least(where, "params.reused_rollouts", reused_rollouts, 0);
    detail::require_positive(where, "params.sigma0", sigma0);
    detail::require_in_range(where, "params.adaptation_inertia", adaptation_inertia, 0.0, 1.0);
    detail::require_non_negative(where, "params.min_sigma", min_sigma);
    detail::require_positive(where, "params.decay", decay);
    detail::require_positive(where, "params.h", h);
    // Each slot holds a trajectory: keep the sum far below int overflow and memory limits.
    detail::require_in_range(where, "params.rollouts", rollouts, 1, 1 << 20);
    detail::require_in_range(where, "params.reused_rollouts", reused_rollouts, 0, 1 << 20);
    detail::require_at_least(where, "params.max_iterations", max_iterations, 0);
    detail::require_non_negative(where, "params.cost_tolerance", cost_tolerance);
    detail::require_at_least(where, "params.convergence_window", convergence_window, 1);
  }
};

template <int Dof, class Cost>
class Stomp {
  static_assert(TrajectoryCost<Cost, Dof>,
                "motif::Stomp: Cost must have `void evaluate(const motif::Trajectory<Dof>& x, "
                "double dt, Eigen::Ref<Eigen::VectorXd> per_column_cost) const`");

 public:
  using Matrix = Eigen::Matrix<double, Dof, Eigen::Dynamic>;
  static constexpr std::string_view where = "motif::Stomp";

  /// The cost is held by reference: it must outlive the optimiser. The constructor sizes
  /// the workspace for the problem's straight line but does not evaluate the cost: the first
  /// step() or solve() does.
  Stomp(const Problem<Dof>& problem, const Cost& cost, const StompParameters& params = {})
      : problem_(problem), state_cost_(&cost), params_(params) {
    problem_.validate(where);
    params_.validate(where);
    control_ = problem_.control_cost();
    prepare(problem_.straight_line(), 0);
  }
  Stomp(const Problem<Dof>&, Cost&&, const StompParameters& = {}) = delete;  // the cost would dangle

  const Problem<Dof>& problem() const noexcept { return problem_; }
  const StompParameters& parameters() const noexcept { return params_; }
  const ControlCost<Dof>& control_cost() const noexcept { return control_; }

  /// Starts over from `initial` (Dof x (N + 2), endpoints equal to the problem's) with the
  /// given seed, and evaluates it. Sizes the workspace (reusing it when the sizes match);
  /// step() then allocates nothing.
  void reset(const Trajectory<Dof>& initial, std::uint64_t seed) {
    prepare(initial, seed);
    evaluate_initial();
  }

  /// The same for a new problem (start, goal, horizon) with the same cost and parameters.
  void reset(const Problem<Dof>& problem, const Trajectory<Dof>& initial, std::uint64_t seed) {
    problem.validate(where);
    problem_ = problem;
    control_ = problem_.control_cost();
    reset(initial, seed);
  }

  /// Rollouts whose cost was not finite, over the run so far (they got zero probability).
  std::size_t nonfinite_rollouts() const noexcept { return nonfinite_rollouts_; }

 private:
  void prepare(const Trajectory<Dof>& initial, std::uint64_t seed) {
    detail::check_initial(where, problem_, initial);
    const Index dims = problem_.start.size(), n = problem_.waypoints;
    const auto slots =
        static_cast<std::size_t>(params_.rollouts + params_.reused_rollouts) + (params_.include_mean ? 1 : 0);
    seed_ = seed;
    iteration_ = 0;
    theta_ = initial;
    previous_theta_ = initial;
    sigma_ = JointVector<Dof>::Constant(dims, params_.sigma0);
    rollouts_.assign(slots, initial);
    noise_.assign(slots, Matrix::Zero(dims, n));
    pool_.assign(static_cast<std::size_t>(params_.reused_rollouts), initial);
    pool_count_ = 0;
    costs_.setZero(n + 2, static_cast<Index>(slots));
    pool_costs_.setZero(n + 2, params_.reused_rollouts);
    spread_.setZero(n);
    totals_.setZero(static_cast<Index>(slots));
    whitened_.setZero(dims, static_cast<Index>(slots));
    slot_.assign(slots, SlotResult{0.0, 0.0, 0.0, JointVector<Dof>::Zero(dims)});
    whiten_scratch_.assign(1, Matrix::Zero(dims, static_cast<Index>(slots)));
    range_lo_.assign(1, Eigen::VectorXd::Zero(n));
    range_hi_ = range_lo_;
    range_prob_ = range_lo_;
    range_start_.assign(2, 0);
    const std::size_t blocks = (slots + reduction_block - 1) / reduction_block;
    block_update_.assign(blocks, Matrix::Zero(dims, n));
    block_weight_.setZero(n, static_cast<Index>(blocks));
    lo_.setZero(n);
    scale_.setZero(n);
    weight_.setZero(n);
    traj_prob_.setZero(static_cast<Index>(slots));
    update_.setZero(dims, n);
    order_.resize(slots);
    finite_.assign(slots, 1);
    mean_cost_vector_.setZero(n + 2);
    scratch_.resize(1, Matrix::Zero(dims, n));  // more on the first step with a larger executor
    if (workspaces_.empty()) workspaces_.push_back(make_workspace_for(*state_cost_));
    nonfinite_rollouts_ = 0;
    cost_ = std::numeric_limits<double>::quiet_NaN();
    evaluated_ = false;
  }
  void evaluate_initial() {
    project_iterate(*state_cost_, theta_);
    cost_ = evaluate_mean();
    evaluated_ = true;
  }

 public:
  /// One STOMP iteration. Returns false if the new mean's cost was not finite (the mean
  /// trajectory and its cost are then left as they were); rollouts whose cost was not finite
  /// only lose their weight. The first step after construction evaluates the initial mean.
  template <class Executor>
  bool step(Executor& executor) {
    constexpr bool has_project_hook = requires(const Cost& c, Trajectory<Dof>& y) {
      c.project(y);
    };
    if (!evaluated_) evaluate_initial();
    if (!std::isfinite(cost_)) return false;
    ensure_scratch(executor.workers());
    const Index n = problem_.waypoints;
    const auto fresh = static_cast<std::size_t>(params_.rollouts);
    const std::size_t kept = fresh + pool_count_;                      // fresh and reused rollouts
    const std::size_t active = kept + (params_.include_mean ? 1 : 0);  // and the mean, last
    const double dt = problem_.dt();
    const double cw = problem_.control_weight;
    const bool projected = params_.evaluate_projected;

    // 1. Rollouts: sample (fresh) or recall (reused), then evaluate. Independent per k. Each
    // worker takes one contiguous range of slots with about as many cost evaluations as the
    // others, and in step 3 the blocks of reduction_block slots that start in its range, so
    // that a rollout's noise is written and read by the same core (handed out one at a time,
    // half of every rollout's noise crossed between the cores and two threads were slower
    // than one). The blocks, not the ranges, fix the order of the sums in step 4: the bits
    // do not depend on the thread count.
    for (std::size_t j = 0; j < pool_count_; ++j) rollouts_[fresh + j] = pool_[j];
    const std::size_t blocks = (active + reduction_block - 1) / reduction_block;
    const std::size_t ranges = std::min(executor.workers(), active);
    {
      const std::size_t reevaluated = params_.reevaluate_reused ? pool_count_ : 0;
      auto evaluations_before = [&](std::size_t k) {  // cost evaluations in slots [0, k)
        return std::min(k, fresh) + std::min(k > fresh ? k - fresh : 0, reevaluated);
      };
      const std::size_t total = evaluations_before(active);
      range_start_[0] = 0;
      for (std::size_t r = 1; r < ranges; ++r) {
        std::size_t k = range_start_[r - 1] + 1;  // every range gets at least one slot
        while (k < active - (ranges - r) && evaluations_before(k) * ranges < total * r) ++k;
        range_start_[r] = k;
      }
      range_start_[ranges] = active;
    }
    auto block_end = [&](std::size_t b) { return std::min(active, b * reduction_block); };
    // The first block that starts at or after slot k.
    auto block_from = [&](std::size_t k) { return (k + reduction_block - 1) / reduction_block; };
    const bool per_timestep = params_.scaling == ProbabilityScaling::PerTimestep;
    auto rollout = [&](std::size_t k, std::size_t worker) {
      Trajectory<Dof>& x = rollouts_[k];
      Matrix& eps = noise_[k];
      Matrix& tmp = scratch_[worker];
      // The noise that leads from theta to x: x - theta, or M^{-1} (x - theta) when the
      // rollouts are evaluated at theta + M eps.
      auto noise_of_x = [&] {
        if (!projected) {
          eps = x.middleCols(1, n) - theta_.middleCols(1, n);
          return;
        }
        tmp = x.middleCols(1, n) - theta_.middleCols(1, n);
        control_.unproject(tmp, eps);
      };
      const auto kk = static_cast<Index>(k);
      if (k == kept) {  // the noiseless mean, cost known from the last iteration
        x = theta_;
        eps.setZero();
        costs_.col(kk) = mean_cost_vector_;
        control_.add_per_column(x, cw, costs_.col(kk));
        slot_[k].total = costs_.col(kk).sum();
        slot_[k].lo = costs_.col(kk).segment(1, n).minCoeff();
        slot_[k].hi = costs_.col(kk).segment(1, n).maxCoeff();
        slot_[k].whitened.setZero();
        return;
      }
      if (k < fresh) {
        Xoshiro256 gen = rollout_stream(seed_, iteration_, k);
        sample_smooth_noise(control_.cholesky(), sigma_, gen, eps);
        if (projected) {
          tmp = eps;
          control_.project_in_place(tmp);
          x.middleCols(1, n) = theta_.middleCols(1, n) + tmp;
        } else {
          x.middleCols(1, n) = theta_.middleCols(1, n) + eps;
        }
        if constexpr (requires { state_cost_->project(x); }) {
          state_cost_->project(x);
          noise_of_x();
        }
      } else {
        noise_of_x();
      }
      // Fresh rollouts are theta + finite noise and kept ones were finite when kept: only a
      // project hook can make a rollout non-finite, and then it is never handed to the cost.
      if (has_project_hook && !x.allFinite()) {
        costs_.col(kk).setConstant(std::numeric_limits<double>::quiet_NaN());
      } else if (k < fresh || params_.reevaluate_reused) {
        evaluate_cost<Dof>(*state_cost_, x, dt, costs_.col(kk), workspaces_[worker]);
        control_.add_per_column(x, cw, costs_.col(kk));  // costs_ now holds state + control
      } else {
        costs_.col(kk) = pool_costs_.col(static_cast<Index>(k - fresh));
      }
      slot_[k].total = costs_.col(kk).sum();
      slot_[k].lo = costs_.col(kk).segment(1, n).minCoeff();  // used only if the total is finite
      slot_[k].hi = costs_.col(kk).segment(1, n).maxCoeff();
      // ||L^{-1} eps||^2 = eps' R^{-1} eps per dimension, for the noise fit.
      if (params_.noise_update != NoiseUpdate::Adaptive) return;
      tmp = eps;
      control_.cholesky().solve_lower_in_place(tmp);
      // Into column k of a Dof x slots matrix, the same expression as into whitened_ before:
      // reduced straight into the fixed-size record, Eigen gave other bits (measured). The
      // record's copy is kept because the gather reads it faster than the worker's scratch.
      Matrix& w = whiten_scratch_[worker];
      w.col(kk) = tmp.rowwise().squaredNorm();
      slot_[k].whitened = w.col(kk);
    };
    executor.parallel_for(ranges, [&](std::size_t r, std::size_t worker) {
      const std::size_t k0 = range_start_[r], k1 = range_start_[r + 1];
      for (std::size_t k = k0; k < k1; ++k) rollout(k, worker);
      if (!per_timestep) return;
      // This range's min and max cost per timestep (exact in any order: min and max round
      // nothing), over its rollouts whose total is finite.
      auto lo = range_lo_[r].head(n), hi = range_hi_[r].head(n);
      lo.setConstant(std::numeric_limits<double>::infinity());
      hi.setConstant(-std::numeric_limits<double>::infinity());
      for (std::size_t k = k0; k < k1; ++k) {
        if (!std::isfinite(slot_[k].total)) continue;
        const auto kk = static_cast<Index>(k);
        for (Index t = 0; t < n; ++t) {
          const double c = timestep_cost(t, kk);
          lo(t) = std::min(lo(t), c);
          hi(t) = std::max(hi(t), c);
        }
      }
    });
    // Gathered here rather than written by the workers: neighbouring slots share cache lines.
    for (std::size_t k = 0; k < active; ++k) {
      const auto kk = static_cast<Index>(k);
      totals_(kk) = slot_[k].total;
      finite_[k] = std::isfinite(totals_(kk)) ? 1 : 0;
      if (params_.noise_update == NoiseUpdate::Adaptive) whitened_.col(kk) = slot_[k].whitened;
    }
    std::size_t finite_count = 0;
    for (std::size_t k = 0; k < active; ++k) finite_count += finite_[k];
    nonfinite_rollouts_ += active - finite_count;

    // 2-3. Per-timestep probabilities (zero for a rollout whose cost is not finite).
    const auto act = static_cast<Index>(active);
    const bool all_finite = finite_count == active;  // the common case: no test per rollout
    auto usable = [&](Index k) { return all_finite || finite_[static_cast<std::size_t>(k)] != 0; };
    double gmin = 0.0, grange = 0.0;
    const bool whole = params_.scaling == ProbabilityScaling::Trajectory;
    if (!per_timestep) {
      gmin = std::numeric_limits<double>::infinity();
      double gmax = -gmin;
      for (Index k = 0; k < act; ++k)
        if (usable(k)) {
          const SlotResult& s = slot_[static_cast<std::size_t>(k)];
          gmin = std::min(gmin, whole ? s.total : s.lo);
          gmax = std::max(gmax, whole ? s.total : s.hi);
        }
      grange = gmax - gmin;
    }
    Eigen::VectorXd& lo = lo_;
    Eigen::VectorXd& range = spread_;
    if (per_timestep) {
      lo = range_lo_[0].head(n);
      range = range_hi_[0].head(n);
      for (std::size_t r = 1; r < ranges; ++r) {
        lo = lo.cwiseMin(range_lo_[r].head(n));
        range = range.cwiseMax(range_hi_[r].head(n));
      }
      range -= lo;
    } else {
      lo.setConstant(gmin);
      range.setConstant(grange);
    }
    // -h / range, or 0 where every rollout costs the same (exp(0) = 1: equal weights).
    for (Index t = 0; t < n; ++t) scale_(t) = range(t) > 0.0 ? -params_.h / range(t) : 0.0;

    // 3-4. Per block: the weights exp(-h (S - min) / range) of its rollouts and their
    // weighted noise, summed in rollout order (each worker its own blocks); then the blocks
    // in block order, normalised per timestep (smoothed by M below).
    executor.parallel_for(ranges, [&](std::size_t r, std::size_t) {
      for (std::size_t b = block_from(range_start_[r]); b < block_from(range_start_[r + 1]); ++b) {
        Matrix& u = block_update_[b];
        auto w = block_weight_.col(static_cast<Index>(b));
        u.setZero();
        w.setZero();
        double* p = range_prob_[r].data();
        for (std::size_t k = b * reduction_block; k < block_end(b + 1); ++k) {
          const auto kk = static_cast<Index>(k);
          if (!usable(kk)) continue;
          const Matrix& eps = noise_[k];
          if (whole)
            std::fill(p, p + n, (totals_(kk) - lo(0)) * scale_(0));
          else
            for (Index t = 0; t < n; ++t) p[t] = (timestep_cost(t, kk) - lo(t)) * scale_(t);
          table_exp_in_place(p, static_cast<std::size_t>(n));  // the row's weights, on lanes
          for (Index t = 0; t < n; ++t) {
            w(t) += p[t];
            u.col(t) += p[t] * eps.col(t);
          }
        }
      }
    });
    update_ = block_update_[0];
    weight_ = block_weight_.col(0);
    for (std::size_t b = 1; b < blocks; ++b) {
      update_ += block_update_[b];
      weight_ += block_weight_.col(static_cast<Index>(b));
    }
    for (Index t = 0; t < n; ++t) {
      if (weight_(t) > 0.0)
        update_.col(t) *= 1.0 / weight_(t);
      else
        update_.col(t).setZero();  // every weight underflowed, or no rollout is usable
    }
    if (params_.weight_by_cost_spread) {
      const double top = std::max(spread_.maxCoeff(), spread_.mean());
      if (top > 0.0)
        for (Index t = 0; t < n; ++t) update_.col(t) *= spread_(t) / top;
    }
    if (finite_count == 0) update_.setZero();  // spread_ is meaningless then
    control_.project_in_place(update_);
    previous_theta_ = theta_;
    theta_.middleCols(1, n) += update_;
    project_iterate(*state_cost_, theta_);

    // 5. Noise for the next iteration.
    if (params_.noise_update == NoiseUpdate::Adaptive && finite_count > 0) {
      min_max_probabilities(totals_.head(act), traj_prob_.head(act));
      const double g = params_.adaptation_inertia;
      for (Index d = 0; d < sigma_.size(); ++d) {
        const double fitted =
            std::sqrt(whitened_.row(d).head(act).dot(traj_prob_.head(act)) / control_.inverse_frobenius_squared());
        sigma_(d) = std::max(g * fitted + (1.0 - g) * sigma_(d), params_.min_sigma);
      }
    } else if (params_.noise_update == NoiseUpdate::GeometricDecay) {
      sigma_ *= params_.decay;
    }

    // 6. Keep the best rollouts, in cost order (ties by index, so the choice is stable).
    std::size_t finite_kept = 0;  // the mean is not kept: it is the next mean's start
    for (std::size_t k = 0; k < kept; ++k) finite_kept += finite_[k];
    const std::size_t keep = std::min<std::size_t>(pool_.size(), finite_kept);
    if (keep > 0) {
      std::iota(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(kept), std::size_t{0});
      std::partial_sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(keep),
                        order_.begin() + static_cast<std::ptrdiff_t>(kept), [&](std::size_t a, std::size_t b) {
                          const double inf = std::numeric_limits<double>::infinity();
                          const double ca = finite_[a] ? totals_(static_cast<Index>(a)) : inf;
                          const double cb = finite_[b] ? totals_(static_cast<Index>(b)) : inf;
                          return ca < cb || (ca == cb && a < b);
                        });
      for (std::size_t j = 0; j < keep; ++j) {
        pool_[j] = rollouts_[order_[j]];
        pool_costs_.col(static_cast<Index>(j)) = costs_.col(static_cast<Index>(order_[j]));
      }
      pool_count_ = keep;
    }

    const double previous_cost = cost_;
    cost_ = evaluate_mean();
    if (!std::isfinite(cost_)) {
      theta_ = previous_theta_;
      cost_ = previous_cost;
      return false;
    }
    ++iteration_;
    return true;
  }

  bool step() {
    SequentialExecutor sequential;
    return step(sequential);
  }

  /// Runs up to params.max_iterations from `initial`.
  template <class Executor = SequentialExecutor, class Callback = NoCallback>
  Result<Dof> solve(const Trajectory<Dof>& initial, std::uint64_t seed, Executor&& executor = {},
                    Callback&& callback = {}) {
    reset(initial, seed);
    Result<Dof> r = detail::run_iterations<Dof>(
        *this, params_.max_iterations, params_.cost_tolerance, params_.convergence_window, executor, callback,
        [this](Result<Dof>& res) {
          if (res.sigma_history.empty())
            res.sigma_history.reserve(
                std::min(static_cast<std::size_t>(params_.max_iterations), detail::history_reserve_limit));
          res.sigma_history.push_back(sigma_);
        });
    r.nonfinite_rollouts = nonfinite_rollouts_;
    return r;
  }

  IterationInfo<Dof> iteration_info() const noexcept {
    return {iteration_, cost_, theta_, &sigma_, &mean_cost_vector_};
  }
  const Trajectory<Dof>& trajectory() const noexcept { return theta_; }
  double cost() const noexcept { return cost_; }
  const JointVector<Dof>& sigma() const noexcept { return sigma_; }
  int iteration() const noexcept { return iteration_; }
  /// The rollouts of the last iteration (fresh first, then reused).
  const std::vector<Trajectory<Dof>>& rollouts() const noexcept { return rollouts_; }

 private:
  double timestep_cost(Index t, Index k) const noexcept { return costs_(t + 1, k); }

  // exp(-h (c - min) / (max - min)) over the finite costs, normalised; uniform when all
  // are equal; zero for a cost that is not finite.
  template <class In, class Out>
  void min_max_probabilities(const In& c, Out&& p) const noexcept {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Index k = 0; k < c.size(); ++k)
      if (finite_[static_cast<std::size_t>(k)]) lo = std::min(lo, c(k)), hi = std::max(hi, c(k));
    const double range = hi - lo;
    for (Index k = 0; k < c.size(); ++k)
      p(k) = !finite_[static_cast<std::size_t>(k)] ? 0.0
             : range > 0.0                         ? std::exp(-params_.h * (c(k) - lo) / range)
                                                   : 1.0;
    p /= p.sum();
  }

  double evaluate_mean() {
    if (!theta_.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    evaluate_cost<Dof>(*state_cost_, theta_, problem_.dt(), mean_cost_vector_, workspaces_[0]);
    return mean_cost_vector_.sum() + problem_.control_weight * control_.value(theta_);
  }

  void ensure_scratch(std::size_t workers) {
    if (scratch_.size() < workers) scratch_.resize(workers, Matrix::Zero(problem_.start.size(), problem_.waypoints));
    if (whiten_scratch_.size() < workers)
      whiten_scratch_.resize(workers, Matrix::Zero(problem_.start.size(), costs_.cols()));
    for (auto* v : {&range_lo_, &range_hi_, &range_prob_})
      if (v->size() < workers) v->resize(workers, Eigen::VectorXd::Zero(problem_.waypoints));
    if (range_start_.size() < workers + 1) range_start_.resize(workers + 1, 0);
    while (workspaces_.size() < workers) workspaces_.push_back(make_workspace_for(*state_cost_));
  }

  Problem<Dof> problem_;
  const Cost* state_cost_;
  StompParameters params_;
  ControlCost<Dof> control_;

  std::uint64_t seed_ = 0;
  int iteration_ = 0;
  Trajectory<Dof> theta_, previous_theta_;
  JointVector<Dof> sigma_;
  double cost_ = 0.0;

  std::vector<Trajectory<Dof>> rollouts_, pool_;
  std::size_t pool_count_ = 0;
  std::vector<Matrix> noise_, scratch_, whiten_scratch_;
  Eigen::MatrixXd costs_;       // (N + 2) x slots: column k = per-column cost of rollout k
  Eigen::MatrixXd pool_costs_;  // the same for the kept rollouts
  Eigen::VectorXd totals_, traj_prob_, mean_cost_vector_, spread_;
  Matrix whitened_;  // Dof x slots: eps' R^{-1} eps per dimension
  // What a worker computes for one slot, a cache line (or more) apart from the next slot's.
  struct alignas(64) SlotResult {
    double total, lo, hi;  // the sum of the slot's per-column costs; min and max over timesteps
    JointVector<Dof> whitened;
  };
  std::vector<SlotResult> slot_;
  // The update is summed per block of this many slots, then over blocks in order. 5 splits
  // K = 20 or 50 rollouts, with or without the mean, evenly or within one over two workers.
  static constexpr std::size_t reduction_block = 5;
  std::vector<Eigen::VectorXd> range_lo_, range_hi_;  // per range: min and max cost per timestep
  std::vector<Eigen::VectorXd> range_prob_;           // per range: one rollout's weights
  std::vector<std::size_t> range_start_;              // ranges + 1 slot boundaries
  std::vector<Matrix> block_update_;                  // per block: sum_k p(k, t) eps_k(t)
  Eigen::MatrixXd block_weight_;                      // N x blocks: sum_k p(k, t)
  Eigen::VectorXd lo_, scale_, weight_;               // per timestep: min cost, -h / range, total weight
  Matrix update_;
  std::vector<std::size_t> order_;
  std::vector<unsigned char> finite_;          // per slot: its cost was finite this iteration
  std::vector<workspace_t<Cost>> workspaces_;  // the cost's scratch, one per worker
  std::size_t nonfinite_rollouts_ = 0;
  bool evaluated_ = false;  // the mean's cost is known (reset() or the first step())
};

}  // namespace motif
