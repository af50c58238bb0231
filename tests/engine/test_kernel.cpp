#include <gtest/gtest.h>

#include "kernel/kernel.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

Eigen::MatrixXd random_points(int n, int d, Rng& rng) {
  Eigen::MatrixXd X(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) X(i, j) = rng.uniform();
  return X;
}

class KernelTest : public ::testing::TestWithParam<KernelType> {};

TEST_P(KernelTest, CrossMatchesPointwiseAndIsPositiveDefinite) {
  Rng rng(1);
  Kernel k{GetParam(), Eigen::Vector3d(0.3, 0.7, 1.2), 1.7};
  const Eigen::MatrixXd X = random_points(12, 3, rng);
  const Eigen::MatrixXd K = k.gram(X);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      EXPECT_NEAR(K(i, j), k(X.row(i).transpose(), X.row(j).transpose()), 1e-12);
  EXPECT_NEAR(K(0, 0), 1.7, 1e-14);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

TEST_P(KernelTest, InputGradientMatchesFiniteDifferences) {
  Rng rng(2);
  Kernel k{GetParam(), Eigen::Vector3d(0.3, 0.7, 1.2), 1.7};
  const Eigen::MatrixXd Y = random_points(5, 3, rng);
  const Eigen::VectorXd x = random_points(1, 3, rng).row(0).transpose();
  const Eigen::MatrixXd G = k.grad_x(x, Y);
  const double h = 1e-6;
  for (int j = 0; j < 5; ++j)
    for (int d = 0; d < 3; ++d) {
      Eigen::VectorXd xp = x, xm = x;
      xp[d] += h;
      xm[d] -= h;
      const double fd = (k(xp, Y.row(j).transpose()) - k(xm, Y.row(j).transpose())) / (2 * h);
      EXPECT_NEAR(G(d, j), fd, 1e-7);
    }
  // At a training point the gradient is zero (stationary kernel, smooth at r = 0).
  EXPECT_LT(k.grad_x(Y.row(0).transpose(), Y.topRows(1)).norm(), 1e-12);
}

TEST_P(KernelTest, LengthscaleGradientMatchesFiniteDifferences) {
  Rng rng(3);
  Kernel k{GetParam(), Eigen::Vector2d(0.4, 0.9), 0.8};
  const Eigen::MatrixXd X = random_points(6, 2, rng);
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    Kernel kp = k, km = k;
    kp.lengthscales[j] *= std::exp(h);
    km.lengthscales[j] *= std::exp(-h);
    const Eigen::MatrixXd fd = (kp.gram(X) - km.gram(X)) / (2 * h);
    EXPECT_LT((k.gram_dlog_lengthscale(X, j) - fd).cwiseAbs().maxCoeff(), 1e-7);
  }
}

INSTANTIATE_TEST_SUITE_P(BothKernels, KernelTest,
                         ::testing::Values(KernelType::se, KernelType::matern52));

TEST(KernelTest, MaternClosedFormAtKnownDistance) {
  Kernel k{KernelType::matern52, Eigen::VectorXd::Constant(1, 0.5), 2.0};
  Eigen::VectorXd a(1), b(1);
  a << 0.0;
  b << 0.5;  // r = 1
  EXPECT_NEAR(k(a, b), 2.0 * (1 + std::sqrt(5.0) + 5.0 / 3.0) * std::exp(-std::sqrt(5.0)), 1e-14);
}

}  // namespace
}  // namespace prefpush::engine
