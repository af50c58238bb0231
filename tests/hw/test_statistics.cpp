// §7.9: the seed's good and bad vectors over 100 seeded noisy episodes each. The seeds are
// fixed (0..99), so these checks are deterministic; their bounds leave room around the
// reference implementation's figures because its noise stream differs from ours.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "pusher/simulate.hpp"

namespace prefpush::hw {
namespace {

struct Summary {
  int count[4] = {0, 0, 0, 0};  // by EpisodeStatus
  std::vector<double> j1, failure_j1;
  int of(EpisodeStatus s) const { return count[static_cast<int>(s)]; }
  double median_j1() const {
    std::vector<double> v = j1;
    std::sort(v.begin(), v.end());
    return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  }
};

Summary run(const Tau& tau, const PusherParams& p, int episodes = 100) {
  Summary s;
  for (int seed = 0; seed < episodes; ++seed) {
    const Episode e = simulate_episode(tau, p, static_cast<std::uint64_t>(seed));
    ++s.count[static_cast<int>(e.status)];
    s.j1.push_back(e.cost.j1);
    if (e.status != EpisodeStatus::success) s.failure_j1.push_back(e.cost.j1);
  }
  return s;
}

// Good: 100 % success, J1 median 5.6 s (reference range 5.1-11.4 s).
TEST(Statistics, GoodVectorAlwaysSucceedsInAboutSixSeconds) {
  const Summary s = run({1.0, 3.45, 0.14, 2.0}, PusherParams{});
  EXPECT_EQ(s.of(EpisodeStatus::success), 100);
  EXPECT_NEAR(s.median_j1(), 5.6, 0.25);
  EXPECT_GE(*std::min_element(s.j1.begin(), s.j1.end()), 4.8);
  EXPECT_LE(*std::max_element(s.j1.begin(), s.j1.end()), 12.0);
}

// Bad: at most 10 % success, the rest time-outs or contact losses, every failure at 19.9 s.
TEST(Statistics, BadVectorMostlyFailsAtTheFullHorizon) {
  const Summary s = run({4.0, 1.0, 0.31, 0.1}, PusherParams{});
  EXPECT_LE(s.of(EpisodeStatus::success), 10);
  EXPECT_EQ(s.of(EpisodeStatus::out_of_bounds), 0);
  EXPECT_GT(s.of(EpisodeStatus::timeout) + s.of(EpisodeStatus::contact_lost), 90);
  for (double j1 : s.failure_j1) EXPECT_NEAR(j1, 19.9, 1e-12);
}

// Bad with a stable contact loop (tau_d >= 0.1207): borderline, about 35 % time-outs.
TEST(Statistics, BadVectorWithStableContactLoopIsBorderline) {
  const Summary s = run({4.0, 1.0, 0.31, 0.2}, PusherParams{});
  EXPECT_EQ(s.of(EpisodeStatus::contact_lost), 0);
  EXPECT_GE(s.of(EpisodeStatus::timeout), 20);
  EXPECT_LE(s.of(EpisodeStatus::timeout), 50);
  EXPECT_NEAR(s.median_j1(), 19.4, 0.3);
}

// §4 alternative: with the exact update the bad vector times out in about 31 % of the runs.
TEST(Statistics, ExactVariantMakesTheBadVectorBorderline) {
  PusherParams p;
  p.exact_pd = true;
  const Summary bad = run({4.0, 1.0, 0.31, 0.1}, p);
  EXPECT_GE(bad.of(EpisodeStatus::timeout), 15);
  EXPECT_LE(bad.of(EpisodeStatus::timeout), 50);
  EXPECT_EQ(bad.of(EpisodeStatus::success) + bad.of(EpisodeStatus::timeout), 100);
  const Summary good = run({1.0, 3.45, 0.14, 2.0}, p);
  EXPECT_EQ(good.of(EpisodeStatus::success), 100);
}

}  // namespace
}  // namespace prefpush::hw
