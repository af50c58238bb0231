#pragma once
// The univariate standard normal truncated to an interval (lower, upper): exact draws and
// closed-form moments, both robust far in the tails. Used by the Gibbs sampler of the duel-space
// latents (tmvn_sampler.hpp) and available to EP-style moment matching.
#include "rng.hpp"

namespace prefpush::engine {

// One draw of z ~ N(0, 1) conditioned on lower < z < upper. Either bound may be infinite;
// lower < upper is required (std::invalid_argument otherwise; lower == upper returns lower).
// Methods (Robert 1995, "Simulation of truncated normal variables"):
//  * one-sided tail [a, inf) with a > 0.2570: shifted exponential proposal z = a + E,
//    E ~ Exp(RATE alpha), alpha = (a + sqrt(a^2 + 4)) / 2, accepted w.p. exp(-(z - alpha)^2 / 2).
//    Pitfall of the HB reference code: NumPy's exponential() takes the SCALE; with it the draws are
//    biased into the tail. Here Rng::exponential takes the rate.
//  * 0 <= a <= 0.2570: |N(0,1)| rejection; a < 0: N(0,1) rejection;
//  * short intervals (acceptance of the uniform proposal >= exp(-1)): uniform proposal.
// Upper tails are mapped to lower tails by symmetry. Expected cost is O(1) for every interval.
double truncated_standard_normal(double lower, double upper, Rng& rng);

struct TruncatedNormalMoments {
  double mean = 0.0;
  double variance = 1.0;
  double log_mass = 0.0;  // log P(lower < z < upper) for z ~ N(0, 1)
};

// Closed-form moments of N(0, 1) truncated to (lower, upper), lower < upper, bounds may be
// infinite. Computed in the frame of the bound nearer the mass with Mills ratios, so that e.g.
// (30, inf) or (7.9, 8) keep full relative precision where the textbook
// (phi(a) - phi(b)) / (Phi(b) - Phi(a)) cancels; very short intervals use Gauss-Legendre
// quadrature in a centred frame. Relative error of the variance grows like 1e-16 * a^2 in a tail
// beyond a (still ~1e-8 at a = 1e4).
TruncatedNormalMoments truncated_normal_moments(double lower, double upper);

// Mills ratio R(x) = (1 - Phi(x)) / phi(x) for x >= 0 (continued fraction for large x).
double mills_ratio(double x);

}  // namespace prefpush::engine
