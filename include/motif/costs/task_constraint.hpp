// Task-constraint costs of seed eqs 3.31-3.32: per column, the summed magnitudes |v_c| of
// the violations that a user function computes from the configuration. The seed's case is
// an upright gripper: |roll| + |pitch| of a frame on the arm (a glass of water must not
// spill), which UprightViolation provides for any FrameModel.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <string_view>
#include <utility>

#include "motif/concepts/robot_model.hpp"
#include "motif/concepts/trajectory_cost.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/costs/detail/local_gradient.hpp"
#include "motif/robot/chain.hpp"

namespace motif {

/// Violation: callable as v(q) with q a JointVector<Dof>, returning an Eigen vector of
/// violation magnitudes (any size; zero when satisfied), or, when it declares a Workspace
/// and make_workspace(), as v(q, ws). It must be safe to call from several threads at once
/// (with one workspace each).
///
/// `deadband` (default 0: eq 3.32 as written) charges only max(|v_c| - deadband, 0): when
/// success means "within a tolerance", a deadband below it stops the constraint from
/// competing with the other terms where it is already met (docs/arm_planning.md).
template <int Dof, class Violation>
class TaskConstraintCost {
 public:
  static constexpr std::string_view where = "motif::TaskConstraintCost";
  struct Workspace {
    workspace_t<Violation> violation;
    JointVector<Dof> q;
    Trajectory<Dof> probe;
  };

  explicit TaskConstraintCost(Violation violation, Index dof = Dof, double deadband = 0.0)
      : violation_(std::move(violation)), dof_(dof), deadband_(deadband) {
    detail::require_at_least(where, "dof", dof, 1);
    if (Dof != Eigen::Dynamic) detail::require_size(where, "dof", dof, Dof);
    detail::require_non_negative(where, "deadband", deadband);
  }

  static constexpr std::string_view name() noexcept { return "constraint"; }
  double deadband() const noexcept { return deadband_; }
  Workspace make_workspace() const { return {make_workspace_for(violation_), JointVector<Dof>::Zero(dof_), {}}; }

  void evaluate(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Eigen::VectorXd> cost, Workspace& ws) const {
    check(x);
    detail::require_size(where, "cost", cost.size(), x.cols());
    for (Index t = 0; t < x.cols(); ++t) cost(t) = column(x, t, ws);
  }
  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    Workspace ws = make_workspace();
    evaluate(x, dt, cost, ws);
  }

  /// Central differences, one column at a time (column t depends on configuration t only).
  double gradient(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Trajectory<Dof>> grad, Workspace& ws) const {
    check(x);
    return detail::local_gradient<Dof>(
        x, 0, 1e-6, [&](const Trajectory<Dof>& y, Index t) { return column(y, t, ws); }, ws.probe, grad);
  }
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const {
    Workspace ws = make_workspace();
    return gradient(x, dt, grad, ws);
  }

  /// The largest single violation magnitude over all columns (for a tolerance test; NaN if
  /// any violation is NaN).
  double max_violation(const Trajectory<Dof>& x, Workspace& ws) const {
    check(x);
    double worst = 0.0;
    for (Index t = 0; t < x.cols(); ++t) {
      const double v = violations(x, t, ws).cwiseAbs().maxCoeff();
      if (std::isnan(v)) return v;
      worst = std::max(worst, v);
    }
    return worst;
  }
  double max_violation(const Trajectory<Dof>& x) const {
    Workspace ws = make_workspace();
    return max_violation(x, ws);
  }

  const Violation& violation() const noexcept { return violation_; }

 private:
  auto violations(const Trajectory<Dof>& x, Index t, Workspace& ws) const {
    ws.q = x.col(t);
    if constexpr (HasWorkspace<Violation>)
      return violation_(static_cast<const JointVector<Dof>&>(ws.q), ws.violation);
    else
      return violation_(static_cast<const JointVector<Dof>&>(ws.q));
  }
  double column(const Trajectory<Dof>& x, Index t, Workspace& ws) const {
    return (violations(x, t, ws).cwiseAbs().array() - deadband_).cwiseMax(0.0).sum();
  }
  void check(const Trajectory<Dof>& x) const { detail::require_size(where, "x", x.rows(), dof_, "rows"); }
  Violation violation_;
  Index dof_;
  double deadband_;
};

/// Roll and pitch of a frame fixed on a link (`offset` in that link's frame): zero when the
/// frame's z axis points straight up, whatever its yaw.
template <FrameModel Robot>
class UprightViolation {
 public:
  using Workspace = typename Robot::Data;
  static constexpr int Dof = Robot::compile_time_dof;

  UprightViolation(const Robot& robot, Index link, const RigidTransform& offset)
      : robot_(robot), link_(link), offset_(offset) {
    validate_model(robot_, "motif::UprightViolation");
    detail::require_in_range("motif::UprightViolation", "link", static_cast<double>(link), 1.0,
                             static_cast<double>(robot_.link_count()));
  }
  Workspace make_workspace() const { return robot_.make_data(); }
  Eigen::Vector2d operator()(const JointVector<Dof>& q, Workspace& data) const {
    forward_kinematics(robot_, q, data);
    const Eigen::Matrix3d frame = link_pose(robot_, data, link_).linear() * offset_.rotation;
    const Eigen::Vector3d rpy = roll_pitch_yaw(frame);
    return rpy.head<2>();
  }

 private:
  Robot robot_;
  Index link_;
  RigidTransform offset_;
};

/// The projection onto UprightViolation's zero set: every interior column of a trajectory is
/// moved, by damped Gauss-Newton steps from where it is, to a configuration whose frame has
/// its z axis straight up (roll = pitch = 0), within the joint limits. Given to STOMP as a
/// cost's project() hook (WithProjection, costs/projected.hpp), it makes every rollout and
/// every mean satisfy the constraint at its waypoints, so that exploration happens along the
/// constraint instead of across it (the lever named in docs/arm_planning.md).
///
/// With z = R e_z the frame's z axis in the world, the residual is its stereographic image
/// s = (z_x, z_y) / (1 + z_z), zero only for z straight up (not down, as (z_x, z_y) alone
/// would be) and |s| = tan(tilt / 2); dz/dq_i = w_i x z for a revolute joint with world axis
/// w_i. Steps are capped at 0.5 rad. A column it cannot bring within `tolerance` (|s|) in
/// `max_steps` keeps its last iterate: the constraint cost and the validity test still see it.
/// It needs a SerialChain (the joint axes of its forward kinematics), where UprightViolation
/// takes any FrameModel.
template <int Dof>
class UprightProjection {
 public:
  UprightProjection(const SerialChain<Dof>& chain, Index link, const RigidTransform& offset, int max_steps = 20,
                    double tolerance = 1e-6)
      : chain_(chain), link_(link), offset_(offset), max_steps_(max_steps), tolerance_(tolerance) {
    constexpr std::string_view where = "motif::UprightProjection";
    validate_model(chain_, where);
    detail::require_in_range(where, "link", static_cast<double>(link), 1.0, static_cast<double>(chain_.dof()));
    detail::require_at_least(where, "max_steps", max_steps, 1);
    detail::require_positive(where, "tolerance", tolerance);
  }

  /// Columns 1 .. T-2 (the endpoints are the problem's and stay).
  void operator()(Trajectory<Dof>& x) const {
    detail::require_size("motif::UprightProjection", "x", x.rows(), chain_.dof(), "rows");
    ChainData<Dof> data = chain_.make_data();
    JointVector<Dof> q(chain_.dof());
    for (Index t = 1; t + 1 < x.cols(); ++t) {
      q = x.col(t);
      if (!q.allFinite()) continue;  // STOMP drops a non-finite rollout; nothing to project
      project(q, data);
      x.col(t) = q;
    }
  }

  /// One configuration, in place; returns whether it ended within the tolerance.
  bool project(JointVector<Dof>& q, ChainData<Dof>& data) const {
    Eigen::Matrix<double, 2, Dof> jac(2, chain_.dof());
    for (int step = 0;; ++step) {
      forward_kinematics(chain_, q, data);
      const Eigen::Vector3d z = (link_rotation(chain_, data, link_) * offset_.rotation).col(2);
      const double up = 1.0 + z.z();
      const Eigen::Vector2d r = z.head<2>() / std::max(up, 1e-12);
      if (r.cwiseAbs().maxCoeff() <= tolerance_) return true;
      if (step == max_steps_) return false;
      jac.setZero();
      for (Index i = 0; i < link_; ++i) {
        const Eigen::Vector3d dz = Eigen::Vector3d(data.twist.template block<3, 1>(0, i)).cross(z);
        jac.col(i) = (dz.head<2>() - r * dz.z()) / std::max(up, 1e-12);
      }
      const Eigen::Matrix2d jjt = jac * jac.transpose() + 1e-9 * Eigen::Matrix2d::Identity();
      JointVector<Dof> dq = jac.transpose() * jjt.ldlt().solve(r);
      const double length = dq.norm();
      if (length > 0.5) dq *= 0.5 / length;
      q -= dq;
      q = q.cwiseMax(chain_.lower_limits()).cwiseMin(chain_.upper_limits());
    }
  }

 private:
  SerialChain<Dof> chain_;
  Index link_;
  RigidTransform offset_;
  int max_steps_;
  double tolerance_;
};

template <FrameModel Robot>
TaskConstraintCost<Robot::compile_time_dof, UprightViolation<Robot>> upright_constraint(const Robot& robot, Index link,
                                                                                        const RigidTransform& offset) {
  return TaskConstraintCost<Robot::compile_time_dof, UprightViolation<Robot>>(
      UprightViolation<Robot>(robot, link, offset), robot.dof());
}

}  // namespace motif
