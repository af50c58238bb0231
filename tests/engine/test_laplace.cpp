#include <gtest/gtest.h>

#include <cmath>

#include "model/delta_space.hpp"
#include "model/laplace.hpp"
#include "model/likelihood.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

// Random comparisons on n random points in d dimensions, outcomes from a hidden utility with noise.
PreferenceData random_data(int n, int m, int d, std::uint64_t seed, bool ties = true) {
  Rng rng(seed);
  PreferenceData data;
  data.X.resize(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) data.X(i, j) = rng.uniform();
  auto u = [&](int i) { return std::sin(3 * data.X(i, 0)) + data.X.row(i).sum(); };
  for (int k = 0; k < m; ++k) {
    const int a = static_cast<int>(rng.below(n));
    int b = static_cast<int>(rng.below(n - 1));
    if (b >= a) ++b;
    const double diff = u(a) - u(b) + 0.3 * rng.normal();
    data.first.push_back(a);
    data.second.push_back(b);
    data.outcome.push_back(ties && std::abs(diff) < 0.1
                               ? Outcome::tie
                               : (diff > 0 ? Outcome::a_better : Outcome::b_better));
  }
  return data;
}

TEST(LaplaceGP, MapSatisfiesStationarityInFunctionSpace) {
  const PreferenceData data = random_data(15, 25, 2, 11);
  const Kernel k{KernelType::se, Eigen::Vector2d(0.3, 0.5), 3.0};
  const LaplaceFit fit = fit_laplace(data, k, 0.5);
  ASSERT_TRUE(fit.result.converged);
  // Function-space MAP u = K P' beta (P: D of the distinct pairs, whose coordinates beta has)
  // must satisfy K^-1 u = D' grad log p(D u), D of the votes.
  const Eigen::MatrixXd K = k.gram(data.X);
  const Eigen::MatrixXd D = data.difference_matrix();
  const DifferenceSites sites = difference_sites(data);
  ASSERT_FALSE(sites.pair.empty());  // the data repeat a pair: beta lives on the pairs
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(sites.pairs(), data.points());
  for (int j = 0; j < sites.pairs(); ++j) P(j, sites.first[j]) = 1, P(j, sites.second[j]) = -1;
  const Eigen::VectorXd u = K * P.transpose() * fit.result.beta;
  const Eigen::VectorXd Du = D * u;
  Eigen::VectorXd g(data.comparisons());
  for (int i = 0; i < data.comparisons(); ++i)
    g[i] = comparison_log_lik(data.outcome[i], Du[i], 0.5, kProbitScale).d1;
  const Eigen::VectorXd kinv_u = K.ldlt().solve(u);
  EXPECT_LT((kinv_u - D.transpose() * g).norm(), 1e-6 * (1 + g.norm()));
  // And the posterior mean at the training points is that MAP.
  for (int i = 0; i < data.points(); ++i)
    EXPECT_NEAR(fit.posterior.mean(data.X.row(i).transpose()), u[i], 1e-9);
}

TEST(LaplaceGP, WarmStartReachesTheSameMap) {
  const PreferenceData data = random_data(20, 30, 3, 12);
  const Kernel k{KernelType::matern52, Eigen::Vector3d(0.4, 0.5, 0.6), 2.0};
  const LaplaceFit cold = fit_laplace(data, k, 0.5);
  const LaplaceFit warm = fit_laplace(data, k, 0.5, cold.result.beta.head(20));
  ASSERT_TRUE(warm.result.converged);
  EXPECT_LT((cold.result.delta - warm.result.delta).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LE(warm.result.iterations, cold.result.iterations);
}

TEST(LaplaceGP, ConvergesOnConfidentAndContradictoryData) {
  // Repeated contradictory votes and a huge outputscale: Newton needs the line search here.
  PreferenceData data;
  data.X.resize(3, 1);
  data.X << 0.1, 0.5, 0.9;
  for (int r = 0; r < 10; ++r) {
    data.first.push_back(0), data.second.push_back(1), data.outcome.push_back(Outcome::a_better);
    data.first.push_back(1), data.second.push_back(2), data.outcome.push_back(Outcome::a_better);
    data.first.push_back(2), data.second.push_back(0), data.outcome.push_back(Outcome::a_better);
  }
  const Kernel k{KernelType::se, Eigen::VectorXd::Constant(1, 0.2), 400.0};
  const LaplaceFit fit = fit_laplace(data, k, 0.5);
  EXPECT_TRUE(fit.result.converged);
  EXPECT_TRUE(std::isfinite(fit.result.log_evidence));
  EXPECT_TRUE(fit.result.delta.allFinite());
}

TEST(LaplaceGP, EvidenceGradientMatchesFiniteDifferences) {
  const PreferenceData data = random_data(12, 20, 2, 13);
  for (KernelType type : {KernelType::se, KernelType::matern52}) {
    const Kernel k{type, Eigen::Vector2d(0.35, 0.6), 2.5};
    const LaplaceFit fit = fit_laplace(data, k, 0.5, {}, true);
    Eigen::VectorXd theta(3);
    theta << std::log(0.35), std::log(0.6), std::log(2.5);
    const double h = 1e-5;
    for (int j = 0; j < 3; ++j) {
      Eigen::VectorXd tp = theta, tm = theta;
      tp[j] += h;
      tm[j] -= h;
      auto ev = [&](const Eigen::VectorXd& t) {
        const Kernel kk{type, t.head(2).array().exp(), std::exp(t[2])};
        return fit_laplace(data, kk, 0.5).result.log_evidence;
      };
      const double fd = (ev(tp) - ev(tm)) / (2 * h);
      EXPECT_NEAR(fit.result.gradient[j], fd, 1e-5 * (1 + std::abs(fd))) << "theta " << j;
    }
  }
}

TEST(LaplaceGP, PredictiveGradientsMatchFiniteDifferences) {
  const PreferenceData data = random_data(10, 15, 2, 14);
  const Kernel k{KernelType::se, Eigen::Vector2d(0.3, 0.4), 2.0};
  const LaplaceFit fit = fit_laplace(data, k, 0.5);
  const Eigen::Vector2d x1(0.31, 0.72), x2(0.8, 0.15);
  const PairPosterior p = fit.posterior.pair(x1, x2, true);
  const double h = 1e-6;
  for (int d = 0; d < 2; ++d) {
    Eigen::Vector2d a = x1, b = x1;
    a[d] += h;
    b[d] -= h;
    const PairPosterior pa = fit.posterior.pair(a, x2, false),
                        pb = fit.posterior.pair(b, x2, false);
    EXPECT_NEAR(p.dmean1[d], (pa.mean1 - pb.mean1) / (2 * h), 1e-6);
    EXPECT_NEAR(p.dvar1[d], (pa.var1 - pb.var1) / (2 * h), 1e-6);
    EXPECT_NEAR(p.dcov_dx1[d], (pa.cov - pb.cov) / (2 * h), 1e-6);
    Eigen::Vector2d c = x2, e = x2;
    c[d] += h;
    e[d] -= h;
    const PairPosterior pc = fit.posterior.pair(x1, c, false),
                        pe = fit.posterior.pair(x1, e, false);
    EXPECT_NEAR(p.dmean2[d], (pc.mean2 - pe.mean2) / (2 * h), 1e-6);
    EXPECT_NEAR(p.dvar2[d], (pc.var2 - pe.var2) / (2 * h), 1e-6);
    EXPECT_NEAR(p.dcov_dx2[d], (pc.cov - pe.cov) / (2 * h), 1e-6);
  }
  // The pair covariance agrees with the joint covariance matrix.
  Eigen::MatrixXd U(2, 2);
  U.row(0) = x1.transpose();
  U.row(1) = x2.transpose();
  const Eigen::MatrixXd C = fit.posterior.covariance(U);
  EXPECT_NEAR(C(0, 1), p.cov, 1e-12);
  EXPECT_NEAR(C(0, 0), p.var1, 1e-12);
}

}  // namespace
}  // namespace prefpush::engine

namespace prefpush::engine {
namespace {

TEST(PreferenceData, NearDuplicatesAreConsolidatedAndTheCallersLogIsUntouched) {
  Space s;
  s.params = {{"a", 0, 10, ""}, {"b", -1, 1, ""}};
  std::vector<Comparison> log;
  const Eigen::Vector2d inc(5.0, 0.0), near(5.0 + 1e-5, 0.0), other(1.0, 0.5), far(9.0, -0.5);
  log.push_back({inc, other, Outcome::a_better});
  log.push_back({near, far, Outcome::a_better});  // the incumbent again, re-entered with rounding
  log.push_back({far, far, Outcome::tie});        // a point against itself: no information
  const std::vector<Comparison> copy = log;
  const PreferenceData d = make_preference_data(log, s);
  EXPECT_EQ(d.points(), 3);
  EXPECT_EQ(d.comparisons(), 2);
  EXPECT_EQ(d.first[0], d.first[1]);  // both comparisons refer to the same incumbent
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i].a, copy[i].a);
    EXPECT_EQ(log[i].b, copy[i].b);
  }
}

TEST(DeltaSpace, CholeskyEscalatesJitterOnASingularMatrix) {
  // Rank one: plain Cholesky fails; a relative jitter makes it positive definite.
  const Eigen::Vector3d v(1.0, 2.0, 3.0);
  const Eigen::MatrixXd A = v * v.transpose();
  Eigen::LLT<Eigen::MatrixXd> llt;
  double jitter = -1;
  ASSERT_TRUE(robust_cholesky(A, llt, &jitter));
  EXPECT_GT(jitter, 0.0);
  EXPECT_LT(jitter, 1e-3 * A.diagonal().mean());
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(3, 3) * 2.0;
  ASSERT_TRUE(robust_cholesky(B, llt, &jitter));
  EXPECT_EQ(jitter, 0.0);
}

}  // namespace
}  // namespace prefpush::engine
