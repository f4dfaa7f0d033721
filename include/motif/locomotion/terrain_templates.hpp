// What the terrain around a foothold looks like to the foothold ranking (seed sec 5.4):
// height patches on a grid aligned with the body heading (a `TemplateGrid`, one per scale:
// 24 x 24 mm for the foot, 54 x 54 mm for clearance and drop-offs, 144 x 54 mm for shin and
// knee), the seed's 9 terrain features per scale from a least-squares quadric fit, and
// eq 5.4's template features exp(-h |t - c|^2) against a library of stored patches.
//
// Heights are relative to the foothold. Right legs see their patches mirrored in y, so
// that one model serves a left and a right leg; front and hind legs keep separate models
// (the caller's choice of library and weights).
#pragma once

#include <Eigen/Core>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/geometry/height_map.hpp"

namespace motif {

/// A patch grid of Nx x Ny points (Nx along the heading), `resolution` apart, centred at
/// `offset` from the foothold in the heading frame (x forward, y left). Points sit at cell
/// centres, so a window of length L holds L / resolution points along it.
template <int Nx, int Ny>
class TemplateGrid {
 public:
  static constexpr int nx = Nx, ny = Ny, points = Nx * Ny;
  static constexpr int terrain_feature_count = 9;
  using Patch = Eigen::Matrix<double, points, 1>;
  using TerrainFeatures = Eigen::Matrix<double, terrain_feature_count, 1>;

  /// length x width (m) at `resolution`: each must be Nx (Ny) resolutions exactly.
  TemplateGrid(double length, double width, double resolution, const Eigen::Vector2d& offset = Eigen::Vector2d::Zero())
      : resolution_(resolution), offset_(offset) {
    static_assert(Nx >= 3 && Ny >= 3, "a quadric fit needs at least 3 x 3 points");
    constexpr std::string_view where = "motif::TemplateGrid";
    detail::require_positive(where, "resolution", resolution);
    detail::require_positive(where, "length", length);
    detail::require_positive(where, "width", width);
    detail::require_finite(where, "offset", offset);
    const auto check = [&](std::string_view what, double size, int n) {
      if (std::abs(size / resolution - n) > 1e-9 * n)
        detail::fail_argument(where, what,
                              "must be " + std::to_string(n) + " resolutions (" + detail::describe(n * resolution) +
                                  " m), got " + detail::describe(size));
    };
    check("length", length, Nx);
    check("width", width, Ny);
    // Point k = a * Ny + b at ((a + 0.5 - Nx / 2), (b + 0.5 - Ny / 2)) * resolution + offset.
    for (int a = 0; a < Nx; ++a)
      for (int b = 0; b < Ny; ++b)
        local_.col(a * Ny + b) = offset + resolution * Eigen::Vector2d(a + 0.5 - 0.5 * Nx, b + 0.5 - 0.5 * Ny);
    // The quadric z = c0 + c1 x + c2 y + c3 x^2 + c4 x y + c5 y^2 in foothold-centred
    // coordinates: its least-squares solution operator, once.
    Eigen::Matrix<double, points, 6> design;
    for (int k = 0; k < points; ++k) {
      const double x = local_(0, k), y = local_(1, k);
      design.row(k) << 1.0, x, y, x * x, x * y, y * y;
    }
    gram_inverse_ = (design.transpose() * design).inverse();
    design_ = design;
  }

  double resolution() const noexcept { return resolution_; }
  const Eigen::Vector2d& offset() const noexcept { return offset_; }
  /// Points in the heading frame, relative to the foothold (before mirroring).
  const Eigen::Matrix<double, 2, points>& local_points() const noexcept { return local_; }

  /// The patch at `foothold` for a body heading `heading` (rad): heights minus the
  /// foothold's, mirrored in y if `mirror` (right legs). False if a point leaves the map
  /// (the candidate is then to be excluded and counted; `patch` is unspecified).
  bool sample(const HeightMap& map, const Eigen::Vector2d& foothold, double heading, bool mirror, Patch& patch) const {
    constexpr std::string_view where = "motif::TemplateGrid::sample";
    detail::require_finite(where, "foothold", foothold);
    if (!std::isfinite(heading)) detail::fail_argument(where, "heading", "must be finite");
    const double c = std::cos(heading), s = std::sin(heading), side = mirror ? -1.0 : 1.0;
    const auto world = [&](int k) {
      const double x = local_(0, k), y = side * local_(1, k);
      return Eigen::Vector2d(foothold.x() + c * x - s * y, foothold.y() + s * x + c * y);
    };
    // The window is the convex hull of its corner points, and the map a rectangle: if the
    // corners are on it, every point is, and the loop below needs no checks.
    for (int k : {0, Ny - 1, points - Ny, points - 1})
      if (!map.contains(world(k))) return false;
    if (!map.contains(foothold)) return false;
    const double h0 = map.height_inside(foothold);
    for (int k = 0; k < points; ++k) patch(k) = map.height_inside(world(k)) - h0;
    return true;
  }

  /// The seed's 9 terrain features of a patch: slope along x and y and curvature along x and
  /// y (from the quadric fit, at the foothold), each split into its positive and negative
  /// parts, then the standard deviation of the fit's residual (roughness the quadric does
  /// not explain; 0 on planes and paraboloids).
  void terrain_features(const Patch& patch, TerrainFeatures& out) const {
    // The least-squares fit q = (D'D)^-1 D' t (D'D inverted once: 6 x 6).
    const Eigen::Matrix<double, 6, 1> q = gram_inverse_ * (design_.transpose() * patch);
    const double v[4] = {q(1), q(2), 2.0 * q(3), 2.0 * q(5)};
    for (int i = 0; i < 4; ++i) {
      out(2 * i) = std::max(v[i], 0.0);
      out(2 * i + 1) = std::max(-v[i], 0.0);
    }
    out(8) = std::sqrt((patch - design_ * q).squaredNorm() / points);
  }

 private:
  double resolution_;
  Eigen::Vector2d offset_;
  Eigen::Matrix<double, 2, points> local_;
  Eigen::Matrix<double, points, 6> design_;
  Eigen::Matrix<double, 6, 6> gram_inverse_;
};

/// Eq 5.4 for one scale: template features exp(-h |t - c_k|^2) of a patch t against stored
/// patches c_k (the rows of `centres`), h > 0 set once on training data and then frozen.
template <int Points>
class TemplateSet {
 public:
  using Centres = Eigen::Matrix<double, Eigen::Dynamic, Points, Eigen::RowMajor>;

  TemplateSet() = default;
  TemplateSet(Centres centres, double h) : centres_(std::move(centres)), h_(h) {
    constexpr std::string_view where = "motif::TemplateSet";
    detail::require_positive(where, "h", h);
    detail::require_finite(where, "centres", centres_);
    norms_ = centres_.rowwise().squaredNorm();
  }

  Index size() const noexcept { return centres_.rows(); }
  double h() const noexcept { return h_; }
  const Centres& centres() const noexcept { return centres_; }

  /// out(k) = exp(-h |patch - c_k|^2) for every template; `out` holds size() entries.
  template <class Out>
  void features(const Eigen::Matrix<double, Points, 1>& patch, Out&& out) const {
    detail::require_size("motif::TemplateSet::features", "out", out.size(), size());
    // |t - c|^2 = |c|^2 - 2 c.t + |t|^2: one matrix-vector product for the whole set.
    out.noalias() = centres_ * patch;
    out = (-h_ * (norms_.array() - 2.0 * out.array() + patch.squaredNorm()).max(0.0)).exp().matrix();
  }

 private:
  Centres centres_;
  double h_ = 1.0;
  Eigen::VectorXd norms_;  // |c_k|^2
};

/// The bandwidth that puts the median template feature at 1/2 on training patches: h = ln 2 /
/// the median of |t - c_k|^2 over the given patches (rows) and centres, counting only pairs
/// that differ (much terrain is flat, and flat patches equal a flat template exactly). This
/// project's choice; the seed says only that h is set per scale.
template <int Points>
double median_bandwidth(const Eigen::Matrix<double, Eigen::Dynamic, Points, Eigen::RowMajor>& patches,
                        const Eigen::Matrix<double, Eigen::Dynamic, Points, Eigen::RowMajor>& centres) {
  constexpr std::string_view where = "motif::median_bandwidth";
  if (patches.rows() == 0) detail::fail_argument(where, "patches", "is empty");
  if (centres.rows() == 0) detail::fail_argument(where, "centres", "is empty");
  detail::require_finite(where, "patches", patches);
  detail::require_finite(where, "centres", centres);
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(patches.rows() * centres.rows()));
  for (Index i = 0; i < patches.rows(); ++i)
    for (Index k = 0; k < centres.rows(); ++k) {
      const double dist = (patches.row(i) - centres.row(k)).squaredNorm();
      if (dist > 0.0) d.push_back(dist);
    }
  if (d.empty()) detail::fail_argument(where, "patches", "are all equal to the centres");
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return std::log(2.0) / *mid;
}

}  // namespace motif
