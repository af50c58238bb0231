#pragma once
// JSON of a campaign analysis: the body of GET /campaigns/{id}/analysis, of
// POST /campaigns/{id}/analysis:bo (with "bo") and of `prefpush analyse --json`; the shape of
// /work/notes/analysis-contract.md, schema "Analysis" in http/openapi.json.
#include <optional>

#include <nlohmann/json.hpp>

#include "campaign/analysis.hpp"

namespace prefpush::http {

nlohmann::json analysis_view(const analysis::CampaignAnalysis& a,
                             const std::optional<backends::PushResult>& bo_push = std::nullopt);

}  // namespace prefpush::http
