#pragma once
// The whole cell on loopback, for tests and demos: a block simulated by hw/ (PusherModel) whose
// pose the fake NatNet server streams, pushed by the fake RSI robot's TCP. On every RSI cycle the
// pusher's displacement becomes the model input u (contact frame) and the block is integrated
// over that cycle, so the robot backend closes the loop through real sockets.
#include <memory>
#include <mutex>

#include "pusher/model.hpp"
#include "robot/fake_natnet_server.hpp"
#include "robot/fake_rsi_robot.hpp"
#include "robot/rig_config.hpp"

namespace prefpush::hw::robot {

// A rig for the fakes: non-trivial calibrated transforms (Y-up mocap, rotated and shifted frames)
// so that every conversion is exercised, and safety limits looser than a real cell's (50 ms,
// 60 ms, 5 late packets): a loopback peer shares a machine that is not real-time, and a thread
// starved for 100 ms must not stop a good push.
RigConfig loopback_rig();

class FakeRig {
 public:
  // Starts the NatNet fake at once (rig.natnet_* describe what the client should do; the
  // server's port is chosen by the OS: see natnet_endpoint()).
  FakeRig(RigConfig rig, PusherParams params, natnet::Version version = {4, 1, 0, 0});
  ~FakeRig();

  Endpoint natnet_endpoint() const { return natnet_->command_endpoint(); }
  // The rig config with the fake's NatNet port filled in and RSI on an OS-chosen port.
  RigConfig client_config() const;
  // Connects the fake robot to the PC's RSI responder.
  void attach_robot(const Endpoint& pc);
  void attach_robot(const Endpoint& pc, FakeRsiConfig robot);
  // Puts the block at x0 and the pusher in contact at x0.d, then starts a new RSI session.
  void reset(const PusherState& x0);
  PusherState block_state() const;

  FakeNatNetServer& natnet() { return *natnet_; }
  FakeRsiRobot& robot() { return *robot_; }

 private:
  void on_cycle(const rsi::Frame6& tcp, double period_s);
  void publish_locked();

  RigConfig rig_;
  PusherParams params_;
  PusherModel model_;
  std::unique_ptr<FakeNatNetServer> natnet_;
  std::unique_ptr<FakeRsiRobot> robot_;
  mutable std::mutex mutex_;
  PusherState x_;
  Vec2 pusher_cm_;
};

}  // namespace prefpush::hw::robot
