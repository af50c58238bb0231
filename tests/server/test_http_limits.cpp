// What one client can hold (issue 9, items 11 and 14): slow sockets that send one header line at
// a time, and many event streams from one token, do not stop /api/v1/health or votes; a slow
// request head is cut at its deadline; the listen backlog is raised above httplib's 5.
// Generous timeouts only: the assertions are about answers, not about how fast they come.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "raw_http.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::json;
using test::RawSocket;

namespace {

constexpr int kSockets = 70;

int health(int port) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(10, 0);
  c.set_read_timeout(10, 0);
  auto r = c.Get("/api/v1/health");
  return r ? r->status : -1;
}

std::int64_t sim_campaign(test::TestServer& srv) {
  auto c = srv.client();
  auto r = c.post("/api/v1/campaigns", srv.admin,
                  {{"name", "limits"}, {"budget", 6}, {"init_duels", 1}, {"seed", 2}});
  EXPECT_EQ(r.status, 201) << r.text;
  return r.body.value("id", std::int64_t{0});
}

// Fetches the next duel and votes on it; the vote's HTTP status.
int next_and_vote(test::TestServer& srv, std::int64_t campaign, const std::string& vote_id) {
  auto c = srv.client();
  auto n = c.call(
      "POST",
      "/api/v1/campaigns/" + std::to_string(campaign) + "/duels:next?wait=30&trajectories=false",
      srv.admin, "");
  if (n.status != 200 || n.body.value("status", "") != "ready") return -n.status;
  const auto duel = n.body["duel"]["id"].get<std::int64_t>();
  return c
      .post("/api/v1/duels/" + std::to_string(duel) + "/vote", srv.admin,
            {{"outcome", "a"}, {"vote_id", vote_id}})
      .status;
}

}  // namespace

TEST(HttpLimits, SlowHeaderSocketsDoNotStopHealthAndAreCutAtTheDeadline) {
  test::TestServer srv;
  std::vector<std::unique_ptr<RawSocket>> slow;
  for (int i = 0; i < kSockets; ++i) {
    slow.push_back(std::make_unique<RawSocket>(srv.port, 1));
    ASSERT_TRUE(slow.back()->ok());
    slow.back()->send("GET /api/v1/health HTTP/1.1\r\n");
  }
  // One header line a second from every socket, for at most 30 s; health meanwhile.
  int open = kSockets;
  for (int round = 0; round < 30 && open > 0; ++round) {
    open = 0;
    for (auto& s : slow)
      if (!s->answered_or_closed() && s->send("X-Slow-" + std::to_string(round) + ": 1\r\n"))
        ++open;
    if (round < 4) {
      EXPECT_EQ(health(srv.port), 200) << "round " << round << ", " << open << " open";
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  EXPECT_EQ(open, 0) << "slow request heads still open after 30 s";
  // The server answered each cut head with a JSON 408 before closing.
  const std::string r = slow.front()->read_all();
  EXPECT_EQ(test::status_of(r), 408) << r.substr(0, 300);
  EXPECT_NE(r.find("request_timeout"), std::string::npos) << r.substr(0, 300);
  EXPECT_EQ(health(srv.port), 200);
}

TEST(HttpLimits, EventStreamsPerTokenAreCappedAndHealthAndVotesGoOn) {
  test::TestServer srv;
  const std::int64_t campaign = sim_campaign(srv);
  const std::string request = "GET /api/v1/campaigns/" + std::to_string(campaign) +
                              "/events HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + srv.admin +
                              "\r\n\r\n";
  std::vector<std::unique_ptr<RawSocket>> streams;
  int accepted = 0, refused = 0;
  std::string refusal;
  for (int i = 0; i < kSockets; ++i) {
    streams.push_back(std::make_unique<RawSocket>(srv.port, 5));
    ASSERT_TRUE(streams.back()->send(request));
  }
  for (auto& s : streams) {
    std::string head;
    char ch;
    while (head.find("\r\n\r\n") == std::string::npos && ::recv(s->fd(), &ch, 1, 0) == 1)
      head += ch;
    const int status = test::status_of(head);
    if (status == 200) ++accepted;
    if (status == 429) {
      ++refused;
      if (refusal.empty()) refusal = head + s->read_response();
    }
  }
  EXPECT_GE(accepted, 1);
  EXPECT_LE(accepted, 16) << "no cap on event streams per token";
  EXPECT_EQ(accepted + refused, kSockets);
  EXPECT_NE(refusal.find("too_many_streams"), std::string::npos) << refusal;
  EXPECT_EQ(health(srv.port), 200);
  EXPECT_EQ(next_and_vote(srv, campaign, "v1"), 201);
  // Closed streams give their places back (the server notices at its next keep-alive write).
  streams.clear();
  bool again = false;
  for (int i = 0; i < 40 && !again; ++i) {
    RawSocket s(srv.port, 5);
    s.send(request);
    std::string head;
    char ch;
    while (head.find("\r\n\r\n") == std::string::npos && ::recv(s.fd(), &ch, 1, 0) == 1) head += ch;
    again = test::status_of(head) == 200;
    if (!again) std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  EXPECT_TRUE(again);
}

TEST(HttpLimits, ListenBacklogIsRaised) {
  if (std::system("command -v ss >/dev/null 2>&1") != 0) GTEST_SKIP() << "ss (iproute2) missing";
  test::TestServer srv;
  // For a listening socket, ss shows the accept backlog in the Send-Q column.
  const std::string cmd = "ss -ltnH 'sport = :" + std::to_string(srv.port) + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[512] = {0};
  const bool got = std::fgets(line, sizeof line, p) != nullptr;
  ::pclose(p);
  ASSERT_TRUE(got) << cmd;
  char state[64];
  unsigned recv_q = 0, send_q = 0;
  ASSERT_EQ(std::sscanf(line, "%63s %u %u", state, &recv_q, &send_q), 3) << line;
  EXPECT_GE(send_q, 512u) << line;
}

// One address holding every connection slot (with slow bodies, 520 sockets kept /health at 503
// for as long as they reconnected) no longer locks out the others: beyond its share it gets the
// 503 itself.
TEST(HttpLimits, OneAddressCannotHoldEveryConnection) {
  test::TestServer srv("", [](AppConfig& cfg) {
    cfg.http.limits.max_connections = 40;
    cfg.http.limits.max_connections_per_peer = 10;
  });
  std::vector<std::unique_ptr<RawSocket>> held;
  for (int i = 0; i < 10; ++i) {
    held.push_back(std::make_unique<RawSocket>(srv.port, 5));
    ASSERT_TRUE(held.back()->ok());
    held.back()->send("POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nContent-Length: 1000\r\n\r\n");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // all ten are being served
  RawSocket eleventh(srv.port, 5);
  ASSERT_TRUE(eleventh.ok());
  const std::string refused = eleventh.read_all();
  EXPECT_EQ(test::status_of(refused), 503) << refused;
  EXPECT_NE(refused.find("from your address"), std::string::npos) << refused;
  // Another address is served meanwhile.
  RawSocket other(srv.port, 5, "127.0.0.2");
  ASSERT_TRUE(other.ok());
  ASSERT_TRUE(other.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  const std::string r = other.read_response();
  EXPECT_EQ(test::status_of(r), 200) << r;
  // Once the first address lets go, it is served again.
  held.clear();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(health(srv.port), 200);
}
