// Episodes and cost terms: pusher-slider.md §5, §6, §7.8, §7.10.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "pusher/cost.hpp"
#include "pusher/model.hpp"
#include "pusher/simulate.hpp"

namespace prefpush::hw {
namespace {

const Tau kGood{1.0, 3.45, 0.14, 2.0};
const Tau kBad{4.0, 1.0, 0.31, 0.1};

PusherParams noiseless() {
  PusherParams p;
  p.noise_enabled = false;
  return p;
}

void expect_rel(double actual, double expected, double rel, const char* what) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
}

// §7.8, good vector: success at 5.9 s with the reference implementation's values.
TEST(ReferenceValues, GoodVector) {
  const Episode e = simulate_episode(kGood, noiseless(), 0);
  EXPECT_EQ(e.status, EpisodeStatus::success);
  EXPECT_EQ(e.steps, 60);
  EXPECT_NEAR(e.cost.j1, 5.9, 1e-12);
  expect_rel(e.cost.j2, 3.900, 1e-3, "J2");
  expect_rel(e.cost.j3, 35.92, 1e-3, "J3");
  const TrajectorySample& last = e.trajectory.back();
  expect_rel(last.x, 1.7261, 1e-3, "x");
  expect_rel(last.y, 29.0404, 1e-3, "y");
  expect_rel(last.theta, 0.4353, 1e-3, "theta");
  expect_rel(last.d, -2.569, 1e-3, "d");
  // §8: the start turn of +56.7 deg is done within about a second.
  EXPECT_GT(e.trajectory[10].theta - e.trajectory[0].theta, 56.7 * std::numbers::pi / 180 * 0.95);
}

// §7.8, bad vector: time-out with the d-loop chattering at the input limit.
TEST(ReferenceValues, BadVector) {
  const PusherParams p = noiseless();
  const Episode e = simulate_episode(kBad, p, 0);
  EXPECT_EQ(e.status, EpisodeStatus::timeout);
  EXPECT_EQ(e.steps, 200);
  EXPECT_NEAR(e.cost.j1, 19.9, 1e-12);
  expect_rel(e.cost.j2, 202.96, 1e-3, "J2");
  expect_rel(e.cost.j3, 7183.3, 1e-3, "J3");
  // Period-two oscillation of d and saturated u_y over the second half of the push.
  int alternations = 0, saturated = 0, counted = 0;
  for (std::size_t k = 100; k + 1 < e.trajectory.size(); ++k, ++counted) {
    const double a = e.trajectory[k].d - e.trajectory[k - 1].d;
    const double b = e.trajectory[k + 1].d - e.trajectory[k].d;
    if (a * b < 0) ++alternations;
    if (std::abs(e.trajectory[k].uy) == p.uy_max_cm_s) ++saturated;
  }
  EXPECT_GT(alternations, 0.9 * counted);
  EXPECT_GT(saturated, 0.9 * counted);
}

// §7.9 / §8: with a stable contact loop the bad vector is only slow (about 19.4 s).
TEST(ReferenceValues, BadVectorWithStableContactLoopIsBorderline) {
  const Episode e = simulate_episode({4.0, 1.0, 0.31, 0.2}, noiseless(), 0);
  EXPECT_EQ(e.status, EpisodeStatus::success);
  EXPECT_NEAR(e.cost.j1, 19.4, 0.15);
}

// §4 alternative: the exact loop update (good run 5.6 s; bad run succeeds in 19.4 s).
TEST(ReferenceValues, ExactLoopVariant) {
  PusherParams p = noiseless();
  p.exact_pd = true;
  const Episode good = simulate_episode(kGood, p, 0);
  EXPECT_EQ(good.status, EpisodeStatus::success);
  EXPECT_NEAR(good.cost.j1, 5.6, 0.15);
  const Episode bad = simulate_episode(kBad, p, 0);
  EXPECT_EQ(bad.status, EpisodeStatus::success);
  EXPECT_NEAR(bad.cost.j1, 19.4, 0.15);
}

TEST(Episode, TrajectoryLayoutAndRecordedInputs) {
  const PusherParams p = noiseless();
  const Episode e = simulate_episode(kGood, p, 0);
  ASSERT_EQ(e.steps, static_cast<int>(e.trajectory.size()));
  EXPECT_EQ(e.tau, kGood);
  const TrajectorySample& x0 = e.trajectory.front();
  EXPECT_EQ(x0.x, p.start_x_cm);
  EXPECT_EQ(x0.y, p.start_y_cm);
  EXPECT_EQ(x0.theta, p.start_theta_rad);
  EXPECT_EQ(x0.d, p.start_d_cm);
  EXPECT_EQ(e.trajectory.back().ux, 0);
  EXPECT_EQ(e.trajectory.back().uy, 0);
  // Noise-free, each sample is the model step of the previous one under the recorded input.
  const PusherModel m(p);
  for (std::size_t k = 0; k < e.trajectory.size(); ++k) {
    const TrajectorySample& s = e.trajectory[k];
    EXPECT_NEAR(s.t, 0.1 * static_cast<double>(k), 1e-12);
    if (k + 1 == e.trajectory.size()) break;
    const PusherState next = m.step({s.x, s.y, s.theta, s.d}, {s.ux, s.uy});
    const TrajectorySample& n = e.trajectory[k + 1];
    EXPECT_EQ(next.x, n.x);
    EXPECT_EQ(next.y, n.y);
    EXPECT_EQ(next.theta, n.theta);
    EXPECT_EQ(next.d, n.d);
  }
}

// With noise: the input noise is in the recorded input (u_x >= 0 kept), the pose noise perturbs
// x, y, theta by a few sigma at most, and d is never perturbed.
TEST(Episode, NoiseEntersWhereTheSpecSaysIt) {
  const PusherParams p;
  const PusherModel m(p);
  const Episode e = simulate_episode(kGood, p, 11);
  ASSERT_GT(e.steps, 40);
  double max_pose = 0, sum_sq = 0;
  int n = 0;
  for (std::size_t k = 0; k + 1 < e.trajectory.size(); ++k) {
    const TrajectorySample& s = e.trajectory[k];
    EXPECT_GE(s.ux, 0);
    const PusherState next = m.step({s.x, s.y, s.theta, s.d}, {s.ux, s.uy});
    const TrajectorySample& t = e.trajectory[k + 1];
    EXPECT_EQ(next.d, t.d);
    max_pose = std::max({max_pose, std::abs(t.x - next.x), std::abs(t.y - next.y)});
    sum_sq += (t.x - next.x) * (t.x - next.x) + (t.y - next.y) * (t.y - next.y);
    n += 2;
    EXPECT_LT(std::abs(t.theta - next.theta), 6 * p.pose_noise_std_rad);
  }
  EXPECT_LT(max_pose, 6 * p.pose_noise_std_cm);
  EXPECT_NEAR(std::sqrt(sum_sq / n), p.pose_noise_std_cm, 0.3 * p.pose_noise_std_cm);
  // The start is sampled around the mean.
  EXPECT_NE(e.trajectory[0].x, p.start_x_cm);
  EXPECT_LT(std::abs(e.trajectory[0].x - p.start_x_cm), 6 * p.start_x_std_cm);
  EXPECT_EQ(e.trajectory[0].d, p.start_d_cm);
}

// Noise cannot make the pusher pull: a noisy u_x below zero is applied (and recorded) as 0.
TEST(Episode, NoisyNormalInputIsClampedAtZero) {
  PusherParams p;
  p.input_noise_std_cm_s = 5.0;  // large enough that u_cmd + noise often goes negative
  int zeros = 0;
  for (std::uint64_t seed = 0; seed < 5; ++seed)
    for (const TrajectorySample& s : simulate_episode(kGood, p, seed).trajectory) {
      EXPECT_GE(s.ux, 0.0);
      zeros += s.ux == 0.0;
    }
  EXPECT_GT(zeros, 5);  // the last samples (u = 0 by definition) are at most 5 of them
}

bool same_bits(const Episode& a, const Episode& b) {
  if (a.status != b.status || a.steps != b.steps || a.trajectory.size() != b.trajectory.size())
    return false;
  if (std::memcmp(&a.cost, &b.cost, sizeof a.cost) != 0) return false;
  return std::memcmp(a.trajectory.data(), b.trajectory.data(),
                     a.trajectory.size() * sizeof(TrajectorySample)) == 0;
}

// §2.5: five or more RK4 sub-steps give the same episode to 1e-4.
TEST(Episode, FiveSubstepsGiveTheSameEpisode) {
  PusherParams five = noiseless(), fifty = noiseless();
  five.substeps = 5;
  fifty.substeps = 50;
  for (const Tau& tau : {kGood, Tau{2.0, 2.0, 0.5, 0.5}}) {
    const Episode a = simulate_episode(tau, five, 0), b = simulate_episode(tau, fifty, 0);
    ASSERT_EQ(a.steps, b.steps);
    for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
      EXPECT_NEAR(a.trajectory[k].x, b.trajectory[k].x, 1e-4);
      EXPECT_NEAR(a.trajectory[k].y, b.trajectory[k].y, 1e-4);
      EXPECT_NEAR(a.trajectory[k].theta, b.trajectory[k].theta, 1e-4);
      EXPECT_NEAR(a.trajectory[k].d, b.trajectory[k].d, 1e-4);
    }
  }
}

TEST(Episode, SameSeedGivesTheSameEpisodeBitForBit) {
  const PusherParams p;
  for (const Tau& tau : {kGood, kBad}) {
    EXPECT_TRUE(same_bits(simulate_episode(tau, p, 1234), simulate_episode(tau, p, 1234)));
    EXPECT_FALSE(same_bits(simulate_episode(tau, p, 1234), simulate_episode(tau, p, 1235)));
  }
  // Without noise the seed is irrelevant.
  EXPECT_TRUE(
      same_bits(simulate_episode(kGood, noiseless(), 1), simulate_episode(kGood, noiseless(), 2)));
}

constexpr int kPinnedSteps = 61;
constexpr double kPinnedJ2 = 3.8802589962551304;
constexpr double kPinnedJ3 = 45.460615290774442;
constexpr double kPinnedX0 = 4.5076098757616689;

// Pins the noise stream: a change of draw order or of the generator shows up here. (The values
// depend on libm's sin/cos/exp only through the last bits, hence the tolerance.)
TEST(Episode, SeededNoisyEpisodeIsPinned) {
  const Episode e = simulate_episode(kGood, PusherParams{}, 42);
  EXPECT_EQ(e.status, EpisodeStatus::success);
  EXPECT_EQ(e.steps, kPinnedSteps);
  expect_rel(e.cost.j2, kPinnedJ2, 1e-9, "J2");
  expect_rel(e.cost.j3, kPinnedJ3, 1e-9, "J3");
  expect_rel(e.trajectory[0].x, kPinnedX0, 1e-12, "x0");
}

TEST(Episode, EveryStatusMatchesItsTerminalCondition) {
  const PusherParams p;
  int seen[5] = {0, 0, 0, 0, 0};
  for (const Tau& tau : {kGood, kBad, Tau{1, 1, 2, 2}})
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
      const Episode e = simulate_episode(tau, p, seed);
      ++seen[static_cast<int>(e.status)];
      const auto inside = [&](const TrajectorySample& s) {
        return std::hypot(s.x - p.goal_x_cm, s.y - p.goal_y_cm) <= p.success_radius_cm;
      };
      const auto in_bounds = [&](const TrajectorySample& s) {
        return s.x >= p.x_min_cm && s.x <= p.x_max_cm && s.y >= p.y_min_cm && s.y <= p.y_max_cm;
      };
      const auto in_contact = [&](const TrajectorySample& s) {
        return std::abs(s.d) <= p.side_cm / 2;
      };
      // No sample before the last one ends the episode.
      for (std::size_t k = 1; k + 1 < e.trajectory.size(); ++k) {
        const auto& s = e.trajectory[k];
        ASSERT_TRUE(!inside(s) && in_bounds(s) && in_contact(s)) << "seed " << seed << " k " << k;
      }
      const auto& last = e.trajectory.back();
      const double horizon = (p.max_samples - 1) * p.dt_s;
      switch (e.status) {
        case EpisodeStatus::success:
          EXPECT_TRUE(inside(last));
          EXPECT_LE(e.cost.j2, p.success_radius_cm * p.success_radius_cm);  // §7.10
          EXPECT_NEAR(e.cost.j1, (e.steps - 1) * p.dt_s, 1e-12);
          break;
        case EpisodeStatus::timeout:
          EXPECT_EQ(e.steps, p.max_samples);
          EXPECT_TRUE(!inside(last) && in_bounds(last) && in_contact(last));
          EXPECT_NEAR(e.cost.j1, horizon, 1e-12);
          break;
        case EpisodeStatus::out_of_bounds:
          EXPECT_TRUE(!inside(last) && !in_bounds(last));
          EXPECT_NEAR(e.cost.j1, horizon, 1e-12);  // §6 crash penalty
          break;
        case EpisodeStatus::contact_lost:
          EXPECT_TRUE(!inside(last) && in_bounds(last) && !in_contact(last));
          EXPECT_NEAR(e.cost.j1, horizon, 1e-12);
          break;
        case EpisodeStatus::safety_stop:
          ADD_FAILURE() << "the simulator never stops for safety";
          break;
      }
    }
  // The sample covers success, time-out, and at least one kind of crash.
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_GT(seen[2] + seen[3], 0);
}

TEST(Episode, OutOfBoundsEndsEarlyWithTheCrashPenalty) {
  PusherParams p = noiseless();
  p.y_min_cm = p.start_y_cm - 1;
  p.y_max_cm = p.start_y_cm + 0.2;  // the first push leaves this narrow box
  const Episode e = simulate_episode(kGood, p, 0);
  EXPECT_EQ(e.status, EpisodeStatus::out_of_bounds);
  EXPECT_LT(e.steps, 10);
  EXPECT_NEAR(e.cost.j1, 19.9, 1e-12);
}

TEST(Episode, ShortHorizonTimesOut) {
  PusherParams p = noiseless();
  p.max_samples = 30;
  const Episode e = simulate_episode(kGood, p, 0);
  EXPECT_EQ(e.status, EpisodeStatus::timeout);
  EXPECT_EQ(e.steps, 30);
  EXPECT_NEAR(e.cost.j1, 2.9, 1e-12);
}

TEST(Episode, TauOutsideTheBoxIsSimulatedButUnusableTauIsRefused) {
  EXPECT_NO_THROW(simulate_episode({5.0, 0.5, 3.0, 0.05}, noiseless(), 0));
  EXPECT_THROW(simulate_episode({1.0, 1.0, 0.0, 1.0}, noiseless(), 0), std::invalid_argument);
  EXPECT_THROW(simulate_episode({1.0, -1.0, 1.0, 1.0}, noiseless(), 0), std::invalid_argument);
  PusherParams bad = noiseless();
  bad.dt_s = 0;
  EXPECT_THROW(simulate_episode(kGood, bad, 0), std::invalid_argument);
}

// §7.10: rotating the world (start, goal, hence the task frame, and theta_0) rotates the
// trajectory; translating it translates the trajectory. The bounds are opened so they cannot
// interfere.
TEST(Invariance, RigidMotionOfTheWorldMovesTheTrajectory) {
  PusherParams base = noiseless();
  base.x_min_cm = base.y_min_cm = -1e3;
  base.x_max_cm = base.y_max_cm = 1e3;
  const Episode ref = simulate_episode(kGood, base, 0);
  for (const double alpha : {0.7, -2.0, std::numbers::pi}) {
    const double ca = std::cos(alpha), sa = std::sin(alpha), tx = 5.0, ty = -3.0;
    const auto move_x = [&](double x, double y) { return ca * x - sa * y + tx; };
    const auto move_y = [&](double x, double y) { return sa * x + ca * y + ty; };
    PusherParams p = base;
    p.start_x_cm = move_x(base.start_x_cm, base.start_y_cm);
    p.start_y_cm = move_y(base.start_x_cm, base.start_y_cm);
    p.goal_x_cm = move_x(base.goal_x_cm, base.goal_y_cm);
    p.goal_y_cm = move_y(base.goal_x_cm, base.goal_y_cm);
    p.start_theta_rad = base.start_theta_rad + alpha;
    const Episode e = simulate_episode(kGood, p, 0);
    ASSERT_EQ(e.status, ref.status);
    ASSERT_EQ(e.steps, ref.steps);
    for (std::size_t k = 0; k < ref.trajectory.size(); ++k) {
      const TrajectorySample& r = ref.trajectory[k];
      const TrajectorySample& s = e.trajectory[k];
      EXPECT_NEAR(s.x, move_x(r.x, r.y), 1e-9);
      EXPECT_NEAR(s.y, move_y(r.x, r.y), 1e-9);
      EXPECT_NEAR(std::remainder(s.theta - r.theta - alpha, 2 * std::numbers::pi), 0, 1e-9);
      EXPECT_NEAR(s.d, r.d, 1e-9);
      EXPECT_NEAR(s.ux, r.ux, 1e-9);
      EXPECT_NEAR(s.uy, r.uy, 1e-9);
    }
    EXPECT_NEAR(e.cost.j2, ref.cost.j2, 1e-9);
    EXPECT_NEAR(e.cost.j3, ref.cost.j3, 1e-7);
  }
}

TEST(Cost, TermsOfAHandMadeTrajectory) {
  const PusherParams p;
  const std::vector<TrajectorySample> traj = {{0.0, 0.0, 20.0, 0, 0.0, 1, 0},
                                              {0.1, 0.0, 24.0, 0, 0.5, 1, 0},
                                              {0.2, 1.0, 28.5, 0, 0.3, 0, 0}};
  const CostTerms c = cost_terms(traj, EpisodeStatus::timeout, p);
  EXPECT_NEAR(c.j1, 0.2, 1e-15);
  EXPECT_NEAR(c.j2, 1.0 + 2.25, 1e-12);
  EXPECT_NEAR(c.j3, (25.0 + 4.0) * 0.1, 1e-12);  // rates 5 and -2 cm/s
  for (EpisodeStatus crash : {EpisodeStatus::out_of_bounds, EpisodeStatus::contact_lost}) {
    const CostTerms k = cost_terms(traj, crash, p);
    EXPECT_NEAR(k.j1, 19.9, 1e-12);
    EXPECT_EQ(k.j2, c.j2);
    EXPECT_EQ(k.j3, c.j3);
  }
  EXPECT_NEAR(cost_terms(traj, EpisodeStatus::success, p).j1, 0.2, 1e-15);
}

TEST(Cost, WeightSetsOfTheSeed) {
  const CostTerms t{5.9, 3.9, 35.92};
  EXPECT_NEAR(CostWeights::initial().total(t), 0.1 * 5.9 + 3.9 + 35.92, 1e-12);
  EXPECT_NEAR(CostWeights::refined().total(t), 0.035 * 5.9 + 7.5 * 3.9 + 11.0 * 35.92, 1e-12);
  EXPECT_NEAR(CostWeights{}.total(t), CostWeights::initial().total(t), 0);
}

}  // namespace
}  // namespace prefpush::hw
