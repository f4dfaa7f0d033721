// Chapter 5's hot paths: a foothold's 27 terrain features (three patches sampled from a 1 mm
// map, three quadric fits), its template features (a kept handful and all 946), the coarse
// pose finder per candidate, and the foothold ranking (one loss-and-gradient, one fit at the
// issue's size of about 10k pairs x 1,000 features).
#include <benchmark/benchmark.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/foothold_features.hpp>
#include <motif/locomotion/foothold_ranking.hpp>
#include <type_traits>

using motif::Index;

namespace {

// A rock module at 1 mm, the terrain the features see most.
const motif::HeightMap& rocks() {
  static const motif::HeightMap map = [] {
    motif::TerrainScene s;
    motif::Xoshiro256 rng(3);
    const Eigen::AlignedBox2d region(Eigen::Vector2d(0.0, -0.305), Eigen::Vector2d(0.61, 0.305));
    motif::add_rock_field(s, region, {}, rng);
    return motif::rasterise(s, region, 0.001);
  }();
  return map;
}

std::vector<Eigen::Vector2d> footholds(int n) {
  motif::Xoshiro256 rng(5);
  std::vector<Eigen::Vector2d> f;
  for (int i = 0; i < n; ++i) f.emplace_back(0.1 + 0.4 * rng.uniform(), -0.2 + 0.4 * rng.uniform());
  return f;
}

void TerrainFeatures27(benchmark::State& state) {
  const motif::FootholdScales scales;
  const auto f = footholds(256);
  motif::FootholdPatches p;
  Eigen::Matrix<double, 9, 1> t;
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector2d& x = f[i++ % f.size()];
    motif::sample_patches(scales, rocks(), x, 0.3, false, p);
    scales.small.terrain_features(p.small, t);
    benchmark::DoNotOptimize(t.data());
    scales.medium.terrain_features(p.medium, t);
    benchmark::DoNotOptimize(t.data());
    scales.large.terrain_features(p.large, t);
    benchmark::DoNotOptimize(t.data());
  }
}

// The baseline in the same run: each patch point through the checked, clamping
// HeightMap::height, and the quadric by a QR solve per patch.
void TerrainFeatures27_Baseline(benchmark::State& state) {
  const motif::FootholdScales scales;
  const auto f = footholds(256);
  std::size_t i = 0;
  auto features = [&](const auto& grid, const Eigen::Vector2d& x, double heading) {
    constexpr int P = std::remove_reference_t<decltype(grid)>::points;
    Eigen::Matrix<double, P, 1> t;
    Eigen::Matrix<double, P, 6> design;
    const double c = std::cos(heading), s = std::sin(heading), h0 = rocks().height(x);
    for (int k = 0; k < P; ++k) {
      const Eigen::Vector2d p = grid.local_points().col(k);
      t(k) = rocks().height(x + Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y())) - h0;
      design.row(k) << 1.0, p.x(), p.y(), p.x() * p.x(), p.x() * p.y(), p.y() * p.y();
    }
    const Eigen::Matrix<double, 6, 1> q = design.colPivHouseholderQr().solve(t);
    return q.sum() + (t - design * q).norm();
  };
  for (auto _ : state) {
    const Eigen::Vector2d& x = f[i++ % f.size()];
    benchmark::DoNotOptimize(features(scales.small, x, 0.3) + features(scales.medium, x, 0.3) +
                             features(scales.large, x, 0.3));
  }
}

// `count` templates per scale from random footholds' patches; the features of patches
// sampled beforehand (the sampling is TerrainFeatures27's).
void TemplateFeatures(benchmark::State& state) {
  const Index count = state.range(0);
  const motif::FootholdScales scales;
  const auto f = footholds(static_cast<int>(count) + 64);
  motif::FootholdPatches p;
  motif::TemplateSet<64>::Centres cs(count, 64);
  motif::TemplateSet<81>::Centres cm(count, 81);
  motif::TemplateSet<96>::Centres cl(count, 96);
  for (Index k = 0; k < count; ++k) {
    motif::sample_patches(scales, rocks(), f[static_cast<std::size_t>(k)], 0.0, false, p);
    cs.row(k) = p.small.transpose();
    cm.row(k) = p.medium.transpose();
    cl.row(k) = p.large.transpose();
  }
  motif::TemplateLibrary lib{{cs, 100.0}, {cm, 30.0}, {cl, 10.0}};
  std::vector<motif::FootholdPatches> patches(64);
  for (std::size_t i = 0; i < patches.size(); ++i)
    motif::sample_patches(scales, rocks(), f[static_cast<std::size_t>(count) + i], 0.0, false, patches[i]);
  Eigen::VectorXd out(count);
  std::size_t i = 0;
  for (auto _ : state) {
    const motif::FootholdPatches& q = patches[i++ % patches.size()];
    lib.small.features(q.small, out);
    benchmark::DoNotOptimize(out.data());
    lib.medium.features(q.medium, out);
    benchmark::DoNotOptimize(out.data());
    lib.large.features(q.large, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["templates"] = static_cast<double>(3 * count);
}

// The baseline in the same run: every template's distance by its own loop.
void TemplateFeatures_Baseline(benchmark::State& state) {
  const Index count = state.range(0);
  motif::Xoshiro256 rng(6);
  Eigen::MatrixXd c(count, 96);
  for (Index k = 0; k < c.size(); ++k) c.data()[k] = 0.01 * motif::standard_normal(rng);
  Eigen::VectorXd t(96), out(count);
  for (Index k = 0; k < 96; ++k) t(k) = 0.01 * motif::standard_normal(rng);
  for (auto _ : state) {
    for (int scale = 0; scale < 3; ++scale)  // three scales, as TemplateFeatures (all at 96 points: an upper bound)
      for (Index k = 0; k < count; ++k) {
        double d = 0.0;
        for (Index p = 0; p < 96; ++p) d += (t(p) - c(k, p)) * (t(p) - c(k, p));
        out(k) = std::exp(-10.0 * d);
      }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["templates"] = static_cast<double>(3 * count);
}

void PoseFinder(benchmark::State& state) {
  const motif::LittleDog dog = motif::robots::littledog();
  motif::FootSet feet;
  for (motif::Leg l : motif::robots::all_legs) {
    const Eigen::Vector3d p = dog.foot_position(l, dog.stance(l));
    const Eigen::Vector2d xy(0.3 + p.x(), p.y());
    feet[static_cast<std::size_t>(l)] = Eigen::Vector3d(xy.x(), xy.y(), rocks().height(xy));
  }
  const auto f = footholds(64);
  std::size_t i = 0;
  long evaluations = 0, calls = 0;
  for (auto _ : state) {
    motif::FootSet g = feet;
    const Eigen::Vector2d c = feet[0].head<2>() + 0.1 * (f[i++ % f.size()] - Eigen::Vector2d(0.3, 0.0));
    g[0] = Eigen::Vector3d(c.x(), c.y(), rocks().height(c));
    const motif::BodyPose pose = motif::find_pose(dog, rocks(), g, 0.0);
    benchmark::DoNotOptimize(pose.cost);
    evaluations += pose.evaluations;
    ++calls;
  }
  state.counters["evaluations"] = static_cast<double>(evaluations) / static_cast<double>(std::max(1L, calls));
}

// Demonstrations of the size: `demos` choices among 35 candidates (34 pairs each) with
// `features` features in [0, 1], chosen by a sparse reward plus noise.
std::vector<motif::FootholdDemonstration> ranking_problem(int demos, int features) {
  motif::Xoshiro256 rng(9);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(features);
  for (int j = 0; j < features; j += 25) w(j) = motif::standard_normal(rng);
  std::vector<motif::FootholdDemonstration> out(static_cast<std::size_t>(demos));
  for (auto& d : out) {
    d.candidates.resize(35, features);
    for (Index i = 0; i < d.candidates.size(); ++i) d.candidates.data()[i] = rng.uniform();
    Eigen::VectorXd r = d.candidates * w;
    for (Index i = 0; i < r.size(); ++i) r(i) += 0.5 * motif::standard_normal(rng);
    r.maxCoeff(&d.chosen);
  }
  return out;
}

// The same with template-like features: Gaussian kernels exp(-h |z - c_k|^2) of a latent
// 6-D patch z against `features` centres drawn like it (h: half of them above 1/2 on
// average), so that the columns are strongly correlated, as the experiment's templates are.
std::vector<motif::FootholdDemonstration> template_ranking_problem(int demos, int features) {
  motif::Xoshiro256 rng(10);
  constexpr int latent = 6;
  Eigen::MatrixXd centres(features, latent);
  for (Index i = 0; i < centres.size(); ++i) centres.data()[i] = motif::standard_normal(rng);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(features);
  for (int j = 0; j < features; j += 25) w(j) = 2.0 * motif::standard_normal(rng);
  const double h = std::log(2.0) / (2.0 * latent);  // the median squared distance is about 2 * latent
  std::vector<motif::FootholdDemonstration> out(static_cast<std::size_t>(demos));
  for (auto& d : out) {
    d.candidates.resize(35, features);
    for (Index i = 0; i < 35; ++i) {
      Eigen::Matrix<double, 1, latent> z;
      for (int k = 0; k < latent; ++k) z(k) = motif::standard_normal(rng);
      for (Index j = 0; j < features; ++j) d.candidates(i, j) = std::exp(-h * (centres.row(j) - z).squaredNorm());
    }
    Eigen::VectorXd r = d.candidates * w;
    for (Index i = 0; i < r.size(); ++i) r(i) += 0.5 * motif::standard_normal(rng);
    r.maxCoeff(&d.chosen);
  }
  return out;
}

void RankingLossGradient(benchmark::State& state) {
  const auto demos = ranking_problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(state.range(1), 0.01);
  Eigen::VectorXd g;
  for (auto _ : state) benchmark::DoNotOptimize(motif::ranking_loss(demos, w, &g));
  state.counters["pairs"] = static_cast<double>(state.range(0) * 34);
  state.SetBytesProcessed(static_cast<long>(state.iterations()) * state.range(0) * 35 * state.range(1) * 8);
}

// One fit at lambda 4 from zero, by the default solver (proximal Newton on a working set)
// or, as the baseline, the seed's OWL-QN to the tolerance the experiment used before (1e-7).
void fit_benchmark(benchmark::State& state, const std::vector<motif::FootholdDemonstration>& demos,
                   motif::RankingSolver::Method method) {
  motif::RankingSolver solver;
  solver.method = method;
  solver.owlqn.tolerance = 1e-7;
  motif::RankingFit fit;
  for (auto _ : state) {
    fit = motif::fit_ranking(demos, 4.0, solver);
    benchmark::DoNotOptimize(fit.weights.data());
  }
  state.counters["pairs"] = static_cast<double>(state.range(0) * 34);
  state.counters["iterations"] = fit.iterations;
  state.counters["J"] = fit.loss;
  state.counters["non_zero"] = static_cast<double>((fit.weights.array() != 0.0).count());
}

void RankingFit(benchmark::State& state) {
  fit_benchmark(state, ranking_problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))),
                motif::RankingSolver::Method::Newton);
}
void RankingFit_Owlqn(benchmark::State& state) {
  fit_benchmark(state, ranking_problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))),
                motif::RankingSolver::Method::Owlqn);
}
void RankingFitTemplates(benchmark::State& state) {
  fit_benchmark(state, template_ranking_problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))),
                motif::RankingSolver::Method::Newton);
}
void RankingFitTemplates_Owlqn(benchmark::State& state) {
  fit_benchmark(state, template_ranking_problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))),
                motif::RankingSolver::Method::Owlqn);
}

}  // namespace

BENCHMARK(TerrainFeatures27)->Unit(benchmark::kMicrosecond);
BENCHMARK(TerrainFeatures27_Baseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(TemplateFeatures)->ArgName("per_scale")->Arg(16)->Arg(316)->Unit(benchmark::kMicrosecond);
BENCHMARK(TemplateFeatures_Baseline)->ArgName("per_scale")->Arg(16)->Arg(316)->Unit(benchmark::kMicrosecond);
BENCHMARK(PoseFinder)->Unit(benchmark::kMicrosecond);
BENCHMARK(RankingLossGradient)->ArgNames({"demos", "F"})->Args({300, 1000})->Unit(benchmark::kMillisecond);
BENCHMARK(RankingFit)->ArgNames({"demos", "F"})->Args({300, 1000})->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(RankingFit_Owlqn)->ArgNames({"demos", "F"})->Args({300, 1000})->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(RankingFitTemplates)
    ->ArgNames({"demos", "F"})
    ->Args({480, 1000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(RankingFitTemplates_Owlqn)
    ->ArgNames({"demos", "F"})
    ->Args({480, 1000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
