// LittleDog walking in MuJoCo under the planner, replanning every footstep from the measured
// state (examples/littledog_walk.hpp): on a flat course it reaches the goal line without a
// fall, its feet land near the planned footholds, its stances slip little, it keeps most of
// the planned speed (issue 14 asks for 10%; not yet met on the long flat course, see
// docs/robots.md), and the same run twice is bit-identical.
#include <gtest/gtest.h>

#include <motif/geometry/terrain.hpp>
#include <numeric>
#include <string>

#include "littledog_walk.hpp"

namespace {

namespace sim = motif::examples::sim;

const std::string model_file = std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml";
const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.0, 0.3));

sim::WalkResult flat_walk() {
  motif::TerrainScene scene;
  motif::add_board(scene, area);
  const motif::HeightMap map = motif::rasterise(scene, area, 0.001);
  sim::LittleDogSim s(model_file, scene, area);
  motif::QuadrupedPlanner<motif::LinearFootholdScorer> planner(
      motif::robots::littledog(), motif::LinearFootholdScorer::hand_tuned(), sim::walk_planner_parameters());
  return sim::walk(s, planner, map, area, {0.22, 0.0}, {0.7, 0.0});
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

TEST(LittleDogWalk, CrossesAFlatCourseReplanningEveryStepFromTheMeasuredState) {
  const sim::WalkResult r = flat_walk();
  ASSERT_EQ(r.outcome, "goal");
  EXPECT_GE(r.distance, 0.45);
  EXPECT_GE(r.steps, 10);
  // Feet land near their footholds: 2-4 mm typically (the joint loop's lag, the contact's
  // give), none beyond 1.5 cm.
  EXPECT_LT(mean(r.touch_down_errors), 0.005);
  for (double e : r.touch_down_errors) EXPECT_LT(e, 0.015);
  EXPECT_LT(mean(r.slips), 0.015);  // the seed's flat slip: 13.4 mm
  // The start-up shift and the recoveries cost time; the swings themselves keep the pace.
  EXPECT_GT(r.speed(), 0.6 * r.planned_speed());
  EXPECT_LE(r.speed(), r.planned_speed() + 1e-12);
  std::printf(
      "%d steps, %.3f m in %.2f s: %.1f cm/s (%.1f over the planned swings), slip %.1f mm, "
      "touch-down error max %.1f mm, %d recoveries, %d from the planned body, peak torque %.2f N m\n",
      r.steps, r.distance, r.seconds, 100 * r.speed(), 100 * r.planned_speed(), 1000 * mean(r.slips),
      1000 * *std::max_element(r.touch_down_errors.begin(), r.touch_down_errors.end()), r.recoveries,
      r.from_planned_body, r.peak_torque);
}

TEST(LittleDogWalk, TheSameWalkIsBitIdentical) {
  const sim::WalkResult a = flat_walk(), b = flat_walk();
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    EXPECT_EQ(a.trace[k].body, b.trace[k].body) << k;
    for (std::size_t l = 0; l < 4; ++l) EXPECT_EQ(a.trace[k].feet[l], b.trace[k].feet[l]) << k;
  }
  EXPECT_EQ(a.slips, b.slips);
}

TEST(LittleDogWalk, BadParametersAreNamed) {
  motif::TerrainScene scene;
  motif::add_board(scene, area);
  const motif::HeightMap map = motif::rasterise(scene, area, 0.001);
  sim::LittleDogSim s(model_file, scene, area);
  motif::QuadrupedPlanner<motif::LinearFootholdScorer> planner(
      motif::robots::littledog(), motif::LinearFootholdScorer::hand_tuned(), sim::walk_planner_parameters());
  const auto message = [&](const sim::WalkParameters& wp) {
    try {
      (void)sim::walk(s, planner, map, area, {0.22, 0.0}, {0.7, 0.0}, wp);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  sim::WalkParameters wp;
  wp.trace_every = 0.0;
  EXPECT_NE(message(wp).find("params.trace_every"), std::string::npos);
  wp = {};
  wp.max_tilt = std::nan("");
  EXPECT_NE(message(wp).find("params.max_tilt"), std::string::npos);
  wp = {};
  wp.max_steps = 0;
  EXPECT_NE(message(wp).find("params.max_steps"), std::string::npos);
}

}  // namespace
