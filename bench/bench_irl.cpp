// Inverse RL (chapter 4): the loss and fit of eq 4.6 on synthetic features of the size
// (F 36, D 6 demonstrations, K 100 samples), CIOC's Laplace likelihood at the trajectory
// domain's size, and the IK domain of Fig 4.3(a): its 94 features with Jacobian, one
// projected sample, one fit and one cross-validation at K = 100.
#include <benchmark/benchmark.h>

#include <motif/core/executor.hpp>
#include <motif/irl/cioc.hpp>

#include "irl_ik_setup.hpp"

namespace {

using motif::Index;

// D examples of F features: K samples ~ N(0, 1) each, the demonstration the cheapest sample
// under a hidden sparse w (so the problem has a finite, sparse optimum).
std::vector<motif::IrlExample> synthetic(Index F, int D, Index K) {
  motif::Xoshiro256 rng(11);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(F);
  for (Index j = 0; j < F; j += 3) w(j) = 1.0;
  std::vector<motif::IrlExample> ex;
  for (int d = 0; d < D; ++d) {
    Eigen::MatrixXd s(K, F);
    for (Index i = 0; i < K; ++i)
      for (Index j = 0; j < F; ++j) s(i, j) = motif::standard_normal(rng);
    Index best;
    (s * w).minCoeff(&best);
    ex.push_back({s.row(best).transpose(), s});
  }
  return ex;
}

void IrlLossGradient(benchmark::State& state) {
  const auto ex = synthetic(state.range(0), static_cast<int>(state.range(1)), state.range(2));
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(state.range(0), 0.1);
  Eigen::VectorXd g(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(motif::irl_loss(ex, w, &g));
}

void FitIrl(benchmark::State& state) {
  const auto ex = synthetic(state.range(0), static_cast<int>(state.range(1)), state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(motif::fit_irl(ex, 0.1).weights.data());
}

void CrossValidateIrl(benchmark::State& state) {
  const auto ex = synthetic(state.range(0), static_cast<int>(state.range(1)), state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(motif::cross_validate_irl(ex, 6).lambda);
}

// CIOC's likelihood and gradient at the trajectory domain's size: D demonstrations of 700
// free coordinates, half-bandwidth 20 (7 joints, window 1), F 36 features with random banded
// positive semi-definite Hessians (diagonally dominant) and gradients.
void CiocLossGradient(benchmark::State& state) {
  const Index F = state.range(0), D = state.range(1), n = state.range(2), p = 20;
  motif::Xoshiro256 rng(12);
  std::vector<motif::CiocExample> ex(static_cast<std::size_t>(D));
  for (auto& e : ex) {
    e.bandwidth = p;
    e.gradients.resize(n, F);
    e.hessians.setZero((p + 1) * n, F);
    for (Index i = 0; i < e.gradients.size(); ++i) e.gradients.data()[i] = motif::standard_normal(rng);
    for (Index k = 0; k < F; ++k)
      for (Index i = 0; i < n; ++i) {
        e.hessians((p + 1) * i, k) = 2.0 * p;
        for (Index r = 1; r <= std::min(p, i); ++r) e.hessians((p + 1) * i + r, k) = rng.uniform() - 0.5;
      }
  }
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(F, 0.1);
  Eigen::VectorXd g(F);
  for (auto _ : state) benchmark::DoNotOptimize(motif::cioc_loss(ex, w, 1e-6, &g));
  state.counters["hessian_bytes"] = static_cast<double>(D * (p + 1) * n * F * 8);
}

struct IkDomain {
  motif::robots::BarrettWam wam = motif::robots::barrett_wam();
  std::vector<std::string> unreachable;
  std::vector<irl_ik::Instance> instances = irl_ik::make_instances(wam, unreachable);
  irl_ik::Features features = irl_ik::make_features(wam, irl_ik::gaussian_centres(wam, instances));
  Eigen::VectorXd w_star = irl_ik::true_weights(features.feature_count());
  std::vector<irl_ik::Vec7> demos;
  std::vector<motif::IrlExample> examples;  // K = 100
  IkDomain() {
    motif::Xoshiro256 rng(1);
    int failures = 0;
    const Index F = features.feature_count();
    Eigen::VectorXd phi(F);
    for (const auto& in : instances) {
      demos.push_back(irl_ik::solve(features, w_star, in).q);
      const auto qs = irl_ik::samples(wam, in, demos.back(), 100, rng, failures);
      Eigen::MatrixXd m(static_cast<Index>(qs.size()), F);
      for (std::size_t s = 0; s < qs.size(); ++s) {
        features.features(qs[s], phi);
        m.row(static_cast<Index>(s)) = phi.transpose();
      }
      features.features(demos.back(), phi);
      examples.push_back({phi, m});
    }
  }
};
const IkDomain& ik_domain() {
  static const IkDomain d;
  return d;
}

void IrlIk_FeaturesWithJacobian(benchmark::State& state) {
  const IkDomain& d = ik_domain();
  const Index F = d.features.feature_count();
  Eigen::VectorXd phi(F);
  Eigen::MatrixXd jac(F, 7);
  for (auto _ : state) {
    d.features.features(d.demos[5], phi, jac);
    benchmark::DoNotOptimize(jac.data());
  }
  state.counters["features"] = static_cast<double>(F);
}

void IrlIk_ProjectedSample(benchmark::State& state) {
  const IkDomain& d = ik_domain();
  motif::Xoshiro256 rng(3);
  int failures = 0;
  for (auto _ : state) benchmark::DoNotOptimize(irl_ik::samples(d.wam, d.instances[5], d.demos[5], 1, rng, failures));
  state.counters["failures_per_sample"] =
      benchmark::Counter(static_cast<double>(failures) / static_cast<double>(state.iterations()));
}

void IrlIk_Fit(benchmark::State& state) {
  const IkDomain& d = ik_domain();
  for (auto _ : state) benchmark::DoNotOptimize(motif::fit_irl(d.examples, 0.125).weights.data());
  state.counters["demonstrations"] = static_cast<double>(d.examples.size());
  const motif::IrlFit fit = motif::fit_irl(d.examples, 0.125);
  state.counters["iterations"] = fit.iterations;
  state.counters["non_zero"] = static_cast<double>((fit.weights.array() != 0.0).count());
}

// The same fit with the examples' terms on a pool of T threads (bit-identical results).
void IrlIk_FitThreads(benchmark::State& state) {
  const IkDomain& d = ik_domain();
  motif::ThreadPool pool(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(motif::fit_irl(d.examples, 0.125, {}, Eigen::VectorXd(), pool).weights.data());
}

void IrlIk_CrossValidation(benchmark::State& state) {
  const IkDomain& d = ik_domain();
  for (auto _ : state) benchmark::DoNotOptimize(motif::cross_validate_irl(d.examples, 5).lambda);
}

}  // namespace

BENCHMARK(IrlLossGradient)->ArgNames({"F", "D", "K"})->Args({36, 6, 100});
BENCHMARK(FitIrl)->ArgNames({"F", "D", "K"})->Args({36, 6, 100})->Unit(benchmark::kMillisecond);
BENCHMARK(CrossValidateIrl)->ArgNames({"F", "D", "K"})->Args({36, 6, 100})->Unit(benchmark::kMillisecond);
BENCHMARK(CiocLossGradient)->ArgNames({"F", "D", "n"})->Args({36, 6, 700})->Unit(benchmark::kMillisecond);
BENCHMARK(IrlIk_FeaturesWithJacobian);
BENCHMARK(IrlIk_ProjectedSample)->Unit(benchmark::kMicrosecond);
BENCHMARK(IrlIk_Fit)->Unit(benchmark::kMillisecond);
BENCHMARK(IrlIk_FitThreads)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(IrlIk_CrossValidation)->Unit(benchmark::kMillisecond)->Iterations(3);
