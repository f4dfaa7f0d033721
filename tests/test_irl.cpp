// Path-integral IRL (irl/path_integral_irl.hpp, seed eqs 4.4-4.6): the loss by hand and its
// gradient by finite differences, the L1 minimum against brute force, recovery of sparse
// weights from optimal demonstrations, cross-validation's lambda path, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <motif/core/executor.hpp>
#include <motif/core/random.hpp>
#include <motif/irl/path_integral_irl.hpp>
#include <utility>

using motif::Index;

namespace {

// Examples whose demonstration is the best of K + 1 random candidates under w_true.
std::vector<motif::IrlExample> optimal_demonstrations(const Eigen::VectorXd& w_true, int count, int k,
                                                      std::uint64_t seed) {
  motif::Xoshiro256 rng(seed);
  const Index f = w_true.size();
  std::vector<motif::IrlExample> out;
  for (int e = 0; e < count; ++e) {
    Eigen::MatrixXd candidates(k + 1, f);
    for (Index r = 0; r <= k; ++r)
      for (Index c = 0; c < f; ++c) candidates(r, c) = motif::standard_normal(rng);
    Index best = 0;
    (candidates * w_true).minCoeff(&best);
    motif::IrlExample ex;
    ex.demonstration = candidates.row(best).transpose();
    ex.samples.resize(k, f);
    for (Index r = 0, j = 0; r <= k; ++r)
      if (r != best) ex.samples.row(j++) = candidates.row(r);
    out.push_back(ex);
  }
  return out;
}

// F weights, zero but at the given (index, value) pairs.
Eigen::VectorXd sparse_weights(Index f, std::initializer_list<std::pair<Index, double>> nonzero) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(f);
  for (const auto& [i, v] : nonzero) w(i) = v;
  return w;
}

}  // namespace

// One example, one feature, two samples: eq 4.6's term written out.
TEST(Irl, LossMatchesHandComputation) {
  motif::IrlExample e{Eigen::VectorXd::Constant(1, 0.5), (Eigen::MatrixXd(2, 1) << 1.0, -0.2).finished()};
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(1, 1.3);
  const double with = std::log(std::exp(-1.3 * 0.5) + std::exp(-1.3) + std::exp(0.26)) + 1.3 * 0.5;
  const double without = std::log(std::exp(-1.3) + std::exp(0.26)) + 1.3 * 0.5;
  EXPECT_NEAR(motif::irl_loss({e}, w, nullptr, true), with, 1e-14);
  EXPECT_NEAR(motif::irl_loss({e}, w, nullptr, false), without, 1e-14);
}

TEST(Irl, GradientMatchesCentralDifferences) {
  Eigen::VectorXd w_true(6);
  w_true << 1.0, -0.5, 0.0, 2.0, 0.0, 0.3;
  const auto examples = optimal_demonstrations(w_true, 15, 12, 4);
  motif::Xoshiro256 rng(9);
  for (bool include : {true, false}) {
    Eigen::VectorXd w(6), g(6);
    for (Index i = 0; i < 6; ++i) w(i) = 3.0 * motif::standard_normal(rng);  // far from 0: large exponents
    motif::irl_loss(examples, w, &g, include);
    for (Index i = 0; i < 6; ++i) {
      const double h = 1e-6;
      Eigen::VectorXd a = w, b = w;
      a(i) += h;
      b(i) -= h;
      const double fd =
          (motif::irl_loss(examples, a, nullptr, include) - motif::irl_loss(examples, b, nullptr, include)) / (2 * h);
      EXPECT_NEAR(g(i), fd, 1e-6 * std::max(1.0, std::abs(fd))) << include << " " << i;
    }
  }
}

// Two features: OWL-QN's minimum of eq 4.6 against a grid search of the same objective.
TEST(Irl, L1MinimumMatchesBruteForce) {
  const Eigen::Vector2d w_true(1.5, -0.7);
  const auto examples = optimal_demonstrations(w_true, 25, 8, 12);
  const double lambda = 2.0;
  const motif::IrlFit fit = motif::fit_irl(examples, lambda);
  auto objective = [&](double a, double b) {
    const Eigen::Vector2d w(a, b);
    return motif::irl_loss(examples, w) + lambda * w.lpNorm<1>();
  };
  double best = std::numeric_limits<double>::infinity(), ba = 0, bb = 0;
  for (double a = -5.0; a <= 5.0; a += 0.02)
    for (double b = -5.0; b <= 5.0; b += 0.02)
      if (const double v = objective(a, b); v < best) best = v, ba = a, bb = b;
  std::printf("brute force %.9f at (%.2f, %.2f); OWL-QN %.9f at (%.4f, %.4f)\n", best, ba, bb, fit.objective,
              fit.weights(0), fit.weights(1));
  EXPECT_LE(fit.objective, best + 1e-9);
  EXPECT_NEAR(fit.weights(0), ba, 0.04);
  EXPECT_NEAR(fit.weights(1), bb, 0.04);
  EXPECT_NEAR(fit.objective, objective(fit.weights(0), fit.weights(1)), 1e-12);
}

// Sparse true weights among irrelevant features: cross-validated L1 IRL recovers the
// direction and picks the demonstrations of new problems; irrelevant weights come out small
// at the cross-validated lambda and exactly zero at a larger one, never without the L1 term.
TEST(Irl, RecoversSparseWeightsFromOptimalDemonstrations) {
  const Eigen::VectorXd w_true = sparse_weights(10, {{1, 2.0}, {4, -1.0}, {7, 0.5}});
  const auto train = optimal_demonstrations(w_true, 80, 20, 1);
  const motif::IrlCrossValidation cv = motif::cross_validate_irl(train, 5);
  const Eigen::VectorXd& w = cv.fit.weights;
  const double cosine = w.dot(w_true) / (w.norm() * w_true.norm());
  double irrelevant = 0.0, relevant = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < 10; ++i) {
    if (w_true(i) == 0.0)
      irrelevant = std::max(irrelevant, std::abs(w(i)));
    else
      relevant = std::min(relevant, std::abs(w(i)));
  }
  const auto test = optimal_demonstrations(w_true, 200, 20, 2);
  int picked = 0;
  for (const auto& e : test) picked += w.dot(e.demonstration) < (e.samples * w).minCoeff();
  auto zeros_among_irrelevant = [&](const Eigen::VectorXd& v) {
    int z = 0;
    for (Index i = 0; i < 10; ++i) z += w_true(i) == 0.0 && v(i) == 0.0;
    return z;
  };
  const motif::IrlFit strong = motif::fit_irl(train, 16.0), plain = motif::fit_irl(train, 0.0);
  std::printf(
      "lambda %.4g (tried %zu): cosine %.4f, largest irrelevant |w| %.3f, smallest relevant %.3f, "
      "%d/200 demonstrations picked; lambda 16: %d of 7 irrelevant zero; lambda 0: %d\n",
      cv.lambda, cv.lambdas.size(), cosine, irrelevant, relevant, picked, zeros_among_irrelevant(strong.weights),
      zeros_among_irrelevant(plain.weights));
  EXPECT_GT(cosine, 0.99);
  EXPECT_GE(picked, 180);
  EXPECT_LT(irrelevant, 0.1 * relevant);
  EXPECT_EQ(zeros_among_irrelevant(strong.weights), 7);
  EXPECT_NE(strong.weights(1), 0.0);
  EXPECT_NE(strong.weights(4), 0.0);
  EXPECT_EQ(zeros_among_irrelevant(plain.weights), 0);
}

// The examples' terms run on the executor's workers and are added in example order: loss,
// gradient, fit and cross-validation are bit-identical on one, two and three threads, and
// equal to the sequential executor's.
TEST(Irl, ThreadCountDoesNotChangeABit) {
  const Eigen::VectorXd w_true = sparse_weights(12, {{2, 1.5}, {5, -1.0}, {9, 0.7}});
  const auto examples = optimal_demonstrations(w_true, 37, 15, 5);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(12, -0.6, 0.9);
  Eigen::VectorXd g_seq(12), g_par(12);
  const double loss_seq = motif::irl_loss(examples, w, &g_seq);
  const motif::IrlFit fit_seq = motif::fit_irl(examples, 0.25);
  const motif::IrlCrossValidation cv_seq = motif::cross_validate_irl(examples, 4);
  for (std::size_t threads : {2, 3}) {
    motif::ThreadPool pool(threads);
    const double loss_par = motif::irl_loss(examples, w, &g_par, true, pool);
    EXPECT_EQ(loss_par, loss_seq) << threads << " threads";
    EXPECT_TRUE(g_par == g_seq) << threads << " threads";
    const motif::IrlFit fit_par = motif::fit_irl(examples, 0.25, {}, Eigen::VectorXd(), pool);
    EXPECT_TRUE(fit_par.weights == fit_seq.weights) << threads << " threads";
    EXPECT_EQ(fit_par.iterations, fit_seq.iterations);
    const motif::IrlCrossValidation cv_par = motif::cross_validate_irl(examples, 4, {}, 256.0, 1.0 / 256.0, pool);
    EXPECT_EQ(cv_par.lambda, cv_seq.lambda);
    EXPECT_TRUE(cv_par.held_out_loss == cv_seq.held_out_loss);
    EXPECT_TRUE(cv_par.fit.weights == cv_seq.fit.weights) << threads << " threads";
  }
  EXPECT_GT((fit_seq.weights.array() != 0.0).count(), 0);
}

// IrlLoss, the fit's objective: its value and then its gradient are irl_loss's bit for bit,
// the gradient is the one at the last value's weights (not an earlier one's), asking twice
// gives the same, and a wrong-sized w is refused. 21 samples: a 16-row block and 5 left over.
TEST(Irl, SplitLossEqualsOneCall) {
  const auto examples = optimal_demonstrations(sparse_weights(9, {{1, 1.0}, {4, -0.5}, {7, 2.0}}), 11, 21, 8);
  const Eigen::VectorXd w1 = Eigen::VectorXd::LinSpaced(9, -0.4, 0.8);
  const Eigen::VectorXd w2 = sparse_weights(9, {{0, 0.3}, {4, -1.1}, {8, 0.6}});
  motif::SequentialExecutor sequential;
  auto odd = [](std::size_t i) { return i % 2 == 1; };
  for (bool include : {true, false}) {
    motif::IrlLoss loss(examples, include, odd, sequential);
    Eigen::VectorXd g_one(9), g_split(9), g_again(9);
    const double one = motif::irl_loss(examples, w2, &g_one, include, odd);
    loss.value(w1);
    EXPECT_EQ(loss.value(w2), one);
    loss.gradient(g_split);
    loss.gradient(g_again);
    EXPECT_TRUE(g_split == g_one) << include;
    EXPECT_TRUE(g_again == g_one) << include;
    EXPECT_THROW(loss.value(Eigen::VectorXd::Zero(8)), std::invalid_argument);
  }
}

// A sample 1,000 below the largest exponent weighs exactly 0 (exp(-1000) underflows): the
// gradient is exactly 0, not the product of a clamped denormal weight and its feature.
TEST(Irl, SamplesFarBelowTheLargestExponentWeighZero) {
  const motif::IrlExample e{Eigen::VectorXd::Zero(1), (Eigen::MatrixXd(2, 1) << 0.0, 1000.0).finished()};
  Eigen::VectorXd g(1);
  const double loss = motif::irl_loss({e}, Eigen::VectorXd::Ones(1), &g);
  EXPECT_EQ(g(0), 0.0);
  EXPECT_EQ(loss, std::log(2.0));
}

TEST(Irl, CrossValidationWalksDownAndStopsWhenHeldOutLossRises) {
  Eigen::VectorXd w_true = Eigen::VectorXd::Zero(4);
  w_true(0) = 1.0;
  const auto examples = optimal_demonstrations(w_true, 30, 10, 3);
  const motif::IrlCrossValidation cv = motif::cross_validate_irl(examples, 3);
  ASSERT_GE(cv.lambdas.size(), 2u);
  EXPECT_EQ(cv.lambdas.front(), 256.0);
  for (std::size_t i = 1; i < cv.lambdas.size(); ++i) EXPECT_EQ(cv.lambdas[i], 0.5 * cv.lambdas[i - 1]);
  const auto best = std::min_element(cv.held_out_loss.begin(), cv.held_out_loss.end());
  EXPECT_EQ(cv.lambdas[static_cast<std::size_t>(best - cv.held_out_loss.begin())], cv.lambda);
  if (cv.lambdas.back() > 1.0 / 256.0 + 1e-12) {
    EXPECT_GT(cv.held_out_loss.back(), *best);  // stopped on a rise
  }
  // Until then the held-out loss never rose.
  for (std::size_t i = 0; i + 2 < cv.held_out_loss.size(); ++i)
    EXPECT_LE(cv.held_out_loss[i + 1], cv.held_out_loss[i]) << i;
  EXPECT_LT(cv.lambda, 256.0);
}

// A held-out loss that rises one step down the path and then falls far below its start: the
// seed's rule stops after the rise and keeps the top; the whole path finds the valley.
TEST(Irl, LambdaPathStopsAtTheFirstRiseOrWalksTheWholeGrid) {
  auto held_out = [](double lambda) {
    const double l = std::log2(lambda);                    // 8 at the top, -8 at the bottom
    return l == 7.0 ? 11.0 : 10.0 - (l < 0.0 ? -l : 0.0);  // lowest at the bottom
  };
  for (const motif::LambdaPath path : {motif::LambdaPath::StopAtFirstRise, motif::LambdaPath::WholePath}) {
    std::vector<double> lambdas, losses;
    double best = 0.0;
    int fits = 0;
    motif::detail::search_lambda<double>(
        3, 256.0, 1.0 / 256.0, 2,
        [&](double lambda, const Eigen::VectorXd& warm, auto&&, auto&&) {
          ++fits;
          return std::pair{warm, held_out(lambda) / 3.0};
        },
        lambdas, losses, best, nullptr, {}, path);
    if (path == motif::LambdaPath::StopAtFirstRise) {
      EXPECT_EQ(lambdas.size(), 2u);
      EXPECT_EQ(best, 256.0);
    } else {
      EXPECT_EQ(lambdas.size(), 17u);
      EXPECT_EQ(fits, 17 * 3);
      EXPECT_EQ(best, 1.0 / 256.0);
      EXPECT_NEAR(losses.back(), 2.0, 1e-12);
    }
  }
}

TEST(Irl, BadInput) {
  const motif::IrlExample good{Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Ones(4, 3)};
  EXPECT_THROW(motif::fit_irl({}, 1.0), std::invalid_argument);
  EXPECT_THROW(motif::fit_irl({good, {Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Ones(4, 2)}}, 1.0),
               std::invalid_argument);
  EXPECT_THROW(motif::fit_irl({{Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Ones(4, 2)}}, 1.0), std::invalid_argument);
  EXPECT_THROW(motif::fit_irl({{Eigen::VectorXd::Zero(3), Eigen::MatrixXd(0, 3)}}, 1.0), std::invalid_argument);
  motif::IrlExample nan = good;
  nan.samples(1, 1) = std::nan("");
  EXPECT_THROW(motif::fit_irl({nan}, 1.0), std::invalid_argument);
  EXPECT_THROW(motif::fit_irl({good}, -1.0), std::invalid_argument);
  EXPECT_THROW(motif::fit_irl({good}, 1.0, {}, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(motif::cross_validate_irl({good, good}, 3), std::invalid_argument);
  EXPECT_THROW(motif::cross_validate_irl({good, good}, 1), std::invalid_argument);
}
