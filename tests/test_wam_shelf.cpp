// The shelf world of the arm-planning reproduction (examples/wam_shelf_world.hpp): its
// geometry, which cabinets the WAM reaches (exactly 7, the others reported unreachable), and
// one plan between cabinets that FCL confirms collision-free.
#include <gtest/gtest.h>

#include "wam_shelf_world.hpp"

using Planner = motif::ArmPlanner<motif::SerialChain<7>, motif::SignedDistanceField>;

TEST(WamShelf, SevenCabinetsReachableTheRestReported) {
  const auto wam = motif::robots::barrett_wam();
  const shelf::World world = shelf::make_world();
  ASSERT_EQ(world.boxes.size(), 10u);  // 6 planks, 2 sides, 2 dividers
  ASSERT_EQ(world.cabinets.size(), 15u);
  const motif::CollisionScene scene = shelf::make_scene(world);
  const motif::SignedDistanceField field = shelf::make_field(world, scene);
  const Planner planner(wam.chain, wam.spheres, field,
                        motif::UprightViolation<motif::SerialChain<7>>(wam.chain, 7, wam.grasp));
  const auto goals = shelf::find_goals(wam, planner, scene, world);
  std::vector<std::size_t> reachable;
  for (std::size_t c = 0; c < goals.size(); ++c) {
    if (!goals[c]) continue;  // reported: no collision-free upright IK solution
    reachable.push_back(c);
    // The goal really puts the grasp point at the cabinet centre, upright, clear of the shelf.
    motif::ChainData<7> data;
    motif::forward_kinematics(wam.chain, goals[c]->q, data);
    const Eigen::Isometry3d grasp = motif::link_pose(wam.chain, data, 7, wam.grasp);
    EXPECT_LT((grasp.translation() - world.cabinets[c].center).norm(), 1e-5);
    EXPECT_LT(motif::roll_pitch_yaw(grasp.linear()).head<2>().cwiseAbs().maxCoeff(), 1e-4);
    EXPECT_FALSE(motif::robot_collides(wam.chain, wam.capsules, goals[c]->q, scene));
  }
  EXPECT_EQ(reachable.size(), 7u);

  // A plan from the first reachable cabinet to the last passes FCL's fine check.
  const motif::ArmPlan<7> plan =
      planner.plan_stomp(goals[reachable.front()]->q, goals[reachable.back()]->q, shelf::stomp_parameters(false), 3);
  ASSERT_TRUE(plan.valid);
  EXPECT_FALSE(motif::trajectory_collision_free(
      wam.chain, wam.capsules,
      planner.problem(goals[reachable.front()]->q, goals[reachable.back()]->q).minimum_control(), scene))
      << "the straight line should cross the shelf";
  EXPECT_TRUE(motif::trajectory_collision_free(wam.chain, wam.capsules, plan.trajectory, scene, 0.01));
}
