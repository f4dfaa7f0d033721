// Learning what a good foothold is from an expert's choices (seed sec 5.4, eqs 5.1-5.5).
// The reward of a candidate foothold is linear in its features, R(f) = w . x(f) (eq 5.1);
// an expert's choice c among the reachable candidates F must beat every other one,
// w . (x_c - x_i) > 0 (eq 5.3). As the seed, each difference is a positive example of a
// binary classifier without bias, fitted by L1-regularised logistic regression (eq 5.5,
// whose minus signs the seed's PDF lost):
//
//     J(w) = sum_demonstrations sum_{i != c} log(1 + exp(-w . (x_c - x_i))) + lambda |w|_1,
//
// lambda by cross-validation with folds by demonstration (optim/lambda_search.hpp). J is
// minimised by proximal Newton steps on a working set of features (optim/l1_logistic.hpp),
// or, as the seed, by OWL-QN (optim/owlqn.hpp). Neither forms the differences: per
// demonstration one product X w gives every margin and one X' u the gradient. Both reach the
// same minimum; on correlated template features Newton needs a dozen passes over the data
// where OWL-QN needs hundreds.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/optim/l1_logistic.hpp"
#include "motif/optim/lambda_search.hpp"
#include "motif/optim/owlqn.hpp"

namespace motif {

/// One choice of the expert: the features of every reachable candidate (a row each; the set
/// F) and which of them was chosen.
struct FootholdDemonstration {
  Eigen::MatrixXd candidates;
  Index chosen = 0;
};

struct RankingFit {
  Eigen::VectorXd weights;
  double loss = 0.0;   ///< J at the weights, the L1 term included
  int iterations = 0;  ///< Newton steps or OWL-QN iterations
  Status status = Status::NotRun;
};

/// How J is minimised: proximal Newton on a working set of features (the default), or
/// OWL-QN on all of them (the seed's solver, a second path to the same minimum).
struct RankingSolver {
  enum class Method { Newton, Owlqn };
  Method method = Method::Newton;
  L1LogisticParameters newton;
  OwlqnParameters owlqn;
};

namespace detail {

inline void check_demonstrations(std::string_view where, const std::vector<FootholdDemonstration>& demos) {
  if (demos.empty()) fail_argument(where, "demonstrations", "is empty");
  const Index f = demos.front().candidates.cols();
  if (f < 1) fail_argument(where, "demonstrations[0].candidates", "has no features");
  for (std::size_t d = 0; d < demos.size(); ++d) {
    const std::string name = "demonstrations[" + std::to_string(d) + "]";
    const FootholdDemonstration& e = demos[d];
    if (e.candidates.rows() < 1) fail_argument(where, name + ".candidates", "is empty (no reachable candidate)");
    require_size(where, name + ".candidates", e.candidates.cols(), f, "columns (features)");
    require_finite(where, name + ".candidates", e.candidates);
    if (e.chosen < 0 || e.chosen >= e.candidates.rows())
      fail_argument(where, name + ".chosen",
                    "is " + describe(e.chosen) + ", outside the " + describe(e.candidates.rows()) + " candidates");
  }
}

inline Index largest_candidate_set(const std::vector<FootholdDemonstration>& demos) {
  Index n = 0;
  for (const auto& e : demos) n = std::max(n, e.candidates.rows());
  return n;
}

// The data term over the demonstrations `use` selects; scores and u are scratch of at least
// the largest candidate set (so that the solver's iterations do not allocate).
template <class Use>
double ranking_loss(const std::vector<FootholdDemonstration>& demos, const Eigen::VectorXd& w,
                    Eigen::VectorXd* gradient, Use&& use, Eigen::VectorXd& scores, Eigen::VectorXd& u) {
  if (gradient) gradient->setZero();
  double loss = 0.0;
  for (std::size_t d = 0; d < demos.size(); ++d) {
    if (!use(d)) continue;
    const FootholdDemonstration& e = demos[d];
    const Index n = e.candidates.rows();
    auto s = scores.head(n);
    s.noalias() = e.candidates * w;
    const double sc = s(e.chosen);
    double total = 0.0;
    for (Index i = 0; i < n; ++i) {
      if (i == e.chosen) continue;
      const double m = sc - s(i);
      loss += log1p_exp_minus(m);
      const double v = logistic_of_minus(m);
      u(i) = v;
      total += v;
    }
    if (gradient) {
      // d/dw sum_i log(1 + exp(-w.(x_c - x_i))) = sum_i v_i x_i - (sum_i v_i) x_c = X' u.
      u(e.chosen) = -total;
      gradient->noalias() += e.candidates.transpose() * u.head(n);
    }
  }
  return loss;
}

// The pairs of the demonstrations in use as the rows of an L1 logistic regression
// (LogisticRows): row x_c - x_i for every candidate i != c of each, in order. The rows are
// never formed: A' s is per demonstration X' v (v_i = -s_i, v_c = sum s_i), and a working
// set's columns are gathered from the candidates.
struct RankingRows {
  const std::vector<FootholdDemonstration>* demos;
  std::vector<std::size_t> used;
  Index pairs = 0;
  mutable Eigen::VectorXd v;

  template <class Use>
  RankingRows(const std::vector<FootholdDemonstration>& all, Use&& use) : demos(&all) {
    for (std::size_t d = 0; d < all.size(); ++d)
      if (use(d)) used.push_back(d), pairs += all[d].candidates.rows() - 1;
    v.resize(largest_candidate_set(all));
  }
  Index rows() const { return pairs; }
  Index cols() const { return demos->front().candidates.cols(); }
  void transpose_product(const Eigen::VectorXd& s, Eigen::VectorXd& g) const {
    g.setZero(cols());
    Index r = 0;
    for (std::size_t d : used) {
      const FootholdDemonstration& e = (*demos)[d];
      const Index n = e.candidates.rows();
      double total = 0.0;
      for (Index i = 0, k = 0; i < n; ++i) {
        if (i == e.chosen) continue;
        v(i) = -s(r + k);
        total += s(r + k++);
      }
      v(e.chosen) = total;
      g.noalias() += e.candidates.transpose() * v.head(n);
      r += n - 1;
    }
  }
  void gather(const std::vector<Index>& columns, Eigen::Ref<Eigen::MatrixXd> p) const {
    Index r = 0;
    for (std::size_t d : used) {
      const FootholdDemonstration& e = (*demos)[d];
      const Index n = e.candidates.rows(), c = e.chosen;
      for (std::size_t q = 0; q < columns.size(); ++q) {
        const auto x = e.candidates.col(columns[q]);
        const Index col = static_cast<Index>(q);
        for (Index i = 0; i < c; ++i) p(r + i, col) = x(c) - x(i);
        for (Index i = c + 1; i < n; ++i) p(r + i - 1, col) = x(c) - x(i);
      }
      r += n - 1;
    }
  }
};

// Fits J over the demonstrations `use` selects.
template <class Use>
RankingFit fit_ranking_subset(const std::vector<FootholdDemonstration>& demos, double lambda,
                              const RankingSolver& solver, const Eigen::VectorXd& start, Use&& use) {
  if (solver.method == RankingSolver::Method::Owlqn) {
    const Index n = largest_candidate_set(demos);
    Eigen::VectorXd scores(n), u(n);
    const OwlqnResult r = minimize_l1(
        [&](const Eigen::VectorXd& w, Eigen::VectorXd& g) { return ranking_loss(demos, w, &g, use, scores, u); }, start,
        lambda, solver.owlqn);
    return {r.x, r.value, r.iterations, r.status};
  }
  const RankingRows rows(demos, use);
  if (rows.rows() == 0) {  // single-candidate sets only: no pair, J = lambda |w|_1
    const Eigen::VectorXd w = lambda > 0.0 ? Eigen::VectorXd::Zero(start.size()) : start;
    return {w, lambda * w.lpNorm<1>(), 0, Status::Converged};
  }
  const L1LogisticResult r =
      minimize_l1_logistic(rows, start, Eigen::VectorXd::Constant(start.size(), lambda), solver.newton);
  return {r.x, r.value, r.iterations, r.status};
}

}  // namespace detail

/// The data term of J (no L1) over all demonstrations and, if `gradient` is given, its gradient.
inline double ranking_loss(const std::vector<FootholdDemonstration>& demos, const Eigen::VectorXd& w,
                           Eigen::VectorXd* gradient = nullptr) {
  constexpr std::string_view where = "motif::ranking_loss";
  detail::check_demonstrations(where, demos);
  detail::require_size(where, "w", w.size(), demos.front().candidates.cols());
  detail::require_finite(where, "w", w);
  if (gradient) gradient->resize(w.size());
  const Index n = detail::largest_candidate_set(demos);
  Eigen::VectorXd scores(n), u(n);
  return detail::ranking_loss(
      demos, w, gradient, [](std::size_t) { return true; }, scores, u);
}

/// Minimises J for a given lambda >= 0, from w0 (default zero).
inline RankingFit fit_ranking(const std::vector<FootholdDemonstration>& demos, double lambda,
                              const RankingSolver& solver = {}, const Eigen::VectorXd& w0 = Eigen::VectorXd()) {
  constexpr std::string_view where = "motif::fit_ranking";
  detail::check_demonstrations(where, demos);
  const Eigen::VectorXd start = detail::check_lambda_and_start(where, lambda, w0, demos.front().candidates.cols());
  return detail::fit_ranking_subset(demos, lambda, solver, start, [](std::size_t) { return true; });
}

/// How well weights rank the expert's choices: the fraction of demonstrations whose choice
/// has the strictly highest reward (a tie counts as a miss), the fraction of pairs
/// w . (x_c - x_i) > 0, and the expert's regret under w (mean over demonstrations of the
/// best reward minus the chosen one's: 0 when every choice is ranked first).
struct RankingQuality {
  double top1 = 0.0, pair_accuracy = 0.0, regret = 0.0;
  Index demonstrations = 0, pairs = 0;
};

inline RankingQuality ranking_quality(const std::vector<FootholdDemonstration>& demos, const Eigen::VectorXd& w) {
  constexpr std::string_view where = "motif::ranking_quality";
  detail::check_demonstrations(where, demos);
  detail::require_size(where, "w", w.size(), demos.front().candidates.cols());
  detail::require_finite(where, "w", w);
  RankingQuality q;
  Index first = 0, right = 0;
  Eigen::VectorXd s;
  for (const auto& e : demos) {
    s.noalias() = e.candidates * w;
    const double sc = s(e.chosen);
    Index beaten = 0;
    for (Index i = 0; i < s.size(); ++i)
      if (i != e.chosen) beaten += sc > s(i);
    right += beaten;
    q.pairs += s.size() - 1;
    first += beaten == s.size() - 1;
    q.regret += s.maxCoeff() - sc;
  }
  q.demonstrations = static_cast<Index>(demos.size());
  q.top1 = static_cast<double>(first) / static_cast<double>(demos.size());
  q.pair_accuracy = q.pairs ? static_cast<double>(right) / static_cast<double>(q.pairs) : 1.0;
  q.regret /= static_cast<double>(demos.size());
  return q;
}

struct RankingCrossValidation {
  std::vector<double> lambdas;                             ///< tried, largest first
  std::vector<double> held_out_loss;                       ///< summed over folds, per lambda tried
  std::vector<double> held_out_pair_error, held_out_top1;  ///< over all held-out demonstrations, per lambda
  double lambda = 0.0;                                     ///< the best
  RankingFit fit;                                          ///< on all demonstrations with lambda * folds / (folds - 1)
};

/// lambda by `folds`-fold cross-validation, demonstration d in fold d mod folds or
/// fold_of[d] (a demonstration's pairs never straddle folds; grouped folds keep, say, a
/// terrain's demonstrations together), on the seed's path (halving from `largest`,
/// stopped once the held-out loss rises), then a refit on everything with lambda_best *
/// folds / (folds - 1), started from the folds' mean weights at lambda_best.
inline RankingCrossValidation cross_validate_ranking(const std::vector<FootholdDemonstration>& demos, int folds = 5,
                                                     const RankingSolver& solver = {}, double largest = 256.0,
                                                     double smallest = 1.0 / 1024.0,
                                                     const std::vector<int>& fold_of = {}) {
  constexpr std::string_view where = "motif::cross_validate_ranking";
  detail::check_demonstrations(where, demos);
  detail::check_lambda_search(where, demos.size(), folds, largest, smallest);
  detail::check_folds(where, fold_of, demos.size(), folds);
  const Index f = demos.front().candidates.cols();
  RankingCrossValidation cv;
  const Index n = detail::largest_candidate_set(demos);
  Eigen::VectorXd scores(n), u(n);
  double current = -1.0;
  Index wrong = 0, pairs = 0, first = 0;
  Eigen::VectorXd refit_start = Eigen::VectorXd::Zero(f);  // the folds' mean at the best lambda
  const auto close_lambda = [&] {
    if (current < 0.0) return;
    cv.held_out_pair_error.push_back(pairs ? static_cast<double>(wrong) / static_cast<double>(pairs) : 0.0);
    cv.held_out_top1.push_back(static_cast<double>(first) / static_cast<double>(demos.size()));
  };
  detail::search_lambda<double>(
      folds, largest, smallest, f,
      [&](double lambda, const Eigen::VectorXd& warm, auto&& train, auto&& test) {
        if (lambda != current) {
          close_lambda();
          current = lambda;
          wrong = pairs = first = 0;
        }
        RankingFit fit = detail::fit_ranking_subset(demos, lambda, solver, warm, train);
        for (std::size_t d = 0; d < demos.size(); ++d) {
          if (!test(d)) continue;
          const FootholdDemonstration& e = demos[d];
          auto s = scores.head(e.candidates.rows());
          s.noalias() = e.candidates * fit.weights;
          Index beaten = 0;
          for (Index i = 0; i < s.size(); ++i)
            if (i != e.chosen) beaten += s(e.chosen) > s(i);
          wrong += s.size() - 1 - beaten;
          pairs += s.size() - 1;
          first += beaten == s.size() - 1;
        }
        const double loss = detail::ranking_loss(demos, fit.weights, nullptr, test, scores, u);
        return std::pair{std::move(fit.weights), loss};
      },
      cv.lambdas, cv.held_out_loss, cv.lambda, &refit_start, fold_of);
  close_lambda();
  const double refit = cv.lambda * static_cast<double>(folds) / static_cast<double>(folds - 1);
  cv.fit = detail::fit_ranking_subset(demos, refit, solver, refit_start, [](std::size_t) { return true; });
  return cv;
}

}  // namespace motif
