// Boston Dynamics' LittleDog, 12 DOF: body, four 3-DOF legs (hip roll about x, hip pitch and
// knee about y) as chains in body coordinates, the analytic leg inverse kinematics with all
// its solutions, collision geometry, the whole robot's centre of mass and a nominal stance
// (seed ch. 5; numbers from the public URDF, ../shared/reference/robots.md).
//
// Link masses are the URDF's; their centres of mass are not in the reference, so they are
// placed at the middle of each link (hip: the roll-to-pitch offset, upper leg: pitch to knee,
// lower leg: knee to foot). Say so when using the centre of mass for fine balance.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/robot/body.hpp"
#include "motif/robot/chain.hpp"

namespace motif::robots {

enum class Leg { LeftFront = 0, RightFront = 1, LeftHind = 2, RightHind = 3 };
inline constexpr std::array<Leg, 4> all_legs = {Leg::LeftFront, Leg::RightFront, Leg::LeftHind, Leg::RightHind};

/// "LF", "RF", "LH", "RH".
inline constexpr const char* leg_name(Leg l) noexcept {
  constexpr const char* names[4] = {"LF", "RF", "LH", "RH"};
  return names[static_cast<int>(l)];
}

struct LittleDog {
  static constexpr double body_mass = 1.8;
  static constexpr double hip_mass = 0.0623, upper_leg_mass = 0.1279, lower_leg_mass = 0.0464;
  static constexpr double hip_x = 0.101, hip_y = 0.03625;    ///< hip-roll joints at (+-x, +-y, 0)
  static constexpr double roll_to_pitch = 0.0236;            ///< lateral offset, outward
  static constexpr double thigh = 0.0751;                    ///< pitch -> knee, down
  static constexpr double foot_x = 0.0265, foot_z = 0.0985;  ///< knee -> foot centre
  static constexpr double foot_radius = 0.0103, shin_radius = 0.012, shin_length = 0.09;
  static constexpr double nominal_height = 0.146;

  Eigen::Matrix3d body_inertia = Eigen::Vector3d(0.001625, 0.009178, 0.008794).asDiagonal();
  std::array<SerialChain<3>, 4> legs;   ///< in body coordinates, index by static_cast<int>(Leg)
  std::array<Eigen::Vector3d, 4> foot;  ///< foot centre in each leg's link-3 frame

  static double front(Leg l) noexcept { return l == Leg::LeftFront || l == Leg::RightFront ? 1.0 : -1.0; }
  static double left(Leg l) noexcept { return l == Leg::LeftFront || l == Leg::LeftHind ? 1.0 : -1.0; }
  const SerialChain<3>& chain(Leg l) const noexcept { return legs[static_cast<std::size_t>(l)]; }

  /// Foot centre in body coordinates.
  Eigen::Vector3d foot_position(Leg l, const Eigen::Vector3d& q) const {
    ChainData<3> d;
    forward_kinematics(chain(l), q, d);
    return d.rotation[2] * foot[static_cast<std::size_t>(l)] + d.origin[2];
  }

  /// Collision geometry of one leg in its own link frames: the shin (a capsule of radius
  /// 0.012 whose axis runs 0.09 m from the knee towards the foot centre, so that its cap ends
  /// at the foot centre) and the foot (a sphere of radius 0.0103, a zero-length capsule).
  std::vector<LinkCapsule> capsules(Leg l) const {
    const Eigen::Vector3d f = foot[static_cast<std::size_t>(l)];
    return {LinkCapsule{3, Eigen::Vector3d::Zero(), f.normalized() * shin_length, shin_radius},
            LinkCapsule{3, f, f, foot_radius}};
  }

  /// The nominal stance: roll 0.1 outward, pitch and knee bent (front +1.0 / -1.55, hind
  /// -1.0 / +1.55), body 0.146 m above the feet.
  Eigen::Vector3d stance(Leg l) const noexcept {
    return Eigen::Vector3d(0.1 * left(l), 1.0 * front(l), -1.55 * front(l));
  }
};

inline LittleDog littledog() {
  LittleDog dog;
  for (Leg l : all_legs) {
    const double sx = LittleDog::front(l), sy = LittleDog::left(l);
    SerialChain<3>& c = dog.legs[static_cast<std::size_t>(l)];
    c.joints[0].before.translation = Eigen::Vector3d(sx * LittleDog::hip_x, sy * LittleDog::hip_y, 0);
    c.joints[0].axis = Eigen::Vector3d::UnitX();
    c.joints[1].before.translation = Eigen::Vector3d(0, sy * LittleDog::roll_to_pitch, 0);
    c.joints[1].axis = Eigen::Vector3d::UnitY();
    c.joints[2].before.translation = Eigen::Vector3d(0, 0, -LittleDog::thigh);
    c.joints[2].axis = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d foot(-sx * LittleDog::foot_x, 0, -LittleDog::foot_z);
    dog.foot[static_cast<std::size_t>(l)] = foot;
    // Masses at the middle of each link (see the header comment).
    c.links[0].mass = LittleDog::hip_mass;
    c.links[0].com = Eigen::Vector3d(0, 0.5 * sy * LittleDog::roll_to_pitch, 0);
    c.links[1].mass = LittleDog::upper_leg_mass;
    c.links[1].com = Eigen::Vector3d(0, 0, -0.5 * LittleDog::thigh);
    c.links[2].mass = LittleDog::lower_leg_mass;
    c.links[2].com = 0.5 * foot;
    c.lower << -0.6, sx > 0 ? -3.5 : -2.4, sx > 0 ? -3.1 : -1.0;
    c.upper << 0.6, sx > 0 ? 2.4 : 3.5, sx > 0 ? 1.0 : 3.1;
  }
  return dog;
}

namespace detail {

// The analytic solutions (up to 4: two hip rolls times two knee bends) that put the foot of
// leg `l` at `p` (body coordinates), as principal angles in (-pi, pi], each passed to
// `take`; none when the point is out of reach. `keep(joint, angle)` is asked first for each
// roll (joint 0) and then each knee (joint 2) of it, and a false skips that branch before
// the rest of it is computed (a search for the nearest solution prunes with it).
template <class Keep, class Take>
void leg_ik_principal(const LittleDog& dog, Leg l, const Eigen::Vector3d& p, Keep&& keep, Take&& take) {
  const SerialChain<3>& c = dog.chain(l);
  const double sy = LittleDog::left(l);
  const Eigen::Vector3d r = p - c.joints[0].before.translation;  // from the hip-roll joint
  // Roll: in the rolled frame the foot's y equals the pitch joint's lateral offset y0.
  const double y0 = sy * LittleDog::roll_to_pitch;
  const double rho = std::hypot(r.y(), r.z());
  if (rho < std::abs(y0)) return;
  const double phi = std::atan2(r.z(), r.y());
  const double spread = std::acos(std::clamp(y0 / rho, -1.0, 1.0));
  const Eigen::Vector3d f = dog.foot[static_cast<std::size_t>(l)];
  const double b = std::hypot(f.x(), f.z()), a = LittleDog::thigh;
  const double psi = std::atan2(f.x(), f.z());  // foot offset as b (sin psi, cos psi) in (x, z)
  for (double roll : {phi - spread, phi + spread}) {
    if (!keep(0, std::remainder(roll, 2 * std::numbers::pi))) continue;
    const double cr = std::cos(roll), sr = std::sin(roll);
    // Foot relative to the pitch joint in the rolled frame, in the x-z plane.
    const double px = r.x(), pz = -r.y() * sr + r.z() * cr;
    const double d2 = px * px + pz * pz;
    // |(0, -a) + Ry(knee) f|^2 = a^2 + b^2 - 2 a (f_z cos knee - f_x sin knee) = d2.
    const double k = (a * a + b * b - d2) / (2 * a);
    if (std::abs(k) > b * (1 + 1e-12)) continue;
    const double beta = std::acos(std::clamp(k / b, -1.0, 1.0));
    for (double knee : {-psi + beta, -psi - beta}) {
      if (!keep(2, std::remainder(knee, 2 * std::numbers::pi))) continue;
      // v = (0, -a) + Ry(knee) f in (x, z); Ry adds its angle to atan2(x, z).
      const double vx = f.x() * std::cos(knee) + f.z() * std::sin(knee);
      const double vz = -a - f.x() * std::sin(knee) + f.z() * std::cos(knee);
      const double pitch = std::atan2(px, pz) - std::atan2(vx, vz);
      take(Eigen::Vector3d(std::remainder(roll, 2 * std::numbers::pi), std::remainder(pitch, 2 * std::numbers::pi),
                           std::remainder(knee, 2 * std::numbers::pi)));
    }
  }
}

}  // namespace detail

/// All joint solutions (up to 4: two hip rolls times two knee bends) that put the foot of
/// leg `l` at `p` (body coordinates), within joint limits if `within_limits`. Empty when
/// the point is out of reach: no NaN.
inline std::vector<Eigen::Vector3d> leg_inverse_kinematics(const LittleDog& dog, Leg l, const Eigen::Vector3d& p,
                                                           bool within_limits = true) {
  motif::detail::require_finite("motif::robots::leg_inverse_kinematics", "p", p);
  const SerialChain<3>& c = dog.chain(l);
  std::vector<Eigen::Vector3d> out;
  detail::leg_ik_principal(
      dog, l, p, [](int, double) { return true; },
      [&](const Eigen::Vector3d& base) {
        // Pitch and knee limits span more than 2 pi in places: try each angle shifted by a turn.
        for (int w = 0; w < 27; ++w) {
          const Eigen::Vector3d q =
              base + 2 * std::numbers::pi * Eigen::Vector3d(w % 3 - 1, (w / 3) % 3 - 1, w / 9 - 1);
          if (within_limits ? ((q.array() < c.lower.array()).any() || (q.array() > c.upper.array()).any())
                            : w != 13)  // without limits: the principal angles only
            continue;
          bool duplicate = false;
          for (const auto& o : out) duplicate = duplicate || (o - q).norm() < 1e-9;
          if (!duplicate) out.push_back(q);
        }
      });
  return out;
}

/// The solution within limits nearest `reference` (squared joint distance; each joint's turn
/// chosen apart, since the distance separates), written to `q`; false when the point is out
/// of reach or no solution is within limits. Allocates nothing: for pose searches.
inline bool nearest_leg_solution(const LittleDog& dog, Leg l, const Eigen::Vector3d& p,
                                 const Eigen::Vector3d& reference, Eigen::Vector3d& q) {
  const SerialChain<3>& c = dog.chain(l);
  // A joint's angle within its limits nearest the reference (whole turns apart), and its
  // squared distance; infinity if no turn of it is within the limits.
  const auto nearest_turn = [&](int j, double base, double& pick) {
    double best = std::numeric_limits<double>::infinity();
    for (int w = -1; w <= 1; ++w) {
      const double v = base + 2 * std::numbers::pi * w;
      if (v < c.lower(j) || v > c.upper(j)) continue;
      const double d = (v - reference(j)) * (v - reference(j));
      if (d < best) best = d, pick = v;
    }
    return best;
  };
  double best = std::numeric_limits<double>::infinity(), roll_part = 0.0, knee_part = 0.0;
  Eigen::Vector3d pick;
  detail::leg_ik_principal(
      dog, l, p,
      [&](int joint, double angle) {  // prune a branch whose partial distance cannot win
        if (joint == 0) return (roll_part = nearest_turn(0, angle, pick(0))) < best;
        return (knee_part = roll_part + nearest_turn(2, angle, pick(2))) < best;
      },
      [&](const Eigen::Vector3d& base) {
        const double d = knee_part + nearest_turn(1, base(1), pick(1));
        if (d < best) best = d, q = pick;
      });
  return std::isfinite(best);
}

/// Centre of mass of the whole robot in the world, for a body pose and the 12 joint angles
/// (leg-major: LF, RF, LH, RH; roll, pitch, knee each).
inline Eigen::Vector3d littledog_center_of_mass(const LittleDog& dog, const Eigen::Isometry3d& body_pose,
                                                const Eigen::Matrix<double, 12, 1>& q) {
  motif::detail::require_finite("motif::robots::littledog_center_of_mass", "q", q);
  double mass = LittleDog::body_mass;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // body COM at the body origin
  ChainData<3> d;
  for (Leg l : all_legs) {
    const auto i = static_cast<Index>(l);
    const SerialChain<3>& c = dog.chain(l);
    forward_kinematics(c, Eigen::Vector3d(q.segment<3>(3 * i)), d);
    for (std::size_t k = 0; k < 3; ++k) {
      moment += c.links[k].mass * (d.rotation[k] * c.links[k].com + d.origin[k]);
      mass += c.links[k].mass;
    }
  }
  return body_pose * (moment / mass);
}

}  // namespace motif::robots
