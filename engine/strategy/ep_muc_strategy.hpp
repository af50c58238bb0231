#pragma once
#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

// EP-MUC (Fauvel & Chalk 2021): EP posterior (hyperparameters from the Laplace evidence); first
// point = argmax of the EP mean over the box (Fauvel's "identify" step; in pool mode the best pool
// point); second = argmax of the maximally uncertain challenge, the epistemic variance of
// P(x beats x1). Both points are usually new pushes.
class EpMucStrategy : public ModelStrategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) override;
};

}  // namespace prefpush::engine
