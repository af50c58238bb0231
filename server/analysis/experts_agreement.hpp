#pragma once
// Several experts: how often two experts agree on the duels both voted (a tie is an outcome of
// its own), and each expert's votes against the learned cost of all the other experts' votes.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/consistency.hpp"
#include "analysis/dataset.hpp"
#include "analysis/watch.hpp"
#include "model/learned_cost.hpp"

namespace prefpush::analysis {

struct ExpertPair {
  std::int64_t expert_a = 0, expert_b = 0;
  int common_duels = 0, agree = 0;
  std::optional<double> share() const {
    if (common_duels == 0) return std::nullopt;
    return static_cast<double>(agree) / common_duels;
  }
};

struct ExpertAgainstOthers {
  std::int64_t expert_id = 0;
  std::string name;
  int duels = 0;                           // the expert's active votes
  int others_votes = 0;                    // votes the others' learned cost is fitted on
  Tally tally;                             // the expert's votes against that cost
  std::optional<std::string> unavailable;  // e.g. no other expert voted
};

struct ExpertsAgreement {
  std::vector<ExpertPair> pairs;
  std::vector<ExpertAgainstOthers> against_others;
};

// All active votes of the dataset count (method and pool duels alike).
// Steps of `watch`: stage "experts", one fit an expert (none with fewer than two experts);
// throws Stopped when its stop answers true.
ExpertsAgreement experts_agreement(const Dataset& d, const engine::LearnedCostOptions& options,
                                   const Watch& watch = {});

}  // namespace prefpush::analysis
