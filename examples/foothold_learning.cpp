// Foothold ranking learned from an expert's choices (seed sec 5.4, Table 5.1): the synthetic
// expert (examples/foothold_expert.hpp, its slip rule calibrated on training terrains against
// a MuJoCo probe and then frozen) walks LittleDog over training courses; where a scripted
// walker's choice would be clearly worse, the choice and its candidate set F are a
// demonstration. Three models are learned per leg pair (front, hind) by L1-regularised
// logistic regression on the pairwise differences (eq 5.5), lambda by cross-validation with
// folds by demonstration: pose + terrain features, pose + templates, pose + terrain features +
// templates; then ranked on held-out courses (held-out classes' ranges and seeds, untouched
// before this run).
//
//   motif_foothold_learning [--out DIR] [--demos N] [--seed S] [--threads T] [--quick] [--lambda-path]
//
// Writes DIR/foothold_learning.json (plot with examples/plot_foothold_learning.py).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <motif/core/executor.hpp>
#include <motif/locomotion/foothold_features.hpp>
#include <motif/locomotion/foothold_model.hpp>
#include <motif/locomotion/foothold_ranking.hpp>
#include <numeric>
#include <optional>
#include <sstream>
#include <type_traits>

#include "foot_slip_probe.hpp"
#include "foothold_expert.hpp"
#include "terrain_classes.hpp"

namespace {

using motif::Index;
using motif::Leg;

struct Options {
  std::filesystem::path out = "out";
  int demos = 800;
  std::uint64_t seed = 1;
  int threads = 1;
  bool quick = false;
  bool lambda_path = false;  // the learning curve also scored along the whole lambda grid
  int curve_orders = 1;      // the learning curve over this many nested orders (order 0 always)
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "motif_foothold_learning: " << why
            << "\nusage: motif_foothold_learning [--out DIR] [--demos N] [--seed S] [--threads T] [--quick] "
               "[--lambda-path] [--curve-orders N]\n";
  std::exit(2);
}

int positive_int(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || v < 1 || v > 1000000)
    usage(flag + " needs a positive integer, not '" + s + "'");
  return static_cast<int>(v);
}

Options parse(int argc, char** argv) {
  Options o;
  bool demos_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--out") {
      o.out = value();
    } else if (a == "--demos") {
      o.demos = positive_int(a, value());
      demos_given = true;
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(positive_int(a, value()));
    } else if (a == "--threads") {
      o.threads = positive_int(a, value());
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--lambda-path") {
      o.lambda_path = true;
    } else if (a == "--curve-orders") {
      o.curve_orders = positive_int(a, value());
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  if (o.quick && !demos_given) o.demos = 60;
  if (o.demos < 20) usage("--demos needs at least 20 (5 folds per leg pair)");
  return o;
}

// ------------------------------------------------------------------------------------
// The set-up (this project's choices where the seed is silent; all in the JSON).
constexpr double heading = 0.0;                           // courses run along +x
const motif::CandidateGrid grid{0.0, 0.15, 0.05, 0.025};  // 7 x 5 candidates around the swinging foot
constexpr double nominal_stride = 0.06;                   // the scripted walker steps this far ahead
constexpr double start_x = 0.22, goal_x = 2.0;            // body centroid: start on module 0, stop in module 3
constexpr int max_steps = 160;
constexpr int library_small = 316, library_medium = 315, library_large = 315;  // 946, the seed's count
constexpr int folds = 5;
constexpr int held_out_courses = 20;  // each held-out class pair four times

bool is_front(Leg l) {
  return motif::LittleDog::front(l) > 0.0;
}

// Course k of a split: two rough modules, seed from the split's range. Training courses
// cycle through every ordered pair of classes; held-out courses take the classes two by two,
// so that any five of them hold all ten classes.
terrains::Course course_of(terrains::Split split, int k, std::uint64_t seed) {
  const auto& rc = terrains::rough_classes;
  const std::size_t n = rc.size(), u = static_cast<std::size_t>(k);
  const bool train = split == terrains::Split::Training;
  const std::size_t a = train ? u % n : (2 * u) % n, b = train ? (a + 1 + u / n) % n : (2 * u + 1) % n;
  const std::uint64_t s = (train ? 1 : terrains::held_out_seed_base) + seed * 1000 + static_cast<std::uint64_t>(k);
  return terrains::make_course(rc[a], rc[b], split, s);
}

// The feet at the stance with the body centroid at (x, 0), on the map.
motif::FootSet stance_at(const motif::LittleDog& dog, const motif::HeightMap& map, double x) {
  motif::FootSet f;
  for (Leg l : motif::robots::all_legs) {
    const Eigen::Vector3d p = dog.foot_position(l, dog.stance(l));
    const Eigen::Vector2d xy(x + p.x(), p.y());
    f[static_cast<std::size_t>(l)] = Eigen::Vector3d(xy.x(), xy.y(), map.height(xy));
  }
  return f;
}

// One recorded choice: where, which leg, the candidates' positions and the expert's
// (noise-free) utilities; `chosen` is the noisy expert's pick.
struct Choice {
  int course = 0;
  motif::FootSet feet;
  Leg swing = Leg::LeftHind;
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> utility;
  Index chosen = 0, walker = 0;
  bool demonstration = false;  // the walker's pick is clearly worse
};

struct Walk {
  std::vector<Choice> choices;
  int steps = 0, stuck = 0, unreachable = 0, off_map = 0;
  bool reached_goal = false;
};

// The expert walks course `map` from the start; every step's choice is kept.
Walk walk(const motif::LittleDog& dog, const motif::HeightMap& map, int course, const foothold_expert::Parameters& ex,
          std::uint64_t seed, const motif::FootholdScales& scales, const motif::TemplateLibrary& empty) {
  Walk w;
  motif::FootSet feet = stance_at(dog, map, start_x);
  motif::Xoshiro256 rng = motif::rollout_stream(seed, 77, static_cast<std::uint64_t>(course));
  for (int step = 0; step < max_steps; ++step) {
    const Leg swing = motif::gait_order[static_cast<std::size_t>(step % 4)];
    const motif::CandidateSet set = motif::foothold_candidates(dog, map, feet, swing, heading, scales, empty, grid);
    w.unreachable += set.unreachable;
    w.off_map += set.off_map;
    ++w.steps;
    if (set.positions.empty()) {
      ++w.stuck;
      break;
    }
    Choice c;
    c.course = course;
    c.feet = feet;
    c.swing = swing;
    c.positions = set.positions;
    double best = -std::numeric_limits<double>::infinity(), walker_distance = std::numeric_limits<double>::infinity();
    const Eigen::Vector2d nominal =
        feet[static_cast<std::size_t>(swing)].head<2>() + Eigen::Vector2d(nominal_stride, 0.0);
    for (std::size_t i = 0; i < set.positions.size(); ++i) {
      const double u =
          foothold_expert::judge(dog, map, feet, swing, set.positions[i], set.poses[i], heading, ex).utility;
      c.utility.push_back(u);
      const double noisy = u + ex.noise * foothold_expert::gumbel(rng);
      if (noisy > best) best = noisy, c.chosen = static_cast<Index>(i);
      const double dn = (set.positions[i].head<2>() - nominal).norm();
      if (dn < walker_distance) walker_distance = dn, c.walker = static_cast<Index>(i);
    }
    c.demonstration = c.utility[static_cast<std::size_t>(c.walker)] <
                      c.utility[static_cast<std::size_t>(c.chosen)] - ex.clearly_worse;
    feet[static_cast<std::size_t>(swing)] = set.positions[static_cast<std::size_t>(c.chosen)];
    w.choices.push_back(std::move(c));
    double cx = 0.0;
    for (const auto& f : feet) cx += 0.25 * f.x();
    if (cx > goal_x) {
      w.reached_goal = true;
      break;
    }
  }
  return w;
}

// ------------------------------------------------------------------------------------
// Calibration of the expert's slip rule against the probe, on training terrains only.
struct Calibration {
  // The candidate reaches of the slide slope (m); the calibration keeps the likeliest.
  static constexpr std::array<double, 7> reaches = {0.002, 0.003, 0.004, 0.005, 0.006, 0.008, 0.010};
  double slip_reach = 0.0, slip_tilt = 0.0, slip_width = 0.0, threshold = 0.003;
  double rank_correlation = 0.0, auc = 0.0;             // of the calibrated risk against the probe's slip
  std::array<double, reaches.size()> log_likelihood{};  // per reach, of the fit at that reach
  // The contact's own tilt as the only predictor (the rule before 2026-12-24), for comparison.
  double tilt_rank_correlation = 0.0, tilt_auc = 0.0, tilt_fit_a = 0.0, tilt_fit_b = 0.0;
  int probes = 0, slipped = 0;
  bool calibrated = false;          // false: no fit was usable and the defaults stand
  double fit_a = 0.0, fit_b = 0.0;  // P(slip) = 1 / (1 + exp(-(a + b slope)))
  double seconds = 0.0;
};

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {  // ties share their mean rank
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * double(i + j);
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / ra.size(),
               mb = std::accumulate(rb.begin(), rb.end(), 0.0) / rb.size();
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// The area under the ROC curve of `score` for the labels `y` (ties count half).
double roc_auc(const std::vector<double>& score, const std::vector<bool>& y) {
  double pairs = 0.0, won = 0.0;
  for (std::size_t i = 0; i < score.size(); ++i)
    for (std::size_t j = 0; j < score.size(); ++j)
      if (y[i] && !y[j]) pairs += 1.0, won += score[i] > score[j] ? 1.0 : score[i] == score[j] ? 0.5 : 0.0;
  return pairs > 0.0 ? won / pairs : 0.5;
}

// 1-D logistic regression of y on x (Newton's method): P(y) = 1 / (1 + exp(-(a + b x))).
// A small ridge keeps the fit finite where the two classes separate perfectly (a few probes).
struct LogisticFit {
  double a = 0.0, b = 0.0, log_likelihood = 0.0;
};
LogisticFit fit_logistic(const std::vector<double>& x, const std::vector<bool>& y) {
  constexpr double ridge = 1e-2;
  LogisticFit f;
  for (int it = 0; it < 100; ++it) {
    Eigen::Matrix2d h = ridge * Eigen::Matrix2d::Identity();
    Eigen::Vector2d g = ridge * Eigen::Vector2d(f.a, f.b);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double p = 1.0 / (1.0 + std::exp(-(f.a + f.b * x[i])));
      const Eigen::Vector2d v(1.0, x[i]);
      g += (p - (y[i] ? 1.0 : 0.0)) * v;
      h += p * (1 - p) * v * v.transpose();
    }
    const Eigen::Vector2d d = h.ldlt().solve(g);
    f.a -= d(0);
    f.b -= d(1);
    if (d.norm() < 1e-10) break;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double z = f.a + f.b * x[i];  // log(1 + e^-z) and log(1 + e^z), without overflow
    f.log_likelihood -= y[i] ? std::log1p(std::exp(-std::abs(z))) + std::max(-z, 0.0)
                             : std::log1p(std::exp(-std::abs(z))) + std::max(z, 0.0);
  }
  return f;
}

Calibration calibrate(foothold_expert::Parameters& ex, std::uint64_t seed, int probes) {
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal;
  foot_slip_probe::Probe probe;
  motif::Xoshiro256 rng = motif::rollout_stream(seed, 91, 0);
  std::vector<double> tilt, slip;
  std::vector<std::vector<double>> slope(Calibration::reaches.size());
  // Footholds on the rough training classes (their own seeds), stratified by the contact's
  // tilt: random points of a module are mostly flat, so up to probes / 16 are kept per 0.1 of
  // tan(tilt) in [0, 1.6). The side load points downhill: the worst case of a stance foot's push.
  constexpr int bins = 16;
  std::vector<int> per_bin(bins, 0);
  const int cap = std::max(1, probes / bins);
  for (int k = 0; k < 40 && static_cast<int>(tilt.size()) < probes; ++k) {
    const terrains::TerrainClass c =
        terrains::rough_classes[static_cast<std::size_t>(k) % terrains::rough_classes.size()];
    motif::TerrainScene scene;
    const auto region = terrains::module_region(0);
    terrains::add_module(scene, c, terrains::Split::Training, 500000 + seed * 1000 + static_cast<std::uint64_t>(k),
                         region);
    const motif::HeightMap map = motif::rasterise(scene, region, 0.001);
    const Eigen::AlignedBox2d window(region.min().array() + 0.03, region.max().array() - 0.03);
    for (int t = 0; t < 400; ++t) {
      const Eigen::Vector2d f(window.min().x() + rng.uniform() * window.sizes().x(),
                              window.min().y() + rng.uniform() * window.sizes().y());
      if (map.height(f) < scene.floor + 0.01) continue;                         // in a gap: nothing to stand on
      const Eigen::Vector2d g = foothold_expert::contact_normal_slope(map, f);  // points downhill
      const int bin = static_cast<int>(g.norm() * 10.0);
      if (bin >= bins || per_bin[static_cast<std::size_t>(bin)] >= cap) continue;
      ++per_bin[static_cast<std::size_t>(bin)];
      tilt.push_back(g.norm());
      for (std::size_t r = 0; r < Calibration::reaches.size(); ++r)
        slope[r].push_back(foothold_expert::slide_slope(map, f, Calibration::reaches[r]));
      slip.push_back(probe.slip(map, f, g.norm() > 0.0 ? std::atan2(g.y(), g.x()) : heading));
    }
  }
  cal.probes = static_cast<int>(tilt.size());
  std::vector<bool> slipped;
  for (double s : slip) slipped.push_back(s > cal.threshold), cal.slipped += s > cal.threshold;
  // A usable fit: slipping more likely on steeper slopes, its midpoint above zero (a midpoint
  // past the probed range is an extrapolation, but the shallow slope it comes with is measured).
  auto usable = [](const LogisticFit& f) { return f.b > 0.0 && -f.a / f.b > 0.0; };
  int best = -1;
  LogisticFit kept;
  for (std::size_t r = 0; r < Calibration::reaches.size(); ++r) {
    const LogisticFit f = fit_logistic(slope[r], slipped);
    cal.log_likelihood[r] = f.log_likelihood;
    if (usable(f) && (best < 0 || f.log_likelihood > kept.log_likelihood)) best = static_cast<int>(r), kept = f;
  }
  cal.calibrated = best >= 0;
  if (cal.calibrated) {
    cal.fit_a = kept.a;
    cal.fit_b = kept.b;
    cal.slip_reach = Calibration::reaches[static_cast<std::size_t>(best)];
    cal.slip_tilt = -kept.a / kept.b;
    cal.slip_width = 1.0 / kept.b;
    ex.slip_reach = cal.slip_reach;
    ex.slip_tilt = cal.slip_tilt;
    ex.slip_width = cal.slip_width;
  }
  // The rule's risk at each probe (uncalibrated: the default reach, one of the candidates).
  const auto at =
      static_cast<std::size_t>(std::find(Calibration::reaches.begin(), Calibration::reaches.end(), ex.slip_reach) -
                               Calibration::reaches.begin());
  if (at == Calibration::reaches.size()) throw std::logic_error("calibrate: the default slip reach is not a candidate");
  std::vector<double> risk;
  for (double v : slope[at]) risk.push_back(foothold_expert::slip_risk(v, ex));
  cal.rank_correlation = spearman(risk, slip);
  cal.auc = roc_auc(risk, slipped);
  const LogisticFit by_tilt = fit_logistic(tilt, slipped);
  cal.tilt_fit_a = by_tilt.a;
  cal.tilt_fit_b = by_tilt.b;
  std::vector<double> tilt_risk;
  for (double t : tilt) tilt_risk.push_back(1.0 / (1.0 + std::exp(-(by_tilt.a + by_tilt.b * t))));
  cal.tilt_rank_correlation = spearman(tilt_risk, slip);
  cal.tilt_auc = roc_auc(tilt_risk, slipped);
  cal.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return cal;
}

// ------------------------------------------------------------------------------------
// Models: which columns each sees.
struct Model {
  std::string name;
  bool terrain = false, templates = false;
};
const std::vector<Model> models = {
    {"features_only", true, false}, {"templates_only", false, true}, {"templates_features", true, true}};

std::vector<Index> columns_of(const Model& m, const motif::FootholdLayout& layout) {
  std::vector<Index> c;
  for (Index j = 0; j < motif::pose_feature_count; ++j) c.push_back(j);
  if (m.terrain)
    for (Index j = 0; j < motif::FootholdScales::terrain_feature_count; ++j)
      c.push_back(motif::FootholdLayout::terrain + j);
  if (m.templates)
    for (Index j = motif::FootholdLayout::templates; j < layout.size(); ++j) c.push_back(j);
  return c;
}

struct Fitted {
  motif::RankingCrossValidation cv;
  Eigen::VectorXd weights;  // in the full layout's columns (zero where the model sees none)
  Eigen::VectorXd scale;
  double seconds = 0.0;
  double cv_pair_error = 0.0, cv_top1 = 0.0;
  bool folds_by_course = false;
};

// The demonstrations restricted to `cols`, each column divided by its sd over the
// candidates (returned in `scale`; 1 where a column is constant).
std::vector<motif::FootholdDemonstration> scaled(const std::vector<motif::FootholdDemonstration>& full,
                                                 const std::vector<Index>& cols, Eigen::VectorXd& scale) {
  const Index f = static_cast<Index>(cols.size());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(f), sq = Eigen::VectorXd::Zero(f);
  double rows = 0;
  for (const auto& d : full)
    for (Index i = 0; i < d.candidates.rows(); ++i) {
      for (Index j = 0; j < f; ++j) {
        const double v = d.candidates(i, cols[static_cast<std::size_t>(j)]);
        mean(j) += v;
        sq(j) += v * v;
      }
      rows += 1;
    }
  mean /= rows;
  scale = (sq / rows - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt();
  for (Index j = 0; j < f; ++j)
    if (!(scale(j) > 1e-12)) scale(j) = 1.0;
  std::vector<motif::FootholdDemonstration> demos;
  for (const auto& d : full) {
    motif::FootholdDemonstration e;
    e.chosen = d.chosen;
    e.candidates.resize(d.candidates.rows(), f);
    for (Index j = 0; j < f; ++j) e.candidates.col(j) = d.candidates.col(cols[static_cast<std::size_t>(j)]) / scale(j);
    demos.push_back(std::move(e));
  }
  return demos;
}

// Demonstrations restricted to `cols`, each column divided by its sd over the training
// candidates (weights mapped back); lambda by cross-validation with folds by course (course
// c in fold c mod folds): successive demonstrations on one course see the same terrain, so
// folds by demonstration would let a fold's terrain leak into its training folds. Where a
// fold would be empty (a few demonstrations), folds by demonstration.
Fitted fit_model(const std::vector<motif::FootholdDemonstration>& full, const std::vector<int>& course,
                 const std::vector<Index>& cols, Index width) {
  const auto t0 = std::chrono::steady_clock::now();
  Fitted out;
  std::vector<int> fold_of;
  for (int c : course) fold_of.push_back(c % folds);
  for (int k = 0; k < folds; ++k)
    if (std::find(fold_of.begin(), fold_of.end(), k) == fold_of.end()) fold_of.clear();
  out.folds_by_course = !fold_of.empty();
  const Index f = static_cast<Index>(cols.size());
  const std::vector<motif::FootholdDemonstration> demos = scaled(full, cols, out.scale);
  out.cv = motif::cross_validate_ranking(demos, folds, motif::RankingSolver{}, 64.0, 1.0 / 256.0, fold_of);
  out.weights = Eigen::VectorXd::Zero(width);
  for (Index j = 0; j < f; ++j) out.weights(cols[static_cast<std::size_t>(j)]) = out.cv.fit.weights(j) / out.scale(j);
  const std::size_t best = static_cast<std::size_t>(
      std::find(out.cv.lambdas.begin(), out.cv.lambdas.end(), out.cv.lambda) - out.cv.lambdas.begin());
  out.cv_pair_error = out.cv.held_out_pair_error[best];
  out.cv_top1 = out.cv.held_out_top1[best];
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// Per held-out demonstration (both leg pairs, each ranked by its own weights): whether the
// expert's pick ranks first, the expert's regret, pairs right, and the course.
struct Outcomes {
  std::vector<double> hit, regret;
  std::vector<double> hit_noise_free;  // the model's pick is the noise-free expert's best
  std::vector<double> expert_best;     // the (noisy) expert's pick is its own noise-free best
  std::vector<Index> right, pairs;
  std::vector<int> course, pair;
};

// Appends the outcomes of leg pair `pair`'s demonstrations ranked by w.
void add_outcomes(Outcomes& out, const std::vector<motif::FootholdDemonstration>& demos,
                  const std::vector<const Choice*>& choices, const Eigen::VectorXd& w, int pair) {
  for (std::size_t d = 0; d < demos.size(); ++d) {
    const motif::FootholdDemonstration& e = demos[d];
    const Eigen::VectorXd s = e.candidates * w;
    Index beaten = 0, pick = 0;
    for (Index i = 0; i < s.size(); ++i)
      if (i != e.chosen) beaten += s(e.chosen) > s(i);
    s.maxCoeff(&pick);
    const auto& u = choices[d]->utility;
    const auto best = static_cast<Index>(std::max_element(u.begin(), u.end()) - u.begin());
    out.hit.push_back(beaten == s.size() - 1 ? 1.0 : 0.0);
    out.regret.push_back(u[static_cast<std::size_t>(best)] - u[static_cast<std::size_t>(pick)]);
    out.hit_noise_free.push_back(pick == best ? 1.0 : 0.0);
    out.expert_best.push_back(e.chosen == best ? 1.0 : 0.0);
    out.pair.push_back(pair);
    out.right.push_back(beaten);
    out.pairs.push_back(s.size() - 1);
    out.course.push_back(choices[d]->course);
  }
}

Outcomes pooled_outcomes(const std::vector<motif::FootholdDemonstration> (&demos)[2],
                         const std::vector<const Choice*> (&choices)[2], const Eigen::VectorXd& front,
                         const Eigen::VectorXd& hind) {
  Outcomes out;
  add_outcomes(out, demos[0], choices[0], front, 0);
  add_outcomes(out, demos[1], choices[1], hind, 1);
  return out;
}

struct Summary {
  double top1 = 0.0, pair_accuracy = 0.0, regret = 0.0, top1_noise_free = 0.0, expert_best = 0.0;
  int demonstrations = 0;
};

// Over the demonstrations of `courses` (every course if empty) and of leg pair `pair` (both if -1).
Summary summarise(const Outcomes& out, const std::vector<int>& courses, int pair = -1) {
  Summary s;
  Index right = 0, pairs = 0;
  for (std::size_t d = 0; d < out.hit.size(); ++d) {
    if (!courses.empty() && std::find(courses.begin(), courses.end(), out.course[d]) == courses.end()) continue;
    if (pair >= 0 && out.pair[d] != pair) continue;
    s.top1 += out.hit[d];
    s.top1_noise_free += out.hit_noise_free[d];
    s.expert_best += out.expert_best[d];
    s.regret += out.regret[d];
    right += out.right[d];
    pairs += out.pairs[d];
    ++s.demonstrations;
  }
  if (s.demonstrations) {
    const double n = s.demonstrations;
    s.top1 /= n, s.regret /= n, s.top1_noise_free /= n, s.expert_best /= n;
  }
  s.pair_accuracy = pairs ? static_cast<double>(right) / static_cast<double>(pairs) : 0.0;
  return s;
}

// Held-out quality of one leg pair's weights in the expert's terms: top-1 against the
// expert's pick, pair accuracy, and the expert's regret (its best noise-free utility minus
// that of the model's pick).
Summary held_out_quality(const std::vector<motif::FootholdDemonstration>& demos,
                         const std::vector<const Choice*>& choices, const Eigen::VectorXd& w) {
  Outcomes out;
  add_outcomes(out, demos, choices, w, 0);
  return summarise(out, {});
}

// 95% percentile intervals of the pooled top-1 and regret when the held-out courses are
// resampled with replacement (2,000 resamples, the seeded stream).
struct Interval {
  double top1_low = 0.0, top1_high = 0.0, regret_low = 0.0, regret_high = 0.0;
};

// Per-course sums of (hit, regret) of `a`, less those of `b` if given; then the percentile
// interval of the pooled means over resampled courses.
Interval resample_courses(const Outcomes& a, const Outcomes* b, std::size_t courses, motif::Xoshiro256& rng) {
  std::vector<double> hit(courses, 0.0), reg(courses, 0.0), count(courses, 0.0);
  for (std::size_t d = 0; d < a.hit.size(); ++d) {
    const auto c = static_cast<std::size_t>(a.course[d]);
    hit[c] += a.hit[d] - (b ? b->hit[d] : 0.0);
    reg[c] += a.regret[d] - (b ? b->regret[d] : 0.0);
    count[c] += 1.0;
  }
  constexpr int resamples = 2000;
  std::vector<double> top, regret;
  for (int r = 0; r < resamples; ++r) {
    double h = 0.0, g = 0.0, n = 0.0;
    for (std::size_t k = 0; k < courses; ++k) {
      const auto c = static_cast<std::size_t>(rng.uniform() * double(courses)) % courses;
      h += hit[c], g += reg[c], n += count[c];
    }
    top.push_back(n > 0.0 ? h / n : 0.0);
    regret.push_back(n > 0.0 ? g / n : 0.0);
  }
  std::sort(top.begin(), top.end());
  std::sort(regret.begin(), regret.end());
  const auto at = [](const std::vector<double>& v, double q) {
    return v[static_cast<std::size_t>(q * double(v.size() - 1))];
  };
  return {at(top, 0.025), at(top, 0.975), at(regret, 0.025), at(regret, 0.975)};
}

// The difference a - b of two models' pooled top-1 and regret on the same held-out
// demonstrations, with a 95% interval from resampling courses (the same resample for both:
// a paired comparison, which the per-model intervals are not).
struct Difference {
  double top1 = 0.0, regret = 0.0;
  Interval ci;
};

Difference paired_course_bootstrap(const Outcomes& a, const Outcomes& b, std::size_t courses, motif::Xoshiro256& rng) {
  Difference out;
  const Summary sa = summarise(a, {}), sb = summarise(b, {});
  out.top1 = sa.top1 - sb.top1;
  out.regret = sa.regret - sb.regret;
  out.ci = resample_courses(a, &b, courses, rng);
  return out;
}

// The learning curve's diagnostic (--lambda-path): held-out quality of fits on all of `full`
// at every lambda of the cross-validation's grid (64 halving to 1/256, warm-started), to see
// whether the lambda that cross-validation picks is what moves the curve.
struct PathPoint {
  double lambda = 0.0;
  Summary held_out;
  int non_zero = 0;
};

std::vector<PathPoint> held_out_along_path(const std::vector<motif::FootholdDemonstration>& full,
                                           const std::vector<Index>& cols, Index width,
                                           const std::vector<motif::FootholdDemonstration>& test,
                                           const std::vector<const Choice*>& test_choice) {
  Eigen::VectorXd scale;
  const std::vector<motif::FootholdDemonstration> demos = scaled(full, cols, scale);
  std::vector<PathPoint> path;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Index>(cols.size()));
  for (double lambda = 64.0; lambda >= 1.0 / 256.0; lambda /= 2.0) {
    w = motif::fit_ranking(demos, lambda, {}, w).weights;
    Eigen::VectorXd full_w = Eigen::VectorXd::Zero(width);
    for (std::size_t j = 0; j < cols.size(); ++j)
      full_w(cols[j]) = w(static_cast<Index>(j)) / scale(static_cast<Index>(j));
    path.push_back({lambda, held_out_quality(test, test_choice, full_w), static_cast<int>((w.array() != 0.0).count())});
  }
  return path;
}

template <class T>
void write_array(std::ostream& o, const std::vector<T>& v) {
  o << "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    o << (i ? ", " : "");
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v[i])) {
        o << "null";  // a curve point that could not be fitted
        continue;
      }
    }
    o << v[i];
  }
  o << "]";
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.out);
  const auto t_start = std::chrono::steady_clock::now();
  const motif::LittleDog dog = motif::robots::littledog();
  const motif::FootholdScales scales;
  motif::ThreadPool pool(static_cast<std::size_t>(o.threads));

  // 1. The expert: calibrated on training terrains, then frozen.
  foothold_expert::Parameters expert;
  const Calibration cal = calibrate(expert, o.seed, o.quick ? 40 : 300);
  std::cout << (cal.calibrated ? "" : "(calibration unusable: default slip constants) ") << "slip probe: " << cal.probes
            << " training footholds, " << cal.slipped << " slipped > " << cal.threshold * 1000
            << " mm; P(slip) = logistic(" << cal.fit_a << " + " << cal.fit_b << " slope over "
            << expert.slip_reach * 1000 << " mm); slip_tilt " << expert.slip_tilt << ", width " << expert.slip_width
            << ", rank correlation " << cal.rank_correlation << ", AUC " << cal.auc
            << " (the contact's tilt alone: " << cal.tilt_rank_correlation << ", AUC " << cal.tilt_auc << "; "
            << cal.seconds << " s)\n";
  const std::uint64_t expert_hash = expert.hash();

  // 2. Walks over training courses until enough demonstrations; then held-out courses.
  const motif::TemplateLibrary empty;
  // Courses until `wanted` demonstrations and at least `courses` courses.
  auto walk_split = [&](terrains::Split split, int wanted, int courses, std::vector<motif::HeightMap>& maps,
                        std::vector<Walk>& walks, std::vector<std::string>& names) {
    int have = 0;
    const auto more = [&] { return have < wanted || static_cast<int>(maps.size()) < courses; };
    for (int batch = 0; more() && batch < 50; ++batch) {
      const int per = o.threads * 2;
      std::vector<motif::HeightMap> batch_maps;
      std::vector<std::string> batch_names;
      for (int k = 0; k < per; ++k) {
        const terrains::Course c = course_of(split, batch * per + k, o.seed);
        batch_maps.push_back(motif::rasterise(c.scene, c.area, 0.001));
        batch_names.push_back(terrains::name(c.modules[0].terrain) + "+" + terrains::name(c.modules[1].terrain));
      }
      std::vector<Walk> batch_walks(static_cast<std::size_t>(per));
      pool.parallel_for(static_cast<std::size_t>(per), [&](std::size_t k, std::size_t) {
        batch_walks[k] = walk(dog, batch_maps[k], static_cast<int>(maps.size() + k), expert,
                              o.seed + (split == terrains::Split::Training ? 0 : 1000000), scales, empty);
      });
      for (int k = 0; k < per && more(); ++k) {
        for (const auto& c : batch_walks[static_cast<std::size_t>(k)].choices) have += c.demonstration;
        maps.push_back(std::move(batch_maps[static_cast<std::size_t>(k)]));
        walks.push_back(std::move(batch_walks[static_cast<std::size_t>(k)]));
        names.push_back(batch_names[static_cast<std::size_t>(k)]);
      }
    }
    return have;
  };
  std::vector<motif::HeightMap> train_maps, test_maps;
  std::vector<Walk> train_walks, test_walks;
  std::vector<std::string> train_names, test_names;
  const auto t_walk = std::chrono::steady_clock::now();
  const int n_train = walk_split(terrains::Split::Training, o.demos, 1, train_maps, train_walks, train_names);
  std::cout << "training: " << n_train << " demonstrations on " << train_maps.size() << " courses ("
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t_walk).count() << " s)\n";

  // 3. The template library from training candidates (every scale from the same footholds).
  motif::Xoshiro256 lib_rng = motif::rollout_stream(o.seed, 55, 0);
  std::vector<std::pair<std::size_t, Eigen::Vector3d>> pool_points;  // (course, foothold) with the swing leg's mirror
  std::vector<bool> pool_mirror;
  for (std::size_t k = 0; k < train_walks.size(); ++k)
    for (const auto& c : train_walks[k].choices)
      for (const auto& p : c.positions) {
        pool_points.emplace_back(k, p);
        pool_mirror.push_back(motif::LittleDog::left(c.swing) < 0.0);
      }
  std::vector<std::size_t> pick(pool_points.size());
  std::iota(pick.begin(), pick.end(), 0);
  for (std::size_t i = 0; i + 1 < pick.size(); ++i)  // Fisher-Yates with the seeded stream
    std::swap(pick[i], pick[i + static_cast<std::size_t>(lib_rng.uniform() * double(pick.size() - i))]);
  // Distinct patches only (per scale): flat ground is one template, not hundreds.
  using Small = motif::TemplateSet<motif::FootholdScales::Small::points>;
  using Medium = motif::TemplateSet<motif::FootholdScales::Medium::points>;
  using Large = motif::TemplateSet<motif::FootholdScales::Large::points>;
  Small::Centres cs(library_small, Small::Centres::ColsAtCompileTime);
  Medium::Centres cm(library_medium, Medium::Centres::ColsAtCompileTime);
  Large::Centres cl(library_large, Large::Centres::ColsAtCompileTime);
  int ns = 0, nm = 0, nl = 0;
  motif::FootholdPatches patch;
  std::vector<std::size_t> unused;  // pool points no template came from: they set h
  auto add_distinct = [](auto& centres, int& n, int cap, const auto& p) {
    if (n >= cap) return false;
    for (int k = 0; k < n; ++k)
      if ((centres.row(k).transpose() - p).squaredNorm() < 1e-6) return false;
    centres.row(n++) = p.transpose();
    return true;
  };
  for (std::size_t idx : pick) {
    const auto& [k, p] = pool_points[idx];
    motif::sample_patches(scales, train_maps[k], p.head<2>(), heading, pool_mirror[idx], patch);
    bool used = add_distinct(cs, ns, library_small, patch.small);
    used = add_distinct(cm, nm, library_medium, patch.medium) || used;
    used = add_distinct(cl, nl, library_large, patch.large) || used;
    if (!used && unused.size() < 400) unused.push_back(idx);
    if (ns == library_small && nm == library_medium && nl == library_large && unused.size() >= 400) break;
  }
  cs.conservativeResize(ns, Eigen::NoChange);
  cm.conservativeResize(nm, Eigen::NoChange);
  cl.conservativeResize(nl, Eigen::NoChange);
  const Index n_fit = static_cast<Index>(unused.size());
  Small::Centres fs(n_fit, Small::Centres::ColsAtCompileTime);
  Medium::Centres fm(n_fit, Medium::Centres::ColsAtCompileTime);
  Large::Centres fl(n_fit, Large::Centres::ColsAtCompileTime);
  for (Index i = 0; i < n_fit; ++i) {
    const auto& [k, p] = pool_points[unused[static_cast<std::size_t>(i)]];
    motif::sample_patches(scales, train_maps[k], p.head<2>(), heading, pool_mirror[unused[static_cast<std::size_t>(i)]],
                          patch);
    fs.row(i) = patch.small.transpose();
    fm.row(i) = patch.medium.transpose();
    fl.row(i) = patch.large.transpose();
  }
  motif::TemplateLibrary lib;
  lib.small = Small(cs, motif::median_bandwidth<Small::Centres::ColsAtCompileTime>(fs, cs));
  lib.medium = Medium(cm, motif::median_bandwidth<Medium::Centres::ColsAtCompileTime>(fm, cm));
  lib.large = Large(cl, motif::median_bandwidth<Large::Centres::ColsAtCompileTime>(fl, cl));
  const motif::FootholdLayout layout = motif::layout_of(lib);
  std::cout << "template library: " << lib.small.size() << " / " << lib.medium.size() << " / " << lib.large.size()
            << " (h " << lib.small.h() << ", " << lib.medium.h() << ", " << lib.large.h() << ")\n";

  // 4. Held-out courses: walked only now, after everything above is fixed.
  // At least 20 courses (each of the five held-out class pairs four times, on its own seed):
  // with five, one gap course held 41% of the front legs' demonstrations and set their top-1.
  const int held_wanted = o.quick ? 20 : std::max(200, o.demos / 4);
  const int n_test = walk_split(terrains::Split::HeldOut, held_wanted, o.quick ? 1 : held_out_courses, test_maps,
                                test_walks, test_names);
  std::cout << "held-out: " << n_test << " demonstrations on " << test_maps.size() << " courses\n";

  // 5. Every demonstration's F with the library (the walks fixed the candidates and choices).
  struct Demo {
    motif::FootholdDemonstration d;
    const Choice* choice = nullptr;
  };
  auto with_library = [&](const std::vector<Walk>& walks, const std::vector<motif::HeightMap>& maps) {
    std::vector<const Choice*> list;
    for (const auto& w : walks)
      for (const auto& c : w.choices)
        if (c.demonstration) list.push_back(&c);
    std::vector<Demo> out(list.size());
    pool.parallel_for(list.size(), [&](std::size_t i, std::size_t) {
      const Choice& c = *list[i];
      const motif::CandidateSet set = motif::foothold_candidates(dog, maps[static_cast<std::size_t>(c.course)], c.feet,
                                                                 c.swing, heading, scales, lib, grid);
      if (set.positions.size() != c.positions.size())
        throw std::runtime_error("the candidate set changed between passes");
      out[i].d.candidates = set.features;
      out[i].d.chosen = c.chosen;
      out[i].choice = &c;
    });
    return out;
  };
  const auto t_feat = std::chrono::steady_clock::now();
  const std::vector<Demo> train = with_library(train_walks, train_maps);
  const std::vector<Demo> test = with_library(test_walks, test_maps);
  const double feature_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_feat).count();
  Index pairs = 0;
  for (const auto& d : train) pairs += d.d.candidates.rows() - 1;
  std::cout << "features: " << layout.size() << " per candidate, " << pairs << " training pairs (" << feature_seconds
            << " s)\n";

  // 6. R^2 of the expert's utility by its best linear fit in the learner's full features.
  double r2 = 0.0;
  {
    Index n = 0;
    for (const auto& d : train) n += d.d.candidates.rows();
    Eigen::MatrixXd x(n, layout.size() + 1);
    Eigen::VectorXd y(n);
    Index r = 0;
    for (const auto& d : train)
      for (Index i = 0; i < d.d.candidates.rows(); ++i, ++r) {
        x.row(r) << 1.0, d.d.candidates.row(i);
        y(r) = d.choice->utility[static_cast<std::size_t>(i)];
      }
    const Eigen::MatrixXd xtx = x.transpose() * x + 1e-9 * Eigen::MatrixXd::Identity(x.cols(), x.cols());
    const Eigen::VectorXd beta = xtx.ldlt().solve(x.transpose() * y);
    const double ss = (y.array() - y.mean()).square().sum(), res = (y - x * beta).squaredNorm();
    r2 = 1.0 - res / ss;
  }
  std::cout << "expert: R^2 of its best linear fit by the learner's features " << r2 << "\n";

  // 7. The three models per leg pair, then held-out ranking and the learning curve.
  std::ofstream json(o.out / "foothold_learning.json");
  json << std::setprecision(8);
  json << "{\n  \"seed\": " << o.seed << ", \"quick\": " << (o.quick ? "true" : "false")
       << ", \"threads\": " << o.threads << ",\n  \"setup\": {\"heading\": " << heading
       << ", \"grid\": {\"behind\": " << grid.behind << ", \"ahead\": " << grid.ahead << ", \"across\": " << grid.across
       << ", \"spacing\": " << grid.spacing << "}, \"nominal_stride\": " << nominal_stride << ", \"folds\": " << folds
       << ", \"feature_scaling\": \"sd over training candidates\", \"held_out_min_courses\": "
       << (o.quick ? 1 : held_out_courses) << ", \"held_out_classes\": \"two by two, all ten in every five courses\""
       << ", \"training_courses\": ";
  std::vector<std::string> q;
  for (const auto& n : train_names) q.push_back("\"" + n + "\"");
  write_array(json, q);
  q.clear();
  for (const auto& n : test_names) q.push_back("\"" + n + "\"");
  json << ", \"held_out_courses\": ";
  write_array(json, q);
  int steps = 0, stuck = 0, unreachable = 0, off_map = 0, goals = 0;
  for (const auto& w : train_walks)
    steps += w.steps, stuck += w.stuck, unreachable += w.unreachable, off_map += w.off_map, goals += w.reached_goal;
  json << ", \"training_steps\": " << steps << ", \"training_stuck\": " << stuck
       << ", \"training_reached_goal\": " << goals << ", \"candidates_unreachable\": " << unreachable
       << ", \"candidates_off_map\": " << off_map << "},\n";
  json << "  \"library\": {\"sizes\": [" << lib.small.size() << ", " << lib.medium.size() << ", " << lib.large.size()
       << "], \"resolutions\": [" << scales.small.resolution() << ", " << scales.medium.resolution() << ", "
       << scales.large.resolution() << "], \"windows_mm\": [[24, 24], [54, 54], [144, 54]], \"h\": [" << lib.small.h()
       << ", " << lib.medium.h() << ", " << lib.large.h()
       << "], \"h_rule\": \"ln 2 / median squared distance (training)\"},\n";
  json << "  \"demonstrations\": {\"training\": " << train.size() << ", \"held_out\": " << test.size()
       << ", \"training_pairs\": " << pairs << ", \"feature_seconds\": " << feature_seconds << "},\n";
  json << "  \"expert\": {\"hash\": \"" << std::hex << expert_hash << std::dec << "\", \"linear_fit_r2\": " << r2
       << ", \"probe\": {\"footholds\": " << cal.probes << ", \"slipped\": " << cal.slipped
       << ", \"threshold_m\": " << cal.threshold << ", \"friction\": " << foot_slip_probe::Settings{}.friction
       << ", \"load_n\": " << foot_slip_probe::Settings{}.load
       << ", \"side_fraction\": " << foot_slip_probe::Settings{}.side_fraction
       << ", \"rank_correlation\": " << cal.rank_correlation << ", \"auc\": " << cal.auc
       << ", \"calibrated\": " << (cal.calibrated ? "true" : "false") << ", \"fit_a\": " << cal.fit_a
       << ", \"fit_b\": " << cal.fit_b << ", \"predictor\": \"slide slope: sphere descent within the reach / reach\""
       << ", \"reach_m\": " << expert.slip_reach << ", \"reaches_m\": [";
  for (std::size_t r = 0; r < Calibration::reaches.size(); ++r) json << (r ? ", " : "") << Calibration::reaches[r];
  json << "], \"log_likelihood_per_reach\": [";
  for (std::size_t r = 0; r < Calibration::reaches.size(); ++r) json << (r ? ", " : "") << cal.log_likelihood[r];
  json << "], \"contact_tilt_only\": {\"fit_a\": " << cal.tilt_fit_a << ", \"fit_b\": " << cal.tilt_fit_b
       << ", \"rank_correlation\": " << cal.tilt_rank_correlation << ", \"auc\": " << cal.tilt_auc << "}"
       << ", \"tilt_bins\": 16, \"side_load\": \"downhill\", \"seconds\": " << cal.seconds << "}, \"parameters\": {";
  {
    const auto named = expert.named();
    for (std::size_t k = 0; k < named.size(); ++k)
      json << (k ? ", " : "") << "\"" << named[k].first << "\": " << named[k].second;
  }
  json << "}},\n  \"feature_names\": {\"pose\": [";
  for (int j = 0; j < motif::pose_feature_count; ++j)
    json << (j ? ", " : "") << "\"" << motif::pose_feature_names()[static_cast<std::size_t>(j)] << "\"";
  json << "], \"terrain\": [";
  const std::vector<std::string> names = layout.names();
  for (int j = 0; j < motif::FootholdScales::terrain_feature_count; ++j)
    json << (j ? ", " : "") << "\"" << names[static_cast<std::size_t>(motif::FootholdLayout::terrain + j)] << "\"";
  json << "]},\n  \"models\": {\n";

  std::map<std::string, std::map<std::string, Eigen::VectorXd>> weights;  // model -> pair -> weights
  const std::vector<int> curve_sizes =
      o.quick ? std::vector<int>{20, 40} : std::vector<int>{25, 50, 100, 200, 400, 800};
  // The curve's subsets: the first n of one seeded random order of the training
  // demonstrations (nested, and each a mix of all courses; the walk order would make n change
  // the terrain classes too).
  // With --curve-orders R the curve is fitted again on R - 1 further orders (streams 1 ...
  // R - 1), which measures how much of its shape is the one order's luck.
  std::vector<std::vector<std::size_t>> curve_orders(static_cast<std::size_t>(o.curve_orders));
  for (std::size_t r = 0; r < curve_orders.size(); ++r) {
    std::vector<std::size_t>& order = curve_orders[r];
    order.resize(train.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    motif::Xoshiro256 rng = motif::rollout_stream(o.seed, 92, r);
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[static_cast<std::size_t>(rng.uniform() * double(i)) % i]);
  }
  // Every fit is a job, run on the pool: (model, leg pair) on all training demonstrations,
  // and (model, leg pair, n) for the learning curve. A fit is single-threaded and
  // deterministic, so the results do not depend on the thread count or the order.
  struct Job {
    std::size_t model = 0;
    int pair = 0, n = 0;    // n 0: all training demonstrations
    std::size_t order = 0;  // which nested order the curve point's n come from
  };
  struct JobResult {
    Fitted fit;
    bool fitted = false;
    std::vector<PathPoint> path;
  };
  std::vector<Job> jobs;
  for (std::size_t mi = 0; mi < models.size(); ++mi)
    for (int pair = 0; pair < 2; ++pair) jobs.push_back({mi, pair, 0});
  for (std::size_t r = 0; r < curve_orders.size(); ++r)
    for (std::size_t mi = 0; mi < models.size(); ++mi)
      for (int n : curve_sizes)
        if (n <= static_cast<int>(train.size()))
          for (int pair = 0; pair < 2; ++pair) jobs.push_back({mi, pair, n, r});
  std::vector<motif::FootholdDemonstration> te[2];
  std::vector<const Choice*> te_choice[2];
  for (int pair = 0; pair < 2; ++pair)
    for (const auto& d : test)
      if (is_front(d.choice->swing) == (pair == 0)) te[pair].push_back(d.d), te_choice[pair].push_back(d.choice);
  std::vector<JobResult> results(jobs.size());
  const auto t_fits = std::chrono::steady_clock::now();
  pool.parallel_for(jobs.size(), [&](std::size_t j, std::size_t) {
    const Job& job = jobs[j];
    const bool front = job.pair == 0;
    const std::vector<Index> cols = columns_of(models[job.model], layout);
    std::vector<motif::FootholdDemonstration> tr;
    std::vector<int> tr_course;
    const std::size_t count = job.n ? static_cast<std::size_t>(job.n) : train.size();
    for (std::size_t i = 0; i < count; ++i) {
      const auto& d = job.n ? train[curve_orders[job.order][i]] : train[i];
      if (is_front(d.choice->swing) == front) tr.push_back(d.d), tr_course.push_back(d.choice->course);
    }
    if (job.n && static_cast<int>(tr.size()) < folds) return;  // a curve point too small to cross-validate
    results[j].fit = fit_model(tr, tr_course, cols, layout.size());
    results[j].fitted = true;
    if (o.lambda_path && job.n && job.order == 0)
      results[j].path = held_out_along_path(tr, cols, layout.size(), te[job.pair], te_choice[job.pair]);
  });
  const double fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_fits).count();
  std::cout << "fits: " << jobs.size() << " (" << fit_seconds << " s on " << o.threads << " threads)\n";
  auto result_of = [&](std::size_t mi, int pair, int n, std::size_t order = 0) -> const JobResult& {
    for (std::size_t j = 0; j < jobs.size(); ++j)
      if (jobs[j].model == mi && jobs[j].pair == pair && jobs[j].n == n && jobs[j].order == order) return results[j];
    throw std::logic_error("no such fit");
  };
  // One point of the learning curve: model mi fitted on the first n of order r, scored on the
  // held-out demonstrations (both leg pairs pooled, and each); empty where a pair had fewer
  // demonstrations than folds.
  struct CurvePoint {
    double top1, regret, top1_noise_free, top1_front, top1_hind;
  };
  auto curve_point = [&](std::size_t mi, int n, std::size_t r) -> std::optional<CurvePoint> {
    const JobResult& front = result_of(mi, 0, n, r);
    const JobResult& hind = result_of(mi, 1, n, r);
    if (!front.fitted || !hind.fitted) return std::nullopt;
    const Outcomes out = pooled_outcomes(te, te_choice, front.fit.weights, hind.fit.weights);
    const Summary pooled = summarise(out, {});
    return CurvePoint{pooled.top1, pooled.regret, pooled.top1_noise_free, summarise(out, {}, 0).top1,
                      summarise(out, {}, 1).top1};
  };
  // The learning curve on every nested order (--curve-orders): per order the pooled top-1,
  // regret and per-pair top-1 at the sizes order 0 has, then their mean and sd over orders.
  auto write_curve_orders = [&](std::ostream& out, std::size_t mi, const std::vector<int>& sizes) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::size_t R = curve_orders.size();
    std::vector<std::vector<double>> top(R), regret(R), front(R), hind(R);
    for (std::size_t r = 0; r < R; ++r)
      for (int n : sizes) {
        const std::optional<CurvePoint> p = curve_point(mi, n, r);
        top[r].push_back(p ? p->top1 : nan);
        regret[r].push_back(p ? p->regret : nan);
        front[r].push_back(p ? p->top1_front : nan);
        hind[r].push_back(p ? p->top1_hind : nan);
      }
    auto by_order = [&](const char* name, const std::vector<std::vector<double>>& v) {
      out << ",\n        \"" << name << "_by_order\": [";
      for (std::size_t r = 0; r < R; ++r) {
        out << (r ? ", " : "");
        write_array(out, v[r]);
      }
      out << "]";
      std::vector<double> mean, sd;
      for (std::size_t i = 0; i < sizes.size(); ++i) {
        double sum = 0.0, sq = 0.0;
        int m = 0;
        for (std::size_t r = 0; r < R; ++r)
          if (std::isfinite(v[r][i])) sum += v[r][i], sq += v[r][i] * v[r][i], ++m;
        mean.push_back(m ? sum / m : nan);
        sd.push_back(m > 1 ? std::sqrt(std::max(0.0, (sq - sum * sum / m) / (m - 1))) : nan);
      }
      out << ", \"" << name << "_order_mean\": ";
      write_array(out, mean);
      out << ", \"" << name << "_order_sd\": ";
      write_array(out, sd);
    };
    out << ",\n        \"orders\": " << R
        << ", \"orders_note\": \"order r: the first n of the order drawn from "
           "stream (seed, 92, r); order 0 is the curve above\"";
    by_order("held_out_top1", top);
    by_order("held_out_expert_regret", regret);
    by_order("held_out_top1_front", front);
    by_order("held_out_top1_hind", hind);
  };
  motif::Xoshiro256 boot_rng = motif::rollout_stream(o.seed, 93, 0);
  std::vector<Outcomes> model_outcomes;
  std::vector<std::pair<Summary, Interval>> model_pooled;  // for the JSON's heldout_ranking
  for (std::size_t mi = 0; mi < models.size(); ++mi) {
    const Model& m = models[mi];
    json << "    \"" << m.name << "\": {";
    const Fitted* fits[2] = {nullptr, nullptr};
    for (int pair = 0; pair < 2; ++pair) {
      const bool front = pair == 0;
      const Fitted& fit = result_of(mi, pair, 0).fit;
      fits[pair] = &fit;
      const std::size_t n_train_pair = static_cast<std::size_t>(
          std::count_if(train.begin(), train.end(), [&](const Demo& d) { return is_front(d.choice->swing) == front; }));
      weights[m.name][front ? "front" : "hind"] = fit.weights;
      const Summary h = held_out_quality(te[pair], te_choice[pair], fit.weights);
      int kept[3] = {0, 0, 0}, features_kept = 0;
      Index at = motif::FootholdLayout::templates;
      const Index counts[3] = {layout.templates_small, layout.templates_medium, layout.templates_large};
      for (int s = 0; s < 3; ++s) {
        for (Index k = 0; k < counts[s]; ++k) kept[s] += fit.weights(at + k) != 0.0;
        at += counts[s];
      }
      for (Index j = 0; j < motif::FootholdLayout::templates; ++j) features_kept += fit.weights(j) != 0.0;
      std::cout << m.name << (front ? " front" : " hind") << ": lambda " << fit.cv.lambda << ", CV pair error "
                << fit.cv_pair_error << ", CV top-1 " << fit.cv_top1 << ", templates kept " << kept[0] << " / "
                << kept[1] << " / " << kept[2] << ", features kept " << features_kept << "; held-out top-1 " << h.top1
                << ", pair accuracy " << h.pair_accuracy << ", expert regret " << h.regret << " (" << fit.seconds
                << " s, " << fit.cv.fit.iterations << " iterations in the refit)\n";
      json << (pair ? ",\n      " : "\n      ") << "\"" << (front ? "front" : "hind")
           << "\": {\"demonstrations\": " << n_train_pair << ", \"lambda\": " << fit.cv.lambda
           << ", \"cv_pair_error\": " << fit.cv_pair_error << ", \"cv_top1\": " << fit.cv_top1
           << ", \"templates_kept\": [" << kept[0] << ", " << kept[1] << ", " << kept[2]
           << "], \"features_kept\": " << features_kept << ", \"fit_seconds\": " << fit.seconds << ", \"cv_folds\": \""
           << (fit.folds_by_course ? "by course" : "by demonstration") << "\""
           << ", \"refit_iterations\": " << fit.cv.fit.iterations << ",\n        \"lambdas\": ";
      write_array(json, fit.cv.lambdas);
      json << ", \"cv_held_out_loss\": ";
      write_array(json, fit.cv.held_out_loss);
      json << ", \"cv_pair_errors\": ";
      write_array(json, fit.cv.held_out_pair_error);
      json << ",\n        \"held_out\": {\"top1\": " << h.top1 << ", \"pair_accuracy\": " << h.pair_accuracy
           << ", \"expert_regret\": " << h.regret << ", \"demonstrations\": " << h.demonstrations
           << "},\n        \"weights\": [";
      for (Index j = 0; j < fit.weights.size(); ++j) json << (j ? ", " : "") << fit.weights(j);
      json << "]}";
    }
    // Both leg pairs pooled, with a 95% interval from resampling held-out courses (a course's
    // demonstrations share its terrain, so they are not independent draws), and per class pair.
    const Outcomes out = pooled_outcomes(te, te_choice, fits[0]->weights, fits[1]->weights);
    model_outcomes.push_back(out);
    const Summary pooled = summarise(out, {});
    const Interval ci = resample_courses(out, nullptr, test_names.size(), boot_rng);
    model_pooled.emplace_back(pooled, ci);
    std::cout << m.name << " held-out (both pairs, " << pooled.demonstrations << " demonstrations on "
              << test_names.size() << " courses): top-1 " << pooled.top1 << " [" << ci.top1_low << ", " << ci.top1_high
              << "], against the noise-free expert " << pooled.top1_noise_free << " (the noisy expert itself "
              << pooled.expert_best << "), regret " << pooled.regret << " [" << ci.regret_low << ", " << ci.regret_high
              << "]\n";
    json << ",\n      \"held_out\": {\"top1\": " << pooled.top1 << ", \"pair_accuracy\": " << pooled.pair_accuracy
         << ", \"expert_regret\": " << pooled.regret << ", \"demonstrations\": " << pooled.demonstrations
         << ", \"courses\": " << test_names.size() << ", \"top1_ci95\": [" << ci.top1_low << ", " << ci.top1_high
         << "], \"expert_regret_ci95\": [" << ci.regret_low << ", " << ci.regret_high
         << "], \"interval\": \"course bootstrap, 2000 resamples\", \"top1_noise_free\": " << pooled.top1_noise_free
         << ", \"expert_pick_is_its_noise_free_best\": " << pooled.expert_best << ", \"by_class_pair\": {";
    {
      std::vector<std::string> seen;
      for (const auto& name : test_names)
        if (std::find(seen.begin(), seen.end(), name) == seen.end()) seen.push_back(name);
      for (std::size_t k = 0; k < seen.size(); ++k) {
        std::vector<int> courses;
        for (std::size_t c = 0; c < test_names.size(); ++c)
          if (test_names[c] == seen[k]) courses.push_back(static_cast<int>(c));
        const Summary part = summarise(out, courses);
        json << (k ? ", " : "") << "\"" << seen[k] << "\": {\"courses\": " << courses.size()
             << ", \"demonstrations\": " << part.demonstrations << ", \"top1\": " << part.top1
             << ", \"expert_regret\": " << part.regret << "}";
      }
    }
    json << "}}";
    // The learning curve: n training demonstrations (both pairs), held-out top-1 and regret.
    std::vector<double> top, regret, top_front, top_hind, top_noise_free;
    std::vector<int> sizes;
    std::string path_json;
    for (int n : curve_sizes) {
      if (n > static_cast<int>(train.size())) break;
      const std::optional<CurvePoint> p = curve_point(mi, n, 0);
      if (!p) continue;  // fewer demonstrations than folds in a pair
      sizes.push_back(n);
      top.push_back(p->top1);
      regret.push_back(p->regret);
      top_noise_free.push_back(p->top1_noise_free);
      top_front.push_back(p->top1_front);
      top_hind.push_back(p->top1_hind);
      for (int pair = 0; pair < 2 && o.lambda_path; ++pair) {
        const JobResult& r = result_of(mi, pair, n, 0);
        std::ostringstream one;
        one << std::setprecision(6) << "{\"n\": " << n << ", \"pair\": \"" << (pair ? "hind" : "front")
            << "\", \"cv_lambda\": " << r.fit.cv.lambda << ", \"lambdas\": [";
        for (std::size_t k = 0; k < r.path.size(); ++k) one << (k ? ", " : "") << r.path[k].lambda;
        one << "], \"held_out_top1\": [";
        for (std::size_t k = 0; k < r.path.size(); ++k) one << (k ? ", " : "") << r.path[k].held_out.top1;
        one << "], \"expert_regret\": [";
        for (std::size_t k = 0; k < r.path.size(); ++k) one << (k ? ", " : "") << r.path[k].held_out.regret;
        one << "], \"non_zero\": [";
        for (std::size_t k = 0; k < r.path.size(); ++k) one << (k ? ", " : "") << r.path[k].non_zero;
        one << "]}";
        path_json += (path_json.empty() ? "" : ", ") + one.str();
      }
    }
    json << ",\n      \"learning_curve\": {\"subsets\": \"nested: the first n of a seeded random order\", "
            "\"demonstrations\": ";
    write_array(json, sizes);
    json << ", \"held_out_top1\": ";
    write_array(json, top);
    json << ", \"held_out_expert_regret\": ";
    write_array(json, regret);
    json << ", \"held_out_top1_noise_free\": ";
    write_array(json, top_noise_free);
    json << ", \"held_out_top1_front\": ";
    write_array(json, top_front);
    json << ", \"held_out_top1_hind\": ";
    write_array(json, top_hind);
    if (o.lambda_path) json << ",\n        \"lambda_path\": [" << path_json << "]";
    if (curve_orders.size() > 1) write_curve_orders(json, mi, sizes);
    json << "}}" << (mi + 1 < models.size() ? "," : "") << "\n";
  }
  // The held-out ranking quality per model in one place, as issue 12 names it (the same
  // numbers as models.<name>.held_out).
  json << "  },\n  \"heldout_ranking\": {";
  for (std::size_t mi = 0; mi < models.size(); ++mi) {
    const auto& [h, ci] = model_pooled[mi];
    json << (mi ? ", " : "") << "\"" << models[mi].name << "\": {\"top1\": " << h.top1 << ", \"top1_ci95\": ["
         << ci.top1_low << ", " << ci.top1_high << "], \"pair_accuracy\": " << h.pair_accuracy
         << ", \"expert_regret\": " << h.regret << "}";
  }
  json << "},\n  \"held_out_comparisons\": {\"interval\": \"paired course bootstrap, 2000 resamples\"";
  for (const auto& [a, b] : std::vector<std::pair<std::size_t, std::size_t>>{{2, 0}, {1, 0}, {2, 1}}) {
    const Difference diff = paired_course_bootstrap(model_outcomes[a], model_outcomes[b], test_names.size(), boot_rng);
    std::cout << models[a].name << " - " << models[b].name << ": top-1 " << diff.top1 << " [" << diff.ci.top1_low
              << ", " << diff.ci.top1_high << "], regret " << diff.regret << " [" << diff.ci.regret_low << ", "
              << diff.ci.regret_high << "]\n";
    json << ", \"" << models[a].name << "-" << models[b].name << "\": {\"top1\": " << diff.top1 << ", \"top1_ci95\": ["
         << diff.ci.top1_low << ", " << diff.ci.top1_high << "], \"expert_regret\": " << diff.regret
         << ", \"expert_regret_ci95\": [" << diff.ci.regret_low << ", " << diff.ci.regret_high << "]}";
  }
  json << "\n";
  json << "  },\n";

  // The models on disk, for the planner (motif_quadruped_plan --scorer learned; the walks of
  // motif_littledog_terrains): foothold_model.txt is templates + features, and each model
  // also as foothold_model_<name>.txt.
  {
    std::ofstream model(o.out / "foothold_model.txt");
    motif::save_foothold_model(model, scales, lib, weights["templates_features"]["front"],
                               weights["templates_features"]["hind"]);
    std::ofstream frozen(o.out / "foothold_expert.txt");  // the calibrated expert, for the walks
    expert.save(frozen);
    for (const Model& m : models) {
      std::ofstream each(o.out / ("foothold_model_" + m.name + ".txt"));
      motif::save_foothold_model(each, scales, lib, weights[m.name]["front"], weights[m.name]["hind"]);
    }
  }

  // Table 5.1 beside the seed's: templates kept per scale (front legs; hind in the JSON above).
  json << "  \"table_5_1\": {\"seed\": {\"templates_features\": [1, 19, 23], \"templates_only\": [10, 24, 28], \"of\": "
          "946}";
  for (const char* name : {"templates_features", "templates_only"}) {
    json << ", \"" << name << "\": {";
    for (int pair = 0; pair < 2; ++pair) {
      const Eigen::VectorXd& w = weights[name][pair ? "hind" : "front"];
      int kept[3] = {0, 0, 0};
      Index at = motif::FootholdLayout::templates;
      const Index counts[3] = {layout.templates_small, layout.templates_medium, layout.templates_large};
      for (int s = 0; s < 3; ++s) {
        for (Index k = 0; k < counts[s]; ++k) kept[s] += w(at + k) != 0.0;
        at += counts[s];
      }
      json << (pair ? ", " : "") << "\"" << (pair ? "hind" : "front") << "\": [" << kept[0] << ", " << kept[1] << ", "
           << kept[2] << "]";
    }
    json << "}";
  }
  json << "},\n";

  // Kept templates (templates + features, front) as height images, and the reward maps of one
  // training and one held-out module under each model's terrain part and the expert's terrain terms.
  json << "  \"kept_templates\": {";
  {
    const Eigen::VectorXd& w = weights["templates_features"]["front"];
    Index at = motif::FootholdLayout::templates;
    auto dump = [&](const char* scale, const auto& set, int nx, int ny, bool comma) {
      json << (comma ? ", " : "") << "\"" << scale << "\": {\"shape\": [" << nx << ", " << ny << "], \"weights\": [";
      bool first = true;
      std::ostringstream patches;
      for (Index k = 0; k < set.size(); ++k)
        if (w(at + k) != 0.0) {
          json << (first ? "" : ", ") << w(at + k);
          patches << (first ? "[" : ", [");
          for (Index p = 0; p < set.centres().cols(); ++p) patches << (p ? ", " : "") << set.centres()(k, p);
          patches << "]";
          first = false;
        }
      json << "], \"patches\": [" << patches.str() << "]}";
      at += set.size();
    };
    dump("small", lib.small, 8, 8, false);
    dump("medium", lib.medium, 9, 9, true);
    dump("large", lib.large, 16, 6, true);
  }
  json << "},\n  \"reward_maps\": [";
  for (int which = 0; which < 2; ++which) {
    // Training course 2 and held-out course 1 start with a rock module (course_of's class
    // order): more to see than a gap or a barrier.
    const std::vector<motif::HeightMap>& maps = which ? test_maps : train_maps;
    const std::size_t shown = std::min<std::size_t>(which ? 1 : 2, maps.size() - 1);
    const motif::HeightMap& map = maps[shown];
    const double x0 = terrains::module_length + 0.04, x1 = 2 * terrains::module_length - 0.04, step = 0.01;
    const double y0 = -0.2, y1 = 0.2;
    json << (which ? ",\n   " : "\n   ") << "{\"split\": \"" << (which ? "held_out" : "training")
         << "\", \"course\": \"" << (which ? test_names : train_names)[shown] << "\", \"x\": [" << x0 << ", " << x1
         << "], \"y\": [" << y0 << ", " << y1 << "], \"step\": " << step << ", \"heights\": ";
    std::vector<Eigen::Vector2d> points;
    for (double x = x0; x <= x1 + 1e-9; x += step)
      for (double y = y0; y <= y1 + 1e-9; y += step) points.emplace_back(x, y);
    std::vector<double> h(points.size()), ex(points.size());
    std::map<std::string, std::vector<double>> r;
    for (const auto& m : models) r[m.name].assign(points.size(), 0.0);
    Eigen::VectorXd row = Eigen::VectorXd::Zero(layout.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      h[i] = map.height(points[i]);
      motif::sample_patches(scales, map, points[i], heading, false, patch);
      motif::terrain_and_template_features(scales, lib, patch, row);
      for (const auto& m : models) {
        const Eigen::VectorXd& w = weights[m.name]["front"];
        r[m.name][i] = w.tail(layout.size() - motif::FootholdLayout::terrain)
                           .dot(row.tail(layout.size() - motif::FootholdLayout::terrain));
      }
      // The expert's terrain terms alone (slip, pockets, edges): what a map can show without a pose.
      ex[i] = foothold_expert::terrain_utility(map, points[i], expert);
    }
    write_array(json, h);
    json << ", \"expert\": ";
    write_array(json, ex);
    for (const auto& m : models) {
      json << ", \"" << m.name << "\": ";
      write_array(json, r[m.name]);
    }
    json << "}";
  }
  json << "\n  ],\n  \"seconds\": " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()
       << "\n}\n";
  std::cout << "wrote " << (o.out / "foothold_learning.json").string() << "\n";
  return 0;
}
