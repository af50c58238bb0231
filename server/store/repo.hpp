#pragma once
// The queries of the server over one SQLite connection: constant SQL with bound values. A Repo is
// only reachable inside Store::read/write (store.hpp), which hold the lock and the transaction;
// it never decides HTTP codes or campaign rules.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/db.hpp"
#include "store/records.hpp"

namespace prefpush::store {

class Repo {
 public:
  explicit Repo(Db& db) : db_(db) {}

  // experts and tokens
  std::int64_t insert_expert(const std::string& name, const std::string& role,
                             const std::string& kind);
  std::optional<ExpertRow> expert(std::int64_t id);
  std::optional<ExpertRow> expert_by_name(const std::string& name);
  std::vector<ExpertRow> experts();
  std::optional<ExpertRow> expert_by_token_sha256(const std::string& sha256_hex);
  std::int64_t insert_token(std::int64_t expert_id, const std::string& sha256_hex);
  int count_role(const std::string& role);
  std::vector<TokenRow> tokens_of(std::int64_t expert_id);
  std::optional<TokenRow> token(std::int64_t id);
  std::optional<TokenRow> token_by_sha256(const std::string& sha256_hex);  // revoked ones too
  // Tokens not revoked of every admin.
  int count_live_admin_tokens();
  void revoke_token(std::int64_t id);  // no-op when already revoked

  // campaigns
  std::int64_t insert_campaign(const CampaignRow& c);
  std::optional<CampaignRow> campaign(std::int64_t id);
  std::vector<CampaignRow> campaigns();
  void update_campaign_state(std::int64_t id, const std::string& state_json,
                             const std::optional<std::string>& recommended_json);
  void update_campaign_remote(std::int64_t id, bool open, int budget);
  void update_campaign_status(std::int64_t id, const std::string& status);

  // experiments
  std::int64_t insert_experiment(const ExperimentRow& e,
                                 const std::optional<std::string>& trajectory);
  std::optional<ExperimentRow> experiment(std::int64_t id);
  std::optional<std::string> trajectory_json(std::int64_t experiment_id);
  std::vector<ExperimentRow> experiments(std::int64_t campaign_id);
  // pending -> running for `expert`; false when the experiment is not pending.
  bool claim_experiment(std::int64_t id, std::int64_t expert);
  // running and claimed by `claimant` -> pending again, the failure logged with its reason and
  // who said so (`by`: the claimant, or an admin releasing the claim); false otherwise.
  bool fail_experiment(std::int64_t id, std::int64_t claimant, std::int64_t by,
                       const std::string& reason);
  // pending, or running and claimed by `expert` -> reported (immutable after); false otherwise.
  bool report_experiment(std::int64_t id, std::int64_t expert, const ExperimentRow& e,
                         const std::optional<std::string>& trajectory);

  // duels and assignments
  std::int64_t insert_duel(const DuelRow& d);
  std::optional<DuelRow> duel(std::int64_t id);
  std::vector<DuelRow> duels(std::int64_t campaign_id);
  int count_duels(std::int64_t campaign_id, const std::string& source);
  int count_pool_duels(std::int64_t campaign_id, std::int64_t expert_id);
  int max_seq(std::int64_t campaign_id);
  void set_assigned_expert(std::int64_t duel_id, std::int64_t expert_id);
  bool insert_assignment(std::int64_t duel_id, std::int64_t expert_id);  // false if present
  bool is_assigned(std::int64_t duel_id, std::int64_t expert_id);
  // A skipped live duel leaves the campaign; a skipped assignment leaves the expert's queue.
  void skip_duel(std::int64_t duel_id);
  void skip_assignment(std::int64_t duel_id, std::int64_t expert_id);
  // The live duels the expert was given and has not voted on go back to the campaign, for the next
  // expert who asks; returns their campaigns.
  std::vector<std::int64_t> release_open_method_duels(std::int64_t expert_id);
  // The expert's earliest assigned duel of the campaign without an active vote of theirs.
  std::optional<std::int64_t> open_assignment(std::int64_t campaign_id, std::int64_t expert_id);
  // Pool duels of the expert not voted (nor skipped) yet.
  int count_open_pool_duels(std::int64_t campaign_id, std::int64_t expert_id);
  // The earliest method duel nobody was given yet.
  std::optional<std::int64_t> unassigned_method_duel(std::int64_t campaign_id);
  // The earliest method duel the expert was not given yet (replay for remote experts).
  std::optional<std::int64_t> method_duel_not_given_to(std::int64_t campaign_id,
                                                       std::int64_t expert_id);
  // Method duels without an active vote of their primary (assigned) expert.
  int count_open_method_duels(std::int64_t campaign_id);
  int count_unassigned_method_duels(std::int64_t campaign_id);
  CampaignCounts counts(std::int64_t campaign_id);

  // votes (append-only)
  std::int64_t insert_vote(const VoteRow& v);
  std::optional<VoteRow> vote(std::int64_t id);
  std::optional<VoteRow> vote_by_client_id(std::int64_t expert_id,
                                           const std::string& client_vote_id);
  std::optional<VoteRow> active_vote(std::int64_t duel_id, std::int64_t expert_id);
  std::vector<VoteRow> votes_of_duel(std::int64_t duel_id);
  std::vector<VoteRow> votes_of_campaign(std::int64_t campaign_id);  // the whole log, by id
  int count_active_votes(std::int64_t campaign_id);
  // Active votes of each method duel's primary expert, in vote order: the campaign model's data.
  std::vector<ComparisonRow> primary_comparisons(std::int64_t campaign_id);
  // Active votes of one expert on any duel of the campaign, in vote order.
  std::vector<ComparisonRow> expert_comparisons(std::int64_t campaign_id, std::int64_t expert_id);

  // per-expert pool models
  std::optional<std::string> expert_model(std::int64_t campaign_id, std::int64_t expert_id);
  void put_expert_model(std::int64_t campaign_id, std::int64_t expert_id, const std::string& state);

 private:
  Db& db_;
};

}  // namespace prefpush::store
