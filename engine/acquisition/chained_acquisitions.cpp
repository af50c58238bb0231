#include "acquisition/chained_acquisitions.hpp"

#include <cmath>
#include <utility>

#include "acquisition/acquisitions.hpp"

namespace prefpush::engine {

double eubo_of_pair(const LatentPosterior& post, const Eigen::VectorXd& x1,
                    const Eigen::VectorXd& x2, Eigen::VectorXd* g1, Eigen::VectorXd* g2) {
  const bool grad = g1 != nullptr || g2 != nullptr;
  const PairPosterior p = post.pair(x1, x2, grad);
  const double v = p.var1 + p.var2 - 2.0 * p.cov;
  const bool floored = v < kEuboSigmaJitter;
  const double s = std::sqrt(floored ? kEuboSigmaJitter : v);
  const EuboTerms t = expected_utility_of_best_option(p.mean1, p.mean2, s);
  const double ds = floored ? 0.0 : t.d_s / (2.0 * s);
  if (g1) *g1 = t.d_mean1 * p.dmean1 + ds * (p.dvar1 - 2.0 * p.dcov_dx1);
  if (g2) *g2 = t.d_mean2 * p.dmean2 + ds * (p.dvar2 - 2.0 * p.dcov_dx2);
  return t.value;
}

AcquisitionFn eubo_joint(const LatentPosterior& post, int dim) {
  return [&post, dim](const Eigen::VectorXd& z, Eigen::VectorXd* grad) {
    Eigen::VectorXd g1, g2;
    const double v =
        eubo_of_pair(post, z.head(dim), z.tail(dim), grad ? &g1 : nullptr, grad ? &g2 : nullptr);
    if (grad) {
      grad->resize(2 * dim);
      grad->head(dim) = g1;
      grad->tail(dim) = g2;
    }
    return v;
  };
}

AcquisitionFn eubo_against(const LatentPosterior& post, Eigen::VectorXd x1) {
  return [&post, x1 = std::move(x1)](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    return eubo_of_pair(post, x1, x, nullptr, grad);
  };
}

AcquisitionFn ei_against(const LatentPosterior& post, Eigen::VectorXd x1) {
  return [&post, x1 = std::move(x1)](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const PairPosterior p = post.pair(x, x1, grad != nullptr);
    const double var = p.var1 + p.var2 - 2.0 * p.cov;
    const double sd = std::sqrt(std::max(var, 0.0));
    const EiTerms e = expected_improvement(p.mean1 - p.mean2, sd, 0.0);
    if (grad)
      *grad = e.d_mean * p.dmean1 +
              (sd > 1e-12 ? e.d_sd * 0.5 / sd : 0.0) * (p.dvar1 - 2.0 * p.dcov_dx1);
    return e.value;
  };
}

AcquisitionFn muc_against(const LatentPosterior& post, Eigen::VectorXd x1) {
  return [&post, x1 = std::move(x1)](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const PairPosterior p = post.pair(x, x1, grad != nullptr);
    const double mg = (p.mean1 - p.mean2) / std::sqrt(2.0);
    const double sg2 = std::max(p.var1 + p.var2 - 2.0 * p.cov, 0.0) / 2.0;
    const MucTerms t = maximally_uncertain_challenge(mg, sg2);
    if (grad)
      *grad = t.d_mg * p.dmean1 / std::sqrt(2.0) + t.d_sg2 * (p.dvar1 - 2.0 * p.dcov_dx1) / 2.0;
    return t.value;
  };
}

AcquisitionFn hb_ei(std::shared_ptr<const ConditionalPosterior> post, double incumbent) {
  return [post = std::move(post), incumbent](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const ConditionalPosterior::PointMoments m = post->at(x, grad != nullptr);
    // The reference aborts on a zero variance; EI then degenerates to the plain improvement.
    const double sd = std::sqrt(std::max(m.variance, 0.0));
    const EiTerms e = expected_improvement(m.mean[0], sd, incumbent);
    if (grad)
      *grad =
          e.d_mean * m.mean_grad.col(0) + (sd > 1e-12 ? e.d_sd * 0.5 / sd : 0.0) * m.variance_grad;
    return e.value;
  };
}

AcquisitionFn hb_ucb(std::shared_ptr<const ConditionalPosterior> post, double beta_sqrt) {
  return [post = std::move(post), beta_sqrt](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const ConditionalPosterior::PointMoments m = post->at(x, grad != nullptr);
    const double sd = std::sqrt(std::max(m.variance, 0.0));
    if (grad)
      *grad = m.mean_grad.col(0) + (sd > 1e-12 ? beta_sqrt * 0.5 / sd : 0.0) * m.variance_grad;
    return m.mean[0] + beta_sqrt * sd;
  };
}

}  // namespace prefpush::engine
