// `prefpush bench` run as a process: the JSON schema of the CLI contract, results independent of
// --jobs, and bad arguments refused with one line on stderr, exit code 2 and nothing on stdout.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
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
  // Progress on stderr: the initial duels, each iteration and the final fit of each run.
  for (const char* step : {"eubo seed 1: initial duel 2/2", "eubo seed 1: iteration 3/3",
                           "eubo seed 1: fitting the recommendation"})
    EXPECT_NE(a.err.find(step), std::string::npos) << step << " in " << a.err;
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
      // Noise-free problem: the best push's noise-free cost is the best cost seen.
      EXPECT_EQ(r["best_push"].size(), 1u);
      EXPECT_EQ(r["best_push_cost"], r["best_cost"][3]);
      // The method's new pushes after the initial duels (the free EUBO reuses a stored point now
      // and then), and those on a face of the box; random's uniform points never are.
      const int method_pushes = r["method_pushes"];
      EXPECT_EQ(method_pushes, r["experiments"][3].get<int>() - r["experiments"][0].get<int>());
      EXPECT_LE(r["pushes_on_a_face"].get<int>(), method_pushes);
      if (m == 0) {
        EXPECT_EQ(r["pushes_on_a_face"], 0);
      }
      // The model's kernel at the end: one unit-box lengthscale a parameter, a positive scale.
      EXPECT_EQ(r["lengthscales"].size(), 1u);
      EXPECT_GT(r["outputscale"].get<double>(), 0);
      // Best cost by push: one entry per push, non-increasing, and after the pushes of
      // iteration k it is the best cost of that iteration.
      const auto& by_push = r["best_cost_by_experiment"];
      ASSERT_EQ(by_push.size(), r["experiments"][3].get<std::size_t>());
      for (std::size_t n = 1; n < by_push.size(); ++n)
        EXPECT_LE(by_push[n].get<double>(), by_push[n - 1].get<double>());
      for (int k = 0; k < 4; ++k)
        EXPECT_EQ(by_push[r["experiments"][k].get<std::size_t>() - 1], r["best_cost"][k]);
    }
    EXPECT_EQ(ja["methods"][m]["mean_best_cost_by_experiment"].size(),
              runs[0]["best_cost_by_experiment"].size());
    EXPECT_TRUE(ja["methods"][m]["mean_recommended_cost"].is_number());
    int proposed = 0, on_face = 0;
    for (const auto& r : runs)
      proposed += r["method_pushes"].get<int>(), on_face += r["pushes_on_a_face"].get<int>();
    EXPECT_DOUBLE_EQ(ja["methods"][m]["share_on_a_face"].get<double>(),
                     static_cast<double>(on_face) / proposed);
    EXPECT_EQ(ja["methods"][m]["mean_best_cost"].size(), 4u);
    // Everything but the timings is identical with one or two threads.
    for (std::size_t s = 0; s < 2; ++s) {
      EXPECT_EQ(ja["methods"][m]["runs"][s]["best_cost"], jb["methods"][m]["runs"][s]["best_cost"]);
      EXPECT_EQ(ja["methods"][m]["runs"][s]["recommended"],
                jb["methods"][m]["runs"][s]["recommended"]);
    }
  }
  EXPECT_NEAR(ja["minimum"].get<double>(), -6.0207, 1e-3);
  // The stderr tables: regret by duel and by push, up to the 7 pushes every method reached.
  EXPECT_NE(a.err.find("best regret by duel"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("push 7"), std::string::npos) << a.err;
  EXPECT_EQ(a.err.find("push 8"), std::string::npos) << a.err;
  // Winner stays: hb-ei runs one new push per iteration, random two.
  EXPECT_EQ(ja["methods"][2]["runs"][0]["experiments"][3], 4 + 3);
  EXPECT_EQ(ja["methods"][0]["runs"][0]["experiments"][3], 4 + 6);
  // The same seed gives every method the same initial duels.
  EXPECT_EQ(ja["methods"][0]["runs"][1]["best_cost"][0],
            ja["methods"][1]["runs"][1]["best_cost"][0]);
}

// Each run's duel log replays the run: its new pushes give the best cost by push, a stored push
// comes back with the cost it had, the exact oracle's vote goes to the lower cost, and a
// winner-stays method's first point is the winner of the duel before.
TEST(BenchCli, TheDuelLogReplaysEachRun) {
  const Result r = bench({"--problem", "branin", "--methods", "random,hb-ucb", "--seeds", "2",
                          "--init", "3", "--iters", "4"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& m : j["methods"])
    for (const auto& run : m["runs"]) {
      const auto& duels = run["duels"];
      ASSERT_EQ(duels.size(), 7u);
      std::vector<std::pair<nlohmann::json, double>> pushes;  // setting, observed cost
      std::vector<double> best_by_push;
      for (std::size_t k = 0; k < duels.size(); ++k) {
        const auto& d = duels[k];
        EXPECT_EQ(d["by_method"].get<bool>(), k >= 3);
        for (const char* side : {"a", "b"}) {
          const std::string s(side);
          const double cost = d["cost_" + s];
          if (d[s + "_is_new"].get<bool>()) {
            pushes.emplace_back(d[s], cost);
            best_by_push.push_back(best_by_push.empty() ? cost
                                                        : std::min(best_by_push.back(), cost));
          } else {
            const auto seen = std::find_if(pushes.begin(), pushes.end(),
                                           [&](const auto& p) { return p.first == d[s]; });
            ASSERT_NE(seen, pushes.end()) << "a reused push was never made";
            EXPECT_EQ(seen->second, cost);
          }
        }
        EXPECT_EQ(d["outcome"],
                  d["cost_a"].get<double>() < d["cost_b"].get<double>() ? "a_better" : "b_better");
        if (m["name"] == "hb-ucb" && k > 3) {
          const auto& before = duels[k - 1];
          EXPECT_EQ(d["a"], before["outcome"] == "a_better" ? before["a"] : before["b"]);
          EXPECT_FALSE(d["a_is_new"].get<bool>());
        }
      }
      EXPECT_EQ(run["best_cost_by_experiment"], nlohmann::json(best_by_push));
    }
}

// On the noisy pusher the lowest observed cost is one noisy draw; the best push's noise-free cost
// is that push run again without noise, the measure the recommendation's cost is given in.
TEST(BenchCli, TheBestPushOfANoisyProblemIsScoredWithoutNoiseLikeTheRecommendation) {
  const Result r = bench({"--problem", "pusher", "--methods", "random", "--seeds", "3", "--init",
                          "2", "--iters", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("best push cost"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  int differs = 0;
  for (const auto& run : j["methods"][0]["runs"]) {
    std::string tau;
    for (double v : run["best_push"]) tau += (tau.empty() ? "" : ",") + std::to_string(v);
    // to_string keeps 6 decimals: the replayed push is the same one up to that rounding.
    const Result sim = cli_test::run_prefpush("simulate", {"--tau", tau, "--noiseless"});
    ASSERT_EQ(sim.code, 0) << sim.err;
    const double replay = nlohmann::json::parse(sim.out)["J"].get<double>();
    EXPECT_NEAR(run["best_push_cost"].get<double>(), replay, 1e-3 * (1 + std::abs(replay)));
    if (run["best_push_cost"] != run["best_cost"][2]) ++differs;
  }
  EXPECT_GT(differs, 0);  // the push noise is real: observed and noise-free costs differ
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

// The options a run used are in its JSON, every one of them (a run with --options looked like
// one without, a CLI review found).
TEST(BenchCli, TheJsonRecordsTheOptionsTheRunUsed) {
  std::vector<std::string> args = kSmall;
  args.insert(args.end(), {"--options", "{\"refit_every\": 5, \"face_margin\": 0.02}"});
  const Result with = bench(args), without = bench(kSmall);
  ASSERT_EQ(with.code, 0) << with.err;
  ASSERT_EQ(without.code, 0) << without.err;
  const nlohmann::json a = nlohmann::json::parse(with.out)["options"],
                       b = nlohmann::json::parse(without.out)["options"];
  EXPECT_EQ(a["refit_every"], 5);
  EXPECT_EQ(a["face_margin"], 0.02);
  EXPECT_EQ(b["face_margin"], 0.0);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 10u);  // all of them, not only the ones given
}

TEST(BenchCli, EuboKeepingOneSideRunsAtMostOnePushPerDuel) {
  // Free EUBO proposes two new points a duel (fewer only when one lands on a stored push).
  auto increments = [](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"--problem", "branin", "--methods", "eubo",    "--seeds",
                                     "2",         "--init", "3",         "--iters", "5"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = bench(args);
    EXPECT_EQ(r.code, 0) << r.err;
    std::vector<int> out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const auto& run : j["methods"][0]["runs"]) {
      EXPECT_EQ(run["experiments"][0], 6);
      for (int k = 1; k <= 5; ++k)
        out.push_back(run["experiments"][k].get<int>() - run["experiments"][k - 1].get<int>());
    }
    return out;
  };
  for (const std::string keep : {"winner", "best"})
    for (int step : increments({"--options", "{\"eubo_first_point\": \"" + keep + "\"}"}))
      EXPECT_LE(step, 1) << keep;
  const std::vector<int> free = increments({});
  EXPECT_EQ(*std::max_element(free.begin(), free.end()), 2);
}

// `--oracle-noise 5%` is 5 % of the cost's range over the box; forrester's range, from a
// 100,001-point grid here: f(1) = 16 sin 8 = 15.83 down to the minimum -6.02.
TEST(BenchCli, ARelativeOracleNoiseIsAShareOfTheRangeOverTheBox) {
  const Result r = bench({"--problem", "forrester", "--methods", "random", "--seeds", "1", "--init",
                          "2", "--iters", "1", "--oracle-noise", "5%"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i <= 100000; ++i) {
    const double x = i / 100000.0;
    const double f = (6 * x - 2) * (6 * x - 2) * std::sin(12 * x - 4);
    lo = std::min(lo, f), hi = std::max(hi, f);
  }
  EXPECT_NEAR(j["cost_range"].get<double>(), hi - lo, 1e-3 * (hi - lo));
  EXPECT_NEAR(j["oracle_noise"].get<double>(), 0.05 * (hi - lo), 1e-3 * (hi - lo));
  // An absolute scale is kept as given, with no range.
  const Result a = bench({"--problem", "forrester", "--methods", "random", "--seeds", "1", "--init",
                          "2", "--iters", "1", "--oracle-noise", "0.5"});
  ASSERT_EQ(a.code, 0) << a.err;
  const nlohmann::json ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["oracle_noise"], 0.5);
  EXPECT_TRUE(ja["cost_range"].is_null());
}

// Ctrl-C lost every finished run: the output was written only at the end. Now the seeds every
// method finished are written, marked interrupted, with the runs of an uninterrupted bench.
TEST(BenchCli, CtrlCWritesTheSeedsEveryMethodFinished) {
  char json_path[] = "/tmp/prefpush_bench_stopped_XXXXXX";
  const int fd = mkstemp(json_path);
  ASSERT_GE(fd, 0);
  close(fd);
  const std::vector<std::string> args = {"--problem", "branin", "--methods", "random,hb-ucb",
                                         "--init",    "12",     "--iters",   "60",
                                         "--jobs",    "2"};
  std::vector<std::string> long_run = args;
  long_run.insert(long_run.end(), {"--seeds", "200", "--json", json_path});
  const cli_test::Started started = cli_test::start_prefpush("bench", long_run);
  ASSERT_GT(started.pid, 0);
  bool seeds_done = false;
  for (int i = 0; i < 1200 && !seeds_done; ++i) {  // up to 2 min (sanitizer builds are slow)
    seeds_done =
        cli_test::slurp(started.err_path).find("hb-ucb seed 2: fitting") != std::string::npos;
    if (!seeds_done) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(started.pid, SIGINT);
  const Result stopped = cli_test::finish(started);
  ASSERT_TRUE(seeds_done) << stopped.err;
  EXPECT_EQ(stopped.code, 128 + SIGINT) << stopped.err;
  EXPECT_NE(stopped.err.find("signal 2, stopping"), std::string::npos) << stopped.err;
  const std::string written = cli_test::slurp(json_path);
  unlink(json_path);
  ASSERT_FALSE(written.empty()) << stopped.err;
  const nlohmann::json j = nlohmann::json::parse(written);
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_EQ(j["seeds_requested"], 200);
  const auto seeds = j["seeds"].get<std::vector<int>>();
  ASSERT_GE(seeds.size(), 1u);
  ASSERT_LT(seeds.size(), 200u);
  EXPECT_NE(stopped.err.find("interrupted: " + std::to_string(seeds.size()) + " of 200 seeds"),
            std::string::npos)
      << stopped.err;
  // The same seeds of an uninterrupted bench give the same runs, whole.
  std::vector<std::string> short_run = args;
  short_run.insert(short_run.end(), {"--seeds", std::to_string(seeds.back() + 1)});
  const Result whole = bench(short_run);
  ASSERT_EQ(whole.code, 0) << whole.err;
  const nlohmann::json w = nlohmann::json::parse(whole.out);
  EXPECT_FALSE(w["interrupted"].get<bool>());
  EXPECT_EQ(w["seeds"].size(), w["seeds_requested"].get<std::size_t>());
  ASSERT_EQ(j["methods"].size(), 2u);
  for (std::size_t m = 0; m < 2; ++m) {
    const auto& runs = j["methods"][m]["runs"];
    ASSERT_EQ(runs.size(), seeds.size());
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      EXPECT_EQ(runs[k]["seed"], seeds[k]);
      EXPECT_EQ(runs[k]["best_cost"].size(), 61u);
      EXPECT_EQ(runs[k]["best_cost"], w["methods"][m]["runs"][seeds[k]]["best_cost"]);
      EXPECT_EQ(runs[k]["recommended"], w["methods"][m]["runs"][seeds[k]]["recommended"]);
    }
  }
}

// Stopped before any seed is whole: nothing is written, and the exit code names the signal.
TEST(BenchCli, StoppedBeforeAnySeedIsWholeWritesNothing) {
  const cli_test::Started started = cli_test::start_prefpush(
      "bench", {"--problem", "branin", "--methods", "hb-ucb", "--seeds", "5", "--iters", "500"});
  ASSERT_GT(started.pid, 0);
  for (int i = 0; i < 600; ++i) {  // the run is going
    if (cli_test::slurp(started.err_path).find("hb-ucb seed 0: iteration 1/") != std::string::npos)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(started.pid, SIGTERM);
  const Result stopped = cli_test::finish(started);
  EXPECT_EQ(stopped.code, 128 + SIGTERM) << stopped.err;
  EXPECT_NE(stopped.err.find("nothing written"), std::string::npos) << stopped.err;
  EXPECT_EQ(stopped.out, "");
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
      {"--problem", "branin", "--methods", "eubo", "--init", "201"},  // minutes in a silent fit
      {"--problem", "branin", "--methods", "eubo", "--oracle-noise", "nan"},
      {"--problem", "branin", "--methods", "eubo", "--oracle-noise", "%"},
      {"--problem", "branin", "--methods", "eubo", "--oracle-noise", "-5%"},
      {"--problem", "branin", "--methods", "eubo", "--oracle-noise", "1e308%"},
      {"--problem", "branin", "--methods", "eubo", "--options", "{\"no_such_option\": 1}"},
      {"--problem", "branin", "--methods", "eubo", "--options", "not json"},
      {"--problem", "branin", "--methods", "eubo", "--options",
       "{\"face_margin\": 0.02, \"face_margin\": 0}"},
      {"--problem", "branin", "--methods", "eubo", "--options", "{\"initial_design\": \"x\"}"},
      {"--problem", "branin", "--methods", "eubo", "--options", "{\"eubo_first_point\": 1}"},
      {"--problem", "branin", "--methods", "eubo", "--frobnicate", "1"},
      {"--problem", "branin", "--methods", "eubo", "--jobs"},
      // A CLI review found these: a folder as the learned cost (an iostream error, exit 1), and
      // two spellings of an output file that does not exist yet (the report replaced the JSON).
      {"--problem", "learned:/tmp", "--methods", "eubo"},
      {"--problem", "learned:/dev/zero", "--methods", "eubo"},  // was read until memory ran out
      // Settings that were ignored without a word.
      {"--problem", "branin", "--methods", "random,"},
      {"--problem", "branin", "--methods", "random,eubo,random"},  // ran random twice
      {"--problem", "branin", "--methods", "random", "--oracle-flip", "0.7"},
      {"--problem", "branin", "--methods", "random", "--options", "{\"initial_random_duels\": 50}"},
      {"--problem", "branin", "--methods", "random", "--json", "/tmp/prefpush-no-such-out.json",
       "--report", "/tmp/./prefpush-no-such-out.json"},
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
