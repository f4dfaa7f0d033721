// LittleDog walking in MuJoCo under the planner, replanning every footstep from the measured
// state (examples/littledog_walk.hpp): on a flat course it reaches the goal line without a
// fall, its feet land near the planned footholds, its stances slip little; on the 2 m flat
// course it keeps within 10% of its planned swings' speed (issue 14) and crosses with the
// learned reward too; the same run twice is bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/foothold_model.hpp>
#include <numeric>
#include <string>

#include "littledog_walk.hpp"
#include "terrain_classes.hpp"

namespace {

namespace sim = motif::examples::sim;

const std::string model_file = std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml";
const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.0, 0.3));

// From the stance at (0.22, 0) to the line x = goal_x, replanning every step.
template <class Scorer>
sim::WalkResult walk_on(const motif::TerrainScene& scene, const Eigen::AlignedBox2d& box, const Scorer& scorer,
                        double goal_x, const sim::WalkParameters& wp = {}, const sim::LittleDogControl& control = {},
                        const motif::QuadrupedPlannerParameters& pp = sim::walk_planner_parameters()) {
  const motif::HeightMap map = motif::rasterise(scene, box, 0.001);
  sim::LittleDogSim s(model_file, scene, box, control);
  motif::QuadrupedPlanner<Scorer> planner(motif::robots::littledog(), scorer, pp);
  return sim::walk(s, planner, map, box, {0.22, 0.0}, {goal_x, 0.0}, wp);
}

sim::WalkResult flat_walk(const sim::WalkParameters& wp = {}, const sim::LittleDogControl& control = {}) {
  motif::TerrainScene scene;
  motif::add_board(scene, area);
  return walk_on(scene, area, motif::LinearFootholdScorer::hand_tuned(), 0.7, wp, control);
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

// Inverse dynamics with the stance legs' joint PD off: only the walk's body reference (the
// COG plan's position, velocity and acceleration, the planned rotation) moves the body, so the
// walk crosses only if the reference reaches the controller every tick.
TEST(LittleDogWalk, CrossesAFlatCourseUnderInverseDynamicsAlone) {
  sim::LittleDogControl c;
  c.inverse_dynamics = true;
  c.ff_rate = 400.0;
  c.stance_kp = 0.0;
  c.stance_kd = 0.02;
  sim::WalkParameters wp;
  wp.body_kp = 0.0;  // the body loop lives in the controller's wrench now
  const sim::WalkResult r = flat_walk(wp, c), pd = flat_walk();
  ASSERT_EQ(r.outcome, "goal");
  EXPECT_EQ(r.recoveries, 0);
  EXPECT_LT(mean(r.touch_down_errors), 0.005);
  // Well inside the motors' 3 N m. (The PD walk peaked at 2.88 N m while its commanded pose
  // jumped at lift-off; with the pose blend it peaks at 1.55, about what inverse dynamics needs.)
  EXPECT_LT(r.peak_torque, 2.0);
  std::printf("inverse dynamics: %d steps at %.1f cm/s, peak torque %.2f N m (the PD walk: %.1f cm/s, %.2f N m)\n",
              r.steps, 100 * r.speed(), r.peak_torque, 100 * pd.speed(), pd.peak_torque);
}

// The whole flat course of Table 5.2's layout (2 m): with the hand-tuned reward the walk keeps
// within 10% of the speed of its planned swings (issue 14), and with the learned reward it
// crosses too (before the footprint term it narrowed the stance and rolled over at 0.88 m).
template <class Scorer>
sim::WalkResult long_flat_walk(const Scorer& scorer) {
  const terrains::Course course = terrains::make_course(terrains::TerrainClass::Flat, terrains::TerrainClass::Flat,
                                                        terrains::Split::HeldOut, terrains::held_out_seed_base + 5200);
  return walk_on(course.scene, course.area, scorer, course.area.max().x() - 0.25);
}

TEST(LittleDogWalk, TheLongFlatCourseKeepsThePlannedSpeedWithEitherReward) {
  const sim::WalkResult hand = long_flat_walk(motif::LinearFootholdScorer::hand_tuned());
  ASSERT_EQ(hand.outcome, "goal");
  EXPECT_GT(hand.distance, 1.9);
  EXPECT_GE(hand.speed(), 0.9 * hand.planned_speed());
  std::ifstream in(std::string(MOTIF_FIGURES) + "/foothold_model_templates_features.txt");
  ASSERT_TRUE(in.good());
  const sim::WalkResult learned = long_flat_walk(motif::load_foothold_model(in));
  EXPECT_EQ(learned.outcome, "goal");
  EXPECT_GT(learned.distance, 1.9);
  std::printf("hand-tuned: %d steps, %.1f cm/s (%.1f planned); learned: %s, %d steps, %.1f cm/s (%.1f planned)\n",
              hand.steps, 100 * hand.speed(), 100 * hand.planned_speed(), learned.outcome.c_str(), learned.steps,
              100 * learned.speed(), 100 * learned.planned_speed());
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

// The root-mean-square angle between the planned and the measured body orientation, and the
// same for the horizontal position, over a run's trace.
std::pair<double, double> tracking_errors(const sim::WalkResult& r) {
  double angle = 0.0, position = 0.0;
  for (const sim::WalkSample& t : r.trace) {
    angle += std::pow(t.rotation.angularDistance(t.planned_rotation), 2);
    position += (t.body - t.planned_body).head<2>().squaredNorm();
  }
  const double n = static_cast<double>(r.trace.size());
  return {std::sqrt(angle / n), std::sqrt(position / n)};
}

// The body-pose loop on the stance legs (WalkParameters::body_kp, body_ki): the measured body
// keeps closer to the plan than with the loop off.
TEST(LittleDogWalk, TheBodyLoopHoldsThePlannedPose) {
  const sim::WalkResult on = flat_walk();
  sim::WalkParameters wp;
  wp.body_kp = 0.0;
  const sim::WalkResult off = flat_walk(wp);
  ASSERT_EQ(on.outcome, "goal");
  ASSERT_EQ(off.outcome, "goal");
  const auto [angle_on, position_on] = tracking_errors(on);
  const auto [angle_off, position_off] = tracking_errors(off);
  std::printf("rms body error: %.4f rad, %.2f mm with the loop; %.4f rad, %.2f mm without\n", angle_on,
              1000 * position_on, angle_off, 1000 * position_off);
  EXPECT_LT(angle_on, 0.8 * angle_off);
  EXPECT_LT(position_on, 0.8 * position_off);
  EXPECT_EQ(on.stance_shin_contacts, 0);  // flat ground: no shin touches it
  // The integral part alone (body_ki) pulls the orientation towards the plan too; not the
  // horizontal position, which moves along the COG plan faster than an integral follows
  // (1.96 against 1.77 mm measured): one reason the walk uses kp alone.
  wp.body_ki = 5.0;
  const sim::WalkResult integral = flat_walk(wp);
  ASSERT_EQ(integral.outcome, "goal");
  const auto [angle_i, position_i] = tracking_errors(integral);
  std::printf("integral alone (ki 5 /s): %.4f rad, %.2f mm\n", angle_i, 1000 * position_i);
  EXPECT_LT(angle_i, angle_off);
}

// The swing-foot loop (WalkParameters::swing_ki): the swing foot keeps closer to its world
// target than with the loop off, and lands nearer its foothold (measured: 6.3 against 13.0 mm
// rms, 1.0 against 2.3 mm at touch-down).
TEST(LittleDogWalk, TheSwingFootLoopReducesTheSwingFootsLag) {
  const sim::WalkResult off = flat_walk();
  sim::WalkParameters wp;
  wp.swing_ki = 80.0;
  const sim::WalkResult on = flat_walk(wp);
  ASSERT_EQ(off.outcome, "goal");
  ASSERT_EQ(on.outcome, "goal");
  std::printf("swing foot rms %.2f mm with the loop, %.2f without; touch-down %.2f against %.2f mm\n",
              1000 * on.swing_tracking_rms, 1000 * off.swing_tracking_rms, 1000 * mean(on.touch_down_errors),
              1000 * mean(off.touch_down_errors));
  EXPECT_GT(off.swing_tracking_rms, 0.0);
  EXPECT_LT(on.swing_tracking_rms, 0.7 * off.swing_tracking_rms);
  EXPECT_LT(mean(on.touch_down_errors), 0.7 * mean(off.touch_down_errors));
}

// The pose blend at lift-off (WalkParameters::pose_blend): each plan finds its lift-off pose
// anew, so without the blend the commanded body height and orientation jump at every lift-off
// (on the training tables by 0.014 rad at the median switch, 0.053 at the 90th percentile and
// 0.28 after a four-leg shift); with it the commanded pose moves smoothly.
TEST(LittleDogWalk, ThePoseBlendRemovesTheCommandedPosesJumpsAtLiftOff) {
  const auto largest_step = [](const sim::WalkResult& r) {  // between 20 ms trace samples
    double angle = 0.0, height = 0.0;
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      angle = std::max(angle, r.trace[i].planned_rotation.angularDistance(r.trace[i - 1].planned_rotation));
      height = std::max(height, std::abs(r.trace[i].planned_body.z() - r.trace[i - 1].planned_body.z()));
    }
    return std::pair{angle, height};
  };
  const sim::WalkResult blended = flat_walk();  // the walk's 0.1 s
  sim::WalkParameters wp;
  wp.pose_blend = 0.0;
  const sim::WalkResult at_once = flat_walk(wp);
  ASSERT_EQ(at_once.outcome, "goal");
  ASSERT_EQ(blended.outcome, "goal");
  const auto [angle_once, height_once] = largest_step(at_once);
  const auto [angle_blend, height_blend] = largest_step(blended);
  std::printf("largest change of the commanded pose in 20 ms: %.4f rad, %.2f mm at once; %.4f rad, %.2f mm blended\n",
              angle_once, 1000 * height_once, angle_blend, 1000 * height_blend);
  EXPECT_LT(angle_blend, 0.5 * angle_once);
  EXPECT_LT(height_blend, 0.5 * height_once);
  // The jumps are what the stance legs' largest torques answered (2.88 against 1.55 N m).
  std::printf("peak torque %.2f N m at once, %.2f blended\n", at_once.peak_torque, blended.peak_torque);
  EXPECT_LT(blended.peak_torque, 0.7 * at_once.peak_torque);
}

// The seed plans footsteps by ARA* "only to traverse ... large gaps" (sec 5.3.3), and so does
// motif_littledog_terrains: step by step, the greedy planner under the footprint term finds no
// foothold that takes the hind feet across a gap (here it stops after 0.2 m; on the training
// courses it also stalls, repeating the same footholds: docs/robots.md), where the search
// finds the sequence across.
TEST(LittleDogWalk, AraStarFootstepsCrossAGapWhereTheGreedyPlannerDoesNot) {
  const Eigen::AlignedBox2d box(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.3, 0.3));
  motif::TerrainScene scene;
  motif::add_gap(scene, box, 0.55, 0.09);
  motif::QuadrupedPlannerParameters greedy = sim::walk_planner_parameters(), ara = greedy;
  ara.footstep_method = motif::FootstepMethod::AraStar;
  ara.footstep_search.search.max_expansions = 20000;
  ara.footstep_search.search.time_budget = 0.0;
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const sim::WalkResult g = walk_on(scene, box, scorer, 1.05, {}, {}, greedy);
  const sim::WalkResult a = walk_on(scene, box, scorer, 1.05, {}, {}, ara);
  std::printf("a 9 cm gap: greedy %s after %.2f m (%d steps), ARA* %s after %.2f m (%d steps)\n", g.outcome.c_str(),
              g.distance, g.steps, a.outcome.c_str(), a.distance, a.steps);
  EXPECT_NE(g.outcome, "goal");
  EXPECT_EQ(a.outcome, "goal");
}

TEST(LittleDogWalk, BadParametersAreNamed) {
  const auto message = [](const sim::WalkParameters& wp) {
    try {
      (void)flat_walk(wp);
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
  wp = {};
  wp.body_kp = -1.0;
  EXPECT_NE(message(wp).find("params.body_kp"), std::string::npos);
  wp = {};
  wp.pose_blend = std::nan("");
  EXPECT_NE(message(wp).find("params.pose_blend"), std::string::npos);
  wp = {};
  wp.body_limit = std::nan("");
  EXPECT_NE(message(wp).find("params.body_limit"), std::string::npos);
  wp = {};
  wp.swing_ki = -1.0;
  EXPECT_NE(message(wp).find("params.swing_ki"), std::string::npos);
}

}  // namespace
