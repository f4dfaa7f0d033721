// Footsteps by ARA* (locomotion/footstep_search.hpp): on a course with a gap, the search's
// last solution equals the optimum of the same foothold graph found by exhaustive branch and
// bound, every published solution is within its bound of it and the costs never rise; the
// plan's steps follow the gait from the start feet; bad input is named.
#include <gtest/gtest.h>

#include <functional>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/footstep_search.hpp>

#include "footprint_check.hpp"
#include "message_of.hpp"

namespace {

using motif::Index;
using motif::Leg;

const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.0, 0.3));

motif::HeightMap gap_map() {
  motif::TerrainScene s;
  motif::add_gap(s, area, 0.42, 0.06);
  return motif::rasterise(s, area, 0.002);
}

TEST(FootstepSearch, MatchesBranchAndBoundOverTheSameGraph) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = gap_map();
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  motif::FootstepParameters steps;
  steps.steps = 4;
  motif::FootstepSearchParameters p;
  p.lookahead = 0.12;
  p.branching = 4;
  p.reward_weight = 4.0;       // rewards matter: the inflated searches settle for worse ones
  p.search.time_budget = 0.0;  // run to inflation 1 whatever the machine
  const auto r = motif::search_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, steps, p);
  ASSERT_EQ(r.status, motif::Status::Converged);
  ASSERT_FALSE(r.solutions.empty());
  // Exhaustive search of the same graph, bounded by the first (inflated) solution's cost:
  // edge costs are at least step_cost, so no path longer than the bound over step_cost can win.
  const motif::detail::FootstepGraph<motif::LittleDog, motif::LinearFootholdScorer> g(dog, map, scorer, 0.0, steps, p,
                                                                                      feet, Leg::LeftHind);
  double best = r.solutions.front().cost + 1e-9;
  std::function<void(Index, double)> dfs = [&](Index s, double cost) {
    if (g.is_goal(s)) {
      best = std::min(best, cost);
      return;
    }
    if (cost + g.heuristic(s) >= best - 1e-12) return;
    std::vector<std::pair<Index, double>> next;
    g.for_each_successor(s, [&](Index t, double c) { next.emplace_back(t, c); });
    for (const auto& [t, c] : next) dfs(t, cost + c);
  };
  dfs(0, 0.0);
  ASSERT_TRUE(std::isfinite(best));
  EXPECT_NEAR(r.solutions.back().cost, best, 1e-9);
  for (std::size_t k = 0; k < r.solutions.size(); ++k) {
    EXPECT_LE(r.solutions[k].cost, r.solutions[k].bound * best + 1e-9) << k;
    if (k) {
      EXPECT_LE(r.solutions[k].cost, r.solutions[k - 1].cost + 1e-12) << k;
    }
  }
  // The plan: the gait order from LH, each foot moved once from the start feet.
  ASSERT_EQ(r.plan.steps.size(), 4u);
  EXPECT_EQ(r.plan.steps[0].leg, Leg::LeftHind);
  EXPECT_EQ(r.plan.steps[1].leg, Leg::LeftFront);
  EXPECT_GE(motif::feet_centroid(r.plan.feet_after).x() - motif::feet_centroid(feet).x(), 0.0);
}

// FootstepParameters::stance_weight in the search: each step's score is its reward less the
// greedy planner's term, recomputed here, and the footprint holds where without it the
// stance narrows.
TEST(FootstepSearch, StanceWeightHoldsTheFootprint) {
  const motif::LittleDog dog = motif::robots::littledog();
  motif::TerrainScene scene;
  motif::add_board(scene, area);
  const motif::HeightMap map = motif::rasterise(scene, area, 0.002);
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  const motif::test::Inward scorer;
  motif::FootstepParameters free;
  free.steps = 8;
  motif::FootstepParameters held = free;
  held.stance_weight = 1e5;
  motif::FootstepSearchParameters p;
  p.lookahead = 0.2;
  p.search.time_budget = 0.0;
  p.search.max_expansions = 20000;
  const auto width = motif::test::stance_width;
  const auto a = motif::search_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, free, p);
  const auto b = motif::search_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, held, p);
  ASSERT_FALSE(a.plan.steps.empty());
  ASSERT_FALSE(b.plan.steps.empty());
  EXPECT_LT(width(a.plan.feet_after), width(feet) - 0.04);
  EXPECT_NEAR(width(b.plan.feet_after), width(feet), 0.01);
  motif::FootSet now = feet;
  for (const auto& st : b.plan.steps) {
    now[static_cast<std::size_t>(st.leg)] = st.foothold;
    EXPECT_NEAR(st.score, st.reward - motif::test::footprint_term(dog, held, now, st.leg), 1e-9);
  }
  for (const auto& st : a.plan.steps) EXPECT_EQ(st.score, st.reward);
  std::printf("width after %zu searched steps: %.3f m free, %.3f m held (start %.3f m)\n", b.plan.steps.size(),
              width(a.plan.feet_after), width(b.plan.feet_after), width(feet));
}

TEST(FootstepSearch, BadInputIsNamed) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = gap_map();
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  motif::FootstepSearchParameters p;
  p.branching = 0;
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::search_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, {}, p);
            }).find("params.branching"),
            std::string::npos);
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::search_footsteps(dog, map, scorer, feet, Leg::LeftHind, std::nan(""));
            }).find("heading"),
            std::string::npos);
  p = {};
  p.search.inflation = 0.5;
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::search_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, {}, p);
            }).find("params.inflation"),
            std::string::npos);
}

}  // namespace
