// Conformance suites: one battery per plug-in concept, instantiated for every shipped model
// (issue 10, section 6), over Dof 2, 7 and Eigen::Dynamic.
//   costs:               sizes, every column written, finite, deterministic, re-entrant
//   differentiable costs: gradient vs central differences, returns the summed cost
//   feature costs:        summed over columns, evaluate() = w . features()
//   distance fields:      gradient vs differences, sign inside and outside
//   robot models:         point and frame Jacobians vs differences of FK, inverse dynamics
//                         linear in qdd with the mass matrix as its slope
//   optimisers:           same seed, 1 vs 2 threads: bit-identical
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <motif/motif.hpp>

#include "test_helpers.hpp"
#include "test_models.hpp"

using motif::Index;

namespace {

// ---------------------------------------------------------------- shared fixtures
const motif::robots::BarrettWam& wam() {
  static const motif::robots::BarrettWam w = motif::robots::barrett_wam();
  return w;
}
const motif::test::BallField& ball() {
  static const motif::test::BallField b{Eigen::Vector3d(0.45, 0.1, 0.35), 0.15};
  return b;
}
// A WAM trajectory through the ball, off the joint limits and off every kink.
template <int Dof>
motif::Trajectory<Dof> wam_line(Index columns = 16) {
  Eigen::Matrix<double, 7, 1> a, b;
  a << -0.6, 1.1, 0.2, 1.3, 0.1, 0.4, 0.2;
  b << 0.7, 0.9, -0.3, 1.6, -0.2, -0.3, -0.4;
  motif::Trajectory<Dof> x(7, columns);
  for (Index t = 0; t < columns; ++t) {
    const double s = static_cast<double>(t) / static_cast<double>(columns - 1);
    x.col(t) = (1 - s) * a + s * b;
    x(1, t) += 0.3 * std::sin(M_PI * s);
  }
  return x;
}
motif::Trajectory<2> plane_line(Index columns = 16) {
  motif::Trajectory<2> x(2, columns);
  for (Index t = 0; t < columns; ++t) {
    const double s = static_cast<double>(t) / static_cast<double>(columns - 1);
    x.col(t) = Eigen::Vector2d(0.05 + 0.9 * s, 0.1 + 0.7 * s + 0.1 * std::sin(5.0 * s));
  }
  return x;
}
motif::Problem<2> plane_problem(Index columns) {
  return {.start = plane_line(columns).col(0), .goal = plane_line(columns).col(columns - 1), .waypoints = columns - 2};
}
motif::Problem<Eigen::Dynamic> dynamic_problem(Index columns) {
  const auto x = wam_line<Eigen::Dynamic>(columns);
  return {.start = x.col(0), .goal = x.col(columns - 1), .waypoints = columns - 2};
}

// ---------------------------------------------------------------- cost models
// Each case: Dof, the cost, a trajectory, and whether its gradient is checked.
struct PathCost2DCase {
  static constexpr int Dof = 2;
  // The map's own gradient is a central difference (step 0.002 by default); a fine step
  // makes it exact to rounding, so that the path's chain rule is what is tested here.
  static motif::PathCost2D cost() {
    return motif::PathCost2D(motif::CostMap2D(motif::CostMap2D::named("SADDLE").ellipses(), false, 100.0, 1e-5));
  }
  static motif::Trajectory<2> x() { return plane_line(); }
};
struct ObstacleCase {
  static constexpr int Dof = 7;
  static auto cost() { return motif::ObstacleCost(wam().chain, wam().spheres, ball(), 0.05); }
  static motif::Trajectory<7> x() { return wam_line<7>(); }
};
struct ObstacleDynamicCase {
  static constexpr int Dof = Eigen::Dynamic;
  static auto cost() { return motif::ObstacleCost(motif::dynamic_chain(wam().chain), wam().spheres, ball(), 0.05); }
  static motif::Trajectory<Eigen::Dynamic> x() { return wam_line<Eigen::Dynamic>(); }
};
struct TorqueCase {
  static constexpr int Dof = 7;
  static auto cost() {
    return motif::TorqueCost(wam().chain, Eigen::Vector3d(0, 0, -9.81), wam().torque_limit.cwiseInverse());
  }
  static motif::Trajectory<7> x() { return wam_line<7>(); }
};
struct TorqueDynamicCase {
  static constexpr int Dof = Eigen::Dynamic;
  static auto cost() { return motif::TorqueCost(motif::dynamic_chain(wam().chain)); }
  static motif::Trajectory<Eigen::Dynamic> x() { return wam_line<Eigen::Dynamic>(); }
};
struct UprightCase {
  static constexpr int Dof = 7;
  static auto cost() { return motif::upright_constraint(wam().chain, 7, wam().grasp); }
  static motif::Trajectory<7> x() { return wam_line<7>(); }
};
struct JointLimitCase {
  static constexpr int Dof = 7;
  static auto cost() { return motif::JointLimitCost<7>(0.3 * wam().chain.lower, 0.3 * wam().chain.upper); }
  static motif::Trajectory<7> x() { return wam_line<7>(); }
};
struct JointLimitDynamicCase {
  static constexpr int Dof = Eigen::Dynamic;
  static auto cost() {
    return motif::JointLimitCost<Eigen::Dynamic>(0.3 * Eigen::VectorXd(wam().chain.lower),
                                                 0.3 * Eigen::VectorXd(wam().chain.upper));
  }
  static motif::Trajectory<Eigen::Dynamic> x() { return wam_line<Eigen::Dynamic>(); }
};
struct ControlCase {
  static constexpr int Dof = 2;
  static auto cost() { return motif::ControlTerm<2>(plane_problem(16).control_cost()); }
  static motif::Trajectory<2> x() { return plane_line(); }
};
struct ControlDynamicCase {
  static constexpr int Dof = Eigen::Dynamic;
  static auto cost() { return motif::ControlTerm<Eigen::Dynamic>(dynamic_problem(16).control_cost()); }
  static motif::Trajectory<Eigen::Dynamic> x() { return wam_line<Eigen::Dynamic>(); }
};
struct ArmSumCase {  // the arm planner's weighted sum, signed weights
  static constexpr int Dof = 7;
  static auto cost() {
    motif::ArmPlanningParameters p;
    p.weights = {1.0, 0.5, 1e-3, -2.0};
    static const motif::ArmPlanner<motif::SerialChain<7>, motif::test::BallField> planner(
        wam().chain, wam().spheres, ball(), motif::UprightViolation<motif::SerialChain<7>>(wam().chain, 7, wam().grasp),
        p);
    return planner.cost();
  }
  static motif::Trajectory<7> x() { return wam_line<7>(); }
};
struct ControlSumCase {  // a sum with the control cost as a learned feature
  static constexpr int Dof = 2;
  static auto cost() {
    return motif::SignedWeightedSum<2, motif::PathCost2D, motif::ControlTerm<2>>(
        Eigen::Vector2d(1.0, 1e-3), PathCost2DCase::cost(), ControlCase::cost());
  }
  static motif::Trajectory<2> x() { return plane_line(); }
};

struct ArmFeaturesSumCase {  // the trajectory features of sec 4.4 as a weighted sum (signed below)
  static constexpr int Dof = 7;
  static auto cost() {
    motif::ArmFeatureParameters p;
    p.end_link = 7;
    p.tool_point = wam().grasp.translation;
    using Features = motif::ArmTrajectoryFeatures<motif::SerialChain<7>, motif::test::BallField>;
    const Features f(wam().chain, wam().spheres, ball(), p);
    const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(f.feature_count(), 0.1, 2.0);
    return motif::SignedWeightedSum<7, Features>(w, f);
  }
  static motif::Trajectory<7> x() { return wam_line<7>(); }
};

template <class Case>
class CostConformance : public ::testing::Test {};
using CostCases = ::testing::Types<PathCost2DCase, ObstacleCase, ObstacleDynamicCase, TorqueCase, TorqueDynamicCase,
                                   UprightCase, JointLimitCase, JointLimitDynamicCase, ControlCase, ControlDynamicCase,
                                   ArmSumCase, ControlSumCase, ArmFeaturesSumCase>;
TYPED_TEST_SUITE(CostConformance, CostCases);

TYPED_TEST(CostConformance, WritesEveryColumnFiniteAndDeterministic) {
  constexpr int Dof = TypeParam::Dof;
  const auto cost = TypeParam::cost();
  using Cost = std::decay_t<decltype(cost)>;
  static_assert(motif::TrajectoryCost<Cost, Dof>);
  const motif::Trajectory<Dof> x = TypeParam::x();
  const double dt = 0.1;
  auto ws = motif::make_workspace_for(cost);
  Eigen::VectorXd a = Eigen::VectorXd::Constant(x.cols(), std::numeric_limits<double>::quiet_NaN()), b = a, c = a;
  motif::evaluate_cost<Dof>(cost, x, dt, a, ws);
  EXPECT_TRUE(a.allFinite()) << "every column, endpoints included, gets a finite cost";
  EXPECT_GT(a.sum(), 0.0) << "the test trajectory should cost something";
  motif::evaluate_cost<Dof>(cost, x, dt, b, ws);  // the same workspace again
  auto fresh = motif::make_workspace_for(cost);
  // A longer trajectory in between must not disturb a later evaluation (workspace resizes).
  motif::Trajectory<Dof> longer(x.rows(), 2 * x.cols());
  longer << x, x.rowwise().reverse();
  if constexpr (!std::is_same_v<Cost, motif::ControlTerm<Dof>> &&
                !std::is_same_v<Cost, motif::SignedWeightedSum<2, motif::PathCost2D, motif::ControlTerm<2>>>) {
    Eigen::VectorXd l(longer.cols());
    motif::evaluate_cost<Dof>(cost, longer, dt, l, fresh);
  }
  motif::evaluate_cost<Dof>(cost, x, dt, c, fresh);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  // Sizes: a too-short output is an error, not a write past its end.
  Eigen::VectorXd short_out(x.cols() - 1);
  EXPECT_THROW(motif::evaluate_cost<Dof>(cost, x, dt, short_out, ws), std::invalid_argument);
}

TYPED_TEST(CostConformance, GradientMatchesCentralDifferences) {
  constexpr int Dof = TypeParam::Dof;
  const auto cost = TypeParam::cost();
  using Cost = std::decay_t<decltype(cost)>;
  if constexpr (motif::DifferentiableCost<Cost, Dof>) {
    const motif::Trajectory<Dof> x = TypeParam::x();
    const double dt = 0.1;
    auto ws = motif::make_workspace_for(cost);
    motif::Trajectory<Dof> g(x.rows(), x.cols()), y = x;
    const double total = motif::cost_gradient<Dof>(cost, x, dt, g, ws);
    Eigen::VectorXd c(x.cols());
    motif::evaluate_cost<Dof>(cost, x, dt, c, ws);
    EXPECT_NEAR(total, c.sum(), 1e-9 * std::max(1.0, std::abs(total)));
    double worst = 0.0;
    const double h = 1e-5;
    for (Index t = 0; t < x.cols(); ++t)
      for (Index d = 0; d < x.rows(); ++d) {
        y(d, t) = x(d, t) + h;
        motif::evaluate_cost<Dof>(cost, y, dt, c, ws);
        const double up = c.sum();
        y(d, t) = x(d, t) - h;
        motif::evaluate_cost<Dof>(cost, y, dt, c, ws);
        const double down = c.sum();
        y(d, t) = x(d, t);
        worst = std::max(worst, std::abs((up - down) / (2 * h) - g(d, t)));
      }
    EXPECT_LT(worst, 1e-4 * std::max(1.0, g.cwiseAbs().maxCoeff()));
  } else {
    GTEST_SKIP() << "not a DifferentiableCost";
  }
}

// Summed over columns, a weighted sum's evaluate equals w . features, for each shipped cost
// as a term (with a weight that is not 1) and for the sums themselves.
TYPED_TEST(CostConformance, WeightedSumEqualsWeightsDotFeatures) {
  constexpr int Dof = TypeParam::Dof;
  const auto cost = TypeParam::cost();
  using Cost = std::decay_t<decltype(cost)>;
  const motif::Trajectory<Dof> x = TypeParam::x();
  const double dt = 0.1;
  auto check = [&](const auto& sum) {
    auto ws = sum.make_workspace();
    Eigen::VectorXd c(x.cols());
    Eigen::MatrixXd f(sum.feature_count(), x.cols());
    sum.evaluate(x, dt, c, ws);
    sum.features(x, dt, f, ws);
    const double lhs = c.sum(), rhs = sum.weights().dot(f.rowwise().sum());
    EXPECT_NEAR(lhs, rhs, 1e-12 * std::max(1.0, std::abs(lhs)));
    EXPECT_EQ(static_cast<Index>(sum.feature_names().size()), sum.feature_count());
  };
  Index rows = 1;
  if constexpr (motif::FeatureRows<Cost, Dof>) {
    check(cost);
    rows = cost.feature_count();
  }
  check(motif::SignedWeightedSum<Dof, Cost>(Eigen::VectorXd::Constant(rows, -1.7), cost));
}

// ---------------------------------------------------------------- distance fields
struct BallFieldCase {
  static motif::test::BallField field() { return ball(); }
  static Eigen::Vector3d inside() { return ball().center + Eigen::Vector3d(0.03, -0.02, 0.05); }
  static Eigen::Vector3d outside() { return ball().center + Eigen::Vector3d(0.3, 0.2, -0.1); }
};
struct VoxelFieldCase {  // a box voxelised at 2 cm
  static motif::SignedDistanceField field() {
    motif::VoxelGrid g(Eigen::Vector3d::Zero(), 0.02, Eigen::Vector3i(40, 40, 40));
    for (int i = 15; i < 25; ++i)
      for (int j = 12; j < 28; ++j)
        for (int k = 10; k < 30; ++k) g.set_occupied(i, j, k);
    return motif::SignedDistanceField(g);
  }
  static Eigen::Vector3d inside() { return {0.4013, 0.3907, 0.4011}; }
  static Eigen::Vector3d outside() { return {0.1309, 0.2213, 0.6507}; }
};
template <class Case>
class DistanceFieldConformance : public ::testing::Test {};
using FieldCases = ::testing::Types<BallFieldCase, VoxelFieldCase>;
TYPED_TEST_SUITE(DistanceFieldConformance, FieldCases);

TYPED_TEST(DistanceFieldConformance, SignAndGradient) {
  const auto field = TypeParam::field();
  static_assert(motif::DistanceField<decltype(field)>);
  EXPECT_LT(field.distance(TypeParam::inside(), nullptr), 0.0);
  EXPECT_GT(field.distance(TypeParam::outside(), nullptr), 0.0);
  for (const Eigen::Vector3d& p : {TypeParam::inside(), TypeParam::outside()}) {
    Eigen::Vector3d g;
    const double d = field.distance(p, &g);
    EXPECT_EQ(d, field.distance(p, nullptr));
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d up = p, down = p;
      up(a) += h;
      down(a) -= h;
      EXPECT_NEAR((field.distance(up, nullptr) - field.distance(down, nullptr)) / (2 * h), g(a), 1e-6);
    }
  }
}

// ---------------------------------------------------------------- robot models
struct WamModel {
  static const motif::SerialChain<7>& robot() { return wam().chain; }
};
struct WamDynamicModel {
  static const motif::SerialChain<Eigen::Dynamic>& robot() {
    static const auto c = motif::dynamic_chain(wam().chain);
    return c;
  }
};
struct PlanarArmModel {
  static motif::SerialChain<3> robot() { return motif::test::planar_arm(); }
};
struct LittleDogLegModel {
  static motif::SerialChain<3> robot() { return motif::robots::littledog().chain(motif::robots::Leg::LeftFront); }
};
struct FreeFlyerModel {
  static motif::test::FreeFlyer robot() { return {}; }
};
template <class Case>
class RobotModelConformance : public ::testing::Test {};
using ModelCases = ::testing::Types<WamModel, WamDynamicModel, PlanarArmModel, LittleDogLegModel, FreeFlyerModel>;
TYPED_TEST_SUITE(RobotModelConformance, ModelCases);

template <class Robot>
Eigen::Matrix<double, Robot::compile_time_dof, 1> inside_limits(const Robot& r, double s) {
  Eigen::Matrix<double, Robot::compile_time_dof, 1> q(r.dof());
  const auto lo = r.lower_limits(), hi = r.upper_limits();
  for (Index i = 0; i < r.dof(); ++i) {
    const double a = std::max(lo(i), -2.0), b = std::min(hi(i), 2.0);
    q(i) = a + (b - a) * (0.5 + 0.4 * std::sin(s + 1.3 * double(i)));
  }
  return q;
}

TYPED_TEST(RobotModelConformance, JacobiansAreDerivativesOfForwardKinematics) {
  const auto robot = TypeParam::robot();
  using Robot = std::decay_t<decltype(robot)>;
  constexpr int Dof = Robot::compile_time_dof;
  static_assert(motif::RobotModel<Robot>);
  motif::validate_model(robot, "test");
  auto data = robot.make_data(), probe = robot.make_data();
  const Index n = robot.dof(), links = robot.link_count();
  Eigen::Matrix<double, 3, Dof> jac(3, n);
  const Eigen::Vector3d p_local(0.05, -0.02, 0.1);
  for (double s : {0.1, 1.7, 2.9}) {
    const auto q = inside_limits(robot, s);
    forward_kinematics(robot, q, data);
    for (Index link = 0; link <= links; ++link) {
      const Eigen::Vector3d p = link_point(robot, data, link, p_local);
      point_jacobian(robot, data, link, p, jac);
      double worst = 0.0;
      Eigen::Matrix<double, 6, Dof> j6(6, n);
      if constexpr (motif::FrameModel<Robot>) jacobian(robot, data, link, p_local, j6);
      for (Index i = 0; i < n; ++i) {
        auto qp = q, qm = q;
        const double h = 1e-6;
        qp(i) += h;
        qm(i) -= h;
        forward_kinematics(robot, qp, probe);
        const Eigen::Vector3d up = link_point(robot, probe, link, p_local);
        Eigen::Matrix3d rup = Eigen::Matrix3d::Identity(), rdown = rup;
        if constexpr (motif::FrameModel<Robot>) rup = link_pose(robot, probe, link).linear();
        forward_kinematics(robot, qm, probe);
        const Eigen::Vector3d down = link_point(robot, probe, link, p_local);
        if constexpr (motif::FrameModel<Robot>) rdown = link_pose(robot, probe, link).linear();
        worst = std::max(worst, ((up - down) / (2 * h) - jac.col(i)).cwiseAbs().maxCoeff());
        if constexpr (motif::FrameModel<Robot>) {
          // Angular velocity: the axial vector of dR/dq R'.
          const Eigen::Matrix3d w = (rup - rdown) / (2 * h) * link_pose(robot, data, link).linear().transpose();
          const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
          worst = std::max(worst, (omega - j6.col(i).template tail<3>()).cwiseAbs().maxCoeff());
          worst = std::max(worst, (jac.col(i) - j6.col(i).template head<3>()).cwiseAbs().maxCoeff());
        }
      }
      EXPECT_LT(worst, 1e-8) << "link " << link;
    }
  }
}

TYPED_TEST(RobotModelConformance, InverseDynamicsIsLinearInAccelerationWithTheMassMatrix) {
  const auto robot = TypeParam::robot();
  using Robot = std::decay_t<decltype(robot)>;
  constexpr int Dof = Robot::compile_time_dof;
  if constexpr (motif::DynamicsModel<Robot>) {
    auto data = robot.make_data();
    const Index n = robot.dof();
    const auto q = inside_limits(robot, 0.7);
    const Eigen::Matrix<double, Dof, 1> qd = 0.3 * inside_limits(robot, 2.2),
                                        zero = Eigen::Matrix<double, Dof, 1>::Zero(n);
    const Eigen::Vector3d g(0, 0, -9.81);
    Eigen::Matrix<double, Dof, 1> bias(n), tau(n);
    inverse_dynamics(robot, q, qd, zero, g, data, bias);
    Eigen::Matrix<double, Dof, Dof> m(n, n);
    for (Index i = 0; i < n; ++i) {
      Eigen::Matrix<double, Dof, 1> e = zero;
      e(i) = 1.0;
      inverse_dynamics(robot, q, qd, e, g, data, tau);
      m.col(i) = tau - bias;
    }
    EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(m)).eigenvalues().minCoeff(), 0.0);
    if constexpr (requires(Eigen::Matrix<double, Dof, Dof> & mm) { mass_matrix(robot, q, data, mm); }) {
      Eigen::Matrix<double, Dof, Dof> mm(n, n);
      mass_matrix(robot, q, data, mm);
      EXPECT_LT((mm - m).cwiseAbs().maxCoeff(), 1e-10);
    }
    // Linearity: tau(qdd) = M qdd + bias for any qdd.
    const Eigen::Matrix<double, Dof, 1> qdd = inside_limits(robot, 1.1);
    inverse_dynamics(robot, q, qd, qdd, g, data, tau);
    EXPECT_LT((tau - (m * qdd + bias)).cwiseAbs().maxCoeff(), 1e-9);
  } else {
    GTEST_SKIP() << "not a DynamicsModel";
  }
}

// ---------------------------------------------------------------- optimisers
template <int D>
struct DofTag {
  static constexpr int Dof = D;
};
template <class Tag>
class OptimiserConformance : public ::testing::Test {};
using DofTags = ::testing::Types<DofTag<2>, DofTag<7>, DofTag<Eigen::Dynamic>>;
TYPED_TEST_SUITE(OptimiserConformance, DofTags);

template <int Dof>
motif::Problem<Dof> quadratic_problem(motif::test::QuadraticCost<Dof>& cost) {
  const Index dims = Dof == Eigen::Dynamic ? 5 : Dof;
  motif::Problem<Dof> p;
  p.start = Eigen::Matrix<double, Dof, 1>::Zero(dims);
  p.goal = Eigen::Matrix<double, Dof, 1>::Ones(dims);
  p.waypoints = 30;
  p.control_weight = 1e-3;
  cost.target = p.straight_line();
  for (Index t = 0; t < cost.target.cols(); ++t) cost.target.col(t).array() += 0.3 * std::sin(0.2 * double(t));
  return p;
}

TYPED_TEST(OptimiserConformance, StompAndChompAreBitIdenticalOnOneAndTwoThreads) {
  constexpr int Dof = TypeParam::Dof;
  motif::test::QuadraticCost<Dof> cost;
  const motif::Problem<Dof> p = quadratic_problem<Dof>(cost);
  motif::ThreadPool pool(2);
  motif::StompParameters sp;
  sp.reused_rollouts = 3;
  sp.max_iterations = 15;
  motif::Stomp<Dof, motif::test::QuadraticCost<Dof>> stomp(p, cost, sp);
  const auto a = stomp.solve(p.straight_line(), 11);
  const auto b = stomp.solve(p.straight_line(), 11, pool);
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_EQ(a.cost_history, b.cost_history);
  EXPECT_LT(a.cost, a.cost_history.front());
  motif::ChompParameters cp;
  cp.gradient = motif::GradientSource::FiniteDifference;  // the parallel path
  cp.max_iterations = 10;
  cp.step_size = 0.01;
  motif::Chomp<Dof, motif::test::QuadraticCost<Dof>> chomp(p, cost, cp);
  const auto c = chomp.solve(p.straight_line());
  const auto d = chomp.solve(p.straight_line(), pool);
  EXPECT_EQ(c.trajectory, d.trajectory);
  EXPECT_EQ(c.cost_history, d.cost_history);
  EXPECT_LT(c.cost, c.cost_history.front());
}

TYPED_TEST(OptimiserConformance, Pi2IsBitIdenticalOnOneAndTwoThreads) {
  constexpr int Dof = TypeParam::Dof;
  const Index dims = Dof == Eigen::Dynamic ? 5 : Dof;
  struct Task {  // a stochastic task: the target moves with the episode's random stream
    Index dims;
    void run(const Eigen::MatrixXd& theta, motif::Xoshiro256& rng, Eigen::Ref<Eigen::VectorXd> c) const {
      const double jitter = 0.01 * motif::standard_normal(rng);
      for (Index t = 0; t + 1 < c.size(); ++t)
        c(t) = (theta.col(t % theta.cols()).array() - 0.5 - jitter).square().sum();
      c(c.size() - 1) = 0.0;
    }
  };
  const Task task{dims};
  motif::Pi2Parameters pp;
  pp.reused_rollouts = 2;
  pp.noise = motif::Pi2Noise::Shaped;
  motif::Pi2<Task> pi2(Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Identity(6, 6), task, pp);
  motif::ThreadPool pool(2);
  auto run = [&](auto& executor) {
    pi2.reset(Eigen::MatrixXd::Zero(dims, 6), 21);
    for (int i = 0; i < 8; ++i) EXPECT_TRUE(pi2.step(executor));
    return Eigen::MatrixXd(pi2.theta());
  };
  motif::SequentialExecutor seq;
  const Eigen::MatrixXd a = run(seq), b = run(pool);
  EXPECT_EQ(a, b);
}

}  // namespace
