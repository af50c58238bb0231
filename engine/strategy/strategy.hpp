#pragma once
// What a method implements. The Optimizer handles units, validation, the initial random duels and
// the random streams; a Strategy works in the unit box on the state's data.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "optimizer_state.hpp"
#include "rng.hpp"

namespace prefpush::engine {

class Strategy {
 public:
  virtual ~Strategy() = default;
  // Next duel in unit coordinates. `pool` (unit coordinates, may be empty) restricts both points
  // to recorded experiments.
  virtual Duel propose(OptimizerState& state, Rng& rng,
                       const std::vector<Eigen::VectorXd>& pool) = 0;
  virtual Eigen::VectorXd recommend(OptimizerState& state) = 0;
  virtual Prediction predict(OptimizerState& state, const Eigen::MatrixXd& unit_points) = 0;
};

// The pool without x (the first point of a duel); throws std::invalid_argument when nothing is
// left to compare with.
std::vector<Eigen::VectorXd> pool_without(const std::vector<Eigen::VectorXd>& pool,
                                          const Eigen::VectorXd& x);

using StrategyFactory = std::unique_ptr<Strategy> (*)();

// Registry lookup (registry.cpp); throws std::invalid_argument for an unknown name.
std::unique_ptr<Strategy> make_strategy(const std::string& method);

}  // namespace prefpush::engine
