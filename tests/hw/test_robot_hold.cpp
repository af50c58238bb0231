// Why a good tau takes about twice the simulator's steps through the fakes (issue 13's oddity):
// the loop of the fakes replayed without sockets, one factor at a time. The simulator holds the
// input u in the contact frame over each 0.1 s period (zero-order hold on u); the robot backend
// sends one velocity in the task frame per period, so while the block turns the pusher's
// direction stays fixed in the world. Each case runs the cascaded controller at 10 Hz on the
// exact state and integrates the block per RSI cycle (12 ms) as FakeRig does.
#include <gtest/gtest.h>

#include <cstdio>

#include "pusher/controller.hpp"
#include "pusher/model.hpp"
#include "pusher/simulate.hpp"
#include "robot/rig_geometry.hpp"
#include "robot_cell.hpp"

using namespace prefpush::hw;
using namespace prefpush::hw::robot;

namespace {

struct Replay {
  bool world_hold = true;   // velocity fixed in the task frame over the period (the robot)
  int delay_cycles = 0;     // RSI cycles between the command and the pusher moving
  int pose_age_cycles = 0;  // cycles of age of the state the controller reads
};

// Steps to the goal (the trajectory length, as Episode::steps), or max_samples on timeout.
int replay(const Tau& tau, const PusherParams& p, const Replay& r) {
  const PusherModel model(p);
  CascadedController ctl(tau, p);
  PusherState x{p.start_x_cm, p.start_y_cm, p.start_theta_rad, p.start_d_cm};
  ctl.reset(x);
  const double T = 0.012;
  std::vector<PusherState> history{x};  // state per cycle, for the pose age
  PusherInput u_now{0, 0}, u_prev{0, 0};
  Vec2 v_now, v_prev;
  int cycle = 0;
  const double r2 = p.success_radius_cm * p.success_radius_cm;
  for (int k = 1; k < p.max_samples; ++k) {
    const std::size_t seen =
        history.size() - 1 - std::min<std::size_t>(history.size() - 1, r.pose_age_cycles);
    u_prev = u_now, v_prev = v_now;
    u_now = ctl.command(history[seen]);
    v_now = input_to_task_velocity(u_now, history[seen].theta, p);
    const int end = static_cast<int>(std::lround(k * p.dt_s / T));
    int in_period = 0;
    for (; cycle < end; ++cycle, ++in_period) {
      const bool old = in_period < r.delay_cycles;
      PusherInput u = old ? u_prev : u_now;
      if (r.world_hold) u = task_velocity_to_input(old ? v_prev : v_now, x.theta, p);
      if (u.ux > 0) x = model.rk4_substep(x, u, T);
      history.push_back(x);
    }
    const double gx = x.x - p.goal_x_cm, gy = x.y - p.goal_y_cm;
    if (gx * gx + gy * gy <= r2) return k + 1;
    if (!(std::abs(x.d) <= p.side_cm / 2)) return -(k + 1);
  }
  return p.max_samples;
}

}  // namespace

TEST(RobotHold, TheWorldFrameHoldSlowsTheGoodTau) {
  const PusherParams p = test::cell_params();
  const Tau& tau = test::kGoodTau;
  const int sim = simulate_episode(tau, p, 0).steps;
  const int contact = replay(tau, p, {false, 0, 0});
  const int world = replay(tau, p, {true, 0, 0});
  const int contact_late = replay(tau, p, {false, 1, 1});
  const int world_late = replay(tau, p, {true, 1, 1});
  std::printf(
      "[hold] simulator %d; contact-frame hold %d (+1 cycle late %d); world-frame hold %d "
      "(+1 cycle late %d)\n",
      sim, contact, contact_late, world, world_late);
  // The replay with the simulator's hold and no latency is the simulator (12 ms sub-steps).
  EXPECT_NEAR(contact, sim, 2);
  // One cycle of latency alone changes little; the world-frame hold is what slows the push.
  EXPECT_LT(std::abs(contact_late - sim), std::abs(world - sim));
  EXPECT_GT(world, sim + 20);
}
