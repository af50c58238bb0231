#include "robot/rig_geometry.hpp"

#include <cmath>

namespace prefpush::hw::robot {
namespace {

// Plane coordinates: Z-up (x, y); Y-up (x, -z), so that the plane is right-handed about +up.
Vec2 to_plane(double x, double y, double z, char up) {
  return up == 'y' ? Vec2{x, -z} : Vec2{x, y};
}

}  // namespace

PlanarPose block_in_task(const PoseSample& s, const RigConfig& rig) {
  // Yaw = direction of the body's x axis projected onto the plane.
  const double qx = s.qx, qy = s.qy, qz = s.qz, qw = s.qw;
  const double ax = 1 - 2 * (qy * qy + qz * qz);
  const double ay = 2 * (qx * qy + qw * qz);
  const double az = 2 * (qx * qz - qw * qy);
  const Vec2 axis = to_plane(ax, ay, az, rig.up_axis);
  const double yaw = std::atan2(axis.y, axis.x);
  PlanarPose out;
  out.p = rig.mocap_to_task.apply(to_plane(s.x, s.y, s.z, rig.up_axis), 100.0);
  out.theta = yaw + rig.mocap_to_task.angle_rad + rig.body_yaw_offset_rad;
  return out;
}

BodyPose body_pose_of(const PlanarPose& block, const RigConfig& rig, double height_m) {
  const Vec2 plane = rig.mocap_to_task.invert(block.p, 100.0);
  const double yaw = block.theta - rig.mocap_to_task.angle_rad - rig.body_yaw_offset_rad;
  BodyPose b;
  const double s = std::sin(yaw / 2), c = std::cos(yaw / 2);
  if (rig.up_axis == 'y') {
    b.x = plane.x, b.y = height_m, b.z = -plane.y;
    b.qy = s;
  } else {
    b.x = plane.x, b.y = plane.y, b.z = height_m;
    b.qz = s;
  }
  b.qw = c;
  return b;
}

Vec2 tcp_to_task(Vec2 tcp_mm, const RigConfig& rig) {
  return rig.task_to_base.invert(tcp_mm, 10.0);
}

Vec2 task_to_tcp(Vec2 p_cm, const RigConfig& rig) {
  return rig.task_to_base.apply(p_cm, 10.0);
}

SliderMeasurement slider_state(const PlanarPose& block, Vec2 pusher, const PusherParams& params) {
  const double psi = block.theta + params.theta_off_rad;
  const double nx = std::cos(psi), ny = std::sin(psi);
  const double rx = pusher.x - block.p.x, ry = pusher.y - block.p.y;
  SliderMeasurement m;
  m.x = {block.p.x, block.p.y, block.theta, -ny * rx + nx * ry};
  m.gap_cm = -(nx * rx + ny * ry) - params.lever_cm();
  return m;
}

Vec2 pusher_at_contact(const PusherState& x, const PusherParams& params) {
  const double psi = x.theta + params.theta_off_rad;
  const double nx = std::cos(psi), ny = std::sin(psi);
  const double l = params.lever_cm();
  return {x.x - l * nx - x.d * ny, x.y - l * ny + x.d * nx};
}

Vec2 input_to_task_velocity(const PusherInput& u, double theta, const PusherParams& params) {
  const double psi = theta + params.theta_off_rad;
  const double nx = std::cos(psi), ny = std::sin(psi);
  return {u.ux * nx - u.uy * ny, u.ux * ny + u.uy * nx};
}

PusherInput task_velocity_to_input(Vec2 v, double theta, const PusherParams& params) {
  const double psi = theta + params.theta_off_rad;
  const double nx = std::cos(psi), ny = std::sin(psi);
  return {v.x * nx + v.y * ny, -v.x * ny + v.y * nx};
}

}  // namespace prefpush::hw::robot
