#include "analysis/campaign_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "text/whole_number.hpp"

namespace prefpush::analysis {

void AnalysisRequest::check() const {
  if (weights) weights->check("weights");
  if (folds < 2 || folds > 50) throw std::invalid_argument("folds: must be in [2, 50]");
  for (std::size_t i = 0; i < experts.size(); ++i)  // each once (a CLI review and a review)
    if (std::find(experts.begin(), experts.begin() + i, experts[i]) != experts.begin() + i)
      throw std::invalid_argument("experts: expert " + std::to_string(experts[i]) +
                                  " is given twice");
}

std::vector<const Vote*> select_votes(const Dataset& d, const std::vector<std::int64_t>& experts) {
  std::vector<const Vote*> out;
  for (const auto& v : d.votes)
    if (experts.empty() ? v.primary
                        : std::find(experts.begin(), experts.end(), v.expert_id) != experts.end())
      out.push_back(&v);
  for (auto id : experts)
    if (std::none_of(d.votes.begin(), d.votes.end(),
                     [id](const Vote& v) { return v.expert_id == id; }))
      throw std::invalid_argument("experts: expert " + std::to_string(id) +
                                  " has no active vote in this campaign");
  return out;
}

CampaignAnalysis analyse(std::int64_t campaign_id, std::shared_ptr<const Dataset> data,
                         const AnalysisRequest& request,
                         const std::optional<hw::CostWeights>& campaign_weights,
                         const Watch& watch) {
  request.check();
  CampaignAnalysis a;
  a.campaign_id = campaign_id;
  a.data = std::move(data);
  const Dataset& d = *a.data;
  a.votes = select_votes(d, request.experts);
  a.weights = request.weights ? request.weights : campaign_weights;
  if (a.weights) a.designed = designed_consistency(d, a.votes, *a.weights);
  a.plan = plan_folds(a.votes.size(), request.folds);
  a.linear = fit_linear_cost(d, a.votes, a.plan);
  engine::LearnedCostOptions lo;
  lo.seed = static_cast<std::uint64_t>(campaign_id);
  lo.stop = watch.stop;  // within a fit too: one takes minutes on a few hundred duels
  a.learned = fit_learned(d, a.votes, a.plan, lo, watch);
  a.experts = experts_agreement(d, lo, watch);
  return a;
}

}  // namespace prefpush::analysis

namespace prefpush::analysis {
namespace {
std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}
}  // namespace

hw::CostWeights parse_weights_text(const std::string& text, const std::string& what) {
  const auto items = split_commas(text);
  if (items.size() != 3)
    throw std::invalid_argument(what + ": three comma-separated numbers a1,a2,a3");
  double w[3];
  for (int i = 0; i < 3; ++i) {
    const std::string& s = items[static_cast<std::size_t>(i)];
    if (!text::parse_whole(s, w[i]) || !std::isfinite(w[i]) || w[i] < 0)
      throw std::invalid_argument(what + ": '" + s + "' is not a finite number >= 0");
  }
  return hw::CostWeights{w[0], w[1], w[2]};
}

std::vector<std::int64_t> parse_ids_text(const std::string& text, const std::string& what) {
  std::vector<std::int64_t> out;
  for (const auto& s : split_commas(text)) {
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (s.empty() || used != s.size() || v < 1 || s[0] == '+' || s[0] == ' ')
      throw std::invalid_argument(what + ": '" + s + "' is not a positive integer id");
    out.push_back(v);
  }
  return out;
}
}  // namespace prefpush::analysis
