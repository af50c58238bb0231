#pragma once
// Hallucination believer (Takeno, Nomura & Karasuyama 2023): one draw v_s of the duel-space
// latents (the "hallucination"), then ordinary EI or UCB on the Gaussian posterior of u given
// v = v_s, whose moments are closed-form: no sample paths and no Monte-Carlo acquisition.
#include "strategy/skew_strategy.hpp"

namespace prefpush::engine {

// HB-EI: EI with the hallucination mean at x1 as incumbent value.
class HbEiStrategy : public SkewStrategy {
 protected:
  int samples_needed(const OptimizerState&) const override { return 1; }
  AcquisitionFn acquisition(const OptimizerState& state, Context& ctx) override;
};

// HB-UCB: mean + beta^(1/2) sd with beta^(1/2) = ucb_beta_sqrt (2).
class HbUcbStrategy : public SkewStrategy {
 protected:
  int samples_needed(const OptimizerState&) const override { return 1; }
  AcquisitionFn acquisition(const OptimizerState& state, Context& ctx) override;
};

}  // namespace prefpush::engine
