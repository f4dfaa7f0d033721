// Signed distance field: the exact EDT of a 128^3 grid (on one and two threads, next to the
// previous implementation as the baseline), and one interpolated distance-and-gradient query.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <motif/core/executor.hpp>
#include <motif/core/random.hpp>
#include <motif/geometry/distance_field.hpp>
#include <vector>

#include "core_round_trip.hpp"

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

// The baseline: the implementation before issue 15 (the envelope on every pass, x rows too,
// both fields one after the other, single-threaded), kept here to be measured in the same run.
void baseline_pass(std::vector<double>& f, const Eigen::Vector3i& size) {
  const int nmax = size.maxCoeff();
  std::vector<int> v(static_cast<std::size_t>(nmax));
  std::vector<double> z(static_cast<std::size_t>(nmax) + 1), g(static_cast<std::size_t>(nmax));
  const std::ptrdiff_t sy = size.x(), sz = std::ptrdiff_t(size.x()) * size.y();
  const auto line = [&](double* first, int n, std::ptrdiff_t stride) {
    for (int q = 0; q < n; ++q) g[static_cast<std::size_t>(q)] = first[q * stride];
    motif::detail::squared_distance_1d(g.data(), first, n, stride, v.data(), z.data());
  };
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j) line(f.data() + j * sy + k * sz, size.x(), 1);
  for (int k = 0; k < size.z(); ++k)
    for (int i = 0; i < size.x(); ++i) line(f.data() + i + k * sz, size.y(), sy);
  for (int j = 0; j < size.y(); ++j)
    for (int i = 0; i < size.x(); ++i) line(f.data() + i + j * sy, size.z(), sz);
}

std::vector<double> baseline_field(const motif::VoxelGrid& grid) {
  const std::size_t n = grid.cells().size();
  std::vector<double> to_occupied(n), to_free(n), distance(n);
  for (std::size_t c = 0; c < n; ++c) {
    to_occupied[c] = grid.cells()[c] ? 0.0 : 1e30;
    to_free[c] = grid.cells()[c] ? 1e30 : 0.0;
  }
  baseline_pass(to_occupied, grid.size());
  baseline_pass(to_free, grid.size());
  const double r = grid.resolution();
  for (std::size_t c = 0; c < n; ++c)
    distance[c] = std::clamp(
        grid.cells()[c] ? 0.5 * r - r * std::sqrt(to_free[c]) : r * std::sqrt(to_occupied[c]) - 0.5 * r, -1e6, 1e6);
  return distance;
}

void SignedDistanceTransformBaseline(benchmark::State& state) {
  const auto g = boxes_grid(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto d = baseline_field(g);
    benchmark::DoNotOptimize(d.data());
  }
}

void SignedDistanceTransform(benchmark::State& state) {
  const auto g = boxes_grid(static_cast<int>(state.range(0)));
  motif::ThreadPool pool(static_cast<std::size_t>(state.range(1)));
  // Same field as the baseline, bit for bit (checked once here, and in the tests).
  const motif::SignedDistanceField check(g, pool);
  const auto expected = baseline_field(g);
  const int n = static_cast<int>(state.range(0));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (check.at(i, j, k) != expected[static_cast<std::size_t>(i + n * (j + n * k))]) {
          state.SkipWithError("field differs from the baseline");
          return;
        }
  for (auto _ : state) {
    motif::SignedDistanceField sdf(g, pool);
    benchmark::DoNotOptimize(sdf.at(1, 1, 1));
  }
  motif::bench::record_round_trip(state);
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

BENCHMARK(SignedDistanceTransformBaseline)
    ->ArgName("n")
    ->Arg(64)
    ->Arg(128)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(SignedDistanceTransform)
    ->ArgNames({"n", "threads"})
    ->Args({64, 1})
    ->Args({128, 1})
    ->Args({128, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(SignedDistanceQuery);
