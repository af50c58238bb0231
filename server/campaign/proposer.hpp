#pragma once
// The worker's job for one campaign: fit the model and prepare what experts are waiting for —
// the next live duel (running its new pushes on the backend), a pool duel among the stored
// pushes for a remote expert, and the recommendation from every vote once the budget is spent.
#include <cstdint>
#include <map>
#include <mutex>

#include "campaign/context.hpp"
#include "campaign/read_model.hpp"

namespace prefpush::campaign {

class Proposer {
 public:
  explicit Proposer(Context& ctx) : ctx_(ctx) {}
  // What one step does: everything the campaign's experts wait for, or everything but the next
  // live duel (whose new pushes wait for a robot cell; the step then says one is due), or only
  // that live duel (on the cell's thread, while the shared threads serve the rest).
  enum class Part { all, stored_pushes, live_duel };
  // True when a live duel is due that this part left.
  bool step(std::int64_t campaign_id, Part part = Part::all);

 private:
  struct Plan;
  bool plan(std::int64_t campaign_id, Plan& plan, Part part, bool& live_due);
  // False when a new push failed (stored alone, no duel made).
  bool propose_live(const Plan& plan);
  void propose_pool(const Plan& plan);
  void recommend_final(const CampaignData& c);

  Context& ctx_;
  std::mutex mutex_;
  std::map<std::int64_t, std::size_t> recommended_from_;  // campaign -> votes of the last final fit
};

}  // namespace prefpush::campaign
