// Cascaded controller, pusher-slider.md §4.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <numbers>
#include <vector>

#include "pusher/controller.hpp"
#include "pusher/model.hpp"
#include "rng.hpp"

namespace prefpush::hw {
namespace {

const Tau kGood{1.0, 3.45, 0.14, 2.0};
const Tau kBad{4.0, 1.0, 0.31, 0.1};

PusherState nominal_start(const PusherParams& p) {
  return {p.start_x_cm, p.start_y_cm, p.start_theta_rad, p.start_d_cm};
}

TEST(CascadedController, TaskFramePointsFromTheMeanStartToTheGoal) {
  const CascadedController c(kGood, PusherParams{});
  EXPECT_NEAR(c.task_angle() * 180 / std::numbers::pi, 96.53, 5e-3);
}

// The start heading (39.8 deg) lies 56.7 deg right of the task direction: the first command
// plans a negative offset (to turn left) at the full rate limit and pushes forward.
TEST(CascadedController, FirstCommandStartsTheLeftTurn) {
  const PusherParams p;
  CascadedController c(kGood, p);
  c.reset(nominal_start(p));
  const PusherInput u = c.command(nominal_start(p));
  EXPECT_DOUBLE_EQ(c.d_bar(), -p.d_rate_max_cm_s * p.dt_s);
  EXPECT_GT(u.ux, 0);
  EXPECT_LT(u.uy, 0);
}

// On the line to the goal, heading along it, with d = 0, every loop error is zero: a pure push.
TEST(CascadedController, OnTrackItPushesStraight) {
  PusherParams p;
  CascadedController probe(kGood, p);
  const double phi = probe.task_angle();
  const PusherState x{p.goal_x_cm - 20 * std::cos(phi), p.goal_y_cm - 20 * std::sin(phi),
                      phi - p.theta_off_rad, 0.0};
  CascadedController c(kGood, p);
  c.reset(x);
  const PusherModel m(p);
  PusherState s = x;
  for (int k = 0; k < 20; ++k) {
    const PusherInput u = c.command(s);
    EXPECT_NEAR(u.uy, 0, 1e-12);
    EXPECT_NEAR(c.d_bar(), 0, 1e-12);
    EXPECT_GE(u.ux, p.v_min_cm_s);
    s = m.step(s, u);
  }
  EXPECT_NEAR(s.theta, x.theta, 1e-12);
  EXPECT_NEAR(s.d, 0, 1e-12);
}

// Saturations of §4/§5 hold on arbitrary states, for both loop variants.
TEST(CascadedController, CommandsRespectEverySaturation) {
  for (bool exact : {false, true}) {
    PusherParams p;
    p.exact_pd = exact;
    for (const Tau& tau : {kGood, kBad, Tau{4, 4, 2, 2}, Tau{1, 1, 0.1, 0.1}}) {
      CascadedController c(tau, p);
      Rng rng(7);
      c.reset(nominal_start(p));
      double d_bar_prev = c.d_bar();
      for (int k = 0; k < 300; ++k) {
        const PusherState x{rng.uniform(-20, 20), rng.uniform(-25, 45),
                            rng.uniform(-std::numbers::pi, std::numbers::pi),
                            rng.uniform(-4.5, 4.5)};
        const PusherInput u = c.command(x);
        ASSERT_TRUE(std::isfinite(u.ux) && std::isfinite(u.uy));
        EXPECT_GE(u.ux, 0);
        EXPECT_LE(u.ux, p.ux_max_cm_s);
        EXPECT_LE(std::abs(u.uy), p.uy_max_cm_s);
        EXPECT_LE(std::abs(c.d_bar()), p.d_max_cm() + 1e-12);
        EXPECT_LE(std::abs(c.d_bar() - d_bar_prev), p.d_rate_max_cm_s * p.dt_s + 1e-12);
        d_bar_prev = c.d_bar();
      }
    }
  }
}

TEST(CascadedController, ResetRestartsTheSameSequence) {
  const PusherParams p;
  const PusherModel m(p);
  CascadedController c(kGood, p);
  PusherInput first[2][15];
  for (auto& run : first) {
    c.reset(nominal_start(p));
    PusherState s = nominal_start(p);
    for (auto& u : run) s = m.step(s, u = c.command(s));
  }
  for (int k = 0; k < 15; ++k) {
    EXPECT_EQ(first[0][k].ux, first[1][k].ux);
    EXPECT_EQ(first[0][k].uy, first[1][k].uy);
  }
}

// Loop (iii)'s feed-forward keeps d on the plan d_bar without noise. The spec's "e_d = 0" is
// only approximate: lambda changes with d inside a step, and the u_x saturation at 0.5 s leaves
// an offset of about 0.08 cm, which the correction then removes at the pace set by tau_d.
TEST(CascadedController, NoiseFreeContactOffsetFollowsThePlan) {
  const PusherParams p;
  const PusherModel m(p);
  CascadedController c(kGood, p);
  PusherState s = nominal_start(p);
  c.reset(s);
  std::vector<double> e_d;
  for (int k = 0; k < 59; ++k) {
    s = m.step(s, c.command(s));
    e_d.push_back(s.d - c.d_bar());
  }
  for (double e : e_d) EXPECT_LT(std::abs(e), 0.15);
  for (std::size_t k = 11; k < e_d.size(); ++k) EXPECT_LT(std::abs(e_d[k]), std::abs(e_d[k - 1]));
  EXPECT_LT(std::abs(e_d.back()), 0.1 * std::abs(e_d[10]));
}

TEST(CascadedController, RefusesUnusableTau) {
  EXPECT_THROW(CascadedController(Tau{1, 1, 0, 1}, PusherParams{}), std::invalid_argument);
  EXPECT_THROW(
      CascadedController(Tau{1, std::numeric_limits<double>::quiet_NaN(), 1, 1}, PusherParams{}),
      std::invalid_argument);
}

}  // namespace
}  // namespace prefpush::hw
