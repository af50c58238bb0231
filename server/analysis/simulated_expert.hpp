#pragma once
// A simulated expert whose preferences are not a linear cost (issue 12, item 8): lexicographic on
// what an expert sees of two pushes, with occasional random flips.
//   1. reach the goal first: a push whose block ends within the success radius (J2 <= r^2) *and*
//      square to it (|final heading| <= heading_tol) beats one that does not; of two that miss,
//      the one that misses by less wins (sqrt(J2) + half the block side times the heading
//      error: how far the block's corner is from where it should be, cm);
//   2. then smoothness beyond a threshold: of two pushes that reach the goal, one with
//      J3 <= smooth_j3 beats a rougher one; of two rough ones the smoother wins;
//   3. then time: the faster push wins; within time_tie_s the answer is a tie.
// With probability `flip` a strict answer is reversed (a tie stays a tie). No weights a make
// a . (J1, J2, J3) order pushes this way: the goal acts as a step and looks at the final heading,
// which no cost term measures (as the reference paper's expert weighed "a large corrective motion
// at the end", which its cost did not penalise); J3 counts only above a threshold, J1 only among
// pushes equal on both. With heading_tol = infinity the rule looks at the terms alone.
#include <limits>

#include "core/types.hpp"
#include "pusher/episode.hpp"
#include "rng.hpp"

namespace prefpush::analysis {

// What the expert looks at in one push.
struct SeenPush {
  hw::CostTerms terms;
  double final_theta = 0;  // rad, the block's heading at the end (0: square to the goal)
};
SeenPush seen(const hw::Episode& e);

struct LexicographicExpert {
  double goal_radius_cm = 2.0;  // the task's success radius
  double heading_tol_rad = 0.3;
  double half_side_cm = 4.5;  // the block's half side, for the miss distance
  double smooth_j3 = 20.0;    // cm^2/s (about the median of random pushes): beyond it "aggressive"
  double time_tie_s = 0.3;
  double flip = 0.1;
  // The expert's answer on a duel of two pushes ("a" is the first).
  engine::Outcome prefer(const SeenPush& a, const SeenPush& b, Rng& rng) const;
  // The answer before any flip.
  engine::Outcome rule(const SeenPush& a, const SeenPush& b) const;
};

}  // namespace prefpush::analysis
