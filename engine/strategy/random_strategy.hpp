#pragma once
#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

// Proposes uniform random duels; recommends and predicts with the preference model like every
// preference method, so that a random campaign still shows a posterior.
class RandomStrategy : public ModelStrategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) override;
};

}  // namespace prefpush::engine
