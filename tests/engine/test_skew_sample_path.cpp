// Random-Fourier-feature prior draws and pathwise-conditioned sample paths (Wilson et al. 2020).
// Over fresh feature draws both are exact in mean and covariance (see sample_path.hpp), so every
// check is a Monte-Carlo comparison with standard errors from the sample: |estimate - exact| <=
// 4.5 SE with SE = sd(product or value) / sqrt(N).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kernel/kernel.hpp"
#include "model/duel_space.hpp"
#include "model/sample_path.hpp"
#include "model/skew_posterior.hpp"
#include "rng.hpp"
#include "test_skew_stats.hpp"

namespace prefpush::engine {
namespace {

Eigen::MatrixXd test_points() {
  Eigen::MatrixXd X(4, 2);
  X << 0.2, 0.3,  // a training point of four_duels()
      0.25, 0.35, 0.6, 0.4, 0.95, 0.9;
  return X;
}

// Estimates E[(a_i - mu_i)(a_j - mu_j)] from rows of samples with known mean mu and compares with
// the exact covariance, entry by entry.
void expect_covariance(const Eigen::MatrixXd& samples, const Eigen::VectorXd& mu,
                       const Eigen::MatrixXd& exact, const std::string& what) {
  const double N = static_cast<double>(samples.rows());
  const Eigen::MatrixXd C = samples.rowwise() - mu.transpose();
  for (Eigen::Index i = 0; i < C.cols(); ++i) {
    const double se_mean = std::sqrt((C.col(i).array().square().mean()) / N);
    EXPECT_NEAR(C.col(i).mean(), 0.0, skew_test::kZ * se_mean) << what << ": mean at point " << i;
    for (Eigen::Index j = 0; j <= i; ++j) {
      const Eigen::ArrayXd p = C.col(i).array() * C.col(j).array();
      const double est = p.mean();
      const double se = std::sqrt((p - est).square().mean() / N);
      EXPECT_NEAR(est, exact(i, j), skew_test::kZ * se)
          << what << ": cov(" << i << ", " << j << ")";
    }
  }
}

TEST(RandomFourierFeatures, PriorCovarianceMatchesKernelForBothKernels) {
  const Eigen::MatrixXd X = test_points();
  for (KernelType type : {KernelType::se, KernelType::matern52}) {
    const Kernel k{type, Eigen::Vector2d(0.2, 0.5), 1.7};
    const DuelSpace prior(k, Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 2), {}, 0.1);
    Rng rng(type == KernelType::se ? 1 : 2);
    const int N = 40000;
    Eigen::MatrixXd u(N, X.rows());
    for (int n = 0; n < N; ++n) {
      const SamplePaths p(prior, Eigen::MatrixXd(1, 0), 16, rng);
      u.row(n) = p.prior_values(X).col(0).transpose();
    }
    expect_covariance(u, Eigen::VectorXd::Zero(X.rows()), k.gram(X),
                      type == KernelType::se ? "SE" : "Matern52");
  }
}

TEST(RandomFourierFeatures, OneSharedDrawOfManyFeaturesApproximatesTheKernel) {
  // One draw of M features: phi(x).phi(y) -> k(x, y) with error sd <= outputscale / sqrt(M),
  // estimated through S weight vectors sharing the features (error sd <= outputscale
  // sqrt(2 / S)). Checks the batch code path; the spectral densities themselves are checked by
  // the fresh-feature test above.
  const Eigen::MatrixXd X = test_points();
  const int M = 2000, S = 2000;
  for (KernelType type : {KernelType::se, KernelType::matern52}) {
    const Kernel k{type, Eigen::Vector2d(0.2, 0.5), 1.0};
    const DuelSpace prior(k, Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 2), {}, 0.1);
    Rng rng(3);
    const SamplePaths p(prior, Eigen::MatrixXd(S, 0), M, rng);
    const Eigen::MatrixXd u = p.prior_values(X).transpose();  // S x 4
    const Eigen::MatrixXd cov = u.transpose() * u / static_cast<double>(S);
    const double tol = skew_test::kZ * std::sqrt(1.0 / M + 2.0 / S);
    EXPECT_LT((cov - k.gram(X)).cwiseAbs().maxCoeff(), tol);
  }
}

TEST(SamplePaths, PathwiseConditionedPathsHaveTheConditionalMoments) {
  const DuelSpace s = skew_test::four_duels();
  const Eigen::RowVector4d v(1.3, -0.8, 0.2, -1.9);  // a feasible value of v
  const Eigen::MatrixXd X = test_points();
  const ConditionalPosterior post(s, v);
  const Eigen::VectorXd mean = post.mean(X).col(0);
  const Eigen::MatrixXd cov = post.covariance(X);
  Rng rng(4);
  const int N = 40000;
  Eigen::MatrixXd u(N, X.rows());
  for (int n = 0; n < N; ++n) {
    const SamplePaths p(s, v, 16, rng);  // fresh features per path: exact moments
    u.row(n) = p.values(X).col(0).transpose();
  }
  expect_covariance(u, mean, cov, "pathwise, independent features");
  // At a training point the latent variance is smaller than the prior's but not zero (noise).
  EXPECT_LT(cov(0, 0), 0.9 * s.kernel().outputscale);
  EXPECT_GT(cov(0, 0), 0.05);
}

TEST(SamplePaths, SharedFeaturePathsHaveTheConditionalMean) {
  // Given the features, the prior part and its correction have mean zero, so the mean over paths
  // of one object is still exact (the covariance carries the O(1/sqrt M) kernel error).
  const DuelSpace s = skew_test::contradictory_duels();
  const Eigen::RowVector3d v(-1.0, 2.0, 0.5);
  const Eigen::MatrixXd X = test_points();
  const ConditionalPosterior post(s, v);
  Rng rng(5);
  const int S = 20000;
  const SamplePaths p(s, v.replicate(S, 1), 500, rng);
  const Eigen::MatrixXd u = p.values(X).transpose();  // S x 4
  const Eigen::VectorXd mean = post.mean(X).col(0);
  const Eigen::VectorXd var = post.variance(X);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const double se = std::sqrt(var[i] / S) * 1.2;  // 20 % allowance for the kernel error
    EXPECT_NEAR(u.col(i).mean(), mean[i], skew_test::kZ * se) << "point " << i;
  }
}

TEST(SamplePaths, ValueAndGradientAreConsistentAndMatchFiniteDifferences) {
  for (const DuelSpace& s : {skew_test::four_duels(), skew_test::contradictory_duels()}) {
    Rng rng(6);
    const int t = s.comparisons();
    Eigen::MatrixXd V(3, t);
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < t; ++i) V(r, i) = 0.3 * (r + 1) * (i % 2 ? 1.0 : -1.0);
    const SamplePaths p(s, V, 300, rng);
    EXPECT_EQ(p.paths(), 3);
    EXPECT_EQ(p.features(), 300);
    const Eigen::MatrixXd X = test_points();
    const Eigen::MatrixXd all = p.values(X);
    for (Eigen::Index j = 0; j < X.rows(); ++j) {
      const Eigen::VectorXd x = X.row(j).transpose();
      Eigen::MatrixXd G;
      const Eigen::VectorXd val = p.value_and_gradient(x, G);
      EXPECT_LT((val - all.row(j).transpose()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((p.value(x) - val).cwiseAbs().maxCoeff(), 1e-12);
      ASSERT_EQ(G.rows(), 2);
      ASSERT_EQ(G.cols(), 3);
      const double h = 1e-6;
      for (int d = 0; d < 2; ++d) {
        Eigen::VectorXd xp = x, xm = x;
        xp[d] += h;
        xm[d] -= h;
        const Eigen::VectorXd fd = (p.value(xp) - p.value(xm)) / (2 * h);
        // Central differences: error ~ h^2 |u'''| + eps |u| / h ~ 1e-8 for these paths.
        EXPECT_LT((G.row(d).transpose() - fd).cwiseAbs().maxCoeff(), 1e-5 * (1 + fd.norm()));
      }
    }
  }
}

TEST(SamplePaths, RejectsInvalidArguments) {
  const DuelSpace s = skew_test::four_duels();
  Rng rng(1);
  EXPECT_THROW(SamplePaths(s, Eigen::MatrixXd::Zero(1, 4), 0, rng), std::invalid_argument);
  EXPECT_THROW(SamplePaths(s, Eigen::MatrixXd::Zero(1, 3), 10, rng), std::invalid_argument);
}

}  // namespace
}  // namespace prefpush::engine
