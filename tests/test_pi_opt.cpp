// PI OPT (irl/pi_opt.hpp) on a toy with a closed-form argmin: features (x1^2, x2^2, x1, x2) of
// x in the box [-3, 3]^2, so that the optimum under any w is known; the sample sets must be
// exactly those optima, one per iteration, and each w_k the cross-validated fit of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <motif/irl/pi_opt.hpp>

using motif::Index;

namespace {

Eigen::VectorXd features(const Eigen::Vector2d& x) {
  return Eigen::Vector4d(x(0) * x(0), x(1) * x(1), x(0), x(1));
}

// argmin over [-3, 3] of a x^2 + b x.
double argmin(double a, double b) {
  if (a > 0.0) return std::clamp(-b / (2.0 * a), -3.0, 3.0);
  return a * 9.0 + b * 3.0 < a * 9.0 - b * 3.0 ? 3.0 : -3.0;
}

// Demonstration i is the optimum of w* shifted by its own offset (so that the demonstrations differ).
Eigen::Vector2d optimum_of(const Eigen::VectorXd& w, std::size_t i) {
  const double o = 0.3 * static_cast<double>(i);
  return Eigen::Vector2d(argmin(w(0), w(2) - o), argmin(w(1), w(3) + o));
}

TEST(PiOpt, SampleSetsAreTheSuccessiveOptima) {
  const Eigen::Vector4d w_star(1.0, 2.0, -2.0, 1.0);
  std::vector<Eigen::VectorXd> demos;
  for (std::size_t i = 0; i < 6; ++i) demos.push_back(features(optimum_of(w_star, i)));
  // The optimiser sees demonstration i's offset: it is part of problem i, not of w.
  auto optimum = [](int, std::size_t i, const Eigen::VectorXd& w) { return features(optimum_of(w, i)); };
  motif::PiOptParameters p;
  p.iterations = 6;
  p.folds = 3;
  p.initial_weights = Eigen::VectorXd::Ones(4);
  p.irl.non_negative.resize(4);
  p.irl.non_negative << true, true, false, false;  // a >= 0: the quadratic stays bounded
  p.cross_validate_at = {3, 6};                    // lambda chosen at iterations 1, 3 and 6, held at the others
  int reports = 0;
  const motif::PiOptResult r =
      motif::pi_opt(demos, optimum, p, [&](int k, const Eigen::VectorXd&, double) { EXPECT_EQ(k, ++reports); });
  EXPECT_EQ(reports, 6);
  ASSERT_EQ(r.weights.size(), 6u);
  EXPECT_EQ(r.lambdas[1], r.lambdas[0]);  // held at iteration 2
  // Iteration 2 is the warm-started refit with the held lambda.
  {
    std::vector<motif::IrlExample> two = r.examples;
    for (auto& e : two) e.samples.conservativeResize(2, Eigen::NoChange);
    const Eigen::VectorXd w2 = motif::fit_irl(two, r.lambdas[0] * 3.0 / 2.0, p.irl, r.weights[0]).weights;
    EXPECT_LT((w2 - r.weights[1]).norm(), 1e-12);
  }
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const Eigen::MatrixXd& s = r.examples[i].samples;
    ASSERT_EQ(s.rows(), 6);
    for (Index k = 0; k < 6; ++k) {
      const Eigen::VectorXd& w = k == 0 ? p.initial_weights : r.weights[static_cast<std::size_t>(k - 1)];
      EXPECT_EQ(Eigen::VectorXd(s.row(k).transpose()), features(optimum_of(w, i))) << "demo " << i << " k " << k;
    }
  }
  for (const Eigen::VectorXd& w : r.weights) EXPECT_TRUE((w.head<2>().array() >= 0.0).all());
  // w_6 is the cross-validated fit of the final sets.
  const motif::IrlCrossValidation cv = motif::cross_validate_irl(r.examples, 3, p.irl);
  EXPECT_LT((cv.fit.weights - r.weights.back()).norm(), 1e-12);
}

TEST(PiOpt, BadInput) {
  auto optimum = [](int, std::size_t, const Eigen::VectorXd& w) { return Eigen::VectorXd(w); };
  motif::PiOptParameters p;
  p.initial_weights = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(motif::pi_opt({}, optimum, p), std::invalid_argument);
  const std::vector<Eigen::VectorXd> demos(3, Eigen::VectorXd::Zero(3));
  p.iterations = 0;
  EXPECT_THROW(motif::pi_opt(demos, optimum, p), std::invalid_argument);
  p.iterations = 2;
  p.initial_weights = Eigen::VectorXd::Ones(2);
  EXPECT_THROW(motif::pi_opt(demos, optimum, p), std::invalid_argument);
  p.initial_weights = Eigen::VectorXd::Ones(3);
  auto wrong = [](int, std::size_t, const Eigen::VectorXd&) { return Eigen::VectorXd(Eigen::VectorXd::Zero(2)); };
  EXPECT_THROW(motif::pi_opt(demos, wrong, p), std::invalid_argument);
  auto nan = [](int, std::size_t, const Eigen::VectorXd&) {
    return Eigen::VectorXd(Eigen::VectorXd::Constant(3, NAN));
  };
  p.folds = 2;
  EXPECT_THROW(motif::pi_opt(demos, nan, p), std::invalid_argument);
}

}  // namespace
