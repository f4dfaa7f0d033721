// Graph search (optim/graph_search.hpp): Dijkstra against Boost Graph's on random grids, A*
// against Dijkstra, ARA*'s published costs and bounds, bad input.
#include <gtest/gtest.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <cmath>
#include <motif/core/random.hpp>
#include <motif/optim/graph_search.hpp>

#include "message_of.hpp"

namespace {

using motif::Index;

// An 8-connected grid of random cell costs (some cells blocked); an edge costs its length
// times the mean of its two cells' costs.
struct Grid {
  Index w = 0, h = 0;
  std::vector<double> cell;  // infinity: blocked
  Index goal = 0;
  double min_cost = 1.0;

  Grid(motif::Xoshiro256& rng, Index width, Index height, double blocked) : w(width), h(height) {
    cell.resize(static_cast<std::size_t>(w * h));
    for (auto& c : cell)
      c = rng.uniform() < blocked ? std::numeric_limits<double>::infinity() : 1.0 + 4.0 * rng.uniform();
    cell[0] = 1.0;
    goal = w * h - 1;
    cell[static_cast<std::size_t>(goal)] = 1.0;
  }
  template <class F>
  void for_each_successor(Index s, F&& f) const {
    const Index x = s % w, y = s / w;
    if (!std::isfinite(cell[static_cast<std::size_t>(s)])) return;
    for (Index dy = -1; dy <= 1; ++dy)
      for (Index dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const Index nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const Index t = ny * w + nx;
        const double c = cell[static_cast<std::size_t>(t)];
        if (!std::isfinite(c)) continue;
        f(t, std::hypot(double(dx), double(dy)) * 0.5 * (c + cell[static_cast<std::size_t>(s)]));
      }
  }
  bool is_goal(Index s) const { return s == goal; }
  // Octile distance times the cheapest cell: consistent.
  double heuristic(Index s) const {
    const double dx = std::abs(double(s % w - goal % w)), dy = std::abs(double(s / w - goal / w));
    return min_cost * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  }
};

std::vector<double> boost_dijkstra(const Grid& g, Index source) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  Graph bg(static_cast<std::size_t>(g.w * g.h));
  for (Index s = 0; s < g.w * g.h; ++s)
    g.for_each_successor(s, [&](Index t, double c) {
      boost::add_edge(static_cast<std::size_t>(s), static_cast<std::size_t>(t), c, bg);
    });
  std::vector<double> dist(boost::num_vertices(bg));
  boost::dijkstra_shortest_paths(
      bg, boost::vertex(static_cast<std::size_t>(source), bg),
      boost::distance_map(boost::make_iterator_property_map(dist.begin(), boost::get(boost::vertex_index, bg))));
  return dist;
}

double path_cost(const Grid& g, const std::vector<Index>& path) {
  double c = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    double edge = std::numeric_limits<double>::infinity();
    g.for_each_successor(path[k - 1], [&](Index t, double w) {
      if (t == path[k]) edge = w;
    });
    c += edge;
  }
  return c;
}

TEST(GraphSearch, DijkstraMatchesBoostGraph) {
  motif::Xoshiro256 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Grid g(rng, 10 + trial, 15 + 2 * trial, 0.2);
    const auto ours = motif::dijkstra(g, g.w * g.h, {0});
    const auto theirs = boost_dijkstra(g, 0);
    for (std::size_t s = 0; s < theirs.size(); ++s) {
      if (theirs[s] == std::numeric_limits<double>::max()) {
        EXPECT_FALSE(std::isfinite(ours.cost[s]));
        EXPECT_TRUE(ours.path_to(static_cast<Index>(s)).empty());
      } else {
        ASSERT_NEAR(ours.cost[s], theirs[s], 1e-9 * (1.0 + theirs[s]));
        // The recorded path realises the cost.
        const auto p = ours.path_to(static_cast<Index>(s));
        ASSERT_FALSE(p.empty());
        EXPECT_EQ(p.front(), 0);
        EXPECT_NEAR(path_cost(g, p), ours.cost[s], 1e-9 * (1.0 + theirs[s]));
      }
    }
  }
}

TEST(GraphSearch, AStarFindsDijkstrasCost) {
  motif::Xoshiro256 rng(12);
  int solved = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Grid g(rng, 30, 40, 0.25);
    const auto d = motif::dijkstra(g, g.w * g.h, {0});
    const auto r = motif::astar(g, 0);
    const double best = d.cost[static_cast<std::size_t>(g.goal)];
    if (!std::isfinite(best)) {
      EXPECT_EQ(r.status, motif::Status::Infeasible);
      continue;
    }
    ++solved;
    ASSERT_EQ(r.status, motif::Status::Converged);
    ASSERT_EQ(r.solutions.size(), 1u);
    EXPECT_NEAR(r.best()->cost, best, 1e-9 * best);
    EXPECT_NEAR(path_cost(g, r.best()->path), best, 1e-9 * best);
    EXPECT_LE(r.expansions, g.w * g.h);
    // Weighted A*: within its inflation of the optimum.
    motif::SearchParameters p;
    p.inflation = 3.0;
    const auto w = motif::astar(g, 0, p);
    EXPECT_LE(w.best()->cost, 3.0 * best * (1 + 1e-12));
    EXPECT_LE(w.best()->cost, w.best()->bound * best * (1 + 1e-12));
    EXPECT_GE(w.best()->cost, best * (1 - 1e-12));
  }
  EXPECT_GE(solved, 15);
}

TEST(GraphSearch, AraStarPublishesImprovingBoundedSolutions) {
  motif::Xoshiro256 rng(13);
  int improved = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Grid g(rng, 60, 60, 0.2);
    const double best = motif::dijkstra(g, g.w * g.h, {0}).cost[static_cast<std::size_t>(g.goal)];
    if (!std::isfinite(best)) continue;
    motif::SearchParameters p;
    p.inflation = 5.0;
    p.inflation_step = 1.0;
    const auto r = motif::ara_star(g, 0, p);
    ASSERT_EQ(r.status, motif::Status::Converged);
    ASSERT_FALSE(r.solutions.empty());
    for (std::size_t k = 0; k < r.solutions.size(); ++k) {
      const auto& s = r.solutions[k];
      EXPECT_LE(s.cost, s.bound * best * (1 + 1e-12));
      EXPECT_LE(s.bound, s.inflation + 1e-12);
      EXPECT_NEAR(path_cost(g, s.path), s.cost, 1e-9 * s.cost);
      if (k) {
        EXPECT_LT(s.cost, r.solutions[k - 1].cost);
        EXPECT_GE(s.expansions, r.solutions[k - 1].expansions);
      }
    }
    EXPECT_NEAR(r.best()->cost, best, 1e-9 * best);  // run to the end: optimal
    improved += r.solutions.size() > 1;
    // The same at inflation 1 as A*.
    motif::SearchParameters one;
    const auto a = motif::ara_star(g, 0, one);
    EXPECT_NEAR(a.best()->cost, best, 1e-9 * best);
  }
  EXPECT_GE(improved, 3);  // the anytime part did something
}

TEST(GraphSearch, BudgetsAndUnreachableGoals) {
  motif::Xoshiro256 rng(14);
  Grid g(rng, 40, 40, 0.0);
  motif::SearchParameters p;
  p.max_expansions = 5;
  EXPECT_EQ(motif::astar(g, 0, p).status, motif::Status::MaxIterations);
  // Wall off the goal.
  for (Index y = 0; y < g.h; ++y)
    g.cell[static_cast<std::size_t>(y * g.w + g.w / 2)] = std::numeric_limits<double>::infinity();
  const auto r = motif::ara_star(g, 0, {});
  EXPECT_EQ(r.status, motif::Status::Infeasible);
  EXPECT_TRUE(r.solutions.empty());
}

struct NegativeEdge {
  template <class F>
  void for_each_successor(Index s, F&& f) const {
    if (s == 0) f(1, -1.0);
  }
  bool is_goal(Index s) const { return s == 1; }
  double heuristic(Index) const { return 0.0; }
};

TEST(GraphSearch, BadInputNamesTheArgument) {
  const auto message = [](auto&& f) { return motif::test::message_of(f); };
  const NegativeEdge neg;
  EXPECT_NE(message([&] { motif::dijkstra(neg, 2, {0}); }).find("'graph'"), std::string::npos);
  EXPECT_NE(message([&] { motif::astar(neg, 0); }).find("'graph'"), std::string::npos);
  EXPECT_NE(message([&] { motif::dijkstra(neg, 2, {}); }).find("'sources'"), std::string::npos);
  EXPECT_NE(message([&] { motif::dijkstra(neg, 2, {7}); }).find("'sources'"), std::string::npos);
  EXPECT_NE(message([&] { motif::dijkstra(neg, 1, {0}); }).find("'graph'"), std::string::npos);  // names state 1 of 1
  motif::SearchParameters p;
  p.inflation = 0.5;
  EXPECT_NE(message([&] { motif::ara_star(neg, 0, p); }).find("params.inflation"), std::string::npos);
  p.inflation = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { motif::astar(neg, 0, p); }).find("params.inflation"), std::string::npos);
}

}  // namespace
