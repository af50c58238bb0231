// RSI responder against the fake controller on 127.0.0.1: corrections move the TCP as the shaper
// says, Stop ends the session at rest, late answers hold the correction (HOLDON=1) and raise
// Delay, Timeout late cycles shut RSI down, and a SENTYPE mismatch stops it. Bounded waits.
#include <gtest/gtest.h>

#include <thread>

#include "robot/fake_rsi_robot.hpp"
#include "robot/rsi_server.hpp"

using namespace prefpush::hw::robot;
using namespace std::chrono_literals;

namespace {

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds limit = 2000ms) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

RsiServerConfig server_config() {
  RsiServerConfig c;
  c.limits.period_s = 0.012;
  c.limits.v_max_mm_s = 100;
  c.limits.a_max_mm_s2 = 2000;
  c.limits.workspace_mm = {300, 500, -100, 100};
  c.target_valid_s = 10;
  return c;
}

const rsi::Frame6 kStart{400, 0, 300, 0, 0, 180};

}  // namespace

TEST(RsiLoopback, CorrectionsMoveTheRobotAndStopEndsAtRest) {
  RsiServer pc(server_config());
  FakeRsiRobot robot({pc.local()});
  robot.start(kStart);
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 3; }));
  pc.set_target({50, 0});
  ASSERT_TRUE(eventually([&] { return robot.state().tcp.x >= 410; }));
  pc.request_stop();
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  const auto st = robot.state();
  EXPECT_EQ(st.stop_reason, "Stop");
  // The robot sits where the PC's offset says, and the offset equals the shaper's integral.
  EXPECT_NEAR(st.tcp.x, kStart.x + pc.status().offset.x, 1e-3);
  EXPECT_EQ(pc.status().velocity.norm(), 0);
  EXPECT_TRUE(pc.status().stop_sent);
  EXPECT_EQ(pc.status().parse_errors, 0u);
}

TEST(RsiLoopback, ExpiredTargetRampsToZero) {
  auto cfg = server_config();
  cfg.target_valid_s = 0.05;
  RsiServer pc(cfg);
  FakeRsiRobot robot({pc.local()});
  robot.start(kStart);
  pc.set_target({80, 0});  // never refreshed
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 40; }));
  EXPECT_EQ(pc.status().velocity.norm(), 0);
  const double x = robot.state().tcp.x;
  std::this_thread::sleep_for(50ms);
  EXPECT_NEAR(robot.state().tcp.x, x, 1e-3);
}

TEST(RsiLoopback, LateAnswersHoldAndRaiseDelayThenTimeOut) {
  RsiServer pc(server_config());
  FakeRsiConfig rc{pc.local()};
  rc.timeout_cycles = 10;
  FakeRsiRobot robot(rc);
  robot.start(kStart);
  pc.set_target({50, 0});
  ASSERT_TRUE(eventually([&] { return robot.state().tcp.x > 401; }));
  robot.set_faults({.late_replies = true});
  const double held = robot.state().tcp.x;
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  const auto st = robot.state();
  EXPECT_EQ(st.stop_reason, "timeout");
  EXPECT_GE(st.late_total, 10u);
  EXPECT_LT(st.tcp.x - held, 1.0);  // held (at most the cycle in flight was applied)
  EXPECT_GE(pc.status().robot_delay, 5);
}

TEST(RsiLoopback, SenTypeMismatchStopsTheRobot) {
  auto cfg = server_config();
  cfg.sen_type = "Other";
  RsiServer pc(cfg);
  FakeRsiRobot robot({pc.local()});
  robot.start(kStart);
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  EXPECT_EQ(robot.state().stop_reason, "SENTYPE mismatch");
}

TEST(RsiLoopback, MalformedRobotDatagramsAreCountedAndUnanswered) {
  RsiServer pc(server_config());
  UdpSocket s(Endpoint{"127.0.0.1", 0});
  s.send_to(pc.local(), std::string("<Rob><IPOC>oops</IPOC></Rob>"));
  s.send_to(pc.local(), std::string("not xml"));
  ASSERT_TRUE(eventually([&] { return pc.status().parse_errors == 2; }));
  std::array<std::uint8_t, 256> buf{};
  EXPECT_FALSE(s.receive(buf, 50ms).has_value());
}

TEST(RsiLoopback, StartOutsideWorkspaceNeverMoves) {
  RsiServer pc(server_config());
  FakeRsiRobot robot({pc.local()});
  robot.start({900, 0, 300, 0, 0, 180});
  pc.set_target({50, 0});
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 20; }));
  EXPECT_TRUE(pc.status().start_outside_workspace);
  EXPECT_EQ(robot.state().tcp.x, 900);
}
