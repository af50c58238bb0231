#include "analysis/bo_on_learned.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "optimizer.hpp"

namespace prefpush::analysis {

void BoSettings::check() const {
  if (!engine::is_method(method))
    throw std::invalid_argument("method: unknown method '" + method + "'");
  if (budget < 2 || budget > 500) throw std::invalid_argument("budget: must be in [2, 500]");
  if (seeds < 1 || seeds > 50) throw std::invalid_argument("seeds: must be in [1, 50]");
}

BoOnLearned bo_on_learned(const engine::LearnedCost& cost, const Dataset& campaign,
                          const BoSettings& s, const Watch& watch) {
  s.check();
  BoOnLearned out;
  out.settings = s;
  out.initial_duels = std::clamp(s.budget / 5, 1, 5);
  engine::MethodOptions options;
  options.initial_random_duels = out.initial_duels;
  options.initial_design = "halton";  // 2K points covering the box, then the method
  std::vector<std::vector<double>> best(static_cast<std::size_t>(s.seeds));
  out.optimum_cost = std::numeric_limits<double>::infinity();
  for (int seed = 0; seed < s.seeds; ++seed) {
    watch.begin({"bo", seed + 1, s.seeds}, "BO on the learned cost");
    engine::Optimizer opt(cost.space(), s.method, options, static_cast<std::uint64_t>(seed));
    auto& b = best[static_cast<std::size_t>(seed)];
    std::vector<std::pair<Eigen::VectorXd, double>> seen;
    auto evaluate = [&](const Eigen::VectorXd& x, bool known) {
      if (known)
        for (const auto& [y, c] : seen)
          if (y == x) return c;  // a point already evaluated costs no evaluation
      const double c = cost.cost(x);
      seen.emplace_back(x, c);
      b.push_back(b.empty() ? c : std::min(b.back(), c));
      if (c < out.optimum_cost) out.optimum_cost = c, out.optimum = x;
      if (engine::uses_costs(s.method)) opt.tell_cost(x, c);
      return c;
    };
    // A guard against a method that keeps proposing known points.
    for (int duel = 0; static_cast<int>(b.size()) < s.budget && duel < 4 * s.budget; ++duel) {
      watch.stop_if_asked("BO on the learned cost");
      const engine::Duel d = opt.next_duel();
      const double ca = evaluate(d.a, d.a_is_known);
      const double cb = static_cast<int>(b.size()) < s.budget ? evaluate(d.b, d.b_is_known) : ca;
      opt.tell(d.a, d.b,
               ca < cb   ? engine::Outcome::a_better
               : cb < ca ? engine::Outcome::b_better
                         : engine::Outcome::tie);
    }
    out.seed_best.push_back(b.empty() ? std::numeric_limits<double>::quiet_NaN() : b.back());
  }
  std::size_t n = std::numeric_limits<std::size_t>::max();
  for (const auto& b : best) n = std::min(n, b.size());
  for (std::size_t k = 0; k < n; ++k) {
    double m = 0, m2 = 0;
    for (const auto& b : best) m += b[k], m2 += b[k] * b[k];
    const double cnt = static_cast<double>(best.size());
    m /= cnt;
    const double var = cnt > 1 ? std::max(m2 - cnt * m * m, 0.0) / (cnt - 1) : 0.0;
    out.curve.push_back({static_cast<int>(k + 1), m, std::sqrt(var / cnt)});
  }
  double run = std::numeric_limits<double>::infinity();
  for (const auto& p : campaign.pushes) {
    run = std::min(run, cost.cost(p.x));
    out.campaign_best.push_back(run);
  }
  return out;
}

}  // namespace prefpush::analysis
