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
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/executor.hpp"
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

// Exact 1-D squared distance transform of the n samples g into d (stride s), with scratch v
// (n ints) and z (n + 1 doubles): the lower envelope of the parabolas (q - p)^2 + g[p].
inline void squared_distance_1d(const double* g, double* d, int n, std::ptrdiff_t stride, int* v, double* z) noexcept {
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

// One array holds both transforms: at a free voxel the squared distance to the nearest
// occupied one, at an occupied voxel the squared distance to the nearest free one. The other
// transform is 0 there (a voxel is its own nearest source), so nothing is lost, and memory
// traffic is half that of two arrays. "No source" is no_source (squared voxels); adding at most
// n^2 to it leaves it unchanged.
inline constexpr double no_source = 1e30;

// The first (x) pass needs no envelope: two sweeps over a row give each voxel's squared
// distance to the nearest voxel of the other kind. The envelope returns the very same numbers
// (exact small integers, or no_source itself).
inline void squared_distance_row(const std::uint8_t* cells, double* d, int n) noexcept {
  int last[2] = {-1, -1};  // nearest free / occupied voxel at or before q
  for (int q = 0; q < n; ++q) {
    const int occ = cells[q] != 0;
    last[occ] = q;
    const int other = last[1 - occ];
    d[q] = other < 0 ? no_source : double(q - other) * double(q - other);
  }
  last[0] = last[1] = -1;  // at or after q
  for (int q = n - 1; q >= 0; --q) {
    const int occ = cells[q] != 0;
    last[occ] = q;
    const int other = last[1 - occ];
    if (other >= 0) d[q] = std::min(d[q], double(other - q) * double(other - q));
  }
}

// Scratch of one worker: a tile of `lanes` gathered lines, their occupancy, and one line's
// envelope arrays.
struct EnvelopeScratch {
  static constexpr int lanes = 16;  // lines per tile: two cache lines of doubles across
  explicit EnvelopeScratch(int n)
      : v(static_cast<std::size_t>(n)),
        z(static_cast<std::size_t>(n) + 1),
        g(static_cast<std::size_t>(n)),
        out(static_cast<std::size_t>(n)),
        tile(static_cast<std::size_t>(n) * lanes),
        occupied(static_cast<std::size_t>(n) * lanes) {}
  std::vector<int> v;
  std::vector<double> z, g, out, tile;
  std::vector<std::uint8_t> occupied;
};

// A later pass over one contiguous line d (occupancy `cells`, n voxels): the envelope of each
// transform that has a voxel of its kind on the line (a line of free voxels needs one).
inline void squared_distance_line(const std::uint8_t* cells, double* d, int n, EnvelopeScratch& s) noexcept {
  bool kinds[2] = {false, false};
  for (int q = 0; q < n; ++q) kinds[cells[q]] = true;
  for (int kind = 0; kind < 2; ++kind) {
    if (!kinds[kind]) continue;
    // "From a voxel of `kind` to the other kind": the other kind's voxels are the sources.
    for (int q = 0; q < n; ++q) s.g[static_cast<std::size_t>(q)] = cells[q] == kind ? d[q] : 0.0;
    squared_distance_1d(s.g.data(), s.out.data(), n, 1, s.v.data(), s.z.data());
    for (int q = 0; q < n; ++q)
      if (cells[q] == kind) d[q] = s.out[static_cast<std::size_t>(q)];
  }
}

// `count` (at most lanes) neighbouring lines along a strided axis, starting at offset `first`:
// gathered into a tile row by row (whole cache lines are read), transformed, scattered back.
inline void squared_distance_lines(const std::uint8_t* cells, double* d, std::ptrdiff_t first, int count, int n,
                                   std::ptrdiff_t stride, EnvelopeScratch& s) noexcept {
  for (int q = 0; q < n; ++q) {
    const std::ptrdiff_t at = first + q * stride;
    for (int b = 0; b < count; ++b) {
      const std::size_t t = static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(q);
      s.tile[t] = d[at + b];
      s.occupied[t] = cells[at + b] != 0;
    }
  }
  for (int b = 0; b < count; ++b) {
    const std::size_t t = static_cast<std::size_t>(b) * static_cast<std::size_t>(n);
    squared_distance_line(s.occupied.data() + t, s.tile.data() + t, n, s);
  }
  for (int q = 0; q < n; ++q) {
    const std::ptrdiff_t at = first + q * stride;
    for (int b = 0; b < count; ++b)
      d[at + b] = s.tile[static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(q)];
  }
}

// The combined squared transform of `cells` (see no_source) into `d`: rows along x, then lines
// along y, then z. Each slab of a pass is one task of `executor`; a line's result does not
// depend on which worker computes it, so the field is bit-identical for every executor.
template <class Executor>
void squared_distance_3d(const std::vector<std::uint8_t>& cells, const Eigen::Vector3i& size, std::vector<double>& d,
                         std::vector<EnvelopeScratch>& scratch, Executor& executor) {
  const int nx = size.x(), ny = size.y(), nz = size.z();
  const std::ptrdiff_t sy = nx, sz = std::ptrdiff_t(nx) * ny;
  executor.parallel_for(static_cast<std::size_t>(nz), [&](std::size_t k, std::size_t) {
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t row = j * sy + std::ptrdiff_t(k) * sz;
      squared_distance_row(cells.data() + row, d.data() + row, nx);
    }
  });
  constexpr int lanes = EnvelopeScratch::lanes;
  // Lines along `axis_stride` (n voxels), all x positions of the plane starting at `plane`.
  const auto plane_lines = [&](std::ptrdiff_t plane, int n, std::ptrdiff_t axis_stride, EnvelopeScratch& s) {
    for (int i = 0; i < nx; i += lanes)
      squared_distance_lines(cells.data(), d.data(), plane + i, std::min(lanes, nx - i), n, axis_stride, s);
  };
  if (ny > 1)
    executor.parallel_for(static_cast<std::size_t>(nz), [&](std::size_t k, std::size_t w) {
      plane_lines(std::ptrdiff_t(k) * sz, ny, sy, scratch[w]);
    });
  if (nz > 1)
    executor.parallel_for(static_cast<std::size_t>(ny), [&](std::size_t j, std::size_t w) {
      plane_lines(std::ptrdiff_t(j) * sy, nz, sz, scratch[w]);
    });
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
      : SignedDistanceField(grid, sequential_, max_distance) {}

  /// The same field computed on `executor` (a ThreadPool, say), slabs of voxels being its
  /// tasks: bit-identical to the sequential one.
  template <class Executor>
  requires requires(Executor& e) { e.workers(); }
  SignedDistanceField(const VoxelGrid& grid, Executor& executor, double max_distance = 1e6)
      : origin_(grid.origin()), resolution_(grid.resolution()), size_(grid.size()) {
    detail::require_positive("motif::SignedDistanceField", "max_distance", max_distance);
    const std::size_t n = grid.cells().size();
    std::vector<detail::EnvelopeScratch> scratch(executor.workers(), detail::EnvelopeScratch(size_.maxCoeff()));
    distance_.resize(n);
    detail::squared_distance_3d(grid.cells(), size_, distance_, scratch, executor);
    const double half = 0.5 * resolution_;
    const std::size_t slab = static_cast<std::size_t>(size_.x()) * static_cast<std::size_t>(size_.y());
    BlockScratch blocks = start_block_minima();
    executor.parallel_for(static_cast<std::size_t>(size_.z()), [&](std::size_t k, std::size_t) {
      for (std::size_t c = k * slab; c < (k + 1) * slab; ++c) {
        const double r = resolution_ * std::sqrt(distance_[c]);  // to the nearest voxel of the other kind
        distance_[c] = std::clamp(grid.cells()[c] != 0 ? half - r : r - half, -max_distance, max_distance);
      }
      block_minima_of_slab(k, blocks);  // while the slab is in cache
    });
    finish_block_minima(blocks, executor);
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

  /// A lower bound on distance(p), from a table of minima over blocks of voxels: cheaper than
  /// the interpolation, for callers that only need to know that p is farther than some
  /// threshold (the obstacle cost, for spheres far from everything). Throws like distance().
  double distance_lower_bound(const Eigen::Vector3d& p) const {
    // Written out as in distance(): detail::require_finite measured 25% slower here.
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) [[unlikely]]
      detail::fail_argument("motif::SignedDistanceField::distance_lower_bound", "p", "must be finite");
    // The cell distance() picks, to within one voxel (a product, not its division): each
    // block's minimum covers one voxel more on either side than the cells it holds.
    std::size_t block = 0;
    for (int a = 0; a < 3; ++a) {
      const double u = std::min(std::max((p(a) - origin_(a)) * inverse_resolution_, 0.0), last_voxel_[a]);
      block += (static_cast<std::size_t>(u) / block_voxels) * block_stride_[a];
    }
    return block_min_[block];
  }

 private:
  // Blocks of 4^3 voxels. Block b of an axis holds the cells whose lower corner is in
  // [4b, 4b + 3]; distance() may pick one cell to either side of what distance_lower_bound
  // computes, so the minimum runs over the corners [4b - 1, 4b + 5]. The interpolation is a
  // convex combination of its corners, but rounded: the bound is lowered by a margin far
  // above that rounding (three lerps: about 10 ulps of the largest corner).
  static constexpr std::size_t block_voxels = 4;
  struct BlockScratch {
    std::vector<double> along_x, along_y, largest;  // minima along x, then y, per slab; max |d|
  };
  static void span(std::size_t b, std::size_t size, std::size_t& lo, std::size_t& hi) noexcept {
    lo = block_voxels * b > 0 ? block_voxels * b - 1 : 0;
    hi = std::min(size - 1, block_voxels * b + block_voxels + 1);
  }
  BlockScratch start_block_minima() {
    inverse_resolution_ = 1.0 / resolution_;
    for (int a = 0; a < 3; ++a) {
      blocks_(a) = (size_(a) + block_voxels - 1) / block_voxels;
      last_voxel_[a] = size_(a) - 1;
    }
    block_stride_ = {1, static_cast<std::size_t>(blocks_.x()),
                     static_cast<std::size_t>(blocks_.x()) * static_cast<std::size_t>(blocks_.y())};
    const auto sy = static_cast<std::size_t>(size_.y()), sz = static_cast<std::size_t>(size_.z());
    const auto bx = static_cast<std::size_t>(blocks_.x()), by = static_cast<std::size_t>(blocks_.y());
    return {std::vector<double>(bx * sy * sz), std::vector<double>(bx * by * sz), std::vector<double>(sz)};
  }
  // Separable: minima along x per row, then along y, of slab k (plain std::min loops, no
  // branch on the data), and the slab's largest |distance| for the margin.
  void block_minima_of_slab(std::size_t k, BlockScratch& s) const noexcept {
    const auto sx = static_cast<std::size_t>(size_.x()), sy = static_cast<std::size_t>(size_.y());
    const auto bx = static_cast<std::size_t>(blocks_.x()), by = static_cast<std::size_t>(blocks_.y());
    double big = 0.0;
    for (std::size_t j = 0; j < sy; ++j) {
      const double* row = distance_.data() + (k * sy + j) * sx;
      for (std::size_t i = 0; i < sx; ++i) big = std::max(big, std::abs(row[i]));
      for (std::size_t b = 0; b < bx; ++b) {
        std::size_t lo = 0, hi = 0;
        span(b, sx, lo, hi);
        double m = row[lo];
        for (std::size_t i = lo + 1; i <= hi; ++i) m = std::min(m, row[i]);
        s.along_x[(k * sy + j) * bx + b] = m;
      }
    }
    s.largest[k] = big;
    for (std::size_t b = 0; b < by; ++b) {
      std::size_t lo = 0, hi = 0;
      span(b, sy, lo, hi);
      double* out = s.along_y.data() + (k * by + b) * bx;
      std::copy_n(s.along_x.data() + (k * sy + lo) * bx, bx, out);
      for (std::size_t j = lo + 1; j <= hi; ++j) {
        const double* in = s.along_x.data() + (k * sy + j) * bx;
        for (std::size_t i = 0; i < bx; ++i) out[i] = std::min(out[i], in[i]);
      }
    }
  }
  // Then along z, blocks of slabs being the tasks, lowered by the margin.
  template <class Executor>
  void finish_block_minima(const BlockScratch& s, Executor& executor) {
    const auto sz = static_cast<std::size_t>(size_.z());
    const std::size_t plane = static_cast<std::size_t>(blocks_.x()) * static_cast<std::size_t>(blocks_.y());
    const double margin = 1e-12 * *std::max_element(s.largest.begin(), s.largest.end());
    block_min_.resize(plane * static_cast<std::size_t>(blocks_.z()));
    executor.parallel_for(static_cast<std::size_t>(blocks_.z()), [&](std::size_t b, std::size_t) {
      std::size_t lo = 0, hi = 0;
      span(b, sz, lo, hi);
      double* out = block_min_.data() + b * plane;
      std::copy_n(s.along_y.data() + lo * plane, plane, out);
      for (std::size_t k = lo + 1; k <= hi; ++k) {
        const double* in = s.along_y.data() + k * plane;
        for (std::size_t ij = 0; ij < plane; ++ij) out[ij] = std::min(out[ij], in[ij]);
      }
      for (std::size_t ij = 0; ij < plane; ++ij) out[ij] -= margin;
    });
  }

  std::size_t index(int i, int j, int k) const noexcept {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size_.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(size_.y()) * static_cast<std::size_t>(k));
  }
  inline static SequentialExecutor sequential_;
  Eigen::Vector3d origin_;
  double resolution_;
  Eigen::Vector3i size_;
  std::vector<double> distance_;
  double inverse_resolution_ = 0.0;
  Eigen::Vector3i blocks_ = Eigen::Vector3i::Zero();
  std::array<double, 3> last_voxel_{};         // size - 1 per axis
  std::array<std::size_t, 3> block_stride_{};  // of block_min_ per axis
  std::vector<double> block_min_;              // per block of voxels: a lower bound of distance() there
};

}  // namespace motif
