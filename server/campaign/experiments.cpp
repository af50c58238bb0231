#include "campaign/experiments.hpp"

#include <nlohmann/json.hpp>

#include "campaign/access.hpp"
#include "campaign/errors.hpp"
#include "json/trajectory_json.hpp"

namespace prefpush::campaign {
namespace {

// The experiment and its campaign, checked for the caller (store lock held).
std::pair<store::ExperimentRow, CampaignData> load(store::Repo& r, const store::ExpertRow& caller,
                                                   std::int64_t id) {
  auto e = r.experiment(id);
  if (!e) throw not_found("experiment " + std::to_string(id) + " does not exist");
  CampaignData c = load_campaign(r, e->campaign_id);
  check_visible(caller, c.row);
  return {*e, std::move(c)};
}

void require_external(const store::ExperimentRow& e) {
  if (e.backend != "none")
    throw conflict("experiment " + std::to_string(e.id) + " is run by the " + e.backend +
                   " backend, not by an external runner");
}

}  // namespace

ExperimentDetail Experiments::get(const store::ExpertRow& caller, std::int64_t id,
                                  bool trajectory) {
  return ctx_.store.read([&](store::Repo& r) {
    auto [e, c] = load(r, caller, id);
    ExperimentDetail d{e, c.space, std::nullopt};
    if (trajectory && e.has_trajectory) d.trajectory = r.trajectory_json(id);
    return d;
  });
}

std::vector<ExperimentDetail> Experiments::list(const store::ExpertRow& caller,
                                                std::int64_t campaign_id) {
  return ctx_.store.read([&](store::Repo& r) {
    const CampaignData c = load_campaign(r, campaign_id);
    check_visible(caller, c.row);
    std::vector<ExperimentDetail> out;
    for (auto& e : r.experiments(campaign_id))
      out.push_back(ExperimentDetail{std::move(e), c.space, std::nullopt});
    return out;
  });
}

ExperimentDetail Experiments::claim(const store::ExpertRow& caller, std::int64_t id) {
  require_role(caller, {"admin", "expert"});
  const ExperimentDetail out = ctx_.store.write([&](store::Repo& r) {
    auto [e, c] = load(r, caller, id);
    require_external(e);
    if (!r.claim_experiment(id, caller.id))
      throw conflict("experiment " + std::to_string(id) + " is " + e.status + ", not pending");
    return ExperimentDetail{*r.experiment(id), c.space, std::nullopt};
  });
  ctx_.events.publish(out.row.campaign_id, "experiment-claimed",
                      nlohmann::json{{"experiment_id", id}, {"expert_id", caller.id}},
                      {.expert = caller.id});
  return out;
}

ExperimentDetail Experiments::report(const store::ExpertRow& caller, std::int64_t id,
                                     const ExperimentReport& report) {
  require_role(caller, {"admin", "expert"});
  report.check();
  const ExperimentDetail out = ctx_.store.write([&](store::Repo& r) {
    auto [e, c] = load(r, caller, id);
    require_external(e);
    if (e.status == "reported")
      throw conflict("experiment " + std::to_string(id) +
                     " is reported; a report is final (run a new experiment to correct it)");
    if (e.status == "running" && e.claimed_by != caller.id)
      throw conflict("experiment " + std::to_string(id) + " is claimed by another runner");
    store::ExperimentRow row;
    if (report.cost_terms) {
      row.j1 = report.cost_terms->j1;
      row.j2 = report.cost_terms->j2;
      row.j3 = report.cost_terms->j3;
    }
    row.cost = report.cost;
    if (!row.cost && report.cost_terms && c.weights)
      row.cost = c.weights->total(*report.cost_terms);
    if (!row.cost)
      throw invalid("body.cost: required (the campaign has no cost weights for cost_terms)");
    if (!report.metrics.empty()) row.metrics_json = nlohmann::json(report.metrics).dump();
    std::optional<std::string> trajectory;
    if (report.trajectory) trajectory = json_io::trajectory_json(*report.trajectory).dump();
    if (!r.report_experiment(id, caller.id, row, trajectory))
      throw conflict("experiment " + std::to_string(id) + " changed meanwhile; read it again");
    return ExperimentDetail{*r.experiment(id), c.space, std::nullopt};
  });
  ctx_.events.publish(out.row.campaign_id, "experiment-reported",
                      nlohmann::json{{"experiment_id", id}});
  ctx_.trigger(out.row.campaign_id);
  return out;
}

ExperimentDetail Experiments::fail(const store::ExpertRow& caller, std::int64_t id,
                                   const ExperimentFailure& failure) {
  require_role(caller, {"admin", "expert"});
  failure.check();
  const ExperimentDetail out = ctx_.store.write([&](store::Repo& r) {
    auto [e, c] = load(r, caller, id);
    require_external(e);
    if (e.status != "running" || !e.claimed_by)
      throw conflict("experiment " + std::to_string(id) + " is " + e.status +
                     "; only a claimed push can fail");
    if (*e.claimed_by != caller.id && caller.role != "admin")
      throw conflict("experiment " + std::to_string(id) + " is claimed by another runner");
    if (!r.fail_experiment(id, *e.claimed_by, caller.id, failure.reason))
      throw conflict("experiment " + std::to_string(id) + " changed meanwhile; read it again");
    return ExperimentDetail{*r.experiment(id), c.space, std::nullopt};
  });
  ctx_.events.publish(out.row.campaign_id, "experiment-failed",
                      nlohmann::json{{"experiment_id", id}, {"reason", failure.reason}});
  return out;
}

}  // namespace prefpush::campaign
