#include "campaign/cell.hpp"

#include <nlohmann/json.hpp>

#include "campaign/access.hpp"
#include "campaign/errors.hpp"

namespace prefpush::campaign {

Cell::Found Cell::find(const store::ExpertRow& caller, std::int64_t campaign_id) {
  Found f;
  f.row = ctx_.store.read([&](store::Repo& r) {
    auto row = r.campaign(campaign_id);
    if (!row) throw not_found("campaign " + std::to_string(campaign_id) + " does not exist");
    check_visible(caller, *row);
    return *row;
  });
  f.backend = ctx_.backends.find(f.row.backend);
  if (!f.backend || !f.backend->live_state())
    throw conflict("campaign " + std::to_string(campaign_id) + " runs on backend '" +
                   f.row.backend + "', which has no robot cell on this server");
  return f;
}

CellState Cell::make_state(const Found& f) {
  CellState s;
  s.campaign_id = f.row.id;
  s.backend = f.row.backend;
  s.live = *f.backend->live_state();
  s.active = s.live.busy && s.live.campaign_id == f.row.id;
  // Another campaign's safety stop and start error are its own.
  if (s.live.stop_campaign_id != f.row.id) s.live.stop_reason.clear();
  if (s.live.last_error_campaign_id != f.row.id) s.live.last_error.reset();
  s.worker_error = ctx_.demand.error(f.row.id);
  return s;
}

CellState Cell::state(const store::ExpertRow& caller, std::int64_t campaign_id) {
  return make_state(find(caller, campaign_id));
}

CellState Cell::abort(const store::ExpertRow& caller, std::int64_t campaign_id) {
  require_role(caller, {"admin", "expert"});
  const Found f = find(caller, campaign_id);
  require_owner(caller, f.row);
  const CellState before = make_state(f);
  if (!before.active)
    throw conflict("the robot is not on a push of campaign " + std::to_string(campaign_id) +
                   " (phase " + before.live.phase + ")");
  f.backend->abort("by expert " + std::to_string(caller.id));
  ctx_.events.publish(campaign_id, "robot-abort", nlohmann::json{{"expert_id", caller.id}},
                      {.expert = caller.id});
  return make_state(f);
}

CellState Cell::confirm_reset(const store::ExpertRow& caller, std::int64_t campaign_id) {
  require_role(caller, {"admin", "expert"});
  const Found f = find(caller, campaign_id);
  require_owner(caller, f.row);
  if (f.row.status != "active")
    throw conflict("campaign " + std::to_string(campaign_id) + " is " + f.row.status +
                   "; resume it before confirming a reset");
  const CellState before = make_state(f);
  if (before.live.busy && before.live.phase != "waiting_for_reset" && before.live.phase != "idle")
    throw conflict("a push is " + before.live.phase +
                   "; confirm the reset once the robot has stopped");
  if (before.live.busy && !before.active)
    throw conflict("the robot is on a push of campaign " +
                   std::to_string(before.live.campaign_id.value_or(0)));
  f.backend->confirm_reset();
  ctx_.events.publish(campaign_id, "robot-reset", nlohmann::json{{"expert_id", caller.id}},
                      {.expert = caller.id});
  // A duel whose push could not start (or stopped for safety too often) runs again now.
  ctx_.trigger(campaign_id);
  return make_state(f);
}

}  // namespace prefpush::campaign
