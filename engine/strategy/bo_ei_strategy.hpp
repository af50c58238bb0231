#pragma once
#include "strategy/strategy.hpp"

namespace prefpush::engine {

// bo-ei: vanilla BO on the scalar cost (the reference that sees costs, told with tell_cost): GP
// regression, first point = best observed experiment, second = argmax of EI for minimisation.
// Recommendation = best observed experiment; predict() = the cost GP.
class BoEiStrategy : public Strategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) override;
  Eigen::VectorXd recommend(OptimizerState& state) override;
  Prediction predict(OptimizerState& state, const Eigen::MatrixXd& unit_points) override;
};

}  // namespace prefpush::engine
