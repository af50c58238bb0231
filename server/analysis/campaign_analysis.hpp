#pragma once
// The whole analysis of one dataset (issue 12): consistency of the votes with the designed cost,
// the fitted linear cost, the learned cost (held-out by k-fold), the experiments by learned cost,
// and the agreement between experts. Pure: the dataset comes from campaign/analysis.cpp.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/bo_on_learned.hpp"
#include "analysis/consistency.hpp"
#include "analysis/cost_models.hpp"
#include "analysis/experts_agreement.hpp"

namespace prefpush::analysis {

struct AnalysisRequest {
  std::optional<hw::CostWeights> weights;  // nullopt: the campaign's
  int folds = 5;
  std::vector<std::int64_t> experts;  // empty: the primary votes; else every vote of these
  // Throws std::invalid_argument naming the field.
  void check() const;
};

struct CampaignAnalysis {
  std::int64_t campaign_id = 0;
  std::shared_ptr<const Dataset> data;
  std::vector<const Vote*> votes;  // the analysed votes, into *data
  std::optional<hw::CostWeights> weights;
  std::optional<DesignedConsistency> designed;  // nullopt without weights
  FoldPlan plan;
  LinearFit linear;
  LearnedFit learned;
  ExpertsAgreement experts;
  std::optional<BoOnLearned> bo;
};

// `campaign_weights`: the campaign's own (used when the request names none). Tells `watch`
// each fit as it begins (the learned cost's, then the experts'; analysis/watch.hpp) and throws
// Stopped when its stop answers true.
CampaignAnalysis analyse(std::int64_t campaign_id, std::shared_ptr<const Dataset> data,
                         const AnalysisRequest& request,
                         const std::optional<hw::CostWeights>& campaign_weights,
                         const Watch& watch = {});

// The votes a request analyses. Throws std::invalid_argument when a named expert has no vote.
std::vector<const Vote*> select_votes(const Dataset& d, const std::vector<std::int64_t>& experts);

}  // namespace prefpush::analysis

namespace prefpush::analysis {
// "a1,a2,a3" (three finite numbers >= 0) and "1,2,3" (expert ids), as in the query string and on
// the command line. Throw std::invalid_argument naming `what`.
hw::CostWeights parse_weights_text(const std::string& text, const std::string& what);
std::vector<std::int64_t> parse_ids_text(const std::string& text, const std::string& what);
}  // namespace prefpush::analysis
