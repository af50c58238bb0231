#pragma once
// `prefpush analyse ... --report FILE.html`: the analysis JSON (notes/analysis-contract.md, the
// body of GET /campaigns/{id}/analysis) drawn as a self-contained page: agreement per
// iteration, the cost terms with the disagreements marked, learned against designed cost,
// the shares by term subset, gap and rank, BO on the learned cost, and the tables.
#include <nlohmann/json.hpp>
#include <string>

namespace prefpush::report {

// report = f(analysis JSON). Throws std::invalid_argument naming the field when a required
// part is missing or mistyped; optional parts (bo, experts, by_gap, ...) are drawn when present.
std::string analysis_report_html(const nlohmann::json& analysis);

}  // namespace prefpush::report
