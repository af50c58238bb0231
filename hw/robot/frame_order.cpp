#include "robot/frame_order.hpp"

namespace prefpush::hw::robot {

bool FrameOrder::accept(std::int32_t frame) {
  const std::int64_t f = frame;
  if (!last_ || f > *last_) {
    last_ = f;
    run_ = 0;
    run_last_.reset();
    return true;
  }
  if (*last_ - f <= kRestartGap) return false;
  // Far below: the start or the continuation of a restarted server's count (frames may drop,
  // so a run counts up, not necessarily by one).
  run_ = run_last_ && f > *run_last_ && f - *run_last_ <= kRestartGap ? run_ + 1 : 1;
  run_last_ = f;
  if (run_ < kRestartRun) return false;
  last_ = f;
  run_ = 0;
  run_last_.reset();
  ++restarts_;
  return true;
}

}  // namespace prefpush::hw::robot
