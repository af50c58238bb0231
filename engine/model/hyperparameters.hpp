#pragma once
// Kernel hyperparameters of the preference GP in two steps.
//  1. Lengthscales and outputscale maximise the Laplace evidence plus log priors over
//     theta = (log lengthscales, log outputscale), with NLopt's L-BFGS and the analytic gradient,
//     from several starts (the current values, the prior mode, random draws from the priors).
//  2. The outputscale alone is then chosen again by the EP evidence under a wide prior
//     (model/outputscale_selection.hpp), except for LA-EI, which keeps step 1's.
//
// Priors on the unit box: lengthscale as in model/lengthscale_prior.hpp; lengthscales below 5% of
// the box are refused (the evidence otherwise overfits a cluster of near-duplicate points around
// the incumbent). In step 1 the outputscale ~ LogNormal(log 2, 0.75). With the probit noise fixed
// at sigma = 1 the outputscale is how sure the model is of each vote. Votes without contradictions
// can always be separated, so their Laplace evidence keeps growing with it while the Laplace
// posterior degrades: every lost duel saturates the probit and keeps the loser's prior variance
// (at a log-sd of 1.5 la-ei proposed the same loser again and again on branin). So in step 1 the
// prior holds it near 2 whatever the voter, which is why step 2 exists: EP's evidence stays close
// to the truth at any scale and lets the votes decide (issue 11).
#include <Eigen/Dense>

#include "core/stop.hpp"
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

// How the outputscale is chosen after the lengthscales are fitted.
enum class OutputscaleEvidence {
  ep,       // by the EP evidence (model/outputscale_selection.hpp): the votes decide
  laplace,  // kept where the Laplace evidence put it, with its prior (LA-EI, see
            // la_ei_strategy.hpp)
};

// `current` (may have empty lengthscales) is always one of the starts. `fixed_outputscale` > 0:
// the outputscale is that value and only the lengthscales are fitted (no `evidence` step).
// `stop` is asked at every evaluation of the evidence; Stopped is thrown when it answers true.
HyperFitResult fit_preference_hyperparameters(
    const PreferenceData& data, const Kernel& current, double threshold, int starts, Rng& rng,
    const Eigen::VectorXd& warm_beta, OutputscaleEvidence evidence = OutputscaleEvidence::ep,
    double fixed_outputscale = 0, const StopAsked& stop = {});

Eigen::VectorXd kernel_to_theta(const Kernel& k);
Kernel theta_to_kernel(KernelType type, const Eigen::VectorXd& theta);

}  // namespace prefpush::engine
