#include "robot/pose_jump.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace prefpush::hw::robot {

void PoseJumpTracker::add(std::int32_t frame, const PlanarPose& pose) {
  if (last_frame_ && frame <= *last_frame_) return;
  if (!std::isfinite(pose.p.x) || !std::isfinite(pose.p.y) || !std::isfinite(pose.theta))
    return;  // the monitor's finite-orientation check stops on such a frame
  if (last_frame_) {
    const double periods = static_cast<double>(frame) - *last_frame_;
    const double move_mm = 10 * std::hypot(pose.p.x - last_.p.x, pose.p.y - last_.p.y) / periods;
    const double turn =
        std::abs(std::remainder(pose.theta - last_.theta, 2 * std::numbers::pi)) / periods;
    max_move_mm_ = std::max(max_move_mm_, move_mm);
    max_turn_rad_ = std::max(max_turn_rad_, turn);
  }
  last_frame_ = frame;
  last_ = pose;
}

}  // namespace prefpush::hw::robot
