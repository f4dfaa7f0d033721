// Arm planning benchmarks (issue 4): the obstacle cost per rollout and its parts (forward
// kinematics with sphere centres column by column and for the whole trajectory at once,
// distance-field lookups), its analytic gradient against local finite differences, the
// torque cost, and whole shelf plans on 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <motif/costs/detail/local_gradient.hpp>

#include "wam_shelf_world.hpp"

namespace {

using motif::Index;
using Planner = motif::ArmPlanner<motif::SerialChain<7>, motif::SignedDistanceField>;

struct Shelf {
  motif::robots::BarrettWam wam = motif::robots::barrett_wam();
  shelf::World world = shelf::make_world();
  motif::CollisionScene scene = shelf::make_scene(world);
  motif::SignedDistanceField field = shelf::make_field(world, scene);
  Planner planner{wam.chain, wam.spheres, field,
                  motif::UprightViolation<motif::SerialChain<7>>(wam.chain, 7, wam.grasp), params()};
  std::vector<std::optional<shelf::Goal>> goals = shelf::find_goals(wam, planner, scene, world);
  shelf::Vec7 from = goals[3]->q, to = goals[11]->q;  // L1C0 -> L3C2, across the shelf
  motif::Trajectory<7> line = planner.problem(from, to).minimum_control();
  static motif::ArmPlanningParameters params() {
    motif::ArmPlanningParameters p = shelf::planning_parameters();
    p.extra_iterations = 0;  // time to the first valid plan
    return p;
  }
};

const Shelf& shelf_world() {
  static const Shelf s;
  return s;
}

void WAM_ObstacleCost(benchmark::State& state) {
  const Shelf& s = shelf_world();
  const auto& cost = s.planner.cost().term<0>();
  Eigen::VectorXd c(s.line.cols());
  auto ws = cost.make_workspace();
  for (auto _ : state) {
    cost.evaluate(s.line, 0.05, c, ws);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["ns_per_waypoint"] = benchmark::Counter(static_cast<double>(state.iterations() * s.line.cols()),
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The two parts of the obstacle cost on their own, for the breakdown.
void WAM_ObstacleCost_ForwardKinematicsOnly(benchmark::State& state) {
  const Shelf& s = shelf_world();
  motif::ChainData<7> data;
  Eigen::Matrix3Xd centers;
  for (auto _ : state)
    for (Index t = 0; t < s.line.cols(); ++t) {
      motif::forward_kinematics(s.wam.chain, s.line.col(t), data);
      motif::sphere_centers(s.wam.chain, data, s.wam.spheres, centers);
      benchmark::DoNotOptimize(centers.data());
    }
}

// The same sphere centres for the whole trajectory in one call: several columns per SIMD
// pass (robot/lane_kinematics.hpp), what the obstacle cost's value uses.
void WAM_ObstacleCost_TrajectorySphereCenters(benchmark::State& state) {
  const Shelf& s = shelf_world();
  Eigen::MatrixXd centers;
  for (auto _ : state) {
    motif::sphere_centers(s.wam.chain, s.wam.spheres, s.line, centers);
    benchmark::DoNotOptimize(centers.data());
  }
}

void WAM_ObstacleCost_FieldLookupsOnly(benchmark::State& state) {
  const Shelf& s = shelf_world();
  motif::ChainData<7> data;
  std::vector<Eigen::Matrix3Xd> centers(static_cast<std::size_t>(s.line.cols()));
  for (Index t = 0; t < s.line.cols(); ++t) {
    motif::forward_kinematics(s.wam.chain, s.line.col(t), data);
    motif::sphere_centers(s.wam.chain, data, s.wam.spheres, centers[static_cast<std::size_t>(t)]);
  }
  for (auto _ : state)
    for (const auto& c : centers)
      for (Index b = 0; b < c.cols(); ++b) benchmark::DoNotOptimize(s.field.distance(c.col(b)));
}

void WAM_ObstacleGradient(benchmark::State& state) {
  const Shelf& s = shelf_world();
  const auto& cost = s.planner.cost().term<0>();
  motif::Trajectory<7> g(7, s.line.cols());
  auto ws = cost.make_workspace();
  for (auto _ : state) benchmark::DoNotOptimize(cost.gradient(s.line, 0.05, g, ws));
}

// Baseline: central differences that re-evaluate only the columns an entry reaches.
void WAM_ObstacleGradient_FiniteDifference(benchmark::State& state) {
  const Shelf& s = shelf_world();
  const auto& cost = s.planner.cost().term<0>();
  motif::Trajectory<7> g(7, s.line.cols()), probe;
  Eigen::VectorXd c(5);
  auto ws = cost.make_workspace();
  for (auto _ : state) {
    benchmark::DoNotOptimize(motif::detail::local_gradient<7>(
        s.line, 1, 1e-6,
        [&](const motif::Trajectory<7>& y, Index t) {
          const Index lo = std::max<Index>(t - 2, 0), hi = std::min<Index>(t + 2, y.cols() - 1);
          const motif::Trajectory<7> window = y.middleCols(lo, hi - lo + 1);
          cost.evaluate(window, 0.05, c.head(window.cols()), ws);
          return c(t - lo);
        },
        probe, g));
  }
}

void WAM_TorqueCost(benchmark::State& state) {
  const Shelf& s = shelf_world();
  const motif::TorqueCost<motif::SerialChain<7>> torque(s.wam.chain);
  Eigen::VectorXd c(s.line.cols());
  auto ws = torque.make_workspace();
  for (auto _ : state) {
    torque.evaluate(s.line, 0.05, c, ws);
    benchmark::DoNotOptimize(c.data());
  }
}

// One unconstrained STOMP plan L1C0 -> L3C2 to the first valid trajectory (K = 5 + 5 kept).
void WAM_ShelfPlanStomp(benchmark::State& state) {
  const Shelf& s = shelf_world();
  motif::ThreadPool pool(static_cast<std::size_t>(state.range(0)));
  int iterations = 0;
  for (auto _ : state) {
    const motif::ArmPlan<7> plan = s.planner.plan_stomp(s.from, s.to, shelf::stomp_parameters(false), 7, pool);
    if (!plan.valid) state.SkipWithError("no valid plan");
    iterations = plan.iterations_to_valid;
  }
  state.counters["iterations"] = iterations;
}

void WAM_ShelfPlanChomp(benchmark::State& state) {
  const Shelf& s = shelf_world();
  motif::ChompParameters chomp;
  chomp.step_size = 0.1;
  int iterations = 0;
  for (auto _ : state) {
    const motif::ArmPlan<7> plan = s.planner.plan_chomp(s.from, s.to, chomp);
    if (!plan.valid) state.SkipWithError("no valid plan");
    iterations = plan.iterations_to_valid;
  }
  state.counters["iterations"] = iterations;
}

}  // namespace

BENCHMARK(WAM_ObstacleCost);
BENCHMARK(WAM_ObstacleCost_ForwardKinematicsOnly);
BENCHMARK(WAM_ObstacleCost_TrajectorySphereCenters);
BENCHMARK(WAM_ObstacleCost_FieldLookupsOnly);
BENCHMARK(WAM_ObstacleGradient);
BENCHMARK(WAM_ObstacleGradient_FiniteDifference);
BENCHMARK(WAM_TorqueCost);
BENCHMARK(WAM_ShelfPlanStomp)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(WAM_ShelfPlanChomp)->Unit(benchmark::kMillisecond);
