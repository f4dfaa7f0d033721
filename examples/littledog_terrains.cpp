// The seed's evaluation of the quadruped planner on a simulated LittleDog (sec 5.4, Tables 5.2
// and 5.3), in MuJoCo: every run walks a course from rest to its goal line under
// examples/littledog_walk.hpp, replanning every footstep from the measured state.
//
//   motif_littledog_terrains --out DIR [--runs 21] [--classes a,b,...] [--models DIR]
//                            [--model-file FILE] [--threads N] [--flat-runs 3] [--terrains 3] [--trials 3]
//                            [--swing-durations FILE] [--tune-swing] [--development]
//                            [--gap-footsteps ara|greedy]
//
// Table 5.2: `--runs` paired runs (the same start offset and friction for every method) on one
// held-out rocks module, for the three learned rewards (motif_foothold_learning's
// foothold_model_<name>.txt in --models, default docs/figures), the synthetic expert's own
// rule (an upper bound) and the hand-tuned slope/step/roughness score. Table 5.3: per class, 3
// held-out courses x 3 trials with the templates + features reward, the best 2 speeds of 3
// averaged as the seed did, each class at its swing duration (--swing-durations, default
// docs/figures/swing_durations.json, tuned on training terrains by --tune-swing). Writes
// DIR/locomotion.json. --development runs the same tables on training courses (each held-out
// seed minus held_out_seed_base): where the walker is changed, so that the held-out courses
// are only walked for the record. Courses with a gap plan their footsteps by ARA* (bounded
// by expansions), every other course greedily, as the seed did (--gap-footsteps greedy:
// greedy everywhere). Exit 2 on bad arguments.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <motif/core/random.hpp>
#include <motif/locomotion/foothold_model.hpp>
#include <mutex>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "foothold_expert.hpp"
#include "littledog_walk.hpp"
#include "mujoco_scene.hpp"
#include "terrain_classes.hpp"

namespace {

namespace sim = motif::examples::sim;

struct Options {
  std::filesystem::path out = "out", models = "docs/figures";
  std::string model_file = std::string(MOTIF_MUJOCO_MODELS) + "/littledog.xml";
  std::filesystem::path swing_file = "docs/figures/swing_durations.json";
  bool tune_swing = false;
  bool traces = false;  ///< --traces: every table run's trace into DIR/traces/ (diagnosis)
  /// --gap-footsteps ara|greedy: the footstep planner on courses with a gap module. The seed
  /// (sec 5.3.3) runs ARA* "only to traverse terrain that the greedy planner is known to perform
  /// poorly on, currently only large gaps", the greedy planner everywhere else.
  bool gap_search = true;
  motif::Index gap_search_expansions = 20000;  ///< ARA*'s bound on gaps (expansions, not time: runs repeat)
  /// --development: the same tables on training courses (the held-out seeds minus
  /// held_out_seed_base), for changing the walker without looking at held-out terrain.
  terrains::Split split = terrains::Split::HeldOut;
  int runs = 21, threads = 2, flat_runs = 3, terrains = 3, trials = 3;
  /// The low-level controller and the walk's loops: --controller and --control name=value.
  sim::LittleDogControl control;
  sim::WalkParameters walk;
  motif::QuadrupedPlannerParameters planner = sim::walk_planner_parameters();  ///< swing_duration set per run
  std::vector<terrains::TerrainClass> classes{terrains::rough_classes.begin(), terrains::rough_classes.end()};
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "motif_littledog_terrains: " << why
            << "\nusage: motif_littledog_terrains --out DIR [--runs 21] [--classes a,b,...] [--models DIR] "
               "[--model-file FILE] [--threads N] [--flat-runs 3] [--terrains 3] [--trials 3] "
               "[--swing-durations FILE] [--tune-swing] [--development] [--traces] "
               "[--controller pd|inverse-dynamics] [--control name=value ...] [--gap-footsteps ara|greedy]\n";
  std::exit(2);
}

int positive_int(const std::string& flag, const std::string& v) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(v, &used);
  } catch (...) {
    usage(flag + " needs a whole number, got '" + v + "'");
  }
  if (used != v.size() || n < 1) usage(flag + " must be a whole number of at least 1, got '" + v + "'");
  return n;
}

// --control name=value: one number of the controller (sim::LittleDogControl; id_* are its
// inverse-dynamics gains), the walk's loops (walk_*) or the footstep planner (its weights;
// footsteps_ara=1 for ARA*, ara_max_expansions=N to bound it by expansions instead of time),
// for development sweeps; recorded in the JSON.
void set_control(Options& o, const std::string& pair) {
  const std::size_t eq = pair.find('=');
  if (eq == std::string::npos) usage("--control needs name=value, got '" + pair + "'");
  const std::string name = pair.substr(0, eq), text = pair.substr(eq + 1);
  double v = 0.0;
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    usage("--control " + name + " needs a number, got '" + text + "'");
  const std::map<std::string, double*> fields = {{"kp", &o.control.kp},
                                                 {"kd", &o.control.kd},
                                                 {"ff_rate", &o.control.ff_rate},
                                                 {"tangential_weight", &o.control.tangential_weight},
                                                 {"id_body_kp", &o.control.body_kp},
                                                 {"id_body_kd", &o.control.body_kd},
                                                 {"id_rotation_kp", &o.control.rotation_kp},
                                                 {"id_rotation_kd", &o.control.rotation_kd},
                                                 {"id_friction", &o.control.friction},
                                                 {"id_min_normal", &o.control.min_normal},
                                                 {"stance_kp", &o.control.stance_kp},
                                                 {"stance_kd", &o.control.stance_kd},
                                                 {"force_kp", &o.control.force_kp},
                                                 {"walk_body_kp", &o.walk.body_kp},
                                                 {"walk_body_ki", &o.walk.body_ki},
                                                 {"walk_swing_ki", &o.walk.swing_ki},
                                                 {"walk_pose_blend", &o.walk.pose_blend},
                                                 {"path_weight", &o.planner.footsteps.path_weight},
                                                 {"previous_weight", &o.planner.footsteps.previous_weight},
                                                 {"stance_weight", &o.planner.footsteps.stance_weight},
                                                 {"stance_free_along", &o.planner.footsteps.stance_free_along}};
  if (name == "footsteps_ara") {  // 1: ARA* footsteps, bounded by expansions (deterministic)
    o.planner.footstep_method = v != 0.0 ? motif::FootstepMethod::AraStar : motif::FootstepMethod::Greedy;
    return;
  }
  if (name == "ara_max_expansions") {
    if (!(v >= 0.0 && v <= 1e12) || v != std::floor(v))
      usage("--control ara_max_expansions needs a whole number from 0 to 1e12, got '" + text + "'");
    o.planner.footstep_search.search.max_expansions = static_cast<motif::Index>(v);
    o.planner.footstep_search.search.time_budget = 0.0;
    return;
  }
  const auto f = fields.find(name);
  if (f == fields.end()) usage("--control: unknown name '" + name + "'");
  *f->second = v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--out") {
      o.out = value();
    } else if (a == "--models") {
      o.models = value();
    } else if (a == "--model-file") {
      o.model_file = value();
    } else if (a == "--swing-durations") {
      o.swing_file = value();
    } else if (a == "--development") {
      o.split = terrains::Split::Training;
    } else if (a == "--traces") {
      o.traces = true;
    } else if (a == "--tune-swing") {
      o.tune_swing = true;
    } else if (a == "--gap-footsteps") {
      const std::string m = value();
      if (m != "ara" && m != "greedy") usage("--gap-footsteps must be ara or greedy, got '" + m + "'");
      o.gap_search = m == "ara";
    } else if (a == "--controller") {
      const std::string c = value();
      if (c == "pd")
        o.control.inverse_dynamics = false;
      else if (c == "inverse-dynamics")
        o.control.inverse_dynamics = true;
      else
        usage("--controller must be pd or inverse-dynamics, got '" + c + "'");
    } else if (a == "--control") {
      set_control(o, value());
    } else if (a == "--runs") {
      o.runs = positive_int(a, value());
    } else if (a == "--threads") {
      o.threads = positive_int(a, value());
    } else if (a == "--terrains") {
      o.terrains = positive_int(a, value());
    } else if (a == "--trials") {
      o.trials = positive_int(a, value());
    } else if (a == "--flat-runs") {
      o.flat_runs = positive_int(a, value());
    } else if (a == "--classes") {
      o.classes.clear();
      std::stringstream list(value());
      for (std::string n; std::getline(list, n, ',');) {
        bool found = false;
        for (auto c : terrains::rough_classes)
          if (terrains::name(c) == n) o.classes.push_back(c), found = true;
        if (!found) usage("unknown terrain class '" + n + "'");
      }
    } else {
      usage("unknown argument " + a);
    }
  }
  if (!std::ifstream(o.model_file)) usage("cannot read the robot model " + o.model_file);
  try {
    o.control.validate();
    o.walk.validate();
    o.planner.validate("motif_littledog_terrains");
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
  return o;
}

// One run's set-up: the start offset and the friction (Table 5.2's pairing).
struct RunSetup {
  Eigen::Vector2d start{0.22, 0.0};
  double friction = 0.8;
};

RunSetup setup_of(std::uint64_t stream, int run) {
  motif::Xoshiro256 rng = motif::rollout_stream(52, stream, static_cast<std::uint64_t>(run));
  RunSetup s;
  s.start = Eigen::Vector2d(0.21 + 0.02 * rng.uniform(), -0.02 + 0.04 * rng.uniform());
  s.friction = 0.7 + 0.2 * rng.uniform();
  return s;
}

struct Run {
  sim::WalkResult walk;
  RunSetup setup;
  double wall = 0.0;
};

// The swing duration per phase (s) for every walk that does not name its own: the planner's.
const double default_swing = sim::walk_planner_parameters().swing_duration;

bool has_gap(const terrains::Course& course) {
  return std::any_of(course.modules.begin(), course.modules.end(),
                     [](const terrains::ModuleRecord& m) { return m.terrain == terrains::TerrainClass::Gap; });
}

template <class Scorer>
Run run_course(const Options& o, const terrains::Course& course, const Scorer& scorer, const RunSetup& setup,
               double swing = default_swing) {
  const auto t0 = std::chrono::steady_clock::now();
  const motif::HeightMap map = motif::rasterise(course.scene, course.area, 0.001);
  sim::TerrainMjcfParameters tp;
  tp.friction = setup.friction;
  sim::LittleDogSim s(o.model_file, course.scene, course.area, o.control, tp);
  motif::QuadrupedPlannerParameters pp = o.planner;
  pp.swing_duration = swing;
  if (o.gap_search && has_gap(course)) {
    pp.footstep_method = motif::FootstepMethod::AraStar;
    pp.footstep_search.search.max_expansions = o.gap_search_expansions;
    pp.footstep_search.search.time_budget = 0.0;
  }
  motif::QuadrupedPlanner<Scorer> planner(motif::robots::littledog(), scorer, pp);
  Run r;
  r.setup = setup;
  r.walk = sim::walk(s, planner, map, course.area, setup.start, {course.area.max().x() - 0.25, 0.0}, o.walk);
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// Jobs by index over `threads` threads; results by index, so the output is the same for any
// thread count.
void run_all(std::vector<std::function<void()>>& jobs, int threads) {
  std::atomic<std::size_t> next{0};
  std::mutex failed;
  std::string failure;
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t)
    pool.emplace_back([&] {
      for (std::size_t j; (j = next++) < jobs.size();) try {
          jobs[j]();
        } catch (const std::exception& e) {
          const std::lock_guard<std::mutex> lock(failed);
          if (failure.empty()) failure = e.what();
        }
    });
  for (auto& t : pool) t.join();
  if (!failure.empty()) throw std::runtime_error(failure);
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Wilson's 95% interval of a success rate.
std::pair<double, double> wilson(int k, int n) {
  const double z = 1.959964, p = static_cast<double>(k) / n, d = 1.0 + z * z / n;
  const double c = (p + z * z / (2.0 * n)) / d, h = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / d;
  return {std::max(0.0, c - h), std::min(1.0, c + h)};
}

// The slips (mm) of the successful runs, pooled.
std::vector<double> pooled(const std::vector<Run>& runs, bool slide) {
  std::vector<double> v;
  for (const Run& r : runs)
    if (r.walk.success())
      for (double s : slide ? r.walk.slides : r.walk.slips) v.push_back(1000.0 * s);
  return v;
}

void write_runs_summary(std::ostream& json, const std::vector<Run>& runs) {
  int ok = 0;
  std::map<std::string, int> causes;
  std::vector<double> speeds, distance;
  for (const Run& r : runs) {
    ok += r.walk.success();
    if (!r.walk.success()) ++causes[r.walk.outcome];
    if (r.walk.success()) speeds.push_back(100.0 * r.walk.speed());
    distance.push_back(r.walk.distance);
  }
  const auto [lo, hi] = wilson(ok, static_cast<int>(runs.size()));
  const std::vector<double> slip = pooled(runs, false), slide = pooled(runs, true);
  json << "{\"runs\": " << runs.size() << ", \"successes\": " << ok
       << ", \"success_rate\": " << static_cast<double>(ok) / static_cast<double>(runs.size())
       << ", \"success_interval_95\": [" << lo << ", " << hi << "], \"slip_mm\": {\"mean\": " << mean(slip)
       << ", \"sd\": " << sd(slip) << ", \"stances\": " << slip.size() << "}, \"slide_mm\": {\"mean\": " << mean(slide)
       << ", \"sd\": " << sd(slide) << "}, \"speed_cm_s\": " << mean(speeds)
       << ", \"distance_m\": {\"mean\": " << mean(distance)
       << ", \"min\": " << *std::min_element(distance.begin(), distance.end()) << "}, \"falls\": {";
  bool first = true;
  for (const auto& [cause, n] : causes) json << (first ? "" : ", ") << "\"" << cause << "\": " << n, first = false;
  // Every completed stance of every run, for the histograms (the seed's slip statistic above
  // takes the successful runs only).
  json << "}, \"slips_all_mm\": [";
  bool any = false;
  for (const Run& r : runs)
    for (double v : r.walk.slips) json << (any ? ", " : "") << 1000.0 * v, any = true;
  json << "], \"outcomes\": [";
  for (std::size_t k = 0; k < runs.size(); ++k)
    json << (k ? ", " : "") << "{\"outcome\": \"" << runs[k].walk.outcome << "\", \"detail\": \"" << runs[k].walk.detail
         << "\", \"distance_m\": " << runs[k].walk.distance << ", \"steps\": " << runs[k].walk.steps
         << ", \"recoveries\": " << runs[k].walk.recoveries
         << ", \"swings_without_chomp\": " << runs[k].walk.swings_without_chomp
         << ", \"swing_shin_contacts\": " << runs[k].walk.swing_shin_contacts
         << ", \"stance_shin_contacts\": " << runs[k].walk.stance_shin_contacts
         << ", \"max_tilt_error_rad\": " << runs[k].walk.max_tilt_error
         << ", \"swing_tracking_rms_mm\": " << 1000.0 * runs[k].walk.swing_tracking_rms
         << ", \"touch_down_error_mm\": " << 1000.0 * mean(runs[k].walk.touch_down_errors)
         << ", \"ik_misses\": " << runs[k].walk.ik_misses << ", \"start\": [" << runs[k].setup.start.x() << ", "
         << runs[k].setup.start.y() << "], \"friction\": " << runs[k].setup.friction << "}";
  json << "]}";
}

// One run for the snapshot figures (and a viewer): the course's heights on a 2 cm grid, the
// trace (measured body, rotation and feet, and the planned body), the planned footholds.
void write_trace(std::ostream& json, const std::string& name, const Run& r, const terrains::Course& course) {
  const motif::HeightMap map = motif::rasterise(course.scene, course.area, 0.02);
  json << "{\"name\": \"" << name << "\", \"outcome\": \"" << r.walk.outcome << "\", \"detail\": \"" << r.walk.detail
       << "\", \"distance_m\": " << r.walk.distance << ", \"terrain\": {\"origin\": [" << map.origin().x() << ", "
       << map.origin().y() << "], \"resolution\": 0.02, \"heights\": [";
  for (Eigen::Index i = 0; i < map.heights().rows(); ++i) {
    json << (i ? ", [" : "[");
    for (Eigen::Index j = 0; j < map.heights().cols(); ++j) json << (j ? ", " : "") << map.heights()(i, j);
    json << "]";
  }
  json << "]}, \"footholds\": [";
  for (std::size_t k = 0; k < r.walk.footholds.size(); ++k) {
    const Eigen::Vector3d& f = r.walk.footholds[k];
    json << (k ? ", [" : "[") << f.x() << ", " << f.y() << ", " << f.z() << "]";
  }
  json << "], \"trace\": [";
  for (std::size_t k = 0; k < r.walk.trace.size(); ++k) {
    const sim::WalkSample& t = r.walk.trace[k];
    const auto v = [&](const Eigen::Vector3d& p) { json << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]"; };
    json << (k ? ",\n    " : "\n    ") << "{\"t\": " << t.t << ", \"body\": ";
    v(t.body);
    json << ", \"q\": [" << t.rotation.w() << ", " << t.rotation.x() << ", " << t.rotation.y() << ", " << t.rotation.z()
         << "], \"planned_body\": ";
    v(t.planned_body);
    json << ", \"planned_q\": [" << t.planned_rotation.w() << ", " << t.planned_rotation.x() << ", "
         << t.planned_rotation.y() << ", " << t.planned_rotation.z() << "], \"feet\": [";
    for (std::size_t l = 0; l < 4; ++l) {
      if (l) json << ", ";
      v(t.feet[l]);
    }
    json << "], \"stance\": [";
    for (std::size_t l = 0; l < 4; ++l) json << (l ? ", " : "") << (t.stance[l] ? "true" : "false");
    json << "], \"shin_force_n\": [";
    for (std::size_t l = 0; l < 4; ++l) json << (l ? ", " : "") << t.shin_force[l];
    // NaN (no swing, no foot pushing) is null in JSON.
    json << "], \"planned_zmp\": ";
    if (std::isfinite(t.planned_zmp.x()))
      json << "[" << t.planned_zmp.x() << ", " << t.planned_zmp.y() << "]";
    else
      json << "null";
    json << ", \"pressure_centre\": ";
    if (std::isfinite(t.pressure_centre.x()))
      v(t.pressure_centre);
    else
      json << "null";
    json << "}";
  }
  json << "]}";
}

// The same run for viewer/: the simulated model (terrain included) replayed from the trace's
// qpos, with the planned footholds, swing paths and body, the feet's paths, and per frame the
// support polygon of the standing legs, the COG over it, the planned ZMP and the measured
// centre of pressure.
void write_viewer_scene(const std::filesystem::path& file, const std::string& title, const Options& o, const Run& r,
                        const terrains::Course& course) {
  sim::TerrainMjcfParameters tp;
  tp.friction = r.setup.friction;
  const sim::LittleDogSim s(o.model_file, course.scene, course.area, {}, tp);
  const mjModel* m = s.model();
  sim::DataPtr d = sim::make_data(m);
  sim::MujocoScene scene(m, title, "body", 0.01);
  viewer::Overlay support{"support polygon", "loop", {0.1, 0.6, 0.2, 1.0}, 0.004, {}};
  viewer::Overlay cog{"COG (on the support plane)", "points", {0.9, 0.5, 0.0, 1.0}, 0.008, {}};
  viewer::Overlay zmp{"planned ZMP", "points", {0.8, 0.1, 0.1, 1.0}, 0.006, {}};
  viewer::Overlay cop{"measured centre of pressure", "points", {0.55, 0.0, 0.3, 1.0}, 0.005, {}};
  const int body = sim::id_of(m, mjOBJ_BODY, "body");
  // Around the body: LF, RF, RH, LH.
  constexpr std::array<std::size_t, 4> ring = {0, 1, 3, 2};
  for (const sim::WalkSample& t : r.walk.trace) {
    if (t.qpos.size() != static_cast<std::size_t>(m->nq)) throw std::logic_error("trace without qpos");
    std::copy(t.qpos.begin(), t.qpos.end(), d->qpos);
    mj_kinematics(m, d.get());
    mj_comPos(m, d.get());
    scene.add_frame(d.get(), t.t);
    std::vector<Eigen::Vector3d> poly;
    double z = 0.0;
    for (std::size_t l : ring)
      if (t.stance[l]) {
        poly.push_back(t.feet[l] - Eigen::Vector3d(0.0, 0.0, motif::robots::LittleDog::foot_radius));
        z += poly.back().z();
      }
    support.frames.push_back(poly);
    const Eigen::Vector3d c(d->subtree_com[3 * body], d->subtree_com[3 * body + 1], d->subtree_com[3 * body + 2]);
    const double ground = poly.empty() ? c.z() : z / double(poly.size());
    cog.frames.push_back({Eigen::Vector3d(c.x(), c.y(), ground)});
    zmp.frames.push_back(t.planned_zmp.allFinite() ? std::vector<Eigen::Vector3d>{Eigen::Vector3d(
                                                         t.planned_zmp.x(), t.planned_zmp.y(), ground)}
                                                   : std::vector<Eigen::Vector3d>{});
    cop.frames.push_back(t.pressure_centre.allFinite() ? std::vector<Eigen::Vector3d>{t.pressure_centre}
                                                       : std::vector<Eigen::Vector3d>{});
  }
  viewer::Overlay footholds{"planned footholds", "points", {0.1, 0.2, 0.9, 1.0}, 0.007, {r.walk.footholds}};
  viewer::Overlay planned{"planned body", "line", {0.5, 0.1, 0.7, 1.0}, 0.0, {{}}};
  for (const sim::WalkSample& t : r.walk.trace) planned.frames[0].push_back(t.planned_body);
  viewer::Scene& out = scene.scene();
  out.overlays = {support, cog, zmp, cop, footholds, planned};
  viewer::Overlay swings{"planned swing paths", "segments", {0.0, 0.6, 0.8, 1.0}, 0.0, {{}}};
  for (const auto& path : r.walk.planned_swings)
    for (std::size_t k = 1; k < path.size(); ++k) {
      swings.frames[0].push_back(path[k - 1]);
      swings.frames[0].push_back(path[k]);
    }
  out.overlays.push_back(swings);
  out.camera_distance = 1.2;
  for (std::size_t l = 0; l < 4; ++l) {
    viewer::Overlay path{std::string(motif::robots::leg_name(motif::robots::all_legs[l])) + " foot path",
                         "line",
                         {0.3, 0.3, 0.3, 1.0},
                         0.0,
                         {{}}};
    for (const sim::WalkSample& t : r.walk.trace) path.frames[0].push_back(t.feet[l]);
    out.overlays.push_back(path);
  }
  std::ofstream f(file);
  out.write(f);
}

// Table 5.3's one per-class parameter, tuned on training terrains and frozen (the seed): for
// every class, each candidate swing duration walks `tuning_terrains` training courses (seeds
// disjoint from the held-out ones and from the earlier sweeps' 11-20) with the templates +
// features reward; the most crossings win, then a mean distance more than 5 cm larger, then
// the shorter (faster) swing. Writes DIR/swing_durations.json, which the table runs read (--swing-durations).
constexpr double swing_candidates[] = {0.3, 0.35, 0.45, 0.55, 0.65, 0.8};
constexpr int tuning_terrains = 6;
constexpr std::uint64_t tuning_seed_base = 21;

int tune_swing(const Options& o, const motif::LinearFootholdScorer& scorer) {
  constexpr std::size_t n_cand = std::size(swing_candidates);
  std::map<std::string, std::vector<Run>> runs;
  std::vector<std::function<void()>> jobs;
  for (auto c : o.classes) {
    runs[terrains::name(c)].resize(n_cand * tuning_terrains);
    for (std::size_t k = 0; k < n_cand; ++k)
      for (int t = 0; t < tuning_terrains; ++t)
        jobs.push_back([&, c, k, t] {
          const terrains::Course course =
              terrains::make_course(c, c, terrains::Split::Training, tuning_seed_base + static_cast<std::uint64_t>(t));
          runs.at(terrains::name(c))[k * tuning_terrains + std::size_t(t)] =
              run_course(o, course, scorer, setup_of(3, t), swing_candidates[k]);
        });
  }
  run_all(jobs, o.threads);
  std::ofstream json(o.out / "swing_durations.json");
  json << "{\"protocol\": {\"split\": \"training\", \"seeds\": [";
  for (int t = 0; t < tuning_terrains; ++t) json << (t ? ", " : "") << tuning_seed_base + std::uint64_t(t);
  json << "], \"reward\": \"templates_features\", \"candidates_s\": [";
  for (std::size_t k = 0; k < n_cand; ++k) json << (k ? ", " : "") << swing_candidates[k];
  json << "], \"rule\": \"most crossings, then a mean distance more than 5 cm larger, then the shorter swing\"},\n "
          "\"classes\": {";
  std::map<std::string, double> chosen;
  bool first = true;
  for (auto c : o.classes) {
    const std::string n = terrains::name(c);
    std::vector<int> ok(n_cand, 0);
    std::vector<double> dist(n_cand, 0.0);
    std::size_t best = 0;
    for (std::size_t k = 0; k < n_cand; ++k) {
      for (int t = 0; t < tuning_terrains; ++t) {
        const Run& r = runs[n][k * tuning_terrains + std::size_t(t)];
        ok[k] += r.walk.success();
        dist[k] += r.walk.distance / tuning_terrains;
      }
      // Distances within 5 cm are a tie (crossed runs differ by millimetres at the goal line).
      if (ok[k] > ok[best] || (ok[k] == ok[best] && dist[k] > dist[best] + 0.05)) best = k;
    }
    chosen[n] = swing_candidates[best];
    json << (first ? "\n  \"" : ",\n  \"") << n << "\": {\"successes\": [";
    for (std::size_t k = 0; k < n_cand; ++k) json << (k ? ", " : "") << ok[k];
    json << "], \"mean_distance_m\": [";
    for (std::size_t k = 0; k < n_cand; ++k) json << (k ? ", " : "") << dist[k];
    json << "]}";
    first = false;
    std::cout << n << ": crossings";
    for (std::size_t k = 0; k < n_cand; ++k)
      std::cout << ' ' << swing_candidates[k] << "s " << ok[k] << '/' << tuning_terrains;
    std::cout << " -> " << chosen[n] << " s\n";
  }
  json << "},\n \"durations\": {";
  first = true;
  for (const auto& [n, d] : chosen) {
    json << (first ? "" : ", ") << '"' << n << "\": " << d;
    first = false;
  }
  json << "}}\n";
  std::cout << "wrote " << (o.out / "swing_durations.json") << "\n";
  return 0;
}

// The frozen per-class durations: the "durations" object of a swing_durations.json.
std::map<std::string, double> load_swing_durations(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) usage("cannot read the swing durations " + file.string() + " (--tune-swing writes them)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("\"durations\"");
  if (at == std::string::npos) usage(file.string() + " has no \"durations\"");
  std::map<std::string, double> d;
  for (auto c : terrains::rough_classes) {
    const std::string key = '"' + terrains::name(c) + "\": ";
    const std::size_t k = text.find(key, at);
    if (k == std::string::npos) continue;
    const double v = std::strtod(text.c_str() + k + key.size(), nullptr);
    if (!(v > 0.0) || !std::isfinite(v)) usage(file.string() + ": bad duration for " + terrains::name(c));
    d[terrains::name(c)] = v;
  }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.out);
  const char* learned[3] = {"features_only", "templates_only", "templates_features"};
  std::map<std::string, motif::LinearFootholdScorer> models;
  for (const char* name : learned) {
    const std::filesystem::path file = o.models / ("foothold_model_" + std::string(name) + ".txt");
    std::ifstream in(file);
    if (!in) usage("cannot read the learned model " + file.string() + " (motif_foothold_learning writes it)");
    models.emplace(name, motif::load_foothold_model(in));
  }
  if (o.tune_swing) return tune_swing(o, models.at("templates_features"));
  const std::map<std::string, double> swing = load_swing_durations(o.swing_file);
  const auto swing_of = [&](const std::string& n) { return swing.count(n) ? swing.at(n) : default_swing; };
  // The expert as frozen by its calibration (motif_foothold_learning's foothold_expert.txt).
  const std::filesystem::path expert_file = o.models / "foothold_expert.txt";
  std::ifstream expert_in(expert_file);
  if (!expert_in) usage("cannot read the expert " + expert_file.string() + " (motif_foothold_learning writes it)");
  const foothold_expert::Parameters expert_params = foothold_expert::Parameters::load(expert_in);
  const foothold_expert::Scorer expert(expert_params);
  const motif::LinearFootholdScorer hand = motif::LinearFootholdScorer::hand_tuned();
  const auto t_start = std::chrono::steady_clock::now();
  const std::uint64_t seed_base = o.split == terrains::Split::HeldOut ? terrains::held_out_seed_base : 0;
  const char* split_name = o.split == terrains::Split::HeldOut ? "held_out" : "training";

  // The jobs: the flat baseline, Table 5.2 (method x run), Table 5.3 (class x terrain x trial).
  std::vector<std::function<void()>> jobs;
  std::vector<Run> flat(static_cast<std::size_t>(o.flat_runs));
  const terrains::Course flat_course =
      terrains::make_course(terrains::TerrainClass::Flat, terrains::TerrainClass::Flat, o.split, seed_base + 5200);
  for (int k = 0; k < o.flat_runs; ++k)
    jobs.push_back(
        [&, k] { flat[std::size_t(k)] = run_course(o, flat_course, models.at("templates_features"), setup_of(0, k)); });
  const char* methods[5] = {"features_only", "templates_only", "templates_features", "expert", "hand_tuned"};
  // One held-out rocks module, then flat to the goal line.
  const terrains::Course table2_course =
      terrains::make_course(terrains::TerrainClass::Rocks, terrains::TerrainClass::Flat, o.split, seed_base + 5201);
  std::map<std::string, std::vector<Run>> table2;
  for (const char* m : methods) table2[m].resize(static_cast<std::size_t>(o.runs));
  for (const char* m : methods)
    for (int k = 0; k < o.runs; ++k)
      jobs.push_back([&, m, k] {
        const std::string name = m;
        Run& out = table2.at(name)[std::size_t(k)];
        const double T = swing_of("rocks");
        if (name == "expert")
          out = run_course(o, table2_course, expert, setup_of(1, k), T);
        else if (name == "hand_tuned")
          out = run_course(o, table2_course, hand, setup_of(1, k), T);
        else
          out = run_course(o, table2_course, models.at(name), setup_of(1, k), T);
      });
  const int terrains_per_class = o.terrains, trials = o.trials;
  std::map<std::string, std::vector<Run>> table3;
  std::map<std::string, double> largest;
  for (auto c : o.classes) {
    table3[terrains::name(c)].resize(terrains_per_class * trials);
    for (int t = 0; t < terrains_per_class; ++t)
      for (int k = 0; k < trials; ++k)
        jobs.push_back([&, c, t, k] {
          const terrains::Course course =
              terrains::make_course(c, c, o.split, seed_base + 5300 + 10 * static_cast<std::uint64_t>(c) + t);
          table3.at(terrains::name(c))[std::size_t(trials * t + k)] = run_course(
              o, course, models.at("templates_features"), setup_of(2, trials * t + k), swing_of(terrains::name(c)));
        });
  }
  // The largest obstacle per class: the highest point of its courses' rough modules above
  // the boards (computed up front, single-threaded).
  for (auto c : o.classes) {
    double top = 0.0;
    for (int t = 0; t < terrains_per_class; ++t) {
      const terrains::Course course =
          terrains::make_course(c, c, o.split, seed_base + 5300 + 10 * static_cast<std::uint64_t>(c) + t);
      const Eigen::AlignedBox2d rough(Eigen::Vector2d(terrains::module_length, course.area.min().y()),
                                      Eigen::Vector2d(3 * terrains::module_length, course.area.max().y()));
      const motif::HeightMap m = motif::rasterise(course.scene, rough, 0.002);
      top = std::max(top, m.heights().maxCoeff());
    }
    largest[terrains::name(c)] = top;
  }
  run_all(jobs, o.threads);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  // Real time: simulated seconds over wall seconds per run (one run per thread), and the
  // planning time per step against the swing it plans.
  double sim_s = 0.0, run_wall = 0.0;
  std::vector<double> plan_ms, plan_over_swing;
  const auto account = [&](const Run& r) {
    sim_s += r.walk.seconds;
    run_wall += r.wall;
    for (std::size_t k = 0; k < r.walk.planning_seconds.size(); ++k) {
      plan_ms.push_back(1000.0 * r.walk.planning_seconds[k]);
      if (k < r.walk.swing_seconds.size())
        plan_over_swing.push_back(r.walk.planning_seconds[k] / r.walk.swing_seconds[k]);
    }
  };
  for (const Run& r : flat) account(r);
  for (const auto& [m, runs] : table2)
    for (const Run& r : runs) account(r);
  for (const auto& [c, runs] : table3)
    for (const Run& r : runs) account(r);
  std::sort(plan_ms.begin(), plan_ms.end());
  std::sort(plan_over_swing.begin(), plan_over_swing.end());
  const auto p95 = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * double(v.size())))];
  };

  std::ofstream json(o.out / "locomotion.json");
  json.precision(6);
  const sim::LittleDogControl& control = o.control;
  const sim::WalkParameters& walk = o.walk;
  const motif::QuadrupedPlannerParameters& planner = o.planner;
  const sim::ModelPtr robot = sim::load_model(o.model_file);  // its facts, read rather than restated
  json << "{\n  \"model\": {\"file\": \"" << o.model_file << "\", \"mass_kg\": " << mj_getTotalmass(robot.get())
       << ", \"timestep_s\": " << robot->opt.timestep << ", \"kp\": " << control.kp << ", \"kd\": " << control.kd
       << ", \"pd_hz\": " << control.pd_rate << ", \"feed_forward_hz\": " << control.ff_rate
       << ", \"motor_limit_nm\": " << robot->actuator_ctrlrange[1]
       << ", \"swing_duration_s\": " << planner.swing_duration
       << ", \"fine_pose_yaw_weight\": " << planner.fine_pose.yaw_weight << ", \"max_tilt_rad\": " << walk.max_tilt
       << ", \"stall_s\": " << walk.stall_seconds << ", \"friction_range\": [0.7, 0.9]"
       << ", \"controller\": \"" << (control.inverse_dynamics ? "inverse-dynamics" : "pd") << "\""
       << ", \"tangential_weight\": " << control.tangential_weight << ", \"force_kp\": " << control.force_kp
       << ", \"walk_body_kp\": " << walk.body_kp << ", \"walk_body_ki\": " << walk.body_ki
       << ", \"walk_swing_ki\": " << walk.swing_ki << ", \"walk_pose_blend_s\": " << walk.pose_blend
       << ", \"footsteps\": {\"method\": \""
       << (planner.footstep_method == motif::FootstepMethod::AraStar ? "ara_star" : "greedy")
       << "\", \"gap_method\": \""
       << (o.gap_search || planner.footstep_method == motif::FootstepMethod::AraStar ? "ara_star" : "greedy")
       << "\", \"gap_max_expansions\": " << o.gap_search_expansions
       << ", \"path_weight\": " << planner.footsteps.path_weight
       << ", \"previous_weight\": " << planner.footsteps.previous_weight
       << ", \"stance_weight\": " << planner.footsteps.stance_weight
       << ", \"stance_free_along\": " << planner.footsteps.stance_free_along
       << ", \"ara_max_expansions\": " << planner.footstep_search.search.max_expansions
       << ", \"ara_time_budget_s\": " << planner.footstep_search.search.time_budget << "}";
  if (control.inverse_dynamics)
    json << ", \"inverse_dynamics\": {\"body_kp\": " << control.body_kp << ", \"body_kd\": " << control.body_kd
         << ", \"rotation_kp\": " << control.rotation_kp << ", \"rotation_kd\": " << control.rotation_kd
         << ", \"friction\": " << control.friction << ", \"min_normal_n\": " << control.min_normal
         << ", \"stance_kp\": " << control.stance_kp << ", \"stance_kd\": " << control.stance_kd
         << ", \"force_regularisation\": " << control.force_regularisation << "}";
  json << ", \"start_offset_m\": {\"x\": [0.21, 0.23], \"y\": [-0.02, 0.02]}},\n";
  json << "  \"expert\": {\"file\": \"" << expert_file.string() << "\", \"hash\": \"" << std::hex
       << expert_params.hash() << std::dec << "\"},\n";
  json << "  \"swing_durations\": {\"file\": \"" << o.swing_file.string() << "\", \"flat_s\": " << default_swing
       << ", \"table_5_2_s\": " << swing_of("rocks") << "},\n";
  json << "  \"flat_baseline\": ";
  write_runs_summary(json, flat);
  json << ",\n  \"table_5_2\": {\"terrain\": {\"class\": \"rocks\", \"split\": \"" << split_name
       << "\", \"seed\": " << seed_base + 5201
       << "},\n    \"seed\": {\"features_only\": {\"success_rate\": 0.476, "
          "\"slip_mm\": [24.8, 5.9]}, \"templates_only\": {\"success_rate\": 0.762, \"slip_mm\": [20.2, 5.1]}, "
          "\"templates_features\": {\"success_rate\": 1.0, \"slip_mm\": [17.3, 3.3]}, \"flat_slip_mm\": [13.4, 0.4]}";
  for (const char* m : methods) {
    json << ",\n    \"" << m << "\": ";
    write_runs_summary(json, table2[m]);
  }
  json << "},\n  \"table_5_3\": {";
  const std::map<std::string, double> seed_speed = {
      {"gap", 10.7}, {"barrier", 12.1},    {"rocks", 5.2},       {"sloped_rocks", 7.9}, {"round_rocks", 10.0},
      {"logs", 7.8}, {"large_steps", 7.2}, {"wavy_dunes", 10.2}, {"small_steps", 10.9}, {"mixed_steps", 7.9}};
  bool first = true;
  for (auto c : o.classes) {
    const std::string n = terrains::name(c);
    const std::vector<Run>& runs = table3[n];
    int ok = 0;
    std::vector<double> best_two;
    for (int t = 0; t < terrains_per_class; ++t) {
      std::vector<double> v;
      for (int k = 0; k < trials; ++k) {
        const Run& r = runs[std::size_t(trials * t + k)];
        ok += r.walk.success();
        v.push_back(r.walk.success() ? 100.0 * r.walk.speed() : 0.0);
      }
      std::sort(v.rbegin(), v.rend());
      best_two.push_back(v.size() >= 2 ? 0.5 * (v[0] + v[1]) : v[0]);
    }
    const std::vector<double> slip = pooled(runs, false);
    json << (first ? "\n    \"" : ",\n    \"") << n << "\": {\"terrains\": " << terrains_per_class
         << ", \"trials\": " << trials << ", \"successes\": " << ok << ", \"speed_best_two_cm_s\": " << mean(best_two)
         << ", \"speed_best_two_per_terrain_cm_s\": [";
    for (std::size_t t = 0; t < best_two.size(); ++t) json << (t ? ", " : "") << best_two[t];
    json << "], \"slip_mm\": " << mean(slip) << ", \"largest_obstacle_m\": " << largest[n]
         << ", \"seed_speed_cm_s\": " << seed_speed.at(n) << ", \"swing_duration_s\": " << swing_of(n)
         << ", \"mean_distance_m\": ";
    std::vector<double> d;
    for (const Run& r : runs) d.push_back(r.walk.distance);
    json << mean(d) << ", \"outcomes\": [";  // terrain-major, trial-minor
    for (std::size_t k = 0; k < runs.size(); ++k)
      json << (k ? ", " : "") << "{\"outcome\": \"" << runs[k].walk.outcome
           << "\", \"distance_m\": " << runs[k].walk.distance << "}";
    json << "]}";
    first = false;
  }
  json << "\n  },\n  \"realtime\": {\"simulated_s\": " << sim_s << ", \"run_wall_s\": " << run_wall
       << ", \"real_time_factor_with_planning\": " << (run_wall > 0 ? sim_s / run_wall : 0.0)
       << ", \"planning_ms_per_step\": {\"mean\": " << mean(plan_ms) << ", \"p95\": " << p95(plan_ms)
       << "}, \"planning_over_swing_p95\": " << p95(plan_over_swing) << ", \"wall_s\": " << wall
       << ", \"threads\": " << o.threads << "}\n}\n";
  // Snapshots: the flat baseline's first run and the farthest templates + features run of Table 5.2.
  {
    std::ofstream traces(o.out / "walk_traces.json");
    traces.precision(5);
    const std::vector<Run>& t2 = table2.at("templates_features");
    const auto far = std::max_element(t2.begin(), t2.end(), [](const Run& a, const Run& b) {
      return a.walk.distance < b.walk.distance;  // the first of equals: deterministic
    });
    traces << "{\"runs\": [";
    write_trace(traces, "flat baseline, run 0", flat.front(), flat_course);
    traces << ",\n  ";
    write_trace(traces, "Table 5.2, templates + features, run " + std::to_string(far - t2.begin()), *far,
                table2_course);
    traces << "]}\n";
    write_viewer_scene(o.out / "viewer_littledog_flat.json", "LittleDog, flat baseline, run 0", o, flat.front(),
                       flat_course);
    write_viewer_scene(o.out / "viewer_littledog_rocks.json",
                       "LittleDog, Table 5.2 rocks, templates + features, run " + std::to_string(far - t2.begin()), o,
                       *far, table2_course);
  }
  if (o.traces) {  // every table run, for diagnosing its failures (the JSON above summarises them)
    const std::filesystem::path dir = o.out / "traces";
    std::filesystem::create_directories(dir);
    const auto write = [&](const std::string& file, const std::string& name, const Run& r,
                           const terrains::Course& course) {
      std::ofstream out(dir / file);
      out.precision(5);
      write_trace(out, name, r, course);
      out << "\n";
    };
    for (const char* m : methods)
      for (int k = 0; k < o.runs; ++k)
        write(std::string("table_5_2_") + m + "_" + std::to_string(k) + ".json",
              std::string("Table 5.2, ") + m + ", run " + std::to_string(k), table2.at(m)[std::size_t(k)],
              table2_course);
    for (auto c : o.classes)
      for (int t = 0; t < terrains_per_class; ++t) {
        const terrains::Course course =
            terrains::make_course(c, c, o.split, seed_base + 5300 + 10 * static_cast<std::uint64_t>(c) + t);
        for (int k = 0; k < trials; ++k)
          write("table_5_3_" + terrains::name(c) + "_" + std::to_string(t) + "_" + std::to_string(k) + ".json",
                "Table 5.3, " + terrains::name(c) + ", terrain " + std::to_string(t) + ", trial " + std::to_string(k),
                table3.at(terrains::name(c))[std::size_t(trials * t + k)], course);
      }
  }
  std::cout << "flat: " << flat.size() << " runs; Table 5.2 (" << o.runs << " runs, " << split_name << " rocks):";
  for (const char* m : methods) {
    int ok = 0;
    for (const Run& r : table2[m]) ok += r.walk.success();
    const std::vector<double> slip = pooled(table2[m], false);
    std::cout << "\n  " << m << ": " << ok << "/" << o.runs << " successes, slip " << mean(slip) << " +- " << sd(slip)
              << " mm";
  }
  std::cout << "\nTable 5.3 (" << terrains_per_class << " terrains x " << trials << " trials, best 2):";
  for (auto c : o.classes) {
    int ok = 0;
    for (const Run& r : table3[terrains::name(c)]) ok += r.walk.success();
    std::cout << "\n  " << terrains::name(c) << ": " << ok << "/" << terrains_per_class * trials << " crossed";
  }
  std::cout << "\nsimulated " << sim_s << " s in " << run_wall << " s of run time (" << sim_s / std::max(1e-9, run_wall)
            << "x real time with planning), " << wall << " s wall on " << o.threads << " threads; wrote "
            << (o.out / "locomotion.json") << " and " << (o.out / "walk_traces.json") << "\n";
  return 0;
}
