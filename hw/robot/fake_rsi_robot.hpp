#pragma once
// Loopback stand-in for the KUKA controller running RSI with one POSCORR object (#ABSOLUTE,
// RKorr with HOLDON=1, a Stop input in ExitMoveCorr mode): sends <Rob> every period to the PC,
// applies an on-time answer's RKorr (clamped to the POSCORR limits), holds the last correction
// when an answer is late, counts late answers in <Delay>, and shuts RSI down after Timeout
// consecutive late cycles or on Stop. Faults can be injected while it runs.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <random>
#include <string>
#include <thread>

#include "robot/rsi_codec.hpp"
#include "robot/udp_socket.hpp"

namespace prefpush::hw::robot {

struct FakeRsiConfig {
  Endpoint pc;               // where the PC's RSI responder listens
  double period_s = 0.012;   // #IPO; 0.004 for #IPO_FAST
  int timeout_cycles = 100;  // RSI Timeout (consecutive late cycles)
  std::string sen_type = "ImFree";
  double poscorr_limit_mm = 500;  // |RKorr X|, |RKorr Y| bound (POSCORR LowerLim/UpperLim)
};

struct RsiFaults {
  double drop_probability = 0;  // a <Rob> lost on the way to the PC (the cycle then runs late)
  bool late_replies = false;    // every answer arrives after its cycle (network delay)
  bool silent = false;          // the controller disappears (no more <Rob>)
  double rist_error_mm = 0;     // RIst diverges from start + correction along X
  bool ignore_stop = false;     // Stop=1 does not end the session (a program that never exits)
};

struct FakeRsiState {
  bool running = false;
  std::string stop_reason;  // "Stop" (ExitMoveCorr), "timeout", "SENTYPE mismatch"
  rsi::Frame6 tcp;          // actual TCP (start + applied correction)
  rsi::Frame6 correction;   // applied correction
  std::uint64_t cycles = 0, late_total = 0;
  int late_run = 0;
};

class FakeRsiRobot {
 public:
  // on_cycle(tcp, period) runs in the robot thread after each cycle's correction is applied.
  FakeRsiRobot(FakeRsiConfig config, std::function<void(const rsi::Frame6&, double)> on_cycle = {});
  ~FakeRsiRobot();
  FakeRsiRobot(const FakeRsiRobot&) = delete;
  FakeRsiRobot& operator=(const FakeRsiRobot&) = delete;

  // RSI_ON at TCP pose start (a new session: corrections zero; the IPOC goes on).
  void start(const rsi::Frame6& start);
  // Ends the session from the robot side (program stopped); waits for the thread.
  void stop();
  void set_faults(const RsiFaults& faults);
  FakeRsiState state() const;

 private:
  void run();

  FakeRsiConfig config_;
  std::function<void(const rsi::Frame6&, double)> on_cycle_;
  UdpSocket socket_;
  mutable std::mutex mutex_;
  RsiFaults faults_;
  FakeRsiState state_;
  rsi::Frame6 start_;
  std::uint64_t ipoc_ = 0;
  std::mt19937 rng_{5};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace prefpush::hw::robot
