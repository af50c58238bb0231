#include "robot/fake_rig.hpp"

#include <thread>

#include "robot/rig_geometry.hpp"

namespace prefpush::hw::robot {

RigConfig loopback_rig() {
  RigConfig r;
  r.up_axis = 'y';
  r.mocap_to_task = {0.3, 5.0, -3.0};
  r.body_yaw_offset_rad = 0.2;
  r.task_to_base = {-0.5, 450.0, 20.0};
  r.stale_pose_s = 0.2;
  r.rsi_silence_s = 0.2;
  // The recommended RSI Timeout (10-25): the shortest that leaves a new session told from a gap
  // of rsi_silence_s (rig_config.cpp), so resets wait least.
  r.rsi_timeout_cycles = 25;
  r.max_robot_delay = 15;
  r.rist_tolerance_mm = 15;
  return r;
}

FakeRig::FakeRig(RigConfig rig, PusherParams params, natnet::Version version)
    : rig_(std::move(rig)), params_(params), model_(params_) {
  FakeNatNetConfig c;
  c.version = version;
  c.body_name = rig_.rigid_body;
  natnet_ = std::make_unique<FakeNatNetServer>(c);
}

FakeRig::~FakeRig() {
  robot_.reset();
  natnet_.reset();
}

RigConfig FakeRig::client_config() const {
  RigConfig c = rig_;
  c.natnet_server = "127.0.0.1";
  c.natnet_command_port = natnet_endpoint().port;
  c.natnet_local_address = "127.0.0.1";
  c.natnet_multicast = false;
  c.rsi_listen_address = "127.0.0.1";
  c.rsi_port = 0;
  return c;
}

void FakeRig::attach_robot(const Endpoint& pc) {
  FakeRsiConfig robot;
  attach_robot(pc, robot);
}

void FakeRig::attach_robot(const Endpoint& pc, FakeRsiConfig robot) {
  robot.pc = pc;
  robot.period_s = rig_.rsi_period_s;
  robot.timeout_cycles = static_cast<int>(rig_.rsi_timeout_cycles);
  robot.sen_type = rig_.sen_type;
  robot_ = std::make_unique<FakeRsiRobot>(
      robot, [this](const rsi::Frame6& tcp, double period) { on_cycle(tcp, period); });
}

void FakeRig::reset(const PusherState& x0) {
  robot_->stop();
  // The program starts its next session once the last is surely over for the PC: 1.5 x Timeout
  // periods after its last datagram, or after the PC's start (rsi_server.hpp), and a little.
  std::this_thread::sleep_for(std::chrono::duration<double>(
      (1.5 * static_cast<double>(rig_.rsi_timeout_cycles) + 2) * rig_.rsi_period_s));
  Vec2 tcp;
  {
    std::lock_guard lock(mutex_);
    x_ = x0;
    pusher_cm_ = pusher_at_contact(x0, params_);
    tcp = task_to_tcp(pusher_cm_, rig_);
    publish_locked();
  }
  robot_->start({tcp.x, tcp.y, 300, 0, 0, 180});
}

PusherState FakeRig::block_state() const {
  std::lock_guard lock(mutex_);
  return x_;
}

void FakeRig::publish_locked() {
  natnet_->set_pose(body_pose_of({{x_.x, x_.y}, x_.theta}, rig_));
}

void FakeRig::on_cycle(const rsi::Frame6& tcp, double period) {
  std::lock_guard lock(mutex_);
  const Vec2 p = tcp_to_task({tcp.x, tcp.y}, rig_);
  const Vec2 v{(p.x - pusher_cm_.x) / period, (p.y - pusher_cm_.y) / period};
  pusher_cm_ = p;
  // Contact offset from the geometry (the model's d would drift from the pusher otherwise).
  const SliderMeasurement m = slider_state({{x_.x, x_.y}, x_.theta}, p, params_);
  x_.d = m.x.d;
  PusherInput u = task_velocity_to_input(v, x_.theta, params_);
  if (m.gap_cm > 0.05) u = {0, 0};  // separated: the block does not move
  if (u.ux > 0) x_ = model_.rk4_substep(x_, u, period);
  publish_locked();
}

}  // namespace prefpush::hw::robot
