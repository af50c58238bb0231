// The holes found by trying to break the server (issue "server structure and holes"), each with
// the behaviour a lab expects: spaces that overflow, a corrupt campaign row, the experiment state
// machine, votes before reports, token revocation, one expert's duels, pause/resume/close, skip,
// the recommendation after the last vote, agreement between experts, the backends' scenes.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "campaign/read_model.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::expect_error;
using test::json;
using test::none_campaign;

namespace {

class Lifecycle : public test::ApiFixture {
 protected:
  std::string path(std::int64_t campaign, const std::string& rest = "") {
    return "/api/v1/campaigns/" + std::to_string(campaign) + rest;
  }
  void sql(const std::string& statement) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(srv.db.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
        << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
};

// ---------------------------------------------------------------- item 7: odd numbers
TEST_F(Lifecycle, SpacesWhoseWidthOverflowsAreRefused) {
  const auto before = test::db_snapshot(srv.db);
  for (auto [low, high] : {std::pair{-1e308, 1e308}, std::pair{1.0, 1.0 + 1e-15}}) {
    json body = none_campaign();
    body["space"] = json::array({{{"name", "x"}, {"low", low}, {"high", high}}});
    expect_error(c.post("/api/v1/campaigns", srv.admin, body), 400, "invalid_argument");
  }
  EXPECT_EQ(test::db_snapshot(srv.db), before);
}

TEST_F(Lifecycle, OneCorruptCampaignNeverTakesDownTheList) {
  const auto good = make_campaign(none_campaign());
  const auto bad = make_campaign(none_campaign());
  srv.idle();
  sql("UPDATE campaigns SET recommended_json = '[null, null]' WHERE id = " + std::to_string(bad));
  for (int round = 0; round < 2; ++round) {  // and after a restart
    test::Client cl = srv.client();
    auto list = cl.get("/api/v1/campaigns", srv.admin);
    ASSERT_EQ(list.status, 200) << list.text;
    ASSERT_EQ(list.body["campaigns"].size(), 2u);
    EXPECT_EQ(list.body["campaigns"][0]["id"], good);
    EXPECT_EQ(list.body["campaigns"][0]["status"], "active");
    EXPECT_EQ(list.body["campaigns"][1]["status"], "error");
    EXPECT_NE(list.body["campaigns"][1]["error"].get<std::string>().find("corrupt"),
              std::string::npos);
    EXPECT_EQ(cl.get(path(good), srv.admin).status, 200);
    auto one = cl.get(path(bad), srv.admin);
    EXPECT_EQ(one.status, 500);
    EXPECT_NE(one.text.find("corrupt"), std::string::npos) << one.text;
    srv.restart();
  }
}

TEST(ReadModel, StoredPointsMustBeFiniteArrays) {
  EXPECT_EQ(campaign::parse_point("[1.5, -2]").size(), 2);
  EXPECT_THROW(campaign::parse_point("[null]"), std::runtime_error);
  EXPECT_THROW(campaign::parse_point("{\"x\": 1}"), std::runtime_error);
  EXPECT_THROW(campaign::parse_point("[1e999]"), std::runtime_error);
}

// ---------------------------------------------------------------- item 8: experiment lifecycle
TEST_F(Lifecycle, ExperimentsArePendingThenClaimedThenReportedForGood) {
  const auto bob = make_expert("bob");
  const auto id = make_campaign(none_campaign());
  auto duel = next(id, srv.admin, false, false)["duel"];
  const std::string a = "/api/v1/experiments/" + std::to_string(duel["a"]["id"].get<int>());
  const std::string b = "/api/v1/experiments/" + std::to_string(duel["b"]["id"].get<int>());
  const std::string vote_path = "/api/v1/duels/" + std::to_string(duel["id"].get<int>()) + "/vote";
  // No vote before both pushes are in.
  expect_error(c.post(vote_path, srv.admin, {{"outcome", "a"}, {"vote_id", "early"}}), 409);
  // A report needs a cost: metrics or a trajectory alone are no result.
  expect_error(c.post(a + ":report", srv.admin, {{"metrics", {{"m", 1.0}}}}), 400);
  expect_error(c.post(a + ":report", srv.admin, {{"trajectory", json::array({{{"t", 0}}})}}), 400);
  ASSERT_EQ(c.post(a + ":claim", srv.admin, json::object()).status, 200);
  const auto before = test::db_snapshot(srv.db);
  expect_error(c.post(a + ":report", bob, {{"cost", 1.0}}), 409);  // claimed by the admin
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  auto rep = c.post(a + ":report", srv.admin, {{"cost", 1.0}});
  ASSERT_EQ(rep.status, 200) << rep.text;
  EXPECT_EQ(rep.body["status"], "reported");
  // Final: a second report (by anyone, even after votes) is refused and changes nothing.
  const auto reported = test::db_snapshot(srv.db);
  expect_error(c.post(a + ":report", srv.admin, {{"cost", 99.0}}), 409);
  expect_error(c.post(a + ":claim", bob, json::object()), 409);
  EXPECT_EQ(test::db_snapshot(srv.db), reported);
  expect_error(c.post(vote_path, srv.admin, {{"outcome", "a"}, {"vote_id", "half"}}), 409);
  // A report on a pending experiment claims it for the reporter.
  auto rb = c.post(b + ":report", bob, {{"cost", 2.0}});
  ASSERT_EQ(rb.status, 200) << rb.text;
  EXPECT_EQ(rb.body["claimed_by"], c.get("/api/v1/me", bob).body["id"]);
  ASSERT_EQ(c.post(vote_path, srv.admin, {{"outcome", "a"}, {"vote_id", "now"}}).status, 201);
  expect_error(c.post(b + ":report", bob, {{"cost", 0.5}}), 409);
  EXPECT_DOUBLE_EQ(c.get(b, srv.admin).body["cost"].get<double>(), 2.0);
}

// Found with the robot runner: a push stopped for safety on the runner's robot could only stay
// claimed for ever (no route released a claim) or be reported as if it had run. Now the claimant
// says it failed: the failure is logged with its reason and the push is pending again.
TEST_F(Lifecycle, AFailedRunIsLoggedAndThePushIsPendingAgain) {
  const auto bob = make_expert("bob");
  const auto carol = make_expert("carol");
  const auto id = make_campaign(none_campaign());
  auto duel = next(id, srv.admin, false, false)["duel"];
  const std::string a = "/api/v1/experiments/" + std::to_string(duel["a"]["id"].get<int>());
  const std::string vote_path = "/api/v1/duels/" + std::to_string(duel["id"].get<int>()) + "/vote";
  // Only a claimed push can fail, and only by its claimant (or an admin).
  const auto pending = test::db_snapshot(srv.db);
  expect_error(c.post(a + ":fail", bob, {{"reason", "x"}}), 409);
  EXPECT_EQ(test::db_snapshot(srv.db), pending);
  ASSERT_EQ(c.post(a + ":claim", bob, json::object()).status, 200);
  const auto claimed = test::db_snapshot(srv.db);
  expect_error(c.post(a + ":fail", carol, {{"reason", "not mine"}}), 409);
  expect_error(c.post(a + ":fail", bob, json::object()), 400);
  expect_error(c.post(a + ":fail", bob, {{"reason", ""}}), 400);
  expect_error(c.post(a + ":fail", bob, {{"reason", "two\nlines"}}), 400);
  expect_error(c.post(a + ":fail", bob, {{"reason", std::string(501, 'r')}}), 400);
  expect_error(c.post(a + ":fail", bob, {{"reason", "r"}, {"cost", 1.0}}), 400);
  EXPECT_EQ(test::db_snapshot(srv.db), claimed);
  auto f = c.post(a + ":fail", bob, {{"reason", "stopped for safety: lost tracking"}});
  ASSERT_EQ(f.status, 200) << f.text;
  EXPECT_EQ(f.body["status"], "pending");
  EXPECT_TRUE(f.body["claimed_by"].is_null());
  EXPECT_EQ(f.body["failed_attempts"], 1);
  EXPECT_EQ(f.body["last_failure"], "stopped for safety: lost tracking");
  EXPECT_TRUE(f.body["cost"].is_null());
  expect_error(c.post(vote_path, srv.admin, {{"outcome", "a"}, {"vote_id", "early"}}), 409);
  // Run again by another runner; an admin releases a claim that got stuck.
  ASSERT_EQ(c.post(a + ":claim", carol, json::object()).status, 200);
  auto rel = c.post(a + ":fail", srv.admin, {{"reason", "runner gone"}});
  ASSERT_EQ(rel.status, 200) << rel.text;
  EXPECT_EQ(rel.body["failed_attempts"], 2);
  EXPECT_EQ(rel.body["last_failure"], "runner gone");
  // Third time lucky: reported, and then it can fail no more.
  ASSERT_EQ(c.post(a + ":report", bob, {{"cost", 1.5}}).status, 200);
  expect_error(c.post(a + ":fail", bob, {{"reason", "late"}}), 409);
  auto got = c.get(a, srv.admin).body;
  EXPECT_EQ(got["status"], "reported");
  EXPECT_EQ(got["failed_attempts"], 2);
  EXPECT_DOUBLE_EQ(got["cost"].get<double>(), 1.5);
}

// ---------------------------------------------------------------- item 9: revocation
TEST_F(Lifecycle, RevokedTokensAreRefusedAtOnce) {
  auto made = c.post("/api/v1/experts", srv.admin, {{"name", "carol"}});
  ASSERT_EQ(made.status, 201);
  const std::string t1 = made.body["token"];
  const auto carol = made.body["expert"]["id"].get<std::int64_t>();
  const std::string tokens = "/api/v1/experts/" + std::to_string(carol) + "/tokens";
  auto second = c.post(tokens, srv.admin, json::object());
  ASSERT_EQ(second.status, 201);
  const std::string t2 = second.body["token"];
  const auto mallory = make_expert("mallory");
  EXPECT_EQ(c.get("/api/v1/me", t1).status, 200);  // cached as valid
  auto list = c.get(tokens, t1);
  ASSERT_EQ(list.status, 200) << list.text;
  ASSERT_EQ(list.body["tokens"].size(), 2u);
  EXPECT_FALSE(list.body["tokens"][0].contains("sha256"));
  expect_error(c.get(tokens, mallory), 403);  // another expert's tokens
  const auto id1 = list.body["tokens"][0]["id"].get<std::int64_t>();
  const auto id2 = list.body["tokens"][1]["id"].get<std::int64_t>();
  const auto revoke = [&](std::int64_t id, const std::string& who) {
    return c.post("/api/v1/tokens/" + std::to_string(id) + ":revoke", who, json::object());
  };
  expect_error(revoke(id1, mallory), 403);
  EXPECT_EQ(c.get("/api/v1/me", t1).status, 200);
  auto own = revoke(id1, t1);  // an expert revokes their own token
  ASSERT_EQ(own.status, 200) << own.text;
  EXPECT_TRUE(own.body["revoked_at"].is_string());
  expect_error(c.get("/api/v1/me", t1), 401);
  EXPECT_EQ(c.get("/api/v1/me", t2).status, 200);
  ASSERT_EQ(revoke(id2, srv.admin).status, 200);  // the admin revokes any token
  expect_error(c.get("/api/v1/me", t2), 401);
  expect_error(revoke(999, srv.admin), 404);
  srv.restart();  // and it stays revoked
  expect_error(srv.client().get("/api/v1/me", t2), 401);
}

// ---------------------------------------------------------------- item 10: one expert's duels
TEST_F(Lifecycle, OnlyTheExpertADuelWasHandedToVotesOnIt) {
  const auto alice = make_expert("alice");
  const auto bob = make_expert("bob");
  const auto id = make_campaign(none_campaign(6, 2));
  const auto hers = next(id, alice)["duel"]["id"].get<std::int64_t>();
  const auto before = test::db_snapshot(srv.db);
  expect_error(vote(hers, bob, "a", "steal"), 403);
  expect_error(vote(hers, srv.admin, "a", "steal"), 403);  // also an admin acting as an expert
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  EXPECT_NE(next(id, bob)["duel"]["id"], hers);  // bob gets a duel of his own
  EXPECT_EQ(next(id, alice)["duel"]["id"], hers);
  ASSERT_EQ(vote(hers, alice, "b", "mine").status, 201);
}

TEST_F(Lifecycle, PausedAndClosedCampaignsTakeNoVotes) {
  const auto id = make_campaign(none_campaign(6, 2));
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const std::string skip = "/api/v1/duels/" + std::to_string(duel) + ":skip";
  auto p = c.post(path(id, ":pause"), srv.admin, json::object());
  ASSERT_EQ(p.status, 200) << p.text;
  EXPECT_EQ(p.body["status"], "paused");
  EXPECT_EQ(next(id, srv.admin)["status"], "paused");
  expect_error(vote(duel, srv.admin, "a", "p1"), 409);
  expect_error(c.post(skip, srv.admin, json::object()), 409);  // nor skips
  const auto remote = make_expert("rex", "remote");
  expect_error(c.post(path(id, ":pause"), remote, json::object()), 403);
  ASSERT_EQ(c.post(path(id, ":resume"), srv.admin, json::object()).body["status"], "active");
  EXPECT_EQ(next(id, srv.admin)["duel"]["id"], duel);
  const auto v = vote(duel, srv.admin, "a", "p2");
  ASSERT_EQ(v.status, 201) << v.text;
  const auto open_duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  ASSERT_EQ(c.post(path(id, ":close"), srv.admin, json::object()).body["status"], "closed");
  EXPECT_EQ(next(id, srv.admin)["status"], "closed");
  // A closed campaign is final: skipping a duel it had given out changed its progress. The
  // worker may still be finishing a duel begun before the close ("preparing" true): wait for it,
  // or the comparison below sees that end (a sanitizer run of CI did).
  srv.idle();
  const auto progress = c.get(path(id), srv.admin).body["progress"];
  expect_error(
      c.post("/api/v1/duels/" + std::to_string(open_duel) + ":skip", srv.admin, json::object()),
      409);
  EXPECT_EQ(c.get(path(id), srv.admin).body["progress"], progress);
  expect_error(
      c.call("DELETE", "/api/v1/votes/" + std::to_string(v.body["id"].get<int>()), srv.admin), 409);
  expect_error(c.post(path(id, ":resume"), srv.admin, json::object()), 409);  // final
  expect_error(c.post(path(id, ":pause"), srv.admin, {{"x", 1}}), 400);
  // Opening it to remote voting was a 200 that showed remote.open true (an attack probe).
  expect_error(c.post(path(id, ":remote"), srv.admin, {{"open", true}}), 409);
  EXPECT_EQ(c.get(path(id), srv.admin).body["remote"]["open"], false);
  EXPECT_EQ(c.post(path(id, ":remote"), srv.admin, {{"open", false}}).status, 200);
}

TEST_F(Lifecycle, OnlyItsCreatorOrAnAdminPausesClosesOrOpensACampaign) {
  const auto eve = make_expert("eve");
  const auto admins = make_campaign(none_campaign());
  const auto hers = make_campaign(none_campaign(), eve);
  srv.idle();  // the worker has prepared both first duels
  const auto before = test::db_snapshot(srv.db);
  for (const char* verb : {":pause", ":resume", ":close"})
    expect_error(c.post(path(admins, verb), eve, json::object()), 403);
  expect_error(c.post(path(admins, ":remote"), eve, {{"open", true}}), 403);
  EXPECT_EQ(test::db_snapshot(srv.db), before);
  EXPECT_EQ(c.post(path(hers, ":pause"), eve, json::object()).body["status"], "paused");
  EXPECT_EQ(c.post(path(hers, ":resume"), srv.admin, json::object()).body["status"], "active");
}

TEST_F(Lifecycle, ASkippedDuelIsNoVoteAndAnotherComes) {
  const auto id = make_campaign(none_campaign(4, 2));
  const auto first = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  const std::string skip = "/api/v1/duels/" + std::to_string(first) + ":skip";
  const auto bob = make_expert("bob");
  expect_error(c.post(skip, bob, json::object()), 403);  // not his duel
  auto s = c.post(skip, srv.admin, json::object());
  ASSERT_EQ(s.status, 200) << s.text;
  EXPECT_TRUE(s.body["skipped"].get<bool>());
  const auto second = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  EXPECT_NE(second, first);
  expect_error(vote(first, srv.admin, "a", "late"), 409);
  ASSERT_EQ(vote(second, srv.admin, "a", "v").status, 201);
  srv.idle();
  auto camp = c.get(path(id), srv.admin).body;
  EXPECT_EQ(camp["progress"]["primary_votes"], 1);
  EXPECT_EQ(camp["progress"]["votes"], 1);
  EXPECT_EQ(c.get(path(id, "/duels"), srv.admin).body["duels"][0]["skipped"], true);
}

// ---------------------------------------------------------------- item 16: final recommendation
TEST_F(Lifecycle, CompletedCampaignRecommendsFromAllItsVotes) {
  json body = none_campaign(5, 2, 11);
  body["method"] = "la-ei";
  const auto id = make_campaign(body);
  for (int i = 0; i < 5; ++i) {
    const auto n = next(id, srv.admin);
    ASSERT_EQ(n["status"], "ready") << n;
    const auto& d = n["duel"];
    const bool a_better = d["a"]["cost"].get<double>() < d["b"]["cost"].get<double>();
    ASSERT_EQ(vote(d["id"], srv.admin, a_better ? "a" : "b", "r" + std::to_string(i)).status, 201);
  }
  srv.idle();
  auto camp = c.get(path(id), srv.admin).body;
  ASSERT_EQ(camp["status"], "completed");
  // An independent fit on all five votes gives the recommendation the campaign shows.
  const Eigen::VectorXd expected = srv.server->store().read([&](store::Repo& r) {
    const auto data = campaign::load_campaign(r, id, campaign::Load::model);
    EXPECT_EQ(data.comparisons.size(), 5u);
    engine::Optimizer opt(data.state());
    return opt.recommend();
  });
  EXPECT_NEAR(camp["recommended"]["x"].get<double>(), expected[0], 1e-9);
  EXPECT_NEAR(camp["recommended"]["y"].get<double>(), expected[1], 1e-9);
}

// ---------------------------------------------------------------- agreement, backends
TEST_F(Lifecycle, AgreementCountsTheDuelsTwoExpertsBothVoted) {
  const auto id = make_campaign(none_campaign(3, 1));
  std::vector<std::string> own;
  for (int i = 0; i < 3; ++i) {
    const auto d = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
    ASSERT_EQ(vote(d, srv.admin, i == 2 ? "tie" : "a", "o" + std::to_string(i)).status, 201);
  }
  ASSERT_EQ(c.post(path(id, ":remote"), srv.admin, {{"open", true}, {"budget", 0}}).status, 200);
  const auto rita = make_expert("rita", "remote");
  const char* hers[] = {"a", "b", "tie"};  // agrees on 1 and 3
  for (int i = 0; i < 3; ++i) {
    const auto d = next(id, rita)["duel"]["id"].get<std::int64_t>();
    ASSERT_EQ(vote(d, rita, hers[i], "x" + std::to_string(i)).status, 201);
  }
  auto a = c.get(path(id, "/agreement"), srv.admin);
  ASSERT_EQ(a.status, 200) << a.text;
  ASSERT_EQ(a.body["pairs"].size(), 1u);
  EXPECT_EQ(a.body["pairs"][0]["duels"], 3);
  EXPECT_EQ(a.body["pairs"][0]["agree"], 2);
  EXPECT_NEAR(a.body["overall"]["rate"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(a.body["experts"].size(), 2u);
  expect_error(c.get(path(id, "/agreement"), rita), 403);
}

TEST_F(Lifecycle, BackendsDescribeTheirSpaceAndScene) {
  auto b = c.get("/api/v1/backends", srv.admin);
  ASSERT_EQ(b.status, 200) << b.text;
  ASSERT_EQ(b.body["backends"].size(), 2u);
  const auto& sim = b.body["backends"][0];
  EXPECT_EQ(sim["name"], "sim");
  EXPECT_EQ(sim["default_space"].size(), 4u);
  const hw::PusherParams p;
  EXPECT_DOUBLE_EQ(sim["scene"]["goal"]["y"].get<double>(), p.goal_y_cm);
  EXPECT_DOUBLE_EQ(sim["scene"]["goal_tolerance"].get<double>(), p.success_radius_cm);
  EXPECT_DOUBLE_EQ(sim["scene"]["block_side"].get<double>(), p.side_cm);
  EXPECT_EQ(b.body["backends"][1]["name"], "none");
  EXPECT_TRUE(b.body["backends"][1]["scene"].is_null());
  expect_error(c.get("/api/v1/backends", ""), 401);
}

}  // namespace

namespace {

TEST_F(Lifecycle, TheRecommendationsPushCanBeWatchedWithoutBeingStored) {
  const auto id = make_campaign({{"name", "s"}, {"budget", 2}, {"init_duels", 1}, {"seed", 4}});
  const auto d = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  ASSERT_EQ(vote(d, srv.admin, "a", "w1").status, 201);
  srv.idle();
  const auto rec = c.get(path(id), srv.admin).body["recommended"];
  const auto exps = c.get(path(id, "/experiments"), srv.admin).body["experiments"].size();
  auto p = c.post(path(id, "/recommended:simulate"), srv.admin, json::object());
  ASSERT_EQ(p.status, 200) << p.text;
  EXPECT_EQ(p.body["params"], rec);
  EXPECT_EQ(p.body["status"], "success");
  EXPECT_EQ(p.body["trajectory"].size(), 3u);  // the fake backend's three samples
  EXPECT_EQ(c.post(path(id, "/recommended:simulate"), srv.admin, json::object()).body, p.body);
  EXPECT_EQ(c.get(path(id, "/experiments"), srv.admin).body["experiments"].size(), exps);
  const auto none = make_campaign(none_campaign());
  expect_error(c.post(path(none, "/recommended:simulate"), srv.admin, json::object()), 409);
}

// httplib Brotli-compresses "application/json" answers anew for every request (tens of ms for a
// duel with trajectories); API answers carry a charset, which it leaves alone.
TEST_F(Lifecycle, ApiAnswersAreNotRecompressedPerRequest) {
  const auto id = make_campaign({{"name", "s"}, {"budget", 2}, {"init_duels", 1}});
  const auto duel = next(id, srv.admin)["duel"]["id"].get<std::int64_t>();
  httplib::Headers h{{"Authorization", "Bearer " + srv.admin}, {"Accept-Encoding", "br, gzip"}};
  auto r = c.raw().Get(("/api/v1/duels/" + std::to_string(duel)).c_str(), h);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "");
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json; charset=utf-8");
}

}  // namespace
