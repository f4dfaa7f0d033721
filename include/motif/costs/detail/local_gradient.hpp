// Central-difference gradients of costs whose column t depends only on columns
// t - halfwidth .. t + halfwidth: perturbing one entry re-evaluates just the columns it can
// reach, so the gradient costs O(Dof T (2 halfwidth + 1)) column evaluations, not O(Dof T^2).
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "motif/core/types.hpp"

namespace motif::detail {

/// `column(x, t)` is the cost of column t. `probe` is the caller's scratch (a copy of x is
/// perturbed in it). Returns the summed cost; writes d(sum)/dx.
template <int Dof, class Column>
double local_gradient(const Trajectory<Dof>& x, Index halfwidth, double step, const Column& column,
                      Trajectory<Dof>& probe, Eigen::Ref<Trajectory<Dof>> grad) {
  probe = x;
  const Index T = x.cols();
  double total = 0.0;
  for (Index t = 0; t < T; ++t) total += column(probe, t);
  for (Index s = 0; s < T; ++s) {
    const Index lo = std::max<Index>(s - halfwidth, 0), hi = std::min(s + halfwidth, T - 1);
    for (Index d = 0; d < x.rows(); ++d) {
      const double keep = probe(d, s);
      double up = 0.0, down = 0.0;
      probe(d, s) = keep + step;
      for (Index t = lo; t <= hi; ++t) up += column(probe, t);
      probe(d, s) = keep - step;
      for (Index t = lo; t <= hi; ++t) down += column(probe, t);
      probe(d, s) = keep;
      grad(d, s) = (up - down) / (2.0 * step);
    }
  }
  return total;
}

}  // namespace motif::detail
