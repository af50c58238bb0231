#pragma once
// The two costs fitted to the votes, each scored in sample and by k-fold held-out prediction on
// the same deterministic folds (vote i is in fold i mod k): the linear cost w . (J1, J2, J3)
// with w >= 0 (ordinal probit, engine/model/probit_regression.hpp), and the learned cost, the
// frozen preference GP on the parameters (engine/model/learned_cost.hpp).
#include <optional>
#include <string>
#include <vector>

#include "analysis/consistency.hpp"
#include "analysis/dataset.hpp"
#include "analysis/watch.hpp"
#include "model/learned_cost.hpp"

namespace prefpush::analysis {

struct FoldPlan {
  int folds = 0;  // 0: too few votes for held-out prediction
  int fold_of(std::size_t i) const { return static_cast<int>(i % static_cast<std::size_t>(folds)); }
};
// k = min(requested, votes); none below two votes.
FoldPlan plan_folds(std::size_t votes, int requested);

struct LinearFit {
  std::optional<std::string> unavailable;  // why there is no fit
  hw::CostWeights weights{0, 0, 0};
  double tie_threshold = 0;
  int duels_used = 0;  // votes with the terms of both pushes
  Tally in_sample, heldout;
};
LinearFit fit_linear_cost(const Dataset& d, const std::vector<const Vote*>& votes,
                          const FoldPlan& plan);

struct LearnedFit {
  std::optional<std::string> unavailable;
  std::optional<engine::LearnedCost> model;  // fitted on every analysed vote
  Tally in_sample, heldout;
  std::vector<double> push_cost, push_std;  // the model at every push of the dataset
};
// Steps of `watch`: stage "learned cost", one a fit (all votes, then each fold); throws Stopped
// when its stop answers true.
LearnedFit fit_learned(const Dataset& d, const std::vector<const Vote*>& votes,
                       const FoldPlan& plan, const engine::LearnedCostOptions& options,
                       const Watch& watch = {});

std::vector<engine::Comparison> comparisons_of(const Dataset& d,
                                               const std::vector<const Vote*>& votes);

}  // namespace prefpush::analysis
