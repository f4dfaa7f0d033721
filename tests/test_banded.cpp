#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <motif/core/random.hpp>
#include <motif/smoothing/banded.hpp>

using motif::Index;

namespace {
// A random SPD band matrix: diagonally dominant with half-bandwidth p.
Eigen::MatrixXd random_band(Index n, Index p, motif::Xoshiro256& g, Eigen::MatrixXd& dense) {
  dense = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index k = 1; k <= std::min(p, i); ++k) dense(i, i - k) = dense(i - k, i) = g.uniform() - 0.5;
  for (Index i = 0; i < n; ++i) dense(i, i) = 1.0 + dense.row(i).cwiseAbs().sum() + g.uniform();
  Eigen::MatrixXd band = Eigen::MatrixXd::Zero(p + 1, n);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k <= std::min(p, i); ++k) band(k, i) = dense(i, i - k);
  return band;
}
}  // namespace

TEST(BandedCholesky, MatchesDenseFactorAndSolves) {
  motif::Xoshiro256 g(5);
  for (Index p : {1, 2, 3, 5}) {
    const Index n = 30;
    Eigen::MatrixXd dense;
    const Eigen::MatrixXd band = random_band(n, p, g, dense);
    motif::BandedCholesky chol(band);
    const Eigen::MatrixXd l = dense.llt().matrixL();
    for (Index i = 0; i < n; ++i)
      for (Index j = std::max<Index>(0, i - p); j <= i; ++j) EXPECT_NEAR(chol.at(i, j), l(i, j), 1e-12);

    Eigen::MatrixXd b(3, n);
    for (Index i = 0; i < b.size(); ++i) b.data()[i] = g.uniform() - 0.5;
    Eigen::MatrixXd x = b;
    chol.solve_in_place(x);
    EXPECT_TRUE((x * dense).isApprox(b, 1e-10));  // rows are right-hand sides: x R = b
    Eigen::MatrixXd y = b;
    chol.solve_lower_in_place(y);
    EXPECT_TRUE((y * l.transpose()).isApprox(b, 1e-10));
    Eigen::MatrixXd z = b;
    chol.solve_upper_in_place(z);
    EXPECT_TRUE((z * l).isApprox(b, 1e-10));
  }
}

// Fixed-row right-hand sides take the register-carried solves (bandwidths 1-3), dynamic
// ones the general loop: the two must agree bit for bit, or STOMP's results would depend
// on whether Dof is known at compile time.
template <int Rows>
void expect_carried_solves_match_general(motif::Xoshiro256& g) {
  for (Index p : {1, 2, 3, 5}) {
    const Index n = 40;
    Eigen::MatrixXd dense;
    const motif::BandedCholesky chol(random_band(n, p, g, dense));
    Eigen::Matrix<double, Rows, Eigen::Dynamic> fixed(Rows, n);
    for (Index i = 0; i < fixed.size(); ++i) fixed.data()[i] = g.uniform() - 0.5;
    const Eigen::MatrixXd b = fixed;
    auto lower = fixed, upper = fixed, both = fixed;
    Eigen::MatrixXd lower_d = b, upper_d = b, both_d = b;
    chol.solve_lower_in_place(lower), chol.solve_lower_in_place(lower_d);
    chol.solve_upper_in_place(upper), chol.solve_upper_in_place(upper_d);
    chol.solve_in_place(both), chol.solve_in_place(both_d);
    EXPECT_EQ(Eigen::MatrixXd(lower), lower_d) << "p " << p << ", rows " << Rows;
    EXPECT_EQ(Eigen::MatrixXd(upper), upper_d) << "p " << p << ", rows " << Rows;
    EXPECT_EQ(Eigen::MatrixXd(both), both_d) << "p " << p << ", rows " << Rows;
    EXPECT_GT((Eigen::MatrixXd(lower) - b).norm(), 0.0);  // the solve did something
  }
}

TEST(BandedCholesky, CarriedSolvesMatchTheGeneralLoopBitForBit) {
  motif::Xoshiro256 g(17);
  expect_carried_solves_match_general<1>(g);
  expect_carried_solves_match_general<2>(g);
  expect_carried_solves_match_general<7>(g);
  expect_carried_solves_match_general<16>(g);
}

TEST(BandedCholesky, RejectsIndefinite) {
  Eigen::MatrixXd band(2, 3);
  band << 1, 1, 1, 0, 2, 0;  // R(1,0) = 2 > sqrt(R00 R11)
  EXPECT_THROW(motif::BandedCholesky{band}, std::invalid_argument);
}

// The inverse's band and the log-determinant against a dense inverse and LLT (CIOC's
// likelihood needs both, irl/cioc.hpp).
TEST(BandedCholesky, InverseBandAndLogDeterminantMatchDense) {
  motif::Xoshiro256 g(9);
  for (Index p : {0, 1, 4, 20}) {
    const Index n = 45;
    Eigen::MatrixXd dense;
    const Eigen::MatrixXd band = random_band(n, p, g, dense);
    const motif::BandedCholesky chol(band);
    const Eigen::MatrixXd inv = dense.llt().solve(Eigen::MatrixXd::Identity(n, n));
    const Eigen::MatrixXd z = chol.inverse_band();
    ASSERT_EQ(z.rows(), p + 1);
    for (Index i = 0; i < n; ++i)
      for (Index k = 0; k <= std::min(p, i); ++k)
        EXPECT_NEAR(z(k, i), inv(i, i - k), 1e-12) << p << " " << i << " " << k;
    const Eigen::MatrixXd l = dense.llt().matrixL();
    EXPECT_NEAR(chol.log_determinant(), 2.0 * l.diagonal().array().log().sum(), 1e-10);
  }
}

TEST(BandedCholesky, TryFactorReportsIndefiniteWithoutThrowing) {
  Eigen::MatrixXd band(2, 3);
  band << 1, 1, 1, 0, 2, 0;
  motif::BandedCholesky chol;
  EXPECT_FALSE(chol.try_factor(band));
  band << 3, 3, 3, 0, 1, 0;
  EXPECT_TRUE(chol.try_factor(band));
}
