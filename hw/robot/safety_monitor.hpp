#pragma once
// Safety checks of one robot push as pure functions of what was measured and commanded (no I/O,
// no clock): each returns ok or stop with a reason. The backend reacts to a stop by holding
// position, then stopping RSI, and records the reason on a failed episode.
#include <optional>
#include <string>

#include "robot/correction_shaper.hpp"
#include "robot/rig_config.hpp"

namespace prefpush::hw::robot {

struct SafetyVerdict {
  bool stop = false;
  std::string reason;  // empty when ok
  static SafetyVerdict ok() { return {}; }
  static SafetyVerdict halt(std::string why) { return {true, std::move(why)}; }
};

// What the monitor sees at one monitoring tick.
struct Measurements {
  bool pose_received = false;  // any NatNet frame so far
  double pose_age_s = 0;       // now - local receive time of the latest frame
  bool body_present = false;
  bool tracked = false;
  double marker_error_m = 0;
  Vec2 block_cm, pusher_cm;  // task frame
  double block_theta = 0;    // rad; a NaN from a corrupt quaternion is lost tracking
  // The block's largest move and turn between two tracked mocap frames of this push, per frame.
  double pose_jump_mm = 0;
  double pose_turn_rad = 0;
  bool rsi_streaming = false;
  double rsi_cycle_too_fast_s =
      0;                      // > 0: the robot's packets come this often, well under the period
  double rsi_age_s = 0;       // now - last <Rob>
  long robot_delay_rise = 0;  // <Delay> now minus at the start of the push
  double rist_error_mm = 0;   // |RIst - (start + offset)|
  bool workspace_clamped = false;  // the RSI shaper hit the workspace box
  std::optional<std::string> operator_abort;
};

// Checked in this order; the first failing check is the reason: operator abort, RSI link and its
// cycle, pose (present, fresh, tracked, marker error, finite, no jump), block box, pusher box, RSI
// workspace clamp, late answers, RIst divergence.
SafetyVerdict check_measurements(const Measurements& m, const RigConfig& rig);

// The controller's new velocity command (Base, mm/s) against the previous one, dt apart.
SafetyVerdict check_command(Vec2 command_mm_s, Vec2 previous_mm_s, double dt_s,
                            const RigConfig& rig);

}  // namespace prefpush::hw::robot
