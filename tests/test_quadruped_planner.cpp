// The quadruped planner assembled (planning/quadruped_planner.hpp): a step plan's parts fit
// together (the phases are the footsteps' supports, the ZMP keeps its margin, the swing goes
// from the foot to its foothold), ten replanned steps on rocks progress, the in-radius floor,
// bad input.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/planning/quadruped_planner.hpp>

#include "message_of.hpp"

namespace {

using motif::Leg;

const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.5, 0.3));

motif::HeightMap course() {
  motif::TerrainScene s;
  motif::Xoshiro256 rng(12);
  motif::add_board(s, Eigen::AlignedBox2d(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(0.4, 0.3)));
  motif::add_rock_field(s, Eigen::AlignedBox2d(Eigen::Vector2d(0.4, -0.3), Eigen::Vector2d(1.5, 0.3)), {}, rng);
  return motif::rasterise(s, area, 0.002);
}

motif::WalkState start_state(const motif::LittleDog& dog, const motif::HeightMap& map) {
  motif::WalkState st;
  st.feet = motif::stance_footholds(dog, map, {0.22, 0.0});
  const auto t = motif::detail::support_without(st.feet, st.next);
  st.body.position = (t[0] + t[1] + t[2]) / 3.0;
  return st;
}

TEST(QuadrupedPlanner, AStepPlansPartsFitTogether) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = course();
  motif::QuadrupedPlanner planner(dog, motif::LinearFootholdScorer::hand_tuned());
  motif::WalkState st = start_state(dog, map);
  ASSERT_EQ(planner.prepare(map, area, st.feet, {1.3, 0.0}), motif::Status::Converged);
  const double x0 = motif::feet_centroid(st.feet).x();
  for (int k = 0; k < 10; ++k) {
    const motif::StepPlan plan = planner.plan_step(st);
    ASSERT_EQ(plan.status, motif::Status::Converged) << "step " << k;
    ASSERT_EQ(plan.footsteps.steps.size(), 4u);
    ASSERT_EQ(plan.phases.size(), 4u);
    // Phase j's support: the feet other than step j's leg, as planned before step j.
    motif::FootSet feet = st.feet;
    for (std::size_t j = 0; j < 4; ++j) {
      const auto expected = motif::detail::support_without(feet, plan.footsteps.steps[j].leg);
      for (std::size_t v = 0; v < 3; ++v) EXPECT_LE((plan.phases[j].support[v] - expected[v]).norm(), 1e-12);
      feet[static_cast<std::size_t>(plan.footsteps.steps[j].leg)] = plan.footsteps.steps[j].foothold;
      // The in-radius floor held for the triangle after each step.
      const auto next = motif::detail::support_without(feet, motif::next_in_gait(plan.footsteps.steps[j].leg));
      EXPECT_GE(motif::detail::inradius(next[0], next[1], next[2]),
                planner.parameters().body.margin + motif::QuadrupedPlannerParameters::inradius_slack - 1e-12);
    }
    EXPECT_GE(plan.min_zmp_margin, planner.parameters().body.margin - 0.0015);
    // The swing runs from the lifted foot to its foothold (foot centres), above the terrain.
    const auto& s = plan.footsteps.steps.front();
    const auto samples = plan.swing.sample(0.01);
    EXPECT_LE((samples.front().head<2>() - st.feet[static_cast<std::size_t>(s.leg)].head<2>()).norm(), 1e-12);
    EXPECT_LE((samples.back().head<2>() - s.foothold.head<2>()).norm(), 1e-12);
    EXPECT_GT(plan.seconds.total, 0.0);
    EXPECT_GE(plan.seconds.total, plan.seconds.footsteps);
    const motif::WalkState next = motif::QuadrupedPlanner<motif::LinearFootholdScorer>::advance(st, plan);
    EXPECT_EQ(next.next, motif::next_in_gait(s.leg));
    EXPECT_LE((next.feet[static_cast<std::size_t>(s.leg)] - s.foothold).norm(), 1e-12);
    st = next;
  }
  EXPECT_GT(motif::feet_centroid(st.feet).x() - x0, 0.1);  // ten steps: over 10 cm
}

TEST(QuadrupedPlanner, BadInputNamesTheArgument) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = course();
  const auto message = [](auto&& f) { return motif::test::message_of(f); };
  motif::QuadrupedPlannerParameters p;
  p.swing_duration = 0.2;
  EXPECT_NE(message([&] {
              motif::QuadrupedPlanner planner(dog, motif::LinearFootholdScorer::hand_tuned(), p);
            }).find("params.swing_duration"),
            std::string::npos);
  motif::QuadrupedPlanner planner(dog, motif::LinearFootholdScorer::hand_tuned());
  const motif::WalkState st = start_state(dog, map);
  EXPECT_NE(message([&] { planner.plan_step(st); }).find("prepare"), std::string::npos);
  EXPECT_NE(message([&] { planner.prepare(map, area, st.feet, {5.0, 0.0}); }).find("'goal'"), std::string::npos);
}

}  // namespace
