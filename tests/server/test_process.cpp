// The real binary as a child process on a free loopback port: bad flags, acknowledged votes
// surviving SIGKILL, the oracle script running a whole campaign, HTTPS.
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "child_process.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::Child;
using test::json;
using test::start_server;
using test::wait_exit;

namespace {

std::string write_token(const std::string& dir) {
  const std::string path = dir + "/admin.token";
  std::ofstream(path) << "pp_test_admin_token_0123456789abcdef\n";
  return path;
}

const std::string kAdmin = "pp_test_admin_token_0123456789abcdef";

}  // namespace

TEST(Process, BadFlagsExitWith2) {
  const std::string bin = PREFPUSH_BINARY;
  EXPECT_EQ(test::run_command(bin + " serve --port abc 2>/dev/null"), 2);
  EXPECT_EQ(test::run_command(bin + " serve --port 70000 2>/dev/null"), 2);
  EXPECT_EQ(test::run_command(bin + " serve --bogus 2>/dev/null"), 2);
  EXPECT_EQ(test::run_command(bin + " serve --db 2>/dev/null"), 2);
  EXPECT_EQ(test::run_command(bin + " serve --tls-cert only.pem 2>/dev/null"), 2);
  EXPECT_EQ(test::run_command(bin + " serve --web /no/such/dir 2>/dev/null"), 2);
  // Plain HTTP off loopback needs --insecure.
  std::string err;
  EXPECT_EQ(test::run_command(bin + " serve --host 0.0.0.0 2>&1 >/dev/null", &err), 2);
  EXPECT_NE(err.find("TLS"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  // A name that starts like a loopback address was taken for one (it may resolve anywhere).
  EXPECT_EQ(
      test::run_command(bin + " serve --port 0 --host 127.0.0.1.example.com 2>&1 >/dev/null", &err),
      2);
  EXPECT_NE(err.find("refusing plain HTTP"), std::string::npos) << err;
}

// A CLI review: --log naming the database (or its -wal) appended log lines to it, an
// --admin-token-file naming it took the SQLite header for a token, an unwritable --log logged
// nothing without a word, and another program's SQLite file got prefpush's tables.
TEST(Process, ServeRefusesFilesThatWouldHarmTheDatabase) {
  const std::string bin = PREFPUSH_BINARY;
  const std::string dir = test::temp_dir();
  const std::string db = dir + "/p.db";
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/other.db").c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--db " + db + " --log " + db, "--log names the file of --db"},
      {"--db " + db + " --log " + db + "-wal", "--log names the file of --db"},
      {"--db " + db + " --admin-token-file " + dir + "/./p.db",
       "--admin-token-file names the file of --db"},
      {"--db " + db + " --log " + dir + "/no/such/dir/access.log", "--log: cannot write"},
      {"--db ''", "--db: empty file name"},
      {"--db " + dir, "is a folder"},
      {"--db " + dir + "/other.db", "is not a prefpush database"},
  };
  for (const auto& [flags, message] : cases) {
    std::string err;
    EXPECT_EQ(test::run_command(bin + " serve --port 0 " + flags + " 2>&1 >/dev/null", &err), 2)
        << flags;
    EXPECT_NE(err.find(message), std::string::npos) << flags << ": " << err;
  }
  EXPECT_FALSE(std::filesystem::exists(db));  // nothing started
  std::filesystem::remove_all(dir);
}

// A review: the check that a result reached stdout ran after the server stopped, so a server
// started with stdout closed served its whole life and then exited 1 on an orderly SIGTERM. It
// says at start that its banner is lost, and a stop is still exit 0.
TEST(Process, ServeWithStdoutClosedSaysSoAtStartAndStopsWithExit0) {
  const std::string bin = PREFPUSH_BINARY;
  const std::string dir = test::temp_dir();
  std::string out;
  test::run_command("sh -c '" + bin + " serve --port 0 --db " + dir + "/x.db >&- 2>" + dir +
                        "/err & pid=$!; sleep 1; kill -TERM $pid; wait $pid; echo $?'",
                    &out);
  EXPECT_EQ(out, "0\n");
  const std::string err = test::slurp(dir + "/err");
  EXPECT_NE(err.find("cannot write standard output: the lines above are lost (the new admin "
                     "token is in " +
                     dir + "/x.db.admin-token)"),
            std::string::npos)
      << err;
  std::filesystem::remove_all(dir);
}

TEST(Process, FirstStartSavesTheAdminTokenReadableByTheOwnerOnly) {
  const std::string dir = test::temp_dir();
  const std::string db = dir + "/first.db";
  Child s = start_server({"--db", db});
  ASSERT_GT(s.port, 0) << s.first_lines;
  const std::string file = db + ".admin-token";
  for (int i = 0; i < 100 && !std::filesystem::exists(file); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0) << file;
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  std::string token;
  std::ifstream(file) >> token;
  test::Client c("127.0.0.1", s.port);
  EXPECT_EQ(c.get("/api/v1/experts", token).status, 200);  // the saved token is the admin's
  EXPECT_EQ(c.get("/api/v1/experts", token + "x").status, 401);
  ::kill(s.pid, SIGTERM);
  EXPECT_EQ(wait_exit(s.pid), 0);
}

// A first start that could not listen (port taken) used to create the admin and its token and
// never show or save it; the next start then said "shown at first start". Now nothing is stored
// until the port is bound, and the next start is the first.
TEST(Process, AFirstStartThatCannotListenLeavesTheAdminTokenToTheNextStart) {
  const std::string dir = test::temp_dir();
  const std::string db = dir + "/taken.db";
  Child holder = start_server({"--db", dir + "/holder.db"});
  test::Reaper reaper{{holder.pid}};  // killed if the test ends early
  ASSERT_GT(holder.port, 0) << holder.first_lines;
  Child s = test::start_prefpush({"serve", "--port", std::to_string(holder.port), "--db", db},
                                 false, dir + "/taken.err");
  // httplib's SO_REUSEPORT let this second server bind and serve beside the first; give it 10 s.
  int status = 0;
  for (int i = 0; i < 200 && ::waitpid(s.pid, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (::waitpid(s.pid, &status, WNOHANG) == 0) {
    ::kill(s.pid, SIGKILL);
    wait_exit(s.pid);
    FAIL() << "a second server bound the port of the first";
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  EXPECT_NE(test::slurp(dir + "/taken.err").find("cannot listen"), std::string::npos)
      << test::slurp(dir + "/taken.err");
  EXPECT_FALSE(std::filesystem::exists(db + ".admin-token"));
  Child again = start_server({"--db", db});
  ASSERT_GT(again.port, 0) << again.first_lines;
  const std::string file = db + ".admin-token";  // written after the "listening" line
  for (int i = 0; i < 100 && !std::filesystem::exists(file); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::string token;
  std::ifstream(file) >> token;
  test::Client c("127.0.0.1", again.port);
  EXPECT_EQ(c.get("/api/v1/experts", token).status, 200);  // the admin created now
  reaper.pids.clear();
  for (const Child* c : {&again, &holder}) {
    ::kill(c->pid, SIGTERM);
    EXPECT_EQ(wait_exit(c->pid), 0);
  }
}

TEST(Process, AcknowledgedVotesSurviveSigkill) {
  const std::string dir = test::temp_dir();
  const std::string db = dir + "/crash.db";
  const std::string tok = write_token(dir);
  Child s = start_server({"--db", db, "--admin-token-file", tok});
  ASSERT_GT(s.port, 0) << s.first_lines;
  std::set<std::int64_t> acked;
  std::int64_t campaign = 0;
  {
    test::Client c("127.0.0.1", s.port);
    json body = {{"name", "crash"},
                 {"backend", "none"},
                 {"space", json::array({{{"name", "x"}, {"low", 0.0}, {"high", 1.0}}})},
                 {"init_duels", 2},
                 {"budget", 40},
                 {"seed", 9}};
    auto r = c.post("/api/v1/campaigns", kAdmin, body);
    ASSERT_EQ(r.status, 201) << r.text;
    campaign = r.body["id"];
    for (int i = 0; i < 15; ++i) {
      auto n = c.call("POST",
                      "/api/v1/campaigns/" + std::to_string(campaign) +
                          "/duels:next?wait=30&trajectories=false",
                      kAdmin, "");
      ASSERT_EQ(n.body["status"], "ready") << n.text;
      test::report_pending(c, kAdmin, n.body["duel"]);
      auto v =
          c.post("/api/v1/duels/" + std::to_string(n.body["duel"]["id"].get<int>()) + "/vote",
                 kAdmin, {{"outcome", i % 2 ? "a" : "b"}, {"vote_id", "k" + std::to_string(i)}});
      ASSERT_EQ(v.status, 201) << v.text;
      acked.insert(v.body["id"].get<std::int64_t>());
    }
  }
  ::kill(s.pid, SIGKILL);  // right after the last acknowledgement
  EXPECT_EQ(wait_exit(s.pid), 128 + SIGKILL);

  Child again = start_server({"--db", db, "--admin-token-file", tok});
  ASSERT_GT(again.port, 0) << again.first_lines;
  {
    test::Client c("127.0.0.1", again.port);
    auto log = c.get("/api/v1/campaigns/" + std::to_string(campaign) + "/votes", kAdmin);
    ASSERT_EQ(log.status, 200) << log.text;
    std::set<std::int64_t> stored;
    for (const auto& v : log.body["votes"]) stored.insert(v["id"].get<std::int64_t>());
    EXPECT_EQ(stored, acked);
    // The campaign goes on where it stopped.
    auto n = c.call(
        "POST",
        "/api/v1/campaigns/" + std::to_string(campaign) + "/duels:next?wait=30&trajectories=false",
        kAdmin, "");
    EXPECT_EQ(n.body["status"], "ready") << n.text;
    EXPECT_EQ(n.body["duel"]["seq"], 16) << n.text;
  }
  ::kill(again.pid, SIGTERM);
  EXPECT_EQ(wait_exit(again.pid), 0);  // orderly stop on SIGTERM
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

TEST(Process, OracleScriptRunsAWholeCampaign) {
  if (test::run_command("python3 -c 'import sys' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3 not installed";
  const std::string dir = test::temp_dir();
  const std::string tok = write_token(dir);
  Child s = start_server({"--db", dir + "/oracle.db", "--admin-token-file", tok});
  ASSERT_GT(s.port, 0) << s.first_lines;
  const std::string url = "http://127.0.0.1:" + std::to_string(s.port);
  std::string out;
  const int rc = test::run_command(
      std::string("python3 ") + PREFPUSH_ORACLE_SCRIPT + " --url " + url + " --token-file " + tok +
          " --function branin --budget 6 --init 2 --seed 3 2>/dev/null",
      &out);
  EXPECT_EQ(rc, 0) << out;
  const json summary = json::parse(out, nullptr, false);
  ASSERT_TRUE(summary.is_object()) << out;
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_EQ(summary["votes"], 6);
  EXPECT_EQ(summary["experiments_executed"], 3 + 2 * 4);  // 2 knockout duels, then 4 random ones
  // Every experiment got its cost reported by the script.
  test::Client c("127.0.0.1", s.port);
  auto exps = c.get(
      "/api/v1/campaigns/" + std::to_string(summary["campaign_id"].get<int>()) + "/experiments",
      kAdmin);
  ASSERT_EQ(exps.status, 200) << exps.text;
  ASSERT_EQ(exps.body["experiments"].size(), 3u + 2 * 4);
  for (const auto& e : exps.body["experiments"]) EXPECT_EQ(e["status"], "reported");
  // With the simulator, the script votes by the stored push costs.
  auto health = c.get("/api/v1/health", "");
  const auto& b = health.body["backends"];
  if (std::find(b.begin(), b.end(), "sim") != b.end()) {
    EXPECT_EQ(test::run_command(std::string("python3 ") + PREFPUSH_ORACLE_SCRIPT + " --url " + url +
                                    " --token-file " + tok +
                                    " --function sim --budget 3 --init 1 2>/dev/null",
                                &out),
              0)
        << out;
    EXPECT_EQ(json::parse(out, nullptr, false).value("status", ""), "completed") << out;
  }
  ::kill(s.pid, SIGTERM);
  wait_exit(s.pid);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

TEST(Process, ServesHttpsWithCertificateAndKey) {
  if (test::run_command("command -v openssl >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "openssl CLI not installed";
  const std::string dir = test::temp_dir();
  ASSERT_EQ(test::run_command(
                "openssl req -x509 -newkey rsa:2048 -nodes -subj /CN=127.0.0.1 -days 1 -keyout " +
                dir + "/key.pem -out " + dir + "/cert.pem >/dev/null 2>&1"),
            0);
  const std::string tok = write_token(dir);
  Child s = start_server({"--db", dir + "/tls.db", "--admin-token-file", tok, "--tls-cert",
                          dir + "/cert.pem", "--tls-key", dir + "/key.pem"});
  ASSERT_GT(s.port, 0) << s.first_lines;
  EXPECT_NE(s.first_lines.find("https://"), std::string::npos) << s.first_lines;
  httplib::SSLClient c("127.0.0.1", s.port);
  c.enable_server_certificate_verification(false);
  auto r = c.Get("/api/v1/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_TRUE(json::parse(r->body)["tls"].get<bool>());
  auto me = c.Get("/api/v1/me", httplib::Headers{{"Authorization", "Bearer " + kAdmin}});
  ASSERT_TRUE(me);
  EXPECT_EQ(me->status, 200);
  ::kill(s.pid, SIGTERM);
  wait_exit(s.pid);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}
