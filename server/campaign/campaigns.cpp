#include "campaign/campaigns.hpp"

#include <algorithm>
#include <random>

#include "campaign/access.hpp"
#include "campaign/errors.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::campaign {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

CampaignStatus campaign_status(const store::CampaignRow& row, const store::CampaignCounts& n) {
  if (row.status == "closed") return CampaignStatus::closed;
  if (row.status == "paused") return CampaignStatus::paused;
  if (n.method_duels >= row.budget && n.open_method_duels == 0) return CampaignStatus::completed;
  return CampaignStatus::active;
}

CampaignSummary Campaigns::summary(store::Repo& r, const store::CampaignRow& row,
                                   const store::ExpertRow& caller) {
  CampaignSummary s;
  s.data = campaign_data(row);
  if (!sees_model(caller)) drop_model(s.data);
  s.counts = r.counts(row.id);
  s.status = campaign_status(row, s.counts);
  s.preparing = ctx_.demand.busy(row.id);
  s.worker_error = ctx_.demand.error(row.id);
  return s;
}

CampaignSummary Campaigns::create(const store::ExpertRow& caller, const CampaignSpec& spec) {
  require_role(caller, {"admin", "expert"});
  spec.check();
  const backends::BackendEntry* backend = ctx_.backends.find(spec.backend);
  if (!backend)
    throw invalid("body.backend: unknown backend '" + spec.backend +
                  "' (known: " + joined(ctx_.backends.names()) + ")");
  engine::Space space;
  if (spec.space) {
    space = *spec.space;
  } else if (auto d = backend->default_space()) {
    space = *d;
  } else {
    throw invalid("body.space: required for backend '" + spec.backend + "'");
  }
  try {
    backend->check_space(space);
  } catch (const std::invalid_argument& e) {
    throw invalid(std::string("body.") + e.what());
  }
  if (!engine::is_method(spec.method))
    throw invalid("body.method: unknown method '" + spec.method +
                  "' (known: " + joined(engine::method_names()) + ")");
  std::optional<hw::CostWeights> weights = backend->default_weights();
  if (spec.cost_weights) {
    if (!weights) throw invalid("body.cost_weights: the " + spec.backend + " backend has no terms");
    weights = spec.cost_weights;
  }
  engine::MethodOptions options = spec.options;
  if (spec.init_duels) options.initial_random_duels = *spec.init_duels;

  store::CampaignRow c;
  c.name = spec.name;
  c.backend = spec.backend;
  c.method = spec.method;
  c.init_duels = options.initial_random_duels;
  c.budget = spec.budget;
  c.seed = spec.seed ? *spec.seed : static_cast<std::int64_t>(std::random_device{}() & 0x7fffffffU);
  nlohmann::json w = nlohmann::json::object();
  if (weights) w = {{"a1", weights->a1}, {"a2", weights->a2}, {"a3", weights->a3}};
  c.weights_json = w.dump();
  c.space_json = engine::space_to_json(space).dump();
  c.options_json = engine::options_to_json(options).dump();
  c.created_by = caller.id;
  c.remote_budget = c.budget;
  // Validates space, method and options together (std::invalid_argument -> invalid) and gives
  // the state the first step starts from.
  std::string state;
  try {
    engine::Optimizer opt(space, c.method, options, static_cast<std::uint64_t>(c.seed));
    state = state_to_store(opt.state());
  } catch (const std::invalid_argument& e) {
    throw invalid(e.what());
  }
  const std::int64_t id = ctx_.store.write([&](store::Repo& r) {
    const std::int64_t id = r.insert_campaign(c);
    r.update_campaign_state(id, state, std::nullopt);
    return id;
  });
  ctx_.trigger(id);
  return get(caller, id);
}

CampaignSummary Campaigns::get(const store::ExpertRow& caller, std::int64_t id) {
  return ctx_.store.read([&](store::Repo& r) {
    auto row = r.campaign(id);
    if (!row) throw not_found("campaign " + std::to_string(id) + " does not exist");
    check_visible(caller, *row);
    return summary(r, *row, caller);
  });
}

bool Campaigns::visible(const store::ExpertRow& caller, std::int64_t id) {
  return ctx_.store.read([&](store::Repo& r) {
    const auto row = r.campaign(id);
    return row && !(is_remote(caller) && !row->remote_open);
  });
}

std::vector<CampaignListEntry> Campaigns::list(const store::ExpertRow& caller) {
  return ctx_.store.read([&](store::Repo& r) {
    std::vector<CampaignListEntry> out;
    for (const auto& row : r.campaigns()) {
      if (is_remote(caller) && !row.remote_open) continue;
      CampaignListEntry e{row.id, row.name, std::nullopt, std::nullopt};
      try {
        e.summary = summary(r, row, caller);
      } catch (const std::exception& ex) {
        e.error = ex.what();
      }
      out.push_back(std::move(e));
    }
    return out;
  });
}

CampaignSummary Campaigns::set_remote(const store::ExpertRow& caller, std::int64_t id,
                                      const RemoteSettings& s) {
  require_role(caller, {"admin", "expert"});
  s.check();
  ctx_.store.write([&](store::Repo& r) {
    auto row = r.campaign(id);
    if (!row) throw not_found("campaign " + std::to_string(id) + " does not exist");
    require_owner(caller, *row);
    // A closed campaign takes no votes: opening it showed remote.open true to nobody's use.
    if (row->status == "closed" && s.open)
      throw conflict("campaign " + std::to_string(id) + " is closed; closing is final");
    r.update_campaign_remote(id, s.open, s.budget.value_or(row->remote_budget));
  });
  ctx_.trigger(id);
  return get(caller, id);
}

CampaignSummary Campaigns::set_status(const store::ExpertRow& caller, std::int64_t id,
                                      const std::string& status) {
  require_role(caller, {"admin", "expert"});
  std::string backend;
  ctx_.store.write([&](store::Repo& r) {
    auto row = r.campaign(id);
    if (!row) throw not_found("campaign " + std::to_string(id) + " does not exist");
    require_owner(caller, *row);
    if (row->status == "closed" && status != "closed")
      throw conflict("campaign " + std::to_string(id) + " is closed; closing is final");
    r.update_campaign_status(id, status);
    backend = row->backend;
  });
  // A robot push of a paused or closed campaign that still waits for its reset does not start
  // (it would hold the cell); a running one finishes. Resuming waits for a reset again.
  if (status != "active")
    if (auto* b = ctx_.backends.find(backend))
      if (auto live = b->live_state();
          live && live->busy && live->campaign_id == id && live->phase == "waiting_for_reset")
        b->abort("campaign " + status);
  ctx_.events.publish(id, "campaign-status", nlohmann::json{{"status", status}});
  ctx_.trigger(id);
  return get(caller, id);
}

}  // namespace prefpush::campaign
