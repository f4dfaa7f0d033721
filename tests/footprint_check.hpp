// Shared by the footstep tests (greedy and ARA*): a scorer that pulls every foot under the
// body's centre line and far ahead, the reward that narrows and stretches a stance step by
// step, and FootstepParameters::stance_weight's term recomputed by hand.
#pragma once

#include <cmath>
#include <motif/locomotion/foothold_model.hpp>
#include <motif/locomotion/footstep_planner.hpp>

namespace motif::test {

struct Inward {
  LinearFootholdScorer base = LinearFootholdScorer::hand_tuned();
  double terrain_reward(const HeightMap&, Leg, const Eigen::Vector2d& xy, double) const { return -std::abs(xy.y()); }
  double reward(const FootholdContext& c) const { return -std::abs(c.foothold.y()) + c.foothold.x(); }
  const TemplateLibrary& library() const { return base.library(); }
  const FootholdScales& scales() const { return base.scales(); }
};

/// The left feet's mean y less the right feet's.
inline double stance_width(const FootSet& f) {
  return 0.5 * (f[0].y() + f[2].y() - f[1].y() - f[3].y());
}

/// The footprint term of `p` for a step to `foothold` by `leg` that leaves the feet at `after`
/// (heading +x), written out independently of the planner's code.
inline double footprint_term(const LittleDog& dog, const FootstepParameters& p, const FootSet& after, Leg leg) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (Leg l : robots::all_legs) mean += 0.25 * dog.foot_position(l, dog.stance(l)).head<2>();
  const Eigen::Vector2d off = after[static_cast<std::size_t>(leg)].head<2>() - feet_centroid(after) -
                              (dog.foot_position(leg, dog.stance(leg)).head<2>() - mean);
  const double along = std::max(0.0, std::abs(off.x()) - p.stance_free_along);
  return p.stance_weight * (off.y() * off.y() + along * along);
}

}  // namespace motif::test
