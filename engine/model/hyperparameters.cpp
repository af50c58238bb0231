#include "model/hyperparameters.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "model/delta_space.hpp"
#include "model/laplace.hpp"
#include "model/lengthscale_prior.hpp"
#include "model/outputscale_selection.hpp"

namespace prefpush::engine {
namespace {
const double kOsLogMean = std::log(2.0);
constexpr double kOsLogSd = 0.75;

struct Objective {
  const PreferenceData* data;
  DifferenceSites sites;
  KernelType type;
  double threshold;
  Eigen::VectorXd warm;
  const StopAsked* stop = nullptr;
  bool stopped = false;
};

double negative_log_posterior(unsigned n, const double* x, double* grad, void* raw) {
  auto* obj = static_cast<Objective*>(raw);
  // NLopt turns any other exception into a generic failure; this one ends its run (which may
  // still call once more: stopped holds the answer).
  if (obj->stopped || (obj->stop && *obj->stop && (*obj->stop)())) {
    obj->stopped = true;
    throw nlopt::forced_stop();
  }
  const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(x, n);
  const Kernel k = theta_to_kernel(obj->type, theta);
  const Eigen::MatrixXd M = difference_prior(*obj->data, obj->sites, k);
  const auto dM = difference_prior_gradients(*obj->data, obj->sites, k, M);
  const LaplaceResult r =
      laplace_delta(M, obj->sites.outcome, obj->threshold, obj->warm, &dM, obj->sites.pair);
  Eigen::VectorXd gprior;
  const double lp = log_hyperprior(theta, &gprior);
  const double value = r.log_evidence + lp;
  if (!std::isfinite(value)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return 1e100;
  }
  obj->warm = r.beta;
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = -(r.gradient[i] + gprior[i]);
  return -value;
}

}  // namespace

double log_hyperprior(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  const Eigen::Index d = theta.size() - 1;
  double lp = 0;
  if (grad) grad->resize(theta.size());
  const LengthscalePrior prior(static_cast<int>(d));
  for (Eigen::Index j = 0; j < d; ++j) {
    double dj = 0;
    lp += prior.log_density(theta[j], &dj);
    if (grad) (*grad)[j] = dj;
  }
  const double z = (theta[d] - kOsLogMean) / kOsLogSd;
  lp += -0.5 * z * z;
  if (grad) (*grad)[d] = -z / kOsLogSd;
  return lp;
}

Kernel default_kernel(KernelType type, int dim) {
  return Kernel{type, Eigen::VectorXd::Constant(dim, LengthscalePrior(dim).mode()), 2.0};
}

Eigen::VectorXd kernel_to_theta(const Kernel& k) {
  Eigen::VectorXd theta(k.dim() + 1);
  theta.head(k.dim()) = k.lengthscales.array().log();
  theta[k.dim()] = std::log(k.outputscale);
  return theta;
}

Kernel theta_to_kernel(KernelType type, const Eigen::VectorXd& theta) {
  const Eigen::Index d = theta.size() - 1;
  return Kernel{type, theta.head(d).array().exp(), std::exp(theta[d])};
}

HyperFitResult fit_preference_hyperparameters(const PreferenceData& data, const Kernel& current,
                                              double threshold, int starts, Rng& rng,
                                              const Eigen::VectorXd& warm_beta,
                                              OutputscaleEvidence evidence,
                                              double fixed_outputscale, const StopAsked& stop) {
  const int d = static_cast<int>(data.X.cols());
  const HyperBounds b;
  std::vector<double> lower(d + 1), upper(d + 1);
  for (int j = 0; j < d; ++j) {
    lower[j] = std::log(b.lengthscale_min);
    upper[j] = std::log(b.lengthscale_max);
  }
  const bool fixed = fixed_outputscale > 0;
  lower[d] = std::log(fixed ? fixed_outputscale : b.outputscale_min);
  upper[d] = std::log(fixed ? fixed_outputscale : b.outputscale_max);

  std::vector<Eigen::VectorXd> start_points;
  if (current.lengthscales.size() == d) start_points.push_back(kernel_to_theta(current));
  if (static_cast<int>(start_points.size()) < starts)
    start_points.push_back(kernel_to_theta(default_kernel(current.type, d)));
  while (static_cast<int>(start_points.size()) < std::max(starts, 1)) {
    Eigen::VectorXd t(d + 1);
    // Lengthscales log-uniform over [0.1, 2], outputscale from its prior.
    for (int j = 0; j < d; ++j) t[j] = std::log(0.1) + rng.uniform() * std::log(20.0);
    t[d] = kOsLogMean + kOsLogSd * rng.normal();
    start_points.push_back(t);
  }

  Objective obj{&data, difference_sites(data), current.type, threshold, warm_beta, &stop};
  HyperFitResult best;
  best.log_posterior = -std::numeric_limits<double>::infinity();
  for (const auto& s : start_points) {
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(d + 1));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(negative_log_posterior, &obj);
    opt.set_maxeval(60);
    opt.set_ftol_rel(1e-7);
    opt.set_xtol_rel(1e-5);
    std::vector<double> x(d + 1);
    for (int j = 0; j <= d; ++j) x[j] = std::min(std::max(s[j], lower[j]), upper[j]);
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      if (obj.stopped) throw Stopped("the hyperparameter fit stopped");
      // NLopt throws on roundoff-limited or failed line searches; x holds the best point so far.
      f = negative_log_posterior(static_cast<unsigned>(d + 1), x.data(), nullptr, &obj);
    }
    if (std::isfinite(f) && -f > best.log_posterior) {
      best.log_posterior = -f;
      best.kernel = theta_to_kernel(current.type, Eigen::Map<Eigen::VectorXd>(x.data(), d + 1));
    }
  }
  const bool has_current = current.lengthscales.size() == d && current.outputscale > 0;
  if (!std::isfinite(best.log_posterior))
    best.kernel = has_current ? current : default_kernel(current.type, d);
  if (fixed) best.kernel.outputscale = fixed_outputscale;  // exactly, whatever the bounds' exp-log
  if (fixed || evidence == OutputscaleEvidence::laplace) return best;
  // The outputscale by the EP evidence, climbing from the last choice on a warm refit.
  Kernel k = best.kernel;
  if (has_current && starts <= 1) k.outputscale = current.outputscale;
  best.kernel.outputscale =
      select_outputscale(data, k, threshold, !has_current || starts > 1, stop);
  return best;
}

}  // namespace prefpush::engine
