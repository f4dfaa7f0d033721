// The feature vector of a candidate foothold (seed sec 5.4) and the candidate set F of one
// step: the 26 pose features, the 9 terrain features at each of the seed's three template
// scales, and eq 5.4's template features against a library at each scale. Candidates lie on
// a grid around the swinging foot; those the pose finder cannot reach, or whose templates
// leave the map, are excluded and counted.
//
// Scales (the seed gives sizes, not resolutions; these are this project's): 24 x 24 mm at
// 3 mm (8 x 8 points: foot and slip), 54 x 54 mm at 6 mm (9 x 9: clearance and drop-offs),
// 144 x 54 mm at 9 mm (16 x 6: shin and knee), all centred on the foothold.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/types.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/pose_features.hpp"
#include "motif/locomotion/terrain_templates.hpp"

namespace motif {

struct FootholdScales {
  using Small = TemplateGrid<8, 8>;
  using Medium = TemplateGrid<9, 9>;
  using Large = TemplateGrid<16, 6>;
  Small small{0.024, 0.024, 0.003};
  Medium medium{0.054, 0.054, 0.006};
  Large large{0.144, 0.054, 0.009};
  static constexpr int terrain_feature_count = 27;
};

/// The three scales' patches of one foothold.
struct FootholdPatches {
  FootholdScales::Small::Patch small;
  FootholdScales::Medium::Patch medium;
  FootholdScales::Large::Patch large;
};

/// Template libraries at the three scales (eq 5.4), h per scale.
struct TemplateLibrary {
  TemplateSet<FootholdScales::Small::points> small;
  TemplateSet<FootholdScales::Medium::points> medium;
  TemplateSet<FootholdScales::Large::points> large;
  Index size() const noexcept { return small.size() + medium.size() + large.size(); }
};

/// Samples the three patches of a foothold (heading frame, mirrored for right legs); false
/// if any window leaves the map.
inline bool sample_patches(const FootholdScales& scales, const HeightMap& map, const Eigen::Vector2d& foothold,
                           double heading, bool mirror, FootholdPatches& p) {
  return scales.small.sample(map, foothold, heading, mirror, p.small) &&
         scales.medium.sample(map, foothold, heading, mirror, p.medium) &&
         scales.large.sample(map, foothold, heading, mirror, p.large);
}

/// Column layout of a candidate's feature row: pose features, terrain features (small,
/// medium, large; 9 each), then the templates (small, medium, large).
struct FootholdLayout {
  Index templates_small = 0, templates_medium = 0, templates_large = 0;
  static constexpr Index pose = 0, terrain = pose_feature_count;
  static constexpr Index templates = pose_feature_count + FootholdScales::terrain_feature_count;
  Index size() const noexcept { return templates + templates_small + templates_medium + templates_large; }
  std::vector<std::string> names() const {
    std::vector<std::string> n(pose_feature_names().begin(), pose_feature_names().end());
    const char* scale[3] = {"small", "medium", "large"};
    const char* kind[9] = {"slope_x+", "slope_x-", "slope_y+", "slope_y-", "curv_x+",
                           "curv_x-",  "curv_y+",  "curv_y-",  "roughness"};
    for (const char* s : scale)
      for (const char* k : kind) n.push_back(std::string(s) + "." + k);
    const Index counts[3] = {templates_small, templates_medium, templates_large};
    for (int s = 0; s < 3; ++s)
      for (Index k = 0; k < counts[s]; ++k) n.push_back(std::string("template.") + scale[s] + "." + std::to_string(k));
    return n;
  }
};

inline FootholdLayout layout_of(const TemplateLibrary& lib) {
  return {lib.small.size(), lib.medium.size(), lib.large.size()};
}

/// The terrain and template part of a row from the patches.
template <class Row>
void terrain_and_template_features(const FootholdScales& scales, const TemplateLibrary& lib, const FootholdPatches& p,
                                   Row&& row) {
  const FootholdLayout layout = layout_of(lib);
  detail::require_size("motif::terrain_and_template_features", "row", row.size(), layout.size());
  Eigen::Matrix<double, 9, 1> t;
  scales.small.terrain_features(p.small, t);
  row.template segment<9>(FootholdLayout::terrain) = t;
  scales.medium.terrain_features(p.medium, t);
  row.template segment<9>(FootholdLayout::terrain + 9) = t;
  scales.large.terrain_features(p.large, t);
  row.template segment<9>(FootholdLayout::terrain + 18) = t;
  Index at = FootholdLayout::templates;
  lib.small.features(p.small, row.segment(at, layout.templates_small));
  at += layout.templates_small;
  lib.medium.features(p.medium, row.segment(at, layout.templates_medium));
  at += layout.templates_medium;
  lib.large.features(p.large, row.segment(at, layout.templates_large));
}

/// The grid of candidate footholds around the swinging foot, in the heading frame: offsets
/// ahead from `behind` to `ahead` and across within +-`across`, every `spacing`.
struct CandidateGrid {
  double behind = -0.02, ahead = 0.14, across = 0.06, spacing = 0.02;
  void validate(std::string_view where) const {
    detail::require_positive(where, "grid.spacing", spacing);
    detail::require_non_negative(where, "grid.across", across);
    if (!(ahead >= behind) || !std::isfinite(ahead) || !std::isfinite(behind))
      detail::fail_argument(where, "grid.ahead", "must be finite and at least grid.behind");
  }
};

/// One step's candidate set F: positions (footholds on the map), their feature rows, their
/// poses, and how many grid points were excluded.
struct CandidateSet {
  std::vector<Eigen::Vector3d> positions;
  std::vector<BodyPose> poses;
  Eigen::MatrixXd features;  ///< a row per candidate, FootholdLayout's columns
  int unreachable = 0, off_map = 0;
};

/// F for leg `swing` stepping from current[swing] (the other feet stay), heading `heading`.
template <QuadrupedModel Robot>
CandidateSet foothold_candidates(const Robot& dog, const HeightMap& map, const FootSet& current, Leg swing,
                                 double heading, const FootholdScales& scales, const TemplateLibrary& lib,
                                 const CandidateGrid& grid = {}, const PoseFinderParameters& pose = {}) {
  constexpr std::string_view where = "motif::foothold_candidates";
  grid.validate(where);
  detail::check_feet(where, current);
  const FootholdLayout layout = layout_of(lib);
  const Eigen::Vector2d forward(std::cos(heading), std::sin(heading)), left(-forward.y(), forward.x());
  const bool mirror = LittleDog::left(swing) < 0.0;
  const Eigen::Vector2d from = current[static_cast<std::size_t>(swing)].head<2>();
  const Eigen::Vector2d lo = map.origin(), hi = map.origin() + map.extent();
  CandidateSet set;
  std::vector<Eigen::VectorXd> rows;
  FootholdPatches patches;
  Eigen::VectorXd row(layout.size());
  const int na = static_cast<int>(std::floor((grid.ahead - grid.behind) / grid.spacing + 1e-9)) + 1;
  const int nc = static_cast<int>(std::floor(2.0 * grid.across / grid.spacing + 1e-9)) + 1;
  for (int a = 0; a < na; ++a)
    for (int c = 0; c < nc; ++c) {
      const Eigen::Vector2d xy =
          from + (grid.behind + a * grid.spacing) * forward + (-grid.across + c * grid.spacing) * left;
      if ((xy.array() < lo.array()).any() || (xy.array() > hi.array()).any() ||
          !sample_patches(scales, map, xy, heading, mirror, patches)) {
        ++set.off_map;
        continue;
      }
      const Eigen::Vector3d candidate(xy.x(), xy.y(), map.height(xy));
      BodyPose found;
      if (!pose_features(dog, map, current, swing, candidate, heading, row.head<pose_feature_count>(), pose, &found)) {
        ++set.unreachable;
        continue;
      }
      terrain_and_template_features(scales, lib, patches, row);
      set.positions.push_back(candidate);
      set.poses.push_back(found);
      rows.push_back(row);
    }
  set.features.resize(static_cast<Index>(rows.size()), layout.size());
  for (std::size_t i = 0; i < rows.size(); ++i) set.features.row(static_cast<Index>(i)) = rows[i].transpose();
  return set;
}

}  // namespace motif
