#pragma once
// Laplace approximation of the preference GP (Chu & Ghahramani 2005) in the comparison space:
// Newton's method for the MAP of Delta with prior N(0, M) and the ordinal probit likelihood of
// model/likelihood.hpp, the Laplace evidence, and its exact gradient in the log
// hyperparameters (including the implicit dependence of the MAP, GPML alg. 5.1 form).
#include <Eigen/Dense>
#include <vector>

#include "core/types.hpp"
#include "kernel/kernel.hpp"
#include "model/latent_posterior.hpp"
#include "model/preference_data.hpp"

namespace prefpush::engine {

struct LaplaceResult {
  bool converged = false;
  int iterations = 0;
  Eigen::VectorXd beta;      // d log p / d Delta at the MAP (= K^-1 u restricted to D')
  Eigen::VectorXd delta;     // MAP of Delta = M beta
  Eigen::MatrixXd S;         // W^1/2 B^-1 W^1/2
  double log_evidence = 0;   // Laplace approximation of log p(data | hyperparameters)
  Eigen::VectorXd gradient;  // d log_evidence / d theta (when asked)
};

// Newton MAP in Delta space (p coordinates). Vote k, of outcome outcomes[k], is on coordinate
// pair[k], or on coordinate k when `pair` is empty (model/delta_space.hpp). `warm_beta` (may be
// empty or shorter than p: padded with zeros) is a previous solution; the start with the lower
// objective (warm or zero) is used. dM: derivatives of M for the evidence gradient (nullptr: no
// gradient).
LaplaceResult laplace_delta(const Eigen::MatrixXd& M, const std::vector<Outcome>& outcomes,
                            double threshold, const Eigen::VectorXd& warm_beta,
                            const std::vector<Eigen::MatrixXd>* dM,
                            const std::vector<int>& pair = {});

struct LaplaceFit {
  LaplaceResult result;
  LatentPosterior posterior;
};

LaplaceFit fit_laplace(const PreferenceData& data, const Kernel& kernel, double threshold,
                       const Eigen::VectorXd& warm_beta = {}, bool gradient = false);

}  // namespace prefpush::engine
