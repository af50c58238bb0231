#include "campaign/read_model.hpp"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "campaign/errors.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::campaign {

using nlohmann::json;

Eigen::VectorXd parse_point(const std::string& json_text) {
  const json j = json::parse(json_text, nullptr, false);
  if (!j.is_array()) throw std::runtime_error("stored point is not a JSON array: " + json_text);
  Eigen::VectorXd x(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
      throw std::runtime_error("stored point has a non-finite coordinate: " + json_text);
    x[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return x;
}

std::string point_json(const Eigen::VectorXd& x) {
  json a = json::array();
  for (Eigen::Index i = 0; i < x.size(); ++i) a.push_back(x[i]);
  return a.dump();
}

const char* to_string(CampaignStatus s) {
  switch (s) {
    case CampaignStatus::active:
      return "active";
    case CampaignStatus::paused:
      return "paused";
    case CampaignStatus::closed:
      return "closed";
    case CampaignStatus::completed:
      return "completed";
  }
  return "active";
}

engine::OptimizerState CampaignData::state() const {
  if (!row.state_json) throw std::runtime_error("campaign has no optimiser state");
  engine::OptimizerState s = engine::state_from_json(json::parse(*row.state_json));
  s.comparisons = comparisons;
  s.costs.clear();
  if (engine::uses_costs(row.method))
    for (const auto& e : experiments)
      if (e.cost) s.costs.push_back(engine::CostObservation{point(e), *e.cost});
  return s;
}

void drop_model(CampaignData& d) {
  d.row.state_json.reset();
  d.row.recommended_json.reset();
  d.recommended.reset();
}

CampaignData campaign_data(const store::CampaignRow& row) {
  CampaignData d;
  d.row = row;
  try {
    d.space = engine::space_from_json(json::parse(row.space_json));
    d.space.check();
    d.options = engine::options_from_json(json::parse(row.options_json));
    const json w = json::parse(row.weights_json);
    if (w.is_object() && !w.empty())
      d.weights = hw::CostWeights{w.at("a1").get<double>(), w.at("a2").get<double>(),
                                  w.at("a3").get<double>()};
    if (row.recommended_json) {
      d.recommended = parse_point(*row.recommended_json);
      if (d.recommended->size() != d.space.dim())
        throw std::runtime_error("recommendation has the wrong size");
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("campaign " + std::to_string(row.id) + " is corrupt: " + e.what());
  }
  return d;
}

CampaignData load_campaign(store::Repo& repo, std::int64_t id, Load what) {
  auto row = repo.campaign(id);
  if (!row) throw not_found("campaign " + std::to_string(id) + " does not exist");
  CampaignData d = campaign_data(*row);
  if (what == Load::model) {
    d.experiments = repo.experiments(id);
    d.comparisons = to_comparisons(repo.primary_comparisons(id));
  }
  return d;
}

std::string state_to_store(const engine::OptimizerState& s) {
  engine::OptimizerState bare = s;
  bare.comparisons.clear();
  bare.costs.clear();
  return engine::to_json(bare).dump();
}

std::vector<engine::Comparison> to_comparisons(const std::vector<store::ComparisonRow>& rows) {
  std::vector<engine::Comparison> out;
  out.reserve(rows.size());
  for (const auto& r : rows) {
    const engine::Outcome o = r.outcome == "a"   ? engine::Outcome::a_better
                              : r.outcome == "b" ? engine::Outcome::b_better
                                                 : engine::Outcome::tie;
    out.push_back(
        engine::Comparison{parse_point(r.a_params_json), parse_point(r.b_params_json), o});
  }
  return out;
}

}  // namespace prefpush::campaign
