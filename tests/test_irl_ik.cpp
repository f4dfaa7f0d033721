// The IK domain of Fig 4.3(a) (examples/irl_ik_setup.hpp): the protocol's invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "irl_ik_setup.hpp"

namespace {

struct Domain {
  motif::robots::BarrettWam wam = motif::robots::barrett_wam();
  std::vector<std::string> unreachable;
  std::vector<irl_ik::Instance> instances = irl_ik::make_instances(wam, unreachable);
  irl_ik::Features features = irl_ik::make_features(wam, irl_ik::gaussian_centres(wam, instances));
};
const Domain& domain() {
  static const Domain d;
  return d;
}

}  // namespace

TEST(IrlIkDomain, FeaturesAndInstances) {
  const Domain& d = domain();
  EXPECT_EQ(d.instances.size() + d.unreachable.size(), 58u);
  EXPECT_LE(d.unreachable.size(), 1u);  // side_x50_y0: see docs/irl.md
  EXPECT_EQ(d.features.feature_count(), 14 + 1 + 2 + 20 + static_cast<motif::Index>(d.instances.size()));
  const Eigen::VectorXd w = irl_ik::true_weights(d.features.feature_count());
  EXPECT_EQ((w.array() != 0.0).count(), 19);
}

// The learner re-solves from the expert's start with the expert's solver: w~ = w* must give a
// cost difference of exactly zero, so any difference the figure shows is the learning's.
TEST(IrlIkDomain, TrueWeightsReproduceTheDemonstrationsExactly) {
  const Domain& d = domain();
  const Eigen::VectorXd w = irl_ik::true_weights(d.features.feature_count());
  Eigen::VectorXd a(d.features.feature_count()), b(d.features.feature_count());
  for (std::size_t i = 0; i < d.instances.size(); i += 7) {
    const auto demo = irl_ik::solve(d.features, w, d.instances[i]);
    const Eigen::VectorXd copy = w;  // a different object with the same values
    const auto again = irl_ik::solve(d.features, copy, d.instances[i]);
    d.features.features(demo.q, a);
    d.features.features(again.q, b);
    EXPECT_EQ(w.dot(b - a), 0.0) << d.instances[i].name;
    EXPECT_LT(demo.position_error, 1e-6) << d.instances[i].name;
  }
}

// Samples lie on the pose (projected) and within the limits, and most differ from the
// demonstration (this one sits where its self-motion meets a joint limit, so samples clipped
// there project back close to it: 8 of 20 end within 3e-5 rad).
TEST(IrlIkDomain, SamplesAreProjectedOntoThePose) {
  const Domain& d = domain();
  const Eigen::VectorXd w = irl_ik::true_weights(d.features.feature_count());
  const auto& in = d.instances[3];
  const auto demo = irl_ik::solve(d.features, w, in);
  motif::Xoshiro256 rng(4);
  int failures = 0;
  const auto qs = irl_ik::samples(d.wam, in, demo.q, 20, rng, failures);
  ASSERT_EQ(qs.size(), 20u);
  motif::ChainData<7> data;
  int distinct = 0;
  for (const auto& q : qs) {
    motif::forward_kinematics(d.wam.chain, q, data);
    const Eigen::Vector3d p = data.rotation[6] * in.target.point + data.origin[6];
    EXPECT_LT((p - in.target.position).norm(), 1e-6);
    EXPECT_LT((data.rotation[6] - *in.target.orientation).norm(), 1e-4);
    EXPECT_TRUE((q.array() >= d.wam.chain.lower.array()).all() && (q.array() <= d.wam.chain.upper.array()).all());
    distinct += (q - demo.q).norm() > 1e-3;
  }
  EXPECT_GE(distinct, 10);
}

// CIOC's examples (irl_ik::cioc_example): the first derivative along the self-motion manifold
// equals the analytic feature Jacobian times the Jacobian's null-space direction, and the
// expert's settled demonstrations are stationary there under w* (eq 4.8's fixed points).
// Some demonstrations settle exactly where a joint-limit ramp starts, a kink of the cost:
// there the central difference averages the ramp's two slopes and the point is a minimum
// without being stationary, so those ramps' entries and those demonstrations' stationarity
// are not compared (and counted: at least one such kink must occur).
TEST(IrlIkDomain, CiocDerivativesFollowTheSelfMotion) {
  const Domain& d = domain();
  const motif::Index F = d.features.feature_count();
  const Eigen::VectorXd w = irl_ik::true_weights(F);
  int checked = 0, settled = 0, at_kink = 0;
  const motif::JointVector<7> lower = d.wam.chain.lower_limits(), upper = d.wam.chain.upper_limits();
  for (std::size_t i = 0; i < d.instances.size(); i += 4) {
    const auto demo = irl_ik::solve(d.features, w, d.instances[i]);
    const auto e = irl_ik::cioc_example(d.wam, d.features, d.instances[i], demo.q);
    if (!e) continue;  // on a joint limit
    ++checked;
    // Ramp features whose kink (0.3 rad from a limit) lies within the difference step.
    std::vector<bool> kink(static_cast<std::size_t>(F), false);
    for (motif::Index j = 0; j < 7; ++j) {
      kink[static_cast<std::size_t>(2 * j)] = std::abs(demo.q(j) - (lower(j) + 0.3)) <= irl_ik::cioc_step;
      kink[static_cast<std::size_t>(2 * j + 1)] = std::abs(demo.q(j) - (upper(j) - 0.3)) <= irl_ik::cioc_step;
    }
    const bool on_kink = std::find(kink.begin(), kink.end(), true) != kink.end();
    ASSERT_EQ(e->gradients.rows(), 1);
    ASSERT_EQ(e->hessians.rows(), 1);
    motif::ChainData<7> data;
    motif::forward_kinematics(d.wam.chain, demo.q, data);
    Eigen::Matrix<double, 6, 7> jac;
    motif::jacobian(d.wam.chain, data, d.instances[i].target.link, d.instances[i].target.point, jac);
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 7>> svd(jac, Eigen::ComputeFullV);
    const irl_ik::Vec7 n = svd.matrixV().col(6);
    Eigen::VectorXd phi(F);
    Eigen::MatrixXd fj(F, 7);
    d.features.features(demo.q, phi, fj);
    const Eigen::VectorXd analytic = fj * n;
    for (motif::Index k = 0; k < F; ++k) {
      if (!kink[static_cast<std::size_t>(k)]) {
        EXPECT_NEAR(e->gradients(0, k), analytic(k), 1e-2 * std::max(1.0, std::abs(analytic(k))))
            << d.instances[i].name << " feature " << k;
      }
    }
    EXPECT_EQ(demo.status, motif::Status::Converged) << d.instances[i].name;
    if (on_kink) {
      ++at_kink;
      continue;
    }
    ++settled;
    EXPECT_LT(std::abs(e->gradients.row(0).dot(w)),
              1e-3 * std::max(1.0, e->gradients.row(0).cwiseAbs().dot(w.cwiseAbs())))
        << d.instances[i].name;
  }
  EXPECT_GE(checked, 8);
  EXPECT_GE(settled, 6);
  EXPECT_GE(at_kink, 1);
}
