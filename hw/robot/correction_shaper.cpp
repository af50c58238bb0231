#include "robot/correction_shaper.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace prefpush::hw::robot {

CorrectionShaper::CorrectionShaper(const ShaperLimits& limits, Vec2 start_mm)
    : limits_(limits), start_(start_mm) {
  if (!(limits.period_s > 0) || !(limits.v_max_mm_s > 0) || !(limits.a_max_mm_s2 > 0))
    throw std::invalid_argument("shaper: period, v_max and a_max must be positive");
  if (!limits.workspace_mm.contains(start_mm))
    throw std::invalid_argument("shaper: start (" + std::to_string(start_mm.x) + ", " +
                                std::to_string(start_mm.y) + ") mm is outside the workspace box");
}

Vec2 CorrectionShaper::tick(Vec2 target) {
  const double t = limits_.period_s;
  if (!std::isfinite(target.x) || !std::isfinite(target.y)) target = {0, 0};
  // 1. rate limit (per component box of a_max*T, then the norm, so the direction is kept).
  Vec2 dv{target.x - velocity_.x, target.y - velocity_.y};
  const double dv_max = limits_.a_max_mm_s2 * t;
  if (dv.norm() > dv_max) {
    const double k = dv_max / dv.norm();
    dv = {dv.x * k, dv.y * k};
  }
  velocity_ = {velocity_.x + dv.x, velocity_.y + dv.y};
  // 2. speed clamp.
  const double speed = velocity_.norm();
  if (speed > limits_.v_max_mm_s) {
    const double k = limits_.v_max_mm_s / speed;
    velocity_ = {velocity_.x * k, velocity_.y * k};
  }
  // 3. integrate; 4. workspace clamp of start + offset.
  Vec2 next{offset_.x + velocity_.x * t, offset_.y + velocity_.y * t};
  const Box2& b = limits_.workspace_mm;
  const double px = std::clamp(start_.x + next.x, b.x_min, b.x_max);
  const double py = std::clamp(start_.y + next.y, b.y_min, b.y_max);
  clamped_ = px != start_.x + next.x || py != start_.y + next.y;
  if (px != start_.x + next.x) velocity_.x = 0;
  if (py != start_.y + next.y) velocity_.y = 0;
  offset_ = {px - start_.x, py - start_.y};
  return offset_;
}

}  // namespace prefpush::hw::robot
