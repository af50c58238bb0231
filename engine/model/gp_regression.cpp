#include "model/gp_regression.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "model/delta_space.hpp"
#include "model/lengthscale_prior.hpp"

namespace prefpush::engine {
namespace {
double log_prior(const Eigen::VectorXd& th, Eigen::VectorXd* g) {
  const Eigen::Index d = th.size() - 2;
  double lp = 0;
  if (g) g->setZero(th.size());
  const LengthscalePrior prior(static_cast<int>(d));
  for (Eigen::Index j = 0; j < d; ++j) {
    double dj = 0;
    lp += prior.log_density(th[j], &dj);
    if (g) (*g)[j] = dj;
  }
  const double zo = th[d] / 1.0, zn = (th[d + 1] - std::log(1e-2)) /
                                      2.0;  // outputscale ~ LN(0,1), noise ~ LN(log 0.01, 2)
  lp += -0.5 * zo * zo - 0.5 * zn * zn;
  if (g) (*g)[d] = -zo, (*g)[d + 1] = -zn / 2.0;
  return lp;
}

struct Data {
  const Eigen::MatrixXd* X;
  const Eigen::VectorXd* y;
  KernelType type;
};

double objective(unsigned n, const double* x, double* grad, void* raw) {
  const auto* d = static_cast<Data*>(raw);
  const Eigen::VectorXd th = Eigen::Map<const Eigen::VectorXd>(x, n);
  const Eigen::Index dim = th.size() - 2;
  const Kernel k{d->type, th.head(dim).array().exp(), std::exp(th[dim])};
  Eigen::VectorXd g, gp;
  const double v =
      GpRegression::log_marginal(*d->X, *d->y, k, std::exp(th[dim + 1]), grad ? &g : nullptr) +
      log_prior(th, grad ? &gp : nullptr);
  if (!std::isfinite(v)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return 1e100;
  }
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = -(g[i] + gp[i]);
  return -v;
}
}  // namespace

double GpRegression::log_marginal(const Eigen::MatrixXd& X, const Eigen::VectorXd& ys,
                                  const Kernel& k, double noise, Eigen::VectorXd* grad) {
  const Eigen::Index n = X.rows();
  const Eigen::MatrixXd K0 = k.gram(X);
  Eigen::MatrixXd K = K0;
  K.diagonal().array() += noise;
  Eigen::LLT<Eigen::MatrixXd> llt;
  if (!robust_cholesky(K, llt)) return -std::numeric_limits<double>::infinity();
  const Eigen::VectorXd alpha = llt.solve(ys);
  const double v = -0.5 * ys.dot(alpha) - llt.matrixLLT().diagonal().array().log().sum() -
                   0.5 * n * std::log(2 * M_PI);
  if (grad) {
    const Eigen::MatrixXd Q =
        alpha * alpha.transpose() - llt.solve(Eigen::MatrixXd::Identity(n, n));
    grad->resize(k.dim() + 2);
    for (int j = 0; j < k.dim(); ++j)
      (*grad)[j] = 0.5 * Q.cwiseProduct(k.gram_dlog_lengthscale(X, j)).sum();
    (*grad)[k.dim()] = 0.5 * Q.cwiseProduct(K0).sum();
    (*grad)[k.dim() + 1] = 0.5 * noise * Q.trace();
  }
  return v;
}

GpRegression::GpRegression(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, Kernel kernel,
                           double noise, bool fit)
    : X_(X), kernel_(std::move(kernel)), noise_(noise) {
  y_mean_ = y.mean();
  const double var = (y.array() - y_mean_).square().mean();
  y_sd_ = var > 1e-300 ? std::sqrt(var) : 1.0;
  ys_ = (y.array() - y_mean_) / y_sd_;
  if (fit) {
    const int d = kernel_.dim();
    std::vector<double> lo(d + 2), hi(d + 2);
    for (int j = 0; j < d; ++j) lo[j] = std::log(0.02), hi[j] = std::log(10.0);
    lo[d] = std::log(0.05), hi[d] = std::log(20.0);
    lo[d + 1] = std::log(1e-6), hi[d + 1] = std::log(1.0);
    Data data{&X_, &ys_, kernel_.type};
    double best = std::numeric_limits<double>::infinity();
    std::vector<std::vector<double>> starts(2, std::vector<double>(d + 2));
    for (int j = 0; j < d; ++j)
      starts[0][j] = std::log(kernel_.lengthscales[j]),
      starts[1][j] = std::log(LengthscalePrior(d).mode());
    starts[0][d] = std::log(kernel_.outputscale), starts[1][d] = 0.0;
    starts[0][d + 1] = std::log(noise_), starts[1][d + 1] = std::log(1e-2);
    for (auto x : starts) {
      for (int j = 0; j < d + 2; ++j) x[j] = std::clamp(x[j], lo[j], hi[j]);
      nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(d + 2));
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      opt.set_min_objective(objective, &data);
      opt.set_maxeval(100);
      opt.set_ftol_rel(1e-8);
      double f = 0;
      try {
        opt.optimize(x, f);
      } catch (const std::exception&) {
        f = objective(static_cast<unsigned>(d + 2), x.data(), nullptr, &data);
      }
      if (f < best) {
        best = f;
        for (int j = 0; j < d; ++j) kernel_.lengthscales[j] = std::exp(x[j]);
        kernel_.outputscale = std::exp(x[d]);
        noise_ = std::exp(x[d + 1]);
      }
    }
  }
  factor();
}

void GpRegression::factor() {
  Eigen::MatrixXd K = kernel_.gram(X_);
  K.diagonal().array() += noise_;
  robust_cholesky(K, llt_);
  alpha_ = llt_.solve(ys_);
}

void GpRegression::predict(const Eigen::VectorXd& x, double& mean, double& var,
                           Eigen::VectorXd* dmean, Eigen::VectorXd* dvar) const {
  const Eigen::VectorXd kx = kernel_.column(x, X_);
  const Eigen::VectorXd v = llt_.solve(kx);
  mean = y_mean_ + y_sd_ * kx.dot(alpha_);
  var = y_sd_ * y_sd_ * std::max(kernel_.outputscale - kx.dot(v), 0.0);
  if (dmean || dvar) {
    const Eigen::MatrixXd G = kernel_.grad_x(x, X_);
    if (dmean) *dmean = y_sd_ * G * alpha_;
    if (dvar) *dvar = -2.0 * y_sd_ * y_sd_ * G * v;
  }
}

}  // namespace prefpush::engine
