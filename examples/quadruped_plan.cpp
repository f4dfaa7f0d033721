// The seed's quadruped planner (sec 5.3) walking LittleDog kinematically over a course of one
// terrain class (flat start, two modules of the class, flat goal): per trial the reward map
// and the body path, per footstep the next four footholds, the ZMP body trajectory and the
// next swing, replanned from the state the last step left; the feet land where planned.
//
//   motif_quadruped_plan [--out DIR] [--terrain CLASS] [--seed S]
//                        [--scorer hand|expert|learned] [--model FILE] [--footsteps greedy|ara] [--max-steps N]
//
// CLASS as Table 5.3 names it (rocks, sloped_rocks, gap, ...; default rocks); S below
// 1,000,000 is a training terrain, from it a held-out one. Writes DIR/plan.json;
// examples/plot_quadruped_plan.py DIR draws the top view and the stage timings. The learned
// scorer reads the model motif_foothold_learning writes (DIR/foothold_model.txt; --model);
// the expert scorer its calibrated expert (DIR/foothold_expert.txt; --model, else the defaults).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <motif/locomotion/foothold_model.hpp>
#include <motif/planning/quadruped_planner.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "foothold_expert.hpp"
#include "terrain_classes.hpp"

namespace {

using motif::Index;
using motif::Leg;

struct Options {
  std::filesystem::path out = "out";
  std::string terrain = "rocks", scorer = "hand", model, footsteps = "greedy";
  std::uint64_t seed = 1;
  int max_steps = 80;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "motif_quadruped_plan: " << why
            << "\nusage: motif_quadruped_plan [--out DIR] [--terrain CLASS] [--seed S] [--scorer hand|expert|learned] "
               "[--model FILE] [--footsteps greedy|ara] [--max-steps N]\n";
  std::exit(2);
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
    } else if (a == "--terrain") {
      o.terrain = value();
    } else if (a == "--seed") {
      o.seed = std::stoull(value());
    } else if (a == "--scorer") {
      o.scorer = value();
      if (o.scorer != "hand" && o.scorer != "expert" && o.scorer != "learned")
        usage("--scorer must be hand, expert or learned");
    } else if (a == "--model") {
      o.model = value();
    } else if (a == "--footsteps") {
      o.footsteps = value();
      if (o.footsteps != "greedy" && o.footsteps != "ara") usage("--footsteps must be greedy or ara");
    } else if (a == "--max-steps") {
      o.max_steps = std::stoi(value());
      if (o.max_steps < 1) usage("--max-steps must be at least 1");
    } else {
      usage("unknown argument " + a);
    }
  }
  if (o.scorer == "learned" && o.model.empty())
    usage("--scorer learned needs --model FILE (motif_foothold_learning's)");
  return o;
}

terrains::TerrainClass class_named(const std::string& n) {
  for (auto c : terrains::rough_classes)
    if (terrains::name(c) == n) return c;
  if (n == "flat") return terrains::TerrainClass::Flat;
  usage("unknown terrain class " + n);
}

// The lowest clearance of the swing foot's sphere over the terrain under it (every 10 ms).
double swing_clearance(const motif::HeightMap& map, const motif::SwingPath& swing) {
  const double r = motif::LittleDog::foot_radius;
  double worst = std::numeric_limits<double>::infinity();
  const auto samples = swing.sample(0.01);
  for (std::size_t k = 1; k + 1 < samples.size(); ++k) {  // the ends stand on the ground
    const Eigen::Vector3d& p = samples[k];
    double top = -std::numeric_limits<double>::infinity();
    for (int i = -5; i <= 5; ++i)
      for (int j = -5; j <= 5; ++j) {
        const Eigen::Vector2d d(0.002 * i, 0.002 * j);
        if (d.norm() > r) continue;
        top = std::max(top, map.height(p.head<2>() + d) + std::sqrt(r * r - d.squaredNorm()) - r);
      }
    worst = std::min(worst, p.z() - r - top);
  }
  return worst;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(double(v.size() - 1), std::ceil(q * double(v.size())) - 1))];
}

template <class Scorer>
int run(const Options& o, Scorer scorer, const std::string& scorer_json) {
  const terrains::TerrainClass cls = class_named(o.terrain);
  const terrains::Split split =
      o.seed < terrains::held_out_seed_base ? terrains::Split::Training : terrains::Split::HeldOut;
  const terrains::Course course = terrains::make_course(cls, cls, split, o.seed);
  const auto t_map = std::chrono::steady_clock::now();
  const motif::HeightMap map = motif::rasterise(course.scene, course.area, 0.001);
  const double map_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_map).count();
  const motif::LittleDog dog = motif::robots::littledog();
  motif::QuadrupedPlannerParameters params;
  params.body.end_weight = 20.0;
  if (o.footsteps == "ara") params.footstep_method = motif::FootstepMethod::AraStar;
  motif::QuadrupedPlanner<Scorer> planner(dog, std::move(scorer), params);
  motif::WalkState state;
  state.feet = motif::stance_footholds(dog, map, {0.22, 0.0});
  state.next = Leg::LeftHind;
  // Start-up: the body shifts over the first support triangle's centroid (the walk's only
  // four-leg phase), at rest.
  const auto first = motif::detail::support_without(state.feet, state.next);
  state.body.position = (first[0] + first[1] + first[2]) / 3.0;
  const Eigen::Vector2d goal(course.area.max().x() - 0.25, 0.0);
  const motif::Status prep = planner.prepare(map, course.area, state.feet, goal);
  std::cout << "terrain " << o.terrain << " (" << (split == terrains::Split::Training ? "training" : "held-out")
            << ", seed " << o.seed << "), scorer " << o.scorer << ": reward map "
            << planner.preparation().rewards.rows() << " x " << planner.preparation().rewards.cols() << " in "
            << planner.preparation().reward_seconds << " s, body path " << planner.preparation().path.path.size()
            << " cells in " << planner.preparation().path_seconds * 1000 << " ms (" << motif::to_string(prep) << ")\n";
  std::ofstream json(o.out / "plan.json");
  json.precision(9);
  json << "{\n  \"terrain\": \"" << o.terrain << "\", \"split\": \""
       << (split == terrains::Split::Training ? "training" : "held_out") << "\", \"seed\": " << o.seed
       << ", \"scorer\": " << scorer_json << ",\n  \"setup\": {\"swing_duration_s\": " << params.swing_duration
       << ", \"zmp_margin_m\": " << params.body.margin << ", \"zmp_transition_s\": " << params.body.transition
       << ", \"com_height_m\": " << params.body.com_height
       << ", \"samples_per_phase\": " << params.body.samples_per_phase
       << ", \"swing_clearance_m\": " << params.swing.clearance
       << ", \"map_resolution_m\": 0.001, \"reward_resolution_m\": " << params.reward_resolution
       << ", \"footsteps\": \"" << o.footsteps << "\", \"ara\": {\"lookahead_m\": " << params.footstep_search.lookahead
       << ", \"branching\": " << params.footstep_search.branching
       << ", \"first_inflation\": " << params.footstep_search.search.inflation
       << ", \"time_budget_s\": " << params.footstep_search.search.time_budget << "}"
       << ", \"path_cell_m\": " << params.path.cell << ", \"kinematic\": true},\n";
  json << "  \"preparation\": {\"map_s\": " << map_seconds
       << ", \"reward_map_s\": " << planner.preparation().reward_seconds
       << ", \"body_path_s\": " << planner.preparation().path_seconds
       << ", \"distance_field_s\": " << planner.preparation().field_seconds << ", \"status\": \""
       << motif::to_string(prep) << "\"},\n";
  json << "  \"body_path\": [";
  const auto& path = planner.preparation().path.path;
  for (std::size_t k = 0; k < path.size(); ++k)
    json << (k ? ", " : "") << "[" << path[k].x() << ", " << path[k].y() << "]";
  json << "],\n  \"steps\": [";
  std::vector<double> total_ms, fs_ms, body_ms, swing_ms, chomp_ms;
  int infeasible = 0, colliding = 0, steps = 0, legs_colliding_before = 0, legs_colliding_after = 0,
      chomp_unreachable = 0, end_contact = 0, free_ends_colliding_after = 0;
  double planned_time = 0.0, min_margin = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> cog, zmp;
  const Eigen::Vector2d start_centroid = motif::feet_centroid(state.feet);
  std::string outcome = "max_steps";
  if (prep != motif::Status::Converged) outcome = "no_body_path";
  while (prep == motif::Status::Converged && steps < o.max_steps) {
    const motif::StepPlan plan = planner.plan_step(state);
    if (plan.status != motif::Status::Converged) {
      ++infeasible;
      outcome = plan.footsteps.status != motif::Status::Converged ? "no_footholds" : "body_qp_infeasible";
      for (const auto& ph : plan.phases) {
        const double ir = motif::detail::inradius(ph.support[0], ph.support[1], ph.support[2]);
        const auto h = motif::support_half_planes(ph.support, 0.0);
        double m = 1e9;
        for (const auto& [n, off] : h) m = std::min(m, off - n.dot(state.body.position));
        std::cerr << "phase in-radius " << ir * 1000 << " mm, start COG margin " << m * 1000 << " mm, v "
                  << state.body.velocity.transpose() << "\n";
      }
      break;
    }
    const auto& s = plan.footsteps.steps.front();
    const double clearance = swing_clearance(map, plan.swing);
    colliding += clearance < 0.0;
    // The whole swing leg (shin capsule and foot sphere), exactly against the 1 mm map, over
    // the inner waypoints, before and after CHOMP; and at the two fixed end configurations
    // (lift-off, touch-down), which CHOMP cannot move.
    const bool chomped = plan.chomp.status != motif::Status::Infeasible && plan.chomp.status != motif::Status::NotRun;
    const auto& xa = plan.chomp.trajectory;
    const double leg_before = chomped ? motif::swing_clearance(dog, map, plan.swing_task, plan.chomp.initial) : 0.0;
    const double leg_after = chomped ? motif::swing_clearance(dog, map, plan.swing_task, xa) : 0.0;
    const auto column_clearance = [&](motif::Index t) {
      const Eigen::Vector4d q = xa.block<4, 1>(4, t).normalized();
      const Eigen::Vector3d base(plan.swing_task.body_xy(0, t), plan.swing_task.body_xy(1, t),
                                 motif::swing_row::height_unit * xa(3, t));
      return motif::leg_terrain_clearance(dog, map, s.leg, base,
                                          Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix(),
                                          Eigen::Vector3d(xa.block<3, 1>(0, t)));
    };
    const double lift_off_clearance = chomped ? column_clearance(0) : 0.0;
    const double touch_down_clearance = chomped ? column_clearance(xa.cols() - 1) : 0.0;
    const double ends = std::min(lift_off_clearance, touch_down_clearance);
    chomp_unreachable += !chomped;
    legs_colliding_before += chomped && leg_before < 0.0;
    legs_colliding_after += !chomped || leg_after < 0.0;
    end_contact += chomped && ends < -0.001;  // the foot stands on the map: 1 mm, its resolution
    free_ends_colliding_after += chomped && ends >= -0.001 && leg_after < 0.0;
    min_margin = std::min(min_margin, plan.min_zmp_margin);
    const double T = plan.phases.front().duration;
    for (double t = 0.0; t < T; t += 0.01) {
      cog.push_back(plan.body.trajectory.at(t).position);
      zmp.push_back(plan.body.trajectory.zmp(t));
    }
    planned_time += T;
    total_ms.push_back(1000 * plan.seconds.total);
    fs_ms.push_back(1000 * plan.seconds.footsteps);
    body_ms.push_back(1000 * plan.seconds.body);
    swing_ms.push_back(1000 * plan.seconds.swing);
    chomp_ms.push_back(1000 * plan.seconds.chomp);
    json << (steps ? ",\n    " : "\n    ") << "{\"leg\": \"" << motif::robots::leg_name(s.leg) << "\", \"foothold\": ["
         << s.foothold.x() << ", " << s.foothold.y() << ", " << s.foothold.z() << "], \"reward\": " << s.reward
         << ", \"candidates\": " << s.candidates << ", \"unreachable\": " << s.unreachable
         << ", \"pose\": {\"z\": " << s.pose.position.z() << ", \"roll\": " << s.pose.roll
         << ", \"pitch\": " << s.pose.pitch << ", \"yaw\": " << s.pose.yaw
         << "}, \"fine_pose\": {\"z\": " << plan.touch_down.position.z() << ", \"roll\": " << plan.touch_down.roll
         << ", \"pitch\": " << plan.touch_down.pitch << ", \"yaw\": " << plan.touch_down.yaw
         << ", \"cost\": " << plan.touch_down.cost << ", \"coarse_cost\": " << s.pose.cost << "}, \"swing_s\": " << T
         << ", \"lengthened\": " << plan.lengthened << ", \"min_zmp_margin_m\": " << plan.min_zmp_margin
         << ", \"qp_iterations\": " << plan.body.qp_iterations << ", \"swing_clearance_m\": " << clearance
         << ", \"swing_waypoints\": " << plan.swing.waypoints.size() << ", \"chomp\": {\"status\": \""
         << motif::to_string(plan.chomp.status) << "\", \"iterations\": " << plan.chomp.iterations
         << ", \"ms\": " << chomp_ms.back() << ", \"leg_clearance_before_m\": " << leg_before
         << ", \"leg_clearance_after_m\": " << leg_after << ", \"end_configurations_clearance_m\": " << ends
         << ", \"lift_off_clearance_m\": " << lift_off_clearance
         << ", \"touch_down_clearance_m\": " << touch_down_clearance
         << ", \"collision_free_after\": " << (chomped && leg_after >= 0.0 ? "true" : "false")
         << ", \"foot_before\": [";
    // The foot centre and the knee every waypoint before and after CHOMP, for the side view.
    const auto leg_points = [&](const motif::Trajectory<8>& x, bool knee) {
      std::string out;
      for (motif::Index t = 0; chomped && t < x.cols(); ++t) {
        const Eigen::Vector4d q = x.block<4, 1>(4, t).normalized();
        const Eigen::Matrix3d r = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
        const Eigen::Vector3d base(plan.swing_task.body_xy(0, t), plan.swing_task.body_xy(1, t),
                                   motif::swing_row::height_unit * x(3, t));
        motif::ChainData<3> d;
        motif::forward_kinematics(dog.chain(s.leg), Eigen::Vector3d(x.block<3, 1>(0, t)), d);
        const Eigen::Vector3d local =
            knee ? d.origin[2] : Eigen::Vector3d(d.rotation[2] * dog.foot[std::size_t(s.leg)] + d.origin[2]);
        const Eigen::Vector3d p = base + r * local;
        out += (t ? ", [" : "[") + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
               "]";
      }
      return out;
    };
    json << leg_points(plan.chomp.initial, false) << "], \"foot_after\": [" << leg_points(xa, false)
         << "], \"knee_before\": [" << leg_points(plan.chomp.initial, true) << "], \"knee_after\": ["
         << leg_points(xa, true) << "], \"terrain_profile\": [";
    // The terrain along the swing's line (every 2 mm, the highest point within 2 cm across),
    // for the side view: [distance along, height].
    {
      const Eigen::Vector2d a0 = state.feet[std::size_t(s.leg)].head<2>(), b0 = s.foothold.head<2>();
      const double len = (b0 - a0).norm();
      const Eigen::Vector2d u = len > 0 ? Eigen::Vector2d((b0 - a0) / len) : Eigen::Vector2d(1, 0), n(-u.y(), u.x());
      for (int k = -10; k <= static_cast<int>(len / 0.002) + 10; ++k) {
        double top = -1e9;
        for (int j = -10; j <= 10; ++j) top = std::max(top, map.height(a0 + 0.002 * k * u + 0.002 * j * n));
        json << (k > -10 ? ", [" : "[") << 0.002 * k << ", " << top << "]";
      }
    }
    json << "]}, \"support\": [";
    for (int k = 0; k < 3; ++k)
      json << (k ? ", " : "") << "[" << plan.phases.front().support[std::size_t(k)].x() << ", "
           << plan.phases.front().support[std::size_t(k)].y() << "]";
    json << "], \"ms\": {\"footsteps\": " << fs_ms.back() << ", \"body\": " << body_ms.back()
         << ", \"swing\": " << swing_ms.back() << ", \"chomp\": " << chomp_ms.back()
         << ", \"total\": " << total_ms.back() << "}, \"ara_solutions\": [";
    for (std::size_t k = 0; k < plan.footstep_solutions.size(); ++k) {
      const auto& sol = plan.footstep_solutions[k];
      json << (k ? ", " : "") << "{\"s\": " << sol.seconds << ", \"cost\": " << sol.cost
           << ", \"inflation\": " << sol.inflation << ", \"bound\": " << sol.bound
           << ", \"expansions\": " << sol.expansions << "}";
    }
    json << "]}";
    state = motif::QuadrupedPlanner<Scorer>::advance(state, plan);
    ++steps;
    if (motif::feet_centroid(state.feet).x() >= goal.x() - 0.05) {
      outcome = "goal";
      break;
    }
  }
  const double distance = motif::feet_centroid(state.feet).x() - start_centroid.x();
  const double mean_ms =
      total_ms.empty() ? 0.0 : std::accumulate(total_ms.begin(), total_ms.end(), 0.0) / total_ms.size();
  json << "\n  ],\n  \"cog\": [";
  for (std::size_t k = 0; k < cog.size(); ++k)
    json << (k ? ", " : "") << "[" << cog[k].x() << ", " << cog[k].y() << "]";
  json << "],\n  \"zmp\": [";
  for (std::size_t k = 0; k < zmp.size(); ++k)
    json << (k ? ", " : "") << "[" << zmp[k].x() << ", " << zmp[k].y() << "]";
  json << "],\n  \"summary\": {\"outcome\": \"" << outcome << "\", \"steps\": " << steps
       << ", \"planning_ms_per_step\": {\"mean\": " << mean_ms << ", \"p95\": " << percentile(total_ms, 0.95)
       << ", \"max\": " << (total_ms.empty() ? 0.0 : *std::max_element(total_ms.begin(), total_ms.end()))
       << "}, \"stage_ms_p95\": {\"footsteps\": " << percentile(fs_ms, 0.95)
       << ", \"body\": " << percentile(body_ms, 0.95) << ", \"swing\": " << percentile(swing_ms, 0.95)
       << ", \"chomp\": " << percentile(chomp_ms, 0.95)
       << "}, \"min_zmp_margin_m\": " << (std::isfinite(min_margin) ? min_margin : 0.0)
       << ", \"swings_colliding\": " << colliding
       << ", \"swing_legs_colliding_before_chomp\": " << legs_colliding_before
       << ", \"swings_colliding_after_chomp\": " << legs_colliding_after
       << ", \"swings_with_an_end_configuration_in_contact\": " << end_contact
       << ", \"swings_with_free_ends_colliding_after_chomp\": " << free_ends_colliding_after
       << ", \"swings_without_chomp_end_configuration\": " << chomp_unreachable
       << ", \"infeasible_qps\": " << infeasible << ", \"distance_m\": " << distance
       << ", \"planned_speed_m_s\": " << (planned_time > 0.0 ? distance / planned_time : 0.0) << "},\n";
  // The reward map of the left front leg, every 2 cm, for the top view.
  const auto& rw = planner.preparation().rewards;
  json << "  \"reward_map\": {\"leg\": \"LF\", \"origin\": [" << rw.origin.x() << ", " << rw.origin.y()
       << "], \"step\": " << 2 * rw.resolution << ", \"values\": [";
  for (Index i = 0; i < rw.rows(); i += 2) {
    json << (i ? ",\n    [" : "\n    [");
    for (Index j = 0; j < rw.cols(); j += 2) {
      const double v = rw.reward[0](i, j);
      json << (j ? ", " : "") << (std::isfinite(v) ? v : -1e9);
    }
    json << "]";
  }
  json << "]}\n}\n";
  std::cout << outcome << " after " << steps << " steps, " << distance << " m; planning per step mean " << mean_ms
            << " ms, p95 " << percentile(total_ms, 0.95) << " ms; min ZMP margin " << min_margin * 1000
            << " mm; foot paths colliding before CHOMP " << colliding << "; swing legs colliding before CHOMP "
            << legs_colliding_before << ", after " << legs_colliding_after << " of " << steps << " (" << end_contact
            << " with an end configuration in contact; " << free_ends_colliding_after << " with free ends); CHOMP p95 "
            << percentile(chomp_ms, 0.95) << " ms; wrote " << (o.out / "plan.json") << "\n";
  return outcome == "goal" ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.out);
  if (o.scorer == "expert") {
    // --model: the calibrated expert (motif_foothold_learning's foothold_expert.txt); else the defaults.
    foothold_expert::Parameters p;
    if (!o.model.empty()) {
      std::ifstream in(o.model);
      if (!in) usage("cannot read the expert " + o.model);
      p = foothold_expert::Parameters::load(in);
    }
    return run(o, foothold_expert::Scorer(p), "{\"name\": \"expert\", \"hash\": " + std::to_string(p.hash()) + "}");
  }
  if (o.scorer == "learned") {
    std::ifstream in(o.model);
    if (!in) usage("cannot read the model " + o.model);
    motif::LinearFootholdScorer model = motif::load_foothold_model(in);
    const std::string about = "{\"name\": \"learned\", \"model\": \"" + o.model +
                              "\", \"templates\": " + std::to_string(model.library().size()) + "}";
    return run(o, std::move(model), about);
  }
  return run(o, motif::LinearFootholdScorer::hand_tuned(), "{\"name\": \"hand\"}");
}
