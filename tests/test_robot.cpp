#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <motif/core/random.hpp>
#include <unsupported/Eigen/AutoDiff>
#include <motif/robots/barrett_wam.hpp>

#include "kdl_wam.hpp"

using motif::Index;

namespace {

Eigen::Matrix<double, 7, 1> random_q(motif::Xoshiro256& g, const motif::robots::BarrettWam& w) {
  Eigen::Matrix<double, 7, 1> q;
  for (Index i = 0; i < 7; ++i) q(i) = w.chain.lower(i) + g.uniform() * (w.chain.upper(i) - w.chain.lower(i));
  return q;
}

KDL::JntArray to_kdl(const Eigen::Matrix<double, 7, 1>& v) {
  KDL::JntArray a(7);
  a.data = v;
  return a;
}

}  // namespace

// Forward kinematics of every link frame against KDL at 1,000 random configurations.
TEST(WamAgainstKdl, ForwardKinematics) {
  const auto wam = motif::robots::barrett_wam();
  const KDL::Chain chain = motif::test::kdl_chain(wam);
  KDL::ChainFkSolverPos_recursive fk(chain);
  motif::ChainData<7> data;
  motif::Xoshiro256 g(1);
  double worst = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const auto q = random_q(g, wam);
    motif::forward_kinematics(wam.chain, q, data);
    for (int seg = 1; seg <= 7; ++seg) {
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(to_kdl(q), f, seg), 0);
      for (int r = 0; r < 3; ++r) {
        worst = std::max(worst, std::abs(f.p(r) - data.origin[static_cast<std::size_t>(seg - 1)](r)));
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(f.M(r, c) - data.rotation[static_cast<std::size_t>(seg - 1)](r, c)));
      }
    }
  }
  EXPECT_LT(worst, 1e-9);
}

// The tool pose and its roll/pitch/yaw against KDL's frame (with the tool segment) and
// GetRPY; the angles rebuild the rotation.
TEST(WamAgainstKdl, ToolPoseAndRollPitchYaw) {
  const auto wam = motif::robots::barrett_wam();
  KDL::Chain chain = motif::test::kdl_chain(wam);
  const Eigen::Vector3d& t = wam.tool.translation;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Vector(t.x(), t.y(), t.z()))));
  KDL::ChainFkSolverPos_recursive fk(chain);
  motif::ChainData<7> data;
  motif::Xoshiro256 g(5);
  double worst_pose = 0.0, worst_rpy = 0.0, worst_rebuilt = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const auto q = random_q(g, wam);
    motif::forward_kinematics(wam.chain, q, data);
    const Eigen::Isometry3d pose = motif::link_pose(wam.chain, data, 7, wam.tool);
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(to_kdl(q), f), 0);
    for (int r = 0; r < 3; ++r) {
      worst_pose = std::max(worst_pose, std::abs(f.p(r) - pose.translation()(r)));
      for (int c = 0; c < 3; ++c) worst_pose = std::max(worst_pose, std::abs(f.M(r, c) - pose.linear()(r, c)));
    }
    double roll, pitch, yaw;
    f.M.GetRPY(roll, pitch, yaw);
    const Eigen::Vector3d rpy = motif::roll_pitch_yaw(pose.linear());
    worst_rpy = std::max(worst_rpy, (rpy - Eigen::Vector3d(roll, pitch, yaw)).cwiseAbs().maxCoeff());
    const Eigen::Matrix3d rebuilt = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX())).toRotationMatrix();
    worst_rebuilt = std::max(worst_rebuilt, (rebuilt - pose.linear()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_pose, 1e-9);
  EXPECT_LT(worst_rpy, 1e-9);
  EXPECT_LT(worst_rebuilt, 1e-12);
  // Gimbal lock: pitch +pi/2, roll folded into yaw.
  const Eigen::Matrix3d locked = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY())).toRotationMatrix();
  const Eigen::Vector3d rpy = motif::roll_pitch_yaw(locked);
  EXPECT_EQ(rpy.x(), 0.0);
  EXPECT_NEAR(rpy.y(), 0.5 * M_PI, 1e-12);
  EXPECT_NEAR(rpy.z(), 0.4, 1e-12);
  EXPECT_THROW(motif::link_pose(wam.chain, data, 8), std::invalid_argument);
}

// The end-effector Jacobian against KDL and against finite differences of FK.
TEST(WamAgainstKdl, Jacobian) {
  const auto wam = motif::robots::barrett_wam();
  const KDL::Chain chain = motif::test::kdl_chain(wam);
  KDL::ChainJntToJacSolver jsolver(chain);
  motif::ChainData<7> data;
  Eigen::Matrix<double, 6, 7> jac;
  motif::Xoshiro256 g(2);
  double worst = 0.0, worst_fd = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const auto q = random_q(g, wam);
    motif::forward_kinematics(wam.chain, q, data);
    motif::jacobian(wam.chain, data, 7, Eigen::Vector3d::Zero(), jac);
    KDL::Jacobian kj(7);
    ASSERT_GE(jsolver.JntToJac(to_kdl(q), kj), 0);
    worst = std::max(worst, (kj.data - jac).cwiseAbs().maxCoeff());
    if (n < 100) {  // linear part against central differences of a point on link 5
      const Eigen::Vector3d local(0.01, 0.02, 0.1);
      motif::jacobian(wam.chain, data, 5, local, jac);
      const double h = 1e-6;
      for (Index i = 0; i < 7; ++i) {
        auto qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        motif::ChainData<7> dp, dm;
        motif::forward_kinematics(wam.chain, qp, dp);
        motif::forward_kinematics(wam.chain, qm, dm);
        const Eigen::Vector3d fd = ((dp.rotation[4] * local + dp.origin[4]) - (dm.rotation[4] * local + dm.origin[4])) / (2 * h);
        worst_fd = std::max(worst_fd, (fd - jac.block<3, 1>(0, i)).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_fd, 1e-8);
}

// Inverse dynamics (with gravity) against KDL's recursive Newton-Euler solver.
TEST(WamAgainstKdl, InverseDynamics) {
  const auto wam = motif::robots::barrett_wam();
  const KDL::Chain chain = motif::test::kdl_chain(wam);
  KDL::ChainIdSolver_RNE id(chain, KDL::Vector(0, 0, -9.81));
  motif::ChainData<7> data;
  motif::Xoshiro256 g(3);
  Eigen::Matrix<double, 7, 1> tau;
  double worst = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const auto q = random_q(g, wam);
    Eigen::Matrix<double, 7, 1> qd, qdd;
    for (Index i = 0; i < 7; ++i) {
      qd(i) = (2 * g.uniform() - 1) * wam.velocity_limit(i);
      qdd(i) = (2 * g.uniform() - 1) * 5.0;
    }
    motif::inverse_dynamics(wam.chain, q, qd, qdd, Eigen::Vector3d(0, 0, -9.81), data, tau);
    KDL::JntArray kt(7);
    KDL::Wrenches ext(7, KDL::Wrench::Zero());
    ASSERT_GE(id.CartToJnt(to_kdl(q), to_kdl(qd), to_kdl(qdd), ext, kt), 0);
    worst = std::max(worst, (kt.data - tau).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
}

// M(q) is symmetric positive definite and M qdd + (bias) = tau.
TEST(Wam, MassMatrixConsistentWithInverseDynamics) {
  const auto wam = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  motif::Xoshiro256 g(4);
  Eigen::Matrix<double, 7, 7> m;
  for (int n = 0; n < 200; ++n) {
    const auto q = random_q(g, wam);
    motif::mass_matrix(wam.chain, q, data, m);
    EXPECT_TRUE(m.isApprox(m.transpose(), 1e-12));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> eig(m);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    Eigen::Matrix<double, 7, 1> qd, qdd, tau, bias;
    for (Index i = 0; i < 7; ++i) {
      qd(i) = 2 * g.uniform() - 1;
      qdd(i) = 2 * g.uniform() - 1;
    }
    motif::inverse_dynamics(wam.chain, q, qd, qdd, Eigen::Vector3d(0, 0, -9.81), data, tau);
    motif::inverse_dynamics(wam.chain, q, qd, Eigen::Matrix<double, 7, 1>::Zero().eval(),
                            Eigen::Vector3d(0, 0, -9.81), data, bias);
    EXPECT_LT((m * qdd + bias - tau).cwiseAbs().maxCoeff(), 1e-10);
  }
}

// Fixed and dynamic Dof give the same numbers.
TEST(Wam, DynamicDofAgrees) {
  const auto wam = motif::robots::barrett_wam();
  const auto dyn = motif::dynamic_chain(wam.chain);
  EXPECT_EQ(dyn.dof(), 7);
  EXPECT_EQ(Eigen::VectorXd(wam.chain.upper), dyn.upper);
  motif::ChainData<7> df;
  motif::ChainData<Eigen::Dynamic> dd(7);
  motif::Xoshiro256 g(5);
  const auto q = random_q(g, wam);
  const Eigen::VectorXd qv = q;
  motif::forward_kinematics(wam.chain, q, df);
  motif::forward_kinematics(dyn, qv, dd);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_TRUE(df.origin[i].isApprox(dd.origin[i], 1e-14));
  Eigen::Matrix<double, 7, 1> tf;
  Eigen::VectorXd td(7);
  motif::inverse_dynamics(wam.chain, q, q, q, Eigen::Vector3d(0, 0, -9.81), df, tf);
  motif::inverse_dynamics(dyn, qv, qv, qv, Eigen::Vector3d(0, 0, -9.81), dd, td);
  EXPECT_TRUE(Eigen::VectorXd(tf).isApprox(td, 1e-13));
}

TEST(Wam, SpheresFollowTheArm) {
  const auto wam = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  const Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();
  motif::forward_kinematics(wam.chain, q, data);
  Eigen::Matrix3Xd c;
  motif::sphere_centers(wam.chain, data, wam.spheres, c);
  ASSERT_EQ(c.cols(), static_cast<Index>(wam.spheres.size()));
  // At q = 0 the arm points straight up: the upper-arm spheres lie on the z axis (plus the
  // 0.045 m elbow offset only after frame 3), at heights 0.2 .. 0.5.
  EXPECT_TRUE(c.col(1).isApprox(Eigen::Vector3d(0, 0, 0.2), 1e-12));
  EXPECT_TRUE(c.col(4).isApprox(Eigen::Vector3d(0, 0, 0.5), 1e-12));
  // The hand sphere sits above the wrist, near the top of the arm (0.55 + 0.3 + 0.1); the two
  // fingers straddle the tool point (0.0609 flange + 0.12 tool past the wrist), 8 cm apart.
  const Index n = c.cols();
  EXPECT_NEAR(c.col(n - 3).z(), 0.95, 1e-9);
  const Eigen::Vector3d tool = data.rotation[6] * wam.tool.translation + data.origin[6];
  EXPECT_NEAR(tool.z(), 0.55 + 0.3 + 0.0609 + 0.12, 1e-9);
  EXPECT_TRUE((0.5 * (c.col(n - 2) + c.col(n - 1))).isApprox(tool, 1e-12));
  EXPECT_NEAR((c.col(n - 2) - c.col(n - 1)).norm(), 0.08, 1e-12);
}

TEST(Wam, BadInputIsRejected) {
  const auto wam = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();
  q(3) = std::nan("");
  EXPECT_THROW(motif::forward_kinematics(wam.chain, q, data), std::invalid_argument);
  q(3) = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 7, 1> tau, zero = Eigen::Matrix<double, 7, 1>::Zero();
  EXPECT_THROW(motif::inverse_dynamics(wam.chain, zero, q, zero, Eigen::Vector3d(0, 0, -9.81), data, tau),
               std::invalid_argument);
  Eigen::Matrix<double, 6, 7> jac;
  motif::forward_kinematics(wam.chain, zero, data);
  EXPECT_THROW(motif::jacobian(wam.chain, data, 8, Eigen::Vector3d::Zero(), jac), std::invalid_argument);
  EXPECT_THROW(motif::jacobian(wam.chain, data, -1, Eigen::Vector3d::Zero(), jac), std::invalid_argument);
  motif::jacobian(wam.chain, data, 0, Eigen::Vector3d::Zero(), jac);  // the base: nothing moves it
  EXPECT_TRUE(jac.isZero(0.0));
  const auto dyn = motif::dynamic_chain(wam.chain);
  motif::ChainData<Eigen::Dynamic> dd;
  EXPECT_THROW(motif::forward_kinematics(dyn, Eigen::VectorXd::Zero(6), dd), std::invalid_argument);
}

TEST(Chain, InlineSinCosMatchesLibm) {
  motif::Xoshiro256 g(8);
  double worst = 0.0;
  for (int n = 0; n < 200000; ++n) {
    const double q = (2 * g.uniform() - 1) * (n < 100000 ? 7.0 : 1e4);
    double s, c;
    motif::detail::sin_cos(q, s, c);
    worst = std::max({worst, std::abs(s - std::sin(q)), std::abs(c - std::cos(q))});
  }
  EXPECT_LT(worst, 2e-15);
  double s, c;
  motif::detail::sin_cos(1e7, s, c);  // beyond the reduction's range: libm
  EXPECT_EQ(s, std::sin(1e7));
}

// The chain in other scalar types. float follows double to float precision; an autodiff
// scalar differentiates through the same code: d(tool point)/dq is the Jacobian's linear
// part and d(tau)/d(qdd) is the mass matrix, two independent checks of those.
TEST(Chain, FloatScalarFollowsDouble) {
  const auto wam = motif::robots::barrett_wam();
  const motif::SerialChain<7, float> chain = wam.chain.cast<float>();
  motif::ChainData<7> dd;
  motif::ChainData<7, float> df;
  motif::Xoshiro256 g(12);
  double worst_fk = 0.0, worst_tau = 0.0;
  for (int n = 0; n < 100; ++n) {
    const auto q = random_q(g, wam);
    const Eigen::Matrix<double, 7, 1> qd = Eigen::Matrix<double, 7, 1>::Random(), qdd = Eigen::Matrix<double, 7, 1>::Random();
    motif::forward_kinematics(wam.chain, q, dd);
    motif::forward_kinematics(chain, q.cast<float>(), df);
    worst_fk = std::max(worst_fk, (df.origin[6].cast<double>() - dd.origin[6]).norm());
    Eigen::Matrix<double, 7, 1> td;
    Eigen::Matrix<float, 7, 1> tf;
    motif::inverse_dynamics(wam.chain, q, qd, qdd, Eigen::Vector3d(0, 0, -9.81), dd, td);
    motif::inverse_dynamics(chain, q.cast<float>(), qd.cast<float>(), qdd.cast<float>(), Eigen::Vector3f(0, 0, -9.81f), df, tf);
    worst_tau = std::max(worst_tau, (tf.cast<double>() - td).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_fk, 1e-5);
  EXPECT_LT(worst_tau, 1e-3);  // torques of order 10 N m
  EXPECT_GT(worst_tau, 0.0);   // it really ran in float
}

TEST(Chain, AutodiffScalarGivesJacobianAndMassMatrix) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 7, 1>>;
  const auto wam = motif::robots::barrett_wam();
  const motif::SerialChain<7, Ad> chain = wam.chain.cast<Ad>();
  motif::ChainData<7, Ad> da;
  motif::ChainData<7> dd;
  motif::Xoshiro256 g(13);
  double worst_jac = 0.0, worst_mass = 0.0;
  for (int n = 0; n < 50; ++n) {
    const auto q = random_q(g, wam);
    Eigen::Matrix<Ad, 7, 1> qa, zero;
    for (Index i = 0; i < 7; ++i) {
      qa(i) = Ad(q(i), 7, i);  // seeded: dq(i)/dq = e_i
      zero(i) = Ad(0.0, Eigen::Matrix<double, 7, 1>::Zero());
    }
    motif::forward_kinematics(chain, qa, da);
    const motif::Vector3<Ad> tool = motif::link_pose(chain, da, 7, wam.tool.cast<Ad>()).translation();
    motif::forward_kinematics(wam.chain, q, dd);
    Eigen::Matrix<double, 6, 7> jac;
    motif::jacobian(wam.chain, dd, 7, wam.tool.translation, jac);
    for (int r = 0; r < 3; ++r) worst_jac = std::max(worst_jac, (tool(r).derivatives().transpose() - jac.row(r)).cwiseAbs().maxCoeff());

    // tau is linear in qdd with slope M(q): seed the accelerations instead.
    Eigen::Matrix<Ad, 7, 1> qc, qdd, tau;
    for (Index i = 0; i < 7; ++i) {
      qc(i) = Ad(q(i), Eigen::Matrix<double, 7, 1>::Zero());
      qdd(i) = Ad(0.3, 7, i);
    }
    motif::inverse_dynamics(chain, qc, zero, qdd, motif::Vector3<Ad>(Ad(0.0), Ad(0.0), Ad(-9.81)), da, tau);
    Eigen::Matrix<double, 7, 7> mass;
    motif::mass_matrix(wam.chain, q, dd, mass);
    for (Index r = 0; r < 7; ++r) worst_mass = std::max(worst_mass, (tau(r).derivatives().transpose() - mass.row(r)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_jac, 1e-12);
  EXPECT_LT(worst_mass, 1e-10);
}

