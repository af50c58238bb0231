#include <gtest/gtest.h>

#include <cmath>

#include "model/ep.hpp"
#include "model/laplace.hpp"
#include "model/likelihood.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

// Three points on a line and three consistent comparisons 0 > 1 > 2, 0 > 2 with a large
// outputscale: the one-sided likelihoods make the exact posterior clearly skewed.
PreferenceData three_comparisons() {
  PreferenceData data;
  data.X.resize(3, 1);
  data.X << 0.2, 0.5, 0.8;
  data.first = {0, 1, 0};
  data.second = {1, 2, 2};
  data.outcome = {Outcome::a_better, Outcome::a_better, Outcome::a_better};
  return data;
}

// Exact posterior mean and variance of u(X) by brute-force quadrature of
// N(u | 0, K) prod_k p_k(D u) on a regular grid over +-7 prior standard deviations.
void exact_moments(const PreferenceData& data, const Kernel& k, double thr, Eigen::Vector3d& mean,
                   Eigen::Vector3d& var) {
  const Eigen::MatrixXd K = k.gram(data.X);
  const Eigen::Matrix3d Kinv = K.inverse();
  const int n = 141;
  const double L = 7.0 * std::sqrt(k.outputscale), h = 2 * L / (n - 1);
  double Z = 0;
  Eigen::Vector3d s1 = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d u;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c) {
        u << -L + a * h, -L + b * h, -L + c * h;
        double lw = -0.5 * u.dot(Kinv * u);
        for (int i = 0; i < 3; ++i)
          lw += comparison_log_lik(data.outcome[i], u[data.first[i]] - u[data.second[i]], thr,
                                   kProbitScale)
                    .log_p;
        const double w = std::exp(lw);
        Z += w;
        s1 += w * u;
        s2 += w * u.cwiseAbs2();
      }
  mean = s1 / Z;
  var = s2 / Z - mean.cwiseAbs2();
}

TEST(PreferencePosterior, LaplaceAndEpMeansAgreeWithBruteForceIntegral) {
  const PreferenceData data = three_comparisons();
  const Kernel k{KernelType::se, Eigen::VectorXd::Constant(1, 0.3), 9.0};
  const double thr = 0.5;
  Eigen::Vector3d mean, var;
  exact_moments(data, k, thr, mean, var);
  const LaplaceFit la = fit_laplace(data, k, thr);
  const EpFit ep = fit_ep(data, k, thr);
  ASSERT_TRUE(ep.result.converged);
  double la_err = 0, ep_err = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::VectorXd x = data.X.row(i).transpose();
    const double sd = std::sqrt(var[i]);
    la_err = std::max(la_err, std::abs(la.posterior.mean(x) - mean[i]) / sd);
    ep_err = std::max(ep_err, std::abs(ep.posterior.mean(x) - mean[i]) / sd);
    // EP matches the second moment too (it is moment matching on each site).
    EXPECT_NEAR(ep.posterior.at(x, false).var, var[i], 0.05 * var[i]);
  }
  // Tolerances, in posterior standard deviations. EP matches each site's moments, and its mean
  // error on probit GPs is known to be tiny (Kuss & Rasmussen 2005; measured here 3e-4 sd). The
  // Laplace mean is the mode of a skewed posterior: measured 0.22 sd here, the known bias that
  // motivates the skew-GP methods; 0.30 bounds it without hiding a broken fit (a wrong MAP is off
  // by whole standard deviations). The quadrature itself is accurate to far below 1e-3 sd.
  EXPECT_LT(ep_err, 0.02) << "EP max error / sd";
  EXPECT_LT(la_err, 0.30) << "Laplace max error / sd";
  EXPECT_LT(ep_err, la_err);
  RecordProperty("ep_error_sd", std::to_string(ep_err));
  RecordProperty("laplace_error_sd", std::to_string(la_err));
  std::printf("max |mean - exact| / sd: EP %.4f, Laplace %.4f\n", ep_err, la_err);
}

TEST(PreferencePosterior, EpWithTiesConvergesAndRanksLikeLaplace) {
  PreferenceData data;
  data.X.resize(4, 2);
  data.X << 0.1, 0.2, 0.4, 0.9, 0.8, 0.3, 0.6, 0.6;
  data.first = {0, 1, 2, 3, 0};
  data.second = {1, 2, 3, 0, 2};
  data.outcome = {Outcome::a_better, Outcome::tie, Outcome::b_better, Outcome::b_better,
                  Outcome::a_better};
  const Kernel k{KernelType::matern52, Eigen::Vector2d(0.4, 0.4), 2.0};
  const EpFit ep = fit_ep(data, k, 0.5);
  const LaplaceFit la = fit_laplace(data, k, 0.5);
  ASSERT_TRUE(ep.result.converged);
  // Point 0 won every comparison it took part in: both models rank it first.
  int best_ep = 0, best_la = 0;
  for (int i = 1; i < 4; ++i) {
    if (ep.posterior.mean(data.X.row(i).transpose()) >
        ep.posterior.mean(data.X.row(best_ep).transpose()))
      best_ep = i;
    if (la.posterior.mean(data.X.row(i).transpose()) >
        la.posterior.mean(data.X.row(best_la).transpose()))
      best_la = i;
  }
  EXPECT_EQ(best_ep, 0);
  EXPECT_EQ(best_la, 0);
}

// Monte Carlo evidence E_{Delta ~ N(0, M)} prod_k P(outcome_k | Delta_k).
double mc_log_evidence(const Eigen::MatrixXd& M, const std::vector<Outcome>& o, double thr, int n) {
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  const Eigen::MatrixXd L = llt.matrixL();
  Rng rng(5);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd z(M.rows());
    for (Eigen::Index j = 0; j < z.size(); ++j) z[j] = rng.normal();
    const Eigen::VectorXd d = L * z;
    double lp = 0;
    for (Eigen::Index k = 0; k < d.size(); ++k)
      lp += comparison_log_lik(o[k], d[k], thr, kProbitScale).log_p;
    sum += std::exp(lp);
  }
  return std::log(sum / n);
}

// EP's log evidence (GPML 3.65) chooses the outputscale (model/outputscale_selection.hpp). With one
// comparison EP is exact; with three correlated ones it is within Monte Carlo error of the truth
// at every scale, the confident ones included, where Laplace's is not.
TEST(EpEvidence, OneComparisonIsExactAndSeveralAreCloseToMonteCarlo) {
  Eigen::MatrixXd M1(1, 1);
  M1 << 3.0;
  const EpResult one = ep_delta(M1, {Outcome::a_better}, 0.5);
  EXPECT_NEAR(one.log_evidence, normal_log_cdf(-0.5 / std::sqrt(2.0 + 3.0)), 1e-8);
  for (double scale : {1.0, 10.0, 100.0, 1e4}) {  // 1e4: near the top of the outputscale grid
    Eigen::MatrixXd A(3, 3);
    A << 1.0, 0.6, 0.3, 0.6, 1.0, 0.5, 0.3, 0.5, 1.0;
    const Eigen::MatrixXd M = scale * A;
    const std::vector<Outcome> o{Outcome::a_better, Outcome::b_better, Outcome::a_better};
    const EpResult r = ep_delta(M, o, 0.0);
    const double mc = mc_log_evidence(M, o, 0.0, 400000);
    EXPECT_NEAR(r.log_evidence, mc, 0.02) << scale;
    if (scale == 100.0) {
      const double laplace = laplace_delta(M, o, 0.0, Eigen::VectorXd(), nullptr).log_evidence;
      EXPECT_GT(std::abs(laplace - mc), 10 * std::abs(r.log_evidence - mc));
    }
  }
}
}  // namespace
}  // namespace prefpush::engine
