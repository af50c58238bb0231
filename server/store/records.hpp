#pragma once
// Rows of the store, as plain structs (JSON columns stay JSON text here; the service parses).
#include <cstdint>
#include <optional>
#include <string>

namespace prefpush::store {

struct ExpertRow {
  std::int64_t id = 0;
  std::string name;
  std::string role;  // admin | expert | remote
  std::string kind;  // human | oracle
  std::string created_at;
};

struct TokenRow {
  std::int64_t id = 0;
  std::int64_t expert_id = 0;
  std::string sha256;
  std::string created_at;
  std::optional<std::string> revoked_at;
};

struct CampaignRow {
  std::int64_t id = 0;
  std::string name;
  std::string space_json;
  std::string method;
  std::string options_json;
  std::int64_t seed = 0;
  int init_duels = 0;
  int budget = 1;
  std::string backend;
  std::string weights_json;
  bool remote_open = false;
  int remote_budget = 0;
  std::int64_t created_by = 0;
  std::string created_at;
  std::optional<std::string> state_json;
  std::optional<std::string> recommended_json;
  std::string status = "active";  // active | paused | closed (set by its owners)
};

struct ExperimentRow {
  std::int64_t id = 0;
  std::int64_t campaign_id = 0;
  std::string params_json;
  std::string backend;
  std::int64_t seed = 0;
  std::string status;
  std::optional<std::int64_t> steps;
  std::optional<double> j1, j2, j3, cost;
  std::optional<std::string> metrics_json;
  std::optional<std::string> error;
  std::string created_at;
  std::optional<std::string> finished_at;
  bool has_trajectory = false;
  std::optional<std::int64_t> claimed_by;
  std::int64_t failed_attempts = 0;         // runs its runner reported failed (experiments:fail)
  std::optional<std::string> last_failure;  // the reason of the latest
};

struct DuelRow {
  std::int64_t id = 0;
  std::int64_t campaign_id = 0;
  int seq = 0;
  std::string source;  // method | pool
  std::optional<std::int64_t> pool_expert_id;
  std::int64_t a_experiment_id = 0;
  std::int64_t b_experiment_id = 0;
  bool a_reused = false;
  bool b_reused = false;
  std::optional<std::int64_t> assigned_expert_id;
  std::optional<std::string> recommended_json;
  std::string created_at;
  bool skipped = false;
};

struct VoteRow {
  std::int64_t id = 0;
  std::int64_t duel_id = 0;
  std::int64_t expert_id = 0;
  std::string kind;  // vote | undo | restore
  std::optional<std::string> outcome;
  std::optional<std::int64_t> target_vote_id;
  std::optional<std::string> client_vote_id;
  std::string created_at;
  bool active = false;  // for kind == vote: not undone (or restored after its last undo)
  std::string expert_name;
};

// Progress of a campaign, counted in SQL.
struct CampaignCounts {
  int method_duels = 0;       // not skipped
  int open_method_duels = 0;  // without an active vote of their expert
  int pool_duels = 0;
  int active_votes = 0;
  int experiments = 0;
  int reused = 0;  // duel sides that reused a stored push
};

// One active vote seen by the engine: the params of both experiments and the outcome.
struct ComparisonRow {
  std::string a_params_json;
  std::string b_params_json;
  std::string outcome;  // a | b | tie
};

}  // namespace prefpush::store
