#pragma once
// Campaigns: creation (checked against the method registry and the backend), the summary views,
// remote voting and the status set by their owners (pause, resume, close).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/context.hpp"
#include "campaign/read_model.hpp"
#include "campaign/requests.hpp"

namespace prefpush::campaign {

struct CampaignSummary {
  CampaignData data;
  CampaignStatus status = CampaignStatus::active;
  store::CampaignCounts counts;
  bool preparing = false;
  std::optional<std::string> worker_error;
};

// One row of the list: a campaign whose stored row cannot be read shows its error instead of
// taking the whole list down.
struct CampaignListEntry {
  std::int64_t id = 0;
  std::string name;
  std::optional<CampaignSummary> summary;
  std::optional<std::string> error;
};

// The status of a campaign row with its counts ("completed" is derived from the budget).
CampaignStatus campaign_status(const store::CampaignRow& row, const store::CampaignCounts& n);

class Campaigns {
 public:
  explicit Campaigns(Context& ctx) : ctx_(ctx) {}

  CampaignSummary create(const store::ExpertRow& caller, const CampaignSpec& spec);
  CampaignSummary get(const store::ExpertRow& caller, std::int64_t id);
  // Whether the campaign exists and the caller may see it now (an open event stream asks again
  // before each write: a remote expert loses it when the campaign is closed to remote voting).
  bool visible(const store::ExpertRow& caller, std::int64_t id);
  std::vector<CampaignListEntry> list(const store::ExpertRow& caller);
  CampaignSummary set_remote(const store::ExpertRow& caller, std::int64_t id,
                             const RemoteSettings& s);
  // status: "active" (resume), "paused" or "closed" (final).
  CampaignSummary set_status(const store::ExpertRow& caller, std::int64_t id,
                             const std::string& status);

 private:
  // As the caller may see it: a remote expert gets no recommendation (access.hpp, sees_model).
  CampaignSummary summary(store::Repo& r, const store::CampaignRow& row,
                          const store::ExpertRow& caller);
  Context& ctx_;
};

}  // namespace prefpush::campaign
