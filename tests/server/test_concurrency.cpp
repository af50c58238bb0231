// Concurrency: 20 clients voting at once lose no vote; campaigns proceed in parallel.
#include <gtest/gtest.h>

#include <mutex>
#include <set>
#include <thread>

#include "test_support.hpp"

using namespace prefpush;
using test::json;

TEST(Concurrency, TwentyClientsVotingAtOnceLoseNoVote) {
  test::TestServer srv;
  auto admin = srv.client();
  constexpr int kClients = 20, kRounds = 5;
  std::vector<std::string> tokens;
  for (int i = 0; i < kClients; ++i) {
    auto r = admin.post("/api/v1/experts", srv.admin, {{"name", "e" + std::to_string(i)}});
    ASSERT_EQ(r.status, 201);
    tokens.push_back(r.body["token"]);
  }
  json body = {
      {"name", "crowd"},    {"backend", "none"},
      {"method", "random"}, {"space", json::array({{{"name", "x"}, {"low", 0.0}, {"high", 1.0}}})},
      {"init_duels", 1},    {"budget", kClients * kRounds},
      {"seed", 5}};
  const auto id = admin.post("/api/v1/campaigns", srv.admin, body).body["id"].get<int>();
  std::mutex m;
  std::set<std::int64_t> acknowledged;
  std::vector<std::string> failures;
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i)
    threads.emplace_back([&, i] {
      test::Client c = srv.client();
      for (int k = 0; k < kRounds; ++k) {
        auto n = c.call(
            "POST",
            "/api/v1/campaigns/" + std::to_string(id) + "/duels:next?wait=60&trajectories=false",
            tokens[static_cast<std::size_t>(i)], "");
        if (n.body.value("status", "") != "ready") {
          std::lock_guard lk(m);
          failures.push_back("next: " + n.text);
          return;
        }
        test::report_pending(c, tokens[static_cast<std::size_t>(i)], n.body["duel"]);
        const auto duel = n.body["duel"]["id"].get<int>();
        auto v = c.post("/api/v1/duels/" + std::to_string(duel) + "/vote",
                        tokens[static_cast<std::size_t>(i)],
                        {{"outcome", k % 2 ? "a" : "b"},
                         {"vote_id", "c" + std::to_string(i) + "-" + std::to_string(k)}});
        std::lock_guard lk(m);
        if (v.status == 201)
          acknowledged.insert(v.body["id"].get<std::int64_t>());
        else
          failures.push_back("vote: " + v.text);
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_TRUE(failures.empty()) << failures.front();
  EXPECT_EQ(acknowledged.size(), static_cast<std::size_t>(kClients * kRounds));
  srv.idle();
  auto log = admin.get("/api/v1/campaigns/" + std::to_string(id) + "/votes", srv.admin);
  std::set<std::int64_t> stored;
  for (const auto& v : log.body["votes"]) stored.insert(v["id"].get<std::int64_t>());
  EXPECT_EQ(stored, acknowledged);
  auto camp = admin.get("/api/v1/campaigns/" + std::to_string(id), srv.admin).body;
  EXPECT_EQ(camp["progress"]["primary_votes"], kClients * kRounds);
  EXPECT_EQ(camp["status"], "completed");
}

TEST(Concurrency, CampaignsProceedInParallel) {
  test::TestServer srv;
  constexpr int kCampaigns = 4, kVotes = 6;
  std::vector<std::thread> threads;
  std::vector<int> done(kCampaigns, 0);
  for (int c = 0; c < kCampaigns; ++c)
    threads.emplace_back([&, c] {
      test::Client cl = srv.client();
      json body = {{"name", "p" + std::to_string(c)},
                   {"backend", "none"},
                   {"space", json::array({{{"name", "x"}, {"low", 0.0}, {"high", 1.0}}})},
                   {"init_duels", 2},
                   {"budget", kVotes},
                   {"seed", c}};
      const auto id = cl.post("/api/v1/campaigns", srv.admin, body).body["id"].get<int>();
      for (int k = 0; k < kVotes; ++k) {
        auto n = cl.call(
            "POST",
            "/api/v1/campaigns/" + std::to_string(id) + "/duels:next?wait=60&trajectories=false",
            srv.admin, "");
        if (n.body.value("status", "") != "ready") return;
        test::report_pending(cl, srv.admin, n.body["duel"]);
        auto v = cl.post(
            "/api/v1/duels/" + std::to_string(n.body["duel"]["id"].get<int>()) + "/vote", srv.admin,
            {{"outcome", "a"}, {"vote_id", std::to_string(c) + "x" + std::to_string(k)}});
        if (v.status == 201) ++done[static_cast<std::size_t>(c)];
      }
    });
  for (auto& t : threads) t.join();
  for (int c = 0; c < kCampaigns; ++c) EXPECT_EQ(done[static_cast<std::size_t>(c)], kVotes);
}
