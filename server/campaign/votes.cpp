#include "campaign/votes.hpp"

#include <map>

#include "campaign/access.hpp"
#include "campaign/errors.hpp"
#include "campaign/read_model.hpp"
#include "store/time.hpp"

namespace prefpush::campaign {
namespace {

nlohmann::json vote_event(const store::VoteRow& v) {
  nlohmann::json o{{"id", v.id},     {"duel_id", v.duel_id}, {"expert_id", v.expert_id},
                   {"kind", v.kind}, {"active", v.active},   {"expert", v.expert_name}};
  if (v.outcome) o["outcome"] = *v.outcome;
  return o;
}

bool is_reported(const store::ExperimentRow& e) {
  return e.status != "pending" && e.status != "running";
}

}  // namespace

std::pair<store::VoteRow, bool> Votes::vote(const store::ExpertRow& caller, std::int64_t duel_id,
                                            const VoteRequest& req) {
  req.check();
  const std::string outcome = to_string(req.outcome);
  store::VoteRow out;
  std::int64_t campaign_id = 0;
  bool retry = false;
  bool feeds_model = false;
  // In the transaction the vote shares with concurrent ones; acknowledged after the commit
  // (synchronous=FULL), so an answered vote is durable.
  ctx_.store.write_grouped([&](store::Repo& r) {
    if (auto prev = r.vote_by_client_id(caller.id, req.vote_id)) {
      if (prev->duel_id != duel_id || prev->outcome != outcome)
        throw conflict("vote_id '" + req.vote_id + "' was already used for another vote");
      out = *prev;  // a retry: nothing new is stored
      retry = true;
      return;
    }
    auto d = r.duel(duel_id);
    if (!d) throw not_found("duel " + std::to_string(duel_id) + " does not exist");
    const auto c = r.campaign(d->campaign_id);
    campaign_id = c->id;
    check_visible(caller, *c);
    if (!r.is_assigned(duel_id, caller.id))
      throw forbidden("duel " + std::to_string(duel_id) + " was not given to you");
    if (c->status != "active")
      throw conflict("campaign " + std::to_string(c->id) + " is " + c->status +
                     "; it takes no votes");
    if (d->skipped) throw conflict("duel " + std::to_string(duel_id) + " was skipped");
    if (r.active_vote(duel_id, caller.id))
      throw conflict("you already voted on duel " + std::to_string(duel_id) +
                     "; undo that vote first");
    for (auto eid : {d->a_experiment_id, d->b_experiment_id})
      if (!is_reported(*r.experiment(eid)))
        throw conflict("experiment " + std::to_string(eid) +
                       " of this duel is not reported yet; vote once both pushes are in");
    // The duel's own expert feeds the campaign model; a remote expert feeds its pool model.
    feeds_model = is_remote(caller) || d->assigned_expert_id == caller.id;
    store::VoteRow v;
    v.duel_id = duel_id;
    v.expert_id = caller.id;
    v.kind = "vote";
    v.outcome = outcome;
    v.client_vote_id = req.vote_id;
    v.created_at = store::now_iso();
    v.id = r.insert_vote(v);
    out = *r.vote(v.id);
  });
  if (retry) return {out, false};
  ctx_.events.publish(campaign_id, "vote-recorded", vote_event(out), {.expert = out.expert_id});
  // A remote expert's next pool duel is prepared while they look at the answer.
  if (is_remote(caller)) ctx_.demand.want_pool(campaign_id, caller.id);
  if (feeds_model) ctx_.trigger(campaign_id);
  return {out, true};
}

store::VoteRow Votes::undo(const store::ExpertRow& caller, std::int64_t vote_id) {
  return mark(caller, vote_id, true);
}

store::VoteRow Votes::restore(const store::ExpertRow& caller, std::int64_t vote_id) {
  return mark(caller, vote_id, false);
}

// Undo and restore are new rows of the append-only log that point at the vote; nothing is deleted.
store::VoteRow Votes::mark(const store::ExpertRow& caller, std::int64_t vote_id, bool undo) {
  std::int64_t campaign_id = 0;
  bool changed = false;
  const store::VoteRow out = ctx_.store.write([&](store::Repo& r) {
    auto v = r.vote(vote_id);
    if (!v) throw not_found("vote " + std::to_string(vote_id) + " does not exist");
    if (v->expert_id != caller.id && caller.role != "admin")
      throw forbidden("vote " + std::to_string(vote_id) + " belongs to another expert");
    if (v->kind != "vote")
      throw invalid("vote " + std::to_string(vote_id) + " is an " + v->kind +
                    " record, not a vote");
    const auto c = r.campaign(r.duel(v->duel_id)->campaign_id);
    campaign_id = c->id;
    check_visible(caller, *c);  // a remote expert changes nothing once remote voting is closed
    if (c->status == "closed")
      throw conflict("campaign " + std::to_string(c->id) + " is closed; its votes are final");
    if (v->active == undo) {  // undo an active vote, restore an undone one; else nothing to do
      if (!undo && r.active_vote(v->duel_id, v->expert_id))
        throw conflict("the expert has voted again on duel " + std::to_string(v->duel_id) +
                       "; undo that vote before restoring this one");
      store::VoteRow m;
      m.duel_id = v->duel_id;
      m.expert_id = caller.id;
      m.kind = undo ? "undo" : "restore";
      m.target_vote_id = vote_id;
      r.insert_vote(m);
      changed = true;
    }
    return *r.vote(vote_id);
  });
  if (changed) {
    ctx_.events.publish(campaign_id, undo ? "vote-undone" : "vote-restored", vote_event(out),
                        {.expert = out.expert_id});
    ctx_.trigger(campaign_id);
  }
  return out;
}

std::vector<ListedVote> Votes::list(const store::ExpertRow& caller, std::int64_t campaign_id) {
  return ctx_.store.read([&](store::Repo& r) {
    check_visible(caller, load_campaign(r, campaign_id).row);
    std::map<std::int64_t, std::optional<std::int64_t>> assigned;  // duel -> its primary expert
    for (const auto& d : r.duels(campaign_id)) assigned[d.id] = d.assigned_expert_id;
    std::vector<ListedVote> out;
    for (auto& v : r.votes_of_campaign(campaign_id))
      if (sees_vote(caller, v)) {
        const auto& a = assigned[v.duel_id];
        const bool primary = v.kind == "vote" && a && *a == v.expert_id;
        out.push_back({std::move(v), primary});
      }
    return out;
  });
}

Agreement Votes::agreement(const store::ExpertRow& caller, std::int64_t campaign_id) {
  require_role(caller, {"admin", "expert"});
  const auto log = ctx_.store.read([&](store::Repo& r) {
    load_campaign(r, campaign_id);
    return r.votes_of_campaign(campaign_id);
  });
  std::map<std::int64_t, std::map<std::int64_t, std::string>> by_duel;  // duel -> expert -> outcome
  std::map<std::int64_t, ExpertVotes> experts;
  for (const auto& v : log) {
    if (v.kind != "vote" || !v.active) continue;
    by_duel[v.duel_id][v.expert_id] = *v.outcome;
    auto& e = experts[v.expert_id];
    e.id = v.expert_id;
    e.name = v.expert_name;
    ++e.votes;
  }
  Agreement out;
  std::map<std::pair<std::int64_t, std::int64_t>, PairAgreement> pairs;
  for (const auto& [duel, votes] : by_duel)
    for (auto i = votes.begin(); i != votes.end(); ++i)
      for (auto j = std::next(i); j != votes.end(); ++j) {
        auto& p = pairs[{i->first, j->first}];
        p.a_expert_id = i->first;
        p.b_expert_id = j->first;
        ++p.duels;
        p.agree += i->second == j->second ? 1 : 0;
      }
  for (const auto& [id, e] : experts) out.experts.push_back(e);
  for (const auto& [k, p] : pairs) {
    out.pairs.push_back(p);
    out.duels += p.duels;
    out.agree += p.agree;
  }
  return out;
}

}  // namespace prefpush::campaign
