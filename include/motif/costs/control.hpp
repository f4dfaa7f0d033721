// The control cost J_u of seed eq 3.2 (squared velocities, accelerations or jerks along the
// trajectory, endpoints padded) as a cost term, so that its weight (w_R of eq 4.3) can be a
// feature weight, learned with the rest inside a WeightedSum. Users who do not learn it keep
// Problem::control_weight (set it to 0 when this term is in the cost, or J_u counts twice).
//
// Per column it is the share that STOMP charges each waypoint (ControlCost::add_per_column),
// so the columns sum to J_u. The gradient is exact, endpoint columns included.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/smoothing/control_cost.hpp"

namespace motif {

template <int Dof>
class ControlTerm {
 public:
  static constexpr std::string_view where = "motif::ControlTerm";
  static constexpr std::string_view name() noexcept { return "control"; }

  /// The control cost of a problem's shape: problem.control_cost() gives it.
  explicit ControlTerm(ControlCost<Dof> control) : control_(std::move(control)) {}

  const ControlCost<Dof>& control_cost() const noexcept { return control_; }

  void evaluate(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Eigen::VectorXd> cost) const {
    check(x);
    detail::require_size(where, "cost", cost.size(), x.cols());
    cost.setZero();
    control_.add_per_column(x, 1.0, cost);
  }

  double gradient(const Trajectory<Dof>& x, double /*dt*/, Eigen::Ref<Trajectory<Dof>> grad) const {
    check(x);
    detail::require_size(where, "grad", grad.cols(), x.cols(), "columns");
    const Index n = control_.waypoints();
    auto inner = grad.middleCols(1, n);
    control_.gradient(x, inner);
    // J_u is quadratic, so central differences at the two fixed columns are exact to rounding.
    Trajectory<Dof> probe = x;
    for (const Index t : {Index{0}, n + 1})
      for (Index d = 0; d < x.rows(); ++d) {
        const double keep = probe(d, t), h = 1e-3 * (1.0 + std::abs(keep));
        probe(d, t) = keep + h;
        const double up = control_.value(probe);
        probe(d, t) = keep - h;
        const double down = control_.value(probe);
        probe(d, t) = keep;
        grad(d, t) = (up - down) / (2.0 * h);
      }
    return control_.value(x);
  }

 private:
  void check(const Trajectory<Dof>& x) const {
    detail::require_size(where, "x", x.rows(), control_.dimensions(), "rows");
    detail::require_size(where, "x", x.cols(), control_.waypoints() + 2, "columns");
  }
  ControlCost<Dof> control_;
};

}  // namespace motif
