// The seed's quadruped planner (sec 5.3, Fig 5.3), assembled: per trial, the terrain-only
// foothold reward map, the body path and the terrain's distance field; per footstep,
// replanned from the current state, the next four footholds (greedy), the body trajectory
// over their swing phases (the ZMP QP), the next swing's first trajectory (hull and
// minimum-acceleration spline) and its CHOMP on the 8-DOF virtual system, each stage timed.
// Kinematic: the caller executes the first phase (feet land where planned).
//
// The scorer is a template parameter (`FootholdScorer`: the learned model, the hand-tuned
// baseline, or the foothold experiment's expert). Footsteps greedy (the default) or by ARA*
// over foothold sequences (footstep_search.hpp, for gaps). Not yet: a QuadrupedModel concept
// (the pose finders and features are LittleDog's).
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <optional>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/body_path.hpp"
#include "motif/locomotion/body_trajectory.hpp"
#include "motif/locomotion/fine_pose.hpp"
#include "motif/locomotion/foothold_scorer.hpp"
#include "motif/locomotion/footstep_planner.hpp"
#include "motif/locomotion/footstep_search.hpp"
#include "motif/locomotion/swing_chomp.hpp"
#include "motif/locomotion/swing_trajectory.hpp"

namespace motif {

enum class FootstepMethod { Greedy, AraStar };

struct QuadrupedPlannerParameters {
  double reward_resolution = 0.01;  ///< m: the reward map's grid
  double heading = 0.0;             ///< the course's direction
  BodyPathParameters path{};
  FootstepParameters footsteps{};
  FootstepMethod footstep_method = FootstepMethod::Greedy;  ///< AraStar: search_footsteps (gaps)
  FootstepSearchParameters footstep_search{};
  BodyTrajectoryParameters body{};
  SwingParameters swing{};
  SwingChompParameters chomp{};          ///< its dt is the target; each swing uses the nearest divisor
  TerrainDistanceParameters distance{};  ///< the swing CHOMP's field
  FinePoseParameters fine_pose{};        ///< the lift-off and touch-down poses (shins kept off the terrain)
  double swing_duration = 0.35;          ///< s per phase (the seed's floor: 0.3)
  int lengthen_retries = 3;              ///< an infeasible body QP: phases lengthened by 1.25 this often
  /// Footholds whose next support triangle's in-radius is below the ZMP margin plus this are
  /// no candidates: the ZMP needs room to move within the shrunk triangle.
  static constexpr double inradius_slack = 0.005;

  void validate(std::string_view where) const {
    detail::require_positive(where, "params.reward_resolution", reward_resolution);
    if (!std::isfinite(heading)) detail::fail_argument(where, "params.heading", "must be finite");
    path.validate(where);
    footsteps.validate(where);
    footstep_search.validate(where);
    body.validate(where);
    swing.validate(where);
    chomp.validate(where);
    distance.validate(where);
    fine_pose.validate(where);
    if (!(swing_duration >= 0.3) || !std::isfinite(swing_duration))
      detail::fail_argument(where, "params.swing_duration",
                            "must be at least the swing floor of 0.3 s, got " + detail::describe(swing_duration));
    detail::require_at_least(where, "params.lengthen_retries", lengthen_retries, 0);
  }
};

/// Where the walk is: the feet, the leg to swing next, the COG's horizontal state.
struct WalkState {
  FootSet feet{};
  Leg next = Leg::LeftHind;
  PlanarState body{};
};

struct StepTimings {
  double footsteps = 0.0, body = 0.0, swing = 0.0, chomp = 0.0, total = 0.0;  ///< s
};

struct StepPlan {
  /// Converged; Infeasible (no footholds, or the body QP infeasible after lengthening).
  Status status = Status::NotRun;
  FootstepPlan footsteps;
  std::vector<SearchSolution> footstep_solutions;  ///< ARA*'s published ones (AraStar only)
  std::vector<SupportPhase> phases;                ///< one per planned step, durations as planned
  BodyTrajectoryResult body;
  int lengthened = 0;
  SwingPath swing;                ///< the next leg's foot path, over the first phase
  SwingTask swing_task;           ///< the first swing's leg, stance feet and body xy per waypoint
  SwingChompResult chomp;         ///< its 8-DOF trajectory before and after CHOMP
  BodyPose lift_off, touch_down;  ///< the fine poses at the first swing's ends
  double min_zmp_margin = 0.0;    ///< at 1 ms against the unshrunk triangles, switch windows left out
  StepTimings seconds;
};

namespace detail {
inline FootSet feet_after_first(FootSet feet, const PlannedStep& step) {
  feet[static_cast<std::size_t>(step.leg)] = step.foothold;
  return feet;
}
}  // namespace detail

template <FootholdScorer Scorer, QuadrupedModel Robot = LittleDog>
class QuadrupedPlanner {
 public:
  QuadrupedPlanner(Robot dog, Scorer scorer, QuadrupedPlannerParameters params = {})
      : dog_(std::move(dog)), scorer_(std::move(scorer)), params_(std::move(params)) {
    params_.validate("motif::QuadrupedPlanner");
    // Footholds whose next support triangle cannot hold the ZMP margin are no candidates.
    params_.footsteps.min_inradius =
        std::max(params_.footsteps.min_inradius, params_.body.margin + QuadrupedPlannerParameters::inradius_slack);
  }

  struct Preparation {
    FootholdRewardMap rewards;
    BodyPath path;
    std::optional<SignedDistanceField> field;  ///< the terrain's, for the swing CHOMP
    double reward_seconds = 0.0, path_seconds = 0.0, field_seconds = 0.0;
  };

  /// Per trial: the reward map over `area` and the body path from the feet's centroid to
  /// `goal`. Returns the body path's status (Infeasible: the goal cannot be reached).
  Status prepare(const HeightMap& map, const Eigen::AlignedBox2d& area, const FootSet& start,
                 const Eigen::Vector2d& goal) {
    constexpr std::string_view where = "motif::QuadrupedPlanner::prepare";
    detail::check_feet(where, start);
    detail::require_finite(where, "goal", goal);
    map_ = &map;
    const auto t0 = std::chrono::steady_clock::now();
    prep_.rewards = foothold_reward_map(scorer_, map, area, params_.reward_resolution, params_.heading);
    const auto t1 = std::chrono::steady_clock::now();
    prep_.path = plan_body_path(dog_, prep_.rewards, feet_centroid(start), goal, params_.path);
    prep_.reward_seconds = std::chrono::duration<double>(t1 - t0).count();
    const auto t2 = std::chrono::steady_clock::now();
    prep_.path_seconds = std::chrono::duration<double>(t2 - t1).count();
    prep_.field.emplace(terrain_distance_field(map, area, params_.distance));
    prep_.field_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
    previous_.reset();
    return prep_.path.status;
  }

  const Preparation& preparation() const noexcept { return prep_; }

  /// Per footstep, from `state`: the next footholds, the body trajectory, the next swing.
  StepPlan plan_step(const WalkState& state) {
    constexpr std::string_view where = "motif::QuadrupedPlanner::plan_step";
    if (!map_) detail::fail_argument(where, "state", "comes before prepare()");
    detail::check_feet(where, state.feet);
    const auto t0 = std::chrono::steady_clock::now();
    StepPlan out;
    if (params_.footstep_method == FootstepMethod::AraStar) {
      FootstepSearchResult found = search_footsteps(dog_, *map_, scorer_, state.feet, state.next, params_.heading,
                                                    params_.footsteps, params_.footstep_search);
      out.footsteps = std::move(found.plan);
      out.footstep_solutions = std::move(found.solutions);
    } else {
      out.footsteps = plan_footsteps(dog_, *map_, scorer_, state.feet, state.next, params_.heading, &prep_.path,
                                     previous_ ? &*previous_ : nullptr, params_.footsteps);
    }
    const auto t1 = std::chrono::steady_clock::now();
    out.seconds.footsteps = std::chrono::duration<double>(t1 - t0).count();
    if (out.footsteps.status != Status::Converged) {
      out.status = Status::Infeasible;
      out.seconds.total = out.seconds.footsteps;
      return out;
    }
    // Phase k: steps[k]'s leg swings; the other three feet (as planned so far) support.
    FootSet feet = state.feet;
    for (const auto& s : out.footsteps.steps) {
      SupportPhase ph;
      ph.duration = params_.swing_duration;
      ph.support = detail::support_without(feet, s.leg);
      out.phases.push_back(ph);
      feet[static_cast<std::size_t>(s.leg)] = s.foothold;
    }
    BodyTrajectoryParameters body = params_.body;
    if (body.end_weight > 0.0) body.end_target = feet_centroid(out.footsteps.feet_after);
    auto lengthened = plan_body_trajectory_lengthening(state.body, out.phases, body, params_.lengthen_retries, 1.25);
    out.body = std::move(lengthened.result);
    out.phases = std::move(lengthened.phases);
    out.lengthened = lengthened.lengthened;
    const auto t2 = std::chrono::steady_clock::now();
    out.seconds.body = std::chrono::duration<double>(t2 - t1).count();
    if (out.body.status != Status::Converged) {
      out.status = Status::Infeasible;
      out.seconds.total = std::chrono::duration<double>(t2 - t0).count();
      return out;
    }
    out.min_zmp_margin = min_zmp_margin(out.body.trajectory, out.phases, 0.001, params_.body.transition);
    const PlannedStep& first = out.footsteps.steps.front();
    out.swing = initial_swing(*map_, with_foot_centre(state.feet[static_cast<std::size_t>(first.leg)]),
                              with_foot_centre(first.foothold), out.phases.front().duration, params_.swing);
    const auto t3 = std::chrono::steady_clock::now();
    out.seconds.swing = std::chrono::duration<double>(t3 - t2).count();
    // The swing CHOMP: the body's xy from the COG plan at every waypoint, its height and
    // orientation from the poses at lift-off (found here) and touch-down (the footstep's).
    const double T = out.phases.front().duration;
    const Index cols = std::max<Index>(5, static_cast<Index>(std::lround(T / params_.chomp.dt)) + 1);
    SwingChompParameters chomp = params_.chomp;
    chomp.dt = T / static_cast<double>(cols - 1);
    out.swing_task.leg = first.leg;
    out.swing_task.feet = state.feet;
    out.swing_task.body_xy.resize(2, cols);
    for (Index t = 0; t < cols; ++t)
      out.swing_task.body_xy.col(t) = out.body.trajectory.at(chomp.dt * static_cast<double>(t)).position;
    // Both poses found and refined (feet exact, posture and clearance optimal) where the body
    // will be: at the COG plan's xy at lift-off and touch-down, so that the swing's fixed ends
    // are these very configurations. Where no pose there reaches the feet, at the feet's
    // centroid instead (the swing's end is then out of reach, and CHOMP says Infeasible);
    // `fallback` is called only then.
    const auto pose_at = [&](const FootSet& stance, const Eigen::Vector2d& xy, const auto& fallback) {
      BodyPose coarse = find_pose_at(dog_, *map_, stance, xy, params_.heading, params_.footsteps.pose);
      if (!coarse.reachable) coarse = fallback();
      return refine_pose(dog_, *map_, stance, coarse, params_.footsteps.pose, params_.fine_pose, &*prep_.field);
    };
    out.lift_off = pose_at(state.feet, out.swing_task.body_xy.col(0),
                           [&] { return find_pose(dog_, *map_, state.feet, params_.heading, params_.footsteps.pose); });
    out.touch_down = pose_at(detail::feet_after_first(state.feet, first), out.swing_task.body_xy.col(cols - 1),
                             [&] { return first.pose; });
    out.chomp = optimize_swing(dog_, *prep_.field, out.swing_task, out.swing, out.lift_off, out.touch_down, chomp);
    const auto t4 = std::chrono::steady_clock::now();
    out.seconds.chomp = std::chrono::duration<double>(t4 - t3).count();
    out.seconds.total = std::chrono::duration<double>(t4 - t0).count();
    out.status = Status::Converged;
    previous_ = out.footsteps;
    return out;
  }

  /// The state after executing a plan's first phase: its foot down, the COG where the body
  /// trajectory has it at the phase's end, the next leg.
  static WalkState advance(const WalkState& state, const StepPlan& plan) {
    WalkState next = state;
    const PlannedStep& first = plan.footsteps.steps.front();
    next.feet[static_cast<std::size_t>(first.leg)] = first.foothold;
    next.body = plan.body.trajectory.at(plan.phases.front().duration);
    next.next = next_in_gait(first.leg);
    return next;
  }

  const Robot& robot() const noexcept { return dog_; }
  const Scorer& scorer() const noexcept { return scorer_; }
  const QuadrupedPlannerParameters& parameters() const noexcept { return params_; }

 private:
  // Footholds are terrain points; the swing moves the foot sphere's centre.
  static Eigen::Vector3d with_foot_centre(const Eigen::Vector3d& f) {
    return f + Eigen::Vector3d(0.0, 0.0, Robot::foot_radius);
  }

  Robot dog_;
  Scorer scorer_;
  QuadrupedPlannerParameters params_;
  const HeightMap* map_ = nullptr;
  Preparation prep_;
  std::optional<FootstepPlan> previous_;
};

}  // namespace motif
