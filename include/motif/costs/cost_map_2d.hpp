// The seed's synthetic 2-D cost maps (sec 3.3.1, Fig 3.3) and the path cost of eq 3.28, as
// reusable costs: test your own planner on OFFSET, CENTERED, MAZE and SADDLE (the text's
// LOCAL) and their boolean variants.
//
// Map cost: each obstacle is an axis-aligned ellipse; with d2 = ((x-cx)/rx)^2 +
// ((y-cy)/ry)^2 it contributes 1 - d2 inside (d2 < 1), or 1 inside for a boolean map;
// overlapping ellipses take the max. Outside [0,1]^2 add 100 x the L1 distance to the
// square. Gradients are central differences of the map with a 0.002 step, as in the seed
// ("gradients of the map were obtained using finite differentiation").
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

struct Ellipse {
  Eigen::Vector2d center;
  Eigen::Vector2d radii;
  /// ((x-cx)/rx)^2 + ((y-cy)/ry)^2: below 1 inside.
  double normalised_distance_sq(const Eigen::Vector2d& p) const noexcept {
    return ((p - center).array() / radii.array()).square().sum();
  }
};

class CostMap2D {
 public:
  static constexpr std::array<std::string_view, 8> map_names = {"OFFSET", "OFFSET-BOOL", "CENTERED", "CENTERED-BOOL",
                                                                "MAZE",   "MAZE-BOOL",   "SADDLE",   "SADDLE-BOOL"};

  CostMap2D(std::vector<Ellipse> ellipses, bool boolean, double bound_penalty = 100.0, double gradient_step = 0.002)
      : ellipses_(std::move(ellipses)),
        boolean_(boolean),
        bound_penalty_(bound_penalty),
        gradient_step_(gradient_step) {
    constexpr std::string_view where = "motif::CostMap2D";
    for (const auto& e : ellipses_) {
      detail::require_finite(where, "ellipses.center", e.center);
      detail::require_positive(where, "ellipses.radii.x", e.radii.x());
      detail::require_positive(where, "ellipses.radii.y", e.radii.y());
    }
    detail::require_non_negative(where, "bound_penalty", bound_penalty);
    detail::require_positive(where, "gradient_step", gradient_step);
  }

  /// One of map_names; throws std::invalid_argument for any other name.
  static CostMap2D named(std::string_view name) {
    const bool boolean = name.ends_with("-BOOL");
    const std::string_view base = boolean ? name.substr(0, name.size() - 5) : name;
    const auto e = [](double cx, double cy, double rx, double ry) {
      return Ellipse{Eigen::Vector2d(cx, cy), Eigen::Vector2d(rx, ry)};
    };
    if (base == "OFFSET") return CostMap2D({e(0.6, 0.4, 0.5, 0.5)}, boolean);
    if (base == "CENTERED") return CostMap2D({e(0.5, 0.5, 0.3, 0.3)}, boolean);
    if (base == "MAZE") return CostMap2D({e(0.3, 0.0, 0.1, 0.7), e(0.7, 1.0, 0.1, 0.7)}, boolean);
    if (base == "SADDLE") return CostMap2D({e(0.57, 0.43, 0.2, 0.2), e(0.43, 0.57, 0.2, 0.2)}, boolean);
    detail::fail_argument("motif::CostMap2D::named", "name",
                          "must be one of OFFSET, CENTERED, MAZE, SADDLE (optionally with "
                          "-BOOL), got '" +
                              std::string(name) + "'");
  }

  const std::vector<Ellipse>& ellipses() const noexcept { return ellipses_; }
  bool boolean() const noexcept { return boolean_; }

  double value(const Eigen::Vector2d& p) const noexcept {
    double c = 0.0;
    for (const auto& e : ellipses_) {
      const double d2 = e.normalised_distance_sq(p);
      if (d2 < 1.0) c = std::max(c, boolean_ ? 1.0 : 1.0 - d2);
    }
    const auto outside = [](double v) { return v < 0.0 ? -v : v > 1.0 ? v - 1.0 : 0.0; };
    return c + bound_penalty_ * (outside(p.x()) + outside(p.y()));
  }

  Eigen::Vector2d gradient(const Eigen::Vector2d& p) const noexcept {
    const double h = gradient_step_;
    const Eigen::Vector2d ex(h, 0.0), ey(0.0, h);
    return Eigen::Vector2d(value(p + ex) - value(p - ex), value(p + ey) - value(p - ey)) / (2.0 * h);
  }

  bool in_obstacle(const Eigen::Vector2d& p) const noexcept {
    return std::any_of(ellipses_.begin(), ellipses_.end(),
                       [&](const Ellipse& e) { return e.normalised_distance_sq(p) < 1.0; });
  }

 private:
  std::vector<Ellipse> ellipses_;
  bool boolean_;
  double bound_penalty_, gradient_step_;
};

/// Eq 3.28's state cost: the map integrated along the path, column t holding the segment
/// from waypoint t-1 to t (column 0 holds nothing). Each segment is the midpoint rule on
/// `samples` sub-samples times its length (= |velocity| dt). A DifferentiableCost: its
/// gradient is the exact derivative of this sum, given the map gradient.
class PathCost2D {
 public:
  explicit PathCost2D(CostMap2D map, int samples = 10) : map_(std::move(map)), samples_(samples) {
    detail::require_at_least("motif::PathCost2D", "samples", samples, 1);
  }

  const CostMap2D& map() const noexcept { return map_; }

  template <class Derived>
  void evaluate(const Eigen::MatrixBase<Derived>& x, double /*dt*/, Eigen::Ref<Eigen::VectorXd> cost) const {
    check(x);
    detail::require_size("motif::PathCost2D", "cost", cost.size(), x.cols());
    cost(0) = 0.0;
    for (Index t = 1; t < x.cols(); ++t) cost(t) = segment(x.col(t - 1), x.col(t), nullptr, nullptr);
  }

  template <class Derived, class Grad>
  double gradient(const Eigen::MatrixBase<Derived>& x, double /*dt*/, Grad&& grad) const {
    check(x);
    detail::require_size("motif::PathCost2D", "grad", grad.cols(), x.cols(), "columns");
    grad.setZero();
    double total = 0.0;
    Eigen::Vector2d ga, gb;
    for (Index t = 1; t < x.cols(); ++t) {
      total += segment(x.col(t - 1), x.col(t), &ga, &gb);
      grad.col(t - 1) += ga;
      grad.col(t) += gb;
    }
    return total;
  }

  /// True when no waypoint and no point of `checks` sub-samples per segment is inside an
  /// obstacle ellipse.
  template <class Derived>
  bool collision_free(const Eigen::MatrixBase<Derived>& x, int checks = 20) const noexcept {
    for (Index t = 0; t < x.cols(); ++t) {
      if (map_.in_obstacle(x.col(t))) return false;
      if (t == 0) continue;
      for (int s = 1; s < checks; ++s) {
        const double a = static_cast<double>(s) / checks;
        if (map_.in_obstacle((1.0 - a) * x.col(t - 1) + a * x.col(t))) return false;
      }
    }
    return true;
  }

 private:
  template <class Derived>
  static void check(const Eigen::MatrixBase<Derived>& x) {
    detail::require_size("motif::PathCost2D", "x", x.rows(), 2, "rows");
    detail::require_at_least("motif::PathCost2D", "x.cols()", x.cols(), 2);
  }
  // Cost of the segment a -> b, and optionally its gradient with respect to a and b.
  double segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Eigen::Vector2d* ga,
                 Eigen::Vector2d* gb) const noexcept {
    const Eigen::Vector2d u = b - a;
    const double length = u.norm();
    double mean = 0.0;
    Eigen::Vector2d wa = Eigen::Vector2d::Zero(), wb = Eigen::Vector2d::Zero();
    for (int s = 0; s < samples_; ++s) {
      const double alpha = (s + 0.5) / samples_;
      const Eigen::Vector2d p = a + alpha * u;
      mean += map_.value(p);
      if (ga) {
        const Eigen::Vector2d g = map_.gradient(p);
        wa += (1.0 - alpha) * g;
        wb += alpha * g;
      }
    }
    mean /= samples_;
    if (ga) {
      const Eigen::Vector2d dir = length > 0.0 ? Eigen::Vector2d(u / length) : Eigen::Vector2d::Zero();
      *ga = -dir * mean + (length / samples_) * wa;
      *gb = dir * mean + (length / samples_) * wb;
    }
    return length * mean;
  }

  CostMap2D map_;
  int samples_;
};

}  // namespace motif
