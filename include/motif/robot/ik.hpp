// Inverse kinematics for any FrameModel (a SerialChain, or your own robot): damped least squares to a position (and
// optionally an orientation), and the null-space iteration of seed eq 4.8, which follows a task constraint f(q) = x_des
// while descending a user cost C(q) in the null space.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <optional>

#include "motif/concepts/robot_model.hpp"
#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/robot/chain.hpp"

namespace motif {

struct IkParameters {
  int max_iterations = 200;
  double damping = 1e-2;                ///< lambda of (J J' + lambda^2 I)
  double position_tolerance = 1e-6;     ///< metres
  double orientation_tolerance = 1e-5;  ///< radians
  double max_step = 0.2;                ///< largest joint change per iteration (rad)
  double null_space_step = 0.1;         ///< alpha of eq 4.8
  double step_tolerance = 1e-9;         ///< null_space_ik stops once a step moves no joint further (rad)
};

template <int Dof>
struct IkResult {
  Status status = Status::NotRun;  ///< Converged, MaxIterations or NonFinite
  JointVector<Dof> q;
  int iterations = 0;
  double position_error = 0.0, orientation_error = 0.0;
};

/// The IK target: a point fixed in frame `link` should reach `position`, and (if given) the
/// link frame should reach `orientation`.
struct IkTarget {
  Index link = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::optional<Eigen::Matrix3d> orientation;
};

namespace detail {

template <class Robot>
void ik_error(const Robot& robot, const typename Robot::Data& data, const IkTarget& target,
              Eigen::Matrix<double, 6, 1>& e) {
  const Eigen::Isometry3d pose = link_pose(robot, data, target.link);
  e.head<3>() = target.position - pose * target.point;
  if (target.orientation) {
    const Eigen::AngleAxisd aa(*target.orientation * pose.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
  } else {
    e.tail<3>().setZero();
  }
}

template <class Robot>
void check_ik(std::string_view where, const Robot& robot, const IkTarget& t,
              const JointVector<Robot::compile_time_dof>& q0, const IkParameters& p) {
  validate_model(robot, where);
  require_size(where, "q0", q0.size(), robot.dof());
  require_finite(where, "q0", q0);
  require_in_range(where, "target.link", static_cast<double>(t.link), 1.0, static_cast<double>(robot.link_count()));
  require_finite(where, "target.point", t.point);
  require_finite(where, "target.position", t.position);
  if (t.orientation) {
    require_finite(where, "target.orientation", *t.orientation);
    const Eigen::Matrix3d& r = *t.orientation;
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0.0)
      fail_argument(where, "target.orientation", "is not a rotation (R'R = I, det R = 1)");
  }
  require_at_least(where, "params.max_iterations", p.max_iterations, 1);
  require_positive(where, "params.damping", p.damping);
  require_positive(where, "params.position_tolerance", p.position_tolerance);
  require_positive(where, "params.orientation_tolerance", p.orientation_tolerance);
  require_positive(where, "params.max_step", p.max_step);
}

}  // namespace detail

/// Damped least squares from q0, within the chain's joint limits. An unreachable target ends
/// with MaxIterations and the closest configuration found.
template <FrameModel Robot, int Dof = Robot::compile_time_dof>
IkResult<Dof> solve_ik(const Robot& chain, const IkTarget& target, const std::type_identity_t<JointVector<Dof>>& q0,
                       const IkParameters& params = {}) {
  detail::check_ik("motif::solve_ik", chain, target, q0, params);
  const Index n = chain.dof();
  const int rows = target.orientation ? 6 : 3;
  const JointVector<Dof> lower = chain.lower_limits(), upper = chain.upper_limits();
  IkResult<Dof> r;
  r.q = q0.cwiseMax(lower).cwiseMin(upper);
  typename Robot::Data data = chain.make_data();
  Eigen::Matrix<double, 6, Dof> jac(6, n);
  Eigen::Matrix<double, 6, 1> e;
  for (r.iterations = 0; r.iterations <= params.max_iterations; ++r.iterations) {
    forward_kinematics(chain, r.q, data);
    detail::ik_error(chain, data, target, e);
    r.position_error = e.head<3>().norm();
    r.orientation_error = e.tail<3>().norm();
    if (!std::isfinite(r.position_error) || !std::isfinite(r.orientation_error)) {
      r.status = Status::NonFinite;
      return r;
    }
    if (r.position_error <= params.position_tolerance && r.orientation_error <= params.orientation_tolerance) {
      r.status = Status::Converged;
      return r;
    }
    if (r.iterations == params.max_iterations) break;
    jacobian(chain, data, target.link, target.point, jac);
    const Eigen::MatrixXd j = jac.topRows(rows);
    const Eigen::MatrixXd jjt =
        j * j.transpose() + params.damping * params.damping * Eigen::MatrixXd::Identity(rows, rows);
    JointVector<Dof> dq = j.transpose() * jjt.ldlt().solve(e.head(rows));
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > params.max_step) dq *= params.max_step / big;
    r.q = (r.q + dq).cwiseMax(lower).cwiseMin(upper);
  }
  r.status = Status::MaxIterations;
  return r;
}

/// Eq 4.8: q <- q + J^+ (x_des - f(q)) - alpha (I - J^+ J) grad C(q), with the damped
/// pseudo-inverse for the task step and the exact one in the null-space projector, for a position or (with
/// target.orientation) a full pose target; `cost_gradient(q, grad)` writes grad C. Each iterate is clamped to the joint
/// limits (the projector is then recomputed where the next step starts). Stops when a step moves no joint by more than
/// params.step_tolerance (Converged if the task error is then within the tolerances, else MaxIterations) or after
/// params.max_iterations steps.
template <FrameModel Robot, class CostGradient, int Dof = Robot::compile_time_dof>
IkResult<Dof> null_space_ik(const Robot& chain, const IkTarget& target,
                            const std::type_identity_t<JointVector<Dof>>& q0, CostGradient&& cost_gradient,
                            const IkParameters& params = {}) {
  detail::check_ik("motif::null_space_ik", chain, target, q0, params);
  detail::require_positive("motif::null_space_ik", "params.step_tolerance", params.step_tolerance);
  detail::require_non_negative("motif::null_space_ik", "params.null_space_step", params.null_space_step);
  const Index n = chain.dof();
  const int rows = target.orientation ? 6 : 3;
  const JointVector<Dof> lower = chain.lower_limits(), upper = chain.upper_limits();
  IkResult<Dof> r;
  r.q = q0.cwiseMax(lower).cwiseMin(upper);
  typename Robot::Data data = chain.make_data();
  Eigen::Matrix<double, 6, Dof> jac(6, n);
  Eigen::Matrix<double, 6, 1> e;
  JointVector<Dof> grad(n);
  auto errors = [&] {
    forward_kinematics(chain, r.q, data);
    detail::ik_error(chain, data, target, e);
    r.position_error = e.head<3>().norm();
    r.orientation_error = e.tail<3>().norm();
  };
  bool settled = false;
  // alpha adapts (Rprop-like): it halves whenever the projected gradient turns back on itself
  // and grows by 1.2 while the direction holds (flat self-motion valleys), up to 10 x. The
  // null-space step is also bounded by a radius that halves to half the last step at every
  // turn and grows by 1.2 otherwise: at a kink of the cost (a joint-limit ramp's start) the
  // gradient is far larger on one side, and without the bound the step back out of the ramp
  // is as large as that gradient, so the iterate crossed the kink back and forth for ever.
  double alpha = params.null_space_step, radius = params.max_step, last_step = 0.0;
  JointVector<Dof> descent = JointVector<Dof>::Zero(n), previous = JointVector<Dof>::Zero(n);
  JointVector<Dof> null_step(n);
  for (r.iterations = 0; r.iterations < params.max_iterations && !settled; ++r.iterations) {
    errors();
    jacobian(chain, data, target.link, target.point, jac);
    cost_gradient(static_cast<const JointVector<Dof>&>(r.q), grad);
    // Joints that the step would push through a limit are held (their Jacobian columns and
    // gradient entries dropped) and the step recomputed: without this the clamp and the
    // null-space term fight and the iteration never settles at a limit.
    Eigen::MatrixXd j = jac.topRows(rows);
    JointVector<Dof> g = grad, dq(n);
    for (Index pass = 0; pass <= n; ++pass) {
      const Eigen::MatrixXd jjt =
          j * j.transpose() + params.damping * params.damping * Eigen::MatrixXd::Identity(rows, rows);
      const Eigen::MatrixXd pinv = j.transpose() * jjt.ldlt().solve(Eigen::MatrixXd::Identity(rows, rows));
      // The projector from the Moore-Penrose inverse (bounded even at a singularity): the
      // damped one would leak the cost's gradient into the task and hold its error off zero.
      const Eigen::MatrixXd null =
          Eigen::MatrixXd::Identity(n, n) - j.completeOrthogonalDecomposition().pseudoInverse() * j;
      descent = null * g;
      if (pass == 0) {  // the step rules see the descent of the whole chain
        const double turn = descent.dot(previous);
        if (turn < 0.0) {
          alpha *= 0.5;
          radius = 0.5 * (last_step > 0.0 ? last_step : radius);
        } else if (turn > 0.0) {
          alpha = std::min(1.2 * alpha, 10.0 * params.null_space_step);
          radius = std::min(1.2 * radius, params.max_step);
        }
        previous = descent;
      }
      null_step = alpha * descent;
      const double length = null_step.cwiseAbs().maxCoeff();
      if (length > radius) null_step *= radius / length;
      dq = pinv * e.head(rows) - null_step;
      bool held = false;
      for (Index i = 0; i < n; ++i) {
        const bool out = (r.q(i) + dq(i) > upper(i) && r.q(i) >= upper(i) - 1e-12) ||
                         (r.q(i) + dq(i) < lower(i) && r.q(i) <= lower(i) + 1e-12);
        if (out && !j.col(i).isZero(0.0)) {
          j.col(i).setZero();
          g(i) = 0.0;
          held = true;
        } else if (out) {
          dq(i) = 0.0;
        }
      }
      if (!held) break;
    }
    last_step = null_step.cwiseAbs().maxCoeff();
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > params.max_step) dq *= params.max_step / big;
    const JointVector<Dof> next = (r.q + dq).cwiseMax(lower).cwiseMin(upper);
    if (!next.allFinite()) {
      r.status = Status::NonFinite;
      return r;
    }
    settled = (next - r.q).cwiseAbs().maxCoeff() <= params.step_tolerance;
    r.q = next;
  }
  errors();
  const bool on_task = r.position_error <= params.position_tolerance &&
                       (!target.orientation || r.orientation_error <= params.orientation_tolerance);
  r.status = settled && on_task ? Status::Converged : Status::MaxIterations;
  return r;
}

}  // namespace motif
