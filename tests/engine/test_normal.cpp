#include <gtest/gtest.h>

#include <cmath>

#include "math/normal.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

TEST(NormalFunctions, LogCdfMatchesDirectFormulaWhereThatIsAccurate) {
  for (double z = -4.9; z < 8; z += 0.37)
    EXPECT_NEAR(normal_log_cdf(z), std::log(normal_cdf(z)), 1e-13);
}

TEST(NormalFunctions, LogCdfIsContinuousAtTheBranchAndMatchesAsymptoticsFarLeft) {
  // Across the branch at -5 the value moves by its slope (about 5.2) times the 2e-9 step.
  EXPECT_NEAR(normal_log_cdf(-5.0 - 1e-9), normal_log_cdf(-5.0 + 1e-9), 2e-8);
  // Phi(z) ~ phi(z)/|z| (1 - 1/z^2 + 3/z^4 - 15/z^6) for z -> -inf; next term 105/z^8.
  for (double z : {-10.0, -20.0, -40.0}) {
    const double asym = normal_log_pdf(z) - std::log(-z) +
                        std::log(1 - 1 / (z * z) + 3 / std::pow(z, 4) - 15 / std::pow(z, 6));
    EXPECT_NEAR(normal_log_cdf(z), asym, 2 * 105 / std::pow(z, 8));
  }
  EXPECT_TRUE(std::isfinite(normal_log_cdf(-200.0)));
}

TEST(NormalFunctions, InverseMillsRatioTendsToMinusZ) {
  EXPECT_NEAR(inverse_mills(0.0), 2 * kInvSqrt2Pi, 1e-14);
  EXPECT_NEAR(inverse_mills(-50.0), 50.0 + 1.0 / 50.0, 1e-4);
  EXPECT_NEAR(inverse_mills(-5.0 - 1e-9), inverse_mills(-5.0 + 1e-9), 1e-7);
}

TEST(NormalFunctions, OwensTAgainstKnownValuesAndIdentities) {
  EXPECT_NEAR(owens_t(0.0, 1.0), 0.125, 1e-13);  // atan(1)/(2 pi)
  EXPECT_NEAR(owens_t(0.0, 0.5), std::atan(0.5) / (2 * std::numbers::pi), 1e-13);
  // T(h, 1) = Phi(h)(1 - Phi(h)) / 2.
  for (double h : {-2.0, -0.3, 0.7, 1.5, 3.0})
    EXPECT_NEAR(owens_t(h, 1.0), 0.5 * normal_cdf(h) * (1 - normal_cdf(h)), 1e-12);
  // The a > 1 branch against the integral definition by brute-force trapezoid.
  const double h = 0.8, a = 2.5;
  double s = 0;
  const int n = 200000;
  for (int i = 0; i <= n; ++i) {
    const double x = a * i / n, q = 1 + x * x;
    s += (i == 0 || i == n ? 0.5 : 1.0) * std::exp(-0.5 * h * h * q) / q;
  }
  EXPECT_NEAR(owens_t(h, a), s * (a / n) / (2 * std::numbers::pi), 1e-9);
}

TEST(PortableRng, SameSeedSameStreamAndSaneMoments) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
  Rng r(7);
  const int n = 200000;
  double s = 0, s2 = 0, e = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    s += z;
    s2 += z * z;
    e += r.exponential(2.0);
  }
  EXPECT_NEAR(s / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(e / n, 0.5, 5 * 0.5 / std::sqrt(n));
}

}  // namespace
}  // namespace prefpush::engine
