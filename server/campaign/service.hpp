#pragma once
// Campaign logic: experts and tokens, campaigns, duels (live from the method, replayed and
// pool-restricted for remote experts), the append-only vote log, experiments and their reuse,
// and the background step that fits the model and prepares the next duel. Every write is one
// SQLite transaction committed before the caller answers. Views are returned as JSON objects in
// the shape of the OpenAPI document (http/openapi.json).
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "backend/backend.hpp"
#include "campaign/events.hpp"
#include "campaign/worker.hpp"
#include "core/types.hpp"
#include "http/auth.hpp"
#include "store/group_commit.hpp"
#include "store/store.hpp"

namespace prefpush::campaign {

using nlohmann::json;
using store::ExpertRow;

// Makes the backend of a campaign by name ("sim", ...); nullptr for names it does not know.
// "none" (the client evaluates) is handled by the service itself.
using BackendFactory = std::function<std::unique_ptr<hw::Backend>(const std::string& name)>;

struct ServiceConfig {
  int worker_threads = 2;
  BackendFactory backends;
  std::vector<std::string> backend_names;  // besides "none"; what backends can make
};

struct NextDuel {
  std::string status;  // ready | preparing | waiting | completed
  std::optional<std::int64_t> duel_id;
};

struct NewToken {
  ExpertRow expert;
  std::string token;  // shown once
};

class Service {
 public:
  Service(store::Store& store, EventHub& events, ServiceConfig config);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Queues a step for every campaign (resume after a restart).
  void resume_all();
  void wait_idle() { worker_.wait_idle(); }
  void stop();

  // ------------------------------------------------------------ experts and tokens
  std::optional<ExpertRow> authenticate(const std::string& token);
  // First start: creates the admin and returns its token; with a token from a file, makes sure
  // it is an admin token and returns nothing.
  std::optional<NewToken> ensure_admin(const std::optional<std::string>& token_from_file);
  NewToken create_expert(const json& body);
  NewToken create_token(std::int64_t expert_id);
  json experts_view();
  static json expert_view(const ExpertRow& e);

  // ------------------------------------------------------------ campaigns
  json create_campaign(const ExpertRow& caller, const json& body);
  json campaign_view(const ExpertRow& caller, std::int64_t id);
  json campaigns_view(const ExpertRow& caller);
  json set_remote(const ExpertRow& caller, std::int64_t id, const json& body);

  // ------------------------------------------------------------ duels and votes
  NextDuel next_duel(const ExpertRow& caller, std::int64_t campaign_id);
  // next_duel, waiting up to wait_ms for a duel being prepared.
  NextDuel next_duel_wait(const ExpertRow& caller, std::int64_t campaign_id, int wait_ms);
  // One duel as JSON text, with the stored trajectory text spliced in (the hot path).
  std::string duel_text(const ExpertRow& caller, std::int64_t duel_id, bool trajectories);
  json duels_view(const ExpertRow& caller, std::int64_t campaign_id);
  // Returns the vote and whether it was created (false: a retry with the same vote_id).
  std::pair<json, bool> vote(const ExpertRow& caller, std::int64_t duel_id, const json& body);
  json undo_vote(const ExpertRow& caller, std::int64_t vote_id);
  json restore_vote(const ExpertRow& caller, std::int64_t vote_id);
  json votes_view(const ExpertRow& caller, std::int64_t campaign_id);

  // ------------------------------------------------------------ experiments and analysis
  json experiment_view(const ExpertRow& caller, std::int64_t id, bool trajectory);
  json experiments_view(const ExpertRow& caller, std::int64_t campaign_id);
  json report_experiment(const ExpertRow& caller, std::int64_t id, const json& body);
  // Backend none: an external runner takes a pending experiment (pending -> running; 409 when
  // another runner has it or it is done).
  json claim_experiment(const ExpertRow& caller, std::int64_t id);
  json history_view(const ExpertRow& caller, std::int64_t campaign_id);
  // Posterior of the campaign model on a 1-D or 2-D slice through `at` (default: recommendation).
  json model_view(const ExpertRow& caller, std::int64_t campaign_id, const std::string& vary, int n,
                  const std::optional<std::string>& at);
  json export_view(const ExpertRow& caller, std::int64_t campaign_id, bool trajectories);
  std::string export_csv(const ExpertRow& caller, std::int64_t campaign_id);

  std::vector<std::string> backend_names() const;
  EventHub& events() { return events_; }
  // Checks that the caller may see the campaign (404 when it does not exist).
  void check_campaign_access(const ExpertRow& caller, std::int64_t campaign_id);

  // The worker's job (public for tests): prepares what the campaign needs now.
  void step(std::int64_t campaign_id);

 private:
  struct Plan;
  bool plan_step(std::int64_t campaign_id, Plan& plan);
  void propose_live(const Plan& plan);
  void propose_pool(const Plan& plan);
  struct PendingExperiment {
    store::ExperimentRow row;
    std::optional<std::string> trajectory;
    std::int64_t inserted_id = 0;
  };
  std::int64_t resolve_point(const store::CampaignRow& c, const Eigen::VectorXd& x,
                             std::vector<store::ExperimentRow>& known, bool allow_new, bool& reused,
                             std::vector<PendingExperiment>& pending);
  std::int64_t insert_pending(std::int64_t id, std::vector<PendingExperiment>& pending);
  json experiment_json(const store::ExperimentRow& e, const engine::Space& space, bool trajectory);
  json vote_json(const store::VoteRow& v);
  json append_vote_mark(const ExpertRow& caller, std::int64_t vote_id, const std::string& kind);
  json duel_json(const store::DuelRow& d, const engine::Space& space, bool trajectories,
                 std::optional<std::int64_t> viewer);
  std::string expert_name(std::int64_t id);
  store::CampaignRow campaign_or_404(std::int64_t id);

  store::Store& store_;
  EventHub& events_;
  ServiceConfig config_;
  http::TokenCache tokens_;

  std::mutex demand_mutex_;
  std::map<std::int64_t, std::set<std::int64_t>> live_waiting_;  // campaign -> experts
  std::map<std::int64_t, std::set<std::int64_t>> pool_waiting_;  // campaign -> remote experts
  std::map<std::int64_t, std::string> worker_errors_;
  std::set<std::int64_t> busy_;  // campaigns whose step is running
  std::map<std::int64_t, std::string> expert_names_;

  store::GroupCommit votes_commit_;  // votes: one transaction and one fsync per burst
  Worker worker_;                    // last: its threads use the members above
};

}  // namespace prefpush::campaign
