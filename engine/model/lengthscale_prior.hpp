#pragma once
// The lengthscale prior of every GP in the engine (preference GP and the cost regression of bo-ei),
// on unit-box lengthscales: Gamma(shape 5, mode 0.175 sqrt(min(d, 4))), so mode 0.35 from 4-D up,
// mean 0.44 and 95 % below 0.81 there; below 4-D the mode shrinks as sqrt(d) because typical
// distances between points of the unit cube do (Hvarfner et al. 2024 scale theirs the same way).
//
// About 27 votes cannot pin the lengthscales, so the prior is what the fit mostly returns (on the
// pusher the fitted ones sit at its mode), and a long one makes a smooth, confident model that
// stops exploring. Issue 11's experiment (tests/bench/regret_suite.py --against; 30 seeds, 15 duels
// after 12 initial ones; eubo, la-ei, ep-muc, duel-ts, hb-ei, hb-ucb; run before the outputscale
// was chosen by the EP evidence, model/outputscale_selection.hpp), against BoTorch's
// Gamma(2.4, 2.7) (mode 0.52, mean 0.89, a long right tail), as the geometric mean of the ratio of
// mean regrets of the best push / of the recommendation:
//   mode (4-D)  tuned on (branin, hartmann6,  kept out (forrester, camel,   added to judge
//               levy4, ackley4)               hartmann3, styblinski3, ...)  (goldstein, ...)
//   0.30        0.832 / 0.767                 0.846 / 0.731                 0.879 / 0.819
//   0.35        0.862 / 0.826                 0.950 / 0.857                 0.953 / 0.857
//   0.40        0.928 / 0.871
// Mode 0.30 was best on every test function set but worse on the pusher, the campaigns' problem
// (`prefpush bench --problem pusher --methods eubo,ep-muc,hb-ucb --seeds 30 --init 12 --iters 15`,
// noise-free cost of the best push / of the recommendation: eubo 7.16 / 7.61 against 6.82 / 7.35
// with BoTorch's prior, ep-muc 7.11 / 7.17 against 6.95 / 7.15); 0.35 is no worse there for eubo
// and ep-muc (6.88 / 7.09, 6.70 / 6.89; hb-ucb 7.27 / 7.74 against 7.02 / 7.57). A hard cap at 0.5
// (Takeno et al.'s bound) with a wide or high outputscale prior was worse than any of these.
#include <algorithm>
#include <cmath>

namespace prefpush::engine {

struct LengthscalePrior {
  static constexpr double kShape = 5.0;
  static constexpr double kModePerSqrtDim = 0.175;
  double rate;

  explicit LengthscalePrior(int dim)
      : rate((kShape - 1.0) /
             (kModePerSqrtDim * std::sqrt(static_cast<double>(std::min(dim, 4))))) {}
  double mode() const { return (kShape - 1.0) / rate; }
  // Log density (up to a constant) of the lengthscale exp(theta), and its derivative in theta.
  double log_density(double theta, double* d_theta) const {
    const double l = std::exp(theta);
    if (d_theta) *d_theta = (kShape - 1.0) - rate * l;
    return (kShape - 1.0) * theta - rate * l;
  }
};

}  // namespace prefpush::engine
