#pragma once
// A simulated expert whose preferences are not a linear cost (issue 12, item 8): lexicographic on
// the cost terms of the two pushes, with occasional random flips.
//   1. reach the goal first: a push ending within the success radius (J2 <= r^2) beats one that
//      does not; of two that miss, the closer one wins;
//   2. then smoothness beyond a threshold: of two pushes that reach the goal, one with
//      J3 <= smooth_j3 beats a rougher one; of two rough ones the smoother wins;
//   3. then time: the faster push wins; within time_tie_s the answer is a tie.
// With probability `flip` a strict answer is reversed (a tie stays a tie). No weights a exist for
// which a . (J1, J2, J3) orders pushes this way: the goal term acts as a step, J3 only counts
// above a threshold, and J1 only decides among pushes that are equal on both.
#include <string>

#include "core/types.hpp"
#include "pusher/episode.hpp"
#include "rng.hpp"

namespace prefpush::analysis {

struct LexicographicExpert {
  double goal_radius_cm = 2.0;  // the task's success radius
  double smooth_j3 = 2.0;       // cm^2/s: contact-point motion beyond this is "aggressive"
  double time_tie_s = 0.3;
  double flip = 0.1;
  // The expert's answer on a duel of two pushes with these terms ("a" is the first).
  engine::Outcome prefer(const hw::CostTerms& a, const hw::CostTerms& b, Rng& rng) const;
  // The answer before any flip.
  engine::Outcome rule(const hw::CostTerms& a, const hw::CostTerms& b) const;
};

}  // namespace prefpush::analysis
