#pragma once
// The physical cell of a campaign's backend (robot): its live state, the operator's abort and
// the confirmation that the block is back at its start pose (the push waits for it).
#include <cstdint>

#include "backends/backend_entry.hpp"
#include "campaign/context.hpp"

namespace prefpush::campaign {

struct CellState {
  std::int64_t campaign_id = 0;
  std::string backend;
  backends::LiveState live;
  bool active = false;  // the cell is on a push of this campaign (running or waiting)
  std::optional<std::string> worker_error;
};

class Cell {
 public:
  explicit Cell(Context& ctx) : ctx_(ctx) {}
  // Any expert who sees the campaign; conflict for a backend without a cell.
  CellState state(const store::ExpertRow& caller, std::int64_t campaign_id);
  // The campaign's creator or an admin; conflict unless the cell is on a push of this campaign.
  CellState abort(const store::ExpertRow& caller, std::int64_t campaign_id);
  // The campaign's creator or an admin; conflict while a push is running.
  CellState confirm_reset(const store::ExpertRow& caller, std::int64_t campaign_id);

 private:
  struct Found {
    store::CampaignRow row;
    backends::BackendEntry* backend = nullptr;
  };
  Found find(const store::ExpertRow& caller, std::int64_t campaign_id);
  CellState make_state(const Found& f);

  Context& ctx_;
};

}  // namespace prefpush::campaign
