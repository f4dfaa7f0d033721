// Foothold scorers, the seam between the foothold ranking (sec 5.4) and the planner (sec
// 5.3): `TerrainFootholdScorer` rates a foothold by the terrain alone (the reward map and
// the body path), `FootholdScorer` a candidate of a step with its pose features (the
// footstep planner). The learned model is a `LinearFootholdScorer` over the feature row of
// foothold_features.hpp; `LinearFootholdScorer::hand_tuned()` is the baseline; the
// foothold experiment's synthetic expert (examples/) models both concepts too.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <string_view>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/foothold_features.hpp"
#include "motif/locomotion/pose_features.hpp"

namespace motif {

/// The terrain part of a foothold's reward: leg `leg`'s foot at `xy` on `map`, the body
/// facing `heading`; not finite where it cannot be scored (e.g. the patch leaves the map).
template <class S>
concept TerrainFootholdScorer = requires(const S& s, const HeightMap& map, Leg leg, const Eigen::Vector2d& xy,
                                         double heading) {
  { s.terrain_reward(map, leg, xy, heading) } -> std::convertible_to<double>;
};

/// Everything a scorer may look at for one candidate of a step.
struct FootholdContext {
  const HeightMap& map;
  const FootSet& feet;  ///< before the step
  Leg swing;
  const Eigen::Vector3d& foothold;
  const BodyPose& pose;                           ///< the coarse pose finder's, with the foot there
  Eigen::Ref<const Eigen::RowVectorXd> features;  ///< FootholdLayout's columns (the scorer's library)
  double heading;
};

/// A whole foothold's reward (pose features included): the footstep planner's scorer. It
/// names the template library its features need (possibly empty).
template <class S>
concept FootholdScorer = TerrainFootholdScorer<S> && requires(const S& s, const FootholdContext& c) {
  { s.reward(c) } -> std::convertible_to<double>;
  { s.library() } -> std::convertible_to<const TemplateLibrary&>;
  { s.scales() } -> std::convertible_to<const FootholdScales&>;
};

/// A linear reward over a foothold's feature row (FootholdLayout), front and hind weights
/// apart: the learned model. Its terrain part (the terrain features and templates, the pose
/// columns left out) scores the reward map.
class LinearFootholdScorer {
 public:
  LinearFootholdScorer(FootholdScales scales, TemplateLibrary library, Eigen::VectorXd front, Eigen::VectorXd hind)
      : scales_(std::move(scales)), lib_(std::move(library)), front_(std::move(front)), hind_(std::move(hind)) {
    constexpr std::string_view where = "motif::LinearFootholdScorer";
    const Index n = layout_of(lib_).size();
    detail::require_size(where, "front", front_.size(), n);
    detail::require_size(where, "hind", hind_.size(), n);
    detail::require_finite(where, "front", front_);
    detail::require_finite(where, "hind", hind_);
    row_.resize(n);
  }

  /// The hand-tuned baseline: no templates; "flatter is better" at all three scales: -10 per
  /// unit of slope (tangent), -0.05 per 1/m of curvature, -100 per metre of roughness, so a
  /// 10% slope, a curvature of 20 /m and 1 cm of roughness cost about 1 each.
  static LinearFootholdScorer hand_tuned(const FootholdScales& scales = {}) {
    const FootholdLayout layout = layout_of(TemplateLibrary{});
    Eigen::VectorXd w = Eigen::VectorXd::Zero(layout.size());
    for (Index s = 0; s < 3; ++s) {
      const Index at = FootholdLayout::terrain + 9 * s;
      w.segment(at, 4).setConstant(-10.0);      // slopes (tangent)
      w.segment(at + 4, 4).setConstant(-0.05);  // curvatures (1/m)
      w(at + 8) = -100.0;                       // roughness (m)
    }
    // The pose part (used when stepping, not in the reward map): progress and stability
    // count, a lateral step, reaching far, low clearances and steps up or down cost.
    const auto pose = [&](std::string_view name, double weight) {
      const auto& names = pose_feature_names();
      w(std::find(names.begin(), names.end(), name) - names.begin()) = weight;
    };
    pose("progress", 40.0);  // per metre: a 6 cm step is worth 2.4
    pose("lateral_step", -20.0);
    pose("support_inradius_next", 60.0);
    pose("support_inradius_after", 30.0);
    pose("com_margin_next", 30.0);
    pose("joint_limit_margin", 1.0);
    pose("max_leg_extension", -2.0);
    pose("pose_cost", -0.5);
    pose("body_clearance", 20.0);
    pose("step_up", -10.0);
    pose("step_down", -10.0);
    pose("shin_clearance", 20.0);
    pose("knee_clearance", 10.0);
    return LinearFootholdScorer(scales, TemplateLibrary{}, w, w);
  }

  double terrain_reward(const HeightMap& map, Leg leg, const Eigen::Vector2d& xy, double heading) const {
    FootholdPatches p;
    if (!sample_patches(scales_, map, xy, heading, LittleDog::left(leg) < 0.0, p))
      return -std::numeric_limits<double>::infinity();
    row_.setZero();
    terrain_and_template_features(scales_, lib_, p, row_);
    return weights(leg).dot(row_);
  }

  double reward(const FootholdContext& c) const {
    detail::require_size("motif::LinearFootholdScorer::reward", "features", c.features.size(), front_.size());
    return c.features.dot(weights(c.swing));
  }

  const TemplateLibrary& library() const noexcept { return lib_; }
  const FootholdScales& scales() const noexcept { return scales_; }
  const Eigen::VectorXd& weights(Leg leg) const noexcept { return LittleDog::front(leg) > 0.0 ? front_ : hind_; }

 private:
  FootholdScales scales_;
  TemplateLibrary lib_;
  Eigen::VectorXd front_, hind_;
  mutable Eigen::VectorXd row_;  // scratch (a scorer is used by one thread)
};

}  // namespace motif
