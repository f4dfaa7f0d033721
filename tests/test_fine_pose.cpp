// The fine pose (locomotion/fine_pose.hpp): from the coarse grid's pose, the feet stay
// exactly on their footholds (forward kinematics to 1e-6 m and better), the objective never
// rises and ends at a local minimum (no small move of height, roll, pitch or yaw lowers it),
// and bad input is named.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/fine_pose.hpp>
#include <motif/locomotion/footstep_planner.hpp>

#include "message_of.hpp"

namespace {

using motif::Index;
using motif::Leg;

motif::HeightMap rocks() {
  motif::TerrainScene s;
  motif::Xoshiro256 rng(21);
  const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(0.8, 0.3));
  motif::add_rock_field(s, area, {}, rng);
  return motif::rasterise(s, area, 0.001);
}

TEST(FinePose, FeetExactObjectiveAtALocalMinimumNoWorseThanTheGrid) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = rocks();
  motif::Xoshiro256 rng(4);
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector2d centre(motif::detail::uniform_in(rng, 0.25, 0.55),
                                 motif::detail::uniform_in(rng, -0.05, 0.05));
    motif::FootSet feet = motif::stance_footholds(dog, map, centre);
    for (auto& f : feet) {
      f.x() += motif::detail::uniform_in(rng, -0.02, 0.02);
      f.y() += motif::detail::uniform_in(rng, -0.01, 0.01);
      f.z() = map.height(f.head<2>());
    }
    const motif::BodyPose coarse = motif::find_pose(dog, map, feet, 0.1);
    if (!coarse.reachable) continue;
    const motif::BodyPose fine = motif::refine_pose(dog, map, feet, coarse);
    ASSERT_TRUE(fine.reachable);
    ++checked;
    EXPECT_LE(fine.cost, coarse.cost + 1e-12) << trial;
    // x and y stay; the feet are where they were asked to be.
    EXPECT_EQ(fine.position.head<2>(), coarse.position.head<2>());
    const Eigen::Matrix3d r = fine.rotation();
    for (Leg l : motif::robots::all_legs) {
      const auto i = static_cast<Index>(l);
      const Eigen::Vector3d foot = fine.position + r * dog.foot_position(l, fine.joints.segment<3>(3 * i));
      EXPECT_LE((foot - (feet[std::size_t(i)] + Eigen::Vector3d(0, 0, motif::LittleDog::foot_radius))).norm(), 1e-6)
          << trial << " " << motif::robots::leg_name(l);
    }
    // A local minimum: no move of 1e-3 along any coordinate lowers the objective.
    for (int k = 0; k < 4; ++k)
      for (double s : {-1e-3, 1e-3}) {
        motif::BodyPose moved = fine;
        *motif::detail::pose_coordinate(moved, k) += s;
        Eigen::Matrix<double, 13, 1> res;
        if (!motif::detail::fine_pose_residuals(dog, map, feet, moved, {}, res)) continue;
        EXPECT_GE(res.squaredNorm(), fine.cost - 1e-9) << trial << " coordinate " << k;
      }
  }
  EXPECT_GE(checked, 20);
}

TEST(FinePose, UnreachableStartAndBadInput) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = rocks();
  const motif::FootSet feet = motif::stance_footholds(dog, map, {0.4, 0.0});
  motif::BodyPose far = motif::find_pose(dog, map, feet, 0.0);
  far.position.z() += 0.5;
  EXPECT_FALSE(motif::refine_pose(dog, map, feet, far).reachable);
  motif::FootSet nan = feet;
  nan[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(motif::test::message_of([&] { (void)motif::refine_pose(dog, map, nan, far); }).find("feet"),
            std::string::npos);
  motif::BodyPose bad = far;
  bad.yaw = std::numeric_limits<double>::infinity();
  EXPECT_NE(motif::test::message_of([&] { (void)motif::refine_pose(dog, map, feet, bad); }).find("start"),
            std::string::npos);
  motif::FinePoseParameters p;
  p.max_iterations = -1;
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::refine_pose(dog, map, feet, far, {}, p);
            }).find("params.max_iterations"),
            std::string::npos);
}

}  // namespace
