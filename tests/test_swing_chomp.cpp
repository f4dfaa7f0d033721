// The swing CHOMP (locomotion/swing_chomp.hpp): the terrain's distance field against the
// height it came from, the quaternion derivative and the whole cost gradient against central
// differences, a swing driven through a barrier lifted clear of it (checked exactly against
// the 1 mm map), the project hook's invariants, and bad input.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/footstep_planner.hpp>
#include <motif/locomotion/swing_chomp.hpp>
#include <motif/locomotion/swing_trajectory.hpp>

#include "message_of.hpp"

namespace {

using motif::Index;
using motif::Leg;

const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.25), Eigen::Vector2d(0.6, 0.25));

motif::HeightMap barrier_map(double x, double thickness, double height) {
  motif::TerrainScene s;
  motif::add_barrier(s, area, x, thickness, height);
  return motif::rasterise(s, area, 0.001);
}

// One swing of `leg` from its stance foothold `length` forward over `map`: the task, the
// body poses at lift-off and touch-down, a straight foot path `lift` above the chord.
struct Swing {
  motif::SwingTask task;
  motif::BodyPose start, goal;
  motif::SwingPath path;
};

Swing make_swing(const motif::LittleDog& dog, const motif::HeightMap& map, Leg leg, double length, double lift,
                 double duration = 0.4, double dt = 0.01) {
  Swing s;
  s.task.leg = leg;
  s.task.feet = motif::stance_footholds(dog, map, {0.2, 0.0});
  motif::FootSet after = s.task.feet;
  Eigen::Vector3d& f = after[static_cast<std::size_t>(leg)];
  f.x() += length;
  f.z() = map.height(f.head<2>());
  s.start = motif::find_pose(dog, map, s.task.feet, 0.0);
  s.goal = motif::find_pose(dog, map, after, 0.0);
  const Eigen::Vector3d r(0, 0, motif::LittleDog::foot_radius);
  const Eigen::Vector3d a = s.task.feet[static_cast<std::size_t>(leg)] + r, b = f + r;
  Eigen::MatrixXd pts(3, 3);
  pts.row(0) = a.transpose();
  pts.row(1) = (0.5 * (a + b) + Eigen::Vector3d(0, 0, lift)).transpose();
  pts.row(2) = b.transpose();
  s.path.waypoints = {a, 0.5 * (a + b), b};
  s.path.spline = motif::min_acceleration_spline({0.0, 0.5 * duration, duration}, pts, motif::SplineEnd::at_rest(3),
                                                 motif::SplineEnd::at_rest(3));
  const int cols = static_cast<int>(std::lround(duration / dt)) + 1;
  s.task.body_xy.resize(2, cols);
  for (int t = 0; t < cols; ++t) {
    const double u = double(t) / (cols - 1);
    s.task.body_xy.col(t) = (1 - u) * s.start.position.head<2>() + u * s.goal.position.head<2>();
  }
  return s;
}

TEST(TerrainDistanceField, MatchesTheHeightAboveFlatGroundAndIsNegativeInside) {
  const motif::HeightMap map = barrier_map(0.3, 0.04, 0.05);
  const motif::SignedDistanceField f = motif::terrain_distance_field(map, area);
  // Above the board, far from the barrier: the height above the ground (to the voxels' size).
  for (double z : {0.01, 0.03, 0.08}) EXPECT_NEAR(f.distance(Eigen::Vector3d(0.1, 0.0, z)), z, 0.0051) << z;
  // Above the barrier's top, and inside it.
  EXPECT_NEAR(f.distance(Eigen::Vector3d(0.3, 0.0, 0.07)), 0.02, 0.0051);
  EXPECT_LT(f.distance(Eigen::Vector3d(0.3, 0.0, 0.03)), -0.01);
  // Beside the barrier at mid height: the horizontal distance to its face.
  EXPECT_NEAR(f.distance(Eigen::Vector3d(0.26, 0.0, 0.04)), 0.02, 0.0051);
  EXPECT_NE(
      motif::test::message_of([&] { (void)motif::terrain_distance_field(map, Eigen::AlignedBox2d()); }).find("area"),
      std::string::npos);
}

TEST(SwingChomp, QuaternionRotationJacobianMatchesCentralDifferences) {
  motif::Xoshiro256 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Vector4d q;
    Eigen::Vector3d v;
    for (int i = 0; i < 4; ++i) q(i) = motif::detail::uniform_in(rng, -1.0, 1.0);
    for (int i = 0; i < 3; ++i) v(i) = motif::detail::uniform_in(rng, -0.2, 0.2);
    const auto f = [&](const Eigen::Vector4d& p) { return motif::detail::quaternion_rotate(p.normalized(), v); };
    const Eigen::Matrix<double, 3, 4> j = motif::detail::quaternion_rotate_jacobian(q, v);
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      Eigen::Vector4d up = q, down = q;
      up(i) += h;
      down(i) -= h;
      const Eigen::Vector3d fd = (f(up) - f(down)) / (2 * h);
      EXPECT_LE((fd - j.col(i)).norm(), 1e-7 * (1 + fd.norm())) << trial << " " << i;
    }
    // And the rotation is Eigen's.
    const Eigen::Vector4d u = q.normalized();
    EXPECT_LE((motif::detail::quaternion_rotate(u, v) - Eigen::Quaterniond(u(0), u(1), u(2), u(3)) * v).norm(), 1e-14);
  }
}

TEST(SwingChomp, CostGradientMatchesCentralDifferences) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = barrier_map(0.31, 0.02, 0.03);
  const motif::SignedDistanceField field = motif::terrain_distance_field(map, area);
  for (Leg leg : {Leg::LeftFront, Leg::RightHind}) {
    Swing s = make_swing(dog, map, leg, 0.08, 0.02);
    if (leg == Leg::RightHind) s = make_swing(dog, map, leg, 0.08, 0.02);
    motif::Trajectory<8> x;
    int unreachable = 0;
    ASSERT_TRUE(motif::initial_swing_configurations(dog, s.task, s.path, s.start, s.goal, 0.01, x, unreachable));
    // Move the body off its blend and the quaternion off unit norm, so that every term and
    // every derivative path is exercised; a stance foot out of reach too.
    motif::Xoshiro256 rng(5);
    for (Index t = 1; t + 1 < x.cols(); ++t) {
      x(3, t) += motif::detail::uniform_in(rng, -0.01, 0.03);
      for (int i = 4; i < 8; ++i) x(i, t) *= 1.0 + motif::detail::uniform_in(rng, -0.1, 0.1);
    }
    motif::SwingChompParameters p;
    p.reach = 0.14;  // so that the reach term is active
    const motif::SwingCost cost(dog, field, s.task, x, p);
    auto ws = cost.make_workspace();
    motif::Trajectory<8> g(8, x.cols());
    const double total = cost.gradient(x, 0.01, g, ws);
    Eigen::VectorXd per(x.cols());
    cost.evaluate(x, 0.01, per, ws);
    EXPECT_NEAR(total, per.sum(), 1e-12 * std::max(1.0, std::abs(total)));
    EXPECT_GT(total, 0.0);
    double worst = 0.0, scale = 0.0;
    for (Index t = 1; t + 1 < x.cols(); ++t)
      for (Index d = 0; d < 8; ++d) {
        const double h = 1e-7;
        motif::Trajectory<8> up = x, down = x;
        up(d, t) += h;
        down(d, t) -= h;
        cost.evaluate(up, 0.01, per, ws);
        const double cu = per.sum();
        cost.evaluate(down, 0.01, per, ws);
        const double fd = (cu - per.sum()) / (2 * h);
        worst = std::max(worst, std::abs(fd - g(d, t)));
        scale = std::max(scale, std::abs(fd));
      }
    EXPECT_GT(scale, 0.0);
    EXPECT_LE(worst, 1e-5 * scale) << motif::robots::leg_name(leg);
  }
}

TEST(SwingChomp, LiftsASwingThroughABarrierClearOfIt) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = barrier_map(0.31, 0.02, 0.03);
  const motif::SignedDistanceField field = motif::terrain_distance_field(map, area);
  const Swing s = make_swing(dog, map, Leg::LeftFront, 0.09, 0.01);
  const motif::SwingChompResult r = motif::optimize_swing(dog, field, s.task, s.path, s.start, s.goal);
  ASSERT_TRUE(r.status == motif::Status::Converged || r.status == motif::Status::MaxIterations)
      << motif::to_string(r.status);
  const double before = motif::swing_clearance(dog, map, s.task, r.initial);
  const double after = motif::swing_clearance(dog, map, s.task, r.trajectory);
  EXPECT_LT(before, -0.005);  // the straight path runs through the barrier
  EXPECT_GT(after, 0.0) << "before " << before;
  EXPECT_LE(r.iterations, 100);
  EXPECT_LT(r.cost, r.initial_cost);
  // Endpoints kept; quaternions unit; joints within limits.
  EXPECT_EQ(r.trajectory.col(0), r.initial.col(0));
  EXPECT_EQ(r.trajectory.col(r.trajectory.cols() - 1), r.initial.col(r.initial.cols() - 1));
  const auto& c = dog.chain(Leg::LeftFront);
  for (Index t = 0; t < r.trajectory.cols(); ++t) {
    EXPECT_NEAR((r.trajectory.block<4, 1>(4, t).norm()), 1.0, 1e-12);
    for (int j = 0; j < 3; ++j) {
      EXPECT_GE(r.trajectory(j, t), c.lower(j));
      EXPECT_LE(r.trajectory(j, t), c.upper(j));
    }
  }
}

// The seed's reason for the 8-DOF virtual system: a step the leg alone cannot clear. A 10 cm
// barrier, 1 cm thick, 1.8 cm ahead of the left front foot and so almost under its hip, on
// a 12 cm step, with the planner's own hull path over it: with the body held to its blend
// (3 DOF) the leg cannot get foot and shin over the barrier from where the hip is, even
// with 20 times the iterations; the 8-DOF CHOMP raises the body about a centimetre and
// clears it. (The whole neighbourhood, 9-11 cm barriers at 15-20% of 12-13 cm steps,
// behaves the same; docs/quadruped_planner.md.)
TEST(SwingChomp, ADesignedStepThatOnlyTheBodyDegreesOfFreedomClear) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap flat = barrier_map(0.59, 0.001, 0.001);
  const double length = 0.12;
  Swing s = make_swing(dog, flat, Leg::LeftFront, length, 0.0);
  const Eigen::Vector3d foot = s.task.feet[std::size_t(Leg::LeftFront)];
  const motif::HeightMap map = barrier_map(foot.x() + 0.15 * length, 0.01, 0.10);
  ASSERT_LT(map.height(foot.head<2>()), 1e-9);
  ASSERT_LT(map.height(Eigen::Vector2d(foot.x() + length, foot.y())), 1e-9);
  const motif::SignedDistanceField field = motif::terrain_distance_field(map, area);
  const Eigen::Vector3d a = foot + Eigen::Vector3d(0, 0, motif::LittleDog::foot_radius);
  s.path = motif::initial_swing(map, a, a + Eigen::Vector3d(length, 0, 0), 0.4);

  motif::SwingChompParameters leg_only;
  leg_only.move_body = false;
  motif::SwingChompParameters leg_only_long = leg_only;
  leg_only_long.max_iterations = 2000;
  leg_only_long.cost_tolerance = 1e-12;
  const motif::SwingChompResult eight = motif::optimize_swing(dog, field, s.task, s.path, s.start, s.goal);
  const motif::SwingChompResult three = motif::optimize_swing(dog, field, s.task, s.path, s.start, s.goal, leg_only);
  const motif::SwingChompResult three_long =
      motif::optimize_swing(dog, field, s.task, s.path, s.start, s.goal, leg_only_long);
  ASSERT_NE(eight.status, motif::Status::Infeasible);
  ASSERT_NE(three.status, motif::Status::Infeasible);
  EXPECT_GT(three_long.iterations, 100);

  // Both ends out of the terrain (the feet on it): the difference lies in between.
  for (Index t : {Index(0), eight.trajectory.cols() - 1}) {
    const Eigen::Vector4d q = eight.trajectory.block<4, 1>(4, t);
    const Eigen::Vector3d base(s.task.body_xy(0, t), s.task.body_xy(1, t),
                               motif::swing_row::height_unit * eight.trajectory(3, t));
    EXPECT_GT(motif::leg_terrain_clearance(dog, map, Leg::LeftFront, base,
                                           Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix(),
                                           eight.trajectory.block<3, 1>(0, t)),
              -1e-9)
        << "t = " << t;
  }
  const double with_body = motif::swing_clearance(dog, map, s.task, eight.trajectory);
  const double leg_alone = motif::swing_clearance(dog, map, s.task, three.trajectory);
  const double leg_alone_long = motif::swing_clearance(dog, map, s.task, three_long.trajectory);
  EXPECT_GT(with_body, 0.0);
  EXPECT_LT(leg_alone, -0.01);
  EXPECT_LT(leg_alone_long, -0.01);
  double raised = 0.0;
  for (Index t = 0; t < eight.trajectory.cols(); ++t)
    raised = std::max(raised, motif::swing_row::height_unit * (eight.trajectory(3, t) - eight.initial(3, t)));
  EXPECT_GT(raised, 0.005) << "the body's height is what clears it";
  EXPECT_EQ(three.trajectory.block(3, 0, 5, three.trajectory.cols()),
            three.initial.block(3, 0, 5, three.initial.cols()));
}

TEST(SwingChomp, BadInputIsNamed) {
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::HeightMap map = barrier_map(0.31, 0.02, 0.03);
  const motif::SignedDistanceField field = motif::terrain_distance_field(map, area);
  Swing s = make_swing(dog, map, Leg::LeftFront, 0.09, 0.01);
  motif::SwingChompParameters p;
  p.dt = 0.0;
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::optimize_swing(dog, field, s.task, s.path, s.start, s.goal, p);
            }).find("params.dt"),
            std::string::npos);
  Swing short_swing = s;
  short_swing.task.body_xy.conservativeResize(2, 3);
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::optimize_swing(dog, field, short_swing.task, s.path, s.start, s.goal);
            }).find("task.body_xy"),
            std::string::npos);
  Swing nan = s;
  nan.task.body_xy(0, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(motif::test::message_of([&] {
              (void)motif::optimize_swing(dog, field, nan.task, s.path, s.start, s.goal);
            }).find("task.body_xy"),
            std::string::npos);
  // A foothold out of reach: a status, not a throw.
  Swing far = s;
  far.task.body_xy(0, far.task.body_xy.cols() - 1) += 0.5;
  EXPECT_EQ(motif::optimize_swing(dog, field, far.task, s.path, s.start, far.goal).status, motif::Status::Infeasible);
}

}  // namespace
