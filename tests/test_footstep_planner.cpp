// The greedy footstep planner (locomotion/footstep_planner.hpp): each step the argmax of its
// candidates' scores among those whose leg clears the terrain (both recomputed here), the
// gait order, progress on flat ground, the pull of the previous plan and of the body path,
// the leg clearance filter against a wall the scorer wants the foot in, bad input.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/footstep_planner.hpp>

#include "footprint_check.hpp"
#include "message_of.hpp"

namespace {

using motif::Index;
using motif::Leg;

const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.2, 0.3));

motif::HeightMap rough_map() {
  motif::TerrainScene s;
  motif::Xoshiro256 rng(9);
  motif::add_board(s, Eigen::AlignedBox2d(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(0.3, 0.3)));
  motif::add_rock_field(s, Eigen::AlignedBox2d(Eigen::Vector2d(0.3, -0.3), Eigen::Vector2d(1.2, 0.3)), {}, rng);
  return motif::rasterise(s, area, 0.002);
}

TEST(FootstepPlanner, EachStepIsItsCandidatesArgmax) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = rough_map();
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  const auto plan = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0);
  ASSERT_EQ(plan.status, motif::Status::Converged);
  ASSERT_EQ(plan.steps.size(), 4u);
  const Leg order[4] = {Leg::LeftHind, Leg::LeftFront, Leg::RightHind, Leg::RightFront};
  motif::FootSet now = feet;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& s = plan.steps[k];
    EXPECT_EQ(s.leg, order[k]);
    // Brute force over the same candidate set.
    const auto set = motif::foothold_candidates(dog, map, now, s.leg, 0.0, scorer.scales(), scorer.library());
    ASSERT_GT(set.positions.size(), 0u);
    double best = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d at = Eigen::Vector3d::Zero();
    for (Index i = 0; i < static_cast<Index>(set.positions.size()); ++i) {
      const double r = set.features.row(i).dot(scorer.weights(s.leg));
      const auto& pose = set.poses[std::size_t(i)];
      const Eigen::Vector3d q = pose.joints.segment<3>(3 * static_cast<Index>(s.leg));
      const bool clear = motif::leg_terrain_clearance(dog, map, s.leg, pose.position, pose.rotation(), q, 0.005) >=
                         motif::FootstepParameters{}.min_leg_clearance;
      if (clear && r > best) best = r, at = set.positions[std::size_t(i)];
    }
    EXPECT_DOUBLE_EQ(s.reward, best);
    EXPECT_LE((s.foothold - at).norm(), 1e-12);
    EXPECT_EQ(s.candidates, static_cast<int>(set.positions.size()));
    // A step forward, on the terrain.
    EXPECT_GT(s.foothold.x(), now[static_cast<std::size_t>(s.leg)].x());
    EXPECT_NEAR(s.foothold.z(), map.height(s.foothold.head<2>()), 1e-12);
    now[static_cast<std::size_t>(s.leg)] = s.foothold;
  }
  for (int l = 0; l < 4; ++l) EXPECT_LE((plan.feet_after[std::size_t(l)] - now[std::size_t(l)]).norm(), 1e-12);
}

TEST(FootstepPlanner, PreviousPlanAndBodyPathPull) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = rough_map();
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  const auto first = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0);
  ASSERT_EQ(first.status, motif::Status::Converged);
  // Execute its first step; a replan with a strong pull keeps the rest of the old plan.
  motif::FootSet moved = feet;
  moved[static_cast<std::size_t>(first.steps[0].leg)] = first.steps[0].foothold;
  motif::FootstepParameters sticky;
  sticky.previous_weight = 1e6;
  const auto again = motif::plan_footsteps(dog, map, scorer, moved, Leg::LeftFront, 0.0, nullptr, &first, sticky);
  ASSERT_EQ(again.status, motif::Status::Converged);
  for (std::size_t k = 0; k + 1 < first.steps.size(); ++k)
    EXPECT_LE((again.steps[k].foothold - first.steps[k + 1].foothold).norm(), 1e-12) << k;
  // A body path that only reaches a corridor at y > 0.1 (other cells unscorable) pulls the
  // body there: every foot centroid the plan passes stays on reachable cells.
  struct Corridor {
    double terrain_reward(const motif::HeightMap&, Leg, const Eigen::Vector2d& xy, double) const {
      return xy.x() > 0.3 && std::abs(xy.y() - 0.05) > 0.2 ? std::nan("") : 0.0;
    }
  };
  const auto rewards = motif::foothold_reward_map(Corridor{}, map, area, 0.01);
  const auto path = motif::plan_body_path(dog, rewards, {0.3, 0.0}, {1.0, 0.05});
  ASSERT_EQ(path.status, motif::Status::Converged);
  motif::FootstepParameters along;
  along.path_weight = 5.0;
  const auto guided = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, &path, nullptr, along);
  ASSERT_EQ(guided.status, motif::Status::Converged);
  motif::FootSet now = feet;
  for (const auto& s : guided.steps) {
    now[static_cast<std::size_t>(s.leg)] = s.foothold;
    EXPECT_TRUE(std::isfinite(path.value(motif::feet_centroid(now))));
  }
  EXPECT_LT(path.value(motif::feet_centroid(now)), path.value(motif::feet_centroid(feet)));
}

// A scorer that wants the swinging foot 4 mm in front of a wall's face: there the foot sphere
// (1 cm radius) is inside the wall.
struct WallHugger {
  double target_x;
  motif::LinearFootholdScorer base = motif::LinearFootholdScorer::hand_tuned();
  double terrain_reward(const motif::HeightMap&, Leg, const Eigen::Vector2d& xy, double) const {
    return -std::abs(xy.x() - target_x);
  }
  double reward(const motif::FootholdContext& c) const {
    const double d = c.foothold.x() - target_x;
    return d > 0.0 ? -10.0 * d : d;  // past the face (on the wall) is worse still
  }
  const motif::TemplateLibrary& library() const { return base.library(); }
  const motif::FootholdScales& scales() const { return base.scales(); }
};

TEST(FootstepPlanner, LegClearanceFilterKeepsTheLegOutOfAWall) {
  const motif::LittleDog dog = motif::robots::littledog();
  // The wall's face 4 mm ahead of a candidate's x (the candidates on flat ground).
  const double face = [&] {
    motif::TerrainScene s;
    motif::add_board(s, area);
    const motif::HeightMap flat = motif::rasterise(s, area, 0.001);
    const motif::FootSet at = motif::stance_footholds(dog, flat, {0.3, 0.0});
    const auto set = motif::foothold_candidates(dog, flat, at, Leg::LeftHind, 0.0, motif::FootholdScales{},
                                                motif::LinearFootholdScorer::hand_tuned().library());
    double x = -1.0;
    for (const auto& c : set.positions)
      if (c.x() < at[static_cast<std::size_t>(Leg::LeftHind)].x() + 0.06) x = std::max(x, c.x());
    return x + 0.004;
  }();
  motif::TerrainScene s;
  motif::add_barrier(s, area, face + 0.01, 0.02, 0.08);
  const motif::HeightMap map = motif::rasterise(s, area, 0.001);
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  const WallHugger scorer{face - 0.004};
  motif::FootstepParameters one;
  one.steps = 1;
  const auto exact = [&](const motif::PlannedStep& st) {
    const Eigen::Vector3d q = st.pose.joints.segment<3>(3 * static_cast<Index>(st.leg));
    return motif::leg_terrain_clearance(dog, map, st.leg, st.pose.position, st.pose.rotation(), q);
  };
  motif::FootstepParameters unchecked = one;
  unchecked.min_leg_clearance = -std::numeric_limits<double>::infinity();
  const auto into = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, unchecked);
  ASSERT_EQ(into.status, motif::Status::Converged);
  EXPECT_LT(exact(into.steps[0]), -0.005);  // the scorer's choice: the foot in the wall
  EXPECT_EQ(into.steps[0].in_collision, 0);
  const auto clear = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, one);
  ASSERT_EQ(clear.status, motif::Status::Converged);
  EXPECT_GE(exact(clear.steps[0]), one.min_leg_clearance - 0.0005);  // 5 mm axis sampling vs 0.25 mm
  EXPECT_GT(clear.steps[0].in_collision, 0);
  EXPECT_LT(clear.steps[0].foothold.x(), face);
}

TEST(FootstepPlanner, StanceWeightHoldsTheFootprint) {
  const motif::LittleDog dog = motif::robots::littledog();
  motif::TerrainScene s;
  motif::add_board(s, area);
  const motif::HeightMap map = motif::rasterise(s, area, 0.001);
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  const motif::test::Inward scorer;
  motif::FootstepParameters free;
  free.steps = 8;  // two gait cycles
  motif::FootstepParameters held = free;
  held.stance_weight = 1e5;
  const auto width = motif::test::stance_width;
  const auto length = [](const motif::FootSet& f) {  // front feet's mean x less the hind feet's
    return 0.5 * (f[0].x() + f[1].x() - f[2].x() - f[3].x());
  };
  const auto a = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, free);
  const auto b = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, held);
  ASSERT_EQ(a.status, motif::Status::Converged);
  ASSERT_EQ(b.status, motif::Status::Converged);
  // Without the term the stance narrows by the grid's reach (6 cm per foot a step), with it
  // the width stays within 1 cm of the nominal; the length is free within the dead band.
  EXPECT_LT(width(a.feet_after), width(feet) - 0.08);
  EXPECT_NEAR(width(b.feet_after), width(feet), 0.01);
  EXPECT_LT(std::abs(length(b.feet_after) - length(feet)), 2 * held.stance_free_along + 0.02);
  // Every step's score is the reward less the term, recomputed here.
  motif::FootSet now = feet;
  for (const auto& st : b.steps) {
    now[static_cast<std::size_t>(st.leg)] = st.foothold;
    EXPECT_NEAR(st.score, st.reward - motif::test::footprint_term(dog, held, now, st.leg), 1e-9);
  }
}

// The contact-tilt filter (params.max_contact_tilt): on rocks every chosen foothold rests on a
// contact within the bound, candidates are dropped for it, and each step is still the argmax
// of the rest (the hand-tuned reward's own choices here are flat: the filter removes only
// candidates it would not have taken); at infinity the plan is the unfiltered one.
TEST(FootstepPlanner, ContactTiltFilterDropsSteepFootholds) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = rough_map();
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  motif::FootstepParameters p;
  p.steps = 8;
  const auto plain = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
  p.max_contact_tilt = std::numeric_limits<double>::infinity();
  const auto same = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
  ASSERT_EQ(plain.steps.size(), same.steps.size());
  for (std::size_t k = 0; k < plain.steps.size(); ++k) EXPECT_EQ(plain.steps[k].foothold, same.steps[k].foothold);
  p.max_contact_tilt = 0.2;
  const auto filtered = motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
  ASSERT_EQ(filtered.status, motif::Status::Converged);
  int dropped = 0;
  double steepest_plain = 0.0;
  for (const auto& st : plain.steps)
    steepest_plain = std::max(steepest_plain, motif::foot_contact_tilt(map, st.foothold.head<2>(), dog.foot_radius));
  motif::FootSet now = feet;
  for (const auto& st : filtered.steps) {
    EXPECT_LE(motif::foot_contact_tilt(map, st.foothold.head<2>(), dog.foot_radius), 0.2);
    dropped += st.too_steep;
    // The best-rewarded clear candidate among those within the bound.
    const auto set = motif::foothold_candidates(dog, map, now, st.leg, 0.0, scorer.scales(), scorer.library());
    double best = -std::numeric_limits<double>::infinity();
    for (Index i = 0; i < static_cast<Index>(set.positions.size()); ++i) {
      if (motif::foot_contact_tilt(map, set.positions[std::size_t(i)].head<2>(), dog.foot_radius) > 0.2) continue;
      const auto& pose = set.poses[std::size_t(i)];
      const Eigen::Vector3d q = pose.joints.segment<3>(3 * static_cast<Index>(st.leg));
      if (motif::leg_terrain_clearance(dog, map, st.leg, pose.position, pose.rotation(), q, 0.005) <
          p.min_leg_clearance)
        continue;
      best = std::max(best, set.features.row(i).dot(scorer.weights(st.leg)));
    }
    EXPECT_DOUBLE_EQ(st.reward, best);
    now[static_cast<std::size_t>(st.leg)] = st.foothold;
  }
  std::printf("steepest unfiltered foothold: tan %.3f; %d candidates dropped over %zu steps\n", steepest_plain, dropped,
              filtered.steps.size());
  EXPECT_GT(dropped, 0);
}

TEST(FootstepPlanner, BadInputNamesTheArgument) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = rough_map();
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.3, 0.0});
  const auto message = [](auto&& f) { return motif::test::message_of(f); };
  motif::FootstepParameters p;
  p.steps = 0;
  EXPECT_NE(message([&] {
              motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
            }).find("params.steps"),
            std::string::npos);
  p = {};
  p.min_leg_clearance = std::nan("");
  EXPECT_NE(message([&] {
              motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
            }).find("params.min_leg_clearance"),
            std::string::npos);
  p = {};
  p.max_contact_tilt = 0.0;
  EXPECT_NE(message([&] {
              motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
            }).find("params.max_contact_tilt"),
            std::string::npos);
  p = {};
  p.stance_weight = -1.0;
  EXPECT_NE(message([&] {
              motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
            }).find("params.stance_weight"),
            std::string::npos);
  p = {};
  p.stance_free_along = std::nan("");
  EXPECT_NE(message([&] {
              motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, 0.0, nullptr, nullptr, p);
            }).find("params.stance_free_along"),
            std::string::npos);
  motif::FootSet bad = feet;
  bad[2].x() = std::nan("");
  EXPECT_NE(message([&] { motif::plan_footsteps(dog, map, scorer, bad, Leg::LeftHind, 0.0); }).find("feet"),
            std::string::npos);
  EXPECT_NE(
      message([&] { motif::plan_footsteps(dog, map, scorer, feet, Leg::LeftHind, std::nan("")); }).find("heading"),
      std::string::npos);
  // Feet off the map: no candidates, reported.
  const motif::FootSet away = motif::stance_footholds(dog, map, {5.0, 0.0});
  const auto off = motif::plan_footsteps(dog, map, scorer, away, Leg::LeftHind, 0.0);
  EXPECT_EQ(off.status, motif::Status::Infeasible);
  EXPECT_EQ(off.failed.leg, Leg::LeftHind);  // the failing step's counts
  EXPECT_GT(off.failed.off_map, 0);
  EXPECT_EQ(off.failed.candidates, 0);
}

}  // namespace
