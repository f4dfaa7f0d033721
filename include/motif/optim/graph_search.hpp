// Shortest paths on graphs given by their successors (the quadruped planner, seed sec 5.3:
// Dijkstra's value function for the body path over terrain cells, ARA* over foothold
// sequences where gaps are as long as the legs):
//  - dijkstra: every state's cost-to-reach from a set of sources, on a graph of `size` states;
//  - astar: one path to a goal set, the heuristic optionally inflated (w-A*);
//  - ara_star: Anytime Repairing A* (Likhachev, Gordon and Thrun, "ARA*: Anytime A* with
//    provable bounds on sub-optimality", NIPS 2003): a first solution fast with a large
//    inflation, then better ones while the inflation falls to 1, reusing the search; each
//    published solution's cost is within its bound of the optimum.
// States are Index ids; a graph that generates states on the fly numbers them itself.
// Ties are broken by state id, so results are deterministic.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <functional>
#include <limits>
#include <queue>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"

namespace motif {

/// A graph by its successors: `for_each_successor(s, f)` calls f(t, cost) per edge s -> t
/// (cost >= 0).
template <class G>
concept SuccessorGraph = requires(const G& g, Index s) {
  g.for_each_successor(s, [](Index, double) {});
};

/// ... with a goal set and a heuristic (a lower bound of the cost to the goal set; the
/// bounds of A* and ARA* need it consistent: h(s) <= c(s, t) + h(t), h = 0 on goals).
template <class G>
concept GoalGraph = SuccessorGraph<G> && requires(const G& g, Index s) {
  { g.is_goal(s) } -> std::convertible_to<bool>;
  { g.heuristic(s) } -> std::convertible_to<double>;
};

struct ShortestPaths {
  std::vector<double> cost;   ///< from the nearest source; infinity where unreachable
  std::vector<Index> parent;  ///< the previous state on a best path; -1 at sources and unreachable states
  /// The path from a source to `s` (empty if unreachable).
  std::vector<Index> path_to(Index s) const {
    std::vector<Index> p;
    if (s < 0 || s >= static_cast<Index>(cost.size()) || !std::isfinite(cost[static_cast<std::size_t>(s)])) return p;
    for (Index v = s; v >= 0; v = parent[static_cast<std::size_t>(v)]) p.push_back(v);
    std::reverse(p.begin(), p.end());
    return p;
  }
};

namespace detail {

struct QueueEntry {
  double key;
  Index state;
  bool operator>(const QueueEntry& o) const noexcept { return key > o.key || (key == o.key && state > o.state); }
};
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<QueueEntry>>;

inline void check_cost(std::string_view where, double c) {
  if (!(c >= 0.0) || std::isnan(c))
    fail_argument(where, "graph", "has an edge of cost " + describe(c) + " (edge costs must be >= 0)");
}

}  // namespace detail

/// Dijkstra from `sources` over states 0 .. size-1.
template <SuccessorGraph G>
ShortestPaths dijkstra(const G& graph, Index size, const std::vector<Index>& sources) {
  constexpr std::string_view where = "motif::dijkstra";
  detail::require_at_least(where, "size", size, 1);
  if (sources.empty()) detail::fail_argument(where, "sources", "is empty");
  ShortestPaths out;
  out.cost.assign(static_cast<std::size_t>(size), std::numeric_limits<double>::infinity());
  out.parent.assign(static_cast<std::size_t>(size), -1);
  std::vector<char> done(static_cast<std::size_t>(size), 0);
  detail::MinQueue open;
  for (Index s : sources) {
    if (s < 0 || s >= size)
      detail::fail_argument(where, "sources", "holds state " + detail::describe(s) + " outside [0, size)");
    out.cost[static_cast<std::size_t>(s)] = 0.0;
    open.push({0.0, s});
  }
  while (!open.empty()) {
    const auto [c, s] = open.top();
    open.pop();
    if (done[static_cast<std::size_t>(s)]) continue;
    done[static_cast<std::size_t>(s)] = 1;
    graph.for_each_successor(s, [&](Index t, double w) {
      if (t < 0 || t >= size)
        detail::fail_argument(where, "graph", "names state " + detail::describe(t) + " outside [0, size)");
      detail::check_cost(where, w);
      const double nc = c + w;
      if (nc < out.cost[static_cast<std::size_t>(t)]) {
        out.cost[static_cast<std::size_t>(t)] = nc;
        out.parent[static_cast<std::size_t>(t)] = s;
        open.push({nc, t});
      }
    });
  }
  return out;
}

struct SearchParameters {
  double inflation = 1.0;       ///< A*: the heuristic's weight (>= 1); ARA*: the first one
  double inflation_step = 0.5;  ///< ARA*: subtracted after each solution (the last one is 1)
  Index max_expansions = 0;     ///< 0: no limit
  double time_budget = 0.0;     ///< s; 0: no limit (a limit makes results depend on the machine)

  void validate(std::string_view where) const {
    if (!(inflation >= 1.0) || !std::isfinite(inflation))
      detail::fail_argument(where, "params.inflation", "must be finite and >= 1, got " + detail::describe(inflation));
    detail::require_positive(where, "params.inflation_step", inflation_step);
    detail::require_at_least(where, "params.max_expansions", max_expansions, 0);
    detail::require_non_negative(where, "params.time_budget", time_budget);
  }
};

struct SearchSolution {
  std::vector<Index> path;  ///< start ... goal
  double cost = 0.0;
  double inflation = 1.0;  ///< the inflation the search ran with
  double bound = 1.0;      ///< cost <= bound * optimum (ARA*'s epsilon')
  Index expansions = 0;    ///< in all, up to this solution
  double seconds = 0.0;    ///< since the search began
};

struct SearchResult {
  /// Converged: the last solution is optimal up to its bound (1 for A* with inflation 1 and
  /// for ARA* run to the end); Infeasible: no goal is reachable; MaxIterations: the
  /// expansion or time budget ran out (solutions published so far stand).
  Status status = Status::NotRun;
  std::vector<SearchSolution> solutions;  ///< ARA*: every published one, costs non-increasing; A*: one
  Index expansions = 0;
  const SearchSolution* best() const noexcept { return solutions.empty() ? nullptr : &solutions.back(); }
};

namespace detail {

// The search state shared by A* and ARA*: g values, parents, and ARA*'s OPEN / CLOSED /
// INCONS sets, stored sparsely (graphs may be implicit and huge).
template <GoalGraph G>
class AnytimeSearch {
 public:
  AnytimeSearch(const G& graph, Index start, const SearchParameters& p, std::string_view where)
      : graph_(graph), params_(p), where_(where), t0_(std::chrono::steady_clock::now()) {
    node(start).g = 0.0;
    start_ = start;
  }

  SearchResult run(bool anytime) {
    SearchResult res;
    double eps = params_.inflation;
    open_insert(start_, eps);
    while (true) {
      const Status s = improve(eps);
      if (s == Status::MaxIterations) {
        res.status = s;
        break;
      }
      if (goal_ < 0) {
        res.status = Status::Infeasible;
        break;
      }
      // eps' = min(eps, g(goal) / min over OPEN and INCONS of g + h).
      double lower = goal_g();
      for (const auto& [id, n] : nodes_)
        if (n.open || n.incons) lower = std::min(lower, n.g + n.h);
      const double bound = lower > 0.0 ? std::min(eps, goal_g() / lower) : 1.0;  // also bounds the path's cost
      // The path by back-pointers: its cost can be below g(goal), where a state on it was
      // improved after it was expanded (ARA*'s INCONS).
      std::vector<Index> p = path(goal_);
      const double cost = path_cost(p);
      if (res.solutions.empty() || cost < res.solutions.back().cost) {
        SearchSolution sol;
        sol.path = std::move(p);
        sol.cost = cost;
        sol.inflation = eps;
        sol.bound = std::max(1.0, bound);
        sol.expansions = expansions_;
        sol.seconds = elapsed();
        res.solutions.push_back(std::move(sol));
      } else {
        res.solutions.back().bound = std::min(res.solutions.back().bound, std::max(1.0, bound));
        res.solutions.back().inflation = eps;
      }
      if (!anytime || bound <= 1.0 || eps <= 1.0) {
        res.status = Status::Converged;
        break;
      }
      eps = std::max(1.0, eps - params_.inflation_step);
      // OPEN <- OPEN u INCONS with the new keys; CLOSED <- {}.
      queue_ = MinQueue();
      for (auto& [id, n] : nodes_) {
        n.closed = false;
        if (n.open || n.incons) {
          n.incons = false;
          n.open = true;
          n.key = n.g + eps * n.h;
          queue_.push({n.key, id});
        }
      }
    }
    res.expansions = expansions_;
    return res;
  }

 private:
  struct Node {
    double g = std::numeric_limits<double>::infinity(), h = 0.0, key = 0.0;
    Index parent = -1;
    bool open = false, closed = false, incons = false, h_known = false;
  };

  Node& node(Index s) {
    Node& n = nodes_[s];
    if (!n.h_known) {
      n.h = static_cast<double>(graph_.heuristic(s));
      if (!(n.h >= 0.0)) fail_argument(where_, "graph", "has a heuristic of " + describe(n.h) + " (must be >= 0)");
      n.h_known = true;
    }
    return n;
  }

  void open_insert(Index s, double eps) {
    Node& n = node(s);
    n.open = true;
    n.key = n.g + eps * n.h;
    queue_.push({n.key, s});
  }

  double goal_g() const { return goal_ < 0 ? std::numeric_limits<double>::infinity() : nodes_.at(goal_).g; }

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

  Status improve(double eps) {
    while (!queue_.empty()) {
      const QueueEntry top = queue_.top();
      Node& n = nodes_.at(top.state);
      if (!n.open || n.key != top.key) {  // stale entry
        queue_.pop();
        continue;
      }
      if (!(top.key < goal_g())) return Status::Converged;  // g(goal) <= min key: the solution stands
      if (params_.max_expansions > 0 && expansions_ >= params_.max_expansions) return Status::MaxIterations;
      if (params_.time_budget > 0.0 && (expansions_ & 63) == 0 && elapsed() > params_.time_budget)
        return Status::MaxIterations;
      queue_.pop();
      n.open = false;
      n.closed = true;
      ++expansions_;
      const Index s = top.state;
      const double gs = n.g;
      if (graph_.is_goal(s) && (goal_ < 0 || gs < goal_g())) goal_ = s;
      graph_.for_each_successor(s, [&](Index t, double w) {
        check_cost(where_, w);
        Node& m = node(t);
        const double ng = gs + w;
        if (ng < m.g) {
          m.g = ng;
          m.parent = s;
          if (graph_.is_goal(t) && (goal_ < 0 || ng < goal_g())) goal_ = t;
          if (!m.closed) {
            m.open = true;
            m.key = m.g + eps * m.h;
            queue_.push({m.key, t});
          } else {
            m.incons = true;
          }
        }
      });
    }
    return Status::Converged;
  }

  std::vector<Index> path(Index s) const {
    std::vector<Index> p;
    for (Index v = s; v >= 0 && p.size() <= nodes_.size(); v = nodes_.at(v).parent) p.push_back(v);
    std::reverse(p.begin(), p.end());
    return p;
  }

  double path_cost(const std::vector<Index>& p) const {
    double c = 0.0;
    for (std::size_t k = 1; k < p.size(); ++k) {
      double edge = std::numeric_limits<double>::infinity();
      graph_.for_each_successor(p[k - 1], [&](Index t, double w) {
        if (t == p[k]) edge = std::min(edge, w);
      });
      c += edge;
    }
    return c;
  }

  const G& graph_;
  SearchParameters params_;
  std::string_view where_;
  std::chrono::steady_clock::time_point t0_;
  std::unordered_map<Index, Node> nodes_;
  MinQueue queue_;
  Index start_ = -1, goal_ = -1, expansions_ = 0;
};

}  // namespace detail

/// A* (w-A* with params.inflation > 1: the cost is then within that factor of the optimum).
template <GoalGraph G>
SearchResult astar(const G& graph, Index start, const SearchParameters& params = {}) {
  constexpr std::string_view where = "motif::astar";
  params.validate(where);
  return detail::AnytimeSearch<G>(graph, start, params, where).run(false);
}

/// ARA*: solutions with inflation params.inflation, then lower by params.inflation_step
/// down to 1, each published when it improves; stops at a proven-optimal solution or when a
/// budget runs out.
template <GoalGraph G>
SearchResult ara_star(const G& graph, Index start, const SearchParameters& params = {}) {
  constexpr std::string_view where = "motif::ara_star";
  params.validate(where);
  return detail::AnytimeSearch<G>(graph, start, params, where).run(true);
}

}  // namespace motif
