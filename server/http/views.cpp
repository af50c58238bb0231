#include "http/views.hpp"

#include <map>
#include <sstream>

#include "serialise/optimizer_json.hpp"

namespace prefpush::http {
namespace {

json named(const engine::Space& space, const Eigen::VectorXd& x) {
  json o = json::object();
  for (int i = 0; i < space.dim() && i < x.size(); ++i) o[space.params[i].name] = x[i];
  return o;
}

template <class T>
json opt(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json weights_view(const std::optional<hw::CostWeights>& w) {
  if (!w) return nullptr;
  return json{{"a1", w->a1}, {"a2", w->a2}, {"a3", w->a3}};
}

json space_json(const std::optional<engine::Space>& s) {
  return s ? engine::space_to_json(*s) : json(nullptr);
}

}  // namespace

json expert_view(const store::ExpertRow& e) {
  return json{{"id", e.id},
              {"name", e.name},
              {"role", e.role},
              {"kind", e.kind},
              {"created_at", e.created_at}};
}

json new_token_view(const campaign::NewToken& t) {
  return json{{"expert", expert_view(t.expert)}, {"token_id", t.token_id}, {"token", t.token}};
}

json token_view(const store::TokenRow& t) {
  return json{{"id", t.id},
              {"expert_id", t.expert_id},
              {"created_at", t.created_at},
              {"revoked_at", opt(t.revoked_at)}};
}

json campaign_view(const campaign::CampaignSummary& s) {
  const auto& c = s.data.row;
  const auto& n = s.counts;
  return json{{"id", c.id},
              {"name", c.name},
              {"space", engine::space_to_json(s.data.space)},
              {"method", c.method},
              {"options", engine::options_to_json(s.data.options)},
              {"init_duels", c.init_duels},
              {"budget", c.budget},
              {"backend", c.backend},
              {"seed", c.seed},
              {"cost_weights", weights_view(s.data.weights)},
              {"created_by", c.created_by},
              {"created_at", c.created_at},
              {"status", campaign::to_string(s.status)},
              {"remote", {{"open", c.remote_open}, {"budget", c.remote_budget}}},
              {"progress",
               {{"duels", n.method_duels},
                {"primary_votes", n.method_duels - n.open_method_duels},
                {"pool_duels", n.pool_duels},
                {"votes", n.active_votes},
                {"experiments_executed", n.experiments},
                {"experiments_reused", n.reused},
                {"preparing", s.preparing}}},
              {"recommended",
               s.data.recommended ? named(s.data.space, *s.data.recommended) : json(nullptr)},
              {"worker_error", opt(s.worker_error)}};
}

json campaign_list_view(const std::vector<campaign::CampaignListEntry>& list) {
  json a = json::array();
  for (const auto& e : list) {
    if (e.summary) {
      a.push_back(campaign_view(*e.summary));
    } else {
      // A campaign whose row cannot be read: listed with its error, never breaking the list.
      a.push_back(json{{"id", e.id}, {"name", e.name}, {"status", "error"}, {"error", *e.error}});
    }
  }
  return json{{"campaigns", a}};
}

json experiment_view(const campaign::ExperimentDetail& d) {
  const auto& e = d.row;
  json x = json::parse(e.params_json, nullptr, false);
  json params = json::object();
  for (std::size_t i = 0; x.is_array() && i < x.size() && i < d.space.params.size(); ++i)
    params[d.space.params[i].name] = x[i];
  json o{{"id", e.id},
         {"campaign_id", e.campaign_id},
         {"params", params},
         {"x", x},
         {"backend", e.backend},
         {"seed", e.seed},
         {"status", e.status},
         {"steps", opt(e.steps)},
         {"cost_terms", (e.j1 && e.j2 && e.j3) ? json{{"j1", *e.j1}, {"j2", *e.j2}, {"j3", *e.j3}}
                                               : json(nullptr)},
         {"cost", opt(e.cost)},
         {"metrics", e.metrics_json ? json::parse(*e.metrics_json) : json(nullptr)},
         {"error", opt(e.error)},
         {"has_trajectory", e.has_trajectory},
         {"claimed_by", opt(e.claimed_by)},
         {"failed_attempts", e.failed_attempts},
         {"last_failure", opt(e.last_failure)},
         {"created_at", e.created_at},
         {"finished_at", opt(e.finished_at)}};
  if (d.trajectory) o["trajectory"] = json::parse(*d.trajectory);
  return o;
}

json vote_view(const store::VoteRow& v) {
  json o{{"id", v.id},
         {"duel_id", v.duel_id},
         {"expert_id", v.expert_id},
         {"expert", v.expert_name},
         {"kind", v.kind},
         {"created_at", v.created_at}};
  if (v.kind == "vote") {
    o["outcome"] = *v.outcome;
    o["vote_id"] = opt(v.client_vote_id);
    o["active"] = v.active;
  } else {
    o["target_vote_id"] = *v.target_vote_id;
  }
  return o;
}

json duel_view(const campaign::DuelDetail& d) {
  json a = experiment_view({d.a, d.space, std::nullopt});
  json b = experiment_view({d.b, d.space, std::nullopt});
  a["reused"] = d.duel.a_reused;
  b["reused"] = d.duel.b_reused;
  json votes = json::array();
  json mine = nullptr;
  for (const auto& v : d.votes) {
    json vj = vote_view(v);
    vj["primary"] = d.duel.assigned_expert_id && v.expert_id == *d.duel.assigned_expert_id;
    if (d.viewer && v.expert_id == *d.viewer) mine = vj;
    votes.push_back(vj);
  }
  json rec = nullptr;
  if (d.duel.recommended_json) {
    json r = json::parse(*d.duel.recommended_json, nullptr, false);
    rec = json::object();
    for (std::size_t i = 0; r.is_array() && i < r.size() && i < d.space.params.size(); ++i)
      rec[d.space.params[i].name] = r[i];
  }
  return json{{"id", d.duel.id},
              {"campaign_id", d.duel.campaign_id},
              {"seq", d.duel.seq},
              {"source", d.duel.source},
              {"pool_expert_id", opt(d.duel.pool_expert_id)},
              {"assigned_expert_id", opt(d.duel.assigned_expert_id)},
              {"skipped", d.duel.skipped},
              {"created_at", d.duel.created_at},
              {"a", a},
              {"b", b},
              {"recommended", rec},
              {"votes", votes},
              {"my_vote", mine}};
}

std::string duel_text(const campaign::DuelDetail& d, bool trajectories) {
  json j = duel_view(d);
  if (!trajectories) return j.dump();
  static const std::string kA = "@@prefpush-trajectory-a@@", kB = "@@prefpush-trajectory-b@@";
  j["a"]["trajectory"] = kA;
  j["b"]["trajectory"] = kB;
  std::string text = j.dump();
  for (const auto& [key, t] : {std::pair{kA, &d.trajectory_a}, std::pair{kB, &d.trajectory_b}}) {
    const std::string quoted = "\"" + key + "\"";
    const auto pos = text.find(quoted);
    if (pos != std::string::npos) text.replace(pos, quoted.size(), *t ? **t : std::string("null"));
  }
  return text;
}

json history_view(const campaign::History& h) {
  const auto& space = h.campaign.space;
  json rows = json::array();
  for (const auto& r : h.rows) {
    json votes = json::array();
    for (const auto& v : r.votes) votes.push_back(vote_view(v));
    json rec = nullptr;
    if (r.duel.recommended_json) {
      json p = json::parse(*r.duel.recommended_json, nullptr, false);
      rec = json::object();
      for (std::size_t i = 0; p.is_array() && i < p.size() && i < space.params.size(); ++i)
        rec[space.params[i].name] = p[i];
    }
    rows.push_back(json{{"duel_id", r.duel.id},
                        {"seq", r.duel.seq},
                        {"source", r.duel.source},
                        {"pool_expert_id", opt(r.duel.pool_expert_id)},
                        {"skipped", r.duel.skipped},
                        {"created_at", r.duel.created_at},
                        {"a_experiment_id", r.duel.a_experiment_id},
                        {"b_experiment_id", r.duel.b_experiment_id},
                        {"a", named(space, r.a)},
                        {"b", named(space, r.b)},
                        {"a_cost", opt(r.a_cost)},
                        {"b_cost", opt(r.b_cost)},
                        {"a_reused", r.duel.a_reused},
                        {"b_reused", r.duel.b_reused},
                        {"experiments_executed", r.experiments_executed},
                        {"experiments_reused", r.experiments_reused},
                        {"best_cost_so_far", opt(r.best_cost_so_far)},
                        {"recommended", rec},
                        {"votes", votes}});
  }
  return json{{"campaign_id", h.campaign.row.id},
              {"budget", h.campaign.row.budget},
              {"experiments_executed", h.experiments_executed},
              {"experiments_reused", h.experiments_reused},
              {"duels", rows}};
}

json model_view(std::int64_t campaign_id, const campaign::ModelSlice& s) {
  json vary = json::array(), points = json::array(), mean = json::array(), sd = json::array();
  for (int k : s.dims) vary.push_back(s.space.params[k].name);
  for (Eigen::Index r = 0; r < s.points.rows(); ++r) {
    json p = json::array();
    for (Eigen::Index k = 0; k < s.points.cols(); ++k) p.push_back(s.points(r, k));
    points.push_back(p);
    mean.push_back(s.mean[r]);
    sd.push_back(s.std[r]);
  }
  // The preference model knows costs only up to an affine map: its mean is a latent cost in
  // units of the probit noise (lower is better, differences matter), not the campaign's costs.
  return json{{"campaign_id", campaign_id},
              {"vary", vary},
              {"n", s.n},
              {"at", named(s.space, s.at)},
              {"points", points},
              {"mean", mean},
              {"std", sd},
              {"unit", s.uses_costs ? "cost" : "latent"}};
}

json simulated_push_view(const campaign::SimulatedPush& p) {
  const auto& r = p.result;
  json terms = nullptr;
  if (r.terms) terms = json{{"j1", r.terms->j1}, {"j2", r.terms->j2}, {"j3", r.terms->j3}};
  return json{{"params", named(p.space, p.x)},
              {"status", r.status},
              {"steps", opt(r.steps)},
              {"cost_terms", terms},
              {"cost", opt(r.cost)},
              {"error", opt(r.error)},
              {"trajectory", r.trajectory_json ? json::parse(*r.trajectory_json) : json(nullptr)}};
}

json export_view(const campaign::ExportData& e) {
  json exps = json::array();
  for (const auto& x : e.experiments) exps.push_back(experiment_view(x));
  json duels = json::array();
  for (const auto& d : e.duels)
    duels.push_back(json{{"id", d.id},
                         {"seq", d.seq},
                         {"source", d.source},
                         {"pool_expert_id", opt(d.pool_expert_id)},
                         {"assigned_expert_id", opt(d.assigned_expert_id)},
                         {"a_experiment_id", d.a_experiment_id},
                         {"b_experiment_id", d.b_experiment_id},
                         {"a_reused", d.a_reused},
                         {"b_reused", d.b_reused},
                         {"skipped", d.skipped},
                         {"created_at", d.created_at}});
  json votes = json::array();
  for (const auto& v : e.votes) votes.push_back(vote_view(v));
  const auto& state = e.campaign.data.row.state_json;
  return json{{"format", "prefpush-export"},
              {"version", 1},
              {"campaign", campaign_view(e.campaign)},
              {"optimizer_state", state ? json::parse(*state) : json(nullptr)},
              {"experiments", exps},
              {"duels", duels},
              {"votes", votes}};
}

std::string export_csv(const campaign::ExportData& e) {
  const auto& space = e.campaign.data.space;
  std::ostringstream out;
  out.precision(17);
  // A user's text is quoted; one that begins like a formula gets a leading ' (OWASP's advice), or
  // a spreadsheet opening the file would run an expert named "=HYPERLINK(...)".
  auto csv = [](const std::string& s) {
    std::string q =
        !s.empty() && std::string("=+-@\t\r").find(s[0]) != std::string::npos ? "\"'" : "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  out << "vote_row,kind,created_at,expert_id,expert,outcome,active,target_vote_id,duel_id,seq,"
         "source,a_experiment_id,b_experiment_id";
  // Parameter names are the user's: quoted, so a comma or quote in one keeps the columns.
  for (const auto& p : space.params) out << ',' << csv("a_" + p.name);
  for (const auto& p : space.params) out << ',' << csv("b_" + p.name);
  out << ",a_cost,b_cost\n";
  std::map<std::int64_t, const store::DuelRow*> duels;
  for (const auto& d : e.duels) duels[d.id] = &d;
  std::map<std::int64_t, const store::ExperimentRow*> exps;
  for (const auto& x : e.experiments) exps[x.row.id] = &x.row;
  for (const auto& v : e.votes) {
    const auto& d = *duels.at(v.duel_id);
    const auto& a = *exps.at(d.a_experiment_id);
    const auto& b = *exps.at(d.b_experiment_id);
    out << v.id << ',' << v.kind << ',' << v.created_at << ',' << v.expert_id << ','
        << csv(v.expert_name) << ',' << v.outcome.value_or("") << ','
        << (v.kind == "vote" ? (v.active ? "1" : "0") : "") << ','
        << (v.target_vote_id ? std::to_string(*v.target_vote_id) : "") << ',' << d.id << ','
        << d.seq << ',' << d.source << ',' << a.id << ',' << b.id;
    for (const auto* x : {&a, &b}) {
      const json p = json::parse(x->params_json, nullptr, false);
      for (std::size_t i = 0; p.is_array() && i < p.size(); ++i) out << ',' << p[i].get<double>();
    }
    out << ',';
    if (a.cost) out << *a.cost;
    out << ',';
    if (b.cost) out << *b.cost;
    out << '\n';
  }
  return out.str();
}

json agreement_view(const campaign::Agreement& a) {
  json experts = json::array(), pairs = json::array();
  for (const auto& e : a.experts)
    experts.push_back(json{{"id", e.id}, {"name", e.name}, {"votes", e.votes}});
  auto rate = [](int agree, int n) { return n > 0 ? json(double(agree) / n) : json(nullptr); };
  for (const auto& p : a.pairs)
    pairs.push_back(json{{"a_expert_id", p.a_expert_id},
                         {"b_expert_id", p.b_expert_id},
                         {"duels", p.duels},
                         {"agree", p.agree},
                         {"rate", rate(p.agree, p.duels)}});
  return json{
      {"experts", experts},
      {"pairs", pairs},
      {"overall", {{"duels", a.duels}, {"agree", a.agree}, {"rate", rate(a.agree, a.duels)}}}};
}

json backends_view(const backends::Registry& r) {
  json a = json::array();
  for (const auto& name : r.names()) {
    const auto* b = r.find(name);
    json scene = nullptr;
    if (auto s = b->scene())
      scene = json{
          {"units", "cm"},
          {"block_side", s->block_side},
          {"pusher_radius", s->pusher_radius},
          {"start", {{"x", s->start_x}, {"y", s->start_y}, {"theta", s->start_theta}}},
          {"goal", {{"x", s->goal_x}, {"y", s->goal_y}}},
          {"goal_tolerance", s->goal_tolerance},
          {"workspace",
           {{"x_min", s->x_min}, {"x_max", s->x_max}, {"y_min", s->y_min}, {"y_max", s->y_max}}}};
    a.push_back(json{{"name", name},
                     {"runs_pushes", b->runs_pushes()},
                     {"default_space", space_json(b->default_space())},
                     {"cost_weights", weights_view(b->default_weights())},
                     {"scene", scene}});
  }
  return json{{"backends", a}};
}

json cell_state_view(const campaign::CellState& s) {
  const backends::LiveState& l = s.live;
  json state = nullptr;
  if (l.state)
    state =
        json{{"x", l.state->x}, {"y", l.state->y}, {"theta", l.state->theta}, {"d", l.state->d}};
  const auto& e = l.expected_start;
  return json{{"campaign_id", s.campaign_id},
              {"backend", s.backend},
              {"phase", l.phase},
              {"active", s.active},
              {"busy", l.busy},
              {"busy_campaign_id", l.busy && l.campaign_id ? json(*l.campaign_id) : json(nullptr)},
              {"waiting_for_reset", s.active && l.phase == "waiting_for_reset"},
              {"reset_confirmed", l.reset_confirmed},
              {"stop_reason", l.stop_reason.empty() ? json(nullptr) : json(l.stop_reason)},
              {"last_error", l.last_error ? json(*l.last_error) : json(nullptr)},
              {"worker_error", s.worker_error ? json(*s.worker_error) : json(nullptr)},
              {"control_step", l.control_step},
              {"state", state},
              {"tracked", l.tracked ? json(*l.tracked) : json(nullptr)},
              {"pose_age_s", l.pose_age_s ? json(*l.pose_age_s) : json(nullptr)},
              {"expected_start", {{"x", e.x}, {"y", e.y}, {"theta", e.theta}, {"d", e.d}}},
              {"fake", l.fake}};
}

}  // namespace prefpush::http
