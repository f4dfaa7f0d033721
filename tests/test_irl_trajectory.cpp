// The trajectory domain of Fig 4.3(b): the 36 features of costs/arm_trajectory_features.hpp
// against independent computations on the WAM in the shelf world, the round trip from a fit to
// the planner's cost object, and the protocol's zero (examples/irl_trajectory_setup.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <motif/irl/path_integral_irl.hpp>

#include "irl_trajectory_setup.hpp"

using irl_traj::Vec7;
using motif::Index;

namespace {

const irl_traj::Domain& domain() {
  static const std::unique_ptr<irl_traj::Domain> d = irl_traj::make_domain();
  return *d;
}

// A smooth joint trajectory q(t) = q0 + b sin(c t) over T columns, and its exact rates.
struct Smooth {
  Vec7 q0, b, c;
  Vec7 q(double t) const { return q0 + b.cwiseProduct((c * t).array().sin().matrix()); }
  Vec7 qd(double t) const { return b.cwiseProduct(c).cwiseProduct((c * t).array().cos().matrix()); }
};

Smooth smooth_motion() {
  Smooth s;
  s.q0 << 0.2, -0.4, 0.1, 1.2, 0.3, -0.2, 0.5;
  s.b << 0.3, 0.2, -0.25, 0.3, 0.4, -0.3, 0.2;
  s.c << 1.0, 1.5, 0.7, 1.2, 2.0, 0.9, 1.4;
  return s;
}

TEST(ArmTrajectoryFeatures, HasTheSeedsThirtySixNamedRows) {
  const irl_traj::Features& f = domain().features;
  EXPECT_EQ(f.feature_count(), 36);
  const auto names = f.feature_names();
  ASSERT_EQ(static_cast<Index>(names.size()), 36);
  EXPECT_EQ(names[static_cast<std::size_t>(f.potential_row())], "potential");
  EXPECT_EQ(names[static_cast<std::size_t>(f.collision_row())], "collision");
  EXPECT_EQ(names[static_cast<std::size_t>(f.rate_row())], "ee_vx");
  EXPECT_EQ(names[static_cast<std::size_t>(f.joint_acceleration_row(6))], "qdd[6]");
  EXPECT_EQ(names.back(), "posture");
  EXPECT_EQ(domain().problems.size(), 6u);
}

// Rates against the exact ones of a smooth motion: joint and tool velocities (J qdot), the
// angular velocity (J_w qdot) and the accelerations (d/dt of J qdot by a fine central
// difference), squared; O(dt^2) apart inside the trajectory.
TEST(ArmTrajectoryFeatures, RatesMatchAnIndependentComputation) {
  const irl_traj::Features& f = domain().features;
  const auto& wam = domain().wam;
  const Smooth m = smooth_motion();
  const Index T = 801;
  const double dt = 2.0 / static_cast<double>(T - 1);
  motif::Trajectory<7> x(7, T);
  for (Index t = 0; t < T; ++t) x.col(t) = m.q(static_cast<double>(t) * dt);
  Eigen::MatrixXd phi(f.feature_count(), T);
  f.features(x, dt, phi);
  motif::ChainData<7> data;
  Eigen::Matrix<double, 6, 7> jac;
  auto twist = [&](double t) {  // the tool point's [v; w] at time t
    motif::forward_kinematics(wam.chain, m.q(t), data);
    motif::jacobian(wam.chain, data, 7, wam.grasp.translation, jac);
    return Eigen::Matrix<double, 6, 1>(jac * m.qd(t));
  };
  double worst = 0.0;
  for (const Index t : {Index(50), Index(300), Index(555), Index(790)}) {
    const double time = static_cast<double>(t) * dt;
    const Eigen::Matrix<double, 6, 1> v = twist(time);
    const double h = 1e-5;
    const Eigen::Matrix<double, 6, 1> a = (twist(time + h) - twist(time - h)) / (2.0 * h);
    Eigen::Matrix<double, 12, 1> expect;
    expect << v.head<3>().array().square(), v.tail<3>().array().square(), a.head<3>().array().square(),
        a.tail<3>().array().square();
    for (Index r = 0; r < 12; ++r) {
      const double got = phi(f.rate_row() + r, t);
      EXPECT_NEAR(got, expect(r), 2e-3 * std::max(1.0, expect(r))) << "row " << r << " column " << t;
      worst = std::max(worst, std::abs(got - expect(r)));
    }
    for (Index j = 0; j < 7; ++j) {
      const double qd = m.qd(time)(j);
      EXPECT_NEAR(phi(f.joint_velocity_row(j), t), qd * qd, 1e-4) << j;
    }
  }
  EXPECT_GT(worst, 0.0);  // finite differences, not the same formula
}

// At the ends the arm is at rest before the first and after the last column: the rates there
// are those of the repeated column, computed here by hand.
TEST(ArmTrajectoryFeatures, EndColumnsRepeatTheEndpoint) {
  const irl_traj::Features& f = domain().features;
  const Smooth m = smooth_motion();
  const Index T = 12;
  const double dt = 0.05;
  motif::Trajectory<7> x(7, T);
  for (Index t = 0; t < T; ++t) x.col(t) = m.q(static_cast<double>(t) * dt);
  Eigen::MatrixXd phi(f.feature_count(), T);
  f.features(x, dt, phi);
  for (Index j = 0; j < 7; ++j) {
    const double qd0 = (x(j, 1) - x(j, 0)) / (2.0 * dt), qdd0 = (x(j, 1) - x(j, 0)) / (dt * dt);
    EXPECT_DOUBLE_EQ(phi(f.joint_velocity_row(j), 0), qd0 * qd0);
    EXPECT_DOUBLE_EQ(phi(f.joint_acceleration_row(j), 0), qdd0 * qdd0);
    const double qdl = (x(j, T - 1) - x(j, T - 2)) / (2.0 * dt);
    EXPECT_DOUBLE_EQ(phi(f.joint_velocity_row(j), T - 1), qdl * qdl);
  }
  EXPECT_DOUBLE_EQ(phi(f.approach_row(), T - 1), 0.0);  // aligned with itself at the goal
  EXPECT_TRUE((phi.row(f.approach_row()).array() >= -1e-15).all());
  EXPECT_TRUE((phi.row(f.approach_row()).array() <= 2.0).all());
}

// Obstacle rows, the collision flag and the posture against per-sphere brute force in the
// shelf, on a trajectory that passes through a plank.
TEST(ArmTrajectoryFeatures, ObstacleRowsMatchBruteForce) {
  const irl_traj::Domain& d = domain();
  const irl_traj::Features& f = d.features;
  const auto& wam = d.wam;
  const motif::Problem<7> p = d.problem(d.problems[1]);
  const motif::Trajectory<7> x = p.straight_line();
  const Index T = x.cols();
  const double dt = p.dt();
  Eigen::MatrixXd phi(f.feature_count(), T);
  f.features(x, dt, phi);
  const auto& fp = f.parameters();
  auto centre = [&](Index t, const motif::BodySphere& b) {
    motif::ChainData<7> data;
    motif::forward_kinematics(wam.chain, Vec7(x.col(std::clamp<Index>(t, 0, T - 1))), data);
    return motif::link_point(wam.chain, data, b.link, b.center);
  };
  int colliding = 0;
  for (Index t = 0; t < T; t += 7) {
    double potential = 0.0;
    Eigen::VectorXd sig = Eigen::VectorXd::Zero(static_cast<Index>(fp.sigmoid_centres.size()));
    for (const motif::BodySphere& b : wam.spheres) {
      const double speed = (centre(t + 1, b) - centre(t - 1, b)).norm() / (2.0 * dt);
      const double dist = d.field.distance(centre(t, b)) - b.radius;
      const double e = fp.potential_epsilon;
      potential += speed * (dist < 0 ? e / 2 - dist : dist < e ? (dist - e) * (dist - e) / (2 * e) : 0.0);
      for (Index k = 0; k < sig.size(); ++k)
        sig(k) += speed / (1.0 + std::exp(fp.sigmoid_slope * (dist - fp.sigmoid_centres[static_cast<std::size_t>(k)])));
    }
    EXPECT_NEAR(phi(f.potential_row(), t), potential, 1e-9 * std::max(1.0, potential)) << t;
    for (Index k = 0; k < sig.size(); ++k) EXPECT_NEAR(phi(f.sigmoid_row(k), t), sig(k), 1e-9 * std::max(1.0, sig(k)));
    const bool hit = motif::robot_collides(wam.chain, wam.capsules, Vec7(x.col(t)), d.scene);
    EXPECT_EQ(phi(f.collision_row(), t), hit ? 1.0 : 0.0) << t;
    colliding += hit;
    EXPECT_DOUBLE_EQ(phi(f.posture_row(), t), f.posture().value(Vec7(x.col(t))));
  }
  EXPECT_GT(colliding, 0);  // the straight line does pass through the shelf
}

// Fit -> weights -> the planner's cost: SignedWeightedSum over the features evaluates
// w . features per column, for learned (signed) weights.
TEST(ArmTrajectoryFeatures, LearnedWeightsAreThePlannersCost) {
  const irl_traj::Domain& d = domain();
  const irl_traj::Features& f = d.features;
  const motif::Problem<7> p = d.problem(d.problems[0]);
  const motif::Trajectory<7> demo = p.minimum_control();
  motif::Xoshiro256 rng(3);
  std::vector<motif::IrlExample> examples;
  irl_traj::Features::Workspace ws = f.make_workspace();
  Eigen::MatrixXd buf;
  for (int e = 0; e < 3; ++e) {
    const auto xs = irl_traj::samples(d, 0, demo, 8, rng);
    motif::IrlExample ex{irl_traj::summed_features(d, xs[0], p.dt(), ws, buf), Eigen::MatrixXd(7, 36)};
    for (int s = 1; s < 8; ++s)
      ex.samples.row(s - 1) =
          irl_traj::summed_features(d, xs[static_cast<std::size_t>(s)], p.dt(), ws, buf).transpose();
    examples.push_back(std::move(ex));
  }
  // Scale as the experiment does, so that the fit is well conditioned, then map back.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(36);
  for (Index j = 0; j < 36; ++j) scale(j) = std::max(1e-3, std::abs(examples[0].demonstration(j)));
  for (auto& ex : examples) {
    ex.demonstration = ex.demonstration.cwiseQuotient(scale);
    ex.samples = ex.samples * scale.cwiseInverse().asDiagonal();
  }
  const motif::IrlFit fit = motif::fit_irl(examples, 0.01);
  const Eigen::VectorXd w = fit.weights.cwiseQuotient(scale);
  ASSERT_TRUE((w.array() < 0.0).any());  // signed weights, as a fit gives
  const irl_traj::Cost cost(w, f);
  const motif::Trajectory<7> x = irl_traj::samples(d, 0, demo, 1, rng)[0];
  Eigen::VectorXd per_column(x.cols());
  cost.evaluate(x, p.dt(), per_column);
  Eigen::MatrixXd phi(36, x.cols());
  f.features(x, p.dt(), phi);
  const Eigen::VectorXd expect = phi.transpose() * w;
  for (Index t = 0; t < x.cols(); ++t)
    EXPECT_NEAR(per_column(t), expect(t), 1e-12 * std::max(1.0, std::abs(expect(t))));
  EXPECT_EQ(cost.weights(), w);
}

// The protocol's zero: learning w* exactly re-solves to the demonstration, bit for bit.
TEST(IrlTrajectory, TrueWeightsReproduceTheDemonstration) {
  const irl_traj::Domain& d = domain();
  const Eigen::VectorXd w = irl_traj::true_weights(d.features);
  EXPECT_EQ((w.array() != 0.0).count(), 16);
  const motif::Result<7> a = irl_traj::solve(d, 2, w), b = irl_traj::solve(d, 2, w);
  EXPECT_EQ(a.trajectory, b.trajectory);
  irl_traj::Features::Workspace ws = d.features.make_workspace();
  Eigen::MatrixXd buf;
  const double dt = d.problem(d.problems[2]).dt();
  const double diff = w.dot(irl_traj::summed_features(d, b.trajectory, dt, ws, buf) -
                            irl_traj::summed_features(d, a.trajectory, dt, ws, buf));
  EXPECT_EQ(diff, 0.0);
  // And STOMP did optimise: the expert's cost is below the straight line's.
  const double line = w.dot(irl_traj::summed_features(d, d.problem(d.problems[2]).minimum_control(), dt, ws, buf));
  EXPECT_LT(w.dot(irl_traj::summed_features(d, a.trajectory, dt, ws, buf)), 0.5 * line);
}

TEST(ArmTrajectoryFeatures, BadInput) {
  const irl_traj::Domain& d = domain();
  const irl_traj::Features& f = d.features;
  motif::Trajectory<7> x = d.problem(d.problems[0]).straight_line();
  Eigen::MatrixXd phi(36, x.cols());
  EXPECT_THROW(f.features(x, 0.0, phi), std::invalid_argument);
  EXPECT_THROW(f.features(x, std::nan(""), phi), std::invalid_argument);
  Eigen::MatrixXd wrong(35, x.cols());
  EXPECT_THROW(f.features(x, 0.05, wrong), std::invalid_argument);
  const motif::Trajectory<7> one = x.leftCols(1);
  Eigen::MatrixXd phi1(36, 1);
  EXPECT_THROW(f.features(one, 0.05, phi1), std::invalid_argument);
  auto params = f.parameters();
  params.sigmoid_slope = 0.0;
  using Plain = motif::ArmTrajectoryFeatures<irl_traj::Chain, motif::SignedDistanceField>;
  EXPECT_THROW(Plain(d.wam.chain, d.wam.spheres, d.field, params), std::invalid_argument);
  params = f.parameters();
  params.end_link = 8;
  EXPECT_THROW(Plain(d.wam.chain, d.wam.spheres, d.field, params), std::invalid_argument);
  params = f.parameters();
  params.approach_axis = Eigen::Vector3d(1, 1, 0);
  EXPECT_THROW(Plain(d.wam.chain, d.wam.spheres, d.field, params), std::invalid_argument);
  EXPECT_THROW(Plain(d.wam.chain, {}, d.field, f.parameters()), std::invalid_argument);
  // Without the optional rows: 34.
  EXPECT_EQ(Plain(d.wam.chain, d.wam.spheres, d.field, f.parameters()).feature_count(), 34);
  // Signed weights of the wrong size are refused by the planner's cost.
  EXPECT_THROW(irl_traj::Cost(Eigen::VectorXd::Zero(35), f), std::invalid_argument);
  // IRL's sign mask must match the features.
  motif::IrlParameters ip;
  ip.non_negative = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(5, true);
  std::vector<motif::IrlExample> ex{{Eigen::VectorXd::Zero(36), Eigen::MatrixXd::Ones(2, 36)}};
  EXPECT_THROW(motif::fit_irl(ex, 0.1, ip), std::invalid_argument);
}

}  // namespace
