// Reproduces the seed's shelf experiment (sec 3.4.2, Table 3.3, Fig 3.10) on the WAM:
// STOMP unconstrained, CHOMP unconstrained and STOMP with the upright-gripper constraint (as
// a cost, and as a cost plus every rollout projected onto the constraint: UprightProjection),
// planning between all ordered pairs of the reachable cabinets, 5 repeats each; every plan
// is checked by FCL (link capsules against the shelf boxes, 0.01 rad joint steps) and, when
// constrained, for the gripper's roll and pitch at the same interpolation. Then Fig 3.10(b):
// summed |tau| with and without the torque term on a slow reach past a pole.
//
//   motif_wam_shelf [--out DIR] [--threads T] [--repeats R] [--chomp-step S] [--scan]
//
// writes DIR/wam_shelf.json (read by examples/plot_wam_shelf.py) and prints Table 3.3.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <motif/core/executor.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "viewer_scene.hpp"
#include "wam_shelf_world.hpp"

namespace {

using motif::Index;
using shelf::Vec7;
using Planner = motif::ArmPlanner<motif::SerialChain<7>, motif::SignedDistanceField>;

struct Options {
  std::filesystem::path out = "out";
  int threads = 1;
  int repeats = 5;
  double chomp_step = 0.1;
  bool scan = false;
};

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      o.out = argv[++i];
    else if (a == "--threads" && i + 1 < argc)
      o.threads = std::stoi(argv[++i]);
    else if (a == "--repeats" && i + 1 < argc)
      o.repeats = std::stoi(argv[++i]);
    else if (a == "--chomp-step" && i + 1 < argc)
      o.chomp_step = std::stod(argv[++i]);
    else if (a == "--scan")
      o.scan = true;
    else {
      std::cerr << "usage: motif_wam_shelf [--out DIR] [--threads T] [--repeats R] [--chomp-step S] [--scan]\n";
      return std::nullopt;
    }
  }
  if (o.threads < 1 || o.repeats < 1 || !(o.chomp_step > 0.0)) {
    std::cerr << "motif_wam_shelf: --threads and --repeats must be at least 1, --chomp-step positive\n";
    return std::nullopt;
  }
  return o;
}

// The counts of the reachable cabinets for a grid of placements (to choose one).
void scan(const motif::robots::BarrettWam& wam) {
  for (double front : {0.35, 0.45, 0.55})
    for (double bottom : {-1.05, -0.9, -0.75, -0.6})
      for (double lateral : {0.0, 0.2}) {
        const shelf::World world = shelf::make_world({front, bottom, lateral});
        const motif::CollisionScene scene = shelf::make_scene(world);
        const motif::SignedDistanceField field = shelf::make_field(world, scene);
        const Planner planner(wam.chain, wam.spheres, field,
                              motif::UprightViolation<motif::SerialChain<7>>(wam.chain, 7, wam.grasp),
                              shelf::planning_parameters());
        std::string which;
        int n = 0;
        const auto goals = shelf::find_goals(wam, planner, scene, world);
        for (std::size_t c = 0; c < goals.size(); ++c)
          if (goals[c]) {
            ++n;
            which += " " + world.cabinets[c].name();
          }
        std::printf("front %.2f bottom %.2f lateral %.2f: %2d reachable:%s\n", front, bottom, lateral, n,
                    which.c_str());
        std::fflush(stdout);
      }
}

struct Scenario {
  std::string name;
  bool chomp = false;
  bool constrained = false;
  bool projected = false;  // rollouts projected onto the constraint (UprightProjection)
};

struct TrialOutcome {
  bool success = false;
  double seconds = 0.0;
  int iterations = 0;
  motif::Trajectory<7> trajectory;
};

struct Stats {
  double mean = 0.0, sd = 0.0, median = 0.0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / static_cast<double>(v.size() - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return s;
}

// The largest |roll| or |pitch| of the grasp frame along the trajectory, interpolated at
// joint steps of at most 0.01 rad (the same points the collision check visits).
double worst_tilt(const motif::robots::BarrettWam& wam, const motif::Trajectory<7>& x) {
  const motif::UprightViolation<motif::SerialChain<7>> upright(wam.chain, 7, wam.grasp);
  auto data = upright.make_workspace();
  double worst = upright(Vec7(x.col(0)), data).cwiseAbs().maxCoeff();
  for (Index t = 1; t < x.cols(); ++t) {
    const Index steps =
        std::max<Index>(1, static_cast<Index>(std::ceil((x.col(t) - x.col(t - 1)).cwiseAbs().maxCoeff() / 0.01)));
    for (Index s = 1; s <= steps; ++s) {
      const double a = static_cast<double>(s) / static_cast<double>(steps);
      worst = std::max(worst, upright(Vec7((1 - a) * x.col(t - 1) + a * x.col(t)), data).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

// Success as the issue defines it: the planner found a plan, it respects the joint limits,
// FCL finds no contact between the link capsules and the shelf at 0.01 rad steps, and (when
// constrained) the gripper's roll and pitch stay within the tolerance at those steps.
bool exact_success(const motif::robots::BarrettWam& wam, const motif::CollisionScene& scene,
                   const motif::ArmPlan<7>& plan, bool constrained, double tolerance) {
  if (!plan.valid) return false;
  const motif::JointLimitCost<7> limits(wam.chain.lower, wam.chain.upper);
  if (!limits.within(plan.trajectory)) return false;
  if (!motif::trajectory_collision_free(wam.chain, wam.capsules, plan.trajectory, scene, 0.01)) return false;
  return !constrained || worst_tilt(wam, plan.trajectory) <= tolerance;
}

void write_array(std::ostream& os, const std::vector<double>& v) {
  os << '[';
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << ']';
}

// World positions of the grasp point along a trajectory, and the joint origins at a few
// columns (for the figure).
void write_path(std::ostream& os, const motif::robots::BarrettWam& wam, const motif::Trajectory<7>& x) {
  motif::ChainData<7> data;
  os << "{\"grasp\": [";
  for (Index t = 0; t < x.cols(); ++t) {
    motif::forward_kinematics(wam.chain, Vec7(x.col(t)), data);
    const Eigen::Vector3d p = motif::link_pose(wam.chain, data, 7, wam.grasp).translation();
    os << (t ? ", " : "") << '[' << p.x() << ", " << p.y() << ", " << p.z() << ']';
  }
  os << "], \"poses\": [";
  const Index picks[3] = {0, x.cols() / 2, x.cols() - 1};
  for (int k = 0; k < 3; ++k) {
    motif::forward_kinematics(wam.chain, Vec7(x.col(picks[k])), data);
    os << (k ? ", " : "") << "[[0, 0, 0]";
    for (std::size_t i = 0; i < 7; ++i)
      os << ", [" << data.origin[i].x() << ", " << data.origin[i].y() << ", " << data.origin[i].z() << ']';
    const Eigen::Vector3d g = motif::link_pose(wam.chain, data, 7, wam.grasp).translation();
    os << ", [" << g.x() << ", " << g.y() << ", " << g.z() << "]]";
  }
  os << "]}";
}

// The shown paths for viewer/, one after the other: the shelf, the WAM's links (its collision
// capsules, and a thin bar from each joint to the next) posed by forward kinematics at every
// column, and each path's grasp point as a line.
viewer::Scene shelf_scene(const motif::robots::BarrettWam& wam, const shelf::World& world,
                          const std::vector<std::pair<std::string, motif::Trajectory<7>>>& shown, double dt) {
  viewer::Scene sc;
  sc.title = "WAM in the shelf: " + std::to_string(shown.size()) + " planned paths";
  sc.follow = "link 7";
  sc.camera_distance = 3.0;
  for (const shelf::Box& b : world.boxes) sc.fixed.push_back(viewer::Shape::box(b.size, b.center, {0.75, 0.6, 0.4, 1}));
  sc.fixed.push_back(viewer::Shape::box(Eigen::Vector3d(3, 3, 0.01), Eigen::Vector3d(0.3, 0, world.placement.bottom),
                                        {0.9, 0.9, 0.9, 1}));
  motif::ChainData<7> data;
  motif::forward_kinematics(wam.chain, Vec7::Zero().eval(), data);
  for (Index i = 0; i <= 7; ++i) {
    viewer::Body b{"link " + std::to_string(i), {}};
    for (const motif::LinkCapsule& c : wam.capsules)
      if (c.link == i) b.shapes.push_back(viewer::Shape::capsule(c.p0, c.p1, c.radius, {0.35, 0.38, 0.45, 1}));
    // The next joint's origin is fixed in this link's frame.
    const Eigen::Vector3d next = i < 7 ? Eigen::Vector3d(motif::link_pose(wam.chain, data, i).inverse() *
                                                         motif::link_pose(wam.chain, data, i + 1).translation())
                                       : Eigen::Vector3d(wam.grasp.translation);
    b.shapes.push_back(viewer::Shape::capsule(Eigen::Vector3d::Zero(), next, 0.02, {0.2, 0.2, 0.25, 1}));
    sc.bodies.push_back(b);
  }
  double t = 0.0;
  const viewer::Rgba colours[3] = {{0.1, 0.4, 0.9, 1}, {0.9, 0.4, 0.1, 1}, {0.2, 0.7, 0.3, 1}};
  for (std::size_t p = 0; p < shown.size(); ++p) {
    viewer::Overlay grasp{shown[p].first, "line", colours[p / 3 % 3], 0.0, {{}}};
    const motif::Trajectory<7>& x = shown[p].second;
    for (Index c = 0; c < x.cols(); ++c) {
      motif::forward_kinematics(wam.chain, Vec7(x.col(c)), data);
      std::vector<viewer::Pose> poses;
      for (Index i = 0; i <= 7; ++i) {
        const Eigen::Isometry3d f = motif::link_pose(wam.chain, data, i);
        poses.push_back({f.translation(), Eigen::Quaterniond(f.linear())});
      }
      grasp.frames[0].push_back(motif::link_pose(wam.chain, data, 7, wam.grasp).translation());
      sc.add_frame(t, std::move(poses));
      t += dt;
    }
    sc.overlays.push_back(std::move(grasp));
    t += 0.5;  // a pause between paths
  }
  return sc;
}

// Summed |tau| over the joints at every column.
std::vector<double> summed_torque(const motif::TorqueCost<motif::SerialChain<7>>& torque, const motif::Trajectory<7>& x,
                                  double dt) {
  std::vector<double> v;
  for (Index t = 0; t < x.cols(); ++t) v.push_back(torque.torques(x, dt, t).cwiseAbs().sum());
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  const auto options = parse(argc, argv);
  if (!options) return 2;
  const auto wam = motif::robots::barrett_wam();
  if (options->scan) {
    scan(wam);
    return 0;
  }
  std::filesystem::create_directories(options->out);
  const auto t_setup = std::chrono::steady_clock::now();
  const shelf::World world = shelf::make_world();
  const motif::CollisionScene scene = shelf::make_scene(world);
  const motif::SignedDistanceField field = shelf::make_field(world, scene);
  const motif::ArmPlanningParameters base = shelf::planning_parameters();
  const motif::UprightViolation<motif::SerialChain<7>> upright(wam.chain, 7, wam.grasp);
  Planner planner(wam.chain, wam.spheres, field, upright, base);
  std::vector<int> reachable;
  std::vector<Vec7> goals(world.cabinets.size());
  std::printf("Shelf: front %.2f m, bottom %.2f m, lateral %.2f m from the shoulder\n", world.placement.front,
              world.placement.bottom, world.placement.lateral);
  const auto found = shelf::find_goals(wam, planner, scene, world);
  for (std::size_t c = 0; c < world.cabinets.size(); ++c) {
    const auto& goal = found[c];
    std::printf("  cabinet %s: %s", world.cabinets[c].name().c_str(), goal ? "reachable" : "unreachable\n");
    if (goal) {
      std::printf(" (capsules %.3f m from the shelf)\n", goal->clearance);
      goals[c] = goal->q;
      reachable.push_back(static_cast<int>(c));
    }
  }
  std::printf("%zu of 15 cabinets reachable; set-up (field, goals) %.2f s\n", reachable.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count());

  motif::ThreadPool pool(static_cast<std::size_t>(options->threads));
  const std::vector<Scenario> scenarios = {{"stomp_unconstrained", false, false},
                                           {"chomp_unconstrained", true, false},
                                           {"stomp_constrained", false, true},
                                           {"stomp_constrained_projected", false, true, true}};
  const motif::UprightProjection<7> projection(wam.chain, 7, wam.grasp);
  motif::ChompParameters chomp;
  chomp.step_size = options->chomp_step;
  chomp.max_iterations = 500;
  const double constraint_weight = 0.5;
  std::ofstream json(options->out / "wam_shelf.json");
  json.precision(6);
  json << "{\n  \"machine_threads\": " << options->threads << ",\n  \"reachable\": [";
  for (std::size_t i = 0; i < reachable.size(); ++i)
    json << (i ? ", " : "") << '"' << world.cabinets[static_cast<std::size_t>(reachable[i])].name() << '"';
  json << "],\n  \"placement\": {\"front\": " << world.placement.front << ", \"bottom\": " << world.placement.bottom
       << ", \"lateral\": " << world.placement.lateral << "},\n  \"boxes\": [";
  for (std::size_t i = 0; i < world.boxes.size(); ++i) {
    const auto& b = world.boxes[i];
    json << (i ? ", " : "") << "{\"size\": [" << b.size.x() << ", " << b.size.y() << ", " << b.size.z()
         << "], \"center\": [" << b.center.x() << ", " << b.center.y() << ", " << b.center.z() << "]}";
  }
  json << "],\n  \"scenarios\": {";
  struct Row {
    std::string name;
    int successes, trials;
    Stats time, iterations;
  };
  std::vector<Row> rows;
  std::vector<std::pair<std::string, motif::Trajectory<7>>> shown;
  for (std::size_t si = 0; si < scenarios.size(); ++si) {
    const Scenario& sc = scenarios[si];
    motif::ArmCostWeights w;
    w.constraint = sc.constrained ? constraint_weight : 0.0;
    planner.set_weights(w);
    planner.set_validity({.clearance = true, .joint_limits = true, .constraint = sc.constrained});
    std::vector<double> times, iterations;
    int successes = 0, trials = 0, planner_valid = 0;
    for (int a : reachable)
      for (int b : reachable) {
        if (a == b) continue;
        for (int r = 0; r < options->repeats; ++r) {
          const std::uint64_t seed = 1 + static_cast<std::uint64_t>(trials);
          const motif::ArmPlan<7> plan =
              sc.chomp ? planner.plan_chomp(goals[static_cast<std::size_t>(a)], goals[static_cast<std::size_t>(b)],
                                            chomp, pool)
              : sc.projected
                  ? planner.plan_stomp_projected(goals[static_cast<std::size_t>(a)], goals[static_cast<std::size_t>(b)],
                                                 shelf::stomp_parameters(true), seed, projection, pool)
                  : planner.plan_stomp(goals[static_cast<std::size_t>(a)], goals[static_cast<std::size_t>(b)],
                                       shelf::stomp_parameters(sc.constrained), seed, pool);
          ++trials;
          planner_valid += plan.valid;
          if (exact_success(wam, scene, plan, sc.constrained, base.constraint_tolerance)) {
            ++successes;
            times.push_back(plan.seconds_to_valid);
            iterations.push_back(plan.iterations_to_valid);
            if (r == 0 && shown.size() < 3 * (si + 1) && (a + b) % 3 == 0)
              shown.emplace_back(sc.name + " " + world.cabinets[static_cast<std::size_t>(a)].name() + "->" +
                                     world.cabinets[static_cast<std::size_t>(b)].name(),
                                 plan.trajectory);
          }
        }
      }
    const Stats t = stats(times), it = stats(iterations);
    rows.push_back({sc.name, successes, trials, t, it});
    std::printf(
        "%-20s %3d/%d successful (planner's own test %d), time %.4f +- %.4f s (median %.4f), iterations %.1f +- %.1f\n",
        sc.name.c_str(), successes, trials, planner_valid, t.mean, t.sd, t.median, it.mean, it.sd);
    std::fflush(stdout);
    json << (si ? "," : "") << "\n    \"" << sc.name << "\": {\"successes\": " << successes
         << ", \"trials\": " << trials << ", \"planner_valid\": " << planner_valid << ", \"time_mean_s\": " << t.mean
         << ", \"time_sd_s\": " << t.sd << ", \"time_median_s\": " << t.median << ", \"iterations_mean\": " << it.mean
         << ", \"iterations_sd\": " << it.sd << ", \"iterations_median\": " << it.median << "}";
  }
  json << "\n  },\n  \"seed_table\": {\"stomp_unconstrained\": {\"successes\": 210, \"time_mean_s\": 0.88, "
          "\"time_sd_s\": 0.40, "
          "\"iterations_mean\": 52.1, \"iterations_sd\": 26.6}, \"chomp_unconstrained\": {\"successes\": 149, "
          "\"time_mean_s\": 0.71, \"time_sd_s\": 0.25, \"iterations_mean\": 167.1, \"iterations_sd\": 113.8}, "
          "\"stomp_constrained\": {\"successes\": 196, \"time_mean_s\": 1.86, \"time_sd_s\": 1.25, "
          "\"iterations_mean\": 110.1, "
          "\"iterations_sd\": 78.0}},\n";

  std::printf("\nTable 3.3 (this run | seed, PR2)\n");
  // The projected variant is ours; its seed column repeats the seed's constrained STOMP.
  std::printf("%-28s %-26s %-26s %-26s %-26s\n", "", "STOMP unconstrained", "CHOMP unconstrained", "STOMP constrained",
              "STOMP constrained, projected");
  const char* seed_success[4] = {"210/210", "149/210", "196/210", "196/210"};
  const char* seed_time[4] = {"0.88 +- 0.40", "0.71 +- 0.25", "1.86 +- 1.25", "1.86 +- 1.25"};
  const char* seed_iter[4] = {"52.1 +- 26.6", "167.1 +- 113.8", "110.1 +- 78.0", "110.1 +- 78.0"};
  std::printf("%-28s", "successful plans");
  for (int i = 0; i < 4; ++i)
    std::printf(" %3d/%-3d | %-14s", rows[static_cast<std::size_t>(i)].successes,
                rows[static_cast<std::size_t>(i)].trials, seed_success[i]);
  std::printf("\n%-28s", "planning time to success (s)");
  for (int i = 0; i < 4; ++i)
    std::printf(" %.3f+-%.3f | %-12s", rows[static_cast<std::size_t>(i)].time.mean,
                rows[static_cast<std::size_t>(i)].time.sd, seed_time[i]);
  std::printf("\n%-28s", "iterations to success");
  for (int i = 0; i < 4; ++i)
    std::printf(" %5.1f+-%-5.1f | %-12s", rows[static_cast<std::size_t>(i)].iterations.mean,
                rows[static_cast<std::size_t>(i)].iterations.sd, seed_iter[i]);
  std::printf("\n");

  // Fig 3.10(a): cost against iteration, 10 trials of one constrained problem, 200 iterations.
  {
    motif::ArmCostWeights w;
    w.constraint = constraint_weight;
    planner.set_weights(w);
    const std::size_t a = static_cast<std::size_t>(reachable.front()), b = static_cast<std::size_t>(reachable.back());
    motif::StompParameters s = shelf::stomp_parameters(true);
    s.max_iterations = 200;
    json << "  \"constrained_costs\": {\"problem\": \"" << world.cabinets[a].name() << "->" << world.cabinets[b].name()
         << "\", \"runs\": [";
    for (int r = 0; r < 10; ++r) {
      const motif::Problem<7> p = planner.problem(goals[a], goals[b]);
      motif::Stomp<7, Planner::Cost> stomp(p, planner.cost(), s);
      const motif::Result<7> res = stomp.solve(p.minimum_control(), 100 + static_cast<std::uint64_t>(r), pool);
      json << (r ? ", " : "");
      write_array(json, res.cost_history);
    }
    json << "]},\n";
  }
  json << "  \"paths\": [";
  for (std::size_t i = 0; i < shown.size(); ++i) {
    json << (i ? ",\n    " : "\n    ") << "{\"name\": \"" << shown[i].first << "\", \"path\": ";
    write_path(json, wam, shown[i].second);
    json << '}';
  }
  json << "],\n";
  {
    std::ofstream viewer_file(options->out / "viewer_wam_shelf.json");
    shelf_scene(wam, world, shown, base.duration / static_cast<double>(base.waypoints + 1)).write(viewer_file);
  }

  // Fig 3.10(b): a slow reach past a pole with the arm stretched, with and without the
  // torque term; summed |tau| over time, 10 trials each.
  {
    motif::CollisionScene pole_scene;
    Eigen::Isometry3d pole = Eigen::Isometry3d::Identity();
    pole.translation() = Eigen::Vector3d(0.75, 0.0, 0.0);
    pole_scene.add_cylinder(0.04, 2.4, pole);
    const motif::SignedDistanceField pole_field =
        shelf::make_field(pole_scene, Eigen::Vector3d(0.4, -0.35, -1.3), Eigen::Vector3d(1.1, 0.35, 1.3));
    motif::ArmPlanningParameters tp = base;
    tp.duration = 4.0;
    tp.control_weight = 1e-2;   // slow, smooth: keeps the torque term from rushing the arm down
    tp.extra_iterations = 500;  // optimise the whole budget: torques improve long after validity
    Vec7 start, goal;
    start << -0.8, 1.45, 0.0, 0.25, 0.0, 0.0, 0.0;
    goal << 0.8, 1.45, 0.0, 0.25, 0.0, 0.0, 0.0;
    const motif::TorqueCost<motif::SerialChain<7>> torque(wam.chain);
    json << "  \"torque\": {\"dt\": " << tp.duration / static_cast<double>(tp.waypoints + 1);
    for (const bool with_torque : {false, true}) {
      motif::ArmCostWeights w;
      w.torque = with_torque ? 2e-3 : 0.0;
      tp.weights = w;
      const Planner tplanner(wam.chain, wam.spheres, pole_field, upright, tp);
      json << ", \"" << (with_torque ? "with_torque" : "without_torque") << "\": {\"summed\": [";
      std::vector<double> totals;
      int ok = 0;
      for (int r = 0; r < 10; ++r) {
        const motif::ArmPlan<7> plan =
            tplanner.plan_stomp(start, goal, shelf::stomp_parameters(false), 500 + static_cast<std::uint64_t>(r), pool);
        ok +=
            plan.valid && motif::trajectory_collision_free(wam.chain, wam.capsules, plan.trajectory, pole_scene, 0.01);
        const std::vector<double> tau =
            summed_torque(torque, plan.trajectory, tp.duration / static_cast<double>(tp.waypoints + 1));
        totals.push_back(std::accumulate(tau.begin(), tau.end(), 0.0));
        json << (r ? ", " : "");
        write_array(json, tau);
      }
      const Stats st = stats(totals);
      std::printf(
          "torque experiment %s: %d/10 collision-free, summed |tau| over the motion %.1f +- %.1f N m (per column)\n",
          with_torque ? "with torque term   " : "without torque term", ok, st.mean, st.sd);
      json << "], \"collision_free\": " << ok << ", \"total_mean\": " << st.mean << ", \"total_sd\": " << st.sd << '}';
    }
    json << "}\n}\n";
  }
  std::printf("wrote %s\n", (options->out / "wam_shelf.json").c_str());
  return 0;
}
