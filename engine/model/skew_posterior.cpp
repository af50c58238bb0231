#include "model/skew_posterior.hpp"

#include <stdexcept>
#include <string>

namespace prefpush::engine {

ConditionalPosterior::ConditionalPosterior(const DuelSpace& space, const Eigen::MatrixXd& v_samples)
    : space_(space) {
  if (v_samples.cols() != space_.comparisons())
    throw std::invalid_argument(
        "ConditionalPosterior: v_samples must have t = " + std::to_string(space_.comparisons()) +
        " columns, got " + std::to_string(v_samples.cols()));
  weights_ = space_.solve(v_samples.transpose());
}

Eigen::MatrixXd ConditionalPosterior::mean(const Eigen::MatrixXd& X) const {
  return space_.cross_covariance(X) * weights_;
}

Eigen::VectorXd ConditionalPosterior::variance(const Eigen::MatrixXd& X) const {
  // k(x, x) - c^T K_v^{-1} c = k(x, x) - |L^{-1} c|^2 (the kernel is stationary: k(x, x) = k(0)).
  const Eigen::MatrixXd W =
      space_.covariance_llt().matrixL().solve(space_.cross_covariance(X).transpose());
  const double prior = space_.kernel().of_r2(0.0);
  return (prior - W.colwise().squaredNorm().transpose().array()).max(0.0).matrix();
}

Eigen::MatrixXd ConditionalPosterior::covariance(const Eigen::MatrixXd& X) const {
  const Eigen::MatrixXd W =
      space_.covariance_llt().matrixL().solve(space_.cross_covariance(X).transpose());
  Eigen::MatrixXd C = space_.kernel().gram(X);
  C.noalias() -= W.transpose() * W;
  return 0.5 * (C + C.transpose());
}

ConditionalPosterior::PointMoments ConditionalPosterior::at(const Eigen::VectorXd& x,
                                                            bool gradient) const {
  const Eigen::VectorXd c = space_.cross_covariance(x.transpose()).transpose();  // t
  const Eigen::VectorXd s = space_.solve(c);                                     // K_v^{-1} c
  PointMoments m;
  m.mean = weights_.transpose() * c;
  m.variance = std::max(space_.kernel().of_r2(0.0) - c.dot(s), 0.0);
  if (gradient) {
    const Eigen::MatrixXd G = space_.cross_covariance_grad(x);  // d x t
    m.mean_grad = G * weights_;
    m.variance_grad = -2.0 * G * s;
  }
  return m;
}

}  // namespace prefpush::engine
