#include "model/duel_space.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/message_text.hpp"

namespace prefpush::engine {

DuelSpace::DuelSpace(Kernel kernel, Eigen::MatrixXd first, Eigen::MatrixXd second,
                     std::vector<Outcome> outcomes, double indifference)
    : kernel_(std::move(kernel)),
      first_(std::move(first)),
      second_(std::move(second)),
      outcomes_(std::move(outcomes)),
      indifference_(indifference) {
  const Eigen::Index t = first_.rows();
  if (second_.rows() != t || static_cast<Eigen::Index>(outcomes_.size()) != t)
    throw std::invalid_argument("DuelSpace: first (" + std::to_string(t) + " rows), second (" +
                                std::to_string(second_.rows()) + " rows) and outcomes (" +
                                std::to_string(outcomes_.size()) + ") must have the same length");
  if (t == 0) {  // any 0-row shape means "no comparisons"; give the blocks the kernel's width
    first_.resize(0, kernel_.dim());
    second_.resize(0, kernel_.dim());
  }
  if (t > 0 && (first_.cols() != kernel_.dim() || second_.cols() != kernel_.dim()))
    throw std::invalid_argument("DuelSpace: points must have " + std::to_string(kernel_.dim()) +
                                " columns (kernel dimension)");
  if (!first_.allFinite() || !second_.allFinite())
    throw std::invalid_argument("DuelSpace: points must be finite");
  if (!std::isfinite(indifference_) || indifference_ < 0.0)
    throw std::invalid_argument("DuelSpace: indifference must be finite and >= 0, got " +
                                shortest_text(indifference_));

  constexpr double inf = std::numeric_limits<double>::infinity();
  lower_.resize(t);
  upper_.resize(t);
  for (Eigen::Index i = 0; i < t; ++i) {
    switch (outcomes_[static_cast<std::size_t>(i)]) {
      case Outcome::a_better:  // v = u_2 - u_1 + noise < -delta
        lower_[i] = -inf;
        upper_[i] = -indifference_;
        break;
      case Outcome::b_better:
        lower_[i] = indifference_;
        upper_[i] = inf;
        break;
      case Outcome::tie:
        if (indifference_ <= 0.0)
          throw std::invalid_argument("DuelSpace: comparison " + std::to_string(i) +
                                      " is a tie, which needs indifference > 0");
        lower_[i] = -indifference_;
        upper_[i] = indifference_;
        break;
    }
  }

  // K_v = A (K_flat + sigma^2 I) A^T written out blockwise: with K12[i, j] = k(x_{i,1}, x_{j,2}),
  // Cov(v_i, v_j) = K22 - K12^T - K12 + K11 + 2 sigma^2 delta_ij.
  if (t > 0) {
    const Eigen::MatrixXd K11 = kernel_.gram(first_);
    const Eigen::MatrixXd K22 = kernel_.gram(second_);
    const Eigen::MatrixXd K12 = kernel_.cross(first_, second_);
    K_v_ = K11 + K22 - K12 - K12.transpose();
    K_v_ = 0.5 * (K_v_ + K_v_.transpose());
    K_v_.diagonal().array() += 2.0 * kEvaluationNoiseVariance;
  } else {
    K_v_.resize(0, 0);
  }
  llt_.compute(K_v_);
  if (llt_.info() != Eigen::Success)
    throw std::runtime_error("DuelSpace: K_v is not positive definite (kernel gives NaN?)");
}

Eigen::MatrixXd DuelSpace::flat_points() const {
  Eigen::MatrixXd X(2 * first_.rows(), dim());
  X << first_, second_;
  return X;
}

Eigen::VectorXd DuelSpace::difference(const Eigen::VectorXd& flat_values) const {
  const Eigen::Index t = first_.rows();
  if (flat_values.size() != 2 * t)
    throw std::invalid_argument("DuelSpace::difference: need 2t = " + std::to_string(2 * t) +
                                " values");
  return flat_values.tail(t) - flat_values.head(t);
}

Eigen::MatrixXd DuelSpace::cross_covariance(const Eigen::MatrixXd& X) const {
  return kernel_.cross(X, second_) - kernel_.cross(X, first_);
}

Eigen::MatrixXd DuelSpace::cross_covariance_grad(const Eigen::VectorXd& x) const {
  return kernel_.grad_x(x, second_) - kernel_.grad_x(x, first_);
}

}  // namespace prefpush::engine
