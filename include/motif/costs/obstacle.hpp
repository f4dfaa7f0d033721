// The obstacle cost of seed eq 3.30 (after CHOMP, Ratliff et al. 2009): the robot is a set of
// spheres, and every sphere b pays
//   max(clearance + r_b - d(x_b), 0) * |xdot_b|
// at each column, with d the signed distance field and xdot_b the sphere's workspace
// velocity (central differences over dt, one-sided at the two ends). The velocity factor
// stops the optimiser from rushing through an obstacle to shorten its stay there.
//
// Any RobotModel works: spheres are (link, centre in that link, radius) triples placed by
// link_point and differentiated through point_jacobian. The gradient is the exact derivative
// of this discretised cost (sphere Jacobians times the field's gradient, plus the terms
// through the velocities), for CHOMP.
//
// A distance that is NaN or infinite is never free: the sphere's penetration becomes NaN, so
// the column's cost is NaN (STOMP gives such a rollout zero probability) and clear() is false.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/concepts/distance_field.hpp"
#include "motif/concepts/robot_model.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/robot/body.hpp"

namespace motif {

template <class Robot, DistanceField Field>
class ObstacleCost {
  static_assert(detail::explain_robot_model<Robot>());
  static_assert(std::is_same_v<typename Robot::Scalar, double>,
                "motif::ObstacleCost needs a double-valued robot model");

 public:
  static constexpr int Dof = Robot::compile_time_dof;
  static constexpr std::string_view where = "motif::ObstacleCost";

  /// Scratch of one worker: forward kinematics, sphere centres and penetrations per column.
  struct Workspace {
    typename Robot::Data data;
    Eigen::MatrixXd centers, depth, field_gradient, dcenter;
    Eigen::Matrix<double, 3, Dof> jac;
  };

  /// `field` is held by reference and must outlive the cost; robot and spheres are copied.
  ObstacleCost(const Robot& robot, std::vector<BodySphere> spheres, const Field& field, double clearance)
      : robot_(robot), spheres_(std::move(spheres)), field_(&field), clearance_(clearance) {
    validate_model(robot_, where);
    detail::require_non_negative(where, "clearance", clearance);
    if (spheres_.empty()) detail::fail_argument(where, "spheres", "is empty");
    check_spheres(where, spheres_, robot_.link_count());
  }
  ObstacleCost(const Robot&, std::vector<BodySphere>, Field&&, double) = delete;  // would dangle

  static constexpr std::string_view name() noexcept { return "obstacle"; }
  double clearance() const noexcept { return clearance_; }
  const std::vector<BodySphere>& spheres() const noexcept { return spheres_; }
  const Robot& robot() const noexcept { return robot_; }

  Workspace make_workspace() const {
    Workspace ws{robot_.make_data(), {}, {}, {}, {}, Eigen::Matrix<double, 3, Dof>::Zero(3, robot_.dof())};
    return ws;
  }

  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost, Workspace& ws) const {
    detail::require_size(where, "cost", cost.size(), x.cols());
    fill(x, dt, ws);
    cost.setZero();
    for (Index t = 0; t < x.cols(); ++t)
      for (Index s = 0; s < S(); ++s) {
        const double h = ws.depth(s, t);
        if (h > 0.0 || std::isnan(h)) cost(t) += h * velocity(ws, s, t, dt).norm();
      }
  }
  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    Workspace ws = make_workspace();
    evaluate(x, dt, cost, ws);
  }

  /// Summed cost; `grad` gets its derivative by every entry of x (endpoint columns too).
  ///
  /// Four passes: the sphere centres of every column (as the value does), the penetrations
  /// and field gradients, d cost / d centre (the velocities couple each column with its
  /// neighbours), and the chain rule through the sphere Jacobians, which needs forward
  /// kinematics again only at the columns where some sphere has a non-zero derivative.
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad, Workspace& ws) const {
    detail::require_size(where, "grad", grad.rows(), x.rows(), "rows");
    detail::require_size(where, "grad", grad.cols(), x.cols(), "columns");
    check(x, dt);
    const Index T = x.cols();
    place_all_spheres(x, ws);
    ws.depth.resize(S(), T);
    ws.field_gradient.resize(3 * S(), T);
    for (Index t = 0; t < T; ++t) measure_spheres(t, true, ws);
    ws.dcenter.setZero(3 * S(), T);
    double total = 0.0;
    bool undefined = false;
    for (Index t = 0; t < T; ++t)  // column t's cost into d cost / d centre of t - 1 .. t + 1
      for (Index s = 0; s < S(); ++s) {
        const double h = ws.depth(s, t);
        if (std::isnan(h)) undefined = true;
        if (!(h > 0.0)) continue;
        const Eigen::Vector3d v = velocity(ws, s, t, dt);
        const double speed = v.norm();
        total += h * speed;
        ws.dcenter.template block<3, 1>(3 * s, t) -= speed * ws.field_gradient.template block<3, 1>(3 * s, t);
        if (speed == 0.0) continue;
        const Eigen::Vector3d u = (h / speed) * v;  // d(h |v|) / dv
        // v(t) = (c(t+1) - c(t-1)) / (2 dt) inside, one-sided differences at the ends.
        const Index next = std::min(t + 1, T - 1), prev = std::max<Index>(t - 1, 0);
        const double k = (t == 0 || t == T - 1) ? 1.0 / dt : 0.5 / dt;
        ws.dcenter.template block<3, 1>(3 * s, next) += k * u;
        ws.dcenter.template block<3, 1>(3 * s, prev) -= k * u;
      }
    grad.setZero();
    for (Index t = 0; t < T; ++t) {  // through the sphere Jacobians of column t
      if (ws.dcenter.col(t).isZero(0.0)) continue;
      forward_kinematics(robot_, x.col(t), ws.data);
      for (Index s = 0; s < S(); ++s) {
        const BodySphere& b = spheres_[static_cast<std::size_t>(s)];
        const Eigen::Vector3d gc = ws.dcenter.template block<3, 1>(3 * s, t);
        if (b.link == 0 || gc.isZero(0.0)) continue;
        const Eigen::Vector3d c = ws.centers.template block<3, 1>(3 * s, t);
        if constexpr (requires { add_point_jacobian_transpose(robot_, ws.data, b.link, c, gc, grad.col(t)); }) {
          add_point_jacobian_transpose(robot_, ws.data, b.link, c, gc, grad.col(t));  // the model's fast path
        } else {
          point_jacobian(robot_, ws.data, b.link, c, ws.jac);
          grad.col(t).noalias() += ws.jac.transpose() * gc;
        }
      }
    }
    return undefined ? std::numeric_limits<double>::quiet_NaN() : total;
  }
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const {
    Workspace ws = make_workspace();
    return gradient(x, dt, grad, ws);
  }

  /// True when no sphere comes closer than clearance + radius to an obstacle at any column
  /// (and no distance is NaN or infinite): the planner's own test of a collision-free
  /// trajectory (the exact test is FCL's).
  bool clear(const Trajectory<Dof>& x, Workspace& ws) const {
    fill(x, 1.0, ws);
    return (ws.depth.array() <= 0.0).all();
  }
  bool clear(const Trajectory<Dof>& x) const {
    Workspace ws = make_workspace();
    return clear(x, ws);
  }

 private:
  Index S() const noexcept { return static_cast<Index>(spheres_.size()); }

  void check(const Trajectory<Dof>& x, double dt) const {
    detail::require_size(where, "x", x.rows(), robot_.dof(), "rows");
    detail::require_at_least(where, "x.cols()", x.cols(), 2);
    detail::require_positive(where, "dt", dt);
  }

  // Column t's sphere centres from the robot data of that column.
  void place_spheres(const typename Robot::Data& data, Index t, Workspace& ws) const {
    for (Index s = 0; s < S(); ++s) {
      const BodySphere& b = spheres_[static_cast<std::size_t>(s)];
      ws.centers.template block<3, 1>(3 * s, t) = link_point(robot_, data, b.link, b.center);
    }
  }

  // Column t's penetrations max(clearance + r - d, 0) at the placed centres (NaN for a
  // non-finite distance) and, with `gradients`, the field gradients there.
  void measure_spheres(Index t, bool gradients, Workspace& ws) const {
    Eigen::Vector3d g;
    for (Index s = 0; s < S(); ++s) {
      const BodySphere& b = spheres_[static_cast<std::size_t>(s)];
      const Eigen::Vector3d c = ws.centers.template block<3, 1>(3 * s, t);
      // A field that bounds its distance cheaply lets far spheres skip the interpolation:
      // below the threshold's h <= 0, so their depth is 0 either way and their field
      // gradient unused, 0 (the same bits).
      if constexpr (requires { field_->distance_lower_bound(c); }) {
        if (field_->distance_lower_bound(c) >= clearance_ + b.radius) {
          ws.depth(s, t) = 0.0;
          if (gradients) ws.field_gradient.template block<3, 1>(3 * s, t).setZero();
          continue;
        }
      }
      const double d = field_->distance(c, gradients ? &g : nullptr);
      const double h = std::isfinite(d) ? clearance_ + b.radius - d : std::numeric_limits<double>::quiet_NaN();
      ws.depth(s, t) = h > 0.0 || std::isnan(h) ? h : 0.0;
      if (gradients) ws.field_gradient.template block<3, 1>(3 * s, t) = h > 0.0 ? g : Eigen::Vector3d::Zero();
    }
  }

  // Sphere centres (3S x T) of every column. A model that places body spheres along a whole
  // trajectory at once (SerialChain: several columns per SIMD pass,
  // robot/lane_kinematics.hpp) does so; any other goes column by column.
  void place_all_spheres(const Trajectory<Dof>& x, Workspace& ws) const {
    if constexpr (requires { sphere_centers(robot_, spheres_, x, ws.centers); }) {
      sphere_centers(robot_, spheres_, x, ws.centers);
    } else {
      ws.centers.resize(3 * S(), x.cols());
      for (Index t = 0; t < x.cols(); ++t) {
        forward_kinematics(robot_, x.col(t), ws.data);
        place_spheres(ws.data, t, ws);
      }
    }
  }

  // Sphere centres (3S x T) and penetrations (S x T) of every column.
  void fill(const Trajectory<Dof>& x, double dt, Workspace& ws) const {
    check(x, dt);
    place_all_spheres(x, ws);
    ws.depth.resize(S(), x.cols());
    for (Index t = 0; t < x.cols(); ++t) measure_spheres(t, false, ws);
  }

  static Eigen::Vector3d velocity(const Workspace& ws, Index s, Index t, double dt) {
    const Index T = ws.depth.cols();
    if (t == 0) return (ws.centers.template block<3, 1>(3 * s, 1) - ws.centers.template block<3, 1>(3 * s, 0)) / dt;
    if (t == T - 1)
      return (ws.centers.template block<3, 1>(3 * s, T - 1) - ws.centers.template block<3, 1>(3 * s, T - 2)) / dt;
    return (ws.centers.template block<3, 1>(3 * s, t + 1) - ws.centers.template block<3, 1>(3 * s, t - 1)) / (2.0 * dt);
  }

  Robot robot_;
  std::vector<BodySphere> spheres_;
  const Field* field_;
  double clearance_;
};

}  // namespace motif
