// Task-constraint costs of seed eqs 3.31-3.32: per column, the summed magnitudes |v_c| of
// the violations that a user function computes from the configuration. The seed's case is
// an upright gripper: |roll| + |pitch| of a frame on the arm (a glass of water must not
// spill), which UprightViolation provides.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <utility>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/costs/detail/local_gradient.hpp"
#include "motif/robot/chain.hpp"

namespace motif {

/// Violation: callable as v(const JointVector<Dof>& q) returning an Eigen vector of
/// violation magnitudes (any size; zero when satisfied). It must be safe to call from
/// several threads at once.
///
/// `deadband` (default 0: eq 3.32 as written) charges only max(|v_c| - deadband, 0): when
/// success means "within a tolerance", a deadband below it stops the constraint from
/// competing with the other terms where it is already met (docs/arm_planning.md).
template <int Dof, class Violation>
class TaskConstraintCost {
 public:
  explicit TaskConstraintCost(Violation violation, Index dof = Dof, double deadband = 0.0)
      : violation_(std::move(violation)), dof_(dof), deadband_(deadband) {
    detail::require_at_least("motif::TaskConstraintCost", "dof", dof, 1);
    detail::require_non_negative("motif::TaskConstraintCost", "deadband", deadband);
  }

  double deadband() const noexcept { return deadband_; }

  void evaluate(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Eigen::VectorXd> cost) const {
    check(x);
    for (Index t = 0; t < x.cols(); ++t) cost(t) = column(x, t);
  }

  /// Central differences, one column at a time (column t depends on configuration t only).
  double gradient(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Trajectory<Dof>> grad) const {
    check(x);
    return detail::local_gradient<Dof>(x, 0, 1e-6, [&](const Trajectory<Dof>& y, Index t) { return column(y, t); }, grad);
  }

  /// The largest single violation magnitude over all columns (for a tolerance test).
  double max_violation(const Trajectory<Dof>& x) const {
    check(x);
    double worst = 0.0;
    for (Index t = 0; t < x.cols(); ++t) worst = std::max(worst, violation_(JointVector<Dof>(x.col(t))).cwiseAbs().maxCoeff());
    return worst;
  }

  const Violation& violation() const noexcept { return violation_; }

 private:
  double column(const Trajectory<Dof>& x, Index t) const {
    return (violation_(JointVector<Dof>(x.col(t))).cwiseAbs().array() - deadband_).cwiseMax(0.0).sum();
  }
  void check(const Trajectory<Dof>& x) const {
    detail::require_size("motif::TaskConstraintCost", "x", x.rows(), dof_, "rows");
  }
  Violation violation_;
  Index dof_;
  double deadband_;
};

/// Roll and pitch of a frame fixed on a link (`offset` in that link's frame): zero when the
/// frame's z axis points straight up, whatever its yaw.
template <int Dof>
class UprightViolation {
 public:
  UprightViolation(const SerialChain<Dof>& chain, Index link, const RigidTransform& offset)
      : chain_(chain), link_(link), offset_(offset) {
    detail::require_in_range("motif::UprightViolation", "link", static_cast<double>(link), 1.0,
                             static_cast<double>(chain.dof()));
  }
  Eigen::Vector2d operator()(const JointVector<Dof>& q) const {
    thread_local ChainData<Dof> data;
    forward_kinematics(chain_, q, data);
    const Eigen::Vector3d rpy = roll_pitch_yaw(link_pose(data, link_, offset_).linear());
    return rpy.head<2>();
  }

 private:
  SerialChain<Dof> chain_;
  Index link_;
  RigidTransform offset_;
};

template <int Dof>
TaskConstraintCost<Dof, UprightViolation<Dof>> upright_constraint(const SerialChain<Dof>& chain, Index link,
                                                                  const RigidTransform& offset) {
  return TaskConstraintCost<Dof, UprightViolation<Dof>>(UprightViolation<Dof>(chain, link, offset), chain.dof());
}

}  // namespace motif
