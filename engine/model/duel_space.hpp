#pragma once
// Duel-space ("v-space") view of pairwise comparisons (pbo-methods.md §2, parameterisation 2).
//
// Comparison i has a first point x_{i,1}, a second point x_{i,2} and an outcome. With utility u
// (u = -cost) and independent evaluation noise eps ~ N(0, 1) per comparison side (sigma = 1: the
// BoTorch probit scale, P(second better) = Phi((u_2 - u_1) / sqrt 2); the kernel outputscale plays
// the role of 1 / sigma^2), the latent of comparison i is
//     v_i = (u(x_{i,2}) + eps_{i,2}) - (u(x_{i,1}) + eps_{i,1}).
// Ordinal probit with indifference threshold delta:
//     first better  <=>  v_i < -delta,   second better  <=>  v_i > delta,   tie  <=>  |v_i| <
//     delta.
// Prior v ~ N(0, K_v), K_v = A (K_flat + I) A^T over the 2t stacked points [first; second],
// A = [-I, I]. Because the noise is per evaluation, K_v >= 2 I is positive definite even when
// points repeat (winner-stays incumbents), so no jitter and no duplicate consolidation are needed.
// The posterior of v is N(0, K_v) restricted to the box lower < v < upper.
#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <vector>

#include "core/types.hpp"
#include "kernel/kernel.hpp"

namespace prefpush::engine {

// Variance of the evaluation noise (fixed: see the header comment).
inline constexpr double kEvaluationNoiseVariance = 1.0;

class DuelSpace {
 public:
  // first, second: t x d (rows = points in the unit box); outcomes[i] refers to row i, with
  // Outcome::a_better = the first point is better. indifference = delta >= 0 (> 0 if any tie).
  // Throws std::invalid_argument on inconsistent sizes, non-finite points or delta.
  // Cost: O(t^2 d) for K_v plus one O(t^3) Cholesky, done here once per fit.
  DuelSpace(Kernel kernel, Eigen::MatrixXd first, Eigen::MatrixXd second,
            std::vector<Outcome> outcomes, double indifference);

  int comparisons() const { return static_cast<int>(first_.rows()); }
  int dim() const { return kernel_.dim(); }
  const Kernel& kernel() const { return kernel_; }
  const Eigen::MatrixXd& first() const { return first_; }
  const Eigen::MatrixXd& second() const { return second_; }
  const std::vector<Outcome>& outcomes() const { return outcomes_; }
  double indifference() const { return indifference_; }

  // The 2t stacked evaluation points [first; second] (2t x d), the order used by difference().
  Eigen::MatrixXd flat_points() const;
  // A f for values f at flat_points(): f[t + i] - f[i] (length t).
  Eigen::VectorXd difference(const Eigen::VectorXd& flat_values) const;

  // K_v (t x t) and its Cholesky factorisation (reuse it: it is the expensive part).
  const Eigen::MatrixXd& covariance() const { return K_v_; }
  const Eigen::LLT<Eigen::MatrixXd>& covariance_llt() const { return llt_; }
  // K_v^{-1} B.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const { return llt_.solve(B); }

  // Box bounds of v (entries may be -inf / +inf).
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  // C[j, i] = Cov(u(X_j), v_i) = k(X_j, x_{i,2}) - k(X_j, x_{i,1})   (n x t). Latent u, no noise.
  Eigen::MatrixXd cross_covariance(const Eigen::MatrixXd& X) const;
  // G[:, i] = d Cov(u(x), v_i) / dx   (d x t).
  Eigen::MatrixXd cross_covariance_grad(const Eigen::VectorXd& x) const;

 private:
  Kernel kernel_;
  Eigen::MatrixXd first_;
  Eigen::MatrixXd second_;
  std::vector<Outcome> outcomes_;
  double indifference_;
  Eigen::MatrixXd K_v_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace prefpush::engine
