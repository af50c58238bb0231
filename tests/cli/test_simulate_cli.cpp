// `prefpush simulate` run as a process (the built binary, path from PREFPUSH_BINARY): JSON on
// stdout for good input; one line on stderr, exit code 2 and an empty stdout for bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_process.hpp"

#include "pusher/simulate.hpp"

namespace prefpush {
namespace {

using cli_test::lines;
using cli_test::Result;

Result run(const std::vector<std::string>& args) {
  return cli_test::run_prefpush("simulate", args);
}

nlohmann::json parse(const Result& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(SimulateCli, HelpPrintsUsage) {
  const Result r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage: prefpush simulate"), std::string::npos);
  EXPECT_NE(r.out.find("--allow-outside"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

TEST(SimulateCli, GoodVectorNoiseFree) {
  const Result r = run({"--tau", "1,3.45,0.14,2", "--noiseless"});
  const nlohmann::json j = parse(r);
  EXPECT_EQ(j["tau"], nlohmann::json({1.0, 3.45, 0.14, 2.0}));
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["steps"], 60);
  EXPECT_NEAR(j["J1"].get<double>(), 5.9, 1e-12);
  EXPECT_NEAR(j["J2"].get<double>(), 3.900, 4e-3);
  EXPECT_NEAR(j["J3"].get<double>(), 35.92, 4e-2);
  EXPECT_NEAR(j["J"].get<double>(),
              0.1 * j["J1"].get<double>() + j["J2"].get<double>() + j["J3"].get<double>(), 1e-9);
  const auto& traj = j["trajectory"];
  ASSERT_EQ(traj.size(), 60u);
  for (const auto& s : traj)
    for (const char* key : {"t", "x", "y", "theta", "d", "ux", "uy"})
      ASSERT_TRUE(s.contains(key) && s[key].is_number()) << key;
  EXPECT_EQ(traj[0]["x"], 4.74);
  EXPECT_EQ(traj[0]["y"], -11.43);
  EXPECT_EQ(traj[0]["t"], 0.0);
  EXPECT_EQ(traj.back()["ux"], 0.0);
  EXPECT_EQ(traj.back()["uy"], 0.0);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_EQ(r.err.rfind("success in 5.9 s, J=", 0), 0u) << r.err;
}

// The JSON carries the library's doubles exactly (round-trip formatting).
TEST(SimulateCli, OutputIsTheLibraryEpisode) {
  const hw::Tau tau{2.0, 1.5, 0.3, 0.7};
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{}, {"--mu-p", "0.3"}, {"--exact-pd"}}) {
    std::vector<std::string> args = {"--tau", "2,1.5,0.3,0.7", "--seed", "7"};
    args.insert(args.end(), extra.begin(), extra.end());
    const nlohmann::json j = parse(run(args));
    hw::PusherParams p;
    if (!extra.empty() && extra[0] == "--mu-p") p.mu_p = 0.3;
    if (!extra.empty() && extra[0] == "--exact-pd") p.exact_pd = true;
    const hw::Episode e = hw::simulate_episode(tau, p, 7);
    EXPECT_EQ(j["status"], hw::to_string(e.status));
    EXPECT_EQ(j["steps"], e.steps);
    EXPECT_EQ(j["J1"].get<double>(), e.cost.j1);
    EXPECT_EQ(j["J2"].get<double>(), e.cost.j2);
    EXPECT_EQ(j["J3"].get<double>(), e.cost.j3);
    ASSERT_EQ(j["trajectory"].size(), e.trajectory.size());
    for (std::size_t k = 0; k < e.trajectory.size(); ++k) {
      const auto& s = j["trajectory"][k];
      ASSERT_EQ(s["x"].get<double>(), e.trajectory[k].x);
      ASSERT_EQ(s["theta"].get<double>(), e.trajectory[k].theta);
      ASSERT_EQ(s["d"].get<double>(), e.trajectory[k].d);
      ASSERT_EQ(s["uy"].get<double>(), e.trajectory[k].uy);
    }
  }
}

TEST(SimulateCli, SeedSelectsTheNoise) {
  const Result a = run({"--tau", "1,3.45,0.14,2", "--seed", "99"});
  const Result b = run({"--tau=1,3.45,0.14,2", "--seed=99"});
  const Result c = run({"--tau", "1,3.45,0.14,2", "--seed", "100"});
  ASSERT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  // Noise-free, the seed does not matter.
  EXPECT_EQ(parse(run({"--tau", "1,3.45,0.14,2", "--noiseless", "--seed", "1"}))["trajectory"],
            parse(run({"--tau", "1,3.45,0.14,2", "--noiseless", "--seed", "2"}))["trajectory"]);
}

TEST(SimulateCli, WeightsSetTheTotalCost) {
  const nlohmann::json j =
      parse(run({"--tau", "4,1,0.31,0.1", "--noiseless", "--weights", "0.035,7.5,11"}));
  EXPECT_EQ(j["status"], "timeout");
  const double total =
      0.035 * j["J1"].get<double>() + 7.5 * j["J2"].get<double>() + 11.0 * j["J3"].get<double>();
  EXPECT_NEAR(j["J"].get<double>(), total, 1e-9 * total);
}

TEST(SimulateCli, TauOutsideTheBoxNeedsAllowOutside) {
  const Result refused = run({"--tau", "5,3.45,0.14,2"});
  EXPECT_EQ(refused.code, 2);
  EXPECT_TRUE(refused.out.empty());
  EXPECT_NE(refused.err.find("tau_x"), std::string::npos) << refused.err;
  const nlohmann::json j = parse(run({"--tau", "5,3.45,0.05,2", "--allow-outside", "--noiseless"}));
  EXPECT_EQ(j["tau"][0], 5.0);
}

TEST(SimulateCli, BadArgumentsAreRefused) {
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"--tau"},
      {"--seed", "3"},
      {"--tau", "1,3.45,0.14"},
      {"--tau", "1,3.45,0.14,2,1"},
      {"--tau", "1,3.45,,0.14,2"},
      {"--tau", "1,3.45,0.14,2,"},
      {"--tau", "1,3.45,0.14,nan"},
      {"--tau", "1,3.45,0.14,NaN"},
      {"--tau", "inf,3.45,0.14,2"},
      {"--tau", "1,3.45,0.14,2x"},
      {"--tau", "1,3.45,0.14, 2"},
      {"--tau", "1,3.45,0.14,1e400"},
      {"--tau", "one,3.45,0.14,2"},
      {"--tau", "0.5,3.45,0.14,2"},
      {"--tau", "1,3.45,0.14,2.01"},
      {"--tau", "0,3.45,0.14,2", "--allow-outside"},
      {"--tau", "1,-3,0.14,2", "--allow-outside"},
      {"--tau", "1,3.45,0.14,2", "--tau", "1,3.45,0.14,2"},
      {"--tau", "1,3.45,0.14,2", "--seed", "-1"},
      {"--tau", "1,3.45,0.14,2", "--seed", "1.5"},
      {"--tau", "1,3.45,0.14,2", "--seed", "18446744073709551616"},
      {"--tau", "1,3.45,0.14,2", "--seed", ""},
      {"--tau", "1,3.45,0.14,2", "--seed"},
      {"--tau", "1,3.45,0.14,2", "--mu-p", "nan"},
      {"--tau", "1,3.45,0.14,2", "--mu-p", "-0.1"},
      {"--tau", "1,3.45,0.14,2", "--mu-p", "5"},
      {"--tau", "1,3.45,0.14,2", "--weights", "1,2"},
      {"--tau", "1,3.45,0.14,2", "--weights", "1,2,3,4"},
      {"--tau", "1,3.45,0.14,2", "--weights", "-1,1,1"},
      {"--tau", "1,3.45,0.14,2", "--weights", "1,nan,1"},
      {"--tau", "1,3.45,0.14,2", "--noiseless=yes"},
      {"--tau", "1,3.45,0.14,2", "--bogus"},
      {"--tau", "1,3.45,0.14,2", "-n"},
      {"--tau", "1,3.45,0.14,2", "extra"},
      // Pushes whose cost is not finite printed "J": null with exit 0 (a CLI review found them).
      {"--tau", "2,2,1,1", "--weights", "1e308,1e308,1e308"},
      {"--tau", "1e-300,1,1,1", "--allow-outside"},
      {"--tau", "1,1,1,1e-10", "--allow-outside"},
  };
  for (const auto& args : cases) {
    std::string shown;
    for (const auto& a : args) shown += "'" + a + "' ";
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << shown;
    EXPECT_TRUE(r.out.empty()) << shown << " printed: " << r.out.substr(0, 200);
    EXPECT_EQ(lines(r.err), 1) << shown << " stderr: " << r.err;
    EXPECT_EQ(r.err.rfind("prefpush simulate: ", 0), 0u) << shown << " stderr: " << r.err;
  }
}

}  // namespace
}  // namespace prefpush
