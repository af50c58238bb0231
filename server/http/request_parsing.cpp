// Eigen (through the campaign headers) before httplib.h: glibc's <resolv.h>, which httplib
// includes, defines a macro _res that breaks Eigen's headers.
#include "http/request_parsing.hpp"

#include <httplib.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "core/message_text.hpp"
#include "http/errors.hpp"
#include "http/json_readers.hpp"
#include "serialise/optimizer_json.hpp"
#include "strict_json.hpp"
#include "text/whole_number.hpp"

namespace prefpush::http {

campaign::ExpertSpec parse_expert_spec(const json& body) {
  require_object(body, "body");
  only_keys(body, {"name", "role", "kind"}, "body");
  campaign::ExpertSpec s;
  s.name = req_string(body, "name", 100, "body");
  s.role = opt_string(body, "role", 16, "body").value_or("expert");
  s.kind = opt_string(body, "kind", 16, "body").value_or("human");
  return s;
}

campaign::CampaignSpec parse_campaign_spec(const json& body) {
  require_object(body, "body");
  only_keys(body,
            {"name", "space", "method", "options", "init_duels", "budget", "backend", "seed",
             "cost_weights"},
            "body");
  campaign::CampaignSpec s;
  s.name = req_string(body, "name", 200, "body");
  s.backend = opt_string(body, "backend", 32, "body").value_or("sim");
  if (auto it = body.find("space"); it != body.end() && !it->is_null()) {
    if (!it->is_array() || it->empty() || it->size() > 12)
      throw bad_request("body.space: must be an array of 1 to 12 parameters");
    engine::Space space;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& p = (*it)[i];
      const std::string where = "body.space[" + std::to_string(i) + "]";
      require_object(p, where);
      only_keys(p, {"name", "low", "high", "unit"}, where);
      space.params.push_back(engine::Parameter{
          req_string(p, "name", 64, where), req_number(p, "low", where),
          req_number(p, "high", where), opt_string(p, "unit", 32, where).value_or("")});
    }
    s.space = space;
  }
  s.method = opt_string(body, "method", 64, "body").value_or("random");
  if (auto it = body.find("options"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.options");
    s.options = engine::options_from_json(*it);  // std::invalid_argument -> 400
    s.options_set_initial_duels = it->contains("initial_random_duels");
  }
  if (auto v = opt_int(body, "init_duels", 0, campaign::kMaxBudget, "body"))
    s.init_duels = static_cast<int>(*v);
  s.budget =
      static_cast<int>(opt_int(body, "budget", 1, campaign::kMaxBudget, "body").value_or(20));
  s.seed = opt_int(body, "seed", 0, std::int64_t{1} << 53, "body");
  if (auto it = body.find("cost_weights"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.cost_weights");
    only_keys(*it, {"a1", "a2", "a3"}, "body.cost_weights");
    const hw::CostWeights d = hw::CostWeights::initial();
    s.cost_weights = hw::CostWeights{opt_number(*it, "a1", "body.cost_weights").value_or(d.a1),
                                     opt_number(*it, "a2", "body.cost_weights").value_or(d.a2),
                                     opt_number(*it, "a3", "body.cost_weights").value_or(d.a3)};
  }
  return s;
}

campaign::RemoteSettings parse_remote_settings(const json& body) {
  require_object(body, "body");
  only_keys(body, {"open", "budget"}, "body");
  const auto open = opt_bool(body, "open", "body");
  if (!open) throw bad_request("body.open: required boolean");
  campaign::RemoteSettings s;
  s.open = *open;
  if (auto b = opt_int(body, "budget", 0, campaign::kMaxBudget, "body"))
    s.budget = static_cast<int>(*b);
  return s;
}

campaign::VoteRequest parse_vote(const json& body) {
  require_object(body, "body");
  only_keys(body, {"outcome", "vote_id"}, "body");
  const std::string outcome = req_string(body, "outcome", 8, "body");
  campaign::VoteRequest v;
  if (outcome == "a")
    v.outcome = campaign::VoteOutcome::a;
  else if (outcome == "b")
    v.outcome = campaign::VoteOutcome::b;
  else if (outcome == "tie")
    v.outcome = campaign::VoteOutcome::tie;
  else
    throw bad_request("body.outcome: must be \"a\", \"b\" or \"tie\", got \"" + outcome + "\"");
  v.vote_id = req_string(body, "vote_id", 128, "body");
  return v;
}

campaign::ExperimentFailure parse_failure(const json& body) {
  require_object(body, "body");
  only_keys(body, {"reason"}, "body");
  return campaign::ExperimentFailure{req_string(body, "reason", 500, "body")};
}

campaign::ExperimentReport parse_report(const json& body) {
  require_object(body, "body");
  only_keys(body, {"cost_terms", "cost", "metrics", "trajectory"}, "body");
  campaign::ExperimentReport r;
  if (auto it = body.find("cost_terms"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.cost_terms");
    only_keys(*it, {"j1", "j2", "j3"}, "body.cost_terms");
    r.cost_terms = hw::CostTerms{req_number(*it, "j1", "body.cost_terms"),
                                 req_number(*it, "j2", "body.cost_terms"),
                                 req_number(*it, "j3", "body.cost_terms")};
  }
  r.cost = opt_number(body, "cost", "body");
  if (auto it = body.find("metrics"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.metrics");
    if (it->size() > 64) throw bad_request("body.metrics: at most 64 entries");
    for (auto m = it->begin(); m != it->end(); ++m) {
      if (m.key().size() > 64) throw bad_request("body.metrics: key longer than 64");
      if (!m->is_number() || !std::isfinite(m->get<double>()))
        throw bad_request("body.metrics." + m.key() + ": must be a finite number");
      r.metrics[m.key()] = m->get<double>();
    }
  }
  if (auto it = body.find("trajectory"); it != body.end() && !it->is_null()) {
    if (!it->is_array()) throw bad_request("body.trajectory: must be an array of samples");
    std::vector<hw::TrajectorySample> t;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string where = "body.trajectory[" + std::to_string(i) + "]";
      const json& s = (*it)[i];
      require_object(s, where);
      only_keys(s, {"t", "x", "y", "theta", "d", "ux", "uy"}, where);
      auto num = [&](const char* k) { return opt_number(s, k, where).value_or(0.0); };
      // A sample is a time: {} was stored as a zero sample, and times ran backwards (a probe).
      const double time = req_number(s, "t", where);
      if (time < 0 || (!t.empty() && time < t.back().t))
        throw bad_request(where + ".t: times must be >= 0 and must not decrease");
      t.push_back(hw::TrajectorySample{time, num("x"), num("y"), num("theta"), num("d"), num("ux"),
                                       num("uy")});
    }
    r.trajectory = std::move(t);
  }
  return r;
}

namespace {

// Every comma-separated field, empty ones too: getline dropped a trailing one, so "tau_x," and
// "1,2,3,4," passed.
std::vector<std::string> comma_fields(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

campaign::ModelQuery parse_model_query(const httplib::Request& req) {
  if (!req.has_param("vary")) throw bad_request("vary: required (one or two parameter names)");
  campaign::ModelQuery q;
  q.vary = comma_fields(req.get_param_value("vary"));
  q.n = int_param(req, "n", 41, 2, 400);
  if (req.has_param("at")) {
    std::vector<double> vals;
    for (const std::string& item : comma_fields(req.get_param_value("at"))) {
      double v = 0;
      if (!text::parse_whole(item, v) || !std::isfinite(v))
        throw bad_request("at: '" + engine::excerpt(item) + "' is not a finite number");
      vals.push_back(v);
    }
    q.at = vals;
  }
  return q;
}

namespace {

// A NUL in a key or string would cut every message that names it (what() is a C string), and
// no field of the API has a use for one. Returns where the first one is (the path built only
// then), or nothing. The parse allows 64 levels of nesting, so the recursion stays shallow.
std::optional<std::string> find_nul(const json& j) {
  const auto has_nul = [](const std::string& t) { return t.find('\0') != std::string::npos; };
  if (j.is_string() && has_nul(j.get_ref<const std::string&>())) return "";
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i)
      if (auto at = find_nul(j[i])) return "[" + std::to_string(i) + "]" + *at;
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (has_nul(it.key())) return "." + engine::excerpt(it.key());
      if (auto at = find_nul(it.value())) return "." + engine::excerpt(it.key()) + *at;
    }
  return std::nullopt;
}

}  // namespace

json parse_body(const httplib::Request& req, bool optional) {
  if (req.body.empty()) {
    if (optional) return json::object();
    throw ApiError(400, "invalid_json", "request body: a JSON object is required");
  }
  json j;
  try {
    j = parse_json_refusing_duplicate_keys(req.body);
  } catch (const json::exception& e) {  // also a number beyond double's range (1e400)
    throw ApiError(400, "invalid_json", std::string("request body is not valid JSON: ") + e.what());
  } catch (const RefusedJson& e) {
    throw ApiError(400, "invalid_json", std::string("request body: ") + e.what());
  }
  if (!j.is_object()) throw ApiError(400, "invalid_json", "request body: must be a JSON object");
  if (auto at = find_nul(j))
    throw ApiError(400, "invalid_json", "body" + *at + ": holds a NUL character (\\u0000)");
  return j;
}

void require_no_fields(const httplib::Request& req, const std::string& route) {
  if (!parse_body(req, true).empty()) throw bad_request("body: " + route + " takes no fields");
}

int int_param(const httplib::Request& req, const char* key, int def, int lo, int hi) {
  if (!req.has_param(key)) return def;
  const std::string v = req.get_param_value(key);
  // The one strict way (text/whole_number.hpp): std::stol took "+41" and " 41".
  int x = 0;
  if (!text::parse_whole(v, x) || x < lo || x > hi)
    throw bad_request(std::string(key) + ": must be an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got '" + engine::excerpt(v) + "'");
  return x;
}

bool bool_param(const httplib::Request& req, const char* key, bool def) {
  if (!req.has_param(key)) return def;
  const std::string v = req.get_param_value(key);
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  throw bad_request(std::string(key) + ": must be true or false (or 1 or 0), got '" + v + "'");
}

}  // namespace prefpush::http

namespace prefpush::http {

analysis::AnalysisRequest parse_analysis_query(const httplib::Request& req) {
  analysis::AnalysisRequest q;
  try {
    if (req.has_param("weights"))
      q.weights = analysis::parse_weights_text(req.get_param_value("weights"), "weights");
    if (req.has_param("experts"))
      q.experts = analysis::parse_ids_text(req.get_param_value("experts"), "experts");
  } catch (const std::invalid_argument& e) {
    throw bad_request(e.what());
  }
  q.folds = int_param(req, "folds", 5, 2, 50);
  return q;
}

std::pair<analysis::AnalysisRequest, analysis::BoSettings> parse_bo_body(const json& body) {
  require_object(body, "body");
  only_keys(body, {"method", "budget", "seeds", "weights", "folds", "experts"}, "body");
  analysis::AnalysisRequest q;
  analysis::BoSettings s;
  if (auto m = opt_string(body, "method", 32, "body")) s.method = *m;
  // Bounded through the API: the run holds an HTTP worker until it ends, and its time grows with
  // the cube of the budget (the GP refitted on every evaluation). `prefpush analyse` runs any.
  if (auto b = opt_int(body, "budget", 2, kApiMaxBoBudget, "body")) s.budget = static_cast<int>(*b);
  if (auto n = opt_int(body, "seeds", 1, 50, "body")) s.seeds = static_cast<int>(*n);
  if (s.budget * s.seeds > kApiMaxBoEvaluations)
    throw bad_request("body.budget: budget x seeds at most " +
                      std::to_string(kApiMaxBoEvaluations) + " through the API, got " +
                      std::to_string(s.budget * s.seeds) + " (prefpush analyse runs larger ones)");
  if (auto f = opt_int(body, "folds", 2, 50, "body")) q.folds = static_cast<int>(*f);
  if (auto it = body.find("weights"); it != body.end() && !it->is_null()) {
    require_object(*it, "body.weights");
    only_keys(*it, {"a1", "a2", "a3"}, "body.weights");
    q.weights = hw::CostWeights{req_number(*it, "a1", "body.weights"),
                                req_number(*it, "a2", "body.weights"),
                                req_number(*it, "a3", "body.weights")};
  }
  if (auto it = body.find("experts"); it != body.end() && !it->is_null()) {
    // Empty: refused as ?experts= is (all experts is the key left out, not an empty list).
    if (!it->is_array() || it->empty())
      throw bad_request(
          "body.experts: must be a non-empty array of expert ids (leave it out for all)");
    for (const auto& e : *it) {
      if (!e.is_number_integer() || e.get<std::int64_t>() < 1)
        throw bad_request("body.experts: must be an array of positive integer ids");
      q.experts.push_back(e.get<std::int64_t>());
    }
  }
  try {
    s.check();
  } catch (const std::invalid_argument& e) {
    throw bad_request(std::string("body.") + e.what());
  }
  return {q, s};
}

}  // namespace prefpush::http
