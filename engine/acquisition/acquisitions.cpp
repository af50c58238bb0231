#include "acquisition/acquisitions.hpp"

#include <cmath>
#include <numbers>

#include "math/normal.hpp"

namespace prefpush::engine {

EiTerms expected_improvement(double mean, double sd, double best) {
  const double diff = mean - best;
  if (!(sd > 1e-12)) return {std::max(diff, 0.0), diff > 0 ? 1.0 : 0.0, 0.0};
  const double z = diff / sd;
  const double cdf = normal_cdf(z), pdf = normal_pdf(z);
  return {diff * cdf + sd * pdf, cdf, pdf};
}

EuboTerms expected_utility_of_best_option(double mean1, double mean2, double s) {
  const double w = (mean1 - mean2) / s;
  const double cw = normal_cdf(w), cmw = normal_cdf(-w), pw = normal_pdf(w);
  return {mean1 * cw + mean2 * cmw + s * pw, cw, cmw, pw};
}

MucTerms maximally_uncertain_challenge(double mg, double sg2) {
  sg2 = std::max(sg2, 0.0);
  const double r1 = std::sqrt(1.0 + sg2), r2 = std::sqrt(1.0 + 2.0 * sg2);
  const double h = mg / r1, a = 1.0 / r2;
  const double ph = normal_cdf(h), fh = normal_pdf(h);
  const double value = std::max(ph - 2.0 * owens_t(h, a) - ph * ph, 0.0);
  const double dT_dh = -fh * (normal_cdf(a * h) - 0.5);
  const double dT_da = std::exp(-0.5 * h * h * (1 + a * a)) / (2 * std::numbers::pi * (1 + a * a));
  const double dV_dh = fh - 2.0 * dT_dh - 2.0 * ph * fh;
  const double dV_da = -2.0 * dT_da;
  const double dh_dmg = 1.0 / r1;
  const double dh_dsg2 = -0.5 * mg / (r1 * r1 * r1);
  const double da_dsg2 = -1.0 / (r2 * r2 * r2);
  return {value, dV_dh * dh_dmg, dV_dh * dh_dsg2 + dV_da * da_dsg2};
}

}  // namespace prefpush::engine
