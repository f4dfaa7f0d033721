// An independent, deliberately naive STOMP for the seed's 2-D maps, written from the
// algorithm as the authors' code of June 2012 runs it (usc-clmc stomp, commit 98d678c:
// policy_improvement.cpp, stomp.cpp, covariant_movement_primitive.cpp, stomp_2d_test.cpp;
// read, not copied), next to motif::Stomp on the same maps and run count (issue 15, part 1).
//
//   motif_stomp_2d_reference [--runs R] [--threads T] [--maps MAZE,MAZE-BOOL,...] [--sigma0 S]
//
// Nothing of motif's optimiser is used here: dense matrices throughout (R^-1 by LU, the
// noise by a Cholesky factor of R^-1, M as a dense product), probabilities per dimension
// with that dimension's control cost as the authors' code takes them, the first waypoint's
// speed as their differentiation rule gives it (x_0 / dt: the stencil skips the missing
// left neighbour), the last segment to the goal uncharged. Only the map's ellipses and the
// collision check (the judge, not the algorithm) come from motif. If motif::Stomp and this
// agree on MAZE, the MAZE rate is the algorithm's, not an artefact of motif's banded code.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <motif/motif.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr int kPad = 6;  // padded steps at each end (7-point rules in the original code)

struct Setting {
  int waypoints = 100, rollouts = 50, iterations = 500;
  double duration = 1.0, control_weight = 1e-4, h = 10.0, sigma0 = 1.0, sigma_min = 0.01, inertia = 0.2;
  double resolution = 0.002;  // map sub-sampling step along a segment
  int max_samples = 20;
};

class DenseStomp2D {
 public:
  DenseStomp2D(const motif::CostMap2D& map, const Setting& s) : map_(map), s_(s) {
    const int n = s.waypoints, all = n + 2 * kPad;
    dt_ = s.duration / (n + 1);
    diff_ = Eigen::MatrixXd::Zero(all, all);  // backward velocity rule (x_i - x_{i-1}) / dt
    for (int i = 0; i < all; ++i) {
      diff_(i, i) = 1.0 / dt_;
      if (i > 0) diff_(i, i - 1) = -1.0 / dt_;
    }
    const Eigen::MatrixXd r_all = dt_ * diff_.transpose() * diff_;
    const Eigen::MatrixXd r = r_all.block(kPad, kPad, n, n);
    rinv_ = r.fullPivLu().inverse();
    chol_ = rinv_.llt().matrixL();
    m_ = rinv_;
    for (int j = 0; j < n; ++j) m_.col(j) /= n * rinv_(j, j);
    rinv_norm2_ = rinv_.squaredNorm();
  }

  struct Outcome {
    Eigen::MatrixXd trajectory;  // 2 x (N + 2), endpoints included
    double cost = 0.0;
  };

  Outcome solve(std::uint64_t seed) const {
    const int n = s_.waypoints, k_new = s_.rollouts;
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd theta(2, n);  // the straight line, evenly timed (least velocity cost)
    for (int t = 0; t < n; ++t) theta.col(t).setConstant(0.01 + 0.98 * (t + 1) / (n + 1));
    double sigma[2] = {s_.sigma0, s_.sigma0};

    std::vector<Eigen::MatrixXd> eps(static_cast<std::size_t>(k_new + 1), Eigen::MatrixXd::Zero(2, n));
    std::vector<Eigen::VectorXd> state(eps.size());
    std::vector<Eigen::MatrixXd> control(eps.size());
    Eigen::VectorXd mean_state = state_costs(theta);
    Eigen::MatrixXd mean_control = control_costs(theta);
    Outcome best{with_endpoints(theta), mean_state.sum() + mean_control.sum()};

    for (int it = 1; it <= s_.iterations; ++it) {
      // K new rollouts, evaluated at theta + M eps; from the second iteration on the noiseless
      // mean joins them with eps = 0 (its costs are those computed after the last update).
      const int k_all = it > 1 ? k_new + 1 : k_new;
      Eigen::VectorXd z(n);
      for (int k = 0; k < k_new; ++k) {
        for (int d = 0; d < 2; ++d) {
          for (int t = 0; t < n; ++t) z(t) = normal(gen);
          eps[static_cast<std::size_t>(k)].row(d) = (sigma[d] * (chol_ * z)).transpose();
        }
        const Eigen::MatrixXd projected = theta + (m_ * eps[static_cast<std::size_t>(k)].transpose()).transpose();
        state[static_cast<std::size_t>(k)] = state_costs(projected);
        control[static_cast<std::size_t>(k)] = control_costs(projected);
      }
      if (it > 1) {
        eps[static_cast<std::size_t>(k_new)].setZero();
        state[static_cast<std::size_t>(k_new)] = mean_state;
        control[static_cast<std::size_t>(k_new)] = mean_control;
      }

      for (int d = 0; d < 2; ++d) {
        // Rollout k's cost per timestep as dimension d sees it: state + d's control cost.
        Eigen::MatrixXd c(k_all, n);
        for (int k = 0; k < k_all; ++k) {
          const auto i = static_cast<std::size_t>(k);
          c.row(k) = state[i].transpose() + control[i].row(d);
        }
        // Per-timestep probabilities, min and max over every rollout and timestep.
        const double lo = c.minCoeff(), denom = std::max(c.maxCoeff() - lo, 1e-8);
        Eigen::MatrixXd p = (-s_.h * (c.array() - lo) / denom).exp().matrix();
        p.array().rowwise() /= p.colwise().sum().array();

        // Trajectory probabilities from the totals.
        const Eigen::VectorXd full = c.rowwise().sum();
        const double flo = full.minCoeff(), fden = std::max(full.maxCoeff() - flo, 1e-8);
        Eigen::VectorXd pf = (-s_.h * (full.array() - flo) / fden).exp();
        pf /= pf.sum();

        Eigen::VectorXd update = Eigen::VectorXd::Zero(n);
        double fit = 0.0;  // <sum_k pf_k eps_k eps_k', R^-1>_F
        for (int k = 0; k < k_all; ++k) {
          const Eigen::VectorXd e = eps[static_cast<std::size_t>(k)].row(d).transpose();
          update += (e.array() * p.row(k).transpose().array()).matrix();
          fit += pf(k) * e.dot(rinv_ * e);
        }
        sigma[d] = std::max((1.0 - s_.inertia) * sigma[d] + s_.inertia * std::sqrt(fit / rinv_norm2_), s_.sigma_min);
        theta.row(d) += (m_ * update).transpose();
      }

      mean_state = state_costs(theta);
      mean_control = control_costs(theta);
      best.cost = mean_state.sum() + mean_control.sum();
    }
    best.trajectory = with_endpoints(theta);
    return best;
  }

 private:
  static Eigen::MatrixXd with_endpoints(const Eigen::MatrixXd& free) {
    Eigen::MatrixXd x(2, free.cols() + 2);
    x.col(0).setConstant(0.01);
    x.col(x.cols() - 1).setConstant(0.99);
    x.middleCols(1, free.cols()) = free;
    return x;
  }

  double map_value(double x, double y) const {
    double c = 0.0;
    for (const auto& e : map_.ellipses()) {
      const double dx = (x - e.center.x()) / e.radii.x(), dy = (y - e.center.y()) / e.radii.y();
      const double d2 = dx * dx + dy * dy;
      if (d2 < 1.0) c = std::max(c, map_.boolean() ? 1.0 : 1.0 - d2);
    }
    for (const double v : {x, y}) c += 100.0 * (v < 0.0 ? -v : v > 1.0 ? v - 1.0 : 0.0);
    return c;
  }

  // Per waypoint: the map averaged over the segment from the previous waypoint (left rule,
  // one sample per `resolution`, at most `max_samples`), times dt times the speed.
  Eigen::VectorXd state_costs(const Eigen::MatrixXd& x) const {
    const int n = static_cast<int>(x.cols());
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    double px = 0.01, py = 0.01;
    for (int t = 0; t < n; ++t) {
      const double vx = (t > 0 ? x(0, t) - x(0, t - 1) : x(0, t)) / dt_;
      const double vy = (t > 0 ? x(1, t) - x(1, t - 1) : x(1, t)) / dt_;
      const double dx = x(0, t) - px, dy = x(1, t) - py;
      int samples = static_cast<int>(std::ceil(std::sqrt(dx * dx + dy * dy) / s_.resolution));
      samples = std::min(samples, s_.max_samples);
      double sum = 0.0;
      for (int i = 0; i < samples; ++i) {
        const double a = static_cast<double>(i) / samples;
        sum += map_value(px + a * dx, py + a * dy) * dt_ * std::sqrt(vx * vx + vy * vy);
      }
      c(t) = samples > 0 ? sum / samples : 0.0;
      px = x(0, t);
      py = x(1, t);
    }
    return c;
  }

  // Per dimension and waypoint: dt w v^2 of the padded trajectory, the padding's share
  // credited to the first and last waypoints.
  Eigen::MatrixXd control_costs(const Eigen::MatrixXd& x) const {
    const int n = static_cast<int>(x.cols()), all = n + 2 * kPad;
    Eigen::MatrixXd c(2, n);
    for (int d = 0; d < 2; ++d) {
      Eigen::VectorXd padded(all);
      padded.head(kPad).setConstant(0.01);
      padded.tail(kPad).setConstant(0.99);
      padded.segment(kPad, n) = x.row(d).transpose();
      const Eigen::VectorXd all_costs = dt_ * s_.control_weight * (diff_ * padded).array().square().matrix();
      c.row(d) = all_costs.segment(kPad, n).transpose();
      c(d, 0) += all_costs.head(kPad).sum();
      c(d, n - 1) += all_costs.tail(kPad).sum();
    }
    return c;
  }

  const motif::CostMap2D& map_;
  Setting s_;
  double dt_ = 0.0, rinv_norm2_ = 0.0;
  Eigen::MatrixXd diff_, rinv_, chol_, m_;
};

struct Tally {
  int free = 0, runs = 0;
  double mean_cost = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  std::cout << std::unitbuf;
  int runs = 100;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> maps{"MAZE", "MAZE-BOOL"};
  Setting s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--sigma0" && i + 1 < argc) {
      s.sigma0 = std::atof(argv[++i]);
    } else if (a == "--maps" && i + 1 < argc) {
      maps.clear();
      std::stringstream list(argv[++i]);
      for (std::string m; std::getline(list, m, ',');) maps.push_back(m);
    } else {
      std::cerr << "usage: motif_stomp_2d_reference [--runs R] [--threads T] [--maps A,B] [--sigma0 S]\n";
      return 2;
    }
  }
  if (runs < 1 || threads < 1 || !(s.sigma0 > 0.0)) {
    std::cerr << "motif_stomp_2d_reference: --runs and --threads must be >= 1 and --sigma0 > 0\n";
    return 2;
  }
  for (const auto& name : maps) {
    try {
      (void)motif::CostMap2D::named(name);
    } catch (const std::invalid_argument& e) {
      std::cerr << "motif_stomp_2d_reference: --maps: " << e.what() << "\n";
      return 2;
    }
  }

  motif::ThreadPool pool(static_cast<std::size_t>(threads));
  motif::Problem<2> problem;
  problem.start = Eigen::Vector2d(0.01, 0.01);
  problem.goal = Eigen::Vector2d(0.99, 0.99);
  problem.waypoints = s.waypoints;
  problem.duration = s.duration;
  problem.smoothness = {1.0, 0.0, 0.0};
  problem.control_weight = s.control_weight;
  motif::StompParameters sp;  // motif_stomp_2d's --variant original
  sp.rollouts = s.rollouts;
  sp.sigma0 = s.sigma0;
  sp.max_iterations = s.iterations;
  sp.evaluate_projected = true;
  sp.include_mean = true;
  sp.min_sigma = s.sigma_min;

  std::cout << "STOMP on the seed's 2-D maps, K " << s.rollouts << ", sigma0 " << s.sigma0 << ", adaptive, "
            << s.iterations << " iterations, " << runs << " runs (seeds 0.." << runs - 1 << ")\n"
            << std::left << std::setw(14) << "map" << std::setw(26) << "dense reference: free" << std::setw(14)
            << "mean cost" << std::setw(22) << "motif::Stomp: free"
            << "mean cost\n";
  for (const auto& name : maps) {
    const auto map = motif::CostMap2D::named(name);
    const motif::PathCost2D judge(map);
    const DenseStomp2D reference(map, s);
    std::vector<int> ref_free(static_cast<std::size_t>(runs)), lib_free(ref_free.size());
    std::vector<double> ref_cost(ref_free.size()), lib_cost(ref_free.size());
    pool.parallel_for(ref_free.size(), [&](std::size_t r, std::size_t) {
      const auto out = reference.solve(r);
      ref_free[r] = judge.collision_free(out.trajectory);
      ref_cost[r] = out.cost;
      motif::Stomp<2, motif::PathCost2D> stomp(problem, judge, sp);
      const auto result = stomp.solve(problem.minimum_control(), r);
      lib_free[r] = judge.collision_free(result.trajectory);
      lib_cost[r] = result.cost;
    });
    Tally ref{0, runs, 0.0}, lib{0, runs, 0.0};
    for (std::size_t r = 0; r < ref_free.size(); ++r) {
      ref.free += ref_free[r];
      lib.free += lib_free[r];
      ref.mean_cost += ref_cost[r] / runs;
      lib.mean_cost += lib_cost[r] / runs;
    }
    std::cout << std::setw(14) << name << std::setw(26) << (std::to_string(ref.free) + "/" + std::to_string(runs))
              << std::setw(14) << ref.mean_cost << std::setw(22)
              << (std::to_string(lib.free) + "/" + std::to_string(runs)) << lib.mean_cost << "\n";
  }
}
