#pragma once
#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

// EP-MUC (Fauvel & Chalk 2021, as re-implemented by Takeno et al.): EP posterior (hyperparameters
// from the Laplace evidence); first point = training input with the highest EP mean; second =
// argmax of the maximally uncertain challenge, the epistemic variance of P(x beats x1).
class EpMucStrategy : public ModelStrategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) override;
};

}  // namespace prefpush::engine
