#pragma once
// The PC side of RSI: a responder thread that answers every <Rob> at once with the shaper's next
// offset (hw-protocols.md §2.4) and the echoed IPOC. It never waits on other threads: it reads
// one locked velocity target, which expires (ramps to zero) if the controller stops refreshing it.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "robot/correction_shaper.hpp"
#include "robot/rsi_codec.hpp"
#include "robot/udp_socket.hpp"

namespace prefpush::hw::robot {

struct RsiServerConfig {
  Endpoint listen{"127.0.0.1", 0};  // IP_NUMBER:PORT of the controller's ethernet config
  std::string sen_type = "ImFree";
  ShaperLimits limits;           // period, v_max, a_max, absolute Base workspace box (mm)
  double target_valid_s = 0.25;  // a target older than this is replaced by zero
};

struct RsiStatus {
  bool streaming = false;  // a <Rob> arrived since the last rearm()
  std::uint64_t packets = 0, parse_errors = 0;
  std::uint64_t last_ipoc = 0;
  std::optional<rsi::Frame6> actual;  // last RIst
  long robot_delay = 0;               // last <Delay D>
  std::chrono::steady_clock::time_point last_packet;
  Vec2 start, offset, velocity;  // mm, mm, mm/s
  Vec2 previous_offset;          // the offset sent before the last one: the last RIst applies it
  bool clamped = false;
  bool start_outside_workspace = false;  // first RIst outside the box: no motion
  bool stop_sent = false;
  double max_reply_us = 0;  // receive -> send
};

class RsiServer {
 public:
  explicit RsiServer(RsiServerConfig config);
  ~RsiServer();
  RsiServer(const RsiServer&) = delete;
  RsiServer& operator=(const RsiServer&) = delete;

  Endpoint local() const { return socket_.local(); }
  void set_target(Vec2 velocity_mm_s);
  void hold();          // target zero: the shaper ramps to rest and holds the offset
  void request_stop();  // hold, and answer with Stop=1 from now on (ExitMoveCorr)
  // A new RSI session (after the robot re-ran RSI_ON): the next <Rob> sets the start pose.
  void rearm();
  RsiStatus status() const;

 private:
  void run();

  RsiServerConfig config_;
  UdpSocket socket_;
  mutable std::mutex mutex_;
  Vec2 target_;
  std::chrono::steady_clock::time_point target_time_;
  bool stop_ = false;
  std::optional<CorrectionShaper> shaper_;
  RsiStatus status_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace prefpush::hw::robot
