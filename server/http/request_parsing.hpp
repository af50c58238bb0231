#pragma once
// Request bodies and query strings into the campaign service's typed requests. The readers are
// strict: the wrong type, a missing required field or an unknown key is a 400 naming the field.
#include <string>

#include <nlohmann/json.hpp>

#include "campaign/requests.hpp"

namespace httplib {
struct Request;
}

namespace prefpush::http {

campaign::ExpertSpec parse_expert_spec(const nlohmann::json& body);
campaign::CampaignSpec parse_campaign_spec(const nlohmann::json& body);
campaign::RemoteSettings parse_remote_settings(const nlohmann::json& body);
campaign::VoteRequest parse_vote(const nlohmann::json& body);
campaign::ExperimentReport parse_report(const nlohmann::json& body);
campaign::ExperimentFailure parse_failure(const nlohmann::json& body);
campaign::ModelQuery parse_model_query(const httplib::Request& req);

// The body as a JSON object; an empty body is {} when `optional`, else a 400.
nlohmann::json parse_body(const httplib::Request& req, bool optional);
// A route that takes no body: an empty body or {} (anything else is a 400).
void require_no_fields(const httplib::Request& req, const std::string& route);
int int_param(const httplib::Request& req, const char* key, int def, int lo, int hi);
bool bool_param(const httplib::Request& req, const char* key, bool def);

}  // namespace prefpush::http

#include "analysis/bo_on_learned.hpp"
#include "analysis/campaign_analysis.hpp"

namespace prefpush::http {
// GET /campaigns/{id}/analysis?weights=a1,a2,a3&folds=5&experts=1,2
analysis::AnalysisRequest parse_analysis_query(const httplib::Request& req);
// POST /campaigns/{id}/analysis:bo {"method", "budget", "seeds", "weights", "folds", "experts"}
// with budget <= kApiMaxBoBudget and budget x seeds <= kApiMaxBoEvaluations.
inline constexpr int kApiMaxBoBudget = 200, kApiMaxBoEvaluations = 2000;
std::pair<analysis::AnalysisRequest, analysis::BoSettings> parse_bo_body(
    const nlohmann::json& body);
}  // namespace prefpush::http
