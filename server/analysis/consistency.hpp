#pragma once
// Consistency of votes with a cost: in how many duels the expert chose the push of lower cost.
// Ties are their own class (never dropped, never in the share); a duel where a cost is missing
// (a failed push without terms) is "unscored"; equal costs under a strict vote are "even" (the
// cost makes no prediction) and count half in the share, as a coin flip would.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/dataset.hpp"

namespace prefpush::analysis {

enum class Verdict { agree, disagree, even, tie, unscored };
const char* to_string(Verdict v);

struct Tally {
  int agree = 0, disagree = 0, even = 0, tie = 0, unscored = 0;
  void add(Verdict v);
  void add(const Tally& t);
  // (agree + even / 2) / (agree + disagree + even); nullopt when no strict vote was scored.
  std::optional<double> share() const;
};

// The verdict of one vote given the two costs (NaN: missing).
Verdict verdict(engine::Outcome outcome, double cost_a, double cost_b);

struct DuelScore {
  int iteration = 0;  // 1-based position in the analysed votes
  const Vote* vote = nullptr;
  double cost_a = 0, cost_b = 0;  // NaN when missing
  Verdict verdict = Verdict::unscored;
};

struct GapBin {
  double lo = 0, hi = 0;
  Tally tally;
};
struct RankBin {
  double top_fraction = 0;
  Tally tally;
};
struct TermsBin {
  std::vector<std::string> terms;  // subset of j1, j2, j3
  Tally tally;
};

struct DesignedConsistency {
  hw::CostWeights weights;
  Tally tally;
  std::vector<DuelScore> duels;
  std::vector<GapBin> by_gap;      // quantile bins of |cost_a - cost_b| over the scored duels
  std::vector<RankBin> by_rank;    // duels whose lower-cost push is in the best q of all pushes
  std::vector<TermsBin> by_terms;  // the 7 non-empty subsets of the terms, weights restricted
};

// Designed cost of each push: w . terms, NaN without terms.
std::vector<double> designed_costs(const Dataset& d, const hw::CostWeights& w);

DesignedConsistency designed_consistency(const Dataset& d, const std::vector<const Vote*>& votes,
                                         const hw::CostWeights& w);

// The tally of votes against any cost of the pushes.
Tally score(const std::vector<double>& push_costs, const std::vector<const Vote*>& votes);

}  // namespace prefpush::analysis
