#pragma once
// NatNet client (the pose source of the robot backend): NAT_CONNECT / SERVERINFO handshake, model
// definitions to find the rigid body by name, then a receiver thread that decodes every frame
// (unicast on the command socket with keep-alives, or multicast on the data port) and publishes
// the body's latest pose.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "robot/frame_order.hpp"
#include "robot/natnet_codec.hpp"
#include "robot/udp_socket.hpp"

namespace prefpush::hw::robot {

struct NatNetClientConfig {
  Endpoint server{"127.0.0.1", 1510};  // Motive's command port
  std::string local_address = "127.0.0.1";
  bool multicast = false;
  std::string multicast_group = "239.255.42.99";
  std::uint16_t data_port = 0;  // multicast only; 0 = the port announced in SERVERINFO
  std::string rigid_body = "block";
  natnet::Version bitstream{0, 0, 0, 0};  // unicast: ask for this layout; 0.0.0.0 = the server's
  std::chrono::milliseconds handshake_timeout{1000};
  std::chrono::milliseconds keepalive_period{1000};
  // No datagram from the server for this long: needs_handshake() (a Motive restarted in unicast
  // streams to its new clients only; a server gone away answers the new handshake, or not).
  std::chrono::milliseconds silence_for_handshake{2000};
};

struct PoseSample {
  std::int32_t frame = 0;
  double server_time_s = 0;  // camera mid-exposure / HighResClockFrequency
  std::chrono::steady_clock::time_point received;
  bool present = false;                   // the body was in the frame
  bool tracked = false;                   // tracking-valid bit (false if not present)
  double x = 0, y = 0, z = 0;             // m, Motive frame
  double qx = 0, qy = 0, qz = 0, qw = 1;  // orientation
  double mean_error = 0;                  // m
};

class NatNetClient {
 public:
  explicit NatNetClient(NatNetClientConfig config);
  ~NatNetClient();
  NatNetClient(const NatNetClient&) = delete;
  NatNetClient& operator=(const NatNetClient&) = delete;

  // Handshake and model definitions, then the receiver thread. Throws std::runtime_error (server
  // silent, body not found, unsupported version) with a message saying which step failed.
  void start();
  void stop();

  std::optional<PoseSample> latest() const;
  // Called from the receiver thread for every decoded frame (set before start()).
  void on_sample(std::function<void(const PoseSample&)> callback) {
    callback_ = std::move(callback);
  }

  const natnet::ServerInfo& server_info() const { return info_; }
  natnet::Version version() const { return version_; }
  std::int32_t body_id() const { return body_id_; }
  std::uint64_t frames() const { return frames_.load(); }
  std::uint64_t decode_errors() const { return decode_errors_.load(); }
  // Datagrams dropped because they came from another address than the NatNet server's.
  std::uint64_t foreign_packets() const { return foreign_packets_.load(); }
  // A restart of Motive was seen by its frame numbers (robot/frame_order.hpp). Its frames are
  // refused from then on, so the pose goes stale: the body's id and the frame layout agreed in
  // the handshake may have changed, so a new client, with a new handshake, takes over
  // (RobotBackend::connect before a push). Before, its frames were refused for good, until
  // prefpush restarted.
  bool server_restarted() const { return restarted_.load(); }
  // server_restarted(), or no datagram from the server for config.silence_for_handshake.
  bool needs_handshake() const;

 private:
  std::optional<natnet::Packet> wait_for(natnet::MessageId id,
                                         const std::vector<std::uint8_t>& request,
                                         const char* step);
  void run();
  void handle(std::span<const std::uint8_t> datagram);

  NatNetClientConfig config_;
  UdpSocket command_;
  std::optional<UdpSocket> data_;
  natnet::ServerInfo info_;
  natnet::Version version_;
  std::int32_t body_id_ = -1;
  FrameOrder order_;  // receiver thread only
  std::vector<std::uint8_t> buffer_;
  std::function<void(const PoseSample&)> callback_;
  mutable std::mutex mutex_;
  std::optional<PoseSample> latest_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> frames_{0}, decode_errors_{0}, foreign_packets_{0};
  std::atomic<bool> restarted_{false};
  std::atomic<std::chrono::steady_clock::time_point> last_heard_{};  // any datagram of the server
  std::thread thread_;
};

}  // namespace prefpush::hw::robot
