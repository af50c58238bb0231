// GET /campaigns/{id}/analysis and POST /campaigns/{id}/analysis:bo (issue 12, items 1-5, 7):
// the counts against the designed cost recomputed here from the experiments, ties as their own
// class, several experts, BO with the sim backend's push, and clear 4xx answers for bad input,
// empty campaigns, costs without terms.
#include <atomic>
#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "raw_http.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::json;

namespace {

class Analysis : public test::ApiFixture {
 protected:
  std::string path(std::int64_t id, const std::string& tail) {
    return "/api/v1/campaigns/" + std::to_string(id) + tail;
  }
  static double designed(const json& e, const json& w) {
    const auto& t = e["cost_terms"];
    return w["a1"].get<double>() * t["j1"].get<double>() +
           w["a2"].get<double>() * t["j2"].get<double>() +
           w["a3"].get<double>() * t["j3"].get<double>();
  }
  // A sim campaign (fake backend) with `n` votes: for the cheaper push by the campaign's
  // weights, except the iterations in `against` (the dearer one) and `ties`.
  std::int64_t voted_campaign(int n, std::set<int> against, std::set<int> ties) {
    const auto id = make_campaign({{"name", "sim"},
                                   {"budget", n},
                                   {"init_duels", 2},
                                   {"seed", 5},
                                   {"cost_weights", {{"a1", 0.1}, {"a2", 1}, {"a3", 1}}}});
    const json w = {{"a1", 0.1}, {"a2", 1.0}, {"a3", 1.0}};
    for (int i = 1; i <= n; ++i) {
      const json d = next(id, srv.admin)["duel"];
      const double ca = designed(d["a"], w), cb = designed(d["b"], w);
      std::string o = ca < cb ? "a" : "b";
      if (against.count(i)) o = o == "a" ? "b" : "a";
      if (ties.count(i)) o = "tie";
      EXPECT_EQ(vote(d["id"], srv.admin, o, "v" + std::to_string(i)).status, 201);
    }
    srv.idle();
    return id;
  }
};

TEST_F(Analysis, CountsAgainstTheDesignedCostWithTiesApart) {
  const auto id = voted_campaign(8, {3, 6}, {5});
  auto r = c.get(path(id, "/analysis"), srv.admin);
  ASSERT_EQ(r.status, 200) << r.text;
  const json& a = r.body;
  EXPECT_EQ(a["duels"], 8);
  EXPECT_EQ(a["weights"]["a1"], 0.1);
  EXPECT_EQ(a["designed"]["agree"], 5);
  EXPECT_EQ(a["designed"]["disagree"], 2);
  EXPECT_EQ(a["designed"]["tie"], 1);
  EXPECT_NEAR(a["designed"]["share"].get<double>(), 5.0 / 7.0, 1e-12);
  ASSERT_EQ(a["designed"]["by_iteration"].size(), 8u);
  EXPECT_EQ(a["designed"]["by_iteration"][2]["outcome"], "disagree");
  EXPECT_EQ(a["designed"]["by_iteration"][4]["outcome"], "tie");
  EXPECT_EQ(a["designed"]["by_iteration"][4]["choice"], "tie");
  ASSERT_EQ(a["designed"]["disagreements"].size(), 2u);
  EXPECT_EQ(a["designed"]["disagreements"][0]["iteration"], 3);
  // Every duel names both pushes, so a reader draws the terms of all duels, not only of the
  // disagreements.
  EXPECT_EQ(a["designed"]["by_iteration"][2]["a"]["experiment_id"],
            a["designed"]["disagreements"][0]["a"]["experiment_id"]);
  EXPECT_EQ(a["designed"]["by_iteration"][2]["b"]["experiment_id"],
            a["designed"]["disagreements"][0]["b"]["experiment_id"]);
  std::set<std::int64_t> pushes;
  for (const auto& e : a["experiments"]) pushes.insert(e["experiment_id"].get<std::int64_t>());
  for (const auto& it : a["designed"]["by_iteration"]) {
    EXPECT_EQ(pushes.count(it["a"]["experiment_id"].get<std::int64_t>()), 1u) << it;
    EXPECT_EQ(pushes.count(it["b"]["experiment_id"].get<std::int64_t>()), 1u) << it;
  }
  ASSERT_EQ(a["designed"]["by_terms"].size(), 7u);
  EXPECT_EQ(a["designed"]["by_terms"][6]["agree"], 5);  // all three terms = the designed cost
  int in_gaps = 0;
  for (const auto& g : a["designed"]["by_gap"])
    in_gaps += g["agree"].get<int>() + g["disagree"].get<int>() + g["tie"].get<int>();
  EXPECT_EQ(in_gaps, 8);
  EXPECT_EQ(a["designed"]["by_rank"].back()["top_fraction"], 1.0);
  EXPECT_EQ(a["designed"]["by_rank"].back()["agree"], 5);
  // Experiments sorted by learned cost, each with term shares summing to one.
  const auto& ex = a["experiments"];
  ASSERT_GE(ex.size(), 9u);
  for (std::size_t i = 1; i < ex.size(); ++i)
    EXPECT_LE(ex[i - 1]["learned_cost"].get<double>(), ex[i]["learned_cost"].get<double>());
  const auto& s = ex[0]["term_shares"];
  EXPECT_NEAR(s["j1"].get<double>() + s["j2"].get<double>() + s["j3"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(a["learned"]["folds"], 5);
  EXPECT_EQ(a["learned"]["scale"], "latent");
  // The learned cost reads EP's posterior (engine/model/learned_cost.hpp); it said "laplace".
  EXPECT_EQ(a["learned"]["model"], "ep");
  EXPECT_EQ(a["learned"]["heldout"]["tie"], 1);
  EXPECT_EQ(a["fitted_linear"]["duels_used"], 8);
  EXPECT_FALSE(a["fitted_linear"]["weights"].is_null());
  EXPECT_FALSE(a.contains("bo"));
  // Other weights from the query: a cost of J1 alone.
  auto j1 = c.get(path(id, "/analysis?weights=1,0,0&folds=3"), srv.admin);
  ASSERT_EQ(j1.status, 200) << j1.text;
  EXPECT_EQ(j1.body["designed"]["agree"], a["designed"]["by_terms"][0]["agree"]);
  EXPECT_EQ(j1.body["learned"]["folds"], 3);
}

TEST_F(Analysis, DuelsAreNumberedAsTheirCampaignNumbersThem) {
  // Another campaign's duels first, so that this campaign's duel ids are not its numbers.
  const auto other = make_campaign({{"name", "first"}, {"budget", 3}, {"init_duels", 2}});
  for (int i = 0; i < 3; ++i) next(other, srv.admin);
  const auto id = voted_campaign(4, {2}, {});
  auto h = c.get(path(id, "/history"), srv.admin);
  ASSERT_EQ(h.status, 200) << h.text;
  std::map<std::int64_t, int> seq_of;
  for (const auto& r : h.body["duels"]) seq_of[r["duel_id"].get<std::int64_t>()] = r["seq"];
  auto a = c.get(path(id, "/analysis"), srv.admin);
  ASSERT_EQ(a.status, 200) << a.text;
  const auto& designed = a.body["designed"];
  ASSERT_EQ(designed["by_iteration"].size(), 4u);
  ASSERT_EQ(designed["disagreements"].size(), 1u);
  for (const json* rows : {&designed["by_iteration"], &designed["disagreements"]})
    for (const auto& r : *rows) {
      const auto duel = r["duel_id"].get<std::int64_t>();
      ASSERT_EQ(seq_of.count(duel), 1u) << r;
      EXPECT_NE(r["duel_seq"].get<int>(), duel) << "the check needs ids other than numbers";
      EXPECT_EQ(r["duel_seq"], seq_of[duel]) << r;
    }
}

TEST_F(Analysis, EmptyCampaignAndOneVoteGiveClearAnswers) {
  const auto id = make_campaign({{"name", "sim"}, {"budget", 4}, {"init_duels", 1}});
  auto r = c.get(path(id, "/analysis"), srv.admin);
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_EQ(r.body["duels"], 0);
  EXPECT_TRUE(r.body["designed"]["share"].is_null());
  EXPECT_EQ(r.body["fitted_linear"]["unavailable"], "no votes");
  EXPECT_EQ(r.body["learned"]["unavailable"], "no votes");
  EXPECT_TRUE(r.body["learned"]["model"].is_null());
  EXPECT_TRUE(r.body["learned"]["heldout_share"].is_null());
  expect_error(c.post(path(id, "/analysis:bo"), srv.admin, json::object()), 409, "conflict");
  // One vote: in-sample figures, no held-out ones.
  const json d = next(id, srv.admin)["duel"];
  ASSERT_EQ(vote(d["id"], srv.admin, "a", "only").status, 201);
  srv.idle();
  r = c.get(path(id, "/analysis"), srv.admin);
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_EQ(r.body["duels"], 1);
  EXPECT_EQ(r.body["learned"]["folds"], 0);
  EXPECT_TRUE(r.body["learned"]["heldout_share"].is_null());
  EXPECT_EQ(r.body["learned"]["in_sample_share"], 1.0);
}

TEST_F(Analysis, AllTiesAreCountedNotDropped) {
  const auto id = voted_campaign(4, {}, {1, 2, 3, 4});
  auto r = c.get(path(id, "/analysis"), srv.admin);
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_EQ(r.body["designed"]["tie"], 4);
  EXPECT_TRUE(r.body["designed"]["share"].is_null());
  EXPECT_EQ(r.body["learned"]["in_sample"]["tie"], 4);
  EXPECT_EQ(r.body["learned"]["heldout"]["tie"], 4);
  EXPECT_TRUE(r.body["learned"]["heldout_share"].is_null());
  EXPECT_EQ(r.body["fitted_linear"]["in_sample"]["tie"], 4);
}

TEST_F(Analysis, CostsWithoutTermsAreUnscoredForTheDesignedAndLinearCost) {
  // Backend none, reports give a cost but no terms.
  const auto id = make_campaign(test::none_campaign(3, 2));
  for (int i = 0; i < 3; ++i) {
    const json d = next(id, srv.admin)["duel"];
    ASSERT_EQ(vote(d["id"], srv.admin, "a", "n" + std::to_string(i)).status, 201);
  }
  srv.idle();
  auto r = c.get(path(id, "/analysis?weights=1,1,1"), srv.admin);
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_EQ(r.body["designed"]["unscored"], 3);
  EXPECT_TRUE(r.body["designed"]["share"].is_null());
  EXPECT_EQ(r.body["fitted_linear"]["unavailable"],
            "no voted duel has the cost terms of both pushes");
  EXPECT_EQ(r.body["learned"]["in_sample"]["agree"].get<int>() +
                r.body["learned"]["in_sample"]["disagree"].get<int>(),
            3);
  // Without weights (the campaign has none): no designed block at all.
  r = c.get(path(id, "/analysis"), srv.admin);
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_TRUE(r.body["designed"].is_null());
  EXPECT_TRUE(r.body["weights"].is_null());
}

TEST_F(Analysis, BadInputIs4xx) {
  const auto id = voted_campaign(3, {}, {});
  for (const char* q :
       {"weights=1,2", "weights=-1,1,1", "weights=nan,1,1", "weights=0,0,0", "weights=1e400,1,1",
        "weights=,1,1", "weights=0x10,1,1", "weights=%201,1,1", "folds=1", "folds=x", "folds=51",
        "experts=abc", "experts=999", "experts=0", "experts=", "experts=1,1"})
    expect_error(c.get(path(id, std::string("/analysis?") + q), srv.admin), 400);
  expect_error(c.get(path(999, "/analysis"), srv.admin), 404);
  expect_error(c.get(path(id, "/analysis"), ""), 401);
  const auto rex = make_expert("rex", "remote");
  expect_error(c.get(path(id, "/analysis"), rex), 403);
  // A run through the API is bounded (it holds an HTTP worker): budget 500 x 50 seeds was taken.
  const auto twice = c.post(path(id, "/analysis:bo"), srv.admin,
                            {{"budget", 5}, {"seeds", 1}, {"experts", {1, 1}}});
  expect_error(twice, 400);  // as experts=1,1 (a review found the body took it)
  EXPECT_NE(twice.text.find("expert 1 is given twice"), std::string::npos) << twice.text;
  for (const json& b : {json{{"budget", 201}}, json{{"budget", 200}, {"seeds", 11}},
                        json{{"budget", 500}, {"seeds", 50}}}) {
    const auto r = c.post(path(id, "/analysis:bo"), srv.admin, b);
    expect_error(r, 400);
    EXPECT_NE(r.text.find("body.budget"), std::string::npos) << r.text;
  }
  for (const json& b :
       {json{{"budget", 1}}, json{{"seeds", 0}}, json{{"method", "nope"}}, json{{"budget", "ten"}},
        json{{"extra", 1}}, json{{"folds", 1}}, json{{"weights", {{"a1", 1}}}},
        json{{"experts", {"x"}}}, json{{"experts", json::array()}}})  // as experts= (a probe)
    expect_error(c.post(path(id, "/analysis:bo"), srv.admin, b), 400);
  expect_error(c.post(path(999, "/analysis:bo"), srv.admin, json::object()), 404);
}

// A run holds a core for as long as it takes: one run per expert at a time (two in all), a
// second is refused at once.
TEST_F(Analysis, ASecondBoRunOfTheSameExpertIsRefusedWhileTheFirstGoes) {
  const auto id = voted_campaign(6, {}, {});
  std::atomic<int> first_status{0};
  std::atomic<bool> first_done{false};
  std::thread first([&] {
    auto own = srv.client();
    first_status =
        own.post(path(id, "/analysis:bo"), srv.admin, {{"budget", 100}, {"seeds", 5}}).status;
    first_done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto second = c.post(path(id, "/analysis:bo"), srv.admin, {{"budget", 10}, {"seeds", 1}});
  // A campaign that does not exist is told so, not 429 (the place was asked for first).
  const auto missing = c.post(path(9999, "/analysis:bo"), srv.admin, {{"budget", 10}});
  const bool overlapped = !first_done;  // the first was still going when the second came
  first.join();
  EXPECT_EQ(first_status, 200);
  ASSERT_TRUE(overlapped) << "the first run ended within 300 ms: make it longer";
  expect_error(second, 429, "too_many_runs");
  expect_error(missing, 404);
  // Once it has ended, the next one runs.
  EXPECT_EQ(c.post(path(id, "/analysis:bo"), srv.admin, {{"budget", 10}, {"seeds", 1}}).status,
            200);
}

// An analysis holds a worker and a core for as long as its fits take: one per expert at a time
// (two in all), a second is refused at once. Before, each request nobody waited for went on
// computing, and a few dozen of them held every HTTP worker.
TEST_F(Analysis, ASecondAnalysisOfTheSameExpertIsRefusedWhileTheFirstIsComputed) {
  const auto id = voted_campaign(40, {4, 9, 17, 30}, {});
  const std::string slow = path(id, "/analysis?folds=40");  // 41 fits of the learned cost
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::atomic<int> first_status{0};
  std::atomic<bool> first_done{false};
  std::thread first([&] {
    auto own = srv.client();
    do {  // a probe below may hold the place for a moment
      first_status = own.get(slow, srv.admin).status;
      if (first_status == 429) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } while (first_status == 429 && std::chrono::steady_clock::now() < deadline);
    first_done = true;
  });
  // Quick analyses of the same expert until one is refused while the first one goes.
  std::optional<test::Reply> refused;
  while (!refused && !first_done && std::chrono::steady_clock::now() < deadline) {
    auto r = c.get(path(id, "/analysis?folds=2"), srv.admin);
    if (r.status == 429) refused = std::move(r);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // While it goes, the same expert's request for a campaign that does not exist, or naming an
  // expert without votes, is told so, not 429 (before, the place was asked for first); another
  // expert's analysis runs.
  const auto missing = c.get(path(9999, "/analysis"), srv.admin);
  const auto bad = c.get(path(id, "/analysis?folds=1"), srv.admin);
  const auto non_voter = c.get(path(id, "/analysis?experts=424242"), srv.admin);
  const auto other = c.get(path(id, "/analysis"), make_expert("eve", "expert"));
  const bool still_going = !first_done;
  first.join();
  EXPECT_EQ(first_status, 200);
  ASSERT_TRUE(refused) << "no second analysis was refused while the first went";
  expect_error(*refused, 429, "too_many_runs");
  ASSERT_TRUE(still_going) << "the first analysis ended before the checks: make it longer";
  expect_error(missing, 404);
  expect_error(bad, 400);
  expect_error(non_voter, 400);  // before, 429: the expert was checked after the place
  EXPECT_EQ(other.status, 200) << other.text;
  EXPECT_EQ(c.get(path(id, "/analysis"), srv.admin).status, 200);  // once it has ended
}

// A run whose client left (a closed page) stops and frees its place: before, the longest run
// allowed over HTTP (2,000 evaluations: a minute of a core) went on to the end, for nobody.
TEST_F(Analysis, ABoRunStopsWhenItsClientCloses) {
  const auto id = voted_campaign(6, {}, {});
  {
    test::RawSocket s(srv.port);
    const std::string body = R"({"budget": 200, "seeds": 10})";
    ASSERT_TRUE(s.send("POST " + path(id, "/analysis:bo") +
                       " HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + srv.admin +
                       "\r\nContent-Type: application/json\r\nContent-Length: " +
                       std::to_string(body.size()) + "\r\n\r\n" + body));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    // The run is going: the same expert's next one is refused.
    expect_error(c.post(path(id, "/analysis:bo"), srv.admin, {{"budget", 10}, {"seeds", 1}}), 429,
                 "too_many_runs");
  }  // the socket closes here
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  int status = 429;
  while (status == 429 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    status = c.post(path(id, "/analysis:bo"), srv.admin, {{"budget", 10}, {"seeds", 1}}).status;
  }
  EXPECT_EQ(status, 200) << "the abandoned run still holds its place after 10 s";
}

// An analysis whose client left stops at its next fit and frees its place: before, it went on
// to the end, for nobody, and the same expert's next analysis got 429 until then.
TEST_F(Analysis, AnAnalysisStopsWhenItsClientCloses) {
  const auto id = voted_campaign(60, {4, 9, 17, 30, 51}, {});
  const std::string slow = path(id, "/analysis?folds=30");  // 31 fits of the learned cost
  const auto t0 = std::chrono::steady_clock::now();
  {
    const auto whole = c.get(slow, srv.admin);  // how long the whole analysis takes
    ASSERT_EQ(whole.status, 200) << whole.text;
  }
  const double whole_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_GT(whole_s, 1.0) << "the analysis takes " << whole_s << " s: make it longer";
  {
    test::RawSocket s(srv.port);
    ASSERT_TRUE(s.send("GET " + slow + " HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                       srv.admin + "\r\n\r\n"));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    expect_error(c.get(path(id, "/analysis"), srv.admin), 429, "too_many_runs");  // it goes
  }  // the socket closes here
  const auto closed = std::chrono::steady_clock::now();
  int status = 429;
  while (status == 429 && std::chrono::steady_clock::now() - closed < std::chrono::seconds(30)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    status = c.get(path(id, "/analysis?folds=2"), srv.admin).status;
  }
  const double freed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - closed).count();
  EXPECT_EQ(status, 200);
  // Freed within a fit or two, not after the rest of the analysis.
  EXPECT_LT(freed_s, 0.5 * whole_s)
      << "freed after " << freed_s << " s of a " << whole_s << " s analysis";
}

TEST_F(Analysis, BoOnTheLearnedCostRunsTheOptimumOnTheSimBackend) {
  const auto id = voted_campaign(6, {}, {});
  auto r = c.post(path(id, "/analysis:bo"), srv.admin, {{"budget", 10}, {"seeds", 2}});
  ASSERT_EQ(r.status, 200) << r.text;
  const json& bo = r.body["bo"];
  EXPECT_EQ(bo["method"], "bo-ei");
  ASSERT_EQ(bo["curve"].size(), 10u);
  for (std::size_t k = 1; k < bo["curve"].size(); ++k)
    EXPECT_LE(bo["curve"][k]["mean"].get<double>(), bo["curve"][k - 1]["mean"].get<double>());
  // The optimum is no worse than the best either seed reached, and its push was run.
  for (const auto& s : bo["seed_best"])
    EXPECT_LE(bo["optimum"]["learned_cost"].get<double>(), s.get<double>());
  EXPECT_EQ(bo["optimum"]["push"]["status"], "success");
  EXPECT_EQ(bo["optimum"]["push"]["trajectory"].size(), 3u);
  ASSERT_EQ(bo["campaign"].size(), r.body["experiments"].size());
  // The campaign's own pushes remapped: the last best is the lowest learned cost of them all.
  double lowest = 1e300;
  for (const auto& e : r.body["experiments"])
    lowest = std::min(lowest, e["learned_cost"].get<double>());
  EXPECT_DOUBLE_EQ(bo["campaign"].back()["best"].get<double>(), lowest);
}

TEST_F(Analysis, SeveralExpertsAgreementAndEachAgainstTheOthers) {
  const auto id = voted_campaign(3, {}, {3});
  ASSERT_EQ(c.post(path(id, ":remote"), srv.admin, {{"open", true}, {"budget", 0}}).status, 200);
  const auto rita = make_expert("rita", "remote");
  std::vector<json> duels;
  auto mine = c.get(path(id, "/analysis"), srv.admin).body["designed"]["by_iteration"];
  for (int i = 0; i < 3; ++i) {
    const auto d = next(id, rita)["duel"]["id"].get<std::int64_t>();
    // Rita agrees with the admin on the first two duels and answers b on the third.
    std::string o = "b";
    for (const auto& row : mine)
      if (row["duel_id"] == d && i < 2) o = row["choice"];
    ASSERT_EQ(vote(d, rita, o, "r" + std::to_string(i)).status, 201);
  }
  srv.idle();
  auto r = c.get(path(id, "/analysis"), srv.admin);
  ASSERT_EQ(r.status, 200) << r.text;
  const auto& e = r.body["experts"];
  ASSERT_EQ(e["pairs"].size(), 1u);
  EXPECT_EQ(e["pairs"][0]["common_duels"], 3);
  EXPECT_EQ(e["pairs"][0]["agree"], 2);
  ASSERT_EQ(e["against_others"].size(), 2u);
  for (const auto& x : e["against_others"]) {
    EXPECT_EQ(x["duels"], 3);
    EXPECT_EQ(x["others_votes"], 3);
    EXPECT_TRUE(x["unavailable"].is_null());
  }
  // The experts filter: every vote of both (6), not only the campaign's own (3).
  const auto ids = std::to_string(e["against_others"][0]["expert_id"].get<std::int64_t>()) + "," +
                   std::to_string(e["against_others"][1]["expert_id"].get<std::int64_t>());
  auto both = c.get(path(id, "/analysis?experts=" + ids), srv.admin);
  ASSERT_EQ(both.status, 200) << both.text;
  EXPECT_EQ(both.body["duels"], 6);
}

// The page that waits for an analysis reads how far it is: each fit, and each BO seed, as an
// analysis-progress event of the campaign about its caller (before, only "Computing…" for the
// minutes a campaign of a few hundred duels takes).
TEST_F(Analysis, EachStepIsToldAsAnEventAboutTheCaller) {
  const auto id = voted_campaign(6, {}, {});
  std::atomic<bool> connected{false};
  std::string received;
  const std::string last = R"("run":"bo","stage":"bo","step":2,"steps":2)";
  std::thread listener([&] {
    httplib::Client sse("127.0.0.1", srv.port);
    sse.set_read_timeout(60, 0);
    httplib::Headers h{{"Authorization", "Bearer " + srv.admin}};
    sse.Get(path(id, "/events").c_str(), h, [&](const char* data, size_t n) {
      received.append(data, n);
      connected = true;
      return received.find(last) == std::string::npos;
    });
  });
  while (!connected) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(c.get(path(id, "/analysis?folds=2"), srv.admin).status, 200);
  const auto bo = c.post(path(id, "/analysis:bo"), srv.admin,
                         {{"method", "random"}, {"budget", 4}, {"seeds", 2}, {"folds", 2}});
  ASSERT_EQ(bo.status, 200) << bo.text;
  listener.join();
  std::vector<json> told;
  for (auto at = received.find("event: analysis-progress\n"); at != std::string::npos;
       at = received.find("event: analysis-progress\n", at + 1)) {
    const auto data = received.find("data: ", at) + 6;
    told.push_back(json::parse(received.substr(data, received.find('\n', data) - data)));
  }
  const auto me = c.get("/api/v1/me", srv.admin).body["id"];
  std::vector<std::string> steps;
  for (const json& e : told) {
    EXPECT_EQ(e["expert_id"], me) << e;
    steps.push_back(e["run"].get<std::string>() + ":" + e["stage"].get<std::string>() + " " +
                    std::to_string(e["step"].get<int>()) + "/" +
                    std::to_string(e["steps"].get<int>()));
  }
  EXPECT_EQ(steps, (std::vector<std::string>{
                       "analysis:learned cost 1/3", "analysis:learned cost 2/3",
                       "analysis:learned cost 3/3", "bo:learned cost 1/3", "bo:learned cost 2/3",
                       "bo:learned cost 3/3", "bo:bo 1/2", "bo:bo 2/2"}))
      << received;
}

}  // namespace
