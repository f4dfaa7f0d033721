// The terrain classes of the seed's Table 5.3 (plus Flat) as parameter ranges for the
// library's generators (geometry/terrain.hpp), with separate training and held-out ranges
// and disjoint seed ranges, and the seed's course: 4 modules of 61 x 61 cm along x (flat
// start, two terrain modules, flat goal). Heights stay within a regular LittleDog gait:
// steps up to about 10 cm, gaps up to about 15 cm.
//
// The ranges are this project's choice (the seed gives the class names and speeds, not
// the shapes); held-out ranges are shifted from the training ones (mostly rougher), so a
// held-out terrain is never a training one with another seed. Held-out seeds start at
// `held_out_seed_base`; a training seed must lie below it and a held-out seed at or above
// it, which the functions check.
#pragma once

#include <array>
#include <cstdint>
#include <motif/geometry/terrain.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace terrains {

enum class TerrainClass {
  Flat,
  Gap,
  Barrier,
  Rocks,
  SlopedRocks,
  RoundRocks,
  Logs,
  LargeSteps,
  WavyDunes,
  SmallSteps,
  MixedSteps
};
inline constexpr std::array<TerrainClass, 10> rough_classes = {
    TerrainClass::Gap,        TerrainClass::Barrier,   TerrainClass::Rocks,      TerrainClass::SlopedRocks,
    TerrainClass::RoundRocks, TerrainClass::Logs,      TerrainClass::LargeSteps, TerrainClass::WavyDunes,
    TerrainClass::SmallSteps, TerrainClass::MixedSteps};

inline std::string name(TerrainClass c) {
  switch (c) {
    case TerrainClass::Flat:
      return "flat";
    case TerrainClass::Gap:
      return "gap";
    case TerrainClass::Barrier:
      return "barrier";
    case TerrainClass::Rocks:
      return "rocks";
    case TerrainClass::SlopedRocks:
      return "sloped_rocks";
    case TerrainClass::RoundRocks:
      return "round_rocks";
    case TerrainClass::Logs:
      return "logs";
    case TerrainClass::LargeSteps:
      return "large_steps";
    case TerrainClass::WavyDunes:
      return "wavy_dunes";
    case TerrainClass::SmallSteps:
      return "small_steps";
    case TerrainClass::MixedSteps:
      return "mixed_steps";
  }
  return "?";
}

enum class Split { Training, HeldOut };
inline constexpr std::uint64_t held_out_seed_base = 1000000;
inline constexpr double module_length = 0.61, course_width = 0.61;

inline void check_seed(Split split, std::uint64_t seed) {
  if ((split == Split::Training) != (seed < held_out_seed_base))
    throw std::invalid_argument("terrains: seed " + std::to_string(seed) + " is outside the " +
                                (split == Split::Training ? "training" : "held-out") + " seed range");
}

/// What a module drew: its class, split, seed and the parameters (name, value).
struct ModuleRecord {
  TerrainClass terrain = TerrainClass::Flat;
  Split split = Split::Training;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> parameters;
};

/// The region of module `index` (0 ... 3) of the course.
inline Eigen::AlignedBox2d module_region(int index) {
  return {Eigen::Vector2d(module_length * index, -0.5 * course_width),
          Eigen::Vector2d(module_length * (index + 1), 0.5 * course_width)};
}

/// Adds one module of class `c` over `region`; its random draws come from (seed, salt).
inline ModuleRecord add_module(motif::TerrainScene& scene, TerrainClass c, Split split, std::uint64_t seed,
                               const Eigen::AlignedBox2d& region, std::uint64_t salt = 0) {
  check_seed(split, seed);
  motif::Xoshiro256 rng = motif::rollout_stream(seed, salt, static_cast<std::uint64_t>(c));
  const bool train = split == Split::Training;
  ModuleRecord rec{c, split, seed, {}};
  // A parameter drawn from the split's range, recorded. (Draws are separate statements:
  // the order of a call's arguments is unspecified, and with it the stream's order.)
  auto draw = [&](const char* what, std::pair<double, double> training, std::pair<double, double> held_out) {
    const auto [lo, hi] = train ? training : held_out;
    const double v = lo + (hi - lo) * rng.uniform();
    rec.parameters.emplace_back(what, v);
    return v;
  };
  auto count = [&](const char* what, std::pair<int, int> training, std::pair<int, int> held_out) {
    const auto [lo, hi] = train ? training : held_out;
    const int v = lo + static_cast<int>(rng.uniform() * (hi - lo + 1));
    rec.parameters.emplace_back(what, v);
    return v;
  };
  const double x0 = region.min().x(), length = region.sizes().x();
  switch (c) {
    case TerrainClass::Flat:
      motif::add_board(scene, region);
      break;
    case TerrainClass::Gap: {
      const double width = draw("width", {0.05, 0.11}, {0.08, 0.14});
      const double start = draw("start", {0.25, 0.45}, {0.25, 0.45});
      motif::add_gap(scene, region, x0 + start * length, width);
      break;
    }
    case TerrainClass::Barrier: {
      const double centre = draw("centre", {0.35, 0.65}, {0.35, 0.65});
      const double thickness = draw("thickness", {0.02, 0.05}, {0.03, 0.06});
      const double height = draw("height", {0.03, 0.07}, {0.05, 0.09});
      motif::add_barrier(scene, region, x0 + centre * length, thickness, height);
      break;
    }
    case TerrainClass::Rocks:
    case TerrainClass::SlopedRocks: {
      motif::RockFieldParameters p;
      const bool sloped = c == TerrainClass::SlopedRocks;
      p.count = count("count", {sloped ? 30 : 45, sloped ? 50 : 70}, {sloped ? 40 : 55, sloped ? 60 : 80});
      p.min_half_size = 0.015;
      p.max_half_size = draw("max_half_size", {0.035, 0.05}, {0.03, 0.045});
      p.min_height = 0.005;
      p.max_height = draw("max_height", {0.03, 0.05}, {0.04, 0.06});
      p.max_tilt = draw("max_tilt", {0.15, 0.3}, {0.25, 0.4});
      if (sloped) p.slope = draw("slope", {0.1, 0.2}, {0.15, 0.25});
      motif::add_rock_field(scene, region, p, rng);
      break;
    }
    case TerrainClass::RoundRocks: {
      const int n = count("count", {25, 40}, {35, 50});
      const double r_lo = draw("min_radius", {0.03, 0.04}, {0.035, 0.045});
      const double r_hi = r_lo + draw("radius_spread", {0.01, 0.03}, {0.02, 0.04});
      const double up = draw("max_protrusion", {0.03, 0.05}, {0.04, 0.06});
      motif::add_round_rocks(scene, region, n, r_lo, r_hi, 0.01, std::min(up, 2.0 * r_lo), rng);
      break;
    }
    case TerrainClass::Logs: {
      const int n = count("count", {3, 5}, {4, 6});
      const double r_lo = draw("min_radius", {0.025, 0.035}, {0.03, 0.04});
      const double up = draw("max_protrusion", {0.03, 0.05}, {0.04, 0.06});
      const double yaw = draw("max_yaw", {0.0, 0.3}, {0.2, 0.4});
      motif::add_logs(scene, region, n, r_lo, r_lo + 0.015, 0.02, std::min(up, 2.0 * r_lo), yaw, rng);
      break;
    }
    case TerrainClass::LargeSteps: {
      const int treads = count("treads", {5, 5}, {5, 7});
      const double rise = draw("max_rise", {0.05, 0.07}, {0.06, 0.09});
      motif::add_steps(scene, region, treads, 0.03, rise, rng);
      break;
    }
    case TerrainClass::WavyDunes: {
      const double amplitude = draw("amplitude", {0.03, 0.06}, {0.05, 0.08});
      const double wx = draw("wavelength_x", {0.25, 0.4}, {0.2, 0.3});
      const double wy = draw("wavelength_y", {0.4, 0.8}, {0.3, 0.6});
      motif::add_dunes(scene, region, amplitude, wx, wy, rng);
      break;
    }
    case TerrainClass::SmallSteps: {
      const int cells = count("cells", {8, 10}, {9, 12});
      const double height = draw("max_height", {0.02, 0.035}, {0.03, 0.045});
      motif::add_block_grid(scene, region, cells, cells, 0.0, height, 0.0, rng);
      break;
    }
    case TerrainClass::MixedSteps: {
      const int cells = count("cells", {5, 7}, {6, 8});
      const double height = draw("max_height", {0.04, 0.06}, {0.05, 0.08});
      const double jitter = draw("jitter", {0.2, 0.35}, {0.3, 0.45});
      motif::add_block_grid(scene, region, cells, cells, 0.0, height, jitter, rng);
      break;
    }
  }
  return rec;
}

struct Course {
  motif::TerrainScene scene;
  std::vector<ModuleRecord> modules;  ///< the two terrain modules
  Eigen::AlignedBox2d area{Eigen::Vector2d(0.0, -0.5 * course_width),
                           Eigen::Vector2d(4 * module_length, 0.5 * course_width)};
};

/// The seed's course: flat start, modules `a` and `b`, flat goal.
inline Course make_course(TerrainClass a, TerrainClass b, Split split, std::uint64_t seed) {
  Course course;
  motif::add_board(course.scene, module_region(0));
  course.modules.push_back(add_module(course.scene, a, split, seed, module_region(1), 1));
  course.modules.push_back(add_module(course.scene, b, split, seed, module_region(2), 2));
  motif::add_board(course.scene, module_region(3));
  return course;
}

}  // namespace terrains
