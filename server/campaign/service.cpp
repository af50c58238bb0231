#include "campaign/service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "campaign/input.hpp"
#include "campaign/points.hpp"
#include "campaign/sim_space.hpp"
#include "json/trajectory_json.hpp"
#include "optimizer.hpp"
#include "pusher/params.hpp"
#include "random/rng.hpp"
#include "serialise/optimizer_json.hpp"
#include "store/time.hpp"

namespace prefpush::campaign {
namespace {

using http::ApiError;
using http::bad_request;
using http::conflict;
using http::forbidden;
using http::not_found;

constexpr int kMaxDims = 32;
constexpr int kMaxBudget = 100000;

Eigen::VectorXd parse_point(const std::string& params_json) {
  const json j = json::parse(params_json);
  Eigen::VectorXd x(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) x[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return x;
}

std::string point_json(const Eigen::VectorXd& x) {
  json a = json::array();
  for (Eigen::Index i = 0; i < x.size(); ++i) a.push_back(x[i]);
  return a.dump();
}

json named(const engine::Space& space, const Eigen::VectorXd& x) {
  json o = json::object();
  for (int i = 0; i < space.dim() && i < x.size(); ++i) o[space.params[i].name] = x[i];
  return o;
}

engine::Outcome to_outcome(const std::string& s) {
  if (s == "a") return engine::Outcome::a_better;
  if (s == "b") return engine::Outcome::b_better;
  return engine::Outcome::tie;
}

hw::CostWeights weights_from(const std::string& text) {
  const json j = json::parse(text);
  hw::CostWeights w;
  if (j.is_object()) {
    w.a1 = j.value("a1", w.a1);
    w.a2 = j.value("a2", w.a2);
    w.a3 = j.value("a3", w.a3);
  }
  return w;
}

engine::Space space_of(const store::CampaignRow& c) {
  return engine::space_from_json(json::parse(c.space_json));
}

std::vector<engine::Comparison> to_comparisons(const std::vector<store::ComparisonRow>& rows) {
  std::vector<engine::Comparison> out;
  out.reserve(rows.size());
  for (const auto& r : rows)
    out.push_back(engine::Comparison{parse_point(r.a_params_json), parse_point(r.b_params_json),
                                     to_outcome(r.outcome)});
  return out;
}

std::vector<engine::CostObservation> to_costs(const std::vector<store::ExperimentRow>& exps) {
  std::vector<engine::CostObservation> out;
  for (const auto& e : exps)
    if (e.cost) out.push_back(engine::CostObservation{parse_point(e.params_json), *e.cost});
  return out;
}

// The per-expert seed of a remote expert's pool model.
std::uint64_t pool_seed(std::int64_t campaign_seed, std::int64_t expert_id) {
  return derive_seed(static_cast<std::uint64_t>(campaign_seed),
                     0x9e3779b9ULL + static_cast<std::uint64_t>(expert_id));
}

bool is_remote(const ExpertRow& e) {
  return e.role == "remote";
}

void require_role(const ExpertRow& e, std::initializer_list<const char*> roles) {
  for (const char* r : roles)
    if (e.role == r) return;
  throw forbidden("role '" + e.role + "' may not do this");
}

}  // namespace

struct Service::Plan {
  enum class Kind { none, live, pool } kind = Kind::none;
  store::CampaignRow campaign;
  std::int64_t expert_id = 0;  // pool
};

Service::Service(store::Store& store, EventHub& events, ServiceConfig config)
    : store_(store),
      events_(events),
      config_(std::move(config)),
      votes_commit_(store.db(), store.mutex()),
      worker_(config_.worker_threads, [this](std::int64_t c) { step(c); }) {}

Service::~Service() {
  stop();
}

void Service::stop() {
  worker_.stop();
}

void Service::resume_all() {
  std::vector<std::int64_t> ids;
  {
    std::lock_guard lk(store_.mutex());
    for (const auto& c : store_.campaigns()) ids.push_back(c.id);
  }
  for (auto id : ids) worker_.trigger(id);
}

std::vector<std::string> Service::backend_names() const {
  std::vector<std::string> n = config_.backend_names;
  n.push_back("none");
  return n;
}

// ================================================================== experts and tokens
std::optional<ExpertRow> Service::authenticate(const std::string& token) {
  if (token.empty() || token.size() > 256) return std::nullopt;
  const std::string h = http::sha256_hex(token);
  if (auto e = tokens_.find(h)) return e;
  std::lock_guard lk(store_.mutex());
  auto e = store_.expert_by_token_sha256(h);
  if (e) tokens_.put(h, *e);
  return e;
}

std::optional<NewToken> Service::ensure_admin(const std::optional<std::string>& token_from_file) {
  std::lock_guard lk(store_.mutex());
  if (token_from_file) {
    const std::string h = http::sha256_hex(*token_from_file);
    if (auto e = store_.expert_by_token_sha256(h)) {
      if (e->role != "admin")
        throw std::invalid_argument("--admin-token-file: the token belongs to a non-admin expert");
      return std::nullopt;
    }
    store::Transaction tx(store_.db());
    std::int64_t admin_id = 0;
    for (const auto& e : store_.experts())
      if (e.role == "admin") {
        admin_id = e.id;
        break;
      }
    if (admin_id == 0) admin_id = store_.insert_expert("admin", "admin", "human");
    store_.insert_token(admin_id, h);
    tx.commit();
    return std::nullopt;
  }
  if (store_.count_role("admin") > 0) return std::nullopt;
  store::Transaction tx(store_.db());
  const std::int64_t id = store_.insert_expert("admin", "admin", "human");
  const std::string token = http::new_token();
  store_.insert_token(id, http::sha256_hex(token));
  tx.commit();
  return NewToken{*store_.expert(id), token};
}

json Service::expert_view(const ExpertRow& e) {
  return json{{"id", e.id},
              {"name", e.name},
              {"role", e.role},
              {"kind", e.kind},
              {"created_at", e.created_at}};
}

NewToken Service::create_expert(const json& body) {
  require_object(body, "body");
  only_keys(body, {"name", "role", "kind"}, "body");
  const std::string name = req_string(body, "name", 100, "body");
  const std::string role = opt_string(body, "role", 16, "body").value_or("expert");
  const std::string kind = opt_string(body, "kind", 16, "body").value_or("human");
  if (!http::is_role(role))
    throw bad_request("body.role: must be admin, expert or remote, got '" + role + "'");
  if (kind != "human" && kind != "oracle")
    throw bad_request("body.kind: must be human or oracle, got '" + kind + "'");
  std::lock_guard lk(store_.mutex());
  if (store_.expert_by_name(name)) throw conflict("an expert named '" + name + "' exists");
  store::Transaction tx(store_.db());
  const std::int64_t id = store_.insert_expert(name, role, kind);
  const std::string token = http::new_token();
  store_.insert_token(id, http::sha256_hex(token));
  tx.commit();
  return NewToken{*store_.expert(id), token};
}

NewToken Service::create_token(std::int64_t expert_id) {
  std::lock_guard lk(store_.mutex());
  auto e = store_.expert(expert_id);
  if (!e) throw not_found("expert " + std::to_string(expert_id) + " does not exist");
  store::Transaction tx(store_.db());
  const std::string token = http::new_token();
  store_.insert_token(expert_id, http::sha256_hex(token));
  tx.commit();
  return NewToken{*e, token};
}

json Service::experts_view() {
  std::lock_guard lk(store_.mutex());
  json a = json::array();
  for (const auto& e : store_.experts()) a.push_back(expert_view(e));
  return json{{"experts", a}};
}

std::string Service::expert_name(std::int64_t id) {
  // Names never change: cache them (called for every vote in a view; store lock held).
  {
    std::lock_guard dk(demand_mutex_);
    if (auto it = expert_names_.find(id); it != expert_names_.end()) return it->second;
  }
  auto e = store_.expert(id);
  if (!e) return std::string();
  std::lock_guard dk(demand_mutex_);
  expert_names_[id] = e->name;
  return e->name;
}

// ================================================================== campaigns
store::CampaignRow Service::campaign_or_404(std::int64_t id) {
  auto c = store_.campaign(id);
  if (!c) throw not_found("campaign " + std::to_string(id) + " does not exist");
  return *c;
}

void Service::check_campaign_access(const ExpertRow& caller, std::int64_t campaign_id) {
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(campaign_id);
  if (is_remote(caller) && !c.remote_open)
    throw forbidden("campaign " + std::to_string(campaign_id) + " is not open to remote voting");
}

json Service::create_campaign(const ExpertRow& caller, const json& body) {
  require_role(caller, {"admin", "expert"});
  require_object(body, "body");
  only_keys(body,
            {"name", "space", "method", "options", "init_duels", "budget", "backend", "seed",
             "cost_weights"},
            "body");
  store::CampaignRow c;
  c.name = req_string(body, "name", 200, "body");
  c.backend = opt_string(body, "backend", 32, "body").value_or("sim");
  const auto names = backend_names();
  if (std::find(names.begin(), names.end(), c.backend) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw bad_request("body.backend: unknown backend '" + c.backend + "' (known: " + known + ")");
  }
  engine::Space space;
  if (auto it = body.find("space"); it != body.end() && !it->is_null()) {
    if (!it->is_array() || it->empty() || it->size() > kMaxDims)
      throw bad_request("body.space: must be an array of 1 to " + std::to_string(kMaxDims) +
                        " parameters");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& p = (*it)[i];
      const std::string where = "body.space[" + std::to_string(i) + "]";
      require_object(p, where);
      only_keys(p, {"name", "low", "high", "unit"}, where);
      space.params.push_back(engine::Parameter{
          req_string(p, "name", 64, where), req_number(p, "low", where),
          req_number(p, "high", where), opt_string(p, "unit", 32, where).value_or("")});
    }
  } else if (c.backend == "sim") {
    space = sim_tau_space();
  } else {
    throw bad_request("body.space: required for backend '" + c.backend + "'");
  }
  if (c.backend == "sim") {
    if (space.dim() != 4)
      throw bad_request(
          "body.space: the sim backend takes 4 parameters (tau_x, tau_y, tau_theta, tau_d), got " +
          std::to_string(space.dim()));
    // A push outside the simulator's box would be refused at run time: refuse the campaign now.
    const hw::PusherParams box;
    for (std::size_t i = 0; i < 4; ++i)
      if (space.params[i].low < box.tau_min[i] || space.params[i].high > box.tau_max[i])
        throw bad_request("body.space[" + std::to_string(i) + "] (" + space.params[i].name +
                          "): the sim backend accepts [" + std::to_string(box.tau_min[i]) + ", " +
                          std::to_string(box.tau_max[i]) + "]");
  }
  c.method = opt_string(body, "method", 64, "body").value_or("random");
  if (!engine::is_method(c.method)) {
    std::string known;
    for (const auto& n : engine::method_names()) known += (known.empty() ? "" : ", ") + n;
    throw bad_request("body.method: unknown method '" + c.method + "' (known: " + known + ")");
  }
  engine::MethodOptions options;
  if (auto it = body.find("options"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.options");
    options = engine::options_from_json(*it);  // std::invalid_argument -> 400
  }
  const auto init = opt_int(body, "init_duels", 0, kMaxBudget, "body");
  if (init && body.contains("options") && body.at("options").is_object() &&
      body.at("options").contains("initial_random_duels") && *init != options.initial_random_duels)
    throw bad_request("body.init_duels: differs from options.initial_random_duels");
  if (init) options.initial_random_duels = static_cast<int>(*init);
  c.init_duels = options.initial_random_duels;
  c.budget = static_cast<int>(opt_int(body, "budget", 1, kMaxBudget, "body").value_or(20));
  if (c.budget < c.init_duels)
    throw bad_request("body.budget: must be at least init_duels (" + std::to_string(c.init_duels) +
                      ")");
  if (auto s = opt_int(body, "seed", 0, (std::int64_t{1} << 53), "body")) {
    c.seed = *s;
  } else {
    std::random_device rd;
    c.seed = static_cast<std::int64_t>(rd() & 0x7fffffffU);
  }
  json weights = json::object();
  if (auto it = body.find("cost_weights"); it != body.end() && !it->is_null()) {
    if (c.backend == "none") throw bad_request("body.cost_weights: only for the sim backend");
    require_object(*it, "body.cost_weights");
    only_keys(*it, {"a1", "a2", "a3"}, "body.cost_weights");
    const hw::CostWeights d = hw::CostWeights::initial();
    weights = {{"a1", opt_number(*it, "a1", "body.cost_weights").value_or(d.a1)},
               {"a2", opt_number(*it, "a2", "body.cost_weights").value_or(d.a2)},
               {"a3", opt_number(*it, "a3", "body.cost_weights").value_or(d.a3)}};
    for (const char* k : {"a1", "a2", "a3"})
      if (weights[k].get<double>() < 0)
        throw bad_request(std::string("body.cost_weights.") + k + ": must be >= 0");
  } else if (c.backend != "none") {
    const hw::CostWeights d = hw::CostWeights::initial();
    weights = {{"a1", d.a1}, {"a2", d.a2}, {"a3", d.a3}};
  }
  c.weights_json = weights.dump();
  c.space_json = engine::space_to_json(space).dump();
  c.options_json = engine::options_to_json(options).dump();
  c.created_by = caller.id;
  c.remote_budget = c.budget;
  // Validates space/method/options together and gives the state the first step starts from.
  engine::Optimizer opt(space, c.method, options, static_cast<std::uint64_t>(c.seed));
  const std::string state = engine::to_json(opt.state()).dump();
  std::int64_t id = 0;
  {
    std::lock_guard lk(store_.mutex());
    store::Transaction tx(store_.db());
    id = store_.insert_campaign(c);
    store_.update_campaign_state(id, state, std::nullopt);
    tx.commit();
  }
  worker_.trigger(id);
  return campaign_view(caller, id);
}

json Service::campaign_view(const ExpertRow& caller, std::int64_t id) {
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(id);
  if (is_remote(caller) && !c.remote_open)
    throw forbidden("campaign " + std::to_string(id) + " is not open to remote voting");
  const engine::Space space = space_of(c);
  const int method_duels = store_.count_duels(id, "method");
  const int open = store_.count_open_method_duels(id);
  const auto exps = store_.experiments(id);
  int reused = 0;
  for (const auto& d : store_.duels(id)) reused += (d.a_reused ? 1 : 0) + (d.b_reused ? 1 : 0);
  const bool completed = method_duels >= c.budget && open == 0;
  json weights = json::parse(c.weights_json);
  json rec = nullptr;
  if (c.recommended_json) rec = named(space, parse_point(*c.recommended_json));
  bool preparing = false;
  std::optional<std::string> err;
  {
    std::lock_guard dk(demand_mutex_);
    preparing = busy_.count(id) > 0;
    if (auto it = worker_errors_.find(id); it != worker_errors_.end()) err = it->second;
  }
  return json{{"id", c.id},
              {"name", c.name},
              {"space", engine::space_to_json(space)},
              {"method", c.method},
              {"options", json::parse(c.options_json)},
              {"init_duels", c.init_duels},
              {"budget", c.budget},
              {"backend", c.backend},
              {"seed", c.seed},
              {"cost_weights", weights.empty() ? json(nullptr) : weights},
              {"created_by", c.created_by},
              {"created_at", c.created_at},
              {"status", completed ? "completed" : "active"},
              {"remote", {{"open", c.remote_open}, {"budget", c.remote_budget}}},
              {"progress",
               {{"duels", method_duels},
                {"primary_votes", method_duels - open},
                {"pool_duels", store_.count_duels(id, "pool")},
                {"votes", store_.count_active_votes(id)},
                {"experiments_executed", static_cast<int>(exps.size())},
                {"experiments_reused", reused},
                {"preparing", preparing}}},
              {"recommended", rec},
              {"worker_error", err ? json(*err) : json(nullptr)}};
}

json Service::campaigns_view(const ExpertRow& caller) {
  std::vector<std::int64_t> ids;
  {
    std::lock_guard lk(store_.mutex());
    for (const auto& c : store_.campaigns())
      if (!is_remote(caller) || c.remote_open) ids.push_back(c.id);
  }
  json a = json::array();
  for (auto id : ids) a.push_back(campaign_view(caller, id));
  return json{{"campaigns", a}};
}

json Service::set_remote(const ExpertRow& caller, std::int64_t id, const json& body) {
  require_role(caller, {"admin", "expert"});
  require_object(body, "body");
  only_keys(body, {"open", "budget"}, "body");
  const auto open = opt_bool(body, "open", "body");
  if (!open) throw bad_request("body.open: required boolean");
  const auto budget = opt_int(body, "budget", 0, kMaxBudget, "body");
  {
    std::lock_guard lk(store_.mutex());
    const auto c = campaign_or_404(id);
    store::Transaction tx(store_.db());
    store_.update_campaign_remote(id, *open, static_cast<int>(budget.value_or(c.remote_budget)));
    tx.commit();
  }
  return campaign_view(caller, id);
}

// ================================================================== duels
NextDuel Service::next_duel(const ExpertRow& caller, std::int64_t campaign_id) {
  bool trigger = false;
  NextDuel out;
  {
    std::lock_guard lk(store_.mutex());
    const auto c = campaign_or_404(campaign_id);
    const std::int64_t me = caller.id;
    if (is_remote(caller) && !c.remote_open)
      throw forbidden("campaign " + std::to_string(campaign_id) + " is not open to remote voting");
    if (auto d = store_.open_assignment(campaign_id, me)) return NextDuel{"ready", d};
    if (is_remote(caller)) {
      // Existing duels first, so that experts can be compared on the same pairs.
      if (auto d = store_.method_duel_not_given_to(campaign_id, me)) {
        store::Transaction tx(store_.db());
        store_.insert_assignment(*d, me);
        tx.commit();
        return NextDuel{"ready", d};
      }
      if (store_.count_pool_duels(campaign_id, me) >= c.remote_budget)
        return NextDuel{"completed", std::nullopt};
      if (store_.experiments(campaign_id).size() < 2) return NextDuel{"completed", std::nullopt};
      std::lock_guard dk(demand_mutex_);
      pool_waiting_[campaign_id].insert(me);
      out = NextDuel{"preparing", std::nullopt};
      trigger = true;
    } else {
      if (auto d = store_.unassigned_method_duel(campaign_id)) {
        store::Transaction tx(store_.db());
        store_.set_assigned_expert(*d, me);
        store_.insert_assignment(*d, me);
        tx.commit();
        bool others = false;
        {
          std::lock_guard dk(demand_mutex_);
          auto& w = live_waiting_[campaign_id];
          w.erase(me);
          others = !w.empty();
        }
        if (others) worker_.trigger(campaign_id);
        return NextDuel{"ready", d};
      }
      if (store_.count_duels(campaign_id, "method") >= c.budget) {
        if (store_.count_open_method_duels(campaign_id) == 0)
          return NextDuel{"completed", std::nullopt};
        return NextDuel{"waiting", std::nullopt};  // the rest of the budget is with other experts
      }
      std::lock_guard dk(demand_mutex_);
      live_waiting_[campaign_id].insert(me);
      out = NextDuel{"preparing", std::nullopt};
      trigger = true;
    }
  }
  if (trigger) worker_.trigger(campaign_id);
  return out;
}

NextDuel Service::next_duel_wait(const ExpertRow& caller, std::int64_t campaign_id, int wait_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
  while (true) {
    const std::uint64_t seen = events_.last_id();
    NextDuel n = next_duel(caller, campaign_id);
    if (n.status != "preparing" && n.status != "waiting") return n;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline || events_.is_shut_down()) return n;
    // Any event of the campaign (duel ready, vote, error) may change the answer: look again.
    events_.wait(campaign_id, seen,
                 std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now));
  }
}

json Service::experiment_json(const store::ExperimentRow& e, const engine::Space& space,
                              bool trajectory) {
  const Eigen::VectorXd x = parse_point(e.params_json);
  json x_arr = json::parse(e.params_json);
  json o{{"id", e.id},
         {"campaign_id", e.campaign_id},
         {"params", named(space, x)},
         {"x", x_arr},
         {"backend", e.backend},
         {"seed", e.seed},
         {"status", e.status},
         {"steps", e.steps ? json(*e.steps) : json(nullptr)},
         {"cost_terms", (e.j1 && e.j2 && e.j3) ? json{{"j1", *e.j1}, {"j2", *e.j2}, {"j3", *e.j3}}
                                               : json(nullptr)},
         {"cost", e.cost ? json(*e.cost) : json(nullptr)},
         {"metrics", e.metrics_json ? json::parse(*e.metrics_json) : json(nullptr)},
         {"error", e.error ? json(*e.error) : json(nullptr)},
         {"has_trajectory", e.has_trajectory},
         {"created_at", e.created_at},
         {"finished_at", e.finished_at ? json(*e.finished_at) : json(nullptr)}};
  if (trajectory) {
    auto t = e.has_trajectory ? store_.trajectory_json(e.id) : std::nullopt;
    o["trajectory"] = t ? json::parse(*t) : json(nullptr);
  }
  return o;
}

json Service::vote_json(const store::VoteRow& v) {
  json o{{"id", v.id},
         {"duel_id", v.duel_id},
         {"expert_id", v.expert_id},
         {"expert", expert_name(v.expert_id)},
         {"kind", v.kind},
         {"created_at", v.created_at}};
  if (v.kind == "vote") {
    o["outcome"] = *v.outcome;
    o["vote_id"] = v.client_vote_id ? json(*v.client_vote_id) : json(nullptr);
    o["active"] = v.active;
  } else {
    o["target_vote_id"] = *v.target_vote_id;
  }
  return o;
}

json Service::duel_json(const store::DuelRow& d, const engine::Space& space, bool trajectories,
                        std::optional<std::int64_t> viewer) {
  auto ea = store_.experiment(d.a_experiment_id);
  auto eb = store_.experiment(d.b_experiment_id);
  json a = experiment_json(*ea, space, trajectories);
  json b = experiment_json(*eb, space, trajectories);
  a["reused"] = d.a_reused;
  b["reused"] = d.b_reused;
  json votes = json::array();
  json mine = nullptr;
  for (const auto& v : store_.votes_of_duel(d.id)) {
    if (v.kind != "vote" || !v.active) continue;
    json vj = vote_json(v);
    vj["primary"] = d.assigned_expert_id && v.expert_id == *d.assigned_expert_id;
    if (viewer && v.expert_id == *viewer) mine = vj;
    votes.push_back(vj);
  }
  return json{
      {"id", d.id},
      {"campaign_id", d.campaign_id},
      {"seq", d.seq},
      {"source", d.source},
      {"pool_expert_id", d.pool_expert_id ? json(*d.pool_expert_id) : json(nullptr)},
      {"assigned_expert_id", d.assigned_expert_id ? json(*d.assigned_expert_id) : json(nullptr)},
      {"created_at", d.created_at},
      {"a", a},
      {"b", b},
      {"recommended",
       d.recommended_json ? named(space, parse_point(*d.recommended_json)) : json(nullptr)},
      {"votes", votes},
      {"my_vote", mine}};
}

std::string Service::duel_text(const ExpertRow& caller, std::int64_t duel_id, bool trajectories) {
  json d;
  std::optional<std::string> ta, tb;
  {
    std::lock_guard lk(store_.mutex());
    auto row = store_.duel(duel_id);
    if (!row) throw not_found("duel " + std::to_string(duel_id) + " does not exist");
    const auto c = campaign_or_404(row->campaign_id);
    if (is_remote(caller) && !(c.remote_open && store_.is_assigned(duel_id, caller.id)))
      throw forbidden("duel " + std::to_string(duel_id) + " was not given to you");
    d = duel_json(*row, space_of(c), false, caller.id);
    if (trajectories) {
      ta = store_.trajectory_json(row->a_experiment_id);
      tb = store_.trajectory_json(row->b_experiment_id);
    }
  }
  if (!trajectories) return d.dump();
  // The stored trajectory text is JSON already: splice it in rather than parse and re-serialise
  // tens of kilobytes per answer (outside the store lock).
  static const std::string kA = "@@prefpush-trajectory-a@@", kB = "@@prefpush-trajectory-b@@";
  d["a"]["trajectory"] = kA;
  d["b"]["trajectory"] = kB;
  std::string text = d.dump();
  for (const auto& [key, t] : {std::pair{kA, &ta}, std::pair{kB, &tb}}) {
    const std::string quoted = "\"" + key + "\"";
    const auto pos = text.find(quoted);
    if (pos != std::string::npos) text.replace(pos, quoted.size(), *t ? **t : std::string("null"));
  }
  return text;
}

json Service::duels_view(const ExpertRow& caller, std::int64_t campaign_id) {
  check_campaign_access(caller, campaign_id);
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(campaign_id);
  const auto space = space_of(c);
  json a = json::array();
  for (const auto& d : store_.duels(campaign_id)) {
    if (is_remote(caller) && !store_.is_assigned(d.id, caller.id)) continue;
    a.push_back(duel_json(d, space, false, caller.id));
  }
  return json{{"duels", a}};
}

// ================================================================== votes
std::pair<json, bool> Service::vote(const ExpertRow& caller, std::int64_t duel_id,
                                    const json& body) {
  require_object(body, "body");
  only_keys(body, {"outcome", "vote_id"}, "body");
  const std::string outcome = req_string(body, "outcome", 8, "body");
  if (outcome != "a" && outcome != "b" && outcome != "tie")
    throw bad_request("body.outcome: must be \"a\", \"b\" or \"tie\", got \"" + outcome + "\"");
  const std::string client_id = req_string(body, "vote_id", 128, "body");
  json out;
  std::int64_t campaign_id = 0;
  bool feeds_model = true;
  bool retry = false;
  // Runs with the store mutex held, in the transaction the vote shares with concurrent ones.
  votes_commit_.run([&] {
    if (auto prev = store_.vote_by_client_id(caller.id, client_id)) {
      if (prev->duel_id != duel_id || prev->outcome != outcome)
        throw conflict("vote_id '" + client_id + "' was already used for another vote");
      out = vote_json(*prev);  // a retry: nothing new is stored
      retry = true;
      return;
    }
    auto d = store_.duel(duel_id);
    if (!d) throw not_found("duel " + std::to_string(duel_id) + " does not exist");
    const auto c = campaign_or_404(d->campaign_id);
    campaign_id = c.id;
    if (is_remote(caller)) {
      if (!c.remote_open) throw forbidden("campaign is not open to remote voting");
      if (!store_.is_assigned(duel_id, caller.id))
        throw forbidden("duel " + std::to_string(duel_id) + " was not given to you");
    } else if (d->source == "pool") {
      throw forbidden("duel " + std::to_string(duel_id) + " belongs to a remote expert");
    }
    if (store_.active_vote(duel_id, caller.id))
      throw conflict("you already voted on duel " + std::to_string(duel_id) +
                     "; undo that vote first");
    // Only a primary vote (the duel's expert) or a remote expert's vote changes a model and
    // needs the worker; other experts' votes on a method duel are recorded for comparison.
    feeds_model =
        is_remote(caller) || !d->assigned_expert_id || *d->assigned_expert_id == caller.id;
    if (!is_remote(caller) && !d->assigned_expert_id)
      store_.set_assigned_expert(duel_id, caller.id);
    store_.insert_assignment(duel_id, caller.id);
    store::VoteRow v;
    v.duel_id = duel_id;
    v.expert_id = caller.id;
    v.kind = "vote";
    v.outcome = outcome;
    v.client_vote_id = client_id;
    v.created_at = store::now_iso();
    v.id = store_.insert_vote(v);
    v.active = true;
    out = vote_json(v);
  });  // returns after the commit (synchronous=FULL): durable before we answer
  if (retry) return {out, false};
  events_.publish(campaign_id, "vote-recorded", out);
  if (feeds_model) worker_.trigger(campaign_id);
  return {out, true};
}

json Service::undo_vote(const ExpertRow& caller, std::int64_t vote_id) {
  return append_vote_mark(caller, vote_id, "undo");
}

json Service::restore_vote(const ExpertRow& caller, std::int64_t vote_id) {
  return append_vote_mark(caller, vote_id, "restore");
}

// Undo and restore are new rows of the append-only log that point at the vote; nothing is deleted.
json Service::append_vote_mark(const ExpertRow& caller, std::int64_t vote_id,
                               const std::string& kind) {
  const bool undo = kind == "undo";
  json out;
  std::int64_t campaign_id = 0;
  bool changed = false;
  {
    std::lock_guard lk(store_.mutex());
    auto v = store_.vote(vote_id);
    if (!v) throw not_found("vote " + std::to_string(vote_id) + " does not exist");
    if (v->kind != "vote")
      throw bad_request("vote " + std::to_string(vote_id) + " is an " + v->kind +
                        " record, not a vote");
    if (v->expert_id != caller.id && caller.role != "admin")
      throw forbidden("vote " + std::to_string(vote_id) + " belongs to another expert");
    campaign_id = store_.duel(v->duel_id)->campaign_id;
    if (v->active == undo) {  // undo an active vote, restore an undone one; else nothing to do
      if (!undo && store_.active_vote(v->duel_id, v->expert_id))
        throw conflict("the expert has voted again on duel " + std::to_string(v->duel_id) +
                       "; undo that vote before restoring this one");
      store::Transaction tx(store_.db());
      store::VoteRow mark;
      mark.duel_id = v->duel_id;
      mark.expert_id = caller.id;
      mark.kind = kind;
      mark.target_vote_id = vote_id;
      store_.insert_vote(mark);
      tx.commit();
      changed = true;
    }
    out = vote_json(*store_.vote(vote_id));
  }
  if (changed) {
    events_.publish(campaign_id, undo ? "vote-undone" : "vote-restored", out);
    worker_.trigger(campaign_id);
  }
  return out;
}

json Service::votes_view(const ExpertRow& caller, std::int64_t campaign_id) {
  check_campaign_access(caller, campaign_id);
  std::lock_guard lk(store_.mutex());
  json a = json::array();
  for (const auto& v : store_.votes_of_campaign(campaign_id)) {
    if (is_remote(caller) && v.expert_id != caller.id) continue;
    a.push_back(vote_json(v));
  }
  return json{{"votes", a}};
}

// ================================================================== experiments
json Service::experiment_view(const ExpertRow& caller, std::int64_t id, bool trajectory) {
  std::int64_t campaign_id = 0;
  {
    std::lock_guard lk(store_.mutex());
    auto e = store_.experiment(id);
    if (!e) throw not_found("experiment " + std::to_string(id) + " does not exist");
    campaign_id = e->campaign_id;
  }
  check_campaign_access(caller, campaign_id);
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(campaign_id);
  return experiment_json(*store_.experiment(id), space_of(c), trajectory);
}

json Service::experiments_view(const ExpertRow& caller, std::int64_t campaign_id) {
  check_campaign_access(caller, campaign_id);
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(campaign_id);
  const auto space = space_of(c);
  json a = json::array();
  for (const auto& e : store_.experiments(campaign_id))
    a.push_back(experiment_json(e, space, false));
  return json{{"experiments", a}};
}

json Service::report_experiment(const ExpertRow& caller, std::int64_t id, const json& body) {
  require_role(caller, {"admin", "expert"});
  require_object(body, "body");
  only_keys(body, {"cost_terms", "cost", "metrics", "trajectory"}, "body");
  store::ExperimentRow r;
  r.status = "reported";
  if (auto it = body.find("cost_terms"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.cost_terms");
    only_keys(*it, {"j1", "j2", "j3"}, "body.cost_terms");
    r.j1 = req_number(*it, "j1", "body.cost_terms");
    r.j2 = req_number(*it, "j2", "body.cost_terms");
    r.j3 = req_number(*it, "j3", "body.cost_terms");
  }
  r.cost = opt_number(body, "cost", "body");
  if (auto it = body.find("metrics"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.metrics");
    if (it->size() > 64) throw bad_request("body.metrics: at most 64 entries");
    for (auto m = it->begin(); m != it->end(); ++m) {
      if (m.key().size() > 64) throw bad_request("body.metrics: key longer than 64");
      if (!m->is_number() || !std::isfinite(m->get<double>()))
        throw bad_request("body.metrics." + m.key() + ": must be a finite number");
    }
    r.metrics_json = it->dump();
  }
  std::optional<std::string> trajectory;
  if (auto it = body.find("trajectory"); it != body.end() && !it->is_null()) {
    if (!it->is_array()) throw bad_request("body.trajectory: must be an array of samples");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string where = "body.trajectory[" + std::to_string(i) + "]";
      require_object((*it)[i], where);
      only_keys((*it)[i], {"t", "x", "y", "theta", "d", "ux", "uy"}, where);
      for (auto f = (*it)[i].begin(); f != (*it)[i].end(); ++f)
        if (!f->is_number()) throw bad_request(where + "." + f.key() + ": must be a number");
    }
    trajectory = it->dump();
  }
  if (!r.j1 && !r.cost && !r.metrics_json && !trajectory)
    throw bad_request("body: give at least one of cost_terms, cost, metrics, trajectory");
  std::int64_t campaign_id = 0;
  {
    std::lock_guard lk(store_.mutex());
    auto e = store_.experiment(id);
    if (!e) throw not_found("experiment " + std::to_string(id) + " does not exist");
    if (e->backend != "none")
      throw conflict("experiment " + std::to_string(id) + " was run by the " + e->backend +
                     " backend; only experiments of backend none take reports");
    campaign_id = e->campaign_id;
    store::Transaction tx(store_.db());
    store_.update_experiment_report(id, r, trajectory);
    tx.commit();
  }
  events_.publish(campaign_id, "experiment-reported", json{{"experiment_id", id}});
  worker_.trigger(campaign_id);
  return experiment_view(caller, id, false);
}

json Service::claim_experiment(const ExpertRow& caller, std::int64_t id) {
  require_role(caller, {"admin", "expert"});
  std::int64_t campaign_id = 0;
  {
    std::lock_guard lk(store_.mutex());
    auto e = store_.experiment(id);
    if (!e) throw not_found("experiment " + std::to_string(id) + " does not exist");
    if (e->backend != "none")
      throw conflict("experiment " + std::to_string(id) + " is run by the " + e->backend +
                     " backend, not by an external runner");
    campaign_id = e->campaign_id;
    store::Transaction tx(store_.db());
    if (!store_.claim_experiment(id, caller.id))
      throw conflict("experiment " + std::to_string(id) + " is " + e->status + ", not pending");
    tx.commit();
  }
  events_.publish(campaign_id, "experiment-claimed",
                  json{{"experiment_id", id}, {"expert_id", caller.id}});
  return experiment_view(caller, id, false);
}

// ================================================================== history, model, export
json Service::history_view(const ExpertRow& caller, std::int64_t campaign_id) {
  check_campaign_access(caller, campaign_id);
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(campaign_id);
  const auto space = space_of(c);
  const auto exps = store_.experiments(campaign_id);
  std::map<std::int64_t, std::optional<double>> cost_of;
  for (const auto& e : exps) cost_of[e.id] = e.cost;
  json rows = json::array();
  std::int64_t max_exp = 0;
  int reused = 0;
  std::optional<double> best;
  for (const auto& d : store_.duels(campaign_id)) {
    if (is_remote(caller) && !store_.is_assigned(d.id, caller.id)) continue;
    max_exp = std::max({max_exp, d.a_experiment_id, d.b_experiment_id});
    int executed = 0;
    for (const auto& e : exps)
      if (e.id <= max_exp) ++executed;
    reused += (d.a_reused ? 1 : 0) + (d.b_reused ? 1 : 0);
    for (auto eid : {d.a_experiment_id, d.b_experiment_id})
      if (auto cst = cost_of[eid]) best = best ? std::min(*best, *cst) : *cst;
    json votes = json::array();
    for (const auto& v : store_.votes_of_duel(d.id))
      if (v.kind == "vote") votes.push_back(vote_json(v));
    rows.push_back(json{
        {"duel_id", d.id},
        {"seq", d.seq},
        {"source", d.source},
        {"pool_expert_id", d.pool_expert_id ? json(*d.pool_expert_id) : json(nullptr)},
        {"created_at", d.created_at},
        {"a_experiment_id", d.a_experiment_id},
        {"b_experiment_id", d.b_experiment_id},
        {"a", named(space, parse_point(store_.experiment(d.a_experiment_id)->params_json))},
        {"b", named(space, parse_point(store_.experiment(d.b_experiment_id)->params_json))},
        {"a_cost", cost_of[d.a_experiment_id] ? json(*cost_of[d.a_experiment_id]) : json(nullptr)},
        {"b_cost", cost_of[d.b_experiment_id] ? json(*cost_of[d.b_experiment_id]) : json(nullptr)},
        {"a_reused", d.a_reused},
        {"b_reused", d.b_reused},
        {"experiments_executed", executed},
        {"experiments_reused", reused},
        {"best_cost_so_far", best ? json(*best) : json(nullptr)},
        {"recommended",
         d.recommended_json ? named(space, parse_point(*d.recommended_json)) : json(nullptr)},
        {"votes", votes}});
  }
  return json{{"campaign_id", campaign_id},
              {"budget", c.budget},
              {"experiments_executed", static_cast<int>(exps.size())},
              {"experiments_reused", reused},
              {"duels", rows}};
}

json Service::model_view(const ExpertRow& caller, std::int64_t campaign_id, const std::string& vary,
                         int n, const std::optional<std::string>& at) {
  check_campaign_access(caller, campaign_id);
  engine::OptimizerState state;
  engine::Space space;
  Eigen::VectorXd center;
  {
    std::lock_guard lk(store_.mutex());
    const auto c = campaign_or_404(campaign_id);
    space = space_of(c);
    state = engine::state_from_json(json::parse(*c.state_json));
    state.comparisons = to_comparisons(store_.primary_comparisons(campaign_id));
    if (engine::uses_costs(c.method)) state.costs = to_costs(store_.experiments(campaign_id));
    if (c.recommended_json) center = parse_point(*c.recommended_json);
  }
  if (center.size() != space.dim()) {
    center.resize(space.dim());
    for (int i = 0; i < space.dim(); ++i)
      center[i] = 0.5 * (space.params[i].low + space.params[i].high);
  }
  if (at) {
    std::vector<double> vals;
    std::stringstream ss(*at);
    std::string item;
    while (std::getline(ss, item, ',')) {
      try {
        std::size_t used = 0;
        vals.push_back(std::stod(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw bad_request("at: '" + item + "' is not a number");
      }
    }
    if (static_cast<int>(vals.size()) != space.dim())
      throw bad_request("at: needs " + std::to_string(space.dim()) + " comma-separated values");
    center = Eigen::Map<Eigen::VectorXd>(vals.data(), space.dim());
    try {
      space.check_point(center, "at");
    } catch (const std::invalid_argument& e) {
      throw bad_request(e.what());
    }
  }
  std::vector<int> dims;
  {
    std::stringstream ss(vary);
    std::string name;
    while (std::getline(ss, name, ',')) {
      int k = -1;
      for (int i = 0; i < space.dim(); ++i)
        if (space.params[i].name == name) k = i;
      if (k < 0) throw bad_request("vary: unknown parameter '" + name + "'");
      dims.push_back(k);
    }
  }
  if (dims.empty() || dims.size() > 2 || (dims.size() == 2 && dims[0] == dims[1]))
    throw bad_request("vary: one or two distinct parameter names, comma-separated");
  const int max_n = dims.size() == 1 ? 400 : 60;
  if (n < 2 || n > max_n)
    throw bad_request("n: must be in [2, " + std::to_string(max_n) + "] for " +
                      std::to_string(dims.size()) + " varied parameters");
  const int rows = dims.size() == 1 ? n : n * n;
  Eigen::MatrixXd X(rows, space.dim());
  json points = json::array();
  for (int r = 0; r < rows; ++r) {
    Eigen::VectorXd x = center;
    json p = json::array();
    const int idx[2] = {r % n, r / n};
    for (std::size_t k = 0; k < dims.size(); ++k) {
      const auto& prm = space.params[dims[k]];
      x[dims[k]] = prm.low + (prm.high - prm.low) * idx[k] / (n - 1);
      p.push_back(x[dims[k]]);
    }
    X.row(r) = x.transpose();
    points.push_back(p);
  }
  engine::Optimizer opt(std::move(state));
  const engine::Prediction pr = opt.predict(X);
  json vary_names = json::array();
  for (int k : dims) vary_names.push_back(space.params[k].name);
  json mean = json::array(), sd = json::array();
  for (int r = 0; r < rows; ++r) {
    mean.push_back(pr.mean[r]);
    sd.push_back(pr.std[r]);
  }
  return json{
      {"campaign_id", campaign_id}, {"vary", vary_names}, {"n", n},   {"at", named(space, center)},
      {"points", points},           {"mean", mean},       {"std", sd}};
}

json Service::export_view(const ExpertRow& caller, std::int64_t campaign_id, bool trajectories) {
  json campaign = campaign_view(caller, campaign_id);
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(campaign_id);
  const auto space = space_of(c);
  json exps = json::array();
  for (const auto& e : store_.experiments(campaign_id))
    exps.push_back(experiment_json(e, space, trajectories));
  json duels = json::array();
  for (const auto& d : store_.duels(campaign_id))
    duels.push_back(json{
        {"id", d.id},
        {"seq", d.seq},
        {"source", d.source},
        {"pool_expert_id", d.pool_expert_id ? json(*d.pool_expert_id) : json(nullptr)},
        {"assigned_expert_id", d.assigned_expert_id ? json(*d.assigned_expert_id) : json(nullptr)},
        {"a_experiment_id", d.a_experiment_id},
        {"b_experiment_id", d.b_experiment_id},
        {"a_reused", d.a_reused},
        {"b_reused", d.b_reused},
        {"created_at", d.created_at}});
  json votes = json::array();
  for (const auto& v : store_.votes_of_campaign(campaign_id)) votes.push_back(vote_json(v));
  return json{{"format", "prefpush-export"},
              {"version", 1},
              {"campaign", campaign},
              {"optimizer_state", c.state_json ? json::parse(*c.state_json) : json(nullptr)},
              {"experiments", exps},
              {"duels", duels},
              {"votes", votes}};
}

std::string Service::export_csv(const ExpertRow& caller, std::int64_t campaign_id) {
  check_campaign_access(caller, campaign_id);
  std::lock_guard lk(store_.mutex());
  const auto c = campaign_or_404(campaign_id);
  const auto space = space_of(c);
  std::ostringstream out;
  out.precision(17);
  out << "vote_row,kind,created_at,expert_id,expert,outcome,active,target_vote_id,duel_id,seq,"
         "source,a_experiment_id,b_experiment_id";
  for (const auto& p : space.params) out << ",a_" << p.name;
  for (const auto& p : space.params) out << ",b_" << p.name;
  out << ",a_cost,b_cost\n";
  std::map<std::int64_t, store::DuelRow> duels;
  for (const auto& d : store_.duels(campaign_id)) duels[d.id] = d;
  std::map<std::int64_t, store::ExperimentRow> exps;
  for (const auto& e : store_.experiments(campaign_id)) exps[e.id] = e;
  auto csv = [](const std::string& s) {
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (const auto& v : store_.votes_of_campaign(campaign_id)) {
    const auto& d = duels[v.duel_id];
    const auto& a = exps[d.a_experiment_id];
    const auto& b = exps[d.b_experiment_id];
    out << v.id << ',' << v.kind << ',' << v.created_at << ',' << v.expert_id << ','
        << csv(expert_name(v.expert_id)) << ',' << v.outcome.value_or("") << ','
        << (v.kind == "vote" ? (v.active ? "1" : "0") : "") << ','
        << (v.target_vote_id ? std::to_string(*v.target_vote_id) : "") << ',' << d.id << ','
        << d.seq << ',' << d.source << ',' << a.id << ',' << b.id;
    const Eigen::VectorXd xa = parse_point(a.params_json), xb = parse_point(b.params_json);
    for (Eigen::Index i = 0; i < xa.size(); ++i) out << ',' << xa[i];
    for (Eigen::Index i = 0; i < xb.size(); ++i) out << ',' << xb[i];
    out << ',';
    if (a.cost) out << *a.cost;
    out << ',';
    if (b.cost) out << *b.cost;
    out << '\n';
  }
  return out.str();
}

// ================================================================== background step
bool Service::plan_step(std::int64_t campaign_id, Plan& plan) {
  std::lock_guard lk(store_.mutex());
  auto c = store_.campaign(campaign_id);
  if (!c) return false;
  plan.campaign = *c;
  std::size_t live_waiting = 0;
  std::vector<std::int64_t> pool_waiting;
  {
    std::lock_guard dk(demand_mutex_);
    live_waiting = live_waiting_[campaign_id].size();
    pool_waiting.assign(pool_waiting_[campaign_id].begin(), pool_waiting_[campaign_id].end());
  }
  const int method_duels = store_.count_duels(campaign_id, "method");
  if (method_duels < c->budget) {
    const int open = store_.count_open_method_duels(campaign_id);
    const int unassigned = store_.count_unassigned_method_duels(campaign_id);
    // One duel ahead when nobody holds one (the next expert gets it at once); more when several
    // experts are waiting at the same time.
    if ((open == 0 && unassigned == 0) || unassigned < static_cast<int>(live_waiting)) {
      plan.kind = Plan::Kind::live;
      return true;
    }
  }
  for (std::int64_t e : pool_waiting) {
    const bool done = !c->remote_open || store_.open_assignment(campaign_id, e) ||
                      store_.count_pool_duels(campaign_id, e) >= c->remote_budget ||
                      store_.method_duel_not_given_to(campaign_id, e);
    if (done) {
      std::lock_guard dk(demand_mutex_);
      pool_waiting_[campaign_id].erase(e);
      continue;
    }
    plan.kind = Plan::Kind::pool;
    plan.expert_id = e;
    return true;
  }
  return false;
}

void Service::step(std::int64_t campaign_id) {
  {
    std::lock_guard dk(demand_mutex_);
    busy_.insert(campaign_id);
  }
  try {
    // Bounded: a campaign asks for at most a few duels at a time.
    for (int i = 0; i < 64; ++i) {
      Plan plan;
      if (!plan_step(campaign_id, plan)) break;
      if (plan.kind == Plan::Kind::live) propose_live(plan);
      if (plan.kind == Plan::Kind::pool) propose_pool(plan);
    }
    std::lock_guard dk(demand_mutex_);
    worker_errors_.erase(campaign_id);
  } catch (const std::exception& e) {
    std::cerr << "prefpush serve: campaign " << campaign_id << ": " << e.what() << "\n";
    {
      std::lock_guard dk(demand_mutex_);
      worker_errors_[campaign_id] = e.what();
    }
    events_.publish(campaign_id, "error", json{{"message", e.what()}});
  }
  std::lock_guard dk(demand_mutex_);
  busy_.erase(campaign_id);
}

std::int64_t Service::resolve_point(const store::CampaignRow& c, const Eigen::VectorXd& x,
                                    std::vector<store::ExperimentRow>& known, bool allow_new,
                                    bool& reused, std::vector<PendingExperiment>& pending) {
  const engine::Space space = space_of(c);
  for (const auto& e : known)
    if (same_point(space, parse_point(e.params_json), x)) {
      // A point already pushed in this campaign: reuse the stored push; nothing new runs.
      reused = e.id > 0;
      return e.id;
    }
  if (!allow_new) throw std::runtime_error("pool proposal is not a stored experiment");
  reused = false;
  PendingExperiment p;
  store::ExperimentRow& e = p.row;
  e.id = -static_cast<std::int64_t>(pending.size()) - 1;  // placeholder until inserted
  e.campaign_id = c.id;
  e.params_json = point_json(x);
  e.backend = c.backend;
  e.seed = static_cast<std::int64_t>(
      derive_seed(static_cast<std::uint64_t>(c.seed), 0x5eed0000ULL + known.size()) >> 11);
  if (c.backend == "none") {
    e.status = "pending";
  } else {
    auto backend = config_.backends ? config_.backends(c.backend) : nullptr;
    if (!backend) throw std::runtime_error("backend '" + c.backend + "' is not available");
    hw::Tau tau{};
    for (int i = 0; i < 4; ++i) tau[static_cast<std::size_t>(i)] = x[i];
    events_.publish(c.id, "progress",
                    json{{"stage", "push"},
                         {"message", "running a push on " + c.backend},
                         {"params", named(space, x)}});
    try {
      const hw::Episode ep = backend->run(tau, static_cast<std::uint64_t>(e.seed));
      e.status = hw::to_string(ep.status);
      e.steps = ep.steps;
      e.j1 = ep.cost.j1;
      e.j2 = ep.cost.j2;
      e.j3 = ep.cost.j3;
      e.cost = weights_from(c.weights_json).total(ep.cost);
      p.trajectory = json_io::trajectory_json(ep.trajectory).dump();
    } catch (const std::invalid_argument& ex) {
      e.status = "error";
      e.error = ex.what();
    }
    e.finished_at = store::now_iso();
  }
  known.push_back(e);
  pending.push_back(p);
  return e.id;
}

// Inserts the new experiments of a duel (in the caller's transaction) and maps placeholders.
std::int64_t Service::insert_pending(std::int64_t id, std::vector<PendingExperiment>& pending) {
  if (id > 0) return id;
  PendingExperiment& p = pending[static_cast<std::size_t>(-id - 1)];
  if (p.inserted_id == 0) p.inserted_id = store_.insert_experiment(p.row, p.trajectory);
  return p.inserted_id;
}

void Service::propose_live(const Plan& plan) {
  const auto& c = plan.campaign;
  std::vector<store::ComparisonRow> comps;
  std::vector<store::ExperimentRow> exps;
  {
    std::lock_guard lk(store_.mutex());
    comps = store_.primary_comparisons(c.id);
    exps = store_.experiments(c.id);
  }
  events_.publish(c.id, "progress",
                  json{{"stage", "fit"},
                       {"message", "fitting the model and choosing the next duel"},
                       {"votes", comps.size()}});
  // The state of the last proposal with the data replaced by the active votes: the same inputs
  // after a restart, hence the same duel.
  engine::OptimizerState state = engine::state_from_json(json::parse(*c.state_json));
  state.comparisons = to_comparisons(comps);
  state.costs =
      engine::uses_costs(c.method) ? to_costs(exps) : std::vector<engine::CostObservation>{};
  engine::Optimizer opt(std::move(state));
  const engine::Duel duel = opt.next_duel();
  const Eigen::VectorXd rec = opt.recommend();
  // Experiments: reuse stored pushes (winner-stays incumbents, exact repeats), run the others.
  // New experiments and the duel are committed together: a crash in between leaves nothing, and
  // the step after a restart runs the same deterministic pushes again.
  std::vector<PendingExperiment> pending;
  bool a_reused = false, b_reused = false;
  const std::int64_t pa = resolve_point(c, duel.a, exps, true, a_reused, pending);
  const std::int64_t pb = resolve_point(c, duel.b, exps, true, b_reused, pending);
  std::int64_t duel_id = 0;
  int seq = 0;
  {
    std::lock_guard lk(store_.mutex());
    store::Transaction tx(store_.db());
    store::DuelRow d;
    d.campaign_id = c.id;
    seq = store_.max_seq(c.id) + 1;
    d.seq = seq;
    d.source = "method";
    d.a_experiment_id = insert_pending(pa, pending);
    d.b_experiment_id = insert_pending(pb, pending);
    d.a_reused = a_reused;
    d.b_reused = b_reused;
    d.recommended_json = point_json(rec);
    duel_id = store_.insert_duel(d);
    store_.update_campaign_state(c.id, engine::to_json(opt.state()).dump(), point_json(rec));
    tx.commit();
  }
  events_.publish(c.id, "duel-ready",
                  json{{"duel_id", duel_id},
                       {"seq", seq},
                       {"source", "method"},
                       {"experiments_executed", static_cast<int>(exps.size())},
                       {"experiments_new", static_cast<int>(pending.size())}});
}

void Service::propose_pool(const Plan& plan) {
  const auto& c = plan.campaign;
  const std::int64_t expert = plan.expert_id;
  std::vector<store::ComparisonRow> comps;
  std::vector<store::ExperimentRow> exps;
  std::optional<std::string> saved;
  {
    std::lock_guard lk(store_.mutex());
    comps = store_.expert_comparisons(c.id, expert);
    exps = store_.experiments(c.id);
    saved = store_.expert_model(c.id, expert);
  }
  const engine::Space space = space_of(c);
  engine::OptimizerState state;
  if (saved) {
    state = engine::state_from_json(json::parse(*saved));
  } else {
    const auto campaign_state = engine::state_from_json(json::parse(*c.state_json));
    state = engine::Optimizer(space, c.method, campaign_state.options, pool_seed(c.seed, expert))
                .state();
  }
  state.comparisons = to_comparisons(comps);
  // The pool: every distinct stored push of the campaign.
  std::vector<Eigen::VectorXd> pool;
  for (const auto& e : exps) {
    if (e.status == "error") continue;
    const Eigen::VectorXd x = parse_point(e.params_json);
    bool dup = false;
    for (const auto& p : pool) dup = dup || same_point(space, p, x);
    if (!dup) pool.push_back(x);
  }
  if (pool.size() < 2) throw std::runtime_error("the campaign has fewer than two stored pushes");
  events_.publish(c.id, "progress",
                  json{{"stage", "fit"},
                       {"expert_id", expert},
                       {"message", "choosing a pair among the stored pushes"}});
  engine::Optimizer opt(std::move(state));
  const engine::Duel duel = opt.next_duel(pool);
  std::vector<PendingExperiment> none;
  bool ra = false, rb = false;
  const std::int64_t a = resolve_point(c, duel.a, exps, false, ra, none);
  const std::int64_t b = resolve_point(c, duel.b, exps, false, rb, none);
  std::int64_t duel_id = 0;
  {
    std::lock_guard lk(store_.mutex());
    store::Transaction tx(store_.db());
    store::DuelRow d;
    d.campaign_id = c.id;
    d.seq = store_.max_seq(c.id) + 1;
    d.source = "pool";
    d.pool_expert_id = expert;
    d.a_experiment_id = a;
    d.b_experiment_id = b;
    d.a_reused = true;
    d.b_reused = true;
    d.assigned_expert_id = expert;
    duel_id = store_.insert_duel(d);
    store_.insert_assignment(duel_id, expert);
    store_.put_expert_model(c.id, expert, engine::to_json(opt.state()).dump());
    tx.commit();
  }
  {
    std::lock_guard dk(demand_mutex_);
    pool_waiting_[c.id].erase(expert);
  }
  events_.publish(c.id, "duel-ready",
                  json{{"duel_id", duel_id}, {"source", "pool"}, {"expert_id", expert}});
}

}  // namespace prefpush::campaign
