#include "robot/rig_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <arpa/inet.h>

namespace prefpush::hw::robot {

Vec2 Planar::rotate(Vec2 v) const {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

Vec2 Planar::apply(Vec2 p, double scale) const {
  const Vec2 r = rotate({p.x * scale, p.y * scale});
  return {r.x + tx, r.y + ty};
}

Vec2 Planar::invert(Vec2 q, double scale) const {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  const double x = q.x - tx, y = q.y - ty;
  return {(c * x + s * y) / scale, (-s * x + c * y) / scale};
}

namespace {

template <typename T>
[[noreturn]] void fail(const char* field, const T& value, const char* why) {
  std::ostringstream os;
  os << "rig config: " << field << " = " << value << " " << why;
  throw std::invalid_argument(os.str());
}

void check_positive(const char* field, double v) {
  if (!(v > 0) || !std::isfinite(v)) fail(field, v, "must be a positive finite number");
}

// Positive, finite and at most `max`: a limit so large it disables its check is refused.
void check_limit(const char* field, double v, double max, const char* why) {
  check_positive(field, v);
  if (v > max) {
    std::ostringstream os;
    os << "must be at most " << max << " (" << why << ")";
    fail(field, v, os.str().c_str());
  }
}

void check_ipv4(const char* field, const std::string& a) {
  in_addr tmp{};
  if (inet_pton(AF_INET, a.c_str(), &tmp) != 1)
    fail(field, "\"" + a + "\"", "is not an IPv4 address");
}

void check_box(const char* field, const Box2& b) {
  for (double v : {b.x_min, b.x_max, b.y_min, b.y_max})
    if (!std::isfinite(v)) fail(field, v, "has a non-finite bound");
  if (!(b.x_min < b.x_max) || !(b.y_min < b.y_max))
    fail(field,
         "[" + std::to_string(b.x_min) + ", " + std::to_string(b.x_max) + "] x [" +
             std::to_string(b.y_min) + ", " + std::to_string(b.y_max) + "]",
         "is empty (min must be below max)");
}

void check_planar(const char* field, const Planar& p) {
  for (double v : {p.angle_rad, p.tx, p.ty})
    if (!std::isfinite(v)) fail(field, v, "has a non-finite component");
}

}  // namespace

void RigConfig::check() const {
  check_ipv4("natnet_server", natnet_server);
  check_ipv4("natnet_local_address", natnet_local_address);
  if (natnet_command_port == 0) fail("natnet_command_port", 0, "must be a port number 1-65535");
  if (natnet_multicast) {
    check_ipv4("natnet_multicast_group", natnet_multicast_group);
    in_addr g{};
    inet_pton(AF_INET, natnet_multicast_group.c_str(), &g);
    const auto first = ntohl(g.s_addr) >> 24;
    if (first < 224 || first > 239)
      fail("natnet_multicast_group", natnet_multicast_group,
           "is not a multicast address (224-239.x.x.x)");
  }
  if (!(natnet_version == natnet::Version{}) &&
      (natnet_version.major < 3 || natnet_version.major > 4))
    fail("natnet_version", natnet_version.str(),
         "is not supported (3.x or 4.x, or 0.0.0.0 for the server's)");
  if (rigid_body.empty()) fail("rigid_body", "\"\"", "must name the block's rigid body in Motive");
  if (up_axis != 'z' && up_axis != 'y')
    fail("up_axis", std::string(1, up_axis), "must be 'y' or 'z'");
  check_ipv4("rsi_listen_address", rsi_listen_address);
  if (!rsi_robot_address.empty()) check_ipv4("rsi_robot_address", rsi_robot_address);
  if (sen_type.empty() || !std::all_of(sen_type.begin(), sen_type.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      }))
    fail("sen_type", "\"" + sen_type + "\"", "must be the controller's SENTYPE ([A-Za-z0-9_]+)");
  if (rsi_period_s != 0.012 && rsi_period_s != 0.004)
    fail("rsi_period_s", rsi_period_s, "must be 0.012 (#IPO) or 0.004 (#IPO_FAST)");
  check_planar("mocap_to_task", mocap_to_task);
  check_planar("task_to_base", task_to_base);
  if (!std::isfinite(body_yaw_offset_rad))
    fail("body_yaw_offset_rad", body_yaw_offset_rad, "must be finite");
  check_box("block_box_cm", block_box_cm);
  check_box("pusher_box_cm", pusher_box_cm);
  // Upper bounds: a pusher at walking speed, and safety checks that still check something.
  check_limit("v_max_mm_s", v_max_mm_s, 1000, "a pusher, not a throw");
  check_limit("a_max_mm_s2", a_max_mm_s2, 50000, "5 g");
  check_limit("command_v_max_mm_s", command_v_max_mm_s, 1000, "a pusher, not a throw");
  check_limit("command_a_max_mm_s2", command_a_max_mm_s2, 50000, "5 g");
  check_limit("stale_pose_s", stale_pose_s, 0.5, "a frozen tracker must stop the push");
  check_limit("max_marker_error_m", max_marker_error_m, 0.01, "1 cm: a wrong marker fit");
  check_limit("max_pose_jump_mm", max_pose_jump_mm, 100, "12 m/s at 120 Hz: no pushed block");
  check_limit("max_pose_turn_rad", max_pose_turn_rad, 1, "a marker swap turns the body more");
  check_limit("rsi_silence_s", rsi_silence_s, 0.5, "a silent robot must stop the push");
  if (rsi_silence_s < 2 * rsi_period_s)
    fail("rsi_silence_s", rsi_silence_s, "must be at least two RSI periods");
  if (rsi_timeout_cycles < 1 || rsi_timeout_cycles > 1000)
    fail("rsi_timeout_cycles", rsi_timeout_cycles, "must be in [1, 1000]");
  // A new session is told from a gap in the last by a silence of 1.5 x Timeout periods: it must
  // be longer than the silence that stops a push, or a gap would begin a session mid-push.
  if (1.5 * static_cast<double>(rsi_timeout_cycles) * rsi_period_s < 2 * rsi_silence_s)
    fail("rsi_timeout_cycles", rsi_timeout_cycles,
         "must make 1.5 x rsi_timeout_cycles x rsi_period_s at least twice rsi_silence_s");
  if (max_robot_delay < 0 || max_robot_delay > 100)
    fail("max_robot_delay", max_robot_delay, "must be in [0, 100]");
  check_limit("rist_tolerance_mm", rist_tolerance_mm, 50, "a diverging robot must stop the push");
  check_limit("target_valid_s", target_valid_s, 1, "the watchdog on a stalled controller");
  check_limit("hold_settle_s", hold_settle_s, 10, "an abort must end within seconds");
  // The shaper must come to rest from full speed well within the hold, or Stop=1 never comes.
  if (hold_settle_s < 2 * v_max_mm_s / a_max_mm_s2)
    fail("hold_settle_s", hold_settle_s,
         "must be at least twice the ramp from v_max_mm_s to rest (2 v_max / a_max)");
  check_limit("reset_timeout_s", reset_timeout_s, 86400, "a day");
  check_limit("start_tolerance_cm", start_tolerance_cm, 10, "the block's half width");
  check_limit("start_tolerance_rad", start_tolerance_rad, 0.5, "about 30 degrees");
  check_limit("contact_tolerance_cm", contact_tolerance_cm, 5, "the block's half width");
  check_limit("connect_timeout_s", connect_timeout_s, 60, "a minute");
  // A push waits up to connect_timeout_s for the last session to be surely over.
  if (connect_timeout_s < 1.5 * static_cast<double>(rsi_timeout_cycles) * rsi_period_s + 0.1)
    fail("connect_timeout_s", connect_timeout_s,
         "must exceed 1.5 x rsi_timeout_cycles x rsi_period_s (a session's end) by 0.1 s");
}

}  // namespace prefpush::hw::robot
