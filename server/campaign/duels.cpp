#include "campaign/duels.hpp"

#include <chrono>

#include "campaign/access.hpp"
#include "campaign/campaigns.hpp"
#include "campaign/errors.hpp"

namespace prefpush::campaign {

DuelDetail duel_detail(store::Repo& r, const store::DuelRow& d, const engine::Space& space,
                       std::optional<std::int64_t> viewer) {
  DuelDetail out{d, space, *r.experiment(d.a_experiment_id), *r.experiment(d.b_experiment_id),
                 {}, viewer, std::nullopt, std::nullopt};
  for (const auto& v : r.votes_of_duel(d.id))
    if (v.kind == "vote" && v.active) out.votes.push_back(v);
  return out;
}

NextDuel Duels::next(const store::ExpertRow& caller, std::int64_t campaign_id) {
  bool trigger = false;
  const NextDuel out = ctx_.store.write([&](store::Repo& r) -> NextDuel {
    auto c = r.campaign(campaign_id);
    if (!c) throw not_found("campaign " + std::to_string(campaign_id) + " does not exist");
    check_visible(caller, *c);
    if (c->status == "paused" || c->status == "closed") return NextDuel{c->status, std::nullopt};
    const std::int64_t me = caller.id;
    if (auto d = r.open_assignment(campaign_id, me)) return NextDuel{"ready", d};
    if (is_remote(caller)) {
      // Recorded duels first, so that experts can be compared on the same pairs.
      if (auto d = r.method_duel_not_given_to(campaign_id, me)) {
        r.insert_assignment(*d, me);
        return NextDuel{"ready", d};
      }
      if (r.count_pool_duels(campaign_id, me) >= c->remote_budget ||
          r.counts(campaign_id).experiments < 2)
        return NextDuel{"completed", std::nullopt};
      ctx_.demand.want_pool(campaign_id, me);
      trigger = true;
      return NextDuel{"preparing", std::nullopt};
    }
    if (auto d = r.unassigned_method_duel(campaign_id)) {
      r.set_assigned_expert(*d, me);
      r.insert_assignment(*d, me);
      ctx_.demand.got_live(campaign_id, me);
      trigger = ctx_.demand.live_waiting(campaign_id) > 0;  // prepare the others' duels
      return NextDuel{"ready", d};
    }
    if (r.count_duels(campaign_id, "method") >= c->budget) {
      if (r.count_open_method_duels(campaign_id) == 0) return NextDuel{"completed", std::nullopt};
      return NextDuel{"waiting", std::nullopt};  // the rest of the budget is with other experts
    }
    ctx_.demand.want_live(campaign_id, me);
    trigger = true;
    return NextDuel{"preparing", std::nullopt};
  });
  if (trigger) ctx_.trigger(campaign_id);
  return out;
}

NextDuel Duels::next_wait(const store::ExpertRow& caller, std::int64_t campaign_id, int wait_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
  while (true) {
    const std::uint64_t seen = ctx_.events.last_id();
    NextDuel n = next(caller, campaign_id);
    if (n.status != "preparing" && n.status != "waiting") return n;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline || ctx_.events.is_shut_down()) return n;
    // Any event of the campaign (duel ready, vote, error) may change the answer: look again.
    ctx_.events.wait(campaign_id, seen,
                     std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now));
  }
}

DuelDetail Duels::get(const store::ExpertRow& caller, std::int64_t duel_id, bool trajectories) {
  return ctx_.store.read([&](store::Repo& r) {
    auto d = r.duel(duel_id);
    if (!d) throw not_found("duel " + std::to_string(duel_id) + " does not exist");
    auto c = r.campaign(d->campaign_id);
    check_visible(caller, *c);
    if (is_remote(caller) && !r.is_assigned(duel_id, caller.id))
      throw forbidden("duel " + std::to_string(duel_id) + " was not given to you");
    DuelDetail out = duel_detail(r, *d, campaign_data(*c).space, caller.id);
    if (trajectories) {
      out.trajectory_a = r.trajectory_json(d->a_experiment_id);
      out.trajectory_b = r.trajectory_json(d->b_experiment_id);
    }
    return out;
  });
}

std::vector<DuelDetail> Duels::list(const store::ExpertRow& caller, std::int64_t campaign_id) {
  return ctx_.store.read([&](store::Repo& r) {
    const CampaignData c = load_campaign(r, campaign_id);
    check_visible(caller, c.row);
    std::vector<DuelDetail> out;
    for (const auto& d : r.duels(campaign_id)) {
      if (is_remote(caller) && !r.is_assigned(d.id, caller.id)) continue;
      out.push_back(duel_detail(r, d, c.space, caller.id));
    }
    return out;
  });
}

void Duels::skip(const store::ExpertRow& caller, std::int64_t duel_id) {
  std::int64_t campaign_id = 0;
  ctx_.store.write([&](store::Repo& r) {
    auto d = r.duel(duel_id);
    if (!d) throw not_found("duel " + std::to_string(duel_id) + " does not exist");
    auto c = r.campaign(d->campaign_id);
    check_visible(caller, *c);
    campaign_id = c->id;
    if (!r.is_assigned(duel_id, caller.id))
      throw forbidden("duel " + std::to_string(duel_id) + " was not given to you");
    if (r.active_vote(duel_id, caller.id))
      throw conflict("you voted on duel " + std::to_string(duel_id) + "; undo the vote first");
    if (d->source == "method" && d->assigned_expert_id == caller.id) r.skip_duel(duel_id);
    r.skip_assignment(duel_id, caller.id);
  });
  ctx_.events.publish(campaign_id, "duel-skipped",
                      nlohmann::json{{"duel_id", duel_id}, {"expert_id", caller.id}});
  ctx_.trigger(campaign_id);
}

}  // namespace prefpush::campaign
