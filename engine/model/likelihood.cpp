#include "model/likelihood.hpp"

#include <cmath>

#include "math/normal.hpp"

namespace prefpush::engine {
namespace {

// log Phi(z) and its first three derivatives in z (h = inverse Mills ratio).
LogLikDerivs log_cdf_derivs(double z) {
  const double h = inverse_mills(z);
  const double dh = -h * (z + h);                   // h'
  const double d2h = -dh * (z + h) - h * (1 + dh);  // h''
  return {normal_log_cdf(z), h, dh, d2h};
}

// log(Phi(z1) - Phi(z2)) for z1 > z2, stable in both tails: where both are in the upper tail use
// the mirrored form Phi(-z2) - Phi(-z1).
double log_interval_prob(double z1, double z2) {
  if (z2 > 0) {
    const double l2 = normal_log_cdf(-z2), l1 = normal_log_cdf(-z1);
    return l2 + std::log1p(-std::exp(l1 - l2));
  }
  const double l1 = normal_log_cdf(z1), l2 = normal_log_cdf(z2);
  return l1 + std::log1p(-std::exp(l2 - l1));
}

}  // namespace

double effective_threshold(const std::vector<Outcome>& outcomes, double configured) {
  for (Outcome o : outcomes)
    if (o == Outcome::tie) return configured;
  return 0.0;
}

LogLikDerivs comparison_log_lik(Outcome outcome, double delta_u, double threshold, double scale) {
  if (outcome != Outcome::tie) {
    const double s = (outcome == Outcome::a_better) ? 1.0 : -1.0;
    const double z = (s * delta_u - threshold) / scale;
    const LogLikDerivs g = log_cdf_derivs(z);
    // Chain rule with dz/dDelta = s / scale.
    const double k = s / scale;
    return {g.log_p, g.d1 * k, g.d2 * k * k, g.d3 * k * k * k};
  }
  // Tie: P = Phi(z1) - Phi(z2), z1 = (delta - D)/c, z2 = (-delta - D)/c, dz/dD = -1/c.
  const double z1 = (threshold - delta_u) / scale, z2 = (-threshold - delta_u) / scale;
  const double log_p = log_interval_prob(z1, z2);
  // Derivatives of P divided by P, with phi(z_i) / P taken through logs.
  const double r1 = std::exp(normal_log_pdf(z1) - log_p);
  const double r2 = std::exp(normal_log_pdf(z2) - log_p);
  const double c = scale;
  const double p1 = (-r1 + r2) / c;                                           // P'/P
  const double p2 = (-z1 * r1 + z2 * r2) / (c * c);                           // P''/P
  const double p3 = ((1 - z1 * z1) * r1 - (1 - z2 * z2) * r2) / (c * c * c);  // P'''/P
  return {log_p, p1, p2 - p1 * p1, p3 - 3 * p1 * p2 + 2 * p1 * p1 * p1};
}

}  // namespace prefpush::engine
