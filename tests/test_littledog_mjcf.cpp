// examples/mujoco/littledog.xml against the library's LittleDog (robots/littledog.hpp): the
// same robot to rounding. At 1,000 random joint vectors within the limits and random body
// poses, MuJoCo's foot sites equal the model's feet, and MuJoCo's total mass and centre of
// mass equal littledog_center_of_mass; the joint limits, the contact geometry and the
// sensors are the ones the locomotion issue needs. (That the foot sensors carry the weight
// is tests/test_littledog_sim.cpp's.)
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <motif/core/random.hpp>
#include <motif/robots/littledog.hpp>
#include <string>

#include "mujoco_hand.hpp"

namespace {

using motif::robots::Leg;
using motif::robots::LittleDog;

namespace sim = motif::examples::sim;

class LittleDogMjcf : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = sim::load_model(std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml");
    data_ = sim::make_data(model_.get());
  }
  int id(mjtObj type, const std::string& name) const { return mj_name2id(model_.get(), type, name.c_str()); }
  sim::ModelPtr model_;
  sim::DataPtr data_;
  const LittleDog dog_ = motif::robots::littledog();
};

TEST_F(LittleDogMjcf, FeetMassAndCentreOfMassEqualTheLibrarysModel) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  ASSERT_EQ(m->nq, 19);  // free joint (7) + 12 leg joints, leg-major LF, RF, LH, RH
  ASSERT_EQ(m->nv, 18);
  motif::Xoshiro256 rng(14);
  double worst_foot = 0.0, worst_com = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::Matrix<double, 12, 1> q;
    for (Leg l : motif::robots::all_legs) {
      const auto& c = dog_.chain(l);
      for (int j = 0; j < 3; ++j) {
        const int i = 3 * static_cast<int>(l) + j;
        q(i) = c.lower(j) + rng.uniform() * (c.upper(j) - c.lower(j));
      }
    }
    const Eigen::Vector3d p(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform());
    const Eigen::Quaterniond r =
        Eigen::Quaterniond(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5)
            .normalized();
    for (int k = 0; k < 3; ++k) d->qpos[k] = p(k);
    d->qpos[3] = r.w(), d->qpos[4] = r.x(), d->qpos[5] = r.y(), d->qpos[6] = r.z();
    for (int i = 0; i < 12; ++i) d->qpos[7 + i] = q(i);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    const Eigen::Isometry3d pose = Eigen::Translation3d(p) * r;
    for (Leg l : motif::robots::all_legs) {
      const int site = id(mjOBJ_SITE, std::string(motif::robots::leg_name(l)) + "_foot");
      ASSERT_GE(site, 0);
      const Eigen::Vector3d expected = pose * dog_.foot_position(l, q.segment<3>(3 * static_cast<int>(l)).eval());
      const Eigen::Vector3d got(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
      worst_foot = std::max(worst_foot, (got - expected).norm());
    }
    const int body = id(mjOBJ_BODY, "body");
    const Eigen::Vector3d com(d->subtree_com[3 * body], d->subtree_com[3 * body + 1], d->subtree_com[3 * body + 2]);
    worst_com = std::max(worst_com, (com - motif::robots::littledog_center_of_mass(dog_, pose, q)).norm());
  }
  EXPECT_LT(worst_foot, 1e-9);
  EXPECT_LT(worst_com, 1e-9);
  const double mass =
      LittleDog::body_mass + 4 * (LittleDog::hip_mass + LittleDog::upper_leg_mass + LittleDog::lower_leg_mass);
  EXPECT_NEAR(mj_getTotalmass(m), mass, 1e-12);
}

TEST_F(LittleDogMjcf, LimitsGeometryActuatorsAndSensorsMatch) {
  const mjModel* m = model_.get();
  ASSERT_EQ(m->nu, 12);
  ASSERT_EQ(m->nsensor, 4);
  for (Leg l : motif::robots::all_legs) {
    const std::string n = motif::robots::leg_name(l);
    const auto& c = dog_.chain(l);
    const char* joints[3] = {"_roll", "_pitch", "_knee"};
    for (int j = 0; j < 3; ++j) {
      const int jid = id(mjOBJ_JOINT, n + joints[j]);
      ASSERT_GE(jid, 0) << n + joints[j];
      EXPECT_TRUE(m->jnt_limited[jid]);
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * jid], c.lower(j)) << n + joints[j];
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * jid + 1], c.upper(j)) << n + joints[j];
      // Actuator i drives joint i: the controller writes ctrl in the planner's joint order.
      const int a = id(mjOBJ_ACTUATOR, n + joints[j]);
      EXPECT_EQ(a, 3 * static_cast<int>(l) + j);
      EXPECT_EQ(m->actuator_trnid[2 * a], jid);
    }
    const int foot = id(mjOBJ_GEOM, n + "_foot"), shin = id(mjOBJ_GEOM, n + "_shin");
    ASSERT_GE(foot, 0);
    ASSERT_GE(shin, 0);
    EXPECT_EQ(m->geom_type[foot], mjGEOM_SPHERE);
    EXPECT_DOUBLE_EQ(m->geom_size[3 * foot], LittleDog::foot_radius);
    EXPECT_EQ(m->geom_type[shin], mjGEOM_CAPSULE);
    EXPECT_DOUBLE_EQ(m->geom_size[3 * shin], LittleDog::shin_radius);
    EXPECT_NEAR(2 * m->geom_size[3 * shin + 1], LittleDog::shin_length, 1e-12);  // half-length
    const int sensor = id(mjOBJ_SENSOR, n + "_foot_force");
    ASSERT_GE(sensor, 0);
    EXPECT_EQ(m->sensor_type[sensor], mjSENS_FORCE);
    EXPECT_EQ(m->sensor_dim[sensor], 3);
  }
}

}  // namespace
