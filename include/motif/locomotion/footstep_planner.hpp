// The seed's footstep planner (sec 5.3.3), greedy: in the fixed gait order LH, LF, RH, RF,
// the next four footholds one after another, each the best candidate of its step (the
// coarse pose finder and the candidate features of foothold_features.hpp, rated by a
// `FootholdScorer`), biased towards the body path (the value function at the candidate's
// body position) and towards the previous plan's foothold for that leg (a planner replanning
// every step should not oscillate).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/locomotion/body_path.hpp"
#include "motif/locomotion/foot_contact.hpp"
#include "motif/locomotion/foothold_features.hpp"
#include "motif/locomotion/foothold_scorer.hpp"
#include "motif/locomotion/leg_clearance.hpp"

namespace motif {

/// The feet's horizontal centroid (where the pose finder puts the body).
inline Eigen::Vector2d feet_centroid(const FootSet& feet) noexcept {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& f : feet) c += 0.25 * f.head<2>();
  return c;
}

/// The feet at the nominal stance with the body centre over `body` (heading `heading`), on
/// the map: where a walk starts.
template <QuadrupedModel Robot>
FootSet stance_footholds(const Robot& dog, const HeightMap& map, const Eigen::Vector2d& body, double heading = 0.0) {
  const double c = std::cos(heading), s = std::sin(heading);
  FootSet f;
  for (Leg l : robots::all_legs) {
    const Eigen::Vector3d p = dog.foot_position(l, dog.stance(l));
    const Eigen::Vector2d xy = body + Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y());
    f[static_cast<std::size_t>(l)] = Eigen::Vector3d(xy.x(), xy.y(), map.height(xy));
  }
  return f;
}

struct FootstepParameters {
  int steps = 4;                   ///< footholds planned ahead
  CandidateGrid grid{};            ///< candidates around each swinging foot
  PoseFinderParameters pose{};     ///< the coarse pose finder's
  double path_weight = 1.0;        ///< reward per unit of body-path value gained by the step
  double previous_weight = 500.0;  ///< cost per m^2 away from the previous plan's foothold for that step
  /// Cost per m^2 of the candidate's offset from its leg's nominal stance position, taken
  /// from the feet's centroid after the step: across the heading all of it, along the heading
  /// what exceeds `stance_free_along` (the stride moves each foot back and forth relative to
  /// the centroid). 0: none, the seed's planner. Candidates lie around each foot's own
  /// position, so nothing else holds the footprint: a reward that prefers footholds inward
  /// narrows the stance a little every step, and hind feet that keep stepping while the
  /// front ones cannot shorten it. search_footsteps takes it off each candidate's reward too
  /// (it ignores path_weight and previous_weight).
  double stance_weight = 0.0;
  double stance_free_along = 0.06;  ///< m
  /// A candidate is dropped when the support triangle of the next swing (its foot down) has
  /// a smaller in-radius: the body trajectory's ZMP margin cannot hold in a thinner one.
  double min_inradius = 0.0;
  /// A candidate is dropped when its leg at the candidate's pose penetrates the terrain by
  /// more than this (leg_clearance.hpp's exact check, axis every 5 mm; the 1 mm map's own
  /// resolution by default): the swing could not end there collision-free, nor the next one
  /// start. -infinity: no check.
  double min_leg_clearance = -0.001;
  /// A candidate is dropped when the foot sphere set down there rests on a contact tilted
  /// more than this (tangent, foot_contact.hpp): beyond the friction coefficient a vertical
  /// load slides it, as on a rock's rim. Infinity: no check, the seed's planner.
  double max_contact_tilt = std::numeric_limits<double>::infinity();

  void validate(std::string_view where) const {
    detail::require_at_least(where, "params.steps", steps, 1);
    grid.validate(where);
    detail::require_non_negative(where, "params.path_weight", path_weight);
    detail::require_non_negative(where, "params.previous_weight", previous_weight);
    detail::require_non_negative(where, "params.stance_weight", stance_weight);
    detail::require_non_negative(where, "params.stance_free_along", stance_free_along);
    detail::require_non_negative(where, "params.min_inradius", min_inradius);
    if (!(max_contact_tilt > 0.0))
      detail::fail_argument(where, "params.max_contact_tilt",
                            "must be positive (or infinity), got " + detail::describe(max_contact_tilt));
    if (std::isnan(min_leg_clearance) || min_leg_clearance > 0.01)
      detail::fail_argument(where, "params.min_leg_clearance",
                            "must be at most 0.01 m (or -infinity), got " + detail::describe(min_leg_clearance));
  }
};

struct PlannedStep {
  Leg leg = Leg::LeftHind;
  Eigen::Vector3d foothold = Eigen::Vector3d::Zero();
  BodyPose pose{};      ///< the coarse pose with the foot there
  double reward = 0.0;  ///< the scorer's
  double score = 0.0;   ///< reward plus the biases: what the planner maximised
  int candidates = 0, unreachable = 0, off_map = 0, too_thin = 0;  ///< too_thin: dropped by params.min_inradius
  int in_collision = 0;  ///< better-scored candidates dropped by params.min_leg_clearance
  int off_path = 0;      ///< candidates whose body position is off the body path's reachable cells
  int too_steep = 0;     ///< candidates dropped by params.max_contact_tilt
};

namespace detail {
// The nominal stance's mean foot position in the body frame (its centroid's offset).
template <QuadrupedModel Robot>
Eigen::Vector2d mean_stance_xy(const Robot& dog) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (Leg l : robots::all_legs) m += 0.25 * dog.foot_position(l, dog.stance(l)).template head<2>();
  return m;
}

// FootstepParameters::stance_weight's term for `leg` with the feet at `after` (its step
// taken), the heading along `forward`; `mean_stance` is mean_stance_xy(dog).
template <QuadrupedModel Robot>
double stance_cost(const Robot& dog, const FootstepParameters& params, const FootSet& after, Leg leg,
                   const Eigen::Vector2d& forward, const Eigen::Vector2d& mean_stance) {
  const Eigen::Vector2d left(-forward.y(), forward.x());
  const Eigen::Vector2d nominal = dog.foot_position(leg, dog.stance(leg)).template head<2>() - mean_stance;
  const Eigen::Vector2d offset = after[static_cast<std::size_t>(leg)].template head<2>() - feet_centroid(after);
  const double across = left.dot(offset) - nominal.y();
  const double along = std::max(0.0, std::abs(forward.dot(offset) - nominal.x()) - params.stance_free_along);
  return params.stance_weight * (across * across + along * along);
}

// Whether `leg`, with its foot on a candidate at the candidate's pose, clears the terrain
// to within `min_clearance`.
template <QuadrupedModel Robot>
bool leg_clear_at(const Robot& dog, const HeightMap& map, Leg leg, const BodyPose& pose, double min_clearance) {
  if (min_clearance == -std::numeric_limits<double>::infinity()) return true;
  const Eigen::Vector3d q = pose.joints.segment<3>(3 * static_cast<Index>(leg));
  return leg_terrain_clearance(dog, map, leg, pose.position, pose.rotation(), q, 0.005, min_clearance) >= min_clearance;
}
}  // namespace detail

struct FootstepPlan {
  /// Converged, or Infeasible when some step had no candidate (`steps` holds those before it).
  Status status = Status::NotRun;
  std::vector<PlannedStep> steps;
  FootSet feet_after{};  ///< the feet after the last planned step
  PlannedStep failed{};  ///< when Infeasible, the step without a candidate: its leg and counts
  double seconds = 0.0;
};

/// The next params.steps footholds from `feet`, `first` swinging first. `path` (optional)
/// biases towards the body path; `previous` (optional) towards the last plan's footholds,
/// step by step from its second (the first has been executed).
template <QuadrupedModel Robot, FootholdScorer S>
FootstepPlan plan_footsteps(const Robot& dog, const HeightMap& map, const S& scorer, const FootSet& feet, Leg first,
                            double heading, const BodyPath* path = nullptr, const FootstepPlan* previous = nullptr,
                            const FootstepParameters& params = {}) {
  constexpr std::string_view where = "motif::plan_footsteps";
  const auto t0 = std::chrono::steady_clock::now();
  params.validate(where);
  detail::check_feet(where, feet);
  if (!std::isfinite(heading)) detail::fail_argument(where, "heading", "must be finite");
  FootstepPlan plan;
  FootSet now = feet;
  Leg leg = first;
  const Eigen::Vector2d forward(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d mean_stance = detail::mean_stance_xy(dog);
  for (int k = 0; k < params.steps; ++k) {
    const CandidateSet set =
        foothold_candidates(dog, map, now, leg, heading, scorer.scales(), scorer.library(), params.grid, params.pose);
    const std::size_t li = static_cast<std::size_t>(leg);
    // The previous plan's foothold for this step (its step k + 1), if it is for this leg.
    const Eigen::Vector3d* before = nullptr;
    if (previous && static_cast<std::size_t>(k + 1) < previous->steps.size() &&
        previous->steps[static_cast<std::size_t>(k + 1)].leg == leg)
      before = &previous->steps[static_cast<std::size_t>(k + 1)].foothold;
    const double value_now = path ? path->value(feet_centroid(now)) : 0.0;
    int thin = 0, off_path = 0, steep = 0;
    struct Scored {
      double score, reward;
      Index i;
    };
    std::vector<Scored> scored;
    for (Index i = 0; i < static_cast<Index>(set.positions.size()); ++i) {
      const FootholdContext c{map,
                              now,
                              leg,
                              set.positions[static_cast<std::size_t>(i)],
                              set.poses[static_cast<std::size_t>(i)],
                              set.features.row(i),
                              heading};
      FootSet after = now;
      after[li] = set.positions[static_cast<std::size_t>(i)];
      if (params.max_contact_tilt < std::numeric_limits<double>::infinity() &&
          foot_contact_tilt(map, after[li].head<2>(), Robot::foot_radius) > params.max_contact_tilt) {
        ++steep;
        continue;
      }
      if (params.min_inradius > 0.0) {
        const auto t = detail::support_without(after, next_in_gait(leg));
        if (detail::inradius(t[0], t[1], t[2]) < params.min_inradius) {
          ++thin;
          continue;
        }
      }
      const double reward = static_cast<double>(scorer.reward(c));
      double score = reward;
      if (path && params.path_weight > 0.0) {
        const double v = path->value(feet_centroid(after));
        if (!std::isfinite(v)) {  // off the body path's reachable cells
          ++off_path;
          continue;
        }
        if (std::isfinite(value_now)) score += params.path_weight * (value_now - v);
      }
      if (before)
        score -= params.previous_weight * (set.positions[static_cast<std::size_t>(i)] - *before).squaredNorm();
      if (params.stance_weight > 0.0) score -= detail::stance_cost(dog, params, after, leg, forward, mean_stance);
      scored.push_back({score, reward, i});
    }
    // The best by score whose leg clears the terrain (checked lazily, best first; ties in
    // grid order).
    std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
    Index best = -1;
    int colliding = 0;
    double best_score = 0.0, best_reward = 0.0;
    for (const Scored& c : scored) {
      if (!detail::leg_clear_at(dog, map, leg, set.poses[static_cast<std::size_t>(c.i)], params.min_leg_clearance)) {
        ++colliding;
        continue;
      }
      best = c.i, best_score = c.score, best_reward = c.reward;
      break;
    }
    PlannedStep step;
    step.leg = leg;
    step.candidates = static_cast<int>(set.positions.size());
    step.unreachable = set.unreachable;
    step.off_map = set.off_map;
    step.too_thin = thin;
    step.in_collision = colliding;
    step.off_path = off_path;
    step.too_steep = steep;
    if (best < 0) {
      plan.status = Status::Infeasible;
      plan.failed = step;
      break;
    }
    step.foothold = set.positions[static_cast<std::size_t>(best)];
    step.pose = set.poses[static_cast<std::size_t>(best)];
    step.reward = best_reward;
    step.score = best_score;
    plan.steps.push_back(step);
    now[li] = step.foothold;
    leg = next_in_gait(leg);
  }
  if (plan.status == Status::NotRun) plan.status = Status::Converged;
  plan.feet_after = now;
  plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace motif
