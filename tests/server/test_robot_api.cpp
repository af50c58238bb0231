// Backend "robot" through the API, on the loopback fakes in process: the live state, who may
// abort and confirm a reset, a safety stop stored as a failed experiment and never put to a vote,
// and the start pose checked before a push. Each test ends its push early (abort), so no whole
// push runs here; tests/server/test_robot_process.cpp runs whole campaigns.
#include "backends/robot_backend_entry.hpp"
#include "test_support.hpp"

#include <atomic>
#include <chrono>
#include <thread>

namespace prefpush::test {
namespace {

using Clock = std::chrono::steady_clock;

struct RobotServer {
  std::string dir = temp_dir();
  backends::RobotBackendEntry* robot = nullptr;
  std::unique_ptr<App> app;
  std::string admin;
  int port = 0;

  RobotServer() {
    backends::Registry r = fake_registry();
    hw::PusherParams params;
    params.noise_enabled = false;
    auto entry = backends::RobotBackendEntry::with_fakes(params, backends::fake_cell_rig());
    robot = entry.get();
    r.add(std::move(entry));
    app = std::make_unique<App>(config(dir + "/test.db"), std::move(r));
    admin = app->services().experts.ensure_admin(std::nullopt)->token;
    app->http().bind();
    app->http().start();
    port = app->http().port();
  }
  ~RobotServer() {
    app.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

class RobotApi : public ::testing::Test {
 protected:
  RobotServer srv;
  Client c{"127.0.0.1", srv.port};

  std::int64_t make_campaign(const std::string& token, const std::string& backend = "robot") {
    auto r = c.post("/api/v1/campaigns", token,
                    {{"name", "robot"},
                     {"backend", backend},
                     {"method", "random"},
                     {"init_duels", 1},
                     {"budget", 1},
                     {"seed", 3}});
    EXPECT_EQ(r.status, 201) << r.text;
    return r.body["id"];
  }
  std::string path(std::int64_t id, const std::string& rest) {
    return "/api/v1/campaigns/" + std::to_string(id) + rest;
  }
  json state(std::int64_t id) {
    auto r = c.get(path(id, "/robot"), srv.admin);
    EXPECT_EQ(r.status, 200) << r.text;
    return r.body;
  }
  // Polls the live state (as the UI does) until `pred` holds; false after 10 s.
  bool wait_for(std::int64_t id, const std::function<bool(const json&)>& pred) {
    const auto until = Clock::now() + std::chrono::seconds(10);
    while (Clock::now() < until) {
      if (pred(state(id))) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  json experiments(std::int64_t id) {
    auto r = c.get(path(id, "/experiments"), srv.admin);
    EXPECT_EQ(r.status, 200) << r.text;
    return r.body["experiments"];
  }
  std::string make_expert(const std::string& name) {
    auto r = c.post("/api/v1/experts", srv.admin, {{"name", name}, {"role", "expert"}});
    EXPECT_EQ(r.status, 201) << r.text;
    return r.body["token"];
  }
};

auto waiting = [](const json& s) { return s["waiting_for_reset"] == true; };
auto running = [](const json& s) { return s["phase"] == "running" && s["active"] == true; };

TEST_F(RobotApi, LiveStateOfARobotCampaign) {
  auto backends = c.get("/api/v1/backends", srv.admin);
  bool listed = false;
  for (const auto& b : backends.body["backends"]) listed = listed || b["name"] == "robot";
  EXPECT_TRUE(listed) << backends.text;
  const auto id = make_campaign(srv.admin);
  // The worker starts the first push, which waits for the operator's reset.
  ASSERT_TRUE(wait_for(id, waiting)) << state(id);
  const json s = state(id);
  EXPECT_EQ(s["phase"], "waiting_for_reset");
  EXPECT_TRUE(s["active"]);
  EXPECT_EQ(s["busy_campaign_id"], id);
  EXPECT_TRUE(s["fake"]);
  const hw::PusherParams p;
  EXPECT_DOUBLE_EQ(s["expected_start"]["x"].get<double>(), p.start_x_cm);
  EXPECT_DOUBLE_EQ(s["expected_start"]["theta"].get<double>(), p.start_theta_rad);
  EXPECT_TRUE(s["stop_reason"].is_null());
  // Nothing to vote on while the push waits.
  auto n = c.call("POST", path(id, "/duels:next"), srv.admin, "");
  EXPECT_EQ(n.status, 202) << n.text;

  // Once confirmed, the push runs and the live pose is the tracked block near its start.
  ASSERT_EQ(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, running)) << state(id);
  const json r = state(id);
  ASSERT_TRUE(r["state"].is_object()) << r;
  EXPECT_NEAR(r["state"]["x"].get<double>(), p.start_x_cm, 2.0);
  EXPECT_NEAR(r["state"]["y"].get<double>(), p.start_y_cm, 2.0);
  EXPECT_EQ(r["tracked"], true);
  // A push is running: no reset to confirm now.
  expect_error(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, ""), 409, "conflict");
  ASSERT_EQ(c.call("POST", path(id, "/robot:abort"), srv.admin, "").status, 200);
}

TEST_F(RobotApi, OtherBackendsHaveNoCell) {
  const auto id = make_campaign(srv.admin, "sim");
  expect_error(c.get(path(id, "/robot"), srv.admin), 409, "conflict");
  expect_error(c.call("POST", path(id, "/robot:abort"), srv.admin, ""), 409, "conflict");
  expect_error(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, ""), 409, "conflict");
  expect_error(c.get(path(999, "/robot"), srv.admin), 404, "not_found");
  expect_error(c.get(path(id, "/robot"), ""), 401);
}

TEST_F(RobotApi, AbortAndResetAreForTheCreatorOrAnAdmin) {
  const std::string owner = make_expert("owner"), other = make_expert("other");
  const auto id = make_campaign(owner);
  ASSERT_TRUE(wait_for(id, waiting));
  EXPECT_EQ(c.get(path(id, "/robot"), other).status, 200);  // anyone who sees it
  expect_error(c.call("POST", path(id, "/robot:abort"), other, ""), 403, "permission_denied");
  expect_error(c.call("POST", path(id, "/robot:confirm-reset"), other, ""), 403,
               "permission_denied");
  expect_error(c.call("POST", path(id, "/robot:abort"), owner, R"({"why":1})"), 400);
  EXPECT_TRUE(state(id)["waiting_for_reset"]);  // the refused calls changed nothing
  ASSERT_EQ(c.call("POST", path(id, "/robot:confirm-reset"), owner, "").status, 200);
  ASSERT_TRUE(wait_for(id, running));
  ASSERT_EQ(c.call("POST", path(id, "/robot:abort"), owner, "").status, 200);
}

TEST_F(RobotApi, SafetyStopIsStoredFailedAndItsDuelRunsAgain) {
  const auto id = make_campaign(srv.admin);
  ASSERT_TRUE(wait_for(id, waiting));
  ASSERT_EQ(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, running));
  const auto a = c.call("POST", path(id, "/robot:abort"), srv.admin, "");
  ASSERT_EQ(a.status, 200) << a.text;
  // The stopped push is stored, failed, with its reason; the duel runs again (after a reset).
  ASSERT_TRUE(wait_for(id, [](const json& s) {
    return s["waiting_for_reset"] == true && s["stop_reason"].is_string();
  })) << state(id);
  EXPECT_NE(state(id)["stop_reason"].get<std::string>().find("operator abort"), std::string::npos);
  const json exps = experiments(id);
  ASSERT_EQ(exps.size(), 1u) << exps;
  EXPECT_EQ(exps[0]["status"], "safety_stop");
  EXPECT_NE(exps[0]["error"].get<std::string>().find("operator abort"), std::string::npos);
  EXPECT_TRUE(exps[0]["cost"].is_null());  // no datum for any model
  EXPECT_TRUE(exps[0]["has_trajectory"]);
  // Never offered for a vote: no duel exists, duels:next is still preparing.
  EXPECT_TRUE(c.get(path(id, "/duels"), srv.admin).body["duels"].empty());
  EXPECT_EQ(c.call("POST", path(id, "/duels:next"), srv.admin, "").status, 202);

  // The re-run of the same duel proposes the same point again (the failed push is not reused).
  ASSERT_EQ(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, running));
  ASSERT_EQ(c.call("POST", path(id, "/robot:abort"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, waiting));
  const json again = experiments(id);
  ASSERT_EQ(again.size(), 2u) << again;
  EXPECT_EQ(again[1]["status"], "safety_stop");
  EXPECT_EQ(again[1]["x"], again[0]["x"]);
  EXPECT_TRUE(c.get(path(id, "/duels"), srv.admin).body["duels"].empty());
}

TEST_F(RobotApi, AbortWhileWaitingForTheResetStartsNothing) {
  const auto id = make_campaign(srv.admin);
  ASSERT_TRUE(wait_for(id, waiting));
  ASSERT_EQ(c.call("POST", path(id, "/robot:abort"), srv.admin, "").status, 200);
  // The push did not start: nothing stored, the worker says why, the cell is free.
  ASSERT_TRUE(wait_for(id, [](const json& s) { return s["busy"] == false; })) << state(id);
  const json s = state(id);
  ASSERT_TRUE(s["last_error"].is_string()) << s;
  EXPECT_NE(s["last_error"].get<std::string>().find("aborted"), std::string::npos);
  EXPECT_TRUE(experiments(id).empty());
  // Nothing is running now: abort is refused; a confirmed reset runs the duel again.
  expect_error(c.call("POST", path(id, "/robot:abort"), srv.admin, ""), 409, "conflict");
  ASSERT_EQ(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, running)) << state(id);
  ASSERT_EQ(c.call("POST", path(id, "/robot:abort"), srv.admin, "").status, 200);
}

// Found probing: a paused campaign's push kept waiting for its reset (holding the cell from every
// other campaign) and a reset confirmed meanwhile started it.
TEST_F(RobotApi, PausingFreesTheCellAndTakesNoReset) {
  const auto id = make_campaign(srv.admin);
  ASSERT_TRUE(wait_for(id, waiting));
  ASSERT_EQ(c.call("POST", path(id, ":pause"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, [](const json& s) { return s["busy"] == false; })) << state(id);
  expect_error(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, ""), 409, "conflict");
  EXPECT_TRUE(experiments(id).empty());
  ASSERT_EQ(c.call("POST", path(id, ":resume"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, waiting)) << state(id);
  ASSERT_EQ(c.call("POST", path(id, "/robot:abort"), srv.admin, "").status, 200);
}

// An attack probe: one robot campaign waiting for its reset and another waiting for the cell
// held both shared worker threads, and a sim campaign got no duel until a push ended.
TEST_F(RobotApi, CampaignsWaitingForTheCellLeaveTheOthersTheirDuels) {
  const auto first = make_campaign(srv.admin);
  ASSERT_TRUE(wait_for(first, waiting));
  make_campaign(srv.admin);  // its push waits for the cell
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto sim = make_campaign(srv.admin, "sim");
  const auto n = c.call("POST", path(sim, "/duels:next?wait=30"), srv.admin, "");
  ASSERT_EQ(n.status, 200) << n.text;
  EXPECT_EQ(n.body["status"], "ready") << n.text;
  EXPECT_TRUE(state(first)["waiting_for_reset"]);  // the cell still waits, untouched
}

// An attack probe: after one campaign's push was aborted, another campaign's state showed that
// abort as its own last error (and its Reset button took it as a reason to be enabled).
TEST_F(RobotApi, ACampaignsStateShowsOnlyItsOwnStopsAndErrors) {
  const auto first = make_campaign(srv.admin);
  ASSERT_TRUE(wait_for(first, waiting));
  ASSERT_EQ(c.post(path(first, ":pause"), srv.admin, json::object()).status, 200);
  ASSERT_TRUE(wait_for(first, [](const json& s) { return s["last_error"].is_string(); }))
      << state(first);
  const auto second = make_campaign(srv.admin);
  ASSERT_TRUE(wait_for(second, waiting)) << state(second);
  EXPECT_TRUE(state(second)["last_error"].is_null()) << state(second);
  EXPECT_TRUE(state(second)["stop_reason"].is_null()) << state(second);
  EXPECT_TRUE(state(first)["last_error"].is_string()) << "the first keeps its own";
  ASSERT_EQ(c.call("POST", path(second, "/robot:abort"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(second, [](const json& s) { return s["last_error"].is_string(); }))
      << state(second);
}

TEST_F(RobotApi, StartPoseIsCheckedBeforeThePush) {
  const hw::PusherParams p;
  // The operator's reset leaves the block 3 cm off its start (tolerance 1 cm).
  srv.robot->set_fake_reset_pose({p.start_x_cm + 3.0, p.start_y_cm, p.start_theta_rad, 0});
  const auto id = make_campaign(srv.admin);
  ASSERT_TRUE(wait_for(id, waiting));
  ASSERT_EQ(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, "").status, 200);
  // The push does not start; the campaign waits for the next reset and says why.
  ASSERT_TRUE(wait_for(id, [](const json& s) {
    return s["last_error"].is_string() && s["waiting_for_reset"] == true;
  })) << state(id);
  const json s = state(id);
  EXPECT_NE(s["last_error"].get<std::string>().find("reset the block"), std::string::npos) << s;
  EXPECT_FALSE(s["reset_confirmed"]);
  EXPECT_TRUE(experiments(id).empty());  // the robot did not move
  EXPECT_TRUE(c.get(path(id, "/duels"), srv.admin).body["duels"].empty());
  // Put right, the push starts.
  srv.robot->set_fake_reset_pose({p.start_x_cm, p.start_y_cm, p.start_theta_rad, 0});
  ASSERT_EQ(c.call("POST", path(id, "/robot:confirm-reset"), srv.admin, "").status, 200);
  ASSERT_TRUE(wait_for(id, running)) << state(id);
  ASSERT_EQ(c.call("POST", path(id, "/robot:abort"), srv.admin, "").status, 200);
}

// A backend that pushes something real (as the cell does), counting its pushes.
class CountingCell : public FakeBackend {
 public:
  std::string name() const override { return "cell"; }
  hw::Episode run(const hw::Tau& tau, std::uint64_t seed) override {
    ++runs;
    return FakeBackend::run(tau, seed);
  }
  std::atomic<int> runs{0};
};
class CellEntry : public backends::SimBackendEntry {
 public:
  using SimBackendEntry::SimBackendEntry;
  bool simulates() const override { return false; }
};

// Found reviewing the merge: "watch the recommendation's push" called run() on any backend that
// runs pushes, so on the robot it would have been an unplanned push of the real cell. Only a
// simulator runs such extra pushes.
TEST(RobotCell, TheRecommendationIsNeverAnExtraPushOfTheCell) {
  const std::string dir = temp_dir();
  backends::Registry reg = fake_registry();
  auto cell = std::make_unique<CountingCell>();
  CountingCell* counter = cell.get();
  reg.add(std::make_unique<CellEntry>(std::move(cell)));
  {
    App app(config(dir + "/test.db"), std::move(reg));
    const std::string admin = app.services().experts.ensure_admin(std::nullopt)->token;
    app.http().bind();
    app.http().start();
    Client c{"127.0.0.1", app.http().port()};
    auto made = c.post("/api/v1/campaigns", admin,
                       {{"name", "cell"}, {"backend", "cell"}, {"budget", 2}, {"init_duels", 1}});
    ASSERT_EQ(made.status, 201) << made.text;
    const std::string path = "/api/v1/campaigns/" + std::to_string(made.body["id"].get<int>());
    auto next = c.call("POST", path + "/duels:next?wait=30&trajectories=false", admin, "");
    ASSERT_EQ(next.status, 200) << next.text;
    auto v = c.post("/api/v1/duels/" + std::to_string(next.body["duel"]["id"].get<int>()) + "/vote",
                    admin, {{"outcome", "a"}, {"vote_id", "v1"}});
    ASSERT_EQ(v.status, 201) << v.text;
    app.services().wait_idle();
    ASSERT_FALSE(c.get(path, admin).body["recommended"].is_null());
    const int before = counter->runs;
    const auto r = c.call("POST", path + "/recommended:simulate", admin, "");
    expect_error(r, 409, "conflict");
    EXPECT_NE(r.body["error"]["message"].get<std::string>().find("no simulator"),
              std::string::npos);
    EXPECT_EQ(counter->runs, before);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace
}  // namespace prefpush::test
