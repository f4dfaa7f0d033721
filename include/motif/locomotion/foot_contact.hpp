// Where a spherical foot set down on a height map comes to rest, and how tilted its contact
// is there: on a plane the plane's slope, on an edge the sphere straddles nothing (it rests
// on top), at a rock's rim the rim's corner. A contact tilted beyond the friction cone's
// half-angle (tan > mu) slides under a vertical load: the footstep planner's optional
// filter (FootstepParameters::max_contact_tilt).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "motif/geometry/height_map.hpp"

namespace motif {

/// The contact normal's horizontal part over its vertical part (the tangent of the
/// contact's tilt, pointing downhill) for a sphere of `radius` lowered onto `map` over `xy`:
/// the map sample under the sphere that lifts its centre highest is where it rests.
inline Eigen::Vector2d foot_contact_slope(const HeightMap& map, const Eigen::Vector2d& xy, double radius) {
  const double res = map.resolution();
  const int n = static_cast<int>(std::ceil(radius / res));
  double top = -std::numeric_limits<double>::infinity();
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double lift = radius;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector2d d(i * res, j * res);
      const double d2 = d.squaredNorm();
      if (d2 > radius * radius) continue;
      const double l = std::sqrt(radius * radius - d2), c = map.height(xy + d) + l;
      if (c > top) top = c, at = d, lift = l;
    }
  return -at / std::max(lift, 1e-9);  // from the contact towards the centre, horizontally
}

/// The tangent of the contact's tilt (foot_contact_slope's length).
inline double foot_contact_tilt(const HeightMap& map, const Eigen::Vector2d& xy, double radius) {
  return foot_contact_slope(map, xy, radius).norm();
}

}  // namespace motif
