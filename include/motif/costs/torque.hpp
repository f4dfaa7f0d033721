// The torque cost of seed eqs 3.33-3.34: per column, the summed |tau_j| (optionally scaled
// per joint) that inverse dynamics asks for to follow the trajectory, with velocities and
// accelerations finite-differenced along it. The ends are padded with the start and goal
// (the robot rests there), as in the control cost's difference matrices. Any DynamicsModel.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "motif/concepts/robot_model.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/costs/detail/local_gradient.hpp"

namespace motif {

template <class Robot>
class TorqueCost {
  static_assert(detail::explain_dynamics_model<Robot>());

 public:
  static constexpr int Dof = Robot::compile_time_dof;
  static constexpr std::string_view where = "motif::TorqueCost";

  struct Workspace {
    typename Robot::Data data;
    JointVector<Dof> qd, qdd, tau;
    Trajectory<Dof> probe;  // for the gradient's differences
  };

  explicit TorqueCost(const Robot& robot, const Eigen::Vector3d& gravity = Eigen::Vector3d(0, 0, -9.81))
      : TorqueCost(robot, gravity, JointVector<Dof>::Ones(robot.dof())) {}

  /// `scale` multiplies each joint's |tau| (e.g. 1 / torque limit).
  TorqueCost(const Robot& robot, const Eigen::Vector3d& gravity, const JointVector<Dof>& scale)
      : robot_(robot), gravity_(gravity), scale_(scale) {
    validate_model(robot_, where);
    detail::require_finite(where, "gravity", gravity);
    detail::require_size(where, "scale", scale_.size(), robot_.dof());
    detail::require_finite(where, "scale", scale_);
    if ((scale_.array() < 0.0).any()) detail::fail_argument(where, "scale", "must be non-negative");
  }

  static constexpr std::string_view name() noexcept { return "torque"; }
  Workspace make_workspace() const {
    const Index n = robot_.dof();
    return {robot_.make_data(), JointVector<Dof>::Zero(n), JointVector<Dof>::Zero(n), JointVector<Dof>::Zero(n), {}};
  }

  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost, Workspace& ws) const {
    check(x, dt);
    detail::require_size(where, "cost", cost.size(), x.cols());
    for (Index t = 0; t < x.cols(); ++t) cost(t) = column(x, dt, t, ws);
  }
  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    Workspace ws = make_workspace();
    evaluate(x, dt, cost, ws);
  }

  /// Central differences, re-evaluating only the three columns an entry reaches.
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad, Workspace& ws) const {
    check(x, dt);
    return detail::local_gradient<Dof>(
        x, 1, 1e-6, [&](const Trajectory<Dof>& y, Index t) { return column(y, dt, t, ws); }, ws.probe, grad);
  }
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const {
    Workspace ws = make_workspace();
    return gradient(x, dt, grad, ws);
  }

  /// The joint torques at column t (velocities and accelerations by padded central
  /// differences), left in ws.tau.
  const JointVector<Dof>& torques(const Trajectory<Dof>& x, double dt, Index t, Workspace& ws) const {
    const Index T = x.cols();
    const Index prev = t > 0 ? t - 1 : 0, next = t + 1 < T ? t + 1 : T - 1;
    ws.qd = (x.col(next) - x.col(prev)) / (2.0 * dt);
    ws.qdd = (x.col(next) - 2.0 * x.col(t) + x.col(prev)) / (dt * dt);
    inverse_dynamics(robot_, x.col(t), ws.qd, ws.qdd, gravity_, ws.data, ws.tau);
    return ws.tau;
  }
  JointVector<Dof> torques(const Trajectory<Dof>& x, double dt, Index t) const {
    Workspace ws = make_workspace();
    return torques(x, dt, t, ws);
  }

 private:
  double column(const Trajectory<Dof>& x, double dt, Index t, Workspace& ws) const {
    return torques(x, dt, t, ws).cwiseAbs().cwiseProduct(scale_).sum();
  }
  void check(const Trajectory<Dof>& x, double dt) const {
    detail::require_size(where, "x", x.rows(), robot_.dof(), "rows");
    detail::require_positive(where, "dt", dt);
  }
  Robot robot_;
  Eigen::Vector3d gravity_;
  JointVector<Dof> scale_;
};

}  // namespace motif
