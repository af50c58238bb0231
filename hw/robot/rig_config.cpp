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
  check_positive("v_max_mm_s", v_max_mm_s);
  check_positive("a_max_mm_s2", a_max_mm_s2);
  check_positive("command_v_max_mm_s", command_v_max_mm_s);
  check_positive("command_a_max_mm_s2", command_a_max_mm_s2);
  check_positive("stale_pose_s", stale_pose_s);
  check_positive("max_marker_error_m", max_marker_error_m);
  check_positive("rsi_silence_s", rsi_silence_s);
  if (rsi_silence_s < 2 * rsi_period_s)
    fail("rsi_silence_s", rsi_silence_s, "must be at least two RSI periods");
  if (max_robot_delay < 0) fail("max_robot_delay", max_robot_delay, "must be >= 0");
  check_positive("rist_tolerance_mm", rist_tolerance_mm);
  check_positive("target_valid_s", target_valid_s);
  check_positive("hold_settle_s", hold_settle_s);
  check_positive("reset_timeout_s", reset_timeout_s);
  check_positive("start_tolerance_cm", start_tolerance_cm);
  check_positive("start_tolerance_rad", start_tolerance_rad);
  check_positive("contact_tolerance_cm", contact_tolerance_cm);
  check_positive("connect_timeout_s", connect_timeout_s);
}

Box2 RigConfig::pusher_box_base_mm() const {
  const Box2& b = pusher_box_cm;
  Box2 out{1e300, -1e300, 1e300, -1e300};
  for (const Vec2 c : {Vec2{b.x_min, b.y_min}, Vec2{b.x_min, b.y_max}, Vec2{b.x_max, b.y_min},
                       Vec2{b.x_max, b.y_max}}) {
    const Vec2 p = task_to_base.apply(c, 10);
    out.x_min = std::min(out.x_min, p.x);
    out.x_max = std::max(out.x_max, p.x);
    out.y_min = std::min(out.y_min, p.y);
    out.y_max = std::max(out.y_max, p.y);
  }
  return out;
}

}  // namespace prefpush::hw::robot
