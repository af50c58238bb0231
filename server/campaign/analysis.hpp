#pragma once
// The analysis of a campaign (issue 12) for the HTTP routes and the CLI: the dataset loaded from
// the vote log through the read model, the pure analysis of server/analysis/, and BO on the
// learned cost with, for a backend that runs pushes, the push of the BO optimum (not stored).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "analysis/campaign_analysis.hpp"
#include "backends/registry.hpp"
#include "campaign/read_model.hpp"
#include "store/store.hpp"

namespace prefpush::campaign {

// The analysis dataset of one campaign: every experiment, every active vote.
std::shared_ptr<analysis::Dataset> load_dataset(store::Repo& r, const CampaignData& c);

struct BoResult {
  analysis::CampaignAnalysis analysis;
  std::optional<backends::PushResult> push;  // the BO optimum run by the campaign's backend
};

class Analyses {
 public:
  Analyses(store::Store& store, const backends::Registry& backends)
      : store_(store), backends_(backends) {}

  // The checks of analyse() that need no dataset (role, visibility, the campaign, the request's
  // own fields): a caller refused, or a request bad, is told so before it waits for a place among
  // the analyses going (routes.cpp). Experts named who cast no vote are found by analyse() only.
  // Throws DomainError as analyse() does.
  void check(const store::ExpertRow& caller, std::int64_t campaign_id,
             const analysis::AnalysisRequest& req);
  // Throws DomainError: not_found (campaign), forbidden (remote experts), invalid (request);
  // analysis::Stopped when `watch`'s stop answers true between fits (analysis/watch.hpp).
  analysis::CampaignAnalysis analyse(const store::ExpertRow& caller, std::int64_t campaign_id,
                                     const analysis::AnalysisRequest& req,
                                     const analysis::Watch& watch = {});
  // The analysis with its "bo" member. Throws DomainError (conflict) without votes, and
  // analysis::Stopped when `watch`'s stop answers true between fits or duels.
  BoResult bo(const store::ExpertRow& caller, std::int64_t campaign_id,
              const analysis::AnalysisRequest& req, const analysis::BoSettings& settings,
              const analysis::Watch& watch = {});

 private:
  store::Store& store_;
  const backends::Registry& backends_;
};

}  // namespace prefpush::campaign
