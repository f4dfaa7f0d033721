#include <gtest/gtest.h>

#include <cstdio>
#include <motif/collision/scene.hpp>
#include <motif/core/random.hpp>
#include <motif/robots/barrett_wam.hpp>

#include "test_models.hpp"

using motif::Index;

namespace {
Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}
}  // namespace

// The voxelised scene's signed distance field against FCL's own point distances, at random
// free points: within one voxel (plus the half-voxel boundary convention).
TEST(Collision, VoxelisedFieldMatchesFclDistances) {
  motif::CollisionScene scene;
  scene.add_box(Eigen::Vector3d(0.3, 0.2, 0.4), at(0.2, 0.1, 0.3));
  scene.add_sphere(0.12, at(-0.3, 0.2, 0.5));
  Eigen::Isometry3d tilted = at(0.0, -0.3, 0.2);
  tilted.rotate(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()));
  scene.add_cylinder(0.08, 0.5, tilted);
  const double res = 0.02;
  const motif::VoxelGrid grid = scene.voxelize(Eigen::Vector3d(-0.6, -0.6, -0.1), res, Eigen::Vector3i(60, 60, 50));
  const motif::SignedDistanceField sdf(grid);
  motif::Xoshiro256 g(31);
  int compared = 0;
  double worst_over = -1.0, worst_under = 1.0;
  for (int n = 0; n < 4000; ++n) {
    const Eigen::Vector3d p(-0.55 + 1.1 * g.uniform(), -0.55 + 1.1 * g.uniform(), -0.05 + 0.9 * g.uniform());
    const double exact = scene.point_distance(p);
    if (exact <= 0.0) continue;
    ++compared;
    // Occupied voxel centres lie within half a voxel of an object, so the field is at most
    // one voxel below the exact distance; above it by less than half a voxel.
    const double err = sdf.distance(p) - exact;
    EXPECT_LE(err, 0.5 * res) << p.transpose();
    EXPECT_GE(err, -1.0 * res) << p.transpose() << " exact " << exact;
    worst_over = std::max(worst_over, err);
    worst_under = std::min(worst_under, err);
  }
  EXPECT_GT(compared, 3000);
  std::printf("voxelised field - FCL distance: [%.3f, %.3f] voxels\n", worst_under / res, worst_over / res);
}

// A plate half a voxel thick, tilted in several ways, leaves no hole: every grid column
// that crosses it well inside its edges holds an occupied voxel.
TEST(Collision, VoxelisedThinPlateHasNoHoles) {
  const double res = 0.02, half_side = 0.2;
  for (const double tilt : {0.0, 0.3, 0.7, 1.1}) {
    motif::CollisionScene scene;
    Eigen::Isometry3d pose = at(0.0, 0.0, 0.2);
    pose.rotate(Eigen::AngleAxisd(tilt, Eigen::Vector3d(1, 0.4, 0).normalized()));
    scene.add_box(Eigen::Vector3d(2 * half_side, 2 * half_side, 0.5 * res), pose);
    const motif::VoxelGrid grid = scene.voxelize(Eigen::Vector3d(-0.4, -0.4, -0.2), res, Eigen::Vector3i(40, 40, 40));
    const Eigen::Vector3d normal = pose.rotation().col(2);
    int columns = 0;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j) {
        // Where the column's centre line meets the plate's mid-plane, in plate coordinates.
        Eigen::Vector3d c = grid.center(i, j, 0);
        c.z() = pose.translation().z() - (normal.x() * c.x() + normal.y() * c.y()) / normal.z();
        const Eigen::Vector3d local = pose.inverse() * c;
        if (std::abs(local.x()) > half_side - 2 * res || std::abs(local.y()) > half_side - 2 * res) continue;
        bool hit = false;
        for (int k = 0; k < 40; ++k) hit = hit || grid.occupied(i, j, k);
        EXPECT_TRUE(hit) << "tilt " << tilt << " column " << i << ", " << j;
        ++columns;
      }
    EXPECT_GT(columns, 100);
  }
}

// Capsule checks: an arm pose inside a box collides, one clear of it does not; a fast swing
// through a thin plank is caught between two collision-free waypoints.
TEST(Collision, RobotCapsulesAndTunnelling) {
  const auto wam = motif::robots::barrett_wam();
  motif::CollisionScene scene;
  // A 3 cm plank standing at x = 0.5 in front of the arm.
  scene.add_box(Eigen::Vector3d(0.03, 1.2, 1.6), at(0.5, 0.0, 0.6));
  Eigen::Matrix<double, 7, 1> reach_front, reach_back;
  reach_front << 0.0, 1.2, 0.0, 0.3, 0.0, 0.0, 0.0;     // leaning toward +x, through the plank
  reach_back << 3.14159, 1.2, 0.0, 0.3, 0.0, 0.0, 0.0;  // the same, facing -x
  Eigen::Matrix<double, 7, 1> upright = Eigen::Matrix<double, 7, 1>::Zero();
  EXPECT_LE(motif::robot_clearance(wam.chain, wam.capsules, reach_front, scene), 0.0);
  EXPECT_GT(motif::robot_clearance(wam.chain, wam.capsules, reach_back, scene), 0.0);
  EXPECT_GT(motif::robot_clearance(wam.chain, wam.capsules, upright, scene), 0.0);

  // Two waypoints, both clear: leaning back, then leaning sideways past the plank's end...
  // the straight joint-space motion between them sweeps the forearm through the plank.
  motif::Trajectory<7> x(7, 2);
  Eigen::Matrix<double, 7, 1> a = reach_back, b = reach_back;
  a(0) = 2.2;   // leaning to one side (clear)
  b(0) = -2.2;  // the other side, swinging through +x
  x.col(0) = a;
  x.col(1) = b;
  ASSERT_GT(motif::robot_clearance(wam.chain, wam.capsules, a, scene), 0.0);
  ASSERT_GT(motif::robot_clearance(wam.chain, wam.capsules, b, scene), 0.0);
  double hit = -1;
  EXPECT_FALSE(motif::trajectory_collision_free(wam.chain, wam.capsules, x, scene, 0.01, &hit));
  EXPECT_GT(hit, 0.0);
  EXPECT_LT(hit, 1.0);
  // Checked only at its waypoints the motion looks free: that is the tunnelling it prevents.
  EXPECT_TRUE(motif::trajectory_collision_free(wam.chain, wam.capsules, x, scene, 10.0));
}

TEST(Collision, BadInput) {
  motif::CollisionScene scene;
  EXPECT_THROW(scene.add_box(Eigen::Vector3d(0.1, -0.1, 0.1), Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_THROW(scene.add_sphere(0.0, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_THROW(
      scene.add_mesh(Eigen::Matrix3Xd::Zero(3, 3), Eigen::Matrix3Xi::Constant(3, 1, 5), Eigen::Isometry3d::Identity()),
      std::invalid_argument);
  const auto wam = motif::robots::barrett_wam();
  motif::Trajectory<7> x = motif::Trajectory<7>::Zero(7, 2);
  EXPECT_THROW(motif::trajectory_collision_free(wam.chain, wam.capsules, x, scene, 0.0), std::invalid_argument);
  // An empty scene is clear everywhere.
  EXPECT_TRUE(motif::trajectory_collision_free(wam.chain, wam.capsules, x, scene));
}

// The boolean test agrees with the distance query at random arm poses around a plank.
TEST(Collision, RobotCollidesAgreesWithClearance) {
  const auto wam = motif::robots::barrett_wam();
  motif::CollisionScene scene;
  scene.add_box(Eigen::Vector3d(0.03, 1.2, 1.6), at(0.5, 0.0, 0.6));
  scene.add_sphere(0.1, at(-0.3, 0.3, 0.6));
  motif::Xoshiro256 g(77);
  int hits = 0, misses = 0;
  for (int n = 0; n < 300; ++n) {
    Eigen::Matrix<double, 7, 1> q;
    for (Index j = 0; j < 7; ++j) q(j) = wam.chain.lower(j) + g.uniform() * (wam.chain.upper(j) - wam.chain.lower(j));
    const double clearance = motif::robot_clearance(wam.chain, wam.capsules, q, scene);
    if (std::abs(clearance) < 1e-9) continue;
    const bool collides = motif::robot_collides(wam.chain, wam.capsules, q, scene);
    EXPECT_EQ(collides, clearance <= 0.0) << q.transpose();
    (collides ? hits : misses)++;
  }
  EXPECT_GT(hits, 20);
  EXPECT_GT(misses, 20);
}

// The FCL robot checks take any RobotModel: the free-flying body of tests/test_models.hpp
// (a rod capsule from x = -0.3 to 0.3, radius 0.1) against a unit box at the origin.
TEST(Collision, AnyRobotModelThroughFcl) {
  const motif::test::FreeFlyer flyer;
  const std::vector<motif::LinkCapsule> rod = {{1, Eigen::Vector3d(-0.3, 0, 0), Eigen::Vector3d(0.3, 0, 0), 0.1}};
  motif::CollisionScene scene;
  scene.add_box(Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Isometry3d::Identity());
  for (double x : {0.75, 0.95, 1.5}) {
    const Eigen::Vector4d q(x, 0, 0, 0);  // the rod along x: its nearest point is at x - 0.3 - 0.1
    const double expected = x - 0.4 - 0.5;
    const double clearance = motif::robot_clearance(flyer, rod, q, scene);
    if (expected > 0.0)
      EXPECT_NEAR(clearance, expected, 1e-6);
    else
      EXPECT_LE(clearance, 0.0);  // FCL reports no depth for a penetration, only its sign
    EXPECT_EQ(motif::robot_collides(flyer, rod, q, scene), expected < 0.0);
  }
  // Yawed by 90 degrees the rod is across x: clear at x = 0.75 by 0.75 - 0.1 - 0.5.
  EXPECT_NEAR(motif::robot_clearance(flyer, rod, Eigen::Vector4d(0.75, 0, 0, M_PI / 2), scene), 0.15, 1e-6);
  motif::Trajectory<4> through(4, 2);
  through << Eigen::Vector4d(1.5, 0, 0, 0), Eigen::Vector4d(-1.5, 0, 0, 0);
  EXPECT_FALSE(motif::trajectory_collision_free(flyer, rod, through, scene, 0.01));
}
