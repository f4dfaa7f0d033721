// The dense QP solver (optim/qp.hpp): the KKT conditions on random problems, CGAL's exact QP
// solver as the oracle (when installed), warm starts, infeasibility, the iteration budget and
// bad input.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/optim/qp.hpp>

#include "message_of.hpp"

#ifdef MOTIF_HAVE_CGAL
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#endif

namespace {

using motif::Index;

struct Problem {
  Eigen::MatrixXd H, A, C;
  Eigen::VectorXd g, b, d;
};

// A random strictly convex QP; its constraints hold at a random point, so it is feasible.
Problem random_problem(motif::Xoshiro256& rng, Index n, Index me, Index mi, double conditioning = 1.0) {
  const auto normal = [&](Index r, Index c) {
    Eigen::MatrixXd m(r, c);
    for (Index j = 0; j < c; ++j)
      for (Index i = 0; i < r; ++i) m(i, j) = motif::standard_normal(rng);
    return m;
  };
  Problem p;
  const Eigen::MatrixXd M = normal(n, n);
  p.H = M * M.transpose() + conditioning * Eigen::MatrixXd::Identity(n, n);
  p.g = normal(n, 1) * 3.0;
  p.A = normal(me, n);
  p.C = normal(mi, n);
  const Eigen::VectorXd x0 = normal(n, 1);
  p.b = p.A * x0;
  p.d = p.C * x0 + normal(mi, 1).cwiseAbs() * 0.5;
  return p;
}

// The KKT conditions of min 1/2 x'Hx + g'x, Ax = b, Cx <= d at the solver's answer.
void expect_kkt(const Problem& p, const motif::QpResult& r, double tol = 1e-8) {
  ASSERT_EQ(r.status, motif::Status::Converged);
  const double scale = 1.0 + p.g.cwiseAbs().maxCoeff() + r.mu.cwiseAbs().sum() + r.lambda.cwiseAbs().sum();
  const Eigen::VectorXd stationarity = p.H * r.x + p.g + p.A.transpose() * r.lambda + p.C.transpose() * r.mu;
  EXPECT_LE(stationarity.cwiseAbs().maxCoeff(), tol * scale);
  if (p.A.rows()) {
    EXPECT_LE((p.A * r.x - p.b).cwiseAbs().maxCoeff(), tol * (1.0 + p.b.cwiseAbs().maxCoeff()));
  }
  if (p.C.rows()) {
    const Eigen::VectorXd slack = p.d - p.C * r.x;
    EXPECT_GE(slack.minCoeff(), -tol * (1.0 + p.d.cwiseAbs().maxCoeff()));
    EXPECT_GE(r.mu.minCoeff(), 0.0);
    EXPECT_LE(slack.cwiseProduct(r.mu).cwiseAbs().maxCoeff(), tol * scale);
  }
  EXPECT_NEAR(r.objective, 0.5 * r.x.dot(p.H * r.x) + p.g.dot(r.x), 1e-9 * (1.0 + std::abs(r.objective)));
}

TEST(Qp, UnconstrainedIsTheNewtonPoint) {
  motif::Xoshiro256 rng(1);
  const Problem p = random_problem(rng, 6, 0, 0);
  const auto r = motif::solve_qp(p.H, p.g, p.A, p.b, p.C, p.d);
  ASSERT_EQ(r.status, motif::Status::Converged);
  EXPECT_LE((p.H * r.x + p.g).norm(), 1e-10);
  EXPECT_TRUE(r.active.empty());
}

TEST(Qp, BoxConstrainedByHand) {
  // min 1/2 |x|^2 - (2, -3)'x with -1 <= x <= 1: x = (1, -1), mu for x1 <= 1 is 1, for -x2 <= 1 is 2.
  Eigen::MatrixXd C(4, 2);
  C << 1, 0, -1, 0, 0, 1, 0, -1;
  const Eigen::VectorXd d = Eigen::VectorXd::Ones(4);
  const auto r = motif::solve_qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d(-2, 3), Eigen::MatrixXd(0, 2),
                                 Eigen::VectorXd(0), C, d);
  ASSERT_EQ(r.status, motif::Status::Converged);
  EXPECT_NEAR(r.x(0), 1.0, 1e-12);
  EXPECT_NEAR(r.x(1), -1.0, 1e-12);
  EXPECT_NEAR(r.mu(0), 1.0, 1e-12);
  EXPECT_NEAR(r.mu(3), 2.0, 1e-12);
  EXPECT_EQ(r.active, (std::vector<Index>{0, 3}));
}

TEST(Qp, KktOnRandomProblems) {
  motif::Xoshiro256 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const Index n = 1 + static_cast<Index>(rng.uniform() * 20),
                me = static_cast<Index>(rng.uniform() * std::min<Index>(n, 4));
    const Index mi = static_cast<Index>(rng.uniform() * 60);
    const Problem p = random_problem(rng, n, me, mi, trial % 3 == 0 ? 1e-3 : 1.0);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_kkt(p, motif::solve_qp(p.H, p.g, p.A, p.b, p.C, p.d), 1e-7);
  }
}

TEST(Qp, BodyTrajectorySize) {
  // The body QP's size (48 variables, 500 inequalities, a few equalities).
  motif::Xoshiro256 rng(3);
  const Problem p = random_problem(rng, 48, 6, 500);
  const auto r = motif::solve_qp(p.H, p.g, p.A, p.b, p.C, p.d);
  expect_kkt(p, r);
  EXPECT_GT(r.active.size(), 0u);
}

TEST(Qp, WarmStartGivesTheSameAnswerInFewerSteps) {
  motif::Xoshiro256 rng(4);
  Problem p = random_problem(rng, 30, 2, 200);
  motif::QpSolver solver(p.H);
  const auto cold = solver.solve(p.g, p.A, p.b, p.C, p.d);
  ASSERT_EQ(cold.status, motif::Status::Converged);
  // A nearby problem (the receding horizon's next one): g and d perturbed.
  for (Index i = 0; i < p.g.size(); ++i) p.g(i) += 0.01 * motif::standard_normal(rng);
  const auto cold2 = solver.solve(p.g, p.A, p.b, p.C, p.d);
  const auto warm2 = solver.solve(p.g, p.A, p.b, p.C, p.d, {}, cold.active);
  expect_kkt(p, warm2);
  EXPECT_LE((warm2.x - cold2.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(warm2.iterations, cold2.iterations);
}

TEST(Qp, DependentAndRedundantEqualities) {
  // x1 + x2 = 1 given twice, and 2 (x1 + x2) = 2: one constraint in effect.
  Eigen::MatrixXd A(3, 2);
  A << 1, 1, 1, 1, 2, 2;
  const auto r = motif::solve_qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero(), A, Eigen::Vector3d(1, 1, 2),
                                 Eigen::MatrixXd(0, 2), Eigen::VectorXd(0));
  ASSERT_EQ(r.status, motif::Status::Converged);
  EXPECT_NEAR(r.x(0), 0.5, 1e-12);
  EXPECT_NEAR(r.x(1), 0.5, 1e-12);
  // ... and inconsistent: x1 + x2 = 1 and = 2.
  const auto bad = motif::solve_qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero(), A.topRows(2),
                                   Eigen::Vector2d(1, 2), Eigen::MatrixXd(0, 2), Eigen::VectorXd(0));
  EXPECT_EQ(bad.status, motif::Status::Infeasible);
}

TEST(Qp, InfeasibleIsReported) {
  // x1 <= -1 and x1 >= 1.
  Eigen::MatrixXd C(2, 2);
  C << 1, 0, -1, 0;
  auto r = motif::solve_qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero(), Eigen::MatrixXd(0, 2),
                           Eigen::VectorXd(0), C, Eigen::Vector2d(-1, -1));
  EXPECT_EQ(r.status, motif::Status::Infeasible);
  // A triangle of half-planes that do not meet, and an equality outside a box.
  Eigen::MatrixXd T(3, 2);
  T << 1, 0, 0, 1, -1, -1;
  r = motif::solve_qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d(0.3, -0.2), Eigen::MatrixXd(0, 2),
                      Eigen::VectorXd(0), T, Eigen::Vector3d(0.1, 0.1, -0.3));
  EXPECT_EQ(r.status, motif::Status::Infeasible);
  Eigen::MatrixXd box(4, 2);
  box << 1, 0, -1, 0, 0, 1, 0, -1;
  r = motif::solve_qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero(), Eigen::RowVector2d(1, 1),
                      Eigen::VectorXd::Constant(1, 3.0), box, Eigen::VectorXd::Ones(4));
  EXPECT_EQ(r.status, motif::Status::Infeasible);
  // A zero row: 0 <= -1.
  r = motif::solve_qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero(), Eigen::MatrixXd(0, 2),
                      Eigen::VectorXd(0), Eigen::RowVector2d(0, 0), Eigen::VectorXd::Constant(1, -1.0));
  EXPECT_EQ(r.status, motif::Status::Infeasible);
}

TEST(Qp, IterationBudget) {
  motif::Xoshiro256 rng(5);
  const Problem p = random_problem(rng, 20, 0, 100);
  motif::QpParameters params;
  const auto full = motif::solve_qp(p.H, p.g, p.A, p.b, p.C, p.d, params);
  ASSERT_EQ(full.status, motif::Status::Converged);
  ASSERT_GT(full.iterations, 2);
  params.max_iterations = 2;
  EXPECT_EQ(motif::solve_qp(p.H, p.g, p.A, p.b, p.C, p.d, params).status, motif::Status::MaxIterations);
}

TEST(Qp, BadInputNamesTheArgument) {
  const auto message = [](auto&& f) { return motif::test::message_of(f); };
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2), none(0, 2);
  const Eigen::VectorXd z2 = Eigen::VectorXd::Zero(2), z0(0);
  EXPECT_NE(message([&] { motif::QpSolver s(Eigen::MatrixXd::Identity(2, 3)); }).find("'H'"), std::string::npos);
  Eigen::MatrixXd asym = I;
  asym(0, 1) = 0.5;
  EXPECT_NE(message([&] { motif::QpSolver s(asym); }).find("symmetric"), std::string::npos);
  EXPECT_NE(message([&] { motif::QpSolver s(-I); }).find("positive definite"), std::string::npos);
  Eigen::MatrixXd nan = I;
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { motif::QpSolver s(nan); }).find("'H'"), std::string::npos);
  motif::QpSolver s(I);
  EXPECT_NE(message([&] { s.solve(Eigen::VectorXd::Zero(3), none, z0, none, z0); }).find("'g'"), std::string::npos);
  Eigen::VectorXd gnan = z2;
  gnan(0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(message([&] { s.solve(gnan, none, z0, none, z0); }).find("'g'"), std::string::npos);
  EXPECT_NE(message([&] { s.solve(z2, Eigen::MatrixXd::Ones(1, 3), Eigen::VectorXd::Ones(1), none, z0); }).find("'A'"),
            std::string::npos);
  EXPECT_NE(message([&] { s.solve(z2, Eigen::MatrixXd::Ones(1, 2), z0, none, z0); }).find("'b'"), std::string::npos);
  EXPECT_NE(message([&] { s.solve(z2, none, z0, Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(3)); }).find("'d'"),
            std::string::npos);
  EXPECT_NE(message([&] {
              s.solve(z2, none, z0, Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(2), {}, {5});
            }).find("'warm'"),
            std::string::npos);
  motif::QpParameters bad;
  bad.tolerance = -1.0;
  EXPECT_NE(message([&] { s.solve(z2, none, z0, none, z0, bad); }).find("params.tolerance"), std::string::npos);
  motif::QpSolver empty;
  EXPECT_NE(message([&] { empty.solve(z2, none, z0, none, z0); }).find("'H'"), std::string::npos);
}

#ifdef MOTIF_HAVE_CGAL
// CGAL's exact solver: minimise x'Dx + c'x (set_d takes 2D's entries on and below the
// diagonal), rows a'x (<= or =) b, free variables.
struct CgalAnswer {
  bool feasible = false;
  double objective = 0.0;
  Eigen::VectorXd x;
};

CgalAnswer cgal_solve(const Problem& p) {
  using Program = CGAL::Quadratic_program<double>;
  Program qp(CGAL::SMALLER, false, 0.0, false, 0.0);
  const Index n = p.H.rows();
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j <= i; ++j) qp.set_d(static_cast<int>(i), static_cast<int>(j), p.H(i, j));
    qp.set_c(static_cast<int>(i), p.g(i));
  }
  int row = 0;
  for (Index i = 0; i < p.A.rows(); ++i, ++row) {
    for (Index j = 0; j < n; ++j) qp.set_a(static_cast<int>(j), row, p.A(i, j));
    qp.set_b(row, p.b(i));
    qp.set_r(row, CGAL::EQUAL);
  }
  for (Index i = 0; i < p.C.rows(); ++i, ++row) {
    for (Index j = 0; j < n; ++j) qp.set_a(static_cast<int>(j), row, p.C(i, j));
    qp.set_b(row, p.d(i));
  }
  const auto s = CGAL::solve_quadratic_program(qp, CGAL::Gmpzf());
  CgalAnswer a;
  a.feasible = !s.is_infeasible();
  if (!s.is_optimal()) return a;
  a.objective = CGAL::to_double(s.objective_value());
  a.x.resize(n);
  Index k = 0;
  for (auto it = s.variable_values_begin(); it != s.variable_values_end(); ++it) a.x(k++) = CGAL::to_double(*it);
  return a;
}

TEST(Qp, AgreesWithCgalsExactSolver) {
  motif::Xoshiro256 rng(6);
  int compared = 0, infeasible = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Index n = 2 + static_cast<Index>(rng.uniform() * 10), me = static_cast<Index>(rng.uniform() * 3);
    const Index mi = 3 + static_cast<Index>(rng.uniform() * 25);
    Problem p = random_problem(rng, n, me, mi, trial % 4 == 0 ? 1e-2 : 1.0);
    if (trial % 5 == 4) {  // make some infeasible: a constraint and its negation, shifted apart
      p.C.row(0) = -p.C.row(1);
      p.d(0) = -p.d(1) - 0.5;
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto ours = motif::solve_qp(p.H, p.g, p.A, p.b, p.C, p.d);
    const CgalAnswer exact = cgal_solve(p);
    if (!exact.feasible) {
      EXPECT_EQ(ours.status, motif::Status::Infeasible);
      ++infeasible;
      continue;
    }
    ASSERT_EQ(ours.status, motif::Status::Converged);
    // CGAL's objective is x'Dx + c'x with 2D = H: the same function.
    EXPECT_NEAR(ours.objective, exact.objective, 1e-9 * std::max(1.0, std::abs(exact.objective)));
    EXPECT_LE((ours.x - exact.x).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + exact.x.cwiseAbs().maxCoeff()));
    ++compared;
  }
  EXPECT_GE(compared, 40);
  EXPECT_GE(infeasible, 10);
}
#endif

}  // namespace
