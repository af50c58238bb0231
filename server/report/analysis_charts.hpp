#pragma once
// The charts of the analysis report, each built from its part of the analysis JSON (the
// contract's field names). Shared by analysis_report.cpp only.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "report/bar_chart.hpp"
#include "report/json_fields.hpp"
#include "report/xy_chart.hpp"

namespace prefpush::report::analysis {

// Votes against the designed cost per iteration (1 agree, 0 disagree, 0.5 tie) and the running
// share of agreement; disagreements marked.
XYChart agreement_by_iteration(const Fields& f, const nlohmann::json& designed);
// Designed cost of both pushes of each duel, the chosen one filled; disagreements marked.
XYChart designed_cost_by_iteration(const Fields& f, const nlohmann::json& designed);
// One chart per cost term (j1, j2, j3): the term of the chosen and of the other push per
// duel, disagreements marked. Terms come from by_iteration[].a/b.terms, or through
// a/b.experiment_id from the experiments; with neither, from the disagreements alone.
std::vector<XYChart> terms_by_iteration(const Fields& f, const nlohmann::json& analysis);
// Learned against designed cost per experiment; pushes in a disagreement ringed.
XYChart learned_against_designed(const Fields& f, const nlohmann::json& analysis);
// Shares of agreement per subset of terms, per cost gap, per top fraction of pushes.
BarChart shares_by_terms(const Fields& f, const nlohmann::json& designed);
std::optional<BarChart> shares_by_gap(const Fields& f, const nlohmann::json& designed);
std::optional<BarChart> shares_by_rank(const Fields& f, const nlohmann::json& designed);
// Best learned cost so far of BO (mean +- s.e. over seeds) and of the campaign's own pushes.
XYChart bo_curves(const Fields& f, const nlohmann::json& bo);

// "j1+j2" for ["j1","j2"].
std::string term_set(const nlohmann::json& terms);
// The three cost terms, in order.
inline const std::vector<std::string>& term_names() {
  static const std::vector<std::string> t = {"j1", "j2", "j3"};
  return t;
}

}  // namespace prefpush::report::analysis
