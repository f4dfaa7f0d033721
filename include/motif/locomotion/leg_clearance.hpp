// The exact clearance of one LittleDog leg over a height map: the shin capsule and the foot
// sphere against the map's cells taken as square columns. The planner's ground truth for
// "collision-free" (the swing CHOMP's field is a 5 mm approximation of it), and the footstep
// planners' filter on a candidate's touch-down configuration.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/quadruped_model.hpp"
#include "motif/robot/chain.hpp"
#include "motif/robots/littledog.hpp"

namespace motif {

using robots::LittleDog;

/// The exact clearance of the swing leg over a height map: the shin capsule and the foot
/// sphere against the map's cells taken as columns (each grid sample the top of a square
/// column of the map's resolution), the capsule's axis sampled every `step` m (so the answer
/// is exact to `step` / 2). Negative: penetration depth. With `stop_below`, it returns as soon
/// as the clearance is known to be below that (the value returned then bounds the true one
/// from above): a filter needs no more. The foot and the shin's lower end come first.
template <QuadrupedModel Robot>
double leg_terrain_clearance(const Robot& dog, const HeightMap& map, robots::Leg leg,
                             const Eigen::Vector3d& body_position, const Eigen::Matrix3d& body_rotation,
                             const Eigen::Vector3d& joints, double step = 0.00025,
                             double stop_below = -std::numeric_limits<double>::infinity()) {
  ChainData<3> d;
  forward_kinematics(dog.chain(leg), joints, d);
  const Eigen::Vector3d knee = body_position + body_rotation * d.origin[2];
  const Eigen::Vector3d foot =
      body_position + body_rotation * (d.rotation[2] * dog.foot[static_cast<std::size_t>(leg)] + d.origin[2]);
  const Eigen::Vector3d shin_end = knee + (foot - knee).normalized() * Robot::shin_length;
  const double res = map.resolution(), half = 0.5 * res;
  const Eigen::MatrixXd& h = map.heights();
  double worst = std::numeric_limits<double>::infinity();
  const auto point_clearance = [&](const Eigen::Vector3d& p, double radius) {
    const Eigen::Vector2d u = (p.head<2>() - map.origin()) / res;
    const int reach = static_cast<int>(std::ceil(radius / res)) + 1;
    const int ci = static_cast<int>(std::lround(u.x())), cj = static_cast<int>(std::lround(u.y()));
    double best = std::numeric_limits<double>::infinity();
    for (int i = std::max(0, ci - reach); i <= std::min<int>(static_cast<int>(h.rows()) - 1, ci + reach); ++i)
      for (int j = std::max(0, cj - reach); j <= std::min<int>(static_cast<int>(h.cols()) - 1, cj + reach); ++j) {
        const Eigen::Vector2d c = map.origin() + res * Eigen::Vector2d(i, j);
        const double dx = std::max(0.0, std::abs(p.x() - c.x()) - half),
                     dy = std::max(0.0, std::abs(p.y() - c.y()) - half);
        const double dz = p.z() - h(i, j);
        double dist;
        if (dz >= 0.0)
          dist = std::sqrt(dx * dx + dy * dy + dz * dz);
        else if (dx == 0.0 && dy == 0.0)
          dist = dz;  // inside the column: minus the depth below its top (a bound on the true one)
        else
          dist = std::hypot(dx, dy);
        best = std::min(best, dist);
      }
    return best - radius;
  };
  worst = point_clearance(foot, Robot::foot_radius);
  const int n = std::max(1, static_cast<int>(std::ceil(Robot::shin_length / step)));
  for (int k = n; k >= 0 && worst >= stop_below; --k)
    worst = std::min(worst, point_clearance(knee + (shin_end - knee) * (double(k) / n), Robot::shin_radius));
  return worst;
}

}  // namespace motif
