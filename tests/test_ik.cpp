#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/robot/ik.hpp>
#include <motif/robots/barrett_wam.hpp>

#include "test_models.hpp"

namespace {
Eigen::Matrix<double, 7, 1> random_q(motif::Xoshiro256& g, const motif::robots::BarrettWam& w, double shrink = 0.8) {
  return motif::test::random_configuration(g, w.chain, shrink);
}
}  // namespace

// Damped least squares reaches poses that some configuration reaches (position and
// orientation), from a nearby start.
TEST(InverseKinematics, ReachesReachablePoses) {
  const auto wam = motif::robots::barrett_wam();
  motif::Xoshiro256 g(21);
  motif::ChainData<7> data;
  int converged = 0;
  for (int n = 0; n < 100; ++n) {
    const auto q_goal = random_q(g, wam);
    motif::forward_kinematics(wam.chain, q_goal, data);
    motif::IkTarget t;
    t.link = 7;
    t.point = wam.tool.translation;
    t.position = data.rotation[6] * t.point + data.origin[6];
    t.orientation = data.rotation[6];
    Eigen::Matrix<double, 7, 1> q0 = q_goal;
    for (int i = 0; i < 7; ++i) q0(i) += 0.3 * (2 * g.uniform() - 1);
    const auto r = motif::solve_ik(wam.chain, t, q0);
    if (r.status == motif::Status::Converged) {
      ++converged;
      motif::forward_kinematics(wam.chain, r.q, data);
      EXPECT_LT((data.rotation[6] * t.point + data.origin[6] - t.position).norm(), 1e-6);
      EXPECT_TRUE((r.q.array() >= wam.chain.lower.array()).all() && (r.q.array() <= wam.chain.upper.array()).all());
    }
  }
  EXPECT_GE(converged, 95);
}

TEST(InverseKinematics, UnreachableTargetIsReportedNotFaked) {
  const auto wam = motif::robots::barrett_wam();
  motif::IkTarget t;
  t.link = 7;
  t.position = Eigen::Vector3d(3.0, 0.0, 0.5);  // the arm is about 1 m long
  motif::IkParameters p;
  p.max_iterations = 100;
  const auto r = motif::solve_ik(wam.chain, t, wam.home, p);
  EXPECT_EQ(r.status, motif::Status::MaxIterations);
  EXPECT_GT(r.position_error, 1.5);
  EXPECT_TRUE(r.q.allFinite());
}

// Eq 4.8: the task point stays on target while the null-space term lowers a cost (here the
// squared distance of joint 3 from 1.0 rad).
TEST(InverseKinematics, NullSpaceDescendsCostKeepingTheTask) {
  const auto wam = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  Eigen::Matrix<double, 7, 1> q0;
  q0 << 0.2, 0.6, -0.4, 1.5, 0.3, 0.4, 0.1;
  motif::forward_kinematics(wam.chain, q0, data);
  motif::IkTarget t;
  t.link = 6;
  t.position = data.origin[5];
  auto grad = [](const Eigen::Matrix<double, 7, 1>& q, Eigen::Matrix<double, 7, 1>& gr) {
    gr.setZero();
    gr(2) = 2.0 * (q(2) - 1.0);
  };
  motif::IkParameters p;
  p.max_iterations = 300;
  p.null_space_step = 0.05;
  const auto r = motif::null_space_ik(wam.chain, t, q0, grad, p);
  EXPECT_EQ(r.status, motif::Status::Converged);
  EXPECT_LT(std::abs(r.q(2) - 1.0), std::abs(q0(2) - 1.0) * 0.2);
  EXPECT_LT(r.position_error, 1e-6);
}

TEST(InverseKinematics, BadInput) {
  const auto wam = motif::robots::barrett_wam();
  motif::IkTarget t;
  t.link = 9;
  EXPECT_THROW(motif::solve_ik(wam.chain, t, wam.home), std::invalid_argument);
  t.link = 7;
  t.position(0) = std::nan("");
  EXPECT_THROW(motif::solve_ik(wam.chain, t, wam.home), std::invalid_argument);
  t.position(0) = 0.3;
  motif::IkParameters p;
  p.damping = 0;
  EXPECT_THROW(motif::solve_ik(wam.chain, t, wam.home, p), std::invalid_argument);
}
