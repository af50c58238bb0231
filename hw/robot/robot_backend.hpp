#pragma once
// The real cell as a hw::Backend: OptiTrack pose -> slider state -> the cascaded controller at
// 10 Hz -> velocity target -> RSI corrections, with the safety monitor checked every 10 ms.
// A push that the monitor stops is returned as a failed episode (status safety_stop, the reason
// in stop_reason), never dropped. A push that cannot start (no reset confirmation, start pose
// off, links down) throws std::runtime_error, as the Backend contract says.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "pusher/model.hpp"
#include "pusher/params.hpp"
#include "robot/natnet_client.hpp"
#include "robot/pose_jump.hpp"
#include "robot/rig_config.hpp"
#include "robot/rsi_server.hpp"

namespace prefpush::hw::robot {

enum class RobotPhase { idle, waiting_for_reset, running, holding, stopped };
const char* to_string(RobotPhase p);

struct RobotLiveState {
  RobotPhase phase = RobotPhase::idle;
  std::string stop_reason;  // last push's safety stop reason (empty if none)
  bool reset_confirmed = false;
  int control_step = 0;
  std::optional<PusherState> state;  // latest slider state (cm, rad)
  std::optional<PoseSample> pose;    // latest raw mocap sample
  // Times of the last safety stop: detection (hold starts) and RSI Stop sent.
  std::optional<std::chrono::steady_clock::time_point> hold_time, stop_time;
};

// A push with everything measured: the episode (control-rate samples, so its cost is computed
// exactly as for a simulated one) and the trajectory at mocap rate (same fields and units).
struct RobotRun {
  Episode episode;
  std::vector<TrajectorySample> mocap_trajectory;
  double rsi_max_reply_us = 0;
};

class RobotBackend : public Backend {
 public:
  // Throws std::invalid_argument if params or rig fail check(). Binds the RSI port at once.
  RobotBackend(PusherParams params, RigConfig rig);
  ~RobotBackend() override;

  std::string name() const override { return "robot"; }
  Episode run(const Tau& tau, std::uint64_t seed) override;
  RobotRun run_detailed(const Tau& tau);

  // NatNet handshake (throws std::runtime_error on failure). run() calls it if needed, and again
  // after Motive restarted (NatNetClient::server_restarted).
  void connect();
  void confirm_reset();
  void abort(const std::string& reason);  // from the API/UI; safe from any thread
  RobotLiveState live_state() const;
  Endpoint rsi_endpoint() const { return rsi_->local(); }

  // Fault injection for tests: may rewrite the commanded Base velocity (mm/s) at control step k.
  void set_command_hook(std::function<void(int, Vec2&)> hook) { command_hook_ = std::move(hook); }

 private:
  struct Snapshot;
  Snapshot measure() const;
  void set_phase(RobotPhase p);
  void wait_for_reset();
  void check_start(const Snapshot& s) const;
  void finish_session(bool safety);
  // No <Rob> for this long: the robot has left its RSI session.
  double quiet_s() const { return 3 * rig_.rsi_period_s; }

  PusherParams params_;
  RigConfig rig_;
  std::unique_ptr<RsiServer> rsi_;
  std::unique_ptr<NatNetClient> natnet_;
  std::function<void(int, Vec2&)> command_hook_;

  mutable std::mutex mutex_;
  std::condition_variable reset_cv_;
  RobotLiveState live_;
  std::optional<std::string> abort_reason_;
  // Mocap-rate log, appended by the NatNet thread while a push runs.
  bool logging_ = false;
  std::chrono::steady_clock::time_point log_t0_;
  std::vector<TrajectorySample> mocap_log_;
  PoseJumpTracker pose_jump_;  // over the tracked frames of the running push
};

}  // namespace prefpush::hw::robot
