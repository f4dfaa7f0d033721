// Fig 4.3 (seed sec 4.5): the cost difference w* . (phi~ - phi*) after learning a cost from
// demonstrations with K local samples each, against K. This program builds panel (a), the IK
// domain, with PI LOC (path-integral IRL on local samples, eq 4.6); the trajectory panel and
// the baselines PI OPT, RelEnt and CIOC are not built yet and are refused with exit code 2.
//
//   motif_irl_fig4_3 ik [--runs 20] [--samples 1,2,5,10,20,50,100] [--methods pi_loc]
//                       [--seed 1] [--threads 1] [--out DIR] [--quick]
//
// The protocol: a known sparse w* (irl_ik_setup.hpp) solves every instance by eq 4.8 from its
// start (the demonstration); per run, 100 samples per demonstration are drawn and projected
// onto the pose (the first K of that stream are the K-sample set, so the curves are nested);
// lambda by 5-fold cross-validation; the learned w~ re-solves every instance from the same
// start; the run's value is the mean over instances of w* . (phi(q~) - phi(q*)). Writes
// DIR/fig4_3_ik.json (plot with examples/plot_irl_fig4_3.py).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <motif/core/executor.hpp>
#include <numeric>
#include <sstream>

#include "irl_ik_setup.hpp"

namespace {

using irl_ik::Vec7;
using motif::Index;

struct Options {
  int runs = 20;
  std::vector<int> samples{1, 2, 5, 10, 20, 50, 100};
  std::uint64_t seed = 1;
  int threads = 1;
  std::filesystem::path out = "out";
  bool quick = false;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr
      << "motif_irl_fig4_3: " << why
      << "\nusage: motif_irl_fig4_3 ik [--runs N] [--samples K1,K2,...] [--methods pi_loc] [--seed S] [--threads T]"
         " [--out DIR] [--quick]\n";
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
  if (argc < 2) usage("name a domain");
  const std::string domain = argv[1];
  if (domain == "trajectory" || domain == "all") usage("the trajectory domain is not built yet (issue 11)");
  if (domain != "ik") usage("unknown domain '" + domain + "'");
  bool samples_given = false, runs_given = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--runs") {
      o.runs = positive_int(a, value());
      runs_given = true;
    } else if (a == "--samples") {
      o.samples.clear();
      std::stringstream ss(value());
      for (std::string k; std::getline(ss, k, ',');) o.samples.push_back(positive_int(a, k));
      std::sort(o.samples.begin(), o.samples.end());
      samples_given = true;
    } else if (a == "--methods") {
      const std::string m = value();
      if (m != "pi_loc") usage("only pi_loc is built yet (pi_opt, relent, cioc: issue 11), not '" + m + "'");
    } else if (a == "--threads") {
      o.threads = positive_int(a, value());
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(positive_int(a, value()));
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--quick") {
      o.quick = true;
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  if (o.quick) {  // for ctest: one run, two sample counts
    if (!runs_given) o.runs = 1;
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

template <class T>
void write_array(std::ostream& o, const std::vector<T>& v) {
  o << "[";
  for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
  o << "]";
}
void write_vector(std::ostream& o, const Eigen::VectorXd& v) {
  o << "[";
  for (Index i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v(i);
  o << "]";
}

struct RunResult {  // one run at one sample count
  double cost_difference = 0.0, normalised = 0.0, lambda = 0.0, cosine = 0.0, precision = 0.0, recall = 0.0;
  double fit_seconds = 0.0;
  int non_zero = 0, resolve_unsettled = 0;
  Eigen::VectorXd weights;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::filesystem::create_directories(o.out);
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
  // Runs are independent (each has its own random stream), so they run in parallel and the
  // output does not depend on the thread count.
  std::vector<std::vector<RunResult>> results(o.samples.size(),
                                              std::vector<RunResult>(static_cast<std::size_t>(o.runs)));
  std::vector<int> run_failures(static_cast<std::size_t>(o.runs), 0);
  motif::ThreadPool pool(static_cast<std::size_t>(o.threads));
  pool.parallel_for(static_cast<std::size_t>(o.runs), [&](std::size_t run_index, std::size_t) {
    const int run = static_cast<int>(run_index);
    int& projection_failures = run_failures[run_index];
    motif::Xoshiro256 rng(o.seed * 1000003ULL + static_cast<std::uint64_t>(run));
    // 100 (k_max) samples per demonstration; the first K are the K-sample set.
    std::vector<Eigen::MatrixXd> sample_phi;
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const auto qs = irl_ik::samples(wam, instances[i], demo[i], k_max, rng, projection_failures);
      Eigen::MatrixXd m(static_cast<Index>(qs.size()), F);
      Eigen::VectorXd phi(F);
      for (std::size_t s = 0; s < qs.size(); ++s) {
        f.features(qs[s], phi);
        m.row(static_cast<Index>(s)) = phi.transpose();
      }
      sample_phi.push_back(m);
    }
    for (std::size_t ki = 0; ki < o.samples.size(); ++ki) {
      const int k = o.samples[ki];
      std::vector<motif::IrlExample> examples;
      for (std::size_t i = 0; i < instances.size(); ++i)
        if (sample_phi[i].rows() > 0)
          examples.push_back({phi_star[i], sample_phi[i].topRows(std::min<Index>(k, sample_phi[i].rows()))});
      const auto tf = std::chrono::steady_clock::now();
      const motif::IrlCrossValidation cv = motif::cross_validate_irl(examples, 5);
      RunResult rr;
      rr.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count();
      rr.weights = cv.fit.weights;
      rr.lambda = cv.lambda;
      rr.non_zero = static_cast<int>((rr.weights.array() != 0.0).count());
      const double norms = rr.weights.norm() * w_star.norm();
      rr.cosine = norms > 0.0 ? rr.weights.dot(w_star) / norms : 0.0;
      int tp = 0, support = static_cast<int>((w_star.array() != 0.0).count());
      for (Index j = 0; j < F; ++j) tp += (rr.weights(j) != 0.0 && w_star(j) != 0.0);
      rr.precision = rr.non_zero ? static_cast<double>(tp) / rr.non_zero : 0.0;
      rr.recall = static_cast<double>(tp) / support;
      double diff = 0.0;
      Eigen::VectorXd phi(F);
      for (std::size_t i = 0; i < instances.size(); ++i) {
        const auto r = irl_ik::solve(f, rr.weights, instances[i]);
        if (r.status != motif::Status::Converged) ++rr.resolve_unsettled;
        f.features(r.q, phi);
        diff += w_star.dot(phi - phi_star[i]);
      }
      rr.cost_difference = diff / static_cast<double>(instances.size());
      rr.normalised = diff / true_total;
      results[ki][run_index] = rr;
    }
  });
  const int projection_failures = std::accumulate(run_failures.begin(), run_failures.end(), 0);
  for (std::size_t ki = 0; ki < o.samples.size(); ++ki)
    for (int run = 0; run < o.runs; ++run) {
      const RunResult& rr = results[ki][static_cast<std::size_t>(run)];
      std::cout << "run " << run << " K " << o.samples[ki] << ": cost difference " << rr.cost_difference << " (lambda "
                << rr.lambda << ", " << rr.non_zero << " non-zero, cosine " << rr.cosine << ")\n";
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
       << ", \"expert_unsettled\": " << expert_unsettled << ", \"projection_failures\": " << projection_failures
       << ", \"true_total_cost\": " << true_total << "},\n  \"w_star\": ";
  write_vector(json, w_star);
  json << ",\n  \"feature_names\": [";
  const auto names = f.feature_names();
  for (std::size_t i = 0; i < names.size(); ++i) json << (i ? ", " : "") << "\"" << names[i] << "\"";
  json << "],\n  \"methods\": {\"pi_loc\": {\n";
  for (std::size_t ki = 0; ki < o.samples.size(); ++ki) {
    std::vector<double> d, n, lam, cos, prec, rec, secs, nz, unset;
    for (const auto& r : results[ki]) {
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
    json << "    \"" << o.samples[ki] << "\": {\"cost_difference_mean\": " << mean(d)
         << ", \"cost_difference_sd\": " << sd(d) << ", \"cost_difference_median\": " << median(d)
         << ",\n      \"cost_difference\": ";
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
    json << ",\n      \"weights_last_run\": ";
    write_vector(json, results[ki].back().weights);
    json << "}" << (ki + 1 < o.samples.size() ? "," : "") << "\n";
  }
  json << "  }},\n  \"seconds\": " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
       << "\n}\n";
  std::cout << "wrote " << (o.out / "fig4_3_ik.json").string() << "\n";
  return 0;
}
