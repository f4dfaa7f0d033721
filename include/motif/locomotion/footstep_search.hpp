// Footsteps by ARA* (seed sec 5.3.3): where the greedy next-four choice walks into a dead end
// (gaps about as long as the legs), a search over foothold sequences in the fixed gait order.
// A state is the four feet and the leg to move next; its successors come from the leg's
// candidates (foothold_features.hpp's grid, the coarse pose finder, the scorer): the best by
// score (the reward, less the greedy planner's footprint term when
// FootstepParameters::stance_weight is set) in each band of distance ahead (one grid spacing
// wide), the `branching` farthest ahead of those, so that the graph offers long and short
// steps alike (by reward alone it offers the best few, often the shortest). An edge costs
// step_cost + reward_weight * (the expansion's best score - the candidate's) / (best -
// worst), between step_cost and step_cost + reward_weight whatever the scorer's scale. A goal
// has moved the feet's centroid `lookahead` along the heading in at least `steps` steps. The
// heuristic, step_cost times the larger of the steps still needed and the progress still
// needed over the most one step can make (a foot moves at most grid.ahead, the centroid a
// quarter of that), is a consistent lower bound, so each published solution is within its
// inflation of the optimum of this graph (optim/graph_search.hpp).
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/locomotion/footstep_planner.hpp"
#include "motif/optim/graph_search.hpp"

namespace motif {

struct FootstepSearchParameters {
  double lookahead = 0.14;  ///< m of centroid progress along the heading a goal has made
  int branching = 6;        ///< successors per state: the leg's best candidates by reward
  double step_cost = 1.0;
  double reward_weight = 1.0;  ///< on the candidate's reward below the expansion's best, over their spread
  SearchParameters search{5.0, 1.0, 0, 0.5};  ///< ARA*: inflation 5, 4, ..., 1; a 0.5 s budget
  void validate(std::string_view where) const {
    detail::require_positive(where, "params.lookahead", lookahead);
    detail::require_at_least(where, "params.branching", branching, 1);
    detail::require_positive(where, "params.step_cost", step_cost);
    detail::require_non_negative(where, "params.reward_weight", reward_weight);
    search.validate(where);
  }
};

struct FootstepSearchResult {
  /// As ARA*'s: Converged (the last solution is optimal), MaxIterations (the budget ran out
  /// after at least one solution, or before any: then `plan` is empty and Infeasible),
  /// Infeasible (no sequence reaches the lookahead).
  Status status = Status::NotRun;
  FootstepPlan plan;                      ///< the best solution's first `steps` steps
  std::vector<SearchSolution> solutions;  ///< every published one (time, inflation, bound)
  Index states = 0, expansions = 0;
};

namespace detail {

template <QuadrupedModel Robot, FootholdScorer S>
class FootstepGraph {
 public:
  struct Edge {
    Index to;
    double cost;
    PlannedStep step;
  };
  struct Node {
    FootSet feet;
    Leg next;
    int depth;
    bool expanded = false;
    std::vector<Edge> edges;
  };

  FootstepGraph(const Robot& dog, const HeightMap& map, const S& scorer, double heading,
                const FootstepParameters& steps, const FootstepSearchParameters& params, const FootSet& start,
                Leg first)
      : dog_(dog),
        map_(map),
        scorer_(scorer),
        heading_(heading),
        steps_(steps),
        params_(params),
        forward_(std::cos(heading), std::sin(heading)),
        origin_(feet_centroid(start)),
        most_per_step_(std::max(1e-6, steps.grid.ahead / 4.0)),
        mean_stance_(mean_stance_xy(dog)) {
    id_of(start, first, 0);
  }

  template <class F>
  void for_each_successor(Index s, F&& f) const {
    expand(s);
    for (const Edge& e : nodes_[static_cast<std::size_t>(s)].edges) f(e.to, e.cost);
  }
  bool is_goal(Index s) const {
    const Node& n = nodes_[static_cast<std::size_t>(s)];
    return n.depth >= steps_.steps && progress(n) >= params_.lookahead;
  }
  double heuristic(Index s) const {
    const Node& n = nodes_[static_cast<std::size_t>(s)];
    const double by_steps = std::max(0, steps_.steps - n.depth);
    const double by_progress = std::max(0.0, params_.lookahead - progress(n)) / most_per_step_;
    return params_.step_cost * std::max(by_steps, std::ceil(by_progress - 1e-9));
  }
  const Node& node(Index s) const { return nodes_[static_cast<std::size_t>(s)]; }
  Index size() const { return static_cast<Index>(nodes_.size()); }

 private:
  double progress(const Node& n) const { return forward_.dot(feet_centroid(n.feet) - origin_); }

  Index id_of(const FootSet& feet, Leg next, int depth) const {
    std::array<long long, 13> key{};
    for (std::size_t l = 0; l < 4; ++l)
      for (int a = 0; a < 3; ++a) key[3 * l + std::size_t(a)] = std::llround(feet[l](a) * 1e4);  // 0.1 mm
    key[12] = static_cast<long long>(next);
    const auto [it, fresh] = ids_.try_emplace(key, static_cast<Index>(nodes_.size()));
    if (fresh) nodes_.push_back(Node{feet, next, depth, false, {}});
    return it->second;
  }

  void expand(Index s) const {
    if (nodes_[static_cast<std::size_t>(s)].expanded) return;
    const FootSet feet = nodes_[static_cast<std::size_t>(s)].feet;
    const Leg leg = nodes_[static_cast<std::size_t>(s)].next;
    const int depth = nodes_[static_cast<std::size_t>(s)].depth;
    const CandidateSet set = foothold_candidates(dog_, map_, feet, leg, heading_, scorer_.scales(), scorer_.library(),
                                                 steps_.grid, steps_.pose);
    std::vector<PlannedStep> kept;
    for (std::size_t i = 0; i < set.positions.size(); ++i) {
      FootSet after = feet;
      after[static_cast<std::size_t>(leg)] = set.positions[i];
      if (steps_.min_inradius > 0.0) {
        const auto t = support_without(after, next_in_gait(leg));
        if (inradius(t[0], t[1], t[2]) < steps_.min_inradius) continue;
      }
      const FootholdContext c{map_, feet, leg, set.positions[i], set.poses[i], set.features.row(Index(i)), heading_};
      PlannedStep step;
      step.leg = leg;
      step.foothold = set.positions[i];
      step.pose = set.poses[i];
      step.reward = static_cast<double>(scorer_.reward(c));
      // The greedy planner's footprint term, so that stance_weight holds the footprint here too.
      step.score = steps_.stance_weight > 0.0
                       ? step.reward - stance_cost(dog_, steps_, after, leg, forward_, mean_stance_)
                       : step.reward;
      step.candidates = static_cast<int>(set.positions.size());
      kept.push_back(step);
    }
    double best = -std::numeric_limits<double>::infinity(), worst = std::numeric_limits<double>::infinity();
    for (const PlannedStep& k : kept) best = std::max(best, k.score), worst = std::min(worst, k.score);
    // Per band ahead the best by score (the first in grid order on ties: deterministic), if
    // its leg clears the terrain, then the farthest `branching` bands. One clearance check per
    // band, not a fallback through the band: the check is the expansion's dearest part.
    const Eigen::Vector2d from = feet[static_cast<std::size_t>(leg)].head<2>();
    std::map<long, std::vector<PlannedStep>, std::greater<long>> bands;
    for (const PlannedStep& k : kept)
      bands[std::lround(forward_.dot(k.foothold.head<2>() - from) / steps_.grid.spacing)].push_back(k);
    kept.clear();
    for (auto& [band, members] : bands) {
      if (kept.size() >= static_cast<std::size_t>(params_.branching)) break;
      const PlannedStep* top = &members.front();
      for (const PlannedStep& k : members)
        if (k.score > top->score) top = &k;
      if (leg_clear_at(dog_, map_, leg, top->pose, steps_.min_leg_clearance)) kept.push_back(*top);
    }
    std::vector<Edge> edges;
    const double spread = kept.empty() ? 0.0 : best - worst;
    for (const PlannedStep& step : kept) {
      FootSet after = feet;
      after[static_cast<std::size_t>(leg)] = step.foothold;
      const Index to = id_of(after, next_in_gait(leg), depth + 1);
      const double below = spread > 0.0 ? (best - step.score) / spread : 0.0;
      edges.push_back(Edge{to, params_.step_cost + params_.reward_weight * below, step});
    }
    Node& n = nodes_[static_cast<std::size_t>(s)];  // after id_of: nodes_ may have moved
    n.edges = std::move(edges);
    n.expanded = true;
  }

  const Robot& dog_;
  const HeightMap& map_;
  const S& scorer_;
  double heading_;
  FootstepParameters steps_;
  FootstepSearchParameters params_;
  Eigen::Vector2d forward_, origin_;
  double most_per_step_;
  Eigen::Vector2d mean_stance_;
  // The graph grows as the search asks for successors (the concept's calls are const).
  mutable std::vector<Node> nodes_;
  mutable std::map<std::array<long long, 13>, Index> ids_;
};

}  // namespace detail

/// The footsteps from `feet` (`first` moving first) by ARA* over foothold sequences.
template <QuadrupedModel Robot, FootholdScorer S>
FootstepSearchResult search_footsteps(const Robot& dog, const HeightMap& map, const S& scorer, const FootSet& feet,
                                      Leg first, double heading, const FootstepParameters& steps = {},
                                      const FootstepSearchParameters& params = {}) {
  constexpr std::string_view where = "motif::search_footsteps";
  const auto t0 = std::chrono::steady_clock::now();
  steps.validate(where);
  params.validate(where);
  detail::check_feet(where, feet);
  if (!std::isfinite(heading)) detail::fail_argument(where, "heading", "must be finite");
  const detail::FootstepGraph<Robot, S> graph(dog, map, scorer, heading, steps, params, feet, first);
  const SearchResult r = ara_star(graph, 0, params.search);
  FootstepSearchResult out;
  out.solutions = r.solutions;
  out.states = graph.size();
  out.expansions = r.expansions;
  out.status = r.status;
  out.plan.feet_after = feet;
  if (const SearchSolution* best = r.best()) {
    FootSet now = feet;
    for (std::size_t k = 0; k + 1 < best->path.size() && static_cast<int>(k) < steps.steps; ++k) {
      for (const auto& e : graph.node(best->path[k]).edges)
        if (e.to == best->path[k + 1]) {
          out.plan.steps.push_back(e.step);
          break;
        }
      now[static_cast<std::size_t>(out.plan.steps.back().leg)] = out.plan.steps.back().foothold;
    }
    out.plan.feet_after = now;
    out.plan.status = Status::Converged;
  } else {
    out.plan.status = Status::Infeasible;
    if (out.status == Status::MaxIterations) out.status = Status::Infeasible;
  }
  out.plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace motif
