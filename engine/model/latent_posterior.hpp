#pragma once
// Gaussian approximation of the utility posterior given comparisons, in the form shared by the
// Laplace and EP fits. With q(x) = D k(X, x), the covariance of u(x) with the comparison
// differences Delta = D u(X):
//   mean(x)   = q(x)' beta
//   cov(x, y) = k(x, y) - q(x)' S q(y)
// For Laplace beta = grad log p at the MAP and S = W^1/2 B^-1 W^1/2 with B = I + W^1/2 M W^1/2,
// M = D K D'; for EP the same with the site precisions. W (singular in function space) is never
// inverted, and all work is p x p in the number of distinct pairs compared (model/delta_space.hpp).
#include <Eigen/Dense>
#include <vector>

#include "kernel/kernel.hpp"

namespace prefpush::engine {

struct PointPosterior {
  double mean = 0, var = 0;
  Eigen::VectorXd dmean, dvar;  // gradients in x (filled when asked)
};

struct PairPosterior {
  double mean1 = 0, mean2 = 0, var1 = 0, var2 = 0, cov = 0;
  // Gradients in x1 and x2 (filled when asked).
  Eigen::VectorXd dmean1, dmean2, dvar1, dvar2, dcov_dx1, dcov_dx2;
};

class LatentPosterior {
 public:
  LatentPosterior() = default;
  LatentPosterior(Kernel kernel, Eigen::MatrixXd X, std::vector<int> first, std::vector<int> second,
                  Eigen::VectorXd beta, Eigen::MatrixXd S);

  const Kernel& kernel() const { return kernel_; }
  const Eigen::MatrixXd& points() const { return X_; }

  double mean(const Eigen::VectorXd& x) const;
  PointPosterior at(const Eigen::VectorXd& x, bool gradient) const;
  PairPosterior pair(const Eigen::VectorXd& x1, const Eigen::VectorXd& x2, bool gradient) const;
  // Means and standard deviations at the rows of U (utility units).
  void predict(const Eigen::MatrixXd& U, Eigen::VectorXd& mean, Eigen::VectorXd& std) const;
  // Joint covariance of u at the rows of U.
  Eigen::MatrixXd covariance(const Eigen::MatrixXd& U) const;

 private:
  Eigen::VectorXd q(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd dq(const Eigen::VectorXd& x) const;  // dim x m: column k = d q_k / dx

  Kernel kernel_;
  Eigen::MatrixXd X_;
  std::vector<int> first_, second_;
  Eigen::VectorXd beta_;
  Eigen::MatrixXd S_;
};

}  // namespace prefpush::engine
