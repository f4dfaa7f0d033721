// The viewer's scene files (examples/viewer_scene.hpp, examples/mujoco_scene.hpp): bad scenes
// are refused naming the field, and a MuJoCo model's scene puts every shape where MuJoCo puts
// its geom (geom_xpos, geom_xmat after mj_kinematics) and every height-field vertex on the
// surface that MuJoCo's own ray cast finds.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <motif/core/random.hpp>
#include <sstream>
#include <string>

#include "message_of.hpp"
#include "mujoco_hand.hpp"
#include "mujoco_scene.hpp"
#include "mujoco_terrain.hpp"
#include "terrain_classes.hpp"
#include "viewer_scene.hpp"

namespace {

namespace sim = motif::examples::sim;

viewer::Scene two_frames() {
  viewer::Scene s;
  s.title = "test";
  s.follow = "a";
  s.fixed.push_back(viewer::Shape::box(Eigen::Vector3d(1, 1, 0.1), Eigen::Vector3d::Zero(), {1, 1, 1, 1}));
  s.bodies.push_back({"a", {viewer::Shape::sphere(0.1, Eigen::Vector3d::Zero(), {1, 0, 0, 1})}});
  s.add_frame(0.0, {viewer::Pose{}});
  s.add_frame(0.1, {viewer::Pose{Eigen::Vector3d(0.2, 0, 0), Eigen::Quaterniond::Identity()}});
  s.overlays.push_back({"path", "line", {0, 0, 1, 1}, 0.0, {{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()}}});
  return s;
}

TEST(ViewerScene, WritesAValidSceneAndRefusesBadOnesNamingTheField) {
  std::ostringstream os;
  two_frames().write(os);
  EXPECT_NE(os.str().find("\"format\": \"motif-scene/1\""), std::string::npos);
  EXPECT_NE(os.str().find("0.2, 0, 0, 1, 0, 0, 0"), std::string::npos) << os.str();

  const auto refused = [](viewer::Scene s, const char* field) {
    std::ostringstream out;
    EXPECT_NE(motif::test::message_of([&] { s.write(out); }).find(field), std::string::npos) << field;
  };
  viewer::Scene s = two_frames();
  s.frames[1].push_back(viewer::Pose{});
  refused(s, "frames[1]");
  s = two_frames();
  s.frames[0][0].position.x() = NAN;
  refused(s, "frames[0]");
  s = two_frames();
  s.times[1] = -1.0;
  refused(s, "times");
  s = two_frames();
  s.times.pop_back();
  refused(s, "times");
  s = two_frames();
  s.bodies[0].shapes[0].type = "mesh";
  refused(s, "shape.type");
  s = two_frames();
  s.bodies[0].shapes[0].type = "heightfield";  // only fixed
  refused(s, "shape.type");
  s = two_frames();
  s.fixed[0].type = "heightfield";
  s.fixed[0].rows = s.fixed[0].cols = 2;
  s.fixed[0].heights = {0, 0, 0};
  refused(s, "shape.heights");
  s = two_frames();
  s.follow = "b";
  refused(s, "follow");
  s = two_frames();
  s.overlays[0].frames.push_back({});
  s.overlays[0].frames.push_back({});
  refused(s, "overlay.frames");
  s = two_frames();
  s.overlays[0].kind = "arrow";
  refused(s, "overlay.kind");
  s = two_frames();
  s.overlays[0].kind = "segments";
  s.overlays[0].frames[0].push_back(Eigen::Vector3d::Zero());
  refused(s, "odd segment ends");
  s = two_frames();
  s.camera_distance = -1.0;
  refused(s, "camera_distance");
}

// Rotates v by the pose's rotation and adds its position.
Eigen::Vector3d world(const viewer::Pose& p, const Eigen::Vector3d& v) {
  return p.position + p.rotation * v;
}

TEST(MujocoScene, EveryShapeSitsOnItsGeomInEveryFrame) {
  sim::ModelPtr m = sim::load_model(std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml");
  sim::DataPtr d = sim::make_data(m.get());
  sim::MujocoScene recorded(m.get(), "littledog", "body");
  ASSERT_EQ(recorded.scene().bodies.size(), 9u);  // the trunk, and per leg the shin and the foot
  motif::Xoshiro256 rng(7);
  for (int frame = 0; frame < 20; ++frame) {
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + 0.4 * (rng.uniform() - 0.5);
    mj_normalizeQuat(m.get(), d->qpos);
    mj_kinematics(m.get(), d.get());
    recorded.add_frame(d.get(), 0.1 * frame);
    const viewer::Scene& s = recorded.scene();
    // Match shapes to geoms in model order: the scene keeps MuJoCo's geom order per body.
    std::vector<std::size_t> next(s.bodies.size(), 0);
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = m->geom_bodyid[g];
      if (b == 0 || m->geom_rgba[4 * g + 3] <= 0.0f) continue;
      std::size_t slot = 0;
      while (slot < s.bodies.size() && s.bodies[slot].name != mj_id2name(m.get(), mjOBJ_BODY, b)) ++slot;
      ASSERT_LT(slot, s.bodies.size()) << "no scene body for geom " << g;
      const viewer::Shape& shape = s.bodies[slot].shapes[next[slot]++];
      const viewer::Pose& pose = s.frames.back()[slot];
      const Eigen::Vector3d want(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
      EXPECT_LT((world(pose, shape.position) - want).norm(), 1e-9) << "geom " << g;
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d->geom_xmat + 9 * g);
      EXPECT_LT(((pose.rotation * shape.rotation).toRotationMatrix() - r).norm(), 1e-9) << "geom " << g;
    }
  }
  std::ostringstream os;
  EXPECT_NO_THROW(recorded.scene().write(os));
}

TEST(MujocoScene, BonesJoinEachBodyToItsChildren) {
  sim::ModelPtr m = sim::load_model(std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml");
  sim::DataPtr d = sim::make_data(m.get());
  sim::MujocoScene recorded(m.get(), "littledog", "body", 0.01);
  for (int i = 7; i < m->nq; ++i) d->qpos[i] = 0.3 * std::sin(i);
  mj_kinematics(m.get(), d.get());
  recorded.add_frame(d.get(), 0.0);
  const viewer::Scene& s = recorded.scene();
  int bones = 0;
  for (std::size_t k = 0; k < s.bodies.size(); ++k)
    for (const viewer::Shape& c : s.bodies[k].shapes) {
      if (c.type != "capsule" || c.radius != 0.01) continue;
      ++bones;
      const Eigen::Vector3d end =
          world(s.frames[0][k], c.position + c.rotation * Eigen::Vector3d(0, 0, 0.5 * c.length));
      double nearest = 1e9;  // the far end is a child body's origin
      for (int b = 1; b < m->nbody; ++b)
        nearest =
            std::min(nearest, (end - Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2])).norm());
      EXPECT_LT(nearest, 1e-9) << s.bodies[k].name;
    }
  EXPECT_EQ(bones, 16);  // per leg: trunk-hip, hip-upper, upper-lower (the thigh), lower-foot
}

TEST(MujocoScene, HeightFieldVerticesLieOnTheSimulatedSurface) {
  const terrains::Course course = terrains::make_course(
      terrains::TerrainClass::WavyDunes, terrains::TerrainClass::WavyDunes, terrains::Split::Training, 3);
  const sim::TerrainMjcf t = sim::terrain_mjcf(course.scene, course.area);
  const std::string file = ::testing::TempDir() + "motif_viewer_scene_test.xml";
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_TRUE(f);
  std::fprintf(f, "<mujoco><asset>%s</asset><worldbody>%s</worldbody></mujoco>", t.assets.c_str(), t.geoms.c_str());
  std::fclose(f);
  sim::ModelPtr m = sim::load_model(file);
  std::remove(file.c_str());
  sim::fill_heightfields(m.get(), t);
  sim::DataPtr d = sim::make_data(m.get());
  mj_forward(m.get(), d.get());
  const sim::MujocoScene recorded(m.get(), "dunes", "");
  int fields = 0, rays = 0;
  for (const viewer::Shape& s : recorded.scene().fixed) {
    if (s.type != "heightfield") continue;
    ++fields;
    // Inner vertices (a ray on a border can miss by rounding), every 7th.
    for (int r = 1; r + 1 < s.rows; r += 7)
      for (int c = 1; c + 1 < s.cols; c += 7) {
        const mjtNum from[3] = {s.origin.x() + c * s.cell.x(), s.origin.y() + r * s.cell.y(), 2.0};
        const mjtNum down[3] = {0.0, 0.0, -1.0};
        int geom = -1;
        const double dist = mj_ray(m.get(), d.get(), from, down, nullptr, 1, -1, &geom);
        ASSERT_GE(dist, 0.0);
        if (m->geom_type[geom] != mjGEOM_HFIELD) continue;  // a box above the field
        EXPECT_NEAR(2.0 - dist, s.heights[std::size_t(r) * std::size_t(s.cols) + std::size_t(c)], 1e-6);
        ++rays;
      }
  }
  EXPECT_GT(fields, 0);
  EXPECT_GT(rays, 100);
}

}  // namespace
