// Collision bodies as sets of spheres attached to link frames (seed eq 3.30): the obstacle
// cost reads their world centres and, along a trajectory, their velocities.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/robot/chain.hpp"
#include "motif/robot/lane_kinematics.hpp"

namespace motif {

struct BodySphere {
  Index link = 0;                                    ///< 0: the base; i: link frame i
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< in that frame
  double radius = 0.0;
};

/// A capsule (segment p0-p1 swept by a sphere of `radius`) fixed in link frame `link`
/// (0: the base): the exact link geometry for collision checks (collision/scene.hpp).
struct LinkCapsule {
  Index link = 1;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Throws std::invalid_argument naming `where` unless every sphere sits on a link of a robot
/// with `links` links (0 .. links) and has a finite centre and a non-negative radius.
inline void check_spheres(std::string_view where, const std::vector<BodySphere>& spheres, Index links) {
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    const BodySphere& b = spheres[s];
    if (b.link >= 0 && b.link <= links && b.radius >= 0.0 && std::isfinite(b.radius) && b.center.allFinite()) [[likely]]
      continue;  // the message is built only for a bad sphere
    const std::string at = "spheres[" + detail::describe(s) + "]";
    detail::require_in_range(where, at + ".link", static_cast<double>(b.link), 0.0, static_cast<double>(links));
    detail::require_non_negative(where, at + ".radius", b.radius);
    detail::require_finite(where, at + ".center", b.center);
  }
}

namespace detail {

// The hot paths' check: only a link index can make them read out of bounds (the centres'
// values are the caller's; ObstacleCost checks them all once, at construction), and the
// full check with its message runs only when some link is outside the chain.
inline void check_sphere_links(std::string_view where, const std::vector<BodySphere>& spheres, Index links) {
  for (const BodySphere& b : spheres)
    if (b.link < 0 || b.link > links) [[unlikely]] {
      check_spheres(where, spheres, links);
      return;
    }
}

}  // namespace detail

/// World centres (3 x spheres) of all spheres for the configuration in `data`.
template <int Dof>
void sphere_centers(const SerialChain<Dof>& chain, const ChainData<Dof>& data, const std::vector<BodySphere>& spheres,
                    Eigen::Matrix3Xd& centers) {
  detail::check_sphere_links("motif::sphere_centers", spheres, chain.dof());
  centers.resize(3, static_cast<Index>(spheres.size()));
  for (std::size_t s = 0; s < spheres.size(); ++s)
    centers.col(static_cast<Index>(s)) = link_point(chain, data, spheres[s].link, spheres[s].center);
}

/// World centres of all spheres at every column of x (Dof x T): centers is (3 S) x T, sphere
/// s in rows 3s..3s+2. The same values as sphere_centers of each column's forward
/// kinematics, bit for bit, computed several columns at a time (robot/lane_kinematics.hpp).
template <int Dof>
void sphere_centers(const SerialChain<Dof>& chain, const std::vector<BodySphere>& spheres, const Trajectory<Dof>& x,
                    Eigen::MatrixXd& centers) {
  constexpr std::string_view where = "motif::sphere_centers";
  detail::require_size(where, "x", x.rows(), chain.dof(), "rows");
  detail::require_finite(where, "x", x);
  detail::check_sphere_links(where, spheres, chain.dof());
  detail::point_trajectory(chain, spheres, x, centers);
}

/// Sphere centres along a trajectory (Dof x T): centers is (3 S) x T (sphere s in rows
/// 3s..3s+2), velocities the same layout by central differences over dt (one-sided at the
/// ends).
template <int Dof>
void sphere_trajectory(const SerialChain<Dof>& chain, const std::vector<BodySphere>& spheres, const Trajectory<Dof>& x,
                       double dt, Eigen::MatrixXd& centers, Eigen::MatrixXd& velocities) {
  detail::require_positive("motif::sphere_trajectory", "dt", dt);
  detail::require_at_least("motif::sphere_trajectory", "x.cols()", x.cols(), 2);
  sphere_centers(chain, spheres, x, centers);
  velocities.resize(centers.rows(), x.cols());
  const Index last = x.cols() - 1;
  velocities.col(0) = (centers.col(1) - centers.col(0)) / dt;
  velocities.col(last) = (centers.col(last) - centers.col(last - 1)) / dt;
  for (Index t = 1; t < last; ++t) velocities.col(t) = (centers.col(t + 1) - centers.col(t - 1)) / (2.0 * dt);
}

}  // namespace motif
