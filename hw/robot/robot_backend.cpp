#include "robot/robot_backend.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "pusher/controller.hpp"
#include "pusher/cost.hpp"
#include "pusher/simulate.hpp"
#include "robot/rig_geometry.hpp"
#include "robot/safety_monitor.hpp"

namespace prefpush::hw::robot {

using Clock = std::chrono::steady_clock;

const char* to_string(RobotPhase p) {
  switch (p) {
    case RobotPhase::idle:
      return "idle";
    case RobotPhase::waiting_for_reset:
      return "waiting_for_reset";
    case RobotPhase::running:
      return "running";
    case RobotPhase::holding:
      return "holding";
    case RobotPhase::stopped:
      return "stopped";
  }
  return "?";
}

namespace {

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

constexpr const char* kStillInSession =
    "the robot is still in its last RSI session (it did not leave RSI after Stop=1), or began one "
    "sooner than 1.5 x rsi_timeout_cycles periods after the last; such a session is held with "
    "Stop=1 or not answered; end RSI on the controller and start it again after that pause";

RsiServerConfig rsi_config(const RigConfig& rig) {
  RsiServerConfig c;
  c.listen = {rig.rsi_listen_address, rig.rsi_port};
  c.robot_address = rig.rsi_robot_address;
  c.sen_type = rig.sen_type;
  c.limits.period_s = rig.rsi_period_s;
  c.limits.v_max_mm_s = rig.v_max_mm_s;
  c.limits.a_max_mm_s2 = rig.a_max_mm_s2;
  const Box2& b = rig.pusher_box_cm;  // the task frame's box in mm, turned and moved to Base
  c.limits.workspace_mm = {b.x_min * 10, b.x_max * 10, b.y_min * 10, b.y_max * 10};
  c.limits.workspace_angle_rad = rig.task_to_base.angle_rad;
  c.limits.workspace_origin_mm = {rig.task_to_base.tx, rig.task_to_base.ty};
  c.target_valid_s = rig.target_valid_s;
  c.session_end_s = 1.5 * static_cast<double>(rig.rsi_timeout_cycles) * rig.rsi_period_s;
  c.continuity_s = rig.rsi_silence_s;
  return c;
}

NatNetClientConfig natnet_config(const RigConfig& rig) {
  NatNetClientConfig c;
  c.server = {rig.natnet_server, rig.natnet_command_port};
  c.local_address = rig.natnet_local_address;
  c.multicast = rig.natnet_multicast;
  c.multicast_group = rig.natnet_multicast_group;
  c.data_port = rig.natnet_data_port;
  c.rigid_body = rig.rigid_body;
  c.bitstream = rig.natnet_version;
  c.handshake_timeout = std::chrono::milliseconds(static_cast<long>(rig.connect_timeout_s * 1000));
  return c;
}

}  // namespace

struct RobotBackend::Snapshot {
  Measurements m;
  std::optional<PoseSample> pose;
  std::optional<SliderMeasurement> slider;
  RsiStatus rsi;
};

RobotBackend::RobotBackend(PusherParams params, RigConfig rig)
    : params_(params), rig_(std::move(rig)) {
  params_.check();
  rig_.check();
  rsi_ = std::make_unique<RsiServer>(rsi_config(rig_));
}

RobotBackend::~RobotBackend() {
  natnet_.reset();
  rsi_.reset();
}

void RobotBackend::connect() {
  std::unique_ptr<NatNetClient> restarted;
  {
    std::lock_guard lock(mutex_);
    if (natnet_ && !natnet_->needs_handshake()) return;
    // Motive restarted, or went silent: a new handshake (the body's id, the frame layout), by a
    // new client.
    restarted = std::move(natnet_);
  }
  restarted.reset();  // joins its receiver thread, whose callback takes mutex_
  auto client = std::make_unique<NatNetClient>(natnet_config(rig_));
  client->on_sample([this](const PoseSample& s) {
    std::lock_guard lock(mutex_);
    if (!logging_ || !s.present || !s.tracked) return;
    const PlanarPose b = block_in_task(s, rig_);
    pose_jump_.add(s.frame, b);
    const RsiStatus r = rsi_->status();
    TrajectorySample t;
    t.t = seconds(s.received - log_t0_);
    t.x = b.p.x, t.y = b.p.y, t.theta = b.theta;
    if (r.actual) t.d = slider_state(b, tcp_to_task({r.actual->x, r.actual->y}, rig_), params_).x.d;
    mocap_log_.push_back(t);
  });
  client->start();
  std::lock_guard lock(mutex_);  // live_state() reads natnet_ from other threads
  natnet_ = std::move(client);
}

void RobotBackend::confirm_reset() {
  {
    std::lock_guard lock(mutex_);
    live_.reset_confirmed = true;
  }
  reset_cv_.notify_all();
}

void RobotBackend::abort(const std::string& reason) {
  {
    std::lock_guard lock(mutex_);
    abort_reason_ = reason.empty() ? "requested" : reason;
  }
  reset_cv_.notify_all();
}

RobotLiveState RobotBackend::live_state() const {
  std::lock_guard lock(mutex_);
  RobotLiveState s = live_;
  if (natnet_) s.pose = natnet_->latest();
  return s;
}

void RobotBackend::set_phase(RobotPhase p) {
  std::lock_guard lock(mutex_);
  live_.phase = p;
}

RobotBackend::Snapshot RobotBackend::measure() const {
  Snapshot s;
  const auto now = Clock::now();
  s.rsi = rsi_->status();
  s.pose = natnet_ ? natnet_->latest() : std::nullopt;
  Measurements& m = s.m;
  m.rsi_streaming = s.rsi.streaming;
  m.rsi_age_s = s.rsi.streaming ? seconds(now - s.rsi.last_packet) : 1e9;
  m.workspace_clamped = s.rsi.clamped;
  m.rsi_cycle_too_fast_s = s.rsi.cycle_too_fast_s.value_or(0);
  if (s.rsi.actual) {
    // The robot reports its pose before applying our latest answer, so RIst reflects the
    // offset sent one cycle earlier.
    const double ex = s.rsi.actual->x - (s.rsi.start.x + s.rsi.previous_offset.x);
    const double ey = s.rsi.actual->y - (s.rsi.start.y + s.rsi.previous_offset.y);
    m.rist_error_mm = std::hypot(ex, ey);
  }
  if (s.pose) {
    m.pose_received = true;
    m.pose_age_s = seconds(now - s.pose->received);
    m.body_present = s.pose->present;
    m.tracked = s.pose->tracked;
    m.marker_error_m = s.pose->mean_error;
    if (s.pose->present && s.rsi.actual) {
      const PlanarPose b = block_in_task(*s.pose, rig_);
      const Vec2 pusher = tcp_to_task({s.rsi.actual->x, s.rsi.actual->y}, rig_);
      s.slider = slider_state(b, pusher, params_);
      m.block_cm = b.p;
      m.block_theta = b.theta;
      m.pusher_cm = pusher;
    }
  }
  {
    std::lock_guard lock(mutex_);
    m.operator_abort = abort_reason_;
    m.pose_jump_mm = pose_jump_.max_move_mm();
    m.pose_turn_rad = pose_jump_.max_turn_rad();
  }
  return s;
}

void RobotBackend::wait_for_reset() {
  if (!rig_.require_reset_confirmation) return;
  std::unique_lock lock(mutex_);
  live_.phase = RobotPhase::waiting_for_reset;
  const bool ok =
      reset_cv_.wait_for(lock, std::chrono::duration<double>(rig_.reset_timeout_s),
                         [this] { return live_.reset_confirmed || abort_reason_.has_value(); });
  live_.phase = RobotPhase::idle;
  if (abort_reason_) {
    const std::string why = *abort_reason_;
    abort_reason_.reset();
    throw std::runtime_error("push aborted before it started: " + why);
  }
  if (!ok)
    throw std::runtime_error("reset not confirmed within " + std::to_string(rig_.reset_timeout_s) +
                             " s");
}

void RobotBackend::check_start(const Snapshot& s) const {
  const auto v = check_measurements(s.m, rig_);
  if (v.stop) throw std::runtime_error("push not started: " + v.reason);
  if (!s.slider) throw std::runtime_error("push not started: no block pose or robot position yet");
  const PusherState& x = s.slider->x;
  const double dp = std::hypot(x.x - params_.start_x_cm, x.y - params_.start_y_cm);
  const double dth =
      std::abs(std::remainder(x.theta - params_.start_theta_rad, 2 * std::numbers::pi));
  char buf[320];
  if (!(dp <= rig_.start_tolerance_cm) || !(dth <= rig_.start_tolerance_rad)) {  // NaN fails
    std::snprintf(
        buf, sizeof buf,
        "push not started: block at (%.2f cm, %.2f cm, %.3f rad), expected (%.2f, %.2f, %.3f) "
        "within %.2f cm and %.3f rad; reset the block",
        x.x, x.y, x.theta, params_.start_x_cm, params_.start_y_cm, params_.start_theta_rad,
        rig_.start_tolerance_cm, rig_.start_tolerance_rad);
    throw std::runtime_error(buf);
  }
  if (!(std::abs(s.slider->gap_cm) <= rig_.contact_tolerance_cm) ||
      !(std::abs(x.d) <= params_.d_max_cm())) {
    std::snprintf(buf, sizeof buf,
                  "push not started: pusher %.2f cm from the pushed face at offset %.2f cm "
                  "(tolerance %.2f cm, "
                  "|d| <= %.2f cm)",
                  s.slider->gap_cm, x.d, rig_.contact_tolerance_cm, params_.d_max_cm());
    throw std::runtime_error(buf);
  }
}

// Hold (ramp to rest), then Stop=1; then ready the responder for the next RSI session.
void RobotBackend::finish_session(bool safety) {
  rsi_->hold();
  set_phase(RobotPhase::holding);
  const auto settle_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(rig_.hold_settle_s));
  while (Clock::now() < settle_until && rsi_->status().velocity.norm() > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  rsi_->request_stop();
  const auto stop_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(rig_.hold_settle_s));
  while (Clock::now() < stop_until && !rsi_->status().stop_sent)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  {
    std::lock_guard lock(mutex_);
    if (safety) live_.stop_time = Clock::now();
    live_.phase = RobotPhase::stopped;
  }
  // The robot leaves RSI after Stop. One still streaming half a second later ignored it: it
  // keeps getting the held offset with Stop=1 (request_stop spent the session), and the next
  // push, which needs a session begun after this one, is refused until it has left.
  // (Its datagrams, answered or not: one no longer answered is still in its session.)
  const auto quiet_until = Clock::now() + std::chrono::milliseconds(500);
  while (Clock::now() < quiet_until &&
         seconds(Clock::now() - rsi_->status().last_datagram) < quiet_s())
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (seconds(Clock::now() - rsi_->status().last_datagram) < quiet_s()) {
    std::lock_guard lock(mutex_);
    live_.stop_reason = kStillInSession;
  }
}

Episode RobotBackend::run(const Tau& tau, std::uint64_t) {
  return run_detailed(tau).episode;
}

RobotRun RobotBackend::run_detailed(const Tau& tau) {
  params_.check_tau_in_box(tau);
  connect();
  if (!rsi_->armed()) {  // no session begun since the last: give the last the connect time to end
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(rig_.connect_timeout_s));
    while (!rsi_->rearm() && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!rsi_->armed())
      throw std::runtime_error(std::string("push not started: ") + kStillInSession);
  }
  wait_for_reset();
  {
    std::lock_guard lock(mutex_);
    live_.reset_confirmed = false;  // every push needs its own reset
    // The last push's jump is not this one's: the start check reads the tracker, which only the
    // push feeds, so one marker swap refused every start after it (a probe).
    pose_jump_.reset();
    live_.stop_reason.clear();
    live_.hold_time.reset();
    live_.stop_time.reset();
    live_.control_step = 0;
  }
  Snapshot s;
  try {
    connect();  // again: Motive may have restarted or gone silent during the reset
    const auto connect_until =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(rig_.connect_timeout_s));
    // The robot's RSI session must be streaming (RSI_ON) and the block seen before the push.
    // The pose must also be newer than the reset (a frame in flight may still show the last
    // push).
    const auto wait_start = Clock::now();
    auto ready = [&] {
      const auto st = rsi_->status();
      const auto pose = natnet_->latest();
      return st.streaming && st.actual && pose &&
             pose->received > wait_start + std::chrono::milliseconds(20);
    };
    while (Clock::now() < connect_until && !ready())
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    s = measure();
    if (!rsi_->status().streaming)
      throw std::runtime_error("push not started: no RSI packets from the robot");
    check_start(s);
  } catch (...) {
    // End the robot's RSI session (Stop at rest) and re-arm, so the next push starts a new one
    // from wherever the reset leaves the pusher; an abort that stopped this start is spent.
    if (rsi_->status().streaming)
      finish_session(false);
    else
      rsi_->rearm();
    std::lock_guard lock(mutex_);
    abort_reason_.reset();
    live_.reset_confirmed = false;  // a confirmation pressed during the start is spent too
    live_.phase = RobotPhase::idle;
    throw;
  }

  CascadedController controller(tau, params_);
  RobotRun out;
  Episode& ep = out.episode;
  ep.tau = tau;
  ep.status = EpisodeStatus::timeout;
  const long delay0 = s.rsi.robot_delay;
  PusherState x = s.slider->x;
  controller.reset(x);
  const auto t0 = Clock::now();
  {
    std::lock_guard lock(mutex_);
    mocap_log_.clear();
    pose_jump_.reset();
    log_t0_ = t0;
    logging_ = true;
    live_.phase = RobotPhase::running;
    live_.state = x;
  }
  ep.trajectory.push_back({0, x.x, x.y, x.theta, x.d, 0, 0});

  std::optional<std::string> stop;
  Vec2 prev_cmd;
  for (int k = 1; k < params_.max_samples && !stop; ++k) {
    // Command for the next period.
    const PusherInput u = controller.command(x);
    ep.trajectory.back().ux = u.ux;
    ep.trajectory.back().uy = u.uy;
    const Vec2 v_task = input_to_task_velocity(u, x.theta, params_);
    Vec2 cmd = rig_.task_to_base.rotate({v_task.x * 10, v_task.y * 10});
    if (command_hook_) command_hook_(k, cmd);
    const auto cv = check_command(cmd, prev_cmd, params_.dt_s, rig_);
    if (cv.stop) {
      stop = cv.reason;
      break;
    }
    rsi_->set_target(cmd);
    prev_cmd = cmd;
    const double theta_k = x.theta;
    // Monitor every 10 ms until the next control tick.
    const auto tick = t0 + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(k * params_.dt_s));
    while (!stop) {
      s = measure();
      s.m.robot_delay_rise = s.rsi.robot_delay - delay0;
      const auto v = check_measurements(s.m, rig_);
      if (v.stop) stop = v.reason;
      // u is held in the contact frame over the period, as in the simulator: the velocity turns
      // with the block (same speed, so the checks above still hold). Held fixed in the task
      // frame, a good tau took about twice the simulator's steps (tests/hw/test_robot_hold.cpp).
      if (!stop && s.slider)
        rsi_->set_target(Planar{s.slider->x.theta - theta_k, 0, 0}.rotate(cmd));
      const auto now = Clock::now();
      if (now >= tick) break;
      std::this_thread::sleep_until(std::min(tick, now + std::chrono::milliseconds(10)));
    }
    if (stop) break;
    std::optional<EpisodeStatus> end = episode_end(s.slider->x, params_);
    if (end) {
      // An end of the push is judged on a frame newer than the one that showed it: the pose may
      // be up to stale_pose_s old, and a frozen or lagging mocap must end as a safety stop, never
      // as an outcome the expert would vote on.
      const std::int32_t frame = s.pose->frame;
      while (!stop && s.pose->frame == frame) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        s = measure();
        s.m.robot_delay_rise = s.rsi.robot_delay - delay0;
        if (const auto v = check_measurements(s.m, rig_); v.stop) stop = v.reason;
      }
      if (stop) break;
      end = episode_end(s.slider->x, params_);
    }
    x = s.slider->x;
    ep.trajectory.push_back({k * params_.dt_s, x.x, x.y, x.theta, x.d, 0, 0});
    {
      std::lock_guard lock(mutex_);
      live_.state = x;
      live_.control_step = k;
    }
    if (end) {
      ep.status = *end;
      break;
    }
  }
  if (stop) {
    ep.status = EpisodeStatus::safety_stop;
    ep.stop_reason = *stop;
    std::lock_guard lock(mutex_);
    live_.hold_time = Clock::now();
    live_.stop_reason = *stop;
  }
  {
    std::lock_guard lock(mutex_);
    logging_ = false;  // the push is over; the hold and stop are not part of its trajectory
  }
  out.rsi_max_reply_us = rsi_->status().max_reply_us;
  finish_session(stop.has_value());
  {
    std::lock_guard lock(mutex_);
    out.mocap_trajectory = std::move(mocap_log_);
    mocap_log_.clear();
    abort_reason_.reset();
    live_.reset_confirmed = false;  // pressed during the push (a double tap): not for the next one
  }
  ep.steps = static_cast<int>(ep.trajectory.size());
  ep.cost = cost_terms(ep.trajectory, ep.status, params_);
  return out;
}

}  // namespace prefpush::hw::robot
