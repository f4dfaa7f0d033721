// The per-trial part of the seed's quadruped planner (sec 5.3.2): terrain-only foothold
// rewards per leg on a grid (the reward map), and the approximate body path over 1 cm
// cells: a cell's reward is, per leg, the sum of the best few foothold rewards near that
// leg's nominal stance position, and Dijkstra from the goal gives the value function and the
// path. The footstep planner is biased towards the path.
//
// Foothold scorers plug in through `TerrainFootholdScorer` (locomotion/foothold_scorer.hpp).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <concepts>
#include <functional>
#include <limits>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/geometry/height_map.hpp"
#include "motif/locomotion/foothold_scorer.hpp"
#include "motif/optim/graph_search.hpp"

namespace motif {

/// Terrain-only foothold rewards per leg on a grid: reward[leg](i, j) at origin +
/// resolution (i, j); -infinity where unscorable.
struct FootholdRewardMap {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double resolution = 0.01, heading = 0.0;
  std::array<Eigen::MatrixXd, 4> reward;

  Index rows() const noexcept { return reward[0].rows(); }
  Index cols() const noexcept { return reward[0].cols(); }
  /// The nearest sample's reward (-infinity off the grid).
  double at(Leg leg, const Eigen::Vector2d& xy) const noexcept {
    const Eigen::Vector2d g = (xy - origin) / resolution;
    const Index i = static_cast<Index>(std::lround(g.x())), j = static_cast<Index>(std::lround(g.y()));
    if (!(i >= 0 && j >= 0 && i < rows() && j < cols())) return -std::numeric_limits<double>::infinity();
    return reward[static_cast<std::size_t>(leg)](i, j);
  }
};

template <TerrainFootholdScorer S>
FootholdRewardMap foothold_reward_map(const S& scorer, const HeightMap& map, const Eigen::AlignedBox2d& area,
                                      double resolution, double heading = 0.0) {
  constexpr std::string_view where = "motif::foothold_reward_map";
  detail::require_positive(where, "resolution", resolution);
  detail::require_finite(where, "heading", Eigen::Matrix<double, 1, 1>(heading));
  if (area.isEmpty() || !area.min().allFinite() || !area.max().allFinite())
    detail::fail_argument(where, "area", "must be a finite, non-empty box");
  FootholdRewardMap out;
  out.origin = area.min();
  out.resolution = resolution;
  out.heading = heading;
  const Index n = static_cast<Index>(std::floor(area.sizes().x() / resolution)) + 1,
              m = static_cast<Index>(std::floor(area.sizes().y() / resolution)) + 1;
  for (Leg l : robots::all_legs) {
    Eigen::MatrixXd& r = out.reward[static_cast<std::size_t>(l)];
    r.resize(n, m);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < m; ++j) {
        const double v = static_cast<double>(
            scorer.terrain_reward(map, l, out.origin + resolution * Eigen::Vector2d(double(i), double(j)), heading));
        r(i, j) = std::isfinite(v) ? v : -std::numeric_limits<double>::infinity();
      }
  }
  return out;
}

struct BodyPathParameters {
  double cell = 0.01;         ///< m: the body path's cells
  int best = 5;               ///< per leg, the best this many foothold rewards near the stance position count
  double radius = 0.03;       ///< m: "near" the nominal stance position
  double step_cost = 1.0;     ///< cost per metre on top of the reward term (keeps the path short)
  double reward_scale = 1.0;  ///< a cell's cost per metre is step_cost + (best cell reward - its reward) * this

  void validate(std::string_view where) const {
    detail::require_positive(where, "params.cell", cell);
    detail::require_at_least(where, "params.best", best, 1);
    detail::require_positive(where, "params.radius", radius);
    detail::require_positive(where, "params.step_cost", step_cost);
    detail::require_non_negative(where, "params.reward_scale", reward_scale);
  }
};

struct BodyPath {
  Status status = Status::NotRun;  ///< Converged, or Infeasible (the goal is not reachable)
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 0.01;
  Eigen::MatrixXd cell_reward;        ///< -infinity: a cell where some leg has too few scorable footholds
  Eigen::MatrixXd cost_to_go;         ///< the value function (infinity: unreachable)
  std::vector<Eigen::Vector2d> path;  ///< cell centres from the start to the goal
  double seconds = 0.0;

  /// The value function at the nearest cell (infinity off the grid).
  double value(const Eigen::Vector2d& xy) const noexcept {
    const Eigen::Vector2d g = (xy - origin) / cell;
    const Index i = static_cast<Index>(std::lround(g.x())), j = static_cast<Index>(std::lround(g.y()));
    if (!(i >= 0 && j >= 0 && i < cost_to_go.rows() && j < cost_to_go.cols()))
      return std::numeric_limits<double>::infinity();
    return cost_to_go(i, j);
  }
};

namespace detail {

// The body cells' graph: 8-connected, an edge costs its length times the mean of its two
// cells' costs per metre; blocked cells have no edges.
struct BodyCellGraph {
  Index nx = 0, ny = 0;
  double cell = 0.01;
  const Eigen::MatrixXd* cost = nullptr;  // per metre, infinity: blocked
  template <class F>
  void for_each_successor(Index s, F&& f) const {
    const Index i = s % nx, j = s / nx;
    const double cs = (*cost)(i, j);
    if (!std::isfinite(cs)) return;
    for (Index dj = -1; dj <= 1; ++dj)
      for (Index di = -1; di <= 1; ++di) {
        if ((!di && !dj) || i + di < 0 || j + dj < 0 || i + di >= nx || j + dj >= ny) continue;
        const double ct = (*cost)(i + di, j + dj);
        if (!std::isfinite(ct)) continue;
        f((j + dj) * nx + i + di, (di && dj ? std::sqrt(2.0) : 1.0) * cell * 0.5 * (cs + ct));
      }
  }
};

}  // namespace detail

/// The body path from `start` to `goal` (body centres) over the reward map's area.
template <QuadrupedModel Robot>
BodyPath plan_body_path(const Robot& dog, const FootholdRewardMap& rewards, const Eigen::Vector2d& start,
                        const Eigen::Vector2d& goal, const BodyPathParameters& params = {}) {
  constexpr std::string_view where = "motif::plan_body_path";
  const auto t0 = std::chrono::steady_clock::now();
  params.validate(where);
  detail::require_finite(where, "start", start);
  detail::require_finite(where, "goal", goal);
  if (rewards.rows() < 1 || rewards.cols() < 1) detail::fail_argument(where, "rewards", "is empty");
  BodyPath out;
  out.origin = rewards.origin;
  out.cell = params.cell;
  const Eigen::Vector2d extent =
      rewards.resolution * Eigen::Vector2d(double(rewards.rows() - 1), double(rewards.cols() - 1));
  const Index nx = static_cast<Index>(std::floor(extent.x() / params.cell)) + 1,
              ny = static_cast<Index>(std::floor(extent.y() / params.cell)) + 1;
  const auto cell_of = [&](const Eigen::Vector2d& p, std::string_view what) {
    const Eigen::Vector2d g = (p - out.origin) / params.cell;
    const Index i = static_cast<Index>(std::lround(g.x())), j = static_cast<Index>(std::lround(g.y()));
    if (i < 0 || j < 0 || i >= nx || j >= ny)
      detail::fail_argument(where, what, "lies off the reward map (" + detail::describe(p.transpose()) + ")");
    return j * nx + i;
  };
  const Index s0 = cell_of(start, "start"), g0 = cell_of(goal, "goal");
  // Cell rewards: per leg the best few rewards within the radius of the nominal foot.
  const double c = std::cos(rewards.heading), s = std::sin(rewards.heading);
  std::array<Eigen::Vector2d, 4> nominal;
  for (Leg l : robots::all_legs) {
    const Eigen::Vector2d b = Eigen::Vector3d(dog.foot_position(l, dog.stance(l))).head<2>();
    nominal[static_cast<std::size_t>(l)] = Eigen::Vector2d(c * b.x() - s * b.y(), s * b.x() + c * b.y());
  }
  // The disc's offsets on the reward grid, once; per cell and leg the disc is centred on the
  // reward sample nearest the nominal foot, read straight from the leg's matrix, and the best
  // few kept by insertion (the hot loop of the preparation: about 29 samples per leg and cell).
  const int reach = static_cast<int>(std::ceil(params.radius / rewards.resolution));
  std::vector<std::pair<Index, Index>> disc;
  for (int di = -reach; di <= reach; ++di)
    for (int dj = -reach; dj <= reach; ++dj)
      if ((di * di + dj * dj) * rewards.resolution * rewards.resolution <= params.radius * params.radius)
        disc.emplace_back(di, dj);
  const auto best = static_cast<std::size_t>(params.best);
  std::vector<double> kept(best);
  out.cell_reward.resize(nx, ny);
  double top = -std::numeric_limits<double>::infinity();
  const Index rx = rewards.rows(), ry = rewards.cols();
  for (Index j = 0; j < ny; ++j)
    for (Index i = 0; i < nx; ++i) {
      const Eigen::Vector2d centre = out.origin + params.cell * Eigen::Vector2d(double(i), double(j));
      double total = 0.0;
      for (Leg l : robots::all_legs) {
        const Eigen::MatrixXd& r = rewards.reward[static_cast<std::size_t>(l)];
        const Eigen::Vector2d g = (centre + nominal[static_cast<std::size_t>(l)] - rewards.origin) / rewards.resolution;
        const Index bi = static_cast<Index>(std::lround(g.x())), bj = static_cast<Index>(std::lround(g.y()));
        std::size_t count = 0;  // kept[0 .. min(count, best)) sorted, largest first
        for (const auto& [di, dj] : disc) {
          const Index a = bi + di, b = bj + dj;
          if (a < 0 || b < 0 || a >= rx || b >= ry) continue;
          const double v = r(a, b);
          if (!std::isfinite(v)) continue;
          std::size_t k = std::min(count, best);
          if (k == best && v <= kept[best - 1]) {
            ++count;
            continue;
          }
          if (k == best) --k;
          for (; k > 0 && kept[k - 1] < v; --k) kept[k] = kept[k - 1];
          kept[k] = v;
          ++count;
        }
        if (count < best) {
          total = -std::numeric_limits<double>::infinity();
          break;
        }
        for (std::size_t k = 0; k < best; ++k) total += kept[k];
      }
      out.cell_reward(i, j) = total;
      top = std::max(top, total);
    }
  Eigen::MatrixXd cost(nx, ny);
  for (Index j = 0; j < ny; ++j)
    for (Index i = 0; i < nx; ++i) {
      const double r = out.cell_reward(i, j);
      cost(i, j) = std::isfinite(r) ? params.step_cost + params.reward_scale * (top - r)
                                    : std::numeric_limits<double>::infinity();
    }
  const detail::BodyCellGraph graph{nx, ny, params.cell, &cost};
  const ShortestPaths sp = dijkstra(graph, nx * ny, {g0});
  out.cost_to_go.resize(nx, ny);
  for (Index k = 0; k < nx * ny; ++k) out.cost_to_go(k % nx, k / nx) = sp.cost[static_cast<std::size_t>(k)];
  if (!std::isfinite(sp.cost[static_cast<std::size_t>(s0)])) {
    out.status = Status::Infeasible;
  } else {
    out.status = Status::Converged;
    // Parents point towards the goal (the search ran from it; the edges are symmetric).
    for (Index v = s0; v >= 0; v = sp.parent[static_cast<std::size_t>(v)])
      out.path.push_back(out.origin + params.cell * Eigen::Vector2d(double(v % nx), double(v / nx)));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace motif
