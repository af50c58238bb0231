#pragma once
// Everything an optimiser knows: the problem, the data and the model caches. Plain data, so that
// strategies and the serialiser depend on it without the Optimizer class (optimizer.hpp).
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "method_options.hpp"

namespace prefpush::engine {

struct OptimizerState {
  Space space;
  std::string method;
  MethodOptions options;
  std::uint64_t seed = 0;
  std::vector<Comparison> comparisons;
  std::vector<CostObservation> costs;  // only bo-ei sees costs
  int duels_proposed = 0;              // drives the per-iteration random streams

  // Model caches; empty until the first fit.
  Eigen::VectorXd lengthscales;  // unit-box units
  double outputscale = 0.0;
  int hyper_fitted_at = -1;     // number of data when the hyperparameters were last fitted
  Eigen::VectorXd latent_warm;  // last Laplace beta, one per distinct pair (its warm start)
  Eigen::VectorXd chain_state;  // last skew-GP chain state (warm start of the sampler)
  Eigen::VectorXd incumbent;    // winner-stays methods: current first point (caller's units)
};

}  // namespace prefpush::engine
