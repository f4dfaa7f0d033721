// OWL-QN on L1-regularised logistic regression (2,000 samples, 100 features, C = 1), against
// libLBFGS's OWL-QN on the same objective code and liblinear's L1R_LR (its own coordinate
// descent), when those libraries are installed. All solve to a relative accuracy of about 1e-10.
#include <benchmark/benchmark.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/optim/owlqn.hpp>
#include <vector>

#ifdef MOTIF_HAVE_LIBLBFGS
#include <lbfgs.h>
#endif
#ifdef MOTIF_HAVE_LIBLINEAR
#include <linear.h>
#endif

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
int lbfgs_evaluations = 0;

lbfgsfloatval_t evaluate(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g, int n, lbfgsfloatval_t) {
  ++lbfgs_evaluations;
  const auto& p = *static_cast<const LogisticLoss*>(instance);
  Eigen::VectorXd grad(n);
  const double v = p(Eigen::Map<const Eigen::VectorXd>(x, n), grad);
  Eigen::Map<Eigen::VectorXd>(g, n) = grad;
  return v;
}

void LibLbfgsL1Logistic(benchmark::State& state) {
  const LogisticLoss& p = problem();
  const int n = static_cast<int>(p.features.cols());
  lbfgs_parameter_t param;
  lbfgs_parameter_init(&param);
  param.orthantwise_c = 1.0;
  param.linesearch = LBFGS_LINESEARCH_BACKTRACKING;
  param.epsilon = 1e-10;
  param.delta = 1e-10;
  param.past = 3;
  lbfgsfloatval_t* x = lbfgs_malloc(n);
  double value = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    lbfgs_evaluations = 0;
    lbfgsfloatval_t fx = 0.0;
    lbfgs(n, x, &fx, evaluate, nullptr, const_cast<LogisticLoss*>(&p), &param);
    value = fx;  // libLBFGS reports F, the L1 term included
    benchmark::DoNotOptimize(fx);
  }
  lbfgs_free(x);
  state.counters["objective"] = value;
  state.counters["evaluations"] = lbfgs_evaluations;
}
BENCHMARK(LibLbfgsL1Logistic)->Unit(benchmark::kMillisecond);
#endif

#ifdef MOTIF_HAVE_LIBLINEAR
void quiet(const char*) {}

void LiblinearL1Logistic(benchmark::State& state) {
  set_print_string_function(quiet);
  const LogisticLoss& p = problem();
  const int samples = static_cast<int>(p.features.rows()), n = static_cast<int>(p.features.cols());
  std::vector<feature_node> nodes(static_cast<std::size_t>(samples * (n + 1)));
  std::vector<feature_node*> rows(static_cast<std::size_t>(samples));
  std::vector<double> labels(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    rows[static_cast<std::size_t>(i)] = &nodes[static_cast<std::size_t>(i * (n + 1))];
    for (int j = 0; j < n; ++j) nodes[static_cast<std::size_t>(i * (n + 1) + j)] = {j + 1, p.features(i, j)};
    nodes[static_cast<std::size_t>(i * (n + 1) + n)] = {-1, 0.0};
    labels[static_cast<std::size_t>(i)] = p.labels(i);
  }
  ::problem prob{};
  prob.l = samples;
  prob.n = n;
  prob.y = labels.data();
  prob.x = rows.data();
  prob.bias = -1;
  parameter param{};
  param.solver_type = L1R_LR;
  param.C = 1.0;
  param.eps = 1e-6;
  double value = 0.0;
  for (auto _ : state) {
    model* m = train(&prob, &param);
    const double sign = m->label[0] == 1 ? 1.0 : -1.0;
    Eigen::VectorXd w(n), g(n);
    for (int j = 0; j < n; ++j) w(j) = sign * m->w[j];
    free_and_destroy_model(&m);
    state.PauseTiming();
    value = p(w, g) + w.lpNorm<1>();
    state.ResumeTiming();
  }
  state.counters["objective"] = value;
}
BENCHMARK(LiblinearL1Logistic)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
