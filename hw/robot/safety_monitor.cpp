#include "robot/safety_monitor.hpp"

#include <cmath>
#include <cstdio>

namespace prefpush::hw::robot {
namespace {

std::string fmt(const char* format, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

std::string box_reason(const char* what, Vec2 p, const Box2& b) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "%s outside the workspace box: (%.2f, %.2f) cm not in [%.1f, %.1f] x [%.1f, %.1f]",
                what, p.x, p.y, b.x_min, b.x_max, b.y_min, b.y_max);
  return buf;
}

}  // namespace

SafetyVerdict check_measurements(const Measurements& m, const RigConfig& rig) {
  if (m.operator_abort) return SafetyVerdict::halt("operator abort: " + *m.operator_abort);
  if (!m.rsi_streaming) return SafetyVerdict::halt("RSI link lost: no robot packets");
  if (!(m.rsi_age_s <= rig.rsi_silence_s))
    return SafetyVerdict::halt(fmt("RSI link lost: no robot packet for %.3f s (limit %.3f s)",
                                   m.rsi_age_s, rig.rsi_silence_s));
  if (m.rsi_cycle_too_fast_s > 0)
    return SafetyVerdict::halt(
        fmt("RSI cycle mismatch: the robot's packets come every %.1f ms, "
            "the rig says %.0f ms (rsi_period_s)",
            m.rsi_cycle_too_fast_s * 1000, rig.rsi_period_s * 1000));
  if (!m.pose_received) return SafetyVerdict::halt("stale pose: no mocap frame received");
  if (!(m.pose_age_s <= rig.stale_pose_s))
    return SafetyVerdict::halt(
        fmt("stale pose: %.3f s old (limit %.3f s)", m.pose_age_s, rig.stale_pose_s));
  if (!m.body_present)
    return SafetyVerdict::halt("lost tracking: rigid body missing from the mocap frame");
  if (!m.tracked) return SafetyVerdict::halt("lost tracking: rigid body not tracked");
  if (!(m.marker_error_m <= rig.max_marker_error_m))
    return SafetyVerdict::halt(fmt("lost tracking: mean marker error %.4f m (limit %.4f m)",
                                   m.marker_error_m, rig.max_marker_error_m));
  if (!std::isfinite(m.block_theta))
    return SafetyVerdict::halt("lost tracking: the block's orientation is not a number");
  if (!(m.pose_jump_mm <= rig.max_pose_jump_mm))
    return SafetyVerdict::halt(
        fmt("implausible pose jump: the block moved %.1f mm between two mocap frames (limit "
            "%.1f mm); a marker swap or a reflection?",
            m.pose_jump_mm, rig.max_pose_jump_mm));
  if (!(m.pose_turn_rad <= rig.max_pose_turn_rad))
    return SafetyVerdict::halt(
        fmt("implausible pose jump: the block turned %.3f rad between two mocap frames (limit "
            "%.3f rad); a marker swap or a reflection?",
            m.pose_turn_rad, rig.max_pose_turn_rad));
  if (!rig.block_box_cm.contains(m.block_cm))
    return SafetyVerdict::halt(box_reason("block", m.block_cm, rig.block_box_cm));
  if (!rig.pusher_box_cm.contains(m.pusher_cm))
    return SafetyVerdict::halt(box_reason("pusher", m.pusher_cm, rig.pusher_box_cm));
  if (m.workspace_clamped)
    return SafetyVerdict::halt("pusher command clamped at the RSI workspace box");
  if (m.robot_delay_rise > rig.max_robot_delay)
    return SafetyVerdict::halt(
        fmt("late RSI answers piling up: robot counted %.0f late (limit %.0f)",
            static_cast<double>(m.robot_delay_rise), static_cast<double>(rig.max_robot_delay)));
  if (!(m.rist_error_mm <= rig.rist_tolerance_mm))
    return SafetyVerdict::halt(
        fmt("robot diverges from the commanded offset by %.2f mm (limit %.2f mm)", m.rist_error_mm,
            rig.rist_tolerance_mm));
  return SafetyVerdict::ok();
}

SafetyVerdict check_command(Vec2 cmd, Vec2 prev, double dt_s, const RigConfig& rig) {
  const double speed = cmd.norm();
  if (!(speed <= rig.command_v_max_mm_s))
    return SafetyVerdict::halt(
        fmt("commanded speed %.1f mm/s over the limit %.1f mm/s", speed, rig.command_v_max_mm_s));
  const double accel = std::hypot(cmd.x - prev.x, cmd.y - prev.y) / dt_s;
  if (!(accel <= rig.command_a_max_mm_s2))
    return SafetyVerdict::halt(fmt("commanded acceleration %.0f mm/s^2 over the limit %.0f mm/s^2",
                                   accel, rig.command_a_max_mm_s2));
  return SafetyVerdict::ok();
}

}  // namespace prefpush::hw::robot
