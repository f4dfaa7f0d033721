// The QuadrupedModel concept (locomotion/quadruped_model.hpp), one battery over every model:
// LittleDog and `Stilt`, a minimal second quadruped written here (longer legs, no hip offset,
// a straight shin, its own analytic IK). Each model's leg IK inverts its forward kinematics;
// the whole planner (reward map, body path, footsteps, poses, body QP, swing CHOMP) walks it
// over rocks with the feet exactly on their footholds and its swings clear of the terrain.
#include <gtest/gtest.h>

#include <cmath>
#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/planning/quadruped_planner.hpp>

namespace stilt {

using motif::robots::Leg;

// A quadruped with the same joint topology as LittleDog (hip roll about x, hip pitch and knee
// about y) but its own geometry; enough of a robot for the planner and nothing more.
struct Stilt {
  static constexpr double hip_x = 0.13, hip_y = 0.06, thigh = 0.09, shin = 0.11;
  static constexpr double foot_radius = 0.011, shin_radius = 0.011, shin_length = 0.1;
  static constexpr double nominal_height = 0.163;  // body above the ground at the stance (checked below)

  std::array<motif::SerialChain<3>, 4> legs;
  std::array<Eigen::Vector3d, 4> foot;

  static double front(Leg l) { return l == Leg::LeftFront || l == Leg::RightFront ? 1.0 : -1.0; }
  static double left(Leg l) { return l == Leg::LeftFront || l == Leg::LeftHind ? 1.0 : -1.0; }
  const motif::SerialChain<3>& chain(Leg l) const { return legs[static_cast<std::size_t>(l)]; }
  Eigen::Vector3d foot_position(Leg l, const Eigen::Vector3d& q) const {
    motif::ChainData<3> d;
    motif::forward_kinematics(chain(l), q, d);
    return d.rotation[2] * foot[static_cast<std::size_t>(l)] + d.origin[2];
  }
  Eigen::Vector3d stance(Leg l) const { return Eigen::Vector3d(0.1 * left(l), 0.7 * front(l), -1.4 * front(l)); }
};

inline Stilt make_stilt() {
  Stilt s;
  for (Leg l : motif::robots::all_legs) {
    auto& c = s.legs[static_cast<std::size_t>(l)];
    c.joints[0].before.translation = Eigen::Vector3d(Stilt::front(l) * Stilt::hip_x, Stilt::left(l) * Stilt::hip_y, 0);
    c.joints[0].axis = Eigen::Vector3d::UnitX();
    c.joints[1].axis = Eigen::Vector3d::UnitY();
    c.joints[2].before.translation = Eigen::Vector3d(0, 0, -Stilt::thigh);
    c.joints[2].axis = Eigen::Vector3d::UnitY();
    s.foot[static_cast<std::size_t>(l)] = Eigen::Vector3d(0, 0, -Stilt::shin);
    for (auto& link : c.links) link.mass = 0.1;
    c.lower << -0.6, -2.5, Stilt::front(l) > 0 ? -2.8 : 0.0;
    c.upper << 0.6, 2.5, Stilt::front(l) > 0 ? 0.0 : 2.8;
  }
  return s;
}

// Roll from the foot's direction in the y-z plane (no lateral offset), then the planar
// two-link solution; of the two knee bends, the one within limits nearest `reference`.
inline bool nearest_leg_solution(const Stilt& s, Leg l, const Eigen::Vector3d& p, const Eigen::Vector3d& reference,
                                 Eigen::Vector3d& q) {
  const auto& c = s.chain(l);
  const Eigen::Vector3d v = p - c.joints[0].before.translation;
  const double w = std::hypot(v.y(), v.z()), u = -v.x(), a = Stilt::thigh, b = Stilt::shin;
  if (!(w > 0.0)) return false;
  const double roll = std::atan2(v.y(), -v.z());
  const double cos_knee = (u * u + w * w - a * a - b * b) / (2 * a * b);
  if (!(std::abs(cos_knee) <= 1.0)) return false;
  double best = std::numeric_limits<double>::infinity();
  for (double sign : {1.0, -1.0}) {
    const double knee = sign * std::acos(cos_knee);
    const double pitch = std::atan2(u, w) - std::atan2(b * std::sin(knee), a + b * std::cos(knee));
    const Eigen::Vector3d t(roll, pitch, knee);
    if ((t.array() < c.lower.array()).any() || (t.array() > c.upper.array()).any()) continue;
    const double d = (t - reference).squaredNorm();
    if (d < best) best = d, q = t;
  }
  return std::isfinite(best);
}

static_assert(motif::QuadrupedModel<Stilt>);

}  // namespace stilt

namespace {

using motif::Index;
using motif::Leg;

template <class Robot>
Robot make();
template <>
motif::LittleDog make<motif::LittleDog>() {
  return motif::robots::littledog();
}
template <>
stilt::Stilt make<stilt::Stilt>() {
  return stilt::make_stilt();
}

template <class Robot>
class QuadrupedModelBattery : public ::testing::Test {};
using Models = ::testing::Types<motif::LittleDog, stilt::Stilt>;
TYPED_TEST_SUITE(QuadrupedModelBattery, Models);

TYPED_TEST(QuadrupedModelBattery, LegInverseKinematicsInvertsTheForwardKinematics) {
  const TypeParam robot = make<TypeParam>();
  motif::Xoshiro256 rng(5);
  int solved = 0;
  for (Leg l : motif::robots::all_legs) {
    const auto& c = robot.chain(l);
    // The stance is a posture of the model: the ground under its feet nominal_height below the body.
    EXPECT_NEAR(-robot.foot_position(l, robot.stance(l)).z() + TypeParam::foot_radius, TypeParam::nominal_height,
                0.005);
    for (int k = 0; k < 50;) {
      Eigen::Vector3d q;
      for (int j = 0; j < 3; ++j) q(j) = motif::detail::uniform_in(rng, c.lower(j), c.upper(j));
      const Eigen::Vector3d p = robot.foot_position(l, q);
      // Feet below the hip: the legs' working region (above it the roll flips by half a turn).
      if (p.z() > c.joints[0].before.translation.z() - 0.03) continue;
      ++k;
      Eigen::Vector3d back;
      ASSERT_TRUE(nearest_leg_solution(robot, l, p, q, back)) << motif::robots::leg_name(l) << " " << q.transpose();
      EXPECT_LE((robot.foot_position(l, back) - p).norm(), 1e-9);
      solved += (back - q).norm() < 1e-6;  // the nearest solution to q is q itself
    }
  }
  EXPECT_GE(solved, 190);  // of 200: a few samples sit at a roll where another solution ties
}

TYPED_TEST(QuadrupedModelBattery, ThePlannerWalksItOverRocks) {
  const TypeParam robot = make<TypeParam>();
  const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(1.5, 0.3));
  motif::TerrainScene scene;
  motif::Xoshiro256 rng(12);
  motif::add_board(scene, Eigen::AlignedBox2d(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(0.45, 0.3)));
  motif::add_rock_field(scene, Eigen::AlignedBox2d(Eigen::Vector2d(0.45, -0.3), Eigen::Vector2d(1.5, 0.3)), {}, rng);
  const motif::HeightMap map = motif::rasterise(scene, area, 0.002);
  motif::QuadrupedPlanner planner(robot, motif::LinearFootholdScorer::hand_tuned());
  motif::WalkState st;
  st.feet = motif::stance_footholds(robot, map, {0.25, 0.0});
  const auto t = motif::detail::support_without(st.feet, st.next);
  st.body.position = (t[0] + t[1] + t[2]) / 3.0;
  ASSERT_EQ(planner.prepare(map, area, st.feet, {1.3, 0.0}), motif::Status::Converged);
  const double x0 = motif::feet_centroid(st.feet).x();
  int clear = 0;
  const int steps = 12;
  for (int k = 0; k < steps; ++k) {
    const motif::StepPlan plan = planner.plan_step(st);
    ASSERT_EQ(plan.status, motif::Status::Converged) << "step " << k;
    ASSERT_NE(plan.chomp.status, motif::Status::Infeasible) << "step " << k;
    // The touch-down pose puts every foot exactly on its foothold.
    const motif::FootSet after = motif::detail::feet_after_first(st.feet, plan.footsteps.steps.front());
    const Eigen::Matrix3d r = plan.touch_down.rotation();
    for (Leg l : motif::robots::all_legs) {
      const auto i = static_cast<Index>(l);
      const Eigen::Vector3d f =
          plan.touch_down.position + r * robot.foot_position(l, plan.touch_down.joints.template segment<3>(3 * i));
      EXPECT_LE((f - after[std::size_t(i)] - Eigen::Vector3d(0, 0, TypeParam::foot_radius)).norm(), 1e-6) << k;
    }
    clear += motif::swing_clearance(robot, map, plan.swing_task, plan.chomp.trajectory) >= 0.0;
    st = decltype(planner)::advance(st, plan);
  }
  EXPECT_GE(clear, steps - 1);
  EXPECT_GT(motif::feet_centroid(st.feet).x() - x0, 0.15);
}

}  // namespace
