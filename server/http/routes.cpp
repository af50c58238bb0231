// Eigen (through the campaign headers) before httplib.h: see request_parsing.cpp.
#include "http/routes.hpp"

#include <httplib.h>

#include <memory>

#include "http/analysis_view.hpp"
#include "http/errors.hpp"
#include "http/event_stream.hpp"
#include "http/guarded_server.hpp"
#include "http/openapi.hpp"
#include "http/request_parsing.hpp"
#include "http/views.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::http {
namespace {

// The handlers, one per route, in the order of the table below.
struct Api {
  campaign::Services& s;
  const backends::Registry& backends;
  ApiInfo info;

  void health(Call& c) {
    json methods = json::array();
    for (const auto& m : engine::method_names()) methods.push_back(m);
    send_json(c.res, 200,
              json{{"status", "ok"},
                   {"version", "0.1.0"},
                   {"tls", info.tls},
                   {"methods", methods},
                   {"backends", backends.names()}});
  }
  void openapi(Call& c) { c.res.set_content(openapi_document(), kJsonType); }
  void me(Call& c) { send_json(c.res, 200, expert_view(c.caller)); }
  void methods(Call& c) {
    json a = json::array();
    for (const auto& m : engine::method_names())
      a.push_back(json{{"name", m}, {"uses_costs", engine::uses_costs(m)}});
    send_json(c.res, 200, json{{"methods", a}, {"default_options", engine::options_to_json({})}});
  }
  void list_backends(Call& c) { send_json(c.res, 200, backends_view(backends)); }

  void list_experts(Call& c) {
    json a = json::array();
    for (const auto& e : s.experts.list()) a.push_back(expert_view(e));
    send_json(c.res, 200, json{{"experts", a}});
  }
  void create_expert(Call& c) {
    send_json(c.res, 201,
              new_token_view(s.experts.create(parse_expert_spec(parse_body(c.req, false)))));
  }
  void issue_token(Call& c) {
    require_no_fields(c.req, "tokens");
    send_json(c.res, 201, new_token_view(s.experts.issue_token(c.id())));
  }
  void list_tokens(Call& c) {
    json a = json::array();
    for (const auto& t : s.experts.tokens(c.caller, c.id())) a.push_back(token_view(t));
    send_json(c.res, 200, json{{"tokens", a}});
  }
  void revoke_token(Call& c) {
    require_no_fields(c.req, ":revoke");
    send_json(c.res, 200, token_view(s.experts.revoke(c.caller, c.id())));
  }

  void list_campaigns(Call& c) {
    send_json(c.res, 200, campaign_list_view(s.campaigns.list(c.caller)));
  }
  void create_campaign(Call& c) {
    const auto spec = parse_campaign_spec(parse_body(c.req, false));
    send_json(c.res, 201, campaign_view(s.campaigns.create(c.caller, spec)));
  }
  void get_campaign(Call& c) {
    send_json(c.res, 200, campaign_view(s.campaigns.get(c.caller, c.id())));
  }
  void set_remote(Call& c) {
    const auto settings = parse_remote_settings(parse_body(c.req, false));
    send_json(c.res, 200, campaign_view(s.campaigns.set_remote(c.caller, c.id(), settings)));
  }
  void set_status(Call& c, const char* verb, const char* status) {
    require_no_fields(c.req, verb);
    send_json(c.res, 200, campaign_view(s.campaigns.set_status(c.caller, c.id(), status)));
  }
  void next_duel(Call& c) {
    require_no_fields(c.req, "duels:next");
    const int wait_s = int_param(c.req, "wait", 0, 0, 60);
    const bool traj = bool_param(c.req, "trajectories", true);
    const auto n = s.duels.next_wait(c.caller, c.id(), wait_s * 1000);
    if (n.status == "ready") {
      c.res.status = 200;
      c.res.set_content("{\"status\":\"ready\",\"duel\":" +
                            duel_text(s.duels.get(c.caller, *n.duel_id, traj), traj) + "}",
                        kJsonType);
    } else if (n.status == "preparing" || n.status == "waiting") {
      c.res.set_header("Retry-After", "1");
      send_json(c.res, 202, json{{"status", n.status}, {"duel", nullptr}});
    } else {  // completed, paused, closed
      send_json(c.res, 200, json{{"status", n.status}, {"duel", nullptr}});
    }
  }
  void list_duels(Call& c) {
    json a = json::array();
    for (const auto& d : s.duels.list(c.caller, c.id())) a.push_back(duel_view(d));
    send_json(c.res, 200, json{{"duels", a}});
  }
  void list_votes(Call& c) {
    json a = json::array();
    for (const auto& v : s.votes.list(c.caller, c.id())) {
      json o = vote_view(v.vote);
      if (v.vote.kind == "vote") o["primary"] = v.primary;  // the model page's vote log shows it
      a.push_back(std::move(o));
    }
    send_json(c.res, 200, json{{"votes", a}});
  }
  void list_experiments(Call& c) {
    json a = json::array();
    for (const auto& e : s.experiments.list(c.caller, c.id())) a.push_back(experiment_view(e));
    send_json(c.res, 200, json{{"experiments", a}});
  }
  void history(Call& c) {
    send_json(c.res, 200, history_view(s.insight.history(c.caller, c.id())));
  }
  void model(Call& c) {
    const auto q = parse_model_query(c.req);
    send_json(c.res, 200, model_view(c.id(), s.insight.model(c.caller, c.id(), q)));
  }
  void simulate_recommended(Call& c) {
    require_no_fields(c.req, "recommended:simulate");
    send_json(c.res, 200, simulated_push_view(s.insight.simulate_recommended(c.caller, c.id())));
  }
  void agreement(Call& c) {
    send_json(c.res, 200, agreement_view(s.votes.agreement(c.caller, c.id())));
  }
  void analysis(Call& c) {
    const auto q = parse_analysis_query(c.req);
    const auto place = place_for_analysis(c, q, info.analysis_runs,
                                          "an analysis of yours, or two in all, is being "
                                          "computed; retry when it ends");
    try {
      send_json(c.res, 200,
                analysis_view(s.analyses.analyse(c.caller, c.id(), q, watch(c, "analysis"))));
    } catch (const analysis::Stopped&) {
      client_left(c);
    }
  }
  void analysis_bo(Call& c) {
    const auto [q, settings] = parse_bo_body(parse_body(c.req, true));
    const auto place = place_for_analysis(
        c, q, info.bo_runs,
        "an analysis:bo run of yours, or two in all, is going; retry when it ends");
    try {
      const auto r = s.analyses.bo(c.caller, c.id(), q, settings, watch(c, "bo"));
      send_json(c.res, 200, analysis_view(r.analysis, r.push));
    } catch (const analysis::Stopped&) {
      client_left(c);
    }
  }
  // A place among the analyses going at once (one of an expert, two in all), held until the
  // answer is sent; else 429. A caller refused or a request bad is told so first (403, 404, 400).
  std::shared_ptr<void> place_for_analysis(Call& c, const analysis::AnalysisRequest& q,
                                           PerExpertCaps* caps, const char* refused) {
    s.analyses.check(c.caller, c.id(), q);
    auto place = caps->try_acquire(c.caller.id);
    if (!place) throw ApiError(429, "too_many_runs", refused);
    return place;
  }
  // An analysis stops once its client has left, and tells each step as an `analysis-progress`
  // event of the campaign, about its caller, so their page can say how far the run is.
  analysis::Watch watch(Call& c, const char* run) {
    return {client_gone, [&events = s.ctx.events, id = c.id(), expert = c.caller.id,
                          run](const analysis::Step& step) {
              events.publish(id, "analysis-progress",
                             json{{"run", run},
                                  {"expert_id", expert},
                                  {"stage", step.stage},
                                  {"step", step.index},
                                  {"steps", step.count}},
                             campaign::EventScope{.expert = expert, .transient = true});
            }};
  }
  // The client left (a closed page, a cancelled fetch) during an analysis: nobody reads the
  // answer, so the run stopped and freed its place. 499 as nginx logs it; the access log names
  // the cause.
  static void client_left(Call& c) {
    if (ConnectionState* conn = current_connection()) conn->close_after = true;
    send_error(c.res, 499, "client_closed", "the client closed the connection; the run stopped");
  }
  void export_campaign(Call& c) {
    const std::string format = c.req.has_param("format") ? c.req.get_param_value("format") : "json";
    if (format != "csv" && format != "json")
      throw bad_request("format: json or csv, got '" + format + "'");
    const bool traj = format == "json" && bool_param(c.req, "trajectories", false);
    const auto data = s.insight.export_all(c.caller, c.id(), traj);
    if (format == "csv") {
      c.res.set_header("Content-Disposition", "attachment; filename=\"campaign-" +
                                                  std::to_string(c.id()) + "-votes.csv\"");
      c.res.set_content(export_csv(data), "text/csv");
    } else {
      send_json(c.res, 200, export_view(data));
    }
  }
  void events(Call& c) {
    s.campaigns.get(c.caller, c.id());  // 404 / 403 before the stream starts
    auto lease = info.streams->try_acquire(c.caller.id);
    if (!lease)
      throw ApiError(429, "too_many_streams",
                     "too many open event streams for this expert; close one first");
    stream_events(c, s.ctx.events, c.id(), std::move(lease),
                  [experts = &s.experts, campaigns = &s.campaigns, token = c.token, id = c.id()] {
                    // Revoked, or no longer allowed to see the campaign: no more events.
                    const auto caller = experts->authenticate(token);
                    return caller && campaigns->visible(*caller, id);
                  });
  }

  void robot_state(Call& c) {
    send_json(c.res, 200, cell_state_view(s.cell.state(c.caller, c.id())));
  }
  void robot_abort(Call& c) {
    require_no_fields(c.req, "robot:abort");
    send_json(c.res, 200, cell_state_view(s.cell.abort(c.caller, c.id())));
  }
  void robot_confirm_reset(Call& c) {
    require_no_fields(c.req, "robot:confirm-reset");
    send_json(c.res, 200, cell_state_view(s.cell.confirm_reset(c.caller, c.id())));
  }

  void get_duel(Call& c) {
    const bool traj = bool_param(c.req, "trajectories", true);
    c.res.status = 200;
    c.res.set_content(duel_text(s.duels.get(c.caller, c.id(), traj), traj), kJsonType);
  }
  void vote(Call& c) {
    auto [v, created] = s.votes.vote(c.caller, c.id(), parse_vote(parse_body(c.req, false)));
    send_json(c.res, created ? 201 : 200, vote_view(v));
  }
  void skip(Call& c) {
    require_no_fields(c.req, ":skip");
    s.duels.skip(c.caller, c.id());
    send_json(c.res, 200, json{{"duel_id", c.id()}, {"skipped", true}});
  }
  void undo(Call& c) { send_json(c.res, 200, vote_view(s.votes.undo(c.caller, c.id()))); }
  void restore(Call& c) {
    require_no_fields(c.req, ":restore");
    send_json(c.res, 200, vote_view(s.votes.restore(c.caller, c.id())));
  }
  void get_experiment(Call& c) {
    const bool traj = bool_param(c.req, "trajectory", true);
    send_json(c.res, 200, experiment_view(s.experiments.get(c.caller, c.id(), traj)));
  }
  void claim(Call& c) {
    require_no_fields(c.req, ":claim");
    send_json(c.res, 200, experiment_view(s.experiments.claim(c.caller, c.id())));
  }
  void report(Call& c) {
    const auto r = parse_report(parse_body(c.req, false));
    send_json(c.res, 200, experiment_view(s.experiments.report(c.caller, c.id(), r)));
  }
  void fail(Call& c) {
    const auto f = parse_failure(parse_body(c.req, false));
    send_json(c.res, 200, experiment_view(s.experiments.fail(c.caller, c.id(), f)));
  }
};

}  // namespace

void install_routes(Router& r, campaign::Services& services, const backends::Registry& backends,
                    ApiInfo info) {
  auto api = std::make_shared<Api>(Api{services, backends, info});
  auto h = [api](void (Api::*f)(Call&)) { return [api, f](Call& c) { ((*api).*f)(c); }; };
  auto status = [api](const char* verb, const char* st) {
    return [api, verb, st](Call& c) { api->set_status(c, verb, st); };
  };
  using A = Access;
  const std::string v1 = "/api/v1";
  // method   path                                         who              handler
  r.add("GET", v1 + "/health", A::public_route, h(&Api::health));
  r.add("GET", v1 + "/openapi.json", A::public_route, h(&Api::openapi));
  r.add("GET", v1 + "/me", A::any_expert, h(&Api::me));
  r.add("GET", v1 + "/methods", A::any_expert, h(&Api::methods));
  r.add("GET", v1 + "/backends", A::any_expert, h(&Api::list_backends));

  r.add("GET", v1 + "/experts", A::admin, h(&Api::list_experts));
  r.add("POST", v1 + "/experts", A::admin, h(&Api::create_expert));
  r.add("POST", v1 + "/experts/{id}/tokens", A::admin, h(&Api::issue_token));
  r.add("GET", v1 + "/experts/{id}/tokens", A::any_expert, h(&Api::list_tokens));
  r.add("POST", v1 + "/tokens/{id}:revoke", A::any_expert, h(&Api::revoke_token));

  r.add("GET", v1 + "/campaigns", A::any_expert, h(&Api::list_campaigns));
  r.add("POST", v1 + "/campaigns", A::staff, h(&Api::create_campaign));
  r.add("GET", v1 + "/campaigns/{id}", A::any_expert, h(&Api::get_campaign));
  r.add("POST", v1 + "/campaigns/{id}:remote", A::staff, h(&Api::set_remote));
  r.add("POST", v1 + "/campaigns/{id}:pause", A::staff, status(":pause", "paused"));
  r.add("POST", v1 + "/campaigns/{id}:resume", A::staff, status(":resume", "active"));
  r.add("POST", v1 + "/campaigns/{id}:close", A::staff, status(":close", "closed"));
  r.add("POST", v1 + "/campaigns/{id}/duels:next", A::any_expert, h(&Api::next_duel));
  r.add("GET", v1 + "/campaigns/{id}/duels", A::any_expert, h(&Api::list_duels));
  r.add("GET", v1 + "/campaigns/{id}/votes", A::any_expert, h(&Api::list_votes));
  r.add("GET", v1 + "/campaigns/{id}/experiments", A::any_expert, h(&Api::list_experiments));
  r.add("GET", v1 + "/campaigns/{id}/history", A::any_expert, h(&Api::history));
  r.add("GET", v1 + "/campaigns/{id}/model", A::any_expert, h(&Api::model));
  r.add("POST", v1 + "/campaigns/{id}/recommended:simulate", A::any_expert,
        h(&Api::simulate_recommended));
  r.add("GET", v1 + "/campaigns/{id}/agreement", A::staff, h(&Api::agreement));
  r.add("GET", v1 + "/campaigns/{id}/analysis", A::staff, h(&Api::analysis));
  r.add("POST", v1 + "/campaigns/{id}/analysis:bo", A::staff, h(&Api::analysis_bo));
  r.add("GET", v1 + "/campaigns/{id}/export", A::any_expert, h(&Api::export_campaign));
  r.add("GET", v1 + "/campaigns/{id}/events", A::any_expert, h(&Api::events));
  r.add("GET", v1 + "/campaigns/{id}/robot", A::any_expert, h(&Api::robot_state));
  r.add("POST", v1 + "/campaigns/{id}/robot:abort", A::staff, h(&Api::robot_abort));
  r.add("POST", v1 + "/campaigns/{id}/robot:confirm-reset", A::staff, h(&Api::robot_confirm_reset));

  r.add("GET", v1 + "/duels/{id}", A::any_expert, h(&Api::get_duel));
  r.add("POST", v1 + "/duels/{id}/vote", A::any_expert, h(&Api::vote));
  r.add("POST", v1 + "/duels/{id}:skip", A::any_expert, h(&Api::skip));
  r.add("DELETE", v1 + "/votes/{id}", A::any_expert, h(&Api::undo));
  r.add("POST", v1 + "/votes/{id}:restore", A::any_expert, h(&Api::restore));
  r.add("GET", v1 + "/experiments/{id}", A::any_expert, h(&Api::get_experiment));
  r.add("POST", v1 + "/experiments/{id}:claim", A::staff, h(&Api::claim));
  r.add("POST", v1 + "/experiments/{id}:report", A::staff, h(&Api::report));
  r.add("POST", v1 + "/experiments/{id}:fail", A::staff, h(&Api::fail));
}

}  // namespace prefpush::http
