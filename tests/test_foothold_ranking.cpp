// Foothold ranking (locomotion/foothold_ranking.hpp): the gradient by differences, the
// minimum by brute force and by liblinear's L1R_LR on the explicit pairs, a linear expert
// recovered, folds by demonstration, the quality measures by hand, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/locomotion/foothold_ranking.hpp>
#include <motif/locomotion/terrain_templates.hpp>

#include "message_of.hpp"
#include "reference_l1.hpp"

using motif::Index;

namespace {

// Demonstrations whose choice is the argmax of w_true . x + noise * N(0, 1) over `n` random candidates.
std::vector<motif::FootholdDemonstration> demos_of(const Eigen::VectorXd& w_true, int count, int n, double noise,
                                                   std::uint64_t seed) {
  motif::Xoshiro256 rng(seed);
  std::vector<motif::FootholdDemonstration> out;
  for (int d = 0; d < count; ++d) {
    motif::FootholdDemonstration e;
    e.candidates.resize(n, w_true.size());
    for (Index i = 0; i < e.candidates.size(); ++i) e.candidates.data()[i] = motif::standard_normal(rng);
    Eigen::VectorXd r = e.candidates * w_true;
    for (Index i = 0; i < n; ++i) r(i) += noise * motif::standard_normal(rng);
    r.maxCoeff(&e.chosen);
    out.push_back(std::move(e));
  }
  return out;
}

const Eigen::VectorXd w_true = (Eigen::VectorXd(6) << 1.0, -0.5, 0.0, 0.0, 0.8, 0.0).finished();

// J by the explicit pairs, independently of the library's X w / X' u form.
double j_by_pairs(const std::vector<motif::FootholdDemonstration>& demos, const Eigen::VectorXd& w, double lambda) {
  double j = lambda * w.lpNorm<1>();
  for (const auto& e : demos)
    for (Index i = 0; i < e.candidates.rows(); ++i)
      if (i != e.chosen) j += std::log1p(std::exp(-w.dot(e.candidates.row(e.chosen) - e.candidates.row(i))));
  return j;
}

TEST(FootholdRanking, LossAndGradientAgainstPairsAndDifferences) {
  const auto demos = demos_of(w_true, 20, 9, 1.0, 1);
  const Eigen::VectorXd w = (Eigen::VectorXd(6) << 0.4, -1.2, 0.3, 2.0, -0.7, 0.1).finished();
  Eigen::VectorXd g;
  EXPECT_NEAR(motif::ranking_loss(demos, w, &g), j_by_pairs(demos, w, 0.0), 1e-10);
  for (Index j = 0; j < 6; ++j) {
    Eigen::VectorXd a = w, b = w;
    a(j) += 1e-6;
    b(j) -= 1e-6;
    EXPECT_NEAR(g(j), (motif::ranking_loss(demos, a) - motif::ranking_loss(demos, b)) / 2e-6, 1e-6) << j;
  }
  // Huge margins neither overflow nor lose the loss.
  EXPECT_TRUE(std::isfinite(motif::ranking_loss(demos, 1e4 * w, &g)));
  EXPECT_TRUE(g.allFinite());
}

TEST(FootholdRanking, MinimumByBruteForce) {
  const Eigen::VectorXd w2 = Eigen::Vector2d(1.0, -0.6);
  const auto demos = demos_of(w2, 30, 6, 1.0, 2);
  const double lambda = 2.0;
  double best = 1e300;
  Eigen::Vector2d at;
  for (double a = -3.0; a <= 3.0; a += 0.02)
    for (double b = -3.0; b <= 3.0; b += 0.02) {
      const double j = j_by_pairs(demos, Eigen::Vector2d(a, b), lambda);
      if (j < best) best = j, at = Eigen::Vector2d(a, b);
    }
  const motif::RankingFit fit = motif::fit_ranking(demos, lambda);
  EXPECT_LE(fit.loss, best + 1e-9);
  EXPECT_NEAR(fit.loss, j_by_pairs(demos, fit.weights, lambda), 1e-9);
  EXPECT_LT((fit.weights - at).norm(), 0.03);
}

#ifdef MOTIF_HAVE_LIBLINEAR
// liblinear's L1R_LR minimises |w|_1 + C sum log(1 + exp(-y w.x)); given every difference d
// as (d, +1) and (-d, -1) its data term is twice J's, so C = 1 / (2 lambda) is J / lambda.
TEST(FootholdRanking, MatchesLiblinearOnTheExplicitPairs) {
  const auto demos = demos_of(w_true, 40, 8, 1.0, 3);
  Index pairs = 0;
  for (const auto& e : demos) pairs += e.candidates.rows() - 1;
  Eigen::MatrixXd x(2 * pairs, 6);
  Eigen::VectorXd y(2 * pairs);
  Index r = 0;
  for (const auto& e : demos)
    for (Index i = 0; i < e.candidates.rows(); ++i)
      if (i != e.chosen) {
        x.row(r) = e.candidates.row(e.chosen) - e.candidates.row(i);
        y(r++) = 1.0;
        x.row(r) = e.candidates.row(i) - e.candidates.row(e.chosen);
        y(r++) = -1.0;
      }
  for (double lambda : {0.5, 4.0, 30.0}) {
    const Eigen::VectorXd theirs = motif::reference::LiblinearL1Logistic(x, y).solve(1.0 / (2.0 * lambda), 1e-9);
    motif::RankingSolver owlqn;  // both solvers: the default Newton and the seed's OWL-QN
    owlqn.method = motif::RankingSolver::Method::Owlqn;
    owlqn.owlqn.tolerance = 1e-14;
    for (const motif::RankingSolver& solver : {motif::RankingSolver{}, owlqn}) {
      const motif::RankingFit ours = motif::fit_ranking(demos, lambda, solver);
      const double j_theirs = j_by_pairs(demos, theirs, lambda);
      EXPECT_EQ(ours.status, motif::Status::Converged) << lambda;
      EXPECT_LE(ours.loss, j_theirs + 1e-7 * j_theirs) << lambda;
      EXPECT_NEAR(ours.loss, j_theirs, 1e-5 * j_theirs) << lambda;
      for (Index j = 0; j < 6; ++j) {
        if (std::abs(theirs(j)) > 1e-3) {
          EXPECT_NE(ours.weights(j), 0.0) << lambda << " " << j;
        }
        if (std::abs(ours.weights(j)) > 1e-3) {
          EXPECT_NE(theirs(j), 0.0) << lambda << " " << j;
        }
      }
    }
  }
}
#endif

TEST(FootholdRanking, RecoversALinearExpert) {
  Eigen::VectorXd w(20);
  w.setZero();
  w.head(6) = w_true;
  w(11) = -0.7;
  const auto demos = demos_of(w, 300, 12, 0.3, 4);
  const motif::RankingCrossValidation cv = motif::cross_validate_ranking(demos, 5);
  const Eigen::VectorXd& got = cv.fit.weights;
  EXPECT_GE(got.dot(w) / (got.norm() * w.norm()), 0.99);
  // The irrelevant features stay small; on new choices the learned reward ranks as the truth.
  for (Index j = 0; j < 20; ++j)
    if (w(j) == 0.0) {
      EXPECT_LT(std::abs(got(j)), 0.1 * got.cwiseAbs().maxCoeff()) << j;
    }
  const auto fresh = demos_of(w, 200, 12, 0.0, 5);
  EXPECT_GE(motif::ranking_quality(fresh, got).top1, 0.8);
  EXPECT_EQ(cv.held_out_pair_error.size(), cv.lambdas.size());
  EXPECT_EQ(cv.held_out_top1.size(), cv.lambdas.size());
}

// Demonstration d is in fold d mod folds, whole: the first lambda's held-out loss (fits from
// zero) equals fold fits made here by hand on whole demonstrations.
TEST(FootholdRanking, FoldsAreWholeDemonstrations) {
  const auto demos = demos_of(w_true, 23, 7, 1.0, 6);
  const int folds = 4;
  const motif::RankingCrossValidation cv = motif::cross_validate_ranking(demos, folds, {}, 8.0, 1.0);
  double held_out = 0.0;
  for (int k = 0; k < folds; ++k) {
    std::vector<motif::FootholdDemonstration> train, test;
    for (std::size_t d = 0; d < demos.size(); ++d)
      (static_cast<int>(d % folds) == k ? test : train).push_back(demos[d]);
    held_out += motif::ranking_loss(test, motif::fit_ranking(train, 8.0).weights);
  }
  EXPECT_NEAR(cv.held_out_loss.front(), held_out, 1e-9 * held_out);
  EXPECT_DOUBLE_EQ(cv.lambdas.front(), 8.0);
}

// Grouped folds: demonstrations sharing a group (a course) stay in one fold; the first
// lambda's held-out loss equals fold fits made here by hand on the groups; fold_of = d mod
// folds is the default exactly.
TEST(FootholdRanking, GroupedFoldsKeepGroupsTogether) {
  const auto demos = demos_of(w_true, 30, 7, 1.0, 9);
  const int folds = 3;
  std::vector<int> fold_of;
  for (std::size_t d = 0; d < demos.size(); ++d) fold_of.push_back(static_cast<int>(d / 10));  // groups of 10
  const motif::RankingCrossValidation cv = motif::cross_validate_ranking(demos, folds, {}, 8.0, 1.0, fold_of);
  double held_out = 0.0;
  for (int k = 0; k < folds; ++k) {
    std::vector<motif::FootholdDemonstration> train, test;
    for (std::size_t d = 0; d < demos.size(); ++d) (fold_of[d] == k ? test : train).push_back(demos[d]);
    held_out += motif::ranking_loss(test, motif::fit_ranking(train, 8.0).weights);
  }
  EXPECT_NEAR(cv.held_out_loss.front(), held_out, 1e-9 * held_out);
  std::vector<int> modulo;
  for (std::size_t d = 0; d < demos.size(); ++d) modulo.push_back(static_cast<int>(d % folds));
  const auto a = motif::cross_validate_ranking(demos, folds, {}, 8.0, 1.0 / 8.0);
  const auto b = motif::cross_validate_ranking(demos, folds, {}, 8.0, 1.0 / 8.0, modulo);
  EXPECT_EQ(a.held_out_loss, b.held_out_loss);
  EXPECT_EQ(a.fit.weights, b.fit.weights);
  // Bad groupings.
  EXPECT_NE(motif::test::message_of([&] {
              motif::cross_validate_ranking(demos, folds, {}, 8.0, 1.0, {0, 1, 2});
            }).find("fold_of"),
            std::string::npos);
  std::vector<int> empty_fold(demos.size(), 0);
  empty_fold[0] = 2;
  EXPECT_NE(motif::test::message_of([&] {
              motif::cross_validate_ranking(demos, folds, {}, 8.0, 1.0, empty_fold);
            }).find("fold 1 empty"),
            std::string::npos);
  std::vector<int> outside = fold_of;
  outside[4] = 3;
  EXPECT_NE(motif::test::message_of([&] {
              motif::cross_validate_ranking(demos, folds, {}, 8.0, 1.0, outside);
            }).find("fold_of"),
            std::string::npos);
}

TEST(FootholdRanking, QualityByHand) {
  std::vector<motif::FootholdDemonstration> demos(2);
  demos[0].candidates = (Eigen::MatrixXd(3, 1) << 1.0, 3.0, 2.0).finished();
  demos[0].chosen = 1;  // first: beats both
  demos[1].candidates = (Eigen::MatrixXd(3, 1) << 1.0, 0.5, 2.0).finished();
  demos[1].chosen = 0;  // beats one of two; the best is 1 higher
  const motif::RankingQuality q = motif::ranking_quality(demos, Eigen::VectorXd::Ones(1));
  EXPECT_DOUBLE_EQ(q.top1, 0.5);
  EXPECT_DOUBLE_EQ(q.pair_accuracy, 0.75);
  EXPECT_DOUBLE_EQ(q.regret, 0.5);
  EXPECT_EQ(q.pairs, 4);
  // A tie is not a win.
  demos[1].candidates(2) = 1.0;
  EXPECT_DOUBLE_EQ(motif::ranking_quality(demos, Eigen::VectorXd::Ones(1)).pair_accuracy, 0.75);
}

// Single-candidate sets have no pair: J = lambda |w|_1, whose minimum is zero, from any start,
// by either solver.
TEST(FootholdRanking, NoPairsGiveZeroWeights) {
  std::vector<motif::FootholdDemonstration> demos(3);
  for (auto& d : demos) d.candidates = Eigen::MatrixXd::Constant(1, 4, 0.5);
  motif::RankingSolver owlqn;
  owlqn.method = motif::RankingSolver::Method::Owlqn;
  for (const motif::RankingSolver& solver : {motif::RankingSolver{}, owlqn}) {
    const motif::RankingFit fit = motif::fit_ranking(demos, 2.0, solver, Eigen::VectorXd::Constant(4, 0.7));
    EXPECT_TRUE(fit.weights.isZero(1e-9));
    EXPECT_NEAR(fit.loss, 0.0, 1e-8);
  }
}

TEST(FootholdRanking, BadInputIsNamed) {
  const auto throws_naming = [](auto&& call, const std::string& name) {
    const std::string what = motif::test::message_of(call);
    EXPECT_NE(what.find(name), std::string::npos) << "expected an error naming " << name << ", got '" << what << "'";
  };
  auto demos = demos_of(w_true, 6, 5, 1.0, 7);
  throws_naming([&] { motif::fit_ranking({}, 1.0); }, "demonstrations");
  throws_naming([&] { motif::fit_ranking(demos, -1.0); }, "lambda");
  throws_naming([&] { motif::fit_ranking(demos, 1.0, {}, Eigen::VectorXd::Zero(3)); }, "w0");
  auto bad = demos;
  bad[2].candidates.resize(0, 6);  // an empty F
  throws_naming([&] { motif::fit_ranking(bad, 1.0); }, "demonstrations[2].candidates");
  bad = demos;
  bad[3].chosen = 5;
  throws_naming([&] { motif::fit_ranking(bad, 1.0); }, "demonstrations[3].chosen");
  bad = demos;
  bad[1].candidates.conservativeResize(5, 4);
  throws_naming([&] { motif::ranking_loss(bad, Eigen::VectorXd::Zero(6)); }, "demonstrations[1].candidates");
  bad = demos;
  bad[4].candidates(0, 0) = std::nan("");
  throws_naming([&] { motif::ranking_quality(bad, Eigen::VectorXd::Zero(6)); }, "demonstrations[4].candidates");
  throws_naming([&] { motif::cross_validate_ranking(demos, 7); }, "folds");
  throws_naming([&] { motif::ranking_loss(demos, Eigen::VectorXd::Constant(6, std::nan(""))); }, "w");
}

}  // namespace

// An expert who prefers footholds that look like one planted patch: templates (a library
// holding that patch among random ones) recover it; the 9 quadric terrain features, which
// see only slope, curvature and roughness, do not.

namespace {

TEST(FootholdRanking, PlantedPatchFoundByTemplatesMissedByFeatures) {
  const motif::TemplateGrid<8, 8> grid(0.024, 0.024, 0.003);
  motif::Xoshiro256 rng(13);
  using Patch = motif::TemplateGrid<8, 8>::Patch;
  // Every patch has its quadric part removed and its roughness set to 4 mm, so the nine
  // terrain features are the same for all of them: only the shape tells them apart.
  Eigen::Matrix<double, 64, 6> design;
  for (int k = 0; k < 64; ++k) {
    const double x = grid.local_points()(0, k), y = grid.local_points()(1, k);
    design.row(k) << 1.0, x, y, x * x, x * y, y * y;
  }
  const Eigen::Matrix<double, 64, 64> residual =
      Eigen::Matrix<double, 64, 64>::Identity() - design * (design.transpose() * design).inverse() * design.transpose();
  auto shaped = [&](const Patch& raw) {
    const Patch r = residual * raw;
    return Patch(r * (0.004 / std::sqrt(r.squaredNorm() / 64)));
  };
  auto noise_patch = [&] {
    Patch p;
    for (int k = 0; k < 64; ++k) p(k) = motif::standard_normal(rng);
    return shaped(p);
  };
  const Patch planted = noise_patch();
  motif::TemplateSet<64>::Centres centres(20, 64);
  centres.row(0) = planted.transpose();
  for (Index k = 1; k < 20; ++k) centres.row(k) = noise_patch().transpose();
  const motif::TemplateSet<64> library(centres, 1.0 / (64 * 0.004 * 0.004));
  // Each choice: 10 candidates of noise, one of them the planted patch plus a little noise; the
  // expert picks the planted one.
  auto make = [&](int count, std::vector<motif::FootholdDemonstration>& with_templates,
                  std::vector<motif::FootholdDemonstration>& with_features) {
    for (int d = 0; d < count; ++d) {
      motif::FootholdDemonstration t, f;
      t.candidates.resize(10, 20);
      f.candidates.resize(10, 9);
      const Index chosen = static_cast<Index>(rng.uniform() * 10);
      for (Index i = 0; i < 10; ++i) {
        Patch p = noise_patch();
        if (i == chosen) p = shaped(planted + 0.1 * p);
        Eigen::VectorXd row(20);
        library.features(p, row);
        t.candidates.row(i) = row.transpose();
        Eigen::Matrix<double, 9, 1> tf;
        grid.terrain_features(p, tf);
        f.candidates.row(i) = tf.transpose();
      }
      t.chosen = f.chosen = chosen;
      with_templates.push_back(t);
      with_features.push_back(f);
    }
  };
  std::vector<motif::FootholdDemonstration> tr_t, tr_f, te_t, te_f;
  make(100, tr_t, tr_f);
  make(200, te_t, te_f);
  const motif::RankingCrossValidation by_templates = motif::cross_validate_ranking(tr_t, 5);
  const motif::RankingCrossValidation by_features = motif::cross_validate_ranking(tr_f, 5);
  const double top_t = motif::ranking_quality(te_t, by_templates.fit.weights).top1;
  const double top_f = motif::ranking_quality(te_f, by_features.fit.weights).top1;
  EXPECT_GE(top_t, 0.95);
  EXPECT_LE(top_f, 0.5);
  // The planted template carries the model.
  Index strongest = 0;
  by_templates.fit.weights.maxCoeff(&strongest);
  EXPECT_EQ(strongest, 0);
  std::printf("held-out top-1: templates %.3f, terrain features %.3f\n", top_t, top_f);
}

}  // namespace
