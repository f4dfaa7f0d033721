// The pose finder and the 26 pose features (locomotion/pose_features.hpp) on hand-built
// scenes: flat ground at the stance, a slope, a step, a wall under the shin; the coordinate
// descent against an exhaustive search of its grid; each feature by an independent
// computation; unreachable footholds; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/locomotion/pose_features.hpp>

using motif::Index;
using motif::Leg;

namespace {

const motif::LittleDog dog = motif::robots::littledog();

template <class F>
motif::HeightMap map_of(F f) {
  Eigen::MatrixXd h(501, 401);
  for (Index i = 0; i < h.rows(); ++i)
    for (Index j = 0; j < h.cols(); ++j) h(i, j) = f(-0.25 + 0.001 * double(i), -0.2 + 0.001 * double(j));
  return motif::HeightMap(Eigen::Vector2d(-0.25, -0.2), 0.001, h);
}

// The stance's footholds under a body at the origin, on the plane z = slope * x.
motif::FootSet stance_feet(double slope = 0.0) {
  motif::FootSet f;
  for (Leg l : motif::robots::all_legs) {
    const Eigen::Vector3d p = dog.foot_position(l, dog.stance(l));
    f[static_cast<std::size_t>(l)] = Eigen::Vector3d(p.x(), p.y(), slope * p.x());
  }
  return f;
}

using Features = Eigen::Matrix<double, motif::pose_feature_count, 1>;
int at(const std::string& name) {
  const auto& n = motif::pose_feature_names();
  return static_cast<int>(std::find(n.begin(), n.end(), name) - n.begin());
}

TEST(PoseFinder, FlatStanceAndSlope) {
  const motif::HeightMap flat = map_of([](double, double) { return 0.0; });
  const motif::BodyPose p = motif::find_pose(dog, flat, stance_feet(), 0.0);
  ASSERT_TRUE(p.reachable);
  EXPECT_EQ(p.roll, 0.0);
  EXPECT_EQ(p.pitch, 0.0);
  EXPECT_EQ(p.yaw, 0.0);
  const double z_stance =
      -dog.foot_position(Leg::LeftFront, dog.stance(Leg::LeftFront)).z() + motif::LittleDog::foot_radius;
  EXPECT_LE(std::abs(p.position.z() - z_stance), 0.005 + 1e-12);  // the nearest point of its 1 cm grid
  for (Leg l : motif::robots::all_legs)
    EXPECT_LT((p.joints.segment<3>(3 * static_cast<int>(l)) - dog.stance(l)).norm(), 0.1);
  // Feet on a slope rising along x: the body pitches with it (negative pitch lifts +x).
  const motif::HeightMap slope = map_of([](double x, double) { return std::tan(0.2) * x; });
  const motif::BodyPose s = motif::find_pose(dog, slope, stance_feet(std::tan(0.2)), 0.0);
  ASSERT_TRUE(s.reachable);
  EXPECT_LT(s.pitch, 0.0);
  EXPECT_EQ(s.roll, 0.0);
}

// Coordinate descent reaches the exhaustive search's minimum over its own grid (the same
// lattice, wide enough to hold every descent path here) on rough ground with perturbed feet.
TEST(PoseFinder, CoordinateDescentAgainstExhaustiveGrid) {
  motif::Xoshiro256 rng(21);
  const motif::HeightMap rough = map_of([](double x, double y) { return 0.02 * std::sin(20 * x) * std::cos(15 * y); });
  const motif::PoseFinderParameters params;
  int within = 0, trials = 0;
  for (int t = 0; t < 10; ++t) {
    motif::FootSet feet = stance_feet();
    for (auto& f : feet) {
      f.x() += 0.03 * (2 * rng.uniform() - 1);
      f.y() += 0.02 * (2 * rng.uniform() - 1);
      f.z() = rough.height(f.head<2>()) + 0.03 * (2 * rng.uniform() - 1);
    }
    const motif::BodyPose cd = motif::find_pose(dog, rough, feet, 0.0, params);
    if (!cd.reachable) continue;
    ++trials;
    double best = std::numeric_limits<double>::infinity();
    motif::BodyPose trial = cd;
    const double z0 = 0.25 * (feet[0].z() + feet[1].z() + feet[2].z() + feet[3].z()) + motif::LittleDog::nominal_height;
    for (int kz = -8; kz <= 8; ++kz)
      for (int kr = -5; kr <= 5; ++kr)
        for (int kp = -5; kp <= 5; ++kp)
          for (int ky = -4; ky <= 4; ++ky) {
            trial.position.z() = z0 + kz * params.z_step;
            trial.roll = kr * params.angle_step;
            trial.pitch = kp * params.angle_step;
            trial.yaw = ky * params.angle_step;
            best = std::min(best, motif::detail::pose_cost(dog, rough, feet, trial, params));
          }
    EXPECT_GE(cd.cost, best - 1e-12) << "the descent left the grid: z " << cd.position.z() - z0 << " roll " << cd.roll
                                     << " pitch " << cd.pitch << " yaw " << cd.yaw;
    if (cd.cost <= best * 1.05 + 1e-9) ++within;
    EXPECT_LT(cd.evaluations, 100);
  }
  EXPECT_GE(trials, 8);
  EXPECT_GE(within, trials - 1);  // a local search: at most one miss by more than 5%
}

TEST(PoseFeatures, OnFlatGroundByHand) {
  const motif::HeightMap flat = map_of([](double, double) { return 0.0; });
  const motif::FootSet cur = stance_feet();
  const Leg swing = Leg::LeftFront;
  const Eigen::Vector3d cand = cur[0] + Eigen::Vector3d(0.05, 0.01, 0.0);
  Features f;
  motif::BodyPose pose;
  ASSERT_TRUE(motif::pose_features(dog, flat, cur, swing, cand, 0.0, f, {}, &pose));
  EXPECT_NEAR(f(at("progress")), 0.05, 1e-12);
  EXPECT_NEAR(f(at("lateral_step")), 0.01, 1e-12);
  for (const char* zero :
       {"step_up", "step_down", "foot_height_spread", "height_above_others", "body_roll", "body_pitch", "yaw_offset"})
    EXPECT_EQ(f(at(zero)), 0.0) << zero;
  // After LF comes RH in the gait (LH, LF, RH, RF): the next support is LF (moved), RF, LH.
  motif::FootSet feet = cur;
  feet[0] = cand;
  auto heron = [](Eigen::Vector2d a, Eigen::Vector2d b, Eigen::Vector2d c) {
    const double x = (b - a).norm(), y = (c - b).norm(), z = (a - c).norm(), s = 0.5 * (x + y + z);
    return std::sqrt(s * (s - x) * (s - y) * (s - z)) / s;  // area / semi-perimeter
  };
  EXPECT_NEAR(f(at("support_inradius_next")), heron(feet[0].head<2>(), feet[1].head<2>(), feet[2].head<2>()), 1e-12);
  // After RH comes RF: the support without RF is LF, LH, RH.
  EXPECT_NEAR(f(at("support_inradius_after")), heron(feet[0].head<2>(), feet[2].head<2>(), feet[3].head<2>()), 1e-12);
  // The body centre's margin inside LF-RF-LH: the nearest of the three edges.
  auto line_distance = [](Eigen::Vector2d p, Eigen::Vector2d a, Eigen::Vector2d b) {
    const Eigen::Vector2d e = (b - a).normalized(), w = p - a;
    return std::abs(e.x() * w.y() - e.y() * w.x());
  };
  const Eigen::Vector2d c = pose.position.head<2>();
  EXPECT_NEAR(c.x(), 0.25 * (feet[0] + feet[1] + feet[2] + feet[3]).x(), 1e-12);
  const double m = std::min({line_distance(c, feet[0].head<2>(), feet[1].head<2>()),
                             line_distance(c, feet[1].head<2>(), feet[2].head<2>()),
                             line_distance(c, feet[2].head<2>(), feet[0].head<2>())});
  EXPECT_NEAR(f(at("com_margin_next")), m, 1e-12);  // inside: positive
  // The quadrilateral LF, LH, RH, RF by the shoelace formula.
  const std::array<Eigen::Vector3d, 4> quad = {feet[0], feet[2], feet[3], feet[1]};
  double sh = 0.0;
  for (int k = 0; k < 4; ++k) sh += quad[k].x() * quad[(k + 1) % 4].y() - quad[(k + 1) % 4].x() * quad[k].y();
  EXPECT_NEAR(f(at("support_area")), 0.5 * std::abs(sh), 1e-12);
  EXPECT_NEAR(f(at("body_clearance")), pose.position.z() - 0.025, 1e-12);
  EXPECT_NEAR(f(at("body_height")), pose.position.z(), 1e-12);
  EXPECT_NEAR(f(at("pose_cost")), pose.cost, 1e-12);
  // Knee height of the swing leg (flat ground: clearance = height), by forward kinematics.
  motif::ChainData<3> d;
  motif::forward_kinematics(dog.chain(swing), Eigen::Vector3d(pose.joints.segment<3>(0)), d);
  EXPECT_NEAR(f(at("knee_clearance")), (pose.position + d.origin[2]).z(), 1e-12);
  double margin = 1e9;
  for (Leg l : motif::robots::all_legs)
    for (int j = 0; j < 3; ++j) {
      const double q = pose.joints(3 * static_cast<int>(l) + j);
      margin = std::min({margin, q - dog.chain(l).lower(j), dog.chain(l).upper(j) - q});
    }
  EXPECT_NEAR(f(at("joint_limit_margin")), margin, 1e-12);
  EXPECT_NEAR(f(at("foot_separation")),
              std::min({(cand - feet[1]).head<2>().norm(), (cand - feet[2]).head<2>().norm(),
                        (cand - feet[3]).head<2>().norm()}),
              1e-12);
  EXPECT_GT(f(at("min_leg_extension")), 0.3);
  EXPECT_LE(f(at("min_leg_extension")), f(at("swing_leg_extension")));
  EXPECT_LE(f(at("swing_leg_extension")), f(at("max_leg_extension")));
  EXPECT_LT(f(at("max_leg_extension")), 1.0);
  EXPECT_LT(f(at("nominal_offset")), 0.06);
}

TEST(PoseFeatures, AStepUpAndAWallUnderTheShin) {
  const motif::FootSet cur = stance_feet();
  const Eigen::Vector3d lf = cur[0];
  // A 4 cm block under a candidate 3 cm ahead of the left front foot.
  const motif::HeightMap block = map_of([&](double x, double y) {
    return std::abs(x - lf.x() - 0.03) < 0.02 && std::abs(y - lf.y()) < 0.02 ? 0.04 : 0.0;
  });
  Features f;
  ASSERT_TRUE(motif::pose_features(dog, block, cur, Leg::LeftFront, lf + Eigen::Vector3d(0.03, 0.0, 0.04), 0.0, f));
  EXPECT_NEAR(f(at("step_up")), 0.04, 1e-12);
  EXPECT_EQ(f(at("step_down")), 0.0);
  EXPECT_NEAR(f(at("foot_height_spread")), 0.04, 1e-12);
  EXPECT_NEAR(f(at("height_above_others")), 0.04, 1e-12);
  // The front shin runs back and up from the foot (the front knee is 3 cm behind it): a 4 cm
  // wall 0.5-1.5 cm behind the foot is under it.
  const motif::HeightMap flat = map_of([](double, double) { return 0.0; });
  const motif::HeightMap wall =
      map_of([&](double x, double) { return x < lf.x() - 0.005 && x > lf.x() - 0.015 ? 0.04 : 0.0; });
  Features on_flat, at_wall;
  ASSERT_TRUE(motif::pose_features(dog, flat, cur, Leg::LeftFront, lf, 0.0, on_flat));
  ASSERT_TRUE(motif::pose_features(dog, wall, cur, Leg::LeftFront, lf, 0.0, at_wall));
  EXPECT_LT(at_wall(at("shin_clearance")), on_flat(at("shin_clearance")) - 0.03);
  EXPECT_LE(at_wall(at("min_shin_clearance")), at_wall(at("shin_clearance")));
  EXPECT_GT(on_flat(at("shin_clearance")), 0.0);
}

TEST(PoseFeatures, UnreachableAndBadInput) {
  const motif::HeightMap flat = map_of([](double, double) { return 0.0; });
  const motif::FootSet cur = stance_feet();
  Features f = Features::Constant(7.0);
  EXPECT_FALSE(motif::pose_features(dog, flat, cur, Leg::LeftFront, cur[0] + Eigen::Vector3d(0.2, 0.1, 0), 0.0, f));
  EXPECT_EQ(f, Features::Constant(7.0));  // untouched
  EXPECT_THROW(motif::pose_features(dog, flat, cur, Leg::LeftFront, Eigen::Vector3d(std::nan(""), 0, 0), 0.0, f),
               std::invalid_argument);
  Eigen::VectorXd small(5);
  EXPECT_THROW(motif::pose_features(dog, flat, cur, Leg::LeftFront, cur[0], 0.0, small), std::invalid_argument);
  motif::PoseFinderParameters bad;
  bad.z_step = 0.0;
  EXPECT_THROW(motif::find_pose(dog, flat, cur, 0.0, bad), std::invalid_argument);
  EXPECT_THROW(motif::find_pose(dog, flat, cur, std::nan(""), {}), std::invalid_argument);
  EXPECT_EQ(motif::pose_feature_names().size(), 26u);
  EXPECT_EQ(at("foot_separation"), 25);
}

// The in-centre is the point farthest inside a triangle: at the in-radius from every edge,
// and no point of a fine grid over the triangle is farther inside (brute force).
TEST(PoseFeatures, TheInCentreIsTheDeepestPoint) {
  motif::Xoshiro256 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d a(rng.uniform(), rng.uniform()), b(rng.uniform(), rng.uniform()),
        c(rng.uniform(), rng.uniform());
    const double r = motif::detail::inradius(a, b, c);
    const Eigen::Vector2d i = motif::detail::incentre(a, b, c);
    EXPECT_NEAR(motif::detail::triangle_margin(i, a, b, c), r, 1e-12);
    double best = -1.0;
    for (int u = 0; u <= 200; ++u)
      for (int v = 0; u + v <= 200; ++v) {
        const Eigen::Vector2d p = a + (b - a) * (u / 200.0) + (c - a) * (v / 200.0);
        best = std::max(best, motif::detail::triangle_margin(p, a, b, c));
      }
    EXPECT_LE(best, r + 1e-12);
    EXPECT_GT(best, r - 0.01);
  }
  // Degenerate: the centroid, and no division by zero.
  const Eigen::Vector2d p(1.0, 2.0);
  EXPECT_EQ(motif::detail::incentre(p, p, p), p);
}

}  // namespace
