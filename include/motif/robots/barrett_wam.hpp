// The Barrett WAM, 7 DOF: standard DH table, inertial parameters, joint, velocity and
// torque limits, collision spheres and a tool frame (../shared/reference/robots.md).
// Sources: DH table and inertias from Barrett's own WAM configuration (inertial data of
// Sept 2008, each link in its DH frame); joint limits from the OpenRAVE WAM description;
// velocity and torque limits from Barrett's controller; collision spheres from the CHOMP
// setup of the HERB WAM, rewritten for these DH frames.
#pragma once

#include <numbers>
#include <vector>

#include "motif/robot/body.hpp"
#include "motif/robot/chain.hpp"

namespace motif::robots {

struct BarrettWam {
  static constexpr int dof = 7;
  SerialChain<7> chain;
  JointVector<7> velocity_limit, torque_limit, home;
  std::vector<BodySphere> spheres;
  std::vector<LinkCapsule> capsules;  ///< contain the spheres: for exact checks
  RigidTransform tool;                ///< tool frame in link frame 7: z along the approach, between the fingers
  /// The gripper frame of the seed's task constraint, at the tool point: x along the approach
  /// (tool z), z across the fingers (tool x). Roll = pitch = 0 holds the approach
  /// horizontal with the fingers either side, as when carrying a glass upright.
  RigidTransform grasp;
};

inline BarrettWam barrett_wam() {
  constexpr double pi = std::numbers::pi;
  BarrettWam w;
  // i: alpha, a, d (standard DH; theta is the joint angle).
  const double dh[7][3] = {{-pi / 2, 0.0, 0.0}, {pi / 2, 0.0, 0.0}, {-pi / 2, 0.045, 0.55}, {pi / 2, -0.045, 0.0},
                           {-pi / 2, 0.0, 0.3}, {pi / 2, 0.0, 0.0}, {0.0, 0.0, 0.0609}};
  for (std::size_t i = 0; i < 7; ++i) {
    w.chain.joints[i].axis = Eigen::Vector3d::UnitZ();
    w.chain.joints[i].after = RigidTransform::dh(dh[i][1], dh[i][0], dh[i][2]);
  }
  using L = LinkInertia;
  w.chain.links = {L::from(10.7677, {-0.00443, 0.12189, -0.00066}, 0.13488033, 0.11328369, 0.09046330, -0.00213041,
                           -0.00012485, 0.00068555),
                   L::from(3.8749, {-0.00237, 0.03106, 0.01542}, 0.02140958, 0.01377875, 0.01558906, 0.00027172,
                           0.00002461, -0.00181920),
                   L::from(1.8023, {-0.03826, 0.20751, 0.00003}, 0.05911077, 0.00324550, 0.05927043, -0.00249612,
                           0.00000738, -0.00001767),
                   L::from(2.17266212, {0.00553408, 0.00006822, 0.11927695}, 0.01067491, 0.01058659, 0.00282036,
                           0.00004503, -0.00135557, -0.00011002),
                   L::from(0.35655692, {0.00005483, 0.02886286, 0.00148493}, 0.00037112, 0.00019434, 0.00038209,
                           -0.00000008, -0.00000003, -0.00001613),
                   L::from(0.40915886, {-0.00005923, -0.01686123, 0.02419052}, 0.00054889, 0.00023846, 0.00045133,
                           0.00000019, -0.00000010, -0.00004430),
                   L::from(0.07548270, {0.00014836, 0.00007252, -0.00335185}, 0.00003911, 0.00003877, 0.00007614,
                           0.00000019, 0.0, 0.0)};
  w.chain.lower << -2.618, -1.972, -2.740, -0.873, -4.800, -1.571, -3.002;
  w.chain.upper << 2.618, 1.972, 2.740, 3.142, 1.309, 1.571, 3.002;
  w.velocity_limit << 1.5708, 1.0472, 2.0944, 2.0944, 4.1888, 4.1888, 1.0472;
  w.torque_limit << 25, 20, 15, 15, 5, 5, 5;
  w.home << 0, -1.9, 0, 3.14, 0, 0, 0;

  // Spheres: shoulder at the base origin; upper arm along frame 2's z; elbow at frame 3;
  // forearm along frame 4's z; hand along frame 6's z; fingers on frame 7 (see docs/robots.md for the picture).
  w.spheres.push_back({0, Eigen::Vector3d::Zero(), 0.15});
  for (double z : {0.2, 0.3, 0.4, 0.5}) w.spheres.push_back({2, Eigen::Vector3d(0, 0, z), 0.06});
  w.spheres.push_back({3, Eigen::Vector3d::Zero(), 0.06});
  for (double z : {0.1, 0.2, 0.3}) w.spheres.push_back({4, Eigen::Vector3d(0, 0, z), 0.06});
  w.spheres.push_back({6, Eigen::Vector3d(0, 0, 0.1), 0.06});
  // Fingers (r 0.04): one on each side of the grasp point, 12 cm past the flange of frame 7.
  for (double y : {-0.04, 0.04}) w.spheres.push_back({7, Eigen::Vector3d(0, y, 0.12), 0.04});
  // Capsules that contain those spheres, for exact (FCL) checks.
  w.capsules.push_back({0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.15});
  w.capsules.push_back({2, Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(0, 0, 0.5), 0.06});
  w.capsules.push_back({3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.06});
  w.capsules.push_back({4, Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, 0.3), 0.06});
  w.capsules.push_back({6, Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, 0.1), 0.06});
  w.capsules.push_back({7, Eigen::Vector3d(0, -0.04, 0.12), Eigen::Vector3d(0, 0.04, 0.12), 0.04});
  w.tool.translation = Eigen::Vector3d(0, 0, 0.12);  // between the fingers, past the tool plate
  w.grasp.translation = w.tool.translation;
  w.grasp.rotation << 0, 0, 1, 0, -1, 0, 1, 0, 0;  // columns: tool z, -tool y, tool x
  return w;
}

}  // namespace motif::robots
