// Path-integral inverse reinforcement learning (seed sec 4.2, eqs 4.4-4.6): the weights w of
// a cost linear in features, learned from demonstrations that are locally optimal.
//
// Each example is a demonstration's feature vector phi_i and those of K samples phi_ik drawn
// around it (noise ~ R^-1, so that locality is measured by control cost). The likelihood of
// the demonstration is exp(-w.phi_i) / sum_k exp(-w.phi_ik) (eq 4.4); the objective is
//
//   minimise_w  sum_i [ w.phi_i + log sum_k exp(-w.phi_ik) ] + lambda |w|_1     (eq 4.6)
//
// solved with OWL-QN. As in the original implementation the demonstration may be counted
// in its own normaliser (`include_demonstration`, default), which keeps each term >= 0 and
// bounded below. Eq 4.5's per-timestep product is the same objective with one example per
// (demonstration, timestep) holding the feature counts from that timestep on. lambda is
// chosen by cross-validation (`cross_validate_irl`) as the original code did.
//
// Every function takes an optional executor (last): the examples' terms are computed on its
// workers and added in example order, so the result is bit-identical for any thread count.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/optim/lambda_search.hpp"
#include "motif/optim/owlqn.hpp"

namespace motif {

/// One demonstration and its local samples: `samples` has a row of F features per sample.
struct IrlExample {
  Eigen::VectorXd demonstration;
  Eigen::MatrixXd samples;
};

struct IrlParameters {
  bool include_demonstration = true;  ///< count the demonstration in its own normaliser
  OwlqnParameters solver{};
  /// Empty, or one entry per feature: true holds that weight at w_f >= 0 (a feature whose
  /// negative weight would make the planner's objective unbounded, such as a squared rate).
  Eigen::Array<bool, Eigen::Dynamic, 1> non_negative;
  /// cross_validate_irl's stopping rule (the seed's by default).
  LambdaPath lambda_path = LambdaPath::StopAtFirstRise;
};

struct IrlFit {
  Eigen::VectorXd weights;
  double loss = 0.0;       ///< the data term of eq 4.6 at the weights (no L1 term)
  double objective = 0.0;  ///< loss + lambda |w|_1
  int iterations = 0;
  Status status = Status::NotRun;
};

namespace detail {

// Every example has F features (F >= 1, those of the first), at least one sample, and only
// finite numbers; `also(name, example)` checks what a kind of example adds.
template <class Example, class Also>
void check_examples(std::string_view where, const std::vector<Example>& examples, Also&& also) {
  if (examples.empty()) fail_argument(where, "examples", "is empty");
  const Index f = examples.front().demonstration.size();
  if (f < 1) fail_argument(where, "examples[0].demonstration", "has no features");
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const std::string name = "examples[" + std::to_string(i) + "]";
    require_size(where, name + ".demonstration", examples[i].demonstration.size(), f);
    require_size(where, name + ".samples", examples[i].samples.cols(), f, "columns");
    if (examples[i].samples.rows() < 1) fail_argument(where, name + ".samples", "has no samples");
    require_finite(where, name + ".demonstration", examples[i].demonstration);
    require_finite(where, name + ".samples", examples[i].samples);
    also(name, examples[i]);
  }
}

inline void check_irl_examples(std::string_view where, const std::vector<IrlExample>& examples) {
  check_examples(where, examples, [](const std::string&, const IrlExample&) {});
}

}  // namespace detail

/// The data term of eq 4.6 over the examples whose index passes `use(i)`, as an OWL-QN
/// `SplitObjective`: value(w) computes every used example's term and keeps its samples'
/// exponentials; gradient(g) then forms phi_i - sum_k p_k phi_ik from them (the pass over all
/// F features of every sample, which a rejected line-search trial never needs). Log-sum-exp
/// is shifted by the largest exponent. The buffers are allocated once, in the constructor.
template <std::predicate<std::size_t> Use, TaskExecutor Executor>
class IrlLoss {
 public:
  IrlLoss(const std::vector<IrlExample>& examples, bool include_demonstration, Use use, Executor& executor)
      : examples_(examples),
        include_demonstration_(include_demonstration),
        use_(std::move(use)),
        executor_(executor),
        features_(examples.empty() ? 0 : examples.front().demonstration.size()),
        probabilities_(examples.size()),
        terms_(3, static_cast<Index>(examples.size())) {
    active_.reserve(static_cast<std::size_t>(features_));
    Index most = 0;
    for (std::size_t i = 0; i < examples.size(); ++i) {
      probabilities_[i].resize(examples[i].samples.rows());
      most = std::max(most, examples[i].samples.rows());
    }
    shifted_.assign(executor.workers(), Eigen::VectorXd(most));
  }

  double value(const Eigen::VectorXd& w) {
    detail::require_size("motif::IrlLoss::value", "w", w.size(), features_);
    // The samples' exponents -phi_ik . w over the non-zero weights only: an L1 fit spends most
    // of its iterations at weights that are mostly zero.
    active_.clear();
    for (Index j = 0; j < w.size(); ++j)
      if (w(j) != 0.0) active_.push_back(j);
    // Per example (column i): its loss term, the demonstration's factor in the gradient and
    // the normaliser, computed on a worker and summed below in example order.
    for_each_used([&](std::size_t i, std::size_t worker) {
      const IrlExample& e = examples_[i];
      const auto col = static_cast<Index>(i);
      Eigen::VectorXd& exponent = probabilities_[i];
      auto shifted = shifted_[worker].head(e.samples.rows());
      const double demo = -w.dot(e.demonstration);
      subtract_active(e.samples, w, exponent);
      double top = exponent.maxCoeff();
      if (include_demonstration_) top = std::max(top, demo);
      // Once: the loss and the gradient share the exponentials. A sample more than 708 below
      // the largest exponent has a weight below the smallest normal double: it is taken as
      // 0, rather than computed as a denormal (Eigen's exp clamps such inputs to 5.6e-309 and
      // takes about six times longer on each).
      shifted = exponent.array() - top;
      exponent = shifted.array().max(kLowestExponent).exp();
      if (shifted.minCoeff() < kLowestExponent) exponent = (shifted.array() < kLowestExponent).select(0.0, exponent);
      double sum = exponent.sum();
      const double demo_weight = include_demonstration_ ? std::exp(demo - top) : 0.0;
      sum += demo_weight;
      terms_(0, col) = -demo + top + std::log(sum);
      terms_(1, col) = 1.0 - demo_weight / sum;  // d/dw: phi_i - sum_k p_k phi_ik (- p_demo phi_i)
      terms_(2, col) = sum;
    });
    normalised_ = false;
    double loss = 0.0;
    for (std::size_t i = 0; i < examples_.size(); ++i)
      if (use_(i)) loss += terms_(0, static_cast<Index>(i));
    return loss;
  }

  /// The gradient at the weights of the last value() call (g is sized F).
  void gradient(Eigen::VectorXd& g) {
    weighted_.resize(features_, static_cast<Index>(examples_.size()));  // once: a value-only loss never needs it
    for_each_used([&](std::size_t i, std::size_t) {
      const auto col = static_cast<Index>(i);
      if (!normalised_) probabilities_[i] /= terms_(2, col);
      weighted_.col(col).noalias() = examples_[i].samples.transpose() * probabilities_[i];  // sum_k p_k phi_ik
    });
    normalised_ = true;
    g.setZero(features_);
    for (std::size_t i = 0; i < examples_.size(); ++i) {
      if (!use_(i)) continue;
      const auto col = static_cast<Index>(i);
      g += examples_[i].demonstration * terms_(1, col);
      g -= weighted_.col(col);
    }
  }

 private:
  // exponent = -samples(:, active) w(active), each entry subtracting the active columns in
  // order from zero (the bits of one axpy per column), but 16 rows at a time in registers
  // rather than one pass over the whole vector per column.
  void subtract_active(const Eigen::MatrixXd& samples, const Eigen::VectorXd& w, Eigen::VectorXd& exponent) const {
    constexpr Index block = 16;
    const Index k = samples.rows();
    Index r = 0;
    for (; r + block <= k; r += block) {
      Eigen::Array<double, block, 1> acc = Eigen::Array<double, block, 1>::Zero();
      for (Index j : active_) acc -= w(j) * samples.col(j).template segment<block>(r).array();
      exponent.template segment<block>(r) = acc.matrix();
    }
    for (; r < k; ++r) {
      double acc = 0.0;
      for (Index j : active_) acc -= w(j) * samples(r, j);
      exponent(r) = acc;
    }
  }

  // One contiguous range of examples per worker: the examples' features stay with the core
  // that read them last time (dynamic hand-out moved them between cores at every call).
  template <class F>
  void for_each_used(F&& f) {
    const std::size_t n = examples_.size();
    const std::size_t ranges = std::min(executor_.workers(), n);
    executor_.parallel_for(ranges, [&](std::size_t r, std::size_t worker) {
      for (std::size_t i = n * r / ranges; i < n * (r + 1) / ranges; ++i)
        if (use_(i)) f(i, worker);
    });
  }

  static constexpr double kLowestExponent = -708.0;  // exp(-708) = 3.3e-308, just above DBL_MIN

  const std::vector<IrlExample>& examples_;
  bool include_demonstration_;
  Use use_;
  Executor& executor_;
  Index features_;
  std::vector<Index> active_;
  std::vector<Eigen::VectorXd> probabilities_;  // per example: exp(exponent - top), then divided by the sum
  std::vector<Eigen::VectorXd> shifted_;        // per worker: exponent - top
  Eigen::Matrix3Xd terms_;                      // per example: loss term, demonstration factor, normaliser
  Eigen::MatrixXd weighted_;                    // per example: sum_k p_k phi_ik
  bool normalised_ = false;
};

/// The data term of eq 4.6 over the examples whose index passes `use(i)`, and (if gradient is
/// not null) its gradient.
template <std::predicate<std::size_t> Use, TaskExecutor Executor = SequentialExecutor>
double irl_loss(const std::vector<IrlExample>& examples, const Eigen::VectorXd& w, Eigen::VectorXd* gradient,
                bool include_demonstration, Use&& use, Executor&& executor = {}) {
  IrlLoss loss(examples, include_demonstration, std::forward<Use>(use), executor);
  const double value = loss.value(w);
  if (gradient) loss.gradient(*gradient);
  return value;
}

/// The same over all examples.
template <TaskExecutor Executor = SequentialExecutor>
double irl_loss(const std::vector<IrlExample>& examples, const Eigen::VectorXd& w, Eigen::VectorXd* gradient = nullptr,
                bool include_demonstration = true, Executor&& executor = {}) {
  return irl_loss(
      examples, w, gradient, include_demonstration, [](std::size_t) { return true; }, executor);
}

namespace detail {

template <class Use, class Executor>
IrlFit fit_irl_subset(const std::vector<IrlExample>& examples, double lambda, const IrlParameters& params,
                      const Eigen::VectorXd& w0, Use&& use, Executor& executor) {
  IrlLoss f(examples, params.include_demonstration, use, executor);
  const Eigen::VectorXd l1 = Eigen::VectorXd::Constant(w0.size(), lambda);
  const OwlqnResult r = params.non_negative.size() == 0 ? minimize_l1(f, w0, l1, params.solver)
                                                        : minimize_l1(f, w0, l1, params.non_negative, params.solver);
  IrlFit fit;
  fit.weights = r.x;
  fit.objective = r.value;
  fit.loss = r.value - lambda * r.x.lpNorm<1>();
  fit.iterations = r.iterations;
  fit.status = r.status;
  return fit;
}

}  // namespace detail

/// Minimises eq 4.6 for a given lambda >= 0, from w0 (default zero).
template <class Executor = SequentialExecutor>
IrlFit fit_irl(const std::vector<IrlExample>& examples, double lambda, const IrlParameters& params = {},
               const Eigen::VectorXd& w0 = Eigen::VectorXd(), Executor&& executor = {}) {
  constexpr std::string_view where = "motif::fit_irl";
  detail::check_irl_examples(where, examples);
  const Index f = examples.front().demonstration.size();
  const Eigen::VectorXd start = detail::check_lambda_and_start(where, lambda, w0, f);
  if (params.non_negative.size() != 0)
    detail::require_size(where, "params.non_negative", params.non_negative.size(), f);
  return detail::fit_irl_subset(
      examples, lambda, params, start, [](std::size_t) { return true; }, executor);
}

struct IrlCrossValidation {
  std::vector<double> lambdas;        ///< tried, largest first
  std::vector<double> held_out_loss;  ///< summed over folds, per lambda tried
  double lambda = 0.0;                ///< the best
  IrlFit fit;                         ///< on all examples with lambda * folds / (folds - 1)
};

/// Chooses lambda by `folds`-fold cross-validation as the seed's implementation did: lambda
/// from 2^8 down to 2^-8 (halving), each fit warm-started from the previous one, fold of
/// example i = i mod folds, stopping once the held-out loss rises (the largest lambda of
/// the lowest loss wins ties; params.lambda_path WholePath walks the whole grid instead);
/// then refits on all
/// examples with lambda_best * folds / (folds - 1) (the training folds held that fraction
/// of the data term).
template <class Executor = SequentialExecutor>
IrlCrossValidation cross_validate_irl(const std::vector<IrlExample>& examples, int folds = 5,
                                      const IrlParameters& params = {}, double largest = 256.0,
                                      double smallest = 1.0 / 256.0, Executor&& executor = {}) {
  constexpr std::string_view where = "motif::cross_validate_irl";
  detail::check_irl_examples(where, examples);
  detail::check_lambda_search(where, examples.size(), folds, largest, smallest);
  const Index f = examples.front().demonstration.size();
  if (params.non_negative.size() != 0)
    detail::require_size(where, "params.non_negative", params.non_negative.size(), f);
  IrlCrossValidation cv;
  detail::search_lambda<double>(
      folds, largest, smallest, f,
      [&](double lambda, const Eigen::VectorXd& warm, auto&& train, auto&& test) {
        const IrlFit fit = detail::fit_irl_subset(examples, lambda, params, warm, train, executor);
        return std::pair{fit.weights,
                         irl_loss(examples, fit.weights, nullptr, params.include_demonstration, test, executor)};
      },
      cv.lambdas, cv.held_out_loss, cv.lambda, nullptr, {}, params.lambda_path);
  const double refit = cv.lambda * static_cast<double>(folds) / static_cast<double>(folds - 1);
  cv.fit = detail::fit_irl_subset(
      examples, refit, params, Eigen::VectorXd::Zero(f), [](std::size_t) { return true; }, executor);
  return cv;
}

}  // namespace motif
