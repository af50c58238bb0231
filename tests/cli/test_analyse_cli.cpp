// prefpush analyse / learn-cost / bench --problem learned:FILE / bench --oracle lexicographic
// (issue 12, items 6 and 8) on a database written by an in-process server.
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "../server/test_support.hpp"
#include "cli_process.hpp"

using namespace prefpush;
using cli_test::run_prefpush;
using test::json;

namespace {

class AnalyseCli : public test::ApiFixture {
 protected:
  std::int64_t id = 0;
  void SetUp() override {
    id = make_campaign({{"name", "sim"}, {"budget", 6}, {"init_duels", 2}, {"seed", 2}});
    for (int i = 0; i < 6; ++i) {
      const json d = next(id, srv.admin)["duel"];
      const std::string o = i == 4 ? "tie" : d["a"]["cost"] < d["b"]["cost"] ? "a" : "b";
      ASSERT_EQ(vote(d["id"], srv.admin, o, "c" + std::to_string(i)).status, 201);
    }
    srv.idle();
    srv.server.reset();  // the CLI reads the file alone
  }
};

TEST_F(AnalyseCli, WritesTheAnalysisJsonAndALearnedCostTheBenchRuns) {
  const std::string out = srv.dir + "/a.json", model = srv.dir + "/m.json";
  auto r = run_prefpush("analyse", {"--db", srv.db, "--campaign", std::to_string(id), "--json", out,
                                    "--weights", "0.1,1,1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json a = json::parse(cli_test::slurp(out));
  EXPECT_EQ(a["duels"], 6);
  EXPECT_EQ(a["designed"]["tie"], 1);
  EXPECT_EQ(a["designed"]["agree"], 5);  // the fake backend's cost is the designed cost
  EXPECT_NE(r.err.find("learned cost share (held out)"), std::string::npos) << r.err;
  // Progress on stderr, a line a fit as it begins: all votes, then each of the 5 folds.
  EXPECT_NE(r.err.find("prefpush analyse: learned cost: fit 1 of 6\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("prefpush analyse: learned cost: fit 6 of 6\n"), std::string::npos) << r.err;
  r = run_prefpush("analyse", {"--db", srv.db, "--campaign", std::to_string(id), "--bo-budget", "6",
                               "--bo-seeds", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("prefpush analyse: BO on the learned cost: seed 2 of 2\n"),
            std::string::npos)
      << r.err;
  const json b = json::parse(r.out);
  EXPECT_EQ(b["bo"]["curve"].size(), 6u);
  EXPECT_FALSE(b["bo"]["optimum"]["push"].is_null());  // the real simulator ran it
  r = run_prefpush("learn-cost",
                   {"--db", srv.db, "--campaign", std::to_string(id), "--out", model});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("prefpush learn-cost: fitting on 6 votes\n"), std::string::npos) << r.err;
  EXPECT_EQ(json::parse(cli_test::slurp(model))["comparisons"].size(), 6u);
  r = run_prefpush("bench", {"--problem", "learned:" + model, "--methods", "bo-ei,random",
                             "--seeds", "1", "--init", "2", "--iters", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json bench = json::parse(r.out);
  EXPECT_EQ(bench["dim"], 4);
  EXPECT_TRUE(bench["minimum"].is_null());
}

TEST_F(AnalyseCli, BadArgumentsExitNonZeroWithOneLine) {
  const std::string cid = std::to_string(id);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--db", srv.dir + "/missing.db", "--campaign", cid},
           {"--db", srv.db, "--campaign", "x"},
           {"--db", srv.db, "--campaign", "0"},  // an id is >= 1: was exit 1 "does not exist"
           {"--db", srv.db, "--campaign", cid, "--weights", "1,2"},
           {"--db", srv.db, "--campaign", cid, "--weights", "-1,1,1"},
           {"--db", srv.db, "--campaign", cid, "--folds", "1"},
           {"--db", srv.db, "--campaign", cid, "--bo-budget", "1"},
           {"--db", srv.db, "--campaign", cid, "--bo-seeds", "3"},
           {"--db", srv.db, "--campaign", cid, "--experts", "999"}}) {
    const auto r = run_prefpush("analyse", args);
    EXPECT_EQ(r.code, 2) << args.back() << ": " << r.err;
    EXPECT_EQ(cli_test::lines(r.err), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_FALSE(std::filesystem::exists(srv.dir + "/missing.db"));  // not created
  auto r = run_prefpush("analyse", {"--db", srv.db, "--campaign", "999"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = run_prefpush("learn-cost", {"--db", srv.db, "--campaign", "999", "--out", srv.dir + "/x"});
  EXPECT_NE(r.code, 0);
  r = run_prefpush("bench", {"--problem", "learned:" + srv.dir + "/none.json", "--methods", "bo-ei",
                             "--init", "1", "--iters", "1"});
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_prefpush("bench", {"--problem", "branin", "--methods", "random", "--oracle",
                             "lexicographic", "--init", "1", "--iters", "1"});
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_prefpush("bench", {"--problem", "pusher", "--methods", "random", "--oracle", "psychic",
                             "--init", "1", "--iters", "1"});
  EXPECT_EQ(r.code, 2) << r.err;
}

// Holes a review of the CLI found (each passed, or lost data, before its fix): an output naming
// the database or the model read, two spellings of one new output file, a campaign given twice
// (its votes counted twice), and a --db that is not prefpush's (its tables were added to it).
TEST_F(AnalyseCli, NoOutputOverwritesAnInputAndForeignFilesAreLeftAlone) {
  const std::string cid = std::to_string(id), model = srv.dir + "/m.json";
  const std::string db_bytes = cli_test::slurp(srv.db);
  auto refused = [](const cli_test::Result& r, const std::string& needle) {
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(cli_test::lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  };
  refused(run_prefpush("analyse", {"--db", srv.db, "--campaign", cid, "--json", srv.db}),
          "--json names the file of --db");
  refused(run_prefpush("analyse",
                       {"--db", srv.db, "--campaign", cid, "--report",
                        srv.dir + "/../" + std::filesystem::path(srv.dir).filename().string() +
                            "/" + std::filesystem::path(srv.db).filename().string()}),
          "--report names the file of --db");
  refused(run_prefpush("learn-cost", {"--db", srv.db, "--campaign", cid, "--out", srv.db}),
          "--out names the file of --db");
  refused(run_prefpush("learn-cost", {"--db", srv.db, "--campaign", cid, "--out", srv.dir}),
          "--out: cannot write");  // before the fit, not after it
  refused(run_prefpush("learn-cost",
                       {"--db", srv.db, "--campaign", cid, "--campaign", cid, "--out", model}),
          "--campaign: " + cid + " is given twice");
  EXPECT_EQ(cli_test::slurp(srv.db), db_bytes);
  EXPECT_FALSE(std::filesystem::exists(model));
  ASSERT_EQ(run_prefpush("learn-cost", {"--db", srv.db, "--campaign", cid, "--out", model}).code,
            0);
  const std::string model_bytes = cli_test::slurp(model);
  refused(run_prefpush("bench", {"--problem", "learned:" + model, "--methods", "random", "--seeds",
                                 "1", "--init", "1", "--iters", "1", "--json", model}),
          "--json names the file of --problem");
  EXPECT_EQ(cli_test::slurp(model), model_bytes);
  // Two spellings of a file that does not exist yet.
  refused(run_prefpush("analyse", {"--db", srv.db, "--campaign", cid, "--json",
                                   srv.dir + "/new.json", "--report", srv.dir + "/./new.json"}),
          "--json and --report name the same file");
  // Not prefpush's: an empty file and another program's SQLite database stay as they were.
  const std::string empty = srv.dir + "/empty.db", other = srv.dir + "/other.db";
  std::ofstream(empty).close();
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE notes (t TEXT)", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  const std::string other_bytes = cli_test::slurp(other);
  for (const std::string& f : {empty, other}) {
    refused(run_prefpush("analyse", {"--db", f, "--campaign", "1"}), "is not a prefpush database");
    refused(run_prefpush("learn-cost", {"--db", f, "--campaign", "1", "--out", model}),
            "is not a prefpush database");
  }
  EXPECT_EQ(std::filesystem::file_size(empty), 0u);
  EXPECT_EQ(cli_test::slurp(other), other_bytes);
}

TEST_F(AnalyseCli, BenchRunsTheLexicographicOracleOnThePusher) {
  const auto r = run_prefpush(
      "bench", {"--problem", "pusher", "--methods", "random", "--oracle", "lexicographic",
                "--oracle-flip", "0.2", "--seeds", "1", "--init", "2", "--iters", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["oracle"], "lexicographic");
  EXPECT_EQ(j["oracle_flip"], 0.2);
}

}  // namespace
