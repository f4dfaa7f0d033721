// motif_pi2_tasks: PI2 learns force-control policies for two contact tasks in MuJoCo (seed
// sec 3.5.2): opening a door with a lever handle and grasping a thin pen from a table.
//
//   motif_pi2_tasks [--out DIR] [--threads T] [--runs R] [--iterations I]
//                   [--stochastic-iterations I] [--quick]
//
// writes DIR/pi2_tasks.json (read by examples/plot_pi2_tasks.py) and prints the seed's numbers
// beside ours. Per task: the zero-force replay of the demonstration (baseline), learning until
// every rollout of an iteration succeeds (the seed's stopping rule) with a learning curve of
// the noise-free policy, and the final policy evaluated on fresh episodes. The stochastic pen
// (random pen offset and friction) is learned R times for a fixed number of iterations with
// and without re-evaluating the reused rollouts (sec 3.5.1); the fixed-pen policy is tested
// on a grid of pen offsets and yaw errors (Fig 3.17).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <motif/core/executor.hpp>
#include <motif/policy/pi2.hpp>
#include <motif/smoothing/control_cost.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "pi2_door_task.hpp"
#include "pi2_pen_task.hpp"

#ifndef MOTIF_MUJOCO_MODELS
#define MOTIF_MUJOCO_MODELS "examples/mujoco"
#endif

namespace {

using motif::examples::DoorTask;
using motif::examples::PenSetup;
using motif::examples::PenTask;

struct Options {
  std::filesystem::path out = "out";
  std::filesystem::path models = MOTIF_MUJOCO_MODELS;
  std::size_t threads = 1;
  int runs = 5;                    ///< learning runs per variant of the stochastic pen
  int iterations = 40;             ///< the most PI2 iterations of a run on the fixed tasks
  int stochastic_iterations = 30;  ///< PI2 iterations of each run on the stochastic pen
  bool quick = false;              ///< the test suite's smoke run: fewer runs and evaluations
};

/// R: the squared-acceleration cost of a 100-step profile with zero ends, scaled so that
/// R^-1 has a largest diagonal element of 1 (noise N(0, sigma^2 R^-1) then has a standard
/// deviation of sigma at mid-profile, in the policy's own units).
Eigen::MatrixXd force_profile_control(int steps) {
  motif::ControlCost<1> cost(Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(0.0), steps, 1.0,
                             motif::Smoothness{});
  Eigen::MatrixXd r = cost.dense();
  const Eigen::MatrixXd ri = r.inverse();
  return r * ri.diagonal().maxCoeff();
}

struct CurvePoint {
  long trials;
  double cost, success_rate;  ///< of the noise-free policy
  double rollout_success;     ///< fraction of the iteration's rollouts that succeeded
  double sigma;               ///< mean exploration noise after the iteration
};

struct Evaluation {
  int successes = 0, episodes = 0;
  double success_rate = 0.0, cost_mean = 0.0, cost_sd = 0.0;
  bool all() const noexcept { return successes == episodes; }
};

struct LearningRun {
  long trials_to_success = -1;  ///< episodes run when every rollout of an iteration succeeded
  long evaluations = 0;         ///< episodes run by PI2 in all (JSON: learning_episodes)
  int iterations = 0;
  std::vector<CurvePoint> curve;
  Eigen::MatrixXd theta;
  Evaluation final_eval;
};

/// Runs `episodes` evaluation episodes of theta (seeds first_seed, first_seed + 1, ...) in
/// parallel; episode(theta, seed) -> {success, cost}.
template <class Episode>
Evaluation evaluate(const Eigen::MatrixXd& theta, int episodes, std::uint64_t first_seed, Episode&& episode,
                    motif::ThreadPool& pool) {
  std::vector<double> cost(static_cast<std::size_t>(episodes));
  std::vector<char> ok(static_cast<std::size_t>(episodes));
  pool.parallel_for(static_cast<std::size_t>(episodes), [&](std::size_t i, std::size_t) {
    const auto [success, c] = episode(theta, first_seed + i);
    ok[i] = success;
    cost[i] = c;
  });
  Evaluation e;
  e.episodes = episodes;
  for (std::size_t i = 0; i < cost.size(); ++i) {
    e.successes += ok[i];
    e.cost_mean += cost[i] / static_cast<double>(episodes);
  }
  e.success_rate = static_cast<double>(e.successes) / static_cast<double>(episodes);
  for (double c : cost) e.cost_sd += (c - e.cost_mean) * (c - e.cost_mean);
  e.cost_sd = episodes > 1 ? std::sqrt(e.cost_sd / (episodes - 1)) : 0.0;
  return e;
}

/// PI2 from theta = 0 for `iterations`, or (stop_when_solved) until every rollout of an
/// iteration succeeds and so does the noise-free policy on the curve's episodes, the seed's
/// rule; then the final evaluation.
template <class Task, class Episode>
LearningRun learn(const Task& task, int dims, const motif::Pi2Parameters& params, std::uint64_t seed, int iterations,
                  bool stop_when_solved, int curve_episodes, int final_episodes, Episode&& episode,
                  motif::ThreadPool& pool) {
  const int n = Task::steps;
  motif::Pi2 pi2(Eigen::MatrixXd::Identity(n, n), force_profile_control(n), task, params);
  pi2.reset(Eigen::MatrixXd::Zero(dims, n), seed);
  LearningRun run;
  auto point = [&](double rollout_success) {
    const Evaluation e = evaluate(pi2.theta(), curve_episodes, 500000, episode, pool);
    run.curve.push_back({pi2.evaluations(), e.cost_mean, e.success_rate, rollout_success, pi2.sigma().mean()});
    return e;
  };
  point(0.0);
  for (int it = 0; it < iterations; ++it) {
    const long before_runs = pi2.evaluations(), before_ok = task.successes.load();
    if (!pi2.step(pool)) throw std::runtime_error("a PI2 episode returned a non-finite cost");
    const long ran = pi2.evaluations() - before_runs, ok = task.successes.load() - before_ok;
    const bool all_rollouts = ok == ran;
    const Evaluation e = point(static_cast<double>(ok) / static_cast<double>(ran));
    run.iterations = it + 1;
    if (all_rollouts && e.all() && run.trials_to_success < 0) {
      run.trials_to_success = pi2.evaluations();
      if (stop_when_solved) break;
    }
  }
  run.evaluations = pi2.evaluations();
  run.theta = pi2.theta();
  run.final_eval = evaluate(run.theta, final_episodes, 1000, episode, pool);
  return run;
}

template <class T>
void write_array(std::ostream& os, const std::vector<T>& v) {
  os << '[';
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << ']';
}

void write_row(std::ostream& os, const Eigen::MatrixXd& m, Eigen::Index row) {
  os << '[';
  for (Eigen::Index j = 0; j < m.cols(); ++j) os << (j ? ", " : "") << m(row, j);
  os << ']';
}

void write_run(std::ostream& os, const LearningRun& r, const Evaluation& baseline) {
  os << "{\"trials_to_success\": ";
  if (r.trials_to_success < 0)
    os << "null";
  else
    os << r.trials_to_success;
  os << ", \"final_success_rate\": " << r.final_eval.success_rate << ", \"final_cost_mean\": " << r.final_eval.cost_mean
     << ", \"final_cost_sd\": " << r.final_eval.cost_sd << ", \"evaluations\": " << r.final_eval.episodes
     << ", \"learning_episodes\": " << r.evaluations << ", \"iterations\": " << r.iterations
     << ", \"baseline_success_rate\": " << baseline.success_rate << ", \"baseline_cost_mean\": " << baseline.cost_mean
     << ", \"curve\": {\"trials\": [";
  for (std::size_t i = 0; i < r.curve.size(); ++i) os << (i ? ", " : "") << r.curve[i].trials;
  os << "], \"cost\": [";
  for (std::size_t i = 0; i < r.curve.size(); ++i) os << (i ? ", " : "") << r.curve[i].cost;
  os << "], \"success_rate\": [";
  for (std::size_t i = 0; i < r.curve.size(); ++i) os << (i ? ", " : "") << r.curve[i].success_rate;
  os << "], \"rollout_success\": [";
  for (std::size_t i = 0; i < r.curve.size(); ++i) os << (i ? ", " : "") << r.curve[i].rollout_success;
  os << "], \"sigma\": [";
  for (std::size_t i = 0; i < r.curve.size(); ++i) os << (i ? ", " : "") << r.curve[i].sigma;
  os << "]}, \"theta\": [";
  for (Eigen::Index i = 0; i < r.theta.rows(); ++i) {
    os << (i ? ", " : "");
    write_row(os, r.theta, i);
  }
  os << "]}";
}

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--out" && has)
      o.out = argv[++i];
    else if (a == "--models" && has)
      o.models = argv[++i];
    else if (a == "--threads" && has)
      o.threads = static_cast<std::size_t>(std::stoul(argv[++i]));
    else if (a == "--runs" && has)
      o.runs = std::stoi(argv[++i]);
    else if (a == "--iterations" && has)
      o.iterations = std::stoi(argv[++i]);
    else if (a == "--stochastic-iterations" && has)
      o.stochastic_iterations = std::stoi(argv[++i]);
    else if (a == "--quick")
      o.quick = true;
    else {
      std::cerr << "usage: motif_pi2_tasks [--out DIR] [--models DIR] [--threads T] [--runs R] [--iterations I]\n"
                   "                       [--stochastic-iterations I] [--quick]\n";
      return std::nullopt;
    }
  }
  if (o.threads < 1 || o.runs < 1 || o.iterations < 1 || o.stochastic_iterations < 1) {
    std::cerr << "motif_pi2_tasks: --threads, --runs and the iteration counts must be at least 1\n";
    return std::nullopt;
  }
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// An episode for viewer/, with the path of `traced` (a body of the scene) as a line.
void write_viewer_scene(const std::filesystem::path& file, motif::examples::sim::MujocoScene& recorded,
                        const std::string& traced) {
  viewer::Scene& scene = recorded.scene();
  for (std::size_t b = 0; b < scene.bodies.size(); ++b)
    if (scene.bodies[b].name == traced) {
      viewer::Overlay path{traced + " path", "line", {0.9, 0.3, 0.1, 1.0}, 0.0, {{}}};
      for (const auto& f : scene.frames) path.frames[0].push_back(f[b].position);
      scene.overlays.push_back(std::move(path));
    }
  std::ofstream out(file);
  scene.write(out);
}

}  // namespace

int main(int argc, char** argv) {
  const auto parsed = parse(argc, argv);
  if (!parsed) return 2;
  const Options o = *parsed;
  std::filesystem::create_directories(o.out);
  motif::ThreadPool pool(o.threads);
  const int final_door = o.quick ? 6 : 23, final_pen = o.quick ? 6 : 21;  // the seed's counts
  const auto t0 = std::chrono::steady_clock::now();

  // Door: 6 force/torque dimensions (torques in units of 0.1 N m).
  DoorTask door((o.models / "door.xml").string());
  auto door_episode = [&](const Eigen::MatrixXd& theta, std::uint64_t seed) {
    motif::Xoshiro256 rng(seed);
    Eigen::VectorXd c(DoorTask::steps + 1);
    const auto out = door.simulate(theta, rng, c, nullptr);
    return std::pair<bool, double>(out.success, out.cost);
  };
  motif::Pi2Parameters door_params;
  door_params.rollouts = 10;
  // No reused rollouts on the door: its episodes differ only by sensor noise and a few mm of
  // start error, so re-running 5 kept rollouts bought nothing but 5 trials an iteration
  // (with them 100-235 trials over seeds 1-10, without 70-120: docs/pi2.md).
  door_params.reused_rollouts = 0;
  door_params.sigma0 = 6.0;
  door_params.noise = motif::Pi2Noise::Shaped;
  door_params.control_weight = 2e-4;  // 1e-4 theta' R theta per timestep (seed)
  // Eq 3.27's floor on the adapted noise. It matters on the stochastic pen: with a floor of
  // 0.5 N re-evaluated runs ended at 95% success (3 runs), with 1 N at 100% (docs/pi2.md).
  door_params.min_sigma = 1.0;
  const Evaluation door_baseline =
      evaluate(Eigen::MatrixXd::Zero(6, DoorTask::steps), final_door, 1000, door_episode, pool);
  const LearningRun door_run = learn(door, 6, door_params, 1, o.iterations, true, 1, final_door, door_episode, pool);
  std::cout << "door: zero-force replay " << door_baseline.success_rate * 100 << "% success; learned in "
            << door_run.trials_to_success << " trials (" << door_run.iterations << " iterations), final "
            << door_run.final_eval.success_rate * 100 << "% of " << final_door << ", cost "
            << door_run.final_eval.cost_mean << " +- " << door_run.final_eval.cost_sd
            << "   [seed: 100% after 110 trials, 498.1 +- 5.3 over 23]  (" << seconds_since(t0) << " s)\n";

  // Pen, fixed position (as the seed learned it): the z force only.
  PenTask pen((o.models / "pen.xml").string());
  auto pen_episode = [&](const PenTask& task) {
    return [&task](const Eigen::MatrixXd& theta, std::uint64_t seed) {
      motif::Xoshiro256 rng(seed);
      Eigen::VectorXd c(PenTask::steps + 1);
      const auto out = task.simulate(theta, task.draw_setup(rng), rng, c, nullptr);
      return std::pair<bool, double>(out.success, out.cost);
    };
  };
  motif::Pi2Parameters pen_params = door_params;
  pen_params.sigma0 = 3.0;
  pen_params.reused_rollouts = 5;  // re-evaluated: critical on the pen (sec 3.5.1)
  const Evaluation pen_baseline =
      evaluate(Eigen::MatrixXd::Zero(1, PenTask::steps), final_pen, 1000, pen_episode(pen), pool);
  const LearningRun pen_run = learn(pen, 1, pen_params, 1, o.iterations, true, 1, final_pen, pen_episode(pen), pool);
  std::cout << "pen: zero-force replay " << pen_baseline.success_rate * 100 << "% success; learned in "
            << pen_run.trials_to_success << " trials (" << pen_run.iterations << " iterations), final "
            << pen_run.final_eval.success_rate * 100 << "% of " << final_pen << ", cost "
            << pen_run.final_eval.cost_mean << " +- " << pen_run.final_eval.cost_sd
            << "   [seed: 100% after 90 trials, 47.1 +- 0.8 over 21]  (" << seconds_since(t0) << " s)\n";

  // Fig 3.17: a pen policy against pen offsets along the closing direction and yaw errors.
  const std::vector<double> offsets = {-0.02, -0.015, -0.01, -0.005, 0.0, 0.005, 0.01, 0.015, 0.02};
  const std::vector<double> yaws = {-30, -20, -10, 0, 10, 20, 30};  // degrees
  auto robustness = [&](const Eigen::MatrixXd& theta) {
    std::vector<char> grid(offsets.size() * yaws.size());
    pool.parallel_for(grid.size(), [&](std::size_t i, std::size_t) {
      PenSetup s = pen.nominal;
      s.offset = offsets[i % offsets.size()];
      s.yaw = yaws[i / offsets.size()] * std::numbers::pi / 180.0;
      motif::Xoshiro256 rng(7000 + i);
      Eigen::VectorXd c(PenTask::steps + 1);
      grid[i] = pen.simulate(theta, s, rng, c, nullptr).success;
    });
    return grid;
  };
  auto print_grid = [&](const char* title, const std::vector<char>& grid) {
    std::cout << title << " (rows: yaw deg, columns: offset mm; O success, X failure)\n       ";
    for (double off : offsets) std::cout << std::setw(4) << off * 1000;
    std::cout << '\n';
    for (std::size_t y = 0; y < yaws.size(); ++y) {
      std::cout << std::setw(6) << yaws[y] << ' ';
      for (std::size_t x = 0; x < offsets.size(); ++x) std::cout << "   " << (grid[y * offsets.size() + x] ? 'O' : 'X');
      std::cout << '\n';
    }
  };
  const std::vector<char> grid = robustness(pen_run.theta);
  print_grid("pen robustness, policy learned on the fixed pen", grid);

  // The stochastic pen, with and without re-evaluation of the reused rollouts.
  PenTask noisy_pen((o.models / "pen.xml").string());
  noisy_pen.random_offset = 0.008;
  noisy_pen.random_friction = 0.25;
  // A fixed budget here: stopping at the first iteration whose rollouts all succeed would
  // reward luck on a stochastic task, which is what the comparison is about.
  const int runs = o.quick ? 1 : o.runs;
  const int budget = o.quick ? std::min(o.stochastic_iterations, 10) : o.stochastic_iterations;
  std::vector<LearningRun> stochastic[2];
  Evaluation noisy_baseline =
      evaluate(Eigen::MatrixXd::Zero(1, PenTask::steps), final_pen, 1000, pen_episode(noisy_pen), pool);
  for (int variant = 0; variant < 2; ++variant) {
    motif::Pi2Parameters p = pen_params;
    p.reevaluate_reused = variant == 0;
    for (int r = 0; r < runs; ++r)
      stochastic[variant].push_back(learn(noisy_pen, 1, p, 100 + static_cast<std::uint64_t>(r), budget, false,
                                          o.quick ? 2 : 5, final_pen, pen_episode(noisy_pen), pool));
    double rate = 0.0, worst = 1.0, cost = 0.0;
    int perfect = 0;
    for (const auto& run : stochastic[variant]) {
      rate += run.final_eval.success_rate / runs;
      cost += run.final_eval.cost_mean / runs;
      worst = std::min(worst, run.final_eval.success_rate);
      perfect += run.final_eval.all();
    }
    std::cout << "stochastic pen, " << (variant == 0 ? "re-evaluating" : "not re-evaluating")
              << " reused rollouts: " << runs << " runs of " << budget << " iterations, final success " << rate * 100
              << "% on average, " << perfect << "/" << runs << " runs always successful, worst run " << worst * 100
              << "%, mean cost " << cost << "  (" << seconds_since(t0) << " s)\n";
  }

  // Beyond the seed: the same grid for the first policy learned on the stochastic pen.
  const std::vector<char> grid_stochastic = robustness(stochastic[0].front().theta);
  print_grid("pen robustness, policy learned on the stochastic pen (re-evaluating)", grid_stochastic);

  std::ofstream json(o.out / "pi2_tasks.json");
  json.precision(6);
  json << "{\n  \"threads\": " << o.threads << ", \"seconds\": " << seconds_since(t0) << ",\n";
  json << "  \"door\": ";
  write_run(json, door_run, door_baseline);
  json << ",\n  \"pen\": ";
  write_run(json, pen_run, pen_baseline);
  json << ",\n  \"seed\": {\"door\": {\"trials_to_success\": 110, \"final_success_rate\": 1.0, \"final_cost_mean\": "
          "498.1, "
          "\"final_cost_sd\": 5.3, \"evaluations\": 23}, \"pen\": {\"trials_to_success\": 90, \"final_success_rate\": "
          "1.0, "
          "\"final_cost_mean\": 47.1, \"final_cost_sd\": 0.8, \"evaluations\": 21}},\n";
  for (int variant = 0; variant < 2; ++variant) {
    json << "  \"" << (variant == 0 ? "pen_stochastic_reevaluated" : "pen_stochastic_not_reevaluated") << "\": [";
    for (std::size_t r = 0; r < stochastic[variant].size(); ++r) {
      json << (r ? ",\n    " : "\n    ");
      write_run(json, stochastic[variant][r], noisy_baseline);
    }
    json << "],\n";
  }
  json << "  \"pen_stochastic_setup\": {\"offset_half_width\": " << noisy_pen.random_offset
       << ", \"friction_half_width\": " << noisy_pen.random_friction << ", \"friction\": " << noisy_pen.nominal.friction
       << "},\n";
  json << "  \"robustness\": {\"offsets\": ";
  write_array(json, offsets);
  json << ", \"yaw_degrees\": ";
  write_array(json, yaws);
  for (const auto& [name, g] :
       {std::pair{"success", &grid}, std::pair{"success_stochastic_policy", &grid_stochastic}}) {
    json << ", \"" << name << "\": [";
    for (std::size_t y = 0; y < yaws.size(); ++y) {
      json << (y ? ", " : "") << '[';
      for (std::size_t x = 0; x < offsets.size(); ++x) json << (x ? ", " : "") << int((*g)[y * offsets.size() + x]);
      json << ']';
    }
    json << ']';
  }
  json << "},\n";

  // Executions of the final policies (every 50 ms), for Figs 3.14 and 3.16.
  {
    motif::Xoshiro256 rng(1000);
    Eigen::VectorXd c(DoorTask::steps + 1);
    std::vector<motif::examples::DoorSample> trace;
    motif::examples::sim::MujocoScene scene(door.model(), "PI2 door: the learned force profile", "wrist");
    scene.scene().camera_distance = 1.5;
    door.simulate(door_run.theta, rng, c, &trace, &scene);
    write_viewer_scene(o.out / "viewer_pi2_door.json", scene, "wrist");
    json << "  \"door_trace\": {\"time\": [";
    for (std::size_t i = 0; i < trace.size(); i += 5) json << (i ? ", " : "") << trace[i].time;
    const char* fields[] = {"door", "handle", "door_demo", "handle_demo"};
    for (int f = 0; f < 4; ++f) {
      json << "], \"" << fields[f] << "\": [";
      for (std::size_t i = 0; i < trace.size(); i += 5) {
        const auto& s = trace[i];
        json << (i ? ", " : "") << (f == 0 ? s.door : f == 1 ? s.handle : f == 2 ? s.door_demo : s.handle_demo);
      }
    }
    for (int k = 0; k < 6; ++k) {
      json << "], \"desired_" << k << "\": [";
      for (std::size_t i = 0; i < trace.size(); i += 5) json << (i ? ", " : "") << trace[i].desired(k);
      json << "], \"sensed_" << k << "\": [";
      for (std::size_t i = 0; i < trace.size(); i += 5) json << (i ? ", " : "") << trace[i].sensed(k);
    }
    json << "]},\n";
  }
  {
    motif::Xoshiro256 rng(1000);
    Eigen::VectorXd c(PenTask::steps + 1);
    std::vector<motif::examples::PenSample> trace, zero;
    motif::examples::sim::MujocoScene scene(pen.model(), "PI2 pen: the learned grasp force", "pen");
    scene.scene().camera_distance = 0.6;
    pen.simulate(pen_run.theta, pen.nominal, rng, c, &trace, &scene);
    write_viewer_scene(o.out / "viewer_pi2_pen.json", scene, "wrist");
    motif::Xoshiro256 rng0(1000);
    pen.simulate(Eigen::MatrixXd::Zero(1, PenTask::steps), pen.nominal, rng0, c, &zero);
    json << "  \"pen_trace\": {\"time\": [";
    for (std::size_t i = 0; i < trace.size(); i += 5) json << (i ? ", " : "") << trace[i].time;
    auto series = [&](const char* name, const std::vector<motif::examples::PenSample>& tr, auto get) {
      json << "], \"" << name << "\": [";
      for (std::size_t i = 0; i < tr.size(); i += 5) json << (i ? ", " : "") << get(tr[i]);
    };
    series("desired_force", trace, [](const auto& s) { return s.desired_force; });
    series("sensed_force", trace, [](const auto& s) { return s.sensed_force; });
    series("pen_height", trace, [](const auto& s) { return s.pen_height; });
    series("hand_height", trace, [](const auto& s) { return s.hand_height; });
    series("pad_travel", trace, [](const auto& s) { return s.finger; });
    series("pad_travel_demo", trace, [](const auto& s) { return s.finger_demo; });
    series("zero_force_pen_height", zero, [](const auto& s) { return s.pen_height; });
    series("zero_force_hand_height", zero, [](const auto& s) { return s.hand_height; });
    json << "]}\n}\n";
  }
  std::cout << "wrote " << (o.out / "pi2_tasks.json").string() << " (" << seconds_since(t0) << " s)\n";
  return 0;
}
