#pragma once
// A campaign as the engine and the views see it, loaded in one place: the typed space, method
// options and cost weights, the recommendation, and on request the experiments and the
// comparisons. The vote log is the single source of truth for comparisons: the saved optimiser
// state carries none, and state() fills them in from the active votes.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "optimizer.hpp"
#include "pusher/episode.hpp"
#include "store/repo.hpp"

namespace prefpush::campaign {

// Stored points are JSON arrays in the order of the space. Throws std::runtime_error for a row that
// is not an array of finite numbers (a corrupt row must not become a NaN in a model).
Eigen::VectorXd parse_point(const std::string& json_text);
std::string point_json(const Eigen::VectorXd& x);

enum class CampaignStatus { active, paused, closed, completed };
const char* to_string(CampaignStatus s);

struct CampaignData {
  store::CampaignRow row;
  engine::Space space;
  engine::MethodOptions options;
  std::optional<hw::CostWeights> weights;  // nullopt: the backend has no cost terms
  std::optional<Eigen::VectorXd> recommended;
  // Loaded with Load::model or Load::all:
  std::vector<store::ExperimentRow> experiments;
  std::vector<engine::Comparison> comparisons;  // active primary votes, in vote order

  // The optimiser state of the last proposal with the data of the vote log (and, for methods
  // that see costs, the experiments' costs): the same inputs after a restart, the same duel.
  engine::OptimizerState state() const;
  Eigen::VectorXd point(const store::ExperimentRow& e) const { return parse_point(e.params_json); }
};

enum class Load { row, model };

// Throws DomainError (not_found) when the campaign does not exist and std::runtime_error naming
// the campaign when a stored row is corrupt.
CampaignData load_campaign(store::Repo& repo, std::int64_t id, Load what = Load::row);
// The parsed form of a row already read.
// The campaign without its model: optimiser state and recommendation (what a remote expert is
// shown of it; access.hpp, sees_model).
void drop_model(CampaignData& d);
CampaignData campaign_data(const store::CampaignRow& row);

// The state to store: everything but the data, which the vote log and the experiments hold.
std::string state_to_store(const engine::OptimizerState& s);

std::vector<engine::Comparison> to_comparisons(const std::vector<store::ComparisonRow>& rows);

}  // namespace prefpush::campaign
