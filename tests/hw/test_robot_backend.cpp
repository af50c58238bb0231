// Robot backend before the push (item 7): reset confirmation, start-pose check, tau box, abort
// while waiting; plus the rig config checks, geometry round trips and the safety monitor as pure
// functions.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "robot/pose_jump.hpp"
#include "robot/rig_config_json.hpp"
#include "robot/rig_geometry.hpp"
#include "robot/safety_monitor.hpp"
#include "robot_cell.hpp"

using namespace prefpush::hw;
using namespace prefpush::hw::robot;
using namespace prefpush::hw::robot::test;
using namespace std::chrono_literals;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RigConfig, DefaultsPassAndEachBadFieldIsNamed) {
  EXPECT_NO_THROW(RigConfig{}.check());
  const std::vector<std::pair<std::function<void(RigConfig&)>, std::string>> cases = {
      {[](RigConfig& r) { r.natnet_server = "motive.local"; }, "natnet_server"},
      {[](RigConfig& r) { r.natnet_command_port = 0; }, "natnet_command_port"},
      {[](RigConfig& r) {
         r.natnet_multicast = true;
         r.natnet_multicast_group = "10.0.0.1";
       },
       "natnet_multicast_group"},
      {[](RigConfig& r) {
         r.natnet_version = {2, 9, 0, 0};
       },
       "natnet_version"},
      {[](RigConfig& r) { r.rigid_body = ""; }, "rigid_body"},
      {[](RigConfig& r) { r.up_axis = 'x'; }, "up_axis"},
      {[](RigConfig& r) { r.sen_type = "Im Free"; }, "sen_type"},
      {[](RigConfig& r) { r.rsi_period_s = 0.01; }, "rsi_period_s"},
      {[](RigConfig& r) { r.task_to_base.tx = NAN; }, "task_to_base"},
      {[](RigConfig& r) { r.block_box_cm.x_max = -30; }, "block_box_cm"},
      {[](RigConfig& r) { r.v_max_mm_s = 0; }, "v_max_mm_s"},
      {[](RigConfig& r) { r.stale_pose_s = -1; }, "stale_pose_s"},
      {[](RigConfig& r) { r.rsi_silence_s = 0.012; }, "rsi_silence_s"},
      {[](RigConfig& r) { r.max_robot_delay = -1; }, "max_robot_delay"},
      {[](RigConfig& r) { r.rsi_timeout_cycles = 0; }, "rsi_timeout_cycles"},
      {[](RigConfig& r) { r.rsi_timeout_cycles = 5000; }, "rsi_timeout_cycles"},
      // 1.5 x 5 x 12 ms is under twice rsi_silence_s (60 ms): a gap would begin a new session.
      {[](RigConfig& r) { r.rsi_timeout_cycles = 5; }, "rsi_timeout_cycles"},
      // A push could never wait out the last session: 1.5 x 100 x 12 ms is 1.8 s.
      {[](RigConfig& r) { r.connect_timeout_s = 1.5; }, "connect_timeout_s"},
      {[](RigConfig& r) { r.start_tolerance_cm = 0; }, "start_tolerance_cm"},
      {[](RigConfig& r) { r.rsi_robot_address = "robot"; }, "rsi_robot_address"},
      // Limits so large they disable their check (the watchdog on a stalled controller, a frozen
      // tracker), and a hold the shaper cannot come to rest in: each passed before.
      {[](RigConfig& r) { r.target_valid_s = 1e6; }, "target_valid_s"},
      {[](RigConfig& r) { r.stale_pose_s = 1e6; }, "stale_pose_s"},
      {[](RigConfig& r) { r.rsi_silence_s = 1e6; }, "rsi_silence_s"},
      {[](RigConfig& r) { r.rist_tolerance_mm = 1e6; }, "rist_tolerance_mm"},
      {[](RigConfig& r) { r.max_marker_error_m = 1; }, "max_marker_error_m"},
      {[](RigConfig& r) { r.max_pose_jump_mm = 1e9; }, "max_pose_jump_mm"},
      {[](RigConfig& r) { r.max_pose_jump_mm = NAN; }, "max_pose_jump_mm"},
      {[](RigConfig& r) { r.max_pose_turn_rad = 0; }, "max_pose_turn_rad"},
      {[](RigConfig& r) { r.max_pose_turn_rad = 7; }, "max_pose_turn_rad"},
      {[](RigConfig& r) { r.max_robot_delay = 1000000; }, "max_robot_delay"},
      {[](RigConfig& r) { r.v_max_mm_s = 1e5; }, "v_max_mm_s"},
      {[](RigConfig& r) { r.hold_settle_s = 1e10; }, "hold_settle_s"},
      {[](RigConfig& r) { r.connect_timeout_s = 1e300; }, "connect_timeout_s"},
      {[](RigConfig& r) {
         r.a_max_mm_s2 = 100;  // 2.5 s from 250 mm/s to rest
         r.hold_settle_s = 0.1;
       },
       "hold_settle_s"},
  };
  for (const auto& [mutate, field] : cases) {
    RigConfig r;
    mutate(r);
    const std::string msg = error_of([&] { r.check(); });
    EXPECT_NE(msg.find("rig config: " + field), std::string::npos) << field << ": " << msg;
  }
}

TEST(RigGeometry, MocapRoundTripBothUpAxes) {
  for (char up : {'y', 'z'}) {
    RigConfig rig = cell_rig();
    rig.up_axis = up;
    const PlanarPose block{{4.74, -11.43}, -0.876};
    const BodyPose b = body_pose_of(block, rig);
    PoseSample s;
    s.x = b.x, s.y = b.y, s.z = b.z, s.qx = b.qx, s.qy = b.qy, s.qz = b.qz, s.qw = b.qw;
    const PlanarPose back = block_in_task(s, rig);
    EXPECT_NEAR(back.p.x, block.p.x, 1e-12) << up;
    EXPECT_NEAR(back.p.y, block.p.y, 1e-12) << up;
    EXPECT_NEAR(std::remainder(back.theta - block.theta, 2 * M_PI), 0, 1e-12) << up;
  }
}

TEST(RigGeometry, ContactPointAndVelocityMaps) {
  const PusherParams p = cell_params();
  const PusherState x{1.0, 2.0, 0.4, -1.5};
  const Vec2 pusher = pusher_at_contact(x, p);
  const SliderMeasurement m = slider_state({{x.x, x.y}, x.theta}, pusher, p);
  EXPECT_NEAR(m.x.d, x.d, 1e-12);
  EXPECT_NEAR(m.gap_cm, 0, 1e-12);
  const PusherInput u{3.0, -2.0};
  const PusherInput back =
      task_velocity_to_input(input_to_task_velocity(u, x.theta, p), x.theta, p);
  EXPECT_NEAR(back.ux, u.ux, 1e-12);
  EXPECT_NEAR(back.uy, u.uy, 1e-12);
  // At theta = 0 with theta_off = pi/2 the push direction is world +y (pusher-slider.md §7.1).
  const Vec2 v = input_to_task_velocity({1, 0}, 0, p);
  EXPECT_NEAR(v.x, 0, 1e-12);
  EXPECT_NEAR(v.y, 1, 1e-12);
  const RigConfig rig = cell_rig();
  const Vec2 tcp = task_to_tcp({3, -4}, rig);
  EXPECT_NEAR(tcp_to_task(tcp, rig).x, 3, 1e-12);
  EXPECT_NEAR(tcp_to_task(tcp, rig).y, -4, 1e-12);
}

namespace {
Measurements healthy() {
  Measurements m;
  m.pose_received = m.body_present = m.tracked = m.rsi_streaming = true;
  m.pose_age_s = 0.01;
  m.rsi_age_s = 0.012;
  m.marker_error_m = 0.0002;
  m.block_cm = {4, -10};
  m.pusher_cm = {0, -15};
  return m;
}
}  // namespace

TEST(SafetyMonitor, EachFaultStopsWithItsReason) {
  const RigConfig rig;
  EXPECT_FALSE(check_measurements(healthy(), rig).stop);
  const std::vector<std::pair<std::function<void(Measurements&)>, std::string>> cases = {
      {[](Measurements& m) { m.operator_abort = "button"; }, "operator abort: button"},
      {[](Measurements& m) { m.rsi_streaming = false; }, "RSI link lost"},
      {[](Measurements& m) { m.rsi_age_s = 0.2; }, "RSI link lost"},
      {[](Measurements& m) { m.pose_received = false; }, "stale pose"},
      {[](Measurements& m) { m.pose_age_s = 0.051; }, "stale pose: 0.051 s old"},
      {[](Measurements& m) { m.pose_age_s = NAN; }, "stale pose"},
      {[](Measurements& m) { m.body_present = false; }, "lost tracking"},
      {[](Measurements& m) { m.tracked = false; }, "lost tracking"},
      {[](Measurements& m) { m.marker_error_m = 0.003; }, "marker error"},
      {[](Measurements& m) { m.pose_jump_mm = 20.5; }, "block moved 20.5 mm between two mocap"},
      {[](Measurements& m) { m.pose_jump_mm = NAN; }, "implausible pose jump"},
      {[](Measurements& m) { m.pose_turn_rad = 0.25; }, "block turned 0.250 rad"},
      {[](Measurements& m) {
         m.block_cm = {25, 0};
       },
       "block outside the workspace box"},
      {[](Measurements& m) {
         m.block_cm = {0, NAN};
       },
       "block outside"},
      {[](Measurements& m) {
         m.pusher_cm = {0, 60};
       },
       "pusher outside the workspace box"},
      {[](Measurements& m) { m.workspace_clamped = true; }, "clamped"},
      {[](Measurements& m) { m.robot_delay_rise = 6; }, "late RSI answers"},
      {[](Measurements& m) { m.rist_error_mm = 11; }, "diverges"},
  };
  for (const auto& [mutate, needle] : cases) {
    Measurements m = healthy();
    mutate(m);
    const SafetyVerdict v = check_measurements(m, rig);
    EXPECT_TRUE(v.stop) << needle;
    EXPECT_NE(v.reason.find(needle), std::string::npos) << needle << " vs " << v.reason;
  }
  // At the limits exactly: still ok.
  Measurements edge = healthy();
  edge.pose_age_s = rig.stale_pose_s;
  edge.robot_delay_rise = rig.max_robot_delay;
  edge.pose_jump_mm = rig.max_pose_jump_mm;
  edge.pose_turn_rad = rig.max_pose_turn_rad;
  EXPECT_FALSE(check_measurements(edge, rig).stop);
}

// Checked by hand: moves of 3-4-5 triangles, a turn across +-pi, and frame gaps.
TEST(PoseJumpTracker, KeepsTheLargestMovePerFramePeriod) {
  PoseJumpTracker t;
  t.add(10, {{0, 0}, 0});
  EXPECT_EQ(t.max_move_mm(), 0);  // one frame: no move yet
  t.add(11, {{0.3, 0.4}, 0.01});  // 0.5 cm = 5 mm in one frame
  EXPECT_DOUBLE_EQ(t.max_move_mm(), 5);
  EXPECT_DOUBLE_EQ(t.max_turn_rad(), 0.01);
  t.add(15, {{1.5, 2.0}, 0.01});  // 20 mm over 4 frame periods: 5 mm per frame, not 20
  EXPECT_DOUBLE_EQ(t.max_move_mm(), 5);
  t.add(14, {{9, 9}, 3});        // an older frame is not a move
  t.add(16, {{1.5, 2.0}, NAN});  // nor a corrupt one
  EXPECT_DOUBLE_EQ(t.max_move_mm(), 5);
  t.add(17, {{1.5, 2.0}, 3.1});  // 3.09 rad over 2 periods since frame 15
  EXPECT_NEAR(t.max_turn_rad(), 3.09 / 2, 1e-12);
  t.add(18, {{1.5, 2.0}, -3.1});  // across +-pi: 2 pi - 6.2, not 6.2
  EXPECT_NEAR(t.max_turn_rad(), 3.09 / 2, 1e-12);
  t.add(19, {{4.5, 6.0}, -3.1});  // 50 mm in one frame
  EXPECT_DOUBLE_EQ(t.max_move_mm(), 50);
  t.reset();
  EXPECT_EQ(t.max_move_mm(), 0);
  t.add(1, {{100, 100}, 1});  // after a reset the first frame is a new start
  EXPECT_EQ(t.max_move_mm(), 0);
  EXPECT_EQ(t.max_turn_rad(), 0);
}

TEST(SafetyMonitor, CommandSpeedAndAcceleration) {
  const RigConfig rig;  // 300 mm/s, 4000 mm/s^2
  EXPECT_FALSE(check_command({200, 0}, {150, 0}, 0.1, rig).stop);
  const auto fast = check_command({0, 301}, {0, 300}, 0.1, rig);
  EXPECT_TRUE(fast.stop);
  EXPECT_NE(fast.reason.find("commanded speed"), std::string::npos);
  const auto jerk = check_command({250, 0}, {-200, 0}, 0.1, rig);  // 4500 mm/s^2
  EXPECT_TRUE(jerk.stop);
  EXPECT_NE(jerk.reason.find("acceleration"), std::string::npos);
  EXPECT_TRUE(check_command({NAN, 0}, {0, 0}, 0.1, rig).stop);
}

TEST(RobotBackend, RefusesBadConfigAndTauOutsideBox) {
  RigConfig bad = cell_rig();
  bad.sen_type = "";
  EXPECT_THROW(RobotBackend(cell_params(), bad), std::invalid_argument);
  Cell cell;
  EXPECT_THROW(cell.backend->run({9, 9, 9, 9}, 0), std::invalid_argument);
}

TEST(RobotBackend, WaitsForResetConfirmation) {
  RigConfig rig = cell_rig();
  rig.reset_timeout_s = 0.2;
  Cell cell(rig);
  cell.fake.reset(cell_start(cell.params));
  const std::string msg = error_of([&] { cell.backend->run(kGoodTau, 0); });
  EXPECT_NE(msg.find("reset not confirmed"), std::string::npos) << msg;
  EXPECT_EQ(cell.fake.robot().state().tcp.x, cell.fake.robot().state().tcp.x);  // no crash
}

TEST(RobotBackend, AbortWhileWaitingForReset) {
  Cell cell;
  cell.fake.reset(cell_start(cell.params));
  std::thread t([&] {
    std::this_thread::sleep_for(50ms);
    cell.backend->abort("operator");
  });
  const std::string msg = error_of([&] { cell.backend->run(kGoodTau, 0); });
  t.join();
  EXPECT_NE(msg.find("aborted before it started: operator"), std::string::npos) << msg;
}

TEST(RobotBackend, StartPoseOutsideToleranceIsRefused) {
  Cell cell;
  PusherState off = cell_start(cell.params);
  off.x += 2.5;  // 2.5 cm from the expected start (tolerance 1 cm)
  cell.fake.reset(off);
  cell.backend->confirm_reset();
  const std::string msg = error_of([&] { cell.backend->run(kGoodTau, 0); });
  EXPECT_NE(msg.find("push not started: block at"), std::string::npos) << msg;
  // The robot was never moved; its RSI session was ended at rest, so the next reset starts anew.
  const auto st = cell.fake.robot().state();
  EXPECT_EQ(st.correction.x, 0.0);
  EXPECT_EQ(st.correction.y, 0.0);
  EXPECT_EQ(st.stop_reason, "Stop");
  // Reset right, the next push starts from the new session (it used to inherit the old start
  // and stop at once for RIst diverging by the 2.5 cm of the first reset).
  cell.backend->set_command_hook([](int k, Vec2& cmd) {
    if (k >= 3) cmd = {1000, 0};  // ends the push early, for a reason of its own
  });
  cell.reset_and_confirm();
  const Episode ep = cell.backend->run(kGoodTau, 0);
  EXPECT_EQ(ep.status, EpisodeStatus::safety_stop);
  EXPECT_NE(ep.stop_reason.find("commanded speed"), std::string::npos) << ep.stop_reason;
}

// Found by the server's abort route: an abort that stopped a push at its start check used to stay
// set, so the next push was refused too.
TEST(RobotBackend, AnAbortThatStoppedAStartIsSpent) {
  RigConfig rig = cell_rig();
  rig.require_reset_confirmation = false;
  Cell cell(rig);
  cell.fake.reset(cell_start(cell.params));
  cell.backend->abort("operator");
  const std::string msg = error_of([&] { cell.backend->run(kGoodTau, 0); });
  EXPECT_NE(msg.find("push not started"), std::string::npos) << msg;
  // The next push starts (and is stopped at once by a command over the speed limit).
  cell.backend->set_command_hook([](int, Vec2& cmd) { cmd = {1000, 0}; });
  cell.fake.reset(cell_start(cell.params));
  const Episode ep = cell.backend->run(kGoodTau, 0);
  EXPECT_EQ(ep.status, EpisodeStatus::safety_stop);
  EXPECT_NE(ep.stop_reason.find("commanded speed"), std::string::npos) << ep.stop_reason;
}

TEST(RobotBackend, LiveStateShowsPoseWhileIdle) {
  Cell cell;
  cell.fake.reset(cell_start(cell.params));
  cell.backend->connect();
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (!cell.backend->live_state().pose && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  const auto s = cell.backend->live_state();
  ASSERT_TRUE(s.pose.has_value());
  EXPECT_TRUE(s.pose->tracked);
  EXPECT_EQ(s.phase, RobotPhase::idle);
  EXPECT_STREQ(to_string(s.phase), "idle");
}

TEST(RigConfigJson, RoundTripAndErrorsNameTheKey) {
  RigConfig r = cell_rig();
  r.natnet_version = {4, 1, 0, 0};
  r.sen_type = "Pusher";
  const RigConfig back = parse_rig_config(rig_config_to_json(r));
  EXPECT_EQ(rig_config_to_json(back), rig_config_to_json(r));
  EXPECT_EQ(back.natnet_version, r.natnet_version);
  EXPECT_EQ(back.up_axis, 'y');
  EXPECT_DOUBLE_EQ(back.task_to_base.tx, 450.0);
  EXPECT_EQ(parse_rig_config("{}").rsi_port, 49152);
  const std::pair<const char*, const char*> bad[] = {
      {"[1]", "JSON object"},
      {"{nope", "not JSON"},
      {R"({"rsi_prot": 1})", "unknown key \"rsi_prot\""},
      {R"({"rsi_port": "x"})", "rsi_port"},
      {R"({"rsi_port": 70000})", "rsi_port"},
      {R"({"task_to_base": {"tx": 1}})", "task_to_base"},
      {R"({"natnet_version": "2.9"})", "natnet_version"},
      {R"({"stale_pose_s": 0})", "stale_pose_s"},
      {R"({"up_axis": "yz"})", "up_axis"},
      // The last of two equal keys used to win without a word: a limit edited at the top of a
      // long file and left at its old value further down stayed at the old value.
      {R"({"max_pose_jump_mm": 10, "rsi_port": 49152, "max_pose_jump_mm": 100})",
       "key \"max_pose_jump_mm\" appears twice"},
  };
  for (const auto& [text, needle] : bad) {
    const std::string& json = text;  // Clang 14 cannot capture a structured binding (C++20)
    const std::string msg = error_of([&] { parse_rig_config(json); });
    EXPECT_NE(msg.find(needle), std::string::npos) << text << " -> " << msg;
  }
}
