#include "campaign/duels.hpp"

#include <algorithm>
#include <chrono>

#include "campaign/access.hpp"
#include "campaign/campaigns.hpp"
#include "campaign/errors.hpp"

namespace prefpush::campaign {

DuelDetail duel_detail(store::Repo& r, const store::DuelRow& d, const engine::Space& space,
                       const store::ExpertRow& caller) {
  DuelDetail out{as_seen_by(caller, d),
                 space,
                 *r.experiment(d.a_experiment_id),
                 *r.experiment(d.b_experiment_id),
                 {},
                 caller.id,
                 std::nullopt,
                 std::nullopt};
  for (const auto& v : r.votes_of_duel(d.id))
    if (v.kind == "vote" && v.active && sees_vote(caller, v)) out.votes.push_back(v);
  return out;
}

namespace {

// What duels:next answers, and what it must write or ask the worker for to give that answer.
struct Decision {
  NextDuel answer;
  std::optional<std::int64_t> assign;  // hand this duel to the caller
  bool live = false;                   // ... as its primary expert (a live method duel)
  bool want_pool = false, want_live = false;
};

Decision answer(const std::string& status, std::optional<std::int64_t> duel = std::nullopt) {
  Decision d;
  d.answer = NextDuel{status, duel};
  return d;
}

Decision decide(store::Repo& r, const store::ExpertRow& caller, std::int64_t campaign_id) {
  auto c = r.campaign(campaign_id);
  if (!c) throw not_found("campaign " + std::to_string(campaign_id) + " does not exist");
  check_visible(caller, *c);
  if (c->status == "paused" || c->status == "closed") return answer(c->status);
  const std::int64_t me = caller.id;
  if (auto d = r.open_assignment(campaign_id, me)) {
    // A remote expert holding a pool duel gets the one after it prepared meanwhile.
    const bool ahead = is_remote(caller) && r.count_open_pool_duels(campaign_id, me) < 2 &&
                       r.count_pool_duels(campaign_id, me) < c->remote_budget;
    Decision out = answer("ready", d);
    out.want_pool = ahead;
    return out;
  }
  if (is_remote(caller)) {
    // Recorded duels first, so that experts can be compared on the same pairs.
    if (auto d = r.method_duel_not_given_to(campaign_id, me)) {
      Decision out = answer("ready", d);
      out.assign = d;
      return out;
    }
    if (r.count_pool_duels(campaign_id, me) >= c->remote_budget ||
        r.counts(campaign_id).experiments < 2)
      return answer("completed");
    Decision out = answer("preparing");
    out.want_pool = true;
    return out;
  }
  if (auto d = r.unassigned_method_duel(campaign_id)) {
    Decision out = answer("ready", d);
    out.assign = d;
    out.live = true;
    return out;
  }
  if (r.count_duels(campaign_id, "method") >= c->budget) {
    if (r.count_open_method_duels(campaign_id) == 0) return answer("completed");
    return answer("waiting");  // the rest of the budget is with other experts
  }
  Decision out = answer("preparing");
  out.want_live = true;
  return out;
}

}  // namespace

NextDuel Duels::next(const store::ExpertRow& caller, std::int64_t campaign_id) {
  // Decided on the read connection; only handing out a duel writes (decided again in the write
  // transaction, so two experts never take the same live duel).
  Decision d = ctx_.store.read([&](store::Repo& r) { return decide(r, caller, campaign_id); });
  if (d.assign) {
    d = ctx_.store.write([&](store::Repo& r) {
      Decision again = decide(r, caller, campaign_id);
      if (again.assign) {
        if (again.live) r.set_assigned_expert(*again.assign, caller.id);
        r.insert_assignment(*again.assign, caller.id);
      }
      return again;
    });
  }
  bool trigger = false;
  if (d.want_pool) {
    ctx_.demand.want_pool(campaign_id, caller.id);
    trigger = true;
  }
  if (d.want_live) {
    ctx_.demand.want_live(campaign_id, caller.id);
    trigger = true;
  }
  if (d.live && d.assign) {
    ctx_.demand.got_live(campaign_id, caller.id);
    trigger =
        trigger || !ctx_.demand.live_waiting(campaign_id).empty();  // prepare the others' duels
  }
  if (trigger) ctx_.trigger(campaign_id);
  return d.answer;
}

NextDuel Duels::next_wait(const store::ExpertRow& caller, std::int64_t campaign_id, int wait_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
  std::uint64_t seen = ctx_.events.last_id();
  NextDuel n = next(caller, campaign_id);
  while (n.status == "preparing" || n.status == "waiting") {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline || ctx_.events.is_shut_down()) return n;
    const auto events = ctx_.events.wait(
        campaign_id, seen, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now));
    // Look again only on an event that may change this expert's answer: fifty remote experts
    // waiting on one campaign must not all re-read the store for each other's pool duels.
    bool relevant = false;
    for (const auto& e : events) {
      seen = std::max(seen, e.id);
      if (e.transient) continue;  // an analysis step changes no duel
      const bool mine = e.expert == caller.id;
      relevant = relevant || mine || e.type == "error" || e.type == "campaign-status" ||
                 (!is_remote(caller) && e.expert == 0);
    }
    if (relevant) n = next(caller, campaign_id);
  }
  return n;
}

DuelDetail Duels::get(const store::ExpertRow& caller, std::int64_t duel_id, bool trajectories) {
  return ctx_.store.read([&](store::Repo& r) {
    auto d = r.duel(duel_id);
    if (!d) throw not_found("duel " + std::to_string(duel_id) + " does not exist");
    auto c = r.campaign(d->campaign_id);
    check_visible(caller, *c);
    if (is_remote(caller) && !r.is_assigned(duel_id, caller.id))
      throw forbidden("duel " + std::to_string(duel_id) + " was not given to you");
    DuelDetail out = duel_detail(r, *d, campaign_data(*c).space, caller);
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
      out.push_back(duel_detail(r, d, c.space, caller));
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
    // A skip changes what the campaign proposes next, as a vote does: only while it is active.
    if (c->status != "active")
      throw conflict("campaign " + std::to_string(c->id) + " is " + c->status +
                     "; its duels are not skipped");
    if (r.active_vote(duel_id, caller.id))
      throw conflict("you voted on duel " + std::to_string(duel_id) + "; undo the vote first");
    if (d->source == "method" && d->assigned_expert_id == caller.id) r.skip_duel(duel_id);
    r.skip_assignment(duel_id, caller.id);
  });
  ctx_.events.publish(campaign_id, "duel-skipped",
                      nlohmann::json{{"duel_id", duel_id}, {"expert_id", caller.id}},
                      {.expert = caller.id});
  ctx_.trigger(campaign_id);
}

}  // namespace prefpush::campaign
