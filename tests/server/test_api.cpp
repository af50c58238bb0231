// REST API v1 in process: every route, auth and roles, bad input (4xx JSON error, database
// unchanged), vote idempotency, undo/restore, the worker, remote pool voting, SSE, resume.
#include <gtest/gtest.h>

#include <sstream>

#include <atomic>
#include <functional>
#include <set>
#include <thread>

#include "http/openapi.hpp"
#include "optimizer.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::expect_error;
using test::json;
using test::none_campaign;
using test::Reply;

namespace {

class Api : public test::ApiFixture {
 protected:
  // The campaign's event stream as `headers` open it, read until `until` has come; `then` runs
  // once it is open.
  std::string events_until(std::int64_t campaign, const httplib::Headers& headers,
                           const std::string& until, const std::function<void()>& then) {
    std::atomic<bool> connected{false};
    std::string received;
    std::thread listener([&] {
      httplib::Client sse("127.0.0.1", srv.port);
      sse.set_read_timeout(30, 0);
      sse.Get(("/api/v1/campaigns/" + std::to_string(campaign) + "/events").c_str(), headers,
              [&](const char* data, size_t n) {
                received.append(data, n);
                connected = true;
                return received.find(until) == std::string::npos;
              });
    });
    while (!connected) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    then();
    listener.join();
    return received;
  }
};

}  // namespace

// ------------------------------------------------------------------ meta
TEST_F(Api, HealthAndOpenApiArePublic) {
  auto h = c.get("/api/v1/health", "");
  EXPECT_EQ(h.status, 200);
  EXPECT_EQ(h.body["status"], "ok");
  EXPECT_EQ(h.body["methods"].size(), engine::method_names().size());
  auto o = c.get("/api/v1/openapi.json", "");
  EXPECT_EQ(o.status, 200);
  EXPECT_EQ(o.body["openapi"].get<std::string>().substr(0, 2), "3.");
}

TEST_F(Api, EveryRegisteredRouteIsInTheOpenApiDocument) {
  const json doc = json::parse(http::openapi_document());
  ASSERT_FALSE(srv.server->http().routes().empty());
  std::set<std::string> registered;
  for (const auto& r : srv.server->http().routes()) {
    std::string m = r.method;
    for (auto& ch : m) ch = static_cast<char>(std::tolower(ch));
    ASSERT_TRUE(doc["paths"].contains(r.path)) << r.path << " is not documented";
    EXPECT_TRUE(doc["paths"][r.path].contains(m)) << r.method << " " << r.path << " not documented";
    registered.insert(m + " " + r.path);
  }
  // ...and the document promises nothing the server does not serve.
  for (auto p = doc["paths"].begin(); p != doc["paths"].end(); ++p)
    for (auto m = p.value().begin(); m != p.value().end(); ++m)
      EXPECT_TRUE(registered.count(m.key() + " " + p.key())) << m.key() << " " << p.key();
}

TEST_F(Api, MethodsListsTheEngineRegistry) {
  auto r = c.get("/api/v1/methods", srv.admin);
  ASSERT_EQ(r.status, 200);
  ASSERT_EQ(r.body["methods"].size(), engine::method_names().size());
  EXPECT_EQ(r.body["methods"][0]["name"], engine::method_names()[0]);
  EXPECT_TRUE(r.body["default_options"].contains("initial_random_duels"));
}

TEST_F(Api, UnknownRouteIsJson404) {
  expect_error(c.get("/api/v1/nothing", srv.admin), 404, "not_found");
}

// ------------------------------------------------------------------ auth and roles
TEST_F(Api, MissingOrWrongTokenIs401) {
  expect_error(c.get("/api/v1/campaigns", ""), 401, "unauthenticated");
  expect_error(c.get("/api/v1/campaigns", "pp_wrong"), 401, "unauthenticated");
  expect_error(c.get("/api/v1/me", srv.admin + "x"), 401);
}

TEST_F(Api, AdminCreatesExpertsWhoseTokensWork) {
  const auto tok = make_expert("alice");
  auto me = c.get("/api/v1/me", tok);
  ASSERT_EQ(me.status, 200);
  EXPECT_EQ(me.body["name"], "alice");
  EXPECT_EQ(me.body["role"], "expert");
  auto list = c.get("/api/v1/experts", srv.admin);
  EXPECT_EQ(list.body["experts"].size(), 2u);
  auto id = me.body["id"].get<int>();
  auto t2 = c.post("/api/v1/experts/" + std::to_string(id) + "/tokens", srv.admin, json::object());
  ASSERT_EQ(t2.status, 201);
  EXPECT_EQ(c.get("/api/v1/me", t2.body["token"]).body["name"], "alice");
  expect_error(c.post("/api/v1/experts", srv.admin, {{"name", "alice"}}), 409, "conflict");
  expect_error(c.post("/api/v1/experts/999/tokens", srv.admin, json::object()), 404);
}

TEST_F(Api, WrongRoleIs403) {
  const auto expert = make_expert("bob");
  const auto remote = make_expert("rita", "remote");
  expect_error(c.post("/api/v1/experts", expert, {{"name", "x"}}), 403, "permission_denied");
  expect_error(c.get("/api/v1/experts", expert), 403);
  expect_error(c.post("/api/v1/campaigns", remote, none_campaign()), 403);
  const auto id = make_campaign(none_campaign(), expert);  // experts may create campaigns
  expect_error(c.get("/api/v1/campaigns/" + std::to_string(id), remote), 403);
  expect_error(
      c.call("POST", "/api/v1/campaigns/" + std::to_string(id) + "/duels:next", remote, ""), 403);
  const auto listed = c.get("/api/v1/campaigns", remote);
  ASSERT_EQ(listed.status, 200) << listed.text;
  ASSERT_TRUE(listed.body["campaigns"].is_array());
  EXPECT_TRUE(listed.body["campaigns"].empty());
}

TEST_F(Api, ExpertsAreValidated) {
  const auto before = test::db_snapshot(srv.db);
  expect_error(c.post("/api/v1/experts", srv.admin, {{"name", "x"}, {"role", "god"}}), 400);
  expect_error(c.post("/api/v1/experts", srv.admin, {{"name", 3}}), 400);
  expect_error(c.post("/api/v1/experts", srv.admin, {{"name", "x"}, {"extra", 1}}), 400);
  expect_error(c.call("POST", "/api/v1/experts", srv.admin, "[1,2"), 400, "invalid_json");
  EXPECT_EQ(test::db_snapshot(srv.db), before);
}

// ------------------------------------------------------------------ campaigns
TEST_F(Api, CreateCampaignAndReadIt) {
  const auto id = make_campaign(none_campaign(5, 2, 11));
  auto r = c.get("/api/v1/campaigns/" + std::to_string(id), srv.admin);
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body["name"], "quadratic");
  EXPECT_EQ(r.body["space"][0]["unit"], "m");
  EXPECT_EQ(r.body["budget"], 5);
  EXPECT_EQ(r.body["init_duels"], 2);
  EXPECT_EQ(r.body["options"]["initial_random_duels"], 2);
  EXPECT_EQ(r.body["seed"], 11);
  EXPECT_EQ(r.body["status"], "active");
  EXPECT_EQ(c.get("/api/v1/campaigns", srv.admin).body["campaigns"].size(), 1u);
  expect_error(c.get("/api/v1/campaigns/999", srv.admin), 404, "not_found");
}

TEST_F(Api, SimCampaignDefaultsToTheTauBox) {
  const auto id = make_campaign({{"name", "sim"}, {"budget", 2}, {"init_duels", 1}});
  auto r = c.get("/api/v1/campaigns/" + std::to_string(id), srv.admin);
  EXPECT_EQ(r.body["backend"], "sim");
  ASSERT_EQ(r.body["space"].size(), 4u);
  EXPECT_EQ(r.body["space"][2]["name"], "tau_theta");
  EXPECT_DOUBLE_EQ(r.body["cost_weights"]["a1"].get<double>(), 0.1);
}

TEST_F(Api, BadCampaignsAre400AndStoreNothing) {
  make_campaign(none_campaign());
  srv.idle();
  const auto before = test::db_snapshot(srv.db);
  auto bad = [&](json b) { return c.post("/api/v1/campaigns", srv.admin, b); };
  auto with = [](const char* k, json v) {
    json b = none_campaign();
    b[k] = v;
    return b;
  };
  expect_error(c.call("POST", "/api/v1/campaigns", srv.admin, "{\"name\": "), 400, "invalid_json");
  expect_error(c.call("POST", "/api/v1/campaigns", srv.admin, "[]"), 400, "invalid_json");
  expect_error(c.call("POST", "/api/v1/campaigns", srv.admin, "{\"budget\": 1e400}"), 400,
               "invalid_json");  // beyond double's range: was "invalid_argument"
  expect_error(c.call("POST", "/api/v1/campaigns", srv.admin, ""), 400);
  expect_error(bad(with("budget", "ten")), 400, "invalid_argument");
  expect_error(bad(with("budget", 0)), 400);
  expect_error(bad(with("budget", 1.5)), 400);
  expect_error(bad(with("init_duels", -1)), 400);
  expect_error(bad(with("budget", 1)), 400);  // below init_duels
  expect_error(bad(with("method", "no-such-method")), 400);
  expect_error(bad(with("backend", "warp-drive")), 400);
  expect_error(bad(with("name", "")), 400);
  expect_error(bad(with("seed", -3)), 400);
  expect_error(bad(with("options", {{"kernel", "banana"}})), 400);
  expect_error(bad(with("options", {{"no_such_option", 1}})), 400);
  expect_error(bad(with("unknown_field", 1)), 400);
  expect_error(bad(with("space", json::array())), 400);
  expect_error(bad(with("space", json::array({{{"name", "x"}, {"low", 2}, {"high", 1}}}))), 400);
  expect_error(bad(with("space", json::array({{{"name", "x"}, {"low", "a"}, {"high", 1}}}))), 400);
  expect_error(bad(with("space", json::array({{{"name", "x"}, {"low", 0}, {"high", 1}},
                                              {{"name", "x"}, {"low", 0}, {"high", 1}}}))),
               400);
  json sim = {{"name", "s"}, {"backend", "sim"}, {"space", none_campaign()["space"]}};
  expect_error(bad(sim), 400);  // sim takes 4 parameters
  json wide = {{"name", "s"},
               {"backend", "sim"},
               {"space", json::array({{{"name", "tau_x"}, {"low", 0.5}, {"high", 4}},
                                      {{"name", "tau_y"}, {"low", 1}, {"high", 4}},
                                      {{"name", "tau_theta"}, {"low", 0.1}, {"high", 2}},
                                      {{"name", "tau_d"}, {"low", 0.1}, {"high", 2}}})}};
  expect_error(bad(wide), 400);                               // tau_x below the simulator's box
  expect_error(bad(with("cost_weights", {{"a1", 1}})), 400);  // not for backend none
  // Weights of 1e308 made every push cost inf, all zero every push cost 0.
  json sim4 = {{"name", "s"}, {"backend", "sim"}};
  for (const json& w :
       {json{{"a1", 1e308}, {"a2", 1e308}, {"a3", 1e308}}, json{{"a1", 0}, {"a2", 0}, {"a3", 0}},
        json{{"a1", -1}, {"a2", 1}, {"a3", 1}}, json{{"a1", 1e13}, {"a2", 1}, {"a3", 1}}}) {
    sim4["cost_weights"] = w;
    expect_error(bad(sim4), 400, "invalid_argument");
  }
  EXPECT_EQ(test::db_snapshot(srv.db), before);
}

// A reported cost of 1e308 is finite, but bo-ei's GP on it answered a mean of NaN.
TEST_F(Api, AReportedCostBeyond1e12InMagnitudeIsRefused) {
  json body = none_campaign(3, 1);
  body["method"] = "bo-ei";
  const auto id = make_campaign(body);
  auto d = next(id, srv.admin, false, false)["duel"];  // its pushes left pending
  const std::string path =
      "/api/v1/experiments/" + std::to_string(d["a"]["id"].get<std::int64_t>()) + ":report";
  srv.idle();
  const auto before = test::db_snapshot(srv.db);
  for (double cost : {1e308, -1e308, 1.5e12})
    expect_error(c.post(path, srv.admin, {{"cost", cost}}), 400, "invalid_argument");
  expect_error(c.post(path, srv.admin, {{"cost_terms", {{"j1", 1e308}, {"j2", 0}, {"j3", 0}}}}),
               400);
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  const auto ok = c.post(path, srv.admin, {{"cost", -1e12}});
  EXPECT_EQ(ok.status, 200) << ok.text;
}

TEST_F(Api, OversizedBodyIs413Json) {
  const auto before = test::db_snapshot(srv.db);
  json b = none_campaign();
  b["name"] = std::string(2u << 20, 'x');  // over the 1 MiB limit of the test server
  auto r = c.post("/api/v1/campaigns", srv.admin, b);
  expect_error(r, 413, "payload_too_large");
  EXPECT_EQ(test::db_snapshot(srv.db), before);
}

// ------------------------------------------------------------------ duels and votes
TEST_F(Api, NextDuelIsIdempotentPerExpertAndCarriesTrajectories) {
  const auto id = make_campaign({{"name", "sim"}, {"budget", 3}, {"init_duels", 1}, {"seed", 3}});
  auto n1 = next(id, srv.admin, true);
  ASSERT_EQ(n1["status"], "ready") << n1;
  auto n2 = next(id, srv.admin, true);
  EXPECT_EQ(n1["duel"]["id"], n2["duel"]["id"]);
  const json& a = n1["duel"]["a"];
  EXPECT_EQ(a["status"], "success");
  EXPECT_EQ(a["trajectory"].size(), 3u);
  EXPECT_TRUE(a["cost_terms"].contains("j3"));
  // cost = CostWeights::initial() total of the cost terms
  const double cost = 0.1 * a["cost_terms"]["j1"].get<double>() +
                      a["cost_terms"]["j2"].get<double>() + a["cost_terms"]["j3"].get<double>();
  EXPECT_NEAR(a["cost"].get<double>(), cost, 1e-12);
  EXPECT_EQ(a["params"].size(), 4u);
  auto e = c.get("/api/v1/experiments/" + std::to_string(a["id"].get<int>()), srv.admin);
  ASSERT_EQ(e.status, 200);
  EXPECT_EQ(e.body["trajectory"].size(), 3u);
  expect_error(c.get("/api/v1/experiments/999", srv.admin), 404);
  expect_error(c.get("/api/v1/duels/999", srv.admin), 404);
  expect_error(c.call("POST", "/api/v1/campaigns/999/duels:next", srv.admin, ""), 404);
  expect_error(c.call("POST", "/api/v1/campaigns/" + std::to_string(id) + "/duels:next?wait=x",
                      srv.admin, ""),
               400);
  expect_error(c.call("POST", "/api/v1/campaigns/" + std::to_string(id) + "/duels:next", srv.admin,
                      "{\"a\":1}"),
               400);
}

TEST_F(Api, TwoExpertsGetDifferentDuels) {
  const auto bob = make_expert("bob");
  const auto id = make_campaign(none_campaign(6, 3));
  auto a = next(id, srv.admin);
  auto b = next(id, bob);
  ASSERT_EQ(a["status"], "ready");
  ASSERT_EQ(b["status"], "ready") << b;
  EXPECT_NE(a["duel"]["id"], b["duel"]["id"]);
}

TEST_F(Api, VoteRetryWithSameVoteIdIsIdempotent) {
  const auto id = make_campaign(none_campaign());
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  auto v1 = vote(duel, srv.admin, "a", "uuid-1");
  ASSERT_EQ(v1.status, 201) << v1.text;
  EXPECT_EQ(v1.body["outcome"], "a");
  EXPECT_EQ(v1.body["expert"], "admin");
  srv.idle();
  const auto before = test::db_snapshot(srv.db);
  auto v2 = vote(duel, srv.admin, "a", "uuid-1");
  EXPECT_EQ(v2.status, 200);
  EXPECT_EQ(v2.body["id"], v1.body["id"]);
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  expect_error(vote(duel, srv.admin, "b", "uuid-1"), 409, "conflict");  // same id, other vote
  expect_error(vote(duel, srv.admin, "b", "uuid-2"), 409);              // already voted
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  auto log = c.get("/api/v1/campaigns/" + std::to_string(id) + "/votes", srv.admin);
  ASSERT_EQ(log.body["votes"].size(), 1u);
  // The duel was the admin's: the primary vote (the log had no "primary", and the model page
  // called every vote "not primary", a UI probe found).
  EXPECT_EQ(log.body["votes"][0]["primary"], true) << log.text;
  // A second expert gets a live duel of their own: their vote on it is primary too.
  const std::string eve = make_expert("eve");
  const auto theirs = next(id, eve)["duel"]["id"].get<std::int64_t>();
  ASSERT_NE(theirs, duel);
  ASSERT_EQ(vote(theirs, eve, "b", "eve-1").status, 201);
  log = c.get("/api/v1/campaigns/" + std::to_string(id) + "/votes", srv.admin);
  ASSERT_EQ(log.body["votes"].size(), 2u);
  EXPECT_EQ(log.body["votes"][1]["primary"], true) << log.text;  // eve's own live duel
}

TEST_F(Api, BadVotesAre4xxAndStoreNothing) {
  const auto id = make_campaign(none_campaign());
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  srv.idle();
  const auto before = test::db_snapshot(srv.db);
  const std::string path = "/api/v1/duels/" + std::to_string(duel) + "/vote";
  expect_error(vote(duel, srv.admin, "A", "v"), 400);
  expect_error(vote(duel, srv.admin, "a_better", "v"), 400);
  expect_error(c.post(path, srv.admin, {{"outcome", 1}, {"vote_id", "v"}}), 400);
  expect_error(c.post(path, srv.admin, {{"outcome", "a"}}), 400);  // vote_id required
  expect_error(c.post(path, srv.admin, {{"outcome", "a"}, {"vote_id", 5}}), 400);
  expect_error(c.post(path, srv.admin, {{"outcome", "a"}, {"vote_id", std::string(200, 'v')}}),
               400);
  expect_error(c.post(path, srv.admin, {{"outcome", "a"}, {"vote_id", "v"}, {"x", 1}}), 400);
  expect_error(c.call("POST", path, srv.admin, "{outcome: a}"), 400, "invalid_json");
  expect_error(c.call("POST", path, srv.admin, "\"a\""), 400, "invalid_json");
  // Two outcomes in one body: nlohmann kept the last ("b") and stored it; a proxy or log that
  // keeps the first would have seen "a".
  const auto twice =
      c.call("POST", path, srv.admin, R"({"outcome": "a", "vote_id": "v", "outcome": "b"})");
  expect_error(twice, 400, "invalid_json");
  EXPECT_NE(twice.body["error"]["message"].get<std::string>().find("\"outcome\" appears twice"),
            std::string::npos)
      << twice.body.dump();
  expect_error(vote(999, srv.admin, "a", "v"), 404);
  expect_error(c.post("/api/v1/duels/99999999999999999999/vote", srv.admin,
                      {{"outcome", "a"}, {"vote_id", "v"}}),
               404);
  expect_error(c.post(path, "", {{"outcome", "a"}, {"vote_id", "v"}}), 401);
  EXPECT_EQ(test::db_snapshot(srv.db), before);
}

TEST_F(Api, UndoAndRestoreAppendRows) {
  const auto bob = make_expert("bob");
  const auto id = make_campaign(none_campaign(3, 1));
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const auto vid = vote(duel, srv.admin, "tie", "t1").body["id"].get<std::int64_t>();
  const std::string vp = "/api/v1/votes/" + std::to_string(vid);
  expect_error(c.call("DELETE", vp, bob), 403);  // another expert's vote
  auto u = c.call("DELETE", vp, srv.admin);
  ASSERT_EQ(u.status, 200) << u.text;
  EXPECT_FALSE(u.body["active"].get<bool>());
  EXPECT_EQ(c.call("DELETE", vp, srv.admin).status, 200);  // idempotent: no second undo row
  // The duel is open again for its expert.
  EXPECT_EQ(next(id, srv.admin)["duel"]["id"], duel);
  auto r = c.call("POST", vp + ":restore", srv.admin, "");
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_TRUE(r.body["active"].get<bool>());
  auto log = c.get("/api/v1/campaigns/" + std::to_string(id) + "/votes", srv.admin).body["votes"];
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0]["kind"], "vote");
  EXPECT_EQ(log[1]["kind"], "undo");
  EXPECT_EQ(log[2]["kind"], "restore");
  EXPECT_EQ(log[1]["target_vote_id"], vid);
  expect_error(c.call("DELETE", "/api/v1/votes/999", srv.admin), 404);
  expect_error(c.call("POST", "/api/v1/votes/999:restore", srv.admin, ""), 404);
  expect_error(
      c.call("DELETE", "/api/v1/votes/" + std::to_string(log[1]["id"].get<int>()), srv.admin),
      400);  // an undo record is not a vote
}

TEST_F(Api, RestoreAfterRevoteIsConflict) {
  const auto id = make_campaign(none_campaign(3, 1));
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const auto v1 = vote(duel, srv.admin, "a", "r1").body["id"].get<std::int64_t>();
  c.call("DELETE", "/api/v1/votes/" + std::to_string(v1), srv.admin);
  ASSERT_EQ(vote(duel, srv.admin, "b", "r2").status, 201);
  expect_error(c.call("POST", "/api/v1/votes/" + std::to_string(v1) + ":restore", srv.admin, ""),
               409);
}

TEST_F(Api, CampaignRunsToCompletionAndReportsProgress) {
  const int budget = 5;
  const auto id = make_campaign(none_campaign(budget, 2));
  std::set<std::int64_t> duels;
  for (int i = 0; i < budget; ++i) {
    auto n = next(id, srv.admin);
    ASSERT_EQ(n["status"], "ready") << n;
    const auto d = n["duel"]["id"].get<std::int64_t>();
    duels.insert(d);
    ASSERT_EQ(vote(d, srv.admin, i % 2 ? "a" : "b", "v" + std::to_string(i)).status, 201);
  }
  EXPECT_EQ(duels.size(), static_cast<std::size_t>(budget));
  EXPECT_EQ(next(id, srv.admin)["status"], "completed");
  srv.idle();
  auto camp = c.get("/api/v1/campaigns/" + std::to_string(id), srv.admin).body;
  EXPECT_EQ(camp["status"], "completed");
  EXPECT_EQ(camp["progress"]["duels"], budget);
  EXPECT_EQ(camp["progress"]["primary_votes"], budget);
  // The two knockout duels push 3 points, then random pushes two new points per duel.
  const int pushes = 3 + 2 * (budget - 2);
  EXPECT_EQ(camp["progress"]["experiments_executed"], pushes);
  auto hist = c.get("/api/v1/campaigns/" + std::to_string(id) + "/history", srv.admin).body;
  ASSERT_EQ(hist["duels"].size(), static_cast<std::size_t>(budget));
  EXPECT_EQ(hist["duels"][budget - 1]["experiments_executed"], pushes);
  EXPECT_EQ(hist["duels"][0]["votes"].size(), 1u);
  EXPECT_EQ(
      c.get("/api/v1/campaigns/" + std::to_string(id) + "/duels", srv.admin).body["duels"].size(),
      static_cast<std::size_t>(budget));
  EXPECT_EQ(c.get("/api/v1/campaigns/" + std::to_string(id) + "/experiments", srv.admin)
                .body["experiments"]
                .size(),
            static_cast<std::size_t>(pushes));
}

TEST_F(Api, WinnerStaysMethodReusesTheStoredPushOfItsIncumbent) {
  // The knockout initial duels and hb-ei both keep the winner as first point: after the first duel
  // every duel runs one new push.
  const int budget = 5, init = 2;
  const auto id = make_campaign({{"name", "reuse"},
                                 {"method", "hb-ei"},
                                 {"budget", budget},
                                 {"init_duels", init},
                                 {"seed", 1}});
  for (int i = 0; i < budget; ++i) {
    auto n = next(id, srv.admin);
    ASSERT_EQ(n["status"], "ready") << n;
    if (i >= 1) {
      EXPECT_TRUE(n["duel"]["a"]["reused"].get<bool>()) << "duel " << i;
    }
    ASSERT_EQ(vote(n["duel"]["id"], srv.admin, "a", "w" + std::to_string(i)).status, 201);
  }
  srv.idle();
  auto hist = c.get("/api/v1/campaigns/" + std::to_string(id) + "/history", srv.admin).body;
  ASSERT_EQ(hist["duels"].size(), static_cast<std::size_t>(budget));
  EXPECT_EQ(hist["duels"][budget - 1]["experiments_executed"], budget + 1);
  EXPECT_EQ(hist["duels"][budget - 1]["experiments_reused"], budget - 1);
  auto camp = c.get("/api/v1/campaigns/" + std::to_string(id), srv.admin).body;
  EXPECT_EQ(camp["progress"]["experiments_executed"], budget + 1);
  EXPECT_EQ(c.get("/api/v1/campaigns/" + std::to_string(id) + "/experiments", srv.admin)
                .body["experiments"]
                .size(),
            static_cast<std::size_t>(budget + 1));
}

TEST_F(Api, ClientReportsCostsForBackendNone) {
  const auto id = make_campaign(none_campaign());
  auto duel = next(id, srv.admin, false, false)["duel"];
  const auto eid = duel["a"]["id"].get<std::int64_t>();
  EXPECT_EQ(duel["a"]["status"], "pending");
  const std::string p = "/api/v1/experiments/" + std::to_string(eid) + ":report";
  auto r = c.post(p, srv.admin,
                  {{"cost", 1.5},
                   {"cost_terms", {{"j1", 1}, {"j2", 2}, {"j3", 3}}},
                   {"metrics", {{"overshoot", 0.2}}}});
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_EQ(r.body["status"], "reported");
  EXPECT_DOUBLE_EQ(r.body["cost"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(r.body["metrics"]["overshoot"].get<double>(), 0.2);
  const auto before = test::db_snapshot(srv.db);
  expect_error(c.post(p, srv.admin, json::object()), 400);
  expect_error(c.post(p, srv.admin, {{"cost", "cheap"}}), 400);
  expect_error(c.post(p, srv.admin, {{"metrics", {{"m", "x"}}}}), 400);
  expect_error(c.post(p, srv.admin, {{"cost_terms", {{"j1", 1}}}}), 400);
  expect_error(c.post(p, srv.admin, {{"trajectory", {{{"t", "x"}}}}}), 400);
  // A sample without its time, or times running backwards (an attack probe: both stored).
  expect_error(c.post(p, srv.admin, {{"cost", 1}, {"trajectory", {json::object()}}}), 400);
  expect_error(c.post(p, srv.admin, {{"cost", 1}, {"trajectory", {{{"t", 5}}, {{"t", -3}}}}}), 400);
  expect_error(c.post(p, srv.admin, {{"cost", 1}, {"trajectory", {{{"t", 5}}, {{"t", 4}}}}}), 400);
  expect_error(c.post("/api/v1/experiments/999:report", srv.admin, {{"cost", 1}}), 404);
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  // A sim experiment takes no reports.
  const auto sid = make_campaign({{"name", "s"}, {"budget", 1}, {"init_duels", 1}});
  const auto se = next(sid, srv.admin)["duel"]["a"]["id"].get<std::int64_t>();
  expect_error(
      c.post("/api/v1/experiments/" + std::to_string(se) + ":report", srv.admin, {{"cost", 1}}),
      409);
}

TEST_F(Api, ExternalRunnerClaimsAPendingExperimentOnce) {
  const auto bob = make_expert("runner-2");
  const auto id = make_campaign(none_campaign());
  auto duel = next(id, srv.admin, false, false)["duel"];
  const std::string e =
      "/api/v1/experiments/" + std::to_string(duel["a"]["id"].get<std::int64_t>());
  auto r = c.post(e + ":claim", srv.admin, json::object());
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_EQ(r.body["status"], "running");
  const auto before = test::db_snapshot(srv.db);
  expect_error(c.post(e + ":claim", bob, json::object()), 409);    // another runner has it
  expect_error(c.post(e + ":claim", srv.admin, {{"x", 1}}), 400);  // takes no fields
  expect_error(c.post("/api/v1/experiments/999:claim", bob, json::object()), 404);
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  ASSERT_EQ(c.post(e + ":report", srv.admin, {{"cost", 2.0}}).status, 200);
  expect_error(c.post(e + ":claim", bob, json::object()), 409);  // done
  // Pushes of the sim backend are not for external runners.
  const auto sid = make_campaign({{"name", "s"}, {"budget", 1}, {"init_duels", 1}});
  const auto se = next(sid, srv.admin)["duel"]["a"]["id"].get<std::int64_t>();
  expect_error(
      c.post("/api/v1/experiments/" + std::to_string(se) + ":claim", srv.admin, json::object()),
      409);
}

TEST_F(Api, ModelSliceAndExport) {
  const auto id = make_campaign(none_campaign(3, 1));
  const auto d = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  vote(d, srv.admin, "a", "m1");
  srv.idle();
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  auto m = c.get(base + "/model?vary=x&n=5", srv.admin);
  ASSERT_EQ(m.status, 200) << m.text;
  EXPECT_EQ(m.body["mean"].size(), 5u);
  EXPECT_EQ(m.body["std"].size(), 5u);
  EXPECT_DOUBLE_EQ(m.body["points"][0][0].get<double>(), -1.0);
  EXPECT_DOUBLE_EQ(m.body["points"][4][0].get<double>(), 1.0);
  auto m2 = c.get(base + "/model?vary=x,y&n=4&at=0,1", srv.admin);
  ASSERT_EQ(m2.status, 200) << m2.text;
  EXPECT_EQ(m2.body["mean"].size(), 16u);
  expect_error(c.get(base + "/model", srv.admin), 400);
  expect_error(c.get(base + "/model?vary=z", srv.admin), 400);
  expect_error(c.get(base + "/model?vary=x&n=1", srv.admin), 400);
  expect_error(c.get(base + "/model?vary=x&at=5,1", srv.admin), 400);  // outside the box
  expect_error(c.get(base + "/model?vary=x&at=0", srv.admin), 400);
  expect_error(c.get(base + "/model?vary=x&at=0x0,1", srv.admin), 400);  // decimal text only
  // An attack probe: "+41" and " 41" passed as n (std::stol), and a trailing comma in vary or at
  // was dropped.
  for (const char* q :
       {"vary=x&n=%2B41", "vary=x&n=%2041", "vary=x,", "vary=x&at=0.5,0.5,", "vary=x,,y"})
    expect_error(c.get(base + "/model?" + q, srv.admin), 400);
  EXPECT_EQ(c.get(base + "/model?vary=x&n=041", srv.admin).status, 200);  // decimal, 41
  auto ex = c.get(base + "/export", srv.admin);
  ASSERT_EQ(ex.status, 200);
  EXPECT_EQ(ex.body["votes"].size(), 1u);
  EXPECT_EQ(ex.body["experiments"].size(), 4u);
  EXPECT_TRUE(ex.body["optimizer_state"].contains("method"));
  auto csv = c.get(base + "/export?format=csv", srv.admin);
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.text.substr(0, 9), "vote_row,");
  EXPECT_NE(csv.text.find("\n1,vote,"), std::string::npos);
  expect_error(c.get(base + "/export?format=xml", srv.admin), 400);
}

// Parameter names are the user's: a control character is refused, and a comma or quote in one
// keeps the CSV export's columns (its header wrote names unquoted, so "x,y" split a column).
TEST_F(Api, ParameterNamesArePrintableAndQuotedInTheCsvExport) {
  auto named = [](const std::string& name) {
    json body = none_campaign(2, 1);
    body["space"][0]["name"] = name;
    return body;
  };
  // A comma is refused too: ?vary= and ?at= list names with commas (an attack probe made "a,b",
  // which no slice could name).
  for (const std::string& bad :
       {std::string("x\ny"), std::string("x\ty"), std::string(65, 'x'), std::string("a,b")})
    expect_error(c.post("/api/v1/campaigns", srv.admin, named(bad)), 400);
  const auto id = make_campaign(named("x \"y\""));
  const auto d = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  ASSERT_EQ(vote(d, srv.admin, "a", "q1").status, 201);
  const auto csv =
      c.get("/api/v1/campaigns/" + std::to_string(id) + "/export?format=csv", srv.admin);
  ASSERT_EQ(csv.status, 200) << csv.text;
  // Fields of each line, quotes understood.
  auto fields = [](const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char ch = line[i];
      if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = !quoted;
      } else if (ch == ',' && !quoted) {
        out.emplace_back();
      } else {
        out.back() += ch;
      }
    }
    return out;
  };
  std::istringstream lines(csv.text);
  std::string header, row;
  ASSERT_TRUE(std::getline(lines, header));
  ASSERT_TRUE(std::getline(lines, row));
  const auto h = fields(header);
  EXPECT_EQ(h.size(), 13u + 2 * 2 + 2) << header;
  EXPECT_EQ(fields(row).size(), h.size()) << row;
  EXPECT_NE(std::find(h.begin(), h.end(), "a_x \"y\""), h.end()) << header;
  // An expert's name that begins like a formula is not one in a spreadsheet (an attack probe):
  // its cell starts with a quote mark.
  for (const std::string name : {"=HYPERLINK(\"x\")", "+1", "-1", "@SUM(A1)"}) {
    const auto tok = make_expert(name);
    const auto own = make_campaign(none_campaign(2, 1), tok);
    const auto duel = next(own, tok)["duel"]["id"].get<std::int64_t>();
    ASSERT_EQ(vote(duel, tok, "a", "f1").status, 201);
    const auto out = c.get("/api/v1/campaigns/" + std::to_string(own) + "/export?format=csv", tok);
    ASSERT_EQ(out.status, 200) << out.text;
    std::istringstream rows(out.text);
    std::string head, first;
    ASSERT_TRUE(std::getline(rows, head));
    ASSERT_TRUE(std::getline(rows, first));
    EXPECT_EQ(fields(first).at(4), "'" + name) << first;
  }
}

// An attack probe: a misspelt query key (?trajectories= on an experiment, which takes
// ?trajectory=) was ignored, and of a key given twice the first won. The keys a route takes are
// those the API description gives it.
// A UI probe: a budget of 1e308 was "must be an integer", which it is; the range is the problem.
TEST_F(Api, AWholeNumberOutOfRangeIsNamedByItsRange) {
  for (const auto& [value, says] : std::vector<std::pair<json, std::string>>{
           {json(1e308), "body.budget: must be in [1, 100000], got 1e+308"},
           {json(2.5), "body.budget: must be an integer in [1, 100000]"},
           {json(3.0), "body.budget: must be an integer in [1, 100000]"}}) {
    json body = none_campaign();
    body["budget"] = value;
    const auto r = c.post("/api/v1/campaigns", srv.admin, body);
    expect_error(r, 400);
    EXPECT_NE(r.text.find(says), std::string::npos) << value << ": " << r.text;
  }
}

// Two Authorization headers left the caller to whichever one was read (an attack probe).
TEST_F(Api, TwoAuthorizationHeadersAre400) {
  const auto eve = make_expert("eve", "remote");
  for (const auto& [first, second] :
       {std::pair{srv.admin, eve}, std::pair{eve, srv.admin}, std::pair{srv.admin, srv.admin}}) {
    httplib::Client raw("127.0.0.1", srv.port);
    const auto r = raw.Get("/api/v1/me", httplib::Headers{{"Authorization", "Bearer " + first},
                                                          {"Authorization", "Bearer " + second}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << r->body;
    EXPECT_NE(r->body.find("Authorization: given more than once"), std::string::npos) << r->body;
  }
  EXPECT_EQ(c.get("/api/v1/me", eve).status, 200);
}

TEST_F(Api, AQueryKeyARouteDoesNotTakeOrTakesTwiceIs400) {
  const auto id = make_campaign(none_campaign(3, 1));
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  auto said = [&](const std::string& path, const std::string& what) {
    const auto r = c.get(path, srv.admin);
    expect_error(r, 400);
    EXPECT_NE(r.text.find(what), std::string::npos) << path << ": " << r.text;
  };
  said("/api/v1/me?x=1", "unknown query parameter 'x' on /api/v1/me (it takes none)");
  const auto long_key = c.get("/api/v1/me?" + std::string(5000, 'k') + "=1", srv.admin);
  expect_error(long_key, 400);
  EXPECT_LT(long_key.text.size(), 400u) << "the whole key came back";
  said(base + "/model?vary=x&n=5&n=6", "query parameter 'n' is given more than once");
  said(base + "/export?format=csv&format=json", "'format' is given more than once");
  // The same value twice too: httplib kept one of the two, and the answer was 200.
  said(base + "/model?vary=x&n=5&n=5", "query parameter 'n' is given more than once");
  said(base + "/export?format=csv&format=csv", "'format' is given more than once");
  // httplib read a value after its last '=' (?n=abc=5 and ?n=99;n=5 ran with 5) and took ?=n for
  // a key n.
  said(base + "/model?vary=x&n=abc=5", "query parameter 'n': a value holds '=' (write it %3D)");
  said(base + "/model?vary=x&n=5&=n", "a query parameter has no name: '=n'");
  said("/api/v1/me?=1", "a query parameter has no name: '=1'");
  const auto duel = next(id, srv.admin)["duel"];
  said("/api/v1/experiments/" + std::to_string(duel["a"]["id"].get<int>()) + "?trajectories=false",
       "unknown query parameter 'trajectories' on /api/v1/experiments/{id} (it takes trajectory)");
  EXPECT_EQ(c.get(base + "/export?format=csv", srv.admin).status, 200);
  EXPECT_EQ(c.get(base + "/model?vary=x&n=5", srv.admin).status, 200);
}

// A NUL cut every message naming the value (what() is a C string): "unknown method 'no" for
// "no\u0000pe". A body or query holding one is refused, naming where, and stores nothing.
TEST_F(Api, ANulInABodyOrQueryIsRefusedNamingWhere) {
  const auto before = test::db_snapshot(srv.db);
  auto said = [&](const test::Reply& r, const std::string& what) {
    expect_error(r, 400);
    EXPECT_NE(r.text.find(what), std::string::npos) << r.text;
  };
  const std::string nul = std::string("no") + '\0' + "pe";
  said(c.post("/api/v1/campaigns", srv.admin, {{"name", "x"}, {"method", nul}}),
       "body.method: holds a NUL character");
  said(c.post("/api/v1/campaigns", srv.admin, {{"name", "x"}, {"space", {{{"name", nul}}}}}),
       "body.space[0].name: holds a NUL character");
  said(c.post("/api/v1/experts", srv.admin, {{nul, "x"}}), "body.no...: holds a NUL character");
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  said(c.get("/api/v1/methods?a%00b=1", srv.admin), "query parameter 'a...': holds a NUL");
  said(c.get("/api/v1/campaigns?x=a%00b", srv.admin), "query parameter 'x': holds a NUL");
  // A query parameter with a NUL is named, cut before it.
  said(c.get("/api/v1/campaigns?ab%00cd=1", srv.admin), "query parameter 'ab...': holds a NUL");
  // Arrays nested 300,000 deep are refused by the parse (64 levels at most), NUL or not.
  const std::string deep = "{\"name\":" + std::string(300000, '[') + std::string(300000, ']') + "}";
  said(c.call("POST", "/api/v1/experts", srv.admin, deep), "nested deeper than 64 levels");
  EXPECT_EQ(c.get("/api/v1/health", "").status, 200);
}

// Names are shown on one line (UI, CSV, reports): control characters in them are refused.
TEST_F(Api, NamesHoldNoControlCharacters) {
  const auto before = test::db_snapshot(srv.db);
  // An attack probe's: a right-to-left override (U+202E, "admin" shown backwards after it), a C1
  // control (U+0085), a line separator (U+2028), a left-to-right mark (U+200E), a name of spaces.
  for (const std::string& bad :
       {std::string("a\nb"), std::string("a\tb"), std::string("a\x7f"), std::string("\u202Enimda"),
        std::string("a\u0085b"), std::string("a\u2028b"), std::string("a\u200Eb"),
        std::string("   "), std::string("\u00A0\u3000\u2003"),
        // A later probe's: a soft hyphen ("orc\u00AD" beside "orc"), Hangul fillers, the blank
        // braille pattern.
        std::string("orc\u00AD"), std::string("\u3164\u3164"), std::string("\u2800")}) {
    json named = none_campaign(), param = none_campaign();
    named["name"] = bad;
    param["space"][0]["name"] = bad;
    for (const auto& [path, body, field] :
         {std::tuple{"/api/v1/experts", json{{"name", bad}}, "body.name"},
          std::tuple{"/api/v1/campaigns", named, "body.name"},
          std::tuple{"/api/v1/campaigns", param, "body.space[0].name"}}) {
      const auto r = c.post(path, srv.admin, body);
      expect_error(r, 400);
      EXPECT_NE(r.text.find(field), std::string::npos) << r.text;
    }
  }
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  EXPECT_EQ(c.post("/api/v1/experts", srv.admin, {{"name", "Zoë ✓"}}).status, 201);
  EXPECT_EQ(c.post("/api/v1/experts", srv.admin, {{"name", "שרה כהן"}}).status, 201);  // Hebrew
  EXPECT_EQ(c.post("/api/v1/experts", srv.admin, {{"name", "🧑\u200D🔬 lab"}}).status,
            201);  // ZWJ
}

// A model slice over the widest space the server takes: width * index overflowed to inf, and
// the slice was refused ("row 2 has a NaN").
TEST_F(Api, AModelSliceOfTheWidestSpaceIsFinite) {
  for (const auto& [low, high] : {std::pair{0.0, 1e308}, std::pair{-8e307, 8e307}}) {
    json body = none_campaign(3, 1);
    body["space"] = json::array({{{"name", "x"}, {"low", low}, {"high", high}}});
    const auto id = make_campaign(body);  // no vote: a cost x^2 of such x is not finite
    srv.idle();
    const auto m =
        c.get("/api/v1/campaigns/" + std::to_string(id) + "/model?vary=x&n=5", srv.admin);
    ASSERT_EQ(m.status, 200) << m.text;
    ASSERT_EQ(m.body["points"].size(), 5u);
    EXPECT_DOUBLE_EQ(m.body["points"][0][0].get<double>(), low);
    EXPECT_DOUBLE_EQ(m.body["points"][4][0].get<double>(), high);
    for (const auto& v : m.body["mean"]) EXPECT_TRUE(v.is_number()) << m.text;
  }
}

// ------------------------------------------------------------------ remote experts, pool
TEST_F(Api, RemoteExpertsReplayExistingDuelsThenGetPoolDuels) {
  const auto id = make_campaign(none_campaign(3, 1));
  std::vector<std::int64_t> method_duels;
  for (int i = 0; i < 3; ++i) {
    const auto d = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
    method_duels.push_back(d);
    vote(d, srv.admin, "a", "l" + std::to_string(i));
  }
  srv.idle();
  const auto remote = make_expert("rita", "remote");
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  expect_error(c.call("POST", base + "/duels:next", remote, ""), 403);
  auto open = c.post(base + ":remote", srv.admin, {{"open", true}, {"budget", 2}});
  ASSERT_EQ(open.status, 200) << open.text;
  EXPECT_TRUE(open.body["remote"]["open"].get<bool>());
  expect_error(c.post(base + ":remote", srv.admin, {{"open", "yes"}}), 400);
  expect_error(c.post(base + ":remote", remote, {{"open", false}}), 403);
  const int experiments = c.get(base, srv.admin).body["progress"]["experiments_executed"];
  // First the campaign's own duels, in order.
  for (int i = 0; i < 3; ++i) {
    auto n = next(id, remote);
    ASSERT_EQ(n["status"], "ready") << n;
    EXPECT_EQ(n["duel"]["id"], method_duels[static_cast<std::size_t>(i)]);
    EXPECT_EQ(next(id, remote)["duel"]["id"], n["duel"]["id"]);  // idempotent
    ASSERT_EQ(vote(n["duel"]["id"], remote, "b", "r" + std::to_string(i)).status, 201);
  }
  // Then pairs among the stored pushes: nothing new runs.
  std::set<std::int64_t> stored;
  const json exps = c.get(base + "/experiments", srv.admin).body["experiments"];
  for (const auto& e : exps) stored.insert(e["id"].get<std::int64_t>());
  for (int i = 0; i < 2; ++i) {
    auto n = next(id, remote);
    ASSERT_EQ(n["status"], "ready") << n;
    EXPECT_EQ(n["duel"]["source"], "pool");
    EXPECT_TRUE(stored.count(n["duel"]["a"]["id"].get<std::int64_t>()));
    EXPECT_TRUE(stored.count(n["duel"]["b"]["id"].get<std::int64_t>()));
    EXPECT_TRUE(n["duel"]["a"]["reused"].get<bool>());
    ASSERT_EQ(vote(n["duel"]["id"], remote, "tie", "p" + std::to_string(i)).status, 201);
  }
  EXPECT_EQ(next(id, remote)["status"], "completed");  // remote budget of 2 pool duels
  srv.idle();
  auto camp = c.get(base, srv.admin).body;
  EXPECT_EQ(camp["progress"]["experiments_executed"], experiments);
  EXPECT_EQ(camp["progress"]["pool_duels"], 2);
  // The campaign model still sees only the primary votes.
  EXPECT_EQ(camp["progress"]["primary_votes"], 3);
  // A local expert may not vote on a remote expert's pool duel; remote sees only its duels.
  auto duels = c.get(base + "/duels", remote).body["duels"];
  EXPECT_EQ(duels.size(), 5u);
  const auto pool_duel = duels[4]["id"].get<std::int64_t>();
  expect_error(vote(pool_duel, srv.admin, "a", "steal"), 403);
  EXPECT_EQ(c.get(base + "/votes", remote).body["votes"].size(), 5u);
}

// A remote expert sees only their own votes: in /votes, and also in the export (JSON and CSV)
// and the event stream, which showed the lab's votes; once remote voting is closed they can no
// longer undo theirs.
// The campaign's model is fitted on the lab's votes, and a remote expert votes without it: an
// attack probe read every lab vote back off the export's optimiser state (the signs of its warm
// start) and could rank the pushes by /model.
TEST_F(Api, ARemoteExpertGetsNoneOfTheLabsModel) {
  const auto id = make_campaign(none_campaign(3, 1));
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(
        vote(next(id, srv.admin)["duel"]["id"], srv.admin, i ? "a" : "b", "lab" + std::to_string(i))
            .status,
        201);
  srv.idle();
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  ASSERT_EQ(c.post(base + ":remote", srv.admin, {{"open", true}, {"budget", 2}}).status, 200);
  const auto rita = make_expert("rita", "remote");
  const json duel = next(id, rita)["duel"];  // a recorded lab duel, handed to her
  ASSERT_TRUE(duel.is_object()) << duel;

  // What the lab sees, so that each check below can fail.
  EXPECT_EQ(c.get(base + "/model?vary=x&n=5", srv.admin).status, 200);
  EXPECT_FALSE(c.get(base, srv.admin).body["recommended"].is_null());
  EXPECT_FALSE(c.get(base + "/export", srv.admin).body["optimizer_state"].is_null());
  EXPECT_FALSE(c.get("/api/v1/duels/" + std::to_string(duel["id"].get<std::int64_t>()) +
                         "?trajectories=false",
                     srv.admin)
                   .body["recommended"]
                   .is_null());

  expect_error(c.get(base + "/model?vary=x&n=5", rita), 403);
  expect_error(c.post(base + "/recommended:simulate", rita, json::object()), 403);
  EXPECT_TRUE(c.get(base, rita).body["recommended"].is_null());
  const json campaigns = c.get("/api/v1/campaigns", rita).body["campaigns"];  // kept: a loop
  ASSERT_EQ(campaigns.size(), 1u) << campaigns;  // over a temporary's member read freed memory
  for (const json& listed : campaigns) EXPECT_TRUE(listed["recommended"].is_null()) << listed;
  const json ex = c.get(base + "/export", rita).body;
  EXPECT_TRUE(ex["optimizer_state"].is_null()) << ex["optimizer_state"];
  EXPECT_TRUE(ex["campaign"]["recommended"].is_null());
  EXPECT_TRUE(duel["recommended"].is_null()) << duel;
  EXPECT_TRUE(c.get("/api/v1/duels/" + std::to_string(duel["id"].get<std::int64_t>()) +
                        "?trajectories=false",
                    rita)
                  .body["recommended"]
                  .is_null());
  const json history = c.get(base + "/history", rita).body["duels"];
  ASSERT_EQ(history.size(), 1u) << history;
  for (const json& row : history) EXPECT_TRUE(row["recommended"].is_null()) << row;
  const json listed_duels = c.get(base + "/duels", rita).body["duels"];
  ASSERT_EQ(listed_duels.size(), 1u) << listed_duels;
  EXPECT_TRUE(listed_duels[0]["recommended"].is_null()) << listed_duels;

  // The event stream's replay: the lab's has the model's recommendation, hers not.
  auto replay = [&](const std::string& token) {
    std::string got;
    httplib::Client sse("127.0.0.1", srv.port);
    sse.set_read_timeout(1, 0);
    httplib::Headers h{{"Authorization", "Bearer " + token}, {"Last-Event-ID", "0"}};
    sse.Get((base + "/events").c_str(), h, [&](const char* data, size_t n) {
      got.append(data, n);
      return true;
    });
    return got;
  };
  const std::string lab = replay(srv.admin), hers = replay(rita);
  EXPECT_NE(lab.find("event: recommendation"), std::string::npos) << lab;
  EXPECT_NE(lab.find("fitting the model"), std::string::npos) << lab;  // the model's progress
  EXPECT_NE(hers.find("event: "), std::string::npos) << hers;          // she does get the others
  EXPECT_EQ(hers.find("event: recommendation"), std::string::npos) << hers;
  EXPECT_EQ(hers.find("fitting the model"), std::string::npos) << hers;
}

TEST_F(Api, ARemoteExpertSeesNoOtherExpertsVotesAnywhere) {
  const auto id = make_campaign(none_campaign(3, 1));
  std::vector<std::int64_t> lab;
  for (int i = 0; i < 2; ++i) {
    lab.push_back(next(id, srv.admin)["duel"]["id"].get<std::int64_t>());
    ASSERT_EQ(vote(lab.back(), srv.admin, "tie", "lab" + std::to_string(i)).status, 201);
  }
  const auto last_lab = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  srv.idle();
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  ASSERT_EQ(c.post(base + ":remote", srv.admin, {{"open", true}, {"budget", 2}}).status, 200);
  const auto rita = make_expert("rita", "remote");
  const auto mine = next(id, rita)["duel"]["id"].get<std::int64_t>();

  std::atomic<bool> connected{false};
  std::string received;
  std::thread listener([&] {
    httplib::Client sse("127.0.0.1", srv.port);
    sse.set_read_timeout(60, 0);
    httplib::Headers h{{"Authorization", "Bearer " + rita}};
    sse.Get((base + "/events").c_str(), h, [&](const char* data, size_t n) {
      received.append(data, n);
      connected = true;
      return received.find("event: vote-recorded") == std::string::npos;
    });
  });
  while (!connected) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(vote(last_lab, srv.admin, "a", "lab-live").status, 201);  // not for rita's eyes
  const auto v = vote(mine, rita, "b", "rita-1");
  ASSERT_EQ(v.status, 201) << v.text;
  listener.join();
  const auto at = received.find("event: vote-recorded");
  ASSERT_NE(at, std::string::npos) << received;
  // Nor when the lab votes: a keep-alive came at each hidden event (an attack probe); now only
  // after 15 s without one.
  EXPECT_EQ(received.find(": keep-alive"), std::string::npos) << received;
  const auto data = received.find("data: ", at);
  const json first = json::parse(received.substr(data + 6, received.find('\n', data) - data - 6));
  EXPECT_EQ(first["expert"], "rita") << received;

  // The duel rita got is one the lab voted on: its votes, listed or read alone, are hers only
  // (an attack probe found the lab's vote, name and all, in both).
  const auto listed = c.get(base + "/duels", rita);
  ASSERT_EQ(listed.status, 200) << listed.text;
  ASSERT_EQ(listed.body["duels"].size(), 1u) << listed.text;
  const auto one = c.get("/api/v1/duels/" + std::to_string(mine) + "?trajectories=false", rita);
  ASSERT_EQ(one.status, 200) << one.text;
  const auto history = c.get(base + "/history", rita);  // a review found the lab's vote there
  ASSERT_EQ(history.status, 200) << history.text;
  ASSERT_EQ(history.body["duels"].size(), 1u) << history.text;
  ASSERT_EQ(history.body["duels"][0]["votes"].size(), 1u) << history.text;
  EXPECT_EQ(history.body["duels"][0]["votes"][0]["expert"], "rita") << history.text;
  for (const json& d : {listed.body["duels"][0], one.body}) {
    ASSERT_EQ(d["votes"].size(), 1u) << d;
    EXPECT_EQ(d["votes"][0]["expert_id"], c.get("/api/v1/me", rita).body["id"]) << d;
    EXPECT_TRUE(d["assigned_expert_id"].is_null()) << d;  // it named the lab expert who voted
  }
  EXPECT_GE(c.get("/api/v1/duels/" + std::to_string(mine) + "?trajectories=false", srv.admin)
                .body["votes"]
                .size(),
            2u);  // the lab sees the lab's vote and hers

  const auto ex = c.get(base + "/export", rita);
  ASSERT_EQ(ex.status, 200) << ex.text;
  ASSERT_EQ(ex.body["votes"].size(), 1u) << ex.text;
  EXPECT_EQ(ex.body["votes"][0]["expert"], "rita");
  for (const auto& d : ex.body["duels"]) EXPECT_EQ(d["id"], mine);
  const auto csv = c.get(base + "/export?format=csv", rita);
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(std::count(csv.text.begin(), csv.text.end(), '\n'), 2) << csv.text;  // header, one
  EXPECT_EQ(csv.text.find("\"admin\""), std::string::npos) << csv.text;          // the lab expert
  EXPECT_EQ(c.get(base + "/export", srv.admin).body["votes"].size(), 4u);        // the lab sees all

  ASSERT_EQ(c.post(base + ":remote", srv.admin, {{"open", false}}).status, 200);
  expect_error(c.call("DELETE", "/api/v1/votes/" + std::to_string(v.body["id"].get<int>()), rita),
               403);
}

// ------------------------------------------------------------------ events
// A browser resuming with an id this process never sent (the last one of a server since
// restarted, or 2^64 - 1 from a probe) gets the events from now on: it heard none of them.
TEST_F(Api, AStreamResumingFromAnIdNeverSentGetsTheNextEvents) {
  const auto id = make_campaign(none_campaign(3, 1));
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const std::string received = events_until(
      id, {{"Authorization", "Bearer " + srv.admin}, {"Last-Event-ID", "18446744073709551615"}},
      "event: vote-recorded",
      [&] { EXPECT_EQ(vote(duel, srv.admin, "a", "resume-1").status, 201); });
  EXPECT_NE(received.find("event: vote-recorded"), std::string::npos) << received;
}

// The last admin token over HTTP: 409, and the server stays manageable (an attack probe revoked
// it, and the server then failed to start with its token file).
TEST_F(Api, TheLastAdminTokenIsNotRevoked) {
  const auto me = c.get("/api/v1/me", srv.admin).body["id"].get<std::int64_t>();
  const json tokens = c.get("/api/v1/experts/" + std::to_string(me) + "/tokens", srv.admin).body;
  ASSERT_EQ(tokens["tokens"].size(), 1u) << tokens;
  const std::string only = std::to_string(tokens["tokens"][0]["id"].get<std::int64_t>());
  const auto refused = c.post("/api/v1/tokens/" + only + ":revoke", srv.admin, json::object());
  expect_error(refused, 409);
  EXPECT_NE(refused.text.find("issue another admin token first"), std::string::npos);
  EXPECT_EQ(c.get("/api/v1/me", srv.admin).status, 200);
  const auto second =
      c.post("/api/v1/experts/" + std::to_string(me) + "/tokens", srv.admin, json::object());
  ASSERT_EQ(second.status, 201) << second.text;
  EXPECT_EQ(c.post("/api/v1/tokens/" + only + ":revoke", srv.admin, json::object()).status, 200);
  EXPECT_EQ(c.get("/api/v1/me", second.body["token"]).status, 200);
}

TEST_F(Api, EventsAnnounceVotesAndReadyDuels) {
  const auto id = make_campaign(none_campaign(3, 1));
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const std::string received =
      events_until(id, {{"Authorization", "Bearer " + srv.admin}}, "event: duel-ready",
                   [&] { EXPECT_EQ(vote(duel, srv.admin, "a", "e1").status, 201); });
  EXPECT_NE(received.find("event: vote-recorded"), std::string::npos) << received;
  EXPECT_NE(received.find("event: duel-ready"), std::string::npos) << received;
  EXPECT_NE(received.find("\"duel_id\":" + std::to_string(duel)), std::string::npos);
  expect_error(c.get("/api/v1/campaigns/" + std::to_string(id) + "/events", ""), 401);
  expect_error(c.get("/api/v1/campaigns/999/events", srv.admin), 404);
}

// A UI probe: an expert given a live duel and then revoked held it for good, and the campaign
// stopped at 19 of 20 votes ("the remaining duels are held by other experts"). An expert left
// without a token gives their open live duels back; with another token left they keep them.
TEST_F(Api, AnExpertLeftWithoutATokenGivesTheirLiveDuelsBack) {
  const std::string bob = make_expert("bob");
  const auto bob_id = c.get("/api/v1/me", bob).body["id"].get<std::int64_t>();
  const auto tokens = "/api/v1/experts/" + std::to_string(bob_id) + "/tokens";
  const auto id = make_campaign(none_campaign(1, 1));  // one duel in all
  const auto held = next(id, bob)["duel"]["id"].get<std::int64_t>();
  EXPECT_EQ(c.call("POST", "/api/v1/campaigns/" + std::to_string(id) + "/duels:next?wait=1",
                   srv.admin, "")
                .body["status"],
            "waiting");
  // A second token: revoking the first leaves bob one, and his duel stays his.
  const auto second = c.post(tokens, srv.admin, json::object());
  ASSERT_EQ(second.status, 201) << second.text;
  const auto first_id = c.get(tokens, srv.admin).body["tokens"][0]["id"].get<std::int64_t>();
  ASSERT_EQ(
      c.post("/api/v1/tokens/" + std::to_string(first_id) + ":revoke", srv.admin, json::object())
          .status,
      200);
  EXPECT_EQ(c.call("POST", "/api/v1/campaigns/" + std::to_string(id) + "/duels:next?wait=1",
                   srv.admin, "")
                .body["status"],
            "waiting");
  const auto second_id = c.get(tokens, srv.admin).body["tokens"][1]["id"].get<std::int64_t>();
  ASSERT_EQ(
      c.post("/api/v1/tokens/" + std::to_string(second_id) + ":revoke", srv.admin, json::object())
          .status,
      200);
  const json again = next(id, srv.admin);
  ASSERT_EQ(again["status"], "ready") << again;
  EXPECT_EQ(again["duel"]["id"], held);  // the same duel, now the admin's
  ASSERT_EQ(vote(held, srv.admin, "a", "back1").status, 201);
  EXPECT_EQ(c.get("/api/v1/campaigns/" + std::to_string(id), srv.admin).body["status"],
            "completed");
}

// A revoked token kept its open event stream: the vote events of the campaign went on reaching
// it while every other request with the token was refused.
// Opens the campaign's event stream with `token`, runs `act`, and waits up to 10 s for the
// server to end the stream; gives whether it ended and what it sent.
static std::pair<bool, std::string> stream_across(test::TestServer& srv, std::int64_t id,
                                                  const std::string& token,
                                                  const std::function<void()>& act) {
  std::atomic<bool> connected{false}, ended{false};
  std::string received;
  std::thread listener([&] {
    httplib::Client sse("127.0.0.1", srv.port);
    sse.set_read_timeout(30, 0);
    sse.Get(("/api/v1/campaigns/" + std::to_string(id) + "/events?access_token=" + token).c_str(),
            [&](const char* data, size_t n) {
              received.append(data, n);
              connected = true;
              return true;
            });
    ended = true;
  });
  while (!connected) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  act();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!ended && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const bool did_end = ended;
  if (!did_end) srv.restart();  // frees the listener
  listener.join();
  return {did_end, received};
}

TEST_F(Api, ARevokedTokensEventStreamEnds) {
  const std::string alice = make_expert("alice");
  const auto me = c.get("/api/v1/me", alice).body["id"].get<std::int64_t>();
  const auto mine = c.get("/api/v1/experts/" + std::to_string(me) + "/tokens", alice);
  ASSERT_EQ(mine.status, 200) << mine.text;
  const auto token_id = mine.body["tokens"][0]["id"].get<std::int64_t>();
  const auto id = make_campaign(none_campaign(3, 1));
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const auto [ended, received] = stream_across(srv, id, alice, [&] {
    ASSERT_EQ(
        c.post("/api/v1/tokens/" + std::to_string(token_id) + ":revoke", srv.admin, json::object())
            .status,
        200);
    ASSERT_EQ(vote(duel, srv.admin, "a", "r1").status, 201);  // an event for the stream
  });
  EXPECT_TRUE(ended) << "the stream of a revoked token is still open";
  EXPECT_EQ(received.find("event: vote-recorded"), std::string::npos) << received;
}

// An attack probe: closed to remote voting, a campaign refused a remote expert's new requests,
// but a stream opened before went on sending its progress (the pushes' parameters) and duels.
TEST_F(Api, ARemoteExpertsEventStreamEndsWhenTheCampaignClosesToRemoteVoting) {
  const auto id = make_campaign(none_campaign(3, 1));
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  ASSERT_EQ(c.post(base + ":remote", srv.admin, {{"open", true}, {"budget", 2}}).status, 200);
  const std::string rita = make_expert("rita", "remote");
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const auto [ended, received] = stream_across(srv, id, rita, [&] {
    ASSERT_EQ(c.post(base + ":remote", srv.admin, {{"open", false}}).status, 200);
    ASSERT_EQ(vote(duel, srv.admin, "a", "r1").status, 201);  // events for the stream
  });
  EXPECT_TRUE(ended) << "the stream of a remote expert is still open";
  EXPECT_EQ(received.find("event: progress"), std::string::npos) << received;
  EXPECT_EQ(received.find("event: duel-ready"), std::string::npos) << received;
  EXPECT_EQ(c.get(base + "/events", rita).status, 403);
}

TEST_F(Api, EventsAcceptAccessTokenQueryForEventSource) {
  const auto id = make_campaign(none_campaign(3, 1));
  srv.idle();
  std::string received;
  httplib::Client sse("127.0.0.1", srv.port);
  auto r = sse.Get(
      ("/api/v1/campaigns/" + std::to_string(id) + "/events?access_token=" + srv.admin).c_str(),
      [&](const char* data, size_t n) {
        received.append(data, n);
        return false;  // the first chunk is enough
      });
  EXPECT_NE(received.find(": connected"), std::string::npos) << received;
}

// ------------------------------------------------------------------ resume
namespace {
// Runs `votes` votes of a campaign and returns the x of each duel, in order.
std::vector<std::string> run_votes(test::TestServer& s, std::int64_t id, int votes, int offset) {
  test::Client c = s.client();
  std::vector<std::string> seen;
  for (int i = 0; i < votes; ++i) {
    auto n =
        c.call("POST",
               "/api/v1/campaigns/" + std::to_string(id) + "/duels:next?wait=30&trajectories=false",
               s.admin, "");
    EXPECT_EQ(n.body["status"], "ready") << n.text;
    test::report_pending(c, s.admin, n.body["duel"]);
    const auto& d = n.body["duel"];
    seen.push_back(d["a"]["x"].dump() + d["b"]["x"].dump());
    const int k = offset + i;
    const auto v = c.post("/api/v1/duels/" + std::to_string(d["id"].get<int>()) + "/vote", s.admin,
                          {{"outcome", k % 3 == 0 ? "a" : (k % 3 == 1 ? "b" : "tie")},
                           {"vote_id", "v" + std::to_string(k)}});
    EXPECT_EQ(v.status, 201) << v.text;
  }
  return seen;
}
}  // namespace

TEST(Resume, RestartedServerProposesTheSameDuels) {
  const json body = none_campaign(8, 3, 1234);
  test::TestServer straight;
  auto c1 = straight.client();
  const auto id1 =
      c1.post("/api/v1/campaigns", straight.admin, body).body["id"].get<std::int64_t>();
  const auto all = run_votes(straight, id1, 8, 0);

  test::TestServer restarted;
  auto c2 = restarted.client();
  const auto id2 =
      c2.post("/api/v1/campaigns", restarted.admin, body).body["id"].get<std::int64_t>();
  auto part = run_votes(restarted, id2, 4, 0);
  restarted.restart();  // the admin token survives: it is in the database
  auto rest = run_votes(restarted, id2, 4, 4);
  part.insert(part.end(), rest.begin(), rest.end());
  EXPECT_EQ(part, all);
}
