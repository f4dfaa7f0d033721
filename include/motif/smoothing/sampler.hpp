// Smooth exploration noise eps ~ N(0, sigma^2 R^{-1}) (seed sec 3.2.4), per dimension.
// With R = L L', eps = sigma L^{-T} z for z ~ N(0, I): one banded back-substitution, O(N p)
// per dimension. The noise lives on the free waypoints only, so the endpoints stay fixed.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>

#include "motif/core/random.hpp"
#include "motif/smoothing/banded.hpp"

namespace motif {

/// Fills eps (Dof x N) with smooth noise; row d has standard deviation scale sigma(d).
/// The normals come from fill_standard_normals in column-major order, so fixed and dynamic
/// Dof see the same numbers. eps needs direct access (a matrix, a Map or a Block).
template <class Derived, class SigmaDerived, class Generator>
void sample_smooth_noise(const BandedCholesky& chol, const Eigen::MatrixBase<SigmaDerived>& sigma, Generator& gen,
                         Eigen::MatrixBase<Derived>& eps) noexcept {
  const auto size = static_cast<std::size_t>(eps.size());
  // Storage in column-major order without gaps: fill it directly.
  const bool contiguous = eps.innerStride() == 1 &&
                          (Derived::IsRowMajor ? eps.rows() <= 1 : eps.cols() <= 1 || eps.outerStride() == eps.rows());
  if (contiguous) {
    fill_standard_normals(gen, eps.derived().data(), size);
  } else {  // strided or row-major: the same numbers in the same order, a pair at a time
    const Index rows = eps.rows();
    for (std::size_t i = 0; i < size; i += 2) {
      double pair[2];
      fill_standard_normals(gen, pair, std::min<std::size_t>(2, size - i));
      for (std::size_t j = 0; j < 2 && i + j < size; ++j) {
        const auto flat = static_cast<Index>(i + j);
        eps(flat % rows, flat / rows) = pair[j];
      }
    }
  }
  chol.solve_upper_in_place(eps);
  for (Index t = 0; t < eps.cols(); ++t) eps.col(t).array() *= sigma.array();
}

}  // namespace motif
