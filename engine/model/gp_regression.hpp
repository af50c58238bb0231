#pragma once
// GP regression on scalar costs, for the reference method bo-ei (vanilla BO sees the cost that a
// human would not give). Costs are standardised; hyperparameters (ARD lengthscales, outputscale,
// noise variance) maximise the log marginal likelihood plus log priors with its analytic
// gradient (NLopt L-BFGS, two starts: current and prior mode).
#include <Eigen/Dense>

#include "kernel/kernel.hpp"

namespace prefpush::engine {

class GpRegression {
 public:
  // X: n x d (unit box), y: costs. `kernel`/`noise` are the starting hyperparameters.
  GpRegression(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, Kernel kernel, double noise,
               bool fit);

  const Kernel& kernel() const { return kernel_; }
  double noise() const { return noise_; }
  // Posterior of the cost (original units) at x, with gradients in x when asked.
  void predict(const Eigen::VectorXd& x, double& mean, double& var, Eigen::VectorXd* dmean,
               Eigen::VectorXd* dvar) const;
  // Log marginal likelihood of the standardised data and its gradient in
  // (log lengthscales, log outputscale, log noise).
  static double log_marginal(const Eigen::MatrixXd& X, const Eigen::VectorXd& ys, const Kernel& k,
                             double noise, Eigen::VectorXd* grad);

 private:
  void factor();
  Eigen::MatrixXd X_;
  Eigen::VectorXd ys_;
  double y_mean_ = 0, y_sd_ = 1;
  Kernel kernel_;
  double noise_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd alpha_;
};

}  // namespace prefpush::engine
