#include "campaign/proposer.hpp"

#include <iostream>
#include <stdexcept>

#include "campaign/points.hpp"
#include "rng.hpp"
#include "serialise/optimizer_json.hpp"
#include "store/time.hpp"

namespace prefpush::campaign {
namespace {

using nlohmann::json;

json named(const engine::Space& space, const Eigen::VectorXd& x) {
  json o = json::object();
  for (int i = 0; i < space.dim() && i < x.size(); ++i) o[space.params[i].name] = x[i];
  return o;
}

// The per-expert seed of a remote expert's pool model.
std::uint64_t pool_seed(std::int64_t campaign_seed, std::int64_t expert_id) {
  return derive_seed(static_cast<std::uint64_t>(campaign_seed),
                     0x9e3779b9ULL + static_cast<std::uint64_t>(expert_id));
}

// A push that did not complete (a safety stop): stored with its reason, never reused, never in a
// duel or a pool, so nobody votes on it.
bool failed_push(const store::ExperimentRow& e) {
  return e.status == "safety_stop";
}

// Failed pushes in a row that one step re-runs before it waits for the operator (each re-run
// waits for a confirmed reset first on a real cell).
constexpr int kMaxFailedPushes = 3;

// A new experiment of a live duel, run before the duel is stored (outside the store lock).
struct NewExperiment {
  store::ExperimentRow row;
  std::optional<std::string> trajectory;
};

}  // namespace

struct Proposer::Plan {
  enum class Kind { none, live, pool, final_recommendation } kind = Kind::none;
  CampaignData campaign;
  std::vector<std::int64_t> experts;  // pool: the remote experts to serve, in order
};

bool Proposer::plan(std::int64_t campaign_id, Plan& p, Part part, bool& live_due) {
  const auto live_waiting = ctx_.demand.live_waiting(campaign_id);
  const auto pool_waiting = ctx_.demand.pool_waiting(campaign_id);
  return ctx_.store.read([&](store::Repo& r) {
    auto row = r.campaign(campaign_id);
    if (!row || row->status != "active") return false;
    p.campaign = campaign_data(*row);
    const int method_duels = r.count_duels(campaign_id, "method");
    if (method_duels < row->budget) {
      const int open = r.count_open_method_duels(campaign_id);
      const int unassigned = r.count_unassigned_method_duels(campaign_id);
      // An expert counts as waiting only if this snapshot shows them holding no duel: the demand
      // is updated after the hand-out commits, and counting an expert who has just been handed
      // a duel made a second duel from the same votes, a copy of the first.
      int waiting = 0;
      for (std::int64_t e : live_waiting) waiting += r.open_assignment(campaign_id, e) ? 0 : 1;
      // One duel ahead when nobody holds one (the next expert gets it at once); more when
      // several experts are waiting at the same time.
      if ((open == 0 && unassigned == 0) || unassigned < waiting) {
        if (part != Part::stored_pushes) {
          p.kind = Plan::Kind::live;
          return true;
        }
        live_due = true;
      }
    }
    if (part == Part::live_duel) return false;
    for (std::int64_t e : pool_waiting) {
      // One pool duel ahead of the one the expert is looking at: the next appears at once after
      // the vote (it is chosen from the votes before the current one).
      const bool done = !row->remote_open || r.count_open_pool_duels(campaign_id, e) >= 2 ||
                        r.count_pool_duels(campaign_id, e) >= row->remote_budget ||
                        r.method_duel_not_given_to(campaign_id, e);
      if (done) {
        ctx_.demand.drop_pool(campaign_id, e);
        continue;
      }
      p.kind = Plan::Kind::pool;
      p.experts.push_back(e);
    }
    if (p.kind == Plan::Kind::pool) return true;
    if (method_duels >= row->budget && r.count_open_method_duels(campaign_id) == 0) {
      p.kind = Plan::Kind::final_recommendation;
      return true;
    }
    return false;
  });
}

bool Proposer::step(std::int64_t campaign_id, Part part) {
  ctx_.demand.set_busy(campaign_id, true);
  bool live_due = false;
  try {
    // Bounded: a campaign asks for at most a few duels at a time.
    int failed = 0;
    for (int i = 0; i < 64; ++i) {
      Plan p;
      if (!plan(campaign_id, p, part, live_due)) break;
      if (p.kind == Plan::Kind::live && !propose_live(p) && ++failed >= kMaxFailedPushes)
        throw std::runtime_error(std::to_string(failed) +
                                 " pushes in a row stopped for safety; the duel waits (check "
                                 "the cell, then confirm a reset to run it again)");
      if (p.kind == Plan::Kind::pool) propose_pool(p);
      if (p.kind == Plan::Kind::final_recommendation) {
        recommend_final(p.campaign);
        break;
      }
    }
    ctx_.demand.set_error(campaign_id, std::nullopt);
  } catch (const std::exception& e) {
    std::cerr << "prefpush serve: campaign " << campaign_id << ": " << e.what() << "\n";
    ctx_.demand.set_error(campaign_id, std::string(e.what()));
    ctx_.events.publish(campaign_id, "error", json{{"message", e.what()}});
  }
  ctx_.demand.set_busy(campaign_id, false);
  return live_due;
}

// Once the budget is spent no duel is proposed any more, so the recommendation is refitted here
// from every vote (it would otherwise lag the last vote).
void Proposer::recommend_final(const CampaignData& row_only) {
  const std::int64_t id = row_only.row.id;
  const CampaignData c =
      ctx_.store.read([&](store::Repo& r) { return load_campaign(r, id, Load::model); });
  {
    std::lock_guard lk(mutex_);
    auto it = recommended_from_.find(id);
    if (it != recommended_from_.end() && it->second == c.comparisons.size()) return;
  }
  engine::Optimizer opt(c.state());
  const Eigen::VectorXd rec = opt.recommend();
  ctx_.store.write([&](store::Repo& r) {
    r.update_campaign_state(id, state_to_store(opt.state()), point_json(rec));
  });
  {
    std::lock_guard lk(mutex_);
    recommended_from_[id] = c.comparisons.size();
  }
  ctx_.events.publish(id, "recommendation", json{{"recommended", named(c.space, rec)}},
                      {.lab_only = true});
}

bool Proposer::propose_live(const Plan& plan) {
  const std::int64_t id = plan.campaign.row.id;
  const CampaignData c =
      ctx_.store.read([&](store::Repo& r) { return load_campaign(r, id, Load::model); });
  backends::BackendEntry* backend = ctx_.backends.find(c.row.backend);
  if (!backend) throw std::runtime_error("backend '" + c.row.backend + "' is not available");
  ctx_.events.publish(id, "progress",
                      json{{"stage", "fit"},
                           {"message", "fitting the model and choosing the next duel"},
                           {"votes", c.comparisons.size()}},
                      {.lab_only = true});  // the model's work, on the lab's votes
  engine::Optimizer opt(c.state());
  const engine::Duel duel = opt.next_duel();
  const Eigen::VectorXd rec = opt.recommend();

  // Reuse stored pushes (winner-stays incumbents, exact repeats), run the others. New
  // experiments and the duel are committed together: a crash in between leaves nothing, and the
  // step after a restart runs the same deterministic pushes again.
  std::vector<NewExperiment> fresh;
  const auto& known = c.experiments;
  std::optional<std::string> failure;  // why a new push failed; the duel is then run again
  // The new experiments alone, without their duel: a failed or interrupted attempt keeps every
  // push it ran (a completed one is reused by the next attempt, a failed one never).
  auto store_alone = [&] {
    std::vector<std::int64_t> ids;
    ctx_.store.write([&](store::Repo& r) {
      for (const auto& n : fresh)
        if (n.row.status != "pending") ids.push_back(r.insert_experiment(n.row, n.trajectory));
    });
    return ids;
  };
  auto resolve = [&](const Eigen::VectorXd& x, bool& reused) -> std::int64_t {
    for (const auto& e : known)
      if (!failed_push(e) && same_point(c.space, c.point(e), x)) {
        reused = true;
        return e.id;
      }
    for (std::size_t i = 0; i < fresh.size(); ++i)
      if (same_point(c.space, c.point(fresh[i].row), x)) {
        reused = false;
        return -static_cast<std::int64_t>(i) - 1;
      }
    reused = false;
    NewExperiment n;
    n.row.campaign_id = id;
    n.row.params_json = point_json(x);
    n.row.backend = c.row.backend;
    n.row.seed =
        static_cast<std::int64_t>(derive_seed(static_cast<std::uint64_t>(c.row.seed),
                                              0x5eed0000ULL + known.size() + fresh.size()) >>
                                  11);
    if (!backend->runs_pushes()) {
      n.row.status = "pending";
    } else {
      ctx_.events.publish(id, "progress",
                          json{{"stage", "push"},
                               {"push", fresh.size() + 1},
                               {"message", "running push " + std::to_string(fresh.size() + 1) +
                                               " on " + c.row.backend},
                               {"params", named(c.space, x)}},
                          {.lab_only = true});  // the model's proposal
      backends::PushResult res;
      try {
        res = backend->run_for(id, x, static_cast<std::uint64_t>(n.row.seed),
                               c.weights.value_or(hw::CostWeights{}));
      } catch (...) {
        store_alone();
        throw;
      }
      if (res.failed) failure = res.error.value_or(res.status);
      n.row.status = res.status;
      n.row.steps = res.steps;
      if (res.terms) {
        n.row.j1 = res.terms->j1;
        n.row.j2 = res.terms->j2;
        n.row.j3 = res.terms->j3;
      }
      n.row.cost = res.cost;
      n.row.error = res.error;
      n.trajectory = res.trajectory_json;
      n.row.finished_at = store::now_iso();
    }
    fresh.push_back(std::move(n));
    return -static_cast<std::int64_t>(fresh.size());
  };
  bool a_reused = false, b_reused = false;
  const std::int64_t pa = resolve(duel.a, a_reused);
  const std::int64_t pb = failure ? 0 : resolve(duel.b, b_reused);
  if (failure) {
    const auto ids = store_alone();
    ctx_.events.publish(id, "experiment-failed",
                        json{{"experiment_id", ids.empty() ? 0 : ids.back()},
                             {"reason", *failure},
                             {"message", "push stopped for safety (" + *failure +
                                             "); the duel runs again after a reset"}});
    return false;
  }
  std::int64_t duel_id = 0;
  int seq = 0;
  ctx_.store.write([&](store::Repo& r) {
    std::vector<std::int64_t> inserted(fresh.size(), 0);
    auto id_of = [&](std::int64_t placeholder) {
      if (placeholder > 0) return placeholder;
      auto& slot = inserted[static_cast<std::size_t>(-placeholder - 1)];
      if (slot == 0) {
        const auto& n = fresh[static_cast<std::size_t>(-placeholder - 1)];
        slot = r.insert_experiment(n.row, n.trajectory);
      }
      return slot;
    };
    store::DuelRow d;
    d.campaign_id = id;
    seq = r.max_seq(id) + 1;
    d.seq = seq;
    d.source = "method";
    d.a_experiment_id = id_of(pa);
    d.b_experiment_id = id_of(pb);
    d.a_reused = a_reused;
    d.b_reused = b_reused;
    d.recommended_json = point_json(rec);
    duel_id = r.insert_duel(d);
    r.update_campaign_state(id, state_to_store(opt.state()), point_json(rec));
  });
  ctx_.events.publish(id, "duel-ready",
                      json{{"duel_id", duel_id},
                           {"seq", seq},
                           {"source", "method"},
                           {"experiments_executed", static_cast<int>(known.size())},
                           {"experiments_new", static_cast<int>(fresh.size())}});
  return true;
}

// Pool duels for every waiting remote expert, committed together: one fsync serves them all
// when many experts vote on one campaign at once.
void Proposer::propose_pool(const Plan& plan) {
  const std::int64_t id = plan.campaign.row.id;
  const CampaignData& c = plan.campaign;
  struct Made {
    std::int64_t expert = 0, a = 0, b = 0, duel_id = 0;
    std::string state;
  };
  std::vector<Made> made;
  std::vector<store::ExperimentRow> exps;
  std::map<std::int64_t, std::vector<engine::Comparison>> comps;
  std::map<std::int64_t, std::optional<std::string>> saved;
  ctx_.store.read([&](store::Repo& r) {
    exps = r.experiments(id);
    for (auto e : plan.experts) {
      comps[e] = to_comparisons(r.expert_comparisons(id, e));
      saved[e] = r.expert_model(id, e);
    }
  });
  // The pool: every distinct stored push of the campaign that has a result.
  std::vector<Eigen::VectorXd> pool;
  std::vector<std::int64_t> pool_ids;
  for (const auto& e : exps) {
    if (e.status == "error" || e.status == "pending" || e.status == "running" || failed_push(e))
      continue;
    const Eigen::VectorXd x = c.point(e);
    if (find_stored(c.space, pool, x)) continue;
    pool.push_back(x);
    pool_ids.push_back(e.id);
  }
  if (pool.size() < 2) throw std::runtime_error("the campaign has fewer than two stored pushes");
  for (auto expert : plan.experts) {
    ctx_.events.publish(id, "progress",
                        json{{"stage", "fit"},
                             {"expert_id", expert},
                             {"message", "choosing a pair among the stored pushes"}},
                        {.expert = expert});
    engine::OptimizerState state =
        saved[expert]
            ? engine::state_from_json(json::parse(*saved[expert]))
            : engine::Optimizer(c.space, c.row.method, c.options, pool_seed(c.row.seed, expert))
                  .state();
    state.comparisons = std::move(comps[expert]);
    engine::Optimizer opt(std::move(state));
    const engine::Duel duel = opt.next_duel(pool);
    const auto ia = find_stored(c.space, pool, duel.a), ib = find_stored(c.space, pool, duel.b);
    if (!ia || !ib) throw std::runtime_error("pool proposal is not a stored experiment");
    made.push_back(Made{expert, pool_ids[*ia], pool_ids[*ib], 0, state_to_store(opt.state())});
  }
  // In the group commit of the votes that asked for them: their fsync serves these duels too.
  ctx_.store.write_grouped([&](store::Repo& r) {
    for (auto& m : made) {
      store::DuelRow d;
      d.campaign_id = id;
      d.seq = r.max_seq(id) + 1;
      d.source = "pool";
      d.pool_expert_id = m.expert;
      d.a_experiment_id = m.a;
      d.b_experiment_id = m.b;
      d.a_reused = true;
      d.b_reused = true;
      d.assigned_expert_id = m.expert;
      m.duel_id = r.insert_duel(d);
      r.insert_assignment(m.duel_id, m.expert);
      r.put_expert_model(id, m.expert, m.state);
    }
  });
  for (const auto& m : made) {
    ctx_.demand.drop_pool(id, m.expert);
    ctx_.events.publish(id, "duel-ready",
                        json{{"duel_id", m.duel_id}, {"source", "pool"}, {"expert_id", m.expert}},
                        {.expert = m.expert});
  }
}

}  // namespace prefpush::campaign
