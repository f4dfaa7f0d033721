// OWL-QN on L1-regularised logistic regression (2,000 samples, 100 features, C = 1), against
// libLBFGS's OWL-QN on the same objective code and liblinear's L1R_LR (its own coordinate
// descent), when those libraries are installed. All solve to a relative accuracy of about 1e-10.
#include <benchmark/benchmark.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/optim/owlqn.hpp>

#include "reference_l1.hpp"

namespace {

using motif::Index;

struct LogisticLoss {
  Eigen::MatrixXd features;
  Eigen::VectorXd labels;
  mutable Eigen::VectorXd margin, coef;
  double operator()(const Eigen::VectorXd& w, Eigen::VectorXd& g) const {
    margin.noalias() = features * w;
    margin.array() *= labels.array();
    coef.resize(margin.size());
    double v = 0.0;
    for (Index i = 0; i < margin.size(); ++i) {
      const double z = margin(i), e = std::exp(-std::abs(z));
      v += (z > 0 ? 0.0 : -z) + std::log1p(e);
      coef(i) = -labels(i) * (z > 0 ? e / (1.0 + e) : 1.0 / (1.0 + e));
    }
    g.noalias() = features.transpose() * coef;
    return v;
  }
};

const LogisticLoss& problem() {
  static const LogisticLoss p = [] {
    const Index samples = 2000, dims = 100;
    motif::Xoshiro256 rng(3);
    LogisticLoss q;
    q.features.resize(samples, dims);
    for (Index i = 0; i < samples; ++i)
      for (Index j = 0; j < dims; ++j) q.features(i, j) = motif::standard_normal(rng);
    Eigen::VectorXd truth = Eigen::VectorXd::Zero(dims);
    for (Index j = 0; j < dims; j += 4) truth(j) = motif::standard_normal(rng);
    q.labels.resize(samples);
    for (Index i = 0; i < samples; ++i)
      q.labels(i) = q.features.row(i).dot(truth) + motif::standard_normal(rng) > 0 ? 1.0 : -1.0;
    return q;
  }();
  return p;
}

void OwlqnL1Logistic(benchmark::State& state) {
  const LogisticLoss& p = problem();
  motif::OwlqnParameters params;
  params.tolerance = 1e-10;
  int evaluations = 0;
  double value = 0.0;
  for (auto _ : state) {
    const auto r = motif::minimize_l1(p, Eigen::VectorXd::Zero(p.features.cols()), 1.0, params);
    evaluations = r.evaluations;
    value = r.value;
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["evaluations"] = evaluations;
  state.counters["objective"] = value;
}
BENCHMARK(OwlqnL1Logistic)->Unit(benchmark::kMillisecond);

#ifdef MOTIF_HAVE_LIBLBFGS
void LibLbfgsL1Logistic(benchmark::State& state) {
  const LogisticLoss& p = problem();
  const int n = static_cast<int>(p.features.cols());
  int evaluations = 0;
  Eigen::VectorXd w;
  for (auto _ : state) {
    w = motif::reference::liblbfgs_owlqn(p, n, 1.0, 0, 1e-10, &evaluations);
    benchmark::DoNotOptimize(w.data());
  }
  Eigen::VectorXd g(n);
  state.counters["objective"] = p(w, g) + w.lpNorm<1>();
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(LibLbfgsL1Logistic)->Unit(benchmark::kMillisecond);
#endif

#ifdef MOTIF_HAVE_LIBLINEAR
void LiblinearL1Logistic(benchmark::State& state) {
  const LogisticLoss& p = problem();
  const motif::reference::LiblinearL1Logistic solver(p.features, p.labels);
  Eigen::VectorXd w;
  for (auto _ : state) {
    w = solver.solve(1.0, 1e-6);
    benchmark::DoNotOptimize(w.data());
  }
  Eigen::VectorXd g(w.size());
  state.counters["objective"] = p(w, g) + w.lpNorm<1>();
}
BENCHMARK(LiblinearL1Logistic)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
