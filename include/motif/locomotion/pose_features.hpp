// LittleDog's body pose for a set of footholds, and the 26 pose features of a candidate
// foothold (seed sec 5.3-5.4): the seed's pose finder fixes the body's x, y by stability
// (here: the feet's centroid) and searches body height, roll, pitch and yaw by coordinate
// descent over a coarse grid, each leg solved by the analytic leg IK; the pose features
// score the step that the candidate makes (progress, support-triangle margins, reach,
// body attitude and clearance, foot heights, knee and shin clearance, foot spacing).
//
// Footholds are contact points on the terrain; the foot centre sits one foot radius above.
// World x, y horizontal, z up; `heading` is the walking direction (rad about z).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/quadruped_model.hpp"
#include "motif/robots/littledog.hpp"

namespace motif {

using robots::Leg;
using robots::LittleDog;

/// Footholds (world), indexed by static_cast<int>(Leg): LF, RF, LH, RH.
using FootSet = std::array<Eigen::Vector3d, 4>;

/// The seed's fixed gait order: LH, LF, RH, RF.
inline constexpr std::array<Leg, 4> gait_order = {Leg::LeftHind, Leg::LeftFront, Leg::RightHind, Leg::RightFront};
inline Leg next_in_gait(Leg l) noexcept {
  for (std::size_t i = 0; i < 4; ++i)
    if (gait_order[i] == l) return gait_order[(i + 1) % 4];
  return l;
}

struct BodyPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  Eigen::Matrix<double, 12, 1> joints = Eigen::Matrix<double, 12, 1>::Zero();  ///< leg-major, as LittleDog
  double cost = std::numeric_limits<double>::infinity();                       ///< the finder's objective
  bool reachable = false;  ///< every foot reached within joint limits
  int evaluations = 0;

  Eigen::Matrix3d rotation() const {
    return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
};

struct PoseFinderParameters {
  double z_step = 0.01;     ///< m, the grid of body height around its current value
  double angle_step = 0.1;  ///< rad, the grid of roll, pitch and yaw
  int z_steps = 2, roll_steps = 2, pitch_steps = 2, yaw_steps = 1;  ///< grid half-widths, in steps
  int sweeps = 4;                    ///< coordinate-descent rounds at most (it stops when none moves)
  double body_clearance = 0.03;      ///< m of terrain clearance wanted under the body's bottom
  double clearance_weight = 1000.0;  ///< times (shortfall)^2, added to the joint-space cost
  static constexpr double body_half_length = 0.15, body_half_width = 0.09, body_half_height = 0.025;

  void validate(std::string_view where) const {
    detail::require_positive(where, "params.z_step", z_step);
    detail::require_positive(where, "params.angle_step", angle_step);
    detail::require_at_least(where, "params.z_steps", z_steps, 0);
    detail::require_at_least(where, "params.roll_steps", roll_steps, 0);
    detail::require_at_least(where, "params.pitch_steps", pitch_steps, 0);
    detail::require_at_least(where, "params.yaw_steps", yaw_steps, 0);
    detail::require_at_least(where, "params.sweeps", sweeps, 1);
    detail::require_non_negative(where, "params.body_clearance", body_clearance);
    detail::require_non_negative(where, "params.clearance_weight", clearance_weight);
  }
};

namespace detail {

inline void check_feet(std::string_view where, const FootSet& feet) {
  for (int l = 0; l < 4; ++l)
    require_finite(where, "feet[" + std::to_string(l) + "]", feet[static_cast<std::size_t>(l)]);
}

// The body's bottom: its four corners and centre, in body coordinates.
inline const std::array<Eigen::Vector3d, 5>& body_bottom() {
  using P = PoseFinderParameters;
  static const std::array<Eigen::Vector3d, 5> points = {
      Eigen::Vector3d(P::body_half_length, P::body_half_width, -P::body_half_height),
      Eigen::Vector3d(P::body_half_length, -P::body_half_width, -P::body_half_height),
      Eigen::Vector3d(-P::body_half_length, P::body_half_width, -P::body_half_height),
      Eigen::Vector3d(-P::body_half_length, -P::body_half_width, -P::body_half_height),
      Eigen::Vector3d(0.0, 0.0, -P::body_half_height)};
  return points;
}

// The lowest clearance of the body's bottom over the terrain.
inline double body_clearance(const HeightMap& map, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  double c = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& b : body_bottom()) {
    const Eigen::Vector3d p = position + rotation * b;
    c = std::min(c, p.z() - map.height(p.head<2>()));
  }
  return c;
}

// The finder's objective at one pose: joints of the nearest IK solutions to the stance,
// sum |q - stance|^2, plus the clearance penalty; infinity if a foot is out of reach, and
// as soon as the sum passes `bound` (the search only asks whether a trial beats its best).
template <QuadrupedModel Robot>
double pose_cost(const Robot& dog, const HeightMap& map, const FootSet& feet, BodyPose& pose,
                 const PoseFinderParameters& params, double bound = std::numeric_limits<double>::infinity()) {
  const Eigen::Matrix3d r = pose.rotation();
  double cost = 0.0;
  for (Leg l : robots::all_legs) {
    const auto i = static_cast<Index>(l);
    const Eigen::Vector3d centre = feet[static_cast<std::size_t>(i)] + Eigen::Vector3d(0, 0, Robot::foot_radius);
    Eigen::Vector3d q;
    if (!nearest_leg_solution(dog, l, r.transpose() * (centre - pose.position), dog.stance(l), q))
      return std::numeric_limits<double>::infinity();
    pose.joints.segment<3>(3 * i) = q;
    cost += (q - dog.stance(l)).squaredNorm();
    if (cost >= bound) return std::numeric_limits<double>::infinity();
  }
  const double shortfall = std::max(0.0, params.body_clearance - body_clearance(map, pose.position, r));
  return cost + params.clearance_weight * shortfall * shortfall;
}

}  // namespace detail

/// The body pose for four footholds with the body's x, y at `xy` (where balance wants it):
/// z, roll, pitch, yaw by coordinate descent from (mean foothold height + nominal height, 0,
/// 0, heading), each coordinate trying its grid of +-steps around its current value,
/// cyclically, until four coordinates in a row leave the pose where it is (or `sweeps`
/// rounds). `reachable` is false when no pose of the search reaches all four feet.
template <QuadrupedModel Robot>
BodyPose find_pose_at(const Robot& dog, const HeightMap& map, const FootSet& feet, const Eigen::Vector2d& xy,
                      double heading, const PoseFinderParameters& params = {}) {
  constexpr std::string_view where = "motif::find_pose_at";
  detail::check_feet(where, feet);
  detail::require_finite(where, "xy", xy);
  if (!std::isfinite(heading)) detail::fail_argument(where, "heading", "must be finite");
  params.validate(where);
  BodyPose pose;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& f : feet) mean += 0.25 * f;
  pose.position = Eigen::Vector3d(xy.x(), xy.y(), mean.z() + Robot::nominal_height);
  pose.yaw = heading;
  pose.cost = detail::pose_cost(dog, map, feet, pose, params);
  pose.evaluations = 1;
  BodyPose trial = pose;
  double* const coordinate[4] = {&trial.position.z(), &trial.roll, &trial.pitch, &trial.yaw};
  const double step[4] = {params.z_step, params.angle_step, params.angle_step, params.angle_step};
  const int steps[4] = {params.z_steps, params.roll_steps, params.pitch_steps, params.yaw_steps};
  int unmoved = 0;  // coordinates in a row that kept the pose
  for (int visit = 0; visit < 4 * params.sweeps && unmoved < 4; ++visit) {
    const int c = visit % 4;
    const double centre = *coordinate[c];
    BodyPose best = pose;
    for (int k = -steps[c]; k <= steps[c]; ++k) {
      if (k == 0) continue;
      trial = pose;
      *coordinate[c] = centre + k * step[c];
      trial.cost = detail::pose_cost(dog, map, feet, trial, params, best.cost);
      ++pose.evaluations;
      if (trial.cost < best.cost) best = trial;
    }
    if (best.cost < pose.cost) {
      best.evaluations = pose.evaluations;
      pose = best;
      unmoved = 1;  // this coordinate is at its line minimum now
    } else {
      ++unmoved;
    }
    trial = pose;
  }
  pose.reachable = std::isfinite(pose.cost);
  return pose;
}

/// The body pose for four footholds with x, y at the feet's centroid (find_pose_at's search).
template <QuadrupedModel Robot>
BodyPose find_pose(const Robot& dog, const HeightMap& map, const FootSet& feet, double heading,
                   const PoseFinderParameters& params = {}) {
  detail::check_feet("motif::find_pose", feet);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& f : feet) centroid += 0.25 * f.head<2>();
  return find_pose_at(dog, map, feet, centroid, heading, params);
}

inline constexpr int pose_feature_count = 26;

/// The 26 pose features' names, in order (docs/locomotion.md has what each measures).
inline const std::array<std::string, pose_feature_count>& pose_feature_names() {
  static const std::array<std::string, pose_feature_count> names = {"progress",
                                                                    "lateral_step",
                                                                    "nominal_offset",
                                                                    "support_inradius_next",
                                                                    "support_inradius_after",
                                                                    "com_margin_next",
                                                                    "support_area",
                                                                    "joint_limit_margin",
                                                                    "swing_leg_extension",
                                                                    "max_leg_extension",
                                                                    "min_leg_extension",
                                                                    "pose_cost",
                                                                    "body_roll",
                                                                    "body_pitch",
                                                                    "body_height",
                                                                    "body_clearance",
                                                                    "yaw_offset",
                                                                    "step_up",
                                                                    "step_down",
                                                                    "foot_height_spread",
                                                                    "height_above_others",
                                                                    "knee_clearance",
                                                                    "shin_clearance",
                                                                    "min_knee_clearance",
                                                                    "min_shin_clearance",
                                                                    "foot_separation"};
  return names;
}

namespace detail {

// In-radius of the horizontal triangle a, b, c: 2 area / perimeter (0 if degenerate).
inline double inradius(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  const double area = 0.5 * std::abs(u.x() * v.y() - u.y() * v.x());
  const double perimeter = u.norm() + v.norm() + (c - b).norm();
  return perimeter > 0.0 ? 2.0 * area / perimeter : 0.0;
}

// Centre of the in-circle of a, b, c: the point farthest inside (the in-radius from every
// edge); the vertices weighted by the opposite edges' lengths (the centroid if degenerate).
inline Eigen::Vector2d incentre(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double la = (c - b).norm(), lb = (c - a).norm(), lc = (b - a).norm(), sum = la + lb + lc;
  return sum > 0.0 ? Eigen::Vector2d((la * a + lb * b + lc * c) / sum) : Eigen::Vector2d((a + b + c) / 3.0);
}

// Signed distance from p to the boundary of triangle a, b, c (positive inside).
inline double triangle_margin(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              const Eigen::Vector2d& c) {
  const Eigen::Vector2d v[3] = {a, b, c};
  const double orientation = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  const double sign = orientation >= 0.0 ? 1.0 : -1.0;
  double margin = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d e = v[(k + 1) % 3] - v[k];
    const double len = e.norm();
    if (len == 0.0) return 0.0;
    const Eigen::Vector2d w = p - v[k];
    margin = std::min(margin, sign * (e.x() * w.y() - e.y() * w.x()) / len);
  }
  return margin;
}

// The triangle of the three feet other than `lifted`.
inline std::array<Eigen::Vector2d, 3> support_without(const FootSet& feet, Leg lifted) {
  std::array<Eigen::Vector2d, 3> t;
  std::size_t n = 0;
  for (int l = 0; l < 4; ++l)
    if (l != static_cast<int>(lifted)) t[n++] = feet[static_cast<std::size_t>(l)].head<2>();
  return t;
}

// Area of the convex hull of four points (the support polygon with all feet down). In convex
// position the points sorted by angle about their centroid bound it (shoelace) and no
// triangle of them is larger; with one point inside the others' triangle that triangle is the
// hull and the shoelace is smaller. So the hull's area is the larger of the two.
inline double hull_area(const FootSet& feet) {
  std::array<Eigen::Vector2d, 4> p;
  for (std::size_t i = 0; i < 4; ++i) p[i] = feet[i].head<2>();
  const Eigen::Vector2d c = 0.25 * (p[0] + p[1] + p[2] + p[3]);
  std::sort(p.begin(), p.end(), [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x());
  });
  double shoelace = 0.0;
  for (std::size_t i = 0; i < 4; ++i) shoelace += p[i].x() * p[(i + 1) % 4].y() - p[(i + 1) % 4].x() * p[i].y();
  double best = 0.5 * std::abs(shoelace);
  for (std::size_t drop = 0; drop < 4; ++drop) {
    const Eigen::Vector2d& a = p[(drop + 1) % 4];
    const Eigen::Vector2d u = p[(drop + 2) % 4] - a, v = p[(drop + 3) % 4] - a;
    best = std::max(best, 0.5 * std::abs(u.x() * v.y() - u.y() * v.x()));
  }
  return best;
}

}  // namespace detail

/// The pose features of placing leg `swing` at `candidate` (a foothold on the map) while the
/// other feet stay where `current` has them; `current[swing]` is where the swinging foot
/// lifted off. Finds the body pose for the new footholds (find_pose) and writes the 26
/// features to `out`, and the pose to `pose` if given; false (and `out` untouched) if the
/// pose finder cannot reach the footholds.
template <QuadrupedModel Robot, class Out>
bool pose_features(const Robot& dog, const HeightMap& map, const FootSet& current, Leg swing,
                   const Eigen::Vector3d& candidate, double heading, Out&& out, const PoseFinderParameters& params = {},
                   BodyPose* pose_out = nullptr) {
  constexpr std::string_view where = "motif::pose_features";
  detail::check_feet(where, current);
  detail::require_finite(where, "candidate", candidate);
  detail::require_size(where, "out", out.size(), pose_feature_count);
  FootSet feet = current;
  const auto s = static_cast<std::size_t>(swing);
  feet[s] = candidate;
  const BodyPose pose = find_pose(dog, map, feet, heading, params);
  if (pose_out) *pose_out = pose;
  if (!pose.reachable) return false;
  const Eigen::Vector2d forward(std::cos(heading), std::sin(heading)), left(-forward.y(), forward.x());
  const Eigen::Vector2d step = (candidate - current[s]).head<2>();
  const Eigen::Matrix3d r = pose.rotation();
  out(0) = step.dot(forward);
  out(1) = std::abs(step.dot(left));
  // Nominal foothold: the stance foot's place under the found body.
  const Eigen::Vector3d nominal = pose.position + r * dog.foot_position(swing, dog.stance(swing));
  out(2) = (candidate.head<2>() - nominal.head<2>()).norm();
  const Leg next = next_in_gait(swing), after = next_in_gait(next);
  const auto t_next = detail::support_without(feet, next), t_after = detail::support_without(feet, after);
  out(3) = detail::inradius(t_next[0], t_next[1], t_next[2]);
  out(4) = detail::inradius(t_after[0], t_after[1], t_after[2]);
  out(5) = detail::triangle_margin(pose.position.head<2>(), t_next[0], t_next[1], t_next[2]);
  out(6) = detail::hull_area(feet);
  // Reach: joint-limit margin, leg extension (hip roll joint to foot centre over the longest reach).
  double margin = std::numeric_limits<double>::infinity(), ext_max = 0.0,
         ext_min = std::numeric_limits<double>::infinity();
  double knee_min = std::numeric_limits<double>::infinity(), shin_min = std::numeric_limits<double>::infinity();
  double knee_swing = 0.0, shin_swing = 0.0, ext_swing = 0.0;
  for (Leg l : robots::all_legs) {
    const auto i = static_cast<Index>(l);
    const SerialChain<3>& c = dog.chain(l);
    // The leg's full reach: hip pitch to knee plus knee to foot centre.
    const double reach = c.joints[2].before.translation.norm() + dog.foot[static_cast<std::size_t>(i)].norm();
    const Eigen::Vector3d q = pose.joints.segment<3>(3 * i);
    margin = std::min(margin, std::min((q - c.lower).minCoeff(), (c.upper - q).minCoeff()));
    ChainData<3> d;
    forward_kinematics(c, q, d);
    const Eigen::Vector3d foot = d.rotation[2] * dog.foot[static_cast<std::size_t>(i)] + d.origin[2];
    const double ext = (foot - c.joints[0].before.translation).norm() / reach;
    ext_max = std::max(ext_max, ext);
    ext_min = std::min(ext_min, ext);
    const Eigen::Vector3d knee = pose.position + r * d.origin[2];
    const Eigen::Vector3d foot_world = pose.position + r * foot;
    const double knee_clear = knee.z() - map.height(knee.head<2>());
    // The shin's axis from the knee to 1.5 cm short of the foot centre, every 5 mm.
    double shin_clear = std::numeric_limits<double>::infinity();
    const double len = (foot_world - knee).norm();
    const int n = std::max(2, static_cast<int>(std::ceil((len - 0.015) / 0.005)) + 1);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d p = knee + (foot_world - knee) * ((len - 0.015) / len * k / (n - 1));
      shin_clear = std::min(shin_clear, p.z() - Robot::shin_radius - map.height(p.head<2>()));
    }
    knee_min = std::min(knee_min, knee_clear);
    shin_min = std::min(shin_min, shin_clear);
    if (l == swing) knee_swing = knee_clear, shin_swing = shin_clear, ext_swing = ext;
  }
  out(7) = margin;
  out(8) = ext_swing;
  out(9) = ext_max;
  out(10) = ext_min;
  out(11) = pose.cost;
  out(12) = std::abs(pose.roll);
  out(13) = std::abs(pose.pitch);
  double mean_z = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo, others = 0.0;
  for (std::size_t l = 0; l < 4; ++l) {
    mean_z += 0.25 * feet[l].z();
    lo = std::min(lo, feet[l].z());
    hi = std::max(hi, feet[l].z());
    if (l != s) others += feet[l].z() / 3.0;
  }
  out(14) = pose.position.z() - mean_z;
  out(15) = detail::body_clearance(map, pose.position, r);
  out(16) = std::abs(std::remainder(pose.yaw - heading, 2.0 * std::numbers::pi));
  out(17) = std::max(0.0, candidate.z() - current[s].z());
  out(18) = std::max(0.0, current[s].z() - candidate.z());
  out(19) = hi - lo;
  out(20) = candidate.z() - others;
  out(21) = knee_swing;
  out(22) = shin_swing;
  out(23) = knee_min;
  out(24) = shin_min;
  double sep = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l < 4; ++l)
    if (l != s) sep = std::min(sep, (feet[l].head<2>() - candidate.head<2>()).norm());
  out(25) = sep;
  return true;
}

}  // namespace motif
