#include "analysis/simulated_expert.hpp"

#include <cmath>

namespace prefpush::analysis {

SeenPush seen(const hw::Episode& e) {
  return SeenPush{e.cost, e.trajectory.empty() ? 0.0 : e.trajectory.back().theta};
}

engine::Outcome LexicographicExpert::rule(const SeenPush& a, const SeenPush& b) const {
  using engine::Outcome;
  auto lower = [](double x, double y) {
    return x < y ? Outcome::a_better : y < x ? Outcome::b_better : Outcome::tie;
  };
  const double r2 = goal_radius_cm * goal_radius_cm;
  auto reached = [&](const SeenPush& p) {
    return p.terms.j2 <= r2 && std::abs(p.final_theta) <= heading_tol_rad;
  };
  auto miss = [&](const SeenPush& p) {
    return std::sqrt(p.terms.j2) + half_side_cm * std::abs(p.final_theta);
  };
  const bool ga = reached(a), gb = reached(b);
  if (ga != gb) return ga ? Outcome::a_better : Outcome::b_better;
  if (!ga) return lower(miss(a), miss(b));
  const bool sa = a.terms.j3 <= smooth_j3, sb = b.terms.j3 <= smooth_j3;
  if (sa != sb) return sa ? Outcome::a_better : Outcome::b_better;
  if (!sa) return lower(a.terms.j3, b.terms.j3);
  if (std::abs(a.terms.j1 - b.terms.j1) <= time_tie_s) return Outcome::tie;
  return lower(a.terms.j1, b.terms.j1);
}

engine::Outcome LexicographicExpert::prefer(const SeenPush& a, const SeenPush& b, Rng& rng) const {
  const engine::Outcome o = rule(a, b);
  // One draw per answer, flipped or not, so the stream does not depend on the outcome.
  const bool flipped = rng.uniform() < flip;
  if (!flipped || o == engine::Outcome::tie) return o;
  return o == engine::Outcome::a_better ? engine::Outcome::b_better : engine::Outcome::a_better;
}

}  // namespace prefpush::analysis
