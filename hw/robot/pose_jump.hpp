#pragma once
// The largest move of the block between two tracked mocap frames of a push (hw-protocols.md §3:
// "a jump implausible at push speeds → abort"). A marker swap or a reflection moves the fitted
// body by centimetres in one frame; a pushed block moves well under a millimetre per frame.
// Fed from the NatNet thread, read by the safety monitor as Measurements::pose_jump_mm / _rad.
#include <cstdint>
#include <optional>

#include "robot/rig_geometry.hpp"

namespace prefpush::hw::robot {

class PoseJumpTracker {
 public:
  void reset() { *this = {}; }
  // A tracked frame's block pose (task frame, cm and rad). Where frames were skipped, the move
  // is divided by the number of frame periods it took; a frame number not above the last one is
  // ignored (the client drops those already), and so is a pose that is not finite.
  void add(std::int32_t frame, const PlanarPose& pose);
  double max_move_mm() const { return max_move_mm_; }
  double max_turn_rad() const { return max_turn_rad_; }

 private:
  std::optional<std::int32_t> last_frame_;
  PlanarPose last_;
  double max_move_mm_ = 0;
  double max_turn_rad_ = 0;
};

}  // namespace prefpush::hw::robot
