// Basic types shared by every room of motif: joint vectors and trajectories whose number
// of dimensions (Dof) is a compile-time constant or Eigen::Dynamic.
#pragma once

#include <Eigen/Core>

namespace motif {

using Index = Eigen::Index;

/// One configuration: Dof values (Dof may be Eigen::Dynamic).
template <int Dof, class Scalar = double>
using JointVector = Eigen::Matrix<Scalar, Dof, 1>;

/// A discretised trajectory: column t is the configuration at time t * dt. Trajectories in
/// motif always include the fixed start (column 0) and goal (last column), so a problem
/// with N free waypoints has N + 2 columns.
template <int Dof>
using Trajectory = Eigen::Matrix<double, Dof, Eigen::Dynamic>;

}  // namespace motif
