// PI2 (seed sec 3.2.3, eqs 3.18-3.21): the update against a hand computation, the relation to
// STOMP on the tracking system of eq 3.22, convergence on a quadratic task, rollout reuse,
// determinism and bad input.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <motif/policy/pi2.hpp>
#include <motif/smoothing/control_cost.hpp>

using motif::Index;

namespace {

// q_t = (g_t' theta_0 - y_t)^2 for a one-dimensional policy; no terminal cost.
struct Tracking {
  Eigen::MatrixXd basis;
  Eigen::VectorXd target;
  mutable std::atomic<long> runs{0};
  void run(const Eigen::MatrixXd& theta, motif::Xoshiro256&, Eigen::Ref<Eigen::VectorXd> c) const {
    ++runs;
    const Eigen::VectorXd out = basis * theta.row(0).transpose();
    c.head(basis.rows()) = (out - target).array().square().matrix();
    c(basis.rows()) = 0.0;
  }
};

Eigen::MatrixXd gaussian_basis(Index n, Index b) {
  Eigen::MatrixXd g(n, b);
  for (Index t = 0; t < n; ++t) {
    for (Index i = 0; i < b; ++i) {
      const double c = static_cast<double>(i) / static_cast<double>(b - 1),
                   x = static_cast<double>(t) / static_cast<double>(n - 1);
      g(t, i) = std::exp(-0.5 * std::pow((x - c) / 0.15, 2));
    }
    g.row(t) /= g.row(t).sum();
  }
  return g;
}

}  // namespace

// Two timesteps, two parameters, two rollouts, one dimension: eqs 3.18-3.21 written out.
TEST(Pi2, UpdateMatchesHandComputation) {
  Eigen::MatrixXd basis(2, 2), r(2, 2), theta(1, 2);
  basis << 1.0, 0.5, 0.2, 1.0;
  r << 2.0, 0.3, 0.3, 1.0;
  theta << 0.4, -0.2;
  const std::vector<Eigen::MatrixXd> noise = {(Eigen::MatrixXd(1, 2) << 0.3, -0.1).finished(),
                                              (Eigen::MatrixXd(1, 2) << -0.2, 0.25).finished()};
  Eigen::MatrixXd costs(3, 2);
  costs << 1.0, 2.0, 0.5, 0.1, 0.3, 0.0;  // q_0, q_1, terminal per rollout
  motif::Pi2Parameters p;
  p.h = 10.0;
  const Eigen::MatrixXd ri = r.inverse();
  Eigen::MatrixXd update, prob;
  motif::pi2_update(basis, r, ri, theta, noise, costs, p, update, &prob);

  // By hand: M_t, J(k, t) with the terminal and future costs, P, and the time average.
  Eigen::Matrix2d m[2];
  for (int t = 0; t < 2; ++t) {
    const Eigen::Vector2d g = basis.row(t).transpose();
    m[t] = ri * g * g.transpose() / (g.transpose() * ri * g);
  }
  double j[2][2];
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d th = theta.row(0).transpose(), e = noise[static_cast<std::size_t>(k)].row(0).transpose();
    for (int t = 0; t < 2; ++t) {
      j[t][k] = costs(2, k);
      for (int s = t; s < 2; ++s) {
        const Eigen::Vector2d v = th + m[s] * e;
        j[t][k] += costs(s, k) + 0.5 * v.dot(r * v);
      }
    }
  }
  Eigen::Vector2d expect = Eigen::Vector2d::Zero();
  for (int t = 0; t < 2; ++t) {
    const double lo = std::min(j[t][0], j[t][1]), hi = std::max(j[t][0], j[t][1]);
    double pk[2], sum = 0.0;
    for (int k = 0; k < 2; ++k) sum += pk[k] = std::exp(-10.0 * (j[t][k] - lo) / (hi - lo));
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(prob(t, k), pk[k] / sum, 1e-12);
      expect += 0.5 * (pk[k] / sum) * m[t] * noise[static_cast<std::size_t>(k)].row(0).transpose();
    }
  }
  EXPECT_LT((update.row(0).transpose() - expect).norm(), 1e-12);
}

// Sec 3.2.3: with g_t = e_t (the tracking system of eq 3.22), per-timestep costs and no
// control term in the probabilities, the PI2 update is STOMP's: M (sum_k P_k (.) eps_k) with
// M = R^-1 diag(1 / (N R^-1_tt)), the projector of motif's ControlCost.
TEST(Pi2, EqualsStompOnTheTrackingSystem) {
  const Index n = 30;
  motif::ControlCost<1> control(Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(1.0), n, 0.05,
                                motif::Smoothness{0.0, 1.0, 0.0});
  const Eigen::MatrixXd r = control.dense(), ri = r.inverse();
  const Eigen::MatrixXd basis = Eigen::MatrixXd::Identity(n, n);
  motif::Xoshiro256 g(17);
  const Index k_count = 6;
  std::vector<Eigen::MatrixXd> noise;
  Eigen::MatrixXd costs(n + 1, k_count);
  for (Index k = 0; k < k_count; ++k) {
    Eigen::MatrixXd e(1, n);
    for (Index t = 0; t < n; ++t) e(0, t) = motif::standard_normal(g);
    noise.push_back(e);
    for (Index t = 0; t <= n; ++t) costs(t, k) = g.uniform();
  }
  motif::Pi2Parameters p;
  p.cost_to_go = motif::CostToGo::PerTimestep;
  p.control_weight = 0.0;
  const Eigen::MatrixXd theta = Eigen::MatrixXd::Zero(1, n);
  Eigen::MatrixXd update, prob;
  motif::pi2_update(basis, r, ri, theta, noise, costs, p, update, &prob);
  // STOMP: per-timestep probabilities of the per-timestep costs, then M.
  Eigen::MatrixXd weighted = Eigen::MatrixXd::Zero(1, n);
  for (Index t = 0; t < n; ++t) {
    const double lo = costs.row(t).minCoeff(), range = costs.row(t).maxCoeff() - lo;
    Eigen::VectorXd pk(k_count);
    for (Index k = 0; k < k_count; ++k) pk(k) = std::exp(-10.0 * (costs(t, k) - lo) / range);
    pk /= pk.sum();
    for (Index k = 0; k < k_count; ++k) weighted(0, t) += pk(k) * noise[static_cast<std::size_t>(k)](0, t);
  }
  const Eigen::MatrixXd stomp = (control.dense_projector() * weighted.transpose()).transpose();
  EXPECT_LT((update - stomp).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, stomp.cwiseAbs().maxCoeff()));
  // With cumulative costs (PI2 proper) the update differs.
  p.cost_to_go = motif::CostToGo::Cumulative;
  Eigen::MatrixXd cumulative;
  motif::pi2_update(basis, r, ri, theta, noise, costs, p, cumulative);
  EXPECT_GT((cumulative - stomp).cwiseAbs().maxCoeff(), 1e-3);
}

// A linear policy tracking a target: PI2 with adapted noise reaches the least-squares
// optimum of the summed cost (control term included), with cumulative (PI2 proper) and
// per-timestep (STOMP-like) cost-to-go.
TEST(Pi2, ConvergesToTheQuadraticOptimum) {
  const Index n = 50, b = 8;
  Tracking task{gaussian_basis(n, b), Eigen::VectorXd(n)};
  for (Index t = 0; t < n; ++t) task.target(t) = std::sin(3.0 * static_cast<double>(t) / static_cast<double>(n - 1));
  const Eigen::MatrixXd r = 1e-4 * Eigen::MatrixXd::Identity(b, b);
  // Optimum of sum_t (g_t' theta - y_t)^2 + (N / 2) theta' R theta.
  const Eigen::VectorXd best = (2.0 * task.basis.transpose() * task.basis + static_cast<double>(n) * r)
                                   .ldlt()
                                   .solve(2.0 * task.basis.transpose() * task.target);
  auto cost = [&](const Eigen::VectorXd& th) {
    return (task.basis * th - task.target).squaredNorm() + 0.5 * static_cast<double>(n) * th.dot(r * th);
  };
  const double optimum = cost(best), start = cost(Eigen::VectorXd::Zero(b));
  for (const auto mode : {motif::CostToGo::Cumulative, motif::CostToGo::PerTimestep}) {
    motif::Pi2Parameters p;
    p.rollouts = 10;
    p.sigma0 = 0.5;
    p.noise = motif::Pi2Noise::Shaped;
    p.adaptation_inertia = 0.1;
    p.cost_to_go = mode;
    motif::Pi2<Tracking> pi2(task.basis, r, task, p);
    pi2.reset(Eigen::MatrixXd::Zero(1, b), 3);
    for (int i = 0; i < 400; ++i) ASSERT_TRUE(pi2.step());
    const Eigen::VectorXd theta = pi2.theta().row(0).transpose();
    const double found = cost(theta);
    // Eq 3.26's fit shrinks the exploration as the policy settles.
    EXPECT_LT(pi2.sigma()(0, 0), 0.2 * p.sigma0);
    std::printf("quadratic (%s): start %.4f, PI2 %.6f, optimum %.6f\n",
                mode == motif::CostToGo::Cumulative ? "cumulative" : "per timestep", start, found, optimum);
    // Cumulative costs make early timesteps' probabilities depend on all later noise, so PI2
    // proper converges more slowly on this per-timestep task than the STOMP-like form.
    const bool cumulative = mode == motif::CostToGo::Cumulative;
    EXPECT_LT(found - optimum, (cumulative ? 3e-3 : 3e-4) * (start - optimum));
    // The policy's output, not its ill-conditioned parameters, is what the cost pins down.
    EXPECT_LT((task.basis * (theta - best)).norm(), (cumulative ? 0.1 : 0.03) * (task.basis * best).norm());
  }
}

// Reuse keeps at most the configured number of rollouts and re-runs them every iteration
// (or not, when asked); a fixed seed gives the same policy on one or two threads.
TEST(Pi2, ReuseAndDeterminism) {
  const Index n = 20, b = 5;
  Tracking task{gaussian_basis(n, b), Eigen::VectorXd::Ones(n)};
  motif::Pi2Parameters p;
  p.rollouts = 4;
  p.reused_rollouts = 3;
  motif::Pi2<Tracking> pi2(task.basis, Eigen::MatrixXd::Identity(b, b), task, p);
  pi2.reset(Eigen::MatrixXd::Zero(1, b), 9);
  for (int i = 0; i < 10; ++i) {
    pi2.step();
    EXPECT_LE(pi2.kept(), 3u);
  }
  EXPECT_EQ(task.runs.load(), 4 * 10 + 3 * 9);  // the kept ones run again from iteration 2
  EXPECT_EQ(pi2.evaluations(), 4 * 10 + 3 * 9);
  const Eigen::MatrixXd once = pi2.theta();

  motif::Pi2<Tracking> again(task.basis, Eigen::MatrixXd::Identity(b, b), task, p);
  again.reset(Eigen::MatrixXd::Zero(1, b), 9);
  motif::ThreadPool pool(2);
  for (int i = 0; i < 10; ++i) again.step(pool);
  EXPECT_EQ(again.theta(), once);

  p.reevaluate_reused = false;
  task.runs = 0;
  motif::Pi2<Tracking> no_rerun(task.basis, Eigen::MatrixXd::Identity(b, b), task, p);
  no_rerun.reset(Eigen::MatrixXd::Zero(1, b), 9);
  for (int i = 0; i < 10; ++i) no_rerun.step();
  EXPECT_EQ(task.runs.load(), 4 * 10);
}

TEST(Pi2, BadInput) {
  Tracking task{gaussian_basis(10, 3), Eigen::VectorXd::Zero(10)};
  Eigen::MatrixXd not_spd = Eigen::MatrixXd::Identity(3, 3);
  not_spd(2, 2) = -1.0;
  EXPECT_THROW(motif::Pi2<Tracking>(task.basis, not_spd, task), std::invalid_argument);
  EXPECT_THROW(motif::Pi2<Tracking>(task.basis, Eigen::MatrixXd::Identity(2, 2), task), std::invalid_argument);
  Eigen::MatrixXd zero_row = task.basis;
  zero_row.row(4).setZero();
  EXPECT_THROW(motif::Pi2<Tracking>(zero_row, Eigen::MatrixXd::Identity(3, 3), task), std::invalid_argument);
  motif::Pi2Parameters p;
  p.sigma0 = 0.0;
  EXPECT_THROW(motif::Pi2<Tracking>(task.basis, Eigen::MatrixXd::Identity(3, 3), task, p), std::invalid_argument);
  motif::Pi2<Tracking> pi2(task.basis, Eigen::MatrixXd::Identity(3, 3), task);
  EXPECT_THROW(pi2.reset(Eigen::MatrixXd::Zero(1, 4), 1), std::invalid_argument);
  EXPECT_THROW(pi2.reset(Eigen::MatrixXd::Constant(1, 3, std::nan("")), 1), std::invalid_argument);
}

// Shaped noise adaptation (eq 3.26, as STOMP's) with a non-trivial R. The task only cares
// about the profile's mean (like a force that only has to be large enough on average), so
// the winning rollouts differ from the losers in their slow components. Eq 3.26 weighs the
// noise by R^-1, i.e. by exactly those components, and shrinks sigma as the policy settles; a
// fit of eps' R eps / B (a chi-square of B degrees of freedom for every rollout, whichever
// wins) stays near sigma0.
struct MeanTarget {
  Index n;
  void run(const Eigen::MatrixXd& theta, motif::Xoshiro256&, Eigen::Ref<Eigen::VectorXd> c) const {
    const double e = theta.row(0).mean() - 1.0;
    c.head(n).setConstant(e * e);
    c(n) = 0.0;
  }
};

TEST(Pi2, ShapedNoiseShrinksWithAnAccelerationControlCost) {
  const Index n = 30;
  motif::ControlCost<1> control(Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(0.0), n, 1.0,
                                motif::Smoothness{});
  const Eigen::MatrixXd r = control.dense();
  const MeanTarget task{n};
  motif::Pi2Parameters p;
  p.rollouts = 10;
  p.sigma0 = 0.02;  // R^-1 of this acceleration cost has diagonal entries of order 10^3
  p.noise = motif::Pi2Noise::Shaped;
  p.control_weight = 0.0;
  motif::Pi2<MeanTarget> pi2(Eigen::MatrixXd::Identity(n, n), r, task, p);
  pi2.reset(Eigen::MatrixXd::Zero(1, n), 5);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(pi2.step());
  std::printf("mean target: sigma %.5f of %.5f, mean %.4f\n", pi2.sigma()(0, 0), p.sigma0, pi2.theta().mean());
  EXPECT_LT(pi2.sigma()(0, 0), 0.3 * p.sigma0);
  EXPECT_NEAR(pi2.theta().mean(), 1.0, 0.05);
}
