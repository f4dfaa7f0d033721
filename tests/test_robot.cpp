#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <motif/core/random.hpp>
#include <motif/robots/barrett_wam.hpp>
#include <unsupported/Eigen/AutoDiff>

#include "kdl_wam.hpp"
#include "message_of.hpp"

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
    const Eigen::Matrix3d rebuilt =
        (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    worst_rebuilt = std::max(worst_rebuilt, (rebuilt - pose.linear()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_pose, 1e-9);
  EXPECT_LT(worst_rpy, 1e-9);
  EXPECT_LT(worst_rebuilt, 1e-12);
  // Gimbal lock: pitch +pi/2, roll folded into yaw.
  const Eigen::Matrix3d locked =
      (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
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
        const Eigen::Vector3d fd =
            ((dp.rotation[4] * local + dp.origin[4]) - (dm.rotation[4] * local + dm.origin[4])) / (2 * h);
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
    motif::inverse_dynamics(wam.chain, q, qd, Eigen::Matrix<double, 7, 1>::Zero().eval(), Eigen::Vector3d(0, 0, -9.81),
                            data, bias);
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
    const Eigen::Matrix<double, 7, 1> qd = Eigen::Matrix<double, 7, 1>::Random(),
                                      qdd = Eigen::Matrix<double, 7, 1>::Random();
    motif::forward_kinematics(wam.chain, q, dd);
    motif::forward_kinematics(chain, q.cast<float>(), df);
    worst_fk = std::max(worst_fk, (df.origin[6].cast<double>() - dd.origin[6]).norm());
    Eigen::Matrix<double, 7, 1> td;
    Eigen::Matrix<float, 7, 1> tf;
    motif::inverse_dynamics(wam.chain, q, qd, qdd, Eigen::Vector3d(0, 0, -9.81), dd, td);
    motif::inverse_dynamics(chain, q.cast<float>(), qd.cast<float>(), qdd.cast<float>(), Eigen::Vector3f(0, 0, -9.81f),
                            df, tf);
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
    for (int r = 0; r < 3; ++r)
      worst_jac = std::max(worst_jac, (tool(r).derivatives().transpose() - jac.row(r)).cwiseAbs().maxCoeff());

    // tau is linear in qdd with slope M(q): seed the accelerations instead.
    Eigen::Matrix<Ad, 7, 1> qc, qdd, tau;
    for (Index i = 0; i < 7; ++i) {
      qc(i) = Ad(q(i), Eigen::Matrix<double, 7, 1>::Zero());
      qdd(i) = Ad(0.3, 7, i);
    }
    motif::inverse_dynamics(chain, qc, zero, qdd, motif::Vector3<Ad>(Ad(0.0), Ad(0.0), Ad(-9.81)), da, tau);
    Eigen::Matrix<double, 7, 7> mass;
    motif::mass_matrix(wam.chain, q, dd, mass);
    for (Index r = 0; r < 7; ++r)
      worst_mass = std::max(worst_mass, (tau(r).derivatives().transpose() - mass.row(r)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_jac, 1e-12);
  EXPECT_LT(worst_mass, 1e-10);
}

// Prismatic joints and a moved base against KDL: a 5-joint chain mixing revolute and
// prismatic joints on tilted axes, URDF-style origins, on a rotated and shifted base.
namespace {

struct MixedChain {
  motif::SerialChain<5> chain;
  KDL::Chain kdl;
};

MixedChain mixed_chain() {
  MixedChain m;
  motif::SerialChain<5>& c = m.chain;
  c.base.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.base.translation = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Eigen::Vector3d axes[5] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, 0, 1).normalized(),
                                   Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 1, 1).normalized(),
                                   Eigen::Vector3d::UnitX()};
  const bool prismatic[5] = {false, true, false, true, false};
  // KDL: a fixed segment for the base, then per joint a fixed origin and the joint itself.
  KDL::Frame base;
  for (int r = 0; r < 3; ++r) {
    base.p(r) = c.base.translation(r);
    for (int k = 0; k < 3; ++k) base.M(r, k) = c.base.rotation(r, k);
  }
  m.kdl.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), base));
  for (std::size_t i = 0; i < 5; ++i) {
    motif::Joint& j = c.joints[i];
    j.before.translation = Eigen::Vector3d(0.05 * double(i), 0.1, 0.2 - 0.03 * double(i));
    j.before.rotation =
        Eigen::AngleAxisd(0.3 * double(i + 1), Eigen::Vector3d(0.2, 1, -0.4).normalized()).toRotationMatrix();
    j.axis = axes[i];
    j.type = prismatic[i] ? motif::JointType::Prismatic : motif::JointType::Revolute;
    c.links[i] = motif::LinkInertia::from(0.5 + 0.2 * double(i), Eigen::Vector3d(0.02, -0.01 * double(i), 0.05), 0.01,
                                          0.012, 0.008, 0.001, -0.0005, 0.0002);
    KDL::Frame origin;
    for (int r = 0; r < 3; ++r) {
      origin.p(r) = j.before.translation(r);
      for (int k = 0; k < 3; ++k) origin.M(r, k) = j.before.rotation(r, k);
    }
    const KDL::Vector axis(axes[i].x(), axes[i].y(), axes[i].z());
    const motif::LinkInertia& L = c.links[i];
    // KDL's joint sits at `origin` in the parent with its axis in the parent's frame there.
    const KDL::Joint kj(origin.p, origin.M * axis, prismatic[i] ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
    m.kdl.addSegment(
        KDL::Segment(kj, origin,
                     KDL::RigidBodyInertia(L.mass, KDL::Vector(L.com.x(), L.com.y(), L.com.z()),
                                           KDL::RotationalInertia(L.inertia(0, 0), L.inertia(1, 1), L.inertia(2, 2),
                                                                  L.inertia(0, 1), L.inertia(0, 2), L.inertia(1, 2)))));
  }
  c.lower = Eigen::Matrix<double, 5, 1>::Constant(-1.5);
  c.upper = Eigen::Matrix<double, 5, 1>::Constant(1.5);
  return m;
}

}  // namespace

TEST(MixedChainAgainstKdl, ForwardKinematicsJacobianAndDynamics) {
  const MixedChain m = mixed_chain();
  m.chain.validate("test");
  KDL::ChainFkSolverPos_recursive fk(m.kdl);
  KDL::ChainJntToJacSolver jsolver(m.kdl);
  KDL::ChainIdSolver_RNE id(m.kdl, KDL::Vector(0, 0, -9.81));
  motif::ChainData<5> data;
  motif::Xoshiro256 g(77);
  double worst_fk = 0.0, worst_jac = 0.0, worst_tau = 0.0;
  for (int n = 0; n < 1000; ++n) {
    Eigen::Matrix<double, 5, 1> q, qd, qdd;
    for (Index i = 0; i < 5; ++i) {
      q(i) = -1.5 + 3.0 * g.uniform();
      qd(i) = -2.0 + 4.0 * g.uniform();
      qdd(i) = -3.0 + 6.0 * g.uniform();
    }
    KDL::JntArray kq(5), kqd(5), kqdd(5), ktau(5);
    kq.data = q;
    kqd.data = qd;
    kqdd.data = qdd;
    motif::forward_kinematics(m.chain, q, data);
    for (int seg = 1; seg <= 5; ++seg) {
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(kq, f, seg + 1), 0);
      const Eigen::Isometry3d pose = motif::link_pose(m.chain, data, seg);
      for (int r = 0; r < 3; ++r) {
        worst_fk = std::max(worst_fk, std::abs(f.p(r) - pose.translation()(r)));
        for (int c = 0; c < 3; ++c) worst_fk = std::max(worst_fk, std::abs(f.M(r, c) - pose.linear()(r, c)));
      }
    }
    KDL::Jacobian kj(5);
    ASSERT_GE(jsolver.JntToJac(kq, kj), 0);
    Eigen::Matrix<double, 6, 5> jac;
    motif::jacobian(m.chain, data, 5, Eigen::Vector3d::Zero(), jac);
    worst_jac = std::max(worst_jac, (kj.data - jac).cwiseAbs().maxCoeff());
    // point_jacobian agrees with the linear rows at the tip.
    Eigen::Matrix<double, 3, 5> pj;
    motif::point_jacobian(m.chain, data, 5, motif::link_point(m.chain, data, 5, Eigen::Vector3d::Zero()), pj);
    worst_jac = std::max(worst_jac, (pj - jac.topRows<3>()).cwiseAbs().maxCoeff());
    KDL::Wrenches wrenches(m.kdl.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(id.CartToJnt(kq, kqd, kqdd, wrenches, ktau), 0);
    Eigen::Matrix<double, 5, 1> tau;
    motif::inverse_dynamics(m.chain, q, qd, qdd, Eigen::Vector3d(0, 0, -9.81), data, tau);
    worst_tau = std::max(worst_tau, (ktau.data - tau).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_fk, 1e-12);
  EXPECT_LT(worst_jac, 1e-12);
  EXPECT_LT(worst_tau, 1e-10);
}

TEST(MixedChain, MassMatrixIsTheInverseDynamicsJacobian) {
  const MixedChain m = mixed_chain();
  motif::ChainData<5> data;
  const Eigen::Matrix<double, 5, 1> q(0.3, -0.4, 0.9, 0.2, -1.1), zero = Eigen::Matrix<double, 5, 1>::Zero();
  Eigen::Matrix<double, 5, 5> mass;
  motif::mass_matrix(m.chain, q, data, mass);
  Eigen::Matrix<double, 5, 1> bias, tau;
  motif::inverse_dynamics(m.chain, q, zero, zero, Eigen::Vector3d::Zero(), data, bias);
  for (Index i = 0; i < 5; ++i) {
    Eigen::Matrix<double, 5, 1> e = zero;
    e(i) = 1.0;
    motif::inverse_dynamics(m.chain, q, zero, e, Eigen::Vector3d::Zero(), data, tau);
    EXPECT_LT((tau - bias - mass.col(i)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Chain, ValidateNamesTheBrokenPart) {
  const auto wam = motif::robots::barrett_wam();
  auto expect_message = [](const motif::SerialChain<Eigen::Dynamic>& c, const std::string& part) {
    try {
      c.validate("motif::test");
      ADD_FAILURE() << "no exception for " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const motif::SerialChain<Eigen::Dynamic> good = motif::dynamic_chain(wam.chain);
  good.validate("motif::test");
  auto bad = good;
  bad.joints[2].axis = Eigen::Vector3d::Zero();
  expect_message(bad, "chain.joints[2].axis");
  bad = good;
  bad.joints[4].axis(1) = std::nan("");
  expect_message(bad, "chain.joints[4].axis");
  bad = good;
  bad.links.pop_back();
  expect_message(bad, "chain.links");
  bad = good;
  bad.lower.resize(0);
  bad.upper.resize(0);
  expect_message(bad, "chain.lower");
  bad = good;
  bad.links[1].mass = -1.0;
  expect_message(bad, "chain.links[1].mass");
  bad = good;
  bad.links[3].inertia(0, 0) = std::numeric_limits<double>::infinity();
  expect_message(bad, "chain.links[3].inertia");
  bad = good;
  bad.lower(5) = std::nan("");
  expect_message(bad, "chain.lower[5]");
  bad = good;
  bad.joints[0].before.rotation(0, 0) = 2.0;
  expect_message(bad, "chain.joints[0].before");
  // A fixed-Dof chain is unlimited by default (not uninitialised).
  const motif::SerialChain<3> fresh;
  EXPECT_TRUE(std::isinf(fresh.lower(0)) && fresh.lower(0) < 0 && std::isinf(fresh.upper(2)));
}

// Sphere centres along a trajectory come from the lane kernel (several columns per SIMD
// pass) where the chain has its form, and must equal each column's scalar forward
// kinematics bit for bit, at every lane width this processor runs: on the WAM, on a
// random chain of that form with a rotated base, and (through the scalar path) on the mixed
// chain. Columns with a joint value beyond the inline sine's range, and the tail that
// does not fill a group, take the scalar kernel.
namespace {

template <int Dof>
Eigen::MatrixXd centers_column_by_column(const motif::SerialChain<Dof>& chain,
                                         const std::vector<motif::BodySphere>& spheres,
                                         const motif::Trajectory<Dof>& x) {
  Eigen::MatrixXd out(3 * static_cast<Index>(spheres.size()), x.cols());
  motif::ChainData<Dof> data;
  Eigen::Matrix3Xd c;
  for (Index t = 0; t < x.cols(); ++t) {
    motif::forward_kinematics(chain, x.col(t), data);
    motif::sphere_centers(chain, data, spheres, c);
    out.col(t) = Eigen::Map<const Eigen::VectorXd>(c.data(), c.size());
  }
  return out;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

template <int Dof>
void expect_lanes_match_columns(const motif::SerialChain<Dof>& chain, const std::vector<motif::BodySphere>& spheres,
                                std::uint64_t seed) {
  motif::Xoshiro256 g(seed);
  motif::Trajectory<Dof> x(Dof, 103);  // not a multiple of any lane width
  for (Index t = 0; t < x.cols(); ++t)
    for (Index i = 0; i < Dof; ++i) x(i, t) = (2 * g.uniform() - 1) * (t % 10 == 0 ? 40.0 : 3.5);  // every quadrant
  x(2, 17) = 2e5;  // beyond the inline sine's range: that group takes libm
  x(4, 18) = -0.0;
  const Eigen::MatrixXd expected = centers_column_by_column(chain, spheres, x);
  Eigen::MatrixXd got;
  motif::sphere_centers(chain, spheres, x, got);
  EXPECT_TRUE(same_bits(got, expected));
  if (!motif::detail::lane_kinematics_applies(chain)) return;
#if MOTIF_HAS_LANES
  got.setZero(expected.rows(), expected.cols());
  motif::detail::point_trajectory_lanes2(chain, spheres, x, got);
  EXPECT_TRUE(same_bits(got, expected)) << "2 lanes";
#endif
#if MOTIF_HAS_AVX2_DISPATCH
  if (motif::detail::cpu_has_avx2()) {
    got.setZero(expected.rows(), expected.cols());
    motif::detail::point_trajectory_lanes4(chain, spheres, x, got);
    EXPECT_TRUE(same_bits(got, expected)) << "4 lanes";
  }
#endif
}

}  // namespace

TEST(Chain, SphereCentersAlongATrajectoryEqualEachColumnsBitForBit) {
  const auto wam = motif::robots::barrett_wam();
  ASSERT_TRUE(motif::detail::lane_kinematics_applies(wam.chain));
  expect_lanes_match_columns(wam.chain, wam.spheres, 21);

  motif::SerialChain<6> dh;  // revolute about z, no rotation before the joint, anything else random
  motif::Xoshiro256 g(22);
  auto rotation = [&g] {
    return Eigen::AngleAxisd(6 * g.uniform(), Eigen::Vector3d(g.uniform() - 0.5, g.uniform() - 0.5, 1).normalized())
        .toRotationMatrix();
  };
  dh.base.rotation = rotation();
  dh.base.translation = Eigen::Vector3d(0.3, -0.1, 0.2);
  for (auto& j : dh.joints) {
    j.before.translation = Eigen::Vector3d(g.uniform(), g.uniform(), g.uniform()) * 0.2;
    j.after.rotation = rotation();
    j.after.translation = Eigen::Vector3d(g.uniform(), g.uniform(), g.uniform()) * 0.3;
  }
  std::vector<motif::BodySphere> spheres;
  for (Index link = 0; link <= 6; ++link)
    spheres.push_back({link, Eigen::Vector3d(g.uniform(), -g.uniform(), g.uniform() - 0.5), 0.05});
  ASSERT_TRUE(motif::detail::lane_kinematics_applies(dh));
  expect_lanes_match_columns(dh, spheres, 23);

  const MixedChain m = mixed_chain();  // tilted axes and a prismatic joint: the scalar path
  EXPECT_FALSE(motif::detail::lane_kinematics_applies(m.chain));
  spheres.resize(6);
  expect_lanes_match_columns(m.chain, spheres, 24);
}

TEST(Chain, SphereCentersAlongATrajectoryRejectBadInput) {
  const auto wam = motif::robots::barrett_wam();
  motif::Trajectory<7> x = motif::Trajectory<7>::Zero(7, 5);
  Eigen::MatrixXd c;
  x(3, 2) = std::nan("");
  EXPECT_NE(motif::test::message_of([&] {
              motif::sphere_centers(wam.chain, wam.spheres, x, c);
            }).find("argument 'x' must be finite"),
            std::string::npos);
  x(3, 2) = 0.0;
  const std::vector<motif::BodySphere> off_the_arm{{8, Eigen::Vector3d::Zero(), 0.1}};
  EXPECT_NE(
      motif::test::message_of([&] { motif::sphere_centers(wam.chain, off_the_arm, x, c); }).find("spheres[0].link"),
      std::string::npos);
  const auto dyn = motif::dynamic_chain(wam.chain);
  const motif::Trajectory<Eigen::Dynamic> six = Eigen::MatrixXd::Zero(6, 5);
  EXPECT_NE(motif::test::message_of([&] { motif::sphere_centers(dyn, wam.spheres, six, c); }).find("argument 'x'"),
            std::string::npos);
  const motif::Trajectory<Eigen::Dynamic> seven = Eigen::MatrixXd::Zero(7, 5);
  motif::sphere_centers(dyn, wam.spheres, seven, c);  // the dynamic chain goes column by column
  EXPECT_TRUE(same_bits(c, centers_column_by_column(dyn, wam.spheres, seven)));
  EXPECT_TRUE(same_bits(c, centers_column_by_column(wam.chain, wam.spheres, x)));
}
