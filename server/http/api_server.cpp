#include "http/api_server.hpp"

#include <httplib.h>

#include <functional>
#include <regex>

#include "http/access_log.hpp"
#include "http/bearer.hpp"
#include "http/errors.hpp"
#include "http/guarded_server.hpp"
#include "http/openapi.hpp"
#include "http/protocol.hpp"
#include "http/static_files.hpp"
#include "optimizer.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::http {
namespace {

using nlohmann::json;
using store::ExpertRow;

struct Ctx {
  ExpertRow caller;
  std::vector<std::int64_t> ids;  // the {id} parts of the path, in order
};
using Handler = std::function<void(const httplib::Request&, httplib::Response&, const Ctx&)>;

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& code,
                const std::string& message) {
  send_json(res, status, json{{"error", {{"code", code}, {"message", message}}}});
}

// "/api/v1/duels/{id}/vote" -> "/api/v1/duels/(\d+)/vote" (regex specials escaped).
std::string to_regex(const std::string& tmpl) {
  std::string out;
  for (std::size_t i = 0; i < tmpl.size(); ++i) {
    if (tmpl.compare(i, 4, "{id}") == 0) {
      out += "(\\d{1,18})";
      i += 3;
      continue;
    }
    const char ch = tmpl[i];
    if (std::string(".^$|()[]*+?\\{}").find(ch) != std::string::npos) out += '\\';
    out += ch;
  }
  return out;
}

json parse_body(const httplib::Request& req, bool optional) {
  if (req.body.empty()) {
    if (optional) return json::object();
    throw ApiError(400, "invalid_json", "request body: a JSON object is required");
  }
  json j;
  try {
    j = json::parse(req.body);
  } catch (const json::parse_error& e) {
    throw ApiError(400, "invalid_json", std::string("request body is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw ApiError(400, "invalid_json", "request body: must be a JSON object");
  return j;
}

int int_param(const httplib::Request& req, const char* key, int def, int lo, int hi) {
  if (!req.has_param(key)) return def;
  const std::string v = req.get_param_value(key);
  try {
    std::size_t used = 0;
    const long x = std::stol(v, &used);
    if (used != v.size() || x < lo || x > hi) throw std::out_of_range(v);
    return static_cast<int>(x);
  } catch (const std::exception&) {
    throw bad_request(std::string(key) + ": must be an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got '" + v + "'");
  }
}

bool bool_param(const httplib::Request& req, const char* key, bool def) {
  if (!req.has_param(key)) return def;
  const std::string v = req.get_param_value(key);
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  throw bad_request(std::string(key) + ": must be true or false, got '" + v + "'");
}

}  // namespace

ApiServer::ApiServer(ServerConfig config) : config_(std::move(config)) {
  store_ = std::make_unique<store::Store>(config_.db_path);
  campaign::ServiceConfig sc;
  sc.worker_threads = config_.worker_threads;
  sc.backends = config_.backends;
  sc.backend_names = config_.backend_names;
  service_ = std::make_unique<campaign::Service>(*store_, events_, sc);
  if (config_.tls_cert.has_value() != config_.tls_key.has_value())
    throw std::invalid_argument("TLS needs both a certificate and a key");
  http_ =
      make_guarded_server(config_.limits, config_.http_threads, config_.tls_cert, config_.tls_key);
  if (!http_)
    throw std::runtime_error("TLS: cannot load certificate '" + *config_.tls_cert + "' / key '" +
                             *config_.tls_key + "'");
  http_->set_payload_max_length(config_.max_body_bytes);
  http_->set_keep_alive_max_count(100000);
  http_->set_tcp_nodelay(true);
  if (config_.web_dir) static_files_ = std::make_shared<StaticFiles>(*config_.web_dir);
  if (config_.access_log) {
    access_log_ = std::make_shared<AccessLog>(*config_.access_log);
    http_->set_logger(
        [log = access_log_](const auto& req, const auto& res) { log->write(req, res); });
  }
  http_->set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        send_error(res, 500, "internal", "internal error");
      });
  install_routes();
  RouteTable table;
  for (const auto& r : routes_) table.emplace_back(r.method, r.path);
  install_protocol_handlers(*http_, std::move(table));
  if (static_files_)  // after the API routes: httplib tries GET routes in order
    http_->Get("/.*", [files = static_files_](const auto& req, auto& res) {
      if (!files->serve(req, res)) res.status = 404;
    });
  service_->resume_all();
}

ApiServer::~ApiServer() {
  stop();
}

int ApiServer::bind() {
  port_ = config_.port == 0 ? http_->bind_to_any_port(config_.host)
                            : (http_->bind_to_port(config_.host, config_.port) ? config_.port : -1);
  if (port_ < 0)
    throw std::runtime_error("cannot listen on " + config_.host + ":" +
                             std::to_string(config_.port));
  raise_listen_backlog(*http_, config_.limits.listen_backlog);
  return port_;
}

void ApiServer::listen() {
  http_->listen_after_bind();
}

void ApiServer::start() {
  if (port_ == 0) bind();
  thread_ = std::thread([this] { listen(); });
  while (!http_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void ApiServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  events_.shutdown();  // releases SSE streams and long polls
  http_->stop();
  if (thread_.joinable()) thread_.join();
  service_->stop();
}

void ApiServer::install_routes() {
  campaign::Service& svc = *service_;
  auto add = [this, &svc](const std::string& method, const std::string& tmpl, bool auth,
                          std::vector<std::string> roles, Handler h) {
    routes_.push_back(RouteInfo{method, tmpl});
    auto wrapped = [&svc, auth, roles, h, tmpl](const httplib::Request& req,
                                                httplib::Response& res) {
      try {
        Ctx ctx;
        for (std::size_t i = 1; i < req.matches.size(); ++i) {
          try {
            ctx.ids.push_back(std::stoll(req.matches[i].str()));
          } catch (const std::exception&) {
            throw not_found("no such resource");
          }
        }
        if (auth) {
          std::string token = bearer_token(req.get_header_value("Authorization")).value_or("");
          // EventSource cannot set headers: the event stream also takes ?access_token=.
          if (token.empty() && tmpl.size() > 7 && tmpl.substr(tmpl.size() - 7) == "/events")
            token = req.get_param_value("access_token");
          if (token.empty()) throw unauthorized("missing bearer token (Authorization: Bearer ...)");
          auto e = svc.authenticate(token);
          if (!e) throw unauthorized("invalid or revoked token");
          if (!roles.empty() && std::find(roles.begin(), roles.end(), e->role) == roles.end())
            throw forbidden("role '" + e->role + "' may not call " + req.method + " " + tmpl);
          ctx.caller = *e;
          request_trace().expert_id = e->id;
        }
        h(req, res, ctx);
      } catch (const ApiError& e) {
        send_error(res, e.status(), e.code(), e.what());
      } catch (const std::invalid_argument& e) {
        send_error(res, 400, "invalid_argument", e.what());
      } catch (const json::exception& e) {
        send_error(res, 400, "invalid_argument", e.what());
      } catch (const std::exception& e) {
        send_error(res, 500, "internal", e.what());  // the access log keeps the cause
      }
    };
    const std::string re = to_regex(tmpl);
    if (method == "GET") http_->Get(re, wrapped);
    if (method == "POST") http_->Post(re, wrapped);
    if (method == "DELETE") http_->Delete(re, wrapped);
  };
  const std::vector<std::string> any, admin{"admin"}, staff{"admin", "expert"};

  add("GET", "/api/v1/health", false, any, [this](const auto&, auto& res, const Ctx&) {
    json methods = json::array();
    for (const auto& m : engine::method_names()) methods.push_back(m);
    send_json(res, 200,
              json{{"status", "ok"},
                   {"version", "0.1.0"},
                   {"tls", tls()},
                   {"methods", methods},
                   {"backends", service_->backend_names()}});
  });
  add("GET", "/api/v1/openapi.json", false, any, [](const auto&, auto& res, const Ctx&) {
    res.set_content(openapi_document(), "application/json");
  });
  add("GET", "/api/v1/me", true, any, [](const auto&, auto& res, const Ctx& c) {
    send_json(res, 200, campaign::Service::expert_view(c.caller));
  });
  add("GET", "/api/v1/methods", true, any, [](const auto&, auto& res, const Ctx&) {
    json a = json::array();
    for (const auto& m : engine::method_names())
      a.push_back(json{{"name", m}, {"uses_costs", engine::uses_costs(m)}});
    send_json(res, 200, json{{"methods", a}, {"default_options", engine::options_to_json({})}});
  });

  // experts
  add("GET", "/api/v1/experts", true, admin,
      [&svc](const auto&, auto& res, const Ctx&) { send_json(res, 200, svc.experts_view()); });
  add("POST", "/api/v1/experts", true, admin, [&svc](const auto& req, auto& res, const Ctx&) {
    const auto t = svc.create_expert(parse_body(req, false));
    send_json(res, 201,
              json{{"expert", campaign::Service::expert_view(t.expert)}, {"token", t.token}});
  });
  add("POST", "/api/v1/experts/{id}/tokens", true, admin,
      [&svc](const auto&, auto& res, const Ctx& c) {
        const auto t = svc.create_token(c.ids[0]);
        send_json(res, 201,
                  json{{"expert", campaign::Service::expert_view(t.expert)}, {"token", t.token}});
      });

  // campaigns
  add("GET", "/api/v1/campaigns", true, any, [&svc](const auto&, auto& res, const Ctx& c) {
    send_json(res, 200, svc.campaigns_view(c.caller));
  });
  add("POST", "/api/v1/campaigns", true, staff, [&svc](const auto& req, auto& res, const Ctx& c) {
    send_json(res, 201, svc.create_campaign(c.caller, parse_body(req, false)));
  });
  add("GET", "/api/v1/campaigns/{id}", true, any, [&svc](const auto&, auto& res, const Ctx& c) {
    send_json(res, 200, svc.campaign_view(c.caller, c.ids[0]));
  });
  add("POST", "/api/v1/campaigns/{id}:remote", true, staff,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        send_json(res, 200, svc.set_remote(c.caller, c.ids[0], parse_body(req, false)));
      });
  add("POST", "/api/v1/campaigns/{id}/duels:next", true, any,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        const json body = parse_body(req, true);
        if (!body.empty()) throw bad_request("body: duels:next takes no fields");
        const int wait_s = int_param(req, "wait", 0, 0, 60);
        const bool traj = bool_param(req, "trajectories", true);
        const auto n = svc.next_duel_wait(c.caller, c.ids[0], wait_s * 1000);
        if (n.status == "ready") {
          res.status = 200;
          res.set_content(
              "{\"status\":\"ready\",\"duel\":" + svc.duel_text(c.caller, *n.duel_id, traj) + "}",
              "application/json");
        } else if (n.status == "completed") {
          send_json(res, 200, json{{"status", "completed"}, {"duel", nullptr}});
        } else {
          res.set_header("Retry-After", "1");
          send_json(res, 202, json{{"status", n.status}, {"duel", nullptr}});
        }
      });
  add("GET", "/api/v1/campaigns/{id}/duels", true, any,
      [&svc](const auto&, auto& res, const Ctx& c) {
        send_json(res, 200, svc.duels_view(c.caller, c.ids[0]));
      });
  add("GET", "/api/v1/campaigns/{id}/votes", true, any,
      [&svc](const auto&, auto& res, const Ctx& c) {
        send_json(res, 200, svc.votes_view(c.caller, c.ids[0]));
      });
  add("GET", "/api/v1/campaigns/{id}/experiments", true, any,
      [&svc](const auto&, auto& res, const Ctx& c) {
        send_json(res, 200, svc.experiments_view(c.caller, c.ids[0]));
      });
  add("GET", "/api/v1/campaigns/{id}/history", true, any,
      [&svc](const auto&, auto& res, const Ctx& c) {
        send_json(res, 200, svc.history_view(c.caller, c.ids[0]));
      });
  add("GET", "/api/v1/campaigns/{id}/model", true, any,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        if (!req.has_param("vary"))
          throw bad_request("vary: required (one or two parameter names)");
        std::optional<std::string> at;
        if (req.has_param("at")) at = req.get_param_value("at");
        const int n = int_param(req, "n", 41, 2, 400);
        send_json(res, 200, svc.model_view(c.caller, c.ids[0], req.get_param_value("vary"), n, at));
      });
  add("GET", "/api/v1/campaigns/{id}/export", true, any,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
        if (format == "csv") {
          res.set_header("Content-Disposition", "attachment; filename=\"campaign-" +
                                                    std::to_string(c.ids[0]) + "-votes.csv\"");
          res.set_content(svc.export_csv(c.caller, c.ids[0]), "text/csv");
        } else if (format == "json") {
          send_json(res, 200,
                    svc.export_view(c.caller, c.ids[0], bool_param(req, "trajectories", false)));
        } else {
          throw bad_request("format: json or csv, got '" + format + "'");
        }
      });
  add("GET", "/api/v1/campaigns/{id}/events", true, any,
      [this, &svc](const auto& req, auto& res, const Ctx& c) {
        svc.check_campaign_access(c.caller, c.ids[0]);
        auto lease = streams_.try_acquire(c.caller.id);
        if (!lease)
          throw ApiError(429, "too_many_streams",
                         "too many open event streams for this expert; close one first");
        auto last = std::make_shared<std::uint64_t>(svc.events().last_id());
        const std::string hdr = req.get_header_value("Last-Event-ID");
        if (!hdr.empty()) {
          try {
            *last = std::stoull(hdr);
          } catch (const std::exception&) {
            throw bad_request("Last-Event-ID: must be an event id");
          }
        }
        const std::int64_t id = c.ids[0];
        campaign::EventHub* hub = &svc.events();
        res.set_header("Cache-Control", "no-cache");
        res.set_header("X-Accel-Buffering", "no");  // nginx: do not buffer the stream
        res.set_chunked_content_provider(
            "text/event-stream", [hub, id, last, lease](size_t offset, httplib::DataSink& sink) {
              if (offset == 0) {
                const std::string hello = "retry: 2000\n: connected\n\n";
                if (!sink.write(hello.data(), hello.size())) return false;
              }
              if (!sink.is_writable() || hub->is_shut_down()) return false;
              const auto events = hub->wait(id, *last, std::chrono::seconds(15));
              if (hub->is_shut_down()) {
                sink.done();
                return true;
              }
              std::string out = events.empty() ? std::string(": keep-alive\n\n") : std::string();
              for (const auto& e : events) {
                out += "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data +
                       "\n\n";
                *last = e.id;
              }
              return sink.write(out.data(), out.size());
            });
      });

  // duels, votes, experiments
  add("GET", "/api/v1/duels/{id}", true, any, [&svc](const auto& req, auto& res, const Ctx& c) {
    res.status = 200;
    res.set_content(svc.duel_text(c.caller, c.ids[0], bool_param(req, "trajectories", true)),
                    "application/json");
  });
  add("POST", "/api/v1/duels/{id}/vote", true, any,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        auto [vote, created] = svc.vote(c.caller, c.ids[0], parse_body(req, false));
        send_json(res, created ? 201 : 200, vote);
      });
  add("DELETE", "/api/v1/votes/{id}", true, any, [&svc](const auto&, auto& res, const Ctx& c) {
    send_json(res, 200, svc.undo_vote(c.caller, c.ids[0]));
  });
  add("POST", "/api/v1/votes/{id}:restore", true, any,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        const json body = parse_body(req, true);
        if (!body.empty()) throw bad_request("body: :restore takes no fields");
        send_json(res, 200, svc.restore_vote(c.caller, c.ids[0]));
      });
  add("GET", "/api/v1/experiments/{id}", true, any,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        send_json(res, 200,
                  svc.experiment_view(c.caller, c.ids[0], bool_param(req, "trajectory", true)));
      });
  add("POST", "/api/v1/experiments/{id}:claim", true, staff,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        if (!parse_body(req, true).empty()) throw bad_request("body: :claim takes no fields");
        send_json(res, 200, svc.claim_experiment(c.caller, c.ids[0]));
      });
  add("POST", "/api/v1/experiments/{id}:report", true, staff,
      [&svc](const auto& req, auto& res, const Ctx& c) {
        send_json(res, 200, svc.report_experiment(c.caller, c.ids[0], parse_body(req, false)));
      });
}

}  // namespace prefpush::http
