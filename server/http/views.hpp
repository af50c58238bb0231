#pragma once
// JSON views of the campaign service's typed values, in the shapes of the OpenAPI document
// (http/openapi.json). No store access and no campaign rules here.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "backends/registry.hpp"
#include "campaign/services.hpp"

namespace prefpush::http {

using nlohmann::json;

json expert_view(const store::ExpertRow& e);
json new_token_view(const campaign::NewToken& t);
json token_view(const store::TokenRow& t);
json campaign_view(const campaign::CampaignSummary& s);
json campaign_list_view(const std::vector<campaign::CampaignListEntry>& list);
json experiment_view(const campaign::ExperimentDetail& e);
json vote_view(const store::VoteRow& v);
json duel_view(const campaign::DuelDetail& d);
// The duel with the stored trajectory texts spliced in (tens of kilobytes are not re-parsed).
std::string duel_text(const campaign::DuelDetail& d, bool trajectories);
json history_view(const campaign::History& h);
json model_view(std::int64_t campaign_id, const campaign::ModelSlice& s);
json simulated_push_view(const campaign::SimulatedPush& p);
json export_view(const campaign::ExportData& e);
std::string export_csv(const campaign::ExportData& e);
json agreement_view(const campaign::Agreement& a);
json backends_view(const backends::Registry& r);
json cell_state_view(const campaign::CellState& s);

}  // namespace prefpush::http
