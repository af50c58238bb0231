#include "campaign/insight.hpp"

#include <algorithm>
#include <map>

#include "campaign/access.hpp"
#include "campaign/errors.hpp"

namespace prefpush::campaign {

History Insight::history(const store::ExpertRow& caller, std::int64_t campaign_id) {
  return ctx_.store.read([&](store::Repo& r) {
    History h;
    h.campaign = load_campaign(r, campaign_id);
    check_visible(caller, h.campaign.row);
    const auto exps = r.experiments(campaign_id);
    std::map<std::int64_t, const store::ExperimentRow*> by_id;
    for (const auto& e : exps) by_id[e.id] = &e;
    std::map<std::int64_t, std::vector<store::VoteRow>> votes;
    for (auto& v : r.votes_of_campaign(campaign_id))
      if (v.kind == "vote" && sees_vote(caller, v)) votes[v.duel_id].push_back(std::move(v));
    std::int64_t max_exp = 0;
    std::optional<double> best;
    for (const auto& d : r.duels(campaign_id)) {
      if (is_remote(caller) && !r.is_assigned(d.id, caller.id)) continue;
      HistoryRow row;
      row.duel = as_seen_by(caller, d);
      const auto& ea = *by_id.at(d.a_experiment_id);
      const auto& eb = *by_id.at(d.b_experiment_id);
      row.a = parse_point(ea.params_json);
      row.b = parse_point(eb.params_json);
      row.a_cost = ea.cost;
      row.b_cost = eb.cost;
      max_exp = std::max({max_exp, d.a_experiment_id, d.b_experiment_id});
      row.experiments_executed = static_cast<int>(
          std::count_if(exps.begin(), exps.end(), [&](const auto& e) { return e.id <= max_exp; }));
      h.experiments_reused += (d.a_reused ? 1 : 0) + (d.b_reused ? 1 : 0);
      row.experiments_reused = h.experiments_reused;
      for (auto c : {ea.cost, eb.cost})
        if (c) best = best ? std::min(*best, *c) : *c;
      row.best_cost_so_far = best;
      row.votes = votes[d.id];
      h.rows.push_back(std::move(row));
    }
    h.experiments_executed = static_cast<int>(exps.size());
    return h;
  });
}

ModelSlice Insight::model(const store::ExpertRow& caller, std::int64_t campaign_id,
                          const ModelQuery& q) {
  const CampaignData c = ctx_.store.read([&](store::Repo& r) {
    CampaignData c = load_campaign(r, campaign_id, Load::model);
    check_visible(caller, c.row);
    require_model(caller, campaign_id);
    return c;
  });
  ModelSlice s;
  s.space = c.space;
  s.uses_costs = engine::uses_costs(c.row.method);
  const int dim = c.space.dim();
  if (c.recommended) {
    s.at = *c.recommended;
  } else {
    s.at.resize(dim);
    for (int i = 0; i < dim; ++i) s.at[i] = 0.5 * (c.space.params[i].low + c.space.params[i].high);
  }
  if (q.at) {
    if (static_cast<int>(q.at->size()) != dim)
      throw invalid("at: needs " + std::to_string(dim) + " comma-separated values");
    s.at = Eigen::Map<const Eigen::VectorXd>(q.at->data(), dim);
    try {
      c.space.check_point(s.at, "at");
    } catch (const std::invalid_argument& e) {
      throw invalid(e.what());
    }
  }
  for (const auto& name : q.vary) {
    int k = -1;
    for (int i = 0; i < dim; ++i)
      if (c.space.params[i].name == name) k = i;
    if (k < 0) throw invalid("vary: unknown parameter '" + name + "'");
    s.dims.push_back(k);
  }
  if (s.dims.empty() || s.dims.size() > 2 || (s.dims.size() == 2 && s.dims[0] == s.dims[1]))
    throw invalid("vary: one or two distinct parameter names, comma-separated");
  const int max_n = s.dims.size() == 1 ? 400 : 60;
  if (q.n < 2 || q.n > max_n)
    throw invalid("n: must be in [2, " + std::to_string(max_n) + "] for " +
                  std::to_string(s.dims.size()) + " varied parameters");
  s.n = q.n;
  const int rows = s.dims.size() == 1 ? q.n : q.n * q.n;
  Eigen::MatrixXd X(rows, dim);
  s.points.resize(rows, static_cast<Eigen::Index>(s.dims.size()));
  for (int r = 0; r < rows; ++r) {
    Eigen::VectorXd x = s.at;
    const int idx[2] = {r % q.n, r / q.n};
    for (std::size_t k = 0; k < s.dims.size(); ++k) {
      const auto& p = c.space.params[s.dims[k]];
      // The share first: width * idx overflowed for a width near the largest double.
      const double share = static_cast<double>(idx[k]) / (q.n - 1);
      x[s.dims[k]] = p.low + (p.high - p.low) * share;
      s.points(r, static_cast<Eigen::Index>(k)) = x[s.dims[k]];
    }
    X.row(r) = x.transpose();
  }
  engine::Optimizer opt(c.state());
  const engine::Prediction pr = opt.predict(X);
  s.mean = pr.mean;
  s.std = pr.std;
  return s;
}

SimulatedPush Insight::simulate_recommended(const store::ExpertRow& caller,
                                            std::int64_t campaign_id) {
  const CampaignData c = ctx_.store.read([&](store::Repo& r) {
    CampaignData c = load_campaign(r, campaign_id);
    check_visible(caller, c.row);
    require_model(caller, campaign_id);
    return c;
  });
  backends::BackendEntry* backend = ctx_.backends.find(c.row.backend);
  if (!backend || !backend->simulates())
    throw conflict("campaign " + std::to_string(campaign_id) + ": the " + c.row.backend +
                   " backend has no simulator to run an extra push on (watch its stored pushes)");
  if (!c.recommended)
    throw conflict("campaign " + std::to_string(campaign_id) +
                   " has no recommendation yet (no duel proposed)");
  // Seeded by the campaign: the same recommendation plays the same push every time.
  const auto seed = static_cast<std::uint64_t>(c.row.seed) ^ 0x7ec0ULL;
  return SimulatedPush{c.space, *c.recommended,
                       backend->run(*c.recommended, seed, c.weights.value_or(hw::CostWeights{}))};
}

ExportData Insight::export_all(const store::ExpertRow& caller, std::int64_t campaign_id,
                               bool trajectories) {
  return ctx_.store.read([&](store::Repo& r) {
    ExportData out;
    const CampaignData c = load_campaign(r, campaign_id);
    check_visible(caller, c.row);
    out.campaign.data = c;
    if (!sees_model(caller)) drop_model(out.campaign.data);
    out.campaign.counts = r.counts(campaign_id);
    out.campaign.status = campaign_status(c.row, out.campaign.counts);
    for (auto& e : r.experiments(campaign_id)) {
      ExperimentDetail d{e, c.space, std::nullopt};
      if (trajectories && e.has_trajectory) d.trajectory = r.trajectory_json(e.id);
      out.experiments.push_back(std::move(d));
    }
    // A remote expert exports what /duels and /votes show them: their duels and their votes.
    for (auto& d : r.duels(campaign_id))
      if (!is_remote(caller) || r.is_assigned(d.id, caller.id))
        out.duels.push_back(as_seen_by(caller, std::move(d)));
    for (auto& v : r.votes_of_campaign(campaign_id))
      if (sees_vote(caller, v)) out.votes.push_back(std::move(v));
    return out;
  });
}

}  // namespace prefpush::campaign
