#pragma once
// `prefpush bench --report FILE.html`: the reference paper's simulation figure drawn from the
// bench's JSON result (the document `--json` writes): best cost so far, mean +- standard error
// over seeds per method, by duel and by push, and the final recommendations.
#include <nlohmann/json.hpp>
#include <string>

namespace prefpush::report {

// Throws std::invalid_argument naming the field when the JSON does not follow the bench schema.
std::string bench_report_html(const nlohmann::json& bench);

}  // namespace prefpush::report
