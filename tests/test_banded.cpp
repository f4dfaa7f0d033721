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

// The recurrences as the general loop writes them, from the public factor: the carried
// solves (fixed rows up to 16, dynamic rows 1-8, bandwidths 1-3) must give the same bits, or
// STOMP's results would depend on how Dof is declared.
Eigen::MatrixXd reference_solve(const motif::BandedCholesky& chol, Eigen::MatrixXd x, bool upper) {
  const Index n = chol.size(), p = chol.bandwidth();
  Eigen::VectorXd inv(n);
  for (Index i = 0; i < n; ++i) inv(i) = 1.0 / chol.at(i, i);
  if (!upper) {
    for (Index i = 0; i < n; ++i) {
      x.col(i) *= inv(i);
      for (Index k = 1; k <= std::min(p, i); ++k) x.col(i) -= (chol.at(i, i - k) * inv(i)) * x.col(i - k);
    }
  } else {
    for (Index i = n - 1; i >= 0; --i) {
      x.col(i) *= inv(i);
      for (Index k = std::min(p, n - 1 - i); k >= 1; --k) x.col(i) -= (chol.at(i + k, i) * inv(i)) * x.col(i + k);
    }
  }
  return x;
}

template <class Rhs>
void expect_solves_match_reference(motif::Xoshiro256& g, Index rows) {
  for (Index p : {1, 2, 3, 5}) {
    const Index n = 40;
    Eigen::MatrixXd dense;
    const motif::BandedCholesky chol(random_band(n, p, g, dense));
    Rhs b(rows, n);
    for (Index i = 0; i < b.size(); ++i) b.data()[i] = g.uniform() - 0.5;
    const Eigen::MatrixXd lower_ref = reference_solve(chol, b, false), upper_ref = reference_solve(chol, b, true);
    const Eigen::MatrixXd both_ref = reference_solve(chol, lower_ref, true);
    Rhs lower = b, upper = b, both = b;
    chol.solve_lower_in_place(lower);
    chol.solve_upper_in_place(upper);
    chol.solve_in_place(both);
    EXPECT_EQ(Eigen::MatrixXd(lower), lower_ref) << "p " << p << ", rows " << rows;
    EXPECT_EQ(Eigen::MatrixXd(upper), upper_ref) << "p " << p << ", rows " << rows;
    EXPECT_EQ(Eigen::MatrixXd(both), both_ref) << "p " << p << ", rows " << rows;
    EXPECT_GT((lower_ref - Eigen::MatrixXd(b)).norm(), 0.0);  // the solve did something
  }
}

TEST(BandedCholesky, EverySolvePathMatchesTheRecurrenceBitForBit) {
  motif::Xoshiro256 g(17);
  expect_solves_match_reference<Eigen::Matrix<double, 1, Eigen::Dynamic>>(g, 1);
  expect_solves_match_reference<Eigen::Matrix<double, 2, Eigen::Dynamic>>(g, 2);
  expect_solves_match_reference<Eigen::Matrix<double, 7, Eigen::Dynamic>>(g, 7);
  expect_solves_match_reference<Eigen::Matrix<double, 16, Eigen::Dynamic>>(g, 16);
  expect_solves_match_reference<Eigen::Matrix<double, 17, Eigen::Dynamic>>(g, 17);  // general loop
  for (Index rows : {1, 2, 7, 8, 9, 12}) expect_solves_match_reference<Eigen::MatrixXd>(g, rows);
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
