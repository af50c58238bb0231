#pragma once
// The lengthscale prior of every GP in the engine (preference GP and the cost regression of bo-ei),
// on unit-box lengthscales: Gamma(shape 2.4, rate 5.4 / sqrt(min(d, 4))).
//
// From 4-D up this is BoTorch's PairwiseGP prior Gamma(2.4, 2.7) (mode 0.52). Below, the mode
// shrinks as sqrt(d) because typical distances between points of the unit cube do (Hvarfner et al.
// 2024 scale their lengthscale prior the same way): the 4-D mode of 0.52 in 1-D reads as a nearly
// linear function and let the model extrapolate one trend across forrester's two basins (la-ei
// and ep-muc ended at 0.7 regret there instead of 0.03-0.04). Above 4-D the mode stays: about 27
// votes cannot pin six lengthscales, so the prior mode is what the fit returns, and the sqrt(d)
// mode of 0.64 in 6-D left eubo at 1.04 regret on hartmann6 after 15 duels where 0.52 gives 0.77
// (BoTorch: 0.75); on the 6-D functions kept out of tuning (styblinski6, griewank6) 0.52 was no
// worse for any method (README, "Regret").
#include <algorithm>
#include <cmath>

namespace prefpush::engine {

struct LengthscalePrior {
  static constexpr double kShape = 2.4;
  double rate;

  explicit LengthscalePrior(int dim)
      : rate(5.4 / std::sqrt(static_cast<double>(std::min(dim, 4)))) {}
  double mode() const { return (kShape - 1.0) / rate; }
  // Log density (up to a constant) of the lengthscale exp(theta), and its derivative in theta.
  double log_density(double theta, double* d_theta) const {
    const double l = std::exp(theta);
    if (d_theta) *d_theta = (kShape - 1.0) - rate * l;
    return (kShape - 1.0) * theta - rate * l;
  }
};

}  // namespace prefpush::engine
