// Reproduces the seed's 2-D experiments (sec 3.3): Fig 3.3 (STOMP and CHOMP on the eight
// cost maps), Figs 3.4-3.5 (noise adaptation on MAZE) and Fig 3.6 (number of rollouts).
//
//   motif_stomp_2d [--out DIR] [--runs R] [--threads T] [--smoothness velocity|acceleration]
//                  [--variant original|plain] [--weights timestep|trajectory]
//
// The seed's text puts the control cost on squared velocities (the default); an acceleration
// R, which the original code used later, is --smoothness acceleration. --variant original (the
// default) runs STOMP as the authors' code of the seed's 2-D experiments did (usc-clmc stomp,
// June 2012): rollouts evaluated at theta + M eps, the noiseless mean among the rollouts,
// sigma_min 0.01. --variant plain evaluates theta + eps, without the mean (docs/stomp.md).
// --weights trajectory gives each rollout one weight from its total cost wherever the runs
// scale globally (ProbabilityScaling::Trajectory, the authors' "total cumulation"): not the
// seed's STOMP, an ablation.
//
// Writes DIR/stomp_2d.json (the summary the issue asks for) and DIR/stomp_2d_curves.json
// (full curves, trajectories and map rasters for examples/plot_stomp_2d.py).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <motif/motif.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using Traj = motif::Trajectory<2>;

bool g_acceleration = false;  // set once from the command line, before any run
bool g_original = true;       // --variant original (default) or plain
bool g_trajectory = false;    // --weights trajectory: ProbabilityScaling::Trajectory

motif::Problem<2> seed_problem() {
  motif::Problem<2> p;
  p.start = Eigen::Vector2d(0.01, 0.01);
  p.goal = Eigen::Vector2d(0.99, 0.99);
  p.waypoints = 100;
  p.duration = 1.0;
  p.smoothness = g_acceleration ? motif::Smoothness{0.0, 1.0, 0.0}   // the original code
                                : motif::Smoothness{1.0, 0.0, 0.0};  // squared velocities (sec 3.3.1)
  p.control_weight = 1e-4;                                           // "0.0001 theta' R theta" (eq 3.28)
  return p;
}

motif::StompParameters seed_stomp(double sigma0, bool adapt, int rollouts, bool original = g_original) {
  motif::StompParameters sp;
  sp.rollouts = rollouts;
  sp.sigma0 = sigma0;
  sp.max_iterations = 500;
  sp.noise_update = adapt ? motif::NoiseUpdate::Adaptive : motif::NoiseUpdate::GeometricDecay;
  sp.decay = 1.0;  // without adaptation the seed keeps sigma fixed (Fig 3.4a)
  if (g_trajectory) sp.scaling = motif::ProbabilityScaling::Trajectory;
  if (original) {  // stomp/src/policy_improvement.cpp of the seed's 2-D experiments
    sp.evaluate_projected = true;
    sp.include_mean = true;
    sp.min_sigma = 0.01;
  }
  return sp;
}

// How deep the path x enters an ellipse: over 20 points per segment, the largest distance
// from a point inside to the rim along the ray from the ellipse's centre (an upper bound of
// its distance to the rim). 0 when collision-free. On the smooth maps the cost 1 - d2 has
// zero slope at the rim, so an optimum sits a hair inside (docs/stomp.md): this says by how
// much.
double penetration(const motif::CostMap2D& map, const Traj& x) {
  double worst = 0.0;
  for (Eigen::Index t = 1; t < x.cols(); ++t)
    for (int s = 0; s <= 20; ++s) {
      const double a = s / 20.0;
      const Eigen::Vector2d p = (1.0 - a) * x.col(t - 1) + a * x.col(t);
      for (const auto& e : map.ellipses()) {
        const double d2 = e.normalised_distance_sq(p);
        if (d2 < 1.0) worst = std::max(worst, (p - e.center).norm() * (1.0 / std::sqrt(std::max(d2, 1e-300)) - 1.0));
      }
    }
  return worst;
}

// Map-cost part of a trajectory: the line integral of the map along it.
double obstacle_cost(const motif::PathCost2D& cost, const Traj& x) {
  Eigen::VectorXd c(x.cols());
  cost.evaluate(x, 0.0, c);
  return c.sum();
}

std::string json_array(const std::vector<double>& v) {
  std::ostringstream os;
  os << std::setprecision(9) << '[';
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? "," : "") << v[i];
  os << ']';
  return os.str();
}

std::string json_traj(const Traj& x) {
  std::vector<double> xs, ys;
  for (Eigen::Index t = 0; t < x.cols(); ++t) {
    xs.push_back(x(0, t));
    ys.push_back(x(1, t));
  }
  return "[" + json_array(xs) + "," + json_array(ys) + "]";
}

// Free cells of a grid at 1/200 resolution, 4-connected from start to goal: whether a
// collision-free path exists at all (a blocked map says nothing about STOMP).
bool solvable(const motif::CostMap2D& map) {
  constexpr int n = 200;
  auto free_cell = [&](int i, int j) {
    const Eigen::Vector2d p((i + 0.5) / n, (j + 0.5) / n);
    for (const auto& e : map.ellipses())
      if (e.normalised_distance_sq(p) < 1.05) return false;  // a small margin around each
    return true;
  };
  std::vector<char> seen(n * n, 0);
  std::vector<int> queue{0};
  seen[0] = free_cell(0, 0);
  if (!seen[0]) return false;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int i = queue[q] % n, j = queue[q] / n;
    if (i == n - 1 && j == n - 1) return true;
    const int di[] = {1, -1, 0, 0}, dj[] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int a = i + di[d], b = j + dj[d];
      if (a < 0 || b < 0 || a >= n || b >= n || seen[b * n + a] || !free_cell(a, b)) continue;
      seen[b * n + a] = 1;
      queue.push_back(b * n + a);
    }
  }
  return false;
}

// `count` random smooth maps from seeds 1000, 1001, ...: 1-3 ellipses (centres in
// [0.15, 0.85]^2, semi-axes 0.05-0.3), kept when the straight line from start to goal enters
// one and a collision-free path exists.
std::vector<motif::CostMap2D> held_out_maps(int count) {
  std::vector<motif::CostMap2D> maps;
  for (std::uint64_t seed = 1000; static_cast<int>(maps.size()) < count; ++seed) {
    motif::Xoshiro256 gen(seed);
    auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * gen.uniform(); };
    std::vector<motif::Ellipse> es(1 + static_cast<std::size_t>(gen.uniform() * 3.0) % 3);
    for (auto& e : es) {
      e.center = Eigen::Vector2d(uniform(0.15, 0.85), uniform(0.15, 0.85));
      e.radii = Eigen::Vector2d(uniform(0.05, 0.3), uniform(0.05, 0.3));
    }
    motif::CostMap2D map(es, false);
    const Traj line = seed_problem().minimum_control();
    if (!motif::PathCost2D(map).collision_free(line) && solvable(map)) maps.push_back(std::move(map));
  }
  return maps;
}

struct Curves {
  std::vector<double> mean, sd;  // over runs, per iteration 0..500
  std::vector<double> sigma_mean;
  int collision_free = 0, runs = 0;
  int within_1mm = 0;  // runs whose path enters no ellipse deeper than 1 mm
};

// R runs of STOMP on `map` with seeds 0..R-1, in parallel over runs.
Curves run_many(motif::ThreadPool& pool, const motif::CostMap2D& map, const motif::StompParameters& sp, int runs) {
  const auto problem = seed_problem();
  const motif::PathCost2D cost(map);
  std::vector<std::vector<double>> costs(static_cast<std::size_t>(runs)), sigmas(costs.size());
  std::vector<int> free(costs.size(), 0), shallow(costs.size(), 0);
  pool.parallel_for(costs.size(), [&](std::size_t r, std::size_t) {
    motif::Stomp<2, motif::PathCost2D> stomp(problem, cost, sp);
    const auto result = stomp.solve(problem.minimum_control(), r);
    costs[r] = result.cost_history;
    for (const auto& s : result.sigma_history) sigmas[r].push_back(s.mean());
    sigmas[r].push_back(stomp.sigma().mean());
    free[r] = cost.collision_free(result.trajectory);
    shallow[r] = penetration(map, result.trajectory) <= 1e-3;
  });
  Curves c;
  c.runs = runs;
  const std::size_t len = costs[0].size();
  c.mean.assign(len, 0.0);
  c.sd.assign(len, 0.0);
  c.sigma_mean.assign(len, 0.0);
  for (std::size_t r = 0; r < costs.size(); ++r) {
    c.collision_free += free[r];
    c.within_1mm += shallow[r];
    for (std::size_t i = 0; i < len; ++i) {
      c.mean[i] += costs[r][i] / runs;
      c.sigma_mean[i] += sigmas[r][i] / runs;
    }
  }
  for (std::size_t r = 0; r < costs.size(); ++r)
    for (std::size_t i = 0; i < len; ++i) c.sd[i] += std::pow(costs[r][i] - c.mean[i], 2) / runs;
  for (auto& v : c.sd) v = std::sqrt(v);
  return c;
}

std::string at_iterations(const Curves& c) {
  std::ostringstream os;
  os << std::setprecision(6) << "{";
  const int its[] = {10, 50, 100, 500};
  for (int k = 0; k < 4; ++k)
    os << (k ? ", " : "") << "\"" << its[k] << "\": {\"mean\": " << c.mean[static_cast<std::size_t>(its[k])]
       << ", \"sd\": " << c.sd[static_cast<std::size_t>(its[k])] << "}";
  os << "}";
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::cout << std::unitbuf;  // progress lines appear as they are computed, even through tee
  std::filesystem::path out = "out";
  int runs = 100;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--runs" && i + 1 < argc)
      runs = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (a == "--variant" && i + 1 < argc &&
             (std::string(argv[i + 1]) == "original" || std::string(argv[i + 1]) == "plain"))
      g_original = std::string(argv[++i]) == "original";
    else if (a == "--smoothness" && i + 1 < argc &&
             (std::string(argv[i + 1]) == "velocity" || std::string(argv[i + 1]) == "acceleration"))
      g_acceleration = std::string(argv[++i]) == "acceleration";
    else if (a == "--weights" && i + 1 < argc &&
             (std::string(argv[i + 1]) == "timestep" || std::string(argv[i + 1]) == "trajectory"))
      g_trajectory = std::string(argv[++i]) == "trajectory";
    else {
      std::cerr << "usage: motif_stomp_2d [--out DIR] [--runs R] [--threads T] "
                   "[--smoothness velocity|acceleration] [--variant original|plain] "
                   "[--weights timestep|trajectory]\n";
      return 2;
    }
  }
  if (runs < 1 || threads < 1) {
    std::cerr << "motif_stomp_2d: --runs and --threads must be at least 1\n";
    return 2;
  }
  std::filesystem::create_directories(out);
  motif::ThreadPool pool(static_cast<std::size_t>(threads));
  const auto t0 = std::chrono::steady_clock::now();
  const auto problem = seed_problem();

  std::ostringstream summary, curves;
  summary << std::setprecision(6) << "{\n  \"runs\": " << runs << ",\n  \"smoothness\": \""
          << (g_acceleration ? "acceleration" : "velocity") << "\",\n  \"variant\": \""
          << (g_original ? "original" : "plain") << "\",\n  \"weights\": \""
          << (g_trajectory ? "trajectory" : "timestep") << "\",\n  \"fig3_3\": [\n";
  curves << std::setprecision(6) << "{\n  \"maps\": {\n";

  // Fig 3.3: one run (seed 0) of each method on each map, as drawn in the seed; plus STOMP's
  // collision-free rate over `runs` seeds.
  std::cout << "Fig 3.3: 500 iterations, STOMP K=50 sigma0=1 adaptive; CHOMP step 0.1\n";
  std::cout << std::left << std::setw(15) << "map" << std::setw(8) << "method" << std::setw(12) << "final cost"
            << std::setw(14) << "obstacle cost" << std::setw(15) << "collision-free"
            << "STOMP free over runs\n";
  bool first_record = true;
  std::ostringstream ablation, ablation_table;
  for (std::size_t m = 0; m < motif::CostMap2D::map_names.size(); ++m) {
    const std::string name(motif::CostMap2D::map_names[m]);
    const motif::PathCost2D cost(motif::CostMap2D::named(name));
    motif::Stomp<2, motif::PathCost2D> stomp(problem, cost, seed_stomp(1.0, true, 50));
    const auto rs = stomp.solve(problem.minimum_control(), 0);
    motif::ChompParameters cp;
    cp.step_size = 0.1;
    cp.max_iterations = 500;
    motif::Chomp<2, motif::PathCost2D> chomp(problem, cost, cp);
    const auto rc = chomp.solve(problem.minimum_control());
    const Curves many = run_many(pool, motif::CostMap2D::named(name), seed_stomp(1.0, true, 50), runs);
    // Ablation: how the probability scaling of eq 3.23, and rollout reuse (not used in the
    // seed's 2-D runs), change the outcome.
    const int ablation_runs = std::min(runs, 20);
    for (int v = 0; v < 5; ++v) {
      auto sp = seed_stomp(1.0, true, 50, v >= 3);  // v >= 3: as the authors' code
      if (v == 0) sp.scaling = motif::ProbabilityScaling::PerTimestep;
      sp.reused_rollouts = v == 2 || v == 4 ? 10 : 0;
      const Curves c = run_many(pool, motif::CostMap2D::named(name), sp, ablation_runs);
      const char* label = v == 0   ? "plain per-timestep+spread"
                          : v == 1 ? "plain global"
                          : v == 2 ? "plain global+reuse10"
                          : v == 3 ? "original"
                                   : "original+reuse10";
      ablation << (ablation.tellp() > 0 ? ",\n" : "") << "    {\"map\": \"" << name << "\", \"variant\": \"" << label
               << "\", \"collision_free_runs\": " << c.collision_free << ", \"within_1mm_runs\": " << c.within_1mm
               << ", \"runs\": " << ablation_runs << ", \"cost_500_mean\": " << c.mean.back() << "}";
      ablation_table << "  " << std::setw(15) << name << std::setw(27) << label << " " << c.collision_free << "/"
                     << ablation_runs << " (within 1 mm " << c.within_1mm << ")   mean cost " << c.mean.back() << "\n";
    }

    for (int method = 0; method < 2; ++method) {
      const auto& r = method == 0 ? rs : rc;
      const bool free = cost.collision_free(r.trajectory);
      summary << (first_record ? "" : ",\n") << "    {\"map\": \"" << name << "\", \"method\": \""
              << (method == 0 ? "STOMP" : "CHOMP") << "\", \"final_cost\": " << r.cost
              << ", \"obstacle_cost\": " << obstacle_cost(cost, r.trajectory)
              << ", \"collision_free\": " << (free ? "true" : "false");
      if (method == 0)
        summary << ", \"collision_free_runs\": " << many.collision_free << ", \"within_1mm_runs\": " << many.within_1mm
                << ", \"runs\": " << runs;
      summary << "}";
      first_record = false;
      std::cout << std::setw(15) << name << std::setw(8) << (method == 0 ? "STOMP" : "CHOMP") << std::setw(12) << r.cost
                << std::setw(14) << obstacle_cost(cost, r.trajectory) << std::setw(15) << (free ? "yes" : "no");
      if (method == 0) std::cout << many.collision_free << "/" << runs << " (within 1 mm " << many.within_1mm << ")";
      std::cout << "\n";
    }
    // Raster of the map for the figure.
    const int res = 120;
    std::vector<double> grid;
    for (int iy = 0; iy < res; ++iy)
      for (int ix = 0; ix < res; ++ix)
        grid.push_back(cost.map().value(Eigen::Vector2d((ix + 0.5) / res, (iy + 0.5) / res)));
    curves << (m ? ",\n" : "") << "    \"" << name << "\": {\"resolution\": " << res
           << ", \"grid\": " << json_array(grid) << ", \"initial\": " << json_traj(problem.minimum_control())
           << ", \"STOMP\": " << json_traj(rs.trajectory) << ", \"CHOMP\": " << json_traj(rc.trajectory) << "}";
  }
  summary << "\n  ],\n  \"fig3_3_scaling\": [\n" << ablation.str() << "\n  ],\n";
  curves << "\n  },\n";
  std::cout << "\nVariants (evaluation point, probability scaling of eq 3.23, reuse) on each map: STOMP "
               "collision-free runs\n"
            << ablation_table.str();

  // Held out: random ellipse maps that block the straight line, never used to choose
  // anything. STOMP's rate there must move with MAZE's (issue 15).
  const auto held_out = held_out_maps(32);
  const int held_out_runs = std::min(runs, 5);
  std::ostringstream held;
  std::cout << "\nHeld-out random ellipse maps (" << held_out.size() << " maps, " << held_out_runs
            << " runs each): STOMP collision-free runs\n";
  for (int v = 0; v < 2; ++v) {
    const bool original = v == 1;
    const auto sp = seed_stomp(1.0, true, 50, original);
    int free = 0, shallow = 0, total = 0;
    for (const auto& m : held_out) {
      const Curves c = run_many(pool, m, sp, held_out_runs);
      free += c.collision_free;
      shallow += c.within_1mm;
      total += held_out_runs;
    }
    held << (v ? ",\n" : "") << "    \"" << (original ? "original" : "plain")
         << "\": {\"collision_free_runs\": " << free << ", \"within_1mm_runs\": " << shallow << ", \"runs\": " << total
         << "}";
    std::cout << "  " << std::setw(10) << (original ? "original" : "plain") << free << "/" << total << " (within 1 mm "
              << shallow << ")\n";
  }
  summary << "  \"held_out_maps\": {\"maps\": " << held_out.size() << ", \"seeds\": \"1000 and up\",\n"
          << held.str() << "\n  },\n";

  // Figs 3.4 and 3.5: MAZE, K = 50, sigma0 in {...}, without and with adaptation.
  const double sigmas[] = {0.1, 0.25, 0.5, 1.0, 2.5, 5.0};
  std::cout << "\nFigs 3.4-3.5: MAZE, K=50, mean cost over " << runs << " runs at iterations 10/50/100/500\n";
  std::ostringstream f34, f35, c34;
  bool first = true;
  for (int adapt = 0; adapt < 2; ++adapt)
    for (double s : sigmas) {
      const Curves c = run_many(pool, motif::CostMap2D::named("MAZE"), seed_stomp(s, adapt == 1, 50), runs);
      f34 << (first ? "" : ",\n") << "    {\"map\": \"MAZE\", \"K\": 50, \"sigma0\": " << s
          << ", \"adaptation\": " << (adapt ? "true" : "false") << ", \"cost\": " << at_iterations(c)
          << ", \"collision_free_runs\": " << c.collision_free << "}";
      if (adapt) {
        f35 << (s == sigmas[0] ? "" : ",\n") << "    {\"sigma0\": " << s << ", \"sigma\": {";
        const int its[] = {10, 50, 100, 500};
        for (int k = 0; k < 4; ++k)
          f35 << (k ? ", " : "") << "\"" << its[k] << "\": " << c.sigma_mean[static_cast<std::size_t>(its[k])];
        f35 << "}}";
      }
      c34 << (first ? "" : ",\n") << "    {\"sigma0\": " << s << ", \"adaptation\": " << (adapt ? "true" : "false")
          << ", \"mean\": " << json_array(c.mean) << ", \"sd\": " << json_array(c.sd)
          << ", \"sigma\": " << json_array(c.sigma_mean) << "}";
      first = false;
      std::cout << "  sigma0=" << std::setw(5) << s << (adapt ? " adaptive " : " fixed    ") << std::setprecision(4)
                << c.mean[10] << " / " << c.mean[50] << " / " << c.mean[100] << " / " << c.mean[500]
                << "   collision-free " << c.collision_free << "/" << runs << "\n";
    }
  summary << "  \"fig3_4\": [\n" << f34.str() << "\n  ],\n  \"fig3_5\": [\n" << f35.str() << "\n  ],\n";
  curves << "  \"fig3_4\": [\n" << c34.str() << "\n  ],\n";

  // Fig 3.6: MAZE, sigma0 = 1 adaptive, K in {5, 10, 20, 50, 100}.
  std::cout << "\nFig 3.6: MAZE, sigma0=1 adaptive, mean cost at iterations 10/50/100/500\n";
  std::ostringstream f36, c36;
  const int ks[] = {5, 10, 20, 50, 100};
  for (int i = 0; i < 5; ++i) {
    const Curves c = run_many(pool, motif::CostMap2D::named("MAZE"), seed_stomp(1.0, true, ks[i]), runs);
    f36 << (i ? ",\n" : "") << "    {\"map\": \"MAZE\", \"K\": " << ks[i]
        << ", \"sigma0\": 1, \"adaptation\": true, \"cost\": " << at_iterations(c)
        << ", \"collision_free_runs\": " << c.collision_free << "}";
    c36 << (i ? ",\n" : "") << "    {\"K\": " << ks[i] << ", \"mean\": " << json_array(c.mean)
        << ", \"sd\": " << json_array(c.sd) << "}";
    std::cout << "  K=" << std::setw(4) << ks[i] << c.mean[10] << " / " << c.mean[50] << " / " << c.mean[100] << " / "
              << c.mean[500] << "   collision-free " << c.collision_free << "/" << runs << "\n";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary << "  \"fig3_6\": [\n"
          << f36.str() << "\n  ],\n  \"seconds\": " << seconds << ", \"threads\": " << threads << "\n}\n";
  curves << "  \"fig3_6\": [\n" << c36.str() << "\n  ]\n}\n";
  std::ofstream(out / "stomp_2d.json") << summary.str();
  std::ofstream(out / "stomp_2d_curves.json") << curves.str();
  std::cout << "\nwrote " << (out / "stomp_2d.json").string() << " and stomp_2d_curves.json in " << seconds << " s\n";
}
