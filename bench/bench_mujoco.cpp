// The simulation behind motif_pi2_tasks: MuJoCo's step alone (the baseline) against a step
// of each task with its controller and cost, whole episodes, and one PI2 iteration of the
// door on one and two threads.
#include <benchmark/benchmark.h>

#include <motif/core/executor.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/policy/pi2.hpp>

#include "littledog_walk.hpp"
#include "pi2_door_task.hpp"
#include "pi2_pen_task.hpp"

namespace {

namespace ex = motif::examples;
const std::string models = MOTIF_MUJOCO_MODELS;

// mj_step of a model at rest (nothing applied): what the physics costs by itself.
void MuJoCoStep(benchmark::State& state, const char* file) {
  ex::sim::ModelPtr m = ex::sim::load_model(models + "/" + file);
  ex::sim::DataPtr d = ex::sim::make_data(m.get());
  for (auto _ : state) mj_step(m.get(), d.get());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(MuJoCoStep, door, "door.xml")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(MuJoCoStep, pen, "pen.xml")->Unit(benchmark::kMicrosecond);

// The controller alone (sensor read-out, impedance and force loop, xfrc_applied): what the
// examples add to each step.
void HandControl(benchmark::State& state) {
  ex::sim::ModelPtr m = ex::sim::load_model(models + "/pen.xml");
  ex::sim::DataPtr d = ex::sim::make_data(m.get());
  mj_forward(m.get(), d.get());
  const ex::sim::CompliantHand hand(m.get());
  const ex::sim::HandGains gains;
  ex::sim::ForceLoopState loop;
  const ex::sim::Vec3 target = hand.position(d.get()) + ex::sim::Vec3(0.0, 0.0, -0.01);
  ex::sim::Vec6 wrench = ex::sim::Vec6::Zero();
  wrench(2) = -2.0;
  for (auto _ : state) {
    hand.control(m.get(), d.get(), target, ex::sim::Quat::Identity(), wrench, hand.measured_wrench(d.get()), gains,
                 loop);
    benchmark::DoNotOptimize(d->xfrc_applied);
  }
}
BENCHMARK(HandControl);

Eigen::MatrixXd door_policy() {
  Eigen::MatrixXd theta = Eigen::MatrixXd::Zero(6, ex::DoorTask::steps);
  for (int i = 5; i < 45; ++i) theta(2, i) = -15.0, theta(3, i) = -20.0;
  for (int i = 30; i < 95; ++i) theta(0, i) = -10.0;
  return theta;
}

// A whole episode: items are simulation steps (5,000 for the door, 6,000 for the pen).
void DoorEpisode(benchmark::State& state) {
  const ex::DoorTask task(models + "/door.xml");
  const Eigen::MatrixXd theta = door_policy();
  Eigen::VectorXd costs(ex::DoorTask::steps + 1);
  motif::Xoshiro256 rng(1);
  for (auto _ : state) task.run(theta, rng, costs);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(ex::DoorTask::duration / 0.002));
}
BENCHMARK(DoorEpisode)->Unit(benchmark::kMillisecond);

void PenEpisode(benchmark::State& state) {
  const ex::PenTask task(models + "/pen.xml");
  Eigen::MatrixXd theta = Eigen::MatrixXd::Zero(1, ex::PenTask::steps);
  theta.leftCols(50).setConstant(-3.0);
  Eigen::VectorXd costs(ex::PenTask::steps + 1);
  motif::Xoshiro256 rng(1);
  for (auto _ : state) task.run(theta, rng, costs);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(ex::PenTask::duration / 0.002));
}
BENCHMARK(PenEpisode)->Unit(benchmark::kMillisecond);

// One PI2 iteration of the door: 10 new rollouts and 5 re-evaluated ones.
void DoorPi2Iteration(benchmark::State& state) {
  const ex::DoorTask task(models + "/door.xml");
  motif::Pi2Parameters p;
  p.rollouts = 10;
  p.reused_rollouts = 5;
  p.sigma0 = 6.0;
  const int n = ex::DoorTask::steps;
  motif::Pi2<ex::DoorTask> pi2(Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(n, n), task, p);
  pi2.reset(door_policy(), 1);
  motif::ThreadPool pool(static_cast<std::size_t>(state.range(0)));
  pi2.step(pool);  // fill the pool of reused rollouts
  for (auto _ : state) benchmark::DoNotOptimize(pi2.step(pool));
}
BENCHMARK(DoorPi2Iteration)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

// LittleDog (examples/littledog_sim.hpp) on a flat board: MuJoCo's step of the robot standing
// (the baseline), one simulated second of standing under the 400 Hz PD and the 100 Hz
// feed-forward, and the walk of tests/test_littledog_walk.cpp with its planning. The counter
// real_time is simulated seconds per wall second (issue 14 asks 20 for the simulation).
namespace littledog {
const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.0, 0.3));
motif::TerrainScene flat() {
  motif::TerrainScene s;
  motif::add_board(s, area);
  return s;
}
ex::sim::Joints12 stance() {
  const motif::LittleDog dog = motif::robots::littledog();
  ex::sim::Joints12 q;
  for (motif::Leg l : motif::robots::all_legs) q.segment<3>(3 * static_cast<int>(l)) = dog.stance(l);
  return q;
}
ex::sim::LittleDogSim standing() {
  ex::sim::LittleDogSim s(models + "/littledog.xml", flat(), area);
  s.reset(Eigen::Vector3d(0.4, 0, motif::LittleDog::nominal_height + 0.002), Eigen::Quaterniond::Identity(), stance());
  s.command(stance(), {true, true, true, true});
  s.run(0.5);
  return s;
}
}  // namespace littledog

void LittleDogMuJoCoStep(benchmark::State& state) {
  ex::sim::LittleDogSim s = littledog::standing();
  for (auto _ : state) mj_step(s.model(), const_cast<mjData*>(s.data()));
  state.counters["real_time"] = benchmark::Counter(static_cast<double>(state.iterations()) * s.model()->opt.timestep,
                                                   benchmark::Counter::kIsRate);
}
BENCHMARK(LittleDogMuJoCoStep)->Unit(benchmark::kMicrosecond);

void LittleDogStandOneSecond(benchmark::State& state) {
  ex::sim::LittleDogSim s = littledog::standing();
  for (auto _ : state) s.run(1.0);
  state.counters["real_time"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(LittleDogStandOneSecond)->Unit(benchmark::kMillisecond);

void LittleDogWalkFlat(benchmark::State& state) {
  const motif::TerrainScene scene = littledog::flat();
  const motif::HeightMap map = motif::rasterise(scene, littledog::area, 0.001);
  double simulated = 0.0;
  for (auto _ : state) {
    ex::sim::LittleDogSim s(models + "/littledog.xml", scene, littledog::area);
    motif::QuadrupedPlanner<motif::LinearFootholdScorer> planner(
        motif::robots::littledog(), motif::LinearFootholdScorer::hand_tuned(), ex::sim::walk_planner_parameters());
    const ex::sim::WalkResult r = ex::sim::walk(s, planner, map, littledog::area, {0.22, 0.0}, {0.7, 0.0});
    simulated += s.time();
    benchmark::DoNotOptimize(r.steps);
  }
  state.counters["real_time"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(LittleDogWalkFlat)->Unit(benchmark::kMillisecond);

}  // namespace
