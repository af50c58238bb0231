#pragma once
// Standard normal functions, safe in the tails (the Laplace and EP fits evaluate them at
// |z| >> 1 when comparisons are confident or surprising).
#include <cmath>
#include <numbers>

namespace prefpush::engine {

inline constexpr double kSqrt2 = std::numbers::sqrt2;
inline constexpr double kInvSqrt2Pi = 0.3989422804014327;  // 1/sqrt(2 pi)
inline constexpr double kLogSqrt2Pi = 0.9189385332046727;  // log sqrt(2 pi)

inline double normal_pdf(double z) {
  return kInvSqrt2Pi * std::exp(-0.5 * z * z);
}
inline double normal_log_pdf(double z) {
  return -0.5 * z * z - kLogSqrt2Pi;
}
inline double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / kSqrt2);
}

// log Phi(z); for z < -5 through the continued fraction of the Mills ratio, since erfc loses
// relative precision (and finally underflows) in the far left tail.
double normal_log_cdf(double z);

// Inverse Mills ratio h(z) = phi(z) / Phi(z); tends to -z for z -> -inf.
double inverse_mills(double z);

// Owen's T function T(h, a) = 1/(2 pi) int_0^a exp(-h^2 (1 + x^2) / 2) / (1 + x^2) dx, a >= 0.
double owens_t(double h, double a);

}  // namespace prefpush::engine
