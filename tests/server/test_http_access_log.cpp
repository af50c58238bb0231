// The access log (issue 9, item 15): `prefpush serve --log FILE` writes one line per request
// with method, route template, status, milliseconds and expert id, and for every 4xx/5xx the
// code and message the client got; never a token, also not one passed as ?access_token=.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "child_process.hpp"
#include "raw_http.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::json;
using test::slurp;

namespace {

const std::string kAdmin = "pp_log_admin_token_0123456789abcdef";

}  // namespace

TEST(HttpAccessLog, OneLinePerRequestWithRouteStatusExpertAndCauseButNoToken) {
  const std::string dir = test::temp_dir();
  const std::string token_file = dir + "/admin.token", log = dir + "/access.log";
  std::ofstream(token_file) << kAdmin << "\n";
  test::Child s =
      test::start_server({"--db", dir + "/log.db", "--admin-token-file", token_file, "--log", log});
  ASSERT_GT(s.port, 0);
  {
    test::Client c("127.0.0.1", s.port);
    EXPECT_EQ(c.get("/api/v1/health", "").status, 200);
    EXPECT_EQ(c.get("/api/v1/me", kAdmin).status, 200);
    EXPECT_EQ(c.get("/api/v1/me", "wrong-token-0123456789").status, 401);
    EXPECT_EQ(c.get("/api/v1/campaigns/77", kAdmin).status, 404);
    EXPECT_EQ(c.post("/api/v1/campaigns", kAdmin, {{"name", "x"}, {"budget", "ten"}}).status, 400);
    EXPECT_EQ(c.get("/api/v1/campaigns/77/events?access_token=" + kAdmin, "").status, 404);
    test::RawSocket raw(s.port);
    raw.send("GARBAGE\r\n\r\n");
    EXPECT_EQ(test::status_of(raw.read_response()), 400);
  }
  ::kill(s.pid, SIGTERM);
  test::wait_exit(s.pid);
  const std::string text = slurp(log);
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 7u) << text;
  // Each connection is served on a thread of its own, so lines need not keep the client's order.
  auto has = [&](const std::vector<std::string>& parts) {
    int found = 0;
    for (const auto& l : lines) {
      bool all = true;
      for (const auto& p : parts) all = all && l.find(p) != std::string::npos;
      found += all;
    }
    std::string shown;
    for (const auto& p : parts) shown += "'" + p + "' ";
    EXPECT_EQ(found, 1) << shown << "\n" << text;
  };
  has({" GET /api/v1/health 200 ", "ms expert=-"});
  has({" GET /api/v1/me 200 ", "ms expert=1"});
  has({" GET /api/v1/me 401 ", "expert=- unauthenticated"});
  has({" GET /api/v1/campaigns/{id} 404 ", "expert=1 not_found"});
  has({" POST /api/v1/campaigns 400 ", "expert=1 invalid_argument", "budget"});
  has({" GET /api/v1/campaigns/{id}/events 404 ", "expert=1 not_found"});
  has({" 400 ", "bad_request", "request line"});
  EXPECT_EQ(text.find(kAdmin), std::string::npos) << text;
  EXPECT_EQ(text.find("wrong-token"), std::string::npos) << text;
  // Lines start with a UTC timestamp.
  EXPECT_EQ(lines[0].find('T'), 10u) << lines[0];
  EXPECT_EQ(lines[0].find("Z "), 23u) << lines[0];
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}
