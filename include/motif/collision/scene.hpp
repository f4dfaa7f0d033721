// The only room that includes FCL (target motif::fcl): a scene of FCL shapes in world poses,
// its voxelisation into a signed distance field, and exact collision and distance queries
// of a robot's link capsules against it, for one configuration and along a trajectory
// interpolated finely enough that a fast motion cannot tunnel through a thin plank.
#pragma once

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "motif/concepts/robot_model.hpp"
#include "motif/core/check.hpp"
#include "motif/geometry/distance_field.hpp"
#include "motif/robot/body.hpp"
#include "motif/robot/chain.hpp"

namespace motif {

class CollisionScene {
 public:
  void add_box(const Eigen::Vector3d& size, const Eigen::Isometry3d& pose) {
    detail::require_finite("motif::CollisionScene::add_box", "size", size);
    for (int a = 0; a < 3; ++a) detail::require_positive("motif::CollisionScene::add_box", "size", size(a));
    add(std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), pose);
  }
  void add_sphere(double radius, const Eigen::Isometry3d& pose) {
    detail::require_positive("motif::CollisionScene::add_sphere", "radius", radius);
    add(std::make_shared<fcl::Sphered>(radius), pose);
  }
  void add_cylinder(double radius, double length, const Eigen::Isometry3d& pose) {
    detail::require_positive("motif::CollisionScene::add_cylinder", "radius", radius);
    detail::require_positive("motif::CollisionScene::add_cylinder", "length", length);
    add(std::make_shared<fcl::Cylinderd>(radius, length), pose);
  }
  /// A triangle mesh (vertices 3 x V, triangles 3 x T of vertex indices).
  void add_mesh(const Eigen::Matrix3Xd& vertices, const Eigen::Matrix3Xi& triangles, const Eigen::Isometry3d& pose) {
    detail::require_finite("motif::CollisionScene::add_mesh", "vertices", vertices);
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Vector3d> v(static_cast<std::size_t>(vertices.cols()));
    for (Index i = 0; i < vertices.cols(); ++i) v[static_cast<std::size_t>(i)] = vertices.col(i);
    std::vector<fcl::Triangle> t;
    for (Index i = 0; i < triangles.cols(); ++i) {
      for (int c = 0; c < 3; ++c)
        if (triangles(c, i) < 0 || triangles(c, i) >= vertices.cols())
          detail::fail_argument("motif::CollisionScene::add_mesh", "triangles", "has an index outside the vertices");
      t.emplace_back(std::size_t(triangles(0, i)), std::size_t(triangles(1, i)), std::size_t(triangles(2, i)));
    }
    model->beginModel();
    model->addSubModel(v, t);
    model->endModel();
    add(model, pose);
  }

  std::size_t size() const noexcept { return objects_.size(); }

  /// False when the axis-aligned box [lo, hi] overlaps no object's bounding box, so that
  /// nothing inside it can touch the scene: a test that needs no FCL object.
  bool may_touch(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
    for (const auto& o : objects_) {
      const fcl::AABBd& b = o->getAABB();
      if ((lo.array() <= b.max_.array()).all() && (b.min_.array() <= hi.array()).all()) return true;
    }
    return false;
  }

  /// True when `geom` at `pose` touches any object. (FCL updates the geometry's cached
  /// bounding box, hence the non-const reference.)
  bool collides(fcl::CollisionGeometryd& geom, const fcl::Transform3d& pose) const {
    fcl::CollisionObjectd probe(borrow(geom), pose);
    probe.computeAABB();
    for (const auto& o : objects_) {
      if (!probe.getAABB().overlap(o->getAABB())) continue;  // cheap reject first
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(&probe, o.get(), req, res) > 0) return true;
    }
    return false;
  }

  /// Smallest distance from the geometry to any object (0 or negative when touching; FCL
  /// reports -1 for penetration of some shape pairs).
  double distance(fcl::CollisionGeometryd& geom, const fcl::Transform3d& pose) const {
    fcl::CollisionObjectd probe(borrow(geom), pose);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& o : objects_) {
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(&probe, o.get(), req, res);
      best = std::min(best, res.min_distance);
    }
    return best;
  }

  /// Distance from a point to the nearest object surface (0 inside an object).
  double point_distance(const Eigen::Vector3d& p) const {
    fcl::Sphered tiny(1e-9);
    fcl::Transform3d t = fcl::Transform3d::Identity();
    t.translation() = p;
    return std::max(0.0, distance(tiny, t));
  }

  /// Occupancy of a voxel grid: a voxel is occupied when the ball of radius resolution / 4
  /// around its centre touches an object (only voxels near an object's bounding box are
  /// tested). The signed distance field of the grid then stays within one voxel of the exact
  /// distance, almost entirely on the safe (low) side: measured -0.93 to +0.13 voxel, the low
  /// extreme where trilinear interpolation cuts the ridge between two objects. The voxel's
  /// own cube would reach 0.87 voxel out at its corners and push the field 1.5 voxels low.
  /// Lattice points lie within half a voxel of any plane along some axis, so a ball of a
  /// quarter voxel cannot miss a plate at least half a voxel thick, in any orientation.
  VoxelGrid voxelize(const Eigen::Vector3d& origin, double resolution, const Eigen::Vector3i& size) const {
    VoxelGrid grid(origin, resolution, size);
    fcl::Sphered ball(0.25 * resolution);
    for (const auto& o : objects_) {
      const fcl::AABBd& box = o->getAABB();
      Eigen::Vector3i lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo(a) = std::max(0, static_cast<int>(std::floor((box.min_(a) - origin(a)) / resolution - 0.5)));
        hi(a) = std::min(size(a) - 1, static_cast<int>(std::ceil((box.max_(a) - origin(a)) / resolution + 0.5)));
      }
      fcl::CollisionObjectd probe(borrow(ball));
      for (int k = lo.z(); k <= hi.z(); ++k)
        for (int j = lo.y(); j <= hi.y(); ++j)
          for (int i = lo.x(); i <= hi.x(); ++i) {
            if (grid.occupied(i, j, k)) continue;
            fcl::Transform3d t = fcl::Transform3d::Identity();
            t.translation() = grid.center(i, j, k);
            probe.setTransform(t);
            probe.computeAABB();
            fcl::CollisionRequestd req;
            fcl::CollisionResultd res;
            if (fcl::collide(&probe, o.get(), req, res) > 0) grid.set_occupied(i, j, k);
          }
    }
    return grid;
  }

 private:
  // FCL objects hold shared_ptr geometry; a probe borrows a caller's without owning it.
  static std::shared_ptr<fcl::CollisionGeometryd> borrow(fcl::CollisionGeometryd& g) {
    return std::shared_ptr<fcl::CollisionGeometryd>(&g, [](fcl::CollisionGeometryd*) {});
  }
  void add(std::shared_ptr<fcl::CollisionGeometryd> geom, const Eigen::Isometry3d& pose) {
    detail::require_finite("motif::CollisionScene", "pose", pose.matrix());
    auto obj = std::make_unique<fcl::CollisionObjectd>(geom, fcl::Transform3d(pose.matrix()));
    obj->computeAABB();
    objects_.push_back(std::move(obj));
  }
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
};

/// A capsule's world pose for FCL (FCL capsules lie along their local z, centred).
inline fcl::Transform3d capsule_pose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.translation() = 0.5 * (a + b);
  const Eigen::Vector3d d = b - a;
  if (d.norm() > 0) t.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  return t;
}

namespace detail {

// Calls f(geometry, pose) for every capsule of the robot at configuration q (a capsule of
// zero length is a sphere) until f returns false, except those for which skip(a, b, radius)
// (its world end points) is true: they are never built as FCL objects.
template <RobotModel Robot, class F, class Skip>
void for_each_capsule(const Robot& robot, const std::vector<LinkCapsule>& capsules,
                      const JointVector<Robot::compile_time_dof>& q, F&& f, Skip&& skip) {
  typename Robot::Data data = robot.make_data();  // on the stack for a fixed Dof
  forward_kinematics(robot, q, data);
  for (const auto& c : capsules) {
    require_in_range("motif::collision", "capsule.link", double(c.link), 0.0, double(robot.link_count()));
    const Eigen::Vector3d a = link_point(robot, data, c.link, c.p0), b = link_point(robot, data, c.link, c.p1);
    if (skip(a, b, c.radius)) continue;
    const double length = (b - a).norm();
    if (length > 0.0) {
      fcl::Capsuled cap(c.radius, length);
      if (!f(static_cast<fcl::CollisionGeometryd&>(cap), capsule_pose(a, b))) return;
    } else {
      fcl::Sphered sphere(c.radius);
      if (!f(static_cast<fcl::CollisionGeometryd&>(sphere), capsule_pose(a, b))) return;
    }
  }
}

}  // namespace detail

/// Smallest distance between the robot's capsules and the scene at configuration q
/// (<= 0 means collision).
template <RobotModel Robot>
double robot_clearance(const Robot& chain, const std::vector<LinkCapsule>& capsules,
                       const JointVector<Robot::compile_time_dof>& q, const CollisionScene& scene) {
  double best = std::numeric_limits<double>::infinity();
  detail::for_each_capsule(
      chain, capsules, q,
      [&](fcl::CollisionGeometryd& g, const fcl::Transform3d& pose) {
        best = std::min(best, scene.distance(g, pose));
        return best > 0.0;
      },
      [](const Eigen::Vector3d&, const Eigen::Vector3d&, double) { return false; });
  return best;
}

/// Whether any of the robot's capsules touches the scene at configuration q (FCL's boolean
/// test: several times cheaper than robot_clearance). A capsule whose bounding box overlaps no
/// object's is skipped before any FCL object is made (exact: bounding boxes contain their
/// shapes), which spares most of the work for an arm that is mostly away from obstacles.
template <RobotModel Robot>
bool robot_collides(const Robot& chain, const std::vector<LinkCapsule>& capsules,
                    const JointVector<Robot::compile_time_dof>& q, const CollisionScene& scene) {
  bool hit = false;
  detail::for_each_capsule(
      chain, capsules, q,
      [&](fcl::CollisionGeometryd& g, const fcl::Transform3d& pose) {
        hit = scene.collides(g, pose);
        return !hit;
      },
      [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
        return !scene.may_touch(a.cwiseMin(b).array() - radius, a.cwiseMax(b).array() + radius);
      });
  return hit;
}

/// robot_collides as a predicate object: the exact collision flag of a configuration, for
/// feature sets that take one (costs/arm_trajectory_features.hpp). Holds the scene by
/// reference: it must outlive the predicate.
template <RobotModel Robot>
class RobotSceneCollision {
 public:
  static constexpr int Dof = Robot::compile_time_dof;
  RobotSceneCollision(const Robot& robot, std::vector<LinkCapsule> capsules, const CollisionScene& scene)
      : robot_(robot), capsules_(std::move(capsules)), scene_(&scene) {
    if (capsules_.empty()) detail::fail_argument("motif::RobotSceneCollision", "capsules", "is empty");
  }
  RobotSceneCollision(const Robot&, std::vector<LinkCapsule>, CollisionScene&&) = delete;  // would dangle
  bool collides(const JointVector<Dof>& q) const { return robot_collides(robot_, capsules_, q, *scene_); }

 private:
  Robot robot_;
  std::vector<LinkCapsule> capsules_;
  const CollisionScene* scene_;
};

/// Whether a joint-space trajectory (Dof x T) stays collision-free, checking every segment at
/// joint steps of at most `max_joint_step` radians (a 0.01 rad step moves a point 1 m from
/// the axis by 1 cm: finer than a 3 cm plank). Returns the first colliding sample's time
/// index (fractional) through `where_hit` if given.
template <RobotModel Robot, int Dof = Robot::compile_time_dof>
bool trajectory_collision_free(const Robot& chain, const std::vector<LinkCapsule>& capsules,
                               const std::type_identity_t<Trajectory<Dof>>& x, const CollisionScene& scene,
                               double max_joint_step = 0.01, double* where_hit = nullptr) {
  detail::require_positive("motif::trajectory_collision_free", "max_joint_step", max_joint_step);
  detail::require_finite("motif::trajectory_collision_free", "x", x);
  for (Index t = 0; t < x.cols(); ++t) {
    const Index steps =
        t == 0
            ? 1
            : std::max<Index>(
                  1, static_cast<Index>(std::ceil((x.col(t) - x.col(t - 1)).cwiseAbs().maxCoeff() / max_joint_step)));
    for (Index s = (t == 0 ? 0 : 1); s <= (t == 0 ? 0 : steps); ++s) {
      const double a = t == 0 ? 1.0 : double(s) / double(steps);
      const JointVector<Dof> q =
          t == 0 ? JointVector<Dof>(x.col(0)) : JointVector<Dof>((1 - a) * x.col(t - 1) + a * x.col(t));
      if (robot_collides(chain, capsules, q, scene)) {
        if (where_hit) *where_hit = t == 0 ? 0.0 : double(t - 1) + a;
        return false;
      }
    }
  }
  return true;
}

}  // namespace motif
