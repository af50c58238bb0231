// Whole pushes over loopback (item 5): the good tau of pusher-slider.md succeeds through real
// sockets, and each injected fault stops the robot within a bound measured in control periods,
// with the episode recorded as safety_stop and its reason. Each test prints its stop times.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "pusher/simulate.hpp"
#include "robot/rig_geometry.hpp"
#include "robot_cell.hpp"

using namespace prefpush::hw;
using namespace prefpush::hw::robot;
using namespace prefpush::hw::robot::test;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(RobotLoopback, GoodTauPushSucceeds) {
  Cell cell;
  cell.reset_and_confirm();
  const RobotRun run = cell.backend->run_detailed(kGoodTau);
  const Episode& ep = run.episode;
  EXPECT_EQ(ep.status, EpisodeStatus::success) << ep.stop_reason;
  EXPECT_TRUE(ep.stop_reason.empty());
  // The simulator's noise-free good run takes N = 60 samples (pusher-slider.md §7.8). Through
  // real sockets the command reaches the pusher one RSI cycle late and the pose is up to one
  // mocap frame old; tau_theta = 0.14 s sits just above the loop's stability bound, so the turn
  // overshoots and the push is slower, but it reaches the goal.
  const Episode sim = simulate_episode(kGoodTau, cell.params, 0);
  EXPECT_EQ(sim.status, EpisodeStatus::success);
  EXPECT_GE(ep.steps, sim.steps - 10);
  EXPECT_EQ(static_cast<int>(ep.trajectory.size()), ep.steps);
  const double duration = ep.trajectory.back().t;
  const double rate = static_cast<double>(run.mocap_trajectory.size()) / duration;
  EXPECT_GT(rate, 100);  // recorded at mocap rate (120 Hz)
  EXPECT_LT(rate, 140);
  const auto& last = ep.trajectory.back();
  EXPECT_LE(std::hypot(last.x - cell.params.goal_x_cm, last.y - cell.params.goal_y_cm), 2.0);
  EXPECT_EQ(cell.fake.robot().state().stop_reason, "Stop");  // RSI ended by the PC at rest
  std::printf("[push] simulator (noise-free): N = %d, J1 %.2f J2 %.3f J3 %.2f\n", sim.steps,
              sim.cost.j1, sim.cost.j2, sim.cost.j3);
  std::printf(
      "[push] good tau: %s, N = %d, %.2f s, J1 %.2f J2 %.3f J3 %.2f, mocap %.1f Hz, "
      "max RSI reply %.0f us %s\n",
      to_string(ep.status), ep.steps, duration, ep.cost.j1, ep.cost.j2, ep.cost.j3, rate,
      run.rsi_max_reply_us, ep.stop_reason.c_str());
  // A second push after a reset works on the same backend (RSI re-armed).
  cell.reset_and_confirm();
  try {
    const Episode again = cell.backend->run(kGoodTau, 1);
    EXPECT_EQ(again.status, EpisodeStatus::success) << again.stop_reason;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "second push: " << e.what();
  }
}

namespace {

struct FaultResult {
  Episode episode;
  double hold_periods = 0, stop_periods = 0;
};

// Runs a push, injects the fault once the controller is at step 5 (0.5 s in), and measures from
// the injection to the hold (detection) and to RSI Stop, in control periods (0.1 s).
FaultResult push_with_fault(Cell& cell, const std::function<void()>& inject, const char* name) {
  cell.reset_and_confirm();
  std::atomic<bool> done{false};
  Clock::time_point injected{};
  std::thread injector([&] {
    const auto deadline = Clock::now() + 10s;
    while (!done && cell.backend->live_state().control_step < 5 && Clock::now() < deadline)
      std::this_thread::sleep_for(1ms);
    if (done) return;
    injected = Clock::now();
    inject();
  });
  FaultResult r;
  r.episode = cell.backend->run(kGoodTau, 0);
  done = true;
  injector.join();
  const auto s = cell.backend->live_state();
  const double dt = cell.params.dt_s;
  if (s.hold_time && injected != Clock::time_point{})
    r.hold_periods = std::chrono::duration<double>(*s.hold_time - injected).count() / dt;
  if (s.stop_time && injected != Clock::time_point{})
    r.stop_periods = std::chrono::duration<double>(*s.stop_time - injected).count() / dt;
  std::printf(
      "[fault] %-22s -> %s after step %d: hold after %.2f control periods, RSI Stop after "
      "%.2f; reason: %s\n",
      name, to_string(r.episode.status), r.episode.steps - 1, r.hold_periods, r.stop_periods,
      r.episode.stop_reason.c_str());
  return r;
}

void expect_stopped(const FaultResult& r, const std::string& reason, double hold_bound,
                    double stop_bound) {
  EXPECT_EQ(r.episode.status, EpisodeStatus::safety_stop);
  EXPECT_NE(r.episode.stop_reason.find(reason), std::string::npos) << r.episode.stop_reason;
  EXPECT_GT(r.hold_periods, 0);
  EXPECT_LE(r.hold_periods, hold_bound);
  EXPECT_LE(r.stop_periods, stop_bound);
  // A failed push costs the full horizon, like a crash in the simulator.
  EXPECT_DOUBLE_EQ(r.episode.cost.j1, (cell_params().max_samples - 1) * cell_params().dt_s);
}

}  // namespace

// Motive restarted between two pushes: it counts its frames from 0 again and streams to no one
// until a client connects again. The next push does the NatNet handshake again and runs.
// Before, the old client waited for frames for good (and refused them by number when they came,
// as multicast sends them), so every push stopped until prefpush restarted.
TEST(RobotLoopback, AfterAMotiveRestartTheNextPushRunsOnANewHandshake) {
  Cell cell;
  cell.fake.natnet().set_next_frame_number(2'000'000);  // Motive has run for hours
  cell.reset_and_confirm();
  const Episode first = cell.backend->run(kGoodTau, 0);
  ASSERT_EQ(first.status, EpisodeStatus::success) << first.stop_reason;
  cell.fake.natnet().restart();
  // The old client hears nothing now; after 2 s (silence_for_handshake) the next push connects
  // again. A longer wait only makes the silence longer.
  std::this_thread::sleep_for(2500ms);
  cell.reset_and_confirm();
  const Episode second = cell.backend->run(kGoodTau, 0);
  EXPECT_EQ(second.status, EpisodeStatus::success) << second.stop_reason;
  ASSERT_TRUE(cell.backend->live_state().pose);
  EXPECT_LT(cell.backend->live_state().pose->frame, 2'000'000);  // the restarted count
}

TEST(RobotLoopback, StalePoseStops) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.fake.natnet().set_faults({.silent = true}); }, "stale pose");
  expect_stopped(r, "stale pose", 3, 4);
  EXPECT_EQ(cell.fake.robot().state().stop_reason, "Stop");
}

TEST(RobotLoopback, LostTrackingStops) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.fake.natnet().set_faults({.untracked = true}); }, "lost tracking");
  expect_stopped(r, "lost tracking", 1, 3);
}

TEST(RobotLoopback, LateRsiAnswersStop) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.fake.robot().set_faults({.late_replies = true}); }, "late RSI answers");
  // The robot holds its last correction while the PC's offset moves on, so the divergence check
  // may fire before the robot's Delay count passes its limit; either is this fault.
  const bool late = r.episode.stop_reason.find("late RSI answers") != std::string::npos;
  expect_stopped(r, late ? "late RSI answers" : "diverges", 2, 3);
}

TEST(RobotLoopback, DroppedRsiPacketsStop) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.fake.robot().set_faults({.drop_probability = 0.5}); },
      "dropped RSI packets");
  expect_stopped(r, "late RSI answers", 6, 7);
}

TEST(RobotLoopback, RobotDisappearsStops) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.fake.robot().set_faults({.silent = true}); }, "robot disappears");
  // Stop=1 cannot reach a robot that is gone: the stop is recorded once the hold gave up
  // (2 x hold_settle_s); the controller's own RSI Timeout ends the motion meanwhile.
  expect_stopped(r, "RSI link lost", 3, 13);
}

TEST(RobotLoopback, OutOfBoundsCommandStops) {
  Cell cell;
  std::atomic<bool> bad{false};
  cell.backend->set_command_hook([&](int, Vec2& cmd) {
    if (bad) cmd = {1000, 0};
  });
  const auto r = push_with_fault(
      cell, [&] { bad = true; }, "out-of-bounds command");
  expect_stopped(r, "commanded speed", 2, 3);
}

TEST(RobotLoopback, BlockLeavingTheWorkspaceStops) {
  RigConfig rig = cell_rig();
  rig.block_box_cm.y_max = -9.0;  // the block starts at y = -11.43 and heads for +30
  Cell cell(rig);
  const auto r = push_with_fault(
      cell, [] {}, "block leaves workspace");
  EXPECT_EQ(r.episode.status, EpisodeStatus::safety_stop);
  EXPECT_NE(r.episode.stop_reason.find("block outside the workspace box"), std::string::npos)
      << r.episode.stop_reason;
}

TEST(RobotLoopback, OperatorAbortStops) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.backend->abort("UI button"); }, "operator abort");
  expect_stopped(r, "operator abort: UI button", 1, 3);
}

TEST(RobotLoopback, RistDivergenceStops) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.fake.robot().set_faults({.rist_error_mm = 20}); }, "RIst divergence");
  expect_stopped(r, "diverges", 1, 3);
}

TEST(RobotLoopback, FrozenMocapFrameNumberStops) {
  Cell cell;
  const auto r = push_with_fault(
      cell, [&] { cell.fake.natnet().set_faults({.frozen_frame_number = true}); }, "frozen mocap");
  expect_stopped(r, "stale pose", 3, 4);
}

namespace {

// The block as the mocap will report it after jumping sideways by 0.8 of its side: the pusher's
// offset d then exceeds half the side, so the push ends as contact lost on that frame.
BodyPose block_jumped_sideways(const Cell& cell, const PusherState& x) {
  const double psi = x.theta + cell.params.theta_off_rad;
  const double s = 0.8 * cell.params.side_cm;
  const PlanarPose moved{{x.x - s * std::sin(psi), x.y + s * std::cos(psi)}, x.theta};
  return body_pose_of(moved, cell.fake.client_config());
}

// Runs a push in which the block jumps sideways at the start of control period 5; with
// `then_freeze`, the mocap's frame number freezes 50 ms later, after a few frames (120 Hz) have
// carried the jump to the client.
Episode push_with_jump(Cell& cell, bool then_freeze) {
  cell.reset_and_confirm();
  cell.backend->set_command_hook([&](int k, Vec2&) {
    if (k != 5) return;
    NatNetFaults f{.pose_override =
                       block_jumped_sideways(cell, cell.backend->live_state().state.value())};
    cell.fake.natnet().set_faults(f);
    if (!then_freeze) return;
    std::this_thread::sleep_for(50ms);
    f.frozen_frame_number = true;
    cell.fake.natnet().set_faults(f);
  });
  return cell.backend->run(kGoodTau, 0);
}

}  // namespace

// The block teleported off the pusher: the pose-jump check must stop the push before the
// controller sees the pose; before that check existed this push ended as contact_lost, an
// outcome the expert would have voted on.
TEST(RobotLoopback, ABlockThatJumpsBetweenTwoFramesIsASafetyStopNotAnOutcome) {
  Cell cell;
  const Episode ep = push_with_jump(cell, false);
  EXPECT_EQ(ep.status, EpisodeStatus::safety_stop);
  EXPECT_NE(ep.stop_reason.find("implausible pose jump: the block moved 72.0 mm"),
            std::string::npos)
      << ep.stop_reason;
  // Samples 0-4 (stopped in the period of the jump), or one period later on a loaded machine.
  EXPECT_LE(ep.steps, 6);
}

// The jump's tracker kept the last push's move, and the start check reads it: every start after
// one jump was refused ("push not started: implausible pose jump") until the server restarted.
TEST(RobotLoopback, APushAfterAPoseJumpStarts) {
  Cell cell;
  ASSERT_EQ(push_with_jump(cell, false).status, EpisodeStatus::safety_stop);
  cell.backend->set_command_hook({});
  cell.fake.natnet().set_faults({});
  cell.reset_and_confirm();
  const Episode ep = cell.backend->run(kGoodTau, 1);
  EXPECT_EQ(ep.status, EpisodeStatus::success) << ep.stop_reason;
}

TEST(RobotLoopback, ABlockThatFlipsBetweenTwoFramesIsASafetyStop) {
  Cell cell;
  cell.reset_and_confirm();
  cell.backend->set_command_hook([&](int k, Vec2&) {
    if (k != 5) return;
    const PusherState x = cell.backend->live_state().state.value();
    const PlanarPose turned{{x.x, x.y}, x.theta + 0.5};  // a marker swap turns the fitted body
    cell.fake.natnet().set_faults(
        {.pose_override = body_pose_of(turned, cell.fake.client_config())});
  });
  const Episode ep = cell.backend->run(kGoodTau, 0);
  EXPECT_EQ(ep.status, EpisodeStatus::safety_stop);
  EXPECT_NE(ep.stop_reason.find("implausible pose jump: the block turned"), std::string::npos)
      << ep.stop_reason;
  EXPECT_LE(ep.steps, 6);
}

// The two tests below are about how an end is confirmed, and use the teleport to make one; the
// pose-jump limit is raised to its maximum (100 mm) so that it lets the 72 mm teleport through.
namespace {
RigConfig rig_letting_the_teleport_through() {
  RigConfig r = cell_rig();
  r.max_pose_jump_mm = 100;
  return r;
}
}  // namespace

TEST(RobotLoopback, AnEndConfirmedByAFreshFrameIsTheOutcome) {
  Cell cell(rig_letting_the_teleport_through());
  const Episode ep = push_with_jump(cell, false);
  EXPECT_EQ(ep.status, EpisodeStatus::contact_lost) << ep.stop_reason;
  EXPECT_EQ(ep.steps - 1, 5);
}

// Found in CI: the frame number froze, and at the next control tick the pose, not yet older than
// stale_pose_s, showed the pusher off the block; the push was recorded as contact lost (an
// outcome to vote on) instead of a stale-pose safety stop.
TEST(RobotLoopback, AnEndSeenOnlyOnTheLastFrameBeforeTheMocapFreezesIsAStalePose) {
  Cell cell(rig_letting_the_teleport_through());
  const Episode ep = push_with_jump(cell, true);
  EXPECT_EQ(ep.status, EpisodeStatus::safety_stop);
  EXPECT_NE(ep.stop_reason.find("stale pose"), std::string::npos) << ep.stop_reason;
}

// A robot that stays in its RSI session after Stop=1 (a program that never exits) used to be
// re-armed anyway: its next <Rob> became the new start with offset 0, which under #ABSOLUTE is the
// RSI_ON pose, and the pusher jumped back 10 cm in one cycle. Now it is held where it stopped and
// the next push is refused until the robot has left the session.
TEST(RobotLoopback, ARobotThatStaysInRsiAfterStopIsHeldNotRearmed) {
  Cell cell;
  cell.reset_and_confirm();
  cell.fake.robot().set_faults({.ignore_stop = true});
  std::atomic<bool> polling{true};
  double largest_step = 0;
  std::thread poll([&] {
    rsi::Frame6 last = cell.fake.robot().state().tcp;
    while (polling) {
      const rsi::Frame6 now = cell.fake.robot().state().tcp;
      largest_step = std::max(largest_step, std::hypot(now.x - last.x, now.y - last.y));
      last = now;
      std::this_thread::sleep_for(1ms);
    }
  });
  const Episode ep = cell.backend->run(kGoodTau, 0);
  std::this_thread::sleep_for(300ms);  // the robot streams on
  polling = false;
  poll.join();
  EXPECT_EQ(ep.status, EpisodeStatus::success) << ep.stop_reason;
  EXPECT_TRUE(cell.fake.robot().state().running);
  // At most one cycle at the shaper's speed limit between two polls (a few cycles if a poll was
  // late): never the jump back to the session's start.
  const RigConfig rig = cell.fake.client_config();
  EXPECT_LE(largest_step, 3 * rig.v_max_mm_s * rig.rsi_period_s) << largest_step << " mm";
  EXPECT_NE(cell.backend->live_state().stop_reason.find("still in its last RSI session"),
            std::string::npos)
      << cell.backend->live_state().stop_reason;
  cell.backend->confirm_reset();
  try {
    cell.backend->run(kGoodTau, 1);
    ADD_FAILURE() << "a push started while the robot was still in its last session";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("still in its last RSI session"), std::string::npos)
        << e.what();
  }
  // Once the robot has left (the reset ends its session and starts a new one), a push starts
  // again (cut short here by an abort at its first step).
  cell.fake.robot().set_faults({});
  cell.reset_and_confirm();
  cell.backend->set_command_hook([&](int k, Vec2&) {
    if (k == 1) cell.backend->abort("started");
  });
  EXPECT_NE(cell.backend->run(kGoodTau, 2).stop_reason.find("operator abort: started"),
            std::string::npos);
}

// A NaN in the quaternion (a corrupt or forged frame) left the position finite: mid-push the
// episode ended as contact lost, an outcome the expert would vote on, and at the start the
// orientation check (dth > tol) let it through.
TEST(RobotLoopback, ANonFiniteOrientationIsLostTrackingNotAnOutcome) {
  Cell cell;
  cell.reset_and_confirm();
  cell.backend->set_command_hook([&](int k, Vec2&) {
    if (k != 5) return;
    const auto x = cell.backend->live_state().state.value();
    BodyPose b = body_pose_of(PlanarPose{{x.x, x.y}, x.theta}, cell.fake.client_config());
    b.qw = std::numeric_limits<double>::quiet_NaN();
    cell.fake.natnet().set_faults({.pose_override = b});
  });
  const Episode ep = cell.backend->run(kGoodTau, 0);
  EXPECT_EQ(ep.status, EpisodeStatus::safety_stop);
  EXPECT_NE(ep.stop_reason.find("orientation is not a number"), std::string::npos)
      << ep.stop_reason;

  Cell start;
  start.fake.reset(cell_start(start.params));
  const PusherState x = cell_start(start.params);
  BodyPose b = body_pose_of(PlanarPose{{x.x, x.y}, x.theta}, start.fake.client_config());
  b.qw = std::numeric_limits<double>::quiet_NaN();
  start.fake.natnet().set_faults({.pose_override = b});
  start.backend->confirm_reset();
  try {
    start.backend->run(kGoodTau, 0);
    ADD_FAILURE() << "a push started on a non-finite block orientation";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("push not started"), std::string::npos) << e.what();
  }
}

// A second tap on "reset confirmed" while the push starts (or runs) must not confirm the reset
// of the next push: that one needs its own.
TEST(RobotLoopback, AConfirmationDuringAPushIsNotKeptForTheNext) {
  Cell cell;
  cell.reset_and_confirm();
  cell.backend->set_command_hook([&](int k, Vec2&) {
    if (k == 2) cell.backend->confirm_reset();  // the double tap, mid-push
    if (k == 3) cell.backend->abort("end");
  });
  const Episode ep = cell.backend->run(kGoodTau, 0);
  EXPECT_EQ(ep.status, EpisodeStatus::safety_stop);
  EXPECT_FALSE(cell.backend->live_state().reset_confirmed);
}
