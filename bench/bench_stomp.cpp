// STOMP and CHOMP engine benchmarks. The cost is a cheap quadratic so that the engine itself
// is measured. A textbook dense implementation of the same iteration (dense Cholesky of R,
// std::normal_distribution on mt19937_64, dense M product) runs in the same binary as the
// baseline.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <motif/motif.hpp>
#include <random>
#include <vector>

#include "core_round_trip.hpp"
#include "cost_fixture.hpp"

namespace {

using motif::Index;

template <int Dof>
struct Quadratic {
  void evaluate(const motif::Trajectory<Dof>& x, double, Eigen::Ref<Eigen::VectorXd> c) const {
    for (Index t = 0; t < x.cols(); ++t) c(t) = x.col(t).squaredNorm();
  }
};

template <int Dof>
motif::Problem<Dof> bench_problem(Index dims, Index n) {
  motif::Problem<Dof> p;
  p.start = motif::JointVector<Dof>::Zero(dims);
  p.goal = motif::JointVector<Dof>::Ones(dims);
  p.waypoints = n;
  p.duration = 1.0;
  p.control_weight = 1e-3;
  return p;
}

template <int Dof>
void StompIterationImpl(benchmark::State& state, Index dims) {
  const Index n = state.range(1);
  const auto p = bench_problem<Dof>(dims, n);
  Quadratic<Dof> cost;
  motif::StompParameters sp;
  sp.rollouts = static_cast<int>(state.range(2));
  motif::Stomp<Dof, Quadratic<Dof>> stomp(p, cost, sp);
  stomp.reset(p.minimum_control(), 1);
  motif::SequentialExecutor seq;
  for (auto _ : state) {
    // Restart every 200 iterations so sigma stays in its working range.
    if (stomp.iteration() == 200) {
      state.PauseTiming();
      stomp.reset(p.minimum_control(), 1);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(stomp.step(seq));
  }
  state.counters["rollouts_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * sp.rollouts), benchmark::Counter::kIsRate);
}

void StompIteration(benchmark::State& state) {
  if (state.range(0) == 7)
    StompIterationImpl<7>(state, 7);
  else
    StompIterationImpl<2>(state, 2);
}
void StompIterationDynamic(benchmark::State& state) {
  StompIterationImpl<Eigen::Dynamic>(state, state.range(0));
}

void StompIterationThreads(benchmark::State& state) {
  const auto p = bench_problem<7>(7, state.range(1));
  Quadratic<7> cost;
  motif::StompParameters sp;
  sp.rollouts = static_cast<int>(state.range(2));
  motif::Stomp<7, Quadratic<7>> stomp(p, cost, sp);
  stomp.reset(p.minimum_control(), 1);
  motif::ThreadPool pool(static_cast<std::size_t>(state.range(3)));
  for (auto _ : state) {
    if (stomp.iteration() == 200) {
      state.PauseTiming();
      stomp.reset(p.minimum_control(), 1);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(stomp.step(pool));
  }
  motif::bench::record_round_trip(state);
}

// The textbook dense iteration: what a straightforward implementation does.
void StompIterationDenseBaseline(benchmark::State& state) {
  const Index dims = state.range(0), n = state.range(1);
  const int k_rollouts = static_cast<int>(state.range(2));
  const auto p = bench_problem<Eigen::Dynamic>(dims, n);
  const auto cc = p.control_cost();
  const Eigen::MatrixXd r = cc.dense();
  const Eigen::MatrixXd rinv = r.inverse();
  const Eigen::MatrixXd l_rinv = rinv.llt().matrixL();  // eps = sigma * chol(R^{-1}) z
  const Eigen::MatrixXd m = cc.dense_projector();
  std::mt19937_64 gen(1);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd theta = p.minimum_control();
  std::vector<Eigen::MatrixXd> eps(static_cast<std::size_t>(k_rollouts), Eigen::MatrixXd(dims, n));
  Eigen::MatrixXd costs(n, k_rollouts), prob(n, k_rollouts), z(dims, n), upd(dims, n);
  Eigen::MatrixXd x = theta;
  const double sigma = 0.1;
  for (auto _ : state) {
    for (int k = 0; k < k_rollouts; ++k) {
      for (Index i = 0; i < z.size(); ++i) z.data()[i] = normal(gen);
      eps[static_cast<std::size_t>(k)].noalias() = sigma * z * l_rinv.transpose();
      x.middleCols(1, n) = theta.middleCols(1, n) + eps[static_cast<std::size_t>(k)];
      for (Index t = 0; t < n; ++t) costs(t, k) = x.col(t + 1).squaredNorm();
    }
    for (Index t = 0; t < n; ++t) {
      const double lo = costs.row(t).minCoeff(), range = costs.row(t).maxCoeff() - lo;
      for (int k = 0; k < k_rollouts; ++k) prob(t, k) = std::exp(-10.0 * (costs(t, k) - lo) / range);
      prob.row(t) /= prob.row(t).sum();
    }
    upd.setZero();
    for (int k = 0; k < k_rollouts; ++k) upd += eps[static_cast<std::size_t>(k)] * prob.col(k).asDiagonal();
    theta.middleCols(1, n).noalias() += upd * m.transpose();
    benchmark::DoNotOptimize(theta.data());
  }
}

void ChompIteration(benchmark::State& state) {
  const Index n = state.range(1);
  const auto p = bench_problem<7>(7, n);
  struct Differentiable : Quadratic<7> {
    double gradient(const motif::Trajectory<7>& x, double, Eigen::Ref<motif::Trajectory<7>> g) const {
      g = 2.0 * x;
      return x.squaredNorm();
    }
  } cost;
  motif::ChompParameters cp;
  motif::Chomp<7, Differentiable> chomp(p, cost, cp);
  motif::SequentialExecutor seq;
  for (auto _ : state) benchmark::DoNotOptimize(chomp.step(seq));
}

// One full Fig 3.3 solve: MAZE, K = 50, 500 iterations, adaptive noise.
void StompMazeSolve(benchmark::State& state) {
  motif::Problem<2> p;
  p.start = Eigen::Vector2d(0.01, 0.01);
  p.goal = Eigen::Vector2d(0.99, 0.99);
  p.smoothness = motif::Smoothness{1, 0, 0};
  p.control_weight = 1e-4;
  const motif::PathCost2D cost(motif::CostMap2D::named("MAZE"));
  motif::StompParameters sp;
  sp.rollouts = 50;
  sp.max_iterations = 500;
  motif::Stomp<2, motif::PathCost2D> stomp(p, cost, sp);
  motif::ThreadPool pool(static_cast<std::size_t>(state.range(0)));
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(stomp.solve(p.straight_line(), seed++, pool).cost);
}

// 1,000 normals into a buffer, as the sampler uses them (a running sum would time the add
// chain instead: 1.8 ns a draw for any generator this fast). fill(out) draws them.
template <class Fill>
void time_normal_draws(benchmark::State& state, Fill&& fill) {
  std::vector<double> out(1000);
  for (auto _ : state) {
    fill(out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["draws_per_s"] =
      benchmark::Counter(1000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void NormalDraws(benchmark::State& state) {
  motif::Xoshiro256 gen(3);
  time_normal_draws(state, [&](std::vector<double>& out) {
    for (double& x : out) x = motif::standard_normal(gen);
  });
}

// Two normals from each 64-bit word (what sample_smooth_noise draws).
void NormalDrawsPaired(benchmark::State& state) {
  motif::Xoshiro256 gen(3);
  time_normal_draws(state,
                    [&](std::vector<double>& out) { motif::fill_standard_normals(gen, out.data(), out.size()); });
}

void NormalDrawsStd(benchmark::State& state) {
  std::mt19937_64 gen(3);
  std::normal_distribution<double> normal;
  time_normal_draws(state, [&](std::vector<double>& out) {
    for (double& x : out) x = normal(gen);
  });
}

// The 2,100 weights exp(-h (S - min) / range) of one K 20 iteration (N 100, h 10), from
// arguments spread over [-10, 0]: the lane table exp STOMP uses against libm's.
template <class Exp>
void time_weights(benchmark::State& state, Exp&& exp) {
  std::vector<double> x(2100), y(2100);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = -10.0 * static_cast<double>((i * 797) % 2100) / 2100.0;
  for (auto _ : state) {
    exp(x, y);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.counters["exp_per_s"] =
      benchmark::Counter(2100.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void WeightsTableExp(benchmark::State& state) {
  time_weights(state, [](const std::vector<double>& x, std::vector<double>& y) {
    y = x;
    motif::table_exp_in_place(y.data(), y.size());
  });
}
void WeightsLibmExp(benchmark::State& state) {
  time_weights(state, [](const std::vector<double>& x, std::vector<double>& y) {
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = std::exp(x[i]);
  });
}

// One sampling and one whitening solve of a 7 x 100 noise matrix (the STOMP iteration's
// 2 K solves), on a fixed-row and on a dynamic-row matrix. Both take the register-carried
// solves since 2026-12-24 (the general loop before: 1.8 us for the dynamic one against
// 0.58 us carried; docs/performance.md), with the same bits.
template <class Noise>
void BandedSolvesImpl(benchmark::State& state) {
  const auto p = bench_problem<7>(7, 100);
  const auto cc = p.control_cost();
  motif::Xoshiro256 gen(5);
  Noise eps(7, 100);
  for (Index i = 0; i < eps.size(); ++i) eps.data()[i] = motif::standard_normal(gen);
  const Noise start = eps;
  for (auto _ : state) {
    eps = start;
    cc.cholesky().solve_upper_in_place(eps);
    cc.cholesky().solve_lower_in_place(eps);
    benchmark::DoNotOptimize(eps.data());
  }
}
void BandedSolvesFixedRows(benchmark::State& state) {
  BandedSolvesImpl<Eigen::Matrix<double, 7, Eigen::Dynamic>>(state);
}
void BandedSolvesDynamicRows(benchmark::State& state) {
  BandedSolvesImpl<Eigen::MatrixXd>(state);
}

}  // namespace

#define MOTIF_STOMP_ARGS ArgNames({"dof", "N", "K"})->ArgsProduct({{2, 7}, {100}, {5, 20, 50}})
BENCHMARK(StompIteration)->MOTIF_STOMP_ARGS->Unit(benchmark::kMicrosecond);
BENCHMARK(StompIterationDynamic)->MOTIF_STOMP_ARGS->Unit(benchmark::kMicrosecond);
BENCHMARK(StompIterationDenseBaseline)->MOTIF_STOMP_ARGS->Unit(benchmark::kMicrosecond);
BENCHMARK(StompIterationThreads)
    ->ArgNames({"dof", "N", "K", "threads"})
    ->ArgsProduct({{7}, {100}, {20, 50}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(ChompIteration)->ArgNames({"dof", "N"})->Args({7, 100})->Unit(benchmark::kMicrosecond);
BENCHMARK(StompMazeSolve)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->UseRealTime();
BENCHMARK(BandedSolvesFixedRows)->Unit(benchmark::kMicrosecond);
BENCHMARK(BandedSolvesDynamicRows)->Unit(benchmark::kMicrosecond);
BENCHMARK(NormalDraws)->Unit(benchmark::kMicrosecond);
BENCHMARK(NormalDrawsPaired)->Unit(benchmark::kMicrosecond);
BENCHMARK(NormalDrawsStd)->Unit(benchmark::kMicrosecond);
BENCHMARK(WeightsTableExp)->Unit(benchmark::kMicrosecond);
BENCHMARK(WeightsLibmExp)->Unit(benchmark::kMicrosecond);
// The fixture a user times their own cost with (bench/cost_fixture.hpp), here on the seed's
// SADDLE map along a 102-column path.
const bool path_cost_registered = [] {
  motif::Trajectory<2> x(2, 102);
  for (Index t = 0; t < x.cols(); ++t) x.col(t) = Eigen::Vector2d::Constant(static_cast<double>(t) / 101.0);
  return motif::bench::register_cost<2>("UserCostFixture/PathCost2D",
                                        motif::PathCost2D(motif::CostMap2D::named("SADDLE")), x, 0.01);
}();

BENCHMARK_MAIN();
