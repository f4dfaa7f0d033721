// The body trajectory generator of the seed (sec 5.3.5): the centre of gravity over the
// next swing phases (one leg always swings: no four-leg support phase) as quintic segments,
// one per phase, minimising the integral of the squared acceleration, with the zero-moment
// point of the cart-table model,
//
//   zmp = p - (z_c / g) p'',
//
// inside each phase's support triangle shrunk by a margin at sampled times: linear
// constraints, a convex QP (optim/qp.hpp).
//
// Parametrisation: each segment is the quintic Hermite interpolant of its end states
// (position, velocity, acceleration), so the trajectory is C2 by construction and the start
// state is no variable. The QP's variables are the states at the ends of the phases, per
// axis (3 per phase and axis: 24 for four phases, where 48 coefficients would carry 24
// continuity equalities), and the cost is strictly convex in them (a segment with zero
// acceleration is fixed by its start), so no equality constraints and no regularisation.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/status.hpp"
#include "motif/core/types.hpp"
#include "motif/optim/qp.hpp"

namespace motif {

/// The COG's horizontal state.
struct PlanarState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero(), velocity = Eigen::Vector2d::Zero(),
                  acceleration = Eigen::Vector2d::Zero();
};

/// One swing phase: its duration and the triangle of the three feet on the ground.
struct SupportPhase {
  double duration = 0.3;
  std::array<Eigen::Vector2d, 3> support{};
};

struct BodyTrajectoryParameters {
  double com_height = 0.2;  ///< m, the cart-table's height (LittleDog's COG stands about 0.2 m up)
  double gravity = 9.81;    ///< m/s^2
  double margin = 0.02;     ///< m: the ZMP stays this far inside each support triangle ...
  /// ... except within `transition` seconds of a phase switch, where the margin ramps
  /// linearly to 0 at the switch: in a crawl every other switch passes between triangles that
  /// meet only on a diagonal, and the ZMP, continuous, must be on it then (the seed is silent
  /// on this; without a four-leg support phase there is no other way).
  double transition = 0.05;
  int samples_per_phase = 20;  ///< ZMP constraint times per phase, both ends included
  /// Optional pull of the final position towards `end_target`: end_weight |p(T) - target|^2
  /// (0: none). The receding horizon's way of asking for progress along the body path.
  double end_weight = 0.0;
  Eigen::Vector2d end_target = Eigen::Vector2d::Zero();
  QpParameters qp{};

  void validate(std::string_view where) const {
    detail::require_positive(where, "params.com_height", com_height);
    detail::require_positive(where, "params.gravity", gravity);
    detail::require_non_negative(where, "params.margin", margin);
    detail::require_non_negative(where, "params.transition", transition);
    detail::require_at_least(where, "params.samples_per_phase", samples_per_phase, 2);
    detail::require_non_negative(where, "params.end_weight", end_weight);
    detail::require_finite(where, "params.end_target", end_target);
  }
};

/// The COG trajectory: quintic Hermite segments between knot states.
class BodyTrajectory {
 public:
  BodyTrajectory() = default;
  BodyTrajectory(std::vector<PlanarState> knots, std::vector<double> durations, double zmp_factor)
      : knots_(std::move(knots)), durations_(std::move(durations)), zmp_factor_(zmp_factor) {}

  double duration() const noexcept {
    double t = 0.0;
    for (double d : durations_) t += d;
    return t;
  }
  const std::vector<PlanarState>& knots() const noexcept { return knots_; }
  const std::vector<double>& durations() const noexcept { return durations_; }

  double zmp_factor() const noexcept { return zmp_factor_; }

  /// The state at time t (clamped to [0, duration]); `phase` gets the segment's index.
  PlanarState at(double t, Index* phase = nullptr) const {
    Index k = 0;
    while (k + 1 < static_cast<Index>(durations_.size()) && t > durations_[static_cast<std::size_t>(k)]) {
      t -= durations_[static_cast<std::size_t>(k)];
      ++k;
    }
    if (phase) *phase = k;
    return in_phase(k, t);
  }

  /// The state at time t into phase k (clamped to the phase).
  PlanarState in_phase(Index k, double t) const {
    const double T = durations_[static_cast<std::size_t>(k)];
    const auto b = basis(std::clamp(t / T, 0.0, 1.0));
    const PlanarState& a = knots_[static_cast<std::size_t>(k)];
    const PlanarState& e = knots_[static_cast<std::size_t>(k + 1)];
    const std::array<Eigen::Vector2d, 6> y = {a.position, a.velocity * T, a.acceleration * T * T,
                                              e.position, e.velocity * T, e.acceleration * T * T};
    PlanarState out;
    for (std::size_t i = 0; i < 6; ++i) {
      out.position += b[0][i] * y[i];
      out.velocity += b[1][i] / T * y[i];
      out.acceleration += b[2][i] / (T * T) * y[i];
    }
    return out;
  }

  /// The cart-table ZMP at time t.
  Eigen::Vector2d zmp(double t) const {
    const PlanarState s = at(t);
    return s.position - zmp_factor_ * s.acceleration;
  }

  /// ... at time t into phase k.
  Eigen::Vector2d zmp_in_phase(Index k, double t) const {
    const PlanarState s = in_phase(k, t);
    return s.position - zmp_factor_ * s.acceleration;
  }

  /// Quintic Hermite basis on s in [0, 1] and its first two derivatives (in s), for the
  /// weights of (p0, p0', p0'', p1, p1', p1'').
  static std::array<std::array<double, 6>, 3> basis(double s) noexcept {
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    return {{{1 - 10 * s3 + 15 * s4 - 6 * s5, s - 6 * s3 + 8 * s4 - 3 * s5, 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5,
              10 * s3 - 15 * s4 + 6 * s5, -4 * s3 + 7 * s4 - 3 * s5, 0.5 * s3 - s4 + 0.5 * s5},
             {-30 * s2 + 60 * s3 - 30 * s4, 1 - 18 * s2 + 32 * s3 - 15 * s4, s - 4.5 * s2 + 6 * s3 - 2.5 * s4,
              30 * s2 - 60 * s3 + 30 * s4, -12 * s2 + 28 * s3 - 15 * s4, 1.5 * s2 - 4 * s3 + 2.5 * s4},
             {-60 * s + 180 * s2 - 120 * s3, -36 * s + 96 * s2 - 60 * s3, 1 - 9 * s + 18 * s2 - 10 * s3,
              60 * s - 180 * s2 + 120 * s3, -24 * s + 84 * s2 - 60 * s3, 3 * s - 12 * s2 + 10 * s3}}};
  }

 private:
  std::vector<PlanarState> knots_;  // phases + 1: the start, then each phase's end
  std::vector<double> durations_;
  double zmp_factor_ = 0.0;  // z_c / g
};

struct BodyTrajectoryResult {
  Status status = Status::NotRun;  ///< the QP's: Converged, Infeasible or MaxIterations
  BodyTrajectory trajectory;       ///< valid when Converged
  double cost = 0.0;               ///< integral of |p''|^2 (plus the end term)
  int qp_iterations = 0;
  Index variables = 0, constraints = 0;
  double seconds = 0.0;
  std::vector<Index> active;  ///< the QP's active set (a warm start for the next plan)
};

/// A triangle's edges as half-planes n'x <= o (n outward, unit), shrunk inwards by `margin`.
inline std::array<std::pair<Eigen::Vector2d, double>, 3> support_half_planes(const std::array<Eigen::Vector2d, 3>& t,
                                                                             double margin) {
  const double orientation = (t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x();
  std::array<std::pair<Eigen::Vector2d, double>, 3> h;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector2d e = t[(k + 1) % 3] - t[k];
    // Outward normal: the edge turned clockwise for a counter-clockwise triangle.
    Eigen::Vector2d n = orientation >= 0.0 ? Eigen::Vector2d(e.y(), -e.x()) : Eigen::Vector2d(-e.y(), e.x());
    const double len = n.norm();
    n = len > 0.0 ? Eigen::Vector2d(n / len) : Eigen::Vector2d::Zero();
    h[k] = {n, n.dot(t[k]) - margin};
  }
  return h;
}

/// The required margin at time t into a phase of duration T (the ramp near switches).
inline double ramped_margin(double margin, double transition, double t, double T) noexcept {
  if (transition <= 0.0) return margin;
  return margin * std::clamp(std::min(t, T - t) / transition, 0.0, 1.0);
}

/// The smallest distance of the ZMP inside its phase's (unshrunk) support triangle, checked
/// every `dt` seconds and at each phase's ends (negative: outside); times within `skip` of a
/// phase switch are left out (0: none).
inline double min_zmp_margin(const BodyTrajectory& traj, const std::vector<SupportPhase>& phases, double dt = 0.001,
                             double skip = 0.0) {
  constexpr std::string_view where = "motif::min_zmp_margin";
  detail::require_positive(where, "dt", dt);
  detail::require_non_negative(where, "skip", skip);
  detail::require_size(where, "phases", static_cast<Index>(phases.size()), static_cast<Index>(traj.durations().size()));
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const double T = traj.durations()[k];
    const auto h = support_half_planes(phases[k].support, 0.0);
    const int n = static_cast<int>(std::ceil(T / dt));
    for (int i = 0; i <= n; ++i) {
      const double t = std::min(T, i * dt);
      if (skip > 0.0 && std::min(t, T - t) < skip) continue;
      const Eigen::Vector2d z = traj.zmp_in_phase(static_cast<Index>(k), t);
      for (const auto& [normal, offset] : h) worst = std::min(worst, offset - normal.dot(z));
    }
  }
  return worst;
}

namespace detail {

// Q_ij = integral over [0, 1] of B_i''(s) B_j''(s) ds (the basis' second derivatives are
// cubics: 4-point Gauss-Legendre is exact).
inline const Eigen::Matrix<double, 6, 6>& hermite_acceleration_gram() {
  static const Eigen::Matrix<double, 6, 6> q = [] {
    const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
    const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
    Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < 4; ++k) {
      const auto b = BodyTrajectory::basis(0.5 * (x[k] + 1.0));
      for (std::size_t i = 0; i < 6; ++i)
        for (std::size_t j = 0; j < 6; ++j) m(Index(i), Index(j)) += 0.5 * w[k] * b[2][i] * b[2][j];
    }
    return m;
  }();
  return q;
}

}  // namespace detail

/// The COG over `phases` from `start`: minimum squared acceleration with the ZMP inside each
/// phase's support triangle shrunk by params.margin (ramped to 0 at the switches) at
/// params.samples_per_phase times (the
/// first phase's first sample is the start's own ZMP and is left out). A triangle whose
/// in-radius is below the margin, or a start too close to an edge, gives Infeasible.
/// `warm`: a previous result's active set.
namespace detail {

// The body trajectory's QP: minimise 1/2 x'Hx + g'x + constant subject to C x <= d, x the
// knot states (knot k >= 1, axis a, derivative j) at var(k, a, j), scaled (p, v tref, a tref^2).
struct BodyQp {
  Eigen::MatrixXd H, C;
  Eigen::VectorXd g, d;
  double constant = 0.0, tref = 0.0, zmp_factor = 0.0;
  static Index var(Index k, int a, int j) { return ((k - 1) * 2 + a) * 3 + j; }
};

inline BodyQp body_trajectory_qp(const PlanarState& start, const std::vector<SupportPhase>& phases,
                                 const BodyTrajectoryParameters& params) {
  constexpr std::string_view where = "motif::plan_body_trajectory";
  params.validate(where);
  if (phases.empty()) detail::fail_argument(where, "phases", "is empty");
  detail::require_finite(where, "start.position", start.position);
  detail::require_finite(where, "start.velocity", start.velocity);
  detail::require_finite(where, "start.acceleration", start.acceleration);
  double tref = 0.0;
  for (const auto& ph : phases) {
    detail::require_positive(where, "phases.duration", ph.duration);
    for (const auto& f : ph.support) detail::require_finite(where, "phases.support", f);
    tref += ph.duration / static_cast<double>(phases.size());
  }
  const Index P = static_cast<Index>(phases.size()), n = 6 * P, M = params.samples_per_phase;
  const double f = params.com_height / params.gravity;
  // Variable (knot k >= 1, axis a, derivative j): (p, v tref, a tref^2).
  const auto var = &BodyQp::var;
  const std::array<Eigen::Vector2d, 3> start_y = {start.position, start.velocity * tref,
                                                  start.acceleration * tref * tref};
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  double constant = 0.0;  // the cost's part fixed by the start (and the end target)
  const Eigen::Matrix<double, 6, 6>& Q = detail::hermite_acceleration_gram();
  // A segment's y_i (the Hermite weights) = scale_i * (variable index_i, or the start's value).
  const auto segment = [&](Index k, int a, std::array<Index, 6>& idx, std::array<double, 6>& scale,
                           std::array<double, 6>& known) {
    const double r = phases[static_cast<std::size_t>(k)].duration / tref;
    for (int j = 0; j < 3; ++j) {
      const double sc = j == 0 ? 1.0 : (j == 1 ? r : r * r);
      scale[std::size_t(j)] = scale[std::size_t(j + 3)] = sc;
      idx[std::size_t(j)] = k == 0 ? -1 : var(k, a, j);
      known[std::size_t(j)] = k == 0 ? start_y[std::size_t(j)](a) : 0.0;
      idx[std::size_t(j + 3)] = var(k + 1, a, j);
      known[std::size_t(j + 3)] = 0.0;
    }
  };
  for (Index k = 0; k < P; ++k) {
    const double T = phases[static_cast<std::size_t>(k)].duration, w = 2.0 / (T * T * T);
    for (int a = 0; a < 2; ++a) {
      std::array<Index, 6> idx;
      std::array<double, 6> scale, known;
      segment(k, a, idx, scale, known);
      for (std::size_t i = 0; i < 6; ++i)
        for (std::size_t j = 0; j < 6; ++j) {
          const double q = w * Q(Index(i), Index(j)) * scale[i] * scale[j];
          if (idx[i] >= 0 && idx[j] >= 0)
            H(idx[i], idx[j]) += q;
          else if (idx[i] >= 0)
            g(idx[i]) += q * known[j];
          else if (idx[j] < 0)
            constant += 0.5 * q * known[i] * known[j];
        }
    }
  }
  if (params.end_weight > 0.0)
    for (int a = 0; a < 2; ++a) {
      H(var(P, a, 0), var(P, a, 0)) += 2.0 * params.end_weight;
      g(var(P, a, 0)) -= 2.0 * params.end_weight * params.end_target(a);
      constant += params.end_weight * params.end_target(a) * params.end_target(a);
    }
  // ZMP rows: normal' zmp(s) <= offset at each sample.
  const Index rows = P * M * 3 - 3;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(rows, n);
  Eigen::VectorXd d(rows);
  Index row = 0;
  for (Index k = 0; k < P; ++k) {
    const double T = phases[static_cast<std::size_t>(k)].duration;
    const auto half = support_half_planes(phases[static_cast<std::size_t>(k)].support, 0.0);
    for (Index m = k == 0 ? 1 : 0; m < M; ++m) {
      const double s = double(m) / double(M - 1);
      const auto b = BodyTrajectory::basis(s);
      const double shrink = ramped_margin(params.margin, params.transition, s * T, T);
      for (const auto& [normal, unshrunk] : half) {
        const double offset = unshrunk - shrink;
        double rhs = offset;
        for (int a = 0; a < 2; ++a) {
          std::array<Index, 6> idx;
          std::array<double, 6> scale, known;
          segment(k, a, idx, scale, known);
          for (std::size_t j = 0; j < 6; ++j) {
            const double c = normal(a) * (b[0][j] - f * b[2][j] / (T * T)) * scale[j];
            if (idx[j] >= 0)
              C(row, idx[j]) += c;
            else
              rhs -= c * known[j];
          }
        }
        d(row++) = rhs;
      }
    }
  }
  BodyQp qp;
  qp.H = std::move(H);
  qp.g = std::move(g);
  qp.C = std::move(C);
  qp.d = std::move(d);
  qp.constant = constant;
  qp.tref = tref;
  qp.zmp_factor = f;
  return qp;
}

}  // namespace detail

inline BodyTrajectoryResult plan_body_trajectory(const PlanarState& start, const std::vector<SupportPhase>& phases,
                                                 const BodyTrajectoryParameters& params = {},
                                                 const std::vector<Index>& warm = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  const detail::BodyQp qp = detail::body_trajectory_qp(start, phases, params);
  const auto var = &detail::BodyQp::var;
  const Index P = static_cast<Index>(phases.size()), n = qp.H.rows();
  const double tref = qp.tref;
  BodyTrajectoryResult res;
  res.variables = n;
  res.constraints = qp.C.rows();
  QpSolver solver(qp.H);
  const QpResult sol = solver.solve(qp.g, Eigen::MatrixXd(0, n), Eigen::VectorXd(0), qp.C, qp.d, params.qp, warm);
  res.status = sol.status;
  res.qp_iterations = sol.iterations;
  res.active = sol.active;
  if (sol.status == Status::Converged) {
    std::vector<PlanarState> knots(static_cast<std::size_t>(P + 1));
    knots[0] = start;
    for (Index k = 1; k <= P; ++k)
      for (int a = 0; a < 2; ++a) {
        knots[std::size_t(k)].position(a) = sol.x(var(k, a, 0));
        knots[std::size_t(k)].velocity(a) = sol.x(var(k, a, 1)) / tref;
        knots[std::size_t(k)].acceleration(a) = sol.x(var(k, a, 2)) / (tref * tref);
      }
    std::vector<double> durations;
    for (const auto& ph : phases) durations.push_back(ph.duration);
    res.trajectory = BodyTrajectory(std::move(knots), std::move(durations), qp.zmp_factor);
    res.cost = 0.5 * sol.x.dot(qp.H * sol.x) + qp.g.dot(sol.x) + qp.constant;
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

/// plan_body_trajectory, with every phase lengthened by `factor` up to `retries` times while
/// it is infeasible (slower steps give the ZMP more room); the result says how often.
struct LengthenedBodyTrajectory {
  BodyTrajectoryResult result;
  std::vector<SupportPhase> phases;  ///< as planned (durations possibly lengthened)
  int lengthened = 0;
};

inline LengthenedBodyTrajectory plan_body_trajectory_lengthening(const PlanarState& start,
                                                                 std::vector<SupportPhase> phases,
                                                                 const BodyTrajectoryParameters& params = {},
                                                                 int retries = 3, double factor = 1.25) {
  constexpr std::string_view where = "motif::plan_body_trajectory_lengthening";
  detail::require_at_least(where, "retries", retries, 0);
  if (!(factor > 1.0) || !std::isfinite(factor))
    detail::fail_argument(where, "factor", "must be finite and > 1, got " + detail::describe(factor));
  LengthenedBodyTrajectory out;
  for (int attempt = 0;; ++attempt) {
    out.result = plan_body_trajectory(start, phases, params);
    if (out.result.status != Status::Infeasible || attempt == retries) break;
    for (auto& ph : phases) ph.duration *= factor;
    ++out.lengthened;
  }
  out.phases = std::move(phases);
  return out;
}

}  // namespace motif
