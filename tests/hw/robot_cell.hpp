#pragma once
// A whole robot cell on loopback for tests: fake NatNet server + fake RSI robot around a block
// simulated by hw/, and the RobotBackend connected to them, on loopback_rig()'s calibration.
#include <memory>

#include "robot/fake_rig.hpp"
#include "robot/robot_backend.hpp"

namespace prefpush::hw::robot::test {

inline PusherParams cell_params() {
  PusherParams p;
  p.noise_enabled = false;
  return p;
}

inline RigConfig cell_rig() {
  RigConfig r = loopback_rig();
  r.reset_timeout_s = 2;
  return r;
}

inline PusherState cell_start(const PusherParams& p) {
  return {p.start_x_cm, p.start_y_cm, p.start_theta_rad, p.start_d_cm};
}

struct Cell {
  explicit Cell(RigConfig rig = cell_rig(), PusherParams params = cell_params(),
                natnet::Version version = {4, 1, 0, 0})
      : params(params), fake(rig, params, version) {
    backend = std::make_unique<RobotBackend>(params, fake.client_config());
    fake.attach_robot(backend->rsi_endpoint());
  }
  void reset_and_confirm() {
    fake.reset(cell_start(params));
    backend->confirm_reset();
  }
  PusherParams params;
  FakeRig fake;
  std::unique_ptr<RobotBackend> backend;
};

inline const Tau kGoodTau{1.0, 3.45, 0.14, 2.0};

}  // namespace prefpush::hw::robot::test
