// CIOC: continuous inverse optimal control with locally optimal examples (Levine & Koltun
// 2012), chapter 4's reference beyond the seed. The same locally optimal model as PI LOC
// (path_integral_irl.hpp), but the normaliser of exp(-C) around a demonstration x* comes from a
// Laplace approximation instead of samples. For a cost C(x) = w . Phi(x) with gradient
// g = G w and Hessian H = sum_k w_k H_k at x*, over the D free coordinates of x*:
//
//   -log P(x* | w) ~= 1/2 g' H^-1 g - 1/2 log|H| + D/2 log(2 pi)      (exact for quadratic C)
//
// summed over the demonstrations, plus lambda |w|_1, minimised with OWL-QN. Where H is not
// positive definite the approximation has no value. As the paper regularises its Hessian,
// a fit starts with H + r I at a large shift r and lowers r stage by stage to a small final
// value, each stage starting where the last ended (it stops early, and says so, where the
// next shift would make that start indefinite). In cost weights, so that it reads like eq 4.6;
// the paper maximises a reward. lambda by the seed's cross-validation (cross_validate_cioc).
//
// Trajectories give a banded H (features local in time), factorised as such in O(D p^2) with
// the inverse's band for the gradient's trace terms; column_local_derivatives builds G and the
// H_k of any column-local feature map by finite differences on columns far enough apart to be
// perturbed at once.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/irl/path_integral_irl.hpp"
#include "motif/optim/owlqn.hpp"
#include "motif/smoothing/banded.hpp"

namespace motif {

/// One locally optimal demonstration: the gradients and Hessians of its F features with
/// respect to its D free coordinates. `hessians` column k is H_k's band (half-bandwidth p)
/// stored as band(r, i) = H_k(i, i - r) at row r + (p + 1) i; entries with i - r < 0 are unused.
struct CiocExample {
  Eigen::MatrixXd gradients;  ///< D x F
  Index bandwidth = 0;        ///< p
  Eigen::MatrixXd hessians;   ///< (p + 1) D x F
};

struct CiocParameters {
  OwlqnParameters solver{};
  /// Empty, or one entry per feature: true holds w_f >= 0 (as IrlParameters::non_negative).
  Eigen::Array<bool, Eigen::Dynamic, 1> non_negative;
  /// The shift schedule r = shift * curvature scale (the largest mean |diagonal| of one
  /// feature's Hessian): from shift_start down by shift_factor per stage to shift_end.
  double shift_start = 1.0;
  double shift_end = 1e-6;
  double shift_factor = 0.1;
  /// cross_validate_cioc's stopping rule (as IrlParameters::lambda_path).
  LambdaPath lambda_path = LambdaPath::StopAtFirstRise;

  void validate(std::string_view where, Index features) const {
    if (non_negative.size() != 0) detail::require_size(where, "params.non_negative", non_negative.size(), features);
    detail::require_positive(where, "params.shift_start", shift_start);
    detail::require_positive(where, "params.shift_end", shift_end);
    if (shift_end > shift_start) detail::fail_argument(where, "params.shift_end", "exceeds params.shift_start");
    detail::require_in_range(where, "params.shift_factor", shift_factor, 1e-6, 1.0 - 1e-6);
  }
};

struct CiocFit {
  Eigen::VectorXd weights;
  double loss = 0.0;                 ///< the summed negative log-likelihood at `weights` and `shift` (no L1 term)
  double shift = 0.0;                ///< the final r (absolute)
  bool shift_stopped_early = false;  ///< the schedule ended above shift_end: a lower shift made H indefinite
  int stages = 0;
  int iterations = 0;  ///< OWL-QN iterations over all stages
  Status status = Status::NotRun;
};

namespace detail {

inline void check_cioc_examples(std::string_view where, const std::vector<CiocExample>& examples) {
  if (examples.empty()) fail_argument(where, "examples", "is empty");
  const Index f = examples.front().gradients.cols();
  if (f < 1) fail_argument(where, "examples[0].gradients", "has no features");
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const std::string name = "examples[" + std::to_string(i) + "]";
    const CiocExample& e = examples[i];
    if (e.gradients.rows() < 1) fail_argument(where, name + ".gradients", "has no coordinates");
    require_size(where, name + ".gradients", e.gradients.cols(), f, "columns");
    if (e.bandwidth < 0) fail_argument(where, name + ".bandwidth", "is negative");
    require_size(where, name + ".hessians", e.hessians.rows(), (e.bandwidth + 1) * e.gradients.rows(), "rows");
    require_size(where, name + ".hessians", e.hessians.cols(), f, "columns");
    require_finite(where, name + ".gradients", e.gradients);
    require_finite(where, name + ".hessians", e.hessians);
  }
}

// The largest mean |H_k(i, i)| over features, over the examples passing `use` (a fold's
// training examples only): the unit of the shift.
template <class Use>
double curvature_scale(const std::vector<CiocExample>& examples, Use&& use) {
  const Index f = examples.front().gradients.cols();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(f);
  int used = 0;
  for (std::size_t k = 0; k < examples.size(); ++k) {
    if (!use(k)) continue;
    const CiocExample& e = examples[k];
    const Index d = e.gradients.rows(), p = e.bandwidth;
    for (Index i = 0; i < d; ++i) mean += e.hessians.row((p + 1) * i).transpose().cwiseAbs() / static_cast<double>(d);
    ++used;
  }
  const double s = used > 0 ? mean.maxCoeff() / used : 0.0;
  return s > 0.0 ? s : 1.0;
}

}  // namespace detail

/// The summed negative log-likelihood above (with H + shift I) over the examples whose index
/// passes `use(i)`, and (if gradient is not null, sized F) its gradient; +infinity where an
/// H + shift I is not positive definite.
template <class Use>
double cioc_loss(const std::vector<CiocExample>& examples, const Eigen::VectorXd& w, double shift,
                 Eigen::VectorXd* gradient, Use&& use) {
  if (gradient) gradient->setZero();
  double loss = 0.0;
  BandedCholesky chol;
  Eigen::VectorXd flat, g;
  Eigen::RowVectorXd h;
  Eigen::MatrixXd band, m;
  for (std::size_t i = 0; i < examples.size(); ++i) {
    if (!use(i)) continue;
    const CiocExample& e = examples[i];
    const Index d = e.gradients.rows(), p = e.bandwidth;
    flat.noalias() = e.hessians * w;
    band = Eigen::Map<const Eigen::MatrixXd>(flat.data(), p + 1, d);
    band.row(0).array() += shift;
    if (!chol.try_factor(band)) return std::numeric_limits<double>::infinity();
    g.noalias() = e.gradients * w;
    h = g.transpose();
    chol.solve_in_place(h);  // h = g' H^-1
    loss +=
        0.5 * h.dot(g) - 0.5 * chol.log_determinant() + 0.5 * static_cast<double>(d) * std::log(2.0 * std::numbers::pi);
    if (gradient) {
      // d/dw_k = G_k' h - 1/2 h' H_k h - 1/2 tr(H^-1 H_k): both quadratic terms are sums over
      // H_k's band, weighted by m (off-diagonal entries count twice, H_k being symmetric).
      const Eigen::MatrixXd z = chol.inverse_band();
      m.setZero(p + 1, d);
      for (Index c = 0; c < d; ++c)
        for (Index r = 0; r <= std::min(p, c); ++r) m(r, c) = (r == 0 ? 0.5 : 1.0) * (h(c) * h(c - r) + z(r, c));
      gradient->noalias() += e.gradients.transpose() * h.transpose();
      gradient->noalias() -= e.hessians.transpose() * Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
    }
  }
  return loss;
}

inline double cioc_loss(const std::vector<CiocExample>& examples, const Eigen::VectorXd& w, double shift,
                        Eigen::VectorXd* gradient = nullptr) {
  return cioc_loss(examples, w, shift, gradient, [](std::size_t) { return true; });
}

namespace detail {

// The staged fit on the examples passing `use`. From a start that is positive definite at a
// lower shift of the schedule (a warm start), the schedule begins at the lowest such shift.
template <class Use>
CiocFit fit_cioc_subset(const std::vector<CiocExample>& examples, double lambda, const CiocParameters& params,
                        const Eigen::VectorXd& w0, Use&& use) {
  const double scale = curvature_scale(examples, use);
  std::vector<double> shifts;
  for (double r = params.shift_start; r > params.shift_end * (1.0 + 1e-12); r *= params.shift_factor)
    shifts.push_back(r * scale);
  shifts.push_back(params.shift_end * scale);
  std::size_t stage = 0;
  if (w0.cwiseAbs().maxCoeff() > 0.0) {
    stage = shifts.size() - 1;
    while (stage > 0 && !std::isfinite(cioc_loss(examples, w0, shifts[stage], nullptr, use))) --stage;
  }
  const Eigen::VectorXd l1 = Eigen::VectorXd::Constant(w0.size(), lambda);
  CiocFit fit;
  fit.weights = w0;
  fit.status = Status::Converged;
  for (; stage < shifts.size(); ++stage) {
    const double r = shifts[stage];
    if (!std::isfinite(cioc_loss(examples, fit.weights, r, nullptr, use))) {
      if (fit.stages == 0) {
        fit.status = Status::NonFinite;  // even the first shift leaves the start indefinite
        return fit;
      }
      fit.shift_stopped_early = true;
      break;
    }
    auto f = [&](const Eigen::VectorXd& w, Eigen::VectorXd& grad) { return cioc_loss(examples, w, r, &grad, use); };
    const OwlqnResult res = params.non_negative.size() == 0
                                ? minimize_l1(f, fit.weights, l1, params.solver)
                                : minimize_l1(f, fit.weights, l1, params.non_negative, params.solver);
    fit.weights = res.x;
    fit.loss = res.value - lambda * res.x.lpNorm<1>();
    fit.shift = r;
    fit.iterations += res.iterations;
    ++fit.stages;
    if (res.status != Status::Converged) fit.status = res.status;
  }
  return fit;
}

}  // namespace detail

/// Minimises the CIOC objective for lambda >= 0 from w0 (default zero: H = r I at the start).
inline CiocFit fit_cioc(const std::vector<CiocExample>& examples, double lambda, const CiocParameters& params = {},
                        const Eigen::VectorXd& w0 = Eigen::VectorXd()) {
  constexpr std::string_view where = "motif::fit_cioc";
  detail::check_cioc_examples(where, examples);
  const Index f = examples.front().gradients.cols();
  params.validate(where, f);
  const Eigen::VectorXd start = detail::check_lambda_and_start(where, lambda, w0, f);
  return detail::fit_cioc_subset(examples, lambda, params, start, [](std::size_t) { return true; });
}

/// The held-out score of CIOC weights: a held-out demonstration whose H + shift I is not
/// positive definite has no likelihood (the cost does not make it a local minimum), so the
/// score counts those first and sums the negative log-likelihood of the others second,
/// compared in that order.
struct CiocHeldOut {
  int indefinite = 0;
  double loss = 0.0;
  CiocHeldOut& operator+=(const CiocHeldOut& o) {
    indefinite += o.indefinite;
    loss += o.loss;
    return *this;
  }
  friend bool operator<(const CiocHeldOut& a, const CiocHeldOut& b) {
    return a.indefinite != b.indefinite ? a.indefinite < b.indefinite : a.loss < b.loss;
  }
};

/// The held-out score over the examples passing `use`.
template <class Use>
CiocHeldOut cioc_held_out(const std::vector<CiocExample>& examples, const Eigen::VectorXd& w, double shift, Use&& use) {
  CiocHeldOut h;
  for (std::size_t i = 0; i < examples.size(); ++i) {
    if (!use(i)) continue;
    const double l = cioc_loss(examples, w, shift, nullptr, [&](std::size_t j) { return j == i; });
    if (std::isfinite(l))
      h.loss += l;
    else
      ++h.indefinite;
  }
  return h;
}

struct CiocCrossValidation {
  std::vector<double> lambdas;             ///< tried, largest first
  std::vector<CiocHeldOut> held_out_loss;  ///< summed over folds (at each fold's final shift)
  double lambda = 0.0;
  CiocFit fit;  ///< on all examples with lambda * folds / (folds - 1)
};

/// lambda by the seed's cross-validation, as cross_validate_irl (same grid, folds, stopping
/// rule and refit), scored by CiocHeldOut.
inline CiocCrossValidation cross_validate_cioc(const std::vector<CiocExample>& examples, int folds = 5,
                                               const CiocParameters& params = {}, double largest = 256.0,
                                               double smallest = 1.0 / 256.0) {
  constexpr std::string_view where = "motif::cross_validate_cioc";
  detail::check_cioc_examples(where, examples);
  const Index f = examples.front().gradients.cols();
  params.validate(where, f);
  detail::check_lambda_search(where, examples.size(), folds, largest, smallest);
  CiocCrossValidation cv;
  detail::search_lambda<CiocHeldOut>(
      folds, largest, smallest, f,
      [&](double lambda, const Eigen::VectorXd& warm, auto&& train, auto&& test) {
        const CiocFit fit = detail::fit_cioc_subset(examples, lambda, params, warm, train);
        return std::pair{fit.weights, cioc_held_out(examples, fit.weights, fit.shift, test)};
      },
      cv.lambdas, cv.held_out_loss, cv.lambda, nullptr, {}, params.lambda_path);
  const double refit = cv.lambda * static_cast<double>(folds) / static_cast<double>(folds - 1);
  cv.fit = detail::fit_cioc_subset(examples, refit, params, Eigen::VectorXd::Zero(f), [](std::size_t) { return true; });
  return cv;
}

/// G and the H_k of the column sums Phi_k = sum_t f(k, t) of a column-local feature map with
/// respect to the entries of columns first..last of x (coordinate (t - first) dof + j), by
/// central differences of `step`. `evaluate(x, f)` writes f (F x T) for x (dof x T); column t
/// of f may depend on columns t - window .. t + window of x only. Columns 2 window + 1 apart
/// (4 window + 1 for the mixed terms) are perturbed at once, so that no column of f sees two
/// perturbations: about 2.5 dof^2 (2 window + 1) (4 window + 1) evaluations, whatever T.
template <class Evaluate>
CiocExample column_local_derivatives(Evaluate&& evaluate, const Eigen::MatrixXd& x, Index first, Index last,
                                     Index window, double step) {
  constexpr std::string_view where = "motif::column_local_derivatives";
  const Index dof = x.rows(), T = x.cols();
  if (dof < 1 || T < 1) detail::fail_argument(where, "x", "is empty");
  detail::require_finite(where, "x", x);
  detail::require_in_range(where, "first", static_cast<double>(first), 0.0, static_cast<double>(T - 1));
  detail::require_in_range(where, "last", static_cast<double>(last), static_cast<double>(first),
                           static_cast<double>(T - 1));
  detail::require_at_least(where, "window", window, Index{0});
  detail::require_positive(where, "step", step);
  Eigen::MatrixXd f0;
  evaluate(x, f0);
  const Index F = f0.rows();
  if (F < 1 || f0.cols() != T)
    detail::fail_argument(where, "evaluate", "must write F >= 1 rows and one column per column of x");
  detail::require_finite(where, "evaluate(x)", f0);
  const Index n = last - first + 1, d = n * dof, p = dof * (2 * window + 1) - 1;
  CiocExample e;
  e.bandwidth = p;
  e.gradients.setZero(d, F);
  e.hessians.setZero((p + 1) * d, F);
  auto index = [&](Index t, Index j) { return (t - first) * dof + j; };
  // Sum of f's columns lo..hi (clipped to the trajectory).
  auto window_sum = [&](const Eigen::MatrixXd& f, Index lo, Index hi) -> Eigen::VectorXd {
    lo = std::max<Index>(lo, 0), hi = std::min<Index>(hi, T - 1);
    return f.middleCols(lo, hi - lo + 1).rowwise().sum();
  };
  auto run = [&](const Eigen::MatrixXd& at, Eigen::MatrixXd& f) {
    evaluate(at, f);
    if (f.rows() != F || f.cols() != T || !f.allFinite())
      detail::fail_argument(where, "evaluate", "changed its output's size or returned a non-finite feature");
  };
  Eigen::MatrixXd xp, xm, fp, fm, fpp, fpm, fmp, fmm;
  const double h = step;
  // Gradients and the diagonal: one coordinate per column, columns 2 window + 1 apart.
  const Index q = 2 * window + 1;
  for (Index j = 0; j < dof; ++j)
    for (Index c = 0; c < q; ++c) {
      xp = x, xm = x;
      for (Index t = first + c; t <= last; t += q) xp(j, t) += h, xm(j, t) -= h;
      run(xp, fp);
      run(xm, fm);
      for (Index t = first + c; t <= last; t += q) {
        const Eigen::VectorXd sp = window_sum(fp, t - window, t + window), sm = window_sum(fm, t - window, t + window),
                              s0 = window_sum(f0, t - window, t + window);
        const Index i = index(t, j);
        e.gradients.row(i) = (sp - sm).transpose() / (2.0 * h);
        e.hessians.row((p + 1) * i) = (sp - 2.0 * s0 + sm).transpose() / (h * h);
      }
    }
  // Mixed terms: u = (t, j1), v = (t + delta, j2) after u; pairs 4 window + 1 columns apart.
  const Index period = 4 * window + 1;
  for (Index delta = 0; delta <= 2 * window; ++delta)
    for (Index j1 = 0; j1 < dof; ++j1)
      for (Index j2 = delta == 0 ? j1 + 1 : 0; j2 < dof; ++j2)
        for (Index c = 0; c < period; ++c) {
          if (first + c + delta > last) break;
          auto perturbed = [&](double s1, double s2, Eigen::MatrixXd& f) {
            xp = x;
            for (Index t = first + c; t + delta <= last; t += period) xp(j1, t) += s1 * h, xp(j2, t + delta) += s2 * h;
            run(xp, f);
          };
          perturbed(1, 1, fpp);
          perturbed(1, -1, fpm);
          perturbed(-1, 1, fmp);
          perturbed(-1, -1, fmm);
          for (Index t = first + c; t + delta <= last; t += period) {
            const Index lo = t - window, hi = t + delta + window;
            const Eigen::VectorXd mixed = (window_sum(fpp, lo, hi) - window_sum(fpm, lo, hi) - window_sum(fmp, lo, hi) +
                                           window_sum(fmm, lo, hi)) /
                                          (4.0 * h * h);
            const Index u = index(t, j1), v = index(t + delta, j2);
            e.hessians.row((p + 1) * v + (v - u)) = mixed.transpose();
          }
        }
  return e;
}

}  // namespace motif
