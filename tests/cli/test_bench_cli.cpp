// `prefpush bench` run as a process: the JSON schema of the CLI contract, results independent of
// --jobs, and bad arguments refused with one line on stderr, exit code 2 and nothing on stdout.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_process.hpp"

namespace prefpush {
namespace {

using cli_test::lines;
using cli_test::Result;

Result bench(const std::vector<std::string>& args) {
  return cli_test::run_prefpush("bench", args);
}

const std::vector<std::string> kSmall = {"--problem", "forrester", "--methods", "random,eubo,hb-ei",
                                         "--seeds",   "2",         "--init",    "2",
                                         "--iters",   "3"};

TEST(BenchCli, JsonFollowsTheContractAndDoesNotDependOnJobs) {
  std::vector<std::string> one = kSmall, two = kSmall;
  one.insert(one.end(), {"--jobs", "1"});
  two.insert(two.end(), {"--jobs", "2"});
  const Result a = bench(one), b = bench(two);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(a.err.find("iteration 3/3"), std::string::npos);  // progress on stderr
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["problem"], "forrester");
  EXPECT_EQ(ja["dim"], 1);
  EXPECT_EQ(ja["seeds"], nlohmann::json({0, 1}));
  ASSERT_EQ(ja["methods"].size(), 3u);
  for (std::size_t m = 0; m < 3; ++m) {
    const auto& runs = ja["methods"][m]["runs"];
    ASSERT_EQ(runs.size(), 2u);
    for (const auto& r : runs) {
      ASSERT_EQ(r["best_cost"].size(), 4u);  // iterations 0..3
      ASSERT_EQ(r["experiments"].size(), 4u);
      ASSERT_EQ(r["suggest_seconds"].size(), 3u);
      EXPECT_EQ(r["experiments"][0], 4);  // the contract: 2 random duels = 4 fresh points
      for (int k = 1; k < 4; ++k)
        EXPECT_LE(r["best_cost"][k].get<double>(), r["best_cost"][k - 1].get<double>());
      EXPECT_EQ(r["recommended"].size(), 1u);
    }
    EXPECT_EQ(ja["methods"][m]["mean_best_cost"].size(), 4u);
    // Everything but the timings is identical with one or two threads.
    for (std::size_t s = 0; s < 2; ++s) {
      EXPECT_EQ(ja["methods"][m]["runs"][s]["best_cost"], jb["methods"][m]["runs"][s]["best_cost"]);
      EXPECT_EQ(ja["methods"][m]["runs"][s]["recommended"],
                jb["methods"][m]["runs"][s]["recommended"]);
    }
  }
  // Winner stays: hb-ei runs one new push per iteration, random two.
  EXPECT_EQ(ja["methods"][2]["runs"][0]["experiments"][3], 4 + 3);
  EXPECT_EQ(ja["methods"][0]["runs"][0]["experiments"][3], 4 + 6);
  // The same seed gives every method the same initial duels.
  EXPECT_EQ(ja["methods"][0]["runs"][1]["best_cost"][0],
            ja["methods"][1]["runs"][1]["best_cost"][0]);
}

TEST(BenchCli, OptionsChooseTheKnockoutInitialDesign) {
  std::vector<std::string> args = kSmall;
  args.insert(args.end(), {"--options", "{\"initial_design\": \"knockout\"}"});
  const Result r = bench(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& m : j["methods"])
    for (const auto& run : m["runs"]) EXPECT_EQ(run["experiments"][0], 3);  // 2 duels, 3 points
}

TEST(BenchCli, BadArgumentsAreRefused) {
  const std::vector<std::vector<std::string>> bad = {
      {"--problem", "nope", "--methods", "eubo"},
      {"--problem", "branin", "--methods", "eubo,nope"},
      {"--problem", "branin"},
      {"--methods", "eubo"},
      {"--problem", "branin", "--methods", "eubo", "--seeds", "two"},
      {"--problem", "branin", "--methods", "eubo", "--seeds", "0"},
      {"--problem", "branin", "--methods", "eubo", "--iters", "-1"},
      {"--problem", "branin", "--methods", "eubo", "--oracle-noise", "nan"},
      {"--problem", "branin", "--methods", "eubo", "--options", "{\"no_such_option\": 1}"},
      {"--problem", "branin", "--methods", "eubo", "--options", "not json"},
      {"--problem", "branin", "--methods", "eubo", "--options", "{\"initial_design\": \"x\"}"},
      {"--problem", "branin", "--methods", "eubo", "--frobnicate", "1"},
      {"--problem", "branin", "--methods", "eubo", "--jobs"},
  };
  for (const auto& args : bad) {
    const Result r = bench(args);
    std::string shown;
    for (const auto& a : args) shown += a + " ";
    EXPECT_EQ(r.code, 2) << shown;
    EXPECT_TRUE(r.out.empty()) << shown;
    EXPECT_EQ(lines(r.err), 1) << shown << "\n" << r.err;
  }
}

}  // namespace
}  // namespace prefpush
