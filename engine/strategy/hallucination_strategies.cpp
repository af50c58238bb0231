#include "strategy/hallucination_strategies.hpp"

#include <cmath>
#include <memory>

#include "acquisition/acquisitions.hpp"
#include "model/skew_posterior.hpp"

namespace prefpush::engine {

AcquisitionFn HbEiStrategy::acquisition(const OptimizerState&, Context& ctx) {
  auto post = std::make_shared<ConditionalPosterior>(*ctx.space, ctx.v_samples);
  const double incumbent = post->at(ctx.x1, false).mean[0];
  return [post, incumbent](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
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

AcquisitionFn HbUcbStrategy::acquisition(const OptimizerState& state, Context& ctx) {
  auto post = std::make_shared<ConditionalPosterior>(*ctx.space, ctx.v_samples);
  const double beta_sqrt = state.options.ucb_beta_sqrt;
  return [post, beta_sqrt](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const ConditionalPosterior::PointMoments m = post->at(x, grad != nullptr);
    const double sd = std::sqrt(std::max(m.variance, 0.0));
    if (grad)
      *grad = m.mean_grad.col(0) + (sd > 1e-12 ? beta_sqrt * 0.5 / sd : 0.0) * m.variance_grad;
    return m.mean[0] + beta_sqrt * sd;
  };
}

}  // namespace prefpush::engine
