#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <motif/motif.hpp>
#include <vector>

#include "test_helpers.hpp"

using motif::Index;
using motif::test::QuadraticCost;

namespace {

template <int Dof>
motif::StompParameters convex_params() {
  motif::StompParameters sp;
  sp.rollouts = 20;
  sp.sigma0 = 0.5;
  sp.max_iterations = 300;
  return sp;
}

// A constant cost: every rollout equally good, so probabilities are uniform.
struct FlatCost {
  template <class D>
  void evaluate(const Eigen::MatrixBase<D>&, double, Eigen::Ref<Eigen::VectorXd> c) const {
    c.setZero();
  }
};

struct NanCost {
  int nan_after = 0;
  mutable std::atomic<int> calls{0};
  template <class D>
  void evaluate(const Eigen::MatrixBase<D>&, double, Eigen::Ref<Eigen::VectorXd> c) const {
    c.setConstant(calls++ >= nan_after ? std::numeric_limits<double>::quiet_NaN() : 1.0);
  }
};

}  // namespace

// On a convex problem STOMP's mean cost does not go up (in 10-iteration blocks, which
// average out the sampling noise) and ends at the analytic optimum. The control weight is
// zero: STOMP credits the control cost to timesteps evenly, so with a weighted control cost
// its fixed point is near, not at, the joint optimum (docs/stomp.md).
class StompConvex : public ::testing::TestWithParam<motif::ProbabilityScaling> {};

TEST_P(StompConvex, DescendsToAnalyticOptimum) {
  auto p = motif::test::line_problem<3>(3, 40);
  p.control_weight = 0.0;
  const auto q = motif::test::bent_target(p);
  const auto best = motif::test::quadratic_optimum(p, q);
  auto sp = convex_params<3>();
  sp.noise_update = motif::NoiseUpdate::GeometricDecay;
  sp.decay = 0.99;
  sp.scaling = GetParam();
  sp.weight_by_cost_spread = false;  // it slows the approach to a smooth optimum
  motif::Stomp<3, QuadraticCost<3>> stomp(p, q, sp);
  const auto r = stomp.solve(p.straight_line(), 1);
  EXPECT_EQ(r.status, motif::Status::MaxIterations);
  EXPECT_EQ(r.iterations, 300);
  ASSERT_EQ(r.cost_history.size(), 301u);

  Eigen::VectorXd per(p.waypoints + 2);
  q.evaluate(best, p.dt(), per);
  const double optimum = per.sum() + p.control_weight * p.control_cost().value(best);
  EXPECT_EQ(optimum, 0.0);  // the target itself is reachable
  if (GetParam() == motif::ProbabilityScaling::PerTimestep) {
    EXPECT_LT(r.cost, 1e-3 * r.cost_history.front());
    EXPECT_LT((r.trajectory - best).cwiseAbs().maxCoeff(), 0.03);
  } else {
    // Global scaling flattens the weights where costs vary little: slower, still descending.
    EXPECT_LT(r.cost, 0.02 * r.cost_history.front());
  }

  for (std::size_t b = 10; b + 10 <= r.cost_history.size(); b += 10) {
    double prev = 0, next = 0;
    for (std::size_t i = 0; i < 10; ++i) {
      prev += r.cost_history[b - 10 + i];
      next += r.cost_history[b + i];
    }
    EXPECT_LE(next, prev * (1 + 1e-3)) << "block at " << b;
  }
  // Endpoints never move.
  EXPECT_EQ(r.trajectory.col(0), p.start);
  EXPECT_EQ(r.trajectory.col(p.waypoints + 1), p.goal);
}

INSTANTIATE_TEST_SUITE_P(Scaling, StompConvex,
                         ::testing::Values(motif::ProbabilityScaling::Global, motif::ProbabilityScaling::PerTimestep));

// Spread weighting moves timesteps with equal rollout costs less: on the convex problem it
// still descends, only more slowly.
TEST(Stomp, SpreadWeightingStillDescends) {
  auto p = motif::test::line_problem<3>(3, 40);
  p.control_weight = 0.0;
  const auto q = motif::test::bent_target(p);
  auto sp = convex_params<3>();
  sp.scaling = motif::ProbabilityScaling::PerTimestep;
  sp.weight_by_cost_spread = true;
  motif::Stomp<3, QuadraticCost<3>> with(p, q, sp);
  sp.weight_by_cost_spread = false;
  motif::Stomp<3, QuadraticCost<3>> without(p, q, sp);
  const auto a = with.solve(p.straight_line(), 2);
  const auto b = without.solve(p.straight_line(), 2);
  EXPECT_LT(a.cost, 0.02 * a.cost_history.front());
  EXPECT_NE(a.trajectory, b.trajectory);  // the option does something
}

// With a flat cost the weights are uniform, so the fit of eq 3.26 returns the sigma the
// noise was drawn with.
TEST(Stomp, NoiseAdaptationRecoversKnownSigma) {
  auto p = motif::test::line_problem<2>(2, 60);
  p.control_weight = 0.0;  // otherwise quieter rollouts are (rightly) preferred
  FlatCost flat;
  for (double sigma : {0.05, 0.8, 3.0}) {
    motif::StompParameters sp;
    sp.rollouts = 2000;
    sp.sigma0 = sigma;
    sp.adaptation_inertia = 1.0;  // sigma_new is the fit itself
    sp.min_sigma = 0.0;
    motif::Stomp<2, FlatCost> stomp(p, flat, sp);
    stomp.reset(p.straight_line(), 9);
    ASSERT_TRUE(stomp.step());
    EXPECT_NEAR(stomp.sigma()(0), sigma, 0.04 * sigma);
    EXPECT_NEAR(stomp.sigma()(1), sigma, 0.04 * sigma);
  }
}

TEST(Stomp, MinimumSigmaAndInertia) {
  auto p = motif::test::line_problem<2>(2, 30);
  FlatCost flat;
  motif::StompParameters sp;
  sp.rollouts = 200;
  sp.sigma0 = 1.0;
  sp.adaptation_inertia = 0.2;
  sp.min_sigma = 2.0;  // above the fit: the floor wins
  motif::Stomp<2, FlatCost> stomp(p, flat, sp);
  ASSERT_TRUE(stomp.step());
  EXPECT_EQ(stomp.sigma()(0), 2.0);
  sp.noise_update = motif::NoiseUpdate::GeometricDecay;
  sp.decay = 0.5;
  motif::Stomp<2, FlatCost> decaying(p, flat, sp);
  ASSERT_TRUE(decaying.step());
  ASSERT_TRUE(decaying.step());
  EXPECT_DOUBLE_EQ(decaying.sigma()(1), 0.25);
}

template <class Executor>
motif::Result<3> run_with(Executor&& exec, int reuse, bool original = false,
                          motif::ProbabilityScaling scaling = motif::ProbabilityScaling::Global) {
  auto p = motif::test::line_problem<3>(3, 50);
  const auto q = motif::test::bent_target(p);
  auto sp = convex_params<3>();
  sp.max_iterations = 40;
  sp.reused_rollouts = reuse;
  sp.evaluate_projected = sp.include_mean = original;
  sp.scaling = scaling;  // spread weighting stays on: it acts only per timestep
  motif::Stomp<3, QuadraticCost<3>> stomp(p, q, sp);
  return stomp.solve(p.straight_line(), 77, exec);
}

TEST(Stomp, BitIdenticalForOneAndTwoThreads) {
  for (bool original : {false, true})
    for (int reuse : {0, 5}) {
      const auto a = run_with(motif::SequentialExecutor{}, reuse, original);
      motif::ThreadPool pool(2);
      const auto b = run_with(pool, reuse, original);
      motif::ThreadPool one(1);
      const auto c = run_with(one, reuse, original);
      EXPECT_EQ(a.trajectory, b.trajectory);
      EXPECT_EQ(a.trajectory, c.trajectory);
      EXPECT_EQ(a.cost_history, b.cost_history);
      const auto d = run_with(motif::SequentialExecutor{}, reuse, original);
      EXPECT_EQ(a.trajectory, d.trajectory);  // and repeatable
    }
}

// The slots are cut into fixed blocks of rollouts and each worker takes a run of blocks:
// three or four workers split them unevenly, per-timestep scaling takes its min and max
// inside each run, and the blocks are summed in block order whatever the split.
TEST(Stomp, BitIdenticalForUnevenBlockRanges) {
  using S = motif::ProbabilityScaling;
  for (S scaling : {S::Global, S::PerTimestep, S::Trajectory})
    for (bool original : {false, true}) {
      const auto a = run_with(motif::SequentialExecutor{}, 5, original, scaling);
      for (std::size_t threads : {3, 4}) {
        motif::ThreadPool pool(threads);
        const auto b = run_with(pool, 5, original, scaling);
        EXPECT_EQ(a.trajectory, b.trajectory) << threads;
        EXPECT_EQ(a.cost_history, b.cost_history) << threads;
        EXPECT_EQ(a.sigma_history, b.sigma_history) << threads;
      }
    }
}

// With rollouts evaluated at theta + M eps the update is a combination of evaluated
// trajectories (sec 3.2.5): with one rollout, whose probability is 1 at every timestep, the
// new mean is that rollout exactly. Evaluated at theta + eps it is not.
TEST(Stomp, ProjectedEvaluationMovesTheMeanOntoAnEvaluatedRollout) {
  auto p = motif::test::line_problem<2>(2, 30);
  const auto q = motif::test::bent_target(p);
  motif::StompParameters sp;
  sp.rollouts = 1;
  sp.evaluate_projected = true;
  motif::Stomp<2, QuadraticCost<2>> projected(p, q, sp);
  projected.reset(p.straight_line(), 5);
  ASSERT_TRUE(projected.step());
  EXPECT_LT((projected.trajectory() - projected.rollouts()[0]).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((projected.trajectory() - p.straight_line()).cwiseAbs().maxCoeff(), 1e-3);  // it moved

  sp.evaluate_projected = false;
  motif::Stomp<2, QuadraticCost<2>> plain(p, q, sp);
  plain.reset(p.straight_line(), 5);
  ASSERT_TRUE(plain.step());
  EXPECT_GT((plain.trajectory() - plain.rollouts()[0]).cwiseAbs().maxCoeff(), 1e-3);
}

// Trajectory weights: one weight per rollout, exp(-h (J_k - min J) / (max J - min J)) of its
// total cost, at every timestep. Evaluated at theta + M eps, the new mean is then exactly the
// weighted mean of the evaluated rollouts (computed here from their costs); with Global
// scaling, whose weights differ between timesteps, it is not.
TEST(Stomp, TrajectoryWeightsMoveTheMeanOntoTheWeightedRollouts) {
  auto p = motif::test::line_problem<2>(2, 30);
  const auto q = motif::test::bent_target(p);
  motif::StompParameters sp;
  sp.rollouts = 6;
  sp.evaluate_projected = true;
  for (auto scaling : {motif::ProbabilityScaling::Trajectory, motif::ProbabilityScaling::Global}) {
    sp.scaling = scaling;
    motif::Stomp<2, QuadraticCost<2>> stomp(p, q, sp);
    stomp.reset(p.straight_line(), 11);
    ASSERT_TRUE(stomp.step());
    const auto& xs = stomp.rollouts();
    ASSERT_EQ(xs.size(), 6u);
    std::vector<double> total;
    for (const auto& x : xs) {
      Eigen::VectorXd c(x.cols());
      q.evaluate(x, p.dt(), c);
      total.push_back(c.sum() + p.control_weight * p.control_cost().value(x));
    }
    const double lo = *std::min_element(total.begin(), total.end());
    const double hi = *std::max_element(total.begin(), total.end());
    ASSERT_GT(hi - lo, 0.0);
    motif::Trajectory<2> mean = motif::Trajectory<2>::Zero(2, xs[0].cols());
    double norm = 0.0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const double w = std::exp(-sp.h * (total[k] - lo) / (hi - lo));
      mean += w * xs[k];
      norm += w;
    }
    mean /= norm;
    const double gap = (stomp.trajectory() - mean).cwiseAbs().maxCoeff();
    if (scaling == motif::ProbabilityScaling::Trajectory)
      EXPECT_LT(gap, 1e-10);
    else
      EXPECT_GT(gap, 1e-4);
  }
}

// The noiseless mean as one more rollout (eps = 0): it is the last slot, and where it beats
// the noisy rollouts it holds weight, so the mean moves less from a good start.
TEST(Stomp, TheNoiselessMeanJoinsTheRollouts) {
  auto p = motif::test::line_problem<2>(2, 30);
  p.control_weight = 0.0;
  const auto q = motif::test::bent_target(p);
  const auto best = motif::test::quadratic_optimum(p, q);
  motif::StompParameters sp;
  sp.rollouts = 8;
  sp.include_mean = true;
  motif::Stomp<2, QuadraticCost<2>> with_mean(p, q, sp);
  with_mean.reset(best, 9);
  ASSERT_TRUE(with_mean.step());
  ASSERT_EQ(with_mean.rollouts().size(), 9u);
  EXPECT_EQ(with_mean.rollouts().back(), best);
  sp.include_mean = false;
  motif::Stomp<2, QuadraticCost<2>> without(p, q, sp);
  without.reset(best, 9);
  ASSERT_TRUE(without.step());
  EXPECT_EQ(without.rollouts().size(), 8u);
  const double moved_with = (with_mean.trajectory() - best).norm();
  const double moved_without = (without.trajectory() - best).norm();
  EXPECT_GT(moved_with, 0.0);
  EXPECT_LT(moved_with, 0.9 * moved_without);
  EXPECT_GT(with_mean.cost(), 0.0);
}

TEST(Stomp, FixedAndDynamicDofAgree) {
  auto pf = motif::test::line_problem<3>(3, 30);
  auto pd = motif::test::line_problem<Eigen::Dynamic>(3, 30);
  const auto qf = motif::test::bent_target(pf);
  const auto qd = motif::test::bent_target(pd);
  auto sp = convex_params<3>();
  sp.max_iterations = 25;
  sp.reused_rollouts = 3;
  motif::Stomp<3, QuadraticCost<3>> sf(pf, qf, sp);
  motif::Stomp<Eigen::Dynamic, QuadraticCost<Eigen::Dynamic>> sd(pd, qd, sp);
  const auto rf = sf.solve(pf.straight_line(), 5);
  const auto rd = sd.solve(pd.straight_line(), 5);
  EXPECT_TRUE(Eigen::MatrixXd(rf.trajectory).isApprox(rd.trajectory, 1e-12));
  ASSERT_EQ(rf.cost_history.size(), rd.cost_history.size());
  for (std::size_t i = 0; i < rf.cost_history.size(); ++i)
    EXPECT_NEAR(rf.cost_history[i], rd.cost_history[i], 1e-12 * rf.cost_history[i]);
}

// Every iteration evaluates the fresh rollouts, the reused ones (again) and the new mean.
struct CountingCost : QuadraticCost<2> {
  mutable std::atomic<int> calls{0};
  void evaluate(const motif::Trajectory<2>& x, double dt, Eigen::Ref<Eigen::VectorXd> c) const {
    ++calls;
    QuadraticCost<2>::evaluate(x, dt, c);
  }
};

TEST(Stomp, RolloutReuseKeepsAtMostConfiguredAndReevaluates) {
  auto p = motif::test::line_problem<2>(2, 20);
  CountingCost cost;
  static_cast<QuadraticCost<2>&>(cost) = motif::test::bent_target(p);
  motif::StompParameters sp;
  sp.rollouts = 6;
  sp.reused_rollouts = 4;
  motif::Stomp<2, CountingCost> stomp(p, cost, sp);
  stomp.reset(p.straight_line(), 3);
  cost.calls = 0;
  ASSERT_TRUE(stomp.step());
  EXPECT_EQ(cost.calls.load(), 6 + 1);  // no pool yet
  const std::vector<motif::Trajectory<2>> after_first = stomp.rollouts();
  cost.calls = 0;
  ASSERT_TRUE(stomp.step());
  EXPECT_EQ(cost.calls.load(), 6 + 4 + 1);
  // The reused slots hold the 4 best of the first iteration's rollouts.
  Eigen::VectorXd c(p.waypoints + 2);
  std::vector<double> first_costs;
  for (int k = 0; k < 6; ++k) {
    cost.QuadraticCost<2>::evaluate(after_first[static_cast<std::size_t>(k)], p.dt(), c);
    first_costs.push_back(c.sum() +
                          p.control_weight * stomp.control_cost().value(after_first[static_cast<std::size_t>(k)]));
  }
  std::vector<double> sorted = first_costs;
  std::sort(sorted.begin(), sorted.end());
  for (int j = 0; j < 4; ++j) {
    const auto& reused = stomp.rollouts()[static_cast<std::size_t>(6 + j)];
    cost.QuadraticCost<2>::evaluate(reused, p.dt(), c);
    const double v = c.sum() + p.control_weight * stomp.control_cost().value(reused);
    EXPECT_DOUBLE_EQ(v, sorted[static_cast<std::size_t>(j)]);
  }
  EXPECT_EQ(stomp.rollouts().size(), 10u);
}

TEST(Stomp, RolloutsKeepEndpointsFixed) {
  auto p = motif::test::line_problem<2>(2, 20);
  const auto q = motif::test::bent_target(p);
  motif::Stomp<2, QuadraticCost<2>> stomp(p, q);
  ASSERT_TRUE(stomp.step());
  for (const auto& x : stomp.rollouts()) {
    EXPECT_EQ(x.col(0), p.start);
    EXPECT_EQ(x.col(p.waypoints + 1), p.goal);
  }
}

TEST(Stomp, CallbackStopsAndToleranceConverges) {
  auto p = motif::test::line_problem<2>(2, 20);
  const auto q = motif::test::bent_target(p);
  motif::StompParameters sp;
  motif::Stomp<2, QuadraticCost<2>> stomp(p, q, sp);
  int seen = 0;
  const auto r =
      stomp.solve(p.straight_line(), 1, motif::SequentialExecutor{}, [&](const motif::IterationInfo<2>& info) {
        ++seen;
        EXPECT_EQ(info.iteration, seen);
        EXPECT_NE(info.sigma, nullptr);
        return info.iteration == 7 ? motif::Control::Stop : motif::Control::Continue;
      });
  EXPECT_EQ(r.status, motif::Status::Cancelled);
  EXPECT_EQ(r.iterations, 7);
  EXPECT_EQ(r.sigma_history.size(), 7u);

  sp.cost_tolerance = 1e-3;
  sp.convergence_window = 10;
  sp.max_iterations = 5000;
  motif::Stomp<2, QuadraticCost<2>> converging(p, q, sp);
  const auto c = converging.solve(p.straight_line(), 1);
  EXPECT_EQ(c.status, motif::Status::Converged);
  EXPECT_LT(c.iterations, 5000);
}

TEST(Stomp, NonFiniteCostIsReportedNotThrown) {
  auto p = motif::test::line_problem<2>(2, 20);
  NanCost nan_at_once;
  motif::Stomp<2, NanCost> s1(p, nan_at_once);
  const auto r1 = s1.solve(p.straight_line(), 1);
  EXPECT_EQ(r1.status, motif::Status::NonFinite);
  EXPECT_EQ(r1.iterations, 0);

  NanCost nan_later;
  nan_later.nan_after = 50;  // fine for the initial cost and a couple of iterations
  motif::StompParameters sp;
  sp.rollouts = 10;
  motif::Stomp<2, NanCost> s2(p, nan_later, sp);
  const auto r2 = s2.solve(p.straight_line(), 1);
  EXPECT_EQ(r2.status, motif::Status::NonFinite);
  EXPECT_GT(r2.iterations, 0);
  EXPECT_TRUE(r2.trajectory.allFinite());
  // The result is the last mean whose cost was finite, with that cost.
  EXPECT_TRUE(std::isfinite(r2.cost));
  EXPECT_EQ(r2.cost, r2.cost_history.back());
  EXPECT_EQ(r2.cost_history.size(), static_cast<std::size_t>(r2.iterations) + 1);
}

TEST(Stomp, RejectsBadInput) {
  auto p = motif::test::line_problem<2>(2, 20);
  const auto q = motif::test::bent_target(p);
  using S = motif::Stomp<2, QuadraticCost<2>>;
  auto bad = [&](auto mutate) {
    auto pp = p;
    motif::StompParameters sp;
    mutate(pp, sp);
    return [=, &q] { S s(pp, q, sp); };
  };
  auto expect_names = [](auto f, const std::string& name) {
    try {
      f();
      ADD_FAILURE() << "no exception for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  using P = motif::Problem<2>;
  using SP = motif::StompParameters;
  expect_names(bad([](P& x, SP&) { x.start(0) = std::nan(""); }), "problem.start");
  expect_names(bad([](P& x, SP&) { x.goal(1) = std::numeric_limits<double>::infinity(); }), "problem.goal");
  expect_names(bad([](P& x, SP&) { x.waypoints = 2; }), "problem.waypoints");
  expect_names(bad([](P& x, SP&) { x.duration = 0; }), "problem.duration");
  expect_names(bad([](P&, SP& s) { s.rollouts = 0; }), "params.rollouts");
  expect_names(bad([](P&, SP& s) { s.sigma0 = 0; }), "params.sigma0");
  expect_names(bad([](P&, SP& s) { s.sigma0 = -1; }), "params.sigma0");
  expect_names(bad([](P&, SP& s) { s.h = 0; }), "params.h");
  expect_names(bad([](P&, SP& s) { s.h = std::nan(""); }), "params.h");
  expect_names(bad([](P&, SP& s) { s.adaptation_inertia = 1.5; }), "params.adaptation_inertia");
  expect_names(bad([](P&, SP& s) { s.reused_rollouts = -1; }), "params.reused_rollouts");

  S ok(p, q);
  motif::Trajectory<2> wrong(2, p.waypoints + 1);
  wrong.setZero();
  expect_names([&] { ok.reset(wrong, 0); }, "initial");
  motif::Trajectory<2> moved = p.straight_line();
  moved(0, 0) += 0.1;
  expect_names([&] { ok.reset(moved, 0); }, "initial");
  motif::Trajectory<2> nan_mid = p.straight_line();
  nan_mid(1, 5) = std::nan("");
  expect_names([&] { ok.reset(nan_mid, 0); }, "initial");

  motif::Problem<Eigen::Dynamic> pd = motif::test::line_problem<Eigen::Dynamic>(3, 20);
  pd.goal = Eigen::VectorXd::Ones(2);
  FlatCost flat;
  expect_names([&] { motif::Stomp<Eigen::Dynamic, FlatCost> s(pd, flat); }, "problem.goal");
}
