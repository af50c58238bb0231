// Load benchmark of the REST API on loopback: 50 concurrent keep-alive clients; p50/p99 latency
// and throughput of vote POST and of a prepared duels:next. A bounded C++ client (no wrk):
// requests only to 127.0.0.1, a fixed count per client, each phase capped in time.
//
//   build/release/tests/bench/bench_server_load [--clients 50] [--requests 100]
//
// The server runs in this process on a free port with a temporary database (synchronous=FULL,
// so every vote is an fsync'd commit before its answer).
#include "app.hpp"  // before httplib.h (glibc's _res macro vs Eigen)

#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "backend/sim_backend.hpp"

using namespace prefpush;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  std::string name;
  std::vector<double> ms;
  double seconds = 0;
  int errors = 0;
  std::size_t bytes = 0;
};

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(v.size() - 1, p * (v.size() - 1) + 0.5));
  return v[i];
}

void report(const Stats& s) {
  const double rps = s.ms.size() / s.seconds;
  std::printf(
      "%-34s n=%5zu  p50=%7.2f ms  p99=%7.2f ms  max=%7.2f ms  %8.0f req/s  errors=%d  "
      "avg body %zu B\n",
      s.name.c_str(), s.ms.size(), pct(s.ms, 0.5), pct(s.ms, 0.99),
      s.ms.empty() ? 0.0 : *std::max_element(s.ms.begin(), s.ms.end()), rps, s.errors,
      s.ms.empty() ? 0 : s.bytes / s.ms.size());
  std::cout << "JSON "
            << json{{"phase", s.name},           {"n", s.ms.size()}, {"p50_ms", pct(s.ms, 0.5)},
                    {"p99_ms", pct(s.ms, 0.99)}, {"rps", rps},       {"errors", s.errors}}
                   .dump()
            << std::endl;
}

// Runs `clients` threads, each doing `requests` calls of `one(client_index, k, cli)`; each call
// returns (ok, body bytes).
template <class F>
Stats phase(const std::string& name, int port, int clients, int requests, F one) {
  Stats s;
  s.name = name;
  std::vector<std::vector<double>> per(static_cast<std::size_t>(clients));
  std::atomic<int> errors{0};
  std::atomic<std::size_t> bytes{0};
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  const auto cap = std::chrono::seconds(60);
  std::vector<std::thread> th;
  for (int i = 0; i < clients; ++i)
    th.emplace_back([&, i] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_keep_alive(true);
      // Without TCP_NODELAY the client's separate header and body writes of a POST meet the
      // server's delayed ACK: a fixed ~40 ms per vote that says nothing about the server.
      cli.set_tcp_nodelay(true);
      cli.set_read_timeout(30, 0);
      ++ready;
      while (!go) std::this_thread::yield();
      const auto start = Clock::now();
      for (int k = 0; k < requests && Clock::now() - start < cap; ++k) {
        const auto t0 = Clock::now();
        auto [ok, n] = one(i, k, cli);
        per[static_cast<std::size_t>(i)].push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        bytes += n;
        if (!ok) ++errors;
      }
    });
  while (ready < clients) std::this_thread::yield();
  const auto t0 = Clock::now();
  go = true;
  for (auto& t : th) t.join();
  s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  for (auto& v : per) s.ms.insert(s.ms.end(), v.begin(), v.end());
  s.errors = errors;
  s.bytes = bytes;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int clients = 50, requests = 100, think_ms = 300;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--clients") clients = std::clamp(std::atoi(argv[i + 1]), 1, 200);
    if (a == "--requests") requests = std::clamp(std::atoi(argv[i + 1]), 1, 1000);
    if (a == "--think-ms") think_ms = std::clamp(std::atoi(argv[i + 1]), 0, 10000);
  }
  const auto dir =
      std::filesystem::temp_directory_path() / ("prefpush-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  AppConfig cfg;
  cfg.db_path = (dir / "bench.db").string();
  cfg.http.port = 0;
  cfg.http.http_threads = 2 * clients + 16;
  auto server = std::make_unique<App>(cfg, backends::default_registry());
  auto& services = server->services();
  const std::string admin = services.experts.ensure_admin(std::nullopt)->token;
  server->http().bind();
  server->http().start();
  const int port = server->http().port();
  // Local experts (votes, prepared duels) and remote experts (the shared remote campaign).
  std::vector<campaign::NewToken> experts, remotes;
  for (int i = 0; i < clients; ++i) {
    experts.push_back(services.experts.create({"bench" + std::to_string(i), "expert", "human"}));
    remotes.push_back(services.experts.create({"remote" + std::to_string(i), "remote", "human"}));
  }
  std::vector<std::string> tokens;
  for (const auto& e : experts) tokens.push_back(e.token);
  httplib::Client setup("127.0.0.1", port);
  const httplib::Headers ah{{"Authorization", "Bearer " + admin}};

  // Campaign A (backend none): `requests` duels, voted once by the admin as they come.
  json a = {{"name", "votes"},
            {"backend", "none"},
            {"space", json::array({{{"name", "x"}, {"low", 0.0}, {"high", 1.0}},
                                   {{"name", "y"}, {"low", 0.0}, {"high", 1.0}}})},
            {"init_duels", 2},
            {"budget", requests},
            {"seed", 1}};
  const int ca =
      json::parse(setup.Post("/api/v1/campaigns", ah, a.dump(), "application/json")->body)["id"];
  std::vector<int> duels;
  for (int k = 0; k < requests; ++k) {
    auto n = json::parse(setup
                             .Post(("/api/v1/campaigns/" + std::to_string(ca) +
                                    "/duels:next?wait=30&trajectories=false")
                                       .c_str(),
                                   ah, "", "application/json")
                             ->body);
    const int d = n["duel"]["id"];
    duels.push_back(d);
    for (const char* side : {"a", "b"})
      if (n["duel"][side]["status"] == "pending")
        setup.Post(
            ("/api/v1/experiments/" + std::to_string(n["duel"][side]["id"].get<int>()) + ":report")
                .c_str(),
            ah, json{{"cost", 1.0}}.dump(), "application/json");
    setup.Post(("/api/v1/duels/" + std::to_string(d) + "/vote").c_str(), ah,
               json{{"outcome", "a"}, {"vote_id", "s" + std::to_string(k)}}.dump(),
               "application/json");
  }
  // Only the expert a duel was handed to votes on it: hand every duel of A to every client (as
  // duels:next would, one at a time), so that the phase measures the vote alone.
  server->store().write([&](store::Repo& r) {
    for (const auto& e : experts)
      for (int d : duels) r.insert_assignment(d, e.expert.id);
  });
  services.wait_idle();
  std::printf(
      "prefpush server load benchmark: %d clients x %d requests per phase, loopback port %d, "
      "remote think time %d ms\n",
      clients, requests, port, think_ms);

  // Vote POST: client i votes on every duel of campaign A (one commit each).
  auto votes = phase(
      "vote POST (201, fsync'd commit)", port, clients, requests,
      [&](int i, int k, httplib::Client& cli) {
        httplib::Headers h{{"Authorization", "Bearer " + tokens[static_cast<std::size_t>(i)]}};
        const json b{{"outcome", k % 3 == 0 ? "a" : (k % 3 == 1 ? "b" : "tie")},
                     {"vote_id", "b" + std::to_string(k)}};
        auto r = cli.Post(
            ("/api/v1/duels/" + std::to_string(duels[static_cast<std::size_t>(k)]) + "/vote")
                .c_str(),
            h, b.dump(), "application/json");
        if (!r || r->status != 201)
          std::fprintf(stderr, "vote error: %d %s\n", r ? r->status : -1,
                       r ? r->body.c_str() : httplib::to_string(r.error()).c_str());
        return std::pair<bool, std::size_t>(r && r->status == 201, r ? r->body.size() : 0);
      });
  services.wait_idle();

  // Prepared duels:next: campaign B, every client first takes its duel (not measured), then asks
  // again and again (the idempotent answer a tablet gets on reload).
  json b = {{"name", "next"}, {"budget", clients + 1}, {"init_duels", clients + 1}, {"seed", 2}};
  const int cb =
      json::parse(setup.Post("/api/v1/campaigns", ah, b.dump(), "application/json")->body)["id"];
  const std::string next_path = "/api/v1/campaigns/" + std::to_string(cb) + "/duels:next";
  for (int i = 0; i < clients; ++i) {
    httplib::Headers h{{"Authorization", "Bearer " + tokens[static_cast<std::size_t>(i)]}};
    auto r =
        setup.Post((next_path + "?wait=60&trajectories=false").c_str(), h, "", "application/json");
    if (!r || json::parse(r->body)["status"] != "ready") {
      std::fprintf(stderr, "setup: duels:next for client %d failed\n", i);
      return 1;
    }
  }
  services.wait_idle();
  auto next_call = [&](bool traj) {
    return [&, traj](int i, int, httplib::Client& cli) {
      httplib::Headers h{{"Authorization", "Bearer " + tokens[static_cast<std::size_t>(i)]}};
      auto r = cli.Post((next_path + (traj ? "" : "?trajectories=false")).c_str(), h, "",
                        "application/json");
      return std::pair<bool, std::size_t>(r && r->status == 200, r ? r->body.size() : 0);
    };
  };
  auto next_plain =
      phase("duels:next prepared, no trajectories", port, clients, requests, next_call(false));
  auto next_traj = phase(std::string("duels:next prepared, trajectories (sim)"), port, clients,
                         requests, next_call(true));
  // Shared remote campaign: every client is a remote expert of one campaign opened to remote
  // voting. Each asks for its next duel (the campaign's recorded duels first, then pool duels the
  // worker picks among the stored pushes for that expert) and votes on it after watching the two
  // pushes for --think-ms (a person needs seconds; 0 measures saturation). duels:next is timed
  // apart from the watching and the vote.
  const int recorded = 12;
  json cs = {{"name", "shared"}, {"budget", recorded}, {"init_duels", recorded}, {"seed", 3}};
  const int cc =
      json::parse(setup.Post("/api/v1/campaigns", ah, cs.dump(), "application/json")->body)["id"];
  const std::string shared = "/api/v1/campaigns/" + std::to_string(cc);
  for (int k = 0; k < recorded; ++k) {
    auto n = json::parse(setup
                             .Post((shared + "/duels:next?wait=60&trajectories=false").c_str(), ah,
                                   "", "application/json")
                             ->body);
    setup.Post(("/api/v1/duels/" + std::to_string(n["duel"]["id"].get<int>()) + "/vote").c_str(),
               ah,
               json{{"outcome", k % 2 ? "a" : "b"}, {"vote_id", "c" + std::to_string(k)}}.dump(),
               "application/json");
  }
  setup.Post((shared + ":remote").c_str(), ah, json{{"open", true}, {"budget", requests}}.dump(),
             "application/json");
  services.wait_idle();
  std::vector<std::vector<double>> next_ms(static_cast<std::size_t>(clients));
  auto remote_loop = phase(
      "shared remote: duels:next + vote", port, clients, requests,
      [&](int i, int k, httplib::Client& cli) {
        httplib::Headers h{
            {"Authorization", "Bearer " + remotes[static_cast<std::size_t>(i)].token}};
        const auto t0 = Clock::now();
        auto r = cli.Post((shared + "/duels:next?wait=30&trajectories=false").c_str(), h, "",
                          "application/json");
        next_ms[static_cast<std::size_t>(i)].push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!r || r->status != 200) return std::pair<bool, std::size_t>(false, 0);
        const json n = json::parse(r->body);
        if (n["status"] != "ready") return std::pair<bool, std::size_t>(false, r->body.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(think_ms));
        auto v = cli.Post(
            ("/api/v1/duels/" + std::to_string(n["duel"]["id"].get<int>()) + "/vote").c_str(), h,
            json{{"outcome", k % 2 ? "a" : "b"}, {"vote_id", "r" + std::to_string(k)}}.dump(),
            "application/json");
        return std::pair<bool, std::size_t>(v && v->status == 201, r->body.size());
      });
  Stats remote_next;
  remote_next.name = "shared remote: duels:next";
  remote_next.seconds = remote_loop.seconds;
  remote_next.errors = remote_loop.errors;
  for (auto& v : next_ms) remote_next.ms.insert(remote_next.ms.end(), v.begin(), v.end());
  report(votes);
  report(next_plain);
  report(next_traj);
  report(remote_loop);
  report(remote_next);
  server.reset();
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return votes.errors + next_plain.errors + next_traj.errors + remote_loop.errors == 0 ? 0 : 1;
}
