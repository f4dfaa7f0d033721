// The trajectory features of the seed's sec 4.4 (inverse RL of STOMP costs): per column of an
// arm trajectory, the unweighted terms that a learned cost w . phi(t) combines. With the
// WAM's 7 joints and 6 sigmoids they are the seed's 36:
//   potential        a smooth distance-field potential (CHOMP's, Ratliff et al. 2009) of every
//                    body sphere, times its speed
//   sigmoid[k]       per centre c_k, sum over spheres of 1 / (1 + exp(slope (d - c_k))) times
//                    the sphere's speed (d: distance of the sphere's surface to the nearest
//                    obstacle), as the original code
//   collision        an exact collision flag (0 or 1) from a `Collision` predicate, if given
//                    (collision/scene.hpp has the FCL one: costs/ does not include FCL)
//   ee_v*, ee_w*     the squared x, y, z components of the tool point's linear and the end
//   ee_a*, ee_dw*    link's angular velocity and acceleration (world frame): 12
//   qd[j], qdd[j]    squared joint velocities and accelerations: 2 x dof
//   approach         1 - a(t) . a(goal), a the approach axis of the end link in the world
//   posture          a configuration cost C(q) (e.g. the IK domain's), if given
// Rates are finite differences over dt with the arm at rest before the first and after the
// last column (the column is repeated): central differences inside, and at the ends what
// the repeated column gives. Positions and rotations come from forward kinematics alone;
// angular rates from the rotation logarithm of neighbouring columns.
//
// The features are a FeatureCost term (feature_count, features, feature_names), so that
// SignedWeightedSum<Dof, ArmTrajectoryFeatures<...>> is the very cost STOMP then optimises
// with learned weights.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/concepts/distance_field.hpp"
#include "motif/concepts/robot_model.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/robot/body.hpp"

namespace motif {

/// No collision flag / no posture cost: the row is left out.
struct NoCollisionFlag {};
struct NoPostureCost {};

struct ArmFeatureParameters {
  double potential_epsilon = 0.04;  ///< m: the smooth potential is zero beyond this clearance
  std::vector<double> sigmoid_centres{-0.025, 0.0, 0.025, 0.05, 0.075, 0.10};  ///< m
  double sigmoid_slope = 200.0;                                                ///< 1/m
  Index end_link = 1;                                                          ///< the link whose rates count
  Eigen::Vector3d tool_point = Eigen::Vector3d::Zero();                        ///< in the end link's frame
  Eigen::Vector3d approach_axis = Eigen::Vector3d::UnitZ();                    ///< in the end link's frame, unit

  void validate(std::string_view where, Index links) const {
    detail::require_positive(where, "params.potential_epsilon", potential_epsilon);
    for (double c : sigmoid_centres)
      if (!std::isfinite(c)) detail::fail_argument(where, "params.sigmoid_centres", "must be finite");
    detail::require_positive(where, "params.sigmoid_slope", sigmoid_slope);
    detail::require_in_range(where, "params.end_link", static_cast<double>(end_link), 1.0, static_cast<double>(links));
    detail::require_finite(where, "params.tool_point", tool_point);
    detail::require_finite(where, "params.approach_axis", approach_axis);
    if (std::abs(approach_axis.norm() - 1.0) > 1e-9)
      detail::fail_argument(where, "params.approach_axis", "must be a unit vector");
  }
};

namespace detail {

// The rotation vector (axis times angle) of a rotation matrix. Near the identity (where
// neighbouring columns are) from the skew part, with the angle recovered by asin; elsewhere
// through Eigen's angle-axis.
inline Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d v(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  const double s = 0.5 * v.norm();  // sin(angle)
  const double c = 0.5 * (r.trace() - 1.0);
  if (c > 0.9) {
    if (s < 1e-12) return 0.5 * v;
    return (std::asin(std::min(s, 1.0)) / s) * 0.5 * v;
  }
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

}  // namespace detail

template <FrameModel Robot, DistanceField Field, class Posture = NoPostureCost, class Collision = NoCollisionFlag>
class ArmTrajectoryFeatures {
  static_assert(std::is_same_v<typename Robot::Scalar, double>, "motif::ArmTrajectoryFeatures needs a double model");

 public:
  static constexpr int Dof = Robot::compile_time_dof;
  static constexpr bool has_collision = !std::is_same_v<Collision, NoCollisionFlag>;
  static constexpr bool has_posture = !std::is_same_v<Posture, NoPostureCost>;
  static constexpr std::string_view where = "motif::ArmTrajectoryFeatures";
  static_assert(
      !has_collision ||
          requires(const Collision& c, const JointVector<Dof>& q) {
            { c.collides(q) } -> std::convertible_to<bool>;
          },
      "motif::ArmTrajectoryFeatures: Collision needs `bool collides(const JointVector<Dof>&) const`");
  static_assert(
      !has_posture ||
          requires(const Posture& p, const JointVector<Dof>& q) {
            { p.value(q) } -> std::convertible_to<double>;
          },
      "motif::ArmTrajectoryFeatures: Posture needs `double value(const JointVector<Dof>&) const`");

  struct Workspace {
    typename Robot::Data data;
    Eigen::MatrixXd centres, distance;      // 3S x T sphere centres, S x T surface distances
    Eigen::MatrixXd tool;                   // 3 x T tool point
    std::vector<Eigen::Matrix3d> rotation;  // end link, per column
    Eigen::MatrixXd omega;                  // 3 x (T + 1): angular velocity between columns
  };

  /// `field` is held by reference and must outlive the features; the rest is copied.
  ArmTrajectoryFeatures(const Robot& robot, std::vector<BodySphere> spheres, const Field& field,
                        ArmFeatureParameters params, Posture posture = {}, Collision collision = {})
      : robot_(robot),
        spheres_(std::move(spheres)),
        field_(&field),
        params_(std::move(params)),
        posture_(std::move(posture)),
        collision_(std::move(collision)) {
    validate_model(robot_, where);
    if (spheres_.empty()) detail::fail_argument(where, "spheres", "is empty");
    check_spheres(where, spheres_, robot_.link_count());
    params_.validate(where, robot_.link_count());
  }
  ArmTrajectoryFeatures(const Robot&, std::vector<BodySphere>, Field&&, ArmFeatureParameters, Posture = {},
                        Collision = {}) = delete;  // would dangle

  static constexpr std::string_view name() noexcept { return "arm"; }
  const Robot& robot() const noexcept { return robot_; }
  const ArmFeatureParameters& parameters() const noexcept { return params_; }
  const Posture& posture() const noexcept { return posture_; }
  const Collision& collision() const noexcept { return collision_; }

  Index sigmoid_count() const noexcept { return static_cast<Index>(params_.sigmoid_centres.size()); }
  // Row layout.
  Index potential_row() const noexcept { return 0; }
  Index sigmoid_row(Index k) const noexcept { return 1 + k; }
  Index collision_row() const noexcept { return 1 + sigmoid_count(); }  // when has_collision
  Index rate_row() const noexcept { return 1 + sigmoid_count() + (has_collision ? 1 : 0); }
  Index joint_velocity_row(Index j) const noexcept { return rate_row() + 12 + j; }
  Index joint_acceleration_row(Index j) const noexcept { return rate_row() + 12 + robot_.dof() + j; }
  Index approach_row() const noexcept { return rate_row() + 12 + 2 * robot_.dof(); }
  Index posture_row() const noexcept { return approach_row() + 1; }  // when has_posture
  Index feature_count() const noexcept { return approach_row() + 1 + (has_posture ? 1 : 0); }

  std::vector<std::string> feature_names() const {
    std::vector<std::string> n{"potential"};
    for (Index k = 0; k < sigmoid_count(); ++k) n.push_back("sigmoid[" + detail::describe(k) + "]");
    if constexpr (has_collision) n.push_back("collision");
    for (const char* kind : {"ee_v", "ee_w", "ee_a", "ee_dw"})
      for (const char* axis : {"x", "y", "z"}) n.push_back(std::string(kind) + axis);
    for (Index j = 0; j < robot_.dof(); ++j) n.push_back("qd[" + detail::describe(j) + "]");
    for (Index j = 0; j < robot_.dof(); ++j) n.push_back("qdd[" + detail::describe(j) + "]");
    n.push_back("approach");
    if constexpr (has_posture) n.push_back("posture");
    return n;
  }

  Workspace make_workspace() const { return Workspace{robot_.make_data(), {}, {}, {}, {}, {}}; }

  /// Features of every column of x (dof x T) into f (feature_count() x T).
  void features(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f, Workspace& ws) const {
    detail::require_size(where, "x", x.rows(), robot_.dof(), "rows");
    detail::require_at_least(where, "x.cols()", x.cols(), 2);
    detail::require_positive(where, "dt", dt);
    detail::require_size(where, "f", f.rows(), feature_count(), "rows");
    detail::require_size(where, "f", f.cols(), x.cols(), "columns");
    const Index T = x.cols(), S = static_cast<Index>(spheres_.size());
    ws.centres.resize(3 * S, T);
    ws.distance.resize(S, T);
    ws.tool.resize(3, T);
    ws.rotation.resize(static_cast<std::size_t>(T));
    ws.omega.resize(3, T + 1);
    f.setZero();
    // Pass 1: kinematics, distances and the per-column rows that need nothing else.
    for (Index t = 0; t < T; ++t) {
      const JointVector<Dof> q = x.col(t);
      forward_kinematics(robot_, q, ws.data);
      for (Index s = 0; s < S; ++s) {
        const BodySphere& b = spheres_[static_cast<std::size_t>(s)];
        const Eigen::Vector3d c = link_point(robot_, ws.data, b.link, b.center);
        ws.centres.template block<3, 1>(3 * s, t) = c;
        ws.distance(s, t) = field_->distance(c, nullptr) - b.radius;
      }
      const Eigen::Isometry3d pose = link_pose(robot_, ws.data, params_.end_link);
      ws.tool.col(t) = pose * params_.tool_point;
      ws.rotation[static_cast<std::size_t>(t)] = pose.linear();
      if constexpr (has_collision) f(collision_row(), t) = collision_.collides(q) ? 1.0 : 0.0;
      if constexpr (has_posture) f(posture_row(), t) = posture_.value(q);
    }
    const Eigen::Vector3d goal_axis = ws.rotation.back() * params_.approach_axis;
    // omega(:, t) is the angular velocity from column t - 1 to t (zero before and after).
    ws.omega.col(0).setZero();
    ws.omega.col(T).setZero();
    for (Index t = 1; t < T; ++t)
      ws.omega.col(t) = detail::rotation_log(ws.rotation[static_cast<std::size_t>(t)] *
                                             ws.rotation[static_cast<std::size_t>(t - 1)].transpose()) /
                        dt;
    const double eps = params_.potential_epsilon, slope = params_.sigmoid_slope;
    const Index r = rate_row(), n = robot_.dof();
    for (Index t = 0; t < T; ++t) {
      const Index prev = t > 0 ? t - 1 : 0, next = t + 1 < T ? t + 1 : T - 1;
      const double h = 0.5 / dt;
      // Obstacles: each sphere's potential and sigmoids times its speed.
      for (Index s = 0; s < S; ++s) {
        const double speed =
            h * (ws.centres.template block<3, 1>(3 * s, next) - ws.centres.template block<3, 1>(3 * s, prev)).norm();
        if (speed == 0.0) continue;
        const double d = ws.distance(s, t);
        const double potential = d < 0.0 ? 0.5 * eps - d : d <= eps ? 0.5 * (d - eps) * (d - eps) / eps : 0.0;
        f(potential_row(), t) += potential * speed;
        for (Index k = 0; k < sigmoid_count(); ++k)
          f(sigmoid_row(k), t) +=
              speed / (1.0 + std::exp(slope * (d - params_.sigmoid_centres[static_cast<std::size_t>(k)])));
      }
      // End-effector rates.
      const Eigen::Vector3d v = h * (ws.tool.col(next) - ws.tool.col(prev));
      const Eigen::Vector3d a = (ws.tool.col(next) - 2.0 * ws.tool.col(t) + ws.tool.col(prev)) / (dt * dt);
      const Eigen::Vector3d w = 0.5 * (ws.omega.col(t) + ws.omega.col(t + 1));
      const Eigen::Vector3d dw = (ws.omega.col(t + 1) - ws.omega.col(t)) / dt;
      f.template block<3, 1>(r, t) = v.array().square();
      f.template block<3, 1>(r + 3, t) = w.array().square();
      f.template block<3, 1>(r + 6, t) = a.array().square();
      f.template block<3, 1>(r + 9, t) = dw.array().square();
      // Joint rates.
      for (Index j = 0; j < n; ++j) {
        const double qd = h * (x(j, next) - x(j, prev));
        const double qdd = (x(j, next) - 2.0 * x(j, t) + x(j, prev)) / (dt * dt);
        f(joint_velocity_row(j), t) = qd * qd;
        f(joint_acceleration_row(j), t) = qdd * qdd;
      }
      f(approach_row(), t) = 1.0 - (ws.rotation[static_cast<std::size_t>(t)] * params_.approach_axis).dot(goal_axis);
    }
  }
  void features(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::MatrixXd> f) const {
    Workspace ws = make_workspace();
    features(x, dt, f, ws);
  }

 private:
  Robot robot_;
  std::vector<BodySphere> spheres_;
  const Field* field_;
  ArmFeatureParameters params_;
  Posture posture_;
  Collision collision_;
};

}  // namespace motif
