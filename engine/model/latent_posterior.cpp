#include "model/latent_posterior.hpp"

namespace prefpush::engine {

LatentPosterior::LatentPosterior(Kernel kernel, Eigen::MatrixXd X, std::vector<int> first,
                                 std::vector<int> second, Eigen::VectorXd beta, Eigen::MatrixXd S)
    : kernel_(std::move(kernel)),
      X_(std::move(X)),
      first_(std::move(first)),
      second_(std::move(second)),
      beta_(std::move(beta)),
      S_(std::move(S)) {}

Eigen::VectorXd LatentPosterior::q(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd kx = kernel_.column(x, X_);
  Eigen::VectorXd out(static_cast<Eigen::Index>(first_.size()));
  for (std::size_t k = 0; k < first_.size(); ++k)
    out[static_cast<Eigen::Index>(k)] = kx[first_[k]] - kx[second_[k]];
  return out;
}

Eigen::MatrixXd LatentPosterior::dq(const Eigen::VectorXd& x) const {
  const Eigen::MatrixXd G = kernel_.grad_x(x, X_);  // dim x n
  Eigen::MatrixXd out(x.size(), static_cast<Eigen::Index>(first_.size()));
  for (std::size_t k = 0; k < first_.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = G.col(first_[k]) - G.col(second_[k]);
  return out;
}

double LatentPosterior::mean(const Eigen::VectorXd& x) const {
  if (first_.empty()) return 0.0;
  return q(x).dot(beta_);
}

PointPosterior LatentPosterior::at(const Eigen::VectorXd& x, bool gradient) const {
  PointPosterior p;
  const double prior = kernel_.outputscale;  // stationary: k(x, x) is constant
  if (first_.empty()) {
    p.var = prior;
    if (gradient) p.dmean = p.dvar = Eigen::VectorXd::Zero(x.size());
    return p;
  }
  const Eigen::VectorXd qx = q(x);
  const Eigen::VectorXd Sq = S_ * qx;
  p.mean = qx.dot(beta_);
  p.var = std::max(prior - qx.dot(Sq), 0.0);
  if (gradient) {
    const Eigen::MatrixXd J = dq(x);
    p.dmean = J * beta_;
    p.dvar = -2.0 * J * Sq;
  }
  return p;
}

PairPosterior LatentPosterior::pair(const Eigen::VectorXd& x1, const Eigen::VectorXd& x2,
                                    bool gradient) const {
  PairPosterior p;
  const double prior = kernel_.outputscale;
  const double k12 = kernel_(x1, x2);
  const Eigen::Index d = x1.size();
  if (first_.empty()) {
    p.var1 = p.var2 = prior;
    p.cov = k12;
    if (gradient) {
      p.dmean1 = p.dmean2 = p.dvar1 = p.dvar2 = Eigen::VectorXd::Zero(d);
      p.dcov_dx1 = kernel_.grad_x(x1, x2.transpose()).col(0);
      p.dcov_dx2 = kernel_.grad_x(x2, x1.transpose()).col(0);
    }
    return p;
  }
  const Eigen::VectorXd q1 = q(x1), q2 = q(x2);
  const Eigen::VectorXd Sq1 = S_ * q1, Sq2 = S_ * q2;
  p.mean1 = q1.dot(beta_);
  p.mean2 = q2.dot(beta_);
  p.var1 = std::max(prior - q1.dot(Sq1), 0.0);
  p.var2 = std::max(prior - q2.dot(Sq2), 0.0);
  p.cov = k12 - q1.dot(Sq2);
  if (gradient) {
    const Eigen::MatrixXd J1 = dq(x1), J2 = dq(x2);
    p.dmean1 = J1 * beta_;
    p.dmean2 = J2 * beta_;
    p.dvar1 = -2.0 * J1 * Sq1;
    p.dvar2 = -2.0 * J2 * Sq2;
    p.dcov_dx1 = kernel_.grad_x(x1, x2.transpose()).col(0) - J1 * Sq2;
    p.dcov_dx2 = kernel_.grad_x(x2, x1.transpose()).col(0) - J2 * Sq1;
  }
  return p;
}

void LatentPosterior::predict(const Eigen::MatrixXd& U, Eigen::VectorXd& mean,
                              Eigen::VectorXd& std) const {
  mean.resize(U.rows());
  std.resize(U.rows());
  for (Eigen::Index r = 0; r < U.rows(); ++r) {
    const PointPosterior p = at(U.row(r).transpose(), false);
    mean[r] = p.mean;
    std[r] = std::sqrt(p.var);
  }
}

Eigen::MatrixXd LatentPosterior::covariance(const Eigen::MatrixXd& U) const {
  Eigen::MatrixXd C = kernel_.cross(U, U);
  if (first_.empty()) return C;
  Eigen::MatrixXd Q(static_cast<Eigen::Index>(first_.size()), U.rows());
  for (Eigen::Index r = 0; r < U.rows(); ++r) Q.col(r) = q(U.row(r).transpose());
  C.noalias() -= Q.transpose() * S_ * Q;
  return C;
}

}  // namespace prefpush::engine
