// The arm cost terms (seed eqs 3.29-3.35): hand-checked values on one-joint chains, and
// every gradient against central differences of the summed cost.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <motif/core/random.hpp>
#include <motif/costs/joint_limits.hpp>
#include <motif/costs/obstacle.hpp>
#include <motif/costs/projected.hpp>
#include <motif/costs/task_constraint.hpp>
#include <motif/costs/torque.hpp>
#include <motif/costs/weighted_sum.hpp>
#include <motif/geometry/distance_field.hpp>
#include <motif/robots/barrett_wam.hpp>
#include <utility>

using motif::Index;

namespace {

// The minimal DistanceField: a half-space x < wall (obstacle beyond the wall).
struct Wall {
  double x_wall;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* g) const {
    if (g) *g = Eigen::Vector3d(-1, 0, 0);
    return x_wall - p.x();
  }
};

// A smooth field: distance to a ball obstacle.
struct Ball {
  Eigen::Vector3d center;
  double radius;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* g) const {
    const Eigen::Vector3d d = p - center;
    if (g) *g = d.normalized();
    return d.norm() - radius;
  }
};

// One joint about z; link 1 carries mass m with its centre at (l, 0, 0).
motif::SerialChain<1> pendulum(double m, double l, double izz) {
  motif::SerialChain<1> c;
  c.links[0] = motif::LinkInertia::from(m, Eigen::Vector3d(l, 0, 0), 0, 0, izz, 0, 0, 0);
  c.lower = Eigen::Matrix<double, 1, 1>(-1.0);
  c.upper = Eigen::Matrix<double, 1, 1>(1.0);
  return c;
}

// Central differences of the summed cost by every entry.
template <int Dof, class Cost>
motif::Trajectory<Dof> numeric_gradient(const Cost& cost, const motif::Trajectory<Dof>& x, double dt, double h = 1e-6) {
  motif::Trajectory<Dof> g(x.rows(), x.cols()), y = x;
  Eigen::VectorXd c(x.cols());
  auto total = [&](const motif::Trajectory<Dof>& z) {
    cost.evaluate(z, dt, c);
    return c.sum();
  };
  for (Index t = 0; t < x.cols(); ++t)
    for (Index d = 0; d < x.rows(); ++d) {
      y(d, t) = x(d, t) + h;
      const double up = total(y);
      y(d, t) = x(d, t) - h;
      const double down = total(y);
      y(d, t) = x(d, t);
      g(d, t) = (up - down) / (2 * h);
    }
  return g;
}

motif::Trajectory<7> wam_trajectory(motif::Xoshiro256& g, Index columns) {
  const auto wam = motif::robots::barrett_wam();
  motif::Trajectory<7> x(7, columns);
  Eigen::Matrix<double, 7, 1> a, b;
  for (Index j = 0; j < 7; ++j) {
    a(j) = 0.5 * (wam.chain.lower(j) + g.uniform() * (wam.chain.upper(j) - wam.chain.lower(j)));
    b(j) = 0.5 * (wam.chain.lower(j) + g.uniform() * (wam.chain.upper(j) - wam.chain.lower(j)));
  }
  for (Index t = 0; t < columns; ++t) {
    const double s = static_cast<double>(t) / static_cast<double>(columns - 1);
    x.col(t) = (1 - s) * a + s * b + 0.05 * std::sin(7.0 * s) * Eigen::Matrix<double, 7, 1>::Ones();
  }
  return x;
}

}  // namespace

// A sphere of radius 0.1 at (1, 0, 0) on a joint turning about z, near a wall at x = 1.05
// with clearance 0.05: h = cos q - 0.9 while cos q > 0.9, times the sphere's speed.
TEST(ObstacleCost, HandCheckedValue) {
  const auto chain = pendulum(1.0, 0.5, 0.1);
  const Wall wall{1.05};
  const motif::ObstacleCost<motif::SerialChain<1>, Wall> cost(chain, {{1, Eigen::Vector3d(1, 0, 0), 0.1}}, wall, 0.05);
  motif::Trajectory<1> x(1, 4);
  x << 0.0, 0.1, 0.2, 0.6;
  const double dt = 0.5;
  Eigen::VectorXd c(4);
  cost.evaluate(x, dt, c);
  // Column 0: one-sided speed |c(0.1) - c(0)| / dt = 2 sin(0.05) / dt.
  EXPECT_NEAR(c(0), (1.0 - 0.9) * 2 * std::sin(0.05) / dt, 1e-12);
  // Column 1: central speed |c(0.2) - c(0)| / (2 dt) = 2 sin(0.1) / (2 dt).
  EXPECT_NEAR(c(1), (std::cos(0.1) - 0.9) * 2 * std::sin(0.1) / (2 * dt), 1e-12);
  EXPECT_NEAR(c(2), (std::cos(0.2) - 0.9) * 2 * std::sin(0.25) / (2 * dt), 1e-12);
  EXPECT_EQ(c(3), 0.0);  // cos 0.6 < 0.9: clear of the wall by more than the clearance
  EXPECT_FALSE(cost.clear(x));
  motif::Trajectory<1> away(1, 3);
  away << 0.6, 0.7, 0.8;
  EXPECT_TRUE(cost.clear(away));
}

TEST(ObstacleCost, GradientMatchesFiniteDifferences) {
  const auto wam = motif::robots::barrett_wam();
  const Ball ball{Eigen::Vector3d(0.3, 0.2, 0.5), 0.3};
  const motif::ObstacleCost<motif::SerialChain<7>, Ball> cost(wam.chain, wam.spheres, ball, 0.1);
  motif::Xoshiro256 g(3);
  for (int trial = 0; trial < 5; ++trial) {
    const motif::Trajectory<7> x = wam_trajectory(g, 12);
    motif::Trajectory<7> grad(7, 12);
    const double total = cost.gradient(x, 0.2, grad);
    Eigen::VectorXd c(12);
    cost.evaluate(x, 0.2, c);
    EXPECT_NEAR(total, c.sum(), 1e-12 * std::max(1.0, c.sum()));
    const motif::Trajectory<7> fd = numeric_gradient<7>(cost, x, 0.2);
    EXPECT_GT(fd.norm(), 1e-3) << "trial " << trial << " never touches the ball";
    EXPECT_LT((grad - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fd.cwiseAbs().maxCoeff())) << "trial " << trial;
  }
}

namespace {

// A table top and a post, near where the WAM reaches.
motif::VoxelGrid table_and_post() {
  motif::VoxelGrid grid(Eigen::Vector3d(-1.2, -1.2, -0.6), 0.03, Eigen::Vector3i(80, 80, 70));
  for (int k = 30; k < 36; ++k)
    for (int j = 0; j < 80; ++j)
      for (int i = 45; i < 70; ++i) grid.set_occupied(i, j, k);
  for (int k = 0; k < 70; ++k)
    for (int j = 50; j < 55; ++j)
      for (int i = 20; i < 25; ++i) grid.set_occupied(i, j, k);
  return grid;
}

// The WAM's chain behind a model without SerialChain's trajectory hook (sphere_centers over a
// whole trajectory), with its other hook (the gradient's J' g): the obstacle cost then
// places its spheres column by column and differentiates as for the chain.
struct ColumnByColumnWam {
  using Scalar = double;
  using Data = motif::ChainData<7>;
  static constexpr int compile_time_dof = 7;
  motif::SerialChain<7> chain;
  Index dof() const { return 7; }
  Index link_count() const { return 7; }
  Data make_data() const { return chain.make_data(); }
  motif::JointVector<7> lower_limits() const { return chain.lower; }
  motif::JointVector<7> upper_limits() const { return chain.upper; }
};
void forward_kinematics(const ColumnByColumnWam& m, const motif::JointVector<7>& q, motif::ChainData<7>& d) {
  motif::forward_kinematics(m.chain, q, d);
}
Eigen::Vector3d link_point(const ColumnByColumnWam& m, const motif::ChainData<7>& d, Index link,
                           const Eigen::Vector3d& p) {
  return motif::link_point(m.chain, d, link, p);
}
void point_jacobian(const ColumnByColumnWam& m, const motif::ChainData<7>& d, Index link, const Eigen::Vector3d& p,
                    Eigen::Matrix<double, 3, 7>& jac) {
  motif::point_jacobian(m.chain, d, link, p, jac);
}
template <class Out>
void add_point_jacobian_transpose(const ColumnByColumnWam& m, const motif::ChainData<7>& d, Index link,
                                  const Eigen::Vector3d& p, const Eigen::Vector3d& g, Out&& out) {
  motif::add_point_jacobian_transpose(m.chain, d, link, p, g, std::forward<Out>(out));
}

}  // namespace

// The obstacle cost places the WAM's spheres along the whole trajectory at once, several
// columns per SIMD pass (robot/lane_kinematics.hpp): its values, clearance test and
// gradient must be bit for bit those of the column-by-column placement.
TEST(ObstacleCost, TrajectoryPlacementChangesNoBit) {
  const motif::SignedDistanceField field(table_and_post());
  const auto wam = motif::robots::barrett_wam();
  const motif::ObstacleCost<motif::SerialChain<7>, motif::SignedDistanceField> lanes(wam.chain, wam.spheres, field,
                                                                                     0.04);
  const motif::ObstacleCost<ColumnByColumnWam, motif::SignedDistanceField> columns(ColumnByColumnWam{wam.chain},
                                                                                   wam.spheres, field, 0.04);
  motif::Xoshiro256 g(6);
  int touching = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const motif::Trajectory<7> x = wam_trajectory(g, 31);
    Eigen::VectorXd a(31), b(31);
    lanes.evaluate(x, 0.1, a);
    columns.evaluate(x, 0.1, b);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * 31), 0) << trial;
    ASSERT_EQ(lanes.clear(x), columns.clear(x)) << trial;
    motif::Trajectory<7> ga(7, 31), gb(7, 31);
    ASSERT_EQ(lanes.gradient(x, 0.1, ga), columns.gradient(x, 0.1, gb)) << trial;
    ASSERT_EQ(std::memcmp(ga.data(), gb.data(), sizeof(double) * 7 * 31), 0) << trial;
    touching += a.sum() > 0.0;
  }
  EXPECT_GT(touching, 20);
}

// The voxel field's block bound lets far spheres skip the interpolation: the cost, the
// clearance test and the gradient must be bit for bit those of the same field without it.
TEST(ObstacleCost, FieldLowerBoundChangesNoBit) {
  struct Unbounded {  // the same field, its lower bound hidden
    const motif::SignedDistanceField* field;
    double distance(const Eigen::Vector3d& p, Eigen::Vector3d* g) const { return field->distance(p, g); }
  };
  const motif::SignedDistanceField field(table_and_post());
  const Unbounded plain{&field};
  const auto wam = motif::robots::barrett_wam();
  const motif::ObstacleCost<motif::SerialChain<7>, motif::SignedDistanceField> fast(wam.chain, wam.spheres, field,
                                                                                    0.04);
  const motif::ObstacleCost<motif::SerialChain<7>, Unbounded> slow(wam.chain, wam.spheres, plain, 0.04);
  motif::Xoshiro256 g(5);
  int touching = 0, clear = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const motif::Trajectory<7> x = wam_trajectory(g, 30);
    Eigen::VectorXd a(30), b(30);
    fast.evaluate(x, 0.1, a);
    slow.evaluate(x, 0.1, b);
    for (Index t = 0; t < 30; ++t) ASSERT_EQ(std::memcmp(&a(t), &b(t), sizeof(double)), 0) << trial << " " << t;
    ASSERT_EQ(fast.clear(x), slow.clear(x)) << trial;
    motif::Trajectory<7> ga(7, 30), gb(7, 30);
    ASSERT_EQ(fast.gradient(x, 0.1, ga), slow.gradient(x, 0.1, gb));
    ASSERT_TRUE((ga.array() == gb.array()).all()) << trial;
    touching += a.sum() > 0.0;
    clear += fast.clear(x);
  }
  EXPECT_GT(touching, 20);  // both cases occur often
  EXPECT_GT(clear, 20);
}

// The bound is consulted: a field whose bound clears everything is never interpolated by the
// value, the clearance test or the gradient (a cleared sphere's field gradient is unused),
// and one whose bound clears nothing is interpolated at every sphere.
TEST(ObstacleCost, ConsultsTheFieldBoundBeforeInterpolating) {
  struct Counting {
    double bound;
    mutable int calls = 0;
    double distance(const Eigen::Vector3d&, Eigen::Vector3d* g) const {
      ++calls;
      if (g) g->setZero();
      return 1.0;
    }
    double distance_lower_bound(const Eigen::Vector3d&) const { return bound; }
  };
  const auto wam = motif::robots::barrett_wam();
  motif::Xoshiro256 g(8);
  const motif::Trajectory<7> x = wam_trajectory(g, 10);
  const auto columns = static_cast<int>(x.cols()), spheres = static_cast<int>(wam.spheres.size());
  for (const double bound : {1.0, -1.0}) {
    const Counting field{bound};
    const motif::ObstacleCost<motif::SerialChain<7>, Counting> cost(wam.chain, wam.spheres, field, 0.04);
    Eigen::VectorXd c(columns);
    cost.evaluate(x, 0.1, c);
    EXPECT_TRUE(cost.clear(x));
    EXPECT_EQ(c.sum(), 0.0);
    EXPECT_EQ(field.calls, bound > 0.0 ? 0 : 2 * columns * spheres) << bound;
    field.calls = 0;
    motif::Trajectory<7> grad(7, columns);
    cost.gradient(x, 0.1, grad);
    EXPECT_EQ(field.calls, bound > 0.0 ? 0 : columns * spheres) << bound;
  }
}

// A pendulum with mass m at distance l and inertia izz about its centre, gravity along -y,
// following q = a t^2 / 2 (finite differences are exact on a quadratic):
// tau = (izz + m l^2) a + m g l cos q.
TEST(TorqueCost, HandCheckedValue) {
  const double m = 2.0, l = 0.5, izz = 0.1, a = 3.0, dt = 0.1, gravity = 9.81;
  const motif::TorqueCost<motif::SerialChain<1>> cost(pendulum(m, l, izz), Eigen::Vector3d(0, -gravity, 0));
  motif::Trajectory<1> x(1, 6);
  for (Index t = 0; t < 6; ++t) x(0, t) = 0.5 * a * std::pow(dt * static_cast<double>(t), 2);
  Eigen::VectorXd c(6);
  cost.evaluate(x, dt, c);
  for (Index t = 1; t < 5; ++t)
    EXPECT_NEAR(c(t), std::abs((izz + m * l * l) * a + m * gravity * l * std::cos(x(0, t))), 1e-9) << t;
  // Resting: the torque that holds the arm against gravity.
  motif::Trajectory<1> rest = motif::Trajectory<1>::Constant(1, 4, 0.4);
  cost.evaluate(rest, dt, c.head(4));
  EXPECT_NEAR(c(2), m * gravity * l * std::cos(0.4), 1e-12);
}

TEST(TorqueCost, GradientMatchesFiniteDifferences) {
  const auto wam = motif::robots::barrett_wam();
  const motif::TorqueCost<motif::SerialChain<7>> cost(wam.chain, Eigen::Vector3d(0, 0, -9.81),
                                                      wam.torque_limit.cwiseInverse());
  motif::Xoshiro256 g(4);
  const motif::Trajectory<7> x = wam_trajectory(g, 10);
  motif::Trajectory<7> grad(7, 10);
  cost.gradient(x, 0.3, grad);
  const motif::Trajectory<7> fd = numeric_gradient<7>(cost, x, 0.3);
  EXPECT_LT((grad - fd).cwiseAbs().maxCoeff(), 1e-5 * fd.cwiseAbs().maxCoeff());
}

TEST(JointLimitCost, ValueAndGradient) {
  Eigen::Vector2d lo(-1, -2), hi(1, 2);
  const motif::JointLimitCost<2> cost(lo, hi);
  motif::Trajectory<2> x(2, 3);
  x << 0.0, 1.5, -1.25, 0.0, 2.0, -2.5;
  Eigen::VectorXd c(3);
  cost.evaluate(x, 0.1, c);
  EXPECT_DOUBLE_EQ(c(0), 0.0);
  EXPECT_DOUBLE_EQ(c(1), 0.5);
  EXPECT_DOUBLE_EQ(c(2), 0.25 + 0.5);
  motif::Trajectory<2> g(2, 3);
  EXPECT_DOUBLE_EQ(cost.gradient(x, 0.1, g), 1.25);
  motif::Trajectory<2> expect(2, 3);
  expect << 0, 1, -1, 0, 0, -1;
  EXPECT_EQ(g, expect);
  EXPECT_FALSE(cost.within(x));
  EXPECT_THROW(motif::JointLimitCost<2>(hi, lo), std::invalid_argument);
}

// One joint about x: the link frame's roll is q, its pitch 0.
TEST(TaskConstraintCost, UprightHandCheckedAndGradient) {
  motif::SerialChain<1> roller = pendulum(1.0, 0.0, 0.1);
  roller.joints[0].axis = Eigen::Vector3d::UnitX();
  const auto cost = motif::upright_constraint(roller, 1, motif::RigidTransform{});
  motif::Trajectory<1> x(1, 3);
  x << 0.0, 0.3, -0.2;
  Eigen::VectorXd c(3);
  cost.evaluate(x, 0.1, c);
  EXPECT_NEAR(c(0), 0.0, 1e-15);
  EXPECT_NEAR(c(1), 0.3, 1e-12);
  EXPECT_NEAR(c(2), 0.2, 1e-12);
  EXPECT_NEAR(cost.max_violation(x), 0.3, 1e-12);

  const auto wam = motif::robots::barrett_wam();
  const auto upright = motif::upright_constraint(wam.chain, 7, wam.grasp);
  motif::Xoshiro256 g(5);
  const motif::Trajectory<7> y = wam_trajectory(g, 6);
  motif::Trajectory<7> grad(7, 6);
  upright.gradient(y, 0.1, grad);
  EXPECT_LT((grad - numeric_gradient<7>(upright, y, 0.1)).cwiseAbs().maxCoeff(), 1e-6);
}

// The projection lands on the zero set (roll and pitch below 1e-5 rad where the WAM can be
// levelled), keeps endpoints and limits, moves a column that already satisfies the
// constraint not at all, and moves the others little (a nearby point, not any point).
TEST(UprightProjection, LandsOnTheConstraintNearby) {
  const auto wam = motif::robots::barrett_wam();
  const motif::UprightViolation<motif::SerialChain<7>> upright(wam.chain, 7, wam.grasp);
  const motif::UprightProjection<7> projection(wam.chain, 7, wam.grasp);
  auto data = upright.make_workspace();
  // Levelled configurations: start from random ones and project them.
  motif::Xoshiro256 g(12);
  motif::Trajectory<7> x = wam_trajectory(g, 12);
  const motif::Trajectory<7> before = x;
  projection(x);
  EXPECT_EQ(x.col(0), before.col(0));
  EXPECT_EQ(x.col(11), before.col(11));
  for (Index t = 1; t < 11; ++t) {
    EXPECT_LT(upright(Eigen::Matrix<double, 7, 1>(x.col(t)), data).cwiseAbs().maxCoeff(), 1e-5) << "column " << t;
    EXPECT_TRUE((x.col(t).array() >= wam.chain.lower.array()).all() &&
                (x.col(t).array() <= wam.chain.upper.array()).all());
  }
  // A levelled column stays put; a slightly tilted one comes back close to where it was.
  motif::Trajectory<7> y = x;
  projection(y);
  EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 1e-5);
  motif::Trajectory<7> z = x;
  for (Index t = 1; t < 11; ++t) z.col(t) += 0.01 * Eigen::Matrix<double, 7, 1>::Ones();
  projection(z);
  for (Index t = 1; t < 11; ++t) {
    EXPECT_LT(upright(Eigen::Matrix<double, 7, 1>(z.col(t)), data).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT((z.col(t) - x.col(t)).norm(), 0.1) << "column " << t;
  }
  EXPECT_THROW(motif::UprightProjection<7>(wam.chain, 0, wam.grasp), std::invalid_argument);
  EXPECT_THROW(motif::UprightProjection<7>(wam.chain, 7, wam.grasp, 0), std::invalid_argument);
  EXPECT_THROW(motif::UprightProjection<7>(wam.chain, 7, wam.grasp, 20, 0.0), std::invalid_argument);
  motif::Trajectory<7> bad(7, 5);
  bad.setZero();
  bad(2, 2) = std::nan("");
  EXPECT_NO_THROW(projection(bad));  // a non-finite column is left for the optimiser to drop
  EXPECT_TRUE(std::isnan(bad(2, 2)));
}

// WithProjection is the cost it wraps (values and gradient) plus the project() hook that the
// optimisers find.
TEST(WithProjection, ForwardsTheCostAndProjects) {
  const auto wam = motif::robots::barrett_wam();
  const auto upright = motif::upright_constraint(wam.chain, 7, wam.grasp);
  const motif::UprightProjection<7> projection(wam.chain, 7, wam.grasp);
  const motif::WithProjection<7, std::decay_t<decltype(upright)>, motif::UprightProjection<7>> projected(upright,
                                                                                                         projection);
  static_assert(motif::DifferentiableCost<decltype(projected), 7>);
  motif::Xoshiro256 g(13);
  motif::Trajectory<7> x = wam_trajectory(g, 6);
  Eigen::VectorXd a(6), b(6);
  upright.evaluate(x, 0.1, a);
  projected.evaluate(x, 0.1, b);
  EXPECT_EQ(a, b);
  motif::Trajectory<7> ga(7, 6), gb(7, 6);
  EXPECT_EQ(upright.gradient(x, 0.1, ga), projected.gradient(x, 0.1, gb));
  EXPECT_EQ(ga, gb);
  motif::project_iterate(projected, x);
  EXPECT_LT(upright.max_violation(motif::Trajectory<7>(x.middleCols(1, 4))), 1e-5);  // endpoints: the problem's
}

// The weighted sum adds weighted terms, exposes the unweighted ones as features, skips
// terms of weight 0 and sums the gradients.
TEST(WeightedSum, TermsFeaturesAndGradient) {
  const auto wam = motif::robots::barrett_wam();
  const Ball ball{Eigen::Vector3d(0.3, 0.2, 0.5), 0.3};
  using Obstacle = motif::ObstacleCost<motif::SerialChain<7>, Ball>;
  motif::WeightedSum<7, Obstacle, motif::JointLimitCost<7>, motif::TorqueCost<motif::SerialChain<7>>> sum(
      Eigen::Vector3d(2.0, 3.0, 0.5), Obstacle(wam.chain, wam.spheres, ball, 0.1),
      motif::JointLimitCost<7>(0.1 * wam.chain.lower, 0.1 * wam.chain.upper),
      motif::TorqueCost<motif::SerialChain<7>>(wam.chain));
  static_assert(motif::FeatureCost<decltype(sum), 7>);
  static_assert(motif::DifferentiableCost<decltype(sum), 7>);
  motif::Xoshiro256 g(6);
  const motif::Trajectory<7> x = wam_trajectory(g, 8);
  Eigen::MatrixXd f(3, 8);
  sum.features(x, 0.2, f);
  EXPECT_GT(f.row(0).sum(), 0.0);
  EXPECT_GT(f.row(1).sum(), 0.0);
  Eigen::VectorXd c(8);
  sum.evaluate(x, 0.2, c);
  EXPECT_TRUE(c.isApprox((Eigen::RowVector3d(2.0, 3.0, 0.5) * f).transpose(), 1e-12));
  motif::Trajectory<7> grad(7, 8), expect(7, 8), part(7, 8);
  sum.gradient(x, 0.2, grad);
  expect.setZero();
  sum.term<0>().gradient(x, 0.2, part);
  expect += 2.0 * part;
  sum.term<1>().gradient(x, 0.2, part);
  expect += 3.0 * part;
  sum.term<2>().gradient(x, 0.2, part);
  expect += 0.5 * part;
  EXPECT_TRUE(grad.isApprox(expect, 1e-12));
  sum.set_weights(Eigen::Vector3d(1.0, 0.0, 0.0));
  sum.evaluate(x, 0.2, c);
  EXPECT_TRUE(c.isApprox(f.row(0).transpose(), 1e-12));
  EXPECT_THROW(sum.set_weights(Eigen::Vector2d(1, 1)), std::invalid_argument);
  EXPECT_THROW(sum.set_weights(Eigen::Vector3d(1, -1, 0)), std::invalid_argument);
}

TEST(ArmCosts, BadInput) {
  const auto wam = motif::robots::barrett_wam();
  const Ball ball{Eigen::Vector3d(0.3, 0.2, 0.5), 0.3};
  using Obstacle = motif::ObstacleCost<motif::SerialChain<7>, Ball>;
  EXPECT_THROW(Obstacle(wam.chain, wam.spheres, ball, -0.1), std::invalid_argument);
  EXPECT_THROW(Obstacle(wam.chain, {}, ball, 0.1), std::invalid_argument);
  EXPECT_THROW(Obstacle(wam.chain, {{9, Eigen::Vector3d::Zero(), 0.1}}, ball, 0.1), std::invalid_argument);
  const Obstacle ok(wam.chain, wam.spheres, ball, 0.1);
  Eigen::VectorXd c(5);
  motif::Trajectory<7> x = motif::Trajectory<7>::Zero(7, 5);
  EXPECT_THROW(ok.evaluate(x, 0.0, c), std::invalid_argument);
  x(2, 3) = std::nan("");
  EXPECT_THROW(ok.evaluate(x, 0.1, c), std::invalid_argument);
  EXPECT_THROW(motif::TorqueCost<motif::SerialChain<7>>(wam.chain, Eigen::Vector3d(0, 0, std::nan(""))),
               std::invalid_argument);
  const motif::Trajectory<Eigen::Dynamic> wrong = motif::Trajectory<Eigen::Dynamic>::Zero(6, 5);
  const motif::JointLimitCost<Eigen::Dynamic> limits(Eigen::VectorXd::Zero(7), Eigen::VectorXd::Ones(7));
  EXPECT_THROW(limits.evaluate(wrong, 0.1, c), std::invalid_argument);
}
