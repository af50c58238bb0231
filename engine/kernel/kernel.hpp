#pragma once
// Stationary ARD kernels on the unit box: squared exponential and Matérn 5/2, with analytic
// gradients in the inputs (for acquisition optimisation) and in the log hyperparameters (for the
// evidence). Points are the rows of a matrix.
#include <Eigen/Dense>
#include <string>

namespace prefpush::engine {

enum class KernelType { se, matern52 };
KernelType kernel_type_from_string(const std::string& s);  // "se" | "matern52"

struct Kernel {
  KernelType type = KernelType::se;
  Eigen::VectorXd lengthscales;  // one per input dimension, > 0
  double outputscale = 1.0;      // prior variance k(x, x), > 0

  int dim() const { return static_cast<int>(lengthscales.size()); }

  double operator()(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const;
  // k(x, Y_j) for every row of Y.
  Eigen::VectorXd column(const Eigen::VectorXd& x, const Eigen::MatrixXd& Y) const;
  // K[i, j] = k(X_i, Y_j).
  Eigen::MatrixXd cross(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) const;
  Eigen::MatrixXd gram(const Eigen::MatrixXd& X) const { return cross(X, X); }
  // Column j = d k(x, Y_j) / d x  (dim x n).
  Eigen::MatrixXd grad_x(const Eigen::VectorXd& x, const Eigen::MatrixXd& Y) const;
  // d K / d log(lengthscale_j) for the Gram matrix of X.
  Eigen::MatrixXd gram_dlog_lengthscale(const Eigen::MatrixXd& X, int j) const;
  // d K / d log(outputscale) is K itself.

  // k as a function of the scaled squared distance r2 = sum ((x-y)/l)^2, and dk/dr2.
  double of_r2(double r2) const;
  double dk_dr2(double r2) const;
};

}  // namespace prefpush::engine
