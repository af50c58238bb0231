#pragma once
// The Gaussian posterior of the latent utility given duel-space latents v (pbo-methods.md §2,
// §3.5):
//     u(X*) | v ~ N(C K_v^{-1} v, K** - C K_v^{-1} C^T),   C = Cov(u(X*), v)  (duel_space.hpp).
// The skew-GP posterior of u is the mixture of these over the truncated-normal posterior of v;
// with draws v_1..v_S of v this class gives the S conditional means at once (Rao-Blackwellised
// estimates, HB "low-variance estimator") and the conditional variance, which does not depend on
// v. With S = 1 it is the "hallucination" posterior of HB-EI / HB-UCB. Latent u, no noise.
#include <Eigen/Dense>

#include "model/duel_space.hpp"

namespace prefpush::engine {

class ConditionalPosterior {
 public:
  // v_samples: S x t, one draw of v per row (TmvnDraws::samples). Copies what it needs from
  // space; O(S t^2) once for K_v^{-1} v_s.
  ConditionalPosterior(const DuelSpace& space, const Eigen::MatrixXd& v_samples);

  int samples() const { return static_cast<int>(weights_.cols()); }
  int dim() const { return space_.dim(); }

  // M[j, s] = E[u(X_j) | v_s]   (n x S).
  Eigen::MatrixXd mean(const Eigen::MatrixXd& X) const;
  // Var[u(X_j) | v] (length n), clamped at >= 0 against rounding.
  Eigen::VectorXd variance(const Eigen::MatrixXd& X) const;
  // Cov[u(X) | v]   (n x n).
  Eigen::MatrixXd covariance(const Eigen::MatrixXd& X) const;

  // Everything at one point, with gradients in x when asked (acquisition optimisation; the raw
  // samples need none): O(t (S + d)).
  struct PointMoments {
    Eigen::VectorXd mean;       // length S
    Eigen::MatrixXd mean_grad;  // d x S, column s = d mean_s / dx
    double variance = 0.0;
    Eigen::VectorXd variance_grad;  // length d
  };
  PointMoments at(const Eigen::VectorXd& x, bool gradient = true) const;

 private:
  DuelSpace space_;
  Eigen::MatrixXd weights_;  // K_v^{-1} v_s   (t x S)
};

}  // namespace prefpush::engine
