// The non-negative ordinal probit fit of the linear cost (issue 12, item 2): its gradient against
// finite differences, recovery of known weights from votes drawn from that very model, and its
// optimum against a brute-force grid of the likelihood.
#include <gtest/gtest.h>

#include <cmath>

#include "math/normal.hpp"
#include "model/probit_regression.hpp"
#include "rng.hpp"

using namespace prefpush;
using namespace prefpush::engine;

namespace {

struct Votes {
  Eigen::MatrixXd D;
  std::vector<Outcome> y;
};

// Votes of the model itself: d ~ N(0, diag(scale^2)), outcome drawn from the ordinal probit.
Votes simulate(const Eigen::Vector3d& w, double delta, const Eigen::Vector3d& scale, int n,
               std::uint64_t seed) {
  Rng rng(seed);
  Votes v{Eigen::MatrixXd(n, 3), {}};
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < 3; ++j) v.D(k, j) = scale[j] * rng.normal();
    const double s = v.D.row(k).dot(w);
    const double pa = normal_cdf(-s - delta), pb = normal_cdf(s - delta);
    const double u = rng.uniform();
    v.y.push_back(u < pa ? Outcome::a_better : u < pa + pb ? Outcome::b_better : Outcome::tie);
  }
  return v;
}

}  // namespace

TEST(ProbitRegression, GradientMatchesFiniteDifferences) {
  const Votes v = simulate({0.7, 0.2, 1.5}, 0.4, {1, 3, 0.5}, 60, 1);
  for (bool fit_delta : {false, true}) {
    Eigen::VectorXd theta = Eigen::VectorXd::Constant(fit_delta ? 4 : 3, 0.6);
    theta.head(3) << 0.3, 0.1, 0.9;
    Eigen::VectorXd g;
    probit_objective(v.D, v.y, theta, fit_delta, 0.01, &g);
    for (Eigen::Index i = 0; i < theta.size(); ++i) {
      const double h = 1e-6;
      Eigen::VectorXd tp = theta, tm = theta;
      tp[i] += h;
      tm[i] -= h;
      const double fd = (probit_objective(v.D, v.y, tp, fit_delta, 0.01, nullptr) -
                         probit_objective(v.D, v.y, tm, fit_delta, 0.01, nullptr)) /
                        (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "coordinate " << i;
    }
  }
}

TEST(ProbitRegression, RecoversKnownWeightsFromItsOwnVotes) {
  // Terms of very different scales, as J1 (s), J2 (cm^2), J3; one true weight is zero.
  const Eigen::Vector3d w(0.8, 0.05, 0.0), scale(2.0, 20.0, 1.0);
  const Votes v = simulate(w, 0.0, scale, 6000, 7);
  for (const auto& o : v.y) ASSERT_NE(o, Outcome::tie);
  const ProbitFit f = fit_nonnegative_probit(v.D, v.y, 0.0);
  EXPECT_TRUE(f.converged);
  EXPECT_EQ(f.delta, 0.0);
  EXPECT_NEAR(f.weights[0], 0.8, 0.08);
  EXPECT_NEAR(f.weights[1], 0.05, 0.005);
  EXPECT_GE(f.weights[2], 0.0);
  EXPECT_LT(f.weights[2], 0.06);
}

TEST(ProbitRegression, RecoversTheTieThreshold) {
  const Votes v = simulate({1.0, 0.5, 0.2}, 0.5, {1, 1, 1}, 6000, 11);
  const ProbitFit f = fit_nonnegative_probit(v.D, v.y, 0.0);
  EXPECT_NEAR(f.delta, 0.5, 0.06);
  EXPECT_NEAR(f.weights[0], 1.0, 0.1);
  EXPECT_NEAR(f.weights[1], 0.5, 0.06);
}

TEST(ProbitRegression, NoGridPointBeatsTheFit) {
  // Brute force: the log likelihood on a grid of w >= 0 never exceeds the fitted one.
  const Votes v = simulate({0.6, 0.3, 0.0}, 0.0, {1, 1, 1}, 300, 3);
  const ProbitFit f = fit_nonnegative_probit(v.D, v.y, 0.0);
  double best = -1e300;
  for (double a = 0; a <= 1.5; a += 0.05)
    for (double b = 0; b <= 1.5; b += 0.05)
      for (double c = 0; c <= 1.0; c += 0.05) {
        Eigen::VectorXd t(3);
        t << a, b, c;
        best = std::max(best, -probit_objective(v.D, v.y, t, false, 0.0, nullptr));
      }
  EXPECT_GE(f.log_likelihood, best - 1e-6);
}

TEST(ProbitRegression, NegativeDirectionIsClampedAtZero) {
  // Votes that prefer the larger first feature: the best non-negative weight on it is 0.
  const Votes v = simulate({-1.0, 0.5, 0.0}, 0.0, {1, 1, 1}, 500, 5);
  const ProbitFit f = fit_nonnegative_probit(v.D, v.y, 0.0);
  EXPECT_EQ(f.weights[0], 0.0);
  EXPECT_GT(f.weights[1], 0.1);
  // KKT at the bound: moving into w0 > 0 lowers the likelihood; the free coordinates are
  // stationary (a step either way does not raise it).
  const Eigen::VectorXd w = f.weights;
  const double at = probit_objective(v.D, v.y, w, false, 0.0, nullptr);
  Eigen::VectorXd step = w;
  step[0] += 1e-3;
  EXPECT_GT(probit_objective(v.D, v.y, step, false, 0.0, nullptr), at);
  for (int j : {1, 2})
    for (double h : {-1e-3, 1e-3}) {
      step = w;
      step[j] = std::max(0.0, step[j] + h);
      EXPECT_GE(probit_objective(v.D, v.y, step, false, 0.0, nullptr), at - 1e-9);
    }
}

TEST(ProbitRegression, SeparableAndAllTieVotesStayFinite) {
  Eigen::MatrixXd D(3, 3);
  D << 1, 0, 0, -1, 0, 0, 2, 1, 0;
  const ProbitFit sep =
      fit_nonnegative_probit(D, {Outcome::b_better, Outcome::a_better, Outcome::b_better});
  EXPECT_TRUE(sep.weights.allFinite());
  EXPECT_GT(sep.weights[0], 0.0);
  const ProbitFit ties = fit_nonnegative_probit(D, {Outcome::tie, Outcome::tie, Outcome::tie});
  EXPECT_TRUE(ties.weights.allFinite());
  EXPECT_TRUE(std::isfinite(ties.delta));
}

TEST(ProbitRegression, BadInputIsRefused) {
  EXPECT_THROW(fit_nonnegative_probit(Eigen::MatrixXd(0, 3), {}), std::invalid_argument);
  Eigen::MatrixXd D(1, 3);
  D << 1, NAN, 0;
  EXPECT_THROW(fit_nonnegative_probit(D, {Outcome::a_better}), std::invalid_argument);
  EXPECT_THROW(fit_nonnegative_probit(D, {}), std::invalid_argument);
}
