// The pose finder's fine stage (seed sec 5.3.4): for chosen footholds, LittleDog's
// floating-base pose with the feet exactly on them and, in the remaining freedom, the joints
// nearest the default posture and the body clear of the terrain.
//
// The feet are equality constraints that LittleDog's analytic leg IK meets in closed form for
// any body pose (to rounding), so the null space is the body pose itself: its height, roll,
// pitch and yaw (x and y stay where balance put them: the caller's). Levenberg-Marquardt on
// the residuals (q_leg - q_stance for the 12 joints, sqrt(weight) times the clearance
// shortfall of the body's bottom and, given the terrain's distance field, of points along
// each shin), Jacobian by central differences, from the coarse grid search's pose (find_pose).
// The shin term is what keeps a stance leg's shin off a rock beside its foot: the swing that
// later lifts that foot starts from this configuration, and CHOMP cannot move its ends.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string_view>

#include "motif/core/check.hpp"
#include "motif/geometry/distance_field.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/pose_features.hpp"

namespace motif {

struct FinePoseParameters {
  int max_iterations = 30;
  double step_tolerance = 1e-9;   ///< stop when a step moves the pose by less (m or rad)
  double shin_clearance = 0.005;  ///< m wanted between a shin's surface and the terrain (with a field)
  double shin_weight = 1e5;       ///< times (shortfall)^2 per shin point
  /// Times (yaw - heading)^2: without it the posture term alone turns the body up to 0.4 rad
  /// off the heading in three of four diagonal-gait stances, a twist a walking robot pays
  /// for in slip (examples/littledog_walk.hpp). 0 keeps the posture-only objective.
  double yaw_weight = 0.0;
  double heading = 0.0;  ///< rad, what yaw_weight pulls the yaw towards
  void validate(std::string_view where) const {
    detail::require_non_negative(where, "params.yaw_weight", yaw_weight);
    if (!std::isfinite(heading)) detail::fail_argument(where, "params.heading", "must be finite");
    detail::require_at_least(where, "params.max_iterations", max_iterations, 0);
    detail::require_positive(where, "params.step_tolerance", step_tolerance);
    detail::require_non_negative(where, "params.shin_clearance", shin_clearance);
    detail::require_non_negative(where, "params.shin_weight", shin_weight);
  }
};

namespace detail {

// Points along each shin's axis, knee to shin end, 1.5 cm apart: closer than the shin's
// diameter, so a rock edge cannot slip between them unseen by more than a few millimetres.
inline constexpr int fine_shin_points = 7;
using FinePoseResiduals = Eigen::Matrix<double, 14 + 4 * fine_shin_points, 1>;  // the yaw's last

// The residuals at (z, roll, pitch, yaw); false if a foot is out of reach there. Without a
// field the shin residuals are zero.
template <QuadrupedModel Robot>
bool fine_pose_residuals(const Robot& dog, const HeightMap& map, const FootSet& feet, BodyPose& pose,
                         const PoseFinderParameters& coarse, FinePoseResiduals& r,
                         const SignedDistanceField* field = nullptr, const FinePoseParameters& params = {}) {
  const Eigen::Matrix3d rot = pose.rotation();
  r.setZero();
  const double shin_scale = std::sqrt(params.shin_weight);
  for (Leg l : robots::all_legs) {
    const auto i = static_cast<Index>(l);
    const Eigen::Vector3d centre = feet[static_cast<std::size_t>(i)] + Eigen::Vector3d(0, 0, Robot::foot_radius);
    Eigen::Vector3d q;
    if (!nearest_leg_solution(dog, l, rot.transpose() * (centre - pose.position), dog.stance(l), q)) return false;
    pose.joints.segment<3>(3 * i) = q;
    r.segment<3>(3 * i) = q - dog.stance(l);
    if (!field) continue;
    ChainData<3> d;
    forward_kinematics(dog.chain(l), q, d);
    const Eigen::Vector3d knee = d.origin[2];
    const Eigen::Vector3d axis = (d.rotation[2] * dog.foot[static_cast<std::size_t>(l)]).normalized();
    for (int k = 0; k < fine_shin_points; ++k) {
      const Eigen::Vector3d p = pose.position + rot * (knee + axis * (Robot::shin_length * k / (fine_shin_points - 1)));
      const double gap = field->distance(p) - Robot::shin_radius;
      r(13 + fine_shin_points * i + k) = shin_scale * std::max(0.0, params.shin_clearance - gap);
    }
  }
  r(12) = std::sqrt(coarse.clearance_weight) *
          std::max(0.0, coarse.body_clearance - body_clearance(map, pose.position, rot));
  r(13 + 4 * fine_shin_points) =
      std::sqrt(params.yaw_weight) * std::remainder(pose.yaw - params.heading, 2.0 * std::numbers::pi);
  return true;
}

inline double* pose_coordinate(BodyPose& p, int k) {
  double* c[4] = {&p.position.z(), &p.roll, &p.pitch, &p.yaw};
  return c[k];
}

}  // namespace detail

/// The fine pose from `start` (a reachable pose, e.g. find_pose's): the feet exactly on
/// `feet`, the pose's objective (sum |q - stance|^2 plus the clearance penalty, the coarse
/// finder's, plus params.yaw_weight (yaw - heading)^2) at a local minimum over height, roll,
/// pitch and yaw. `cost` is that objective;
/// `reachable` false (and the pose `start`'s) if `start` does not reach the feet. With the
/// terrain's distance `field`, the objective also keeps every shin params.shin_clearance
/// off the terrain where the body's freedom allows.
template <QuadrupedModel Robot>
BodyPose refine_pose(const Robot& dog, const HeightMap& map, const FootSet& feet, const BodyPose& start,
                     const PoseFinderParameters& coarse = {}, const FinePoseParameters& params = {},
                     const SignedDistanceField* field = nullptr) {
  constexpr std::string_view where = "motif::refine_pose";
  detail::check_feet(where, feet);
  detail::require_finite(where, "start.position", start.position);
  if (!std::isfinite(start.roll) || !std::isfinite(start.pitch) || !std::isfinite(start.yaw))
    detail::fail_argument(where, "start", "angles must be finite");
  coarse.validate(where);
  params.validate(where);
  BodyPose pose = start;
  detail::FinePoseResiduals r, up, down;
  if (!detail::fine_pose_residuals(dog, map, feet, pose, coarse, r, field, params)) {
    pose.reachable = false;
    return pose;
  }
  double cost = r.squaredNorm(), mu = 1e-3;
  for (int it = 0; it < params.max_iterations; ++it) {
    Eigen::Matrix<double, detail::FinePoseResiduals::RowsAtCompileTime, 4> J;
    bool ok = true;
    for (int k = 0; k < 4 && ok; ++k) {
      const double h = 1e-6;
      BodyPose a = pose, b = pose;
      *detail::pose_coordinate(a, k) += h;
      *detail::pose_coordinate(b, k) -= h;
      ok = detail::fine_pose_residuals(dog, map, feet, a, coarse, up, field, params) &&
           detail::fine_pose_residuals(dog, map, feet, b, coarse, down, field, params);
      J.col(k) = (up - down) / (2 * h);
    }
    if (!ok) break;  // at the edge of reach: keep the pose
    const Eigen::Matrix4d jtj = J.transpose() * J;
    const Eigen::Vector4d g = J.transpose() * r;
    bool accepted = false;
    Eigen::Vector4d delta = Eigen::Vector4d::Zero();
    for (int tries = 0; tries < 10 && !accepted; ++tries) {
      delta = -(jtj + mu * Eigen::Matrix4d(jtj.diagonal().asDiagonal()) + 1e-12 * Eigen::Matrix4d::Identity())
                   .ldlt()
                   .solve(g);
      BodyPose trial = pose;
      for (int k = 0; k < 4; ++k) *detail::pose_coordinate(trial, k) += delta(k);
      detail::FinePoseResiduals rt;
      if (detail::fine_pose_residuals(dog, map, feet, trial, coarse, rt, field, params) && rt.squaredNorm() < cost) {
        pose = trial;
        r = rt;
        cost = rt.squaredNorm();
        mu = std::max(1e-9, mu * 0.3);
        accepted = true;
      } else {
        mu *= 10.0;
      }
    }
    if (!accepted || delta.norm() < params.step_tolerance) break;
  }
  pose.cost = cost;
  pose.reachable = true;
  return pose;
}

}  // namespace motif
