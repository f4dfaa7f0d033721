// A viewer::Scene from a MuJoCo model: the world body's geoms become fixed shapes (planes as
// thin boxes, height fields as grids), every other body with a visible geom becomes a body,
// and a frame is the bodies' poses in an mjData. Shared by the PI2 tasks and LittleDog.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "viewer_scene.hpp"

namespace motif::examples::sim {

/// The model's geometry as a scene without frames; add frames with add_frame. Mesh
/// geoms are not drawn (none of the shipped models has one); transparent geoms neither.
class MujocoScene {
 public:
  /// bone_radius > 0 also draws a capsule from every body's origin to each child's (a
  /// skeleton: LittleDog's thighs have no geom of their own).
  MujocoScene(const mjModel* m, std::string title, const std::string& follow_body, double bone_radius = 0.0) {
    scene_.title = std::move(title);
    scene_.follow = follow_body;
    for (int g = 0; g < m->ngeom; ++g) {
      viewer::Shape s;
      if (!shape_of(m, g, s)) continue;
      if (m->geom_bodyid[g] == 0)
        scene_.fixed.push_back(std::move(s));
      else
        body_slot(m, m->geom_bodyid[g]).shapes.push_back(std::move(s));
    }
    if (bone_radius > 0.0)
      for (int b = 1; b < m->nbody; ++b) {
        const Eigen::Vector3d to(m->body_pos[3 * b], m->body_pos[3 * b + 1], m->body_pos[3 * b + 2]);
        if (m->body_parentid[b] == 0 || to.norm() < 1e-9) continue;
        body_slot(m, m->body_parentid[b])
            .shapes.push_back(viewer::Shape::capsule(Eigen::Vector3d::Zero(), to, bone_radius, {0.3, 0.3, 0.35, 1}));
      }
  }

  /// The bodies' poses in `d` (after mj_kinematics or a step) as the frame at time t.
  void add_frame(const mjData* d, double t) {
    std::vector<viewer::Pose> poses;
    for (int b : ids_) {
      viewer::Pose p;
      p.position = Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
      p.rotation = Eigen::Quaterniond(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2], d->xquat[4 * b + 3]);
      poses.push_back(p);
    }
    scene_.add_frame(t, std::move(poses));
  }

  viewer::Scene& scene() { return scene_; }
  const viewer::Scene& scene() const { return scene_; }

 private:
  static bool shape_of(const mjModel* m, int g, viewer::Shape& s) {
    const float* c = m->geom_matid[g] >= 0 ? m->mat_rgba + 4 * m->geom_matid[g] : m->geom_rgba + 4 * g;
    if (c[3] <= 0.0f) return false;
    s.color = {c[0], c[1], c[2], c[3]};
    const mjtNum* size = m->geom_size + 3 * g;
    s.position = Eigen::Vector3d(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
    s.rotation = Eigen::Quaterniond(m->geom_quat[4 * g], m->geom_quat[4 * g + 1], m->geom_quat[4 * g + 2],
                                    m->geom_quat[4 * g + 3]);
    switch (m->geom_type[g]) {
      case mjGEOM_PLANE: {  // a plane is infinite where its size is zero: 5 m
        s.type = "box";
        const double hx = size[0] > 0 ? size[0] : 5.0, hy = size[1] > 0 ? size[1] : 5.0;
        s.size = Eigen::Vector3d(2 * hx, 2 * hy, 0.002);
        s.position -= s.rotation * Eigen::Vector3d(0, 0, 0.001);
        return true;
      }
      case mjGEOM_BOX:
        s.type = "box";
        s.size = 2.0 * Eigen::Vector3d(size[0], size[1], size[2]);
        return true;
      case mjGEOM_SPHERE:
        s.type = "sphere";
        s.radius = size[0];
        return true;
      case mjGEOM_CAPSULE:
      case mjGEOM_CYLINDER:
        s.type = m->geom_type[g] == mjGEOM_CAPSULE ? "capsule" : "cylinder";
        s.radius = size[0];
        s.length = 2.0 * size[1];
        return true;
      case mjGEOM_ELLIPSOID:
        s.type = "ellipsoid";
        s.size = Eigen::Vector3d(size[0], size[1], size[2]);
        return true;
      case mjGEOM_HFIELD: {
        // MuJoCo's grid: nrow along y, ncol along x, centred on the geom, data scaled to
        // [0, 1] times the elevation size. The viewer draws it in the world frame, so only
        // unrotated fields on the world body are drawn (all the terrains here are).
        if (m->geom_bodyid[g] != 0 || !s.rotation.isApprox(Eigen::Quaterniond::Identity())) return false;
        const int h = m->geom_dataid[g];
        const mjtNum* hs = m->hfield_size + 4 * h;
        s.type = "heightfield";
        s.rows = m->hfield_nrow[h];
        s.cols = m->hfield_ncol[h];
        s.cell = Eigen::Vector2d(2 * hs[0] / (s.cols - 1), 2 * hs[1] / (s.rows - 1));
        s.origin = Eigen::Vector2d(s.position.x() - hs[0], s.position.y() - hs[1]);
        const float* data = m->hfield_data + m->hfield_adr[h];
        s.heights.resize(std::size_t(s.rows) * std::size_t(s.cols));
        for (std::size_t i = 0; i < s.heights.size(); ++i) s.heights[i] = s.position.z() + hs[2] * data[i];
        s.position.setZero();
        s.rotation.setIdentity();
        return s.rows >= 2 && s.cols >= 2;
      }
      default:
        return false;
    }
  }

  viewer::Body& body_slot(const mjModel* m, int b) {
    for (std::size_t k = 0; k < ids_.size(); ++k)
      if (ids_[k] == b) return scene_.bodies[k];
    ids_.push_back(b);
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    scene_.bodies.push_back({name ? name : "body " + std::to_string(b), {}});
    return scene_.bodies.back();
  }

  viewer::Scene scene_;
  std::vector<int> ids_;  ///< MuJoCo body id per scene body
};

}  // namespace motif::examples::sim
