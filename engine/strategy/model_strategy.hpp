#pragma once
// Base of the preference methods: recommend() and predict() come from the Laplace preference GP
// fitted to the state's comparisons (PROVISIONAL: model not wired yet).
#include "strategy/strategy.hpp"

namespace prefpush::engine {

class ModelStrategy : public Strategy {
 public:
  Eigen::VectorXd recommend(OptimizerState& state) override;
  Prediction predict(OptimizerState& state, const Eigen::MatrixXd& unit_points) override;
};

}  // namespace prefpush::engine
