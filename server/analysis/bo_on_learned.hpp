#pragma once
// BO on the frozen learned cost (the reference paper's last experiment): a method of the engine
// (by default the scalar "bo-ei") minimises LearnedCost::cost for a budget of evaluations over
// several seeds; its best-so-far curve (mean and standard error over seeds, per evaluation) set
// against the campaign's own pushes remapped to the learned cost.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/dataset.hpp"
#include "analysis/watch.hpp"
#include "model/learned_cost.hpp"

namespace prefpush::analysis {

struct BoSettings {
  std::string method = "bo-ei";
  int budget = 30;  // evaluations of the learned cost per seed
  int seeds = 5;
  // Throws std::invalid_argument naming the field (unknown method, budget outside [2, 500],
  // seeds outside [1, 50]).
  void check() const;
};

struct CurvePoint {
  int evaluation = 0;
  double mean = 0, se = 0;
};

struct BoOnLearned {
  BoSettings settings;
  int initial_duels = 0;
  std::vector<CurvePoint> curve;
  std::vector<double> campaign_best;  // index n - 1: best learned cost of the first n pushes
  Eigen::VectorXd optimum;            // the lowest learned cost any seed evaluated
  double optimum_cost = 0;
  std::vector<double> seed_best;  // final best of each seed
};

// Steps of `watch` (analysis/watch.hpp): stage "bo", one a seed; its stop is asked before
// every duel (throws Stopped).
BoOnLearned bo_on_learned(const engine::LearnedCost& cost, const Dataset& campaign,
                          const BoSettings& settings, const Watch& watch = {});

}  // namespace prefpush::analysis
