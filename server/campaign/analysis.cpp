#include "campaign/analysis.hpp"

#include <map>
#include <stdexcept>

#include "campaign/access.hpp"
#include "campaign/errors.hpp"

namespace prefpush::campaign {

std::shared_ptr<analysis::Dataset> load_dataset(store::Repo& r, const CampaignData& c) {
  auto d = std::make_shared<analysis::Dataset>();
  d->space = c.space;
  const std::int64_t id = c.row.id;
  std::map<std::int64_t, int> index;
  for (const auto& e : r.experiments(id)) {
    analysis::Push p;
    p.experiment_id = e.id;
    p.x = parse_point(e.params_json);
    if (e.j1 && e.j2 && e.j3) p.terms = hw::CostTerms{*e.j1, *e.j2, *e.j3};
    p.stored_cost = e.cost;
    p.status = e.status;
    index[e.id] = static_cast<int>(d->pushes.size());
    d->pushes.push_back(std::move(p));
  }
  std::map<std::int64_t, store::DuelRow> duels;
  for (auto& du : r.duels(id)) duels[du.id] = du;
  for (const auto& v : r.votes_of_campaign(id)) {
    if (v.kind != "vote" || !v.active || !v.outcome) continue;
    const auto du = duels.find(v.duel_id);
    if (du == duels.end()) continue;
    analysis::Vote a;
    a.duel_id = v.duel_id;
    a.duel_seq = du->second.seq;
    a.expert_id = v.expert_id;
    a.expert_name = v.expert_name;
    a.a = index.at(du->second.a_experiment_id);
    a.b = index.at(du->second.b_experiment_id);
    a.outcome = *v.outcome == "a"   ? engine::Outcome::a_better
                : *v.outcome == "b" ? engine::Outcome::b_better
                                    : engine::Outcome::tie;
    a.primary = du->second.source == "method" && du->second.assigned_expert_id &&
                *du->second.assigned_expert_id == v.expert_id;
    d->votes.push_back(std::move(a));
  }
  return d;
}

namespace {

// The campaign as loaded for an analysis, and the analysis of it.
struct Analysed {
  CampaignData campaign;
  analysis::CampaignAnalysis analysis;
};

void check_caller_and_request(const store::ExpertRow& caller,
                              const analysis::AnalysisRequest& req) {
  require_role(caller, {"admin", "expert"});
  try {
    req.check();
  } catch (const std::invalid_argument& e) {
    throw invalid(e.what());
  }
}

Analysed analysed(store::Store& store, const store::ExpertRow& caller, std::int64_t campaign_id,
                  const analysis::AnalysisRequest& req, const analysis::Watch& watch) {
  check_caller_and_request(caller, req);
  auto [campaign, data] = store.read([&](store::Repo& r) {
    CampaignData c = load_campaign(r, campaign_id);
    check_visible(caller, c.row);
    auto d = load_dataset(r, c);
    return std::pair{std::move(c), std::move(d)};
  });
  try {
    auto a = analysis::analyse(campaign_id, data, req, campaign.weights, watch);
    return {std::move(campaign), std::move(a)};
  } catch (const std::invalid_argument& e) {
    throw invalid(e.what());
  }
}

}  // namespace

void Analyses::check(const store::ExpertRow& caller, std::int64_t campaign_id,
                     const analysis::AnalysisRequest& req) {
  check_caller_and_request(caller, req);
  store_.read([&](store::Repo& r) {
    const CampaignData c = load_campaign(r, campaign_id);
    check_visible(caller, c.row);
    if (req.experts.empty()) return;
    // An expert named without a vote is a bad request, told before a place is asked for.
    try {
      analysis::select_votes(*load_dataset(r, c), req.experts);
    } catch (const std::invalid_argument& e) {
      throw invalid(e.what());
    }
  });
}

analysis::CampaignAnalysis Analyses::analyse(const store::ExpertRow& caller,
                                             std::int64_t campaign_id,
                                             const analysis::AnalysisRequest& req,
                                             const analysis::Watch& watch) {
  return analysed(store_, caller, campaign_id, req, watch).analysis;
}

BoResult Analyses::bo(const store::ExpertRow& caller, std::int64_t campaign_id,
                      const analysis::AnalysisRequest& req, const analysis::BoSettings& settings,
                      const analysis::Watch& watch) {
  try {
    settings.check();
  } catch (const std::invalid_argument& e) {
    throw invalid(e.what());
  }
  Analysed done = analysed(store_, caller, campaign_id, req, watch);
  BoResult out{std::move(done.analysis), std::nullopt};
  auto& a = out.analysis;
  if (!a.learned.model)
    throw conflict("campaign " + std::to_string(campaign_id) +
                   " has no votes to learn a cost from (" + a.learned.unavailable.value_or("") +
                   ")");
  a.bo = analysis::bo_on_learned(*a.learned.model, *a.data, settings, watch);
  backends::BackendEntry* be = backends_.find(done.campaign.row.backend);
  if (be && be->simulates()) {  // never an extra push on a robot cell
    const auto seed = static_cast<std::uint64_t>(campaign_id) ^ 0xB0ULL;
    out.push = be->run(a.bo->optimum, seed, a.weights.value_or(hw::CostWeights{}));
  }
  return out;
}

}  // namespace prefpush::campaign
