// Truncated standard normal: closed-form moments against independent quadrature, and the exact
// sampler against the closed form (pbo-methods.md §4, §7: the HB sampler's exponential proposal
// used the scale where Robert's acceptance rule needs the rate).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model/truncated_normal.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Moments of N(0,1) | (a, b) by composite Simpson, written in the frame of the nearer bound
// (y = z - a, density exp(-a y - y^2 / 2)) so that tails far out are integrated accurately; the
// range is cut where the density is below e^-40 of its peak. Independent of the code under test.
TruncatedNormalMoments quadrature_moments(double a, double b) {
  double sign = 1.0;
  if (a + b < 0.0) {
    std::swap(a, b);
    a = -a;
    b = -b;
    sign = -1.0;
  }
  // Frame origin o and integration range [lo, hi] of y = z - o.
  double o, lo, hi;
  if (a > 0.0) {
    o = a;
    lo = 0.0;
    hi = std::min(b - a, 40.0 / a + 10.0);
  } else {
    o = 0.0;
    lo = std::max(a, -10.0);
    hi = std::min(b, 10.0);
  }
  const int n = 200000;  // even
  const double h = (hi - lo) / n;
  double m0 = 0.0, m1 = 0.0, m2 = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double y = lo + k * h;
    const double wk = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    const double f = wk * std::exp(-o * y - 0.5 * y * y);
    m0 += f;
    m1 += f * y;
    m2 += f * y * y;
  }
  m1 /= m0;
  m2 /= m0;
  TruncatedNormalMoments m;
  m.mean = sign * (o + m1);
  m.variance = m2 - m1 * m1;
  m.log_mass = std::log(m0 * h / 3.0) - 0.5 * o * o - 0.5 * std::log(2.0 * std::numbers::pi);
  return m;
}

std::vector<std::pair<double, double>> two_sided_cases() {
  return {{-1.0, 1.0},     {-0.1, 0.3}, {0.5, 0.6},   {2.0, 2.1},     {-3.0, -2.5},
          {5.0, 9.0},      {7.9, 8.0},  {30.0, 30.5}, {-0.01, 0.02},  {1e-3, 2e-3},
          {3.0, 3 + 1e-6}, {-8.0, 8.5}, {0.0, 0.25},  {-12.0, -11.0}, {0.26, 4.0}};
}

TEST(TruncatedNormalMoments, MatchIndependentQuadrature) {
  std::vector<std::pair<double, double>> cases = two_sided_cases();
  for (double a : {-5.0, -2.0, -0.5, 0.0, 0.2, 0.257, 0.3, 1.0, 2.0, 5.0, 7.99, 8.0, 8.01, 12.0,
                   30.0, 100.0}) {
    cases.emplace_back(a, kInf);
    cases.emplace_back(-kInf, -a);
  }
  for (const auto& [a, b] : cases) {
    const TruncatedNormalMoments got = truncated_normal_moments(a, b);
    const TruncatedNormalMoments ref = quadrature_moments(a, b);
    const double sd = std::sqrt(ref.variance);
    // Simpson with 2e5 panels is accurate to ~1e-13 here; the mean is compared on the scale of
    // the standard deviation (its absolute precision is ~1e-16 |a|), the variance relatively.
    EXPECT_NEAR(got.mean, ref.mean, 1e-10 * sd + 1e-15 * std::abs(a))
        << "(" << a << ", " << b << ")";
    EXPECT_NEAR(got.variance, ref.variance, 1e-9 * ref.variance) << "(" << a << ", " << b << ")";
    EXPECT_NEAR(got.log_mass, ref.log_mass, 1e-9) << "(" << a << ", " << b << ")";
  }
}

TEST(TruncatedNormalMoments, StandardCasesAndSymmetry) {
  const TruncatedNormalMoments full = truncated_normal_moments(-kInf, kInf);
  EXPECT_EQ(full.mean, 0.0);
  EXPECT_EQ(full.variance, 1.0);
  // Half normal: mean sqrt(2/pi), variance 1 - 2/pi, mass 1/2.
  const TruncatedNormalMoments half = truncated_normal_moments(0.0, kInf);
  EXPECT_NEAR(half.mean, std::sqrt(2.0 / std::numbers::pi), 1e-15);
  EXPECT_NEAR(half.variance, 1.0 - 2.0 / std::numbers::pi, 1e-15);
  EXPECT_NEAR(half.log_mass, std::log(0.5), 1e-15);
  // Far tail: mean ~ a + 1/a - 2/a^3, variance ~ 1/a^2 - 6/a^4 (asymptotic series).
  const double a = 1e3;
  const TruncatedNormalMoments far = truncated_normal_moments(a, kInf);
  EXPECT_NEAR(far.mean - a, 1 / a - 2 / (a * a * a), 1e-12);
  EXPECT_NEAR(far.variance, 1 / (a * a) - 6 / std::pow(a, 4), 1e-6 / (a * a));
  for (const auto& [lo, hi] : two_sided_cases()) {
    const TruncatedNormalMoments p = truncated_normal_moments(lo, hi);
    const TruncatedNormalMoments q = truncated_normal_moments(-hi, -lo);
    EXPECT_DOUBLE_EQ(p.mean, -q.mean);
    EXPECT_DOUBLE_EQ(p.variance, q.variance);
  }
}

TEST(MillsRatio, ContinuedFractionMatchesErfcWhereBothAreAccurate) {
  // erfc keeps full relative precision until it underflows (x ~ 37); the continued fraction is
  // used from x = 8 on.
  for (double x : {7.999999, 8.0, 8.5, 10.0, 15.0, 20.0, 30.0, 36.0}) {
    const long double ref = 0.5L * std::erfc(static_cast<long double>(x) / std::sqrt(2.0L)) *
                            std::sqrt(2.0L * std::numbers::pi_v<long double>) *
                            std::exp(0.5L * x * x);
    EXPECT_NEAR(mills_ratio(x), static_cast<double>(ref), 1e-13 * static_cast<double>(ref)) << x;
  }
  EXPECT_NEAR(mills_ratio(0.0), std::sqrt(std::numbers::pi / 2.0), 1e-15);
}

// Draws of the sampler against the closed form: mean within kZ standard errors sqrt(var/n);
// variance within kZ sqrt((m4 - s^4)/n) (the standard error of a sample variance, with the
// sample fourth central moment). With 1e5 draws an error of 1 % of a standard deviation in the
// mean is ~3 SE, while the HB scale/rate slip (draws from N(alpha - 1/alpha, 1) | z > a instead:
// at a = 1, mean 1.80 instead of 1.525) is ~300 SE off.
void check_draws(double a, double b, Rng& rng, int n = 100000) {
  const TruncatedNormalMoments m = truncated_normal_moments(a, b);
  // Statistics of y = z - E[z]: summing z itself would lose the O(1/a) part far out (a = 1e6).
  std::vector<double> y(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (double& yi : y) {
    const double z = truncated_standard_normal(a, b, rng);
    ASSERT_GT(z, a);
    ASSERT_LT(z, b);
    yi = z - m.mean;
    sum += yi;
  }
  const double mean = sum / n;
  double s2 = 0.0, s4 = 0.0;
  for (double yi : y) {
    const double d = yi - mean;
    s2 += d * d;
    s4 += d * d * d * d;
  }
  s2 /= n - 1;
  s4 /= n;
  const double se_mean = std::sqrt(m.variance / n);
  const double se_var = std::sqrt(std::max(s4 - s2 * s2, 0.0) / n);
  EXPECT_NEAR(mean, 0.0, 4.5 * se_mean) << "(" << a << ", " << b << ")";
  EXPECT_NEAR(s2, m.variance, 4.5 * se_var) << "(" << a << ", " << b << ")";
}

TEST(TruncatedStandardNormal, OneSidedDrawsMatchClosedFormFromMinus5To8) {
  Rng rng(20240611);
  for (double a = -5.0; a <= 8.0 + 1e-9; a += 0.5) {
    check_draws(a, kInf, rng);
    check_draws(-kInf, -a, rng);  // upper tails go through the reflection
  }
  for (double a : {0.2, 0.257, 0.2571, 12.0, 40.0, 1e3, 1e6}) check_draws(a, kInf, rng);
}

TEST(TruncatedStandardNormal, TwoSidedDrawsMatchClosedForm) {
  Rng rng(7);
  for (const auto& [a, b] : two_sided_cases()) check_draws(a, b, rng);
  // The switch between the uniform and the tail proposals: (b - a)(a + b) = 2.
  check_draws(1.0, std::sqrt(3.0), rng);
  check_draws(1.0, std::sqrt(3.0) + 1e-3, rng);
  check_draws(-1.2, 1.3, rng);  // straddling zero, wider than sqrt(2 pi) or not
  check_draws(-1.2, 1.4, rng);
}

TEST(TruncatedStandardNormal, DegenerateAndInvalidIntervals) {
  Rng rng(1);
  EXPECT_EQ(truncated_standard_normal(0.3, 0.3, rng), 0.3);
  EXPECT_THROW(truncated_standard_normal(1.0, 0.0, rng), std::invalid_argument);
  EXPECT_THROW(truncated_standard_normal(std::nan(""), 0.0, rng), std::invalid_argument);
  EXPECT_THROW(truncated_normal_moments(0.0, 0.0), std::invalid_argument);
  const double z = truncated_standard_normal(-kInf, kInf, rng);
  EXPECT_TRUE(std::isfinite(z));
}

}  // namespace
}  // namespace prefpush::engine
