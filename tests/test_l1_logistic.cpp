// The working-set proximal Newton solver of L1-regularised logistic regression
// (optim/l1_logistic.hpp) against liblinear's L1R_LR, OWL-QN to a tight tolerance, the
// optimality conditions, and the model solver's own optimality.
#include <gtest/gtest.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/optim/l1_logistic.hpp>
#include <motif/optim/owlqn.hpp>
#include <vector>

#include "reference_l1.hpp"

using motif::Index;

namespace {

// Rows y_i a_i of a sparse-truth logistic problem; `correlated` columns are near-copies of
// the first ones (the foothold templates' trouble).
Eigen::MatrixXd make_rows(Index samples, Index dims, Index correlated, std::uint64_t seed) {
  motif::Xoshiro256 rng(seed);
  Eigen::MatrixXd a(samples, dims + correlated);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(dims);
  for (Index j = 0; j < dims; j += 4) truth(j) = 2.0 * motif::standard_normal(rng);
  for (Index i = 0; i < samples; ++i) {
    for (Index j = 0; j < dims; ++j) a(i, j) = motif::standard_normal(rng);
    for (Index k = 0; k < correlated; ++k) a(i, dims + k) = a(i, k % dims) + 0.05 * motif::standard_normal(rng);
    const double y = a.row(i).head(dims).dot(truth) + 0.5 * motif::standard_normal(rng) > 0.0 ? 1.0 : -1.0;
    a.row(i) *= y;
  }
  return a;
}

double objective(const Eigen::MatrixXd& a, const Eigen::VectorXd& x, const Eigen::VectorXd& c) {
  const Eigen::VectorXd m = a * x;
  double f = 0.0;
  for (Index i = 0; i < m.size(); ++i) f += std::log1p(std::exp(-m(i)));
  return f + c.dot(x.cwiseAbs());
}

Eigen::VectorXd gradient(const Eigen::MatrixXd& a, const Eigen::VectorXd& x) {
  const Eigen::VectorXd m = a * x;
  Eigen::VectorXd s(m.size());
  for (Index i = 0; i < m.size(); ++i) s(i) = 1.0 / (1.0 + std::exp(m(i)));
  return -(a.transpose() * s);
}

motif::OwlqnResult owlqn_reference(const Eigen::MatrixXd& a, const Eigen::VectorXd& c) {
  motif::OwlqnParameters tight;
  tight.tolerance = 1e-15;
  tight.max_iterations = 20000;
  return motif::minimize_l1(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
        g = gradient(a, x);
        return objective(a, x, Eigen::VectorXd::Zero(x.size()));
      },
      Eigen::VectorXd::Zero(a.cols()), c, tight);
}

// |g_j| <= c_j where x_j = 0, g_j = -c_j sign(x_j) elsewhere, to the solver's tolerance.
void expect_optimal(const Eigen::MatrixXd& a, const Eigen::VectorXd& x, const Eigen::VectorXd& c, double tol) {
  const Eigen::VectorXd g = gradient(a, x);
  for (Index j = 0; j < x.size(); ++j) {
    if (x(j) == 0.0) {
      EXPECT_LE(std::abs(g(j)), c(j) + tol) << j;
    } else {
      EXPECT_NEAR(g(j), -c(j) * std::copysign(1.0, x(j)), tol) << j;
    }
  }
}

// Many columns, most of them inactive, a third near-copies of others: the working set grows
// over several rounds and the result is OWL-QN's minimum, with the optimality conditions.
TEST(L1Logistic, MatchesTightOwlqnOnCorrelatedColumns) {
  const Eigen::MatrixXd a = make_rows(600, 80, 40, 3);
  for (const double lambda : {20.0, 4.0, 0.5}) {
    const Eigen::VectorXd c = Eigen::VectorXd::Constant(a.cols(), lambda);
    motif::L1LogisticParameters params;
    params.working_set_growth = 10;
    const motif::L1LogisticResult r = motif::minimize_l1_logistic(a, Eigen::VectorXd::Zero(a.cols()), c, params);
    const motif::OwlqnResult o = owlqn_reference(a, c);
    EXPECT_EQ(r.status, motif::Status::Converged) << lambda;
    EXPECT_GT(r.rounds, 1) << lambda;
    EXPECT_LE(r.value, o.value + 1e-9 * o.value) << lambda;
    EXPECT_NEAR(r.value, objective(a, r.x, c), 1e-9 * r.value) << lambda;
    // The tolerance, or within a few times of it where F's rounding stops the steps first.
    EXPECT_LE(r.largest_subgradient, 10.0 * params.tolerance * lambda) << lambda;
    expect_optimal(a, r.x, c, 1e-5 * lambda);
    EXPECT_GT((r.x.array() == 0.0).count(), 10) << lambda;  // sparse, with exact zeros
  }
}

// Per-column weights, an unregularised column among them, and a start that is not zero.
TEST(L1Logistic, PerColumnWeightsAndAWarmStart) {
  const Eigen::MatrixXd a = make_rows(300, 20, 0, 5);
  Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(20, 0.5, 8.0);
  c(3) = 0.0;
  const motif::OwlqnResult o = owlqn_reference(a, c);
  const motif::L1LogisticResult cold = motif::minimize_l1_logistic(a, Eigen::VectorXd::Zero(20), c);
  const motif::L1LogisticResult warm = motif::minimize_l1_logistic(a, Eigen::VectorXd::Constant(20, 0.3), c);
  for (const auto* r : {&cold, &warm}) {
    EXPECT_EQ(r->status, motif::Status::Converged);
    EXPECT_NEAR(r->value, o.value, 1e-9 * o.value);
    expect_optimal(a, r->x, c, 1e-5);
  }
  EXPECT_NE(cold.x(3), 0.0);
}

// A subset of the rows is the problem of those rows alone.
TEST(L1Logistic, RowsSelectTheExamples) {
  const Eigen::MatrixXd a = make_rows(200, 15, 5, 9);
  std::vector<Index> rows;
  for (Index i = 0; i < a.rows(); i += 3) rows.push_back(i);
  Eigen::MatrixXd sub(static_cast<Index>(rows.size()), a.cols());
  for (std::size_t k = 0; k < rows.size(); ++k) sub.row(static_cast<Index>(k)) = a.row(rows[k]);
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(a.cols(), 1.5);
  const motif::L1LogisticResult on_rows = motif::minimize_l1_logistic(a, rows, Eigen::VectorXd::Zero(a.cols()), c);
  const motif::L1LogisticResult alone = motif::minimize_l1_logistic(sub, Eigen::VectorXd::Zero(a.cols()), c);
  EXPECT_EQ(on_rows.status, motif::Status::Converged);
  EXPECT_NEAR(on_rows.value, alone.value, 1e-10 * alone.value);
  EXPECT_LT((on_rows.x - alone.x).norm(), 1e-6);
  // Deterministic: the same call gives the same bits.
  const motif::L1LogisticResult again = motif::minimize_l1_logistic(a, rows, Eigen::VectorXd::Zero(a.cols()), c);
  EXPECT_EQ(again.x, on_rows.x);
}

// Above the largest gradient at zero the minimum is zero, found without a Newton step.
TEST(L1Logistic, LargeLambdaGivesZero) {
  const Eigen::MatrixXd a = make_rows(100, 10, 0, 2);
  const double largest = gradient(a, Eigen::VectorXd::Zero(10)).cwiseAbs().maxCoeff();
  const motif::L1LogisticResult r = motif::minimize_l1_logistic(a, Eigen::VectorXd::Zero(10), 1.01 * largest);
  EXPECT_EQ(r.status, motif::Status::Converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(r.x.isZero(0.0));
}

// The model of one Newton step, min g'd + d'Hd / 2 + c . |x + d| on a strongly correlated
// H: the refined solution meets the model's optimality conditions, which a few cycles of
// coordinate descent alone do not.
TEST(L1Logistic, ModelSolveIsExactOnCorrelatedHessians) {
  motif::Xoshiro256 rng(13);
  const Index n = 40;
  Eigen::MatrixXd b(200, n);
  for (Index i = 0; i < b.rows(); ++i)
    for (Index j = 0; j < n; ++j) b(i, j) = motif::standard_normal(rng);
  for (Index j = 1; j < n; ++j) b.col(j) = 0.98 * b.col(j - 1) + 0.2 * b.col(j);  // a chain of near-copies
  const Eigen::MatrixXd h = b.transpose() * b;
  Eigen::VectorXd g(n), x(n);
  for (Index j = 0; j < n; ++j) g(j) = 20.0 * motif::standard_normal(rng), x(j) = j % 3 ? 0.0 : 0.5;
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(n, 15.0);
  const auto model_optimal = [&](const Eigen::VectorXd& d, double tol) {
    const Eigen::VectorXd gz = g + h * d;
    for (Index j = 0; j < n; ++j) {
      const double z = x(j) + d(j);
      if (z == 0.0 ? std::abs(gz(j)) > c(j) + tol : std::abs(gz(j) + c(j) * std::copysign(1.0, z)) > tol) return false;
    }
    return true;
  };
  Eigen::VectorXd d, hd;
  motif::detail::L1ModelScratch scratch;
  motif::detail::solve_l1_model(h, g, x, c, 3, d, hd, scratch);
  EXPECT_TRUE(model_optimal(d, 1e-8));
  EXPECT_LT((hd - h * d).norm(), 1e-9 * (1.0 + hd.norm()));
  // Three cycles without the refinement are not there yet (so the check above can fail).
  Eigen::VectorXd cd = Eigen::VectorXd::Zero(n), hcd = Eigen::VectorXd::Zero(n);
  for (int cycle = 0; cycle < 3; ++cycle)
    for (Index j = 0; j < n; ++j) {
      const double z = x(j) + cd(j);
      const double step = motif::detail::soft_threshold(h(j, j) * z - (g(j) + hcd(j)), c(j), h(j, j)) - z;
      cd(j) += step;
      hcd += step * h.col(j);
    }
  EXPECT_FALSE(model_optimal(cd, 1e-8));
}

#ifdef MOTIF_HAVE_LIBLINEAR
// liblinear's L1R_LR (coordinate descent, newGLMNET) on the same rows with labels +1:
// the same minimum and support.
TEST(L1Logistic, MatchesLiblinear) {
  const Eigen::MatrixXd a = make_rows(500, 30, 10, 17);
  // liblinear wants both labels: every other row given as (-a_i, -1), the same example.
  Eigen::MatrixXd x = a;
  Eigen::VectorXd y = Eigen::VectorXd::Ones(a.rows());
  for (Index i = 1; i < a.rows(); i += 2) x.row(i) *= -1.0, y(i) = -1.0;
  for (const double lambda : {1.0, 10.0}) {
    const Eigen::VectorXd theirs = motif::reference::LiblinearL1Logistic(x, y).solve(1.0 / lambda, 1e-9);
    const Eigen::VectorXd c = Eigen::VectorXd::Constant(a.cols(), lambda);
    const motif::L1LogisticResult ours = motif::minimize_l1_logistic(a, Eigen::VectorXd::Zero(a.cols()), c);
    const double f_theirs = objective(a, theirs, c);
    EXPECT_LE(ours.value, f_theirs + 1e-9 * f_theirs) << lambda;
    EXPECT_NEAR(ours.value, f_theirs, 1e-6 * f_theirs) << lambda;
    for (Index j = 0; j < a.cols(); ++j) {
      if (std::abs(theirs(j)) > 1e-3) {
        EXPECT_NE(ours.x(j), 0.0) << lambda << " " << j;
      }
      if (std::abs(ours.x(j)) > 1e-3) {
        EXPECT_NE(theirs(j), 0.0) << lambda << " " << j;
      }
    }
  }
}
#endif

TEST(L1Logistic, BadInput) {
  const Eigen::MatrixXd a = make_rows(20, 4, 0, 1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4), c = Eigen::VectorXd::Ones(4);
  const auto throws_naming = [](auto&& call, const std::string& name) {
    try {
      call();
      ADD_FAILURE() << "no throw for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + name + "'"), std::string::npos) << e.what();
    }
  };
  throws_naming([&] { motif::minimize_l1_logistic(Eigen::MatrixXd(0, 4), zero, c); }, "a");
  Eigen::MatrixXd nan = a;
  nan(3, 2) = std::nan("");
  throws_naming([&] { motif::minimize_l1_logistic(nan, zero, c); }, "a");
  throws_naming([&] { motif::minimize_l1_logistic(a, Eigen::VectorXd::Zero(3), c); }, "x0");
  throws_naming([&] { motif::minimize_l1_logistic(a, Eigen::VectorXd::Constant(4, std::nan("")), c); }, "x0");
  throws_naming([&] { motif::minimize_l1_logistic(a, zero, Eigen::VectorXd::Ones(5)); }, "c");
  throws_naming([&] { motif::minimize_l1_logistic(a, zero, Eigen::VectorXd::Constant(4, -1.0)); }, "c");
  throws_naming([&] { motif::minimize_l1_logistic(a, zero, -1.0); }, "lambda");
  throws_naming([&] { motif::minimize_l1_logistic(a, std::vector<Index>{}, zero, c); }, "rows");
  throws_naming([&] { motif::minimize_l1_logistic(a, std::vector<Index>{0, 20}, zero, c); }, "rows");
  throws_naming([&] { motif::minimize_l1_logistic(a, std::vector<Index>{3, 3}, zero, c); }, "rows");
  motif::L1LogisticParameters bad;
  bad.tolerance = 0.0;
  throws_naming([&] { motif::minimize_l1_logistic(a, zero, c, bad); }, "params.tolerance");
  bad = {};
  bad.working_set_growth = 0;
  throws_naming([&] { motif::minimize_l1_logistic(a, zero, c, bad); }, "params.working_set_growth");
}

}  // namespace
