// OWL-QN (optim/owlqn.hpp) against closed forms, libLBFGS's own OWL-QN and liblinear's
// L1-regularised logistic regression (the problem of the seed's eq 5.5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <motif/core/random.hpp>
#include <motif/optim/owlqn.hpp>
#include <vector>

#include "reference_l1.hpp"

using motif::Index;

namespace {

// A separable quadratic: min 1/2 a_i (x_i - b_i)^2 + lambda |x_i| is soft thresholding.
TEST(Owlqn, SeparableQuadraticIsSoftThresholding) {
  const Eigen::VectorXd a = (Eigen::VectorXd(6) << 1.0, 2.0, 0.5, 4.0, 1.0, 3.0).finished();
  const Eigen::VectorXd b = (Eigen::VectorXd(6) << 2.0, -0.3, 0.1, -1.5, 0.0, 0.7).finished();
  const double lambda = 0.6;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = a.cwiseProduct(x - b);
    return 0.5 * (x - b).cwiseAbs2().dot(a);
  };
  const motif::OwlqnResult r = motif::minimize_l1(f, Eigen::VectorXd::Zero(6), lambda);
  EXPECT_EQ(r.status, motif::Status::Converged);
  for (Index i = 0; i < 6; ++i) {
    const double expect = std::copysign(std::max(std::abs(b(i)) - lambda / a(i), 0.0), b(i));
    EXPECT_NEAR(r.x(i), expect, 1e-8) << i;
    if (expect == 0.0) {
      EXPECT_EQ(r.x(i), 0.0) << i;  // exact zeros, not small numbers
    }
  }
}

// Held non-negative: the separable quadratic's minimiser is soft thresholding clipped at 0 on
// the held coordinates, and the others are untouched; with lambda = 0 too.
TEST(Owlqn, NonNegativeCoordinatesAreClippedSoftThresholding) {
  const Eigen::VectorXd a = (Eigen::VectorXd(6) << 1.0, 2.0, 0.5, 4.0, 1.0, 3.0).finished();
  const Eigen::VectorXd b = (Eigen::VectorXd(6) << 2.0, -0.3, 0.1, -1.5, -2.0, 0.7).finished();
  Eigen::Array<bool, Eigen::Dynamic, 1> held(6);
  held << true, true, false, true, false, false;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = a.cwiseProduct(x - b);
    return 0.5 * (x - b).cwiseAbs2().dot(a);
  };
  for (const double lambda : {0.0, 0.6}) {
    const Eigen::VectorXd l1 = Eigen::VectorXd::Constant(6, lambda);
    motif::OwlqnParameters tight;
    tight.gradient_tolerance = 1e-13;
    tight.tolerance = 0.0;
    const motif::OwlqnResult r = motif::minimize_l1(f, Eigen::VectorXd::Zero(6), l1, held, tight);
    EXPECT_EQ(r.status, motif::Status::Converged);
    for (Index i = 0; i < 6; ++i) {
      double expect = std::copysign(std::max(std::abs(b(i)) - lambda / a(i), 0.0), b(i));
      if (held(i)) expect = std::max(expect, 0.0);
      EXPECT_NEAR(r.x(i), expect, 1e-10) << "lambda " << lambda << " coordinate " << i;
      if (held(i)) {
        EXPECT_GE(r.x(i), 0.0) << i;
      }
    }
  }
  // A start outside the constraint and a mask of the wrong size are refused.
  const Eigen::VectorXd l1 = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(motif::minimize_l1(f, -Eigen::VectorXd::Ones(6), l1, held), std::invalid_argument);
  EXPECT_THROW(motif::minimize_l1(f, Eigen::VectorXd::Zero(6), l1, Eigen::Array<bool, Eigen::Dynamic, 1>(3)),
               std::invalid_argument);
}

TEST(Owlqn, WithoutL1ItIsLbfgsOnRosenbrock) {
  auto f = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    double v = 0.0;
    g.setZero(x.size());
    for (Index i = 0; i + 1 < x.size(); ++i) {
      const double t = x(i + 1) - x(i) * x(i), u = 1.0 - x(i);
      v += 100.0 * t * t + u * u;
      g(i) += -400.0 * t * x(i) - 2.0 * u;
      g(i + 1) += 200.0 * t;
    }
    return v;
  };
  const motif::OwlqnResult r = motif::minimize_l1(f, Eigen::VectorXd::Constant(10, -1.0), 0.0);
  EXPECT_EQ(r.status, motif::Status::Converged);
  EXPECT_LT((r.x - Eigen::VectorXd::Ones(10)).norm(), 1e-5);
}

// L1-regularised logistic regression on random data: sum_i log(1 + exp(-y_i w'x_i)) * C + |w|_1.
struct Logistic {
  Eigen::MatrixXd features;  // rows: samples
  Eigen::VectorXd labels;    // +-1
  double c = 1.0;
  double operator()(const Eigen::VectorXd& w, Eigen::VectorXd& g) const {
    const Eigen::VectorXd margin = labels.cwiseProduct(features * w);
    double v = 0.0;
    Eigen::VectorXd coef(margin.size());
    for (Index i = 0; i < margin.size(); ++i) {
      const double z = margin(i);
      v += z > 0 ? std::log1p(std::exp(-z)) : -z + std::log1p(std::exp(z));
      coef(i) = -labels(i) / (1.0 + std::exp(z));
    }
    g = c * features.transpose() * coef;
    return c * v;
  }
};

Logistic make_problem(Index samples, Index dims, std::uint64_t seed) {
  motif::Xoshiro256 rng(seed);
  Logistic p;
  p.features.resize(samples, dims);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(dims);
  for (Index j = 0; j < dims; j += 3) truth(j) = motif::standard_normal(rng) * 2.0;  // sparse truth
  for (Index i = 0; i < samples; ++i)
    for (Index j = 0; j < dims; ++j) p.features(i, j) = motif::standard_normal(rng);
  p.labels.resize(samples);
  for (Index i = 0; i < samples; ++i)
    p.labels(i) = p.features.row(i).dot(truth) + 0.5 * motif::standard_normal(rng) > 0 ? 1.0 : -1.0;
  return p;
}

double objective(const Logistic& p, const Eigen::VectorXd& w) {
  Eigen::VectorXd g;
  return p(w, g) + w.lpNorm<1>();
}

// The optimality conditions of F = f + |w|_1: |g_i| <= 1 where w_i = 0, g_i = -sign(w_i) otherwise.
TEST(Owlqn, L1LogisticRegressionMeetsOptimalityConditions) {
  const Logistic p = make_problem(400, 30, 7);
  motif::OwlqnParameters params;
  params.tolerance = 1e-14;
  const motif::OwlqnResult r = motif::minimize_l1(p, Eigen::VectorXd::Zero(30), 1.0, params);
  Eigen::VectorXd g;
  p(r.x, g);
  int zeros = 0;
  for (Index i = 0; i < 30; ++i) {
    if (r.x(i) == 0.0) {
      ++zeros;
      EXPECT_LE(std::abs(g(i)), 1.0 + 1e-6) << i;
    } else {
      EXPECT_NEAR(g(i), -std::copysign(1.0, r.x(i)), 1e-5) << i;
    }
  }
  EXPECT_GT(zeros, 5);  // the L1 term makes the solution sparse
}

// The logistic objective as a SplitObjective: value(x) remembers x, gradient(g) works from it.
struct SplitLogistic {
  const Logistic& p;
  Eigen::VectorXd at;
  int values = 0, gradients = 0;
  double value(const Eigen::VectorXd& x) {
    ++values;
    at = x;
    Eigen::VectorXd unused;
    return p(x, unused);
  }
  void gradient(Eigen::VectorXd& g) {
    ++gradients;
    p(at, g);
  }
};
static_assert(motif::SplitObjective<SplitLogistic>);
static_assert(!motif::SplitObjective<Logistic>);

// Asked for the gradient only where the line search accepts, the solver takes the same
// steps bit for bit as with the one-call objective, and skips the rejected trials' gradients.
TEST(Owlqn, SplitObjectiveTakesTheSameStepsWithFewerGradients) {
  const Logistic p = make_problem(400, 30, 7);
  motif::OwlqnParameters params;
  params.tolerance = 1e-14;
  params.history = 3;  // a poorer model: more rejected trials
  const motif::OwlqnResult whole = motif::minimize_l1(p, Eigen::VectorXd::Zero(30), 1.0, params);
  SplitLogistic split{p, Eigen::VectorXd(), 0, 0};
  const motif::OwlqnResult r = motif::minimize_l1(split, Eigen::VectorXd::Zero(30), 1.0, params);
  EXPECT_TRUE(r.x == whole.x);
  EXPECT_EQ(r.value, whole.value);
  EXPECT_EQ(r.iterations, whole.iterations);
  EXPECT_EQ(r.evaluations, whole.evaluations);
  EXPECT_EQ(whole.gradient_evaluations, whole.evaluations);
  EXPECT_EQ(r.evaluations, split.values);
  EXPECT_EQ(r.gradient_evaluations, split.gradients);
  EXPECT_EQ(r.gradient_evaluations, r.iterations + 1);  // the start and one per accepted step
  ASSERT_GT(r.evaluations, r.iterations + 1) << "no trial was rejected: the test shows nothing";
}

// A split objective whose gradient is not finite at a trial point: that trial is rejected
// (as a one-call objective's would be), and one that resizes the gradient is refused.
TEST(Owlqn, SplitObjectiveGradientIsChecked) {
  struct Quadratic {
    Eigen::VectorXd at;
    bool resize = false;
    int nan_gradients = 0;
    double value(const Eigen::VectorXd& x) {
      at = x;
      return 0.5 * (x.array() - 1.0).square().sum();
    }
    void gradient(Eigen::VectorXd& g) {
      g = at.array() - 1.0;
      if (at(0) > 0.75) {  // a full step to x = 1 is not accepted
        g(0) = std::nan("");
        ++nan_gradients;
      }
      if (resize) g.resize(1);
    }
  } q;
  const motif::OwlqnResult r = motif::minimize_l1(q, Eigen::VectorXd::Zero(3), 0.0);
  EXPECT_GT(q.nan_gradients, 0);
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_LE(r.x(0), 0.75);
  q.resize = true;
  EXPECT_THROW(motif::minimize_l1(q, Eigen::VectorXd::Zero(3), 0.0), std::invalid_argument);
}

#ifdef MOTIF_HAVE_LIBLBFGS
// The same problem solved by libLBFGS's OWL-QN: the same minimum.
TEST(Owlqn, MatchesLibLbfgs) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const Logistic p = make_problem(300, 40, seed);
    const Eigen::VectorXd theirs = motif::reference::liblbfgs_owlqn(p, 40, 1.0);
    motif::OwlqnParameters params;
    params.tolerance = 1e-14;
    const motif::OwlqnResult ours = motif::minimize_l1(p, Eigen::VectorXd::Zero(40), 1.0, params);
    std::printf("seed %d: motif %.12f (%d iterations), libLBFGS %.12f\n", static_cast<int>(seed), ours.value,
                ours.iterations, objective(p, theirs));
    EXPECT_NEAR(ours.value, objective(p, theirs), 1e-7 * std::abs(ours.value)) << seed;
    EXPECT_LE(ours.value, objective(p, theirs) + 1e-9 * std::abs(ours.value)) << seed;
    EXPECT_LT((ours.x - theirs).norm(), 1e-3 * std::max(1.0, theirs.norm())) << seed;
  }
}

// An unregularised coordinate (a bias, index 0) next to regularised ones: libLBFGS's
// orthantwise_start = 1 is the same problem.
TEST(Owlqn, UnregularisedCoordinatesMatchLibLbfgs) {
  Logistic p = make_problem(300, 20, 5);
  p.features.col(0).setOnes();
  const Eigen::VectorXd theirs = motif::reference::liblbfgs_owlqn(p, 20, 2.0, 1);
  Eigen::VectorXd weights = Eigen::VectorXd::Constant(20, 2.0);
  weights(0) = 0.0;
  motif::OwlqnParameters params;
  params.tolerance = 1e-14;
  const motif::OwlqnResult ours = motif::minimize_l1(p, Eigen::VectorXd::Zero(20), weights, params);
  Eigen::VectorXd g;
  const double f_theirs = p(theirs, g) + weights.dot(theirs.cwiseAbs());
  EXPECT_NEAR(ours.value, f_theirs, 1e-7 * std::abs(f_theirs));
  EXPECT_LT((ours.x - theirs).norm(), 1e-3 * std::max(1.0, theirs.norm()));
  EXPECT_NE(ours.x(0), 0.0);
}
#endif

#ifdef MOTIF_HAVE_LIBLINEAR
// liblinear's L1R_LR solves exactly this problem (no bias): the same minimum.
TEST(Owlqn, MatchesLiblinearL1LogisticRegression) {
  for (double c : {0.1, 1.0, 10.0}) {
    Logistic p = make_problem(500, 25, 11);
    p.c = c;
    const Eigen::VectorXd theirs = motif::reference::LiblinearL1Logistic(p.features, p.labels).solve(c, 1e-8);
    motif::OwlqnParameters params;
    params.tolerance = 1e-14;
    const motif::OwlqnResult ours = motif::minimize_l1(p, Eigen::VectorXd::Zero(25), 1.0, params);
    const double f_theirs = objective(p, theirs);
    std::printf("C %.1f: motif %.10f (%d iterations), liblinear %.10f\n", c, ours.value, ours.iterations, f_theirs);
    EXPECT_LE(ours.value, f_theirs + 1e-7 * std::abs(f_theirs)) << c;
    EXPECT_NEAR(ours.value, f_theirs, 1e-5 * std::abs(f_theirs)) << c;
    EXPECT_LT((ours.x - theirs).norm(), 1e-2 * std::max(1.0, theirs.norm())) << c;
    // The same support, up to coordinates that are tiny in either solution.
    for (int j = 0; j < 25; ++j) {
      if (std::abs(theirs(j)) > 1e-3) {
        EXPECT_NE(ours.x(j), 0.0) << c << " " << j;
      }
      if (std::abs(ours.x(j)) > 1e-3) {
        EXPECT_NE(theirs(j), 0.0) << c << " " << j;
      }
    }
  }
}
#endif

TEST(Owlqn, BadInputAndNonFiniteStart) {
  auto f = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = x;
    return 0.5 * x.squaredNorm();
  };
  EXPECT_THROW(motif::minimize_l1(f, Eigen::VectorXd(), 1.0), std::invalid_argument);
  EXPECT_THROW(motif::minimize_l1(f, Eigen::VectorXd::Constant(3, std::nan("")), 1.0), std::invalid_argument);
  EXPECT_THROW(motif::minimize_l1(f, Eigen::VectorXd::Zero(3), -1.0), std::invalid_argument);
  EXPECT_THROW(motif::minimize_l1(f, Eigen::VectorXd::Zero(3), std::nan("")), std::invalid_argument);
  EXPECT_THROW(motif::minimize_l1(f, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)), std::invalid_argument);
  motif::OwlqnParameters bad;
  bad.history = 0;
  EXPECT_THROW(motif::minimize_l1(f, Eigen::VectorXd::Zero(3), 1.0, bad), std::invalid_argument);
  auto nan = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = x;
    return std::nan("");
  };
  EXPECT_EQ(motif::minimize_l1(nan, Eigen::VectorXd::Zero(3), 1.0).status, motif::Status::NonFinite);
}

}  // namespace
