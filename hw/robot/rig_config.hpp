#pragma once
// Configuration of one robot cell (addresses, ports, NatNet version, rigid-body name, calibrated
// transforms, limits), validated by check() with messages naming the field. Plain data: the
// server parses it from JSON (rig_config_json.hpp), the codecs never see JSON.
//
// Frames: mocap (Motive, m, Y-up or Z-up) -> task (the pusher-slider world frame of
// pusher-slider.md, cm, goal at (0, 30)) -> robot Base (mm, the POSCORR reference frame).
#include <cstdint>
#include <string>

#include "robot/correction_shaper.hpp"
#include "robot/natnet_codec.hpp"

namespace prefpush::hw::robot {

// Planar rigid transform: p' = R(angle) * (scale * p) + (tx, ty).
struct Planar {
  double angle_rad = 0, tx = 0, ty = 0;
  Vec2 apply(Vec2 p, double scale = 1) const;
  // Inverse of apply(., scale).
  Vec2 invert(Vec2 q, double scale = 1) const;
  Vec2 rotate(Vec2 v) const;  // directions / velocities
};

struct RigConfig {
  // --- OptiTrack NatNet ---
  std::string natnet_server = "127.0.0.1";
  std::uint16_t natnet_command_port = 1510;
  std::string natnet_local_address = "127.0.0.1";  // interface to bind / join multicast on
  bool natnet_multicast = false;
  std::string natnet_multicast_group = "239.255.42.99";
  std::uint16_t natnet_data_port = 0;          // multicast; 0 = announced by the server
  natnet::Version natnet_version{0, 0, 0, 0};  // unicast bitstream request; 0.0.0.0 = server's own
  std::string rigid_body = "block";
  char up_axis = 'z';  // Motive streaming up-axis: 'z' or 'y'

  // --- KUKA RSI ---
  std::string rsi_listen_address = "0.0.0.0";
  std::string rsi_robot_address;  // the controller's IP; "" = the first sender of each session
  std::uint16_t rsi_port = 49152;
  std::string sen_type = "ImFree";
  double rsi_period_s = 0.012;  // 0.012 (#IPO) or 0.004 (#IPO_FAST)
  // The controller's RSI Timeout (late cycles before it ends a session; KUKA's default 100).
  // A session whose Stop=1 was not delivered may go on until then: no new session is armed
  // before the robot has been silent that long (1.5 x, the counting rule being unclear).
  long rsi_timeout_cycles = 100;

  // --- calibrated transforms ---
  Planar mocap_to_task;            // mocap plane (m, scaled by 100) -> task (cm)
  double body_yaw_offset_rad = 0;  // theta = yaw of the rigid body in task + this
  Planar task_to_base;             // task (cm, scaled by 10) -> Base (mm)

  // --- limits (task frame boxes in cm; speeds in the Base plane) ---
  Box2 block_box_cm{-20, 20, -25, 45};   // the simulator's out-of-bounds box
  Box2 pusher_box_cm{-27, 27, -32, 52};  // also clamps the RSI offset (in the task frame)
  double v_max_mm_s = 250;               // RSI shaper speed clamp
  double a_max_mm_s2 = 10000;       // RSI shaper rate limit (1 g: a 12 cm/s step in one 12 ms tick)
  double command_v_max_mm_s = 300;  // safety: commanded speed
  double command_a_max_mm_s2 = 4000;  // safety: commanded acceleration (step to step)
  double stale_pose_s = 0.05;         // safety: pose age
  double max_marker_error_m = 0.001;  // safety: mean marker error
  // safety: the block's move between two mocap frames (per frame where frames were skipped);
  // 20 mm in 1/120 s is 2.4 m/s, implausible for a pushed block: a marker swap or a reflection
  double max_pose_jump_mm = 20;
  double max_pose_turn_rad = 0.2;  // the same for its orientation (24 rad/s at 120 Hz)
  double rsi_silence_s = 0.06;     // safety: no <Rob> for this long (5 cycles at 12 ms)
  long max_robot_delay = 5;        // safety: late answers counted by the robot in a push
  double rist_tolerance_mm = 10;   // safety: |RIst - (start + offset)|, ~4 cycles at 250 mm/s
  double target_valid_s = 0.25;    // RSI target expiry (controller watchdog)
  double hold_settle_s = 0.5;      // at most this long holding before Stop

  // --- reset between pushes (item 7) ---
  bool require_reset_confirmation = true;
  double reset_timeout_s = 600;
  double start_tolerance_cm = 1.0;    // tracked start position vs the expected one
  double start_tolerance_rad = 0.05;  // tracked start orientation
  double contact_tolerance_cm = 0.5;  // pusher normal gap to the pushed face at start
  double connect_timeout_s = 2.0;     // RSI stream / NatNet handshake at start

  // Throws std::invalid_argument naming the first offending field and its value.
  void check() const;
};

}  // namespace prefpush::hw::robot
