// Voxel grids and their exact signed Euclidean distance transform (seed eq 3.30: STOMP's
// obstacle cost reads distances and gradients of a signed distance field).
//
// The transform is the separable algorithm of Felzenszwalb and Huttenlocher (2012): an
// exact 1-D squared-distance transform (lower envelope of parabolas) along x, then y, then z,
// O(voxels) in all. Signed distances are measured between voxel centres and shifted by half
// a voxel so that the field is zero on the faces between free and occupied voxels:
//   free voxel:      d = (distance to the nearest occupied centre) - resolution / 2
//   occupied voxel:  d = -(distance to the nearest free centre) + resolution / 2
// A grid with no occupied voxel gets +infinity-like large values (max_distance).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

class VoxelGrid {
 public:
  /// At most 2^31 cells (2 GiB of occupancy, 16 GiB of distances): beyond that sizes are an error.
  static constexpr long long max_cells = 1LL << 31;

  VoxelGrid(const Eigen::Vector3d& origin, double resolution, const Eigen::Vector3i& size)
      : origin_(origin), resolution_(resolution), size_(size) {
    constexpr std::string_view where = "motif::VoxelGrid";
    detail::require_finite(where, "origin", origin);
    detail::require_positive(where, "resolution", resolution);
    for (int a = 0; a < 3; ++a) detail::require_at_least(where, "size", size(a), 1);
    // The product in 64 bits: in int it overflows (and would allocate nothing, then be written).
    const long long cells = static_cast<long long>(size.x()) * size.y() * size.z();
    if (cells > max_cells)
      detail::fail_argument(where, "size",
                            "has " + detail::describe(cells) + " cells, more than " + detail::describe(max_cells));
    occupied_.assign(static_cast<std::size_t>(cells), 0);
  }

  const Eigen::Vector3d& origin() const noexcept { return origin_; }  ///< centre of voxel (0,0,0)
  double resolution() const noexcept { return resolution_; }
  const Eigen::Vector3i& size() const noexcept { return size_; }
  std::size_t index(int i, int j, int k) const noexcept {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size_.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(size_.y()) * static_cast<std::size_t>(k));
  }
  bool occupied(int i, int j, int k) const noexcept { return occupied_[index(i, j, k)] != 0; }
  void set_occupied(int i, int j, int k, bool value = true) {
    if (i < 0 || j < 0 || k < 0 || i >= size_.x() || j >= size_.y() || k >= size_.z())
      detail::fail_argument("motif::VoxelGrid::set_occupied", "(i, j, k)", "is outside the grid");
    occupied_[index(i, j, k)] = value ? 1 : 0;
  }
  Eigen::Vector3d center(int i, int j, int k) const noexcept {
    return origin_ + resolution_ * Eigen::Vector3d(i, j, k);
  }
  const std::vector<std::uint8_t>& cells() const noexcept { return occupied_; }

 private:
  Eigen::Vector3d origin_;
  double resolution_;
  Eigen::Vector3i size_;
  std::vector<std::uint8_t> occupied_;
};

namespace detail {

// Exact 1-D squared distance transform of f (n samples, stride s) into d, with scratch v, z.
inline void squared_distance_1d(const double* f, double* d, int n, std::ptrdiff_t stride, int* v, double* z,
                                double* g) noexcept {
  for (int q = 0; q < n; ++q) g[q] = f[q * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  const auto meet = [&](int q, int p) {  // where parabolas rooted at q and p intersect
    return ((g[q] + double(q) * q) - (g[p] + double(p) * p)) / (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) {  // z[0] = -inf ends the loop at the first parabola at the latest
      --k;
      s = meet(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q * stride] = dq * dq + g[v[k]];
  }
}

// In place: squared distances (in voxels) from every voxel to the nearest voxel whose input
// value is 0 (inputs are 0 or a large value).
inline void squared_distance_3d(std::vector<double>& f, const Eigen::Vector3i& size) {
  const int nmax = size.maxCoeff();
  std::vector<int> v(static_cast<std::size_t>(nmax));
  std::vector<double> z(static_cast<std::size_t>(nmax) + 1), g(static_cast<std::size_t>(nmax));
  const std::ptrdiff_t sx = 1, sy = size.x(), sz = std::ptrdiff_t(size.x()) * size.y();
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j) {
      double* line = f.data() + j * sy + k * sz;
      squared_distance_1d(line, line, size.x(), sx, v.data(), z.data(), g.data());
    }
  for (int k = 0; k < size.z(); ++k)
    for (int i = 0; i < size.x(); ++i) {
      double* line = f.data() + i + k * sz;
      squared_distance_1d(line, line, size.y(), sy, v.data(), z.data(), g.data());
    }
  for (int j = 0; j < size.y(); ++j)
    for (int i = 0; i < size.x(); ++i) {
      double* line = f.data() + i + j * sy;
      squared_distance_1d(line, line, size.z(), sz, v.data(), z.data(), g.data());
    }
}

}  // namespace detail

/// A signed distance field on a voxel grid, with trilinear interpolation of the distance and
/// its gradient. Queries outside the grid are clamped to the grid's boundary (the field is
/// continued as constant along the outward normal), so they are defined everywhere.
class SignedDistanceField {
 public:
  /// The exact signed EDT of `grid`; `max_distance` caps distances (and stands for
  /// "no obstacle at all").
  explicit SignedDistanceField(const VoxelGrid& grid, double max_distance = 1e6)
      : origin_(grid.origin()), resolution_(grid.resolution()), size_(grid.size()) {
    detail::require_positive("motif::SignedDistanceField", "max_distance", max_distance);
    const std::size_t n = grid.cells().size();
    const double big = 1e30;  // "no source" before the transform; squared voxel units
    std::vector<double> to_occupied(n), to_free(n);
    for (std::size_t c = 0; c < n; ++c) {
      const bool occ = grid.cells()[c] != 0;
      to_occupied[c] = occ ? 0.0 : big;
      to_free[c] = occ ? big : 0.0;
    }
    detail::squared_distance_3d(to_occupied, size_);
    detail::squared_distance_3d(to_free, size_);
    distance_.resize(n);
    const double half = 0.5 * resolution_;
    for (std::size_t c = 0; c < n; ++c) {
      double d;
      if (grid.cells()[c] != 0)
        d = half - resolution_ * std::sqrt(to_free[c]);
      else
        d = resolution_ * std::sqrt(to_occupied[c]) - half;
      distance_[c] = std::clamp(d, -max_distance, max_distance);
    }
  }

  double resolution() const noexcept { return resolution_; }
  const Eigen::Vector3i& size() const noexcept { return size_; }
  const Eigen::Vector3d& origin() const noexcept { return origin_; }
  /// Signed distance at the centre of voxel (i, j, k).
  double at(int i, int j, int k) const noexcept { return distance_[index(i, j, k)]; }

  /// Trilinearly interpolated distance at p; `gradient` gets its exact derivative (the
  /// gradient of the interpolant). Throws std::invalid_argument for a non-finite p.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      detail::fail_argument("motif::SignedDistanceField::distance", "p", "must be finite");
    std::size_t base = 0;
    std::size_t step[3];
    double frac[3];
    bool inside_axis[3];
    const std::size_t stride[3] = {1, static_cast<std::size_t>(size_.x()),
                                   static_cast<std::size_t>(size_.x()) * static_cast<std::size_t>(size_.y())};
    for (int a = 0; a < 3; ++a) {
      const double u = (p(a) - origin_(a)) / resolution_;
      const double hi = size_(a) - 1;
      const double uc = std::clamp(u, 0.0, hi);
      inside_axis[a] = u >= 0.0 && u <= hi;
      // Cell [b, b + 1] holding uc (the last cell for uc = hi); an axis of one voxel has none.
      const int b = size_(a) > 1 ? std::min(static_cast<int>(uc), size_(a) - 2) : 0;
      base += static_cast<std::size_t>(b) * stride[a];
      step[a] = size_(a) > 1 ? stride[a] : 0;
      frac[a] = size_(a) > 1 ? uc - b : 0.0;
    }
    const double* d = distance_.data() + base;
    const std::size_t sx = step[0], sy = step[1], sz = step[2];
    const double c000 = d[0], c100 = d[sx], c010 = d[sy], c110 = d[sx + sy];
    const double c001 = d[sz], c101 = d[sx + sz], c011 = d[sy + sz], c111 = d[sx + sy + sz];
    const double x = frac[0], y = frac[1], z = frac[2];
    const double c00 = c000 + x * (c100 - c000), c10 = c010 + x * (c110 - c010);
    const double c01 = c001 + x * (c101 - c001), c11 = c011 + x * (c111 - c011);
    const double c0 = c00 + y * (c10 - c00), c1 = c01 + y * (c11 - c01);
    if (gradient) {
      const double dx =
          (1 - z) * ((1 - y) * (c100 - c000) + y * (c110 - c010)) + z * ((1 - y) * (c101 - c001) + y * (c111 - c011));
      const double dy = (1 - z) * (c10 - c00) + z * (c11 - c01);
      const double dz = c1 - c0;
      *gradient =
          Eigen::Vector3d(inside_axis[0] && size_.x() > 1 ? dx : 0.0, inside_axis[1] && size_.y() > 1 ? dy : 0.0,
                          inside_axis[2] && size_.z() > 1 ? dz : 0.0) /
          resolution_;
    }
    return c0 + z * (c1 - c0);
  }

 private:
  std::size_t index(int i, int j, int k) const noexcept {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size_.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(size_.y()) * static_cast<std::size_t>(k));
  }
  Eigen::Vector3d origin_;
  double resolution_;
  Eigen::Vector3i size_;
  std::vector<double> distance_;
};

}  // namespace motif
