// Relative entropy inverse RL (Boularias, Kober & Peters 2011), the seed's RelEnt baseline
// (sec 4.5): the distribution P over trajectories closest in KL divergence to a uniform base
// Q whose feature expectations match the demonstrations' within a slack eps_j, with reward
// theta . phi. Its dual is estimated from samples drawn from a known proposal pi by
// self-normalised importance sampling: each sample carries log(Q / pi) = -log pi + const.
//
// Here with one context per demonstration (the seed's demonstrations solve different
// problems), in cost weights w = -theta so that it reads like eq 4.6:
//
//   minimise_w  sum_i [ w . phi_i + log sum_k exp(-w . phi_ik + l_ik) ] + m sum_j eps_j |w_j|
//
// with l_ik the log importance weight of sample k of demonstration i and m the number of
// demonstrations. Without the l_ik (all equal) this is eq 4.6 without the demonstration in
// its normaliser: the importance weights are the whole difference to PI LOC, and a public
// implementation that drops them is not RelEnt. For Gaussian samples eps ~ N(0, sigma^2 R^-1)
// around a demonstration, l = 1/2 eps' R eps / sigma^2: in the 700 dimensions of a trajectory
// it spreads over tens of nats, so a few samples carry all the weight (the effective sample
// size, reported by relent_effective_sample_size, falls to about one).
//
// The paper's solver is subgradient descent on this dual (fit_relent); fit_relent_owlqn
// minimises the same objective with OWL-QN (per-coordinate L1 weights m eps_j), a second path
// to the same optimum used as its test oracle.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/irl/path_integral_irl.hpp"
#include "motif/optim/owlqn.hpp"

namespace motif {

/// One demonstration, its K samples (a row of F features each) and their log importance
/// weights log(Q / pi) (any constant offset cancels).
struct RelEntExample {
  Eigen::VectorXd demonstration;
  Eigen::MatrixXd samples;
  Eigen::VectorXd log_importance;
};

struct RelEntParameters {
  int iterations = 3000;  ///< subgradient steps
  double step = 0.05;     ///< eta_0 of the step eta_0 / sqrt(t)
  void validate(std::string_view where) const {
    detail::require_at_least(where, "params.iterations", iterations, 1);
    detail::require_positive(where, "params.step", step);
  }
};

struct RelEntFit {
  Eigen::VectorXd weights;  ///< cost weights w = -theta
  double objective = 0.0;   ///< the dual objective above at `weights`
  int iterations = 0;
  Status status = Status::NotRun;
};

namespace detail {

inline void check_relent_examples(std::string_view where, const std::vector<RelEntExample>& examples) {
  check_examples(where, examples, [&](const std::string& name, const RelEntExample& e) {
    require_size(where, name + ".log_importance", e.log_importance.size(), e.samples.rows());
    require_finite(where, name + ".log_importance", e.log_importance);
  });
}

// The examples, and a slack per feature (finite, non-negative).
inline void check_relent_problem(std::string_view where, const std::vector<RelEntExample>& examples,
                                 const Eigen::VectorXd& slack) {
  check_relent_examples(where, examples);
  require_size(where, "slack", slack.size(), examples.front().demonstration.size());
  require_finite(where, "slack", slack);
  if ((slack.array() < 0.0).any()) fail_argument(where, "slack", "must be non-negative");
}

}  // namespace detail

/// The smooth part of the objective (no slack term) and, if gradient is not null, its
/// gradient. Log-sum-exp shifted by its largest exponent.
inline double relent_loss(const std::vector<RelEntExample>& examples, const Eigen::VectorXd& w,
                          Eigen::VectorXd* gradient = nullptr) {
  if (gradient) gradient->setZero(w.size());
  double loss = 0.0;
  Eigen::VectorXd exponent;
  for (const RelEntExample& e : examples) {
    exponent.noalias() = e.log_importance - e.samples * w;
    const double top = exponent.maxCoeff();
    const double sum = (exponent.array() - top).exp().sum();
    loss += w.dot(e.demonstration) + top + std::log(sum);
    if (gradient) {
      *gradient += e.demonstration;
      exponent = (exponent.array() - top).exp() / sum;
      gradient->noalias() -= e.samples.transpose() * exponent;
    }
  }
  return loss;
}

/// The whole objective: relent_loss + m sum_j slack_j |w_j|.
inline double relent_objective(const std::vector<RelEntExample>& examples, const Eigen::VectorXd& slack,
                               const Eigen::VectorXd& w) {
  return relent_loss(examples, w) + static_cast<double>(examples.size()) * slack.dot(w.cwiseAbs());
}

/// How far w = 0 is from optimal: max_j |dL/dw_j (0)| / (m slack_j), L = relent_loss. The
/// objective is convex, so w = 0 minimises it exactly when this is <= 1 (zero is then in the
/// subdifferential): the slack alone then decides the fit, whatever the solver. A feature with
/// zero slack and a non-zero gradient gives +infinity.
inline double relent_zero_optimality(const std::vector<RelEntExample>& examples, const Eigen::VectorXd& slack) {
  detail::check_relent_problem("motif::relent_zero_optimality", examples, slack);
  Eigen::VectorXd gradient;
  relent_loss(examples, Eigen::VectorXd::Zero(examples.front().demonstration.size()), &gradient);
  const double m = static_cast<double>(examples.size());
  double worst = 0.0;
  for (Index j = 0; j < gradient.size(); ++j) {
    const double g = std::abs(gradient(j));
    if (g == 0.0) continue;
    worst = std::max(worst, slack(j) > 0.0 ? g / (m * slack(j)) : std::numeric_limits<double>::infinity());
  }
  return worst;
}

/// Hoeffding slack per feature: with m demonstrations and each feature's range over the
/// demonstrations and samples, |mean - expectation| <= range sqrt(ln(2 / delta) / (2 m)) with
/// probability at least 1 - delta.
inline Eigen::VectorXd hoeffding_slack(const std::vector<RelEntExample>& examples, double delta = 0.05) {
  constexpr std::string_view where = "motif::hoeffding_slack";
  detail::check_relent_examples(where, examples);
  detail::require_in_range(where, "delta", delta, 1e-12, 1.0 - 1e-12);
  Eigen::VectorXd lo = examples.front().demonstration, hi = lo;
  for (const RelEntExample& e : examples) {
    lo = lo.cwiseMin(e.demonstration).cwiseMin(e.samples.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(e.demonstration).cwiseMax(e.samples.colwise().maxCoeff().transpose());
  }
  const double m = static_cast<double>(examples.size());
  return (hi - lo) * std::sqrt(std::log(2.0 / delta) / (2.0 * m));
}

/// Subgradient descent on the dual (the paper's solver), from w = 0, with steps
/// eta_0 / sqrt(t) along the minimum-norm subgradient; returns the best iterate seen.
inline RelEntFit fit_relent(const std::vector<RelEntExample>& examples, const Eigen::VectorXd& slack,
                            const RelEntParameters& params = {}) {
  constexpr std::string_view where = "motif::fit_relent";
  detail::check_relent_problem(where, examples, slack);
  const Index f = examples.front().demonstration.size();
  params.validate(where);
  const Eigen::VectorXd c = static_cast<double>(examples.size()) * slack;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(f), g(f), pg(f);
  RelEntFit fit;
  fit.weights = w;
  fit.objective = std::numeric_limits<double>::infinity();
  for (int t = 1; t <= params.iterations; ++t) {
    const double value = relent_loss(examples, w, &g) + c.dot(w.cwiseAbs());
    if (!std::isfinite(value)) {
      fit.status = Status::NonFinite;
      break;
    }
    if (value < fit.objective) {
      fit.objective = value;
      fit.weights = w;
    }
    detail::pseudo_gradient(w, g, c, nullptr, pg);
    fit.iterations = t;
    if (pg.norm() <= 1e-10) {
      fit.status = Status::Converged;
      break;
    }
    w -= (params.step / std::sqrt(static_cast<double>(t))) * pg;
  }
  if (fit.status == Status::NotRun) fit.status = Status::MaxIterations;
  return fit;
}

/// The same objective minimised by OWL-QN (per-coordinate L1 weights m slack_j): the second
/// path to RelEnt's optimum.
inline RelEntFit fit_relent_owlqn(const std::vector<RelEntExample>& examples, const Eigen::VectorXd& slack,
                                  const OwlqnParameters& params = {}) {
  constexpr std::string_view where = "motif::fit_relent_owlqn";
  detail::check_relent_problem(where, examples, slack);
  const Index f = examples.front().demonstration.size();
  auto objective = [&](const Eigen::VectorXd& w, Eigen::VectorXd& g) { return relent_loss(examples, w, &g); };
  const OwlqnResult r =
      minimize_l1(objective, Eigen::VectorXd::Zero(f), static_cast<double>(examples.size()) * slack, params);
  RelEntFit fit;
  fit.weights = r.x;
  fit.objective = r.value;
  fit.iterations = r.iterations;
  fit.status = r.status;
  return fit;
}

/// Per demonstration, the effective sample size (sum p)^2 / sum p^2 of its samples'
/// self-normalised weights p_k ~ exp(-w . phi_k + l_k), and the largest normalised weight.
struct ImportanceDiagnostics {
  std::vector<double> effective_sample_size;
  std::vector<double> largest_weight;
};

inline ImportanceDiagnostics relent_effective_sample_size(const std::vector<RelEntExample>& examples,
                                                          const Eigen::VectorXd& w) {
  detail::check_relent_examples("motif::relent_effective_sample_size", examples);
  detail::require_size("motif::relent_effective_sample_size", "w", w.size(), examples.front().demonstration.size());
  ImportanceDiagnostics d;
  for (const RelEntExample& e : examples) {
    Eigen::VectorXd p = e.log_importance - e.samples * w;
    p = (p.array() - p.maxCoeff()).exp();
    p /= p.sum();
    d.effective_sample_size.push_back(1.0 / p.squaredNorm());
    d.largest_weight.push_back(p.maxCoeff());
  }
  return d;
}

}  // namespace motif
