// The swing leg's CHOMP (seed sec 5.3.6): the initial swing (hull and minimum-acceleration
// spline, swing_trajectory.hpp) through the leg's analytic IK becomes a trajectory of the
// virtual 8-DOF system (the swing leg's roll, pitch and knee; the body's height; the body's
// orientation as a quaternion w, x, y, z) that CHOMP (trajopt/chomp.hpp) pushes out of the
// terrain's signed distance field, with minimum-jerk smoothness, the quaternion kept unit
// and the joints within limits by the cost's project hook. The body's horizontal position
// follows the body trajectory (the ZMP QP's COG) and is not a variable.
//
// The cost per waypoint (this project's, the seed names its parts only):
//   obstacle: CHOMP's smooth hinge (Ratliff et al. 2009, eq 8) of each shin and foot
//             sphere's clearance in the field, below `epsilon`;
//   posture:  the body's height and quaternion away from their start-to-goal blend (the
//             body moves only where the leg needs it);
//   reach:    each stance foot farther from its hip-roll joint than `reach` (the body may
//             not walk away from the feet that carry it).
// The gradient is analytic (the chain's twists, the quaternion's derivative through its
// normalisation); the tests compare it with central differences.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/geometry/distance_field.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/leg_clearance.hpp"
#include "motif/locomotion/pose_features.hpp"
#include "motif/locomotion/swing_trajectory.hpp"
#include "motif/robots/littledog.hpp"
#include "motif/trajopt/chomp.hpp"

namespace motif {

/// The voxel grid under a terrain (a voxel is occupied when its centre is at or below the
/// height there) and its exact signed distance field.
struct TerrainDistanceParameters {
  double resolution = 0.005;  ///< m per voxel
  double above = 0.15;        ///< m of free space kept above the highest point
  double below = 0.03;        ///< m of solid kept below the lowest point
  void validate(std::string_view where) const {
    detail::require_positive(where, "params.resolution", resolution);
    detail::require_positive(where, "params.above", above);
    detail::require_positive(where, "params.below", below);
  }
};

inline SignedDistanceField terrain_distance_field(const HeightMap& map, const Eigen::AlignedBox2d& area,
                                                  const TerrainDistanceParameters& params = {}) {
  constexpr std::string_view where = "motif::terrain_distance_field";
  params.validate(where);
  if (area.isEmpty() || !area.min().allFinite() || !area.max().allFinite())
    detail::fail_argument(where, "area", "must be a finite, non-empty box");
  const double r = params.resolution;
  const int nx = static_cast<int>(std::ceil(area.sizes().x() / r)) + 1;
  const int ny = static_cast<int>(std::ceil(area.sizes().y() / r)) + 1;
  Eigen::MatrixXd top(nx, ny);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) top(i, j) = map.height(area.min() + r * Eigen::Vector2d(i, j));
  const double low = top.minCoeff() - params.below, high = top.maxCoeff() + params.above;
  const int nz = static_cast<int>(std::ceil((high - low) / r)) + 1;
  VoxelGrid grid(Eigen::Vector3d(area.min().x(), area.min().y(), low), r, Eigen::Vector3i(nx, ny, nz));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int solid = std::clamp(static_cast<int>(std::floor((top(i, j) - low) / r)) + 1, 0, nz);
      for (int k = 0; k < solid; ++k) grid.set_occupied(i, j, k);
    }
  return SignedDistanceField(grid, 1.0);
}

/// The virtual system's coordinates: the swing leg's joints, the body's height, its quaternion.
inline constexpr int swing_dof = 8;
using SwingState = Eigen::Matrix<double, swing_dof, 1>;
/// Rows of the virtual system's trajectory: joints 0-2, then these.
namespace swing_row {
inline constexpr Index body_z = 3, quaternion = 4;  ///< quaternion: rows 4-7, (w, x, y, z)
/// Row 3 holds the body's height in units of 0.1 m: the jerk cost then weighs a centimetre of
/// body motion like 0.1 rad of a joint (about a centimetre of foot), not like 0.01 rad.
inline constexpr double height_unit = 0.1;
}  // namespace swing_row

struct SwingChompParameters {
  double dt = 0.01;          ///< s between waypoints (the seed: every 10 ms)
  int max_iterations = 100;  ///< the seed: usually fewer than 100
  // Stability: CHOMP's step on a quadratic term of curvature c per waypoint multiplies its
  // error by 1 - (eta / w) lambda_max(R^-1) c, with lambda_max about 4e-6 at 35 waypoints
  // over 0.35 s; the defaults keep every term's factor within (-1, 1).
  double step_size = 0.0075;          ///< eta in (0, 1]: the share of the smoothness term relaxed per step
  double epsilon = 0.015;             ///< m: clearance below which the obstacle cost starts
  double obstacle_weight = 100000.0;  ///< per sphere, per second of swing
  double posture_weight = 2.0;        ///< on (dz / 1 cm)^2 + (10 |dq|)^2 from the blend, per second
  double reach_weight = 1e4;          ///< on (excess in m)^2 per stance foot, per second
  double reach = 0.165;               ///< m from the hip-roll joint to a stance foot's centre
  double control_weight = 1e-5;       ///< on the jerk cost (R is in s^-5: small)
  bool move_body = true;              ///< false: the body follows its blend (the 3-DOF leg alone)
  double cost_tolerance = 1e-4;       ///< relative cost change that ends CHOMP early
  void validate(std::string_view where) const {
    detail::require_positive(where, "params.dt", dt);
    detail::require_at_least(where, "params.max_iterations", max_iterations, 0);
    detail::require_positive(where, "params.step_size", step_size);
    detail::require_positive(where, "params.epsilon", epsilon);
    detail::require_non_negative(where, "params.obstacle_weight", obstacle_weight);
    detail::require_non_negative(where, "params.posture_weight", posture_weight);
    detail::require_non_negative(where, "params.reach_weight", reach_weight);
    detail::require_positive(where, "params.reach", reach);
    detail::require_positive(where, "params.control_weight", control_weight);
    detail::require_non_negative(where, "params.cost_tolerance", cost_tolerance);
  }
};

namespace detail {

// R(q) v for a unit quaternion q = (w, u): v + 2 w (u x v) + 2 u x (u x v).
inline Eigen::Vector3d quaternion_rotate(const Eigen::Vector4d& q, const Eigen::Vector3d& v) {
  const Eigen::Vector3d u = q.tail<3>();
  return v + 2.0 * q(0) * u.cross(v) + 2.0 * u.cross(u.cross(v));
}

// d(R(q / |q|) v) / dq: 3 x 4, through the normalisation.
inline Eigen::Matrix<double, 3, 4> quaternion_rotate_jacobian(const Eigen::Vector4d& q_raw, const Eigen::Vector3d& v) {
  const double n = q_raw.norm();
  const Eigen::Vector4d q = q_raw / n;
  const double w = q(0);
  const Eigen::Vector3d u = q.tail<3>();
  Eigen::Matrix3d vx;
  vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  Eigen::Matrix<double, 3, 4> d;
  d.col(0) = 2.0 * u.cross(v);
  d.rightCols<3>() =
      -2.0 * w * vx + 2.0 * (u.dot(v) * Eigen::Matrix3d::Identity() + u * v.transpose() - 2.0 * v * u.transpose());
  return d * ((Eigen::Matrix4d::Identity() - q * q.transpose()) / n);
}

// CHOMP's obstacle cost of a clearance d with threshold eps, and its derivative.
inline double chomp_hinge(double d, double eps, double& slope) {
  if (d < 0.0) {
    slope = -1.0;
    return -d + 0.5 * eps;
  }
  if (d < eps) {
    slope = (d - eps) / eps;
    return 0.5 * (d - eps) * (d - eps) / eps;
  }
  slope = 0.0;
  return 0.0;
}

inline double smooth_blend(double s) {
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

}  // namespace detail

/// What the swing CHOMP needs to know about one swing: the leg, the stance feet (world,
/// terrain points: the other three legs' entries are read), and per waypoint (columns 0 ..
/// N + 1) the body's horizontal position.
struct SwingTask {
  robots::Leg leg = robots::Leg::LeftHind;
  FootSet feet{};
  Eigen::Matrix2Xd body_xy;
};

/// The swing CHOMP's state cost over 8 x (N + 2) trajectories: a DifferentiableCost with a
/// workspace and a project hook (trajectory_cost.hpp).
template <QuadrupedModel Robot = LittleDog>
class SwingCost {
 public:
  SwingCost(const Robot& dog, const SignedDistanceField& field, SwingTask task, Trajectory<swing_dof> reference,
            const SwingChompParameters& params)
      : dog_(&dog), field_(&field), task_(std::move(task)), reference_(std::move(reference)), params_(params) {
    // CHOMP weighs the obstacle cost by the workspace speed (Ratliff et al. 2009, eq 4), so
    // that a foot at rest on the ground at lift-off and touch-down is not pushed. The speeds
    // are the reference's foot speeds, fixed, so the cost stays a sum of per-waypoint terms.
    const Index n = reference_.cols();
    speed_weight_ = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::Vector3d> foot(static_cast<std::size_t>(n));
    for (Index t = 0; t < n; ++t) foot[std::size_t(t)] = spheres(reference_, t)[sphere_count - 1];
    for (Index t = 1; t + 1 < n; ++t) speed_weight_(t) = (foot[std::size_t(t + 1)] - foot[std::size_t(t - 1)]).norm();
    const double top = speed_weight_.maxCoeff();
    if (top > 0.0) speed_weight_ /= top;
  }

  struct Workspace {
    ChainData<3> chain;
  };
  Workspace make_workspace() const { return {}; }

  /// The collision spheres of the swing leg in body coordinates: three along the shin
  /// capsule's axis (LittleDog::capsules for LittleDog) and the foot.
  static constexpr int sphere_count = 4;
  static double sphere_radius(int s) { return s < 3 ? Robot::shin_radius : Robot::foot_radius; }

  void evaluate(const Trajectory<swing_dof>& x, double dt, Eigen::Ref<Eigen::VectorXd> out, Workspace& ws) const {
    out.setZero();
    for (Index t = 1; t + 1 < x.cols(); ++t) out(t) = column(x, t, dt, nullptr, ws);
  }
  double gradient(const Trajectory<swing_dof>& x, double dt, Eigen::Ref<Trajectory<swing_dof>> g, Workspace& ws) const {
    g.setZero();
    double total = 0.0;
    for (Index t = 1; t + 1 < x.cols(); ++t) {
      SwingState gt = SwingState::Zero();
      total += column(x, t, dt, &gt, ws);
      g.col(t) = gt;
    }
    return total;
  }

  /// Joints into their limits, the quaternion to unit norm; without body motion, the body
  /// back on its blend. Endpoints left alone.
  void project(Trajectory<swing_dof>& x) const {
    const SerialChain<3>& c = dog_->chain(task_.leg);
    for (Index t = 1; t + 1 < x.cols(); ++t) {
      for (Index j = 0; j < 3; ++j) x(j, t) = std::clamp(x(j, t), c.lower(j), c.upper(j));
      if (!params_.move_body) {
        x.block<5, 1>(swing_row::body_z, t) = reference_.block<5, 1>(swing_row::body_z, t);
        continue;
      }
      const double n = x.block<4, 1>(swing_row::quaternion, t).norm();
      if (n > 0.0) x.block<4, 1>(swing_row::quaternion, t) /= n;
    }
  }

  /// World centres of the swing leg's spheres at configuration column `t` of `x`.
  std::array<Eigen::Vector3d, sphere_count> spheres(const Trajectory<swing_dof>& x, Index t) const {
    Workspace ws;
    std::array<Eigen::Vector3d, sphere_count> out;
    body_spheres(x.col(t).head<3>(), ws, out);
    const Eigen::Vector4d q = x.block<4, 1>(swing_row::quaternion, t).normalized();
    const Eigen::Vector3d base(task_.body_xy(0, t), task_.body_xy(1, t),
                               swing_row::height_unit * x(swing_row::body_z, t));
    for (auto& p : out) p = base + detail::quaternion_rotate(q, p);
    return out;
  }

  const SwingTask& task() const noexcept { return task_; }

 private:
  // Sphere centres in body coordinates, and (if asked) their joint Jacobians.
  void body_spheres(const Eigen::Vector3d& q, Workspace& ws, std::array<Eigen::Vector3d, sphere_count>& p,
                    std::array<Eigen::Matrix3d, sphere_count>* jac = nullptr) const {
    const SerialChain<3>& c = dog_->chain(task_.leg);
    forward_kinematics(c, q, ws.chain);
    const Eigen::Vector3d knee = ws.chain.origin[2];
    const Eigen::Vector3d foot = ws.chain.rotation[2] * dog_->foot[static_cast<std::size_t>(task_.leg)] + knee;
    for (int s = 0; s < sphere_count; ++s) {
      const double f = s < 3 ? 0.5 * s * Robot::shin_length / (foot - knee).norm() : 1.0;
      p[std::size_t(s)] = knee + f * (foot - knee);
      if (jac)
        for (int j = 0; j < 3; ++j)
          (*jac)[std::size_t(s)].col(j) = ws.chain.twist.template block<3, 1>(0, j).cross(p[std::size_t(s)]) +
                                          ws.chain.twist.template block<3, 1>(3, j);
    }
  }

  double column(const Trajectory<swing_dof>& x, Index t, double dt, SwingState* g, Workspace& ws) const {
    const Eigen::Vector4d q_raw = x.block<4, 1>(swing_row::quaternion, t);
    const double qn = q_raw.norm();
    if (!(qn > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::Vector4d q = q_raw / qn;
    const Eigen::Vector3d base(task_.body_xy(0, t), task_.body_xy(1, t),
                               swing_row::height_unit * x(swing_row::body_z, t));
    std::array<Eigen::Vector3d, sphere_count> p;
    std::array<Eigen::Matrix3d, sphere_count> jac;
    body_spheres(x.col(t).head<3>(), ws, p, g ? &jac : nullptr);
    double cost = 0.0;
    // Obstacle.
    for (int s = 0; s < sphere_count; ++s) {
      const Eigen::Vector3d world = base + detail::quaternion_rotate(q, p[std::size_t(s)]);
      Eigen::Vector3d grad;
      const double d = field_->distance(world, g ? &grad : nullptr) - sphere_radius(s);
      double slope;
      const double weight = params_.obstacle_weight * speed_weight_(t);
      cost += weight * detail::chomp_hinge(d, params_.epsilon, slope);
      if (g && slope != 0.0 && weight != 0.0) {
        const Eigen::Vector3d dw = weight * slope * grad;  // d cost / d world point
        const Eigen::Matrix3d r = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
        g->head<3>() += (r * jac[std::size_t(s)]).transpose() * dw;
        (*g)(swing_row::body_z) += swing_row::height_unit * dw.z();
        g->segment<4>(swing_row::quaternion) +=
            detail::quaternion_rotate_jacobian(q_raw, p[std::size_t(s)]).transpose() * dw;
      }
    }
    // Posture: the body near its blend (1 cm of height weighs like 0.01 of quaternion... x100).
    const double dz = (x(swing_row::body_z, t) - reference_(swing_row::body_z, t)) * swing_row::height_unit / 0.01;
    const Eigen::Vector4d dq = (q_raw - reference_.block<4, 1>(swing_row::quaternion, t)) * 10.0;
    cost += params_.posture_weight * (dz * dz + dq.squaredNorm());
    if (g) {
      (*g)(swing_row::body_z) += params_.posture_weight * 2.0 * dz * swing_row::height_unit / 0.01;
      g->segment<4>(swing_row::quaternion) += params_.posture_weight * 2.0 * 10.0 * dq;
    }
    // Reach of the stance feet.
    for (robots::Leg l : robots::all_legs) {
      if (l == task_.leg) continue;
      const Eigen::Vector3d hip = dog_->chain(l).joints[0].before.translation;
      const Eigen::Vector3d foot =
          task_.feet[static_cast<std::size_t>(l)] + Eigen::Vector3d(0.0, 0.0, Robot::foot_radius);
      const Eigen::Vector3d hip_world = base + detail::quaternion_rotate(q, hip);
      const Eigen::Vector3d v = hip_world - foot;
      const double len = v.norm(), excess = len - params_.reach;
      if (excess <= 0.0) continue;
      cost += params_.reach_weight * excess * excess;
      if (g) {
        const Eigen::Vector3d dw = params_.reach_weight * 2.0 * excess * v / len;
        (*g)(swing_row::body_z) += swing_row::height_unit * dw.z();
        g->segment<4>(swing_row::quaternion) += detail::quaternion_rotate_jacobian(q_raw, hip).transpose() * dw;
      }
    }
    // The cost is a per-waypoint rate: scale by dt so that finer sampling weighs the same.
    if (g) *g *= dt;
    return cost * dt;
  }

  const Robot* dog_;
  const SignedDistanceField* field_;
  SwingTask task_;
  Trajectory<swing_dof> reference_;
  SwingChompParameters params_;
  Eigen::VectorXd speed_weight_;
};

struct SwingChompResult {
  Status status = Status::NotRun;             ///< Converged / MaxIterations; Infeasible: an end is out of reach
  Trajectory<swing_dof> initial, trajectory;  ///< 8 x (N + 2), every `dt`
  double dt = 0.0;
  int iterations = 0;
  double initial_cost = 0.0, cost = 0.0, seconds = 0.0;
  int unreachable_samples = 0;  ///< initial foot samples the leg's IK could not reach (joints held)
};

/// A body pose of the virtual system: height and quaternion (w, x, y, z) from a BodyPose.
inline Eigen::Matrix<double, 5, 1> swing_body_coordinates(const BodyPose& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  Eigen::Matrix<double, 5, 1> b;
  b << pose.position.z(), q.w(), q.x(), q.y(), q.z();
  if (b(1) < 0.0) b.tail<4>() = -b.tail<4>();
  return b;
}

/// The initial 8-DOF trajectory: body height and orientation blended (quintic ease, slerp)
/// from `start` to `goal`, the foot along `path` through the nearest IK solution to the
/// previous waypoint's joints. Returns false if the first or last foot is out of reach.
template <QuadrupedModel Robot>
bool initial_swing_configurations(const Robot& dog, const SwingTask& task, const SwingPath& path, const BodyPose& start,
                                  const BodyPose& goal, double dt, Trajectory<swing_dof>& x, int& unreachable) {
  const Index cols = task.body_xy.cols();
  x.resize(swing_dof, cols);
  const auto b0 = swing_body_coordinates(start), b1 = swing_body_coordinates(goal);
  const Eigen::Quaterniond q0(b0(1), b0(2), b0(3), b0(4)), q1(b1(1), b1(2), b1(3), b1(4));
  Eigen::Vector3d previous = start.joints.segment<3>(3 * static_cast<Index>(task.leg));
  unreachable = 0;
  for (Index t = 0; t < cols; ++t) {
    const double s = detail::smooth_blend(static_cast<double>(t) / static_cast<double>(cols - 1));
    const Eigen::Quaterniond q = q0.slerp(s, q1);
    x(swing_row::body_z, t) = ((1.0 - s) * b0(0) + s * b1(0)) / swing_row::height_unit;
    x.block<4, 1>(swing_row::quaternion, t) << q.w(), q.x(), q.y(), q.z();
    const Eigen::Vector3d base(task.body_xy(0, t), task.body_xy(1, t),
                               swing_row::height_unit * x(swing_row::body_z, t));
    const Eigen::Vector3d foot = path.spline(path.spline.start() + dt * static_cast<double>(t)).template head<3>();
    Eigen::Vector3d qj;
    const bool ok = nearest_leg_solution(dog, task.leg, q.toRotationMatrix().transpose() * (foot - base), previous, qj);
    if (!ok) {
      if (t == 0 || t + 1 == cols) return false;
      ++unreachable;
      qj = previous;
    }
    x.block<3, 1>(0, t) = qj;
    previous = qj;
  }
  return true;
}

/// The seed's swing optimisation: from the initial swing `path` (foot centre, world) and the
/// body poses at lift-off and touch-down, CHOMP on the 8-DOF virtual system against `field`.
/// `task.body_xy` must have one column per `params.dt` over the swing, both ends included.
template <QuadrupedModel Robot>
SwingChompResult optimize_swing(const Robot& dog, const SignedDistanceField& field, const SwingTask& task,
                                const SwingPath& path, const BodyPose& start, const BodyPose& goal,
                                const SwingChompParameters& params = {}) {
  constexpr std::string_view where = "motif::optimize_swing";
  params.validate(where);
  detail::check_feet(where, task.feet);
  const Index cols = task.body_xy.cols();
  if (cols < 5) detail::fail_argument(where, "task.body_xy", "needs at least 5 columns (waypoints + 2)");
  detail::require_finite(where, "task.body_xy", task.body_xy);
  detail::require_finite(where, "start.position", start.position);
  detail::require_finite(where, "goal.position", goal.position);
  const auto t0 = std::chrono::steady_clock::now();
  SwingChompResult out;
  out.dt = params.dt;
  if (!initial_swing_configurations(dog, task, path, start, goal, params.dt, out.initial, out.unreachable_samples)) {
    out.status = Status::Infeasible;
    return out;
  }
  Problem<swing_dof> problem;
  problem.start = out.initial.col(0);
  problem.goal = out.initial.col(cols - 1);
  problem.waypoints = cols - 2;
  problem.duration = params.dt * static_cast<double>(cols - 1);
  problem.smoothness = Smoothness{0.0, 0.0, 1.0};
  problem.control_weight = params.control_weight;
  const SwingCost cost(dog, field, task, out.initial, params);
  // CHOMP's step is eta / control_weight: eta = 1 would take the smoothness term to its
  // optimum in one step (the update is theta - eta (theta - theta_smooth) - (eta / w) R^-1 g),
  // so eta in (0, 1] is stable for it whatever the horizon and the time step.
  ChompParameters cp;
  cp.step_size = params.step_size / params.control_weight;
  cp.max_iterations = params.max_iterations;
  Chomp<swing_dof, SwingCost<Robot>> chomp(problem, cost, cp);
  chomp.reset(out.initial);
  out.initial_cost = chomp.cost();
  double previous = out.initial_cost;
  out.status = Status::MaxIterations;
  for (int i = 0; i < params.max_iterations; ++i) {
    if (!chomp.step()) {
      out.status = Status::NonFinite;
      break;
    }
    const double c = chomp.cost();
    if (std::abs(previous - c) <= params.cost_tolerance * std::max(1e-12, std::abs(previous))) {
      out.status = Status::Converged;
      out.iterations = chomp.iteration();
      break;
    }
    previous = c;
  }
  if (params.max_iterations == 0) out.status = Status::Converged;
  out.iterations = chomp.iteration();
  out.trajectory = chomp.trajectory();
  out.cost = chomp.cost();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// The least clearance of a swing trajectory (8 x (N + 2), body xy per column in `task`)
/// over its inner waypoints.
template <QuadrupedModel Robot>
double swing_clearance(const Robot& dog, const HeightMap& map, const SwingTask& task, const Trajectory<swing_dof>& x) {
  double worst = std::numeric_limits<double>::infinity();
  for (Index t = 1; t + 1 < x.cols(); ++t) {
    const Eigen::Vector4d q = x.block<4, 1>(swing_row::quaternion, t).normalized();
    const Eigen::Matrix3d r = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
    const Eigen::Vector3d base(task.body_xy(0, t), task.body_xy(1, t),
                               swing_row::height_unit * x(swing_row::body_z, t));
    worst = std::min(worst, leg_terrain_clearance(dog, map, task.leg, base, r, x.block<3, 1>(0, t)));
  }
  return worst;
}

}  // namespace motif
