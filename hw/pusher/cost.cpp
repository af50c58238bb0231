#include "pusher/cost.hpp"

#include <cmath>
#include <stdexcept>

namespace prefpush::hw {

CostTerms cost_terms(const std::vector<TrajectorySample>& trajectory, EpisodeStatus status,
                     const PusherParams& params) {
  CostTerms c;
  if (trajectory.empty()) return c;
  const auto n = static_cast<double>(trajectory.size());
  const bool crashed = status == EpisodeStatus::out_of_bounds ||
                       status == EpisodeStatus::contact_lost ||
                       status == EpisodeStatus::safety_stop;
  // A crash ends the episode early; charging it the full horizon keeps it from beating a push.
  c.j1 = crashed ? (params.max_samples - 1) * params.dt_s : (n - 1) * params.dt_s;
  const TrajectorySample& last = trajectory.back();
  const double ex = last.x - params.goal_x_cm, ey = last.y - params.goal_y_cm;
  c.j2 = ex * ex + ey * ey;
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    const double rate = (trajectory[k].d - trajectory[k - 1].d) / params.dt_s;
    c.j3 += rate * rate * params.dt_s;
  }
  return c;
}

void CostWeights::check(const std::string& field) const {
  for (double w : {a1, a2, a3})
    if (!std::isfinite(w) || w < 0 || w > 1e12)
      throw std::invalid_argument(field + ": three finite numbers in [0, 1e12]");
  if (a1 == 0 && a2 == 0 && a3 == 0)
    throw std::invalid_argument(field + ": at least one must be positive");
}

}  // namespace prefpush::hw
