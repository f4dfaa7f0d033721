// The swing foot's first trajectory (seed sec 5.3.6): in the vertical plane through the
// foot's start and goal, the terrain's upper convex hull, its vertices raised by a
// clearance, and through them piecewise quintics minimising the integral of the squared
// acceleration; the swing CHOMP then refines the leg's joints (not here).
//
// The minimum-acceleration spline: quintic Hermite segments between waypoint states
// (position, velocity, acceleration); positions are the waypoints, the end velocities and
// accelerations are given (a foot at rest: zero) or free, the inner ones free; the cost is
// strictly convex in the free ones, a linear solve. With free ends it is the natural cubic
// spline (the minimiser of the integral of f''^2 over all interpolants, and a cubic is a
// quintic), which the tests check against GSL's.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/body_trajectory.hpp"

namespace motif {

/// Indices of the upper convex hull of points sorted by x (Andrew's monotone chain), from
/// the first point to the last; collinear points are left out.
inline std::vector<Index> upper_hull(const std::vector<Eigen::Vector2d>& points) {
  constexpr std::string_view where = "motif::upper_hull";
  if (points.empty()) detail::fail_argument(where, "points", "is empty");
  for (std::size_t i = 0; i < points.size(); ++i) {
    detail::require_finite(where, "points", points[i]);
    if (i && points[i].x() < points[i - 1].x()) detail::fail_argument(where, "points", "must be sorted by x");
  }
  std::vector<Index> hull;
  for (Index i = 0; i < static_cast<Index>(points.size()); ++i) {
    const Eigen::Vector2d& p = points[static_cast<std::size_t>(i)];
    while (hull.size() >= 2) {
      const Eigen::Vector2d& a = points[static_cast<std::size_t>(hull[hull.size() - 2])];
      const Eigen::Vector2d& b = points[static_cast<std::size_t>(hull.back())];
      // Drop b unless a -> b -> p turns clockwise (b strictly above the chord a-p).
      const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
      if (cross >= 0.0)
        hull.pop_back();
      else
        break;
    }
    hull.push_back(i);
  }
  return hull;
}

/// A spline in D dimensions: quintic Hermite segments between knot states at `times`.
class HermiteSpline {
 public:
  HermiteSpline() = default;
  HermiteSpline(std::vector<double> times, Eigen::MatrixXd position, Eigen::MatrixXd velocity,
                Eigen::MatrixXd acceleration)
      : t_(std::move(times)), p_(std::move(position)), v_(std::move(velocity)), a_(std::move(acceleration)) {}

  Index dimension() const noexcept { return p_.cols(); }
  double start() const { return t_.front(); }
  double end() const { return t_.back(); }
  const std::vector<double>& times() const noexcept { return t_; }
  /// Knot states, one row per knot.
  const Eigen::MatrixXd& positions() const noexcept { return p_; }
  const Eigen::MatrixXd& velocities() const noexcept { return v_; }
  const Eigen::MatrixXd& accelerations() const noexcept { return a_; }

  /// Derivative `order` (0, 1 or 2) at time t (clamped to the spline's span).
  Eigen::VectorXd operator()(double t, int order = 0) const {
    t = std::clamp(t, t_.front(), t_.back());
    std::size_t k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
    k = std::clamp<std::size_t>(k, 1, t_.size() - 1) - 1;
    const double T = t_[k + 1] - t_[k];
    const auto b = BodyTrajectory::basis((t - t_[k]) / T);
    const double scale = order == 0 ? 1.0 : (order == 1 ? 1.0 / T : 1.0 / (T * T));
    const auto& w = b[static_cast<std::size_t>(std::clamp(order, 0, 2))];
    const Index i = static_cast<Index>(k);
    Eigen::VectorXd out = w[0] * p_.row(i).transpose() + w[1] * T * v_.row(i).transpose() +
                          w[2] * T * T * a_.row(i).transpose() + w[3] * p_.row(i + 1).transpose() +
                          w[4] * T * v_.row(i + 1).transpose() + w[5] * T * T * a_.row(i + 1).transpose();
    return scale * out;
  }

 private:
  std::vector<double> t_;
  Eigen::MatrixXd p_, v_, a_;
};

/// End conditions of a minimum-acceleration spline: velocity and acceleration given (rows
/// of D) or free.
struct SplineEnd {
  std::optional<Eigen::VectorXd> velocity, acceleration;
  static SplineEnd at_rest(Index dimension) {
    return {Eigen::VectorXd::Zero(dimension), Eigen::VectorXd::Zero(dimension)};
  }
};

/// The C2 piecewise quintic through `points` (one row per knot) at increasing `times` with
/// the least integral of |p''|^2, the ends as given.
inline HermiteSpline min_acceleration_spline(const std::vector<double>& times, const Eigen::MatrixXd& points,
                                             const SplineEnd& first = {}, const SplineEnd& last = {}) {
  constexpr std::string_view where = "motif::min_acceleration_spline";
  const Index n = static_cast<Index>(times.size()), D = points.cols();
  detail::require_at_least(where, "times", n, 2);
  detail::require_size(where, "points", points.rows(), n, "rows");
  detail::require_finite(where, "points", points);
  for (Index i = 0; i < n; ++i) {
    if (!std::isfinite(times[std::size_t(i)])) detail::fail_argument(where, "times", "must be finite");
    if (i && !(times[std::size_t(i)] > times[std::size_t(i - 1)]))
      detail::fail_argument(where, "times", "must increase strictly");
  }
  for (const auto* e : {&first, &last}) {
    if (e->velocity) detail::require_size(where, "end velocity", e->velocity->size(), D);
    if (e->acceleration) detail::require_size(where, "end acceleration", e->acceleration->size(), D);
  }
  // Unknowns per knot: velocity and acceleration, scaled by a reference duration; the
  // given ones are fixed. Every dimension solves the same system with its own right side.
  const double tref = (times.back() - times.front()) / static_cast<double>(n - 1);
  std::vector<Index> slot(static_cast<std::size_t>(2 * n), -1);  // (knot, derivative 1 or 2) -> unknown
  Index m = 0;
  for (Index i = 0; i < n; ++i)
    for (int d = 0; d < 2; ++d) {
      const SplineEnd* e = i == 0 ? &first : (i == n - 1 ? &last : nullptr);
      const bool fixed = e && (d == 0 ? e->velocity.has_value() : e->acceleration.has_value());
      if (!fixed) slot[std::size_t(2 * i + d)] = m++;
    }
  const auto fixed_value = [&](Index i, int d, Index dim) {
    const SplineEnd& e = i == 0 ? first : last;
    return d == 0 ? (*e.velocity)(dim)*tref : (*e.acceleration)(dim)*tref * tref;
  };
  const Eigen::Matrix<double, 6, 6>& Q = detail::hermite_acceleration_gram();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, m), G = Eigen::MatrixXd::Zero(m, D);
  for (Index k = 0; k + 1 < n; ++k) {
    const double T = times[std::size_t(k + 1)] - times[std::size_t(k)], r = T / tref, w = 2.0 / (T * T * T);
    // Hermite weights y = (p0, v0 T, a0 T^2, p1, v1 T, a1 T^2); positions known.
    Index idx[6];
    double scale[6];
    for (int e = 0; e < 2; ++e) {
      idx[3 * e] = -1;
      scale[3 * e] = 1.0;
      for (int d = 0; d < 2; ++d) {
        idx[3 * e + 1 + d] = slot[std::size_t(2 * (k + e) + d)];
        scale[3 * e + 1 + d] = d == 0 ? r : r * r;
      }
    }
    for (int i = 0; i < 6; ++i) {
      if (idx[i] < 0) continue;
      for (int j = 0; j < 6; ++j) {
        const double q = w * Q(i, j) * scale[i] * scale[j];
        if (idx[j] >= 0) {
          H(idx[i], idx[j]) += q;
          continue;
        }
        for (Index dim = 0; dim < D; ++dim) {
          const Index knot = k + j / 3;
          const double known = j % 3 == 0 ? points(knot, dim) : fixed_value(knot, j % 3 - 1, dim);
          G(idx[i], dim) += q * known;
        }
      }
    }
  }
  Eigen::MatrixXd X(m, D);
  if (m > 0) X = H.llt().solve(-G);
  Eigen::MatrixXd vel(n, D), acc(n, D);
  for (Index i = 0; i < n; ++i)
    for (int d = 0; d < 2; ++d)
      for (Index dim = 0; dim < D; ++dim) {
        const Index s = slot[std::size_t(2 * i + d)];
        const double y = s >= 0 ? X(s, dim) : fixed_value(i, d, dim);
        (d == 0 ? vel : acc)(i, dim) = d == 0 ? y / tref : y / (tref * tref);
      }
  return HermiteSpline(times, points, vel, acc);
}

struct SwingParameters {
  double clearance = 0.03;      ///< m: the hull's inner vertices are raised by this
  double station = 0.002;       ///< m: terrain samples along the start-goal line
  double foot_radius = 0.0103;  ///< m: each station takes the highest terrain within this of the line
  void validate(std::string_view where) const {
    detail::require_non_negative(where, "params.clearance", clearance);
    detail::require_positive(where, "params.station", station);
    detail::require_non_negative(where, "params.foot_radius", foot_radius);
  }
};

/// The swing's waypoints and its minimum-acceleration spline in world coordinates (x, y, z
/// of the foot's centre), from rest at `start` to rest at `goal` in `duration` seconds.
struct SwingPath {
  std::vector<Eigen::Vector3d> waypoints;
  HermiteSpline spline;
  /// The foot's position every `dt` seconds, both ends included.
  std::vector<Eigen::Vector3d> sample(double dt) const {
    detail::require_positive("motif::SwingPath::sample", "dt", dt);
    std::vector<Eigen::Vector3d> out;
    const int n = std::max(1, static_cast<int>(std::ceil((spline.end() - spline.start()) / dt - 1e-9)));
    for (int i = 0; i <= n; ++i)
      out.push_back(spline(spline.start() + (spline.end() - spline.start()) * i / n).head<3>());
    return out;
  }
};

/// The seed's initial swing: the terrain along start -> goal (each station the highest
/// point within the foot radius across the line), its upper hull with start and goal, the
/// inner vertices raised by the clearance (and the start and goal lifted over them where the
/// foot would otherwise scrape), timed by chord length, through a minimum-acceleration spline.
inline SwingPath initial_swing(const HeightMap& map, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                               double duration, const SwingParameters& params = {}) {
  constexpr std::string_view where = "motif::initial_swing";
  params.validate(where);
  detail::require_finite(where, "start", start);
  detail::require_finite(where, "goal", goal);
  detail::require_positive(where, "duration", duration);
  const Eigen::Vector2d a = start.head<2>(), b = goal.head<2>();
  const double length = (b - a).norm();
  const Eigen::Vector2d u = length > 0.0 ? Eigen::Vector2d((b - a) / length) : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d across(-u.y(), u.x());
  // (distance along the line, height of the foot's centre needed to clear the terrain there).
  std::vector<Eigen::Vector2d> profile = {Eigen::Vector2d(0.0, start.z())};
  const int stations = static_cast<int>(std::floor(length / params.station));
  for (int i = 1; i < stations; ++i) {
    const double s = i * params.station;
    double top = -std::numeric_limits<double>::infinity();
    const int lateral = static_cast<int>(std::ceil(params.foot_radius / params.station));
    for (int j = -lateral; j <= lateral; ++j) top = std::max(top, map.height(a + s * u + j * params.station * across));
    profile.emplace_back(s, top + params.foot_radius);
  }
  profile.emplace_back(length, goal.z());
  const std::vector<Index> hull = upper_hull(profile);
  SwingPath out;
  for (std::size_t h = 0; h < hull.size(); ++h) {
    const Eigen::Vector2d& p = profile[static_cast<std::size_t>(hull[h])];
    const bool end = h == 0 || h + 1 == hull.size();
    const double z = end ? p.y() : p.y() + params.clearance;
    out.waypoints.emplace_back(a.x() + p.x() * u.x(), a.y() + p.x() * u.y(), z);
  }
  if (out.waypoints.size() == 2) {  // flat or falling ground: lift over the middle anyway
    const Eigen::Vector3d mid = 0.5 * (out.waypoints[0] + out.waypoints[1]);
    out.waypoints.insert(out.waypoints.begin() + 1,
                         Eigen::Vector3d(mid.x(), mid.y(), std::max(start.z(), goal.z()) + params.clearance));
  }
  // Chord-length times.
  std::vector<double> chord = {0.0};
  for (std::size_t k = 1; k < out.waypoints.size(); ++k)
    chord.push_back(chord.back() + (out.waypoints[k] - out.waypoints[k - 1]).norm());
  Eigen::MatrixXd pts(static_cast<Index>(out.waypoints.size()), 3);
  std::vector<double> times;
  for (std::size_t k = 0; k < out.waypoints.size(); ++k) {
    pts.row(static_cast<Index>(k)) = out.waypoints[k].transpose();
    times.push_back(chord.back() > 0.0 ? duration * chord[k] / chord.back()
                                       : duration * double(k) / double(chord.size() - 1));
  }
  out.spline = min_acceleration_spline(times, pts, SplineEnd::at_rest(3), SplineEnd::at_rest(3));
  return out;
}

}  // namespace motif
