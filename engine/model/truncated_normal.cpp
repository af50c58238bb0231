#include "model/truncated_normal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/message_text.hpp"
#include "math/normal.hpp"  // kLogSqrt2Pi

namespace prefpush::engine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrt2Pi = std::sqrt(2.0 * std::numbers::pi);

void check_bounds(double lower, double upper, const char* who) {
  if (std::isnan(lower) || std::isnan(upper) || !(lower < upper))
    throw std::invalid_argument(std::string(who) + ": need lower < upper, got (" +
                                shortest_text(lower) + ", " + shortest_text(upper) + ")");
}

// Robert (1995) threshold below which |N(0,1)| rejection beats the exponential proposal.
constexpr double kRobertThreshold = 0.2570;

// z ~ N(0,1) | z > a, any finite a.
double lower_tail(double a, Rng& rng) {
  if (a < 0.0) {
    for (;;) {
      const double z = rng.normal();
      if (z > a) return z;
    }
  }
  if (a < kRobertThreshold) {
    for (;;) {
      const double z = std::abs(rng.normal());
      if (z > a) return z;
    }
  }
  // Optimal rate of the shifted exponential proposal; hypot avoids overflow of a^2 for huge a.
  const double alpha = 0.5 * (a + std::hypot(a, 2.0));
  for (;;) {
    const double z = a + rng.exponential(alpha);  // RATE alpha (mean 1/alpha)
    const double d = z - alpha;
    if (rng.uniform_open() <= std::exp(-0.5 * d * d)) return z;
  }
}

// Mills ratio R(x) and s(x) = 1 - x R(x), both to full relative precision for x >= 0.
struct Mills {
  double R;
  double s;
};

Mills mills_parts(double x) {
  if (x < 8.0) {
    const double R = 0.5 * std::erfc(x / std::numbers::sqrt2) * kSqrt2Pi * std::exp(0.5 * x * x);
    return {R, 1.0 - x * R};  // loses at most log10(x^2) < 2 digits here
  }
  // Laplace's continued fraction R = 1/(x + 1/(x + 2/(x + 3/(x + ...)))), evaluated backwards;
  // 60 levels are converged to machine precision for x >= 8 (checked against erfc in tests).
  double f = x;
  for (int k = 60; k >= 2; --k) f = x + k / f;
  // Now f = f_1 = x + 2/(x + ...); R = 1/(x + 1/f_1), s = 1 - xR = 1/(x f_1 + 1).
  if (std::isinf(x)) return {0.0, 0.0};
  return {1.0 / (x + 1.0 / f), 1.0 / (x * f + 1.0)};
}

double std_normal_pdf(double x) {
  return std::isinf(x) ? 0.0 : std::exp(-0.5 * x * x) / kSqrt2Pi;
}

// 10-point Gauss-Legendre rule on [-1, 1] (nodes +-x_k, weights w_k).
constexpr std::array<double, 5> kGlNode = {0.1488743389816312, 0.4333953941292472,
                                           0.6794095682990244, 0.8650633666889845,
                                           0.9739065285171717};
constexpr std::array<double, 5> kGlWeight = {0.2955242247147529, 0.2692667193099963,
                                             0.2190863625159820, 0.1494513491505806,
                                             0.0666713443086881};

// Far out (a ~ 1e6) a + E rounds to a whenever E is below half an ulp of a; keep the promise of
// an open interval by moving such draws to the nearest representable interior point.
double inside(double z, double a, double b) {
  if (z <= a) return std::nextafter(a, b);
  if (z >= b) return std::nextafter(b, a);
  return z;
}

}  // namespace

double mills_ratio(double x) {
  return mills_parts(x).R;
}

double truncated_standard_normal(double lower, double upper, Rng& rng) {
  if (lower == upper) return lower;
  check_bounds(lower, upper, "truncated_standard_normal");
  double a = lower;
  double b = upper;
  if (a == -kInf && b == kInf) return rng.normal();
  // Put the mass at the lower end (a + b >= 0, hence b >= |a| and a finite).
  if (a + b < 0.0) return -truncated_standard_normal(-b, -a, rng);
  const double w = b - a;
  if (a <= 0.0) {
    // The interval contains 0. Uniform proposal when it is short: acceptance
    // sqrt(2 pi) (Phi(b) - Phi(a)) / (b - a) >= 0.49 for b - a < sqrt(2 pi) (Robert's rule);
    // else plain rejection, acceptance >= Phi(1.25) - 1/2 = 0.39 since b >= (b - a) / 2.
    if (w < kSqrt2Pi) {
      for (;;) {
        const double z = a + w * rng.uniform_open();
        if (rng.uniform_open() <= std::exp(-0.5 * z * z)) return inside(z, a, b);
      }
    }
    for (;;) {
      const double z = rng.normal();
      if (z > a && z < b) return z;
    }
  }
  // 0 < a < b. Short interval relative to the tail decay: uniform proposal with acceptance
  // exp((a^2 - z^2)/2) >= exp(-(b - a)(b + a)/2) >= exp(-1).
  if (w * (a + b) <= 2.0) {
    for (;;) {
      const double z = a + w * rng.uniform_open();
      if (rng.uniform_open() <= std::exp(-0.5 * (z - a) * (z + a))) return inside(z, a, b);
    }
  }
  // Long interval: one-sided tail draw, rejected beyond b; P(z > b | z > a) <= exp(-1).
  for (;;) {
    const double z = lower_tail(a, rng);
    if (z < b) return inside(z, a, b);
  }
}

TruncatedNormalMoments truncated_normal_moments(double lower, double upper) {
  check_bounds(lower, upper, "truncated_normal_moments");
  double a = lower;
  double b = upper;
  if (a == -kInf && b == kInf) return {0.0, 1.0, 0.0};
  double sign = 1.0;
  if (a + b < 0.0) {  // reflect so that b >= |a|: the mass sits at the lower end
    a = -upper;
    b = -lower;
    sign = -1.0;
  }
  const double w = b - a;
  TruncatedNormalMoments m;
  if (std::isfinite(b) && w * (std::max(std::abs(a), std::abs(b)) + 1.0) <= 1.0) {
    // Short interval: the density exp(-c s - s^2/2) in the centred frame s = z - c varies by at
    // most e over it, so a 10-point Gauss-Legendre rule is exact to rounding, and the centred
    // variance does not cancel (the difference formulas would: Phi(b) - Phi(a) -> 0).
    const double c = 0.5 * (a + b);
    const double h = 0.5 * w;
    double m0 = 0.0, m1 = 0.0, m2 = 0.0;
    for (std::size_t k = 0; k < kGlNode.size(); ++k) {
      for (const double s : {-h * kGlNode[k], h * kGlNode[k]}) {
        const double f = kGlWeight[k] * std::exp(-c * s - 0.5 * s * s);
        m0 += f;
        m1 += f * s;
        m2 += f * s * s;
      }
    }
    m1 /= m0;
    m2 /= m0;
    m.mean = c + m1;
    m.variance = m2 - m1 * m1;
    m.log_mass = std::log(h * m0) - 0.5 * c * c - kLogSqrt2Pi;
  } else if (a <= 0.0) {
    // The interval holds 0 and is not short: the mass is O(1) and erf(b) - erf(a) adds two
    // positive terms, so the textbook formulas are accurate here.
    const double Z = 0.5 * (std::erf(b / std::numbers::sqrt2) - std::erf(a / std::numbers::sqrt2));
    const double pa = std_normal_pdf(a);
    const double pb = std_normal_pdf(b);
    const double apa = std::isinf(a) ? 0.0 : a * pa;
    const double bpb = std::isinf(b) ? 0.0 : b * pb;
    m.mean = (pa - pb) / Z;
    m.variance = 1.0 + (apa - bpb) / Z - m.mean * m.mean;
    m.log_mass = std::log(Z);
  } else {
    // Tail 0 < a < b: moments of y = z - a, density ~ exp(-a y - y^2/2) on (0, w), through
    // Mills ratios. With E = phi(b)/phi(a) and I0 = R(a) - E R(b) (so P = phi(a) I0):
    //   E[y] = (s(a) - E (s(b) + w R(b))) / I0,   E[y^2] = 1 - w E / I0 - a E[y],
    // s = 1 - x R(x); no term of order a^2 is ever formed.
    const Mills ma = mills_parts(a);
    double ERb = 0.0, wE = 0.0, upper_term = 0.0;  // all 0 for b = inf
    if (std::isfinite(b)) {
      const double E = std::exp(-0.5 * w * (a + b));
      const Mills mb = mills_parts(b);
      ERb = E * mb.R;
      wE = w * E;
      upper_term = E * mb.s + w * ERb;
    }
    const double I0 = ma.R - ERb;
    const double mu_y = (ma.s - upper_term) / I0;
    const double m2_y = 1.0 - wE / I0 - a * mu_y;
    m.mean = a + mu_y;
    m.variance = m2_y - mu_y * mu_y;
    m.log_mass = -0.5 * a * a - kLogSqrt2Pi + std::log(I0);
  }
  m.mean *= sign;
  m.variance = std::max(m.variance, 0.0);
  return m;
}

}  // namespace prefpush::engine
