#include <gtest/gtest.h>

#include <motif/smoothing/control_cost.hpp>
#include <motif/smoothing/sampler.hpp>

using motif::Index;

// The sample covariance of the smooth noise approaches sigma^2 R^{-1} (fixed seed).
TEST(Sampler, CovarianceIsSigmaSquaredRInverse) {
  const Index n = 12;
  Eigen::Vector2d s(0, 0), g(1, 1);
  motif::ControlCost<2> cc(s, g, n, 1.0 / (n + 1), motif::Smoothness{0, 1, 0});
  const Eigen::Vector2d sigma(0.5, 2.0);
  const Eigen::MatrixXd rinv = cc.dense().inverse();
  const int samples = 200000;
  Eigen::MatrixXd cov0 = Eigen::MatrixXd::Zero(n, n), cov1 = cov0;
  Eigen::Matrix<double, 2, Eigen::Dynamic> eps(2, n);
  motif::Xoshiro256 gen(11);
  for (int k = 0; k < samples; ++k) {
    motif::sample_smooth_noise(cc.cholesky(), sigma, gen, eps);
    cov0 += eps.row(0).transpose() * eps.row(0);
    cov1 += eps.row(1).transpose() * eps.row(1);
  }
  cov0 /= samples;
  cov1 /= samples;
  const double scale = rinv.cwiseAbs().maxCoeff();
  EXPECT_LT((cov0 - 0.25 * rinv).cwiseAbs().maxCoeff(), 0.02 * 0.25 * scale);
  EXPECT_LT((cov1 - 4.0 * rinv).cwiseAbs().maxCoeff(), 0.02 * 4.0 * scale);
}

// Same generator state, same noise; the draw order is column-major for any Dof.
TEST(Sampler, FixedAndDynamicDofDrawTheSameNoise) {
  Eigen::Vector3d s(0, 0, 0), g(1, 1, 1);
  motif::ControlCost<3> fixed(s, g, 20, 0.05, {});
  motif::ControlCost<Eigen::Dynamic> dynamic(Eigen::VectorXd(s), Eigen::VectorXd(g), 20, 0.05, {});
  Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, 20);
  Eigen::MatrixXd b(3, 20);
  motif::Xoshiro256 ga(3), gb(3);
  motif::sample_smooth_noise(fixed.cholesky(), Eigen::Vector3d::Constant(0.7), ga, a);
  motif::sample_smooth_noise(dynamic.cholesky(), Eigen::VectorXd::Constant(3, 0.7), gb, b);
  EXPECT_EQ(Eigen::MatrixXd(a), b);
}

// A strided block (rows of a larger matrix) gets the same numbers in the same order as a
// plain matrix: the pairing of draws follows the column-major index, not the storage.
TEST(Sampler, StridedBlockDrawsTheSameNoiseAsAPlainMatrix) {
  Eigen::Vector3d s(0, 0, 0), g(1, 1, 1);
  motif::ControlCost<3> cc(s, g, 21, 0.05, {});
  Eigen::Matrix<double, 3, Eigen::Dynamic> plain(3, 21);
  Eigen::MatrixXd big = Eigen::MatrixXd::Constant(5, 21, -7.0);
  auto block = big.middleRows(1, 3);
  motif::Xoshiro256 ga(8), gb(8);
  motif::sample_smooth_noise(cc.cholesky(), Eigen::Vector3d(0.5, 1.0, 2.0), ga, plain);
  motif::sample_smooth_noise(cc.cholesky(), Eigen::Vector3d(0.5, 1.0, 2.0), gb, block);
  EXPECT_EQ(Eigen::MatrixXd(plain), Eigen::MatrixXd(block));
  EXPECT_TRUE((big.row(0).array() == -7.0).all() && (big.row(4).array() == -7.0).all());
  EXPECT_EQ(ga(), gb());
  // Row-major storage (3 x 3 here, so its outer stride equals the row count) too.
  motif::ControlCost<3> square(s, g, 3, 0.25, {});
  Eigen::Matrix3d col_major;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> row_major;
  motif::Xoshiro256 gc(9), gd(9);
  motif::sample_smooth_noise(square.cholesky(), Eigen::Vector3d::Ones(), gc, col_major);
  motif::sample_smooth_noise(square.cholesky(), Eigen::Vector3d::Ones(), gd, row_major);
  EXPECT_EQ(col_major, Eigen::Matrix3d(row_major));
}
