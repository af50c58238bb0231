#include "store/repo.hpp"

#include <algorithm>

#include "store/time.hpp"

namespace prefpush::store {
namespace {

// "Vote v is active": its latest undo/restore row is not an undo. Constant SQL text.
#define PP_ACTIVE(v)                                                  \
  "(COALESCE((SELECT u.kind FROM votes u WHERE u.target_vote_id = " v \
  ".id ORDER BY u.id DESC "                                           \
  "LIMIT 1), 'vote') != 'undo')"

constexpr const char* kExpertCols = "id, name, role, kind, created_at";
ExpertRow read_expert(const Stmt& s) {
  return ExpertRow{s.i64(0), s.text(1), s.text(2), s.text(3), s.text(4)};
}

#define PP_CAMPAIGN_COLS                                                            \
  "id, name, space_json, method, options_json, seed, init_duels, budget, backend, " \
  "weights_json, remote_open, remote_budget, created_by, created_at, state_json, "  \
  "recommended_json, status"
CampaignRow read_campaign(const Stmt& s) {
  CampaignRow c;
  c.id = s.i64(0);
  c.name = s.text(1);
  c.space_json = s.text(2);
  c.method = s.text(3);
  c.options_json = s.text(4);
  c.seed = s.i64(5);
  c.init_duels = static_cast<int>(s.i64(6));
  c.budget = static_cast<int>(s.i64(7));
  c.backend = s.text(8);
  c.weights_json = s.text(9);
  c.remote_open = s.i64(10) != 0;
  c.remote_budget = static_cast<int>(s.i64(11));
  c.created_by = s.i64(12);
  c.created_at = s.text(13);
  c.state_json = s.opt_text(14);
  c.recommended_json = s.opt_text(15);
  c.status = s.text(16);
  return c;
}

#define PP_EXPERIMENT_COLS                                                                       \
  "id, campaign_id, params_json, backend, seed, status, steps, j1, j2, j3, cost, metrics_json, " \
  "error, created_at, finished_at, trajectory_json IS NOT NULL, claimed_by, "                    \
  "(SELECT COUNT(*) FROM experiment_failures f WHERE f.experiment_id = experiments.id), "        \
  "(SELECT reason FROM experiment_failures f WHERE f.experiment_id = experiments.id "            \
  "ORDER BY f.id DESC LIMIT 1)"
ExperimentRow read_experiment(const Stmt& s) {
  ExperimentRow e;
  e.id = s.i64(0);
  e.campaign_id = s.i64(1);
  e.params_json = s.text(2);
  e.backend = s.text(3);
  e.seed = s.i64(4);
  e.status = s.text(5);
  e.steps = s.opt_i64(6);
  e.j1 = s.opt_f64(7);
  e.j2 = s.opt_f64(8);
  e.j3 = s.opt_f64(9);
  e.cost = s.opt_f64(10);
  e.metrics_json = s.opt_text(11);
  e.error = s.opt_text(12);
  e.created_at = s.text(13);
  e.finished_at = s.opt_text(14);
  e.has_trajectory = s.i64(15) != 0;
  e.claimed_by = s.opt_i64(16);
  e.failed_attempts = s.i64(17);
  e.last_failure = s.opt_text(18);
  return e;
}

#define PP_DUEL_COLS                                                                 \
  "id, campaign_id, seq, source, pool_expert_id, a_experiment_id, b_experiment_id, " \
  "a_reused, b_reused, assigned_expert_id, recommended_json, created_at, skipped_at IS NOT NULL"
DuelRow read_duel(const Stmt& s) {
  DuelRow d;
  d.id = s.i64(0);
  d.campaign_id = s.i64(1);
  d.seq = static_cast<int>(s.i64(2));
  d.source = s.text(3);
  d.pool_expert_id = s.opt_i64(4);
  d.a_experiment_id = s.i64(5);
  d.b_experiment_id = s.i64(6);
  d.a_reused = s.i64(7) != 0;
  d.b_reused = s.i64(8) != 0;
  d.assigned_expert_id = s.opt_i64(9);
  d.recommended_json = s.opt_text(10);
  d.created_at = s.text(11);
  d.skipped = s.i64(12) != 0;
  return d;
}

#define PP_VOTE_COLS                                                                      \
  "v.id, v.duel_id, v.expert_id, v.kind, v.outcome, v.target_vote_id, v.client_vote_id, " \
  "v.created_at, " PP_ACTIVE("v") ", (SELECT name FROM experts x WHERE x.id = v.expert_id)"
VoteRow read_vote(const Stmt& s) {
  VoteRow v;
  v.id = s.i64(0);
  v.duel_id = s.i64(1);
  v.expert_id = s.i64(2);
  v.kind = s.text(3);
  v.outcome = s.opt_text(4);
  v.target_vote_id = s.opt_i64(5);
  v.client_vote_id = s.opt_text(6);
  v.created_at = s.text(7);
  v.active = v.kind == "vote" && s.i64(8) != 0;
  v.expert_name = s.opt_text(9).value_or("");
  return v;
}

TokenRow read_token(const Stmt& s) {
  return TokenRow{s.i64(0), s.i64(1), s.text(2), s.text(3), s.opt_text(4)};
}

std::optional<std::int64_t> opt_id(Stmt& s) {
  if (s.step()) return s.i64(0);
  return std::nullopt;
}
int count(Stmt& s) {
  s.step();
  return static_cast<int>(s.i64(0));
}

}  // namespace

// ---------------------------------------------------------------- experts and tokens
std::int64_t Repo::insert_expert(const std::string& name, const std::string& role,
                                 const std::string& kind) {
  db_.prepare("INSERT INTO experts(name, role, kind, created_at) VALUES (?, ?, ?, ?)")
      .bind_all(name, role, kind, now_iso())
      .run();
  return db_.last_insert_rowid();
}

std::optional<ExpertRow> Repo::expert(std::int64_t id) {
  Stmt s = db_.prepare(std::string("SELECT ") + kExpertCols + " FROM experts WHERE id = ?");
  s.bind(1, id);
  return first(s, read_expert);
}

std::optional<ExpertRow> Repo::expert_by_name(const std::string& name) {
  Stmt s = db_.prepare(std::string("SELECT ") + kExpertCols + " FROM experts WHERE name = ?");
  s.bind(1, name);
  return first(s, read_expert);
}

std::vector<ExpertRow> Repo::experts() {
  Stmt s = db_.prepare(std::string("SELECT ") + kExpertCols + " FROM experts ORDER BY id");
  return collect(s, read_expert);
}

std::optional<ExpertRow> Repo::expert_by_token_sha256(const std::string& sha256_hex) {
  Stmt s = db_.prepare(
      "SELECT e.id, e.name, e.role, e.kind, e.created_at FROM tokens t JOIN experts e ON e.id = "
      "t.expert_id WHERE t.sha256 = ? AND t.revoked_at IS NULL");
  s.bind(1, sha256_hex);
  return first(s, read_expert);
}

std::int64_t Repo::insert_token(std::int64_t expert_id, const std::string& sha256_hex) {
  db_.prepare("INSERT INTO tokens(expert_id, sha256, created_at) VALUES (?, ?, ?)")
      .bind_all(expert_id, sha256_hex, now_iso())
      .run();
  return db_.last_insert_rowid();
}

int Repo::count_role(const std::string& role) {
  Stmt s = db_.prepare("SELECT COUNT(*) FROM experts WHERE role = ?");
  s.bind(1, role);
  return count(s);
}

std::vector<TokenRow> Repo::tokens_of(std::int64_t expert_id) {
  Stmt s = db_.prepare(
      "SELECT id, expert_id, sha256, created_at, revoked_at FROM tokens WHERE expert_id = ? "
      "ORDER BY id");
  s.bind(1, expert_id);
  return collect(s, read_token);
}

std::optional<TokenRow> Repo::token(std::int64_t id) {
  Stmt s =
      db_.prepare("SELECT id, expert_id, sha256, created_at, revoked_at FROM tokens WHERE id = ?");
  s.bind(1, id);
  return first(s, read_token);
}

std::optional<TokenRow> Repo::token_by_sha256(const std::string& sha256_hex) {
  Stmt s = db_.prepare(
      "SELECT id, expert_id, sha256, created_at, revoked_at FROM tokens WHERE sha256 = ?");
  s.bind(1, sha256_hex);
  return first(s, read_token);
}

int Repo::count_live_admin_tokens() {
  Stmt s = db_.prepare(
      "SELECT COUNT(*) FROM tokens t JOIN experts e ON e.id = t.expert_id WHERE e.role = 'admin' "
      "AND t.revoked_at IS NULL");
  return count(s);
}

void Repo::revoke_token(std::int64_t id) {
  db_.prepare("UPDATE tokens SET revoked_at = ? WHERE id = ? AND revoked_at IS NULL")
      .bind_all(now_iso(), id)
      .run();
}

// ---------------------------------------------------------------- campaigns
std::int64_t Repo::insert_campaign(const CampaignRow& c) {
  db_.prepare(
         "INSERT INTO campaigns(name, space_json, method, options_json, seed, init_duels, budget, "
         "backend, weights_json, remote_open, remote_budget, created_by, created_at) VALUES (?, ?, "
         "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind_all(c.name, c.space_json, c.method, c.options_json, c.seed, c.init_duels, c.budget,
                c.backend, c.weights_json, c.remote_open ? 1 : 0, c.remote_budget, c.created_by,
                now_iso())
      .run();
  return db_.last_insert_rowid();
}

std::optional<CampaignRow> Repo::campaign(std::int64_t id) {
  Stmt s = db_.prepare("SELECT " PP_CAMPAIGN_COLS " FROM campaigns WHERE id = ?");
  s.bind(1, id);
  return first(s, read_campaign);
}

std::vector<CampaignRow> Repo::campaigns() {
  Stmt s = db_.prepare("SELECT " PP_CAMPAIGN_COLS " FROM campaigns ORDER BY id");
  return collect(s, read_campaign);
}

void Repo::update_campaign_state(std::int64_t id, const std::string& state_json,
                                 const std::optional<std::string>& recommended_json) {
  db_.prepare("UPDATE campaigns SET state_json = ?, recommended_json = ? WHERE id = ?")
      .bind_all(state_json, recommended_json, id)
      .run();
}

void Repo::update_campaign_status(std::int64_t id, const std::string& status) {
  db_.prepare("UPDATE campaigns SET status = ? WHERE id = ?").bind_all(status, id).run();
}

void Repo::update_campaign_remote(std::int64_t id, bool open, int budget) {
  db_.prepare("UPDATE campaigns SET remote_open = ?, remote_budget = ? WHERE id = ?")
      .bind_all(open ? 1 : 0, budget, id)
      .run();
}

// ---------------------------------------------------------------- experiments
std::int64_t Repo::insert_experiment(const ExperimentRow& e,
                                     const std::optional<std::string>& trajectory) {
  db_.prepare(
         "INSERT INTO experiments(campaign_id, params_json, backend, seed, status, steps, j1, j2, "
         "j3, cost, metrics_json, trajectory_json, error, created_at, finished_at) VALUES (?, ?, "
         "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind_all(e.campaign_id, e.params_json, e.backend, e.seed, e.status, e.steps, e.j1, e.j2,
                e.j3, e.cost, e.metrics_json, trajectory, e.error,
                e.created_at.empty() ? now_iso() : e.created_at, e.finished_at)
      .run();
  return db_.last_insert_rowid();
}

std::optional<ExperimentRow> Repo::experiment(std::int64_t id) {
  Stmt s = db_.prepare("SELECT " PP_EXPERIMENT_COLS " FROM experiments WHERE id = ?");
  s.bind(1, id);
  return first(s, read_experiment);
}

std::optional<std::string> Repo::trajectory_json(std::int64_t experiment_id) {
  Stmt s = db_.prepare("SELECT trajectory_json FROM experiments WHERE id = ?");
  s.bind(1, experiment_id);
  if (s.step()) return s.opt_text(0);
  return std::nullopt;
}

std::vector<ExperimentRow> Repo::experiments(std::int64_t campaign_id) {
  Stmt s = db_.prepare("SELECT " PP_EXPERIMENT_COLS
                       " FROM experiments WHERE campaign_id = ? ORDER BY id");
  s.bind(1, campaign_id);
  return collect(s, read_experiment);
}

bool Repo::claim_experiment(std::int64_t id, std::int64_t expert) {
  db_.prepare(
         "UPDATE experiments SET status = 'running', claimed_by = ?, claimed_at = ? "
         "WHERE id = ? AND status = 'pending'")
      .bind_all(expert, now_iso(), id)
      .run();
  return db_.changes() == 1;
}

bool Repo::report_experiment(std::int64_t id, std::int64_t expert, const ExperimentRow& e,
                             const std::optional<std::string>& trajectory) {
  db_.prepare(
         "UPDATE experiments SET status = 'reported', j1 = ?, j2 = ?, j3 = ?, cost = ?, "
         "metrics_json = ?, trajectory_json = ?, finished_at = ?, reported_by = ?, "
         "claimed_by = COALESCE(claimed_by, ?), claimed_at = COALESCE(claimed_at, ?) "
         "WHERE id = ? AND (status = 'pending' OR (status = 'running' AND claimed_by = ?))")
      .bind_all(e.j1, e.j2, e.j3, e.cost, e.metrics_json, trajectory, now_iso(), expert, expert,
                now_iso(), id, expert)
      .run();
  return db_.changes() == 1;
}

bool Repo::fail_experiment(std::int64_t id, std::int64_t claimant, std::int64_t by,
                           const std::string& reason) {
  db_.prepare(
         "UPDATE experiments SET status = 'pending', claimed_by = NULL, claimed_at = NULL "
         "WHERE id = ? AND status = 'running' AND claimed_by = ?")
      .bind_all(id, claimant)
      .run();
  if (db_.changes() != 1) return false;
  db_.prepare(
         "INSERT INTO experiment_failures(experiment_id, expert_id, reason, failed_at) "
         "VALUES (?, ?, ?, ?)")
      .bind_all(id, by, reason, now_iso())
      .run();
  return true;
}

// ---------------------------------------------------------------- duels and assignments
std::int64_t Repo::insert_duel(const DuelRow& d) {
  db_.prepare(
         "INSERT INTO duels(campaign_id, seq, source, pool_expert_id, a_experiment_id, "
         "b_experiment_id, a_reused, b_reused, assigned_expert_id, recommended_json, created_at) "
         "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind_all(d.campaign_id, d.seq, d.source, d.pool_expert_id, d.a_experiment_id,
                d.b_experiment_id, d.a_reused ? 1 : 0, d.b_reused ? 1 : 0, d.assigned_expert_id,
                d.recommended_json, now_iso())
      .run();
  return db_.last_insert_rowid();
}

std::optional<DuelRow> Repo::duel(std::int64_t id) {
  Stmt s = db_.prepare("SELECT " PP_DUEL_COLS " FROM duels WHERE id = ?");
  s.bind(1, id);
  return first(s, read_duel);
}

std::vector<DuelRow> Repo::duels(std::int64_t campaign_id) {
  Stmt s = db_.prepare("SELECT " PP_DUEL_COLS " FROM duels WHERE campaign_id = ? ORDER BY seq");
  s.bind(1, campaign_id);
  return collect(s, read_duel);
}

int Repo::count_duels(std::int64_t campaign_id, const std::string& source) {
  Stmt s = db_.prepare(
      "SELECT COUNT(*) FROM duels WHERE campaign_id = ? AND source = ? AND skipped_at IS NULL");
  s.bind_all(campaign_id, source);
  return count(s);
}

int Repo::count_pool_duels(std::int64_t campaign_id, std::int64_t expert_id) {
  Stmt s = db_.prepare(
      "SELECT COUNT(*) FROM duels WHERE campaign_id = ? AND source = 'pool' AND pool_expert_id = "
      "?");
  s.bind_all(campaign_id, expert_id);
  return count(s);
}

int Repo::max_seq(std::int64_t campaign_id) {
  Stmt s = db_.prepare("SELECT COALESCE(MAX(seq), 0) FROM duels WHERE campaign_id = ?");
  s.bind(1, campaign_id);
  return count(s);
}

void Repo::set_assigned_expert(std::int64_t duel_id, std::int64_t expert_id) {
  db_.prepare("UPDATE duels SET assigned_expert_id = ? WHERE id = ? AND assigned_expert_id IS NULL")
      .bind_all(expert_id, duel_id)
      .run();
}

bool Repo::insert_assignment(std::int64_t duel_id, std::int64_t expert_id) {
  db_.prepare("INSERT OR IGNORE INTO assignments(duel_id, expert_id, assigned_at) VALUES (?, ?, ?)")
      .bind_all(duel_id, expert_id, now_iso())
      .run();
  return db_.changes() > 0;
}

void Repo::skip_duel(std::int64_t duel_id) {
  db_.prepare("UPDATE duels SET skipped_at = ? WHERE id = ? AND skipped_at IS NULL")
      .bind_all(now_iso(), duel_id)
      .run();
}

void Repo::skip_assignment(std::int64_t duel_id, std::int64_t expert_id) {
  db_.prepare(
         "UPDATE assignments SET skipped_at = ? WHERE duel_id = ? AND expert_id = ? AND "
         "skipped_at IS NULL")
      .bind_all(now_iso(), duel_id, expert_id)
      .run();
}

std::vector<std::int64_t> Repo::release_open_method_duels(std::int64_t expert_id) {
  Stmt s = db_.prepare(
      "SELECT d.id, d.campaign_id FROM duels d WHERE d.source = 'method' AND d.skipped_at IS NULL "
      "AND d.assigned_expert_id = ? AND NOT EXISTS (SELECT 1 FROM votes v WHERE v.duel_id = d.id "
      "AND v.expert_id = d.assigned_expert_id AND v.kind = 'vote' AND " PP_ACTIVE("v") ")");
  s.bind(1, expert_id);
  std::vector<std::pair<std::int64_t, std::int64_t>> open;
  while (s.step()) open.emplace_back(s.i64(0), s.i64(1));
  std::vector<std::int64_t> campaigns;
  for (const auto& [duel, campaign] : open) {
    db_.prepare("UPDATE duels SET assigned_expert_id = NULL WHERE id = ?").bind_all(duel).run();
    skip_assignment(duel, expert_id);
    if (std::find(campaigns.begin(), campaigns.end(), campaign) == campaigns.end())
      campaigns.push_back(campaign);
  }
  return campaigns;
}

bool Repo::is_assigned(std::int64_t duel_id, std::int64_t expert_id) {
  Stmt s = db_.prepare("SELECT 1 FROM assignments WHERE duel_id = ? AND expert_id = ?");
  s.bind_all(duel_id, expert_id);
  return s.step();
}

std::optional<std::int64_t> Repo::open_assignment(std::int64_t campaign_id,
                                                  std::int64_t expert_id) {
  Stmt s = db_.prepare(
      "SELECT d.id FROM assignments a JOIN duels d ON d.id = a.duel_id WHERE d.campaign_id = ? AND "
      "a.expert_id = ? AND a.skipped_at IS NULL AND d.skipped_at IS NULL AND NOT EXISTS (SELECT 1 "
      "FROM votes v WHERE v.duel_id = d.id AND "
      "v.expert_id = a.expert_id AND v.kind = 'vote' AND " PP_ACTIVE(
          "v") ") ORDER BY d.seq LIMIT 1");
  s.bind_all(campaign_id, expert_id);
  return opt_id(s);
}

int Repo::count_open_pool_duels(std::int64_t campaign_id, std::int64_t expert_id) {
  Stmt s = db_.prepare(
      "SELECT COUNT(*) FROM assignments a JOIN duels d ON d.id = a.duel_id WHERE d.campaign_id = "
      "? AND a.expert_id = ? AND d.source = 'pool' AND a.skipped_at IS NULL AND NOT EXISTS "
      "(SELECT 1 FROM votes v WHERE v.duel_id = d.id AND v.expert_id = a.expert_id AND v.kind = "
      "'vote' AND " PP_ACTIVE("v") ")");
  s.bind_all(campaign_id, expert_id);
  return count(s);
}

std::optional<std::int64_t> Repo::unassigned_method_duel(std::int64_t campaign_id) {
  Stmt s = db_.prepare(
      "SELECT id FROM duels WHERE campaign_id = ? AND source = 'method' AND assigned_expert_id IS "
      "NULL AND skipped_at IS NULL ORDER BY seq LIMIT 1");
  s.bind(1, campaign_id);
  return opt_id(s);
}

std::optional<std::int64_t> Repo::method_duel_not_given_to(std::int64_t campaign_id,
                                                           std::int64_t expert_id) {
  Stmt s = db_.prepare(
      "SELECT d.id FROM duels d WHERE d.campaign_id = ? AND d.source = 'method' AND d.skipped_at "
      "IS NULL AND NOT EXISTS "
      "(SELECT 1 FROM assignments a WHERE a.duel_id = d.id AND a.expert_id = ?) ORDER BY d.seq "
      "LIMIT 1");
  s.bind_all(campaign_id, expert_id);
  return opt_id(s);
}

int Repo::count_open_method_duels(std::int64_t campaign_id) {
  Stmt s = db_.prepare(
      "SELECT COUNT(*) FROM duels d WHERE d.campaign_id = ? AND d.source = 'method' AND "
      "d.skipped_at IS NULL AND NOT EXISTS "
      "(SELECT 1 FROM votes v WHERE v.duel_id = d.id AND v.expert_id = d.assigned_expert_id AND "
      "v.kind = 'vote' AND " PP_ACTIVE("v") ")");
  s.bind(1, campaign_id);
  return count(s);
}

int Repo::count_unassigned_method_duels(std::int64_t campaign_id) {
  Stmt s = db_.prepare(
      "SELECT COUNT(*) FROM duels WHERE campaign_id = ? AND source = 'method' AND "
      "assigned_expert_id IS NULL AND skipped_at IS NULL");
  s.bind(1, campaign_id);
  return count(s);
}

CampaignCounts Repo::counts(std::int64_t campaign_id) {
  CampaignCounts c;
  c.method_duels = count_duels(campaign_id, "method");
  c.open_method_duels = count_open_method_duels(campaign_id);
  c.pool_duels = count_duels(campaign_id, "pool");
  c.active_votes = count_active_votes(campaign_id);
  Stmt e = db_.prepare("SELECT COUNT(*) FROM experiments WHERE campaign_id = ?");
  e.bind(1, campaign_id);
  c.experiments = count(e);
  Stmt r = db_.prepare(
      "SELECT COALESCE(SUM(a_reused + b_reused), 0) FROM duels WHERE campaign_id = ? AND "
      "skipped_at IS NULL");
  r.bind(1, campaign_id);
  c.reused = count(r);
  return c;
}

// ---------------------------------------------------------------- votes
std::int64_t Repo::insert_vote(const VoteRow& v) {
  db_.prepare(
         "INSERT INTO votes(duel_id, expert_id, kind, outcome, target_vote_id, client_vote_id, "
         "created_at) VALUES (?, ?, ?, ?, ?, ?, ?)")
      .bind_all(v.duel_id, v.expert_id, v.kind, v.outcome, v.target_vote_id, v.client_vote_id,
                v.created_at.empty() ? now_iso() : v.created_at)
      .run();
  return db_.last_insert_rowid();
}

std::optional<VoteRow> Repo::vote(std::int64_t id) {
  Stmt s = db_.prepare("SELECT " PP_VOTE_COLS " FROM votes v WHERE v.id = ?");
  s.bind(1, id);
  return first(s, read_vote);
}

std::optional<VoteRow> Repo::vote_by_client_id(std::int64_t expert_id,
                                               const std::string& client_vote_id) {
  Stmt s = db_.prepare("SELECT " PP_VOTE_COLS
                       " FROM votes v WHERE v.expert_id = ? AND v.client_vote_id = ? AND v.kind = "
                       "'vote'");
  s.bind_all(expert_id, client_vote_id);
  return first(s, read_vote);
}

std::optional<VoteRow> Repo::active_vote(std::int64_t duel_id, std::int64_t expert_id) {
  Stmt s = db_.prepare("SELECT " PP_VOTE_COLS
                       " FROM votes v WHERE v.duel_id = ? AND v.expert_id = ? AND v.kind = 'vote' "
                       "AND " PP_ACTIVE("v") " ORDER BY v.id DESC LIMIT 1");
  s.bind_all(duel_id, expert_id);
  return first(s, read_vote);
}

std::vector<VoteRow> Repo::votes_of_duel(std::int64_t duel_id) {
  Stmt s = db_.prepare("SELECT " PP_VOTE_COLS " FROM votes v WHERE v.duel_id = ? ORDER BY v.id");
  s.bind(1, duel_id);
  return collect(s, read_vote);
}

std::vector<VoteRow> Repo::votes_of_campaign(std::int64_t campaign_id) {
  Stmt s = db_.prepare("SELECT " PP_VOTE_COLS
                       " FROM votes v JOIN duels d ON d.id = v.duel_id WHERE d.campaign_id = ? "
                       "ORDER BY v.id");
  s.bind(1, campaign_id);
  return collect(s, read_vote);
}

int Repo::count_active_votes(std::int64_t campaign_id) {
  Stmt s = db_.prepare(
      "SELECT COUNT(*) FROM votes v JOIN duels d ON d.id = v.duel_id WHERE d.campaign_id = ? AND "
      "v.kind = 'vote' AND " PP_ACTIVE("v"));
  s.bind(1, campaign_id);
  return count(s);
}

std::vector<ComparisonRow> Repo::primary_comparisons(std::int64_t campaign_id) {
  Stmt s = db_.prepare(
      "SELECT ea.params_json, eb.params_json, v.outcome FROM votes v JOIN duels d ON d.id = "
      "v.duel_id JOIN experiments ea ON ea.id = d.a_experiment_id JOIN experiments eb ON eb.id = "
      "d.b_experiment_id WHERE d.campaign_id = ? AND d.source = 'method' AND v.kind = 'vote' AND "
      "v.expert_id = d.assigned_expert_id AND " PP_ACTIVE("v") " ORDER BY v.id");
  s.bind(1, campaign_id);
  std::vector<ComparisonRow> out;
  while (s.step()) out.push_back(ComparisonRow{s.text(0), s.text(1), s.text(2)});
  return out;
}

std::vector<ComparisonRow> Repo::expert_comparisons(std::int64_t campaign_id,
                                                    std::int64_t expert_id) {
  Stmt s = db_.prepare(
      "SELECT ea.params_json, eb.params_json, v.outcome FROM votes v JOIN duels d ON d.id = "
      "v.duel_id JOIN experiments ea ON ea.id = d.a_experiment_id JOIN experiments eb ON eb.id = "
      "d.b_experiment_id WHERE d.campaign_id = ? AND v.expert_id = ? AND v.kind = 'vote' "
      "AND " PP_ACTIVE("v") " ORDER BY v.id");
  s.bind_all(campaign_id, expert_id);
  std::vector<ComparisonRow> out;
  while (s.step()) out.push_back(ComparisonRow{s.text(0), s.text(1), s.text(2)});
  return out;
}

// ---------------------------------------------------------------- per-expert pool models
std::optional<std::string> Repo::expert_model(std::int64_t campaign_id, std::int64_t expert_id) {
  Stmt s =
      db_.prepare("SELECT state_json FROM expert_models WHERE campaign_id = ? AND expert_id = ?");
  s.bind_all(campaign_id, expert_id);
  if (s.step()) return s.text(0);
  return std::nullopt;
}

void Repo::put_expert_model(std::int64_t campaign_id, std::int64_t expert_id,
                            const std::string& state) {
  db_.prepare(
         "INSERT INTO expert_models(campaign_id, expert_id, state_json) VALUES (?, ?, ?) ON "
         "CONFLICT(campaign_id, expert_id) DO UPDATE SET state_json = excluded.state_json")
      .bind_all(campaign_id, expert_id, state)
      .run();
}

}  // namespace prefpush::store
