// Backend robot end to end with the real binary: `prefpush serve --fake-rig` and a whole
// campaign voted by the oracle script (which also confirms each reset), the reference runner
// (`prefpush runner --fake-rig`) driving a backend-none campaign, and bad rig files refused at
// start. Pushes run in real time through the loopback fakes (each up to 20 s), hence slow.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "child_process.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::Child;
using test::json;
using test::Reaper;
using test::slurp;
using test::wait_exit;

namespace {

const std::string kAdmin = "pp_test_admin_token_0123456789abcdef";

std::string write_token(const std::string& dir) {
  const std::string path = dir + "/admin.token";
  std::ofstream(path) << kAdmin << "\n";
  return path;
}

// Every experiment in a duel completed; every safety-stopped one is in none.
void expect_failed_pushes_never_in_a_duel(test::Client& c, std::int64_t id) {
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  const json exps = c.get(base + "/experiments", kAdmin).body["experiments"];
  const json duels = c.get(base + "/duels", kAdmin).body["duels"];
  std::map<std::int64_t, std::string> status;
  for (const auto& e : exps) status[e["id"]] = e["status"];
  ASSERT_FALSE(duels.empty());
  for (const auto& d : duels)
    for (const char* side : {"a", "b"}) {
      const std::int64_t e = d[side]["id"];
      EXPECT_NE(status[e], "safety_stop") << d;
      EXPECT_NE(status[e], "pending") << d;
    }
}

// The four time constants in the pusher's box.
json pusher_space() {
  const hw::PusherParams box;
  json space = json::array();
  for (std::size_t i = 0; i < 4; ++i)
    space.push_back(
        {{"name", hw::kTauNames[i]}, {"low", box.tau_min[i]}, {"high", box.tau_max[i]}});
  return space;
}

// A random-method campaign on backend none (pushes for a runner), 1 initial duel, budget 2.
std::int64_t make_backend_none_campaign(test::Client& c) {
  auto cr = c.post("/api/v1/campaigns", kAdmin,
                   {{"name", "lab"},
                    {"backend", "none"},
                    {"method", "random"},
                    {"space", pusher_space()},
                    {"init_duels", 1},
                    {"budget", 2},
                    {"seed", 5}});
  EXPECT_EQ(cr.status, 201) << cr.text;
  return cr.status == 201 ? cr.body["id"].get<std::int64_t>() : -1;
}

// `prefpush serve` with a backend-none campaign, and `prefpush runner --fake-rig` serving it.
struct ServerAndRunner {
  std::string dir = test::temp_dir();
  std::string token_file = write_token(dir);
  Child server, runner;
  Reaper reaper;  // runner first, then server
  std::unique_ptr<test::Client> client;
  std::int64_t id = -1;
  ServerAndRunner() {
    server = test::start_prefpush({"serve", "--port", "0", "--db", dir + "/none.db",
                                   "--admin-token-file", token_file, "--log", dir + "/access.log"},
                                  true);
    reaper.pids = {server.pid};
    if (server.port <= 0) return;
    client = std::make_unique<test::Client>("127.0.0.1", server.port);
    id = make_backend_none_campaign(*client);
    if (id <= 0) return;
    runner = test::start_prefpush(
        {"runner", "--url", "http://127.0.0.1:" + std::to_string(server.port), "--token-file",
         token_file, "--fake-rig", "--campaign", std::to_string(id)},
        false, dir + "/runner.err");
    reaper.pids.insert(reaper.pids.begin(), runner.pid);
  }
};

}  // namespace

TEST(RobotProcess, BadRigFilesAreRefusedAtStart) {
  const std::string bin = PREFPUSH_BINARY;
  const std::string dir = test::temp_dir();
  std::ofstream(dir + "/bad.json") << R"({"rsi_period_s": 0.5})";
  std::ofstream(dir + "/unknown.json") << R"({"natnet_port": 1510})";
  std::ofstream(dir + "/notjson.json") << "{";
  std::string err;
  EXPECT_EQ(
      test::run_command(bin + " serve --db " + dir + "/x.db --rig " + dir + "/bad.json 2>&1", &err),
      2);
  EXPECT_NE(err.find("rsi_period_s"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(test::run_command(
                bin + " serve --db " + dir + "/x.db --rig " + dir + "/unknown.json 2>&1", &err),
            2);
  EXPECT_NE(err.find("natnet_port"), std::string::npos) << err;
  EXPECT_EQ(test::run_command(
                bin + " serve --db " + dir + "/x.db --rig " + dir + "/notjson.json 2>&1", &err),
            2);
  EXPECT_NE(err.find("not JSON"), std::string::npos) << err;
  EXPECT_EQ(test::run_command(bin + " serve --db " + dir + "/x.db --rig /no/such.json 2>&1", &err),
            2);
  EXPECT_NE(err.find("cannot read"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.db"));  // nothing started
  // The runner: a cell is required, and a URL.
  const std::string tok = write_token(dir);
  EXPECT_EQ(test::run_command(
                bin + " runner --url http://127.0.0.1:1 --token-file " + tok + " 2>&1", &err),
            2);
  EXPECT_NE(err.find("--fake-rig"), std::string::npos) << err;
  EXPECT_EQ(test::run_command(
                bin + " runner --url ftp://x --token-file " + tok + " --fake-rig 2>&1", &err),
            2);
  EXPECT_EQ(
      test::run_command(
          bin + " runner --url http://127.0.0.1:1 --token-file /no/file --fake-rig 2>&1", &err),
      2);
  std::filesystem::remove_all(dir);
}

TEST(RobotProcess, WholeCampaignOnTheFakesWithTheOracle) {
  const std::string dir = test::temp_dir();
  const std::string tok = write_token(dir);
  Child s =
      test::start_prefpush({"serve", "--port", "0", "--db", dir + "/robot.db", "--admin-token-file",
                            tok, "--fake-rig", "--log", dir + "/access.log"},
                           true, dir + "/serve.err");
  Reaper reaper{{s.pid}};
  ASSERT_GT(s.port, 0) << s.first_lines;
  {
    test::Client c("127.0.0.1", s.port);
    const auto b = c.get("/api/v1/backends", kAdmin);
    EXPECT_NE(b.text.find("\"robot\""), std::string::npos) << b.text;
  }
  std::string out;
  const std::string cmd = std::string("python3 ") + PREFPUSH_ORACLE_SCRIPT +
                          " --url http://127.0.0.1:" + std::to_string(s.port) + " --token-file " +
                          tok +
                          " --function sim --backend robot --confirm-resets --method random"
                          " --budget 2 --init 1 --seed 4 2>" +
                          dir + "/oracle.log";
  const int rc = test::run_command(cmd, &out);
  std::string log;
  {
    std::ifstream f(dir + "/oracle.log");
    log.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  ASSERT_EQ(rc, 0) << out << log << slurp(dir + "/serve.err");
  const json summary = json::parse(out);
  EXPECT_EQ(summary["status"], "completed") << out;
  EXPECT_EQ(summary["votes"], 2) << out;
  test::Client c("127.0.0.1", s.port);
  expect_failed_pushes_never_in_a_duel(c, summary["campaign_id"]);
  const json exps = c.get("/api/v1/campaigns/" + std::to_string(summary["campaign_id"].get<int>()) +
                              "/experiments",
                          kAdmin)
                        .body["experiments"];
  for (const auto& e : exps)
    if (e["status"] != "safety_stop") {
      EXPECT_TRUE(e["cost"].is_number()) << e;
      EXPECT_TRUE(e["has_trajectory"]) << e;
    }
  reaper.pids.clear();
  ::kill(s.pid, SIGTERM);
  EXPECT_EQ(wait_exit(s.pid), 0);
  std::filesystem::remove_all(dir);
}

TEST(RobotProcess, ReferenceRunnerDrivesTheFakesForABackendNoneCampaign) {
  ServerAndRunner w;
  ASSERT_GT(w.id, 0) << w.server.first_lines;
  test::Client& c = *w.client;
  const std::int64_t id = w.id;
  // The expert: votes for the cheaper push once the runner has reported both.
  int votes = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(4);
  while (votes < 2 && std::chrono::steady_clock::now() < until) {
    auto n =
        c.call("POST", "/api/v1/campaigns/" + std::to_string(id) + "/duels:next?trajectories=false",
               kAdmin, "");
    ASSERT_TRUE(n.status == 200 || n.status == 202) << n.text;
    if (n.body["status"] != "ready") {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    const json d = n.body["duel"];
    json a, b;
    while (std::chrono::steady_clock::now() < until) {
      a = c.get("/api/v1/experiments/" + std::to_string(d["a"]["id"].get<int>()) +
                    "?trajectory=false",
                kAdmin)
              .body;
      b = c.get("/api/v1/experiments/" + std::to_string(d["b"]["id"].get<int>()) +
                    "?trajectory=false",
                kAdmin)
              .body;
      if (a["status"] == "reported" && b["status"] == "reported") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    ASSERT_EQ(a["status"], "reported") << a << slurp(w.dir + "/runner.err");
    ASSERT_EQ(b["status"], "reported") << b;
    for (const json* e : {&a, &b}) {
      EXPECT_TRUE((*e)["has_trajectory"]) << *e;
      EXPECT_TRUE((*e)["cost_terms"].is_object()) << *e;
      EXPECT_TRUE((*e)["metrics"].contains("failed_attempts")) << *e;
    }
    const std::string outcome = a["cost"].get<double>() <= b["cost"].get<double>() ? "a" : "b";
    auto v = c.post("/api/v1/duels/" + std::to_string(d["id"].get<int>()) + "/vote", kAdmin,
                    {{"outcome", outcome}, {"vote_id", "v" + std::to_string(votes)}});
    ASSERT_EQ(v.status, 201) << v.text;
    ++votes;
  }
  EXPECT_EQ(votes, 2);
  auto camp = c.get("/api/v1/campaigns/" + std::to_string(id), kAdmin);
  EXPECT_EQ(camp.body["status"], "completed") << camp.text << slurp(w.dir + "/runner.err");
  w.reaper.pids.clear();
  ::kill(w.runner.pid, SIGTERM);
  wait_exit(w.runner.pid);
  ::kill(w.server.pid, SIGTERM);
  EXPECT_EQ(wait_exit(w.server.pid), 0);
  std::filesystem::remove_all(w.dir);
}

// Ctrl-C on a runner in the middle of a push used to leave the experiment claimed ("running")
// for good: no other runner would take it. Now the runner stops the push and hands it back.
TEST(RobotProcess, AnInterruptedRunnerHandsItsClaimedPushBack) {
  ServerAndRunner w;
  ASSERT_GT(w.id, 0) << w.server.first_lines;
  test::Client& c = *w.client;
  const std::int64_t id = w.id;
  const std::string exps = "/api/v1/campaigns/" + std::to_string(id) + "/experiments";
  auto claimed = [&] {
    const json list = c.get(exps, kAdmin).body;  // kept: a range-for over a temporary's [] dangles
    int n = 0;
    for (const auto& e : list["experiments"]) n += e["status"] == "running" ? 1 : 0;
    return n;
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (claimed() == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(claimed(), 1) << c.get(exps, kAdmin).text << slurp(w.dir + "/runner.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the push
  w.reaper.pids.erase(w.reaper.pids.begin());
  ::kill(w.runner.pid, SIGINT);
  EXPECT_EQ(wait_exit(w.runner.pid), 128 + SIGINT);
  const std::string err = slurp(w.dir + "/runner.err");
  EXPECT_NE(err.find("signal 2, stopping"), std::string::npos) << err;
  EXPECT_EQ(claimed(), 0) << c.get(exps, kAdmin).text << err;
  const json after = c.get(exps, kAdmin).body;
  for (const auto& e : after["experiments"])
    EXPECT_TRUE(e["status"] == "pending" || e["status"] == "reported") << e;
  ::kill(w.server.pid, SIGTERM);
  EXPECT_EQ(wait_exit(w.server.pid), 0);
  std::filesystem::remove_all(w.dir);
}

// A CLI review found three ways the runner waited or failed for the wrong reason: the address as
// serve's banner prints it (a trailing slash) failed as "cannot reach the server", a campaign it
// can never serve (none such, or another backend) was an idle wait with exit 0, and with stdin
// closed a cell whose resets need confirming hung before its first push.
TEST(RobotProcess, TheRunnerRefusesWhatItCanNeverServe) {
  const std::string bin = PREFPUSH_BINARY;
  const std::string dir = test::temp_dir();
  const std::string tok = write_token(dir);
  Child s = test::start_prefpush({"serve", "--port", "0", "--db", dir + "/r.db",
                                  "--admin-token-file", tok, "--log", dir + "/access.log"},
                                 true);
  Reaper reaper{{s.pid}};
  ASSERT_GT(s.port, 0) << s.first_lines;
  test::Client c("127.0.0.1", s.port);
  const std::int64_t none = make_backend_none_campaign(c);
  ASSERT_GT(none, 0);
  auto sim = c.post(
      "/api/v1/campaigns", kAdmin,
      {{"name", "sim"}, {"backend", "sim"}, {"method", "random"}, {"space", pusher_space()}});
  ASSERT_EQ(sim.status, 201) << sim.text;
  const std::string url = "http://127.0.0.1:" + std::to_string(s.port);
  const std::string runner = "timeout 60 " + bin + " runner --token-file " + tok + " --fake-rig ";
  std::string err;
  EXPECT_EQ(test::run_command(runner + "--url " + url + "/ --campaign 999 2>&1", &err), 2);
  EXPECT_NE(err.find("--campaign 999: no such campaign"), std::string::npos) << err;
  EXPECT_EQ(test::run_command(runner + "--url " + url + " --campaign " +
                                  std::to_string(sim.body["id"].get<std::int64_t>()) + " 2>&1",
                              &err),
            2);
  EXPECT_NE(err.find("its backend is sim"), std::string::npos) << err;
  for (const std::string& bad : std::vector<std::string>{url + "/api/v1", url + "0000000",
                                                         "http://[::1", "http://[fe80::1]:8080"}) {
    EXPECT_EQ(test::run_command(runner + "--url '" + bad + "' 2>&1", &err), 2) << bad;
    EXPECT_NE(err.find("--url: give the server as http://HOST:PORT"), std::string::npos) << err;
  }
  std::ofstream(dir + "/confirm.json") << R"({"require_reset_confirmation": true})";
  EXPECT_EQ(test::run_command(runner + "--url " + url + " --rig " + dir + "/confirm.json" +
                                  " --campaign " + std::to_string(none) + " < /dev/null 2>&1",
                              &err),
            1);
  EXPECT_NE(err.find("standard input closed: no reset can be confirmed"), std::string::npos) << err;
  const json exps =
      c.get("/api/v1/campaigns/" + std::to_string(none) + "/experiments", kAdmin).body;
  for (const auto& e : exps["experiments"]) EXPECT_EQ(e["status"], "pending") << e;
  reaper.pids.clear();
  ::kill(s.pid, SIGTERM);
  EXPECT_EQ(wait_exit(s.pid), 0);
  std::filesystem::remove_all(dir);
}
