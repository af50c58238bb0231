#pragma once
// Kernel hyperparameters of the preference GP by maximising the Laplace evidence plus log priors
// over theta = (log lengthscales, log outputscale), with NLopt's L-BFGS and the analytic gradient,
// from several starts (the current values, the prior mode, random draws from the priors).
//
// Priors on the unit box: lengthscale ~ Gamma(2.4, rate 2.7) as BoTorch's PairwiseGP (mode 0.52);
// lengthscales below 5% of the box are refused (the evidence otherwise overfits a cluster of
// near-duplicate points around the incumbent); outputscale ~ LogNormal(log 2, 1.5): with the probit
// noise fixed at sigma = 1 the outputscale sets how sure the model is of each vote, and a broad
// prior keeps it off the bounds.
#include <Eigen/Dense>

#include "kernel/kernel.hpp"
#include "model/preference_data.hpp"
#include "random/rng.hpp"

namespace prefpush::engine {

struct HyperBounds {
  double lengthscale_min = 0.05, lengthscale_max = 10.0;
  double outputscale_min = 0.05, outputscale_max = 400.0;
};

// Log prior density (up to a constant) and its gradient in theta.
double log_hyperprior(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);

// Kernel with the prior-mode hyperparameters.
Kernel default_kernel(KernelType type, int dim);

struct HyperFitResult {
  Kernel kernel;
  double log_posterior = 0;  // evidence + log prior at the optimum
};

// `current` (may have empty lengthscales) is always one of the starts.
HyperFitResult fit_preference_hyperparameters(const PreferenceData& data, const Kernel& current,
                                              double threshold, int starts, Rng& rng,
                                              const Eigen::VectorXd& warm_beta);

Eigen::VectorXd kernel_to_theta(const Kernel& k);
Kernel theta_to_kernel(KernelType type, const Eigen::VectorXd& theta);

}  // namespace prefpush::engine
