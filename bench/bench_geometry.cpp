// Signed distance field: the exact EDT of a 128^3 grid, and one interpolated
// distance-and-gradient query.
#include <benchmark/benchmark.h>

#include <motif/core/random.hpp>
#include <motif/geometry/distance_field.hpp>

namespace {

motif::VoxelGrid boxes_grid(int n) {
  // A few boxes and a floor, like a shelf scene.
  motif::VoxelGrid g(Eigen::Vector3d::Zero(), 0.02, Eigen::Vector3i(n, n, n));
  motif::Xoshiro256 gen(4);
  for (int b = 0; b < 12; ++b) {
    const int x0 = int(gen.uniform() * (n - 20)), y0 = int(gen.uniform() * (n - 20)),
              z0 = int(gen.uniform() * (n - 20));
    for (int k = z0; k < z0 + 3 + b; ++k)
      for (int j = y0; j < y0 + 15; ++j)
        for (int i = x0; i < x0 + 10; ++i) g.set_occupied(i, j, k);
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.set_occupied(i, j, 0);
  return g;
}

void SignedDistanceTransform(benchmark::State& state) {
  const auto g = boxes_grid(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    motif::SignedDistanceField sdf(g);
    benchmark::DoNotOptimize(sdf.at(1, 1, 1));
  }
}

void SignedDistanceQuery(benchmark::State& state) {
  const auto g = boxes_grid(128);
  const motif::SignedDistanceField sdf(g);
  motif::Xoshiro256 gen(5);
  std::vector<Eigen::Vector3d> points(1024);
  for (auto& p : points) p = Eigen::Vector3d(gen.uniform(), gen.uniform(), gen.uniform()) * 2.5;
  std::size_t n = 0;
  Eigen::Vector3d grad;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sdf.distance(points[n++ & 1023], &grad));
    benchmark::DoNotOptimize(grad.data());
  }
}

}  // namespace

BENCHMARK(SignedDistanceTransform)->ArgName("n")->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(SignedDistanceQuery);
