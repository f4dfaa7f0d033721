// Plug-in point: a signed distance field (DESIGN.md "Plug-in points"), read by the obstacle
// cost of eq 3.30.
//
//   struct MyField {
//     // Signed distance at p (negative inside obstacles); writes its gradient when asked.
//     double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;
//   };
//
// motif::SignedDistanceField (geometry/distance_field.hpp) is one. distance must be const
// and safe to call from several threads at once. Optional: a cheap lower bound,
//     double distance_lower_bound(const Eigen::Vector3d& p) const;  // <= distance(p)
// lets the obstacle cost skip distance() for spheres the bound already clears.
#pragma once

#include <Eigen/Core>
#include <concepts>

namespace motif {

template <class F>
concept DistanceField = requires(const F& f, const Eigen::Vector3d& p, Eigen::Vector3d* g) {
  { f.distance(p, g) } -> std::convertible_to<double>;
};

}  // namespace motif
