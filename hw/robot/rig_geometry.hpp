#pragma once
// Conversions between the mocap pose of the block, the robot TCP and the slider state
// x = (x, y, theta, d) of pusher-slider.md, through the calibrated transforms of RigConfig.
#include "pusher/model.hpp"
#include "pusher/params.hpp"
#include "robot/fake_natnet_server.hpp"
#include "robot/natnet_client.hpp"
#include "robot/rig_config.hpp"

namespace prefpush::hw::robot {

// Block pose in the task frame (cm, rad) from a mocap sample.
struct PlanarPose {
  Vec2 p;
  double theta = 0;
};
PlanarPose block_in_task(const PoseSample& s, const RigConfig& rig);
// The inverse, as the fake server streams it (height z in m along the up axis).
BodyPose body_pose_of(const PlanarPose& block, const RigConfig& rig, double height_m = 0.02);

Vec2 tcp_to_task(Vec2 tcp_mm, const RigConfig& rig);
Vec2 task_to_tcp(Vec2 p_cm, const RigConfig& rig);

// Slider state from the block pose and the pusher centre (task frame): d is the pusher's
// coordinate along y_C from the face centre. gap is the pusher's normal distance beyond contact
// (0 in contact, > 0 separated), both in cm.
struct SliderMeasurement {
  PusherState x;
  double gap_cm = 0;
};
SliderMeasurement slider_state(const PlanarPose& block, Vec2 pusher_cm, const PusherParams& params);
// Pusher centre in contact with the pushed face at offset d (task frame, cm).
Vec2 pusher_at_contact(const PusherState& x, const PusherParams& params);

// Task-frame velocity (cm/s) of the pusher for input u at heading theta + theta_off.
Vec2 input_to_task_velocity(const PusherInput& u, double theta, const PusherParams& params);
// Contact-frame input for a task-frame pusher velocity (inverse of the above).
PusherInput task_velocity_to_input(Vec2 v_cm_s, double theta, const PusherParams& params);

}  // namespace prefpush::hw::robot
