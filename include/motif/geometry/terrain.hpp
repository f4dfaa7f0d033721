// Rough terrain for the quadruped (seed ch. 5): a scene of solid primitives (boxes, horizontal
// cylinders, spheres partly buried) and smooth wave patches, seeded generators that lay them
// out in a rectangular region (boards, gaps, barriers, rock fields, round rocks, logs, steps,
// dunes), and `rasterise`, which turns a scene into a HeightMap at any resolution (the seed
// scanned its terrains at 1 mm). The same primitives can be handed to a physics engine, so
// what the planner sees and what the robot walks on agree.
//
// Heights are exact per sample: the top of each primitive along the vertical line through
// the sample, the highest one winning; where nothing is, the scene's floor (a pit under the
// boards, which is what a gap shows).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/random.hpp"
#include "motif/core/types.hpp"
#include "motif/geometry/height_map.hpp"

namespace motif {

/// An oriented box: centre, half extents along its own axes, and its rotation.
struct TerrainBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.01);
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// A cylinder lying on its side: axis horizontal, at angle `yaw` from x (logs).
struct TerrainCylinder {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.01, half_length = 0.01, yaw = 0.0;
};

/// A sphere; with its centre below the board only a cap shows (round rocks).
struct TerrainSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.01;
};

/// A smooth patch (dunes): base + amplitude * (1 + sin(kx x + px) cos(ky y + py)) / 2 over a
/// rectangle, k = 2 pi / wavelength (a zero wave number makes that factor constant).
struct TerrainWaves {
  Eigen::AlignedBox2d region;
  double base = 0.0, amplitude = 0.0;
  Eigen::Vector2d wave_number = Eigen::Vector2d::Zero(), phase = Eigen::Vector2d::Zero();
};

struct TerrainScene {
  double floor = -0.15;  ///< height where no primitive is (the pit under the boards)
  std::vector<TerrainBox> boxes;
  std::vector<TerrainCylinder> cylinders;
  std::vector<TerrainSphere> spheres;
  std::vector<TerrainWaves> waves;
};

namespace detail {

// Top of a primitive along the vertical line through (x, y), or -infinity if it misses.
inline double top_of(const TerrainBox& b, double x, double y) noexcept {
  // The line p(t) = (x, y, t) in the box frame: o + t d; the slab method on each axis.
  const Eigen::Vector3d o = b.rotation.transpose() * (Eigen::Vector3d(x, y, 0.0) - b.centre);
  const Eigen::Vector3d d = b.rotation.transpose().col(2);
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double e = b.half_extents(a);
    if (std::abs(d(a)) < 1e-15) {
      if (std::abs(o(a)) > e) return -std::numeric_limits<double>::infinity();
      continue;
    }
    double t0 = (-e - o(a)) / d(a), t1 = (e - o(a)) / d(a);
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo <= hi ? hi : -std::numeric_limits<double>::infinity();
}

inline double top_of(const TerrainCylinder& c, double x, double y) noexcept {
  const double dx = x - c.centre.x(), dy = y - c.centre.y();
  const double along = dx * std::cos(c.yaw) + dy * std::sin(c.yaw);
  const double across = -dx * std::sin(c.yaw) + dy * std::cos(c.yaw);
  if (std::abs(along) > c.half_length || std::abs(across) > c.radius) return -std::numeric_limits<double>::infinity();
  return c.centre.z() + std::sqrt(c.radius * c.radius - across * across);
}

inline double top_of(const TerrainSphere& s, double x, double y) noexcept {
  const double r2 = (Eigen::Vector2d(x, y) - s.centre.head<2>()).squaredNorm();
  if (r2 > s.radius * s.radius) return -std::numeric_limits<double>::infinity();
  return s.centre.z() + std::sqrt(s.radius * s.radius - r2);
}

inline double top_of(const TerrainWaves& w, double x, double y) noexcept {
  if (!w.region.contains(Eigen::Vector2d(x, y))) return -std::numeric_limits<double>::infinity();
  return w.base +
         0.5 * w.amplitude *
             (1.0 + std::sin(w.wave_number.x() * x + w.phase.x()) * std::cos(w.wave_number.y() * y + w.phase.y()));
}

// The footprint (x-y bounding box) of each primitive, to rasterise only where it can be.
inline Eigen::AlignedBox2d footprint(const TerrainBox& b) {
  const Eigen::Vector3d r = b.rotation.cwiseAbs() * b.half_extents;
  return {b.centre.head<2>() - r.head<2>(), b.centre.head<2>() + r.head<2>()};
}
inline Eigen::AlignedBox2d footprint(const TerrainCylinder& c) {
  const Eigen::Vector2d r(std::abs(std::cos(c.yaw)) * c.half_length + std::abs(std::sin(c.yaw)) * c.radius,
                          std::abs(std::sin(c.yaw)) * c.half_length + std::abs(std::cos(c.yaw)) * c.radius);
  return {c.centre.head<2>() - r, c.centre.head<2>() + r};
}
inline Eigen::AlignedBox2d footprint(const TerrainSphere& s) {
  return {s.centre.head<2>().array() - s.radius, s.centre.head<2>().array() + s.radius};
}
inline Eigen::AlignedBox2d footprint(const TerrainWaves& w) {
  return w.region;
}

// Every primitive finite, with positive sizes and a proper rotation; non-empty wave regions.
inline void check_scene(std::string_view where, const TerrainScene& scene) {
  const auto scalar = [](double v) { return Eigen::Matrix<double, 1, 1>(v); };
  require_finite(where, "scene.floor", scalar(scene.floor));
  for (const auto& b : scene.boxes) {
    require_finite(where, "scene.boxes.centre", b.centre);
    require_finite(where, "scene.boxes.rotation", b.rotation);
    if (!(b.half_extents.array() > 0.0).all() || !b.half_extents.allFinite())
      fail_argument(where, "scene.boxes.half_extents", "must be finite and positive");
    if (!(b.rotation.transpose() * b.rotation).isIdentity(1e-9) || b.rotation.determinant() < 0.0)
      fail_argument(where, "scene.boxes.rotation", "must be a rotation matrix");
  }
  for (const auto& c : scene.cylinders) {
    require_finite(where, "scene.cylinders.centre", c.centre);
    require_positive(where, "scene.cylinders.radius", c.radius);
    require_positive(where, "scene.cylinders.half_length", c.half_length);
    require_finite(where, "scene.cylinders.yaw", scalar(c.yaw));
  }
  for (const auto& s : scene.spheres) {
    require_finite(where, "scene.spheres.centre", s.centre);
    require_positive(where, "scene.spheres.radius", s.radius);
  }
  for (const auto& w : scene.waves) {
    if (w.region.isEmpty() || !w.region.min().allFinite() || !w.region.max().allFinite())
      fail_argument(where, "scene.waves.region", "must be a finite, non-empty rectangle");
    require_finite(where, "scene.waves.base", scalar(w.base));
    require_non_negative(where, "scene.waves.amplitude", w.amplitude);
    require_finite(where, "scene.waves.wave_number", w.wave_number);
    require_finite(where, "scene.waves.phase", w.phase);
  }
}

inline void check_region(std::string_view where, const Eigen::AlignedBox2d& region) {
  if (region.isEmpty() || !region.min().allFinite() || !region.max().allFinite() ||
      !(region.sizes().array() > 0.0).all())
    fail_argument(where, "region", "must be a finite rectangle of positive size");
}

inline void check_interval(std::string_view where, std::string_view what, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
    fail_argument(
        where, what,
        "must be a finite interval [min, max] with min <= max, got [" + describe(lo) + ", " + describe(hi) + "]");
}

inline double uniform_in(Xoshiro256& rng, double lo, double hi) noexcept {
  return lo + (hi - lo) * rng.uniform();
}

// A box from the scene's floor up to `top` over a rectangle, 1e-9 m wider on every side so
// that neighbouring boards leave no rounding crack at their shared edge.
inline TerrainBox board_box(const TerrainScene& scene, const Eigen::AlignedBox2d& r, double top) {
  TerrainBox b;
  b.centre << r.center(), 0.5 * (top + scene.floor);
  b.half_extents << 0.5 * r.sizes().array() + 1e-9, std::max(1e-4, 0.5 * (top - scene.floor));
  return b;
}

inline Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace detail

/// The scene's height at (x, y): the highest primitive top there, or the floor.
inline double terrain_height(const TerrainScene& scene, double x, double y) {
  double h = scene.floor;
  for (const auto& b : scene.boxes) h = std::max(h, detail::top_of(b, x, y));
  for (const auto& c : scene.cylinders) h = std::max(h, detail::top_of(c, x, y));
  for (const auto& s : scene.spheres) h = std::max(h, detail::top_of(s, x, y));
  for (const auto& w : scene.waves) h = std::max(h, detail::top_of(w, x, y));
  return h;
}

/// The scene as a height map over `area` (samples at area.min() + resolution * (i, j), i
/// along x, covering the area), each sample exact (terrain_height), each primitive visited
/// only over its footprint.
inline HeightMap rasterise(const TerrainScene& scene, const Eigen::AlignedBox2d& area, double resolution) {
  constexpr std::string_view where = "motif::rasterise";
  detail::check_scene(where, scene);
  detail::require_positive(where, "resolution", resolution);
  detail::require_finite(where, "area.min", area.min());
  detail::require_finite(where, "area.max", area.max());
  if (!(area.sizes().array() >= resolution).all())
    detail::fail_argument(where, "area", "must be at least one resolution step wide along x and y");
  const Eigen::Vector2d size = area.sizes() / resolution;
  if ((size.array() > 1e5).any())
    detail::fail_argument(where, "resolution", "gives more than 1e5 samples along an axis");
  const Index nx = static_cast<Index>(std::floor(size.x() + 1e-9)) + 1;
  const Index ny = static_cast<Index>(std::floor(size.y() + 1e-9)) + 1;
  Eigen::MatrixXd h = Eigen::MatrixXd::Constant(nx, ny, scene.floor);
  const Eigen::Vector2d o = area.min();
  auto paint = [&](const auto& primitive) {
    const Eigen::AlignedBox2d f = detail::footprint(primitive);
    const Index i0 = std::max<Index>(0, static_cast<Index>(std::floor((f.min().x() - o.x()) / resolution)));
    const Index i1 = std::min<Index>(nx - 1, static_cast<Index>(std::ceil((f.max().x() - o.x()) / resolution)));
    const Index j0 = std::max<Index>(0, static_cast<Index>(std::floor((f.min().y() - o.y()) / resolution)));
    const Index j1 = std::min<Index>(ny - 1, static_cast<Index>(std::ceil((f.max().y() - o.y()) / resolution)));
    for (Index j = j0; j <= j1; ++j)
      for (Index i = i0; i <= i1; ++i)
        h(i, j) = std::max(h(i, j),
                           detail::top_of(primitive, o.x() + resolution * double(i), o.y() + resolution * double(j)));
  };
  for (const auto& b : scene.boxes) paint(b);
  for (const auto& c : scene.cylinders) paint(c);
  for (const auto& s : scene.spheres) paint(s);
  for (const auto& w : scene.waves) paint(w);
  return HeightMap(o, resolution, std::move(h));
}

// ---------------------------------------------------------------------------------------
// Generators. Each lays its shapes out inside `region` (x along the course, y across it)
// on a board whose top is at `top`, drawing what is random from `rng`: the same seed gives
// the same scene. Which parameters make which terrain class is the caller's choice (the
// ten classes of the seed's Table 5.3 are registered in examples/).

/// A flat board filling the region.
inline void add_board(TerrainScene& scene, const Eigen::AlignedBox2d& region, double top = 0.0) {
  constexpr std::string_view where = "motif::add_board";
  detail::check_region(where, region);
  if (!(top > scene.floor)) detail::fail_argument(where, "top", "must lie above the scene's floor");
  scene.boxes.push_back(detail::board_box(scene, region, top));
}

/// Two boards with a gap of `width` across the whole region, its near edge at x = `start`.
inline void add_gap(TerrainScene& scene, const Eigen::AlignedBox2d& region, double start, double width,
                    double top = 0.0) {
  constexpr std::string_view where = "motif::add_gap";
  detail::check_region(where, region);
  detail::require_positive(where, "width", width);
  if (!(start > region.min().x() && start + width < region.max().x()))
    detail::fail_argument(where, "start", "the gap must lie inside the region along x");
  const Eigen::Vector2d lo = region.min(), hi = region.max();
  add_board(scene, {lo, Eigen::Vector2d(start, hi.y())}, top);
  add_board(scene, {Eigen::Vector2d(start + width, lo.y()), hi}, top);
}

/// A board with a barrier across it: a box `thickness` deep along x, `height` above the board.
inline void add_barrier(TerrainScene& scene, const Eigen::AlignedBox2d& region, double centre_x, double thickness,
                        double height, double top = 0.0) {
  constexpr std::string_view where = "motif::add_barrier";
  detail::check_region(where, region);
  detail::require_positive(where, "thickness", thickness);
  detail::require_positive(where, "height", height);
  if (!(centre_x - 0.5 * thickness > region.min().x() && centre_x + 0.5 * thickness < region.max().x()))
    detail::fail_argument(where, "centre_x", "the barrier must lie inside the region along x");
  add_board(scene, region, top);
  TerrainBox b;
  b.centre << centre_x, region.center().y(), top + 0.5 * height;
  b.half_extents << 0.5 * thickness, 0.5 * region.sizes().y(), 0.5 * height;
  scene.boxes.push_back(b);
}

struct RockFieldParameters {
  int count = 40;                                      ///< rocks in the region
  double min_half_size = 0.015, max_half_size = 0.04;  ///< half width of each rock's top (x and y drawn apart)
  double min_height = 0.01, max_height = 0.05;         ///< rock top above the base
  double max_tilt = 0.25;                              ///< rad, about a random horizontal axis
  double slope = 0.0;  ///< rad: the base rises at this slope to the region's middle and falls back (sloped rocks)
};

/// Oriented boxes scattered uniformly over a board (or over a ridge of slope `p.slope`):
/// random yaw, tilt, size and height.
inline void add_rock_field(TerrainScene& scene, const Eigen::AlignedBox2d& region, const RockFieldParameters& p,
                           Xoshiro256& rng, double top = 0.0) {
  constexpr std::string_view where = "motif::add_rock_field";
  detail::check_region(where, region);
  detail::require_at_least(where, "count", p.count, 0);
  detail::check_interval(where, "half_size", p.min_half_size, p.max_half_size);
  detail::check_interval(where, "height", p.min_height, p.max_height);
  detail::require_positive(where, "min_half_size", p.min_half_size);
  detail::require_positive(where, "min_height", p.min_height);
  detail::require_in_range(where, "max_tilt", p.max_tilt, 0.0, 0.8);
  detail::require_in_range(where, "slope", p.slope, 0.0, 0.6);
  const double xm = region.center().x(), half = 0.5 * region.sizes().x();
  const auto base = [&](double x) { return top + std::tan(p.slope) * (half - std::abs(x - xm)); };
  add_board(scene, region, top);
  if (p.slope > 0.0) {
    // Two tilted slabs meeting at the ridge (a pitch of -slope lifts +x), each reaching into the board.
    for (int side = -1; side <= 1; side += 2) {
      TerrainBox b;
      b.rotation = detail::rotation_rpy(0.0, side * p.slope, 0.0);
      const double length = half / std::cos(p.slope), thickness = 0.05;
      b.half_extents << 0.5 * length, 0.5 * region.sizes().y(), thickness;
      const double xc = xm + side * 0.5 * half;
      const Eigen::Vector3d top_centre(xc, region.center().y(), base(xc));
      b.centre = top_centre - b.rotation.col(2) * thickness;
      scene.boxes.push_back(b);
    }
  }
  for (int k = 0; k < p.count; ++k) {
    const double x = detail::uniform_in(rng, region.min().x(), region.max().x());
    const double y = detail::uniform_in(rng, region.min().y(), region.max().y());
    const double yaw = detail::uniform_in(rng, -std::numbers::pi, std::numbers::pi);
    const double tilt = detail::uniform_in(rng, 0.0, p.max_tilt);
    const double tilt_axis = detail::uniform_in(rng, -std::numbers::pi, std::numbers::pi);
    TerrainBox b;
    b.half_extents << detail::uniform_in(rng, p.min_half_size, p.max_half_size),
        detail::uniform_in(rng, p.min_half_size, p.max_half_size), 0.0;
    const double height = detail::uniform_in(rng, p.min_height, p.max_height);
    b.rotation = Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(tilt_axis), std::sin(tilt_axis), 0.0)) *
                 Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // Deep enough to reach the board under its lowest corner.
    b.half_extents.z() = 0.5 * (height + p.max_height + 2.0 * b.half_extents.head<2>().norm() * std::sin(tilt) + 0.02);
    b.centre = Eigen::Vector3d(x, y, base(x) + height) - b.rotation.col(2) * b.half_extents.z();
    // Clip to the region: a rock may not hang over the next module.
    if (!region.contains(detail::footprint(b))) continue;
    scene.boxes.push_back(b);
  }
}

/// Spheres set into a board so that caps of `protrusion` show (round rocks).
inline void add_round_rocks(TerrainScene& scene, const Eigen::AlignedBox2d& region, int count, double min_radius,
                            double max_radius, double min_protrusion, double max_protrusion, Xoshiro256& rng,
                            double top = 0.0) {
  constexpr std::string_view where = "motif::add_round_rocks";
  detail::check_region(where, region);
  detail::require_at_least(where, "count", count, 0);
  detail::require_positive(where, "min_radius", min_radius);
  detail::check_interval(where, "radius", min_radius, max_radius);
  detail::require_positive(where, "min_protrusion", min_protrusion);
  detail::check_interval(where, "protrusion", min_protrusion, max_protrusion);
  if (max_protrusion > 2.0 * min_radius) detail::fail_argument(where, "max_protrusion", "must be at most 2 min_radius");
  add_board(scene, region, top);
  for (int k = 0; k < count; ++k) {
    TerrainSphere s;
    s.radius = detail::uniform_in(rng, min_radius, max_radius);
    const double protrusion = detail::uniform_in(rng, min_protrusion, max_protrusion);
    s.centre << detail::uniform_in(rng, region.min().x(), region.max().x()),
        detail::uniform_in(rng, region.min().y(), region.max().y()), top + protrusion - s.radius;
    const double cap = std::sqrt(std::max(0.0, s.radius * s.radius - (s.centre.z() - top) * (s.centre.z() - top)));
    const Eigen::AlignedBox2d shown(s.centre.head<2>().array() - cap, s.centre.head<2>().array() + cap);
    if (region.contains(shown)) scene.spheres.push_back(s);
  }
}

/// `count` logs across the whole region (axis near y, yaw jitter up to `max_yaw`), evenly
/// spaced along x with a random shift of up to a quarter spacing (and kept inside the
/// region), each showing `protrusion` above the board.
inline void add_logs(TerrainScene& scene, const Eigen::AlignedBox2d& region, int count, double min_radius,
                     double max_radius, double min_protrusion, double max_protrusion, double max_yaw, Xoshiro256& rng,
                     double top = 0.0) {
  constexpr std::string_view where = "motif::add_logs";
  detail::check_region(where, region);
  detail::require_at_least(where, "count", count, 1);
  detail::require_positive(where, "min_radius", min_radius);
  detail::check_interval(where, "radius", min_radius, max_radius);
  detail::require_positive(where, "min_protrusion", min_protrusion);
  detail::check_interval(where, "protrusion", min_protrusion, max_protrusion);
  if (max_protrusion > 2.0 * min_radius) detail::fail_argument(where, "max_protrusion", "must be at most 2 min_radius");
  detail::require_in_range(where, "max_yaw", max_yaw, 0.0, 0.5);
  add_board(scene, region, top);
  const double spacing = region.sizes().x() / count;
  for (int k = 0; k < count; ++k) {
    TerrainCylinder c;
    c.radius = detail::uniform_in(rng, min_radius, max_radius);
    c.yaw = 0.5 * std::numbers::pi + detail::uniform_in(rng, -max_yaw, max_yaw);
    // Across the whole width, and moved along x as far as it takes to keep it inside the region.
    const double ca = std::abs(std::cos(c.yaw)), sa = std::abs(std::sin(c.yaw));
    c.half_length = (0.5 * region.sizes().y() - ca * c.radius) / sa - 1e-9;
    const double reach = ca * c.half_length + sa * c.radius + 1e-9;  // (a hair more: rounding)
    const double x = region.min().x() + spacing * (k + 0.5) + detail::uniform_in(rng, -0.25, 0.25) * spacing;
    c.centre << std::clamp(x, region.min().x() + reach, std::max(region.min().x() + reach, region.max().x() - reach)),
        region.center().y(), top + detail::uniform_in(rng, min_protrusion, max_protrusion) - c.radius;
    if (region.contains(detail::footprint(c))) scene.cylinders.push_back(c);
  }
}

/// A staircase along x: `count` treads, rising by random rises in [min_rise, max_rise] to
/// the middle tread and falling back by the same amounts (large steps).
inline void add_steps(TerrainScene& scene, const Eigen::AlignedBox2d& region, int count, double min_rise,
                      double max_rise, Xoshiro256& rng, double top = 0.0) {
  constexpr std::string_view where = "motif::add_steps";
  detail::check_region(where, region);
  detail::require_at_least(where, "count", count, 1);
  detail::require_positive(where, "min_rise", min_rise);
  detail::check_interval(where, "rise", min_rise, max_rise);
  // Tread heights up to the middle, then mirrored: h_k = h_(count - 1 - k).
  const int mid = (count - 1) / 2;
  std::vector<double> heights(static_cast<std::size_t>(count), top);
  for (int k = 1; k <= mid; ++k)
    heights[static_cast<std::size_t>(k)] =
        heights[static_cast<std::size_t>(k - 1)] + detail::uniform_in(rng, min_rise, max_rise);
  for (int k = mid + 1; k < count; ++k)
    heights[static_cast<std::size_t>(k)] = heights[static_cast<std::size_t>(count - 1 - k)];
  const double depth = region.sizes().x() / count;
  for (int k = 0; k < count; ++k) {
    const double h = heights[static_cast<std::size_t>(k)];
    const double x0 = region.min().x() + depth * k;
    scene.boxes.push_back(detail::board_box(
        scene, {Eigen::Vector2d(x0, region.min().y()), Eigen::Vector2d(x0 + depth, region.max().y())}, h));
  }
}

/// A grid of blocks of random heights in [top + min_height, top + max_height]; with
/// `jitter` > 0 the cell boundaries move by up to that fraction of a cell (mixed steps).
inline void add_block_grid(TerrainScene& scene, const Eigen::AlignedBox2d& region, int cells_x, int cells_y,
                           double min_height, double max_height, double jitter, Xoshiro256& rng, double top = 0.0) {
  constexpr std::string_view where = "motif::add_block_grid";
  detail::check_region(where, region);
  detail::require_at_least(where, "cells_x", cells_x, 1);
  detail::require_at_least(where, "cells_y", cells_y, 1);
  detail::require_non_negative(where, "min_height", min_height);
  detail::check_interval(where, "height", min_height, max_height);
  detail::require_in_range(where, "jitter", jitter, 0.0, 0.45);
  const auto cuts = [&](double lo, double hi, int n) {
    std::vector<double> c(static_cast<std::size_t>(n + 1));
    const double w = (hi - lo) / n;
    for (int k = 0; k <= n; ++k)
      c[static_cast<std::size_t>(k)] =
          lo + w * k + (k > 0 && k < n ? detail::uniform_in(rng, -jitter, jitter) * w : 0.0);
    return c;
  };
  const std::vector<double> xs = cuts(region.min().x(), region.max().x(), cells_x);
  const std::vector<double> ys = cuts(region.min().y(), region.max().y(), cells_y);
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    for (std::size_t j = 0; j + 1 < ys.size(); ++j)
      scene.boxes.push_back(detail::board_box(scene,
                                              {Eigen::Vector2d(xs[i], ys[j]), Eigen::Vector2d(xs[i + 1], ys[j + 1])},
                                              top + detail::uniform_in(rng, min_height, max_height)));
}

/// A board under smooth waves of `amplitude` (peak to trough) and the given wavelengths,
/// random phases (wavy dunes); a wavelength of 0 makes the waves constant along that axis.
inline void add_dunes(TerrainScene& scene, const Eigen::AlignedBox2d& region, double amplitude, double wavelength_x,
                      double wavelength_y, Xoshiro256& rng, double top = 0.0) {
  constexpr std::string_view where = "motif::add_dunes";
  detail::check_region(where, region);
  detail::require_positive(where, "amplitude", amplitude);
  detail::require_positive(where, "wavelength_x", wavelength_x);
  detail::require_non_negative(where, "wavelength_y", wavelength_y);
  add_board(scene, region, top);
  TerrainWaves w;
  w.region = region;
  w.base = top;
  w.amplitude = amplitude;
  w.wave_number << 2.0 * std::numbers::pi / wavelength_x,
      wavelength_y > 0.0 ? 2.0 * std::numbers::pi / wavelength_y : 0.0;
  w.phase << detail::uniform_in(rng, -std::numbers::pi, std::numbers::pi),
      wavelength_y > 0.0 ? detail::uniform_in(rng, -std::numbers::pi, std::numbers::pi) : 0.0;
  scene.waves.push_back(w);
}

}  // namespace motif
