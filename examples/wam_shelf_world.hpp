// The seed's shelf world (sec 3.4.2, Fig 3.8) rebuilt for the WAM: a shelf of 5 levels x 3
// columns (planks 3 cm thick, 0.4 m deep, 1.2 m wide, 1.6 m tall, plank heights
// 0.015 + 0.314 i, dividers 0.39 m apart) in front of the arm, its FCL scene and signed
// distance field, and goal configurations with the gripper upright inside each cabinet.
// Also the planner parameters of the experiment. Shared by examples/wam_shelf.cpp,
// tests/test_wam_shelf.cpp and bench/bench_arm.cpp.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <motif/collision/scene.hpp>
#include <motif/core/random.hpp>
#include <motif/geometry/distance_field.hpp>
#include <motif/planning/arm_planner.hpp>
#include <motif/robot/ik.hpp>
#include <motif/robots/barrett_wam.hpp>
#include <optional>
#include <string>
#include <vector>

namespace shelf {

using motif::Index;
using Vec7 = Eigen::Matrix<double, 7, 1>;

struct Box {
  Eigen::Vector3d size;
  Eigen::Vector3d center;
};

struct Cabinet {
  int level = 0;   ///< 0 = bottom
  int column = 0;  ///< 0 = left (+y), 1 = middle, 2 = right (-y), seen from the robot
  Eigen::Vector3d center;
  std::string name() const { return "L" + std::to_string(level) + "C" + std::to_string(column); }
};

/// Where the shelf stands in the WAM's base frame (origin at the shoulder, z up): its front
/// face at x = front, its bottom at z = bottom, centred on y = lateral. How these values
/// were chosen: docs/arm_planning.md (a scan for exactly 7 reachable cabinets).
struct Placement {
  double front = 0.55;
  double bottom = -0.75;
  double lateral = 0.0;
};

struct World {
  Placement placement;
  std::vector<Box> boxes;
  std::vector<Cabinet> cabinets;
};

inline World make_world(const Placement& p = {}) {
  constexpr double thickness = 0.03, depth = 0.4, width = 1.2, height = 1.6, pitch = 0.314, divider_gap = 0.39;
  World w;
  w.placement = p;
  const double cx = p.front + 0.5 * depth;
  for (int i = 0; i <= 5; ++i)  // horizontal planks, bottom to top
    w.boxes.push_back(
        {Eigen::Vector3d(depth, width, thickness), Eigen::Vector3d(cx, p.lateral, p.bottom + 0.015 + pitch * i)});
  for (double y :
       {0.5 * width - 0.5 * thickness, 0.5 * divider_gap, -0.5 * divider_gap, -0.5 * width + 0.5 * thickness})
    w.boxes.push_back(
        {Eigen::Vector3d(depth, thickness, height), Eigen::Vector3d(cx, p.lateral + y, p.bottom + 0.5 * height)});
  const double column_y[3] = {0.25 * (width - thickness + divider_gap), 0.0, -0.25 * (width - thickness + divider_gap)};
  for (int level = 0; level < 5; ++level)
    for (int column = 0; column < 3; ++column)
      w.cabinets.push_back(
          {level, column, Eigen::Vector3d(cx, p.lateral + column_y[column], p.bottom + 0.015 + pitch * (level + 0.5))});
  return w;
}

inline motif::CollisionScene make_scene(const World& w) {
  motif::CollisionScene scene;
  for (const Box& b : w.boxes) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = b.center;
    scene.add_box(b.size, pose);
  }
  return scene;
}

/// The distance field over the box [lo, hi], 2 cm voxels. Outside its grid the field is
/// clamped to the grid's boundary, which under-estimates the true distance when every
/// obstacle lies inside (projection onto a box does not lengthen distances): so the grid need
/// only hold the obstacles plus a margin wider than clearance + the largest sphere radius.
/// A small grid stays in cache: queries are 2x faster than on the whole workspace.
inline motif::SignedDistanceField make_field(const motif::CollisionScene& scene, const Eigen::Vector3d& lo,
                                             const Eigen::Vector3d& hi, double resolution = 0.02) {
  const Eigen::Vector3i size = ((hi - lo) / resolution).array().ceil().cast<int>();
  return motif::SignedDistanceField(scene.voxelize(lo, resolution, size));
}

/// The shelf's bounding box grown by `margin` on every side.
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds(const World& w, double margin = 0.25) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Box& b : w.boxes) {
    lo = lo.cwiseMin(b.center - 0.5 * b.size);
    hi = hi.cwiseMax(b.center + 0.5 * b.size);
  }
  return {lo.array() - margin, hi.array() + margin};
}

inline motif::SignedDistanceField make_field(const World& w, const motif::CollisionScene& scene) {
  const auto [lo, hi] = bounds(w);
  return make_field(scene, lo, hi);
}

/// Orientation of link 7 that puts the WAM's grasp frame at yaw `yaw`, roll = pitch = 0.
inline Eigen::Matrix3d link7_rotation(const motif::robots::BarrettWam& wam, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * wam.grasp.rotation.transpose();
}

/// The other wrist branch of a configuration: (q5 + -pi, -q6, q7 + -pi) puts link 7 in the
/// same pose (the WAM's wrist axes meet in a point). None if it leaves the joint limits.
inline std::optional<Vec7> wrist_twin(const motif::robots::BarrettWam& wam, const Vec7& q) {
  constexpr double pi = 3.14159265358979323846;
  Vec7 t = q;
  t(5) = -q(5);
  for (const Index j : {Index(4), Index(6)}) {
    t(j) = q(j) + (q(j) > 0.5 * (wam.chain.lower(j) + wam.chain.upper(j)) ? -pi : pi);
    if (t(j) < wam.chain.lower(j) || t(j) > wam.chain.upper(j)) return std::nullopt;
  }
  return t;
}

struct Goal {
  Vec7 q;
  double clearance;  ///< FCL distance of the capsules to the shelf
};

/// A goal in the cabinet: the grasp point at its centre, the gripper upright (yaw within
/// +-0.5 rad of facing into the shelf), within the joint limits, clear of the shelf by the
/// planner's test and by FCL. Of the IK solutions from a fixed set of seeds, the one with
/// the largest FCL clearance, or, given `prefer`, the one nearest to it in joint space (so
/// that all goals share one arm and wrist branch); none if the cabinet is out of reach.
template <class Planner>
std::optional<Goal> find_goal(const motif::robots::BarrettWam& wam, const Planner& planner,
                              const motif::CollisionScene& scene, const Cabinet& c,
                              const std::optional<Vec7>& prefer = std::nullopt) {
  motif::IkTarget target;
  target.link = 7;
  target.point = wam.grasp.translation;
  target.position = c.center;
  motif::IkParameters ik;
  ik.max_iterations = 300;
  motif::Xoshiro256 g(1000 + static_cast<std::uint64_t>(c.level * 3 + c.column));
  std::optional<Goal> best;
  for (double yaw : {0.0, 0.25, -0.25, 0.5, -0.5}) {
    target.orientation = link7_rotation(wam, yaw);
    for (int s = 0; s < (prefer ? 24 : 12); ++s) {
      // Seeds spread over the joint ranges, and with `prefer` as many again around it.
      Vec7 q0;
      for (Index j = 0; j < 7; ++j)
        q0(j) = s >= 12 ? (*prefer)(j) + 0.4 * (2.0 * g.uniform() - 1.0)
                        : wam.chain.lower(j) + (0.15 + 0.7 * g.uniform()) * (wam.chain.upper(j) - wam.chain.lower(j));
      const motif::IkResult<7> r = motif::solve_ik(wam.chain, target, q0, ik);
      if (r.status != motif::Status::Converged) continue;
      for (const std::optional<Vec7>& q : {std::optional<Vec7>(r.q), wrist_twin(wam, r.q)}) {
        if (!q) continue;
        motif::Trajectory<7> ends(7, 2);
        ends << *q, *q;
        if (!planner.valid(ends)) continue;
        const double clearance = motif::robot_clearance(wam.chain, wam.capsules, *q, scene);
        if (clearance <= 0.0) continue;
        const bool better =
            !best || (prefer ? (*q - *prefer).norm() < (best->q - *prefer).norm() : clearance > best->clearance);
        if (better) best = Goal{*q, clearance};
      }
    }
  }
  return best;
}

}  // namespace shelf

namespace shelf {

/// Goals for all 15 cabinets (none where out of reach), in one arm and wrist branch: the
/// middle cabinet's goal (largest clearance) is the reference that the others stay near,
/// so that straight lines between goals do not swing the wrist through a flip.
template <class Planner>
std::vector<std::optional<Goal>> find_goals(const motif::robots::BarrettWam& wam, const Planner& planner,
                                            const motif::CollisionScene& scene, const World& world) {
  std::optional<Vec7> reference;
  for (const std::size_t c : {std::size_t{7}, std::size_t{4}, std::size_t{10}, std::size_t{6}, std::size_t{8}})
    if (const auto g = find_goal(wam, planner, scene, world.cabinets[c])) {
      reference = g->q;
      break;
    }
  std::vector<std::optional<Goal>> goals;
  for (const Cabinet& c : world.cabinets) goals.push_back(find_goal(wam, planner, scene, c, reference));
  return goals;
}

}  // namespace shelf

namespace shelf {

// The planner's parameters for the shelf (docs/arm_planning.md explains each value).
inline motif::ArmPlanningParameters planning_parameters() {
  motif::ArmPlanningParameters p;
  p.clearance = 0.04;
  p.duration = 5.0;
  p.waypoints = 100;
  p.control_weight = 1e-4;
  p.extra_iterations = 20;
  p.constraint_deadband = 0.15;  // only the constrained scenario weights the constraint
  return p;
}

// K = 5 new rollouts and 5 reused ones, as the original; the cost is deterministic, so the
// reused ones keep their costs. Constant noise: the adaptive update shrinks it too fast with
// K = 5 here (docs/arm_planning.md has the measurements).
inline motif::StompParameters stomp_parameters(bool constrained) {
  motif::StompParameters s;
  s.rollouts = 5;
  s.reused_rollouts = 5;
  s.reevaluate_reused = false;
  s.noise_update = motif::NoiseUpdate::GeometricDecay;
  s.decay = constrained ? 0.995 : 1.0;
  s.sigma0 = constrained ? 0.3 : 0.4;
  s.max_iterations = 500;
  return s;
}

}  // namespace shelf
