#pragma once
// What the analysis of a campaign reads: its pushes (parameters, cost terms) and its active votes,
// as plain values loaded once from the vote log (campaign/analysis.cpp). No store access here.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "pusher/episode.hpp"

namespace prefpush::analysis {

struct Push {
  std::int64_t experiment_id = 0;
  Eigen::VectorXd x;                   // caller's units
  std::optional<hw::CostTerms> terms;  // nullopt: a failed push or a backend without terms
  std::optional<double> stored_cost;
  std::string status;
};

struct Vote {
  std::int64_t duel_id = 0;
  int duel_seq = 0;  // the duel's number in its campaign, as the duel page and vote log show it
  std::int64_t expert_id = 0;
  std::string expert_name;
  int a = 0, b = 0;  // indices into Dataset::pushes
  engine::Outcome outcome = engine::Outcome::tie;
  bool primary = false;  // the vote of a method duel's own expert: the campaign model's data
};

struct Dataset {
  engine::Space space;
  std::vector<Push> pushes;  // by experiment id
  std::vector<Vote> votes;   // active votes, in vote order
};

inline engine::Comparison comparison(const Dataset& d, const Vote& v) {
  return engine::Comparison{d.pushes[static_cast<std::size_t>(v.a)].x,
                            d.pushes[static_cast<std::size_t>(v.b)].x, v.outcome};
}

}  // namespace prefpush::analysis
