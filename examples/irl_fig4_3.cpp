// Fig 4.3 (seed sec 4.5): the cost difference w* . (phi~ - phi*) after learning a cost from
// demonstrations with K local samples each, against K. Panel (a) is the IK domain
// (irl_ik_setup.hpp), panel (b) the trajectory domain (irl_trajectory_setup.hpp), both with
// PI LOC (path-integral IRL on local samples, eq 4.6), the seed's baselines PI OPT and RelEnt,
// and CIOC (a Laplace approximation in place of the samples: one fit, the same for every K).
//
//   motif_irl_fig4_3 ik|trajectory|all [--runs 20|10] [--samples 1,2,5,10,20,50,100]
//                    [--methods pi_loc,pi_loc_unsigned,pi_loc_scaled,pi_opt,relent,cioc] [--seed 1] [--threads 1]
//                    [--out DIR] [--quick]
//
// The protocol: a known sparse w* solves every instance (the demonstration: eq 4.8 from the
// instance's start, or STOMP from the straight line with the problem's seed); per run, 100
// samples per demonstration are drawn (IK: Gaussian, projected onto the pose; trajectories:
// eps ~ N(0, sigma^2 R^-1), the STOMP sampler), the first K of that stream being the K-sample
// set, so the curves are nested; lambda by cross-validation (5 folds; 6 on trajectories, one
// per problem); the learned w~ re-solves every instance the same way; the run's value is the
// mean over instances of w* . (phi~ - phi*). On trajectories the features are scaled by their
// spread before learning and the squared rates held non-negative (pi_loc), or not
// (pi_loc_unsigned, the ablation); in IK, pi_loc_scaled is the ablation that scales, and
// --pi-loc-lambda L fits PI LOC at a fixed lambda instead of cross-validating (an ablation of
// the lambda choice); --lambda-path whole walks every cross-validation's lambda grid to its
// end instead of stopping at the first rise of the held-out loss, as the seed's code did
// (an ablation of the stopping rule). Writes DIR/fig4_3_ik.json and
// DIR/fig4_3_trajectory.json (plot with examples/plot_irl_fig4_3.py).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <motif/core/executor.hpp>
#include <motif/irl/pi_opt.hpp>
#include <motif/irl/relative_entropy_irl.hpp>
#include <numeric>
#include <sstream>
#include <type_traits>

#include "irl_ik_setup.hpp"
#include "irl_trajectory_setup.hpp"

namespace {

using irl_ik::Vec7;
using motif::Index;

struct Options {
  bool ik = false, trajectory = false;
  int runs = 0;  // 0: the domain's default (20 IK, 10 trajectories, as the seed)
  std::vector<int> samples{1, 2, 5, 10, 20, 50, 100};
  std::vector<std::string> methods;  // empty: the domain's default
  std::uint64_t seed = 1;
  int threads = 1;
  std::filesystem::path out = "out";
  bool quick = false;
  double sample_sigma = irl_traj::sample_sigma;  // trajectories: of eps ~ N(0, sigma^2 R^-1)
  int opt_runs = 0;    // trajectories: PI OPT's runs (0: all; each costs 100 x 6 STOMP solves)
  int cost_to_go = 1;  // trajectories: examples per demonstration, features from evenly spaced columns on (eq 4.5)
  double pi_loc_lambda = 0.0;  // IK ablation: PI LOC fitted at this lambda instead of cross-validating (0: off)
  motif::LambdaPath lambda_path = motif::LambdaPath::StopAtFirstRise;  // every cross-validation's stopping rule
};

const char* lambda_path_name(motif::LambdaPath p) {
  return p == motif::LambdaPath::WholePath ? "whole" : "first-rise";
}

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "motif_irl_fig4_3: " << why
            << "\nusage: motif_irl_fig4_3 ik|trajectory|all [--runs N] [--samples K1,K2,...]"
               " [--methods pi_loc,pi_loc_unsigned,pi_loc_scaled,pi_opt,relent,cioc] [--opt-runs N] [--sample-sigma S] "
               "[--cost-to-go N] [--pi-loc-lambda L] [--lambda-path first-rise|whole]"
               " [--seed S] [--threads T] [--out DIR]"
               " [--quick]\n";
  std::exit(2);
}

int positive_int(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || v < 1 || v > 1000000)
    usage(flag + " needs a positive integer, not '" + s + "'");
  return static_cast<int>(v);
}

double positive_double(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v))
    usage(flag + " needs a positive number, not '" + s + "'");
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  if (argc < 2) usage("name a domain");
  const std::string domain = argv[1];
  o.ik = domain == "ik" || domain == "all";
  o.trajectory = domain == "trajectory" || domain == "all";
  if (!o.ik && !o.trajectory) usage("unknown domain '" + domain + "'");
  bool samples_given = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--runs") {
      o.runs = positive_int(a, value());
    } else if (a == "--samples") {
      o.samples.clear();
      std::stringstream ss(value());
      for (std::string k; std::getline(ss, k, ',');) o.samples.push_back(positive_int(a, k));
      std::sort(o.samples.begin(), o.samples.end());
      samples_given = true;
    } else if (a == "--methods") {
      std::stringstream ss(value());
      for (std::string m; std::getline(ss, m, ',');) {
        if (m != "pi_loc" && m != "pi_loc_unsigned" && m != "pi_loc_scaled" && m != "pi_opt" && m != "relent" &&
            m != "cioc")
          usage("unknown method '" + m + "'");
        o.methods.push_back(m);
      }
    } else if (a == "--threads") {
      o.threads = positive_int(a, value());
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(positive_int(a, value()));
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--sample-sigma") {
      o.sample_sigma = positive_double(a, value());
    } else if (a == "--opt-runs") {
      o.opt_runs = positive_int(a, value());
    } else if (a == "--cost-to-go") {
      o.cost_to_go = positive_int(a, value());
    } else if (a == "--lambda-path") {
      const std::string v = value();
      if (v == "first-rise")
        o.lambda_path = motif::LambdaPath::StopAtFirstRise;
      else if (v == "whole")
        o.lambda_path = motif::LambdaPath::WholePath;
      else
        usage("--lambda-path takes first-rise or whole, not " + v);
    } else if (a == "--pi-loc-lambda") {
      o.pi_loc_lambda = positive_double(a, value());
    } else if (a == "--quick") {
      o.quick = true;
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  if (o.quick) {  // for ctest: one run, two sample counts
    if (o.runs == 0) o.runs = 1;
    if (!samples_given) o.samples = {1, 10};
  }
  return o;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// JSON has no infinity or NaN: those are written as null.
template <class T>
void write_value(std::ostream& o, const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(x)) {
      o << "null";
      return;
    }
  }
  o << x;
}
template <class T>
void write_array(std::ostream& o, const std::vector<T>& v) {
  o << "[";
  for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : ""), write_value(o, v[i]);
  o << "]";
}
void write_vector(std::ostream& o, const Eigen::VectorXd& v) {
  o << "[";
  for (Index i = 0; i < v.size(); ++i) o << (i ? ", " : ""), write_value(o, v(i));
  o << "]";
}
// CIOC's cross-validation curve: lambdas, held-out demonstrations left indefinite, and the
// negative log-likelihood of the others.
struct CiocCurve {
  std::vector<double> lambdas, loss;
  std::vector<int> indefinite;
  void take(const motif::CiocCrossValidation& cv) {
    lambdas = cv.lambdas;
    for (const auto& h : cv.held_out_loss) loss.push_back(h.loss), indefinite.push_back(h.indefinite);
  }
  void write(std::ostream& o) const {
    o << ", \"cioc_lambdas\": ";
    write_array(o, lambdas);
    o << ", \"cioc_held_out_indefinite\": ";
    write_array(o, indefinite);
    o << ", \"cioc_held_out_loss\": ";
    write_array(o, loss);
  }
};

struct RunResult {  // one run at one sample count
  double cost_difference = 0.0, normalised = 0.0, lambda = 0.0, cosine = 0.0, precision = 0.0, recall = 0.0;
  double fit_seconds = 0.0;
  int non_zero = 0, resolve_unsettled = 0;
  double ess = 0.0, largest_weight = 0.0;  // RelEnt: median effective sample size, mean largest weight
  double zero_optimality = 0.0;            // RelEnt: <= 1 when w = 0 is its exact optimum (the slack decides)
  bool done = false;                       // false for runs a method skipped (--opt-runs)
  Eigen::VectorXd weights;
  Eigen::VectorXd difference_by_feature;   // w*_j (phi~_j - phi*_j), mean over the instances
  Eigen::VectorXd difference_by_instance;  // w* . (phi~_i - phi*_i) per instance
  double samples_colliding = -1.0;         // trajectories: the fraction of the samples in use with a colliding column
};

// One method's block of the JSON: per sample count, the run statistics.
void write_method(std::ostream& json, const std::string& name, const std::vector<int>& samples,
                  const std::vector<std::vector<RunResult>>& results, bool last) {
  json << "    \"" << name << "\": {\n";
  for (std::size_t ki = 0; ki < samples.size(); ++ki) {
    std::vector<RunResult> done;
    for (const auto& r : results[ki])
      if (r.done) done.push_back(r);
    std::vector<double> d, n, lam, cos, prec, rec, secs, nz, unset;
    for (const auto& r : done) {
      d.push_back(r.cost_difference);
      n.push_back(r.normalised);
      lam.push_back(r.lambda);
      cos.push_back(r.cosine);
      prec.push_back(r.precision);
      rec.push_back(r.recall);
      secs.push_back(r.fit_seconds);
      nz.push_back(r.non_zero);
      unset.push_back(r.resolve_unsettled);
    }
    json << "      \"" << samples[ki] << "\": {\"cost_difference_mean\": " << mean(d)
         << ", \"cost_difference_sd\": " << sd(d) << ", \"cost_difference_median\": " << median(d)
         << ",\n        \"cost_difference\": ";
    write_array(json, d);
    json << ", \"normalised\": ";
    write_array(json, n);
    json << ", \"lambda\": ";
    write_array(json, lam);
    json << ", \"non_zero\": ";
    write_array(json, nz);
    json << ", \"cosine\": ";
    write_array(json, cos);
    json << ", \"support_precision\": ";
    write_array(json, prec);
    json << ", \"support_recall\": ";
    write_array(json, rec);
    json << ", \"fit_seconds\": ";
    write_array(json, secs);
    json << ", \"resolve_unsettled\": ";
    write_array(json, unset);
    if (name == "relent") {
      std::vector<double> ess, top, zero;
      for (const auto& r : done) {
        ess.push_back(r.ess);
        top.push_back(r.largest_weight);
        zero.push_back(r.zero_optimality);
      }
      json << ",\n        \"ess_mean\": " << mean(ess) << ", \"ess_median\": " << median(ess) << ", \"ess\": ";
      write_array(json, ess);
      json << ", \"largest_weight_mean\": " << mean(top) << ", \"zero_optimality\": ";
      write_array(json, zero);
    }
    Eigen::VectorXd by_feature = Eigen::VectorXd::Zero(done.back().weights.size());
    Eigen::VectorXd by_instance = Eigen::VectorXd::Zero(done.back().difference_by_instance.size());
    for (const auto& r : done) {
      by_feature += r.difference_by_feature / static_cast<double>(done.size());
      by_instance += r.difference_by_instance / static_cast<double>(done.size());
    }
    json << ",\n        \"cost_difference_by_feature_mean\": ";
    write_vector(json, by_feature);
    json << ",\n        \"cost_difference_by_instance_mean\": ";
    write_vector(json, by_instance);
    if (done.back().samples_colliding >= 0.0) {
      std::vector<double> colliding;
      for (const auto& r : done) colliding.push_back(r.samples_colliding);
      json << ", \"samples_colliding_mean\": " << mean(colliding);
    }
    json << ",\n        \"weights_last_run\": ";
    write_vector(json, done.back().weights);
    json << "}" << (ki + 1 < samples.size() ? "," : "") << "\n";
  }
  json << "    }" << (last ? "" : ",") << "\n";
}

// Cosine to w*, support precision and recall of a learned weight vector.
void compare_weights(const Eigen::VectorXd& w_star, RunResult& rr) {
  rr.non_zero = static_cast<int>((rr.weights.array() != 0.0).count());
  const double norms = rr.weights.norm() * w_star.norm();
  rr.cosine = norms > 0.0 ? rr.weights.dot(w_star) / norms : 0.0;
  int tp = 0;
  const int support = static_cast<int>((w_star.array() != 0.0).count());
  for (Index j = 0; j < w_star.size(); ++j) tp += (rr.weights(j) != 0.0 && w_star(j) != 0.0);
  rr.precision = rr.non_zero ? static_cast<double>(tp) / rr.non_zero : 0.0;
  rr.recall = static_cast<double>(tp) / support;
}

void write_names(std::ostream& json, const std::vector<std::string>& names) {
  json << "[";
  for (std::size_t i = 0; i < names.size(); ++i) json << (i ? ", " : "") << "\"" << names[i] << "\"";
  json << "]";
}

// Each feature's spread (sd) over the rows in use (demonstrations and samples): the scale the
// learner sees; features that never vary (no collision anywhere) keep scale 1.
Eigen::VectorXd feature_spread(const Eigen::MatrixXd& all) {
  const Eigen::RowVectorXd centre = all.colwise().mean();
  Eigen::VectorXd scale = ((all.rowwise() - centre).array().square().colwise().sum() /
                           std::max<double>(1.0, static_cast<double>(all.rows() - 1)))
                              .sqrt()
                              .transpose();
  for (Index j = 0; j < scale.size(); ++j)
    if (!(scale(j) > 0.0)) scale(j) = 1.0;
  return scale;
}

// How much of the true cost each feature moves between a demonstration and its local
// samples: per feature, the sum over the rows of |w*_j (phi_kj - phi*_j)|. A feature that the
// samples never move cannot be identified from them, whatever its weight in w*.
Eigen::VectorXd sample_change_by_feature(const Eigen::MatrixXd& samples, const Eigen::VectorXd& demo,
                                         const Eigen::VectorXd& w_star) {
  return ((samples.rowwise() - demo.transpose()).array().abs().colwise().sum().transpose() * w_star.array().abs())
      .matrix();
}

// Panel (a).
int run_ik(Options o) {
  if (o.runs == 0) o.runs = 20;
  if (o.methods.empty()) o.methods = {"pi_loc", "pi_opt", "relent", "cioc"};
  for (const auto& m : o.methods)
    if (m == "pi_loc_unsigned") usage("pi_loc_unsigned is a trajectory-domain ablation");
  const auto t0 = std::chrono::steady_clock::now();
  const auto wam = motif::robots::barrett_wam();
  std::vector<std::string> unreachable;
  const std::vector<irl_ik::Instance> instances = irl_ik::make_instances(wam, unreachable);
  const irl_ik::Features f = irl_ik::make_features(wam, irl_ik::gaussian_centres(wam, instances));
  const Index F = f.feature_count();
  const Eigen::VectorXd w_star = irl_ik::true_weights(F);
  std::cout << "IK domain: " << instances.size() << " instances (" << unreachable.size() << " unreachable), " << F
            << " features, " << (w_star.array() != 0.0).count() << " non-zero in w*\n";
  for (const auto& u : unreachable) std::cout << "  unreachable: " << u << "\n";

  // The expert's demonstrations.
  std::vector<Vec7> demo;
  std::vector<Eigen::VectorXd> phi_star;
  int expert_unsettled = 0;
  double true_total = 0.0;
  for (const auto& in : instances) {
    const auto r = irl_ik::solve(f, w_star, in);
    if (r.status != motif::Status::Converged) ++expert_unsettled;
    demo.push_back(r.q);
    Eigen::VectorXd phi(F);
    f.features(r.q, phi);
    phi_star.push_back(phi);
    true_total += std::abs(w_star.dot(phi));
  }

  const int k_max = o.samples.back();
  const std::size_t M = o.methods.size();
  // Runs are independent (each has its own random stream), so they run in parallel and the
  // output does not depend on the thread count. results[method][sample count][run].
  std::vector<std::vector<std::vector<RunResult>>> results(
      M,
      std::vector<std::vector<RunResult>>(o.samples.size(), std::vector<RunResult>(static_cast<std::size_t>(o.runs))));
  std::vector<int> run_failures(static_cast<std::size_t>(o.runs), 0);
  std::vector<Eigen::VectorXd> sample_change(static_cast<std::size_t>(o.runs), Eigen::VectorXd::Zero(F));
  std::vector<Index> sample_rows(static_cast<std::size_t>(o.runs), 0);
  int cioc_skipped = 0;
  double cioc_shift = 0.0;
  CiocCurve cioc_curve;
  motif::ThreadPool pool(static_cast<std::size_t>(o.threads));
  pool.parallel_for(static_cast<std::size_t>(o.runs), [&](std::size_t run_index, std::size_t) {
    const int run = static_cast<int>(run_index);
    int& projection_failures = run_failures[run_index];
    // Re-solves every instance under w from its start: the run's cost difference.
    auto evaluate = [&](RunResult& rr) {
      rr.done = true;
      compare_weights(w_star, rr);
      double diff = 0.0;
      Eigen::VectorXd phi(F);
      rr.difference_by_feature = Eigen::VectorXd::Zero(F);
      rr.difference_by_instance.resize(static_cast<Index>(instances.size()));
      for (std::size_t i = 0; i < instances.size(); ++i) {
        const auto r = irl_ik::solve(f, rr.weights, instances[i]);
        if (r.status != motif::Status::Converged) ++rr.resolve_unsettled;
        f.features(r.q, phi);
        const Eigen::VectorXd delta = phi - phi_star[i];
        rr.difference_by_instance(static_cast<Index>(i)) = w_star.dot(delta);
        diff += rr.difference_by_instance(static_cast<Index>(i));
        rr.difference_by_feature += w_star.cwiseProduct(delta) / static_cast<double>(instances.size());
      }
      rr.cost_difference = diff / static_cast<double>(instances.size());
      rr.normalised = diff / true_total;
    };
    motif::Xoshiro256 rng(o.seed * 1000003ULL + static_cast<std::uint64_t>(run));
    // 100 (k_max) samples per demonstration; the first K are the K-sample set. Each sample's
    // log importance for RelEnt: the Gaussian proposal's 1/2 |q - demo|^2 / sigma^2 at the
    // projected sample (the density after projection has no closed form).
    std::vector<Eigen::MatrixXd> sample_phi;
    std::vector<Eigen::VectorXd> sample_log_iw;
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const auto qs = irl_ik::samples(wam, instances[i], demo[i], k_max, rng, projection_failures);
      Eigen::MatrixXd m(static_cast<Index>(qs.size()), F);
      Eigen::VectorXd phi(F), liw(static_cast<Index>(qs.size()));
      for (std::size_t s = 0; s < qs.size(); ++s) {
        f.features(qs[s], phi);
        m.row(static_cast<Index>(s)) = phi.transpose();
        liw(static_cast<Index>(s)) =
            0.5 * (qs[s] - demo[i]).squaredNorm() / (irl_ik::sample_sigma * irl_ik::sample_sigma);
      }
      sample_change[run_index] += sample_change_by_feature(m, phi_star[i], w_star);
      sample_rows[run_index] += m.rows();
      sample_phi.push_back(m);
      sample_log_iw.push_back(liw);
    }
    for (std::size_t mi = 0; mi < M; ++mi) {
      const std::string& method = o.methods[mi];
      if (method == "cioc") {
        // No samples, no randomness: one fit (in run 0), reported at every K. Demonstrations on
        // a joint limit or whose displaced points do not project are skipped and counted.
        if (run_index != 0) continue;
        const auto tf = std::chrono::steady_clock::now();
        std::vector<motif::CiocExample> examples;
        for (std::size_t i = 0; i < instances.size(); ++i)
          if (auto e = irl_ik::cioc_example(wam, f, instances[i], demo[i])) examples.push_back(std::move(*e));
        cioc_skipped = static_cast<int>(instances.size() - examples.size());
        motif::CiocParameters cp;
        cp.lambda_path = o.lambda_path;
        const motif::CiocCrossValidation cv = motif::cross_validate_cioc(examples, 5, cp);
        RunResult rr;
        rr.weights = cv.fit.weights;
        rr.lambda = cv.lambda;
        rr.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
        cioc_shift = cv.fit.shift;
        cioc_curve.take(cv);
        evaluate(rr);
        for (std::size_t ki = 0; ki < o.samples.size(); ++ki) results[mi][ki][0] = rr;
        continue;
      }
      if (method == "pi_opt") {
        // Iteration k adds each instance's optimum under w_{k-1}, found by eq 4.8 from the
        // instance's start moved by N(0, 0.1^2) per joint (a stream per run, instance and
        // iteration: where PI OPT's variance comes from); lambda cross-validated at the
        // reported sample counts and held in between.
        motif::PiOptParameters pp;
        pp.iterations = k_max;
        pp.folds = 5;
        pp.irl.lambda_path = o.lambda_path;
        pp.initial_weights = Eigen::VectorXd::Ones(F);
        pp.cross_validate_at = o.samples;
        auto optimum = [&](int k, std::size_t i, const Eigen::VectorXd& w) {
          motif::Xoshiro256 g = motif::rollout_stream(o.seed * 7919ULL + run_index, static_cast<std::uint64_t>(k), i);
          irl_ik::Instance in = instances[i];
          for (int j = 0; j < 7; ++j) in.start(j) += 0.1 * motif::standard_normal(g);
          in.start = in.start.cwiseMax(wam.chain.lower).cwiseMin(wam.chain.upper);
          Eigen::VectorXd phi(F);
          f.features(irl_ik::solve(f, w, in).q, phi);
          return phi;
        };
        std::size_t next = 0;
        const auto tf = std::chrono::steady_clock::now();
        motif::pi_opt(phi_star, optimum, pp, [&](int k, const Eigen::VectorXd& w, double lambda) {
          if (next >= o.samples.size() || k != o.samples[next]) return;
          RunResult rr;
          rr.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
          rr.weights = w;
          rr.lambda = lambda;
          evaluate(rr);
          results[mi][next++][run_index] = rr;
        });
        continue;
      }
      for (std::size_t ki = 0; ki < o.samples.size(); ++ki) {
        const int k = o.samples[ki];
        RunResult rr;
        const auto tf = std::chrono::steady_clock::now();
        if (method == "pi_loc" || method == "pi_loc_scaled") {
          // pi_loc_scaled (an ablation): features divided by their spread over the
          // demonstrations and samples in use, as on trajectories, and the weights mapped back.
          std::vector<Index> rows;
          Index total = 0;
          for (std::size_t i = 0; i < instances.size(); ++i) {
            rows.push_back(std::min<Index>(k, sample_phi[i].rows()));
            total += rows.back() > 0 ? rows.back() + 1 : 0;
          }
          Eigen::VectorXd scale = Eigen::VectorXd::Ones(F);
          if (method == "pi_loc_scaled") {
            Eigen::MatrixXd all(total, F);
            Index at = 0;
            for (std::size_t i = 0; i < instances.size(); ++i) {
              if (rows[i] == 0) continue;
              all.row(at) = phi_star[i].transpose();
              all.middleRows(at + 1, rows[i]) = sample_phi[i].topRows(rows[i]);
              at += rows[i] + 1;
            }
            scale = feature_spread(all);
          }
          std::vector<motif::IrlExample> examples;
          for (std::size_t i = 0; i < instances.size(); ++i)
            if (rows[i] > 0)
              examples.push_back({phi_star[i].cwiseQuotient(scale),
                                  sample_phi[i].topRows(rows[i]) * scale.cwiseInverse().asDiagonal()});
          if (o.pi_loc_lambda > 0.0) {  // the ablation: one fit at a fixed lambda
            rr.weights = motif::fit_irl(examples, o.pi_loc_lambda).weights.cwiseQuotient(scale);
            rr.lambda = o.pi_loc_lambda;
          } else {
            motif::IrlParameters params;
            params.lambda_path = o.lambda_path;
            const motif::IrlCrossValidation cv = motif::cross_validate_irl(examples, 5, params);
            rr.weights = cv.fit.weights.cwiseQuotient(scale);
            rr.lambda = cv.lambda;
          }
        } else {  // relent
          std::vector<motif::RelEntExample> examples;
          for (std::size_t i = 0; i < instances.size(); ++i) {
            const Index kk = std::min<Index>(k, sample_phi[i].rows());
            if (kk > 0) examples.push_back({phi_star[i], sample_phi[i].topRows(kk), sample_log_iw[i].head(kk)});
          }
          const Eigen::VectorXd slack = motif::hoeffding_slack(examples, 0.05);
          const motif::RelEntFit fit = motif::fit_relent(examples, slack);
          rr.weights = fit.weights;
          const auto diag = motif::relent_effective_sample_size(examples, fit.weights);
          rr.ess = median(diag.effective_sample_size);
          rr.largest_weight = mean(diag.largest_weight);
          rr.zero_optimality = motif::relent_zero_optimality(examples, slack);
        }
        rr.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
        evaluate(rr);
        results[mi][ki][run_index] = rr;
      }
    }
  });
  const int projection_failures = std::accumulate(run_failures.begin(), run_failures.end(), 0);
  for (std::size_t mi = 0; mi < M; ++mi)
    for (std::size_t ki = 0; ki < o.samples.size(); ++ki)
      for (int run = 0; run < o.runs; ++run) {
        const RunResult& rr = results[mi][ki][static_cast<std::size_t>(run)];
        if (!rr.done) continue;
        std::cout << o.methods[mi] << " run " << run << " K " << o.samples[ki] << ": cost difference "
                  << rr.cost_difference << " (lambda " << rr.lambda << ", " << rr.non_zero << " non-zero, cosine "
                  << rr.cosine << ")\n";
      }

  std::ofstream json(o.out / "fig4_3_ik.json");
  json.precision(8);
  json << "{\n  \"domain\": \"ik\", \"threads\": " << o.threads << ", \"runs\": " << o.runs << ", \"seed\": " << o.seed
       << ", \"quick\": " << (o.quick ? "true" : "false") << ",\n  \"sample_counts\": ";
  write_array(json, o.samples);
  json << ",\n  \"setup\": {\"instances\": " << instances.size() << ", \"unreachable\": " << unreachable.size()
       << ", \"features\": " << F << ", \"head\": [" << irl_ik::head.transpose().format(Eigen::IOFormat(8, 0, ", "))
       << "], \"ramp_width\": " << irl_ik::ramp_width << ", \"sigmoid_slope\": " << irl_ik::sigmoid_slope
       << ", \"sigmoid_centres\": [" << irl_ik::sigmoid_lo << ", " << irl_ik::sigmoid_hi
       << ", 10], \"gaussian_sigma\": " << irl_ik::gaussian_sigma << ", \"sample_sigma\": " << irl_ik::sample_sigma
       << ", \"projection_iterations\": " << irl_ik::projection_iterations << ", \"folds\": 5"
       << ", \"lambda_path\": \"" << lambda_path_name(o.lambda_path) << "\""
       << ", \"pi_loc_lambda\": ";
  if (o.pi_loc_lambda > 0.0)
    json << o.pi_loc_lambda;
  else
    json << "\"cross-validated\"";
  json << ", \"cioc_step\": " << irl_ik::cioc_step << ", \"cioc_skipped\": " << cioc_skipped
       << ", \"cioc_final_shift\": " << cioc_shift;
  cioc_curve.write(json);
  {
    Eigen::VectorXd change = Eigen::VectorXd::Zero(F);  // per sample, over runs and instances
    for (const auto& v : sample_change) change += v;
    json << ", \"sample_true_cost_change_by_feature\": ";
    write_vector(json, change / static_cast<double>(std::accumulate(sample_rows.begin(), sample_rows.end(), Index{0})));
  }
  json << ", \"expert_unsettled\": " << expert_unsettled << ", \"projection_failures\": " << projection_failures
       << ", \"true_total_cost\": " << true_total << "},\n  \"w_star\": ";
  write_vector(json, w_star);
  json << ",\n  \"feature_names\": ";
  write_names(json, f.feature_names());
  json << ",\n  \"methods\": {\n";
  for (std::size_t mi = 0; mi < M; ++mi) write_method(json, o.methods[mi], o.samples, results[mi], mi + 1 == M);
  json << "  },\n  \"seconds\": " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
       << "\n}\n";
  std::cout << "wrote " << (o.out / "fig4_3_ik.json").string() << "\n";
  return 0;
}

// Panel (b).
int run_trajectory(Options o) {
  if (o.runs == 0) o.runs = 10;
  if (o.methods.empty()) o.methods = {"pi_loc", "pi_loc_unsigned", "pi_opt", "relent", "cioc"};
  for (const auto& m : o.methods)
    if (m == "pi_loc_scaled") usage("pi_loc_scaled is an IK-domain ablation (PI LOC scales on trajectories)");
  if (o.pi_loc_lambda > 0.0) usage("--pi-loc-lambda is an IK-domain ablation");
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<irl_traj::Domain> domain = irl_traj::make_domain();
  const irl_traj::Domain& d = *domain;
  const irl_traj::Features& f = d.features;
  const Index F = f.feature_count();
  const std::size_t P = d.problems.size();
  const Eigen::VectorXd w_star = irl_traj::true_weights(f);
  std::cout << "trajectory domain: " << P << " shelf problems, " << F << " features, "
            << (w_star.array() != 0.0).count() << " non-zero in w*\n";
  if (P < 2) {
    std::cerr << "motif_irl_fig4_3: fewer than two shelf problems are reachable\n";
    return 1;
  }

  // The expert's demonstrations.
  std::vector<motif::Trajectory<7>> demo;
  std::vector<Eigen::VectorXd> phi_star;
  std::vector<Eigen::MatrixXd> demo_ctg;  // per problem, F x starts: features from column c_s on
  std::vector<double> dts;
  double true_total = 0.0;
  int expert_collision_columns = 0;
  // Eq 4.5's per-timestep examples: the features summed from each of `starts` evenly spaced
  // columns to the end (starts = 1: the whole trajectory, eq 4.6 as for IK).
  const int starts = o.cost_to_go;
  auto cost_to_go = [starts](const Eigen::MatrixXd& per_column) {
    const Index T = per_column.cols();
    Eigen::MatrixXd out(per_column.rows(), starts);
    for (int s = 0; s < starts; ++s) {
      const Index c = (static_cast<Index>(s) * (T - 1)) / starts;
      out.col(s) = per_column.rightCols(T - c).rowwise().sum();
    }
    return out;
  };
  irl_traj::Features::Workspace ws = f.make_workspace();
  Eigen::MatrixXd buffer;
  for (std::size_t i = 0; i < P; ++i) {
    const double dt = d.problem(d.problems[i]).dt();
    const motif::Result<7> r = irl_traj::solve(d, i, w_star);
    demo.push_back(r.trajectory);
    dts.push_back(dt);
    phi_star.push_back(irl_traj::summed_features(d, r.trajectory, dt, ws, buffer));
    demo_ctg.push_back(cost_to_go(buffer));
    true_total += std::abs(w_star.dot(phi_star.back()));
    expert_collision_columns += static_cast<int>(phi_star.back()(f.collision_row()));
    std::cout << "  " << d.problems[i].name << ": expert cost " << w_star.dot(phi_star.back()) << ", "
              << phi_star.back()(f.collision_row()) << " colliding columns\n";
  }

  const int k_max = o.samples.back();
  const auto sign_mask = irl_traj::squared_rate_rows(f);
  std::vector<Eigen::MatrixXd> dense_r;  // per problem, R for RelEnt's importance weights
  for (std::size_t i = 0; i < P; ++i) dense_r.push_back(d.problem(d.problems[i]).control_cost().dense());
  // results[method][sample count][run]
  std::vector<std::vector<std::vector<RunResult>>> results(
      o.methods.size(),
      std::vector<std::vector<RunResult>>(o.samples.size(), std::vector<RunResult>(static_cast<std::size_t>(o.runs))));
  std::vector<int> better(static_cast<std::size_t>(o.runs), 0);
  // per run, P x F: row i sums problem i's samples
  std::vector<Eigen::MatrixXd> sample_change(static_cast<std::size_t>(o.runs), Eigen::MatrixXd::Zero(P, F));
  double cioc_shift = 0.0;
  bool cioc_stopped_early = false;
  int cioc_definite_under_w_star = 0;
  CiocCurve cioc_curve;
  motif::ThreadPool pool(static_cast<std::size_t>(o.threads));
  pool.parallel_for(static_cast<std::size_t>(o.runs), [&](std::size_t run_index, std::size_t) {
    motif::Xoshiro256 rng(o.seed * 1000003ULL + 500000ULL + run_index);
    irl_traj::Features::Workspace w = f.make_workspace();
    Eigen::MatrixXd buf;
    std::vector<Eigen::MatrixXd> sample_phi;               // per problem, k_max x F
    std::vector<std::vector<Eigen::MatrixXd>> sample_ctg;  // per problem and start, k_max x F
    std::vector<Eigen::VectorXd> sample_liw;               // per problem, RelEnt's log importance
    for (std::size_t i = 0; i < P; ++i) {
      const auto xs = irl_traj::samples(d, i, demo[i], k_max, rng, o.sample_sigma);
      Eigen::MatrixXd m(k_max, F);
      std::vector<Eigen::MatrixXd> ctg(static_cast<std::size_t>(starts), Eigen::MatrixXd(k_max, F));
      for (int s = 0; s < k_max; ++s) {
        m.row(s) = irl_traj::summed_features(d, xs[static_cast<std::size_t>(s)], dts[i], w, buf).transpose();
        const Eigen::MatrixXd c = cost_to_go(buf);
        for (int b = 0; b < starts; ++b) ctg[static_cast<std::size_t>(b)].row(s) = c.col(b).transpose();
      }
      sample_ctg.push_back(std::move(ctg));
      Eigen::VectorXd liw(k_max);
      for (int s = 0; s < k_max; ++s)
        liw(s) = irl_traj::log_importance(d, i, demo[i], xs[static_cast<std::size_t>(s)], o.sample_sigma, dense_r[i]);
      sample_liw.push_back(std::move(liw));
      // How locally optimal the demonstration is: samples that the expert's own cost prefers.
      better[run_index] += static_cast<int>(((m * w_star).array() < w_star.dot(phi_star[i])).count());
      sample_change[run_index].row(static_cast<Index>(i)) +=
          sample_change_by_feature(m, phi_star[i], w_star).transpose();
      sample_phi.push_back(std::move(m));
    }
    // Re-solves every problem under w with the demonstration's seed: the cost difference.
    auto evaluate = [&](RunResult& rr) {
      rr.done = true;
      compare_weights(w_star, rr);
      double diff = 0.0;
      rr.difference_by_feature = Eigen::VectorXd::Zero(F);
      rr.difference_by_instance.resize(static_cast<Index>(P));
      for (std::size_t i = 0; i < P; ++i) {
        const motif::Result<7> r = irl_traj::solve(d, i, rr.weights);
        if (!std::isfinite(r.cost)) ++rr.resolve_unsettled;
        const Eigen::VectorXd delta = irl_traj::summed_features(d, r.trajectory, dts[i], w, buf) - phi_star[i];
        rr.difference_by_instance(static_cast<Index>(i)) = w_star.dot(delta);
        diff += rr.difference_by_instance(static_cast<Index>(i));
        rr.difference_by_feature += w_star.cwiseProduct(delta) / static_cast<double>(P);
      }
      rr.cost_difference = diff / static_cast<double>(P);
      rr.normalised = diff / true_total;
    };
    for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
      const std::string& method = o.methods[mi];
      if (method == "cioc") {
        // One fit (in run 0), reported at every K: derivatives of the features at each
        // demonstration, each feature divided by the RMS of its gradient over the
        // demonstrations (CIOC has no samples to take a spread from), the squared rates held
        // non-negative as PI LOC, lambda cross-validated with a fold per problem.
        if (run_index != 0) continue;
        const auto tf = std::chrono::steady_clock::now();
        std::vector<motif::CiocExample> examples;
        for (std::size_t i = 0; i < P; ++i) examples.push_back(irl_traj::cioc_example(d, demo[i], dts[i]));
        Eigen::VectorXd scale = Eigen::VectorXd::Zero(F);
        Index coordinates = 0;
        for (const auto& e : examples) {
          scale += e.gradients.colwise().squaredNorm().transpose();
          coordinates += e.gradients.rows();
        }
        scale = (scale / static_cast<double>(coordinates)).cwiseSqrt();
        for (Index j = 0; j < F; ++j)
          if (!(scale(j) > 0.0)) scale(j) = 1.0;
        for (auto& e : examples) {
          e.gradients = e.gradients * scale.cwiseInverse().asDiagonal();
          e.hessians = e.hessians * scale.cwiseInverse().asDiagonal();
        }
        motif::CiocParameters cp;
        cp.non_negative = sign_mask;
        cp.lambda_path = o.lambda_path;
        // The seed's lambda grid per free coordinate: CIOC's data term grows with the 700
        // coordinates of a demonstration as PI LOC's does not.
        const double per = static_cast<double>(examples.front().gradients.rows());
        const motif::CiocCrossValidation cv =
            motif::cross_validate_cioc(examples, static_cast<int>(P), cp, 256.0 * per, per / 256.0);
        // Does w* itself make the demonstrations local minima (H(w*) positive definite)?
        for (const auto& e : examples)
          cioc_definite_under_w_star += std::isfinite(motif::cioc_loss({e}, w_star.cwiseProduct(scale), 0.0)) ? 1 : 0;
        RunResult rr;
        rr.weights = cv.fit.weights.cwiseQuotient(scale);
        rr.lambda = cv.lambda;
        rr.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
        cioc_shift = cv.fit.shift;
        cioc_stopped_early = cv.fit.shift_stopped_early;
        cioc_curve.take(cv);
        evaluate(rr);
        for (std::size_t ki = 0; ki < o.samples.size(); ++ki) results[mi][ki][0] = rr;
        continue;
      }
      if (method == "pi_opt") {
        if (o.opt_runs > 0 && static_cast<int>(run_index) >= o.opt_runs) continue;
        // Iteration k adds each problem's STOMP optimum under w_{k-1} (a seed per run,
        // iteration and problem). The fit runs in features divided by their spread over the
        // demonstrations (PI OPT has no local samples to take it from), with the squared rates
        // held non-negative as PI LOC; w_0 is all ones in the planner's units.
        Eigen::MatrixXd demos(static_cast<Index>(P), F);
        for (std::size_t i = 0; i < P; ++i) demos.row(static_cast<Index>(i)) = phi_star[i].transpose();
        const Eigen::VectorXd scale = feature_spread(demos);
        std::vector<Eigen::VectorXd> scaled;
        for (const auto& p : phi_star) scaled.push_back(p.cwiseQuotient(scale));
        motif::PiOptParameters pp;
        pp.iterations = k_max;
        pp.folds = static_cast<int>(P);
        pp.irl.non_negative = sign_mask;
        pp.irl.lambda_path = o.lambda_path;
        pp.initial_weights = scale;  // ones, in scaled units
        pp.cross_validate_at = o.samples;
        int optima_colliding = 0;  // over the iterations so far and the problems
        auto optimum = [&](int k, std::size_t i, const Eigen::VectorXd& w_scaled) {
          const std::uint64_t seed = 9000000ULL + 100000ULL * run_index + 100ULL * static_cast<std::uint64_t>(k) + i;
          const motif::Result<7> r = irl_traj::solve(d, i, w_scaled.cwiseQuotient(scale), seed);
          const Eigen::VectorXd phi = irl_traj::summed_features(d, r.trajectory, dts[i], w, buf);
          const Eigen::VectorXd& added = phi.allFinite() ? phi : phi_star[i];  // a diverged solve teaches nothing
          optima_colliding += added(f.collision_row()) > 0.0;
          return Eigen::VectorXd(added.cwiseQuotient(scale));
        };
        std::size_t next = 0;
        const auto tf = std::chrono::steady_clock::now();
        motif::pi_opt(scaled, optimum, pp, [&](int k, const Eigen::VectorXd& w_scaled, double lambda) {
          if (next >= o.samples.size() || k != o.samples[next]) return;
          RunResult rr;
          rr.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
          rr.weights = w_scaled.cwiseQuotient(scale);
          rr.lambda = lambda;
          rr.samples_colliding = optima_colliding / (static_cast<double>(k) * static_cast<double>(P));
          evaluate(rr);
          results[mi][next++][run_index] = rr;
        });
        continue;
      }
      for (std::size_t ki = 0; ki < o.samples.size(); ++ki) {
        const Index k = o.samples[ki];
        Eigen::MatrixXd all(static_cast<Index>(P) * (k + 1), F);
        for (std::size_t i = 0; i < P; ++i) {
          all.row(static_cast<Index>(i) * (k + 1)) = phi_star[i].transpose();
          all.middleRows(static_cast<Index>(i) * (k + 1) + 1, k) = sample_phi[i].topRows(k);
        }
        const Eigen::VectorXd scale = feature_spread(all);
        RunResult rr;
        int colliding = 0;
        for (std::size_t i = 0; i < P; ++i)
          colliding += static_cast<int>((sample_phi[i].col(f.collision_row()).head(k).array() > 0.0).count());
        rr.samples_colliding = colliding / (static_cast<double>(k) * static_cast<double>(P));
        const auto tf = std::chrono::steady_clock::now();
        if (method == "relent") {
          std::vector<motif::RelEntExample> examples;
          for (std::size_t i = 0; i < P; ++i)
            examples.push_back({phi_star[i].cwiseQuotient(scale),
                                sample_phi[i].topRows(k) * scale.cwiseInverse().asDiagonal(), sample_liw[i].head(k)});
          const Eigen::VectorXd slack = motif::hoeffding_slack(examples, 0.05);
          const motif::RelEntFit fit = motif::fit_relent(examples, slack);
          rr.weights = fit.weights.cwiseQuotient(scale);
          const auto diag = motif::relent_effective_sample_size(examples, fit.weights);
          rr.ess = median(diag.effective_sample_size);
          rr.largest_weight = mean(diag.largest_weight);
          rr.zero_optimality = motif::relent_zero_optimality(examples, slack);
        } else {
          // Start-major, so that example j belongs to problem j mod P: the folds are the problems.
          std::vector<motif::IrlExample> examples;
          for (int b = 0; b < starts; ++b)
            for (std::size_t i = 0; i < P; ++i)
              examples.push_back(
                  {demo_ctg[i].col(b).cwiseQuotient(scale),
                   sample_ctg[i][static_cast<std::size_t>(b)].topRows(k) * scale.cwiseInverse().asDiagonal()});
          motif::IrlParameters params;
          if (method == "pi_loc") params.non_negative = sign_mask;
          params.lambda_path = o.lambda_path;
          const motif::IrlCrossValidation cv = motif::cross_validate_irl(examples, static_cast<int>(P), params);
          rr.weights = cv.fit.weights.cwiseQuotient(scale);  // back to the planner's units
          rr.lambda = cv.lambda;
        }
        rr.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
        evaluate(rr);
        results[mi][ki][run_index] = rr;
      }
    }
  });
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi)
    for (std::size_t ki = 0; ki < o.samples.size(); ++ki) {
      std::vector<double> v;
      for (const auto& r : results[mi][ki])
        if (r.done) v.push_back(r.cost_difference);
      std::cout << o.methods[mi] << " K " << o.samples[ki] << ": cost difference " << mean(v) << " +- " << sd(v)
                << "\n";
    }

  const double better_fraction = std::accumulate(better.begin(), better.end(), 0.0) /
                                 (static_cast<double>(o.runs) * static_cast<double>(P) * k_max);
  std::cout << "samples cheaper than their demonstration under w*: " << 100.0 * better_fraction << "%\n";
  // Learned costs plan again: the 42 ordered cabinet pairs of the shelf experiment planned
  // under PI LOC's weights (last run, largest K) and under w*, each FCL-checked, with the
  // true cost of both plans.
  struct Replan {
    int pairs = 0, learned_free = 0, true_free = 0;
    double gap_mean = 0.0, gap_median = 0.0;
  } replan;
  const auto pi_loc = std::find(o.methods.begin(), o.methods.end(), "pi_loc");
  if (!o.quick && pi_loc != o.methods.end()) {
    const Eigen::VectorXd learned = results[static_cast<std::size_t>(pi_loc - o.methods.begin())].back().back().weights;
    const auto pairs = irl_traj::all_pairs(d);
    std::vector<double> gaps(pairs.size());
    std::vector<int> free_learned(pairs.size()), free_true(pairs.size());
    pool.parallel_for(pairs.size(), [&](std::size_t j, std::size_t) {
      irl_traj::Features::Workspace w = f.make_workspace();
      Eigen::MatrixXd buf;
      const double dt = d.problem(pairs[j]).dt();
      const motif::Result<7> a = irl_traj::solve(d, pairs[j], learned, 8000 + j);
      const motif::Result<7> b = irl_traj::solve(d, pairs[j], w_star, 8000 + j);
      free_learned[j] = motif::trajectory_collision_free(d.wam.chain, d.wam.capsules, a.trajectory, d.scene);
      free_true[j] = motif::trajectory_collision_free(d.wam.chain, d.wam.capsules, b.trajectory, d.scene);
      gaps[j] = w_star.dot(irl_traj::summed_features(d, a.trajectory, dt, w, buf) -
                           irl_traj::summed_features(d, b.trajectory, dt, w, buf));
    });
    replan.pairs = static_cast<int>(pairs.size());
    replan.learned_free = std::accumulate(free_learned.begin(), free_learned.end(), 0);
    replan.true_free = std::accumulate(free_true.begin(), free_true.end(), 0);
    replan.gap_mean = mean(gaps);
    replan.gap_median = median(gaps);
    std::cout << "re-planned " << replan.pairs << " cabinet pairs: collision-free (FCL) " << replan.learned_free
              << " with the learned cost, " << replan.true_free << " with w*; true-cost gap mean " << replan.gap_mean
              << ", median " << replan.gap_median << "\n";
  }

  std::ofstream json(o.out / "fig4_3_trajectory.json");
  json.precision(8);
  json << "{\n  \"domain\": \"trajectory\", \"threads\": " << o.threads << ", \"runs\": " << o.runs
       << ", \"seed\": " << o.seed << ", \"quick\": " << (o.quick ? "true" : "false") << ",\n  \"sample_counts\": ";
  write_array(json, o.samples);
  json << ",\n  \"setup\": {\"problems\": [";
  for (std::size_t i = 0; i < P; ++i) json << (i ? ", " : "") << "\"" << d.problems[i].name << "\"";
  const auto& fp = f.parameters();
  json << "], \"features\": " << F << ", \"waypoints\": 100, \"duration\": 5, \"control_weight\": 0"
       << ", \"stomp_iterations\": " << irl_traj::stomp_iterations << ", \"stomp_decay\": " << irl_traj::stomp_decay
       << ", \"stomp_rollouts\": 5, \"stomp_reused_rollouts\": 5, \"stomp_sigma0\": 0.4"
       << ", \"sample_sigma\": " << o.sample_sigma << ", \"potential_epsilon\": " << fp.potential_epsilon
       << ", \"sigmoid_slope\": " << fp.sigmoid_slope << ", \"sigmoid_centres\": ";
  write_array(json, fp.sigmoid_centres);
  json << ", \"folds\": " << P << ", \"lambda_path\": \"" << lambda_path_name(o.lambda_path) << "\""
       << ", \"feature_scaling\": \"sd over demonstrations and samples\""
       << ", \"expert_collision_columns\": " << expert_collision_columns
       << ", \"samples_cheaper_than_demonstration\": " << better_fraction << ", \"cioc_step\": " << irl_traj::cioc_step
       << ", \"cioc_feature_scaling\": \"rms gradient over the demonstrations\", \"cioc_final_shift\": " << cioc_shift
       << ", \"cioc_shift_stopped_early\": " << (cioc_stopped_early ? "true" : "false")
       << ", \"cioc_demonstrations_locally_optimal_under_w_star\": " << cioc_definite_under_w_star;
  cioc_curve.write(json);
  {
    Eigen::MatrixXd by_problem = Eigen::MatrixXd::Zero(static_cast<Index>(P), F);
    for (const auto& m : sample_change) by_problem += m;
    by_problem /= static_cast<double>(o.runs) * k_max;  // per sample
    json << ", \"sample_true_cost_change_by_feature\": ";
    write_vector(json, by_problem.colwise().mean().transpose());
    json << ", \"sample_true_cost_change_by_problem\": [";
    for (Index i = 0; i < by_problem.rows(); ++i) {
      json << (i ? ", " : "");
      write_vector(json, by_problem.row(i).transpose());
    }
    json << "]";
  }
  json << ", \"cost_to_go_starts\": " << starts << ", \"true_total_cost\": " << true_total << "},\n  \"w_star\": ";
  write_vector(json, w_star);
  json << ",\n  \"feature_names\": ";
  write_names(json, f.feature_names());
  json << ",\n  \"replan\": {\"pairs\": " << replan.pairs << ", \"learned_collision_free\": " << replan.learned_free
       << ", \"true_collision_free\": " << replan.true_free << ", \"true_cost_gap_mean\": " << replan.gap_mean
       << ", \"true_cost_gap_median\": " << replan.gap_median << ", \"weights\": \"pi_loc, last run, largest K\"}";
  json << ",\n  \"methods\": {\n";
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi)
    write_method(json, o.methods[mi], o.samples, results[mi], mi + 1 == o.methods.size());
  json << "  },\n  \"seconds\": " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
       << "\n}\n";
  std::cout << "wrote " << (o.out / "fig4_3_trajectory.json").string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.out);
  int rc = 0;
  if (o.ik) rc = run_ik(o);
  if (rc == 0 && o.trajectory) rc = run_trajectory(o);
  return rc;
}
