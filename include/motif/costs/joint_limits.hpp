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
    detail::require_finite(where, "lower", lower);
    detail::require_finite(where, "upper", upper);
    if ((upper.array() < lower.array()).any()) detail::fail_argument(where, "upper", "must not be below lower");
  }

  void evaluate(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Eigen::VectorXd> cost) const {
    check(x);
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

  /// True when every column lies within the limits.
  bool within(const Trajectory<Dof>& x) const {
    check(x);
    for (Index t = 0; t < x.cols(); ++t)
      if ((x.col(t).array() > upper_.array()).any() || (x.col(t).array() < lower_.array()).any()) return false;
    return true;
  }

 private:
  void check(const Trajectory<Dof>& x) const {
    detail::require_size("motif::JointLimitCost", "x", x.rows(), lower_.size(), "rows");
  }
  JointVector<Dof> lower_, upper_;
};

}  // namespace motif
