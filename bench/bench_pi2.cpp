// One PI2 iteration (issue 5's size: K = 10 rollouts, 100 timesteps, 6 dimensions, 10 basis
// functions each) on a task that costs next to nothing, so that the algorithm is measured.
#include <benchmark/benchmark.h>

#include <cmath>
#include <motif/policy/pi2.hpp>

namespace {

using motif::Index;

struct CheapTask {
  Eigen::MatrixXd basis;  // N x B
  void run(const Eigen::MatrixXd& theta, motif::Xoshiro256&, Eigen::Ref<Eigen::VectorXd> c) const {
    const Eigen::MatrixXd out = basis * theta.transpose();  // N x D
    c.head(basis.rows()) = out.rowwise().squaredNorm();
    c(basis.rows()) = 0.0;
  }
};

void Pi2Iteration(benchmark::State& state) {
  const Index n = 100, b = 10, d = 6;
  Eigen::MatrixXd basis(n, b);
  for (Index t = 0; t < n; ++t)
    for (Index i = 0; i < b; ++i)
      basis(t, i) =
          std::exp(-0.5 * std::pow((static_cast<double>(t) / (n - 1) - static_cast<double>(i) / (b - 1)) / 0.1, 2));
  const CheapTask task{basis};
  motif::Pi2Parameters p;
  p.rollouts = 10;
  p.noise = motif::Pi2Noise::Shaped;
  motif::Pi2<CheapTask> pi2(basis, Eigen::MatrixXd::Identity(b, b), task, p);
  pi2.reset(Eigen::MatrixXd::Ones(d, b), 1);
  for (auto _ : state) benchmark::DoNotOptimize(pi2.step());
}

}  // namespace

BENCHMARK(Pi2Iteration)->Unit(benchmark::kMicrosecond);
