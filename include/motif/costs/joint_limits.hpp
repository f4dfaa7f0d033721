// The joint-limit cost of seed eq 3.35: per column, the summed amount by which joints pass
// their limits (linear in the violation, zero inside the limits).
#pragma once

#include <Eigen/Core>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

template <int Dof>
class JointLimitCost {
 public:
  JointLimitCost(const JointVector<Dof>& lower, const JointVector<Dof>& upper) : lower_(lower), upper_(upper) {
    constexpr std::string_view where = "motif::JointLimitCost";
    detail::require_size(where, "upper", upper.size(), lower.size());
    // Infinite limits (a continuous joint) are allowed; NaN is not.
    if (lower.array().isNaN().any()) detail::fail_argument(where, "lower", "must not be NaN");
    if (upper.array().isNaN().any()) detail::fail_argument(where, "upper", "must not be NaN");
    if ((upper.array() < lower.array()).any()) detail::fail_argument(where, "upper", "must not be below lower");
  }

  static constexpr std::string_view name() noexcept { return "joint_limits"; }
  void evaluate(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Eigen::VectorXd> cost) const {
    check(x);
    detail::require_size("motif::JointLimitCost", "cost", cost.size(), x.cols());
    for (Index t = 0; t < x.cols(); ++t)
      cost(t) = ((x.col(t) - upper_).cwiseMax(0.0) + (lower_ - x.col(t)).cwiseMax(0.0)).sum();
  }

  double gradient(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Trajectory<Dof>> grad) const {
    check(x);
    double total = 0.0;
    for (Index t = 0; t < x.cols(); ++t)
      for (Index j = 0; j < x.rows(); ++j) {
        const double q = x(j, t);
        total += std::max(q - upper_(j), 0.0) + std::max(lower_(j) - q, 0.0);
        grad(j, t) = q > upper_(j) ? 1.0 : (q < lower_(j) ? -1.0 : 0.0);
      }
    return total;
  }

  const JointVector<Dof>& lower() const noexcept { return lower_; }
  const JointVector<Dof>& upper() const noexcept { return upper_; }

  /// Writes the projection of x onto the limits (every column clamped), for a project hook.
  void clamp(Trajectory<Dof>& x) const {
    for (Index t = 0; t < x.cols(); ++t) x.col(t) = x.col(t).cwiseMax(lower_).cwiseMin(upper_);
  }

  /// True when every column lies within the limits (false for a NaN entry).
  bool within(const Trajectory<Dof>& x) const {
    check(x);
    for (Index t = 0; t < x.cols(); ++t)
      if (!((x.col(t).array() <= upper_.array()).all() && (x.col(t).array() >= lower_.array()).all())) return false;
    return true;
  }

 private:
  void check(const Trajectory<Dof>& x) const {
    detail::require_size("motif::JointLimitCost", "x", x.rows(), lower_.size(), "rows");
  }
  JointVector<Dof> lower_, upper_;
};

}  // namespace motif
