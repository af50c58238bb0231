#pragma once
// Read-only views of a campaign for people: the duel-by-duel history, slices of the posterior of
// the campaign model, and the full export.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaigns.hpp"
#include "campaign/context.hpp"
#include "campaign/experiments.hpp"
#include "campaign/requests.hpp"

namespace prefpush::campaign {

struct HistoryRow {
  store::DuelRow duel;
  Eigen::VectorXd a, b;
  std::optional<double> a_cost, b_cost;
  int experiments_executed = 0;  // pushes run up to this duel
  int experiments_reused = 0;    // duel sides that reused a stored push, up to this duel
  std::optional<double> best_cost_so_far;
  std::vector<store::VoteRow> votes;  // the vote rows of the duel (active or not)
};

struct History {
  CampaignData campaign;
  std::vector<HistoryRow> rows;
  int experiments_executed = 0;
  int experiments_reused = 0;
};

struct ModelSlice {
  engine::Space space;
  std::vector<int> dims;  // the varied parameters
  int n = 0;
  Eigen::VectorXd at;
  Eigen::MatrixXd points;  // one row per grid point: the varied coordinates
  Eigen::VectorXd mean, std;
  bool uses_costs = false;  // bo-ei: cost units; otherwise the latent preference scale
};

// A push of the campaign's recommendation, run for people to watch; not stored.
struct SimulatedPush {
  engine::Space space;
  Eigen::VectorXd x;
  backends::PushResult result;
};

struct ExportData {
  CampaignSummary campaign;
  std::vector<ExperimentDetail> experiments;
  std::vector<store::DuelRow> duels;
  std::vector<store::VoteRow> votes;
};

class Insight {
 public:
  explicit Insight(Context& ctx) : ctx_(ctx) {}

  History history(const store::ExpertRow& caller, std::int64_t campaign_id);
  ModelSlice model(const store::ExpertRow& caller, std::int64_t campaign_id, const ModelQuery& q);
  // Throws DomainError (conflict) for a backend that runs no pushes itself.
  SimulatedPush simulate_recommended(const store::ExpertRow& caller, std::int64_t campaign_id);
  ExportData export_all(const store::ExpertRow& caller, std::int64_t campaign_id,
                        bool trajectories);

 private:
  Context& ctx_;
};

}  // namespace prefpush::campaign
