// PusherParams: the spec's defaults (pusher-slider.md §5) and check() naming the bad field.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "pusher/params.hpp"

namespace prefpush::hw {
namespace {

TEST(PusherParams, DefaultsAreTheSpecValues) {
  const PusherParams p;
  EXPECT_EQ(p.side_cm, 9.0);
  EXPECT_EQ(p.pusher_radius_cm, 1.0);
  EXPECT_EQ(p.mu_p, 0.0);
  EXPECT_DOUBLE_EQ(p.theta_off_rad, std::numbers::pi / 2);
  EXPECT_EQ(p.dt_s, 0.1);
  EXPECT_EQ(p.substeps, 10);
  EXPECT_EQ(p.max_samples, 200);
  EXPECT_EQ(p.goal_x_cm, 0.0);
  EXPECT_EQ(p.goal_y_cm, 30.0);
  EXPECT_EQ(p.success_radius_cm, 2.0);
  EXPECT_NEAR(p.start_theta_rad, -50.19 * std::numbers::pi / 180, 1e-15);
  EXPECT_NEAR(p.c_cm(), 3.4434, 1e-4);
  EXPECT_NEAR(p.c_cm() * p.c_cm(), 11.857, 1e-3);
  EXPECT_DOUBLE_EQ(p.lever_cm(), 5.5);
  EXPECT_DOUBLE_EQ(p.d_max_cm(), 3.6);
  EXPECT_TRUE(p.noise_enabled);
  EXPECT_FALSE(p.exact_pd);
}

TEST(PusherParams, DefaultsPassCheck) {
  EXPECT_NO_THROW(PusherParams{}.check());
}

// Each mutation must be refused with a message that names the field.
TEST(PusherParams, CheckThrowsNamingTheOffendingField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string field;
    std::function<void(PusherParams&)> spoil;
  };
  const std::vector<Case> cases = {
      {"side_cm", [](PusherParams& p) { p.side_cm = 0; }},
      {"pusher_radius_cm", [](PusherParams& p) { p.pusher_radius_cm = -1; }},
      {"mu_p", [nan](PusherParams& p) { p.mu_p = nan; }},
      {"mu_p", [](PusherParams& p) { p.mu_p = 1.5; }},
      {"theta_off_rad",
       [](PusherParams& p) { p.theta_off_rad = std::numeric_limits<double>::infinity(); }},
      {"dt_s", [](PusherParams& p) { p.dt_s = -0.1; }},
      {"substeps", [](PusherParams& p) { p.substeps = 0; }},
      {"max_samples", [](PusherParams& p) { p.max_samples = 1; }},
      {"success_radius_cm", [](PusherParams& p) { p.success_radius_cm = 0; }},
      {"x_max_cm", [](PusherParams& p) { p.x_max_cm = p.x_min_cm; }},
      {"y_max_cm", [](PusherParams& p) { p.y_max_cm = -30; }},
      {"start_d_cm", [](PusherParams& p) { p.start_d_cm = 5; }},
      {"start_theta_std_rad", [](PusherParams& p) { p.start_theta_std_rad = -1; }},
      {"start_x_cm",
       [](PusherParams& p) { p.start_x_cm = p.goal_x_cm, p.start_y_cm = p.goal_y_cm; }},
      {"d_max_fraction", [](PusherParams& p) { p.d_max_fraction = 1.2; }},
      {"v_max_cm_s", [](PusherParams& p) { p.v_max_cm_s = 0.1; }},
      {"d_rate_max_cm_s", [](PusherParams& p) { p.d_rate_max_cm_s = 0; }},
      {"ux_max_cm_s", [nan](PusherParams& p) { p.ux_max_cm_s = nan; }},
      {"uy_max_cm_s", [](PusherParams& p) { p.uy_max_cm_s = -20; }},
      {"input_noise_std_cm_s", [](PusherParams& p) { p.input_noise_std_cm_s = -0.25; }},
      {"pose_noise_std_rad", [nan](PusherParams& p) { p.pose_noise_std_rad = nan; }},
      {"tau_min[2]", [](PusherParams& p) { p.tau_min[2] = 0; }},
      {"tau_max[0]", [](PusherParams& p) { p.tau_max[0] = 0.5; }},
  };
  for (const auto& c : cases) {
    PusherParams p;
    c.spoil(p);
    try {
      p.check();
      ADD_FAILURE() << "check() accepted a bad " << c.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos)
          << "message '" << e.what() << "' does not name " << c.field;
    }
  }
}

TEST(PusherParams, TauBoxIsTheSeedsRanges) {
  const PusherParams p;
  EXPECT_TRUE(p.tau_in_box({1, 1, 0.1, 0.1}));
  EXPECT_TRUE(p.tau_in_box({4, 4, 2, 2}));
  EXPECT_TRUE(p.tau_in_box({1.0, 3.45, 0.14, 2.0}));
  EXPECT_FALSE(p.tau_in_box({0.99, 2, 1, 1}));
  EXPECT_FALSE(p.tau_in_box({2, 4.01, 1, 1}));
  EXPECT_FALSE(p.tau_in_box({2, 2, 0.09, 1}));
  EXPECT_FALSE(p.tau_in_box({2, 2, 1, 2.5}));
  EXPECT_FALSE(p.tau_in_box({2, 2, 1, std::numeric_limits<double>::quiet_NaN()}));
  EXPECT_NO_THROW(p.check_tau_in_box({4, 4, 2, 2}));
  try {
    p.check_tau_in_box({2, 2, 0.05, 1});
    ADD_FAILURE() << "tau_theta = 0.05 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau_theta"), std::string::npos) << e.what();
  }
}

TEST(PusherParams, TauUsableNeedsFinitePositiveComponents) {
  EXPECT_NO_THROW(PusherParams::check_tau_usable({10, 0.01, 5, 7}));
  EXPECT_THROW(PusherParams::check_tau_usable({0, 1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(PusherParams::check_tau_usable({1, -1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(PusherParams::check_tau_usable({1, 1, std::numeric_limits<double>::infinity(), 1}),
               std::invalid_argument);
  EXPECT_THROW(PusherParams::check_tau_usable({1, 1, 1, std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace prefpush::hw
