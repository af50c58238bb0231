#pragma once
// The lengthscale prior of every GP in the engine (preference GP and the cost regression of bo-ei),
// on unit-box lengthscales: Gamma(shape 2.4, rate 5.4 / sqrt(d)).
//
// In 4-D this is BoTorch's PairwiseGP prior Gamma(2.4, 2.7) (mode 0.52). The mode grows as
// sqrt(d) because typical distances between points of the unit cube do (Hvarfner et al. 2024 scale
// their lengthscale prior the same way): a 4-D mode of 0.52 in 1-D reads as a nearly linear
// function and let the model extrapolate one trend across forrester's two basins.
#include <cmath>

namespace prefpush::engine {

struct LengthscalePrior {
  static constexpr double kShape = 2.4;
  double rate;

  explicit LengthscalePrior(int dim) : rate(5.4 / std::sqrt(static_cast<double>(dim))) {}
  double mode() const { return (kShape - 1.0) / rate; }
  // Log density (up to a constant) of the lengthscale exp(theta), and its derivative in theta.
  double log_density(double theta, double* d_theta) const {
    const double l = std::exp(theta);
    if (d_theta) *d_theta = (kShape - 1.0) - rate * l;
    return (kShape - 1.0) * theta - rate * l;
  }
};

}  // namespace prefpush::engine
