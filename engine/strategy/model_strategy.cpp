#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

Eigen::VectorXd ModelStrategy::recommend(OptimizerState& state) {
  if (state.comparisons.empty()) return Eigen::VectorXd::Constant(state.space.dim(), 0.5);
  const auto& c = state.comparisons.back();
  return state.space.to_unit(c.outcome == Outcome::b_better ? c.b : c.a);
}

Prediction ModelStrategy::predict(OptimizerState&, const Eigen::MatrixXd& unit_points) {
  return Prediction{Eigen::VectorXd::Zero(unit_points.rows()), Eigen::VectorXd::Ones(unit_points.rows())};
}

}  // namespace prefpush::engine
