// examples/mujoco/littledog.xml against the library's LittleDog (robots/littledog.hpp): the
// same robot to rounding. At 1,000 random joint vectors within the limits and random body
// poses, MuJoCo's foot sites equal the model's feet, and MuJoCo's total mass and centre of
// mass equal littledog_center_of_mass; the joint limits, the contact geometry and the
// sensors are the ones the locomotion issue needs.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <motif/core/random.hpp>
#include <motif/robots/littledog.hpp>
#include <string>

namespace {

using motif::robots::Leg;
using motif::robots::LittleDog;

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

class LittleDogMjcf : public ::testing::Test {
 protected:
  void SetUp() override {
    char error[1000] = "";
    model_.reset(
        mj_loadXML((std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml").c_str(), nullptr, error, sizeof error));
    ASSERT_TRUE(model_) << error;
    data_.reset(mj_makeData(model_.get()));
  }
  int id(mjtObj type, const std::string& name) const { return mj_name2id(model_.get(), type, name.c_str()); }
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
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

// On a floor, a joint PD holding the nominal stance: once at rest the four feet's force
// sensors, rotated into the world, carry the whole weight and nothing sideways.
TEST(LittleDogMjcfOnAFloor, FootSensorsCarryTheWeight) {
  std::ifstream in(std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml");
  ASSERT_TRUE(in);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t world = xml.find("<worldbody>");
  ASSERT_NE(world, std::string::npos);
  xml.insert(world + 11, "<geom type=\"plane\" size=\"1 1 0.1\" contype=\"0\" conaffinity=\"1\"/>");
  const std::string file = ::testing::TempDir() + "littledog_floor.xml";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(xml.c_str(), f);
    std::fclose(f);
  }
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> model(mj_loadXML(file.c_str(), nullptr, error, sizeof error));
  std::remove(file.c_str());
  ASSERT_TRUE(model) << error;
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
  const mjModel* m = model.get();
  mjData* d = data.get();
  const LittleDog dog = motif::robots::littledog();
  Eigen::Matrix<double, 12, 1> stance;
  for (Leg l : motif::robots::all_legs) stance.segment<3>(3 * static_cast<int>(l)) = dog.stance(l);
  d->qpos[2] = LittleDog::nominal_height + LittleDog::foot_radius + 0.005;
  for (int i = 0; i < 12; ++i) d->qpos[7 + i] = stance(i);
  for (int step = 0; step < 4000; ++step) {  // 2 s
    for (int i = 0; i < 12; ++i) d->ctrl[i] = 8.0 * (stance(i) - d->qpos[7 + i]) - 0.2 * d->qvel[6 + i];
    mj_step(m, d);
  }
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (Leg l : motif::robots::all_legs) {
    const std::string n = motif::robots::leg_name(l);
    const int sensor = mj_name2id(m, mjOBJ_SENSOR, (n + "_foot_force").c_str());
    const int site = mj_name2id(m, mjOBJ_SITE, (n + "_foot").c_str());
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d->site_xmat + 9 * site);
    total += rotation * Eigen::Map<const Eigen::Vector3d>(d->sensordata + m->sensor_adr[sensor]);
  }
  const double weight = mj_getTotalmass(m) * 9.81;
  EXPECT_NEAR(std::abs(total.z()), weight, 0.01 * weight) << total.transpose();
  EXPECT_LT(total.head<2>().norm(), 0.01 * weight) << total.transpose();
  EXPECT_LT(Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv).norm(), 1e-3);
}

}  // namespace
