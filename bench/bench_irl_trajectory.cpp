// The trajectory domain of Fig 4.3(b): the 36 features of one 102-column rollout (the cost of
// every STOMP rollout and every IRL sample), and the same without the two optional rows (the
// FCL collision flag and the IK posture cost), which shows where the time goes.
#include <benchmark/benchmark.h>

#include "irl_trajectory_setup.hpp"

namespace {

const irl_traj::Domain& domain() {
  static const std::unique_ptr<irl_traj::Domain> d = irl_traj::make_domain();
  return *d;
}

template <class Features>
void run_features(benchmark::State& state, const Features& f) {
  const irl_traj::Domain& d = domain();
  const motif::Problem<7> p = d.problem(d.problems[1]);
  motif::Xoshiro256 rng(5);
  const motif::Trajectory<7> x = irl_traj::samples(d, 1, p.minimum_control(), 1, rng)[0];
  auto ws = f.make_workspace();
  Eigen::MatrixXd phi(f.feature_count(), x.cols());
  for (auto _ : state) {
    f.features(x, p.dt(), phi, ws);
    benchmark::DoNotOptimize(phi.data());
  }
  state.counters["features"] = static_cast<double>(f.feature_count());
  state.counters["columns"] = static_cast<double>(x.cols());
}

void IrlTrajectory_Features(benchmark::State& state) {
  run_features(state, domain().features);
}

void IrlTrajectory_FeaturesWithoutFlagAndPosture(benchmark::State& state) {
  const irl_traj::Domain& d = domain();
  const motif::ArmTrajectoryFeatures<irl_traj::Chain, motif::SignedDistanceField> plain(
      d.wam.chain, d.wam.spheres, d.field, d.features.parameters());
  run_features(state, plain);
}

void IrlTrajectory_FeaturesWithFlagOnly(benchmark::State& state) {
  const irl_traj::Domain& d = domain();
  const motif::ArmTrajectoryFeatures<irl_traj::Chain, motif::SignedDistanceField, motif::NoPostureCost,
                                     irl_traj::Collision>
      flag(d.wam.chain, d.wam.spheres, d.field, d.features.parameters(), {}, d.features.collision());
  run_features(state, flag);
}

}  // namespace

BENCHMARK(IrlTrajectory_Features)->Unit(benchmark::kMicrosecond);
BENCHMARK(IrlTrajectory_FeaturesWithoutFlagAndPosture)->Unit(benchmark::kMicrosecond);
BENCHMARK(IrlTrajectory_FeaturesWithFlagOnly)->Unit(benchmark::kMicrosecond);
