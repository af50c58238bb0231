#pragma once
// DuelTS, DuelUCB and EIIG (Benavoli, Azzimonti & Piga 2021, as run in Takeno et al.'s code):
// acquisitions of the second point on posterior sample paths u_s (pathwise conditioning on v_s).
#include "strategy/skew_strategy.hpp"

namespace prefpush::engine {

// DuelTS: maximise one posterior sample path.
class DuelTsStrategy : public SkewStrategy {
 protected:
  int samples_needed(const OptimizerState&) const override { return 1; }
  AcquisitionFn acquisition(const OptimizerState& state, Context& ctx) override;
};

// DuelUCB: the ucb_quantile (0.95) quantile of u_s(x) - u_s(x1) over the paths.
class DuelUcbStrategy : public SkewStrategy {
 protected:
  int samples_needed(const OptimizerState& state) const override {
    return state.options.mcmc_samples;
  }
  AcquisitionFn acquisition(const OptimizerState& state, Context& ctx) override;
  MaximiseOptions optimiser(const OptimizerState& state) const override;
};

// EIIG: kappa log p_bar + H(p_bar) - mean_s H(p_s), p_s = Phi((u_s(x) - u_s(x1)) / sqrt 2), the
// probability that x wins the duel under path s; kappa = eiig_kappa (0.1).
class EiigStrategy : public SkewStrategy {
 protected:
  int samples_needed(const OptimizerState& state) const override {
    return state.options.mcmc_samples;
  }
  AcquisitionFn acquisition(const OptimizerState& state, Context& ctx) override;
  MaximiseOptions optimiser(const OptimizerState& state) const override;
};

}  // namespace prefpush::engine
