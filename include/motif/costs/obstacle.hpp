// The obstacle cost of seed eq 3.30 (after CHOMP, Ratliff et al. 2009): the robot is a set of
// spheres, and every sphere b pays
//   max(clearance + r_b - d(x_b), 0) * |xdot_b|
// at each column, with d the signed distance field and xdot_b the sphere's workspace
// velocity (central differences over dt, one-sided at the two ends). The velocity factor
// stops the optimiser from rushing through an obstacle to shorten its stay there.
//
// The gradient is the exact derivative of this discretised cost (sphere Jacobians times
// the field's gradient, plus the terms through the velocities), for CHOMP.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/concepts/distance_field.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/robot/body.hpp"
#include "motif/robot/chain.hpp"

namespace motif {

template <int Dof, DistanceField Field>
class ObstacleCost {
 public:
  /// `field` is held by reference and must outlive the cost; chain and spheres are copied.
  ObstacleCost(const SerialChain<Dof>& chain, std::vector<BodySphere> spheres, const Field& field,
               double clearance)
      : chain_(chain), spheres_(std::move(spheres)), field_(&field), clearance_(clearance) {
    constexpr std::string_view where = "motif::ObstacleCost";
    detail::require_non_negative(where, "clearance", clearance);
    if (spheres_.empty()) detail::fail_argument(where, "spheres", "is empty");
    for (const BodySphere& b : spheres_) {
      detail::require_in_range(where, "spheres[].link", static_cast<double>(b.link), 0.0,
                               static_cast<double>(chain_.dof()));
      detail::require_non_negative(where, "spheres[].radius", b.radius);
      detail::require_finite(where, "spheres[].center", b.center);
    }
  }

  double clearance() const noexcept { return clearance_; }
  const std::vector<BodySphere>& spheres() const noexcept { return spheres_; }

  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    Workspace& ws = fill(x, dt, false);
    cost.setZero();
    for (Index t = 0; t < x.cols(); ++t)
      for (Index s = 0; s < S(); ++s)
        if (ws.depth(s, t) > 0.0) cost(t) += ws.depth(s, t) * velocity(ws, s, t, dt).norm();
  }

  /// Summed cost; `grad` gets its derivative by every entry of x (endpoint columns too).
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const {
    Workspace& ws = fill(x, dt, true);
    const Index T = x.cols();
    // d cost / d (sphere centre), 3 x S per column.
    ws.dcenter.setZero(3 * S(), T);
    double total = 0.0;
    for (Index t = 0; t < T; ++t)
      for (Index s = 0; s < S(); ++s) {
        const double h = ws.depth(s, t);
        if (h <= 0.0) continue;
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
    // Chain rule through each column's sphere Jacobians (axes and joint points kept by fill).
    grad.setZero();
    for (Index t = 0; t < T; ++t) {
      if (ws.dcenter.col(t).isZero(0.0)) continue;
      for (Index s = 0; s < S(); ++s) {
        const BodySphere& b = spheres_[static_cast<std::size_t>(s)];
        const Eigen::Vector3d gc = ws.dcenter.template block<3, 1>(3 * s, t);
        if (b.link == 0 || gc.isZero(0.0)) continue;
        const Eigen::Vector3d c = ws.centers.template block<3, 1>(3 * s, t);
        for (Index i = 0; i < b.link; ++i) {
          const Eigen::Vector3d axis = ws.axes.template block<3, 1>(3 * i, t);
          grad(i, t) += gc.dot(axis.cross(c - ws.joint_points.template block<3, 1>(3 * i, t)));
        }
      }
    }
    return total;
  }

  /// True when no sphere comes closer than clearance + radius to an obstacle at any column:
  /// the planner's own test of a collision-free trajectory (the exact test is FCL's).
  bool clear(const Trajectory<Dof>& x) const {
    Workspace& ws = fill(x, 1.0, false);
    return (ws.depth.array() <= 0.0).all();
  }

 private:
  struct Workspace {
    ChainData<Dof> data;
    Eigen::MatrixXd centers, depth, field_gradient, dcenter;
    Eigen::MatrixXd axes, joint_points;  // 3 Dof x T, for the gradient
  };
  Index S() const noexcept { return static_cast<Index>(spheres_.size()); }

  // Sphere centres (3S x T) and penetrations max(clearance + r - d, 0) (S x T), and with
  // `gradients` the field gradients at the centres. The workspace is per thread because
  // evaluate is const and called from several workers at once.
  Workspace& fill(const Trajectory<Dof>& x, double dt, bool gradients) const {
    constexpr std::string_view where = "motif::ObstacleCost";
    detail::require_size(where, "x", x.rows(), chain_.dof(), "rows");
    detail::require_at_least(where, "x.cols()", x.cols(), 2);
    detail::require_positive(where, "dt", dt);
    thread_local Workspace ws;
    const Index T = x.cols();
    ws.data.resize(chain_.dof());
    ws.centers.resize(3 * S(), T);
    ws.depth.resize(S(), T);
    if (gradients) {
      ws.field_gradient.resize(3 * S(), T);
      ws.axes.resize(3 * chain_.dof(), T);
      ws.joint_points.resize(3 * chain_.dof(), T);
    }
    Eigen::Vector3d g;
    for (Index t = 0; t < T; ++t) {
      forward_kinematics(chain_, x.col(t), ws.data);
      if (gradients)
        for (Index i = 0; i < chain_.dof(); ++i) {
          ws.axes.template block<3, 1>(3 * i, t) = ws.data.axis[static_cast<std::size_t>(i)];
          ws.joint_points.template block<3, 1>(3 * i, t) = ws.data.joint_point[static_cast<std::size_t>(i)];
        }
      for (Index s = 0; s < S(); ++s) {
        const BodySphere& b = spheres_[static_cast<std::size_t>(s)];
        const Eigen::Vector3d c = b.link == 0 ? b.center
                                              : Eigen::Vector3d(ws.data.rotation[static_cast<std::size_t>(b.link - 1)] * b.center +
                                                                ws.data.origin[static_cast<std::size_t>(b.link - 1)]);
        ws.centers.template block<3, 1>(3 * s, t) = c;
        const double d = field_->distance(c, gradients ? &g : nullptr);
        const double h = clearance_ + b.radius - d;
        ws.depth(s, t) = h > 0.0 ? h : 0.0;
        if (gradients) ws.field_gradient.template block<3, 1>(3 * s, t) = h > 0.0 ? g : Eigen::Vector3d::Zero();
      }
    }
    return ws;
  }

  static Eigen::Vector3d velocity(const Workspace& ws, Index s, Index t, double dt) {
    const Index T = ws.depth.cols();
    if (t == 0) return (ws.centers.template block<3, 1>(3 * s, 1) - ws.centers.template block<3, 1>(3 * s, 0)) / dt;
    if (t == T - 1)
      return (ws.centers.template block<3, 1>(3 * s, T - 1) - ws.centers.template block<3, 1>(3 * s, T - 2)) / dt;
    return (ws.centers.template block<3, 1>(3 * s, t + 1) - ws.centers.template block<3, 1>(3 * s, t - 1)) / (2.0 * dt);
  }

  SerialChain<Dof> chain_;
  std::vector<BodySphere> spheres_;
  const Field* field_;
  double clearance_;
};

}  // namespace motif
