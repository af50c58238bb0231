#pragma once
// Expectation propagation for the preference GP (Minka 2001; GPML alg. 3.5) in the comparison
// space: one Gaussian site per vote on Delta_j = u(a_j) - u(b_j) of its pair j, prior N(0, M)
// (votes on the same pair are several sites on one coordinate, model/delta_space.hpp). The tilted
// moments come in closed form from the ordinal probit of model/likelihood.hpp with scale
// sqrt(2 + cavity variance). Sequential updates with rank-one covariance updates, a full
// recomputation after every sweep (numerical drift), and damping when a sweep does not shrink the
// largest site change (convergence control).
#include <Eigen/Dense>
#include <vector>

#include "core/types.hpp"
#include "kernel/kernel.hpp"
#include "model/latent_posterior.hpp"
#include "model/preference_data.hpp"

namespace prefpush::engine {

struct EpOptions {
  int max_sweeps = 200;
  double tolerance = 1e-6;  // on the largest change of the site parameters in a sweep (1e-8 took
                            // a quarter more sweeps at 240 comparisons for no visible change)
};

struct EpResult {
  bool converged = false;
  int sweeps = 0;
  double damping = 1.0;      // final damping factor
  Eigen::VectorXd site_tau;  // site precisions, one per vote
  Eigen::VectorXd site_nu;   // site precision-times-mean, one per vote
  Eigen::VectorXd beta;      // mean(x) = q(x)' beta
  Eigen::MatrixXd S;         // cov(x, y) = k(x, y) - q(x)' S q(y)
  double log_evidence = 0;   // EP's approximation of log p(votes | kernel) (GPML eq. 3.65)
};

// Vote k, of outcome outcomes[k], is a site on coordinate pair[k] of M, or on coordinate k when
// `pair` is empty.
EpResult ep_delta(const Eigen::MatrixXd& M, const std::vector<Outcome>& outcomes, double threshold,
                  const EpOptions& options = {}, const std::vector<int>& pair = {});

struct EpFit {
  EpResult result;
  LatentPosterior posterior;
};

EpFit fit_ep(const PreferenceData& data, const Kernel& kernel, double threshold,
             const EpOptions& options = {});

}  // namespace prefpush::engine
