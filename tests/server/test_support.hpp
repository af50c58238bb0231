#pragma once
// In-process server fixture for the HTTP tests: a temporary database, a deterministic fake
// "sim" backend (a few trajectory samples, cost terms from tau), the admin token, and JSON calls.
// Eigen (through the server headers) before httplib.h: glibc's <resolv.h>, which httplib
// includes, defines a macro _res that breaks Eigen's headers.
#include "app.hpp"
#include "backends/none_backend.hpp"
#include "backends/sim_backend_entry.hpp"

#include <httplib.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace prefpush::test {

using nlohmann::json;

class FakeBackend : public hw::Backend {
 public:
  std::string name() const override { return "sim"; }
  hw::Episode run(const hw::Tau& tau, std::uint64_t seed) override {
    hw::Episode e;
    e.tau = tau;
    e.status = hw::EpisodeStatus::success;
    e.steps = 3;
    e.cost = {tau[0] + tau[1], tau[2] * tau[2], tau[3] + static_cast<double>(seed % 7) * 1e-3};
    for (int i = 0; i < 3; ++i)
      e.trajectory.push_back({0.1 * i, 0.0, 10.0 * i, 0.0, 0.0, 1.0, 2.0});
    return e;
  }
};

// "sim" runs the fake backend; "none" as in a real server.
inline backends::Registry fake_registry() {
  backends::Registry r;
  r.add(std::make_unique<backends::SimBackendEntry>(std::make_unique<FakeBackend>()));
  r.add(std::make_unique<backends::NoneBackend>());
  return r;
}

inline AppConfig config(const std::string& db) {
  AppConfig cfg;
  cfg.db_path = db;
  cfg.http.port = 0;
  cfg.http.http_threads = 48;
  cfg.http.max_body_bytes = 1u << 20;
  return cfg;
}

inline std::string temp_dir() {
  static std::mt19937_64 rng{std::random_device{}()};
  auto p = std::filesystem::temp_directory_path() /
           ("prefpush-test-" + std::to_string(::getpid()) + "-" + std::to_string(rng()));
  std::filesystem::create_directories(p);
  return p.string();
}

struct Reply {
  int status = 0;
  json body;
  std::string text;
};

class Client {
 public:
  Client(const std::string& host, int port) : cli_(host, port) {
    cli_.set_read_timeout(120, 0);
    cli_.set_connection_timeout(5, 0);
  }
  Reply call(const std::string& method, const std::string& path, const std::string& token,
             const std::string& body = "") {
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    httplib::Result r = method == "GET" ? cli_.Get(path.c_str(), h)
                        : method == "DELETE"
                            ? cli_.Delete(path.c_str(), h, body, "application/json")
                            : cli_.Post(path.c_str(), h, body, "application/json");
    Reply out;
    if (!r) {
      out.status = -1;
      return out;
    }
    out.status = r->status;
    out.text = r->body;
    out.body = json::parse(r->body, nullptr, false);
    record(method, path, out);
    return out;
  }
  Reply get(const std::string& p, const std::string& t) { return call("GET", p, t); }
  Reply post(const std::string& p, const std::string& t, const json& b) {
    return call("POST", p, t, b.dump());
  }
  httplib::Client& raw() { return cli_; }

 private:
  // With PREFPUSH_API_RECORD=FILE every answer is appended to FILE as a JSON line, for the
  // OpenAPI check (tests/web/openapi.test.mjs validates each against the document).
  static void record(const std::string& method, const std::string& path, const Reply& r) {
    static const char* file = std::getenv("PREFPUSH_API_RECORD");
    if (!file || !r.body.is_object()) return;
    static std::mutex m;
    std::lock_guard lk(m);
    std::ofstream(file, std::ios::app)
        << json{{"method", method}, {"path", path}, {"status", r.status}, {"body", r.body}}.dump()
        << "\n";
  }

  httplib::Client cli_;
};

// Backend none: a vote waits for both reports. Reports the pending sides of `duel` (cost = sum of
// squares of x) and puts the reported experiments into it.
inline void report_pending(Client& c, const std::string& token, json& duel) {
  for (const char* side : {"a", "b"}) {
    json& e = duel[side];
    if (e["status"] != "pending") continue;
    double cost = 0;
    for (const auto& v : e["x"]) cost += v.get<double>() * v.get<double>();
    const std::string path = "/api/v1/experiments/" + std::to_string(e["id"].get<std::int64_t>());
    auto rep = c.post(path + ":report", token, {{"cost", cost}});
    // 409: another client reported this shared push meanwhile (reports are final).
    if (rep.status == 409) rep = c.get(path + "?trajectory=false", token);
    EXPECT_EQ(rep.status, 200) << rep.text;
    EXPECT_EQ(rep.body["status"], "reported") << rep.text;
    e = rep.body;
  }
}

// Every row of every table, as text: "the database is unchanged" means this is equal.
inline std::string db_snapshot(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  std::string out;
  for (const char* t : {"experts", "tokens", "campaigns", "experiments", "duels", "assignments",
                        "votes", "expert_models", "schema_migrations"}) {
    sqlite3_stmt* s = nullptr;
    const std::string sql = std::string("SELECT * FROM ") + t + " ORDER BY rowid";
    sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr);
    out += std::string("#") + t + "\n";
    while (s && sqlite3_step(s) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const unsigned char* v = sqlite3_column_text(s, c);
        out += v ? reinterpret_cast<const char*>(v) : "NULL";
        out += "|";
      }
      out += "\n";
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return out;
}

struct TestServer {
  std::string dir;
  std::string db;
  std::unique_ptr<App> server;
  std::string admin;
  int port = 0;

  std::function<void(AppConfig&)> tweak;  // changes the config before each start

  explicit TestServer(std::string existing_dir = "",
                      std::function<void(AppConfig&)> tweak_config = {})
      : tweak(std::move(tweak_config)) {
    dir = existing_dir.empty() ? temp_dir() : existing_dir;
    db = dir + "/test.db";
    start();
  }
  void start() {
    AppConfig cfg = config(db);
    if (tweak) tweak(cfg);
    server = std::make_unique<App>(cfg, fake_registry());
    if (auto t = server->services().experts.ensure_admin(std::nullopt)) admin = t->token;
    server->http().bind();
    server->http().start();
    port = server->http().port();
  }
  void restart() {
    server.reset();
    start();
  }
  ~TestServer() {
    server.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  Client client() { return Client("127.0.0.1", port); }
  void idle() { server->services().wait_idle(); }
};

inline void expect_error(const Reply& r, int status, const std::string& code = "") {
  EXPECT_EQ(r.status, status) << r.text;
  ASSERT_TRUE(r.body.is_object()) << r.text;
  ASSERT_TRUE(r.body.contains("error")) << r.text;
  EXPECT_TRUE(r.body["error"]["code"].is_string());
  EXPECT_TRUE(r.body["error"]["message"].is_string());
  if (!code.empty()) {
    EXPECT_EQ(r.body["error"]["code"], code) << r.text;
  }
}

inline json none_campaign(int budget = 4, int init = 2, std::uint64_t seed = 7) {
  return json{{"name", "quadratic"},
              {"backend", "none"},
              {"method", "random"},
              {"space", json::array({{{"name", "x"}, {"low", -1.0}, {"high", 1.0}, {"unit", "m"}},
                                     {{"name", "y"}, {"low", 0.0}, {"high", 2.0}}})},
              {"init_duels", init},
              {"budget", budget},
              {"seed", seed}};
}

// The REST API over a fresh in-process server, with shortcuts for the common calls.
class ApiFixture : public ::testing::Test {
 protected:
  TestServer srv;
  Client c = srv.client();

  std::string make_expert(const std::string& name, const std::string& role = "expert") {
    auto r = c.post("/api/v1/experts", srv.admin, {{"name", name}, {"role", role}});
    EXPECT_EQ(r.status, 201) << r.text;
    return r.body["token"];
  }
  std::int64_t make_campaign(const json& body, const std::string& token = "") {
    auto r = c.post("/api/v1/campaigns", token.empty() ? srv.admin : token, body);
    EXPECT_EQ(r.status, 201) << r.text;
    return r.body["id"];
  }
  // The caller's next duel. Backend none: votes wait for both reports, so the pending sides are
  // reported here (cost = sum of squares) unless `report` is false.
  json next(std::int64_t campaign, const std::string& token, bool traj = false,
            bool report = true) {
    auto r = c.call("POST",
                    "/api/v1/campaigns/" + std::to_string(campaign) + "/duels:next?wait=30" +
                        (traj ? "" : "&trajectories=false"),
                    token, "");
    EXPECT_TRUE(r.status == 200 || r.status == 202) << r.text;
    if (report && r.body["status"] == "ready") report_pending(c, srv.admin, r.body["duel"]);
    return r.body;
  }
  Reply vote(std::int64_t duel, const std::string& token, const std::string& outcome,
             const std::string& vote_id) {
    return c.post("/api/v1/duels/" + std::to_string(duel) + "/vote", token,
                  {{"outcome", outcome}, {"vote_id", vote_id}});
  }
};

}  // namespace prefpush::test
