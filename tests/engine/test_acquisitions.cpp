#include <gtest/gtest.h>

#include <cmath>

#include "acquisition/acquisitions.hpp"
#include "math/normal.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

constexpr int kDraws = 1000000;

TEST(Acquisitions, ExpectedImprovementMatchesMonteCarlo) {
  Rng rng(5);
  const double mean = 0.3, sd = 0.8, best = 0.6;
  double s = 0, s2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double v = std::max(mean + sd * rng.normal() - best, 0.0);
    s += v, s2 += v * v;
  }
  const double mc = s / kDraws, se = std::sqrt((s2 / kDraws - mc * mc) / kDraws);
  EXPECT_NEAR(expected_improvement(mean, sd, best).value, mc, 5 * se);
}

TEST(Acquisitions, EuboMatchesMonteCarloOnCorrelatedPair) {
  Rng rng(6);
  const double m1 = 0.2, m2 = -0.1, v1 = 0.5, v2 = 1.2, c = 0.3;
  const double l11 = std::sqrt(v1), l21 = c / l11, l22 = std::sqrt(v2 - l21 * l21);
  double s = 0, s2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double z1 = rng.normal(), z2 = rng.normal();
    const double v = std::max(m1 + l11 * z1, m2 + l21 * z1 + l22 * z2);
    s += v, s2 += v * v;
  }
  const double mc = s / kDraws, se = std::sqrt((s2 / kDraws - mc * mc) / kDraws);
  EXPECT_NEAR(expected_utility_of_best_option(m1, m2, std::sqrt(v1 + v2 - 2 * c)).value, mc,
              5 * se);
}

TEST(Acquisitions, MucMatchesMonteCarloVarianceOfDuelProbability) {
  Rng rng(7);
  for (auto [mg, sg2] : {std::pair{0.4, 0.9}, std::pair{-1.2, 2.5}, std::pair{0.0, 0.1}}) {
    double s = 0, s2 = 0, s4 = 0;
    for (int i = 0; i < kDraws; ++i) {
      const double p = normal_cdf(mg + std::sqrt(sg2) * rng.normal());
      s += p, s2 += p * p, s4 += p * p * p * p;
    }
    const double mean = s / kDraws, var = s2 / kDraws - mean * mean;
    // Standard error of the sample variance, from the fourth moment bound E[p^4] (p in [0, 1]).
    const double se =
        std::sqrt(std::max(s4 / kDraws - (s2 / kDraws) * (s2 / kDraws), 0.0) / kDraws);
    EXPECT_NEAR(maximally_uncertain_challenge(mg, sg2).value, var, 5 * se + 1e-6)
        << mg << " " << sg2;
  }
}

TEST(Acquisitions, PartialDerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  const auto ei = expected_improvement(0.3, 0.8, 0.6);
  EXPECT_NEAR(ei.d_mean,
              (expected_improvement(0.3 + h, 0.8, 0.6).value -
               expected_improvement(0.3 - h, 0.8, 0.6).value) /
                  (2 * h),
              1e-7);
  EXPECT_NEAR(ei.d_sd,
              (expected_improvement(0.3, 0.8 + h, 0.6).value -
               expected_improvement(0.3, 0.8 - h, 0.6).value) /
                  (2 * h),
              1e-7);
  const auto eu = expected_utility_of_best_option(0.2, -0.1, 0.9);
  auto E = [](double a, double b, double s) {
    return expected_utility_of_best_option(a, b, s).value;
  };
  EXPECT_NEAR(eu.d_mean1, (E(0.2 + h, -0.1, 0.9) - E(0.2 - h, -0.1, 0.9)) / (2 * h), 1e-7);
  EXPECT_NEAR(eu.d_mean2, (E(0.2, -0.1 + h, 0.9) - E(0.2, -0.1 - h, 0.9)) / (2 * h), 1e-7);
  EXPECT_NEAR(eu.d_s, (E(0.2, -0.1, 0.9 + h) - E(0.2, -0.1, 0.9 - h)) / (2 * h), 1e-7);
  const auto mu = maximally_uncertain_challenge(0.4, 0.9);
  auto V = [](double a, double b) { return maximally_uncertain_challenge(a, b).value; };
  EXPECT_NEAR(mu.d_mg, (V(0.4 + h, 0.9) - V(0.4 - h, 0.9)) / (2 * h), 1e-7);
  EXPECT_NEAR(mu.d_sg2, (V(0.4, 0.9 + h) - V(0.4, 0.9 - h)) / (2 * h), 1e-7);
}

}  // namespace
}  // namespace prefpush::engine
