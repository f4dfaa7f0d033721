// Smooth exploration noise eps ~ N(0, sigma^2 R^{-1}) (seed sec 3.2.4), per dimension.
// With R = L L', eps = sigma L^{-T} z for z ~ N(0, I): one banded back-substitution, O(N p)
// per dimension. The noise lives on the free waypoints only, so the endpoints stay fixed.
#pragma once

#include <Eigen/Core>

#include "motif/core/random.hpp"
#include "motif/smoothing/banded.hpp"

namespace motif {

/// Fills eps (Dof x N) with smooth noise; row d has standard deviation scale sigma(d).
/// Draws in column-major order, so fixed and dynamic Dof see the same numbers.
template <class Derived, class SigmaDerived, class Generator>
void sample_smooth_noise(const BandedCholesky& chol, const Eigen::MatrixBase<SigmaDerived>& sigma, Generator& gen,
                         Eigen::MatrixBase<Derived>& eps) noexcept {
  for (Index t = 0; t < eps.cols(); ++t)
    for (Index d = 0; d < eps.rows(); ++d) eps(d, t) = standard_normal(gen);
  chol.solve_upper_in_place(eps);
  for (Index t = 0; t < eps.cols(); ++t) eps.col(t).array() *= sigma.array();
}

}  // namespace motif
