// A benchmark fixture for timing your own cost the way the optimisers call it: with a
// workspace kept across calls (if the cost declares one), on a trajectory of your choosing.
// Registers "<name>/evaluate" and, for a DifferentiableCost, "<name>/gradient"; counters give
// the time per column. Include it in a Google Benchmark program:
//
//   #include "cost_fixture.hpp"
//   static const bool registered = motif::bench::register_cost("MyCost", MyCost{...}, trajectory, dt);
#pragma once

#include <benchmark/benchmark.h>

#include <memory>
#include <motif/concepts/trajectory_cost.hpp>
#include <string>

namespace motif::bench {

template <int Dof, class Cost>
bool register_cost(const std::string& name, Cost cost, Trajectory<Dof> x, double dt) {
  static_assert(TrajectoryCost<Cost, Dof>, "motif::bench::register_cost: not a TrajectoryCost");
  auto shared = std::make_shared<const std::pair<Cost, Trajectory<Dof>>>(std::move(cost), std::move(x));
  const auto per_column = [](benchmark::State& state, Index columns) {
    state.counters["ns_per_column"] = benchmark::Counter(static_cast<double>(state.iterations() * columns),
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  };
  benchmark::RegisterBenchmark((name + "/evaluate").c_str(), [shared, dt, per_column](benchmark::State& state) {
    const auto& [c, traj] = *shared;
    auto ws = make_workspace_for(c);
    Eigen::VectorXd out(traj.cols());
    for (auto _ : state) {
      evaluate_cost<Dof>(c, traj, dt, out, ws);
      benchmark::DoNotOptimize(out.data());
    }
    per_column(state, traj.cols());
  });
  if constexpr (DifferentiableCost<Cost, Dof>) {
    benchmark::RegisterBenchmark((name + "/gradient").c_str(), [shared, dt, per_column](benchmark::State& state) {
      const auto& [c, traj] = *shared;
      auto ws = make_workspace_for(c);
      Trajectory<Dof> grad(traj.rows(), traj.cols());
      for (auto _ : state) benchmark::DoNotOptimize(cost_gradient<Dof>(c, traj, dt, grad, ws));
      per_column(state, traj.cols());
    });
  }
  return true;
}

}  // namespace motif::bench
