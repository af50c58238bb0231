#pragma once
#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

// LA-EI (Brochu et al. 2010, as in Takeno et al.'s code): first point = training input with the
// highest Laplace posterior mean; second = argmax over the box of EI on the marginal posterior
// with that mean as incumbent.
class LaEiStrategy : public ModelStrategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) override;

 protected:
  // The Laplace method end to end: where the probits saturate the Laplace posterior keeps the
  // losers' prior variance, so at the confident scales the EP evidence picks for an exact voter
  // EI kept proposing the same far losers (issue 11: behind random on forrester and branin in
  // tests/cli/test_regret_against_random.cpp). The Laplace evidence and its prior hold the scale
  // where Laplace is accurate.
  OutputscaleEvidence outputscale_evidence() const override { return OutputscaleEvidence::laplace; }
};

}  // namespace prefpush::engine
