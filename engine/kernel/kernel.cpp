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
  const Eigen::VectorXd inv2 = lengthscales.cwiseInverse().cwiseAbs2();
  Eigen::MatrixXd G(dim(), Y.rows());
  for (Eigen::Index j = 0; j < Y.rows(); ++j) {
    const Eigen::VectorXd diff = x - Y.row(j).transpose();
    const double r2 = diff.cwiseProduct(diff).dot(inv2);
    G.col(j) = 2.0 * dk_dr2(r2) * diff.cwiseProduct(inv2);
  }
  return G;
}

Eigen::MatrixXd Kernel::gram_dlog_lengthscale(const Eigen::MatrixXd& X, int j) const {
  const Eigen::Index n = X.rows();
  const Eigen::VectorXd inv2 = lengthscales.cwiseInverse().cwiseAbs2();
  Eigen::MatrixXd D(n, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    D(a, a) = 0.0;
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const Eigen::VectorXd diff = X.row(a) - X.row(b);
      const double r2 = diff.cwiseProduct(diff).dot(inv2);
      // d r2 / d log l_j = -2 (x_j - y_j)^2 / l_j^2.
      const double v = dk_dr2(r2) * (-2.0 * diff[j] * diff[j] * inv2[j]);
      D(a, b) = v;
      D(b, a) = v;
    }
  }
  return D;
}

}  // namespace prefpush::engine
