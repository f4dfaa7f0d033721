// A terrain height map on a regular grid: bilinear height, its gradient and the surface
// normal at any point (seed ch. 5: footholds, body paths and swing clearances read it).
// Points outside the grid are clamped to its edge, like the distance field.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

class HeightMap {
 public:
  /// heights(i, j) is the terrain height at origin + resolution * (i, j).
  HeightMap(const Eigen::Vector2d& origin, double resolution, Eigen::MatrixXd heights)
      : origin_(origin), resolution_(resolution), h_(std::move(heights)) {
    constexpr std::string_view where = "motif::HeightMap";
    detail::require_finite(where, "origin", origin);
    detail::require_positive(where, "resolution", resolution);
    if (h_.rows() < 2 || h_.cols() < 2) detail::fail_argument(where, "heights", "needs at least 2 x 2 samples");
    detail::require_finite(where, "heights", h_);
  }

  const Eigen::Vector2d& origin() const noexcept { return origin_; }
  double resolution() const noexcept { return resolution_; }
  const Eigen::MatrixXd& heights() const noexcept { return h_; }
  Eigen::Vector2d extent() const noexcept {
    return resolution_ * Eigen::Vector2d(double(h_.rows() - 1), double(h_.cols() - 1));
  }

  /// Bilinear height at (x, y); `gradient` gets (dh/dx, dh/dy) of the interpolant (zero
  /// along an axis where the point was clamped).
  double height(const Eigen::Vector2d& xy, Eigen::Vector2d* gradient = nullptr) const {
    if (!std::isfinite(xy.x()) || !std::isfinite(xy.y()))
      detail::fail_argument("motif::HeightMap::height", "xy", "must be finite");
    Index cell[2];
    double f[2];
    bool inside[2];
    const Index n[2] = {h_.rows(), h_.cols()};
    for (int a = 0; a < 2; ++a) {
      const double u = (xy(a) - origin_(a)) / resolution_;
      const double uc = std::clamp(u, 0.0, double(n[a] - 1));
      inside[a] = u >= 0.0 && u <= double(n[a] - 1);
      cell[a] = std::min<Index>(static_cast<Index>(uc), n[a] - 2);
      f[a] = uc - double(cell[a]);
    }
    const double h00 = h_(cell[0], cell[1]), h10 = h_(cell[0] + 1, cell[1]);
    const double h01 = h_(cell[0], cell[1] + 1), h11 = h_(cell[0] + 1, cell[1] + 1);
    if (gradient) {
      const double gx = (1 - f[1]) * (h10 - h00) + f[1] * (h11 - h01);
      const double gy = (1 - f[0]) * (h01 - h00) + f[0] * (h11 - h10);
      *gradient = Eigen::Vector2d(inside[0] ? gx : 0.0, inside[1] ? gy : 0.0) / resolution_;
    }
    return (1 - f[0]) * (1 - f[1]) * h00 + f[0] * (1 - f[1]) * h10 + (1 - f[0]) * f[1] * h01 + f[0] * f[1] * h11;
  }

  /// Bilinear height at a point known to lie on the map (origin <= xy <= origin + extent):
  /// no checks and no clamping, for loops that check their window once.
  double height_inside(const Eigen::Vector2d& xy) const noexcept {
    const double u = (xy.x() - origin_.x()) / resolution_, v = (xy.y() - origin_.y()) / resolution_;
    const Index i = std::min<Index>(static_cast<Index>(u), h_.rows() - 2);
    const Index j = std::min<Index>(static_cast<Index>(v), h_.cols() - 2);
    const double fu = u - double(i), fv = v - double(j);
    const double* c0 = h_.data() + j * h_.rows() + i;  // column-major: (i, j), (i + 1, j)
    const double* c1 = c0 + h_.rows();                 // (i, j + 1), (i + 1, j + 1)
    return (1 - fv) * ((1 - fu) * c0[0] + fu * c0[1]) + fv * ((1 - fu) * c1[0] + fu * c1[1]);
  }

  /// Whether (x, y) lies on the map.
  bool contains(const Eigen::Vector2d& xy) const noexcept {
    const Eigen::Vector2d d = xy - origin_, e = extent();
    return d.x() >= 0.0 && d.y() >= 0.0 && d.x() <= e.x() && d.y() <= e.y();
  }

  /// Unit upward surface normal at (x, y).
  Eigen::Vector3d normal(const Eigen::Vector2d& xy) const {
    Eigen::Vector2d g;
    height(xy, &g);
    return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
  }

 private:
  Eigen::Vector2d origin_;
  double resolution_;
  Eigen::MatrixXd h_;
};

}  // namespace motif
