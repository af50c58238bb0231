// RSI responder against the fake controller on 127.0.0.1: corrections move the TCP as the shaper
// says, Stop ends the session at rest, late answers hold the correction (HOLDON=1) and raise
// Delay, Timeout late cycles shut RSI down, and a SENTYPE mismatch stops it. Bounded waits.
#include <gtest/gtest.h>

#include <memory>
#include <optional>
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
  c.session_end_s = 0.1;  // a Timeout of 5-6 cycles: the tests wait less
  return c;
}

const rsi::Frame6 kStart{400, 0, 300, 0, 0, 180};

// A controller starts its session once the PC listens: a first datagram sooner than
// session_end_s after the server's start is taken for a session already going, not answered.
void once_listening() {
  std::this_thread::sleep_for(150ms);
}

// Starts the robot's session and drives it along X at v mm/s until it passes x (a target is for
// a session under way: a new one starts from rest).
void drive(RsiServer& pc, FakeRsiRobot& robot, double v, double x) {
  robot.start(kStart);
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 1; }));
  pc.set_target({v, 0});
  ASSERT_TRUE(eventually([&] { return robot.state().tcp.x >= x; }));
}

}  // namespace

TEST(RsiLoopback, CorrectionsMoveTheRobotAndStopEndsAtRest) {
  RsiServer pc(server_config());
  once_listening();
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
  once_listening();
  FakeRsiRobot robot({pc.local()});
  robot.start(kStart);
  // A target is for a session under way: a new one starts from rest.
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 1; }));
  pc.set_target({80, 0});  // never refreshed
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 40; }));
  EXPECT_EQ(pc.status().velocity.norm(), 0);
  const double x = robot.state().tcp.x;
  std::this_thread::sleep_for(50ms);
  EXPECT_NEAR(robot.state().tcp.x, x, 1e-3);
}

TEST(RsiLoopback, LateAnswersHoldAndRaiseDelayThenTimeOut) {
  RsiServer pc(server_config());
  once_listening();
  FakeRsiConfig rc{pc.local()};
  rc.timeout_cycles = 10;
  FakeRsiRobot robot(rc);
  robot.start(kStart);
  // A target is for a session under way: a new one starts from rest.
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 1; }));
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
  once_listening();
  FakeRsiRobot robot({pc.local()});
  robot.start(kStart);
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  EXPECT_EQ(robot.state().stop_reason, "SENTYPE mismatch");
}

TEST(RsiLoopback, MalformedRobotDatagramsAreCountedAndUnanswered) {
  RsiServer pc(server_config());
  once_listening();
  UdpSocket s(Endpoint{"127.0.0.1", 0});
  s.send_to(pc.local(), std::string("<Rob><IPOC>oops</IPOC></Rob>"));
  s.send_to(pc.local(), std::string("not xml"));
  ASSERT_TRUE(eventually([&] { return pc.status().parse_errors == 2; }));
  std::array<std::uint8_t, 256> buf{};
  EXPECT_FALSE(s.receive(buf, 50ms).has_value());
}

TEST(RsiLoopback, StartOutsideWorkspaceNeverMoves) {
  RsiServer pc(server_config());
  once_listening();
  FakeRsiRobot robot({pc.local()});
  robot.start({900, 0, 300, 0, 0, 180});
  pc.set_target({50, 0});
  ASSERT_TRUE(eventually([&] { return pc.status().packets >= 20; }));
  EXPECT_TRUE(pc.status().start_outside_workspace);
  EXPECT_EQ(robot.state().tcp.x, 900);
}

namespace {

// A <Rob> from `s` with this IPOC at kStart; the answer, if one comes within 50 ms.
std::optional<rsi::SenMessage> rob_from(UdpSocket& s, const Endpoint& pc, std::uint64_t ipoc) {
  rsi::RobMessage m;
  m.ipoc = ipoc;
  m.actual = kStart;
  s.send_to(pc, rsi::write_rob(m));
  std::array<std::uint8_t, 2048> buf{};
  const auto got = s.receive(buf, 50ms);
  if (!got) return std::nullopt;
  return rsi::parse_sen(std::string_view(reinterpret_cast<const char*>(buf.data()), got->size));
}

}  // namespace

// Another sender on the network (127.0.0.2) must not be answered nor move the offset: before, a
// flood of its <Rob>s ticked the shaper at flood rate and took the robot to the box edge in one
// cycle, and its first packet after a re-arm set the start.
TEST(RsiLoopback, OnlyTheSessionsRobotIsAnswered) {
  RsiServer pc(server_config());
  once_listening();
  UdpSocket robot(Endpoint{"127.0.0.1", 0}), other(Endpoint{"127.0.0.2", 0});
  ASSERT_TRUE(rob_from(robot, pc.local(), 12).has_value());
  pc.set_target({100, 0});
  const Vec2 before = pc.status().offset;
  for (std::uint64_t k = 0; k < 200; ++k) {
    rsi::RobMessage m;
    m.ipoc = 1000 + 12 * k;
    m.actual = kStart;
    other.send_to(pc.local(), rsi::write_rob(m));
  }
  ASSERT_TRUE(eventually([&] { return pc.status().foreign_packets == 200; }));
  EXPECT_EQ(pc.status().offset.x, before.x);
  std::array<std::uint8_t, 2048> buf{};
  EXPECT_FALSE(other.receive(buf, 50ms).has_value());
  // The session's robot is still answered.
  EXPECT_TRUE(rob_from(robot, pc.local(), 24).has_value());
}

TEST(RsiLoopback, APinnedRobotAddressRefusesEvenTheFirstSender) {
  auto cfg = server_config();
  cfg.robot_address = "127.0.0.1";
  RsiServer pc(cfg);
  once_listening();
  UdpSocket other(Endpoint{"127.0.0.2", 0});
  EXPECT_FALSE(rob_from(other, pc.local(), 12).has_value());
  EXPECT_FALSE(pc.status().streaming);
  EXPECT_EQ(pc.status().foreign_packets, 1u);
  UdpSocket robot(Endpoint{"127.0.0.1", 0});
  EXPECT_TRUE(rob_from(robot, pc.local(), 12).has_value());
}

// A replayed or duplicated <Rob> would tick the shaper once more (a step of the robot the cycle
// did not have): only a rising IPOC is answered.
TEST(RsiLoopback, AnIpocNotAboveTheLastIsDropped) {
  RsiServer pc(server_config());
  once_listening();
  UdpSocket robot(Endpoint{"127.0.0.1", 0});
  ASSERT_TRUE(rob_from(robot, pc.local(), 120).has_value());
  EXPECT_FALSE(rob_from(robot, pc.local(), 120).has_value());
  EXPECT_FALSE(rob_from(robot, pc.local(), 108).has_value());
  EXPECT_EQ(pc.status().stale_packets, 2u);
  EXPECT_EQ(pc.status().packets, 1u);
  EXPECT_TRUE(rob_from(robot, pc.local(), 132).has_value());
}

// A robot on #IPO_FAST (4 ms) against a rig that says 12 ms gets three shaper ticks per 12 ms,
// three times the speed limit; the arrival rate tells.
TEST(RsiLoopback, ARobotCyclingFasterThanTheRigSaysIsFlagged) {
  RsiServer pc(server_config());  // 12 ms
  once_listening();
  FakeRsiConfig rc{pc.local()};
  rc.period_s = 0.004;
  FakeRsiRobot robot(rc);
  robot.start(kStart);
  ASSERT_TRUE(eventually([&] { return pc.status().cycle_too_fast_s.has_value(); }));
  EXPECT_NEAR(*pc.status().cycle_too_fast_s, 0.004, 0.002);
  robot.stop();
  // A robot at the rig's period is not.
  RsiServer ok(server_config());
  once_listening();
  FakeRsiRobot same({ok.local()});
  same.start(kStart);
  ASSERT_TRUE(eventually([&] { return ok.status().packets >= 40; }));
  EXPECT_FALSE(ok.status().cycle_too_fast_s.has_value());
}

// A datagram larger than the receive buffer used to be cut to its first 2 KiB and answered.
TEST(RsiLoopback, AnOversizedDatagramIsAParseErrorNotAnswered) {
  RsiServer pc(server_config());
  once_listening();
  UdpSocket s(Endpoint{"127.0.0.1", 0});
  rsi::RobMessage m;
  m.ipoc = 7;
  m.actual = kStart;
  const std::string rob = rsi::write_rob(m);
  const std::string big = rob + std::string(60000, ' ');
  s.send_to(pc.local(), big);
  ASSERT_TRUE(eventually([&] { return pc.status().parse_errors == 1; }));
  std::array<std::uint8_t, 256> buf{};
  EXPECT_FALSE(s.receive(buf, 50ms).has_value());
}

// Re-arming while the robot still streams made its next <Rob> the new start with offset 0, which
// under #ABSOLUTE is the RSI_ON pose: a jump back in one cycle. Now the session goes on holding
// with Stop=1 until the robot has left it.
TEST(RsiLoopback, NoRearmWhileTheRobotStillStreams) {
  RsiServer pc(server_config());
  once_listening();
  FakeRsiRobot robot({pc.local()});
  ASSERT_NO_FATAL_FAILURE(drive(pc, robot, 100, 430));
  robot.set_faults({.ignore_stop = true});
  pc.request_stop();
  ASSERT_TRUE(eventually([&] { return pc.status().stop_sent; }));
  const double held = robot.state().tcp.x;
  EXPECT_FALSE(pc.rearm());
  EXPECT_FALSE(pc.armed());
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(robot.state().running);
  EXPECT_NEAR(robot.state().tcp.x, held, 1e-9);  // held, not back at the start
  pc.set_target({-100, 0});                      // refused while stopping
  std::this_thread::sleep_for(50ms);
  EXPECT_NEAR(robot.state().tcp.x, held, 1e-9);
  robot.stop();
  std::this_thread::sleep_for(150ms);  // past session_end_s
  EXPECT_TRUE(pc.rearm());
  EXPECT_TRUE(pc.armed());
}

// A hardware probe: the robot went silent mid-session (Stop=1 never reached it) and came back in
// the same session 1.5 s later; the server had re-armed in between, and its first answer, offset
// 0 of a new start, sent the robot back to its RSI_ON pose in one cycle (45 mm). A datagram
// after such a gap may be the last session or a new one, and no answer is safe for both: it is
// not answered, and the controller's Timeout ends the session where it stands.
TEST(RsiLoopback, ARobotBackFromSilenceInItsSessionIsNotSentBack) {
  RsiServerConfig cfg = server_config();
  cfg.session_end_s = 0.5;
  RsiServer pc(cfg);
  std::this_thread::sleep_for(600ms);  // listening for session_end_s
  FakeRsiRobot robot({pc.local()});
  ASSERT_NO_FATAL_FAILURE(drive(pc, robot, 100, 430));
  robot.set_faults({.silent = true});
  pc.hold();
  pc.request_stop();
  std::this_thread::sleep_for(300ms);  // far longer than continuity_s, shorter than session_end_s
  EXPECT_FALSE(pc.status().stop_sent);
  EXPECT_FALSE(pc.rearm());
  const double held = robot.state().tcp.x;
  robot.set_faults({});  // back, in the same session
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  EXPECT_EQ(robot.state().stop_reason, "timeout");
  EXPECT_GT(pc.status().unanswered_packets, 0u);
  EXPECT_NEAR(robot.state().tcp.x, held, 1e-9);  // held (HOLDON=1), not sent back to 400
}

// An attack probe: a server killed mid-push and restarted on the same port answered the
// robot's running session as a new one: offset 0, the RSI_ON pose, a 49 mm jump. A session this
// server did not see start is not answered; the controller's Timeout ends it where it stands,
// and the next session is served.
TEST(RsiLoopback, ASessionGoingWhenTheServerStartsIsNotAnswered) {
  RsiServerConfig cfg = server_config();
  cfg.session_end_s = 0.3;
  FakeRsiConfig rc;
  rc.timeout_cycles = 10;
  auto first = std::make_unique<RsiServer>(cfg);
  std::this_thread::sleep_for(400ms);  // listening for session_end_s
  rc.pc = first->local();
  FakeRsiRobot robot(rc);
  robot.start(kStart);
  // A target is for a session under way: a new one starts from rest.
  ASSERT_TRUE(eventually([&] { return first->status().packets >= 1; }));
  first->set_target({100, 0});
  ASSERT_TRUE(eventually([&] { return robot.state().tcp.x >= 430; }));
  first->hold();
  std::this_thread::sleep_for(100ms);  // at rest
  const double held = robot.state().tcp.x;
  cfg.listen = first->local();
  first.reset();          // killed: no Stop=1
  RsiServer second(cfg);  // the same port, at once
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  EXPECT_EQ(robot.state().stop_reason, "timeout");
  EXPECT_GT(second.status().unanswered_packets, 0u);
  EXPECT_NEAR(robot.state().tcp.x, held, 1e-9);  // never sent back to 400
  std::this_thread::sleep_for(400ms);            // past session_end_s
  robot.start(kStart);                           // the next session
  ASSERT_TRUE(eventually([&] { return second.status().packets >= 5; }));
  second.set_target({100, 0});
  EXPECT_TRUE(eventually([&] { return robot.state().tcp.x > 401; }));
}

// A hardware probe: a robot whose IPOC stuck kept streaming, every packet refused as stale; the
// server saw it as gone, re-armed, and the robot's recovery got a new start's offset 0 (30 mm
// back). Refused datagrams are the robot in its session too: 300 ms of them, past
// session_end_s (0.1 s here), do not end it.
TEST(RsiLoopback, RefusedDatagramsKeepTheSessionFromEnding) {
  RsiServer pc(server_config());
  once_listening();
  UdpSocket robot(Endpoint{"127.0.0.1", 0});
  ASSERT_TRUE(rob_from(robot, pc.local(), 12));
  pc.set_target({100, 0});
  for (std::uint64_t k = 2; k <= 30; ++k) ASSERT_TRUE(rob_from(robot, pc.local(), 12 * k));
  EXPECT_GT(pc.status().offset.x, 0);
  pc.request_stop();  // not delivered: the shaper is still moving, and the IPOC sticks now
  rsi::RobMessage stuck;
  stuck.ipoc = 12;
  stuck.actual = kStart;
  const auto until = std::chrono::steady_clock::now() + 300ms;
  while (std::chrono::steady_clock::now() < until) {  // a robot in its session, every 10 ms
    robot.send_to(pc.local(), rsi::write_rob(stuck));
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GE(pc.status().stale_packets, 10u);
  EXPECT_FALSE(pc.rearm());  // the robot is there: its session has not ended
}

// A hardware probe: one datagram with IPOC 2^63 from the robot's address made every real packet
// after it stale; the session went unanswered. An IPOC far ahead is refused instead.
TEST(RsiLoopback, AnIpocFarAheadIsRefusedNotTakenAsTheNewLast) {
  RsiServer pc(server_config());
  once_listening();
  UdpSocket robot(Endpoint{"127.0.0.1", 0});
  ASSERT_TRUE(rob_from(robot, pc.local(), 12));
  EXPECT_FALSE(rob_from(robot, pc.local(), std::uint64_t{1} << 63).has_value());
  EXPECT_EQ(pc.status().stale_packets, 1u);
  EXPECT_TRUE(rob_from(robot, pc.local(), 24).has_value());  // the session goes on
}

// A review: a robot that left after Stop=1 and ran RSI_ON again at once (a KRL loop without a
// pause) was answered with the last session's held offset, which moved it by that offset from
// its new start (32 mm each restart). After a Stop=1, a gap of 2.5 periods ends the session's
// continuity: the new one is not answered, and its Timeout ends it.
TEST(RsiLoopback, ARobotRestartingRsiAtOnceAfterStopIsNotMovedByTheHeldOffset) {
  RsiServer pc(server_config());
  once_listening();
  FakeRsiConfig rc{pc.local()};
  rc.timeout_cycles = 10;
  FakeRsiRobot robot(rc);
  ASSERT_NO_FATAL_FAILURE(drive(pc, robot, 100, 430));
  pc.request_stop();
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  ASSERT_EQ(robot.state().stop_reason, "Stop");
  rsi::Frame6 here = robot.state().tcp;
  std::this_thread::sleep_for(36ms);  // RSI_OFF, RSI_ON: a new session where it stands
  robot.start(here);
  ASSERT_TRUE(eventually([&] { return !robot.state().running; }));
  EXPECT_EQ(robot.state().stop_reason, "timeout");
  EXPECT_NEAR(robot.state().tcp.x, here.x, 1e-9);  // not moved by the last session's offset
  EXPECT_GT(pc.status().unanswered_packets, 0u);
}
