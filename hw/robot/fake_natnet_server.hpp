#pragma once
// Loopback stand-in for Motive: answers NAT_CONNECT, model-definition and Bitstream requests on an
// OS-chosen port and streams one rigid body ("block") at a fixed rate, to the unicast client that
// connected or to a multicast group. Faults can be injected while it runs.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>

#include "robot/natnet_codec.hpp"
#include "robot/udp_socket.hpp"

namespace prefpush::hw::robot {

struct FakeNatNetConfig {
  natnet::Version version{4, 1, 0, 0};
  std::string body_name = "block";
  std::int32_t body_id = 1;
  double rate_hz = 120;
  bool multicast = false;  // stream to multicast_group:multicast_port via 127.0.0.1
  std::string multicast_group = "239.255.42.99";
  std::uint16_t multicast_port = 0;  // required when multicast
  std::uint64_t clock_hz = 10'000'000;
};

struct BodyPose {
  double x = 0, y = 0, z = 0;             // m
  double qx = 0, qy = 0, qz = 0, qw = 1;  // orientation
  bool tracked = true;
};

struct NatNetFaults {
  double drop_probability = 0;       // each frame independently
  bool silent = false;               // stop streaming (server gone quiet)
  bool freeze_pose = false;          // keep sending the pose as of when this was set (stale pose)
  bool untracked = false;            // tracking-valid bit cleared
  bool omit_body = false;            // body missing from the frame
  bool garbage = false;              // send random bytes instead of frames
  bool frozen_frame_number = false;  // keep sending the same frame number
  // Send this pose instead of the block's (a marker swap, a bumped body: a wrong but valid pose).
  std::optional<BodyPose> pose_override{};
};

class FakeNatNetServer {
 public:
  explicit FakeNatNetServer(FakeNatNetConfig config);
  ~FakeNatNetServer();
  FakeNatNetServer(const FakeNatNetServer&) = delete;
  FakeNatNetServer& operator=(const FakeNatNetServer&) = delete;

  Endpoint command_endpoint() const { return command_.local(); }
  void set_pose(const BodyPose& pose);
  void set_faults(const NatNetFaults& faults);
  // The number of the next frame: a Motive that has run for hours, say.
  void set_next_frame_number(std::int32_t frame);
  // As Motive restarted: frames count from 0 again, and a unicast client must connect again
  // (until then the frames go nowhere).
  void restart();
  NatNetFaults faults() const;
  std::uint64_t frames_sent() const { return frames_sent_.load(); }
  std::uint64_t keepalives() const { return keepalives_.load(); }
  bool has_client() const;

 private:
  void run();
  void serve_commands();
  void stream_frame();

  FakeNatNetConfig config_;
  UdpSocket command_;
  std::optional<UdpSocket> multicast_out_;
  mutable std::mutex mutex_;
  BodyPose pose_, frozen_pose_;
  NatNetFaults faults_;
  natnet::Version current_version_;
  std::optional<Endpoint> client_;
  std::int32_t frame_number_ = 0;
  std::mt19937 rng_{7};
  std::vector<std::uint8_t> buffer_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> frames_sent_{0}, keepalives_{0};
  std::chrono::steady_clock::time_point start_;
  std::thread thread_;
};

}  // namespace prefpush::hw::robot
