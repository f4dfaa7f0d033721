// LittleDog standing in MuJoCo under the 400 Hz joint PD and the 100 Hz stance feed-forward
// (examples/littledog_sim.hpp): 10 s still on a flat board drift below 2 mm (issue 14), the
// feet carry the weight, the same run twice is bit-identical, and bad input is named.
#include <gtest/gtest.h>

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
  c.pd_rate = 300.0;  // 2000 Hz steps do not divide into 300 Hz
  EXPECT_NE(message([&] { sim::LittleDogSim(model_file, flat(), area, c); }).find("control.pd_rate"),
            std::string::npos);
}

}  // namespace
