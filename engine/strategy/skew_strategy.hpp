#pragma once
// Base of the methods that sample the exact skew-GP posterior (Benavoli, Azzimonti & Piga 2021;
// Takeno, Nomura & Karasuyama 2023): the duel-space latents v, truncated to the box the votes
// define, drawn by Gibbs or LinESS with the chain warm-started from the previous proposal.
// Hyperparameters come from the Laplace evidence (ModelStrategy). The first point is the current
// best, "winner stays": the winner of the newest duel (at the first proposal: the training point
// with the highest posterior mean). All draws of one proposal are made before the acquisition is
// optimised, so the Monte-Carlo acquisition is a fixed function (common random numbers).
#include "model/duel_space.hpp"
#include "model/tmvn_sampler.hpp"
#include "strategy/model_strategy.hpp"

namespace prefpush::engine {

class SkewStrategy : public ModelStrategy {
 public:
  Duel propose(OptimizerState& state, Rng& rng, const std::vector<Eigen::VectorXd>& pool) final;

  // What one proposal's acquisition is built from.
  struct Context {
    const FittedModel* model;
    const DuelSpace* space;
    Eigen::MatrixXd v_samples;  // S x t
    Eigen::VectorXd x1;         // first point (unit box)
    Rng* rng;
  };

 protected:
  // Number of v samples the acquisition needs.
  virtual int samples_needed(const OptimizerState& state) const = 0;
  // The acquisition of the second point x against ctx.x1 (built once per proposal).
  virtual AcquisitionFn acquisition(const OptimizerState& state, Context& ctx) = 0;
  // Raw samples / restarts / local evaluations of its optimisation.
  virtual MaximiseOptions optimiser(const OptimizerState& state) const;
};

// Winner-stays incumbent (unit box) after the newest comparison.
Eigen::VectorXd winner_stays_incumbent(const OptimizerState& state, const FittedModel& model);

}  // namespace prefpush::engine
