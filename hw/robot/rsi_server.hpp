#pragma once
// The PC side of RSI: a responder thread that answers every <Rob> at once with the shaper's next
// offset (hw-protocols.md §2.4) and the echoed IPOC. It never waits on other threads: it reads
// one locked velocity target, which expires (ramps to zero) if the controller stops refreshing it.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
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
  // The controller's address: packets from any other are dropped. Empty: the first sender of a
  // session; either way, a session answers only the address and port its first packet came from.
  std::string robot_address;
  std::string sen_type = "ImFree";
  ShaperLimits limits;           // period, v_max, a_max, absolute Base workspace box (mm)
  double target_valid_s = 0.25;  // a target older than this is replaced by zero
  // How long a session may outlive its last datagram (the controller's Timeout, which ends it
  // when its Stop=1 did not arrive): a datagram after a silence this long begins a new session.
  double session_end_s = 1.8;
  // A gap shorter than this between two datagrams stays in the session (the rig's rsi_silence_s):
  // a gap between the two is a session that may be the last one or a new one, not answered.
  double continuity_s = 0.06;
};

struct RsiStatus {
  bool streaming = false;  // a <Rob> arrived since the last rearm()
  std::uint64_t packets = 0, parse_errors = 0;
  std::uint64_t foreign_packets = 0;  // dropped: another sender than the session's robot
  std::uint64_t stale_packets = 0;    // dropped: an IPOC not above the last one (replay, duplicate)
  std::uint64_t unanswered_packets = 0;  // of a session this server did not see start
  std::uint64_t last_ipoc = 0;
  // The mean interval of the last 25 packets (s) when it is under 0.6 of the configured period:
  // a 4 ms robot on a 12 ms rig gets three shaper ticks per 12 ms and moves three times too fast.
  // Measured on arrival times, not IPOC steps, whose unit the controller's manuals leave open.
  std::optional<double> cycle_too_fast_s;
  std::optional<rsi::Frame6> actual;                    // last RIst
  long robot_delay = 0;                                 // last <Delay D>
  std::chrono::steady_clock::time_point last_packet;    // the last answered <Rob>
  std::chrono::steady_clock::time_point last_datagram;  // the robot's last, refused ones too
  Vec2 start, offset, velocity;                         // mm, mm, mm/s
  Vec2 previous_offset;  // the offset sent before the last one: the last RIst applies it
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
  // Ready for a new RSI session (the robot re-runs RSI_ON): the next <Rob> sets the start pose.
  // Only once the last one is surely over, no datagram for session_end_s: a robot still in a
  // session would take a new start's zero offset as "back to the RSI_ON pose" in one cycle, and
  // whether a Stop=1 arrived cannot be known. Returns whether it is; if not, a session it knows
  // goes on holding with Stop=1, and one it does not is not answered.
  bool rearm();
  // A session begun after the last rearm() or request_stop(), or none yet since a rearm().
  bool armed() const;
  RsiStatus status() const;

 private:
  void run();
  double silent_s_locked(std::chrono::steady_clock::time_point now) const;
  void new_session_locked();  // forget the session: the next <Rob> sets the start pose

  RsiServerConfig config_;
  UdpSocket socket_;
  mutable std::mutex mutex_;
  Vec2 target_;
  std::chrono::steady_clock::time_point target_time_;
  bool stop_ = false;
  bool armed_ = false;
  // The session going is one this server saw start (answered), or none is and the next datagram
  // after session_end_s begins one. False at the start: a robot already streaming then (a server
  // killed mid-push and restarted) is in a session whose start it never saw.
  bool known_ = false;
  // The last datagram from the robot, refused ones too (stale IPOC, malformed): a robot in a
  // session is not silent because its packets are refused. At the start, the start.
  std::chrono::steady_clock::time_point last_datagram_ = std::chrono::steady_clock::now();
  std::optional<Endpoint> peer_;                                // the session's robot
  std::deque<std::chrono::steady_clock::time_point> arrivals_;  // the session's last packets
  std::optional<CorrectionShaper> shaper_;
  RsiStatus status_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace prefpush::hw::robot
