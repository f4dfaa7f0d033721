// The robot plug-in point of the quadruped planner (seed ch. 5): what the pose finders, the
// foothold features, the footstep planners, the swing CHOMP and QuadrupedPlanner read of a
// robot. LittleDog (robots/littledog.hpp) is the shipped model; tests/test_quadruped_model.cpp
// has a second, minimal one.
//
// Four legs named by robots::Leg, each a 3-joint serial chain in body coordinates (roll, then
// two pitch-like joints: the virtual system of the swing CHOMP is those three joints plus the
// body's height and orientation); the foot a sphere at a fixed point of the last link; the
// shin a capsule from the last joint towards the foot. The leg's inverse kinematics is found
// by argument-dependent lookup, `nearest_leg_solution(robot, leg, p, reference, q)`: the
// solution within limits nearest `reference` for the foot centre at `p` (body coordinates),
// false if none. Here rather than in concepts/ because it names robot/ and robots/ types,
// which concepts/ may not include (docs/design.md).
#pragma once

#include <Eigen/Core>
#include <concepts>
#include <cstddef>

#include "motif/robot/chain.hpp"
#include "motif/robots/littledog.hpp"

namespace motif {

template <class R>
concept QuadrupedModel = requires(const R& r, robots::Leg leg, const Eigen::Vector3d& p, Eigen::Vector3d& q,
                                  std::size_t i) {
  { r.chain(leg) } -> std::convertible_to<const SerialChain<3>&>;
  { r.foot[i] } -> std::convertible_to<const Eigen::Vector3d&>;  ///< foot centre in the last link's frame
  { r.foot_position(leg, p) } -> std::convertible_to<Eigen::Vector3d>;
  { r.stance(leg) } -> std::convertible_to<Eigen::Vector3d>;  ///< the default posture's joints
  { nearest_leg_solution(r, leg, p, p, q) } -> std::same_as<bool>;
  { R::foot_radius } -> std::convertible_to<double>;
  { R::shin_radius } -> std::convertible_to<double>;
  { R::shin_length } -> std::convertible_to<double>;     ///< the shin capsule's axis from the knee
  { R::nominal_height } -> std::convertible_to<double>;  ///< body centre above the feet at the stance
};

static_assert(QuadrupedModel<robots::LittleDog>);

}  // namespace motif
