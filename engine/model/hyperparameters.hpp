#pragma once
// Kernel hyperparameters of the preference GP by maximising the Laplace evidence plus log priors
// over theta = (log lengthscales, log outputscale), with NLopt's L-BFGS and the analytic gradient,
// from several starts (the current values, the prior mode, random draws from the priors).
//
// Priors on the unit box: lengthscale as in model/lengthscale_prior.hpp; lengthscales below 5% of
// the box are refused (the evidence otherwise overfits a cluster of near-duplicate points around
// the incumbent). Outputscale ~ LogNormal(log 2, 0.75): with the probit noise fixed at sigma = 1 it
// sets how sure the model is of each vote. Votes without contradictions can always be separated,
// so their evidence keeps growing with the outputscale and only the prior stops it: at a log-sd of
// 1.5 it climbed past 10 within 20 duels on branin, every lost duel saturated the probit, and the
// Laplace posterior kept the loser's prior variance, so the acquisition proposed the same loser
// again and again. 0.75 still lets a noisy expert's votes pull it to 0.45 or push it to 9 (two sd).
// Issue 11 tried 1.5 with a lengthscale prior of mode 0.3: an exact voter's median after 15 duels
// on branin rose to 4.4-6.7 (1.6-1.9 at 20 % oracle noise) and the regret over the tuning functions
// was no lower, but la-ei (a Laplace posterior) fell behind random on branin in the knockout
// protocol of tests/cli/test_regret_against_random.cpp (30 seeds: 0.908 against 0.575), so the
// prior stays; the evidence, not the prior, deciding the scale needs a better approximation
// than Laplace where the probits saturate.
#include <Eigen/Dense>

#include "kernel/kernel.hpp"
#include "model/preference_data.hpp"
#include "rng.hpp"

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
