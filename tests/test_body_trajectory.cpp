// The body trajectory generator (locomotion/body_trajectory.hpp): C2 Hermite segments, the
// cost against a numerical integral, the ZMP inside the shrunk triangles at 1 ms on a walk,
// infeasible triangles, warm starts and bad input.
#include <gtest/gtest.h>

#include <motif/locomotion/body_trajectory.hpp>

#include "message_of.hpp"

namespace {

using motif::Index;
using motif::PlanarState;
using motif::SupportPhase;

// A crawl over flat ground: feet at the corners of a 0.2 x 0.15 m rectangle, the gait LH,
// LF, RH, RF, each swing moving its foot `step` forward; phase k's support is the three feet
// on the ground while foot k swings.
std::vector<SupportPhase> crawl(int phases, double step, double duration) {
  // LF, RF, LH, RH as in robots::Leg.
  std::array<Eigen::Vector2d, 4> feet = {Eigen::Vector2d(0.1, 0.075), Eigen::Vector2d(0.1, -0.075),
                                         Eigen::Vector2d(-0.1, 0.075), Eigen::Vector2d(-0.1, -0.075)};
  const int order[4] = {2, 0, 3, 1};
  std::vector<SupportPhase> out;
  for (int k = 0; k < phases; ++k) {
    const int swing = order[k % 4];
    SupportPhase ph;
    ph.duration = duration;
    int n = 0;
    for (int l = 0; l < 4; ++l)
      if (l != swing) ph.support[static_cast<std::size_t>(n++)] = feet[static_cast<std::size_t>(l)];
    out.push_back(ph);
    feet[static_cast<std::size_t>(swing)].x() += step;
  }
  return out;
}

PlanarState centroid_start(const SupportPhase& ph) {
  PlanarState s;
  s.position = (ph.support[0] + ph.support[1] + ph.support[2]) / 3.0;
  return s;
}

TEST(BodyTrajectory, HermiteBasisInterpolatesItsEndStates) {
  for (double s : {0.0, 1.0}) {
    const auto b = motif::BodyTrajectory::basis(s);
    for (int i = 0; i < 6; ++i)
      for (int d = 0; d < 3; ++d) {
        // Weight i is the d-th derivative at end (i / 3): 1 for its own, 0 for the others.
        const bool own = (i % 3 == d) && ((i / 3 == 0) == (s == 0.0));
        EXPECT_NEAR(b[static_cast<std::size_t>(d)][static_cast<std::size_t>(i)], own ? 1.0 : 0.0, 1e-12)
            << "s " << s << " i " << i << " d " << d;
      }
  }
  // The derivatives against central differences.
  const double s = 0.37, h = 1e-5;
  const auto b = motif::BodyTrajectory::basis(s), bp = motif::BodyTrajectory::basis(s + h),
             bm = motif::BodyTrajectory::basis(s - h);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(b[1][i], (bp[0][i] - bm[0][i]) / (2 * h), 1e-8);
    EXPECT_NEAR(b[2][i], (bp[1][i] - bm[1][i]) / (2 * h), 1e-8);
  }
}

TEST(BodyTrajectory, WalkKeepsTheZmpInsideAtOneMillisecond) {
  const auto phases = crawl(4, 0.06, 0.35);
  motif::BodyTrajectoryParameters p;
  p.margin = 0.015;
  p.end_weight = 50.0;
  p.end_target = centroid_start(phases.back()).position + Eigen::Vector2d(0.03, 0.0);
  const auto r = motif::plan_body_trajectory(centroid_start(phases[0]), phases, p);
  ASSERT_EQ(r.status, motif::Status::Converged);
  EXPECT_EQ(r.variables, 24);
  EXPECT_EQ(r.constraints, 4 * 20 * 3 - 3);
  // Constraints hold at the samples; between them (every 18 ms) the ZMP may cut a corner by
  // a little: at 1 ms it keeps at least the margin less 1 mm away from the switches, and
  // stays inside (to 1 mm) at the switches, where the margin ramps to 0.
  const double away = motif::min_zmp_margin(r.trajectory, phases, 0.001, p.transition);
  EXPECT_GE(away, p.margin - 0.001);
  EXPECT_LE(away, 0.2);
  const double everywhere = motif::min_zmp_margin(r.trajectory, phases, 0.001);
  EXPECT_GE(everywhere, -0.001);
  EXPECT_LE(everywhere, away);
  // At 1 ms, against the ramped margin itself.
  for (std::size_t k = 0; k < phases.size(); ++k)
    for (double t = 0.0; t <= phases[k].duration; t += 0.001) {
      const Eigen::Vector2d z = r.trajectory.zmp_in_phase(static_cast<Index>(k), t);
      const double need = motif::ramped_margin(p.margin, p.transition, t, phases[k].duration);
      const auto h = motif::support_half_planes(phases[k].support, need);
      for (const auto& [n, o] : h) ASSERT_LE(n.dot(z), o + 0.001) << "phase " << k << " t " << t;
    }
  // The body moved forward (the target pulls it), and the trajectory is C2 at the knots.
  EXPECT_GT(r.trajectory.at(r.trajectory.duration()).position.x(), 0.03);
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < phases.size(); ++k) {
    t += phases[k].duration;
    const auto a = r.trajectory.at(t - 1e-9), b = r.trajectory.at(t + 1e-9);
    EXPECT_LE((a.position - b.position).norm(), 1e-8);
    EXPECT_LE((a.velocity - b.velocity).norm(), 1e-6);
    EXPECT_LE((a.acceleration - b.acceleration).norm(), 1e-4);
  }
  // The start is kept.
  EXPECT_LE((r.trajectory.at(0.0).position - centroid_start(phases[0]).position).norm(), 1e-12);
}

TEST(BodyTrajectory, CostIsTheIntegralOfSquaredAcceleration) {
  const auto phases = crawl(4, 0.05, 0.3);
  motif::BodyTrajectoryParameters p;
  p.end_weight = 20.0;
  p.end_target = Eigen::Vector2d(0.06, 0.01);
  PlanarState start = centroid_start(phases[0]);
  start.velocity = Eigen::Vector2d(0.05, 0.0);
  const auto r = motif::plan_body_trajectory(start, phases, p);
  ASSERT_EQ(r.status, motif::Status::Converged);
  // Simpson's rule per phase on a fine grid.
  double integral = 0.0;
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const double T = phases[k].duration;
    const int n = 2000;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      integral +=
          w * r.trajectory.in_phase(static_cast<Index>(k), T * i / n).acceleration.squaredNorm() * T / (3.0 * n);
    }
  }
  const Eigen::Vector2d end = r.trajectory.at(r.trajectory.duration()).position;
  integral += p.end_weight * (end - p.end_target).squaredNorm();
  EXPECT_NEAR(r.cost, integral, 1e-8 * (1.0 + integral));
}

TEST(BodyTrajectory, UnconstrainedFromRestStaysAtRest) {
  // Huge triangles: nothing binds; from rest with no end term the minimum is to stay.
  std::vector<SupportPhase> phases(3);
  for (auto& ph : phases) ph.support = {Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, -10), Eigen::Vector2d(0, 10)};
  const auto r = motif::plan_body_trajectory(PlanarState{}, phases);
  ASSERT_EQ(r.status, motif::Status::Converged);
  EXPECT_NEAR(r.cost, 0.0, 1e-12);
  EXPECT_LE(r.trajectory.at(0.5).position.norm(), 1e-10);
  EXPECT_TRUE(r.active.empty());
}

TEST(BodyTrajectory, TriangleSmallerThanTheMarginIsInfeasible) {
  auto phases = crawl(4, 0.06, 0.35);
  // Phase 2's triangle has an in-radius of about 5 mm; the margin is 1 cm.
  phases[2].support = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.03, 0), Eigen::Vector2d(0.015, 0.02)};
  motif::BodyTrajectoryParameters p;
  p.margin = 0.01;
  EXPECT_EQ(motif::plan_body_trajectory(centroid_start(phases[0]), phases, p).status, motif::Status::Infeasible);
  const auto l = motif::plan_body_trajectory_lengthening(centroid_start(phases[0]), phases, p, 3, 1.25);
  EXPECT_EQ(l.result.status, motif::Status::Infeasible);
  EXPECT_EQ(l.lengthened, 3);
  EXPECT_NEAR(l.phases[0].duration, 0.35 * 1.25 * 1.25 * 1.25, 1e-12);
  // Feasible: no lengthening.
  const auto ok = motif::plan_body_trajectory_lengthening(centroid_start(phases[0]), crawl(4, 0.06, 0.35), p);
  EXPECT_EQ(ok.result.status, motif::Status::Converged);
  EXPECT_EQ(ok.lengthened, 0);
}

TEST(BodyTrajectory, WarmStartGivesTheSameTrajectory) {
  const auto phases = crawl(4, 0.06, 0.35);
  motif::BodyTrajectoryParameters p;
  p.margin = 0.015;
  p.end_weight = 50.0;
  p.end_target = Eigen::Vector2d(0.08, 0.0);
  const PlanarState start = centroid_start(phases[0]);
  const auto cold = motif::plan_body_trajectory(start, phases, p);
  ASSERT_EQ(cold.status, motif::Status::Converged);
  ASSERT_FALSE(cold.active.empty());
  const auto warm = motif::plan_body_trajectory(start, phases, p, cold.active);
  ASSERT_EQ(warm.status, motif::Status::Converged);
  EXPECT_LE(warm.qp_iterations, cold.qp_iterations);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-10 * (1 + cold.cost));
}

TEST(BodyTrajectory, BadInputNamesTheArgument) {
  const auto message = [](auto&& f) { return motif::test::message_of(f); };
  const auto phases = crawl(2, 0.05, 0.3);
  EXPECT_NE(message([&] { motif::plan_body_trajectory(PlanarState{}, {}); }).find("'phases'"), std::string::npos);
  auto bad = phases;
  bad[1].duration = 0.0;
  EXPECT_NE(message([&] { motif::plan_body_trajectory(PlanarState{}, bad); }).find("phases.duration"),
            std::string::npos);
  bad = phases;
  bad[0].support[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { motif::plan_body_trajectory(PlanarState{}, bad); }).find("phases.support"),
            std::string::npos);
  PlanarState s;
  s.velocity.y() = std::numeric_limits<double>::infinity();
  EXPECT_NE(message([&] { motif::plan_body_trajectory(s, phases); }).find("start.velocity"), std::string::npos);
  motif::BodyTrajectoryParameters p;
  p.margin = -0.01;
  EXPECT_NE(message([&] { motif::plan_body_trajectory(PlanarState{}, phases, p); }).find("params.margin"),
            std::string::npos);
  p = {};
  p.samples_per_phase = 1;
  EXPECT_NE(message([&] { motif::plan_body_trajectory(PlanarState{}, phases, p); }).find("params.samples_per_phase"),
            std::string::npos);
  p = {};
  p.com_height = 0.0;
  EXPECT_NE(message([&] { motif::plan_body_trajectory(PlanarState{}, phases, p); }).find("params.com_height"),
            std::string::npos);
  EXPECT_NE(
      message([&] { motif::plan_body_trajectory_lengthening(PlanarState{}, phases, {}, 2, 1.0); }).find("'factor'"),
      std::string::npos);
  const auto r = motif::plan_body_trajectory(centroid_start(phases[0]), phases);
  EXPECT_NE(message([&] { motif::min_zmp_margin(r.trajectory, crawl(3, 0.05, 0.3)); }).find("'phases'"),
            std::string::npos);
}

}  // namespace
