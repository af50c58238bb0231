#pragma once
#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

// LA-EI (Brochu et al. 2010, as in Takeno et al.'s code): first point = training input with the
// highest Laplace posterior mean; second = argmax over the box of EI on the marginal posterior
// with that mean as incumbent.
class LaEiStrategy : public ModelStrategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) override;
};

}  // namespace prefpush::engine
