// The quadruped planner's parts (chapter 5, sec 5.3): the body trajectory QP (four swing
// phases, about 500 ZMP constraints) beside CGAL's exact QP solver on the same problem;
// Dijkstra over a course's 1 cm cells beside Boost Graph's; ARA* on a grid; the initial swing
// (hull, spline, 10 ms samples).
#include <benchmark/benchmark.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/body_path.hpp>
#include <motif/locomotion/body_trajectory.hpp>
#include <motif/locomotion/swing_trajectory.hpp>
#include <motif/optim/graph_search.hpp>

#ifdef MOTIF_HAVE_CGAL
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#endif
#if __has_include(<boost/graph/dijkstra_shortest_paths.hpp>)
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#define MOTIF_BENCH_BOOST_GRAPH 1
#endif

using motif::Index;

namespace {

// A crawl's next four phases: feet on a 0.2 x 0.15 m rectangle, 6 cm steps, 0.35 s swings.
std::vector<motif::SupportPhase> crawl() {
  std::array<Eigen::Vector2d, 4> feet = {Eigen::Vector2d(0.1, 0.075), Eigen::Vector2d(0.1, -0.075),
                                         Eigen::Vector2d(-0.1, 0.075), Eigen::Vector2d(-0.1, -0.075)};
  const int order[4] = {2, 0, 3, 1};
  std::vector<motif::SupportPhase> out;
  for (int k = 0; k < 4; ++k) {
    motif::SupportPhase ph;
    ph.duration = 0.35;
    int n = 0;
    for (int l = 0; l < 4; ++l)
      if (l != order[k]) ph.support[static_cast<std::size_t>(n++)] = feet[static_cast<std::size_t>(l)];
    out.push_back(ph);
    feet[static_cast<std::size_t>(order[k])].x() += 0.06;
  }
  return out;
}

motif::BodyTrajectoryParameters body_params() {
  motif::BodyTrajectoryParameters p;
  p.margin = 0.015;
  p.samples_per_phase = 42;  // 501 constraints
  p.end_weight = 50.0;
  p.end_target = Eigen::Vector2d(0.09, 0.0);
  return p;
}

motif::PlanarState body_start(const std::vector<motif::SupportPhase>& phases) {
  motif::PlanarState s;
  s.position = (phases[0].support[0] + phases[0].support[1] + phases[0].support[2]) / 3.0;
  return s;
}

void BodyTrajectoryQp(benchmark::State& state) {
  const auto phases = crawl();
  const auto p = body_params();
  const motif::PlanarState start = body_start(phases);
  Index constraints = 0;
  for (auto _ : state) {
    const auto r = motif::plan_body_trajectory(start, phases, p);
    if (r.status != motif::Status::Converged) state.SkipWithError("not converged");
    constraints = r.constraints;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["constraints"] = static_cast<double>(constraints);
}
BENCHMARK(BodyTrajectoryQp)->Unit(benchmark::kMicrosecond);

void BodyTrajectoryQp_WarmStart(benchmark::State& state) {
  const auto phases = crawl();
  const auto p = body_params();
  const motif::PlanarState start = body_start(phases);
  const auto cold = motif::plan_body_trajectory(start, phases, p);
  for (auto _ : state) benchmark::DoNotOptimize(motif::plan_body_trajectory(start, phases, p, cold.active).cost);
}
BENCHMARK(BodyTrajectoryQp_WarmStart)->Unit(benchmark::kMicrosecond);

#ifdef MOTIF_HAVE_CGAL
// The baseline: the same QP (the body trajectory's H, g, C, d, as plan_body_trajectory
// assembles them) by CGAL's exact solver.
void BodyTrajectoryQp_Baseline_Cgal(benchmark::State& state) {
  const auto phases = crawl();
  const motif::detail::BodyQp qp = motif::detail::body_trajectory_qp(body_start(phases), phases, body_params());
  using Program = CGAL::Quadratic_program<double>;
  for (auto _ : state) {
    Program prog(CGAL::SMALLER, false, 0.0, false, 0.0);
    const Index n = qp.H.rows();
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j) prog.set_d(int(i), int(j), qp.H(i, j));
      prog.set_c(int(i), qp.g(i));
    }
    for (Index r = 0; r < qp.C.rows(); ++r) {
      for (Index j = 0; j < n; ++j)
        if (qp.C(r, j) != 0.0) prog.set_a(int(j), int(r), qp.C(r, j));
      prog.set_b(int(r), qp.d(r));
    }
    const auto s = CGAL::solve_quadratic_program(prog, CGAL::Gmpzf());
    if (!s.is_optimal()) state.SkipWithError("CGAL: not optimal");
    benchmark::DoNotOptimize(s.objective_value());
  }
}
BENCHMARK(BodyTrajectoryQp_Baseline_Cgal)->Unit(benchmark::kMillisecond)->Iterations(3);
#endif

// The body path's graph: a 0.61 x 2.44 m course in 1 cm cells, 8-connected, random cell costs.
struct CourseGrid {
  Index w = 61, h = 244;
  std::vector<double> cell;
  CourseGrid() {
    motif::Xoshiro256 rng(8);
    cell.resize(static_cast<std::size_t>(w * h));
    for (auto& c : cell) c = 1.0 + 3.0 * rng.uniform();
  }
  template <class F>
  void for_each_successor(Index s, F&& f) const {
    const Index x = s % w, y = s / w;
    for (Index dy = -1; dy <= 1; ++dy)
      for (Index dx = -1; dx <= 1; ++dx) {
        if ((!dx && !dy) || x + dx < 0 || y + dy < 0 || x + dx >= w || y + dy >= h) continue;
        const Index t = (y + dy) * w + x + dx;
        f(t, (dx && dy ? 1.4142135623730951 : 1.0) * 0.5 * (cell[std::size_t(s)] + cell[std::size_t(t)]));
      }
  }
  bool is_goal(Index s) const { return s == w * h - 1; }
  double heuristic(Index s) const {
    const double dx = double(w - 1 - s % w), dy = double(h - 1 - s / w);
    return std::max(dx, dy) + 0.41421356 * std::min(dx, dy);
  }
};

void CourseDijkstra(benchmark::State& state) {
  const CourseGrid g;
  for (auto _ : state) benchmark::DoNotOptimize(motif::dijkstra(g, g.w * g.h, {g.w * g.h - 1}).cost.back());
  state.counters["cells"] = static_cast<double>(g.w * g.h);
}
BENCHMARK(CourseDijkstra)->Unit(benchmark::kMillisecond);

#ifdef MOTIF_BENCH_BOOST_GRAPH
void CourseDijkstra_Baseline_BoostGraph(benchmark::State& state) {
  // The graph built once, outside the timing: only the search is compared.
  const CourseGrid g;
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  Graph bg(static_cast<std::size_t>(g.w * g.h));
  for (Index s = 0; s < g.w * g.h; ++s)
    g.for_each_successor(s, [&](Index t, double c) { boost::add_edge(std::size_t(s), std::size_t(t), c, bg); });
  std::vector<double> dist(boost::num_vertices(bg));
  std::vector<std::size_t> pred(boost::num_vertices(bg));
  for (auto _ : state) {
    boost::dijkstra_shortest_paths(
        bg, boost::vertex(std::size_t(g.w * g.h - 1), bg),
        boost::distance_map(boost::make_iterator_property_map(dist.begin(), boost::get(boost::vertex_index, bg)))
            .predecessor_map(boost::make_iterator_property_map(pred.begin(), boost::get(boost::vertex_index, bg))));
    benchmark::DoNotOptimize(dist.back());
  }
}
BENCHMARK(CourseDijkstra_Baseline_BoostGraph)->Unit(benchmark::kMillisecond);
#endif

void CourseAraStar(benchmark::State& state) {
  const CourseGrid g;
  motif::SearchParameters p;
  p.inflation = 5.0;
  p.inflation_step = 1.0;
  for (auto _ : state) benchmark::DoNotOptimize(motif::ara_star(g, 0, p).solutions.size());
}
BENCHMARK(CourseAraStar)->Unit(benchmark::kMillisecond);

void InitialSwing(benchmark::State& state) {
  static const motif::HeightMap map = [] {
    motif::TerrainScene s;
    motif::Xoshiro256 rng(3);
    const Eigen::AlignedBox2d region(Eigen::Vector2d(0.0, -0.305), Eigen::Vector2d(0.61, 0.305));
    motif::add_rock_field(s, region, {}, rng);
    return motif::rasterise(s, region, 0.001);
  }();
  const Eigen::Vector2d a(0.2, 0.05), b(0.28, 0.06);
  const Eigen::Vector3d start(a.x(), a.y(), map.height(a) + 0.0103), goal(b.x(), b.y(), map.height(b) + 0.0103);
  for (auto _ : state) {
    const auto path = motif::initial_swing(map, start, goal, 0.4);
    benchmark::DoNotOptimize(path.sample(0.01).back());
  }
}
BENCHMARK(InitialSwing)->Unit(benchmark::kMicrosecond);

// The body path's per-trial work on a rough course (0.61 x 2.44 m: flat, rocks, rocks, flat)
// with the hand-tuned scorer: the reward map at 1 cm (four legs, 27 terrain features each)
// and the path itself (cell rewards, Dijkstra from the goal).
const motif::HeightMap& course() {
  static const motif::HeightMap map = [] {
    motif::TerrainScene s;
    motif::Xoshiro256 rng(4);
    for (int m = 0; m < 4; ++m) {
      const Eigen::AlignedBox2d region(Eigen::Vector2d(0.61 * m, -0.305), Eigen::Vector2d(0.61 * (m + 1), 0.305));
      if (m == 0 || m == 3)
        motif::add_board(s, region);
      else
        motif::add_rock_field(s, region, {}, rng);
    }
    return motif::rasterise(s, Eigen::AlignedBox2d(Eigen::Vector2d(0.0, -0.305), Eigen::Vector2d(2.44, 0.305)), 0.001);
  }();
  return map;
}
const Eigen::AlignedBox2d course_area(Eigen::Vector2d(0.0, -0.305), Eigen::Vector2d(2.44, 0.305));

void CourseRewardMap(benchmark::State& state) {
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  for (auto _ : state)
    benchmark::DoNotOptimize(motif::foothold_reward_map(scorer, course(), course_area, 0.01).reward[0](100, 30));
}
BENCHMARK(CourseRewardMap)->Unit(benchmark::kMillisecond)->Iterations(3);

void CourseBodyPath(benchmark::State& state) {
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const auto rewards = motif::foothold_reward_map(scorer, course(), course_area, 0.01);
  const motif::LittleDog dog = motif::robots::littledog();
  for (auto _ : state) {
    const auto p = motif::plan_body_path(dog, rewards, {0.25, 0.0}, {2.2, 0.0});
    if (p.status != motif::Status::Converged) state.SkipWithError("no path");
    benchmark::DoNotOptimize(p.path.size());
  }
}
BENCHMARK(CourseBodyPath)->Unit(benchmark::kMillisecond);

}  // namespace
