#include "math/normal.hpp"

#include <array>
#include <limits>
#include <stdexcept>

namespace prefpush::engine {
namespace {

// Mills ratio R(x) = Phi(-x) / phi(x) for x > 0 by its continued fraction (Lentz), accurate for
// x >= 3; this avoids erfc's loss of relative precision in the far left tail.
double mills_ratio_cf(double x) {
  // R(x) = 1 / (x + 1/(x + 2/(x + 3/(x + ...))))
  const double tiny = 1e-300;
  double f = x, c = x, d = 0.0;
  for (int k = 1; k < 500; ++k) {
    d = x + k * d;
    d = (std::abs(d) < tiny) ? tiny : d;
    c = x + k / c;
    c = (std::abs(c) < tiny) ? tiny : c;
    d = 1.0 / d;
    const double delta = c * d;
    f *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 / f;
}

}  // namespace

double normal_log_cdf(double z) {
  if (z > 5.0) return std::log1p(-0.5 * std::erfc(z / kSqrt2));
  if (z > -5.0) return std::log(normal_cdf(z));
  // Phi(z) = phi(z) R(-z).
  return normal_log_pdf(z) + std::log(mills_ratio_cf(-z));
}

double inverse_mills(double z) {
  if (z > -5.0) return normal_pdf(z) / normal_cdf(z);
  return 1.0 / mills_ratio_cf(-z);
}

double owens_t(double h, double a) {
  if (a < 0) return -owens_t(h, -a);
  if (a == 0) return 0.0;
  if (a > 1.0) {
    // T(h, a) + T(ah, 1/a) = Phi(h)/2 + Phi(ah)/2 - Phi(h) Phi(ah) for h >= 0; T is even in h.
    const double hh = std::abs(h), ah = hh * a;
    const double ph = normal_cdf(hh), pa = normal_cdf(ah);
    return 0.5 * ph + 0.5 * pa - ph * pa - owens_t(ah, 1.0 / a);
  }
  // Gauss-Legendre on [0, a] with 20 nodes: the integrand is smooth and bounded for a <= 1.
  static constexpr std::array<double, 10> x = {
      0.0765265211334973, 0.2277858511416451, 0.3737060887154195, 0.5108670019508271,
      0.6360536807265150, 0.7463319064601508, 0.8391169718222188, 0.9122344282513259,
      0.9639719272779138, 0.9931285991850949};
  static constexpr std::array<double, 10> w = {
      0.1527533871307258, 0.1491729864726037, 0.1420961093183820, 0.1316886384491766,
      0.1181945319615184, 0.1019301198172404, 0.0832767415767048, 0.0626720483341091,
      0.0406014298003869, 0.0176140071391521};
  const double half = 0.5 * a;
  double sum = 0.0;
  for (int i = 0; i < 10; ++i) {
    for (int s = -1; s <= 1; s += 2) {
      const double t = half * (1.0 + s * x[i]);
      const double q = 1.0 + t * t;
      sum += w[i] * std::exp(-0.5 * h * h * q) / q;
    }
  }
  return sum * half / (2.0 * std::numbers::pi);
}

}  // namespace prefpush::engine
