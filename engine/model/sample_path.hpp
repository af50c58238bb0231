#pragma once
// Posterior sample paths of the utility by pathwise conditioning (Wilson et al. 2020, "Efficiently
// sampling functions from Gaussian process posteriors", eq. (11)), for methods that maximise a
// sampled function (DuelTS) or use path values (DuelUCB, EIIG):
//     u_post(x) = u_prior(x) + Cov(u(x), v) K_v^{-1} (v_s - v_prior),
//     v_prior = A (u_prior(X_flat) + eps_prior),   eps_prior ~ N(0, I),
// where v_s is a draw of the duel-space latents (tmvn_sampler.hpp). eps_prior is needed because
// v_s samples A (u + eps); the HB reference omits it (harmless only at its sigma = 0.01).
// u_prior is a random-Fourier-feature draw (Rahimi & Recht 2007):
//     u_prior(x) = sqrt(2 outputscale / M) sum_m w_m cos(omega_m . (x / l) + b_m),
//     w ~ N(0, 1), b ~ U(0, 2 pi), omega ~ spectral density of the unit-lengthscale kernel:
//     SE: N(0, I); Matérn 5/2: multivariate Student t with 5 degrees of freedom, omega =
//     z sqrt(5 / g), z ~ N(0, I), g ~ chi^2_5. Then E[u_prior(x) u_prior(y)] = k(x, y) exactly
// (over features and weights), so the mean and covariance of u_post over fresh draws are exactly
// those of the Gaussian u | v_s (skew_posterior.hpp); only higher moments depend on M.
#include <Eigen/Dense>

#include "model/duel_space.hpp"
#include "rng.hpp"

namespace prefpush::engine {

class SamplePaths {
 public:
  // One path per row of v_samples (S x t). All S paths share one set of M frequencies and
  // phases (independent weights and eps_prior): evaluating S paths then costs O(M d + M S + t S)
  // per point instead of O(S M d), at the price that the paths are conditionally independent
  // given a shared RFF kernel approximation (error ~ 1/sqrt(M), common to all paths). For
  // fully independent paths build one SamplePaths per path. Throws std::invalid_argument if
  // features < 1 or sizes mismatch. Draws from rng in a fixed order (portable).
  SamplePaths(const DuelSpace& space, const Eigen::MatrixXd& v_samples, int features, Rng& rng);

  int paths() const { return static_cast<int>(weights_.cols()); }
  int dim() const { return static_cast<int>(frequencies_.cols()); }
  int features() const { return static_cast<int>(frequencies_.rows()); }

  // Values of all paths at x (length S).
  Eigen::VectorXd value(const Eigen::VectorXd& x) const;
  // Values (length S) and gradients in x (d x S, column s = d u_s / dx), analytic.
  Eigen::VectorXd value_and_gradient(const Eigen::VectorXd& x, Eigen::MatrixXd& gradient) const;
  // V[j, s] = u_s(X_j)   (n x S).
  Eigen::MatrixXd values(const Eigen::MatrixXd& X) const;
  // The prior part alone, u_prior,s(X_j) (n x S): for tests of the RFF normalisation.
  Eigen::MatrixXd prior_values(const Eigen::MatrixXd& X) const;

 private:
  DuelSpace space_;
  Eigen::MatrixXd frequencies_;  // M x d, omega_m / l (already divided by the lengthscales)
  Eigen::VectorXd phases_;       // M
  Eigen::MatrixXd weights_;      // M x S, w scaled by sqrt(2 outputscale / M)
  Eigen::MatrixXd update_;       // t x S, K_v^{-1} (v_s - v_prior,s)
};

}  // namespace prefpush::engine
