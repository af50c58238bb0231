#include "strategy/hallucination_strategies.hpp"

#include <memory>

#include "acquisition/chained_acquisitions.hpp"
#include "model/skew_posterior.hpp"

namespace prefpush::engine {

AcquisitionFn HbEiStrategy::acquisition(const OptimizerState&, Context& ctx) {
  auto post = std::make_shared<const ConditionalPosterior>(*ctx.space, ctx.v_samples);
  const double incumbent = post->at(ctx.x1, false).mean[0];
  return hb_ei(std::move(post), incumbent);
}

AcquisitionFn HbUcbStrategy::acquisition(const OptimizerState& state, Context& ctx) {
  return hb_ucb(std::make_shared<const ConditionalPosterior>(*ctx.space, ctx.v_samples),
                state.options.ucb_beta_sqrt);
}

}  // namespace prefpush::engine
