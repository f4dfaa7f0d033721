// LittleDog standing in MuJoCo under the 400 Hz joint PD and the 100 Hz stance feed-forward
// (examples/littledog_sim.hpp): 10 s still on a flat board drift below 2 mm (issue 14), the
// feet carry the weight, the same run twice is bit-identical, and bad input is named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <motif/geometry/terrain.hpp>
#include <string>

#include "littledog_sim.hpp"

namespace {

namespace sim = motif::examples::sim;
using motif::robots::Leg;
using motif::robots::LittleDog;

const std::string model_file = std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml";
const Eigen::AlignedBox2d area(Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(0.5, 0.5));

motif::TerrainScene flat() {
  motif::TerrainScene s;
  motif::add_board(s, area);
  return s;
}

sim::Joints12 stance() {
  const LittleDog dog = motif::robots::littledog();
  sim::Joints12 q;
  for (Leg l : motif::robots::all_legs) q.segment<3>(3 * static_cast<int>(l)) = dog.stance(l);
  return q;
}

sim::LittleDogSim standing() {
  sim::LittleDogSim s(model_file, flat(), area);
  s.reset(Eigen::Vector3d(0, 0, LittleDog::nominal_height + 0.002), Eigen::Quaterniond::Identity(), stance());
  s.command(stance(), {true, true, true, true});
  return s;
}

TEST(LittleDogSim, StandsStillForTenSecondsWithinTwoMillimetres) {
  sim::LittleDogSim s = standing();
  s.run(1.0);  // settle onto the feet
  const Eigen::Vector3d p0 = s.body_position();
  const Eigen::Quaterniond r0 = s.body_rotation();
  std::array<Eigen::Vector3d, 4> feet0;
  for (Leg l : motif::robots::all_legs) feet0[static_cast<std::size_t>(l)] = s.foot_position(l);
  double drift = 0.0, slip = 0.0;
  for (int k = 0; k < 100; ++k) {
    s.run(0.1);
    drift = std::max(drift, (s.body_position() - p0).norm());
    for (Leg l : motif::robots::all_legs)
      slip = std::max(slip, (s.foot_position(l) - feet0[static_cast<std::size_t>(l)]).head<2>().norm());
  }
  EXPECT_NEAR(s.time(), 11.0, 1e-9);
  EXPECT_LT(drift, 0.002);
  EXPECT_LT(s.body_rotation().angularDistance(r0), 0.01);
  EXPECT_LT(slip, 0.001);
  // At its nominal height above the ground (the stance's soles are 0.146 m below the body),
  // within the PD's sag and the contact's give.
  EXPECT_NEAR(s.body_position().z(), LittleDog::nominal_height, 0.002);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (Leg l : motif::robots::all_legs) total += s.foot_force(l);
  const double weight = mj_getTotalmass(s.model()) * 9.81;
  EXPECT_NEAR(total.z(), weight, 0.01 * weight);
  EXPECT_LT(s.peak_torque(), 3.0);  // within the motors' assumed limits
  std::printf("drift %.3g mm, slip %.3g mm, height %.4f m, peak torque %.3f N m\n", 1e3 * drift, 1e3 * slip,
              s.body_position().z(), s.peak_torque());
}

// Standing in a V-shaped valley (two boards tilted 20 degrees about x, meeting under the body):
// the least-norm force distribution asks each foot for a vertical force, a third of it along
// the tilted contact (sin 20 = 0.34); weighting the forces along each contact
// (control.tangential_weight) leans them towards their contact normals, which here can
// carry the weight together (the horizontal parts cancel).
double tangential_share_in_a_valley(const sim::LittleDogControl& c) {
  constexpr double tilt = 20.0 * 3.14159265358979 / 180.0;
  motif::TerrainScene scene;
  for (double side : {1.0, -1.0}) {
    motif::TerrainBox b;
    b.half_extents = Eigen::Vector3d(0.5, 0.25, 0.05);
    b.rotation = Eigen::AngleAxisd(side * tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
    // The box's top face passes through the line y = 0, z = 0.
    b.centre = b.rotation * Eigen::Vector3d(0.0, side * 0.25, -0.05);
    scene.boxes.push_back(b);
  }
  sim::LittleDogSim s(model_file, scene, area, c);
  const LittleDog dog = motif::robots::littledog();
  Eigen::Vector3d body(0.0, 0.0, 0.0);
  std::array<Eigen::Vector3d, 4> feet;
  for (Leg l : motif::robots::all_legs) {
    Eigen::Vector3d f = dog.foot_position(l, dog.stance(l));
    // The sphere touching the tilted plane: its centre r above it along the normal.
    f.z() = std::abs(f.y()) * std::tan(tilt) + LittleDog::foot_radius / std::cos(tilt);
    feet[static_cast<std::size_t>(l)] = f;
    body.z() += f.z() / 4.0;
  }
  body.z() += LittleDog::nominal_height + 0.001;
  sim::Joints12 q = stance();
  for (Leg l : motif::robots::all_legs) {
    Eigen::Vector3d qi;
    EXPECT_TRUE(
        motif::robots::nearest_leg_solution(dog, l, feet[static_cast<std::size_t>(l)] - body, dog.stance(l), qi));
    q.segment<3>(3 * static_cast<int>(l)) = qi;
  }
  s.reset(body, Eigen::Quaterniond::Identity(), q);
  s.command(q, {true, true, true, true});
  s.run(1.0);
  double tangential = 0.0, total = 0.0;
  for (Leg l : motif::robots::all_legs) {
    const Eigen::Vector3d f = s.foot_force(l), n = s.foot_contact_normal(l);
    EXPECT_NEAR(n.z(), std::cos(tilt), 0.01);  // the boards' normals
    tangential += (f - f.dot(n) * n).norm();
    total += f.norm();
  }
  EXPECT_LT((s.body_position() - body).norm(), 0.01);  // still standing
  return tangential / total;
}
double tangential_share_in_a_valley(double tangential_weight) {
  sim::LittleDogControl c;
  c.tangential_weight = tangential_weight;
  return tangential_share_in_a_valley(c);
}
// Inverse dynamics with the stance legs' joint PD off: only the model-based torques hold the body.
sim::LittleDogControl inverse_dynamics_alone() {
  sim::LittleDogControl c;
  c.inverse_dynamics = true;
  c.ff_rate = 400.0;
  c.stance_kp = 0.0;
  c.stance_kd = 0.0;
  return c;
}

TEST(LittleDogSim, WeightingTangentialForcesLeansTheFeetOnTheirNormals) {
  const double plain = tangential_share_in_a_valley(0.0), weighted = tangential_share_in_a_valley(10.0);
  std::printf("tangential share of the foot forces in a 20 degree valley: %.3f plain, %.3f weighted\n", plain,
              weighted);
  EXPECT_LT(weighted, 0.5 * plain);
}

// With no joint PD on the stance legs, the floating-base inverse dynamics alone must carry the
// body (a wrong frame or sign in M qdd + h - Jc' f drops it), hold it still and move it to a
// new reference.
TEST(LittleDogSim, InverseDynamicsAloneHoldsTheBodyAndMovesItToItsReference) {
  sim::LittleDogSim s(model_file, flat(), area, inverse_dynamics_alone());
  s.reset(Eigen::Vector3d(0, 0, LittleDog::nominal_height + 0.002), Eigen::Quaterniond::Identity(), stance());
  s.command(stance(), {true, true, true, true});
  s.run(1.0);
  const Eigen::Vector3d p0 = s.body_position();
  double drift = 0.0;
  for (int k = 0; k < 100; ++k) {
    s.run(0.1);
    drift = std::max(drift, (s.body_position() - p0).norm());
  }
  EXPECT_LT(drift, 0.002);
  EXPECT_NEAR(s.body_position().z(), LittleDog::nominal_height + 0.002, 0.003);
  sim::BodyReference to;
  to.position = p0 + Eigen::Vector3d(0.01, -0.005, -0.01);
  s.command(stance(), {true, true, true, true}, to);
  s.run(2.0);
  const Eigen::Vector3d miss = s.body_position() - to.position;
  EXPECT_LT(miss.norm(), 0.002);
  EXPECT_LT(s.peak_torque(), 3.0);
  std::printf("inverse dynamics alone: drift %.3f mm standing, %.2f mm from a reference moved by 1.5 cm\n", 1e3 * drift,
              1e3 * miss.norm());
}

// In the 20 degree valley a vertical force leans 0.34 along each contact (tan 20 = 0.36): with
// pyramids of 0.2 the forces must lean onto the normals, with 1.0 they need not.
TEST(LittleDogSim, InverseDynamicsKeepsTheFeetInsideTheirFrictionPyramids) {
  sim::LittleDogControl tight = inverse_dynamics_alone(), loose = inverse_dynamics_alone();
  tight.friction = 0.2;
  loose.friction = 1.0;
  const double a = tangential_share_in_a_valley(tight), b = tangential_share_in_a_valley(loose);
  std::printf("tangential share in the valley under inverse dynamics: %.3f (pyramid 0.2), %.3f (1.0)\n", a, b);
  EXPECT_LT(a, 0.2);
  EXPECT_GT(b, 0.3);
}

// Standing with one foot on a 1 cm block that the joint targets know nothing of (the seed's
// "unperceived obstacle"): with stiff legs the body rocks onto the diagonal through that foot,
// which then carries far more than the static distribution asks. Force P control gives way
// there and pushes down elsewhere, so that the measured forces move towards the expected ones.
struct BlockStand {
  double force_error;  // sum over the feet of |expected - measured| (N), after settling
  double tilt;         // body roll and pitch (rad)
  double peak_torque;
};
BlockStand stand_on_a_block(double force_kp) {
  constexpr double h = 0.01;
  const LittleDog dog = motif::robots::littledog();
  motif::TerrainScene scene = flat();
  const Eigen::Vector3d lf = dog.foot_position(Leg::LeftFront, dog.stance(Leg::LeftFront));
  motif::TerrainBox block;
  block.half_extents = Eigen::Vector3d(0.03, 0.03, 0.5 * h);
  block.centre = Eigen::Vector3d(lf.x(), lf.y(), 0.5 * h);
  scene.boxes.push_back(block);
  sim::LittleDogControl c;
  c.force_kp = force_kp;
  sim::LittleDogSim s(model_file, scene, area, c);
  s.reset(Eigen::Vector3d(0, 0, LittleDog::nominal_height + 0.5 * h + 0.002), Eigen::Quaterniond::Identity(), stance());
  s.command(stance(), {true, true, true, true});
  s.run(2.0);
  BlockStand out{0.0, 0.0, 0.0};
  for (Leg l : motif::robots::all_legs) out.force_error += (s.expected_foot_force(l) - s.foot_force(l)).norm();
  const Eigen::Vector3d up = s.body_rotation() * Eigen::Vector3d::UnitZ();
  out.tilt = std::acos(std::clamp(up.z(), -1.0, 1.0));
  out.peak_torque = s.peak_torque();
  return out;
}

TEST(LittleDogSim, ForceControlSharesTheWeightOverAnUnperceivedBlock) {
  // 0.5: at 1.0 the loop through the contacts oscillates at 400 Hz (peak torque 4.4 N m).
  const BlockStand off = stand_on_a_block(0.0), on = stand_on_a_block(0.5);
  std::printf(
      "one foot on an unperceived 1 cm block: force error %.2f N without force control, %.2f N with; "
      "tilt %.4f / %.4f rad; peak torque %.2f / %.2f N m\n",
      off.force_error, on.force_error, off.tilt, on.tilt, off.peak_torque, on.peak_torque);
  EXPECT_GT(off.force_error, 5.0);  // the stiff legs stand on a diagonal
  // A proportional loop leaves part of the error: the foot moves about force_kp times the leg's
  // compliance (1 mm/N at these gains) per newton of error, against the other legs' give.
  EXPECT_LT(on.force_error, 0.8 * off.force_error);
  EXPECT_LT(on.peak_torque, 3.0);
}

TEST(LittleDogSim, TheSameRunIsBitIdentical) {
  sim::LittleDogSim a = standing(), b = standing();
  a.run(0.5);
  b.run(0.5);
  for (int i = 0; i < a.model()->nq; ++i) EXPECT_EQ(a.data()->qpos[i], b.data()->qpos[i]) << i;
}

TEST(LittleDogSim, BadInputIsNamed) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { sim::LittleDogSim("/nonexistent/littledog.xml", flat(), area); }).find("model_file"),
            std::string::npos);
  sim::LittleDogControl c;
  c.kp = -1.0;
  EXPECT_NE(message([&] { sim::LittleDogSim(model_file, flat(), area, c); }).find("control.kp"), std::string::npos);
  c = {};
  c.tangential_weight = -1.0;
  EXPECT_NE(message([&] { sim::LittleDogSim(model_file, flat(), area, c); }).find("control.tangential_weight"),
            std::string::npos);
  c = {};
  c.friction = -0.1;
  EXPECT_NE(message([&] { sim::LittleDogSim(model_file, flat(), area, c); }).find("control.friction"),
            std::string::npos);
  c = {};
  c.force_regularisation = 0.0;
  EXPECT_NE(message([&] { sim::LittleDogSim(model_file, flat(), area, c); }).find("control.force_regularisation"),
            std::string::npos);
  c = {};
  c.force_kp = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { sim::LittleDogSim(model_file, flat(), area, c); }).find("control.force_kp"),
            std::string::npos);
  c = {};
  c.pd_rate = 300.0;  // 2000 Hz steps do not divide into 300 Hz
  EXPECT_NE(message([&] { sim::LittleDogSim(model_file, flat(), area, c); }).find("control.pd_rate"),
            std::string::npos);
}

}  // namespace
