#include "backends/robot_backend_entry.hpp"

#include <iostream>
#include <stdexcept>

#include "backends/sim_backend_entry.hpp"
#include "json/trajectory_json.hpp"
#include "robot/fake_rig.hpp"
#include "robot/rig_geometry.hpp"
#include "robot/robot_backend.hpp"

namespace prefpush::backends {

using hw::robot::FakeRig;
using hw::robot::RigConfig;
using hw::robot::RobotBackend;

RigConfig fake_cell_rig() {
  RigConfig r = hw::robot::loopback_rig();
  r.block_box_cm = {-23, 23, -28, 48};
  r.pusher_box_cm = {-32, 32, -37, 57};
  r.reset_timeout_s = 3600;
  return r;
}

namespace {

hw::PusherState start_of(const hw::PusherParams& p) {
  return {p.start_x_cm, p.start_y_cm, p.start_theta_rad, p.start_d_cm};
}

}  // namespace

RobotBackendEntry::RobotBackendEntry(hw::PusherParams params, RigConfig rig)
    : RobotBackendEntry(params, std::move(rig), nullptr) {}

RobotBackendEntry::RobotBackendEntry(hw::PusherParams params, RigConfig rig,
                                     std::unique_ptr<FakeRig> fake)
    : params_(params), rig_(std::move(rig)), fake_(std::move(fake)) {
  params_.check();
  rig_.check();
  backend_ = std::make_unique<RobotBackend>(params_, rig_);
  if (fake_) {
    fake_->attach_robot(backend_->rsi_endpoint());
    backend_->connect();  // the fake is up: the live pose shows before the first push
  }
}

std::unique_ptr<RobotBackendEntry> RobotBackendEntry::with_fakes(hw::PusherParams params,
                                                                 RigConfig rig) {
  rig.check();
  auto fake = std::make_unique<FakeRig>(rig, params);
  RigConfig client = fake->client_config();
  return std::unique_ptr<RobotBackendEntry>(
      new RobotBackendEntry(params, std::move(client), std::move(fake)));
}

RobotBackendEntry::~RobotBackendEntry() {
  shutdown();
  backend_.reset();
  fake_.reset();
}

std::optional<engine::Space> RobotBackendEntry::default_space() const {
  return tau_space(params_);
}

void RobotBackendEntry::check_space(const engine::Space& space) const {
  SimBackendEntry::check_tau_space(space, params_, name());
}

std::optional<Scene> RobotBackendEntry::scene() const {
  return sim_scene(params_);
}

void RobotBackendEntry::set_fake_reset_pose(hw::PusherState x) {
  std::lock_guard lock(mutex_);
  fake_reset_pose_ = x;
}

void RobotBackendEntry::reset_fake() {
  if (!fake_) return;
  hw::PusherState x;
  {
    std::lock_guard lock(mutex_);
    x = fake_reset_pose_.value_or(start_of(params_));
  }
  fake_->reset(x);
}

PushResult RobotBackendEntry::run_for(std::int64_t campaign_id, const Eigen::VectorXd& x,
                                      std::uint64_t seed, const hw::CostWeights& weights) {
  if (x.size() != 4) throw std::logic_error("robot push needs 4 time constants");
  std::lock_guard run_lock(run_mutex_);
  {
    // Under mutex_, as shutdown(): a push either sees the flag or is aborted by it.
    std::lock_guard lock(mutex_);
    if (shutdown_) throw std::runtime_error("the server is stopping; no robot push");
    campaign_ = campaign_id;
    busy_ = true;  // last_error_ stays until a push starts: the operator sees it while resetting
  }
  struct Idle {
    RobotBackendEntry& e;
    ~Idle() {
      std::lock_guard lock(e.mutex_);
      e.busy_ = false;
    }
  } idle{*this};
  // Without an operator in the loop the fakes put the block back themselves.
  if (fake_ && !rig_.require_reset_confirmation) reset_fake();
  hw::Tau tau{};
  for (int i = 0; i < 4; ++i) tau[static_cast<std::size_t>(i)] = x[i];
  PushResult r;
  hw::Episode ep;
  try {
    ep = backend_->run(tau, seed);
  } catch (const std::invalid_argument& ex) {  // tau outside the box: as the simulator
    r.status = "error";
    r.error = ex.what();
    return r;
  } catch (const std::exception& ex) {  // did not start: nothing moved
    std::lock_guard lock(mutex_);
    last_error_ = ex.what();
    error_campaign_ = campaign_id;
    throw;
  }
  {
    std::lock_guard lock(mutex_);
    last_error_.reset();
    ran_campaign_ = campaign_id;
  }
  r.status = hw::to_string(ep.status);
  r.steps = ep.steps;
  r.terms = ep.cost;
  r.trajectory_json = json_io::trajectory_json(ep.trajectory).dump();
  if (ep.status == hw::EpisodeStatus::safety_stop) {
    // Kept with its terms and trajectory, but no cost: it is no datum for any model.
    r.failed = true;
    r.error = ep.stop_reason;
  } else {
    r.cost = weights.total(ep.cost);
  }
  return r;
}

std::optional<LiveState> RobotBackendEntry::live_state() const {
  const hw::robot::RobotLiveState s = backend_->live_state();
  LiveState out;
  out.phase = hw::robot::to_string(s.phase);
  out.reset_confirmed = s.reset_confirmed;
  out.stop_reason = s.stop_reason;
  out.control_step = s.control_step;
  out.expected_start = start_of(params_);
  out.fake = fake_ != nullptr;
  out.state = s.state;
  if (s.pose) {
    out.tracked = s.pose->present && s.pose->tracked;
    out.pose_age_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - s.pose->received).count();
    // Between pushes the block is where the mocap sees it (d is the last push's).
    if (s.phase != hw::robot::RobotPhase::running && s.pose->present) {
      const hw::robot::PlanarPose b = hw::robot::block_in_task(*s.pose, rig_);
      hw::PusherState x = s.state.value_or(hw::PusherState{});
      x.x = b.p.x, x.y = b.p.y, x.theta = b.theta;
      out.state = x;
    }
  }
  std::lock_guard lock(mutex_);
  out.busy = busy_;
  if (busy_) out.campaign_id = campaign_;
  out.last_error = last_error_;
  out.stop_campaign_id = ran_campaign_;
  out.last_error_campaign_id = error_campaign_;
  return out;
}

void RobotBackendEntry::abort(const std::string& reason) {
  // Only into a push: the backend would keep an abort made between pushes for the next one.
  std::lock_guard lock(mutex_);
  if (busy_) backend_->abort(reason);
}

void RobotBackendEntry::confirm_reset() {
  {
    std::lock_guard lock(mutex_);
    const auto phase = backend_->live_state().phase;
    if (busy_ && phase != hw::robot::RobotPhase::waiting_for_reset &&
        phase != hw::robot::RobotPhase::idle)
      return;  // never move the fake block under a running push
  }
  reset_fake();
  backend_->confirm_reset();
}

void RobotBackendEntry::shutdown() {
  std::lock_guard lock(mutex_);
  shutdown_ = true;
  if (busy_) backend_->abort("the server is stopping");
}

}  // namespace prefpush::backends
