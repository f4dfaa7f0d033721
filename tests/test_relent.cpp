// Relative entropy IRL (irl/relative_entropy_irl.hpp): the dual's gradient by differences, the
// paper's subgradient solver against OWL-QN on the same objective, the role of the importance
// weights, the Hoeffding slack by hand, the effective sample size, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <motif/core/random.hpp>
#include <motif/irl/path_integral_irl.hpp>
#include <motif/irl/relative_entropy_irl.hpp>

using motif::Index;

namespace {

// Demonstrations that are the best of K + 1 Gaussian candidates under w_true, with random log
// importance weights of spread `spread`.
std::vector<motif::RelEntExample> examples(const Eigen::VectorXd& w_true, int count, int k, double spread,
                                           std::uint64_t seed) {
  motif::Xoshiro256 rng(seed);
  const Index f = w_true.size();
  std::vector<motif::RelEntExample> out;
  for (int e = 0; e < count; ++e) {
    Eigen::MatrixXd c(k + 1, f);
    for (Index r = 0; r <= k; ++r)
      for (Index j = 0; j < f; ++j) c(r, j) = motif::standard_normal(rng);
    Index best = 0;
    (c * w_true).minCoeff(&best);
    motif::RelEntExample ex;
    ex.demonstration = c.row(best).transpose();
    ex.samples.resize(k, f);
    ex.log_importance.resize(k);
    for (Index r = 0, j = 0; r <= k; ++r)
      if (r != best) {
        ex.samples.row(j) = c.row(r);
        ex.log_importance(j++) = spread * motif::standard_normal(rng);
      }
    out.push_back(ex);
  }
  return out;
}

const Eigen::VectorXd w_true = (Eigen::VectorXd(5) << 1.0, -0.5, 0.0, 0.8, 0.0).finished();

TEST(RelEnt, GradientMatchesCentralDifferences) {
  const auto ex = examples(w_true, 8, 12, 1.5, 3);
  const Eigen::VectorXd w = (Eigen::VectorXd(5) << 0.3, -0.2, 0.1, 0.5, -0.4).finished();
  Eigen::VectorXd g;
  motif::relent_loss(ex, w, &g);
  for (Index j = 0; j < 5; ++j) {
    Eigen::VectorXd a = w, b = w;
    a(j) += 1e-6;
    b(j) -= 1e-6;
    EXPECT_NEAR(g(j), (motif::relent_loss(ex, a) - motif::relent_loss(ex, b)) / 2e-6, 1e-6) << j;
  }
}

// With equal importance weights RelEnt's loss is eq 4.6 without the demonstration in its
// normaliser; with unequal ones it is not, and its optimum moves.
TEST(RelEnt, ImportanceWeightsAreWhatSetsItApartFromPiLoc) {
  auto ex = examples(w_true, 8, 12, 0.0, 4);
  std::vector<motif::IrlExample> plain;
  for (const auto& e : ex) plain.push_back({e.demonstration, e.samples});
  const Eigen::VectorXd w = (Eigen::VectorXd(5) << 0.3, -0.2, 0.1, 0.5, -0.4).finished();
  EXPECT_NEAR(motif::relent_loss(ex, w), motif::irl_loss(plain, w, nullptr, false), 1e-12);
  const Eigen::VectorXd slack = Eigen::VectorXd::Constant(5, 0.01);
  const Eigen::VectorXd equal = motif::fit_relent_owlqn(ex, slack).weights;
  motif::Xoshiro256 rng(9);
  for (auto& e : ex)
    for (Index k = 0; k < e.log_importance.size(); ++k) e.log_importance(k) = 2.0 * motif::standard_normal(rng);
  const Eigen::VectorXd weighted = motif::fit_relent_owlqn(ex, slack).weights;
  EXPECT_GT((weighted - equal).norm(), 0.1 * equal.norm());
}

// The paper's subgradient descent reaches the optimum that OWL-QN finds on the same dual.
TEST(RelEnt, SubgradientDescentMatchesOwlqn) {
  const auto ex = examples(w_true, 20, 15, 1.0, 5);
  const Eigen::VectorXd slack = 0.25 * motif::hoeffding_slack(ex, 0.05);  // bounded, and not zero
  const motif::RelEntFit a = motif::fit_relent_owlqn(ex, slack);
  motif::RelEntParameters p;
  p.iterations = 20000;
  p.step = 0.05;
  const motif::RelEntFit b = motif::fit_relent(ex, slack, p);
  EXPECT_EQ(a.status, motif::Status::Converged);
  EXPECT_NEAR(motif::relent_objective(ex, slack, a.weights), a.objective, 1e-9 * std::max(1.0, std::abs(a.objective)));
  EXPECT_GT(a.weights.norm(), 0.0);                                    // the slack leaves something to learn
  EXPECT_LE(a.objective, b.objective + 1e-9);                          // OWL-QN is at the minimum ...
  EXPECT_LT(b.objective - a.objective, 1e-3 * std::abs(a.objective));  // ... and the paper's path gets there
  EXPECT_LT((a.weights - b.weights).norm(), 0.05 * a.weights.norm());
  EXPECT_GT(a.weights.dot(w_true), 0.0);
}

TEST(RelEnt, HoeffdingSlackByHand) {
  std::vector<motif::RelEntExample> ex(2);
  ex[0] = {Eigen::Vector2d(0.0, 1.0), (Eigen::MatrixXd(2, 2) << 1.0, 1.0, -1.0, 3.0).finished(), Eigen::Vector2d(0, 0)};
  ex[1] = {Eigen::Vector2d(2.0, 1.0), (Eigen::MatrixXd(1, 2) << 0.5, 2.0).finished(), Eigen::VectorXd::Zero(1)};
  const Eigen::VectorXd s = motif::hoeffding_slack(ex, 0.05);
  const double root = std::sqrt(std::log(2.0 / 0.05) / 4.0);
  EXPECT_NEAR(s(0), 3.0 * root, 1e-12);  // range -1 .. 2
  EXPECT_NEAR(s(1), 2.0 * root, 1e-12);  // range 1 .. 3
}

TEST(RelEnt, EffectiveSampleSize) {
  motif::RelEntExample e{Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Zero(4, 2), Eigen::VectorXd::Zero(4)};
  auto d = motif::relent_effective_sample_size({e}, Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(d.effective_sample_size[0], 4.0, 1e-12);  // equal weights: all four count
  EXPECT_NEAR(d.largest_weight[0], 0.25, 1e-12);
  e.log_importance << 0.0, 30.0, 0.0, 0.0;  // one sample e^30 times heavier
  d = motif::relent_effective_sample_size({e}, Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(d.effective_sample_size[0], 1.0, 1e-9);
  EXPECT_NEAR(d.largest_weight[0], 1.0, 1e-9);
}

// The subgradient condition at zero: below 1 the fit is exactly zero (the slack wins), above 1
// it is not; the ratio scales inversely with the slack.
TEST(RelEnt, ZeroOptimalityDecidesWhetherAnythingIsLearned) {
  const auto ex = examples(w_true, 8, 12, 1.0, 7);
  const Eigen::VectorXd unit = Eigen::VectorXd::Ones(5);
  const double r = motif::relent_zero_optimality(ex, unit);
  ASSERT_GT(r, 0.0);
  EXPECT_NEAR(motif::relent_zero_optimality(ex, 2.0 * unit), r / 2.0, 1e-12 * r);
  const motif::RelEntFit loose = motif::fit_relent_owlqn(ex, 1.05 * r * unit);
  EXPECT_EQ(loose.weights.cwiseAbs().maxCoeff(), 0.0);
  const motif::RelEntFit tight = motif::fit_relent_owlqn(ex, 0.7 * r * unit);
  EXPECT_GT(tight.weights.cwiseAbs().maxCoeff(), 0.0);
  Eigen::VectorXd no_slack = unit;
  no_slack(0) = 0.0;  // a feature with a gradient and no slack: never optimal at zero
  EXPECT_EQ(motif::relent_zero_optimality(ex, no_slack), std::numeric_limits<double>::infinity());
  EXPECT_THROW(motif::relent_zero_optimality(ex, -unit), std::invalid_argument);
  EXPECT_THROW(motif::relent_zero_optimality(ex, Eigen::VectorXd::Ones(4)), std::invalid_argument);
}

TEST(RelEnt, BadInput) {
  auto ex = examples(w_true, 3, 4, 1.0, 6);
  const Eigen::VectorXd slack = Eigen::VectorXd::Constant(5, 0.1);
  EXPECT_THROW(motif::fit_relent({}, slack), std::invalid_argument);
  EXPECT_THROW(motif::fit_relent(ex, Eigen::VectorXd::Constant(4, 0.1)), std::invalid_argument);
  EXPECT_THROW(motif::fit_relent(ex, -slack), std::invalid_argument);
  motif::RelEntParameters p;
  p.step = 0.0;
  EXPECT_THROW(motif::fit_relent(ex, slack, p), std::invalid_argument);
  auto bad = ex;
  bad[1].log_importance(2) = std::nan("");
  EXPECT_THROW(motif::fit_relent(bad, slack), std::invalid_argument);
  bad = ex;
  bad[0].log_importance.resize(3);
  EXPECT_THROW(motif::fit_relent_owlqn(bad, slack), std::invalid_argument);
  bad = ex;
  bad[2].samples.resize(0, 5);  // K = 0
  bad[2].log_importance.resize(0);
  EXPECT_THROW(motif::hoeffding_slack(bad), std::invalid_argument);
  EXPECT_THROW(motif::hoeffding_slack(ex, 0.0), std::invalid_argument);
}

}  // namespace
