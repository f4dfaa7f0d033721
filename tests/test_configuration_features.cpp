// Configuration features (seed sec 4.3.3) and the 6-D null-space IK of eq 4.8: every
// Jacobian against central differences, manipulability against singular values, the
// occlusion distance against an independent formula, and IK solutions against brute force
// along the self-motion manifold.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <motif/core/random.hpp>
#include <motif/costs/configuration.hpp>
#include <motif/robot/ik.hpp>
#include <motif/robots/barrett_wam.hpp>

#include "message_of.hpp"
#include "test_models.hpp"

using motif::test::message_of;

namespace {

using Vec7 = Eigen::Matrix<double, 7, 1>;

const Eigen::Vector3d head(-0.2, 0.0, 0.5);

auto make_features(const motif::robots::BarrettWam& wam) {
  const motif::LinkPoint elbow{3, Eigen::Vector3d::Zero()}, wrist{5, Eigen::Vector3d::Zero()},
      hand{7, wam.tool.translation};
  Eigen::MatrixXd centres(4, 3);
  centres << 0.1, -0.5, 0.4, 0.8, 0.2, 1.0, -0.3, 0.0, 0.3, 1.6, 1.9, 2.2;
  return motif::ConfigurationFeatureSet(
      wam.chain, motif::JointLimitRamps(0.3), motif::Manipulability(7, wam.tool.translation),
      motif::LineDistance("occlusion_wrist", wrist, head, hand),
      motif::LineDistance("occlusion_elbow", elbow, head, hand),
      motif::PointSigmoids("elbow_x", elbow, 0, {-0.3, 0.0, 0.3}, 20.0),
      motif::PointSigmoids("elbow_z", elbow, 2, {0.2, 0.4}, 20.0), motif::JointGaussians(centres, 0.5));
}

}  // namespace

TEST(ConfigurationFeatures, CountsAndNames) {
  const auto wam = motif::robots::barrett_wam();
  const auto f = make_features(wam);
  static_assert(motif::DifferentiableConfigurationFeatures<decltype(f)>);
  EXPECT_EQ(f.feature_count(), 14 + 1 + 2 + 3 + 2 + 3);
  const auto names = f.feature_names();
  ASSERT_EQ(static_cast<motif::Index>(names.size()), f.feature_count());
  EXPECT_EQ(names[0], "joint_limit_lower[0]");
  EXPECT_EQ(names[14], "manipulability");
  EXPECT_EQ(names[16], "occlusion_elbow");
  EXPECT_EQ(names[19], "elbow_x[2]");
  EXPECT_EQ(names[24], "joint_gaussian[2]");
}

// Every row of the analytic Jacobian against central differences, at configurations that
// reach into the joint-limit ramps (the ramps' kinks are stepped over by checking only
// entries whose one-sided differences agree).
TEST(ConfigurationFeatures, JacobianMatchesCentralDifferences) {
  const auto wam = motif::robots::barrett_wam();
  const auto f = make_features(wam);
  const motif::Index F = f.feature_count();
  motif::Xoshiro256 g(5);
  Eigen::VectorXd phi(F), plus(F), minus(F);
  Eigen::MatrixXd jac = Eigen::MatrixXd::Constant(F, 7, 99.0);  // every entry must be written
  const double h = 1e-6;
  int checked = 0;
  for (int n = 0; n < 50; ++n) {
    const Vec7 q = motif::test::random_configuration(g, wam.chain, 0.98);
    f.features(q, phi, jac);
    for (int k = 0; k < 7; ++k) {
      Vec7 a = q, b = q;
      a(k) += h;
      b(k) -= h;
      f.features(a, plus);
      f.features(b, minus);
      for (motif::Index r = 0; r < F; ++r) {
        const double fwd = (plus(r) - phi(r)) / h, bwd = (phi(r) - minus(r)) / h;
        if (std::abs(fwd - bwd) > 1e-3 * (1.0 + std::abs(fwd))) continue;  // a ramp's kink
        EXPECT_NEAR(jac(r, k), 0.5 * (fwd + bwd), 1e-5 * (1.0 + std::abs(fwd))) << "feature " << r << " joint " << k;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50 * 7 * (F - 2));
}

TEST(ConfigurationFeatures, ManipulabilityIsTheProductOfSingularValues) {
  const auto wam = motif::robots::barrett_wam();
  const auto f = make_features(wam);
  motif::Xoshiro256 g(6);
  Eigen::VectorXd phi(f.feature_count());
  motif::ChainData<7> data;
  Eigen::Matrix<double, 6, 7> j;
  for (int n = 0; n < 100; ++n) {
    const Vec7 q = motif::test::random_configuration(g, wam.chain, 0.9);
    f.features(q, phi);
    motif::forward_kinematics(wam.chain, q, data);
    motif::jacobian(wam.chain, data, 7, wam.tool.translation, j);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j);
    EXPECT_NEAR(phi(14), svd.singularValues().prod(), 1e-12);
  }
}

// Independent formula: |r x (t - h)| / |t - h| for the distance of b to the line h -> t.
TEST(ConfigurationFeatures, OcclusionDistanceAgreesWithTheCrossProductFormula) {
  const auto wam = motif::robots::barrett_wam();
  const auto f = make_features(wam);
  motif::Xoshiro256 g(7);
  Eigen::VectorXd phi(f.feature_count());
  motif::ChainData<7> data;
  for (int n = 0; n < 100; ++n) {
    const Vec7 q = motif::test::random_configuration(g, wam.chain, 0.9);
    f.features(q, phi);
    motif::forward_kinematics(wam.chain, q, data);
    const Eigen::Vector3d hand = data.rotation[6] * wam.tool.translation + data.origin[6];
    const Eigen::Vector3d wrist = data.origin[4], elbow = data.origin[2];
    const Eigen::Vector3d line = hand - head;
    EXPECT_NEAR(phi(15), (wrist - head).cross(line).norm() / line.norm(), 1e-12);
    EXPECT_NEAR(phi(16), (elbow - head).cross(line).norm() / line.norm(), 1e-12);
  }
}

TEST(ConfigurationFeatures, RampsAreZeroAwayFromLimitsAndOneAtThem) {
  const auto wam = motif::robots::barrett_wam();
  const motif::ConfigurationFeatureSet f(wam.chain, motif::JointLimitRamps(0.3));
  Eigen::VectorXd phi(14);
  Vec7 q = 0.5 * (wam.chain.lower + wam.chain.upper);
  f.features(q, phi);
  EXPECT_EQ(phi.norm(), 0.0);
  q(2) = wam.chain.upper(2);
  q(4) = wam.chain.lower(4) + 0.15;
  f.features(q, phi);
  EXPECT_DOUBLE_EQ(phi(5), 1.0);
  EXPECT_NEAR(phi(8), 0.5, 1e-12);
  EXPECT_EQ(phi.sum(), phi(5) + phi(8));
}

TEST(ConfigurationFeatures, LinearCostIsTheWeightedFeatures) {
  const auto wam = motif::robots::barrett_wam();
  const auto f = make_features(wam);
  motif::Xoshiro256 g(8);
  Eigen::VectorXd w(f.feature_count());
  for (motif::Index i = 0; i < w.size(); ++i) w(i) = 2.0 * g.uniform() - 1.0;
  const motif::LinearConfigurationCost cost(f, w);
  Eigen::VectorXd phi(f.feature_count());
  Eigen::MatrixXd jac(f.feature_count(), 7);
  for (int n = 0; n < 20; ++n) {
    const Vec7 q = motif::test::random_configuration(g, wam.chain, 0.9);
    f.features(q, phi, jac);
    Vec7 grad;
    EXPECT_NEAR(cost.gradient(q, grad), w.dot(phi), 1e-12);
    EXPECT_NEAR(cost.value(q), w.dot(phi), 1e-12);
    EXPECT_LT((grad - jac.transpose() * w).norm(), 1e-12);
  }
}

TEST(ConfigurationFeatures, BadInputNamesTheArgument) {
  const auto wam = motif::robots::barrett_wam();
  EXPECT_NE(message_of([] { motif::JointLimitRamps(0.0); }).find("width"), std::string::npos);
  EXPECT_NE(message_of([] { motif::PointSigmoids("s", {3, {}}, 3, {0.0}, 1.0); }).find("axis"), std::string::npos);
  EXPECT_NE(message_of([] { motif::PointSigmoids("s", {3, {}}, 0, {}, 1.0); }).find("centres"), std::string::npos);
  EXPECT_NE(message_of([] { motif::PointSigmoids("s", {3, {}}, 0, {0.0}, -1.0); }).find("slope"), std::string::npos);
  EXPECT_NE(message_of([] { motif::JointGaussians(Eigen::MatrixXd(), 0.5); }).find("centres"), std::string::npos);
  EXPECT_NE(message_of([] { motif::JointGaussians(Eigen::MatrixXd::Zero(4, 2), 0.0); }).find("sigma"),
            std::string::npos);
  EXPECT_NE(message_of([&] { motif::ConfigurationFeatureSet(wam.chain, motif::Manipulability(9)); }).find("link"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              motif::ConfigurationFeatureSet(wam.chain, motif::JointGaussians(Eigen::MatrixXd::Zero(4, 2), 0.5, 5));
            }).find("centres"),
            std::string::npos);
  const auto f = make_features(wam);
  Eigen::VectorXd phi(f.feature_count());
  Vec7 q = wam.home;
  q(3) = std::nan("");
  EXPECT_NE(message_of([&] { f.features(q, phi); }).find("q"), std::string::npos);
  Eigen::VectorXd short_phi(3);
  EXPECT_NE(message_of([&] { f.features(wam.home, short_phi); }).find("phi"), std::string::npos);
  EXPECT_NE(message_of([&] { motif::LinearConfigurationCost(f, Eigen::VectorXd::Zero(2)); }).find("weights"),
            std::string::npos);
}

// Eq 4.8 on a full pose: the solution holds the pose, respects the limits, and no nearby
// configuration on the self-motion manifold (brute force: steps along the Jacobian's null
// space, projected back onto the pose by damped least squares) has a lower cost.
TEST(NullSpaceIk, PoseSolutionIsLocallyOptimalAlongTheSelfMotion) {
  const auto wam = motif::robots::barrett_wam();
  const auto f = make_features(wam);
  motif::Xoshiro256 g(9);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(f.feature_count());
  w.head(14).setConstant(1.0);  // stay off the limits
  w(14) = -2.0;                 // prefer manipulable configurations
  w(16) = 1.0;                  // keep the elbow near the view line
  w.tail(3) << -0.5, -0.3, -0.2;
  const motif::LinearConfigurationCost cost(f, w);
  auto grad = [&](const Vec7& q, Vec7& gr) { cost.gradient(q, gr); };
  motif::ChainData<7> data;
  int solved = 0;
  for (int n = 0; n < 6; ++n) {
    const Vec7 q_goal = motif::test::random_configuration(g, wam.chain, 0.6);
    motif::forward_kinematics(wam.chain, q_goal, data);
    motif::IkTarget t;
    t.link = 7;
    t.point = wam.tool.translation;
    t.position = data.rotation[6] * t.point + data.origin[6];
    t.orientation = data.rotation[6];
    motif::IkParameters p;
    p.max_iterations = 3000;
    p.null_space_step = 0.1;
    p.step_tolerance = 1e-10;
    const auto r = motif::null_space_ik(wam.chain, t, q_goal, grad, p);
    if (r.status != motif::Status::Converged) continue;
    ++solved;
    EXPECT_LT(r.position_error, 1e-6);
    EXPECT_LT(r.orientation_error, 1e-5);
    EXPECT_TRUE((r.q.array() >= wam.chain.lower.array()).all() && (r.q.array() <= wam.chain.upper.array()).all());
    const double c = cost.value(r.q);
    motif::forward_kinematics(wam.chain, r.q, data);
    Eigen::Matrix<double, 6, 7> j;
    motif::jacobian(wam.chain, data, 7, t.point, j);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(j);
    const Eigen::VectorXd dir = lu.kernel().col(0).normalized();
    for (double s : {-0.05, -0.02, 0.02, 0.05}) {
      const Vec7 start = r.q + s * dir;
      motif::IkParameters pp;
      pp.max_iterations = 500;
      const auto proj = motif::solve_ik(wam.chain, t, start, pp);
      if (proj.status != motif::Status::Converged) continue;
      EXPECT_GE(cost.value(proj.q), c - 1e-7) << "step " << s << " lowers the cost";
    }
  }
  // All six settle. Two of them end exactly where a joint-limit ramp starts (a kink of the
  // cost: joint 1 at lower + 0.3 for one, joint 3 for the other), which the step rules
  // must approach without crossing back and forth (before the step radius they did not
  // settle in 20,000 steps).
  EXPECT_EQ(solved, 6);
}

TEST(NullSpaceIk, BadInput) {
  const auto wam = motif::robots::barrett_wam();
  motif::IkTarget t;
  t.link = 7;
  t.position << 0.4, 0.0, 0.3;
  auto zero = [](const Vec7&, Vec7& gr) { gr.setZero(); };
  motif::IkParameters p;
  p.step_tolerance = 0.0;
  EXPECT_NE(message_of([&] { motif::null_space_ik(wam.chain, t, wam.home, zero, p); }).find("step_tolerance"),
            std::string::npos);
  p = {};
  p.null_space_step = -1.0;
  EXPECT_NE(message_of([&] { motif::null_space_ik(wam.chain, t, wam.home, zero, p); }).find("null_space_step"),
            std::string::npos);
}
