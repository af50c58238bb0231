#include <gtest/gtest.h>

#include <cmath>

#include "math/normal.hpp"
#include "model/likelihood.hpp"

namespace prefpush::engine {
namespace {

class LikelihoodTest : public ::testing::TestWithParam<Outcome> {};

TEST_P(LikelihoodTest, DerivativesMatchFiniteDifferencesAcrossTheRange) {
  const double thr = 0.5, c = kProbitScale, h = 1e-5;
  for (double D = -30; D <= 30; D += 0.73) {
    const auto l = comparison_log_lik(GetParam(), D, thr, c);
    const auto lp = comparison_log_lik(GetParam(), D + h, thr, c);
    const auto lm = comparison_log_lik(GetParam(), D - h, thr, c);
    const double tol = 1e-5 * (1 + std::abs(l.d1));
    EXPECT_NEAR(l.d1, (lp.log_p - lm.log_p) / (2 * h), tol) << "D=" << D;
    EXPECT_NEAR(l.d2, (lp.d1 - lm.d1) / (2 * h), 1e-5) << "D=" << D;
    EXPECT_NEAR(l.d3, (lp.d2 - lm.d2) / (2 * h), 1e-5) << "D=" << D;
    EXPECT_LE(l.d2, 1e-12) << "log-concave at D=" << D;
    EXPECT_TRUE(std::isfinite(l.log_p));
  }
}

INSTANTIATE_TEST_SUITE_P(AllOutcomes, LikelihoodTest,
                         ::testing::Values(Outcome::a_better, Outcome::b_better, Outcome::tie));

TEST(Likelihood, ThreeOutcomesSumToOne) {
  for (double D : {-3.0, -0.4, 0.0, 0.2, 2.5})
    for (double thr : {0.1, 0.5, 1.5}) {
      double s = 0;
      for (Outcome o : {Outcome::a_better, Outcome::b_better, Outcome::tie})
        s += std::exp(comparison_log_lik(o, D, thr, kProbitScale).log_p);
      EXPECT_NEAR(s, 1.0, 1e-12);
    }
}

TEST(Likelihood, ProbitClosedForm) {
  EXPECT_NEAR(std::exp(comparison_log_lik(Outcome::a_better, 1.0, 0.5, kProbitScale).log_p),
              normal_cdf(0.5 / kProbitScale), 1e-14);
  EXPECT_NEAR(std::exp(comparison_log_lik(Outcome::b_better, 1.0, 0.5, kProbitScale).log_p),
              normal_cdf(-1.5 / kProbitScale), 1e-14);
}

}  // namespace
}  // namespace prefpush::engine

namespace prefpush::engine {
namespace {

TEST(Likelihood, ThresholdIsUsedOnlyOnceTheDataHoldATie) {
  EXPECT_EQ(effective_threshold({Outcome::a_better, Outcome::b_better}, 0.5), 0.0);
  EXPECT_EQ(effective_threshold({Outcome::a_better, Outcome::tie}, 0.5), 0.5);
  EXPECT_EQ(effective_threshold({}, 0.5), 0.0);
  // With delta = 0 the strict outcomes are the plain probit of Chu & Ghahramani.
  EXPECT_NEAR(std::exp(comparison_log_lik(Outcome::a_better, 0.7, 0.0, kProbitScale).log_p),
              normal_cdf(0.7 / kProbitScale), 1e-15);
}

}  // namespace
}  // namespace prefpush::engine
