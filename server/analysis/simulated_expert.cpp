#include "analysis/simulated_expert.hpp"

#include <cmath>

namespace prefpush::analysis {

engine::Outcome LexicographicExpert::rule(const hw::CostTerms& a, const hw::CostTerms& b) const {
  using engine::Outcome;
  auto lower = [](double x, double y) { return x < y ? Outcome::a_better : Outcome::b_better; };
  const double r2 = goal_radius_cm * goal_radius_cm;
  const bool ga = a.j2 <= r2, gb = b.j2 <= r2;
  if (ga != gb) return ga ? Outcome::a_better : Outcome::b_better;
  if (!ga) return a.j2 == b.j2 ? Outcome::tie : lower(a.j2, b.j2);
  const bool sa = a.j3 <= smooth_j3, sb = b.j3 <= smooth_j3;
  if (sa != sb) return sa ? Outcome::a_better : Outcome::b_better;
  if (!sa) return lower(a.j3, b.j3);
  if (std::abs(a.j1 - b.j1) <= time_tie_s) return Outcome::tie;
  return lower(a.j1, b.j1);
}

engine::Outcome LexicographicExpert::prefer(const hw::CostTerms& a, const hw::CostTerms& b,
                                            Rng& rng) const {
  const engine::Outcome o = rule(a, b);
  // One draw per answer, flipped or not, so the stream does not depend on the outcome.
  const bool flipped = rng.uniform() < flip;
  if (!flipped || o == engine::Outcome::tie) return o;
  return o == engine::Outcome::a_better ? engine::Outcome::b_better : engine::Outcome::a_better;
}

}  // namespace prefpush::analysis
