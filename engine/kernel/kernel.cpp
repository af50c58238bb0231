#include "kernel/kernel.hpp"

#include <cmath>
#include <stdexcept>

namespace prefpush::engine {

KernelType kernel_type_from_string(const std::string& s) {
  if (s == "se") return KernelType::se;
  if (s == "matern52") return KernelType::matern52;
  throw std::invalid_argument("kernel: '" + s + "' is not one of se, matern52");
}

double Kernel::of_r2(double r2) const {
  if (type == KernelType::se) return outputscale * std::exp(-0.5 * r2);
  const double r = std::sqrt(std::max(r2, 0.0));
  const double s5r = std::sqrt(5.0) * r;
  return outputscale * (1.0 + s5r + 5.0 * r2 / 3.0) * std::exp(-s5r);
}

double Kernel::dk_dr2(double r2) const {
  if (type == KernelType::se) return -0.5 * outputscale * std::exp(-0.5 * r2);
  // Matérn 5/2: dk/dr = -(5/3) r (1 + sqrt5 r) e^{-sqrt5 r} sigma^2, and dr2 = 2 r dr, so the
  // derivative in r2 is finite at r = 0: -(5/6)(1 + sqrt5 r) e^{-sqrt5 r} sigma^2.
  const double r = std::sqrt(std::max(r2, 0.0));
  const double s5r = std::sqrt(5.0) * r;
  return -outputscale * (5.0 / 6.0) * (1.0 + s5r) * std::exp(-s5r);
}

double Kernel::operator()(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const {
  return of_r2((x - y).cwiseQuotient(lengthscales).squaredNorm());
}

Eigen::VectorXd Kernel::column(const Eigen::VectorXd& x, const Eigen::MatrixXd& Y) const {
  const Eigen::ArrayXd inv2 = lengthscales.array().inverse().square();
  const Eigen::VectorXd r2 =
      ((Y.rowwise() - x.transpose()).array().square().rowwise() * inv2.transpose())
          .rowwise()
          .sum()
          .matrix();
  return r2.unaryExpr([this](double v) { return of_r2(v); });
}

Eigen::MatrixXd Kernel::cross(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) const {
  const Eigen::VectorXd inv = lengthscales.cwiseInverse();
  const Eigen::MatrixXd Xs = X * inv.asDiagonal();
  const Eigen::MatrixXd Ys = Y * inv.asDiagonal();
  const Eigen::VectorXd xn = Xs.rowwise().squaredNorm();
  const Eigen::VectorXd yn = Ys.rowwise().squaredNorm();
  Eigen::MatrixXd R2 = (-2.0 * Xs * Ys.transpose()).colwise() + xn;
  R2.rowwise() += yn.transpose();
  return R2.unaryExpr([this](double r2) { return of_r2(std::max(r2, 0.0)); });
}

Eigen::MatrixXd Kernel::grad_x(const Eigen::VectorXd& x, const Eigen::MatrixXd& Y) const {
  // d k / d x = 2 k'(r2) (x - y) / l^2, for all rows y of Y at once.
  const Eigen::ArrayXd inv2 = lengthscales.array().inverse().square();
  const Eigen::ArrayXXd diff = (-(Y.rowwise() - x.transpose())).array();  // n x d: x - y
  const Eigen::ArrayXd r2 = (diff.square().rowwise() * inv2.transpose()).rowwise().sum();
  const Eigen::ArrayXd dk = r2.unaryExpr([this](double v) { return 2.0 * dk_dr2(v); });
  return ((diff.rowwise() * inv2.transpose()).colwise() * dk).matrix().transpose();
}

Eigen::MatrixXd Kernel::gram_dlog_lengthscale(const Eigen::MatrixXd& X, int j) const {
  const Eigen::Index n = X.rows();
  const Eigen::VectorXd inv = lengthscales.cwiseInverse();
  const Eigen::MatrixXd Xs = X * inv.asDiagonal();
  const Eigen::VectorXd xn = Xs.rowwise().squaredNorm();
  Eigen::MatrixXd R2 = (-2.0 * Xs * Xs.transpose()).colwise() + xn;
  R2.rowwise() += xn.transpose();
  Eigen::MatrixXd D(n, n);
  for (Eigen::Index b = 0; b < n; ++b)
    for (Eigen::Index a = 0; a < n; ++a) {
      // d r2 / d log l_j = -2 (x_j - y_j)^2 / l_j^2.
      const double dj = Xs(a, j) - Xs(b, j);
      D(a, b) = a == b ? 0.0 : dk_dr2(std::max(R2(a, b), 0.0)) * (-2.0 * dj * dj);
    }
  return D;
}

}  // namespace prefpush::engine
