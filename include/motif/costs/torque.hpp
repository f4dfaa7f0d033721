// The torque cost of seed eqs 3.33-3.34: per column, the summed |tau_j| (optionally scaled
// per joint) that inverse dynamics asks for to follow the trajectory, with velocities and
// accelerations finite-differenced along it. The ends are padded with the start and goal
// (the robot rests there), as in the control cost's difference matrices.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/costs/detail/local_gradient.hpp"
#include "motif/robot/chain.hpp"

namespace motif {

template <int Dof>
class TorqueCost {
 public:
  explicit TorqueCost(const SerialChain<Dof>& chain, const Eigen::Vector3d& gravity = Eigen::Vector3d(0, 0, -9.81))
      : TorqueCost(chain, gravity, JointVector<Dof>::Ones(chain.dof())) {}

  /// `scale` multiplies each joint's |tau| (e.g. 1 / torque limit).
  TorqueCost(const SerialChain<Dof>& chain, const Eigen::Vector3d& gravity, const JointVector<Dof>& scale)
      : chain_(chain), gravity_(gravity), scale_(scale) {
    constexpr std::string_view where = "motif::TorqueCost";
    detail::require_finite(where, "gravity", gravity);
    detail::require_size(where, "scale", scale_.size(), chain.dof());
    detail::require_finite(where, "scale", scale_);
    if ((scale_.array() < 0.0).any()) detail::fail_argument(where, "scale", "must be non-negative");
  }

  void evaluate(const Trajectory<Dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> cost) const {
    check(x, dt);
    for (Index t = 0; t < x.cols(); ++t) cost(t) = column(x, dt, t);
  }

  /// Central differences, re-evaluating only the three columns an entry reaches.
  double gradient(const Trajectory<Dof>& x, double dt, Eigen::Ref<Trajectory<Dof>> grad) const {
    check(x, dt);
    return detail::local_gradient<Dof>(x, 1, 1e-6, [&](const Trajectory<Dof>& y, Index t) { return column(y, dt, t); }, grad);
  }

  /// The joint torques at column t (velocities and accelerations by padded central differences).
  JointVector<Dof> torques(const Trajectory<Dof>& x, double dt, Index t) const {
    const Index T = x.cols();
    const JointVector<Dof> prev = x.col(t > 0 ? t - 1 : 0), next = x.col(t + 1 < T ? t + 1 : T - 1);
    const JointVector<Dof> qd = (next - prev) / (2.0 * dt);
    const JointVector<Dof> qdd = (next - 2.0 * x.col(t) + prev) / (dt * dt);
    thread_local ChainData<Dof> data;
    JointVector<Dof> tau(chain_.dof());
    inverse_dynamics(chain_, x.col(t), qd, qdd, gravity_, data, tau);
    return tau;
  }

 private:
  double column(const Trajectory<Dof>& x, double dt, Index t) const {
    return torques(x, dt, t).cwiseAbs().cwiseProduct(scale_).sum();
  }
  void check(const Trajectory<Dof>& x, double dt) const {
    detail::require_size("motif::TorqueCost", "x", x.rows(), chain_.dof(), "rows");
    detail::require_positive("motif::TorqueCost", "dt", dt);
  }
  SerialChain<Dof> chain_;
  Eigen::Vector3d gravity_;
  JointVector<Dof> scale_;
};

}  // namespace motif
