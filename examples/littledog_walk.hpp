// LittleDog walking a course in MuJoCo under the seed's planner (sec 5.3), replanning every
// footstep from the measured state as the seed insists: at each lift-off the planner gets the
// feet where the simulation has them and the body where it is, and its first phase is
// executed by the joint loop of littledog_sim.hpp. Per 400 Hz tick the targets are the swing
// CHOMP's leg joints and body height and orientation (interpolated between its 10 ms
// waypoints), the COG plan's body xy, and the stance legs' inverse kinematics to the measured
// feet. The seed's metrics: success (the goal line without a fall), slip per stance (a foot's
// displacement between touch-down and its next lift-off), speed. Example code (MuJoCo).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <motif/planning/quadruped_planner.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "littledog_sim.hpp"

namespace motif::examples::sim {

struct WalkParameters {
  double max_tilt = 0.6;           ///< rad: body roll or pitch beyond this is a fall
  double stall_seconds = 10.0;     ///< no progress (1 cm) for this long is a failure (the seed's 10 s)
  double max_seconds = 300.0;      ///< simulated time limit
  int max_steps = 400;             ///< footsteps
  double start_shift = 1.0;        ///< s: the start-up shift of the body over the first support triangle
  double touch_down_reach = 0.02;  ///< m: how far a foot that has not touched down is lowered further
  double touch_down_force = 2.0;   ///< N: a foot pressing this hard is down
  double recovery_shift = 0.5;     ///< s: the four-leg shift after an infeasible body plan
  double settle = 0.5;             ///< s standing before the start-up
  double trace_every = 0.02;       ///< s between trace samples (figures, the viewer)
  bool swing_in_world = true;      ///< the swing foot tracks its planned world path from the measured body
  /// The body-pose loop on the stance legs: their inverse kinematics is solved for the planned
  /// body pose moved by kp e + ki (integral of e), e the planned minus the measured pose
  /// (position and rotation vector), each part limited to body_limit m / rad. 0, 0: off.
  /// On the training courses of `motif_littledog_terrains --development` (docs/robots.md)
  /// kp = 1 took Table 5.3's crossings from 27 to 42 of 90; an integral (ki 1-2 /s) and
  /// kp 2 did no better on a subset.
  double body_kp = 1.0, body_ki = 0.0;
  double body_limit = 0.03;
  double shin_contact_force = 2.0;  ///< N: a shin pressing the terrain this hard counts as a contact
  /// The swing-foot loop: the swing foot's world target moved by swing_ki (integral of e), e
  /// the target minus the measured foot, limited to swing_limit m and reset at every lift-off,
  /// against the joint loop's steady lag under the leg's weight and the body's motion.
  /// 0: off. On the flat course ki 80 halves the swing foot's lag; on the training courses it
  /// took Table 5.2 from 74 to 57 of 105 crossings (Table 5.3: 41 to 48 of 90), so it stays off
  /// (docs/robots.md, "Walking").
  double swing_ki = 0.0;
  double swing_limit = 0.01;
  /// s: at a lift-off the new plan's body height and orientation take over from the pose
  /// commanded until then over this long (smoothstep), instead of at once (0). Each plan finds
  /// its lift-off pose anew, so at once the stance legs' targets jump at every lift-off (0.014
  /// rad at the median switch of the training tables, 0.28 rad at the 90th percentile after a
  /// four-leg shift). On the training courses 0.1 s crossed 81 of 105 Table 5.2 runs (77 at
  /// once) and 92 of 180 Table 5.3 runs (79), with fewer falls (docs/robots.md).
  double pose_blend = 0.1;
  void validate() const {
    for (const auto& [name, v] : {std::pair{"max_tilt", max_tilt},
                                  {"stall_seconds", stall_seconds},
                                  {"max_seconds", max_seconds},
                                  {"start_shift", start_shift},
                                  {"touch_down_reach", touch_down_reach},
                                  {"touch_down_force", touch_down_force},
                                  {"recovery_shift", recovery_shift},
                                  {"settle", settle},
                                  {"trace_every", trace_every}})
      if (!(v > 0.0) || !std::isfinite(v))
        throw std::invalid_argument(std::string("walk: argument 'params.") + name + "' must be finite and positive");
    for (const auto& [name, v] : {std::pair{"body_kp", body_kp},
                                  {"body_ki", body_ki},
                                  {"body_limit", body_limit},
                                  {"shin_contact_force", shin_contact_force},
                                  {"swing_ki", swing_ki},
                                  {"swing_limit", swing_limit},
                                  {"pose_blend", pose_blend}})
      if (!(v >= 0.0) || !std::isfinite(v))
        throw std::invalid_argument(std::string("walk: argument 'params.") + name +
                                    "' must be finite and non-negative");
    if (max_steps < 1) throw std::invalid_argument("walk: argument 'params.max_steps' must be at least 1");
  }
};

/// A snapshot for figures and the viewer.
struct WalkSample {
  double t = 0.0;
  Eigen::Vector3d body = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  std::array<Eigen::Vector3d, 4> feet{};
  Eigen::Vector3d planned_body =
      Eigen::Vector3d::Zero();  ///< what the joint loop was given (measured in a late touch-down)
  Eigen::Quaterniond planned_rotation = Eigen::Quaterniond::Identity();
  std::vector<double> qpos;      ///< the simulation's whole state of position (the viewer replays it)
  std::array<bool, 4> stance{};  ///< legs commanded to stand
  /// The body plan's ZMP; NaN outside a swing.
  Eigen::Vector2d planned_zmp = Eigen::Vector2d::Constant(NAN);
  Eigen::Vector3d pressure_centre =    ///< the measured feet forces' centre of pressure (the ZMP on
      Eigen::Vector3d::Constant(NAN);  ///< level ground); NaN while no foot pushes
  std::array<double, 4> shin_force{};  ///< N, each shin's normal contact force on the terrain
};

struct WalkResult {
  /// goal; fall_tilt, fall_trunk (the trunk on the ground), no_progress, planner_infeasible,
  /// no_body_path, time_limit, max_steps.
  std::string outcome = "max_steps";
  std::string detail;     ///< for planner_infeasible: which stage, and the failing step's candidate counts
  double seconds = 0.0;   ///< simulated, from the start-up's end to the goal line (or the end)
  double distance = 0.0;  ///< m the body advanced along x
  int steps = 0;
  std::vector<double> slips;              ///< m, per completed stance (3-D foot-centre displacement)
  std::vector<double> slides;             ///< m, its horizontal part (the contact sliding)
  std::vector<double> planning_seconds;   ///< per step (wall clock)
  std::vector<double> swing_seconds;      ///< per step, as planned
  std::vector<double> touch_down_errors;  ///< m, horizontal, measured foot centre to the planned foothold
  int late_touch_downs = 0;               ///< swings whose foot had to be lowered beyond the plan
  int recoveries = 0;                     ///< four-leg shifts after an infeasible body plan
  int from_planned_body = 0;              ///< plans made from the planned body (none from the measured)
  int swings_without_chomp = 0;           ///< swings whose CHOMP had an end out of reach (the initial path by IK)
  int swing_shin_contacts = 0;            ///< swings whose swinging shin touched the terrain
  int stance_shin_contacts = 0;           ///< swings during which a standing leg's shin did
  double max_tilt_error = 0.0;            ///< rad, the largest planned-to-measured body rotation in a swing
  /// m, the root-mean-square distance of the swing foot from its world target over every swing
  /// tick (with swing_in_world; the target is the planned path, before the swing-foot loop)
  double swing_tracking_rms = 0.0;
  long ik_misses = 0;  ///< control ticks x legs whose target was out of reach (kept)
  double peak_torque = 0.0;
  std::vector<WalkSample> trace;
  std::vector<Eigen::Vector3d> footholds;  ///< planned touch-downs, in order
  /// Per step, the swing foot's planned path in the world (the planned joints at the planned
  /// body, every 10th tick), for the viewer.
  std::vector<std::vector<Eigen::Vector3d>> planned_swings;
  bool success() const { return outcome == "goal"; }
  double speed() const { return seconds > 0.0 ? distance / seconds : 0.0; }
  /// The distance over the planned swing time alone: the speed without start-up and recoveries.
  double planned_speed() const {
    double t = 0.0;
    for (double s : swing_seconds) t += s;
    return t > 0.0 ? distance / t : 0.0;
  }
};

/// The planner's settings for walking in the simulation: the kinematic walk's (the COG plan
/// ends over the feet's centroid) with
/// - the body's yaw held at the heading, by the coarse pose grid (no yaw steps) and the fine
///   pose (yaw_weight): with the posture term alone the body turns 0.3-0.4 rad in three of
///   every four stances, and on flat ground the walk fell (tilt) after 11 steps at yaw
///   weight 1, after 36 at 10, and reached the goal at 100;
/// - the footprint held (footsteps.stance_weight): with the learned rewards the stance
///   narrowed step by step until the dog rolled over (0.88 m on the flat course);
/// - the body following its fine poses during a swing (chomp.move_body false): CHOMP moving
///   the body tilts it 0.3 rad mid-swing on flat ground to lift the swing shin, and the
///   simulated dog follows that tilt (0.32 rad measured against 0.12 without);
/// - the ZMP margin ramped over 0.1 s either side of a phase switch (the planner's 0.05 s):
///   from rest after a four-leg recovery, 12 of 12 body QPs met on training courses were
///   infeasible at 0.05 s and 10 feasible at 0.1 s (one phase alone: 10 of 12 at 0.05 s, so
///   the switch is what fails); on the training tables Table 5.2's crossings went from 64 to
///   74 of 105, Table 5.3's stayed at 41-42 of 90.
/// Measurements in docs/robots.md, "Walking".
inline QuadrupedPlannerParameters walk_planner_parameters() {
  QuadrupedPlannerParameters p;
  p.body.end_weight = 20.0;
  p.footsteps.pose.yaw_steps = 0;
  p.footsteps.stance_weight = 1e5;
  p.fine_pose.yaw_weight = 100.0;
  p.chomp.move_body = false;
  p.body.transition = 0.1;
  return p;
}

namespace detail_walk {
inline Joints12 stance_joints(const robots::LittleDog& dog) {
  Joints12 q;
  for (robots::Leg l : robots::all_legs) q.segment<3>(3 * static_cast<int>(l)) = dog.stance(l);
  return q;
}
}  // namespace detail_walk

/// Walks `sim` from rest with the stance posture over `map`'s start (the feet at
/// stance_footholds around `start`) to the line x = `goal.x()`.
template <class Scorer>
WalkResult walk(LittleDogSim& sim, QuadrupedPlanner<Scorer>& planner, const HeightMap& map,
                const Eigen::AlignedBox2d& area, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                const WalkParameters& wp = {}) {
  wp.validate();
  const robots::LittleDog& dog = planner.robot();
  const double r_foot = robots::LittleDog::foot_radius, tick = 1.0 / 400.0;
  WalkResult out;
  WalkState state;
  state.feet = stance_footholds(dog, map, start);
  state.next = Leg::LeftHind;
  const double ground = std::max({state.feet[0].z(), state.feet[1].z(), state.feet[2].z(), state.feet[3].z()});
  Joints12 target = detail_walk::stance_joints(dog);
  sim.reset(Eigen::Vector3d(start.x(), start.y(), ground + robots::LittleDog::nominal_height + 0.002),
            Eigen::Quaterniond::Identity(), target);
  std::array<bool, 4> stance{true, true, true, true};
  sim.command(target, stance);
  sim.run(wp.settle);

  const auto measured_feet = [&] {
    FootSet f;
    for (Leg l : robots::all_legs)
      f[static_cast<std::size_t>(l)] = sim.foot_position(l) - Eigen::Vector3d(0.0, 0.0, r_foot);
    return f;
  };
  // Stance legs' joints that put the measured feet where they are with the body at (p, R);
  // a foot out of reach keeps its last target.
  const auto stance_ik = [&](const FootSet& feet, const Eigen::Vector3d& p, const Eigen::Matrix3d& R, Leg skip,
                             bool all) {
    for (Leg l : robots::all_legs) {
      if (!all && l == skip) continue;
      const auto i = static_cast<std::size_t>(l);
      const Eigen::Vector3d centre = feet[i] + Eigen::Vector3d(0.0, 0.0, r_foot);
      Eigen::Vector3d q;
      const Eigen::Vector3d ref = target.segment<3>(3 * static_cast<int>(i));
      if (nearest_leg_solution(dog, l, R.transpose() * (centre - p), ref, q))
        target.segment<3>(3 * static_cast<int>(i)) = q;
      else
        ++out.ik_misses;
    }
  };
  // The body-pose loop (wp.body_kp, wp.body_ki): the pose the stance legs are solved for.
  Eigen::Matrix<double, 6, 1> body_integral = Eigen::Matrix<double, 6, 1>::Zero();
  const auto looped = [&](Eigen::Vector3d& p, Eigen::Matrix3d& R) {
    if (wp.body_kp == 0.0 && wp.body_ki == 0.0) return;
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p - sim.body_position();
    const Eigen::AngleAxisd a(R * sim.body_rotation().toRotationMatrix().transpose());
    e.tail<3>() = a.angle() * a.axis();
    const auto limited = [&](const Eigen::Vector3d& v) {
      const double n = v.norm();
      return n > wp.body_limit ? Eigen::Vector3d(v * (wp.body_limit / n)) : v;
    };
    if (wp.body_ki > 0.0) {
      body_integral += tick * e;
      body_integral.head<3>() = limited(wp.body_ki * body_integral.head<3>()) / wp.body_ki;
      body_integral.tail<3>() = limited(wp.body_ki * body_integral.tail<3>()) / wp.body_ki;
    }
    const Eigen::Matrix<double, 6, 1> u = wp.body_kp * e + wp.body_ki * body_integral;
    p += limited(u.head<3>());
    const Eigen::Vector3d w = limited(u.tail<3>());
    if (w.norm() > 0.0) R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * R;
  };
  // The body pose commanded last (before the loop), from which a new plan's pose is blended in.
  Eigen::Vector3d commanded_p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond commanded_q = Eigen::Quaterniond::Identity();
  double last_trace = -1e9;
  Eigen::Vector2d planned_zmp = Eigen::Vector2d::Constant(NAN);
  const auto record = [&](const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
    if (sim.time() - last_trace < wp.trace_every - 1e-9) return;
    last_trace = sim.time();
    WalkSample s;
    s.planned_body = p;
    s.planned_rotation = Eigen::Quaterniond(R);
    s.t = sim.time();
    s.body = sim.body_position();
    s.rotation = sim.body_rotation();
    double push = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (Leg l : robots::all_legs) {
      const auto i = static_cast<std::size_t>(l);
      s.feet[i] = sim.foot_position(l);
      const double fz = std::max(0.0, sim.foot_force(l).z());
      push += fz;
      moment += fz * (s.feet[i] - Eigen::Vector3d(0.0, 0.0, r_foot));
    }
    if (push > 1e-6) s.pressure_centre = moment / push;
    for (Leg l : robots::all_legs) s.shin_force[static_cast<std::size_t>(l)] = sim.shin_contact(l);
    s.stance = stance;
    s.planned_zmp = planned_zmp;
    s.qpos.assign(sim.data()->qpos, sim.data()->qpos + sim.model()->nq);
    out.trace.push_back(s);
  };
  // A fall ends the run at once.
  const auto fallen = [&]() -> const char* {
    const Eigen::Vector3d z = sim.body_rotation().toRotationMatrix().col(2);
    if (std::acos(std::clamp(z.z(), -1.0, 1.0)) > wp.max_tilt) return "fall_tilt";
    if (sim.trunk_on_ground()) return "fall_trunk";
    return nullptr;
  };

  const char* fall = nullptr;  // how the run fell, once it has
  bool have_planned = false;   // a planned body at the last touch-down
  Eigen::Vector2d planned_body = Eigen::Vector2d::Zero();
  // A four-leg shift of the body over the next support triangle's in-centre (the point
  // farthest inside it, where the ZMP margin is largest), ending at rest: the start-up, and
  // the recovery when no body trajectory exists from the state a step left.
  const auto shift = [&](double seconds) {
    const auto tri = motif::detail::support_without(state.feet, state.next);
    const Eigen::Vector2d to = motif::detail::incentre(tri[0], tri[1], tri[2]);
    const Eigen::Vector3d p0 = sim.body_position();
    const Eigen::Matrix3d R0 = sim.body_rotation().toRotationMatrix();
    stance.fill(true);
    const int n = static_cast<int>(std::lround(seconds / tick));
    for (int k = 1; k <= n && !fall; ++k) {
      const double s = static_cast<double>(k) / n, blend = s * s * (3.0 - 2.0 * s);
      Eigen::Vector3d p = p0;
      p.head<2>() = (1.0 - blend) * p0.head<2>() + blend * to;
      Eigen::Vector3d pc = p;
      Eigen::Matrix3d Rc = R0;
      looped(pc, Rc);
      stance_ik(state.feet, pc, Rc, state.next, true);
      BodyReference ref;
      ref.position = p;
      ref.rotation = R0;
      commanded_p = p;
      commanded_q = Eigen::Quaterniond(R0);
      ref.velocity.head<2>() = 6.0 * s * (1.0 - s) / seconds * (to - p0.head<2>());
      ref.acceleration.head<2>() = 6.0 * (1.0 - 2.0 * s) / (seconds * seconds) * (to - p0.head<2>());
      sim.command(target, stance, ref);
      sim.run(tick);
      record(p, R0);
      fall = fallen();
    }
    state.body = PlanarState{};
    state.body.position = sim.body_position().head<2>();
    // The shift's target is the planned body: a plan that the measured position does not
    // allow (the body a few mm off, outside the shrunk triangle) is made from it instead.
    planned_body = to;
    have_planned = true;
  };
  state.feet = measured_feet();
  shift(wp.start_shift);
  if (fall) {
    out.outcome = fall;
    return out;
  }
  if (planner.prepare(map, area, state.feet, goal) != Status::Converged) {
    out.outcome = "no_body_path";
    return out;
  }
  const double t_start = sim.time(), x_start = sim.body_position().x();
  std::array<Eigen::Vector3d, 4> touch_down;
  for (Leg l : robots::all_legs) touch_down[static_cast<std::size_t>(l)] = sim.foot_position(l);
  double progress_x = x_start, progress_t = t_start;
  bool recovering = false;
  double swing_square_sum = 0.0;
  long swing_ticks = 0;

  while (out.steps < wp.max_steps) {
    state.feet = measured_feet();
    const auto wall0 = std::chrono::steady_clock::now();
    StepPlan plan = planner.plan_step(state);
    if (plan.status != Status::Converged && plan.footsteps.status == Status::Converged && have_planned) {
      // From the measured body no trajectory may exist when the last one ended with its ZMP on
      // a margin; the planned body then (its small error is left to the joint loop).
      WalkState again = state;
      again.body.position = planned_body;
      plan = planner.plan_step(again);
      out.from_planned_body += plan.status == Status::Converged;
    }
    out.planning_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
    if (plan.status != Status::Converged && plan.footsteps.status == Status::Converged && !recovering) {
      // No body trajectory from here (the feet moved, the body lags): stop over the next
      // triangle on four feet and plan again from rest.
      ++out.recoveries;
      shift(wp.recovery_shift);
      if (fall) break;  // the shift could not stop a fall under way
      recovering = true;
      continue;
    }
    recovering = false;
    if (plan.status != Status::Converged) {
      out.outcome = "planner_infeasible";
      if (plan.footsteps.status != Status::Converged) {
        // The step that had no candidate: counts from foothold_candidates.
        const PlannedStep& c = plan.footsteps.failed;
        out.detail = "no foothold for step " + std::to_string(plan.footsteps.steps.size() + 1) + " (" +
                     robots::leg_name(c.leg) + "): " + std::to_string(c.candidates) + " candidates, " +
                     std::to_string(c.unreachable) + " unreachable, " + std::to_string(c.off_map) + " off the map, " +
                     std::to_string(c.too_thin) + " too thin, " + std::to_string(c.in_collision) + " in collision, " +
                     std::to_string(c.off_path) + " off the body path, " + std::to_string(c.too_steep) + " too steep";
      } else {
        const auto t = motif::detail::support_without(state.feet, state.next);
        out.detail = "no body trajectory after a recovery (first support triangle's in-radius " +
                     std::to_string(motif::detail::inradius(t[0], t[1], t[2])) + " m, " +
                     std::to_string(plan.footsteps.steps.size()) + " footholds)";
      }
      break;
    }
    const PlannedStep& first = plan.footsteps.steps.front();
    const auto leg = static_cast<std::size_t>(first.leg);
    const double T = plan.phases.front().duration;
    out.swing_seconds.push_back(T);
    out.footholds.push_back(first.foothold);
    // Lift-off: the stance that ends here gives its slip.
    const Eigen::Vector3d lift = sim.foot_position(first.leg);
    out.slips.push_back((lift - touch_down[leg]).norm());
    out.slides.push_back((lift - touch_down[leg]).head<2>().norm());
    stance.fill(true);
    stance[leg] = false;
    const bool chomped = plan.chomp.status != Status::Infeasible && plan.chomp.status != Status::NotRun;
    out.swings_without_chomp += !chomped;
    const Trajectory<8>& x = plan.chomp.trajectory;
    const double dt = plan.chomp.dt;
    const int n = static_cast<int>(std::lround(T / tick));
    out.planned_swings.emplace_back();
    bool shin_hit = false, stance_shin_hit = false;
    Eigen::Vector3d swing_integral = Eigen::Vector3d::Zero();
    const double blend_from_z = commanded_p.z();
    const Eigen::Quaterniond blend_from_q = commanded_q;
    for (int k = 1; k <= n && !fall; ++k) {
      const double t = k * tick;
      planned_zmp = plan.body.trajectory.zmp(t);
      Eigen::Vector3d p;
      p.head<2>() = plan.body.trajectory.at(t).position;
      Eigen::Matrix3d R;
      Eigen::Vector3d swing_q;
      bool have_swing_q = false;
      if (chomped) {
        const double u = std::clamp(t / dt, 0.0, static_cast<double>(x.cols() - 1));
        const Index a = std::min<Index>(static_cast<Index>(u), x.cols() - 2);
        const double w = u - static_cast<double>(a);
        const Eigen::Matrix<double, 8, 1> c = (1.0 - w) * x.col(a) + w * x.col(a + 1);
        p.z() = swing_row::height_unit * c(swing_row::body_z);
        const Eigen::Vector4d qv = c.segment<4>(swing_row::quaternion).normalized();
        R = Eigen::Quaterniond(qv(0), qv(1), qv(2), qv(3)).toRotationMatrix();
        swing_q = c.head<3>();
        have_swing_q = true;
      } else {  // the fine poses blended, the foot on the initial swing path by IK
        const double s = t / T;
        p.z() = (1.0 - s) * plan.lift_off.position.z() + s * plan.touch_down.position.z();
        R = Eigen::Quaterniond(plan.lift_off.rotation())
                .slerp(s, Eigen::Quaterniond(plan.touch_down.rotation()))
                .toRotationMatrix();
        const Eigen::Vector3d foot =
            plan.swing.spline(plan.swing.spline.start() + s * (plan.swing.spline.end() - plan.swing.spline.start()))
                .template head<3>();
        have_swing_q = nearest_leg_solution(dog, first.leg, R.transpose() * (foot - p),
                                            Eigen::Vector3d(target.segment<3>(3 * static_cast<int>(leg))), swing_q);
      }
      // The body as commanded: the plan's, blended in from the last commanded pose (the swing
      // foot's world path below stays the plan's).
      Eigen::Vector3d pb = p;
      Eigen::Matrix3d Rb = R;
      if (t < wp.pose_blend) {
        const double u = t / wp.pose_blend, s = u * u * (3.0 - 2.0 * u);
        pb.z() = (1.0 - s) * blend_from_z + s * p.z();
        Rb = blend_from_q.slerp(s, Eigen::Quaterniond(R)).toRotationMatrix();
      }
      commanded_p = pb;
      commanded_q = Eigen::Quaterniond(Rb);
      {
        Eigen::Vector3d pc = pb;
        Eigen::Matrix3d Rc = Rb;
        looped(pc, Rc);
        stance_ik(state.feet, pc, Rc, first.leg, false);
      }
      if (have_swing_q && k % 10 == 0)
        out.planned_swings.back().push_back(p + R * dog.foot_position(first.leg, swing_q));
      if (have_swing_q && wp.swing_in_world) {
        // The swing foot's loop: the world point the planned joints give at the planned body,
        // reached from the measured body, so that the body's tracking error does not move it.
        Eigen::Vector3d world = p + R * dog.foot_position(first.leg, swing_q);
        const Eigen::Vector3d e = world - sim.foot_position(first.leg);
        swing_square_sum += e.squaredNorm();
        ++swing_ticks;
        if (wp.swing_ki > 0.0) {  // the integral kept within swing_limit (anti-windup)
          swing_integral += tick * e;
          const double magnitude = wp.swing_ki * swing_integral.norm();
          if (magnitude > wp.swing_limit) swing_integral *= wp.swing_limit / magnitude;
          world += wp.swing_ki * swing_integral;
        }
        const Eigen::Matrix3d Rm = sim.body_rotation().toRotationMatrix();
        Eigen::Vector3d q;
        if (nearest_leg_solution(dog, first.leg, Rm.transpose() * (world - sim.body_position()), swing_q, q))
          swing_q = q;
      }
      if (have_swing_q) target.segment<3>(3 * static_cast<int>(leg)) = swing_q;
      BodyReference ref;
      ref.position = pb;
      ref.rotation = Rb;
      const PlanarState planar = plan.body.trajectory.at(t);
      ref.velocity.head<2>() = planar.velocity;
      ref.acceleration.head<2>() = planar.acceleration;
      sim.command(target, stance, ref);
      sim.run(tick);
      record(pb, Rb);
      fall = fallen();
      shin_hit = shin_hit || sim.shin_contact(first.leg) > wp.shin_contact_force;
      for (Leg l : robots::all_legs)
        stance_shin_hit = stance_shin_hit || (l != first.leg && sim.shin_contact(l) > wp.shin_contact_force);
      out.max_tilt_error = std::max(out.max_tilt_error,
                                    Eigen::AngleAxisd(sim.body_rotation().toRotationMatrix().transpose() * R).angle());
    }
    out.swing_shin_contacts += shin_hit;
    out.stance_shin_contacts += stance_shin_hit;
    planned_zmp.setConstant(NAN);
    if (fall) break;
    // Touch-down: a foot not yet pressing is lowered further, up to touch_down_reach.
    if (sim.foot_force(first.leg).z() < wp.touch_down_force) {
      const Eigen::Vector3d p = sim.body_position();
      const Eigen::Matrix3d R = sim.body_rotation().toRotationMatrix();
      const Eigen::Vector3d from = first.foothold + Eigen::Vector3d(0.0, 0.0, r_foot);
      const int m = static_cast<int>(std::lround(wp.touch_down_reach / 0.1 / tick));  // at 10 cm/s
      for (int k = 1; k <= m && sim.foot_force(first.leg).z() < wp.touch_down_force && !fall; ++k) {
        Eigen::Vector3d q;
        const Eigen::Vector3d foot = from - Eigen::Vector3d(0.0, 0.0, 0.1 * k * tick);
        if (nearest_leg_solution(dog, first.leg, R.transpose() * (foot - p),
                                 Eigen::Vector3d(target.segment<3>(3 * static_cast<int>(leg))), q))
          target.segment<3>(3 * static_cast<int>(leg)) = q;
        sim.command(target, stance);
        sim.run(tick);
        record(p, R);
        fall = fallen();
        out.late_touch_downs += k == m / 4;  // lowered beyond 5 mm
      }
      if (fall) break;
    }
    touch_down[leg] = sim.foot_position(first.leg);
    out.touch_down_errors.push_back((touch_down[leg] - first.foothold).head<2>().norm());
    ++out.steps;
    // The next plan starts from the measured body, with the planned velocity and acceleration
    // (the measured velocity carries the PD's oscillation).
    const PlanarState planned = plan.body.trajectory.at(T);
    state.body.position = sim.body_position().head<2>();
    planned_body = planned.position;
    have_planned = true;
    state.body.velocity = planned.velocity;
    state.body.acceleration = planned.acceleration;
    state.next = next_in_gait(first.leg);
    const double bx = sim.body_position().x();
    if (bx >= goal.x()) {
      out.outcome = "goal";
      break;
    }
    if (bx > progress_x + 0.01) progress_x = bx, progress_t = sim.time();
    if (sim.time() - progress_t > wp.stall_seconds) {
      out.outcome = "no_progress";
      break;
    }
    if (sim.time() - t_start > wp.max_seconds) {
      out.outcome = "time_limit";
      break;
    }
  }
  if (fall) out.outcome = fall;
  out.seconds = sim.time() - t_start;
  out.distance = sim.body_position().x() - x_start;
  out.peak_torque = sim.peak_torque();
  out.swing_tracking_rms = swing_ticks > 0 ? std::sqrt(swing_square_sum / static_cast<double>(swing_ticks)) : 0.0;
  return out;
}

}  // namespace motif::examples::sim
