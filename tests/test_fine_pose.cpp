// The fine pose (locomotion/fine_pose.hpp): from the coarse grid's pose, the feet stay
// exactly on their footholds (forward kinematics to 1e-6 m and better), the objective never
// rises and ends at a local minimum (no small move of height, roll, pitch or yaw lowers it);
// given the terrain's field it keeps a shin off a block beside it; bad input is named.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/fine_pose.hpp>
#include <motif/locomotion/footstep_planner.hpp>
#include <motif/locomotion/leg_clearance.hpp>
#include <motif/locomotion/swing_chomp.hpp>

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
        motif::detail::FinePoseResiduals res;
        if (!motif::detail::fine_pose_residuals(dog, map, feet, moved, {}, res)) continue;
        EXPECT_GE(res.squaredNorm(), fine.cost - 1e-9) << trial << " coordinate " << k;
      }
  }
  EXPECT_GE(checked, 20);
}

// A diagonal-gait stance (the left hind foot 4 cm behind, the right front 4 cm ahead): the
// posture term alone turns the body off the heading; params.yaw_weight pulls the yaw towards
// params.heading (monotonically in the weight), the feet still exact, and at the optimum the
// objective includes the yaw term (a local minimum of posture plus yaw).
TEST(FinePose, TheYawWeightHoldsTheHeading) {
  const motif::LittleDog dog = motif::robots::littledog();
  const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(0.8, 0.3));
  motif::TerrainScene flat;
  motif::add_board(flat, area);
  const motif::HeightMap map = motif::rasterise(flat, area, 0.001);
  motif::FootSet feet = motif::stance_footholds(dog, map, {0.4, 0.0});
  feet[std::size_t(Leg::LeftHind)].x() -= 0.04;
  feet[std::size_t(Leg::RightFront)].x() += 0.04;
  const motif::BodyPose coarse = motif::find_pose(dog, map, feet, 0.0);
  ASSERT_TRUE(coarse.reachable);
  double last = std::numeric_limits<double>::infinity();
  for (double w : {0.0, 1.0, 10.0, 100.0}) {
    motif::FinePoseParameters p;
    p.yaw_weight = w;
    const motif::BodyPose fine = motif::refine_pose(dog, map, feet, coarse, {}, p);
    ASSERT_TRUE(fine.reachable);
    if (w == 0.0) {
      EXPECT_GT(std::abs(fine.yaw), 0.05);  // the twist the weight is for
    }
    EXPECT_LT(std::abs(fine.yaw), last) << w;
    last = std::abs(fine.yaw);
    for (int k = 0; k < 4; ++k)
      for (double s : {-1e-3, 1e-3}) {
        motif::BodyPose moved = fine;
        *motif::detail::pose_coordinate(moved, k) += s;
        motif::detail::FinePoseResiduals res;
        if (!motif::detail::fine_pose_residuals(dog, map, feet, moved, {}, res, nullptr, p)) continue;
        EXPECT_GE(res.squaredNorm(), fine.cost - 1e-9) << w << " coordinate " << k;
      }
  }
  EXPECT_LT(last, 0.02);
  motif::FinePoseParameters bad;
  bad.yaw_weight = -1.0;
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::refine_pose(dog, map, feet, coarse, {}, bad);
            }).find("params.yaw_weight"),
            std::string::npos);
}

// A block beside the left hind shin at the nominal pose, penetrating it by 2 mm: given the
// terrain's distance field the fine pose moves the body until the shin is clear (exactly,
// against the 1 mm map), the feet still exact; without the field it leaves the shin in.
TEST(FinePose, TheFieldKeepsAShinOffABlockBesideIt) {
  const motif::LittleDog dog = motif::robots::littledog();
  const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(0.8, 0.3));
  motif::TerrainScene flat;
  motif::add_board(flat, area);
  const motif::FootSet feet = motif::stance_footholds(dog, motif::rasterise(flat, area, 0.001), {0.4, 0.0});
  const motif::BodyPose nominal = motif::find_pose(dog, motif::rasterise(flat, area, 0.001), feet, 0.0);
  ASSERT_TRUE(nominal.reachable);
  const Leg leg = Leg::LeftHind;
  const Eigen::Vector3d q = nominal.joints.segment<3>(3 * static_cast<Index>(leg));
  motif::ChainData<3> d;
  motif::forward_kinematics(dog.chain(leg), q, d);
  const Eigen::Matrix3d r = nominal.rotation();
  const Eigen::Vector3d knee = nominal.position + r * d.origin[2];
  const Eigen::Vector3d foot =
      nominal.position + r * (d.rotation[2] * dog.foot[static_cast<std::size_t>(leg)] + d.origin[2]);
  const Eigen::Vector3d mid = knee + 0.5 * motif::LittleDog::shin_length * (foot - knee).normalized();
  // The block on the knee's side of the foot along x, its face 2 mm inside the shin at mid-shin
  // height, its top at that height.
  const double side = knee.x() > foot.x() ? 1.0 : -1.0;
  const double face = mid.x() + side * (motif::LittleDog::shin_radius - 0.002);
  motif::TerrainScene scene = flat;
  motif::TerrainBox block;
  block.centre = Eigen::Vector3d(face + side * 0.01, foot.y(), 0.5 * mid.z());
  block.half_extents = Eigen::Vector3d(0.01, 0.02, 0.5 * mid.z());
  scene.boxes.push_back(block);
  const motif::HeightMap map = motif::rasterise(scene, area, 0.001);
  const motif::SignedDistanceField field = motif::terrain_distance_field(map, area);
  const auto shin = [&](const motif::BodyPose& p) {
    return motif::leg_terrain_clearance(dog, map, leg, p.position, p.rotation(),
                                        p.joints.segment<3>(3 * static_cast<Index>(leg)));
  };
  const motif::BodyPose coarse = motif::find_pose(dog, map, feet, 0.0);
  ASSERT_TRUE(coarse.reachable);
  const motif::BodyPose blind = motif::refine_pose(dog, map, feet, coarse);
  const motif::BodyPose seeing = motif::refine_pose(dog, map, feet, coarse, {}, {}, &field);
  ASSERT_TRUE(seeing.reachable);
  EXPECT_LT(shin(blind), -0.001);
  EXPECT_GE(shin(seeing), 0.0);
  for (Leg l : motif::robots::all_legs) {
    const auto i = static_cast<Index>(l);
    const Eigen::Vector3d f =
        seeing.position + seeing.rotation() * dog.foot_position(l, seeing.joints.segment<3>(3 * i));
    EXPECT_LE((f - (feet[std::size_t(i)] + Eigen::Vector3d(0, 0, motif::LittleDog::foot_radius))).norm(), 1e-6);
  }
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
  p = {};
  p.shin_weight = -1.0;
  EXPECT_NE(
      motif::test::message_of([&] { (void)motif::refine_pose(dog, map, feet, far, {}, p); }).find("params.shin_weight"),
      std::string::npos);
  // find_pose is find_pose_at the feet's centroid; a NaN xy is named.
  const Eigen::Vector2d centroid = motif::feet_centroid(feet);
  const motif::BodyPose a = motif::find_pose(dog, map, feet, 0.0),
                        b = motif::find_pose_at(dog, map, feet, centroid, 0.0);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.joints, b.joints);
  const motif::BodyPose shifted = motif::find_pose_at(dog, map, feet, centroid + Eigen::Vector2d(0.01, -0.005), 0.0);
  EXPECT_TRUE(shifted.reachable);
  EXPECT_EQ(shifted.position.head<2>(), centroid + Eigen::Vector2d(0.01, -0.005));
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::find_pose_at(dog, map, feet, Eigen::Vector2d(std::nan(""), 0.0), 0.0);
            }).find("xy"),
            std::string::npos);
}

}  // namespace
