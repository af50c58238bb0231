#pragma once
#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

// EUBO (Lin et al. 2022; BoTorch's AnalyticExpectedUtilityOfBestOption on PairwiseGP): both points
// chosen jointly, maximising E[max(u(x1), u(x2))] over the 2d-dimensional box, on the EP posterior
// (see propose()).
class EuboStrategy : public ModelStrategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) override;
};

}  // namespace prefpush::engine
