#include "model/sample_path.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace prefpush::engine {
namespace {

// Degrees of freedom of the Student-t spectral density of Matérn 5/2: 2 nu with nu = 5/2.
constexpr int kMaternDof = 5;

}  // namespace

SamplePaths::SamplePaths(const DuelSpace& space, const Eigen::MatrixXd& v_samples, int features,
                         Rng& rng)
    : space_(space) {
  if (features < 1)
    throw std::invalid_argument("SamplePaths: features must be >= 1, got " +
                                std::to_string(features));
  const int t = space_.comparisons();
  if (v_samples.cols() != t)
    throw std::invalid_argument("SamplePaths: v_samples must have t = " + std::to_string(t) +
                                " columns, got " + std::to_string(v_samples.cols()));
  const Kernel& k = space_.kernel();
  const int d = k.dim();
  const Eigen::Index S = v_samples.rows();
  const int M = features;

  // Draw order is part of the contract (portable streams): frequencies and phases feature by
  // feature, then weights path by path, then the prior noise path by path.
  frequencies_.resize(M, d);
  phases_.resize(M);
  for (int m = 0; m < M; ++m) {
    for (int j = 0; j < d; ++j) frequencies_(m, j) = rng.normal();
    if (k.type == KernelType::matern52) {
      // omega = z sqrt(nu' / g), g ~ chi^2_nu' as a sum of nu' squared normals (nu' = 5).
      double g = 0.0;
      for (int q = 0; q < kMaternDof; ++q) {
        const double e = rng.normal();
        g += e * e;
      }
      frequencies_.row(m) *= std::sqrt(kMaternDof / g);
    }
    phases_[m] = 2.0 * std::numbers::pi * rng.uniform();
  }
  frequencies_ = frequencies_ * k.lengthscales.cwiseInverse().asDiagonal();

  weights_.resize(M, S);
  for (Eigen::Index s = 0; s < S; ++s)
    for (int m = 0; m < M; ++m) weights_(m, s) = rng.normal();
  weights_ *= std::sqrt(2.0 * k.outputscale / M);

  // Pathwise update: K_v^{-1} (v_s - A (u_prior(X_flat) + eps)).
  Eigen::MatrixXd flat = prior_values(space_.flat_points());  // 2t x S
  for (Eigen::Index s = 0; s < S; ++s)
    for (Eigen::Index i = 0; i < flat.rows(); ++i)
      flat(i, s) += std::sqrt(kEvaluationNoiseVariance) * rng.normal();
  const Eigen::MatrixXd v_prior = flat.bottomRows(t) - flat.topRows(t);  // A applied per column
  update_ = space_.solve(v_samples.transpose() - v_prior);
}

Eigen::MatrixXd SamplePaths::prior_values(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd arg = X * frequencies_.transpose();  // n x M
  arg.rowwise() += phases_.transpose();
  return arg.array().cos().matrix() * weights_;
}

Eigen::MatrixXd SamplePaths::values(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd out = prior_values(X);
  out.noalias() += space_.cross_covariance(X) * update_;
  return out;
}

Eigen::VectorXd SamplePaths::value(const Eigen::VectorXd& x) const {
  const Eigen::ArrayXd arg = (frequencies_ * x + phases_).array();
  Eigen::VectorXd out = weights_.transpose() * arg.cos().matrix();
  out.noalias() += update_.transpose() * space_.cross_covariance(x.transpose()).transpose();
  return out;
}

Eigen::VectorXd SamplePaths::value_and_gradient(const Eigen::VectorXd& x,
                                                Eigen::MatrixXd& gradient) const {
  const Eigen::ArrayXd arg = (frequencies_ * x + phases_).array();
  // d/dx cos(omega . x + b) = -sin(omega . x + b) omega. The sines are evaluated once into an
  // array: a diagonal of an unevaluated sin() expression is recomputed inside the product (that
  // made this function 4x slower than value()).
  const Eigen::ArrayXd minus_sin = -arg.sin();
  const Eigen::MatrixXd scaled = frequencies_.transpose() * minus_sin.matrix().asDiagonal();
  gradient.noalias() = scaled * weights_;  // d x M times M x S: no M x S temporary
  gradient.noalias() += space_.cross_covariance_grad(x) * update_;
  Eigen::VectorXd out = weights_.transpose() * arg.cos().matrix();
  out.noalias() += update_.transpose() * space_.cross_covariance(x.transpose()).transpose();
  return out;
}

}  // namespace prefpush::engine
